// wasm `optimize(params, request, on_progress)`, `pareto_plan` and `pareto_point` against the native
// CLI (`geardyn optimize … --json`, release build): a DTE 1× search over β₁ × β₂ ∈ [12°, 18°]² with
// 8 iterations and a 3-point Pareto front. The search passes through the dynamic run, where wasm32's
// libm port and the system libm differ in the last bits (see montecarlo.test.mjs), so the numbers
// are compared to 1e-12 relative (the test prints the count of bitwise-equal numbers and the largest
// relative difference); the path of the search must be the same: the same evaluation count, the same
// termination, the same error kinds. The progress callback is called once per evaluation with the
// best value so far. Bad requests throw typed error objects before any work.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.join(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const cli = path.join(root, 'target', 'release', 'geardyn');
const ARGS = ['optimize', '--param', 'beta_stage1_deg=12:18', '--param', 'beta_stage2_deg=12:18', '--max-iterations', '8', '--pareto', '3', '--json'];
const request = {
  objective: 'dte_1x',
  stage_weights: [1, 1],
  bounds: [{ parameter: 'beta_stage1_deg', min: 12, max: 18 }, { parameter: 'beta_stage2_deg', min: 12, max: 18 }],
  constraints: {},
  max_iterations: 8,
  tolerance: 1e-4,
};
let wasm;
let native;

before(async () => {
  execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'geardyn'], { cwd: root, stdio: 'inherit' });
  wasm = await import(path.join(root, 'pkg', 'geardyn.js'));
  await wasm.default({ module_or_path: await readFile(path.join(root, 'pkg', 'geardyn_bg.wasm')) });
  native = JSON.parse(execFileSync(cli, ARGS, { cwd: root, encoding: 'utf8', maxBuffer: 64 << 20 }));
});

/** Every leaf of `a` and `b` by path; numbers compared by relative difference, the rest exactly. */
function compare(a, b, where = '', out = { leaves: 0, bitwise: 0, maxRel: 0, at: '' }) {
  if (typeof a === 'number' && typeof b === 'number') {
    out.leaves += 1;
    if (Object.is(a, b)) out.bitwise += 1;
    else {
      const rel = Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);
      if (rel > out.maxRel) Object.assign(out, { maxRel: rel, at: `${where}: ${a} vs ${b}` });
    }
    return out;
  }
  if (Array.isArray(a)) {
    assert.ok(Array.isArray(b) && a.length === b.length, `${where}: array lengths ${a.length} vs ${b?.length}`);
    a.forEach((v, i) => compare(v, b[i], `${where}[${i}]`, out));
    return out;
  }
  if (a && typeof a === 'object') {
    assert.deepEqual(Object.keys(b).sort(), Object.keys(a).sort(), `${where}: keys`);
    for (const k of Object.keys(a)) compare(a[k], b[k], `${where}.${k}`, out);
    return out;
  }
  assert.equal(b, a, where);
  return out;
}

test('optimize: the CLI report within 1e-12, the same evaluations; progress once per evaluation', () => {
  const p = wasm.preset('ev-reducer');
  const calls = [];
  const r = wasm.optimize(p, request, (n, best) => calls.push([n, best]));
  const { pareto, ...want } = native;
  assert.equal(r.evaluations, want.evaluations);
  assert.equal(r.iterations, want.iterations);
  assert.deepEqual(r.termination, want.termination);
  const c = compare(want, r);
  console.log(`optimize: ${c.leaves} numbers, ${c.bitwise} bitwise equal, largest relative difference ${c.maxRel.toExponential(2)}${c.at ? ` (${c.at})` : ''}`);
  assert.ok(c.maxRel <= 1e-12, c.at);
  // real values: 8 iterations from the preset's 15°/15° already cut J = 2 (the base) by > 10×
  assert.equal(r.base.value, 2);
  assert.ok(r.optimum.value < 0.2 && r.optimum.feasible, String(r.optimum.value));
  // the seed's rule on a 44 × 44 grid of the same box (after 8 iterations the search is not yet below it)
  assert.equal(r.minimum_tau_grid, 44);
  assert.ok(r.minimum_tau.feasible && r.minimum_tau.x.every((x) => x >= 12 && x <= 18));
  // progress: evaluations 1…N in order, with the running minimum of the history's values
  assert.equal(calls.length, r.evaluations);
  let best = Infinity;
  calls.forEach(([n, b], i) => {
    best = Math.min(best, r.history[i].value);
    assert.equal(n, i + 1);
    assert.equal(b, best);
  });
  // the same report without a callback
  assert.deepEqual(wasm.optimize(p, request), r);
});

