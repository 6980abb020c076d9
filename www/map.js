// Two-parameter design maps, shared by the page (Studies), its calculation worker and the Node pool
// (node/pool.mjs): plain data, no DOM, no wasm.
//
// A map is the grid x × y of two of the core's map axes (its `SweepParameter` names, as
// `geardyn map --x NAME=a:b:s --y NAME=a:b:s`), cells y-major (cell i = iy · nx + ix, as src/map.rs),
// each cell an independent simulate run whose parameter set is `sweep_point_params` applied for x,
// then for y (src/map.rs `run_cell` applies x then y the same way). A page map keeps only the
// per-cell measures below (a few numbers per cell), never a report or a history, so a 10,000-cell map
// stays a few MB.

import { SWEEP_PARAMETERS, sweepValues } from './sweep.js';

/** At most this many cells per map (src/map.rs MAX_CELLS). */
export const MAX_MAP_CELLS = 10_000;

/**
 * The map axes: every parameter the core's map accepts (src/sweep.rs SweepParameter, the names of
 * `geardyn map --x NAME=…`): key → {name, symbol, unit (display; the page takes it from the core's
 * map_axes when it has it), csvName, csvUnit, kind, stage?}. The β and speed axes are the sweep's.
 */
export const MAP_AXES = {
  ...SWEEP_PARAMETERS,
  face_width_stage1_mm: { name: 'Face width b₁ (stage 1)', symbol: 'b₁', unit: 'mm', csvUnit: 'mm', csvName: 'face_width_stage1', kind: 'face_width', stage: 0 },
  face_width_stage2_mm: { name: 'Face width b₂ (stage 2)', symbol: 'b₂', unit: 'mm', csvUnit: 'mm', csvName: 'face_width_stage2', kind: 'face_width', stage: 1 },
  pinion_profile_shift_stage1: { name: 'Pinion profile shift x₁ (stage 1)', symbol: 'x₁', unit: '', csvUnit: '-', csvName: 'pinion_profile_shift_stage1', kind: 'profile_shift', stage: 0 },
  pinion_profile_shift_stage2: { name: 'Pinion profile shift x₃ (stage 2)', symbol: 'x₃', unit: '', csvUnit: '-', csvName: 'pinion_profile_shift_stage2', kind: 'profile_shift', stage: 1 },
  tip_relief_stage1_um: { name: 'Tip relief C_a, stage 1 (both gears, linear)', symbol: 'C_a1', unit: 'µm', csvUnit: 'um', csvName: 'tip_relief_stage1', kind: 'tip_relief', stage: 0 },
  tip_relief_stage2_um: { name: 'Tip relief C_a, stage 2 (both gears, linear)', symbol: 'C_a2', unit: 'µm', csvUnit: 'um', csvName: 'tip_relief_stage2', kind: 'tip_relief', stage: 1 },
  tip_relief_length_stage1_mm: { name: 'Tip relief length L_a, stage 1 (both gears)', symbol: 'L_a1', unit: 'mm', csvUnit: 'mm', csvName: 'tip_relief_length_stage1', kind: 'tip_relief_length', stage: 0 },
  tip_relief_length_stage2_mm: { name: 'Tip relief length L_a, stage 2 (both gears)', symbol: 'L_a2', unit: 'mm', csvUnit: 'mm', csvName: 'tip_relief_length_stage2', kind: 'tip_relief_length', stage: 1 },
  input_torque_nm: { name: 'Input torque T₁', symbol: 'T₁', unit: 'N·m', csvUnit: 'N*m', csvName: 'input_torque', kind: 'torque' },
};

/**
 * Map measures: key → {label, symbol, unit (display), f (SI → display), stage (true: one value per
 * stage), cli (the `geardyn map --measure` name), ltca (needs the per-cell LTCA), of(cell, s) → SI
 * value or null}. A cell is {measures, ste_p2p_m, error}: `measures` in the shape of the core's
 * DesignMeasures (src/map.rs, see cellMeasures), `ste_p2p_m` = [stage 1, stage 2] [m] when the map
 * asked for it. The definitions are the CLI's (src/main.rs MapMeasure::of). The smaller the better
 * for every one of them (τ: the seed's rule; K_v closer to 1; the axial force: its magnitude).
 */
