// The DTE spectrum waterfall of a speed sweep: its chart spec. Hidden lines: each spectrum is filled
// white down to its baseline (fill, fill_to) and painted from the highest speed to the lowest (z), so
// a tall peak in front hides the lines behind it; the amplitude scale bar is the spec's scale_bar.

import { formatFixed, formatSig } from '../../units.js';
import { S_COLORS, withResults } from './common.js';
import { fin } from '../view.js';

/**
 * Waterfall of one stage's DTE amplitude spectrum over the speed sweep: one line per rpm point,
 * drawn at y = n₁ + a·A(f), with a chosen so that the largest amplitude of the stage over the sweep
 * spans two rpm steps. x: mesh order (f / the core's reference frequency f_m1, 0…10) or Hz.
 * `waterfall` = {stage, x, bar} (bar is written here), `note` the legend note element.
 */
export function waterfallSpec(d, width, height, waterfall, note) {
  const sw = d.sw;
  const { stage, x: xMode } = waterfall;
  const pts = withResults(sw)
    .map((p) => ({ ...p, dte: p.pt.result.spectra?.stages?.[stage]?.dte }))
    .filter((p) => p.dte && Array.isArray(p.dte.amplitude) && p.dte.amplitude.length);
  if (!pts.length) {
    note.textContent = 'No spectra in these results.';
    return null;
  }
  let aMax = 0;
  for (const p of pts) for (const a of p.dte.amplitude) if (fin(a) && a > aMax) aMax = a;
  const step = fin(sw.step) && sw.step > 0 ? sw.step : 1;
  const scale = aMax > 0 ? (2 * step) / aMax : 0;
  const series = [];
  const styles = [];
  for (const [q, p] of pts.entries()) {
    const xs = xMode === 'order' ? p.dte.mesh_order : p.dte.frequency_hz;
    const keep = xs.map((v, i) => i).filter((i) => fin(xs[i]) && (xMode !== 'order' || xs[i] <= 10 + 1e-9));
    series.push({
      name: q === 0 ? `Stage ${stage + 1} DTE spectrum, one line per speed` : `${formatSig(p.x, 6)} rpm`,
      x: keep.map((i) => (xMode === 'order' ? xs[i] : xs[i] / 1000)),
      y: keep.map((i) => p.x + scale * (fin(p.dte.amplitude[i]) ? p.dte.amplitude[i] : NaN)),
      // The readout shows the amplitude in µm, not the offset y.
      readout: scale > 0 ? { offset: p.x, factor: 1e6 / scale, unit: 'µm' } : null,
    });
    styles.push({ color: S_COLORS[stage], width: 1.3, legend: q === 0, fill: '#ffffff', fill_to: p.x, z: -q });
  }
  // The amplitude scale: a bar of a round amplitude (1, 2 or 5 × 10ⁿ µm, at most the largest)
  // drawn in the chart; its length in rpm of the y axis is amplitude · scale.
  const bar = roundBelow(aMax * 1e6);
  waterfall.bar = bar > 0 && pts.length >= 2 ? { um: bar, rpm: (bar / 1e6) * scale, speeds: pts.map((p) => p.x) } : null;
  const ref = pts[0].dte.reference_frequency_hz;
  note.innerHTML = `Each line: the DTE amplitude spectrum at one speed, drawn at its n<sub>1</sub>; the largest amplitude (${formatSig(aMax * 1e6, 3)} µm) spans 2 steps (${formatSig(2 * step, 4)} rpm)${waterfall.bar ? `; the bar at the top right is ${formatSig(bar, 3)} µm` : ''}.`
    + (xMode === 'order' ? ` Order = f / f<sub>m1</sub> (f<sub>m1</sub> of each speed${fin(ref) ? `; ${formatFixed(ref, 0)} Hz at the first` : ''}).` : '');
  const b = waterfall.bar;
  const top = b ? b.speeds[b.speeds.length - 1] : 0;
  return {
    x_label: xMode === 'order' ? 'mesh order [f / f_m1]' : 'f [kHz]',
    y_label: 'n₁ [rpm] + DTE amplitude',
    series, styles, width, height,
    // The bar stands on the highest speed's baseline near the right edge.
    scale_bar: b ? { y0: top, y1: top + b.rpm, label: `${formatSig(b.um, 3)} µm` } : null,
  };
}

/** The largest 1, 2 or 5 × 10ⁿ not above v (0 for v ≤ 0). */
export function roundBelow(v) {
  if (!(v > 0) || !Number.isFinite(v)) return 0;
  const e = 10 ** Math.floor(Math.log10(v));
  return [5, 2, 1].map((m) => m * e).find((c) => c <= v * (1 + 1e-12)) ?? e;
}
