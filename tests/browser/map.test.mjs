// The Studies design map over the core's new axes (face width b₁ × pinion profile shift x₃) with
// every measure, STE p2p from the LTCA of each cell, constraints hatched and exports, in headless
// Chromium: every cell number equals `geardyn map --json --measure ste_p2p` on the exported
// parameter set to 1e-9 relative (wasm and native libm differ in the last bits, not more); a
// min-ε_γ constraint cross-hatches the cells below it, the optimum is the best feasible cell and
// the least-τ feasible cell is marked; overlapping axes are the core's typed error before any work.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { launch, openPage, waitForResults, RESULTS, ROOT, noNaNShown, chartFrame, chartText, downloadOf } from './helpers.mjs';
import { parseCsv } from '../../www/export.js';

let env;
const CLI = join(ROOT, 'target', 'release', 'geardyn');
before(async () => {
  // A no-op when the release CLI is up to date.
  execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'geardyn'], { cwd: ROOT, stdio: 'inherit' });
  env = await launch();
});
after(async () => { await env?.close(); });

const DESKTOP = { width: 1280, height: 900 };
const rel = (a, b) => (a === b ? 0 : Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300));

async function setAxis(page, axis, parameter, start, end, step) {
  await page.selectOption(`#map-${axis}-param`, parameter);
  await page.fill(`#map-${axis}-start`, String(start));
  await page.fill(`#map-${axis}-end`, String(end));
  await page.fill(`#map-${axis}-step`, String(step));
}

