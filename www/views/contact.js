// The Contact tab: loaded tooth contact analysis (LTCA) of both stages, computed in the worker (job
// 'ltca' → the core's ltca(params, request)) from the current parameter set, flank modifications
// and errors included (the Flank inputs of each gear; presets and share links carry them). Shows per
// stage the loaded static transmission error (STE) and its harmonics, the loaded mesh stiffness, the
// peak line load and Hertz pressure and K_Hβ (cards); the STE over the mesh cycle (over the hunting
// period when pitch deviations or runout are set); the Harris map (STE p2p vs torque, 0.1…2 × the
// design torque, the design torque marked); the contact pattern (largest line load over face width ×
// path of contact, a heat map); and the tip-relief study (STE p2p at the design load over relief
// amount × length, both gears of both stages, the minimum marked), which runs on its own button.
//
// Units at the edges only: the core reports SI, the page shows µm, mm, N/mm, MPa and N/µm, the CSV
// files are SI with the unit in the header. What is shown always matches the inputs or is marked
// stale (www/result-slot.js); a stale result is never exported. A position where no contact point
// can carry the load (everything relieved away) is the core's typed NoContact error, shown as such.

import { ChartView, decimate, drawCharts } from '../results.js';
import { formatFixed } from '../units.js';
import { csvText, download, fileName, attachChartExport, exportMessage } from '../export.js';
import { ResultSlot } from '../result-slot.js';
import { sentence } from '../page.js';
import { TabView, el, fin, legendAfter } from './view.js';

const S_COLORS = ['#1F77B4', '#D62728'];
/** Harris map: the design torque times these factors (k/10, k = 1…20: the design torque exactly at 1). */
const HARRIS_FACTORS = Array.from({ length: 20 }, (_, k) => (k + 1) / 10);
const DESIGN_INDEX = 9;

const stagesOf = (r) => (Array.isArray(r?.stages) ? r.stages : []);
/** The STE chart's x range [mesh periods]: the longest period of the stages (a hunting period, else 1). */
const steRange = (stages) => Math.max(1, ...stages.map((st) => (st?.curves && fin(st.mesh_periods) ? st.mesh_periods : 1)));
const periodsText = (n) => (n === 1 ? 'one mesh period' : `${n} mesh periods`);

// Cards: [key, label html, SI → shown factor, unit label, decimals, CSV unit, title]
const CARD_ROWS = [
  ['ste_p2p_m', 'STE p2p', 1e6, 'µm', 4, 'm', 'Peak-to-peak of the loaded static transmission error along the flank normal'],
  ['ste_mean_m', 'STE mean', 1e6, 'µm', 4, 'm', 'Mean loaded static transmission error (mean mesh deflection + separations)'],
  ['ste_harmonics_m.0', 'STE 1×', 1e6, 'µm', 4, 'm', 'One-sided amplitude of the STE at the mesh frequency'],
  ['ste_harmonics_m.1', 'STE 2×', 1e6, 'µm', 4, 'm', 'One-sided amplitude at twice the mesh frequency'],
  ['ste_harmonics_m.2', 'STE 3×', 1e6, 'µm', 4, 'm', 'One-sided amplitude at three times the mesh frequency'],
  ['k_loaded_mean_n_per_m', 'k<sub>loaded</sub> mean', 1e-6, 'N/µm', 1, 'N/m', 'Mean loaded mesh stiffness dF/dδ over the mesh positions'],
  ['max_line_load_n_per_m', 'max line load w', 1e-3, 'N/mm', 1, 'N/m', 'Largest load per unit contact-line length at any point and position'],
  ['max_hertz_pressure_pa', 'max Hertz p<sub>H</sub>', 1e-6, 'MPa', 1, 'Pa', 'Largest Hertz pressure p₀ at any point and position'],
  ['face_load_factor', 'K<sub>Hβ</sub>', 1, '-', 4, '-', 'Face load factor: max / mean of the cycle-mean load per unit face width (ISO 6336-1 definition)'],
  ['min_contact_fraction', 'min contact share', 100, '%', 1, '-', 'Smallest share of the contact points in contact at any position (100 % = full contact)'],
];
/**
 * A stage's STE curve repeated over a longer shown range: at most about this many points (the
 * hunting-period curve's own density, 32 positions per mesh period over 595 periods).
 */
