// The Studies optimiser (www/views/studies/optimize.js) in headless Chromium: a DTE 1× search over
// β₁ × β₂ ∈ [12°, 18°]² (8 iterations) with a 3-point Pareto front on 2 workers gives the numbers of
// `geardyn optimize … --pareto 3 --json` (1e-9 relative: wasm32's libm and the system's differ in
// the last bits, see tests/node/optimize.test.mjs), the same evaluation count, and every evaluation
// reported as progress; "Load optimum into the form" loads it; Cancel terminates the workers and
// the page keeps working (a second run completes); the JSON export is the report.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { execFileSync } from 'node:child_process';
import { launch, openPage, waitForResults, RESULTS, ROOT, noNaNShown, chartFrame, drawnSeries, downloadOf } from './helpers.mjs';

const DESKTOP = { width: 1280, height: 900 };
const ARGS = ['optimize', '--param', 'beta_stage1_deg=12:18', '--param', 'beta_stage2_deg=12:18', '--max-iterations', '8', '--pareto', '3', '--json'];
let env;
let native;
before(async () => {
  execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'geardyn'], { cwd: ROOT, stdio: 'inherit' });
  native = JSON.parse(execFileSync(join(ROOT, 'target', 'release', 'geardyn'), ARGS, { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20 }));
  env = await launch();
});
after(async () => { await env?.close(); });

/** Largest relative difference over every number of `a` and `b`; everything else equal. */
function maxRel(a, b, where = '', out = { rel: 0, at: '', leaves: 0 }) {
  if (typeof a === 'number' && typeof b === 'number') {
    out.leaves += 1;
    const r = Object.is(a, b) ? 0 : Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);
    if (r > out.rel) Object.assign(out, { rel: r, at: `${where}: ${a} vs ${b}` });
  } else if (Array.isArray(a)) {
    assert.ok(Array.isArray(b) && a.length === b.length, `${where}: lengths`);
    a.forEach((v, i) => maxRel(v, b[i], `${where}[${i}]`, out));
  } else if (a && typeof a === 'object') {
    assert.deepEqual(Object.keys(b).sort(), Object.keys(a).sort(), `${where}: keys`);
    for (const k of Object.keys(a)) maxRel(a[k], b[k], `${where}.${k}`, out);
  } else assert.equal(b, a, where);
  return out;
}

async function setUp(page, { iters = '8', pareto = true } = {}) {
  await page.fill('#pool-size', '2');
  for (const [i, row] of (await page.$$('#opt-params .opt-param')).entries()) {
    assert.equal(await row.$eval('select', (s) => s.value), ['beta_stage1_deg', 'beta_stage2_deg'][i]);
    await (await row.$('[data-bound="min"]')).fill('12');
    await (await row.$('[data-bound="max"]')).fill('18');
  }
  await page.fill('#opt-iters', iters);
  await page.setChecked('#opt-pareto', pareto);
  await page.fill('#opt-pareto-n', '3');
}

const state = (page) => page.getAttribute('#opt-study', 'data-state');
const waitEnd = (page) => page.waitForFunction(() => ['done', 'cancelled', 'error'].includes(document.querySelector('#opt-study').dataset.state), null, { timeout: 300_000 });