test('studies map: b₁ × x₃ with STE p2p equals geardyn map --json cell for cell; constraints hatched; exports', async (t) => {
  const { page, context, problems } = await openPage(env, DESKTOP, '#studies');
  await waitForResults(page);
  await page.fill('#pool-size', '2');

  // Every axis of the core is offered, with the core's unit and default range for the preset.
  const opts = await page.$$eval('#map-x-param option', (os) => os.map((o) => o.value));
  assert.equal(opts.length, 13);
  await page.selectOption('#map-x-param', 'face_width_stage1_mm');
  assert.deepEqual([await page.inputValue('#map-x-start'), await page.inputValue('#map-x-end'), await page.inputValue('#map-x-step')], ['21', '49', '7']);
  assert.equal(await page.textContent('#map-x-unit'), 'mm');

  // Overlapping axes (β of both stages and β₂): the core's typed error, and Run refuses.
  await setAxis(page, 'x', 'beta_deg', 9, 24, 3);
  await setAxis(page, 'y', 'beta_stage2_deg', 9, 24, 3);
  assert.equal(await page.getAttribute('#map-study', 'data-setup-error'), 'InvalidAxis');
  assert.match(await page.textContent('#err-map'), /^y axis — InvalidAxis: --y: 'beta_stage2_deg' sets the same value as --x 'beta_deg'/);
  await page.click('#map-run');
  assert.equal(await page.isVisible('#map-error'), true);
  assert.equal(await page.getAttribute('#map-study', 'data-state'), 'idle');
  // An empty field is the core's NotFinite error naming it.
  await page.fill('#map-y-step', '');
  assert.match(await page.textContent('#err-map'), /--y\.beta_stage2_deg\.step/);

  await setAxis(page, 'x', 'face_width_stage1_mm', 25, 45, 10);
  await setAxis(page, 'y', 'pinion_profile_shift_stage2', 0, 0.3, 0.3);
  assert.equal(await page.textContent('#map-count'), '3 × 2 = 6 cells');
  assert.equal(await page.getAttribute('#map-study', 'data-setup-error'), '');
  await page.selectOption('#map-measure', 'ste_p2p');
  assert.equal(await page.isChecked('#map-ste'), true, 'choosing STE p2p ticks the LTCA box');
  await page.click('#map-run');
  await page.waitForFunction(() => ['done', 'cancelled'].includes(document.querySelector('#map-study').dataset.state), null, { timeout: 300_000 });
  assert.equal(await page.getAttribute('#map-study', 'data-state'), 'done');
  const status = await page.textContent('#map-progress .ptext');
  assert.match(status, /^Done: 6 cells in [\d.]+ s on 2 workers · \d+ ms per valid cell, of which STE p2p \(LTCA\) \d+ ms/);
  const cost = await page.evaluate(() => performance.getEntriesByName('geardyn:map', 'measure').at(-1).detail);
  t.diagnostic(`per cell: ${cost.cell_ms.toFixed(0)} ms (dynamics + LTCA), of which the LTCA of both stages ${cost.ste_ms.toFixed(0)} ms (${((100 * cost.ste_ms) / cost.cell_ms).toFixed(0)} %)`);

  // The JSON export: the CLI's map --json shape, with the parameter set and version.
  const { name: jname, text: jtext } = await downloadOf(page, '#map-export-json');
  assert.match(jname, /^geardyn-map-face_width_stage1_mm-pinion_profile_shift_stage2-.*\.json$/);
  const doc = JSON.parse(jtext);
  assert.equal(doc.generator, 'geardyn');
  assert.ok(doc.geardyn_version && doc.params && doc.map.ste_p2p === true);
  const data = doc.data;
  assert.deepEqual(data.x, { parameter: 'face_width_stage1_mm', values: [25, 35, 45] });
  assert.deepEqual(data.y, { parameter: 'pinion_profile_shift_stage2', values: [0, 0.3] });
  assert.equal(data.cells.length, 6);

  // The CLI on the same parameter set.
  const dir = mkdtempSync(join(tmpdir(), 'geardyn-map-'));
  const cfg = join(dir, 'params.json');
  writeFileSync(cfg, JSON.stringify(doc.params));
  const out = JSON.parse(execFileSync(CLI, ['map', '--config', cfg, '--x', 'face_width_stage1_mm=25:45:10', '--y', 'pinion_profile_shift_stage2=0:0.3:0.3', '--measure', 'ste_p2p', '--json'], { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20 }));
  assert.deepEqual(out.x, data.x);
  assert.deepEqual(out.y, data.y);
  let worst = 0;
  let compared = 0;
  const cmp = (a, b, what) => {
    assert.ok(typeof a === 'number' && typeof b === 'number', `${what}: ${a} vs ${b}`);
    const r = rel(a, b);
    worst = Math.max(worst, r);
    compared += 1;
    assert.ok(r <= 1e-9, `${what}: page ${a} vs CLI ${b} (rel ${r})`);
  };
  out.cells.forEach((c, i) => {
    const p = data.cells[i];
    assert.equal(p.x, c.x);
    assert.equal(p.y, c.y);
    assert.equal(p.error, null);
    assert.equal(c.error, null);
    for (let s = 0; s < 2; s++) {
      const st = c.result.stages[s];
      const m = p.measures.stages[s];
      for (const k of ['tau', 'delta_k_n_per_m', 'rms_dynamic_force_x_n', 'rms_dynamic_force_z_n', 'dte_amplitude_1x_m']) cmp(m[k], st[k], `cell ${i} stage ${s + 1} ${k}`);
      cmp(p.measures.rms_mesh_force_n[s], st.rms_dynamic_force_n_n, `cell ${i} stage ${s + 1} RMS F_n`);
      cmp(p.measures.kv[s], st.iso_dynamic_factor_kv, `cell ${i} stage ${s + 1} K_v`);
      cmp(p.measures.eps_gamma[s], st.eps_gamma, `cell ${i} stage ${s + 1} ε_γ`);
      cmp(p.ste_p2p_m[s], c.ste_p2p_m[s], `cell ${i} stage ${s + 1} STE p2p`);
    }
    cmp(p.measures.intermediate_shaft_axial_n, c.result.intermediate_shaft.net_axial_n, `cell ${i} axial force`);
  });
  t.diagnostic(`${compared} numbers page vs CLI: worst relative difference ${worst.toExponential(2)}`);

  // The grid shows the STE p2p of stage 1 in µm; the optimum is its argmin.
  // (sorted by cell: stage 1 does not depend on x₃, so the rows tie and the first cell, y-major, wins)
  const vals = (await page.$$eval('#map-table td[data-state="done"]', (tds) => tds.map((td) => ({ cell: Number(td.dataset.cell), v: Number(td.dataset.value), opt: td.classList.contains('optimum') })))).sort((a, b) => a.cell - b.cell);
  assert.deepEqual(vals.map((v) => v.v).sort(), data.cells.map((c) => c.ste_p2p_m[0]).sort());
  const best = vals.reduce((a, b) => (b.v < a.v ? b : a));
  assert.deepEqual(vals.filter((v) => v.opt).map((v) => v.cell), [best.cell]);

  // A min-ε_γ constraint between the cells' ε_γ of stage 1 (it grows with b₁ through ε_β): the
  // cells below it are cross-hatched (grid and chart), the optimum and min τ move to feasible cells.
  const eg1 = data.cells.map((c) => c.measures.eps_gamma[0]);
  const limit = Number(((eg1[0] + eg1[1]) / 2).toFixed(4)); // between b₁ = 25 and 35 mm
  const below = (c) => c.measures.eps_gamma.map((e, s) => (e < limit ? `min_eps_gamma[stage ${s + 1}]` : null)).filter(Boolean);
  const bad = data.cells.map((c, i) => (below(c).length ? i : -1)).filter((i) => i >= 0);
  assert.ok(bad.length >= 1 && bad.length < 6, `ε_γ ${JSON.stringify(data.cells.map((c) => c.measures.eps_gamma))} vs ${limit}`);
  await page.fill('#map-min-eps-gamma', String(limit));
  await page.waitForFunction((n) => document.querySelector('#map-study').dataset.violating === String(n), bad.length);
  const violating = await page.$$eval('#map-table td.violates', (tds) => tds.map((td) => Number(td.dataset.cell)));
  assert.deepEqual(violating.sort((a, b) => a - b), bad);
  assert.match(await page.getAttribute(`#map-table td[data-cell="${bad[0]}"]`, 'title'), /violates: ε_γ of stage \d = [\d.]+ < /);
  await page.waitForFunction((n) => document.querySelector('#map-chart').chartView?.frame?.heatmap?.cells_flagged === n, bad.length);
  const f = await chartFrame(page, '#map-chart');
  assert.equal(f.heatmap.cells_drawn, 6);
  assert.equal(f.heatmap.cells_missing, 0);
  const feasible = vals.filter((v) => !bad.includes(v.cell));
  const bestFeasible = feasible.reduce((a, b) => (b.v < a.v ? b : a));
  assert.equal(await page.getAttribute('#map-optimum', 'data-cell'), String(bestFeasible.cell));
  const tau = data.cells.map((c) => c.measures.stages[0].tau);
  const minTau = feasible.map((v) => v.cell).reduce((a, b) => (tau[b] < tau[a] || (tau[b] === tau[a] && b < a) ? b : a));
  assert.equal(await page.getAttribute('#map-optimum', 'data-min-tau'), String(minTau));
  assert.equal(await page.locator('#map-table td.min-tau').count(), 1);
  assert.match(await chartText(page, '#map-chart'), /optimum ★/);
  t.diagnostic(`min ε_γ = ${limit}: cells ${bad.join(', ')} violate; optimum cell ${bestFeasible.cell}, least-τ feasible cell ${minTau}`);
  // A bad constraint is refused with the optimiser's range.
  await page.fill('#map-max-axial', '-5');
  assert.match(await page.textContent('#err-map-constraints'), /max \|F_a\| must be a number > 0 N/);
  await page.fill('#map-max-axial', '');
  await (await page.$('#map-study')).screenshot({ path: join(RESULTS, 'studies-map-constraints.png') });

  // CSV: one row per cell, every measure per stage, the violations; same numbers as the JSON.
  const { text: ctext } = await downloadOf(page, '#map-export-csv');
  assert.match(ctext, /^# geardyn design map over face_width_stage1_mm × pinion_profile_shift_stage2\n# generator: geardyn\n# geardyn_version: /);
  assert.match(ctext, /\n# params: \{/);
  const csv = parseCsv(ctext);
  const head = csv.header;
  const rows = [head, ...csv.rows];
  assert.deepEqual(head.slice(0, 3), ['face_width_stage1 [mm]', 'pinion_profile_shift_stage2 [-]', 'cell']);
  assert.ok(head.includes('ste_p2p_stage2 [m]') && head.includes('kv_stage1 [-]') && head.includes('intermediate_shaft_net_axial [N]') && head.includes('error_kind'));
  assert.equal(rows.length, 1 + 6);
  const col = (k) => head.indexOf(k);
  rows.slice(1).forEach((r, i) => {
    assert.equal(Number(r[col('ste_p2p_stage1 [m]')]), data.cells[i].ste_p2p_m[0]);
    assert.equal(Number(r[col('rms_mesh_force_n_stage2 [N]')]), data.cells[i].measures.rms_mesh_force_n[1]);
    assert.equal(r[col('violates')], below(data.cells[i]).join(' '));
  });

  // A click on a cell still loads its design.
  await page.click('#map-table td[data-cell="4"]');
  await page.waitForFunction(() => document.querySelector('#map-study').dataset.loaded === '4');
  assert.equal(Number(await page.inputValue('[data-path="stages[0].face_width_m"]')), 35);
  await noNaNShown(page);
  assert.deepEqual(problems, []);
  await context.close();
});
