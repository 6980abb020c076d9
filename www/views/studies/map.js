// The Studies design map: any two of the core's map axes (β of both stages or of one, face widths,
// pinion profile shifts, tip relief amount and length per stage, input speed and torque: the
// names, units and default ranges of `geardyn map --x NAME=…`, from the wasm map_axes) over a
// grid, every cell an independent dynamics run on the worker pool (www/pool.js), streamed into a
// heat map of one measure (www/map.js MAP_MEASURES, the CLI's `--measure` set: τ, ΔK, STE p2p, DTE
// 1×, RMS F_n / F_x / F_z, K_v per stage, and the intermediate shaft's net axial force). The plan
// is the core's (wasm map_plan: overlapping or unknown axes, empty ranges, > 10,000 cells are its
// typed errors, shown before any work). STE p2p needs the LTCA of each cell (wasm map_ste_p2p in
// the worker): it runs only with "STE p2p (LTCA)" ticked.
//
// Cells whose design is invalid (the core's typed error) are grey-hatched and keep their error in
// the tooltip; cells that violate a constraint (min ε_γ, max |F_a| on the intermediate shaft: the
// CLI optimiser's constraints) keep their colour under a cross-hatch; the optimum (argmin over the
// feasible cells, first in y-major order on ties) and the feasible cell of least τ (the seed's
// rule) are marked; a click on a cell loads that design into the form. Exports: JSON in the shape
// of `geardyn map --json` (cells[] of {x, y, measures, error}, `measures` the core's
// DesignMeasures instead of the whole report) and CSV (one row per cell), with the provenance of
// every export (www/export.js).
//
// Drawn twice: as a heat-map chart (the Rust chart module's heat-map kind, src/plot/heatmap.rs:
// missing cells hatched, `flagged` cells cross-hatched, the marks labelled points) and as a
// coloured HTML grid (a <table>: one row per y value, one column per x value). Memory: the workers
// return only each cell's measures (a dozen numbers), never a report, so a 10,000-cell map holds
// ~10,000 small objects.

import { formatSig } from '../../units.js';
import { SWEEP_PARAMETERS } from '../../sweep.js';
import { MAP_AXES, MAP_MEASURES, mapPlan, cellXY, measureValue, mapOptimum, minTauCell, checkConstraints, violations } from '../../map.js';
import { poolFree } from './common.js';
import { el } from '../view.js';
import { ChartView, drawCharts } from '../../results.js';
import { csvText, jsonText, download, fileName, exportMessage } from '../../export.js';

const CHUNK_STEPS = 2000;

// Viridis (matplotlib, CC0) at 9 stops: low (best) = dark purple, high = yellow.
const VIRIDIS = ['#440154', '#472d7b', '#3b528b', '#2c728e', '#21918c', '#28ae80', '#5ec962', '#addc30', '#fde725'];

function colourOf(t) {
  const u = Math.max(0, Math.min(1, t)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(u));
  const f = u - i;
  const a = VIRIDIS[i];
  const b = VIRIDIS[i + 1];
  const ch = (h, k) => parseInt(h.slice(1 + 2 * k, 3 + 2 * k), 16);
  const c = [0, 1, 2].map((k) => Math.round(ch(a, k) + (ch(b, k) - ch(a, k)) * f));
  return `rgb(${c.join(',')})`;
}

const describeError = (e) => `${e?.kind ?? 'Error'}${e?.parameter ? ` (${e.parameter})` : ''}: ${e?.message ?? ''}`;