test('optimiser: page = CLI (1e-9), Pareto 3 points on 2 workers = --pareto 3, Load loads the optimum', async (t) => {
  const { page, context, problems } = await openPage(env, DESKTOP, '?testhooks#studies');
  await waitForResults(page);
  await setUp(page);
  const t0 = Date.now();
  await page.click('#opt-run');
  await waitEnd(page);
  t.diagnostic(`optimiser run with Pareto (3 points, 2 workers): ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  assert.equal(await state(page), 'done', await page.textContent('#opt-error'));
  const res = await page.evaluate(() => {
    const r = document.querySelector('#opt-study').optStudy.result;
    return { report: r.report, front: r.front, history: r.history };
  });
  const { pareto, ...want } = native;
  assert.equal(res.report.evaluations, want.evaluations);
  assert.equal(res.report.iterations, want.iterations);
  const c = maxRel(want, res.report);
  t.diagnostic(`report: ${c.leaves} numbers, largest relative difference ${c.rel.toExponential(2)} ${c.at}`);
  assert.ok(c.rel <= 1e-9, c.at);
  const p = maxRel(pareto, res.front);
  t.diagnostic(`pareto: ${p.leaves} numbers, largest relative difference ${p.rel.toExponential(2)} ${p.at}`);
  assert.ok(p.rel <= 1e-9, p.at);
  // progress: one message per evaluation, the last one with the optimum's value
  assert.equal(res.history.length, want.evaluations);
  assert.equal(Number(await page.getAttribute('#opt-study', 'data-evaluations')) > 0, true);
  assert.ok(Math.abs(res.history.at(-1) - want.optimum.value) <= 1e-9 * want.optimum.value);
  assert.match(await page.textContent('#opt-progress .ptext'), new RegExp(`^Done in [\\d.]+ s: ${want.evaluations} evaluations \\+ Pareto 3 points`));
  assert.equal(await page.getAttribute('#opt-study', 'data-termination'), want.termination.kind);
  // the table: base, optimum and minimum-τ columns; J of the optimum as the CLI's
  const j = await page.textContent('#opt-table tr[data-row="value"] td[data-col="optimum"]');
  assert.ok(Math.abs(Number(j) - want.optimum.value) <= 1e-4 * want.optimum.value, `${j} vs ${want.optimum.value}`);
  assert.equal(await page.textContent('#opt-table tr[data-row="feasible"] td[data-col="optimum"]'), 'yes');
  assert.equal(await page.locator('#opt-pareto-table tbody tr').count(), 3);
  // charts: the best-value history (a point per evaluation) and the front (3 points)
  await page.waitForFunction(() => Number(document.querySelector('#opt-study').dataset.plotted) === 2);
  const hist = drawnSeries(await chartFrame(page, '#plot-opt-history'));
  assert.equal(hist[0].points, want.evaluations);
  const front = drawnSeries(await chartFrame(page, '#plot-opt-pareto'));
  assert.equal(front[0].points, 3);
  await noNaNShown(page);
  await (await page.$('#opt-study')).screenshot({ path: join(RESULTS, 'studies-optimize.png') });
  // the JSON export is the report (+ pareto)
  const dl = await downloadOf(page, '#opt-export-json');
  assert.match(dl.name, /^geardyn-optimize-.*\.json$/);
  const doc = JSON.parse(dl.text);
  assert.equal(doc.data.evaluations, want.evaluations);
  assert.equal(doc.data.pareto.length, 3);
  assert.equal(doc.request.objective, 'dte_1x', 'the page\'s request in the provenance');
  assert.equal(doc.data.request.objective, 'dte1x', 'the core\'s request in the report');
  const csv = await downloadOf(page, '#opt-export-csv');
  assert.equal(csv.text.split('\n').filter((l) => l && !l.startsWith('#')).length, want.evaluations + 1);
  // Load the optimum: the form's β₁, β₂ are the optimum's (to the form's display precision)
  await page.click('#opt-load');
  await page.waitForFunction(() => document.querySelector('#opt-study').dataset.loaded === 'optimum');
  const params = await page.evaluate(() => window.__geardynTest.params());
  const deg = (r) => (r * 180) / Math.PI;
  assert.ok(Math.abs(deg(params.stages[0].beta_rad) - want.optimum.x[0]) < 1e-6, `${deg(params.stages[0].beta_rad)} vs ${want.optimum.x[0]}`);
  assert.ok(Math.abs(deg(params.stages[1].beta_rad) - want.optimum.x[1]) < 1e-6, `${deg(params.stages[1].beta_rad)} vs ${want.optimum.x[1]}`);
  assert.equal(await page.getAttribute('#opt-study', 'data-stale'), 'true', 'the form changed: the run is stale');
  assert.equal(await page.isHidden('#opt-stale'), false);
  // The tables: on desktop (1280, 1366 px) they fit the section (long texts wrap); on a phone (390 px)
  // they scroll inside their wrapper; the page never scrolls sideways.
  for (const [width, fits] of [[1280, true], [1366, true], [390, false]]) {
    await page.setViewportSize({ width, height: 900 });
    const m = await page.evaluate(() => ({
      page: document.documentElement.scrollWidth - document.documentElement.clientWidth,
      section: document.querySelector('#opt-study').getBoundingClientRect().right,
      wraps: ['#opt-table', '#opt-pareto-table'].map((s) => {
        const w = document.querySelector(s).parentElement;
        return { s, right: w.getBoundingClientRect().right, over: w.scrollWidth - w.clientWidth, scrolls: getComputedStyle(w).overflowX === 'auto' };
      }),
    }));
    assert.equal(m.page, 0, `${width} px: no sideways page scroll`);
    for (const w of m.wraps) {
      assert.ok(w.right <= m.section + 0.5, `${width} px: ${w.s}'s wrapper inside the section`);
      assert.ok(w.scrolls, `${width} px: ${w.s}'s wrapper scrolls`);
      if (fits) assert.equal(w.over, 0, `${width} px: ${w.s} fits its wrapper`);
    }
    if (width === 390) await (await page.$('#opt-study')).screenshot({ path: join(RESULTS, 'studies-optimize-phone.png') });
  }
  assert.deepEqual(problems, []);
  await context.close();
});

