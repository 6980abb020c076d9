// The worker pool (www/pool.js) and the Studies design map (www/views/studies/map.js) in headless
// Chromium: a run on 2 workers gives the same results, bit for bit and in the same order, as on 1; a
// worker that crashes mid-run is restarted and its point re-run (same results again); one Cancel
// stops every worker; the map streams into its grid with invalid designs hatched, the optimum marked
// and a click on a cell loading that design into the form.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { launch, openPage, waitForResults, RESULTS, noNaNShown, chartFrame, chartText } from './helpers.mjs';

let env;
before(async () => { env = await launch(); });
after(async () => { await env?.close(); });

const DESKTOP = { width: 1280, height: 900 };
const BETA1 = '[data-path="stages[0].beta_rad"]';
const BETA2 = '[data-path="stages[1].beta_rad"]';

// In the page: run `tasks` (a 3 × 2 β₁ × β₂ map, full reports with their spectra, one invalid column:
// β₁ = 45° is outside [0, 45)) on pools of the given sizes; return, per pool, the points in index
// order and whether each is identical (Object.is on every number, Float64Arrays element by element)
// to the 1-worker run. `crash`: worker 0 of the 2-worker pool throws on its next job.
async function poolRuns(page, { sizes, crash = false }) {
  return page.evaluate(async ({ sizes, crash }) => {
    const { WorkerPool } = await import('./www/pool.js');
    const wasm = await import('./pkg/geardyn.js');
    const params = wasm.preset('ev-reducer');
    const tasks = [];
    for (const y of [10, 14]) for (const x of [9, 27, 45]) tasks.push({ params, axes: [['beta_stage1_deg', x], ['beta_stage2_deg', y]], spectra: 'keep', chunk_steps: 2000 });
    const same = (a, b, path = '') => {
      if (typeof a === 'number' || typeof b === 'number') return Object.is(a, b) ? null : `${path}: ${a} vs ${b}`;
      if (ArrayBuffer.isView(a) || ArrayBuffer.isView(b)) {
        if (!ArrayBuffer.isView(a) || !ArrayBuffer.isView(b) || a.length !== b.length) return `${path}: array shape`;
        for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) return `${path}[${i}]: ${a[i]} vs ${b[i]}`;
        return null;
      }
      if (a && b && typeof a === 'object' && typeof b === 'object') {
        const ka = Object.keys(a);
        const kb = Object.keys(b);
        if (ka.join() !== kb.join()) return `${path}: keys ${ka.join()} vs ${kb.join()}`;
        for (const k of ka) {
          const d = same(a[k], b[k], `${path}.${k}`);
          if (d) return d;
        }
        return null;
      }
      return a === b ? null : `${path}: ${a} vs ${b}`;
    };
    const runs = [];
    for (const size of sizes) {
      const pool = new WorkerPool({ size });
      if (crash && size > 1) pool.crashNext(0, 'throw');
      const points = new Array(tasks.length).fill(null);
      const order = [];
      const fractions = [];
      const r = await pool.run(tasks, {
        onPoint: (i, p) => { points[i] = p; order.push(i); },
        onProgress: (p) => fractions.push(p.fraction),
      }).promise;
      runs.push({ size, r, points, order, restarts: pool.restarts, fractions, monotone: fractions.every((f, i) => i === 0 || f >= fractions[i - 1] - 1e-12) });
      await pool.dispose();
    }
    return runs.map((run) => ({
      size: run.size, r: run.r, order: run.order, restarts: run.restarts, monotone: run.monotone, lastFraction: run.fractions.at(-1),
      diff: same(run.points, runs[0].points),
      errors: run.points.map((p) => p?.error?.parameter ?? null),
      beta1: run.points.map((p) => p?.result?.stages?.[0]?.helix_angle_rad ?? null),
      spectra: run.points.map((p) => !!p?.result?.spectra),
    }));
  }, { sizes, crash });
}

