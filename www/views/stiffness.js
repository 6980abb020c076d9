// The "Stiffness & geometry" tab: live. Every edit → read the form (syntax checks) → post the full SI
// parameter set and the TVMS options to the worker as {kind: 'tvms', params, options, with_curves,
// curve_points} → on the reply, show the tables and draw the charts (here, on the main thread) or put
// the typed error next to its field and mark the last valid results stale.
//
// No debounce: at most one job is in flight. An edit while one runs only marks the input dirty; when
// the reply arrives it is dropped (it no longer matches the form) and the newest input is sent at
// once. So a single edit is answered as fast as the worker and the drawing allow, and fast typing
// never queues work. An input identical to the one shown or being computed sends nothing.
//
// Drawing: the charts in the viewport are drawn at once with the tables; the others right after the
// next frame (so what a person looks at is updated first, and every chart is current a frame later).
//
// Timing (performance API): a mark `geardyn:input` at every input event (app.js); per drawn result
// the measures, from the first input it answers, `geardyn:edit→redraw` (tables and the charts in view
// drawn), `geardyn:edit→frame` (the next animation frame after that) and `geardyn:edit→all-charts`
// (the off-screen charts drawn as well). `detail`: {worker_ms, draw_ms, charts: ids drawn at once}.
// `#results[data-charts]` is 'pending' while some chart still shows an older result, else 'current'.
// The first result with every chart drawn sets the mark `geardyn:interactive` (first load →
// interactive, from navigation start).

import {
  GeometryTable, ContactLinePlot, TvmsPlot, TvmsTimePlot, CompliancePlot, TvmsTable, SharesTable, showWarnings, drawCharts,
} from '../results.js';
import { attachChartExport, csvText, jsonText, download, fileName, exportMessage } from '../export.js';
import { curvesTable, geometryTable } from '../stiffness-export.js';
import { $, sentence, setStatus, setInputError, showAppError } from '../page.js';
import { ResultSlot } from '../result-slot.js';
import { inView } from './view.js';

const CURVE_POINTS = 256;

export class StiffnessView {
  /**
   * @param {object} o
   * @param {HTMLElement} o.root  the tab panel (#tab-tvms)
   * @param {import('../form.js').ParamsForm} o.form
   * @param {import('../worker-client.js').CalcWorker} o.calc
   * @param {(spec: object) => any} o.draw  line_chart_svg wrapper
   * @param {string} o.version
   * @param {(err: Error) => void} o.onChartError
   * @param {(on: boolean) => void} o.showForm  show (or hide) the parameter form
   */
  constructor({ root, form, calc, draw, version, onChartError, showForm }) {
    this.root = root;
    this.form = form;
    this.calc = calc;
    this.version = version;
    this.onChartError = onChartError;
    this.showForm = showForm;
    this.results = $('#results');
    this.table = new GeometryTable($('#geometry-table'));
    this.tvmsTable = new TvmsTable($('#tvms-table'));
    this.sharesTable = new SharesTable($('#shares-table'));
    this.warnings = $('#tvms-warnings');
    this.plotL = new ContactLinePlot($('#plot-contact-line'), draw);
    this.plotK = new TvmsPlot($('#plot-tvms'), draw);
    this.plotKt = new TvmsTimePlot($('#plot-tvms-time'), draw);
    this.plotC = new CompliancePlot($('#plot-compliance'), draw);
    this.charts = [this.plotK, this.plotL, this.plotKt, this.plotC];
    for (const c of this.charts) c.onError = onChartError;

    this.staleField = null;
    const staleNote = $('#stale-note');
    // Live: the results follow every valid edit, so they are stale only while the input is invalid
    // (or the worker is gone): `followsKey: false`, the reason comes from setStale.
    this.slot = new ResultSlot({
      root: this.results,
      banner: staleNote,
      text: staleNote.querySelector('.text'),
      inputKey: () => {
        const { params, options, errors } = form.read();
        return errors.length ? null : JSON.stringify([params, options]);
      },
      describeInputs: (p) => form.describeInputs(p),
      followsKey: false,
      staleText: (forWhat, { why, first }) => {
        const tail = forWhat ? `The results below are for the last valid input: ${forWhat}.` : 'The results below are for the last valid input.';
        return first ? `Stale — ${first.where}: ${sentence(first.message)} ${tail}` : `Stale — ${why} ${tail}`;
      },
      refuse: {
        nothing: 'Nothing to export yet.',
        changed: 'Not exported: the inputs changed since this chart was computed (or are invalid).',
      },
    });
    const staleGo = /** @type {HTMLButtonElement} */ (staleNote.querySelector('button'));
    this.staleGo = staleGo;
    staleGo.addEventListener('click', () => {
      showForm(true);
      if (this.staleField) form.focusField(this.staleField);
    });

    /** @type {{id: number, key: string, params: object, inputAt: number | null, superseded: boolean} | null} */
    this.inFlight = null;
    this.dirty = false; // the form changed while a job was in flight
    /** @type {string | null} input whose result (or core error) is on screen */
    this.lastKey = null;
    /** @type {number | null} performance.now() of the first input event not yet answered on screen */
    this.pendingSince = null;
    this.fatal = false;
    this.interactive = false;
    this.laterToken = 0;

    this.#wireExports();
    this.#wireChartOptions();
  }