test('optimiser: Cancel terminates the workers; the next run completes', async () => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  await setUp(page, { iters: '200', pareto: false });
  await page.click('#opt-run');
  await page.waitForFunction(() => Number(document.querySelector('#opt-study').dataset.evaluations) >= 2, null, { timeout: 60_000 });
  // while it runs the pool's watchdog allows 10 min of silence (the minimum-τ grid posts nothing)
  const timeouts = () => page.evaluate(() => document.querySelector('#opt-study').optStudy.getPool().workers.map((w) => w.timeoutMs));
  assert.deepEqual(await timeouts(), [600_000, 600_000]);
  // while the optimiser holds the pool, every other study names it (and starts nothing)
  for (const [run, error, section] of [['#sweep-run', '#sweep-error', '#studies'], ['#map-run', '#map-error', '#map-study'], ['#mc-run', '#mc-error', '#mc-study']]) {
    await page.click(run);
    assert.equal(await page.textContent(error), 'The optimiser below is running on the worker pool: wait for it or cancel it first.', run);
    assert.equal(await page.isVisible(error), true, error);
    if (section !== '#studies') assert.equal(await page.getAttribute(section, 'data-state'), 'idle', section);
  }
  await page.click('#opt-cancel');
  await waitEnd(page);
  assert.equal(await state(page), 'cancelled');
  assert.deepEqual(await timeouts(), [60_000, 60_000], 'restored after the run');
  assert.match(await page.textContent('#opt-progress .ptext'), /^Cancelled after/);
  // the page still works: a short run on the restarted workers completes, and the pool still runs a map
  await page.fill('#opt-iters', '2');
  await page.click('#opt-run');
  await waitEnd(page);
  assert.equal(await state(page), 'done', await page.textContent('#opt-error'));
  assert.equal(await page.getAttribute('#opt-study', 'data-termination'), 'max_iterations');
  await page.fill('#map-x-start', '12');
  await page.fill('#map-x-end', '15');
  await page.fill('#map-x-step', '3');
  await page.fill('#map-y-start', '12');
  await page.fill('#map-y-end', '12');
  await page.click('#map-run');
  await page.waitForFunction(() => document.querySelector('#map-study').dataset.state === 'done', null, { timeout: 120_000 });
  // a bad request: the core's typed error, shown
  await (await page.$('#opt-params [data-bound="max"]')).fill('50');
  await page.click('#opt-run');
  await waitEnd(page);
  assert.equal(await state(page), 'error');
  assert.match(await page.textContent('#opt-error'), /InvalidParameter \(bounds\.beta_stage1_deg\.max\)/);
  assert.deepEqual(problems, []);
  await context.close();
});