export class MapStudy {
  /**
   * @param {object} o
   * @param {HTMLElement} o.root  the map section
   * @param {() => import('../../pool.js').WorkerPool} o.pool
   * @param {() => string | null} o.busy  the other Studies run that holds the pool ('sweep above', …), or null
   * @param {() => {params: object, errors: object[]}} o.readInput
   * @param {any} o.core  the wasm module (sweep_point_params, map_axes, map_plan, version)
   * @param {((params: object) => void) | null} o.loadParams  loads a parameter set into the form
   * @param {((spec: object) => any) | null} [o.draw]  ChartHandle maker (null: the grid only)
   * @param {(err: Error) => void} [o.onChartError]
   */
  constructor({ root, pool, busy, readInput, core, loadParams, draw = null, onChartError = () => {} }) {
    this.root = root;
    this.getPool = pool;
    this.busy = busy;
    this.readInput = readInput;
    this.core = core;
    this.loadParams = loadParams;
    this.$ = (s) => root.querySelector(s);
    this.map = null;
    this.running = null;
    const axisDefaults = { x: 'beta_stage1_deg', y: 'beta_stage2_deg' };
    for (const axis of ['x', 'y']) {
      const sel = this.$(`#map-${axis}-param`);
      for (const [k, p] of Object.entries(MAP_AXES)) sel.append(new Option(`${p.symbol} — ${p.name}`, k, k === axisDefaults[axis], k === axisDefaults[axis]));
      sel.addEventListener('change', () => {
        const d = this.#axisInfo(sel.value);
        this.$(`#map-${axis}-start`).value = String(d.start);
        this.$(`#map-${axis}-end`).value = String(d.end);
        this.$(`#map-${axis}-step`).value = String(d.step);
        this.#setupChanged();
      });
    }
    const ms = this.$('#map-measure');
    for (const [k, m] of Object.entries(MAP_MEASURES)) ms.append(new Option(`${m.symbol} [${m.unit}] — ${m.label}`, k, k === 'dte_amplitude_1x', k === 'dte_amplitude_1x'));
    ms.addEventListener('change', () => {
      this.$('#map-stage').disabled = !MAP_MEASURES[ms.value].stage;
      // STE p2p needs the LTCA per cell: choosing it ticks the box (the next run computes it)
      if (MAP_MEASURES[ms.value].ltca && !this.$('#map-ste').checked) {
        this.$('#map-ste').checked = true;
        this.#setupChanged();
      }
      this.render();
    });
    this.$('#map-stage').addEventListener('change', () => this.render());
    this.$('#map-form').addEventListener('submit', (e) => e.preventDefault());
    this.$('#map-form').addEventListener('input', (e) => {
      const d = /** @type {HTMLElement} */ (e.target).dataset;
      if (d.map) this.#setupChanged();
      if (d.mapConstraint) this.#constraintsChanged();
    });
    this.$('#map-ste').addEventListener('change', () => this.#setupChanged());
    this.$('#map-run').addEventListener('click', () => this.run());
    this.$('#map-cancel').addEventListener('click', () => this.cancel());
    this.$('#map-export-json').addEventListener('click', () => this.exportMap('json'));
    this.$('#map-export-csv').addEventListener('click', () => this.exportMap('csv'));
    this.grid = this.$('#map-grid');
    this.grid.addEventListener('click', (e) => {
      const td = /** @type {HTMLElement | null} */ (/** @type {HTMLElement} */ (e.target).closest('td[data-cell]'));
      if (td) this.load(Number(td.dataset.cell));
    });
    this.grid.addEventListener('keydown', (e) => {
      const td = /** @type {HTMLElement | null} */ (/** @type {HTMLElement} */ (e.target).closest?.('td[data-cell]'));
      if (td && (e.key === 'Enter' || e.key === ' ')) {
        e.preventDefault();
        this.load(Number(td.dataset.cell));
      }
    });
    this.chart = null;
    if (draw) {
      const host = this.$('#map-chart');
      this.chart = new ChartView(host, draw, {
        legend: this.$('#fig-map .legend'),
        ariaLabel: () => `Design map: ${this.#measureText()} over ${this.map ? `${this.#axis(this.map.plan.x.parameter).name} and ${this.#axis(this.map.plan.y.parameter).name}` : 'two parameters'}; grey-hatched cells are invalid designs, cross-hatched cells violate a constraint`,
        spec: (d, w, h) => this.#heatSpec(d, w, h),
        aspect: 0.62,
        minHeight: 260,
        maxHeight: 460,
      });
      this.chart.onError = onChartError;
      // A click on a cell loads its design (the chart's readout names the cell under the cursor).
      host.addEventListener('click', (e) => {
        const cv = host.querySelector('canvas');
        if (!cv || !this.chart.handle || !this.map) return;
        const r = cv.getBoundingClientRect();
        const c = this.chart.handle.readout(e.clientX - r.left, e.clientY - r.top)?.cell;
        if (c) this.load(c.iy * this.map.plan.x.values.length + c.ix);
      });
    }
    for (const axis of ['x', 'y']) {
      // the initial ranges: the core's defaults for the base design (β: 9…24° step 3)
      const d = this.#axisInfo(this.$(`#map-${axis}-param`).value);
      this.$(`#map-${axis}-start`).value = String(d.start);
      this.$(`#map-${axis}-end`).value = String(d.end);
      this.$(`#map-${axis}-step`).value = String(d.step);
    }
    this.#setupChanged();
    this.#constraintsChanged();
  }

  /** Labels of an axis with the core's unit. */
  #axis(parameter) {
    const p = MAP_AXES[parameter];
    const unit = this.units?.[parameter] ?? p.unit;
    return { ...p, unit, bracket: unit || '-' };
  }

  /**
   * The core's unit, base value and default range of an axis for the form's parameter set (wasm
   * map_axes); the sweep's defaults when the module has no map_axes or the form is invalid.
   */
  #axisInfo(parameter) {
    let info = null;
    if (typeof this.core?.map_axes === 'function') {
      try {
        const list = this.core.map_axes(this.readInput().params);
        this.units = Object.fromEntries(list.map((a) => [a.parameter, a.unit]));
        info = list.find((a) => a.parameter === parameter) ?? null;
      } catch {
        info = null; // an invalid form: keep the fields' values
      }
    }
    const fallback = SWEEP_PARAMETERS[parameter]?.defaults;
    if (info) return info;
    if (fallback) return fallback;
    const now = (k) => Number(this.$(`#map-${k}`)?.value);
    return { start: now('x-start'), end: now('x-end'), step: now('x-step') };
  }