const REPEAT_MAX_POINTS = 20000;

/**
 * The closed curve (x, y) of one period [0, period] (x[0] = 0, the last point the first one again)
 * repeated over [0, range]: the STE is periodic in its stage's period (one mesh period, or the
 * hunting period with pitch deviations or runout), so the copies are the stage's STE over the shown
 * range. When the copies would hold more than REPEAT_MAX_POINTS, each period keeps the min and max
 * of its buckets (www/results.js decimate), so every copy still shows the period's exact extremes.
 */
export function repeatPeriodic(x, y, period, range) {
  if (!(range > period) || x.length < 2) return { x, y };
  const copies = Math.ceil(range / period - 1e-9);
  const one = (x.length - 1) * copies > REPEAT_MAX_POINTS ? decimate(x.slice(0, -1), y.slice(0, -1), Math.max(8, Math.floor(REPEAT_MAX_POINTS / copies))) : { x: x.slice(0, -1), y: y.slice(0, -1) };
  const ox = [];
  const oy = [];
  for (let k = 0; k < copies; k++) {
    for (let i = 0; i < one.x.length; i++) {
      const xi = one.x[i] + k * period;
      if (xi >= range) break;
      ox.push(xi);
      oy.push(one.y[i]);
    }
  }
  // The end of the range: the curve at phase (range mod period), on the full-resolution curve.
  const phase = range - (copies - 1) * period;
  let j = 1;
  while (j < x.length - 1 && x[j] < phase) j++;
  const t = x[j] > x[j - 1] ? (phase - x[j - 1]) / (x[j] - x[j - 1]) : 0;
  ox.push(range);
  oy.push(y[j - 1] + Math.min(1, Math.max(0, t)) * (y[j] - y[j - 1]));
  return { x: ox, y: oy };
}

const valueAt = (st, key) => key.split('.').reduce((o, k) => (o == null ? undefined : o[k]), st);

/** `a:b:step` text in display units → SI values (null when malformed or > 400 values). */
function rangeOf(text, scale) {
  const m = String(text).trim().split(':').map((t) => Number(t.trim()));
  if (m.length !== 3 || !m.every(Number.isFinite) || m[2] <= 0 || m[1] < m[0]) return null;
  const n = Math.floor((m[1] - m[0]) / m[2] + 1e-9) + 1;
  if (n > 400) return null;
  return Array.from({ length: n }, (_, i) => (m[0] + i * m[2]) * scale);
}