test('pool: 2 workers give the 1-worker results bit for bit, in index order', async () => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  const [one, two] = await poolRuns(page, { sizes: [1, 2] });
  assert.deepEqual(one.r, { done: 6, total: 6, cancelled: false, failed: 0 });
  assert.deepEqual(two.r, { done: 6, total: 6, cancelled: false, failed: 0 });
  assert.equal(two.diff, null, 'identical results');
  assert.deepEqual(one.order, [0, 1, 2, 3, 4, 5], 'one worker: in order');
  // β₁ = 45° (cells 2 and 5) is outside [0°, 45°): its typed error stays in its cell.
  assert.deepEqual(two.errors, [null, null, 'stages[0].beta_rad', null, null, 'stages[0].beta_rad']);
  assert.ok(Math.abs(two.beta1[1] - (27 * Math.PI) / 180) < 1e-15, `β₁ of cell 1: ${two.beta1[1]}`);
  assert.deepEqual(two.spectra, [true, true, false, true, true, false]);
  assert.ok(two.monotone, 'merged progress never goes back');
  assert.equal(two.lastFraction, 1);
  assert.deepEqual(problems, []);
  await context.close();
});

test('pool: a worker that crashes mid-run is restarted and its point re-run; results unchanged', async () => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  const [one, two] = await poolRuns(page, { sizes: [1, 2], crash: true });
  assert.equal(one.restarts, 0);
  assert.ok(two.restarts >= 1, `restarts: ${two.restarts}`);
  assert.deepEqual(two.r, { done: 6, total: 6, cancelled: false, failed: 0 });
  assert.equal(two.diff, null, 'identical results after the restart');
  // The crash is an uncaught error in the worker: reported by the worker, not a page problem.
  assert.deepEqual(problems.filter((p) => !/test-only crash/.test(p)), []);
  await context.close();
});

test('pool: one Cancel stops every worker; no Simulation is left open', async (t) => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  const out = await page.evaluate(async () => {
    const { WorkerPool } = await import('./www/pool.js');
    const wasm = await import('./pkg/geardyn.js');
    const params = wasm.preset('ev-reducer');
    const tasks = [9, 11, 13, 15, 17, 19, 21, 23].map((x) => ({ params, axes: [['beta_deg', x]], spectra: 'off', chunk_steps: 500 }));
    const pool = new WorkerPool({ size: 2 });
    let run;
    let points = 0;
    let sawTwo = false;
    const t = {};
    run = pool.run(tasks, {
      onPoint: () => { points += 1; },
      onProgress: (p) => {
        if (p.running.length === 2 && p.running.every((r) => r.fraction > 0)) sawTwo = true;
        if (sawTwo && !t.cancelAt) {
          t.cancelAt = performance.now();
          run.cancel();
        }
      },
    });
    const r = await run.promise;
    t.stopped = performance.now() - t.cancelAt;
    const mem = await Promise.all(pool.workers.map((w) => w.memory()));
    await pool.dispose();
    return { r, points, sawTwo, stoppedMs: t.stopped, live: mem.map((m) => m.live_jobs), started: mem.map((m) => m.started) };
  });
  t.diagnostic(`the run ended ${out.stoppedMs.toFixed(0)} ms after the cancel`);
  assert.ok(out.sawTwo, 'both workers ran at once');
  assert.equal(out.r.cancelled, true);
  assert.ok(out.r.done < 8 && out.points === out.r.done, JSON.stringify(out));
  assert.deepEqual(out.live, [0, 0], 'every Simulation freed');
  assert.ok(out.started.every((n) => n >= 1), 'both workers had started a point');
  assert.deepEqual(problems, []);
  await context.close();
});

