// The Campbell diagram of a speed sweep, with the list of the speeds where a mesh order meets a
// natural frequency.

import { formatFixed } from '../../units.js';
import { S_COLORS, GREY, stageOf, speedAxis, withResults } from './common.js';
import { el, fin } from '../view.js';

/**
 * Campbell diagram: k·f_m of both stages (k = 1, 2, 3; the core's mesh frequency of each point)
 * and the natural frequencies (grey) vs speed; crossings (linear between sweep points) marked.
 * `noteBox` receives the list of crossings.
 */
export function campbellSpec(d, width, height, xLabel, noteBox) {
  const pts = withResults(d.sw);
  if (!pts.length) return null;
  const xs = pts.map((p) => p.x);
  const lines = [];
  for (const s of [0, 1]) {
    for (const k of [1, 2, 3]) {
      lines.push({ s, k, y: pts.map((p) => k * (stageOf(p.pt, s)?.mesh_frequency_hz ?? NaN)) });
    }
  }
  const yMax = Math.max(...lines.flatMap((l) => l.y.filter(fin)));
  const fnAll = pts[0].pt.result.natural_frequencies_hz ?? [];
  const nModes = fnAll.length;
  const shownModes = fnAll.map((f, j) => j).filter((j) => fin(fnAll[j]) && fnAll[j] <= 1.1 * yMax);
  const series = [];
  const styles = [];
  const marks = [];
  const crossings = [];
  const dash = { 1: null, 2: '7 4', 3: '2 3' };
  for (const l of lines) {
    // Insert the crossings with each shown natural frequency as extra points (the line is straight
    // between sweep points, so it looks the same) and mark them.
    const px = [];
    const py = [];
    const marked = [];
    for (let i = 0; i < xs.length; i++) {
      px.push(xs[i]);
      py.push(l.y[i]);
      if (i + 1 < xs.length && fin(l.y[i]) && fin(l.y[i + 1])) {
        for (const j of shownModes) {
          const fn = pts[i].pt.result.natural_frequencies_hz[j];
          const a = l.y[i] - fn;
          const b = l.y[i + 1] - fn;
          if (a < 0 && b >= 0 || a > 0 && b <= 0) {
            const n = xs[i] + (xs[i + 1] - xs[i]) * (a / (a - b));
            if (n > xs[i] && n < xs[i + 1]) {
              px.push(n);
              py.push(fn);
              marked.push(px.length - 1);
              crossings.push({ s: l.s, k: l.k, mode: j + 1, fn, n });
            }
          }
        }
      }
    }
    const idx = series.length;
    series.push({ name: `${l.k}× f_m${l.s + 1}`, x: px, y: py });
    styles.push({ color: S_COLORS[l.s], dash: dash[l.k], width: l.k === 1 ? 2 : 1.6 });
    for (const m of marked) marks.push({ series: idx, index: m, r: 3.5 });
  }
  shownModes.forEach((j, q) => {
    series.push({ name: q === 0 ? 'natural frequencies' : `f_n${j + 1}`, x: xs, y: pts.map((p) => p.pt.result.natural_frequencies_hz?.[j] ?? NaN) });
    styles.push({ color: GREY, width: 1.2, legend: q === 0 });
  });
  crossings.sort((a, b) => a.n - b.n);
  noteBox.innerHTML = '';
  const hidden = nModes - shownModes.length;
  const head = el('p', {}, `Speeds where a mesh order meets a natural frequency (k·f<sub>m</sub> = f<sub>n</sub>, linear between the sweep points)${hidden > 0 ? ` · ${hidden} mode${hidden === 1 ? '' : 's'} above ${formatFixed(1.1 * yMax, 0)} Hz not drawn` : ''}:`);
  noteBox.append(head);
  const ul = el('ul');
  for (const c of crossings.slice(0, 30)) {
    ul.append(el('li', { 'data-stage': String(c.s) }, `<span class="swatch s${c.s + 1}" aria-hidden="true"></span>${c.k}×f<sub>m${c.s + 1}</sub> = f<sub>n${c.mode}</sub> (${formatFixed(c.fn, 0)} Hz) at ${formatFixed(c.n, 0)} rpm`));
  }
  if (!crossings.length) ul.append(el('li', {}, 'none in the swept range'));
  noteBox.append(ul);
  const ax = speedAxis(true, width, xLabel);
  for (const sr of series) sr.x = sr.x.map(ax.f);
  return { x_label: ax.label, y_label: 'f [Hz]', series, styles, marks, width, height, y_from_zero: true };
}