test('pareto_plan + pareto_point in any order = the CLI pareto[] within 1e-12', () => {
  const p = wasm.preset('ev-reducer');
  const free = wasm.optimize(p, request);
  const corners = [];
  const plan = wasm.pareto_plan(p, request, free, 3, (n, least) => corners.push([n, least]));
  assert.equal(plan.length, 3);
  // progress: the 2² corners and the centre, the least |F_ax| so far falling to the plan's first bound
  assert.deepEqual(corners.map(([n]) => n), [1, 2, 3, 4, 5]);
  assert.ok(corners.every(([, a], i) => i === 0 || a <= corners[i - 1][1]));
  assert.equal(corners.at(-1)[1], plan[0].max_axial_force_n);
  assert.ok(plan[0].point, 'the least-|F_ax| corner is evaluated in the plan');
  assert.ok(plan.slice(1).every((s) => s.point === null));
  const front = plan.map((s) => s.point);
  let evals = 0;
  for (const k of [2, 1]) front[k] = wasm.pareto_point(p, request, plan[k].max_axial_force_n, () => { evals += 1; });
  assert.ok(evals > 0);
  const c = compare(native.pareto, front);
  console.log(`pareto: ${c.leaves} numbers, ${c.bitwise} bitwise equal, largest relative difference ${c.maxRel.toExponential(2)}${c.at ? ` (${c.at})` : ''}`);
  assert.ok(c.maxRel <= 1e-12, c.at);
  assert.deepEqual(front.map((f) => f.optimum.x[0] >= 12 && f.optimum.feasible), [true, true, true]);
});

test('optimizer exports throw typed errors before any work', () => {
  const p = wasm.preset('ev-reducer');
  let called = 0;
  const bad = (req, check) => assert.throws(() => wasm.optimize(p, req, () => { called += 1; }), (e) => {
    assert.ok(!(e instanceof Error), 'a plain error object');
    return check(e);
  });
  const b = request.bounds;
  bad({ ...request, bounds: [{ parameter: 'beta_stage9_deg', min: 10, max: 20 }] }, (e) => e.kind === 'Parse' && e.parameter === 'bounds[0].parameter' && /beta_stage1_deg/.test(e.message));
  bad({ ...request, bounds: [{ parameter: 'beta_stage1_deg', min: 18, max: 12 }] }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'bounds.beta_stage1_deg.max' && e.message.startsWith('bounds.beta_stage1_deg.max'));
  bad({ ...request, bounds: [{ parameter: 'beta_stage1_deg', min: 10, max: 50 }] }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'bounds.beta_stage1_deg.max');
  bad({ ...request, bounds: [] }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'bounds');
  const nine = Array.from({ length: 9 }, () => b[0]);
  bad({ ...request, bounds: nine }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'bounds' && e.max === 8);
  bad({ ...request, bounds: [b[0], { ...b[0] }] }, (e) => e.kind === 'InvalidAxis' && e.parameter === 'bounds');
  bad({ ...request, constraints: { min_eps_gamma: 0.5 } }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'constraints.min_eps_gamma');
  bad({ ...request, constraints: { max_axial_force_n: -1 } }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'constraints.max_axial_force_n');
  bad({ ...request, max_iterations: 10001 }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'max_iterations' && e.max === 10000);
  bad({ ...request, stage_weights: [0, 0] }, (e) => e.kind === 'InvalidParameter' && e.parameter === 'stage_weights');
  bad({ ...request, objective: 'noise' }, (e) => e.kind === 'Parse' && e.parameter === 'objective');
  bad({ ...request, colour: 'red' }, (e) => e.kind === 'Parse');
  assert.equal(called, 0, 'no evaluation ran');
  // a bad parameter set is the parameter set's own error
  assert.throws(() => wasm.optimize({ ...p, stages: [{ ...p.stages[0], face_width_m: -1 }, p.stages[1]] }, request), (e) => e.kind === 'InvalidParameter' && e.parameter === 'stages[0].face_width_m');
  const free = wasm.optimize(p, { ...request, max_iterations: 1 });
  assert.throws(() => wasm.pareto_plan(p, request, free, 1), (e) => e.kind === 'InvalidParameter' && e.parameter === 'points');
  assert.throws(() => wasm.pareto_plan(p, request, free, 2.5), (e) => e.kind === 'InvalidParameter' && e.parameter === 'points');
  assert.throws(() => wasm.pareto_plan(p, request, { optimum: {} }, 3), (e) => e.kind === 'Parse' && e.parameter.startsWith('free_report'));
  assert.throws(() => wasm.pareto_point(p, request, -5), (e) => e.kind === 'InvalidParameter' && e.parameter === 'max_axial_force_n');
});
