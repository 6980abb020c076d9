// The wasm design-map exports the page uses (src/wasm.rs, the mapmore block) against the native CLI:
// map_plan gives `geardyn map`'s axis values and typed errors (overlapping or unknown axes, a NaN,
// an inverted range, > 10,000 cells) before any work; map_axes every axis with its unit and a default
// range the plan accepts; map_ste_p2p the `ste_p2p_m` of `geardyn map --measure ste_p2p --json`
// (≤ 1e-12 relative: wasm and native libm differ in the last bits).
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, writeFile, mkdtemp } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.join(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const cli = path.join(root, 'target', 'release', 'geardyn');
let wasm;

before(async () => {
  execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'geardyn'], { cwd: root, stdio: 'inherit' });
  wasm = await import(path.join(root, 'pkg', 'geardyn.js'));
  await wasm.default({ module_or_path: await readFile(path.join(root, 'pkg', 'geardyn_bg.wasm')) });
});

const thrown = (f) => {
  try {
    f();
  } catch (e) {
    return e;
  }
  assert.fail('expected a typed error');
};

test('map_plan: the CLI axis values; overlapping, unknown, NaN, inverted and too large maps are typed errors', () => {
  const plan = wasm.map_plan('tip_relief_stage1_um', 0, 20, 5, 'input_torque_nm', 50, 150, 50);
  assert.deepEqual(plan, { x: { parameter: 'tip_relief_stage1_um', values: [0, 5, 10, 15, 20] }, y: { parameter: 'input_torque_nm', values: [50, 100, 150] } });
  // the CLI's values: start + i · step, no rounding (0.1 · 3 = 0.30000000000000004)
  assert.deepEqual(wasm.map_plan('pinion_profile_shift_stage1', 0, 0.3, 0.1, 'beta_deg', 9, 9, 1).x.values, [0, 0.1, 0.2, 0.1 * 3]);
  let e = thrown(() => wasm.map_plan('beta_stage1_deg', 9, 24, 3, 'beta_deg', 9, 24, 3));
  assert.equal(e.kind, 'InvalidAxis');
  assert.equal(e.parameter, '--y');
  assert.match(e.message, /'beta_deg' sets the same value as --x 'beta_stage1_deg'/);
  e = thrown(() => wasm.map_plan('face_width_stage1_mm', 20, 40, 10, 'face_width_stage1_mm', 20, 40, 10));
  assert.equal(e.kind, 'InvalidAxis');
  e = thrown(() => wasm.map_plan('nope', 1, 2, 1, 'beta_deg', 9, 24, 3));
  assert.deepEqual([e.kind, e.parameter], ['InvalidAxis', '--x']);
  e = thrown(() => wasm.map_plan('beta_deg', 9, 24, NaN, 'input_speed_rpm', 1000, 2000, 500));
  assert.deepEqual([e.kind, e.parameter], ['NotFinite', '--x.beta_deg.step']);
  e = thrown(() => wasm.map_plan('beta_deg', 9, 24, 3, 'input_speed_rpm', 2000, 1000, 500));
  assert.equal(e.parameter, '--y.input_speed_rpm.end');
  e = thrown(() => wasm.map_plan('beta_stage1_deg', 0, 100, 1, 'beta_stage2_deg', 0, 99, 1));
  assert.deepEqual([e.kind, e.parameter, e.value], ['InvalidParameter', '--y', 10100]);
});

test('map_axes: every axis of the core with its unit and a default range map_plan accepts', () => {
  const base = wasm.preset('ev-reducer');
  const axes = wasm.map_axes(base);
  assert.equal(axes.length, 13);
  const by = Object.fromEntries(axes.map((a) => [a.parameter, a]));
  assert.deepEqual(by.face_width_stage2_mm, { parameter: 'face_width_stage2_mm', unit: 'mm', value: 30, start: 18, end: 42, step: 6 });
  assert.equal(by.tip_relief_stage2_um.unit, 'µm');
  assert.equal(by.input_torque_nm.unit, 'N·m');
  assert.equal(by.pinion_profile_shift_stage1.unit, '');
  for (const a of axes) {
    const other = a.parameter.startsWith('beta') ? 'input_speed_rpm' : 'beta_deg';
    const p = wasm.map_plan(a.parameter, a.start, a.end, a.step, other, 1000, 1000, 1);
    assert.ok(p.x.values.length >= 4 && p.x.values.length <= 8, `${a.parameter}: ${p.x.values}`);
  }
});

test('map_ste_p2p equals geardyn map --measure ste_p2p --json', async () => {
  const base = wasm.preset('ev-reducer');
  const dir = await mkdtemp(path.join(tmpdir(), 'geardyn-map-'));
  const cfg = path.join(dir, 'p.json');
  await writeFile(cfg, JSON.stringify(base));
  const out = JSON.parse(execFileSync(cli, ['map', '--config', cfg, '--x', 'tip_relief_stage1_um=0:20:20', '--y', 'tip_relief_length_stage1_mm=1:1:1', '--measure', 'ste_p2p', '--json'], { cwd: root, encoding: 'utf8', maxBuffer: 64 << 20 }));
  assert.equal(out.cells.length, 2);
  for (const c of out.cells) {
    const p = wasm.sweep_point_params(wasm.sweep_point_params(base, 'tip_relief_stage1_um', c.x), 'tip_relief_length_stage1_mm', c.y);
    const ste = wasm.map_ste_p2p(p);
    for (let s = 0; s < 2; s++) {
      const r = Math.abs(ste[s] - c.ste_p2p_m[s]) / Math.abs(c.ste_p2p_m[s]);
      assert.ok(r <= 1e-12, `C_a = ${c.x} µm stage ${s + 1}: wasm ${ste[s]} vs CLI ${c.ste_p2p_m[s]}`);
    }
  }
  // 20 µm of tip relief on stage 1 changes its STE, not stage 2's
  assert.notEqual(out.cells[0].ste_p2p_m[0], out.cells[1].ste_p2p_m[0]);
  assert.equal(out.cells[0].ste_p2p_m[1], out.cells[1].ste_p2p_m[1]);
  // an invalid design throws its typed error
  const bad = wasm.sweep_point_params(base, 'face_width_stage1_mm', 35);
  bad.stages[0].face_width_m = -1;
  assert.equal(thrown(() => wasm.map_ste_p2p(bad)).parameter, 'stages[0].face_width_m');
});
