// What the result tabs computed in the worker (Dynamics, Contact) share: the options app.js hands
// them, their panel's query, the form's parameter set as a result key, and the small DOM helpers
// their cards and tables are built with.

/** An element with attributes (null/false left out, true as a bare attribute) and trusted static HTML. */
export const el = (tag, attrs = {}, html) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) if (v != null && v !== false) e.setAttribute(k, v === true ? '' : v);
  if (html != null) e.innerHTML = html;
  return e;
};
export const fin = (v) => typeof v === 'number' && Number.isFinite(v);
/** True if any part of the chart is inside the viewport. */
export function inView(/** @type {{container: HTMLElement}} */ c) {
  const b = c.container.getBoundingClientRect();
  return b.bottom > 0 && b.top < window.innerHeight && b.right > 0 && b.left < window.innerWidth;
}

/**
 * `fn(framedAt)` once the next frame is painted: a task after the next animation frame, `framedAt`
 * the frame's time; or, when no frame comes within `ms` (a page in the background), then, with
 * `framedAt` null.
 */
export function afterPaint(/** @type {(framedAt: number | null) => void} */ fn, ms = 250) {
  let done = false;
  const go = (at) => {
    if (done) return;
    done = true;
    fn(at);
  };
  requestAnimationFrame(() => {
    const at = performance.now();
    setTimeout(() => go(at), 0);
  });
  setTimeout(() => go(null), ms);
}

/** The legend element right after a chart container, if there is one. */
export const legendAfter = (c) => (c.nextElementSibling?.classList.contains('legend') ? c.nextElementSibling : null);

/**
 * @typedef {object} TabViewOptions
 * @property {HTMLElement} root  the tab panel
 * @property {import('../worker-client.js').CalcWorker} calc
 * @property {() => {params: object, errors: object[]}} readInput  the form's current parameter set
 * @property {(err: object) => ({where: string, message: string} | null)} showCoreError  put a core error next to its field
 * @property {(spec: object) => any} draw  (spec) => new wasm.ChartHandle(spec)
 * @property {string} version
 * @property {(err: Error) => void} onChartError
 * @property {(params: object) => string} [describeInputs]  the shown result's inputs that differ from the form
 */

export class TabView {
  /** @param {TabViewOptions} o */
  constructor({ root, calc, readInput, showCoreError, version, onChartError, describeInputs = () => '' }) {
    this.root = root;
    this.calc = calc;
    this.readInput = readInput;
    this.showCoreError = showCoreError;
    this.version = version;
    this.onChartError = onChartError;
    this.describeInputs = describeInputs;
    this.$ = (s) => root.querySelector(s);
    /** The shown result and whether it still matches the form (set by the subclass). @type {import('../result-slot.js').ResultSlot} */
    this.slot = null;
  }

  /** The result on screen (null before the first). */
  get result() {
    return this.slot.result;
  }

  /** Null when the shown result can be exported, else why not. */
  exportBlocker() {
    return this.slot.exportBlocker();
  }

  /** The form's parameter set as the key of a result (null while a field is invalid). */
  inputKey() {
    const { params, errors } = this.readInput();
    return errors.length ? null : JSON.stringify(params);
  }
}