  #measureText() {
    const m = MAP_MEASURES[this.$('#map-measure').value];
    return `${m.symbol}${m.stage ? ` of stage ${Number(this.$('#map-stage').value) + 1}` : ''}`;
  }

  /** The heat-map chart spec of the map: values in display units, null = no value (hatched). */
  #heatSpec(d, width, height) {
    const { map, measure, s, best, minTau, flagged } = d;
    const m = MAP_MEASURES[measure];
    const px = this.#axis(map.plan.x.parameter);
    const py = this.#axis(map.plan.y.parameter);
    const values = map.cells.map((c) => {
      const v = measureValue(c, measure, s);
      return v === null ? null : v * m.f;
    });
    const points = [];
    const same = best && minTau && best.index === minTau.index;
    if (best) {
      const { x, y } = cellXY(map.plan, best.index);
      points.push({ x, y, label: same ? 'optimum ★ = min τ' : 'optimum ★', kind: 'optimum' });
    }
    if (minTau && !same) {
      const { x, y } = cellXY(map.plan, minTau.index);
      points.push({ x, y, label: 'min τ', kind: 'min_tau' });
    }
    return {
      x_label: `${px.symbol} [${px.bracket}]`,
      y_label: `${py.symbol} [${py.bracket}]`,
      series: [],
      width,
      height,
      heatmap: { x: map.plan.x.values, y: map.plan.y.values, values, value_label: `${m.symbol}${m.stage ? ` stage ${s + 1}` : ''} [${m.unit}]`, points, flagged },
    };
  }

  /** Redraw the chart (visible only). */
  drawVisible() {
    if (!this.chart || !this.chart.data || this.chart.current || /** @type {HTMLElement | null} */ (this.root.closest('[role="tabpanel"]'))?.hidden || this.$('#map-body').hidden) return;
    try {
      drawCharts([this.chart]);
    } catch (e) {
      this.chart.onError?.(e);
    }
    this.root.dataset.plotted = String(this.chart.revision);
  }

  /**
   * {plan, ste} or {error: {axis, field, message}} from the set-up fields: the core's plan (wasm
   * map_plan, its typed error naming `--x…`/`--y…`) when the module has it, else www/map.js mapPlan.
   */
  #readSetup() {
    const text = (a, k) => this.$(`#map-${a}-${k}`).value.trim();
    const ste = this.$('#map-ste').checked;
    if (typeof this.core?.map_plan === 'function') {
      // an empty field is NaN (the core's NotFinite error names it), not Number('') = 0
      const num = (a, k) => (text(a, k) === '' ? NaN : Number(text(a, k)));
      const args = (a) => [this.$(`#map-${a}-param`).value, num(a, 'start'), num(a, 'end'), num(a, 'step')];
      try {
        const [xp, xs, xe, xd] = args('x');
        const [yp, ys, ye, yd] = args('y');
        const plan = this.core.map_plan(xp, xs, xe, xd, yp, ys, ye, yd);
        return { plan, ste };
      } catch (e) {
        const name = String(e?.parameter ?? '');
        const axis = name.startsWith('--y') ? 'y' : 'x';
        return { error: { axis, field: name.replace(/^--[xy]\.?/, '') || 'parameter', message: String(e?.message ?? e), kind: e?.kind ?? 'Error', parameter: name } };
      }
    }
    const axis = (a) => ({ parameter: this.$(`#map-${a}-param`).value, start: Number(text(a, 'start')), end: Number(text(a, 'end')), step: Number(text(a, 'step')) });
    const plan = mapPlan(axis('x'), axis('y'));
    return plan.error ? { error: plan.error } : { plan, ste };
  }

  #setupChanged() {
    const s = this.#readSetup();
    const box = this.$('#err-map');
    box.hidden = !s.error;
    box.textContent = s.error ? `${s.error.axis} axis${s.error.kind ? ` — ${s.error.kind}` : ` ${s.error.field}`}: ${s.error.message}` : ''; // the core's message names the field
    this.root.dataset.setupError = s.error ? String(s.error.kind ?? 'error') : '';
    for (const a of ['x', 'y']) this.$(`#map-${a}-unit`).textContent = this.#axis(this.$(`#map-${a}-param`).value).unit;
    this.$('#map-count').textContent = s.error ? '' : `${s.plan.x.values.length} × ${s.plan.y.values.length} = ${s.plan.x.values.length * s.plan.y.values.length} cells`;
    this.refreshStale();
  }

  /** The constraints of the fields (empty = none) or {error}. */
  #readConstraints() {
    const num = (id) => {
      const t = this.$(id).value.trim();
      return t === '' ? null : Number(t);
    };
    return checkConstraints({ min_eps_gamma: num('#map-min-eps-gamma'), max_axial_force_n: num('#map-max-axial') });
  }

  #constraintsChanged() {
    const c = this.#readConstraints();
    const box = this.$('#err-map-constraints');
    box.hidden = !c.error;
    box.textContent = c.error ? c.error.message : '';
    if (!c.error) this.constraints = c.constraints;
    this.render();
  }

  refreshStale() {
    if (!this.map) return;
    const { params } = this.readInput();
    const s = this.#readSetup();
    const stale = s.error || JSON.stringify({ params, plan: s.plan, ste: s.ste }) !== this.map.key;
    this.root.dataset.stale = stale ? 'true' : 'false';
    this.$('#map-stale').hidden = !stale;
  }

  run() {
    if (this.running) return;
    const err = this.$('#map-error');
    if (!poolFree(this.busy, err)) return;
    const { params, errors } = this.readInput();
    const s = this.#readSetup();
    if (errors.length || s.error) {
      err.hidden = false;
      err.textContent = s.error ? `Fix the map set-up first: ${this.$('#err-map').textContent}` : 'Fix the marked inputs first: the map starts from a valid parameter set.';
      return;
    }
    const { plan, ste } = s;
    const n = plan.x.values.length * plan.y.values.length;
    const map = { key: JSON.stringify({ params, plan, ste }), params, plan, ste, cells: new Array(n).fill(null), cancelled: false, computed_at: new Date().toISOString(), cell_ms: 0, ste_ms: 0, timed: 0 };
    this.map = map;
    const tasks = Array.from({ length: n }, (_, i) => {
      const { x, y } = cellXY(plan, i);
      return { params, axes: [[plan.x.parameter, x], [plan.y.parameter, y]], spectra: 'off', measures: true, ste, chunk_steps: CHUNK_STEPS };
    });
    const pool = this.getPool();
    const t0 = performance.now();
    const job = pool.run(tasks, {
      onProgress: (p) => {
        if (this.running?.map !== map || this.running.cancelling) return;
        this.#bar(p.fraction, `${p.done} of ${n} cells · overall ${Math.floor(p.fraction * 100)} % · ${p.running.length} running on ${pool.size} worker${pool.size === 1 ? '' : 's'}`);
      },
      onPoint: (index, point, msg) => {
        if (this.map !== map) return;
        const cell = { measures: point.measures ?? null, error: point.error ?? null };
        if (ste && !point.error) {
          cell.ste_p2p_m = point.ste_p2p_m ?? null;
          if (point.ste_error) cell.ste_error = point.ste_error;
        }
        map.cells[index] = cell;
        if (typeof msg?.elapsed_ms === 'number' && !point.error) {
          map.cell_ms += msg.elapsed_ms;
          map.ste_ms += typeof point.ste_ms === 'number' ? point.ste_ms : 0;
          map.timed += 1;
        }
        this.root.dataset.cellsDone = String(Number(this.root.dataset.cellsDone) + 1);
        this.#schedule();
      },
    });
    this.running = { job, map, cancelling: false };
    this.root.dataset.state = 'running';
    this.root.dataset.cellsDone = '0';
    this.$('#map-run').disabled = true;
    this.$('#map-cancel').disabled = false;
    this.$('#map-body').hidden = false;
    exportMessage(this.$('#map-export-msg'), null);
    this.#build(map);
    this.refreshStale();
    this.#bar(0, `Starting ${n} cells on ${pool.size} worker${pool.size === 1 ? '' : 's'}…`);
    job.promise.then((r) => {
      this.running = null;
      map.cancelled = r.cancelled;
      map.elapsed_ms = performance.now() - t0;
      this.$('#map-run').disabled = false;
      this.$('#map-cancel').disabled = true;
      this.render();
      const bad = map.cells.filter((c) => c && c.error).length;
      const done = map.cells.filter(Boolean).length;
      const secs = (map.elapsed_ms / 1000).toFixed(2);
      const cost = map.timed ? ` · ${(map.cell_ms / map.timed).toFixed(0)} ms per valid cell${ste ? `, of which STE p2p (LTCA) ${(map.ste_ms / map.timed).toFixed(0)} ms` : ''}` : '';
      this.#bar(done / n, r.cancelled ? `Cancelled after ${done} of ${n} cells (${secs} s)` : `Done: ${n} cells${bad ? `, ${bad} invalid` : ''} in ${secs} s on ${pool.size} worker${pool.size === 1 ? '' : 's'}${cost}`);
      this.root.dataset.state = r.cancelled ? 'cancelled' : 'done';
      performance.measure('geardyn:map', { start: t0, detail: { cells: n, done, workers: pool.size, cancelled: r.cancelled, ste, cell_ms: map.timed ? map.cell_ms / map.timed : null, ste_ms: map.timed ? map.ste_ms / map.timed : null } });
    });
  }

  cancel() {
    if (!this.running || this.running.cancelling) return;
    this.running.cancelling = true;
    this.$('#map-cancel').disabled = true;
    this.$('#map-progress .ptext').textContent = 'Cancelling…';
    this.running.job.cancel();
  }

  #bar(f, text) {
    const span = /** @type {HTMLElement} */ (this.$('#map-progress .bar > span'));
    const v = Math.max(0, Math.min(1, Number.isFinite(f) ? f : 0));
    span.style.width = `${(v * 100).toFixed(1)}%`;
    span.parentElement.setAttribute('aria-valuenow', (v * 100).toFixed(0));
    this.$('#map-progress .ptext').textContent = text;
  }

  /** Re-render on the next frame, at most every 150 ms (a 10,000-cell chart takes a while to draw). */
  #schedule() {
    if (this.pending) return;
    this.pending = true;
    const wait = Math.max(0, 150 - (performance.now() - (this.lastRender ?? 0)));
    setTimeout(() => requestAnimationFrame(() => {
      this.pending = false;
      this.lastRender = performance.now();
      this.render();
    }), wait);
  }

  /** The grid's cells: one <td> per cell, rows from the largest y at the top. */
  #build(map) {
    const { plan } = map;
    const nx = plan.x.values.length;
    const ny = plan.y.values.length;
    const px = this.#axis(plan.x.parameter);
    const py = this.#axis(plan.y.parameter);
    const size = Math.max(6, Math.min(44, Math.floor(640 / nx)));
    const labels = size >= 30;
    this.grid.innerHTML = '';
    this.grid.style.setProperty('--cell', `${size}px`);
    this.grid.classList.toggle('small', !labels);
    const t = el('table', { class: 'heat', id: 'map-table' });
    t.append(el('caption', {}, `${py.symbol} [${py.bracket}] ↑ · ${px.symbol} [${px.bracket}] → · click a cell to load its design`));
    const body = el('tbody');
    this.tdOf = new Array(nx * ny);
    for (let iy = ny - 1; iy >= 0; iy--) {
      const tr = el('tr');
      tr.append(el('th', { scope: 'row', class: 'y' }, formatSig(plan.y.values[iy], 5)));
      for (let ix = 0; ix < nx; ix++) {
        const i = iy * nx + ix;
        const td = el('td', { 'data-cell': String(i), 'data-state': 'pending', tabindex: labels ? '0' : null });
        this.tdOf[i] = td;
        tr.append(td);
      }
      body.append(tr);
    }
    const foot = el('tr', { class: 'xaxis' });
    foot.append(el('th', {}, ''));
    const every = Math.max(1, Math.ceil(nx / 16));
    plan.x.values.forEach((x, ix) => foot.append(el('th', { scope: 'col', class: 'x' }, ix % every === 0 ? formatSig(x, 5) : '')));
    body.append(foot);
    t.append(body);
    this.grid.append(t);
    this.labels = labels;
    this.render();
  }

  /** What to show now: measure, stage, constraints, the marks. */
  #view() {
    const map = this.map;
    const measure = this.$('#map-measure').value;
    const s = Number(this.$('#map-stage').value);
    const m = MAP_MEASURES[measure];
    const constraints = this.constraints ?? null;
    const best = mapOptimum(map.cells, measure, s, constraints);
    const minTau = minTauCell(map.cells, m.stage ? s : null, constraints);
    return { map, measure, s, m, constraints, best, minTau };
  }

  /**
   * Colour every cell by the chosen measure (range over the cells done), hatch the invalid ones,
   * cross-hatch the constraint violations, mark the optimum and the minimum-τ cell.
   */
  render() {
    const map = this.map;
    if (!map || !this.tdOf) return;
    const { measure, s, m, constraints, best, minTau } = this.#view();
    let lo = Infinity;
    let hi = -Infinity;
    for (const c of map.cells) {
      const v = measureValue(c, measure, s);
      if (v !== null) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
    }
    const px = this.#axis(map.plan.x.parameter);
    const py = this.#axis(map.plan.y.parameter);
    const f = (v) => formatSig(v * m.f, 4);
    const flagged = new Array(map.cells.length).fill(false);
    let nViolating = 0;
    let nInvalid = 0;
    map.cells.forEach((c, i) => {
      const td = this.tdOf[i];
      const { x, y } = cellXY(map.plan, i);
      const at = `${px.symbol} = ${formatSig(x, 6)} ${px.unit}, ${py.symbol} = ${formatSig(y, 6)} ${py.unit}`;
      td.classList.toggle('optimum', best?.index === i);
      td.classList.toggle('min-tau', minTau?.index === i);
      td.classList.remove('violates');
      if (!c) {
        td.dataset.state = this.running?.map === map ? 'pending' : 'not-run';
        td.style.background = '';
        td.textContent = '';
        td.title = `${at}: ${td.dataset.state === 'pending' ? 'queued' : 'not run'}`;
        return;
      }
      if (c.error) {
        nInvalid += 1;
        td.dataset.state = 'error';
        td.style.background = '';
        td.textContent = this.labels ? '✕' : '';
        td.title = `${at}: invalid design — ${describeError(c.error)}`;
        return;
      }
      const viol = violations(c, constraints);
      if (viol.length) {
        flagged[i] = true;
        nViolating += 1;
        td.classList.add('violates');
      }
      td.dataset.violates = viol.map((v) => v.constraint).join(' ');
      const v = measureValue(c, measure, s);
      td.dataset.state = v === null ? 'empty' : 'done';
      td.dataset.value = v === null ? '' : String(v);
      const t = hi > lo ? (v - lo) / (hi - lo) : 0.5;
      td.style.background = v === null ? '' : colourOf(t);
      td.style.color = t > 0.6 ? '#111' : '#fff';
      const shown = v === null ? '—' : formatSig(v * m.f, 3);
      td.textContent = this.labels ? shown : '';
      const why = v === null && m.ltca ? (c.ste_error ? ` (LTCA: ${describeError(c.ste_error)})` : map.ste ? '' : ' (not computed: tick “STE p2p (LTCA)” and run again)') : '';
      const vtext = viol.map((q) => (q.constraint === 'min_eps_gamma' ? `ε_γ of stage ${q.stage + 1} = ${formatSig(q.value, 4)} < ${q.limit}` : `|F_a| = ${formatSig(Math.abs(q.value), 4)} N > ${q.limit} N`)).join('; ');
      td.title = `${at}: ${m.symbol}${m.stage ? ` (stage ${s + 1})` : ''} = ${shown} ${m.unit}${why}${c.measures?.outcome && c.measures.outcome !== 'Completed' ? ` · run ${c.measures.outcome}` : ''}${vtext ? ` · violates: ${vtext}` : ''}${best?.index === i ? ' · optimum' : ''}${minTau?.index === i ? ' · least τ' : ''}`;
    });
    this.root.dataset.violating = String(nViolating);
    const legend = this.$('#map-legend');
    if (Number.isFinite(lo)) {
      legend.innerHTML = '';
      legend.append(
        el('span', { class: 'lo' }, `${f(lo)}`),
        el('span', { class: 'ramp', style: `background: linear-gradient(to right, ${VIRIDIS.join(', ')})` }),
        el('span', { class: 'hi' }, `${f(hi)} ${m.unit}`),
        el('span', { class: 'hatch-key' }, `<span class="swatch-hatch" aria-hidden="true"></span> invalid design (typed error${nInvalid ? `: ${nInvalid}` : ''})`),
        el('span', { class: 'violate-key' }, `<span class="swatch-violate" aria-hidden="true"></span> violates a constraint (${nViolating})`),
      );
    } else legend.textContent = '';
    if (this.chart) {
      this.chart.set({ map, measure, s, best, minTau, flagged });
      this.drawVisible();
    }
    const where = (i) => {
      const { x, y } = cellXY(map.plan, i);
      return `${px.symbol} = ${formatSig(x, 6)} ${px.unit}, ${py.symbol} = ${formatSig(y, 6)} ${py.unit}`;
    };
    const opt = this.$('#map-optimum');
    const soFar = this.running?.map === map ? ', so far' : '';
    const feas = constraints && (constraints.min_eps_gamma !== null || constraints.max_axial_force_n !== null) ? ' feasible' : '';
    if (best) {
      const tauPart = minTau ? (minTau.index === best.index
        ? ' The seed’s rule agrees: it is also the cell of least τ.'
        : ` The seed’s rule (least ${m.stage ? `τ of stage ${s + 1}` : 'τ₁ + τ₂'}${feas ? ', feasible' : ''}) picks another cell: ${where(minTau.index)} (τ = ${formatSig(minTau.value, 4)}, ${m.symbol} = ${(() => { const v = measureValue(map.cells[minTau.index], measure, s); return v === null ? '—' : `${f(v)} ${m.unit}`; })()}; dashed outline).`) : '';
      opt.textContent = `Optimum (smallest ${m.symbol}${m.stage ? ` of stage ${s + 1}` : ''}${soFar})${feas ? ' among the feasible cells' : ''}: ${f(best.value)} ${m.unit} at ${where(best.index)} (outlined) — click it to load that design.${tauPart}`;
      opt.dataset.cell = String(best.index);
    } else {
      opt.textContent = map.cells.some(Boolean) ? `No${feas} cell has a value of ${m.symbol}${soFar}.` : '';
      delete opt.dataset.cell;
    }
    if (minTau) opt.dataset.minTau = String(minTau.index);
    else delete opt.dataset.minTau;
  }

  /** Load cell i's design into the form: the map's parameters with the cell's two values. */
  load(i) {
    const map = this.map;
    if (!map || !this.loadParams || !this.core) return;
    const { x, y } = cellXY(map.plan, i);
    let p;
    try {
      p = this.core.sweep_point_params(this.core.sweep_point_params(map.params, map.plan.x.parameter, x), map.plan.y.parameter, y);
    } catch (e) {
      this.$('#map-error').hidden = false;
      this.$('#map-error').textContent = `Could not load that cell: ${e?.message ?? e}`;
      return;
    }
    p.dynamics = structuredClone(map.params.dynamics); // sweep_point_params turns the time series off: keep the form's
    this.loadParams(p);
    this.root.dataset.loaded = String(i);
    this.$('#map-loaded').textContent = `Loaded ${this.#axis(map.plan.x.parameter).symbol} = ${formatSig(x, 6)}, ${this.#axis(map.plan.y.parameter).symbol} = ${formatSig(y, 6)} into the form.`;
  }

  // ---- export --------------------------------------------------------------------------------

  /** Null when the map can be exported, else why not. */
  exportBlocker() {
    if (!this.map) return 'Nothing to export yet: run a map first.';
    if (this.running?.map === this.map) return 'Not exported: the map is still running (wait for it or cancel it).';
    if (this.root.dataset.stale === 'true') return 'Not exported: the parameters or the map set-up changed since this map was computed. Run it again first.';
    return null;
  }

  #provenance(kind) {
    const { map, measure, s, constraints, best, minTau } = this.#view();
    const done = map.cells.filter(Boolean).length;
    const axis = (a) => ({ parameter: a.parameter, unit: this.#axis(a.parameter).unit, values: a.values });
    return {
      geardyn_version: typeof this.core?.version === 'function' ? this.core.version() : 'unknown',
      computed_at: map.computed_at,
      kind,
      params: map.params,
      extra: {
        map: { x: axis(map.plan.x), y: axis(map.plan.y), cells: map.cells.length, ste_p2p: map.ste },
        status: map.cancelled ? `cancelled after ${done} of ${map.cells.length} cells` : `${done} of ${map.cells.length} cells`,
        constraints,
        shown: { measure, cli_measure: MAP_MEASURES[measure].cli, stage: MAP_MEASURES[measure].stage ? s + 1 : null, optimum_cell: best?.index ?? null, min_tau_cell: minTau?.index ?? null },
      },
    };
  }

  /** JSON (the shape of `geardyn map --json`, measures instead of reports) or CSV (one row per cell). */
  exportMap(format) {
    const refuse = this.exportBlocker();
    exportMessage(this.$('#map-export-msg'), refuse);
    if (refuse) return;
    const map = this.map;
    const { constraints } = this.#view();
    const prov = this.#provenance(format === 'json' ? 'design map' : 'design map (cells)');
    const name = `map-${map.plan.x.parameter}-${map.plan.y.parameter}`;
    if (format === 'json') {
      const data = {
        geardyn_version: prov.geardyn_version,
        x: { parameter: map.plan.x.parameter, values: map.plan.x.values },
        y: { parameter: map.plan.y.parameter, values: map.plan.y.values },
        cells: map.cells.map((c, i) => {
          const { x, y } = cellXY(map.plan, i);
          if (!c) return { x, y, measures: null, error: null, status: map.cancelled ? 'cancelled' : 'not run' };
          const out = { x, y, measures: c.measures ? { ...c.measures } : null, error: c.error };
          if (out.measures) delete out.measures.outcome;
          if (c.measures) out.outcome = c.measures.outcome;
          if (map.ste && !c.error) {
            out.ste_p2p_m = c.ste_p2p_m ?? null;
            if (c.ste_error) out.ste_error = c.ste_error;
          }
          if (!c.error) out.violations = violations(c, constraints);
          return out;
        }),
      };
      download(fileName(name, map.computed_at, 'json'), 'application/json', jsonText(prov, data));
      return;
    }
    const { header, rows } = mapCsvRows(map, constraints, (p) => this.#axis(p));
    download(fileName(name, map.computed_at, 'csv'), 'text/csv', csvText(prov, `geardyn design map over ${map.plan.x.parameter} × ${map.plan.y.parameter}`, header, rows));
  }
}

/**
 * The CSV table of a map: one row per cell (y-major), the two axis values, every measure per stage
 * (SI, the unit in the column name), ε_γ, the axial force, the outcome, the constraints violated
 * and an invalid design's typed error (kind, parameter, message).
 */
export function mapCsvRows(map, constraints, axis = (p) => MAP_AXES[p]) {
  const px = axis(map.plan.x.parameter);
  const py = axis(map.plan.y.parameter);
  /** @type {Array<[string, string, (c: any, s: number) => any]>} */
  const perStage = [
    ['tau', '-', (c, s) => c.measures?.stages?.[s]?.tau],
    ['delta_k', 'N/m', (c, s) => c.measures?.stages?.[s]?.delta_k_n_per_m],
    ['ste_p2p', 'm', (c, s) => c.ste_p2p_m?.[s]],
    ['dte_amplitude_1x', 'm', (c, s) => c.measures?.stages?.[s]?.dte_amplitude_1x_m],
    ['rms_mesh_force_n', 'N', (c, s) => c.measures?.rms_mesh_force_n?.[s]],
    ['rms_dynamic_force_x', 'N', (c, s) => c.measures?.stages?.[s]?.rms_dynamic_force_x_n],
    ['rms_dynamic_force_z', 'N', (c, s) => c.measures?.stages?.[s]?.rms_dynamic_force_z_n],
    ['kv', '-', (c, s) => c.measures?.kv?.[s]],
    ['eps_gamma', '-', (c, s) => c.measures?.eps_gamma?.[s]],
  ];
  const header = [`${px.csvName ?? map.plan.x.parameter} [${px.csvUnit ?? (px.unit || '-')}]`, `${py.csvName ?? map.plan.y.parameter} [${py.csvUnit ?? (py.unit || '-')}]`, 'cell'];
  for (const [k, u] of perStage) for (const s of [1, 2]) header.push(`${k}_stage${s} [${u}]`);
  header.push('intermediate_shaft_net_axial [N]', 'outcome', 'violates', 'error_kind', 'error_parameter', 'error_message');
  const rows = map.cells.map((c, i) => {
    const { x, y } = cellXY(map.plan, i);
    const row = [x, y, i];
    for (const [, , get] of perStage) for (const s of [0, 1]) row.push(c && !c.error ? get(c, s) ?? null : null);
    const viol = c ? violations(c, constraints).map((v) => (v.stage === undefined ? v.constraint : `${v.constraint}[stage ${v.stage + 1}]`)).join(' ') : '';
    const err = c?.error ?? (c?.ste_error ? { ...c.ste_error, kind: `ste_p2p: ${c.ste_error.kind}` } : null);
    row.push(c?.measures?.intermediate_shaft_axial_n ?? null, c ? c.measures?.outcome ?? null : 'not run', viol, err?.kind ?? null, err?.parameter ?? null, err?.message ?? null);
    return row;
  });
  return { header, rows };
}