export class ContactView extends TabView {
  /** @param {import('./view.js').TabViewOptions} o */
  constructor(o) {
    super(o);
    const { draw } = o;
    const { root, describeInputs } = this;
    this.body = this.$('.ltca-body');
    this.errorBox = this.$('#ltca-error');
    this.status = this.$('#ltca-status');
    this.running = null;
    this.started = false;
    this.slot = new ResultSlot({
      root,
      banner: this.$('#ltca-stale'),
      inputKey: () => this.inputKey(),
      describeInputs,
      staleText: (forWhat) => `Stale — the inputs changed since this analysis. The results below are for the earlier inputs${forWhat ? ` (${forWhat})` : ''}; compute again to update them.`,
      refuse: {
        nothing: 'Nothing to export yet: compute the contact analysis first.',
        changed: 'Not exported: the inputs changed since these results were computed. Compute again first.',
      },
    });
    // The relief study: its own results (inputs + grid), its own stale flag.
    this.reliefSlot = new ResultSlot({
      root: this.$('#ltca-relief'),
      banner: this.$('#ltca-relief-stale'),
      inputKey: () => this.#reliefKey(),
      describeInputs,
      staleText: (forWhat) => `Stale — the inputs or the grid changed since this study${forWhat ? ` (${forWhat})` : ''}; run it again to update it.`,
      refuse: {
        nothing: 'Nothing to export yet: run the relief study first.',
        changed: 'Not exported: the inputs or the grid changed since this study. Run it again first.',
      },
    });
    this.$('#ltca-run').addEventListener('click', () => this.run());
    this.$('#ltca-relief-run').addEventListener('click', () => this.runRelief());
    for (const id of ['#ltca-relief-amounts', '#ltca-relief-lengths']) this.$(id).addEventListener('input', () => this.reliefSlot.refresh());
    this.patternStage = 0;
    this.reliefStage = 0;
    this.$('#ltca-pattern-stage').addEventListener('change', (e) => {
      this.patternStage = Number(/** @type {HTMLSelectElement} */ (e.target).value) || 0;
      this.#redraw([this.plotPattern]);
    });
    this.$('#ltca-relief-stage').addEventListener('change', (e) => {
      this.reliefStage = Number(/** @type {HTMLSelectElement} */ (e.target).value) || 0;
      this.#redraw([this.plotRelief]);
    });
    this.plotSte = new ChartView(this.$('#plot-ltca-ste'), draw, {
      legend: legendAfter(this.$('#plot-ltca-ste')),
      ariaLabel: 'Loaded static transmission error minus its mean, in µm, over the analysed mesh periods, both stages',
      spec: (r, width, height) => this.#steSpec(r, width, height),
    });
    this.plotHarris = new ChartView(this.$('#plot-ltca-harris'), draw, {
      legend: legendAfter(this.$('#plot-ltca-harris')),
      ariaLabel: 'Harris map: STE peak-to-peak in µm over the input torque in N·m, both stages, the design torque marked',
      spec: (r, width, height) => this.#harrisSpec(r, width, height),
    });
    this.plotPattern = new ChartView(this.$('#plot-ltca-pattern'), draw, {
      aspect: 0.62,
      maxHeight: 380,
      ariaLabel: () => `Contact pattern of stage ${this.patternStage + 1}: largest line load in N/mm over face width and path of contact, in mm`,
      spec: (r, width, height) => this.#patternSpec(r, width, height),
    });
    this.plotRelief = new ChartView(this.$('#plot-ltca-relief'), draw, {
      aspect: 0.62,
      maxHeight: 380,
      ariaLabel: () => `Relief study of stage ${this.reliefStage + 1}: STE peak-to-peak in µm over tip-relief length in mm and amount in µm, the minimum marked`,
      spec: (r, width, height) => this.#reliefSpec(r, width, height),
    });
    this.charts = [this.plotSte, this.plotHarris, this.plotPattern];
    const owner = { exportBlocker: () => this.exportBlocker(), chartProvenance: () => this.provenance('ltca') };
    attachChartExport(this.$('#fig-ltca-ste'), this.plotSte, owner, 'ltca-ste');
    attachChartExport(this.$('#fig-ltca-harris'), this.plotHarris, owner, 'ltca-harris');
    attachChartExport(this.$('#fig-ltca-pattern'), this.plotPattern, owner, 'ltca-contact-pattern');
    const reliefOwner = { exportBlocker: () => this.reliefSlot.exportBlocker(), chartProvenance: () => this.#reliefProvenance() };
    attachChartExport(this.$('#fig-ltca-relief'), this.plotRelief, reliefOwner, 'ltca-relief-study');
    this.root.querySelectorAll('button[data-csv]').forEach((b) => b.addEventListener('click', () => this.exportCsv(/** @type {HTMLElement} */ (b).dataset.csv)));
    this.#buildCards();
  }

  // ---- inputs and state ----------------------------------------------------------------------

  inputChanged() {
    this.slot.refresh();
    this.reliefSlot.refresh();
  }

  #grid() {
    const amounts = rangeOf(/** @type {HTMLInputElement} */ (this.$('#ltca-relief-amounts')).value, 1e-6);
    const lengths = rangeOf(/** @type {HTMLInputElement} */ (this.$('#ltca-relief-lengths')).value, 1e-3);
    return amounts && lengths ? { amounts_m: amounts, lengths_m: lengths } : null;
  }

