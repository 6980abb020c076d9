// The Studies plots of a measure over the sweep: τ, ΔK/k_mean, RMS F_x, RMS F_z and DTE 1× vs β
// (both stages, the core's argmins marked) and the RMS forces and DTE 1× vs speed.

import { formatSig } from '../../units.js';
import { SWEEP_PARAMETERS, isBeta } from '../../sweep.js';
import { S_COLORS, stageOf, speedAxis, withResults } from './common.js';
import { fin } from '../view.js';

/** One measure of both stages vs the swept parameter; `d` = {sw, n, summary}. */
export function vsSpec(d, width, height, { key, y, f, measure, xLabel, speed = false }) {
  const sw = d.sw;
  const xs0 = speedAxis(speed, width, speed ? xLabel : `${SWEEP_PARAMETERS[sw.parameter].symbol} [°]`);
  const pts = withResults(sw);
  if (!pts.length) return null;
  const marks = [];
  const series = [0, 1].map((s) => {
    const xs = [];
    const ys = [];
    for (const p of pts) {
      const v = stageOf(p.pt, s)?.[key];
      xs.push(p.x);
      ys.push(fin(v) ? v * f : NaN);
    }
    const arg = d.summary?.stages?.[s]?.argmin?.[measure];
    let name = `Stage ${s + 1}`;
    if (fin(arg)) {
      const idx = xs.findIndex((x) => x === arg);
      if (idx >= 0 && fin(ys[idx])) marks.push({ series: s, index: idx, label: 'min', kind: 'argmin' });
      name += ` · min at ${formatSig(arg, 6)}${isBeta(sw.parameter) ? '°' : ' rpm'}`;
    }
    return { name, x: xs.map(xs0.f), y: ys };
  });
  return { x_label: xs0.label, y_label: y, series, width, height, marks, styles: [{ color: S_COLORS[0] }, { color: S_COLORS[1] }] };
}

/** RMS dynamic mesh forces F_x (solid) and F_z (dashed) of both stages vs speed. */
export function forceSpeedSpec(d, width, height, xLabel) {
  const pts = withResults(d.sw);
  if (!pts.length) return null;
  const ax = speedAxis(true, width, xLabel);
  const series = [];
  const styles = [];
  for (const [key, comp, dash] of [['rms_dynamic_force_x_n', 'F_x', null], ['rms_dynamic_force_z_n', 'F_z', '6 4']]) {
    for (const s of [0, 1]) {
      series.push({ name: `Stage ${s + 1} ${comp}`, x: pts.map((p) => ax.f(p.x)), y: pts.map((p) => stageOf(p.pt, s)?.[key] ?? NaN).map((v) => (fin(v) ? v : NaN)) });
      styles.push({ color: S_COLORS[s], dash });
    }
  }
  return { x_label: ax.label, y_label: 'RMS dynamic force [N]', series, styles, width, height, y_from_zero: true };
}
