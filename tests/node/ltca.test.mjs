// wasm `ltca(params, request)` against the native CLI (`geardyn ltca --json`, release build): the same
// report, number for number. Both print/return f64s that round-trip (serde_json's shortest form on
// the CLI side, serde-wasm-bindgen's numbers on the wasm side), so the comparison is bitwise unless
// the two builds' libm differ — and they do: wasm32 uses Rust's libm port, native the system's, so
// about half the numbers differ in the last bits (measured: largest relative difference 7e-15 on
// the default preset, 2e-14 in a relief study). The test prints the count of bitwise-equal numbers
// and asserts a relative difference ≤ 1e-12 on every number.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { loadWasm, buildCli, cliJson, compare } from './common.mjs';

let wasm;

before(async () => {
  buildCli();
  wasm = await loadWasm();
});

const runCli = (args) => cliJson(['ltca', '--json', ...args]);

function assertSame(native, js, label) {
  const c = compare(native, js);
  console.log(`${label}: ${c.leaves} numbers, ${c.bitwise} bitwise equal, largest relative difference ${c.maxRel.toExponential(2)}${c.at ? ` (${c.at})` : ''}`);
  assert.ok(c.leaves > 20, 'the reports hold numbers');
  assert.ok(c.maxRel <= 1e-12, `${label}: ${c.at}`);
  return c;
}

test('ltca of the default preset: the same report as the CLI, with curves and a Harris map', () => {
  const native = runCli(['--curve', '--torques', '20:200:20']);
  const js = wasm.ltca(wasm.preset('ev-reducer'), { curves: true, torques_nm: Array.from({ length: 10 }, (_, i) => 20 * (i + 1)) });
  assertSame(native, js, 'default preset');
  // Real values: stage 1 STE p2p 0.2168 µm at 100 N·m (the CLI table), 10 Harris points per stage.
  assert.ok(Math.abs(js.stages[0].ste_p2p_m - 0.2168e-6) < 0.00005e-6, String(js.stages[0].ste_p2p_m));
  assert.equal(js.stages[0].harris.length, 10);
  assert.equal(js.stages[0].curves.load_map.line_load_n_per_m.length, js.stages[0].points_per_line);
});

test('ltca with a tip relief and a relief study: the same report as the CLI', async () => {
  const p = wasm.preset('ev-reducer');
  for (const g of [p.stages[0].pinion, p.stages[0].wheel]) {
    g.flank = { tip_relief_m: 16e-6, tip_relief_length_m: 3e-3, tip_relief_shape: 'linear' };
  }
  const dir = await mkdtemp(path.join(tmpdir(), 'geardyn-ltca-'));
  const cfg = path.join(dir, 'relief.json');
  await writeFile(cfg, JSON.stringify(p));
  const native = runCli(['--config', cfg, '--relief-amounts-um', '0:20:5', '--relief-lengths-mm', '1:3:1']);
  const js = wasm.ltca(p, {
    relief_study: { amounts_m: [0, 5, 10, 15, 20].map((v) => v * 1e-6), lengths_m: [1, 2, 3].map((v) => v * 1e-3) },
  });
  assertSame(native, js, 'tip relief 16 µm × 3 mm + relief study');
  // The relief cuts stage 1's STE p2p (0.2168 µm unmodified) by more than half at the design load.
  assert.ok(js.stages[0].ste_p2p_m < 0.1e-6, String(js.stages[0].ste_p2p_m));
  assert.equal(js.stages[0].relief_study.ste_p2p_m.length, 5);
});

test('ltca throws typed errors: bad request field, bad flank', () => {
  const p = wasm.preset('ev-reducer');
  assert.throws(() => wasm.ltca(p, { options: { positions: 2 } }), (e) => e.kind === 'InvalidParameter' && e.parameter === 'ltca.positions');
  assert.throws(() => wasm.ltca(p, { bogus: 1 }), (e) => e.kind === 'Parse');
  const neg = structuredClone(p);
  neg.stages[0].pinion.flank = { tip_relief_m: -1e-6, tip_relief_length_m: 1e-3 };
  assert.throws(() => wasm.ltca(neg, {}), (e) => e.kind === 'InvalidParameter' && /tip_relief_m/.test(e.parameter));
});