test('studies: a 3 × 2 β₁ × β₂ design map on 2 workers — streamed grid, invalid cells hatched, optimum marked, click loads the design', async (t) => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  await page.fill('#pool-size', '2');
  await page.fill('#map-x-start', '9');
  await page.fill('#map-x-end', '45');
  await page.fill('#map-x-step', '18');
  await page.fill('#map-y-start', '10');
  await page.fill('#map-y-end', '14');
  await page.fill('#map-y-step', '4');
  assert.equal(await page.textContent('#map-count'), '3 × 2 = 6 cells');
  await page.selectOption('#map-measure', 'dte_amplitude_1x');
  await page.click('#map-run');
  await page.waitForFunction(() => ['done', 'cancelled'].includes(document.querySelector('#map-study').dataset.state), null, { timeout: 120_000 });
  assert.equal(await page.getAttribute('#map-study', 'data-state'), 'done');
  assert.match(await page.textContent('#map-progress .ptext'), /^Done: 6 cells, 2 invalid in [\d.]+ s on 2 workers/);
  assert.equal(await page.locator('#map-table td[data-cell]').count(), 6);
  assert.equal(await page.locator('#map-table td[data-state="error"]').count(), 2);
  // Cells 2 and 5 are β₁ = 45°: hatched, with the typed error in the tooltip.
  for (const c of [2, 5]) {
    assert.equal(await page.getAttribute(`#map-table td[data-cell="${c}"]`, 'data-state'), 'error');
    assert.match(await page.getAttribute(`#map-table td[data-cell="${c}"]`, 'title'), /invalid design — InvalidParameter \(stages\[0\]\.beta_rad\)/);
  }
  // The optimum is the smallest DTE 1× of stage 1 among the valid cells.
  const vals = await page.$$eval('#map-table td[data-state="done"]', (tds) => tds.map((td) => ({ cell: Number(td.dataset.cell), v: Number(td.dataset.value), opt: td.classList.contains('optimum') })));
  assert.equal(vals.length, 4);
  const best = vals.reduce((a, b) => (b.v < a.v ? b : a));
  assert.deepEqual(vals.filter((v) => v.opt).map((v) => v.cell), [best.cell]);
  assert.match(await page.textContent('#map-optimum'), /^Optimum \(smallest DTE 1× of stage 1\)/);
  // The heat-map chart (src/plot heat-map kind): 4 coloured cells, 2 hatched, the optimum labelled.
  await page.waitForFunction(() => document.querySelector('#map-chart').chartView?.frame?.heatmap);
  const f = await chartFrame(page, '#map-chart');
  assert.equal(f.heatmap.nx, 3);
  assert.equal(f.heatmap.ny, 2);
  assert.equal(f.heatmap.cells_drawn, 4);
  assert.equal(f.heatmap.cells_missing, 2);
  assert.match(f.heatmap.value_label, /DTE 1×/);
  const lo = Math.min(...vals.map((v) => v.v)) * 1e6;
  assert.ok(Math.abs(f.heatmap.value_range[0] - lo) <= 1e-9 * lo, `colour range ${f.heatmap.value_range} from ${lo} µm`);
  assert.match(await chartText(page, '#map-chart'), /optimum ★/);
  // Stage 2 or another measure re-colours without a re-run.
  await page.selectOption('#map-measure', 'shaft_axial_force');
  assert.equal(await page.isDisabled('#map-stage'), true);
  assert.match(await page.textContent('#map-legend'), / N/);
  await page.selectOption('#map-measure', 'dte_amplitude_1x');
  await (await page.$('#map-study')).screenshot({ path: join(RESULTS, 'studies-map.png') });
  const xs = [9, 27, 45];
  const ys = [10, 14];
  // A click on the chart at cell 3's centre (β₁ = 9°, β₂ = 14°) loads that design.
  const g = await chartFrame(page, '#map-chart');
  const at = (x, y) => ({
    x: g.plot.left_px + ((x - g.x_range[0]) / (g.x_range[1] - g.x_range[0])) * (g.plot.right_px - g.plot.left_px),
    y: g.plot.bottom_px - ((y - g.y_range[0]) / (g.y_range[1] - g.y_range[0])) * (g.plot.bottom_px - g.plot.top_px),
  });
  await page.click('#map-chart canvas', { position: at(9, 14) });
  await page.waitForFunction(() => document.querySelector('#map-study').dataset.loaded === '3');
  assert.equal(Number(await page.inputValue(BETA1)), 9);
  assert.equal(Number(await page.inputValue(BETA2)), 14);
  // Click the optimum in the grid: its design goes into the form.
  await page.click(`#map-table td[data-cell="${best.cell}"]`);
  await page.waitForFunction((c) => document.querySelector('#map-study').dataset.loaded === String(c), best.cell);
  assert.equal(Number(await page.inputValue(BETA1)), xs[best.cell % 3]);
  assert.equal(Number(await page.inputValue(BETA2)), ys[Math.floor(best.cell / 3)]);
  assert.equal(await page.getAttribute('#map-study', 'data-stale'), 'true', 'the form changed: the map is stale');
  t.diagnostic(`map optimum: cell ${best.cell} (β₁ = ${xs[best.cell % 3]}°, β₂ = ${ys[Math.floor(best.cell / 3)]}°), DTE 1× = ${best.v} m`);
  await noNaNShown(page);
  assert.deepEqual(problems, []);
  await context.close();
});