export const MAP_MEASURES = {
  tau: { label: 'Smoothness τ', symbol: 'τ', unit: '-', f: 1, stage: true, cli: 'tau', of: (c, s) => c.measures?.stages?.[s]?.tau },
  delta_k: { label: 'Stiffness fluctuation ΔK', symbol: 'ΔK', unit: 'N/µm', f: 1e-6, stage: true, cli: 'delta_k', of: (c, s) => c.measures?.stages?.[s]?.delta_k_n_per_m },
  ste_p2p: { label: 'Loaded STE p2p at the design load (LTCA)', symbol: 'STE p2p', unit: 'µm', f: 1e6, stage: true, cli: 'ste_p2p', ltca: true, of: (c, s) => c.ste_p2p_m?.[s] },
  dte_amplitude_1x: { label: 'DTE amplitude at 1× f_m', symbol: 'DTE 1×', unit: 'µm', f: 1e6, stage: true, cli: 'dte_1x', of: (c, s) => c.measures?.stages?.[s]?.dte_amplitude_1x_m },
  rms_mesh_force: { label: 'RMS dynamic normal mesh force F_n', symbol: 'RMS F_n', unit: 'N', f: 1, stage: true, cli: 'rms_fn', of: (c, s) => c.measures?.rms_mesh_force_n?.[s] },
  rms_dynamic_force_x: { label: 'RMS dynamic mesh force F_x', symbol: 'RMS F_x', unit: 'N', f: 1, stage: true, cli: 'rms_fx', of: (c, s) => c.measures?.stages?.[s]?.rms_dynamic_force_x_n },
  rms_dynamic_force_z: { label: 'RMS dynamic mesh force F_z', symbol: 'RMS F_z', unit: 'N', f: 1, stage: true, cli: 'rms_fz', of: (c, s) => c.measures?.stages?.[s]?.rms_dynamic_force_z_n },
  kv: { label: 'Dynamic factor K_v (ISO 6336-1 method B)', symbol: 'K_v', unit: '-', f: 1, stage: true, cli: 'kv', of: (c, s) => c.measures?.kv?.[s] },
  shaft_axial_force: { label: 'Intermediate-shaft net axial force |F_a|', symbol: '|F_a|', unit: 'N', f: 1, stage: false, cli: 'axial_force', of: (c) => absOf(c.measures?.intermediate_shaft_axial_n) },
};

const absOf = (v) => (typeof v === 'number' ? Math.abs(v) : undefined);
const fin = (v) => typeof v === 'number' && Number.isFinite(v);
const finOrNull = (v) => (fin(v) ? v : null);

/** The five summary measures of one simulate stage (src/sweep.rs StageMeasures::of): null without a response. */
function stageMeasures(st) {
  const m = {
    tau: st?.tau,
    delta_k_n_per_m: st?.delta_k_n_per_m,
    rms_dynamic_force_x_n: st?.rms_dynamic_force_x_n,
    rms_dynamic_force_z_n: st?.rms_dynamic_force_z_n,
    dte_amplitude_1x_m: st?.dte_amplitude_1x_m,
  };
  return Object.values(m).every(fin) ? m : null;
}

/**
 * The measures of one cell's simulate report, in the shape (and with the definitions) of the
 * core's DesignMeasures (src/map.rs): {stages: [StageMeasures | null ×2], rms_mesh_force_n, kv,
 * eps_gamma, intermediate_shaft_axial_n} plus the run's outcome kind; null for a missing value.
 */
export function cellMeasures(result) {
  const st = (s) => result.stages?.[s];
  return {
    stages: [0, 1].map((s) => stageMeasures(st(s))),
    // the RMS normal force is part of the response (flattened; absent when the run gave none)
    rms_mesh_force_n: [0, 1].map((s) => finOrNull(st(s)?.rms_dynamic_force_n_n)),
    kv: [0, 1].map((s) => finOrNull(st(s)?.iso_dynamic_factor_kv)),
    eps_gamma: [0, 1].map((s) => finOrNull(st(s)?.eps_gamma)),
    intermediate_shaft_axial_n: finOrNull(result.intermediate_shaft?.net_axial_n),
    outcome: result.outcome?.kind ?? null,
  };
}

/** The SI value of `measure` (stage `s` for a per-stage measure) of a cell, or null (also for an invalid design). */
export function measureValue(cell, measure, s) {
  if (!cell || cell.error) return null;
  const v = MAP_MEASURES[measure].of(cell, s);
  return fin(v) ? v : null;
}

/**
 * Check the map constraints {min_eps_gamma, max_axial_force_n} (each a number or null = none)
 * with the ranges of the CLI optimiser's (src/optimize.rs OptimizeRequest::validate:
 * --min-eps-gamma in [1, 20], --max-axial-force-n > 0): {constraints} or {error: {field, message}}.
 */
export function checkConstraints({ min_eps_gamma = null, max_axial_force_n = null } = {}) {
  if (min_eps_gamma !== null && !(Number.isFinite(min_eps_gamma) && min_eps_gamma >= 1 && min_eps_gamma <= 20)) {
    return { error: { field: 'min_eps_gamma', message: `min ε_γ must be in [1, 20] (got ${min_eps_gamma})` } };
  }
  if (max_axial_force_n !== null && !(Number.isFinite(max_axial_force_n) && max_axial_force_n > 0)) {
    return { error: { field: 'max_axial_force_n', message: `max |F_a| must be a number > 0 N (got ${max_axial_force_n})` } };
  }
  return { constraints: { min_eps_gamma, max_axial_force_n } };
}

