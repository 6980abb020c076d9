// Page timings in headless Chromium (informational, not a test): first load → interactive (the page's
// `geardyn:interactive` mark: tables and every chart of the stiffness tab drawn, from navigation start)
// and a default dynamics run, click → cards and plots (the `geardyn:dynamics-run` measure) and click →
// the frame that shows the cards (`geardyn:dynamics-cards`; the page's share = that minus the worker's
// time), each in a fresh browser context; prints every run and the median. With several roots (e.g. an export of
// main and this tree) the runs alternate between them, so a busy machine slows both alike.
//   node scripts/bench-page.mjs [runs=5] [root=.] [root2 …]
import { resolve } from 'node:path';
import { startServer } from './static-server.mjs';

const runs = Number(process.argv[2] ?? 5);
const roots = (process.argv.length > 3 ? process.argv.slice(3) : ['.']).map((r) => resolve(r));
const { chromium } = await import(resolve('node_modules/playwright-core/index.mjs'));
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update'],
});
const servers = await Promise.all(roots.map((root) => startServer({ root, port: 0, base: '/geardyn/', quiet: true })));
const load = roots.map(() => []);
const dcl = roots.map(() => []);
const click = roots.map(() => []);
const cards = roots.map(() => []);
const pageShare = roots.map(() => []);
for (let i = 0; i < runs; i++) {
  for (const [k, server] of servers.entries()) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await context.newPage();
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => performance.getEntriesByName('geardyn:interactive').length > 0, null, { timeout: 30_000 });
    load[k].push(await page.evaluate(() => performance.getEntriesByName('geardyn:interactive')[0].startTime));
    // DOMContentLoaded waits for the module script and its static imports: the module graph's cost.
    dcl[k].push(await page.evaluate(() => performance.getEntriesByType('navigation')[0].domContentLoadedEventEnd));
    await page.click('#tabbtn-dynamics');
    await page.click('#dyn-run');
    await page.waitForFunction(() => performance.getEntriesByName('geardyn:dynamics-run', 'measure').length > 0, null, { timeout: 60_000 });
    const m = await page.evaluate(() => {
      const run = performance.getEntriesByName('geardyn:dynamics-run', 'measure')[0];
      const c = performance.getEntriesByName('geardyn:dynamics-cards', 'measure')[0];
      return { run: run.duration, cards: c?.duration ?? null, worker: run.detail?.worker_ms ?? null };
    });
    click[k].push(m.run);
    if (m.cards !== null) cards[k].push(m.cards);
    if (m.cards !== null && m.worker !== null) pageShare[k].push(m.cards - m.worker);
    await context.close();
  }
}
const fmt = (xs) => `${xs.map((x) => x.toFixed(0)).join(', ')} ms; median ${median(xs).toFixed(0)} ms`;
roots.forEach((root, k) => {
  console.log(`root ${root}`);
  console.log(`  first load → interactive (${runs} fresh contexts): ${fmt(load[k])}`);
  console.log(`  DOMContentLoaded (module graph loaded and run): ${fmt(dcl[k])}`);
  console.log(`  dynamics click → cards and plots (${runs} runs): ${fmt(click[k])}`);
  if (cards[k].length) {
    console.log(`  dynamics click → frame with the cards: ${fmt(cards[k])}`);
    console.log(`  of that, the page (cards frame − worker time): ${fmt(pageShare[k])}`);
  }
});
await browser.close();
await Promise.all(servers.map((s) => s.close()));
