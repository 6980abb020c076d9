// <geardyn-chart>: one geardyn chart as a custom element, for any page, with one script tag and no
// build step:
//
//   <script type="module" src="https://example.org/geardyn/www/geardyn-chart.js"></script>
//   <geardyn-chart plot="tvms" preset="ev-reducer"></geardyn-chart>
//
// Attributes
//   plot    tvms (mesh stiffness k(φ), default) | contact (contact-line length L(φ)) |
//           tvms-time (k(t) over 4 stage-1 mesh periods) | compliance (1/k(φ) by component, stage 1)
//   preset  a preset name of the core (default: the core's first preset, the EV reducer)
//   state   a share-link fragment ("s=1.…" or "#s=1.…", from the page's “Copy link”): its parameter
//           set, flank modifications and errors included, laid over the preset as the page reads it
//           (www/share.js overlayOnPreset; the core validates it)
// Property `params` (a ReducerParams object) sets the parameters directly. The element loads the
// wasm module next to it (../pkg/geardyn.js, relative to this file, so it works from any sub-path),
// computes the mesh stiffness on the main thread (geometry + TVMS of the preset: a few ms) and draws
// with the Rust chart module on a canvas: the same ChartView as the page (HTML legend, hover readout).
// Events: `geardyn-chart:drawn` (detail: the chart frame), `geardyn-chart:error` (detail: message).

import { ContactLinePlot, TvmsPlot, TvmsTimePlot, CompliancePlot } from './results.js';
import { decodeHash, overlayOnPreset, isPlainObject } from './share.js';
import { pruneFlanks } from './fields.js';

const PLOTS = {
  tvms: { View: TvmsPlot, title: 'Mesh stiffness k(φ)', note: 'each stage over its own mesh period' },
  contact: { View: ContactLinePlot, title: 'Contact-line length L(φ)', note: 'total length of the lines in contact' },
  'tvms-time': { View: TvmsTimePlot, title: 'Mesh stiffness k(t), 4 stage-1 mesh periods', note: 'both stages on one time axis' },
  compliance: { View: CompliancePlot, title: 'Mesh compliance 1/k(φ) of stage 1 by component', note: 'cumulative sums; the top line is 1/k' },
};
const CURVE_POINTS = 256;

/** The wasm module, loaded once per page. */
let wasmPromise = null;
function loadWasm() {
  if (!wasmPromise) {
    wasmPromise = import(new URL('../pkg/geardyn.js', import.meta.url).href).then(async (mod) => {
      await mod.default();
      return mod;
    });
  }
  return wasmPromise;
}

// The chart's own styles (the element may sit on any page: nothing of the page's style.css).
const CSS = `
geardyn-chart { display: block; font: 13px/1.4 system-ui, sans-serif; color: #1b2430; }
geardyn-chart figure { margin: 0; }
geardyn-chart figcaption { font-weight: 600; margin-bottom: 4px; }
geardyn-chart .plot { position: relative; width: 100%; min-height: 160px; border: 1px solid #d8dde3; border-radius: 4px; overflow: hidden; }
geardyn-chart canvas { display: block; max-width: 100%; touch-action: pan-y; }
geardyn-chart .chart-hover { position: absolute; inset: 0; pointer-events: none; }
geardyn-chart .chart-hover .xline { position: absolute; width: 0; border-left: 1px dashed #5b6673; }
geardyn-chart .chart-hover .dot { position: absolute; width: 7px; height: 7px; margin: -5px 0 0 -5px; border: 2px solid; border-radius: 50%; background: #fff; }
geardyn-chart .chart-readout { position: absolute; pointer-events: none; max-width: 60%; background: rgba(255,255,255,.94); border: 1px solid #d8dde3; border-radius: 4px; padding: 3px 7px; font-size: 11.5px; line-height: 1.45; }
geardyn-chart .chart-readout .x { color: #5b6673; }
geardyn-chart .chart-readout .rrow { white-space: nowrap; }
geardyn-chart .chart-readout .rrow i { display: inline-block; width: 8px; height: 8px; border-radius: 50%; margin-right: 4px; }
geardyn-chart .legend { display: flex; flex-wrap: wrap; gap: 4px 14px; align-items: center; margin-top: 4px; font-size: 12px; }
geardyn-chart .legend .key { display: inline-flex; align-items: center; gap: 5px; white-space: nowrap; }
geardyn-chart .legend .keys { display: contents; }
geardyn-chart .legend .note { color: #5b6673; margin-left: auto; font-size: 11.5px; }
geardyn-chart .error { color: #a4161a; }
`;

