// The Contact tab (loaded tooth contact): the page's numbers are the core's — the cards print the
// same digits as `geardyn ltca` (release CLI) and hold the same SI values (to 1e-12 relative: the
// wasm and native libm differ in the last bits) on the default preset and with a tip relief; the STE
// curve, the Harris map (design load marked), the contact-pattern heat map (hover gives the cell)
// and the relief study (optimum marked) are drawn; the CSV holds the numbers; an edit marks the
// results stale and refuses the export; a bad flank is a typed message, never a NaN.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { launch, openPage, waitForResults, noNaNShown, downloadOf, chartFrame, RESULTS, ROOT } from './helpers.mjs';

let env;
const CLI = join(ROOT, 'target', 'release', 'geardyn');
before(async () => {
  // A no-op when the release CLI is up to date.
  execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'geardyn'], { cwd: ROOT, stdio: 'inherit' });
  env = await launch();
});
after(async () => { await env?.close(); });

const cli = (args) => execFileSync(CLI, ['ltca', ...args], { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20 });
const rel = (a, b) => Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);

/** The CLI table's stage rows: {p2p, mean, h: [1×,2×,3×], k, w, ph, khb} as printed (strings). */
function cliTable(text) {
  return text.split('\n').filter((l) => /^stage \d/.test(l)).map((l) => {
    const f = l.trim().split(/\s+/);
    const h = f[5].split('/');
    return { p2p: f[3], mean: f[4], h, k: f[6], w: f[7], ph: f[8], khb: f[9] };
  });
}

const ready = (page) => page.waitForFunction(() => ['done', 'error'].includes(document.querySelector('#tab-contact').dataset.state), null, { timeout: 60_000 });
const card = (page, s, key) => page.$eval(`#ltca-cards dd[data-stage="${s}"][data-key="${key}"]`, (e) => ({ text: e.textContent, value: Number(e.dataset.value) }));

async function checkCards(page, table, json) {
  for (const s of [0, 1]) {
    const row = table[s];
    const st = json.stages[s];
    const pairs = [['ste_p2p_m', row.p2p], ['ste_mean_m', row.mean], ['ste_harmonics_m.0', row.h[0]], ['ste_harmonics_m.1', row.h[1]], ['ste_harmonics_m.2', row.h[2]],
      ['k_loaded_mean_n_per_m', row.k], ['max_line_load_n_per_m', row.w], ['max_hertz_pressure_pa', row.ph], ['face_load_factor', row.khb]];
    for (const [key, printed] of pairs) {
      const c = await card(page, s, key);
      assert.equal(c.text, printed, `stage ${s + 1} ${key}: page ${c.text}, CLI ${printed}`);
      const si = key.split('.').reduce((o, k) => o[k], st);
      assert.ok(rel(c.value, si) <= 1e-12, `stage ${s + 1} ${key}: ${c.value} vs ${si}`);
    }
  }
}

