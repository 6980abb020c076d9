// The Studies optimiser: the core's Nelder–Mead (`optimize`, src/optimize.rs, the same report and
// numbers as `geardyn optimize --json`) of a weighted per-stage objective over 1–8 parameters within
// bounds and constraints, run as one task on the worker pool (www/pool.js, job kind 'optimize' in
// www/worker.js) with progress after every evaluation (evaluations, best value so far). Results: the
// typed termination reason, a table base vs optimum vs the seed's minimum-τ design, the best-value
// history chart, "Load optimum into the form", JSON (report) and CSV (history) exports, a stale
// marker when the form or the set-up changes.
//
// Pareto (objective vs |intermediate-shaft axial force|, the CLI's `--pareto N`): the free optimum
// (the request without its axial bound; the main run itself when it has none), then the core's
// `pareto_plan` (the N bounds; the first point evaluated there), then one `pareto_point` per other
// bound, in parallel on the pool. The points are the CLI's `pareto[]`.
//
// Cancel: a search is one long wasm call, so a worker cannot see a 'cancel' message: the pool's
// cancel({hard: true}) terminates the running workers and starts fresh ones.

import { formatSig, parseNumber } from '../../units.js';
import { csvText, jsonText, download, fileName, attachChartExport, exportMessage } from '../../export.js';
import { ChartView, drawCharts } from '../../results.js';
import { ResultSlot } from '../../result-slot.js';
import { S_COLORS, poolFree } from './common.js';
import { el, fin } from '../view.js';

/** The core's parameters (src/sweep.rs SweepParameter names): symbol, unit, default bounds from the base value `v`. */
export const OPT_PARAMETERS = {
  beta_deg: { label: 'β (both stages)', unit: '°', bounds: () => [9, 24] },
  beta_stage1_deg: { label: 'β₁ (stage 1)', unit: '°', bounds: () => [9, 24] },
  beta_stage2_deg: { label: 'β₂ (stage 2)', unit: '°', bounds: () => [9, 24] },
  input_speed_rpm: { label: 'n₁ input speed', unit: 'rpm', bounds: (v) => [0.5 * v, 1.5 * v] },
  face_width_stage1_mm: { label: 'b₁ face width', unit: 'mm', bounds: (v) => [0.8 * v, 1.2 * v] },
  face_width_stage2_mm: { label: 'b₂ face width', unit: 'mm', bounds: (v) => [0.8 * v, 1.2 * v] },
  pinion_profile_shift_stage1: { label: 'x₁ pinion shift (stage 1)', unit: '-', bounds: (v) => [v - 0.2, v + 0.2] },
  pinion_profile_shift_stage2: { label: 'x₃ pinion shift (stage 2)', unit: '-', bounds: (v) => [v - 0.2, v + 0.2] },
  tip_relief_stage1_um: { label: 'C_a tip relief (stage 1)', unit: 'µm', bounds: () => [0, 20] },
  tip_relief_stage2_um: { label: 'C_a tip relief (stage 2)', unit: 'µm', bounds: () => [0, 20] },
  tip_relief_length_stage1_mm: { label: 'tip relief length (stage 1)', unit: 'mm', bounds: () => [0.5, 3] },
  tip_relief_length_stage2_mm: { label: 'tip relief length (stage 2)', unit: 'mm', bounds: () => [0.5, 3] },
  input_torque_nm: { label: 'T₁ input torque', unit: 'N·m', bounds: (v) => [0.5 * v, 1.5 * v] },
};

/** The form's value of a parameter (display units), for the default bounds only. */
function baseValue(p, name) {
  const st = p?.stages ?? [];
  const deg = (r) => (r * 180) / Math.PI;
  switch (name) {
    case 'input_speed_rpm': return p?.operating?.input_speed_rpm ?? 1500;
    case 'input_torque_nm': return p?.operating?.input_torque_nm ?? 100;
    case 'face_width_stage1_mm': return (st[0]?.face_width_m ?? 0.03) * 1e3;
    case 'face_width_stage2_mm': return (st[1]?.face_width_m ?? 0.03) * 1e3;
    case 'pinion_profile_shift_stage1': return st[0]?.pinion?.x_n ?? 0;
    case 'pinion_profile_shift_stage2': return st[1]?.pinion?.x_n ?? 0;
    default: return deg(st[0]?.beta_rad ?? 0);
  }
}

