// Share links, presets and the validation tab: a link restores the exact state; hostile links
// (garbage, wrong version, huge, script in strings and numbers, NaN/1e999/negative values) leave the
// page usable with a clear message, never run script, throw nothing uncaught.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { deflateRawSync, inflateRawSync } from 'node:zlib';
import { join } from 'node:path';
import { launch, openPage, waitForResults, RESULTS } from './helpers.mjs';
import { FLANK_DEFAULT } from '../../www/fields.js';

let env;
before(async () => { env = await launch(); });
after(async () => { await env?.close(); });

const BETA1 = '[data-path="stages[0].beta_rad"]';
const BETA2 = '[data-path="stages[1].beta_rad"]';
const B1 = '[data-path="stages[0].face_width_m"]';
const link = (obj, { version = '1' } = {}) => `#s=${version}.${deflateRawSync(Buffer.from(JSON.stringify(obj))).toString('base64url')}`;

/** Open `hash` with window.alert/confirm/prompt hooked (calls recorded in window.__alerts). */
async function openHooked(hash) {
  const context = await env.browser.newContext({ viewport: { width: 1366, height: 900 } });
  await context.addInitScript(() => {
    window.__alerts = [];
    for (const f of ['alert', 'confirm', 'prompt']) window[f] = (...a) => { window.__alerts.push([f, ...a]); };
  });
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console.error: ${m.text()}`); });
  page.on('dialog', (d) => { problems.push(`dialog: ${d.message()}`); d.dismiss().catch(() => {}); });
  await page.goto(env.server.url + hash, { waitUntil: 'load' });
  return { page, context, problems };
}

/** The stiffness tab answered (valid or invalid) and is idle. */
const settled = (page) => page.waitForFunction(() => ['ok', 'invalid'].includes(document.querySelector('#status').dataset.state), null, { timeout: 30_000 });

test('share link: copy → open restores parameters, tab and chart options exactly', async () => {
  const { page, context, problems } = await openPage(env, { width: 1366, height: 900 });
  await waitForResults(page);
  await page.uncheck('#same-beta');
  await page.fill(BETA1, '21.5');
  await page.fill(BETA2, '12');
  await page.fill(B1, '41');
  await page.fill('[data-path="stages[1].pinion.z"]', '19');
  await page.check('#k-from-zero');
  await page.selectOption('#compliance-mode', 'each');
  await page.selectOption('#time-periods', '8');
  // Issue 9's inputs and chart options travel too: a helix hand, an inertia, a spectrum range, dB.
  await page.selectOption('[data-path="stages[1].pinion_hand"]', 'left');
  await page.click('#dynamics-options > summary');
  await page.fill('[data-path="dynamics.motor_inertia_kg_m2"]', '25');
  await page.selectOption('#f-dynamics-spectrum_max_frequency_hz-mode', 'max');
  await page.fill('[data-path="dynamics.spectrum_max_frequency_hz"]', '5');
  // (The dynamics charts are hidden until a run: set their options as the link would.)
  await page.$eval('#dyn-accel-db', (e) => { e.checked = true; e.dispatchEvent(new Event('change')); });
  await page.$eval('#dyn-accel-gear-b', (e) => { e.value = '0'; e.dispatchEvent(new Event('change')); });
  await page.waitForFunction(() => document.querySelector('#status').dataset.state === 'ok');
  const kmean = await page.$eval('#tvms-table td[data-stage="1"][data-key="k_mean_n_per_m"]', (e) => e.dataset.value);
  await page.click('#tabbtn-dynamics');
  await page.click('#copy-link');
  await page.waitForSelector('#share-box:not([hidden])');
  const url = await page.inputValue('#share-url');
  assert.match(url, /#s=1\.[A-Za-z0-9_-]+$/, url);
  assert.ok(url.length < 2000, `link length ${url.length}`);
  assert.equal(await page.evaluate(() => location.href), url, 'the address bar shows the link too');

  const p2 = await context.newPage();
  await p2.goto(url);
  await waitForResults(p2);
  assert.equal(await p2.inputValue(BETA1), '21.5');
  assert.equal(await p2.inputValue(BETA2), '12');
  assert.equal(await p2.isChecked('#same-beta'), false);
  assert.equal(await p2.inputValue(B1), '41');
  assert.equal(await p2.inputValue('[data-path="stages[1].pinion.z"]'), '19');
  assert.equal(await p2.isChecked('#k-from-zero'), true);
  assert.equal(await p2.inputValue('#compliance-mode'), 'each');
  assert.equal(await p2.inputValue('#time-periods'), '8');
  assert.equal(await p2.getAttribute('#tabbtn-dynamics', 'aria-selected'), 'true');
  assert.equal(await p2.inputValue('[data-path="stages[1].pinion_hand"]'), 'left');
  assert.equal(await p2.textContent('[data-hand-note="1"]'), 'wheel: right');
  assert.equal(await p2.inputValue('[data-path="dynamics.motor_inertia_kg_m2"]'), '25');
  assert.equal(await p2.inputValue('#f-dynamics-spectrum_max_frequency_hz-mode'), 'max');
  assert.equal(await p2.inputValue('[data-path="dynamics.spectrum_max_frequency_hz"]'), '5');
  assert.equal(await p2.isChecked('#dyn-accel-db'), true);
  assert.equal(await p2.inputValue('#dyn-accel-gear-b'), '0');
  assert.equal(await p2.$eval('#tvms-table td[data-stage="1"][data-key="k_mean_n_per_m"]', (e) => e.dataset.value), kmean, 'same result');
  assert.equal(await p2.isVisible('#link-msg'), false, 'no message for a good link');
  // The very same SI parameter set: copy the link again from the opened page and compare payloads.
  await p2.click('#copy-link');
  await p2.waitForSelector('#share-box:not([hidden])');
  const payload = (u) => JSON.parse(inflateRawSync(Buffer.from(u.split('#s=1.')[1], 'base64url')).toString('utf8'));
  const [s1, s2] = [payload(url), payload(await p2.inputValue('#share-url'))];
  assert.deepEqual(s2.p, s1.p);
  assert.equal(s1.p.stages[0].face_width_m, 0.041);
  assert.equal(s1.p.stages[1].pinion_hand, 'left');
  assert.equal(s1.p.dynamics.spectrum_max_frequency_hz, 5000);
  assert.ok(Math.abs(s1.p.dynamics.motor_inertia_kg_m2 - 25e-4) < 1e-15);
  assert.equal(s2.t, 'dynamics');
  assert.deepEqual(problems, []);
  await context.close();
});

test('presets: the selector lists preset_names(), choosing one loads it, "Reset to preset" undoes edits', async () => {
  const { page, context, problems } = await openPage(env, { width: 1366, height: 900 });
  await waitForResults(page);
  const names = await page.evaluate(async () => {
    const m = await import(new URL('pkg/geardyn.js', location.href));
    await m.default();
    return m.preset_names();
  });
  const options = await page.$$eval('#preset option', (os) => os.map((o) => o.value));
  assert.deepEqual(options, names);
  assert.ok(names.length >= 2, `presets: ${names}`);
  const z0 = await page.inputValue('[data-path="stages[0].pinion.z"]');
  await page.selectOption('#preset', names[names.length - 1]);
  await page.waitForFunction((z) => document.querySelector('[data-path="stages[0].pinion.z"]').value !== z
    || document.querySelector('[data-path="stages[0].m_n_m"]').value !== '2.75', z0);
  await settled(page);
  await page.selectOption('#preset', 'ev-reducer');
  await page.fill(BETA1, '30');
  await page.click('#reset');
  await page.waitForFunction(() => document.querySelector('[data-path="stages[0].beta_rad"]').value === '15');
  await settled(page);
  assert.equal(await page.getAttribute('#status', 'data-state'), 'ok');
  assert.deepEqual(problems, []);
  await context.close();
});

const XSS = '<img src=x onerror=alert(1)>';
const hostile = [
  ['garbage', '#s=garbage', /no format version/],
  ['not base64url', '#s=1.%3Cscript%3Ealert(1)%3C/script%3E', /base64url/],
  ['wrong version', `${link({ p: {} }, { version: '7' })}`, /version 7.*reads version 1/],
  ['huge fragment', `#s=1.${'A'.repeat(40_000)}`, /too long/],
  ['not deflate', `#s=1.${Buffer.from('hello world, not deflated').toString('base64url')}`, /damaged/],
  ['deflate bomb', `#s=1.${deflateRawSync(Buffer.alloc(4_000_000, 32)).toString('base64url')}`, /more than 256 KB/],
  ['not JSON', `#s=1.${deflateRawSync(Buffer.from('{"p": NaN}')).toString('base64url')}`, /not JSON/],
  ['JSON array', link([1, 2, 3]), /no state object/],
  ['script in strings and numbers', link({
    p: {
      schema_version: 1,
      stages: [{ beta_rad: XSS, face_width_m: 0.035, pinion: { z: XSS } }, { beta_rad: 0.2 }],
      dynamics: { coupling: XSS },
      [XSS]: XSS,
    },
    t: XSS, o: { 'compliance-mode': XSS, 'k-from-zero': XSS }, pr: XSS,
  }), null],
  ['NaN, 1e999, negative', `#s=1.${deflateRawSync(Buffer.from('{"p":{"stages":[{"face_width_m":-0.035,"beta_rad":1e999,"m_n_m":"NaN"},{"pinion":{"z":-18}}],"operating":{"input_speed_rpm":-1500}},"t":"studies"}')).toString('base64url')}`, null],
  ['negative values only', link({ p: { stages: [{ face_width_m: -0.035 }, {}], operating: { input_torque_nm: -5 } } }), null],
  ['wrong shapes', link({ p: { stages: { a: 1 }, material: [1, 2], operating: 'x' } }), /wrong shape.*material.*operating.*stages/],
];