  #reliefKey() {
    const k = this.inputKey();
    const g = this.#grid();
    return k && g ? `${k}|${JSON.stringify(g)}` : null;
  }

  provenance(kind) {
    const r = this.result;
    return { geardyn_version: this.version, computed_at: r.computed_at, kind, params: r.params, extra: { request: r.request } };
  }

  #reliefProvenance() {
    const r = this.reliefSlot.result;
    return { geardyn_version: this.version, computed_at: r.computed_at, kind: 'ltca relief study', params: r.params, extra: { request: r.request } };
  }

  /** The page has its parameters (preset or share link): the tab may compute from now on. */
  start() {
    this.started = true;
    this.drawVisible();
  }

  /** Called when the tab is shown: compute the first time, else draw what is not drawn yet. */
  drawVisible() {
    if (this.root.hidden) return;
    if (!this.result && !this.running && this.started) {
      this.run();
      return;
    }
    this.#redraw(this.charts.filter((c) => c.data && !c.current));
  }

  #redraw(views) {
    if (this.root.hidden) return;
    try {
      drawCharts(views.filter((v) => v.data));
    } catch (e) {
      this.onChartError(e);
    }
  }

  #fail(text) {
    this.errorBox.hidden = false;
    this.errorBox.textContent = text;
  }

  /** A core error: at its field in the form when it has one, and as a sentence here. */
  #coreError(err, what) {
    const at = err?.parameter ? this.showCoreError(err) : null;
    const name = err?.parameter ? `${err.parameter}: ` : '';
    this.#fail(`${what}: ${name}${sentence(String(err?.message ?? err))}${at?.where ? ` (see ${at.where})` : ''}`);
  }

  // ---- runs ----------------------------------------------------------------------------------

  run() {
    const { params, errors } = this.readInput();
    if (errors.length) {
      this.#fail(`Fix the inputs first: ${errors[0].message ?? 'a field is invalid'}.`);
      return null;
    }
    const T = params?.operating?.input_torque_nm;
    const request = { curves: true, torques_nm: fin(T) ? HARRIS_FACTORS.map((f) => T * f) : [] };
    const key = JSON.stringify(params);
    if (this.running) this.calc.cancel(this.running.id);
    this.errorBox.hidden = true;
    this.root.dataset.state = 'running';
    this.status.textContent = 'Computing the loaded tooth contact…';
    const job = this.calc.request('ltca', { params, request });
    this.running = { id: job.id, key };
    const t0 = performance.now();
    return job.promise.then((msg) => {
      if (this.running?.id !== job.id) return;
      this.running = null;
      const env = msg.result;
      if (!env?.ok) {
        this.root.dataset.state = 'error';
        this.status.textContent = 'Not computed';
        this.#coreError(env?.error, 'The contact analysis could not be computed');
        return;
      }
      this.slot.set({ key, params, request, report: env.ok, computed_at: new Date().toISOString(), elapsed_ms: msg.elapsed_ms });
      this.#show(env.ok);
      this.root.dataset.state = 'done';
      this.status.textContent = `Computed in ${Math.round(msg.elapsed_ms ?? performance.now() - t0)} ms (worker): ${env.ok.options.positions} mesh positions × ${env.ok.options.points} points per contact line, 20 loads for the Harris map.`;
    }).catch((e) => {
      if (this.running?.id === job.id) this.running = null;
      this.root.dataset.state = 'error';
      this.#fail(`The contact analysis failed: ${e.message}`);
    });
  }

  runRelief() {
    const { params, errors } = this.readInput();
    const grid = this.#grid();
    const msgBox = this.$('#ltca-relief-status');
    if (errors.length || !grid) {
      msgBox.textContent = errors.length ? 'Fix the inputs first.' : 'The grid reads from:to:step with step > 0, to ≥ from, at most 400 values per axis.';
      return null;
    }
    const key = `${JSON.stringify(params)}|${JSON.stringify(grid)}`;
    const request = { relief_study: grid };
    const box = this.$('#ltca-relief');
    box.dataset.state = 'running';
    msgBox.textContent = `Computing ${grid.amounts_m.length * grid.lengths_m.length} relief cells per stage…`;
    this.$('#ltca-relief-error').hidden = true;
    return this.calc.request('ltca', { params, request }).promise.then((msg) => {
      const env = msg.result;
      if (!env?.ok) {
        box.dataset.state = 'error';
        msgBox.textContent = 'Not computed';
        const err = env?.error;
        const e = this.$('#ltca-relief-error');
        e.hidden = false;
        e.textContent = `The relief study could not be computed: ${err?.parameter ? `${err.parameter}: ` : ''}${sentence(String(err?.message ?? err))}`;
        return;
      }
      this.reliefSlot.set({ key, params, request, report: env.ok, computed_at: new Date().toISOString() });
      this.$('#ltca-relief-body').hidden = false;
      this.plotRelief.set(env.ok);
      this.#redraw([this.plotRelief]);
      this.#showReliefBest(env.ok);
      box.dataset.state = 'done';
      msgBox.textContent = `Computed in ${Math.round(msg.elapsed_ms ?? 0)} ms (worker).`;
    }).catch((e) => {
      box.dataset.state = 'error';
      msgBox.textContent = `The relief study failed: ${e.message}`;
    });
  }

  // ---- display -------------------------------------------------------------------------------

  #buildCards() {
    const box = this.$('#ltca-cards');
    box.innerHTML = '';
    this.cardCells = [];
    for (const s of [0, 1]) {
      const card = el('div', { class: 'card', 'data-stage': String(s) });
      card.append(el('h4', {}, `<span class="swatch s${s + 1}" aria-hidden="true"></span>Stage ${s + 1} <small class="ltca-load"></small>`));
      const dl = el('dl');
      for (const [key, label, f, unit, dec, , title] of CARD_ROWS) {
        const dt = el('dt', { title }, `${label} <span class="unit">[${unit}]</span>`);
        const dd = el('dd', { 'data-stage': String(s), 'data-key': key }, '—');
        this.cardCells.push({ dd, s, key, f, dec });
        dl.append(dt, dd);
      }
      card.append(dl);
      box.append(card);
    }
  }

  #show(report) {
    const stages = stagesOf(report);
    for (const c of this.cardCells) {
      const v = valueAt(stages[c.s], c.key);
      c.dd.textContent = fin(v) ? formatFixed(v * c.f, c.dec) : '—';
      c.dd.dataset.value = fin(v) ? String(v) : '';
    }
    this.$('#ltca-cards').querySelectorAll('.card').forEach((card, s) => {
      const st = stages[s];
      card.querySelector('.ltca-load').textContent = st ? `T₁ ${formatFixed(st.pinion_torque_nm, 1)} N·m · F_n ${formatFixed(st.normal_load_n, 0)} N` : '';
    });
    const hunting = stages.map((st, s) => (st?.mesh_periods > 1 ? `stage ${s + 1}: ${st.mesh_periods} mesh periods (hunting period)` : null)).filter(Boolean);
    const range = steRange(stages);
    const repeated = stages.map((st, s) => (st && st.mesh_periods < range ? `stage ${s + 1}: its ${periodsText(st.mesh_periods)} repeated` : null)).filter(Boolean);
    this.$('#ltca-ste-note').textContent = hunting.length ? `pitch deviations / runout set — ${[...hunting, ...repeated].join(', ')}` : 'one mesh period per stage · mean in the cards';
    this.body.hidden = false;
    for (const v of this.charts) v.set(report);
    this.#redraw(this.charts);
  }

  #steSpec(r, width, height) {
    const stages = stagesOf(r);
    const range = steRange(stages);
    const series = stages.map((st, s) => {
      const c = st.curves;
      if (!c) return { name: `Stage ${s + 1}`, x: [], y: [] };
      const mean = st.ste_mean_m;
      // Close the cycle: the first position again one period (or hunting period) later; a stage
      // with a shorter period than the shown range (no errors: one mesh period) repeats over it.
      const { x, y } = repeatPeriodic([...c.phase, st.mesh_periods], [...c.ste_m, c.ste_m[0]].map((v) => (v - mean) * 1e6), st.mesh_periods, range);
      const repeated = st.mesh_periods < range;
      const name = `Stage ${s + 1} · p2p ${formatFixed(st.ste_p2p_m * 1e6, 4)} µm${repeated ? ` · ${periodsText(st.mesh_periods)}, repeated` : ''}`;
      // A repeated curve is a dense band at this scale: painted under the others.
      return { name, x, y, color: S_COLORS[s], readout: { unit: 'µm' }, ...(repeated ? { z: -1 } : {}) };
    });
    // Each stage in its own mesh periods (the two stages' mesh periods differ in time).
    return { x_label: 'mesh position φ [mesh periods of each stage]', y_label: 'STE − mean [µm]', series, width, height };
  }

  #harrisSpec(r, width, height) {
    const marks = [];
    const series = stagesOf(r).map((st, s) => {
      const h = Array.isArray(st.harris) ? st.harris : [];
      if (h.length > DESIGN_INDEX) marks.push({ series: s, index: DESIGN_INDEX, label: s === 0 ? 'design load' : '', kind: 'design', shape: 'circle' });
      return { name: `Stage ${s + 1}`, x: h.map((p) => p.torque_nm), y: h.map((p) => p.ste_p2p_m * 1e6), color: S_COLORS[s], marker: 'circle', marker_size: 2.5 };
    });
    return { x_label: 'input torque T₁ [N·m]', y_label: 'STE p2p [µm]', series, marks, width, height, y_from_zero: true };
  }

  #patternSpec(r, width, height) {
    const st = stagesOf(r)[this.patternStage];
    const map = st?.curves?.load_map;
    if (!map) return null;
    const nx = map.face_m.length;
    const ny = map.roll_m.length;
    const values = new Array(nx * ny);
    for (let iy = 0; iy < ny; iy++) {
      for (let ix = 0; ix < nx; ix++) {
        const w = map.line_load_n_per_m[ix]?.[iy];
        // 0 = no loaded contact point sampled in that cell: hatched (not the colour of a small load).
        values[iy * nx + ix] = fin(w) && w > 0 ? w * 1e-3 : null;
      }
    }
    return {
      x_label: 'face width position b [mm]',
      y_label: 'path of contact from A [mm]',
      series: [],
      width,
      height,
      heatmap: { x: map.face_m.map((v) => v * 1e3), y: map.roll_m.map((v) => v * 1e3), values, value_label: 'line load w [N/mm]' },
    };
  }

  #reliefSpec(r, width, height) {
    const m = stagesOf(r)[this.reliefStage]?.relief_study;
    if (!m) return null;
    const nx = m.lengths_m.length;
    const ny = m.amounts_m.length;
    const values = new Array(nx * ny);
    for (let iy = 0; iy < ny; iy++) for (let ix = 0; ix < nx; ix++) {
      const v = m.ste_p2p_m[iy]?.[ix];
      values[iy * nx + ix] = fin(v) ? v * 1e6 : null;
    }
    return {
      x_label: 'tip-relief length L_a [mm]',
      y_label: 'tip-relief amount C_a [µm]',
      series: [],
      width,
      height,
      heatmap: {
        x: m.lengths_m.map((v) => v * 1e3),
        y: m.amounts_m.map((v) => v * 1e6),
        values,
        value_label: 'STE p2p [µm]',
        points: fin(m.best_ste_p2p_m) ? [{ x: m.best_length_m * 1e3, y: m.best_amount_m * 1e6, label: 'optimum ★', kind: 'optimum' }] : [],
      },
    };
  }

  #showReliefBest(report) {
    const list = this.$('#ltca-relief-best');
    list.replaceChildren();
    stagesOf(report).forEach((st, s) => {
      const m = st.relief_study;
      if (!m) return;
      const base = m.amounts_m.indexOf(0) >= 0 ? m.ste_p2p_m[m.amounts_m.indexOf(0)][0] : null;
      const li = el('li', { 'data-stage': String(s), 'data-best': String(m.best_ste_p2p_m) });
      li.textContent = `Stage ${s + 1}: minimum STE p2p ${formatFixed(m.best_ste_p2p_m * 1e6, 4)} µm at C_a = ${formatFixed(m.best_amount_m * 1e6, 2)} µm, L_a = ${formatFixed(m.best_length_m * 1e3, 2)} mm`
        + (fin(base) ? ` (unmodified: ${formatFixed(base * 1e6, 4)} µm)` : '');
      list.append(li);
    });
  }

  // ---- exports -------------------------------------------------------------------------------

  /** CSV files: 'stages' (the cards), 'ste' (STE curves), 'harris', 'pattern' (load map), 'relief'. */
  exportCsv(which) {
    const relief = which === 'relief';
    const msg = this.$(relief ? '#ltca-relief-export-msg' : '#ltca-export-msg');
    const refuse = relief ? this.reliefSlot.exportBlocker() : this.exportBlocker();
    exportMessage(msg, refuse);
    if (refuse) return null;
    const r = relief ? this.reliefSlot.result : this.result;
    const prov = relief ? this.#reliefProvenance() : this.provenance(`ltca ${which}`);
    const stages = stagesOf(r.report);
    let header;
    const rows = [];
    if (which === 'stages') {
      header = ['quantity', 'unit', ...stages.map((_, s) => `stage ${s + 1}`)];
      for (const [key, , , , , unit] of CARD_ROWS) rows.push([String(key).replace('.0', '_1x').replace('.1', '_2x').replace('.2', '_3x'), unit, ...stages.map((st) => valueAt(st, key))]);
      rows.push(['pinion_torque_nm', 'N·m', ...stages.map((st) => st.pinion_torque_nm)]);
      rows.push(['normal_load_n', 'N', ...stages.map((st) => st.normal_load_n)]);
      rows.push(['mesh_periods', '-', ...stages.map((st) => st.mesh_periods)]);
    } else if (which === 'ste') {
      header = ['stage', 'phase [mesh periods]', 'ste [m]', 'k_loaded [N/m]', 'face_load_factor [-]'];
      stages.forEach((st, s) => st.curves?.phase.forEach((p, i) => rows.push([s + 1, p, st.curves.ste_m[i], st.curves.k_loaded_n_per_m[i], st.curves.face_load_factor[i]])));
    } else if (which === 'harris') {
      header = ['stage', 'input torque [N·m]', 'pinion torque [N·m]', 'normal load [N]', 'ste_p2p [m]'];
      stages.forEach((st, s) => (st.harris ?? []).forEach((h) => rows.push([s + 1, h.torque_nm, h.pinion_torque_nm, h.normal_load_n, h.ste_p2p_m])));
    } else if (which === 'pattern') {
      header = ['stage', 'face position [m]', 'path of contact from A [m]', 'line load [N/m]'];
      stages.forEach((st, s) => {
        const m = st.curves?.load_map;
        if (!m) return;
        m.face_m.forEach((f, ix) => m.roll_m.forEach((u, iy) => rows.push([s + 1, f, u, m.line_load_n_per_m[ix][iy]])));
      });
    } else if (relief) {
      header = ['stage', 'tip relief amount [m]', 'tip relief length [m]', 'ste_p2p [m]'];
      stages.forEach((st, s) => {
        const m = st.relief_study;
        if (!m) return;
        m.amounts_m.forEach((a, i) => m.lengths_m.forEach((l, j) => rows.push([s + 1, a, l, m.ste_p2p_m[i][j]])));
      });
    } else {
      return null;
    }
    const text = csvText(prov, `geardyn loaded tooth contact: ${which}`, header, rows);
    download(fileName(`ltca-${which}`, r.computed_at, 'csv'), 'text/csv', text);
    return text;
  }
}