test('studies: a β sweep on 2 workers fills the same table and summary, digit for digit, as on 1', async () => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  await page.fill('#sweep-start', '9');
  await page.fill('#sweep-end', '21');
  await page.fill('#sweep-step', '4');
  const runWith = async (workers) => {
    await page.fill('#pool-size', String(workers));
    await page.click('#sweep-run');
    await page.waitForFunction(() => ['done', 'cancelled', 'error'].includes(document.querySelector('#tab-studies').dataset.state)
      && document.querySelector('#sweep-run').disabled === false, null, { timeout: 120_000 });
    assert.equal(await page.getAttribute('#tab-studies', 'data-state'), 'done');
    assert.match(await page.textContent('#sweep-run-info'), new RegExp(`on ${workers} worker`));
    return page.evaluate(() => ({
      cells: [...document.querySelectorAll('#sweep-table td[data-key]')].map((td) => `${td.closest('tr').dataset.point}/${td.closest('tr').dataset.stage}/${td.dataset.key}=${td.dataset.value}`),
      summary: [...document.querySelectorAll('#sweep-summary td[data-key]')].map((td) => `${td.dataset.stage}/${td.dataset.key}=${td.textContent}`),
    }));
  };
  const one = await runWith(1);
  const two = await runWith(2);
  assert.equal(one.cells.length, 4 * 2 * 12, '4 points × 2 stages × 12 columns');
  assert.deepEqual(two.cells, one.cells);
  assert.ok(one.summary.length > 0);
  assert.deepEqual(two.summary, one.summary);
  assert.deepEqual(problems, []);
  await context.close();
});