test('hostile share links: clear message, page stays usable, no script runs, nothing uncaught', async (t) => {
  for (const [name, hash, msg] of hostile) {
    const { page, context, problems } = await openHooked(hash);
    await settled(page);
    const state = await page.getAttribute('#status', 'data-state');
    const linkMsg = (await page.isVisible('#link-msg')) ? await page.textContent('#link-msg .text') : '';
    const fieldErrors = await page.$$eval('.field-error:not([hidden])', (es) => es.map((e) => `${e.dataset.errorFor}: ${e.textContent}`));
    const inputError = (await page.isVisible('#input-error')) ? await page.textContent('#input-error') : '';
    t.diagnostic(`${name} (${hash.length} chars): status ${state}; ${linkMsg || '(no link message)'}${fieldErrors.length ? ` | fields: ${fieldErrors.join(' | ')}` : ''}${inputError ? ` | ${inputError}` : ''}`);
    if (msg) {
      assert.match(linkMsg, msg, `${name}: message`);
      assert.equal(state, 'ok', `${name}: the preset is loaded and computed`);
      assert.equal(await page.inputValue(BETA1), '15', `${name}: preset β`);
    } else {
      assert.equal(state, 'invalid', `${name}: the bad values are reported`);
      assert.ok(fieldErrors.length + (inputError ? 1 : 0) >= 1, `${name}: errors at fields`);
    }
    // Nothing from the link became markup, no script ran.
    assert.equal(await page.evaluate(() => document.querySelectorAll('img[src="x"], img[onerror], script:not([src])').length), 0, `${name}: no injected elements`);
    assert.ok(!(await page.content()).includes('<img src=x'), `${name}: no markup from the link`);
    // Still usable: reset to the preset and edit β → a fresh, valid result.
    await page.click('#reset');
    await page.fill(BETA1, '19');
    await page.waitForFunction(() => document.querySelector('#status').dataset.state === 'ok'
      && document.querySelector('#tvms-table td[data-stage="0"][data-key="eps_beta"]').dataset.value !== '', null, { timeout: 15_000 });
    const epsB = Number(await page.$eval('#tvms-table td[data-stage="0"][data-key="eps_beta"]', (e) => e.dataset.value));
    assert.ok(Math.abs(epsB - (35 * Math.sin((19 * Math.PI) / 180)) / (Math.PI * 2.75)) < 1e-3, `${name}: ε_β after reset + edit = ${epsB}`);
    assert.deepEqual(await page.evaluate(() => window.__alerts), [], `${name}: alert never called`);
    assert.deepEqual(problems, [], `${name}: no uncaught errors`);
    await context.close();
  }
});

