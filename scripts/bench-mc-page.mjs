// Tolerance Monte Carlo speed in headless Chromium (informational, not a test): the Studies panel
// (www/views/studies/montecarlo.js) run as a user runs it — preset ev-reducer, class 6, seed 1,
// default 200 samples — on the page's worker pool with N workers (default 2), then with 1 for the
// speed-up; the clock is the panel's own (click → last sample summarised, performance measure
// 'geardyn:montecarlo'), after a 2-sample warm-up that loads the workers' wasm. Checks the two runs
// show the same summary (every table value, SI, as text) and prints wall time, s/sample, the
// speed-up and the load average (the machine may be shared: say so with the numbers).
//   node scripts/bench-mc-page.mjs [workers=2] [samples=200] [serial=1 (0: skip the 1-worker run)]
import { resolve } from 'node:path';
import { loadavg, availableParallelism } from 'node:os';
import { startServer } from './static-server.mjs';

const workers = Number(process.argv[2] ?? 2);
const samples = Number(process.argv[3] ?? 200);
const serial = (process.argv[4] ?? '1') !== '0';
const { chromium } = await import(resolve('node_modules/playwright-core/index.mjs'));
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update'],
});
const server = await startServer({ root: resolve('.'), port: 0, base: '/geardyn/', quiet: true });
const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
const page = await context.newPage();
page.on('pageerror', (e) => console.error(`pageerror: ${e.message}`));
await page.goto(`${server.url}#studies`, { waitUntil: 'load' });
await page.waitForFunction(() => performance.getEntriesByName('geardyn:interactive').length > 0, null, { timeout: 60_000 });
await page.selectOption('#mc-grade', '6');
await page.fill('#mc-seed', '1');
const load = () => loadavg().map((l) => l.toFixed(2)).join(' ');

/** One panel run: {ms, values (the table's SI values), text (the progress line)}. */
async function run(size, n) {
  await page.fill('#pool-size', String(size));
  await page.fill('#mc-samples', String(n));
  await page.evaluate(() => performance.clearMeasures('geardyn:montecarlo'));
  await page.click('#mc-run');
  await page.waitForFunction(() => ['done', 'cancelled'].includes(document.querySelector('#mc-study').dataset.state) && document.querySelector('#mc-run').disabled === false, null, { timeout: 1_800_000 });
  return page.evaluate(() => ({
    ms: performance.getEntriesByName('geardyn:montecarlo').at(-1).duration,
    values: [...document.querySelectorAll('#mc-table td[data-key]')].map((td) => `${td.closest('tr').dataset.stage}/${td.closest('tr').dataset.measure}/${td.dataset.key}=${td.dataset.value}`).join('\n'),
    text: document.querySelector('#mc-progress .ptext').textContent,
    counts: document.querySelector('#mc-counts').textContent,
    hc: navigator.hardwareConcurrency,
  }));
}

async function timed(size) {
  await run(size, 2); // warm-up: the pool at this size, every worker's wasm loaded
  const before = load();
  const r = await run(size, samples);
  const s = r.ms / 1000;
  console.log(`  ${size} worker${size === 1 ? ' ' : 's'}: ${s.toFixed(2)} s wall, ${(s / samples).toFixed(3)} s/sample (${((s * size) / samples).toFixed(3)} worker-s/sample) · load average before ${before}, after ${load()} · ${r.counts}`);
  return { s, values: r.values, hc: r.hc };
}

console.log(`Monte Carlo on the page: ev-reducer, class 6, seed 1, ${samples} samples; headless Chromium ${browser.version()}, ${availableParallelism()} logical CPUs`);
const a = await timed(workers);
if (serial && workers !== 1) {
  const b = await timed(1);
  if (a.values !== b.values) throw new Error(`the ${workers}-worker summary differs from the 1-worker one`);
  console.log(`  speed-up ${workers} workers vs 1: ${(b.s / a.s).toFixed(2)}× (summary identical: every table value equal)`);
}
console.log(`  target (issue 12): 200 samples < 20 s on 2 cores → ${a.s < 20 ? 'met' : 'not met'} at this load (${a.s.toFixed(1)} s)`);
await context.close();
await browser.close();
await server.close();