function injectCss() {
  if (document.getElementById('geardyn-chart-css')) return;
  const style = document.createElement('style');
  style.id = 'geardyn-chart-css';
  style.textContent = CSS;
  document.head.append(style);
}

export class GeardynChart extends HTMLElement {
  static observedAttributes = ['plot', 'preset', 'state'];

  constructor() {
    super();
    /** @type {object | null} parameters set through the property (win over preset/state) */
    this._params = null;
    this.view = null;
    this.generation = 0;
  }

  connectedCallback() {
    injectCss();
    this.#update();
  }

  attributeChangedCallback() {
    if (this.isConnected) this.#update();
  }

  /** The parameters shown (a ReducerParams object). */
  get params() {
    return this._params ?? this.shownParams ?? null;
  }

  set params(p) {
    this._params = isPlainObject(p) ? p : null;
    if (this.isConnected) this.#update();
  }

  #build(plot) {
    const def = PLOTS[plot];
    this.replaceChildren();
    const fig = document.createElement('figure');
    const cap = document.createElement('figcaption');
    cap.textContent = def.title;
    const host = document.createElement('div');
    host.className = 'plot';
    const legend = document.createElement('div');
    legend.className = 'legend';
    legend.innerHTML = '<span class="keys"></span><span class="note"></span>';
    legend.querySelector('.note').textContent = def.note;
    this.errorBox = document.createElement('p');
    this.errorBox.className = 'error';
    this.errorBox.hidden = true;
    this.errorBox.setAttribute('role', 'alert');
    fig.append(cap, host, legend);
    this.append(fig, this.errorBox);
    return host;
  }

  #fail(message) {
    this.errorBox.hidden = false;
    this.errorBox.textContent = `geardyn-chart: ${message}`;
    this.dataset.state = 'error';
    this.dispatchEvent(new CustomEvent('geardyn-chart:error', { detail: message }));
  }

  async #update() {
    const gen = ++this.generation;
    const plot = Object.prototype.hasOwnProperty.call(PLOTS, this.getAttribute('plot')) ? this.getAttribute('plot') : 'tvms';
    if (this.shownPlot !== plot || !this.view) {
      const host = this.#build(plot);
      this.shownPlot = plot;
      this.view = null;
      this.host = host;
    }
    this.dataset.state = 'loading';
    let wasm;
    try {
      wasm = await loadWasm();
    } catch (e) {
      if (gen === this.generation) this.#fail(`could not load the wasm module (${e?.message ?? e})`);
      return;
    }
    if (gen !== this.generation) return;
    let params;
    try {
      params = this._params ?? (await this.#paramsFromAttributes(wasm));
    } catch (e) {
      if (gen === this.generation) this.#fail(e?.message ?? String(e));
      return;
    }
    if (gen !== this.generation) return;
    let report;
    try {
      report = wasm.tvms(params, { with_curves: true, curve_points: CURVE_POINTS });
    } catch (e) {
      // The core's typed error: {kind, parameter, message}.
      this.#fail(e?.parameter ? `${e.parameter}: ${e.message}` : (e?.message ?? String(e)));
      return;
    }
    if (!this.view) {
      const { View } = PLOTS[plot];
      this.view = new View(this.host, (spec) => new wasm.ChartHandle(spec));
      this.view.legend = this.querySelector('.legend');
      this.view.onError = (e) => this.#fail(e.message);
    }
    this.shownParams = params;
    this.errorBox.hidden = true;
    try {
      this.view.set(report);
      this.view.draw();
    } catch (e) {
      this.#fail(e.message);
      return;
    }
    this.dataset.state = 'drawn';
    this.dispatchEvent(new CustomEvent('geardyn-chart:drawn', { detail: this.view.frame }));
  }

  async #paramsFromAttributes(wasm) {
    const names = wasm.preset_names();
    const name = this.getAttribute('preset') || names[0];
    if (!names.includes(name)) throw new Error(`unknown preset “${String(name).slice(0, 40)}” (known: ${names.join(', ')})`);
    const base = wasm.preset(name);
    const state = (this.getAttribute('state') ?? '').trim();
    if (!state) return base;
    const raw = await decodeHash(state.startsWith('#') ? state : `#${state}`);
    if (!isPlainObject(raw.p)) throw new Error('the state link holds no parameters');
    // As the page reads a link: its flanks (and every other key) over the preset's, the default
    // flanks then dropped as the form sends them; the core checks the flanks with the rest.
    return pruneFlanks(overlayOnPreset(base, raw.p).params);
  }
}

if (!customElements.get('geardyn-chart')) customElements.define('geardyn-chart', GeardynChart);