  /** Mark the shown results stale (or not); `first` = {path, where, message} of the first bad field. */
  setStale(stale, why = '', first = null) {
    if (stale && first) this.showForm(true); // an error at a field: the field must be visible
    this.staleField = first ? first.path : null;
    this.staleGo.hidden = !first;
    this.slot.refresh(stale ? { why, first } : null);
  }

  /** The worker is gone for good (app.js shows why). */
  stopped() {
    this.fatal = true;
    this.inFlight = null;
    setStatus('error', 'Worker failed');
    this.setStale(true, 'the calculation worker stopped.');
  }

  /** An input event: remember when the first unanswered one came (the edit→redraw measures). */
  inputChanged() {
    if (this.pendingSince === null) this.pendingSince = performance.now();
    this.run();
  }

  #render(job, msg) {
    const r = msg.result;
    const form = this.form;
    if (r.error) {
      const { unplaced, first } = form.showErrors([], r.error);
      setInputError(unplaced);
      this.setStale(true, 'the input is not valid.', first);
      setStatus('invalid', 'Invalid input');
      return;
    }
    form.showErrors([], null);
    setInputError('');
    const t0 = performance.now();
    let now;
    try {
      // Charts before tables: plotters measures its labels through the DOM, cheap while the layout
      // is still clean from the last frame.
      now = this.charts.filter(inView);
      for (const c of this.charts) c.set(r.ok);
      drawCharts(now);
      this.table.show(r.ok);
      this.tvmsTable.show(r.ok);
      this.sharesTable.show(r.ok);
      showWarnings(this.warnings, r.ok);
    } catch (e) {
      showAppError(`Could not show the results: ${e.message}`);
      setStatus('error', 'Display error');
      return;
    }
    const t1 = performance.now();
    this.slot.set({ key: job.key, params: job.params, report: r.ok, computed_at: new Date().toISOString() });
    this.setStale(false);
    const ms = typeof msg.elapsed_ms === 'number' && Number.isFinite(msg.elapsed_ms) ? msg.elapsed_ms : null;
    setStatus('ok', ms === null ? 'Up to date' : `Up to date · ${ms < 1 ? '<1' : ms.toFixed(0)} ms`);
    const results = this.results;
    results.dataset.charts = this.charts.every((c) => c.current) ? 'current' : 'pending';
    const detail = { worker_ms: ms, draw_ms: t1 - t0, charts: now.map((c) => c.container.id) };
    if (job.inputAt !== null) performance.measure('geardyn:edit→redraw', { start: job.inputAt, end: t1, detail });
    const allNow = results.dataset.charts === 'current';
    if (allNow && job.inputAt !== null) performance.measure('geardyn:edit→all-charts', { start: job.inputAt, end: t1, detail });
    if (allNow) this.#markInteractive();
    this.#drawLater(job.inputAt, detail, !allNow);
  }

  // First load → interactive: the first result with tables and every chart drawn (performance mark
  // `geardyn:interactive`, its startTime counts from navigation start).
  #markInteractive() {
    if (this.interactive) return;
    this.interactive = true;
    performance.mark('geardyn:interactive');
    document.documentElement.dataset.interactive = 'true';
  }

  // After the next frame: the charts that are not current yet (one pending pass; a newer result
  // replaces it).
  #drawLater(inputAt, detail, pending) {
    const token = ++this.laterToken;
    requestAnimationFrame(() => {
      if (inputAt !== null) performance.measure('geardyn:edit→frame', { start: inputAt, end: performance.now(), detail });
      if (!pending) return;
      setTimeout(() => {
        if (token !== this.laterToken) return;
        try {
          drawCharts(this.charts.filter((c) => !c.current));
        } catch (e) {
          this.onChartError(e);
          return;
        }
        this.results.dataset.charts = 'current';
        this.#markInteractive();
        if (inputAt !== null) performance.measure('geardyn:edit→all-charts', { start: inputAt, end: performance.now(), detail });
      }, 0);
    });
  }

  #send(params, options, key) {
    const job = this.calc.request('tvms', { params, options, with_curves: true, curve_points: CURVE_POINTS });
    const mine = { id: job.id, key, params, inputAt: this.pendingSince, superseded: false };
    this.inFlight = mine;
    setStatus('busy', 'Computing…');
    job.promise.then(
      (msg) => {
        if (this.inFlight !== mine) return;
        this.inFlight = null;
        if (!mine.superseded) {
          this.lastKey = key;
          this.pendingSince = null;
          this.#render(mine, msg);
        }
        if (this.dirty) {
          this.dirty = false;
          this.run();
        }
      },
      (err) => {
        if (this.inFlight !== mine || this.fatal) return;
        this.inFlight = null;
        this.lastKey = null;
        setStatus('error', 'Calculation failed');
        showAppError(`Calculation failed: ${err.message}`);
      },
    );
  }

  /** Compute the form's input unless it is what is shown or being computed. */
  run() {
    if (this.fatal) return;
    const { params, options, errors } = this.form.read();
    if (errors.length) {
      if (this.inFlight) this.inFlight.superseded = true; // its answer is for an older input
      this.dirty = false;
      this.lastKey = null;
      this.pendingSince = null;
      const { first } = this.form.showErrors(errors, null);
      setInputError('');
      this.setStale(true, '', first);
      setStatus('invalid', 'Invalid input');
      return;
    }
    const key = JSON.stringify([params, options]);
    if (this.inFlight) {
      // Back to what is being computed → its answer is wanted after all; else send when it is back.
      this.inFlight.superseded = key !== this.inFlight.key;
      this.dirty = this.inFlight.superseded;
      return;
    }
    if (key === this.lastKey) {
      this.pendingSince = null;
      // Back to the inputs already shown after a superseded answer was dropped: they are current
      // (without this the status stayed "Computing…").
      if ($('#status').dataset.state === 'busy') setStatus('ok', 'Up to date');
      return;
    }
    this.#send(params, options, key);
  }

  /** Draw the charts that hold data but show an older one (the tab was hidden). */
  drawVisible() {
    drawCharts(this.charts.filter((c) => c.data && !c.current));
  }

  // ---- exports -----------------------------------------------------------------------------------

  /** Null when the shown TVMS result can be exported, else why not. */
  exportBlocker() {
    return this.slot.exportBlocker();
  }

  chartProvenance() {
    const shown = this.slot.result;
    return { geardyn_version: this.version, computed_at: shown.computed_at, kind: 'tvms', params: shown.params };
  }

  #wireExports() {
    // Chart exports of the stiffness tab: the shown TVMS result, refused while it is not current.
    attachChartExport($('#fig-tvms'), this.plotK, this, 'tvms-k-phi');
    attachChartExport($('#fig-contact-line'), this.plotL, this, 'contact-line-length');
    attachChartExport($('#fig-tvms-time'), this.plotKt, this, 'tvms-k-t');
    attachChartExport($('#fig-compliance'), this.plotC, this, 'compliance');
    // Data exports of the stiffness tab: curves and geometry as CSV, the whole result as JSON.
    const tvmsExportMsg = $('#tvms-export-msg');
    const exportTvms = (what) => {
      const refuse = this.exportBlocker();
      exportMessage(tvmsExportMsg, refuse);
      if (refuse) return;
      const shown = this.slot.result;
      /** @type {import('../export.js').Provenance} */
      const prov = { ...this.chartProvenance(), kind: `tvms ${what}` };
      if (what === 'json') {
        download(fileName('tvms', shown.computed_at, 'json'), 'application/json', jsonText(prov, shown.report));
        return;
      }
      const { header, rows } = what === 'curves' ? curvesTable(shown.report) : geometryTable(shown.report);
      prov.extra = what === 'curves'
        ? { note: 'each stage over its own mesh period; an empty cell: that curve has no sample at this phase' }
        : { note: 'stage rows fill the stage columns, gear rows the gear columns (gears 1, 2: stage 1 pinion, wheel; 3, 4: stage 2)' };
      const title = what === 'curves' ? 'geardyn mesh stiffness and contact-line curves' : 'geardyn geometry and mesh stiffness';
      download(fileName(`tvms-${what}`, shown.computed_at, 'csv'), 'text/csv', csvText(prov, title, header, rows));
    };
    $('#tvms-export-curves').addEventListener('click', () => exportTvms('curves'));
    $('#tvms-export-geometry').addEventListener('click', () => exportTvms('geometry'));
    $('#tvms-export-json').addEventListener('click', () => exportTvms('json'));
  }

  // ---- chart options -----------------------------------------------------------------------------

  #wireChartOptions() {
    const { plotL, plotK, plotKt, plotC } = this;
    const redraw = (...views) => {
      try {
        drawCharts(views.filter((v) => v.data));
      } catch (err) {
        this.onChartError(err);
      }
    };
    const checked = (/** @type {Event} */ e) => /** @type {HTMLInputElement} */ (e.target).checked;
    const value = (/** @type {Event} */ e) => /** @type {HTMLInputElement | HTMLSelectElement} */ (e.target).value;
    $('#y-from-zero').addEventListener('change', (e) => {
      plotL.yFromZero = checked(e);
      redraw(plotL);
    });
    $('#k-from-zero').addEventListener('change', (e) => {
      plotK.yFromZero = checked(e);
      plotKt.yFromZero = checked(e);
      redraw(plotK, plotKt);
    });
    $('#time-periods').addEventListener('change', (e) => {
      const n = Number(value(e));
      plotKt.periods = Number.isInteger(n) && n > 0 ? n : 4;
      redraw(plotKt);
    });
    $('#compliance-mode').addEventListener('change', (e) => {
      const each = value(e) === 'each';
      plotC.mode = each ? 'each' : 'cumulative';
      $('#compliance-title').textContent = each ? 'each component and 1/k' : 'cumulative sums';
      $('#compliance-note').textContent = each ? 'each term = pinion + wheel; they add up to 1/k' : 'top line = 1/k · each term = pinion + wheel';
      redraw(plotC);
    });
    $('#compliance-stage').addEventListener('change', (e) => {
      plotC.stage = value(e) === '1' ? 1 : 0;
      redraw(plotC);
    });
  }
}