test('Contact tab on the default preset: the CLI numbers, four charts, hover, CSV, relief study, stale', async () => {
  const { page, context, problems } = await openPage(env, { width: 1366, height: 900 }, '?testhooks');
  await waitForResults(page);
  await page.click('#tabbtn-contact');
  await ready(page);
  assert.equal(await page.$eval('#tab-contact', (e) => e.dataset.state), 'done', await page.$eval('#ltca-error', (e) => e.textContent));
  const table = cliTable(cli([]));
  const json = JSON.parse(cli(['--json']));
  assert.equal(table.length, 2);
  assert.equal(table[0].p2p, '0.2168'); // the default preset's stage-1 STE p2p [µm] at 100 N·m
  await checkCards(page, table, json);

  // STE over one mesh period per stage; Harris map with 20 loads and the design load marked.
  const ste = await chartFrame(page, '#plot-ltca-ste');
  assert.deepEqual(ste.series.map((s) => s.points), [257, 257]);
  assert.match(ste.series[0].name, /p2p 0\.2168 µm/);
  const harris = await chartFrame(page, '#plot-ltca-harris');
  assert.deepEqual(harris.series.map((s) => s.points), [20, 20]);
  assert.ok(harris.markers.some((m) => m.kind === 'design' && m.index === 9), JSON.stringify(harris.markers));
  assert.ok(harris.labels.some((l) => l.text === 'design load'));
  // Harris at the design torque (100 N·m = 1.0 ×) equals the analysis itself.
  const h = await page.evaluate(() => document.querySelector('#plot-ltca-harris').chartView.data.stages.map((s) => [s.harris[9].torque_nm, s.harris[9].ste_p2p_m, s.ste_p2p_m]));
  for (const [t, a, b] of h) {
    assert.equal(t, 100);
    assert.ok(rel(a, b) < 1e-12, `${a} vs ${b}`);
  }

  // Contact pattern: 100 face strips × 64 roll bins, the colour bar in N/mm, hatched where never in contact.
  const pat = await chartFrame(page, '#plot-ltca-pattern');
  assert.equal(pat.heatmap.nx, 100);
  assert.equal(pat.heatmap.ny, 64);
  assert.equal(pat.heatmap.value_unit, 'N/mm');
  assert.equal(pat.heatmap.cells_drawn + pat.heatmap.cells_missing, 6400);
  assert.ok(pat.heatmap.cells_drawn > 3000, JSON.stringify(pat.heatmap));
  const wmax = json.stages[0].max_line_load_n_per_m / 1e3;
  assert.ok(pat.heatmap.value_range[1] <= wmax * (1 + 1e-12) && pat.heatmap.value_range[1] > 0.8 * wmax, `${pat.heatmap.value_range} vs w_max ${wmax}`);
  // Hover in the middle of the plot: the readout names the cell's face and roll position and its load.
  const box = await page.$eval('#plot-ltca-pattern canvas', (c) => { c.scrollIntoView({ block: 'center' }); const r = c.getBoundingClientRect(); return { x: r.left, y: r.top }; });
  const mx = (pat.plot.left_px + pat.plot.right_px) / 2;
  const my = (pat.plot.top_px + pat.plot.bottom_px) / 2;
  await page.mouse.move(box.x + mx, box.y + my);
  const ro = await page.$eval('#plot-ltca-pattern .chart-readout', (e) => ({ hidden: e.hidden, text: e.textContent, x: Number(e.dataset.x), y: Number(e.dataset.y), value: e.dataset.value }));
  assert.ok(!ro.hidden, 'readout shown');
  assert.match(ro.text, /face width position b = .* mm, path of contact from A = .* mm/);
  assert.match(ro.text, /line load w: (\d|no value)/);
  // The cell under the middle of the plot: the middle of the face and of the path (mm).
  const map = await page.evaluate(() => document.querySelector('#plot-ltca-pattern').chartView.data.stages[0].curves.load_map);
  const mid = (a) => (a[0] + a[a.length - 1]) / 2 * 1e3;
  const step = (a) => (a[1] - a[0]) * 1e3;
  assert.ok(Math.abs(ro.x - mid(map.face_m)) <= step(map.face_m), `${ro.x} vs ${mid(map.face_m)}`);
  assert.ok(Math.abs(ro.y - mid(map.roll_m)) <= step(map.roll_m), `${ro.y} vs ${mid(map.roll_m)}`);
  const ix = map.face_m.findIndex((f) => Math.abs(f * 1e3 - ro.x) < 1e-9);
  const iy = map.roll_m.findIndex((u) => Math.abs(u * 1e3 - ro.y) < 1e-9);
  const w = map.line_load_n_per_m[ix][iy];
  assert.equal(ro.value, w > 0 ? String(w * 1e-3) : '');
  await page.mouse.move(0, 0);
  await page.screenshot({ path: join(RESULTS, 'contact-default.png'), fullPage: true });

  // CSV of the per-stage numbers: SI, full precision.
  const csv = await downloadOf(page, '#ltca-cards ~ .exports button[data-csv="stages"]');
  assert.match(csv.name, /^geardyn-ltca-stages-.*\.csv$/);
  const line = csv.text.split('\n').find((l) => l.startsWith('ste_p2p_m,'));
  assert.equal(Number(line.split(',')[2]), await card(page, 0, 'ste_p2p_m').then((c) => c.value));
  const svg = await downloadOf(page, '#fig-ltca-pattern button[data-export="svg"]');
  assert.match(svg.text, /<rect/);
  assert.match(svg.text, /line load w \[N\/mm\]/);

  // Relief study (a small grid): the optimum equals the CLI's; marked on the heat map.
  await page.fill('#ltca-relief-amounts', '0:20:4');
  await page.fill('#ltca-relief-lengths', '1:3:1');
  await page.click('#ltca-relief-run');
  await page.waitForFunction(() => ['done', 'error'].includes(document.querySelector('#ltca-relief').dataset.state), null, { timeout: 60_000 });
  const relief = JSON.parse(cli(['--json', '--relief-amounts-um', '0:20:4', '--relief-lengths-mm', '1:3:1']));
  const best = await page.$$eval('#ltca-relief-best li', (ls) => ls.map((l) => Number(l.dataset.best)));
  assert.equal(best.length, 2);
  best.forEach((b, s) => assert.ok(rel(b, relief.stages[s].relief_study.best_ste_p2p_m) < 1e-12, `${b} vs ${relief.stages[s].relief_study.best_ste_p2p_m}`));
  const rf = await chartFrame(page, '#plot-ltca-relief');
  assert.equal(rf.heatmap.nx * rf.heatmap.ny, 18);
  assert.ok(rf.labels.some((l) => l.kind === 'optimum' && l.text === 'optimum ★'));
  await page.$eval('#ltca-relief', (e) => e.scrollIntoView());
  await page.screenshot({ path: join(RESULTS, 'contact-relief.png'), fullPage: true });
  await noNaNShown(page);

  // An edit marks both results stale and refuses the export.
  await page.fill('[data-path="stages[0].face_width_m"]', '41');
  await page.waitForFunction(() => document.querySelector('#tab-contact').dataset.stale === 'true');
  assert.equal(await page.$eval('#ltca-stale', (e) => e.hidden), false);
  assert.equal(await page.$eval('#ltca-relief', (e) => e.dataset.stale), 'true');
  await page.click('button[data-csv="stages"]');
  assert.match(await page.$eval('#ltca-export-msg', (e) => e.textContent), /inputs changed/);
  // Studies points to the relief study, which lives here.
  await page.click('#tabbtn-studies');
  await page.click('#studies-relief-link');
  assert.equal(await page.$eval('#tabbtn-contact', (e) => e.getAttribute('aria-selected')), 'true');
  assert.equal(await page.$eval('#tab-contact', (e) => e.hidden), false);
  assert.deepEqual(problems, []);
  await context.close();
});