/** Objectives: page key (the CLI's names) → label, display unit and factor from SI. */
const OBJECTIVES = {
  dte_1x: { label: 'DTE 1×', unit: 'µm', f: 1e6 },
  ste_p2p: { label: 'STE p2p', unit: 'µm', f: 1e6 },
  tau: { label: 'τ', unit: '-', f: 1 },
  delta_k: { label: 'ΔK', unit: 'N/µm', f: 1e-6 },
  rms_fn: { label: 'RMS F_n', unit: 'N', f: 1 },
};

/**
 * The pool's workers wait this long for a message while the optimiser runs (default 60 s). Kept from
 * when the minimum-τ phase was silent (56.6 s in wasm for β₁ × β₂ ∈ [9°, 24°]², |F_ax| ≤ 2500 N);
 * it now posts 'minimum_tau' progress per candidate (static checks: 1492 of 1936 in 5.7 s in Node,
 * longest gap 15 ms), so the normal watchdog would do; lowering it is left to a browser-tested change.
 */
export const OPTIMIZE_TIMEOUT_MS = 600_000;

const TERMINATION = {
  converged: 'converged (the simplex values agree within the tolerance)',
  max_iterations: 'stopped at the iteration limit',
};

export class OptimizeStudy {
  /**
   * @param {object} o
   * @param {HTMLElement} o.root  the optimiser section
   * @param {() => import('../../pool.js').WorkerPool} o.pool
   * @param {() => string | null} o.busy  the other Studies run that holds the pool ('sweep above', …), or null
   * @param {() => {params: object, errors: object[]}} o.readInput
   * @param {any} o.core  the wasm module (sweep_point_params, geometry on this thread)
   * @param {((params: object) => void) | null} o.loadParams
   * @param {((spec: object) => any) | null} [o.draw]
   * @param {(err: Error) => void} [o.onChartError]
   * @param {string} [o.version]
   * @param {(params: object) => string} [o.describeInputs]
   */
  constructor({ root, pool, busy, readInput, core, loadParams, draw = null, onChartError = () => {}, version = '', describeInputs = () => '' }) {
    this.root = root;
    this.getPool = pool;
    this.busy = busy;
    this.readInput = readInput;
    this.core = core;
    this.loadParams = loadParams;
    this.version = version;
    this.$ = (s) => root.querySelector(s);
    this.running = null;
    /** @type {any} */ (root).optStudy = this; // tests: document.querySelector('#opt-study').optStudy
    this.rows = this.$('#opt-params');
    this.#addRow('beta_stage1_deg');
    this.#addRow('beta_stage2_deg');
    this.$('#opt-add').addEventListener('click', () => {
      const used = new Set(this.#rowEls().map((r) => r.querySelector('select').value));
      const next = Object.keys(OPT_PARAMETERS).find((k) => !used.has(k) && k !== 'beta_deg') ?? 'beta_deg';
      this.#addRow(next);
      this.#setupChanged();
    });
    this.$('#opt-form').addEventListener('submit', (e) => e.preventDefault());
    this.$('#opt-form').addEventListener('input', () => this.#setupChanged());
    this.$('#opt-form').addEventListener('change', () => this.#setupChanged());
    this.$('#opt-run').addEventListener('click', () => this.run());
    this.$('#opt-cancel').addEventListener('click', () => this.cancel());
    this.$('#opt-load').addEventListener('click', () => this.loadOptimum());
    this.$('#opt-export-json').addEventListener('click', () => this.export('json'));
    this.$('#opt-export-csv').addEventListener('click', () => this.export('csv'));
    this.slot = new ResultSlot({
      root,
      banner: this.$('#opt-stale'),
      inputKey: () => this.#currentKey(),
      describeInputs,
      staleText: (forWhat) => `Stale — the parameters or the optimiser set-up changed since this run${forWhat ? ` (${forWhat})` : ''}; run it again to update it.`,
      refuse: {
        nothing: 'Nothing to export yet: run the optimiser first.',
        changed: 'Not exported: the inputs changed since this run. Run it again first.',
      },
      isEmpty: (r) => !r.report,
      busy: () => (this.running ? 'Not exported: the optimiser is still running (wait for it or cancel it).' : null),
    });
    this.charts = [];
    if (draw) {
      const mk = (id, spec, aria) => {
        const fig = this.$(`#fig-${id}`);
        const v = new ChartView(this.$(`#plot-${id}`), draw, { legend: fig.querySelector('.legend'), ariaLabel: aria, spec, minHeight: 220, maxHeight: 320 });
        v.onError = onChartError;
        attachChartExport(fig, v, this, id);
        this.charts.push(v);
        return v;
      };
      this.historyChart = mk('opt-history', (d, w, h) => this.#historySpec(d, w, h), 'Best value of the normalised objective J so far versus the evaluation count, log scale');
      this.paretoChart = mk('opt-pareto', (d, w, h) => this.#paretoSpec(d, w, h), 'Pareto front: the normalised objective J versus the intermediate-shaft axial force in N');
    }
    this.#setupChanged();
  }

  // ---- set-up --------------------------------------------------------------------------------

  #rowEls() {
    return [...this.rows.querySelectorAll('.opt-param')];
  }

  #addRow(name) {
    if (this.#rowEls().length >= 8) return;
    const row = el('div', { class: 'sweep-range opt-param' });
    const sel = el('select', { 'aria-label': 'Parameter' });
    for (const [k, d] of Object.entries(OPT_PARAMETERS)) sel.append(new Option(`${d.label} [${d.unit}]`, k, k === name, k === name));
    const min = el('input', { class: 'num', inputmode: 'decimal', 'aria-label': 'lower bound', 'data-bound': 'min' });
    const max = el('input', { class: 'num', inputmode: 'decimal', 'aria-label': 'upper bound', 'data-bound': 'max' });
    const unit = el('span', { class: 'sweep-unit' });
    const setDefaults = () => {
      const d = OPT_PARAMETERS[sel.value];
      let params = null;
      try {
        params = this.readInput().params;
      } catch {
        // the form is not filled yet (the page is starting): the preset-like defaults
      }
      const [lo, hi] = d.bounds(baseValue(params, sel.value));
      min.value = String(Number(lo.toPrecision(6)));
      max.value = String(Number(hi.toPrecision(6)));
      unit.textContent = d.unit;
    };
    sel.addEventListener('change', setDefaults);
    const del = el('button', { type: 'button', class: 'mini', title: 'Remove this parameter' }, 'Remove');
    del.addEventListener('click', () => {
      if (this.#rowEls().length > 1) row.remove();
      this.#setupChanged();
    });
    const lab = (t, input) => {
      const l = el('label', {}, t);
      l.append(' ', input);
      return l;
    };
    row.append(lab('', sel), lab('from', min), lab('to', max), unit, del);
    this.rows.append(row);
    setDefaults();
  }

  /** {request, pareto} or {error} from the fields (the core checks the request again). */
  readSetup() {
    const num = (id, { optional = false } = {}) => {
      const t = /** @type {HTMLInputElement} */ (this.$(id)).value.trim();
      if (optional && t === '') return { value: null };
      const r = parseNumber(t);
      return r.ok ? { value: r.value } : { error: r.reason };
    };
    const fields = { w1: num('#opt-w1'), w2: num('#opt-w2'), min_eps: num('#opt-min-eps', { optional: true }), max_fax: num('#opt-max-fax', { optional: true }), iters: num('#opt-iters'), tol: num('#opt-tol'), pareto_n: num('#opt-pareto-n') };
    for (const [k, f] of Object.entries(fields)) if (f.error) return { error: `${k}: ${f.error}` };
    const bounds = [];
    for (const row of this.#rowEls()) {
      const parameter = row.querySelector('select').value;
      const lo = parseNumber(row.querySelector('[data-bound="min"]').value);
      const hi = parseNumber(row.querySelector('[data-bound="max"]').value);
      if (!lo.ok || !hi.ok) return { error: `${parameter}: ${lo.ok ? hi.reason : lo.reason}` };
      bounds.push({ parameter, min: lo.value, max: hi.value });
    }
    const constraints = {};
    if (fields.min_eps.value !== null) constraints.min_eps_gamma = fields.min_eps.value;
    if (fields.max_fax.value !== null) constraints.max_axial_force_n = fields.max_fax.value;
    const request = {
      objective: this.$('#opt-objective').value,
      stage_weights: [fields.w1.value, fields.w2.value],
      bounds,
      constraints,
      max_iterations: fields.iters.value,
      tolerance: fields.tol.value,
    };
    const pareto = /** @type {HTMLInputElement} */ (this.$('#opt-pareto')).checked ? fields.pareto_n.value : null;
    return { request, pareto };
  }

  #setupChanged() {
    const s = this.readSetup();
    const box = this.$('#err-opt');
    box.hidden = !s.error;
    box.textContent = s.error ?? '';
    /** @type {HTMLButtonElement} */ (this.$('#opt-add')).disabled = this.#rowEls().length >= 8;
    this.refreshStale();
  }

  #key(params, s) {
    return JSON.stringify({ params, request: s.request, pareto: s.pareto });
  }

  #currentKey() {
    const { params, errors } = this.readInput();
    const s = this.readSetup();
    return errors.length || s.error ? null : this.#key(params, s);
  }

  refreshStale() {
    this.slot?.refresh();
  }

  /** The run shown (running or finished), or null. */
  get result() {
    return this.slot.result;
  }

  exportBlocker() {
    return this.slot.exportBlocker();
  }

  chartProvenance() {
    return this.#provenance('optimiser chart');
  }

  #provenance(kind) {
    const r = this.result;
    return { geardyn_version: this.version, computed_at: r.computed_at, kind, params: r.params, extra: { request: r.request, pareto_points: r.pareto } };
  }

  // ---- run -----------------------------------------------------------------------------------

  async run() {
    if (this.running) return;
    const err = this.$('#opt-error');
    if (!poolFree(this.busy, err)) return;
    const { params, errors } = this.readInput();
    const s = this.readSetup();
    if (errors.length || s.error) {
      err.hidden = false;
      err.textContent = s.error ? `Fix the optimiser set-up first: ${s.error}` : 'Fix the marked inputs first: the optimiser starts from a valid parameter set.';
      return;
    }
    const res = {
      key: this.#key(params, s), params, request: s.request, pareto: s.pareto, computed_at: new Date().toISOString(),
      report: null, front: null, free: null, error: null, cancelled: false, history: [],
    };
    this.slot.set(res);
    const pool = this.getPool();
    const timeouts = pool.workers.map((w) => [w, w.timeoutMs]);
    for (const [w, ms] of timeouts) w.timeoutMs = Math.max(ms, OPTIMIZE_TIMEOUT_MS);
    res.restoreTimeouts = () => timeouts.forEach(([w, ms]) => { w.timeoutMs = ms; });
    this.running = { res, cancelling: false, pool };
    this.root.dataset.state = 'running';
    this.$('#opt-run').disabled = true;
    this.$('#opt-cancel').disabled = false;
    this.$('#opt-body').hidden = true;
    this.#bar(0, 'Starting the search…');
    const t0 = performance.now();
    try {
      const main = await this.#task(pool, res, { params, request: s.request, mode: 'optimize' }, 'Search');
      if (main.cancelled) return this.#end(res, 'cancelled', t0);
      if (main.error) {
        res.error = main.error;
        return this.#end(res, 'error', t0);
      }
      res.report = main.result;
      this.#show(res);
      if (s.pareto !== null) {
        let free = res.report;
        if (s.request.constraints.max_axial_force_n !== undefined) {
          const { max_axial_force_n: _, ...rest } = s.request.constraints;
          const f = await this.#task(pool, res, { params, request: { ...s.request, constraints: rest }, mode: 'optimize' }, 'Pareto: the optimum without the axial bound');
          if (f.cancelled) return this.#end(res, 'cancelled', t0);
          if (f.error) {
            res.error = f.error;
            return this.#end(res, 'error', t0);
          }
          free = f.result;
        }
        res.free = free;
        const plan = await this.#task(pool, res, { params, request: s.request, mode: 'plan', free_report: free, points: s.pareto }, 'Pareto: the box corners');
        if (plan.cancelled) return this.#end(res, 'cancelled', t0);
        if (plan.error) {
          res.error = plan.error;
          return this.#end(res, 'error', t0);
        }
        res.front = plan.result.map((st) => st.point);
        this.#show(res);
        const todo = plan.result.map((st, k) => ({ st, k })).filter((x) => !x.st.point);
        const tasks = todo.map(({ st }) => ({ params, request: s.request, mode: 'point', max_axial_force_n: st.max_axial_force_n }));
        const job = pool.run(tasks, {
          kind: 'optimize',
          onProgress: (p) => {
            if (this.running?.res !== res || this.running.cancelling) return;
            const runs = p.running.map((r) => `bound ${todo[r.index].k + 1}: ${r.detail?.evaluations ?? 0} evaluations`).join(' · ');
            this.#bar(p.fraction, `Pareto: ${p.done} of ${tasks.length} searches done on ${pool.size} worker${pool.size === 1 ? '' : 's'}${runs ? ` · ${runs}` : ''}`);
          },
          onPoint: (i, point) => {
            if (point.error) res.error = point.error;
            else res.front[todo[i].k] = point.result;
            this.#show(res);
          },
        });
        this.running.job = job;
        const r = await job.promise;
        if (r.cancelled) return this.#end(res, 'cancelled', t0);
        if (res.error) return this.#end(res, 'error', t0);
      }
      return this.#end(res, 'done', t0);
    } catch (e) {
      res.error = { kind: 'WorkerError', message: String(e?.message ?? e) };
      return this.#end(res, 'error', t0);
    }
  }

  /** One task on the pool: {result, error, cancelled}; progress shown as evaluations and best value. */
  async #task(pool, res, task, what) {
    let out = { result: null, error: null, cancelled: false };
    const job = pool.run([task], {
      kind: 'optimize',
      onProgress: (p) => {
        if (this.running?.res !== res || this.running.cancelling) return;
        const d = p.running[0]?.detail;
        if (!d) return;
        if (d.phase === 'plan') {
          this.#bar(p.fraction, `${what}: ${d.designs} of ${2 ** task.request.bounds.length + 1} designs evaluated`);
          return;
        }
        if (d.phase === 'minimum_tau') {
          this.#bar(p.fraction, `${what}: minimum-τ check ${d.checked}/${d.candidates}`);
          return;
        }
        if (task.mode === 'optimize' && what === 'Search') res.history.push(d.best);
        this.#bar(p.fraction, `${what}: ${d.evaluations} evaluation${d.evaluations === 1 ? '' : 's'} · best J so far ${formatSig(d.best, 5)}`);
        this.root.dataset.evaluations = String(d.evaluations);
      },
      onPoint: (_, point) => {
        out = { ...out, result: point.result ?? null, error: point.error ?? null };
      },
    });
    this.running.job = job;
    const r = await job.promise;
    if (r.cancelled) out.cancelled = true;
    return out;
  }