test('a share link’s flanks reach <geardyn-chart state=…> and the embed iframe; the core checks them', async () => {
  const flank = { tip_relief_m: 2e-5, tip_relief_length_m: 3e-3, tip_relief_shape: 'parabolic', runout_m: 4e-6, pitch_deviations_m: Array.from({ length: 17 }, (_, k) => ((k % 5) - 2) * 1e-6) };
  const good = link({ p: { stages: [{ pinion: { flank }, backlash_m: 3e-5 }, {}] }, t: 'tvms', pr: 'ev-reducer' });
  const bad = link({ p: { stages: [{ pinion: { flank: { ...flank, tip_relief_length_m: 0.5 } } }, {}] } });
  const want = { ...FLANK_DEFAULT, ...flank };
  const context = await env.browser.newContext({ viewport: { width: 900, height: 900 } });
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console.error: ${m.text()}`); });
  const host = `${env.server.url}chart-flank-test.html`; // same origin, sub-path /geardyn/
  await page.route(host, (route) => route.fulfill({
    contentType: 'text/html',
    body: `<!doctype html><html><head><script type="module" src="./www/geardyn-chart.js"></script></head><body>
      <geardyn-chart id="good" plot="tvms" state="${good.slice(1)}"></geardyn-chart>
      <geardyn-chart id="bad" plot="contact" state="${bad}"></geardyn-chart></body></html>`,
  }));
  await page.goto(host);
  await page.waitForFunction(() => ['good', 'bad'].every((id) => ['drawn', 'error'].includes(document.getElementById(id).dataset.state)), null, { timeout: 30_000 });
  const shown = await page.$eval('#good', (e) => ({ state: e.dataset.state, stages: e.params.stages.map((st) => ({ pinion: st.pinion.flank ?? null, wheel: st.wheel.flank ?? null, backlash: st.backlash_m ?? null })) }));
  assert.equal(shown.state, 'drawn');
  // The link's flank and backlash, as the page's form sends them (default flanks dropped).
  assert.deepEqual(shown.stages, [{ pinion: want, wheel: null, backlash: 3e-5 }, { pinion: null, wheel: null, backlash: null }]);
  // A flank the core rejects is its typed error in the element (before: dropped, the chart drawn).
  assert.equal(await page.$eval('#bad', (e) => e.dataset.state), 'error');
  assert.match(await page.textContent('#bad .error'), /stages\[0\]\.pinion\.flank\.tip_relief_length_m: .*out of range/);
  assert.deepEqual(problems.filter((p) => !/geardyn-chart/.test(p)), []);

  // Embed mode with the same link: the element in the figure gets the form's parameters, flanks included.
  const emb = await context.newPage();
  await emb.goto(`${env.server.url}?embed=1&plot=tvms${good}`);
  await emb.waitForFunction(() => document.querySelector('#fig-tvms geardyn-chart')?.dataset.state === 'drawn', null, { timeout: 30_000 });
  assert.deepEqual(await emb.$eval('#fig-tvms geardyn-chart', (e) => e.params.stages[0].pinion.flank), want);
  await context.close();
});

test('validation tab: the core checks grouped, every one with source, values, tolerance and verdict', async () => {
  const { page, context, problems } = await openPage(env, { width: 1366, height: 900 }, '#validation');
  await page.waitForFunction(() => document.querySelector('#tab-validation').dataset.state === 'done', null, { timeout: 30_000 });
  assert.equal(await page.getAttribute('#tabbtn-validation', 'aria-selected'), 'true');
  const { total, pass } = await page.$eval('#validation-summary', (e) => ({ total: Number(e.dataset.total), pass: Number(e.dataset.pass) }));
  assert.ok(total >= 10, `${total} checks`);
  const rows = await page.$$eval('#validation-table tbody tr:not(.section)', (trs) => trs.map((tr) => ({
    group: tr.dataset.group, pass: tr.dataset.pass, cells: tr.cells.length, verdict: tr.querySelector('.verdict').textContent,
  })));
  assert.equal(rows.length, total);
  assert.equal(rows.filter((r) => r.verdict === '✓').length, pass);
  const groups = await page.$$eval('#validation-table tr.section th', (ths) => ths.map((t) => t.textContent));
  assert.ok(groups.length >= 3 && groups.some((g) => /geometry/.test(g)), `groups: ${groups}`);
  assert.match(await page.textContent('.validation-intro'), /same.*Rust test/);
  await page.locator('#tab-validation').screenshot({ path: join(RESULTS, 'validation.png') });
  assert.deepEqual(problems, []);
  await context.close();
});