test('studies: a 10,000-cell map (100 × 100, cells from a stand-in pool) keeps only measures and draws every cell', async (t) => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  // The real pool would take ~10,000 dynamics runs: a stand-in run streams made-up measures (every
  // 97th cell an invalid design) in batches, as fast as the page takes them.
  await page.evaluate(async () => {
    const { WorkerPool } = await import('./www/pool.js');
    WorkerPool.prototype.run = function run(tasks, { onPoint = () => {}, onProgress = () => {} } = {}) {
      let stop = false;
      const promise = new Promise((ok) => {
        let i = 0;
        const batch = () => {
          for (let k = 0; k < 500 && i < tasks.length && !stop; k++, i++) {
            const [[, x], [, y]] = tasks[i].axes;
            const v = 1e-7 * (1 + Math.sin(x / 7) * Math.cos(y / 900));
            // the shape of www/map.js cellMeasures (the core's DesignMeasures) and the STE p2p
            const m = { tau: 0.1, delta_k_n_per_m: 1e6, rms_dynamic_force_x_n: 10, rms_dynamic_force_z_n: 5, dte_amplitude_1x_m: v };
            onPoint(i, i % 97 === 0
              ? { x, y, measures: null, error: { kind: 'InvalidParameter', parameter: 'stages[0].beta_rad', message: 'stand-in' } }
              : { x, y, measures: { stages: [m, m], rms_mesh_force_n: [20, 30], kv: [1.1, 1.2], eps_gamma: [2.5, 2.4], intermediate_shaft_axial_n: 100, outcome: 'Completed' }, ste_p2p_m: [v, v], error: null });
          }
          onProgress({ done: i, total: tasks.length, fraction: i / tasks.length, running: [] });
          if (i < tasks.length && !stop) setTimeout(batch, 0);
          else ok({ done: i, total: tasks.length, cancelled: stop, failed: 0 });
        };
        setTimeout(batch, 0);
      });
      return { promise, cancel: () => { stop = true; } };
    };
  });
  await page.fill('#map-x-start', '0');
  await page.fill('#map-x-end', '99');
  await page.fill('#map-x-step', '1');
  await page.selectOption('#map-y-param', 'input_speed_rpm');
  await page.fill('#map-y-start', '1000');
  await page.fill('#map-y-end', '10900');
  await page.fill('#map-y-step', '100');
  assert.equal(await page.textContent('#map-count'), '100 × 100 = 10000 cells');
  const heap0 = await page.evaluate(() => /** @type {any} */ (performance).memory?.usedJSHeapSize ?? null);
  const t0 = Date.now();
  await page.click('#map-run');
  await page.waitForFunction(() => document.querySelector('#map-study').dataset.state === 'done', null, { timeout: 120_000 });
  await page.waitForFunction(() => document.querySelector('#map-chart').chartView?.frame?.heatmap?.cells_drawn > 0);
  const secs = (Date.now() - t0) / 1000;
  const f = await page.$eval('#map-chart', (c) => c.chartView.frame.heatmap);
  const invalid = Math.ceil(10000 / 97);
  assert.equal(f.nx * f.ny, 10000);
  assert.equal(f.cells_missing, invalid);
  assert.equal(f.cells_drawn, 10000 - invalid);
  assert.equal(await page.locator('#map-table td[data-state="error"]').count(), invalid);
  const heap1 = await page.evaluate(async () => {
    await new Promise((ok) => setTimeout(ok, 100));
    return /** @type {any} */ (performance).memory?.usedJSHeapSize ?? null;
  });
  t.diagnostic(`10,000-cell map streamed and drawn in ${secs.toFixed(1)} s (stand-in pool); JS heap ${heap0 !== null ? `${(heap0 / 1e6).toFixed(1)} → ${(heap1 / 1e6).toFixed(1)} MB` : 'n/a'}`);
  if (heap0 !== null) assert.ok(heap1 - heap0 < 100e6, `heap grew ${((heap1 - heap0) / 1e6).toFixed(1)} MB`);
  await (await page.$('#fig-map')).screenshot({ path: join(RESULTS, 'studies-map-10000.png') });
  // A constraint every valid stand-in cell violates (|F_a| = 100 N > 50 N): all of them cross-hatched.
  await page.fill('#map-max-axial', '50');
  await page.waitForFunction((n) => document.querySelector('#map-chart').chartView?.frame?.heatmap?.cells_flagged === n, 10000 - invalid, { timeout: 60_000 });
  assert.equal(await page.getAttribute('#map-study', 'data-violating'), String(10000 - invalid));
  assert.equal(await page.getAttribute('#map-optimum', 'data-cell'), null, 'no feasible cell, no optimum');
  assert.deepEqual(problems, []);
  await context.close();
});