test('Contact tab with a tip relief: the CLI numbers with --config; a bad flank is a typed message', async () => {
  const { page, context, problems } = await openPage(env, { width: 1366, height: 900 }, '?testhooks#contact');
  await waitForResults(page);
  await ready(page);
  // The same parameter set for the page (test hook: no Flank form yet) and the CLI (--config).
  const params = await page.evaluate(() => {
    const p = window.__geardynTest.params();
    for (const g of [p.stages[0].pinion, p.stages[0].wheel, p.stages[1].pinion, p.stages[1].wheel]) {
      g.flank = { tip_relief_m: 12e-6, tip_relief_length_m: 2.5e-3, tip_relief_shape: 'parabolic', lead_crowning_m: 3e-6 };
    }
    window.__geardynTest.setParams(p);
    return window.__geardynTest.params();
  });
  assert.equal(params.stages[0].pinion.flank.tip_relief_m, 12e-6);
  await page.waitForFunction(() => document.querySelector('#tab-contact').dataset.stale === 'true');
  await page.click('#ltca-run');
  await page.waitForFunction(() => document.querySelector('#tab-contact').dataset.stale === 'false' && document.querySelector('#tab-contact').dataset.state === 'done', null, { timeout: 60_000 });
  const dir = mkdtempSync(join(tmpdir(), 'geardyn-contact-'));
  const cfg = join(dir, 'relief.json');
  writeFileSync(cfg, JSON.stringify(params));
  const table = cliTable(cli(['--config', cfg]));
  const json = JSON.parse(cli(['--config', cfg, '--json']));
  await checkCards(page, table, json);
  // The relief changes the numbers (default preset: 0.2168 µm).
  assert.notEqual(table[0].p2p, '0.2168');
  await page.screenshot({ path: join(RESULTS, 'contact-tip-relief.png'), fullPage: true });
  await noNaNShown(page);

  // Runout on the stage-1 pinion: the STE over the hunting period lcm(17, 35) = 595 mesh periods.
  await page.evaluate(() => {
    const p = window.__geardynTest.params();
    p.stages[0].pinion.flank.runout_m = 5e-6;
    window.__geardynTest.setParams(p);
  });
  await page.click('#ltca-run');
  await page.waitForFunction(() => document.querySelector('#tab-contact').dataset.stale === 'false' && document.querySelector('#tab-contact').dataset.state === 'done', null, { timeout: 60_000 });
  const hunt = await chartFrame(page, '#plot-ltca-ste');
  assert.deepEqual(hunt.x_range, [0, 595]);
  assert.equal(hunt.x_label, 'mesh position φ [mesh periods of each stage]');
  assert.equal(hunt.series[0].points, 595 * 32 + 1);
  const note = await page.$eval('#ltca-ste-note', (e) => e.textContent);
  assert.match(note, /stage 1: 595 mesh periods \(hunting period\)/);
  // Stage 2 has no errors: its one-mesh-period STE is periodic, so it is drawn repeated over the
  // whole hunting range (not squeezed into 0…1), every copy with the period's exact extremes.
  assert.match(note, /stage 2: its one mesh period repeated/);
  assert.match(hunt.series[1].name, /one mesh period, repeated/);
  assert.deepEqual(hunt.series.map((s) => s.paint_order), [1, 0], 'the repeated band painted under the hunting-period curve');
  const rep = await page.$eval('#plot-ltca-ste', (c) => {
    const v = c.chartView;
    const st = v.data.stages[1];
    const sp = v.spec(v.data, 800, 400).series[1];
    return { x: sp.x, y: sp.y, p2p_um: st.ste_p2p_m * 1e6, periods: st.mesh_periods, one: st.curves.ste_m.map((e) => (e - st.ste_mean_m) * 1e6) };
  });
  assert.equal(rep.periods, 1);
  assert.equal(hunt.series[1].points, rep.x.length);
  assert.ok(rep.x.length > 595 * 8 && rep.x.length <= 20000 + 595, String(rep.x.length));
  assert.equal(rep.x[0], 0);
  assert.equal(rep.x.at(-1), 595);
  assert.ok(rep.x.every((x, i) => i === 0 || x > rep.x[i - 1]), 'x increasing');
  const [lo, hi] = [Math.min(...rep.one), Math.max(...rep.one)];
  assert.ok(rel(hi - lo, rep.p2p_um) < 1e-9, `one period p2p ${hi - lo} vs ${rep.p2p_um} µm`);
  for (const k of [0, 1, 297, 594]) {
    const ys = rep.y.filter((_, i) => rep.x[i] >= k && rep.x[i] < k + 1);
    assert.equal(Math.min(...ys), lo, `mesh period ${k}: min`);
    assert.equal(Math.max(...ys), hi, `mesh period ${k}: max`);
  }
  await page.$eval('#fig-ltca-ste', (e) => e.scrollIntoView());
  await page.screenshot({ path: join(RESULTS, 'contact-runout.png') });

  // A relief longer than the path of contact: the core's typed error, at its field, no NaN.
  await page.evaluate(() => {
    const p = window.__geardynTest.params();
    p.stages[0].pinion.flank.tip_relief_length_m = 0.5;
    window.__geardynTest.setParams(p);
  });
  await page.click('#ltca-run');
  await page.waitForFunction(() => document.querySelector('#tab-contact').dataset.state === 'error', null, { timeout: 60_000 });
  const msg = await page.$eval('#ltca-error', (e) => e.textContent);
  assert.match(msg, /stages\[0\]\.pinion\.flank\.tip_relief_length_m/);
  assert.doesNotMatch(msg, /NaN|undefined/);
  await noNaNShown(page);
  assert.deepEqual(problems.filter((p) => !/tip_relief_length_m/.test(p)), []);
  await context.close();
});