/**
 * The constraints a valid cell violates (the optimiser's, src/optimize.rs `violation`: ε_γ of each
 * stage ≥ min_eps_gamma, |net axial force on the intermediate shaft| ≤ max_axial_force_n): a list
 * of {constraint, stage?, value, limit}, empty when feasible (or for an invalid cell: no measures).
 */
export function violations(cell, constraints) {
  const out = [];
  const m = cell && !cell.error ? cell.measures : null;
  if (!m || !constraints) return out;
  const e = constraints.min_eps_gamma;
  if (e !== null && e !== undefined) {
    m.eps_gamma.forEach((g, s) => {
      if (fin(g) && g < e) out.push({ constraint: 'min_eps_gamma', stage: s, value: g, limit: e });
    });
  }
  const f = constraints.max_axial_force_n;
  if (f !== null && f !== undefined && fin(m.intermediate_shaft_axial_n) && Math.abs(m.intermediate_shaft_axial_n) > f) {
    out.push({ constraint: 'max_axial_force_n', value: m.intermediate_shaft_axial_n, limit: f });
  }
  return out;
}

/**
 * Check two axes {parameter, start, end, step} (or {parameter, values}) before any work: {x: {parameter, values}, y: …} or
 * {error: {axis: 'x'|'y', field, message}}. The rules are src/map.rs's: two different parameters
 * that do not set the same helix angle, non-empty ranges, at most MAX_MAP_CELLS cells.
 */
export function mapPlan(xAxis, yAxis) {
  const axes = {};
  for (const [axis, a] of [['x', xAxis], ['y', yAxis]]) {
    if (!a || !Object.prototype.hasOwnProperty.call(MAP_AXES, a.parameter)) {
      return { error: { axis, field: 'parameter', message: `unknown parameter '${a?.parameter}'; valid: ${Object.keys(MAP_AXES).join(', ')}` } };
    }
    /** @type {{values?: number[], error?: {field: string, message: string}}} */
    const r = Array.isArray(a.values) ? { values: a.values } : sweepValues(a.start, a.end, a.step);
    if (r.error) return { error: { axis, ...r.error } };
    if (!r.values.length || !r.values.every(Number.isFinite)) return { error: { axis, field: 'values', message: 'the axis needs at least one finite value' } };
    axes[axis] = { parameter: a.parameter, values: r.values };
  }
  const px = axes.x.parameter;
  const py = axes.y.parameter;
  const beta = (p) => MAP_AXES[p].kind === 'beta';
  if (px === py || (beta(px) && beta(py) && (px === 'beta_deg' || py === 'beta_deg'))) {
    return { error: { axis: 'y', field: 'parameter', message: `the y axis must set another parameter than the x axis (${px})` } };
  }
  const n = axes.x.values.length * axes.y.values.length;
  if (n > MAX_MAP_CELLS) return { error: { axis: 'y', field: 'step', message: `${n} cells: at most ${MAX_MAP_CELLS} (coarser steps)` } };
  return axes;
}

/** (x, y) of cell i of a plan, y-major. */
export function cellXY(plan, i) {
  const nx = plan.x.values.length;
  return { x: plan.x.values[i % nx], y: plan.y.values[Math.floor(i / nx)] };
}

/**
 * The argmin of `measure` (stage s) over the feasible cells (no constraint violated): {index, value}
 * or null. Ties keep the first cell (y-major order), so the optimum does not depend on the order
 * the cells finished in.
 */
export function mapOptimum(cells, measure, s, constraints = null) {
  let best = null;
  cells.forEach((c, i) => {
    const v = measureValue(c, measure, s);
    if (v !== null && (best === null || v < best.value) && violations(c, constraints).length === 0) best = { index: i, value: v };
  });
  return best;
}

/**
 * The seed's rule on the map: the feasible cell of least τ — of stage s when s is a stage (0, 1),
 * of τ₁ + τ₂ when s is null (a measure of the whole reducer). {index, value} or null; first on ties.
 */
export function minTauCell(cells, s, constraints = null) {
  let best = null;
  cells.forEach((c, i) => {
    const t = s === null ? [0, 1].map((k) => measureValue(c, 'tau', k)) : [measureValue(c, 'tau', s)];
    if (t.some((v) => v === null)) return;
    const v = t.reduce((a, b) => a + b, 0);
    if ((best === null || v < best.value) && violations(c, constraints).length === 0) best = { index: i, value: v };
  });
  return best;
}