  cancel() {
    if (!this.running || this.running.cancelling) return;
    this.running.cancelling = true;
    this.$('#opt-cancel').disabled = true;
    this.$('#opt-progress .ptext').textContent = 'Cancelling…';
    // Hard: the searches are single wasm calls; their workers are terminated and restarted.
    this.running.job?.cancel({ hard: true });
  }

  #end(res, state, t0) {
    this.running = null;
    res.restoreTimeouts?.();
    res.cancelled = state === 'cancelled';
    res.elapsed_ms = performance.now() - t0;
    this.$('#opt-run').disabled = false;
    this.$('#opt-cancel').disabled = true;
    const secs = (res.elapsed_ms / 1000).toFixed(2);
    const err = this.$('#opt-error');
    if (state === 'error' && res.error) {
      err.hidden = false;
      const e = res.error;
      err.textContent = `The optimiser refused the request: ${e.kind ?? 'Error'}${e.parameter ? ` (${e.parameter})` : ''}: ${e.message ?? ''}`;
    }
    const r = res.report;
    this.#bar(state === 'done' ? 1 : 0, state === 'cancelled' ? `Cancelled after ${secs} s (the workers were restarted)` : state === 'error' ? `Failed after ${secs} s` : `Done in ${secs} s: ${r.evaluations} evaluations${res.front ? ` + Pareto ${res.front.length} points` : ''}`);
    this.root.dataset.state = state;
    if (r) this.#show(res);
    this.slot.refresh();
    performance.measure('geardyn:optimize', { start: t0, detail: { state, evaluations: r?.evaluations ?? null } });
  }

  #bar(f, text) {
    const span = /** @type {HTMLElement} */ (this.$('#opt-progress .bar > span'));
    const v = Math.max(0, Math.min(1, Number.isFinite(f) ? f : 0));
    span.style.width = `${(v * 100).toFixed(1)}%`;
    span.parentElement.setAttribute('aria-valuenow', (v * 100).toFixed(0));
    this.$('#opt-progress .ptext').textContent = text;
  }

  // ---- results -------------------------------------------------------------------------------

  /** The parameter set of a design: the run's parameters with `x` applied in bound order (as the core). */
  designParams(res, x) {
    let p = res.params;
    res.request.bounds.forEach((b, i) => {
      p = this.core.sweep_point_params(p, b.parameter, x[i]);
    });
    return p;
  }

  #tau(res, x) {
    try {
      return this.core.geometry(x ? this.designParams(res, x) : res.params).stages.map((s) => s.tau);
    } catch {
      return [null, null];
    }
  }

  #show(res) {
    const r = res.report;
    if (!r || this.result !== res) return;
    this.$('#opt-body').hidden = false;
    const obj = OBJECTIVES[res.request.objective] ?? OBJECTIVES.dte_1x;
    const t = r.termination;
    const why = TERMINATION[t.kind] ?? `${t.kind}${t.reason ? `: ${t.reason}` : ''}`;
    this.root.dataset.termination = t.kind;
    this.$('#opt-summary').textContent = `${why} · ${r.iterations} iterations, ${r.evaluations} evaluations · J = Σ w_s ${obj.label}_s / ${obj.label}_s(base), weights ${res.request.stage_weights.join(', ')} · minimum-τ grid ${r.minimum_tau_grid} points per parameter · geardyn ${r.geardyn_version} · computed ${res.computed_at}`;
    const cols = [['Base (the form)', r.base, null], ['Optimum', r.optimum, r.optimum.x], ['Minimum τ (seed’s rule)', r.minimum_tau, r.minimum_tau?.x ?? null]];
    const taus = cols.map(([, d, x], i) => (d ? (i === 0 ? this.#tau(res, null) : this.#tau(res, x)) : [null, null]));
    const f = (v, digits = 5) => (fin(v) ? formatSig(v, digits) : '—');
    /** @type {[string, string[], string][]} */
    const rows = [];
    res.request.bounds.forEach((b, i) => rows.push([`${OPT_PARAMETERS[b.parameter]?.label ?? b.parameter} [${OPT_PARAMETERS[b.parameter]?.unit ?? ''}] <small>${f(b.min)} … ${f(b.max)}</small>`, cols.map(([, d]) => f(d?.x?.[i], 6)), `x${i}`]));
    for (const s of [0, 1]) rows.push([`${obj.label} stage ${s + 1} [${obj.unit}]`, cols.map(([, d]) => f(d?.measures ? d.measures.objective[s] * obj.f : null)), `obj${s}`]);
    rows.push(['J (normalised, weighted; penalised when infeasible)', cols.map(([, d]) => f(d?.value)), 'value']);
    for (const s of [0, 1]) rows.push([`τ stage ${s + 1} [-]`, taus.map((tt) => f(tt[s], 4)), `tau${s}`]);
    for (const s of [0, 1]) rows.push([`ε<sub>γ</sub> stage ${s + 1} [-]`, cols.map(([, d]) => f(d?.measures?.eps_gamma?.[s], 5)), `eps${s}`]);
    rows.push(['|F<sub>ax</sub>| intermediate shaft [N]', cols.map(([, d]) => f(d?.measures ? Math.abs(d.measures.intermediate_shaft_axial_n) : null, 6)), 'fax']);
    rows.push(['Feasible', cols.map(([, d]) => (d ? (d.feasible ? 'yes' : 'no') : '—')), 'feasible']);
    const table = this.$('#opt-table');
    table.innerHTML = '';
    const head = el('tr');
    head.append(el('th', { scope: 'col' }, 'Design'), ...cols.map(([name]) => el('th', { scope: 'col' }, name)));
    const thead = el('thead');
    thead.append(head);
    const body = el('tbody');
    for (const [label, vals, key] of rows) {
      const tr = el('tr', { 'data-row': key });
      tr.append(el('th', { scope: 'row' }, label), ...vals.map((v, i) => el('td', { 'data-col': ['base', 'optimum', 'minimum_tau'][i] }, v)));
      body.append(tr);
    }
    table.append(thead, body);
    /** @type {HTMLButtonElement} */ (this.$('#opt-load')).disabled = !r.optimum.measures;
    // Pareto
    const on = !!res.front;
    this.$('#fig-opt-pareto').hidden = !on;
    this.$('#opt-pareto-sec').hidden = !on;
    if (on) this.#paretoTable(res);
    this.historyChart?.set({ res, r });
    this.paretoChart?.set(on && res.front.some(Boolean) ? { res, n: res.front.filter(Boolean).length } : null);
    this.drawVisible();
  }

  #paretoTable(res) {
    const t = this.$('#opt-pareto-table');
    t.innerHTML = '';
    const f = (v, d = 5) => (fin(v) ? formatSig(v, d) : '—');
    const head = el('tr');
    head.append(...['#', 'bound |F<sub>ax</sub>| ≤ [N]', '|F<sub>ax</sub>| [N]', 'J', ...res.request.bounds.map((b) => `${OPT_PARAMETERS[b.parameter]?.label ?? b.parameter} [${OPT_PARAMETERS[b.parameter]?.unit ?? ''}]`), 'feasible', 'termination'].map((h) => el('th', { scope: 'col' }, h)));
    const thead = el('thead');
    thead.append(head);
    const body = el('tbody');
    res.front.forEach((pt, k) => {
      const tr = el('tr', { 'data-point': String(k), class: pt && !pt.optimum.feasible ? 'infeasible' : null });
      if (!pt) {
        tr.append(el('td', {}, String(k + 1)), el('td', { colspan: String(5 + res.request.bounds.length) }, this.running?.res === res ? 'running…' : 'not run'));
      } else {
        const o = pt.optimum;
        tr.append(el('td', {}, String(k + 1)), el('td', {}, f(pt.max_axial_force_n, 6)), el('td', {}, f(o.measures ? Math.abs(o.measures.intermediate_shaft_axial_n) : null, 6)), el('td', {}, f(o.value)),
          ...o.x.map((v) => el('td', {}, f(v, 6))), el('td', {}, o.feasible ? 'yes' : 'no'), el('td', { class: 'wrap', title: pt.termination.kind === 'other' ? pt.termination.reason : null }, pt.termination.kind === 'other' ? (pt.termination.reason.length > 32 ? `${pt.termination.reason.slice(0, 30)}…` : pt.termination.reason) : pt.termination.kind));
      }
      body.append(tr);
    });
    t.append(thead, body);
    this.root.dataset.paretoDone = String(res.front.filter(Boolean).length);
  }

  #historySpec(d, width, height) {
    const { r } = d;
    const best = [];
    let so = Infinity;
    for (const h of r.history) {
      so = Math.min(so, h.value);
      best.push(so);
    }
    const xs = r.history.map((h) => h.evaluation + 1);
    const marks = r.best_history.map((h) => ({ series: 0, index: h.evaluation, shape: 'circle', r: 3 }));
    return {
      x_label: 'evaluation', y_label: 'best J so far [-]', width, height, y_scale: 'log',
      series: [{ name: `best J (${r.evaluations} evaluations)`, x: xs, y: best }],
      styles: [{ color: S_COLORS[0] }],
      marks,
    };
  }

  #paretoSpec(d, width, height) {
    const pts = d.res.front.filter((p) => p && p.optimum.measures).map((p) => ({ x: Math.abs(p.optimum.measures.intermediate_shaft_axial_n), y: p.optimum.value }));
    pts.sort((a, b) => a.x - b.x);
    if (!pts.length) return null;
    return {
      x_label: '|F_ax| intermediate shaft [N]', y_label: 'J [-]', width, height, y_from_zero: true,
      series: [{ name: `front (${pts.length} points)`, x: pts.map((p) => p.x), y: pts.map((p) => p.y), marker: 'circle', marker_size: 4 }],
      styles: [{ color: S_COLORS[1] }],
    };
  }

  drawVisible() {
    if (!this.charts.length || /** @type {HTMLElement | null} */ (this.root.closest('[role="tabpanel"]'))?.hidden || this.$('#opt-body').hidden) return;
    const todo = this.charts.filter((v) => v.data && !v.current && !v.container.closest('figure').hidden);
    try {
      drawCharts(todo);
    } catch (e) {
      this.charts[0].onError?.(e);
    }
    this.root.dataset.plotted = String(this.charts.filter((v) => v.data && v.current).length);
  }

  /** Load the optimum into the form: the run's parameters with the optimum's values. */
  loadOptimum() {
    const res = this.result;
    const r = res?.report;
    if (!r || !this.loadParams || !this.core) return;
    let p;
    try {
      p = this.designParams(res, r.optimum.x);
    } catch (e) {
      this.$('#opt-error').hidden = false;
      this.$('#opt-error').textContent = `Could not load the optimum: ${e?.message ?? e}`;
      return;
    }
    p.dynamics = structuredClone(res.params.dynamics); // sweep_point_params turns the time series off: keep the form's
    this.loadParams(p);
    this.root.dataset.loaded = 'optimum';
    this.$('#opt-loaded').textContent = `Loaded the optimum (${res.request.bounds.map((b, i) => `${b.parameter} = ${formatSig(r.optimum.x[i], 6)}`).join(', ')}) into the form.`;
  }

  // ---- export --------------------------------------------------------------------------------

  export(format) {
    const refuse = this.exportBlocker();
    const msg = this.$('#opt-export-msg');
    exportMessage(msg, refuse);
    if (refuse) return;
    const res = this.result;
    const r = res.report;
    const prov = this.#provenance(format === 'json' ? 'optimiser report' : 'optimiser history');
    if (format === 'json') {
      const data = res.front ? { ...r, pareto: res.front } : r;
      download(fileName('optimize', res.computed_at, 'json'), 'application/json', jsonText(prov, data));
      return;
    }
    const header = ['evaluation', ...res.request.bounds.map((b) => `${b.parameter} [${OPT_PARAMETERS[b.parameter]?.unit ?? ''}]`), 'J [-]', 'best J so far [-]', 'feasible', 'error'];
    let so = Infinity;
    const rows = r.history.map((h) => {
      so = Math.min(so, h.value);
      return [h.evaluation, ...h.x, h.value, so, h.feasible, h.error ?? null];
    });
    download(fileName('optimize-history', res.computed_at, 'csv'), 'text/csv', csvText(prov, `geardyn optimize (${res.request.objective}) history of every evaluation`, header, rows));
  }
}
