// The Dynamics tab's result cards and tables: per-stage cards, gear vibration, transmission error and
// forces, static forces and the intermediate shaft, bearing forces, and the natural frequencies with
// the mesh orders they are near. Built once, filled from each run's report (the quantity tables
// through www/quantity-table.js).

import { UNITS, fromSI, formatFixed } from '../units.js';
import { QuantityTable } from '../quantity-table.js';
import { el, fin } from './view.js';

/**
 * `obj[a][b]…` for a dotted key. The core reports window statistics under `response` (null when
 * the run did not complete) and static values beside it; a key is looked up at its path, then
 * under `response`, then at the top level, so either layout reads.
 */
export function pick(obj, key) {
  if (obj == null) return undefined;
  const at = (o, path) => path.split('.').reduce((x, k) => (x == null ? undefined : x[k]), o);
  const bare = key.startsWith('response.') ? key.slice('response.'.length) : key;
  for (const path of [key, `response.${bare}`, bare]) {
    const v = at(obj, path);
    if (v !== undefined && v !== null) return v;
  }
  return undefined;
}

/** Value for display: SI → unit, fixed decimals; '—' for anything absent. */
function shown(si, unit, dec) {
  if (!fin(si)) return { text: '—', value: '' };
  return { text: formatFixed(unit === 'one' ? si : fromSI(si, unit), dec), value: String(si) };
}

// Per-stage result cards: [key, label html, unit, decimals, title]
/** @type {[string, string, string, number, string][]} */
const CARD_ROWS = [
  ['mesh_frequency_hz', 'Mesh frequency f<sub>m</sub>', 'Hz', 2, 'f_m = z_pinion · n_pinion / 60'],
  ['rms_dynamic_force_x_n', 'RMS dynamic force F<sub>x</sub>', 'N', 2, 'RMS of the mean-removed mesh force along the line of action over the window'],
  ['rms_dynamic_force_z_n', 'RMS dynamic force F<sub>z</sub>', 'N', 2, 'RMS of the mean-removed axial mesh force over the window'],
  ['dte_mean_m', 'DTE mean', 'um', 3, 'Mean of the dynamic transmission error δ_x over the window'],
  ['dte_p2p_m', 'DTE peak-to-peak', 'um', 3, 'Peak-to-peak of the DTE over the window'],
  ['dte_amplitude_1x_m', 'DTE at 1× f<sub>m</sub>', 'um', 4, 'One-sided amplitude of the DTE at this stage’s mesh frequency (FFT over whole mesh periods)'],
  ['dte_amplitude_2x_m', 'DTE at 2× f<sub>m</sub>', 'um', 4, 'One-sided amplitude of the DTE at twice this stage’s mesh frequency'],
  ['mean_force_x_n', 'Mean force F<sub>x</sub>', 'N', 1, 'Mean mesh force along the line of action (static F_x r_b1 = T_in for stage 1)'],
  ['contact_loss_fraction', 'Contact loss', 'pct', 2, 'Share of the window with no contact on either flank (see “Tooth contact” below)'],
];

/** @type {[string, string, string, number, string][]} */
const GEAR_COLS = [
  ['rms_x_m', 'RMS x', 'um', 4, 'RMS of the mean-removed displacement along the line of action'],
  ['rms_z_m', 'RMS z', 'um', 4, 'RMS of the mean-removed axial displacement'],
  ['rms_theta_rad', 'RMS θ', 'urad', 3, 'RMS of the mean-removed vibratory rotation'],
  ['response.rms_accel_x_m_s2', 'RMS a<sub>x</sub>', 'm_s2', 3, 'RMS of the vibration acceleration along the line of action x'],
  ['response.rms_accel_z_m_s2', 'RMS a<sub>z</sub>', 'm_s2', 3, 'RMS of the vibration acceleration along the axis z'],
];

// Transmission error, deflection and dynamic factor per stage: [key, label html, unit, decimals, title]
/** @type {[string, string, string, number, string][]} */
const TE_ROWS = [
  ['dte_amplitude_1x_m', 'DTE δ<sub>x</sub> at 1× f<sub>m</sub>', 'um', 4, 'The seed’s dynamic transmission error δ_x (along the line of action, gear body motion included): one-sided amplitude at this stage’s mesh frequency'],
  ['response.ate_amplitude_1x_m', 'Angular TE at 1× f<sub>m</sub>', 'um', 4, 'Angular (encoder) transmission error r_b1 θ_1 − r_b2 θ_2: what a pair of shaft encoders measures; one-sided amplitude at this stage’s mesh frequency'],
  ['response.normal_deflection_amplitude_1x_m', 'Normal deflection at 1× f<sub>m</sub>', 'um', 4, 'Mesh deflection along the flank normal (the spring the mesh force acts through): one-sided amplitude at this stage’s mesh frequency'],
  ['dte_amplitude_2x_m', 'DTE δ<sub>x</sub> at 2× f<sub>m</sub>', 'um', 4, 'One-sided amplitude of the DTE at twice this stage’s mesh frequency'],
  ['response.ate_amplitude_2x_m', 'Angular TE at 2× f<sub>m</sub>', 'um', 4, 'One-sided amplitude of the angular TE at twice this stage’s mesh frequency'],
  ['static_angular_te_m', 'Static angular TE', 'um', 3, 'Angular TE of the static solution (mean mesh stiffness, static load)'],
  ['response.ate_mean_m', 'Angular TE mean', 'um', 3, 'Mean of the angular TE over the window'],
  ['response.ate_p2p_m', 'Angular TE peak-to-peak', 'um', 4, 'Peak-to-peak of the angular TE over the window'],
  ['response.ate_rms_m', 'Angular TE RMS', 'um', 4, 'RMS of the mean-removed angular TE over the window'],
  ['response.normal_deflection_mean_m', 'Normal deflection mean', 'um', 3, 'Mean mesh deflection along the flank normal over the window'],
  ['static_force_n_n', 'Static normal force F<sub>n</sub>', 'N', 1, 'Static mesh force along the flank normal (input torque / base radius / cos β_b)'],
  ['response.rms_dynamic_force_n_n', 'RMS dynamic force F<sub>n</sub>', 'N', 2, 'RMS of the mean-removed mesh force along the flank normal over the window'],
  ['response.max_force_n_n', 'Largest force F<sub>n</sub>', 'N', 1, 'Largest mesh force along the flank normal over the window'],
  ['response.dynamic_factor_kv', 'Dynamic factor K<sub>v</sub>', 'one', 3, 'K_v = largest / static mesh force along the flank normal, from this run'],
  ['iso_dynamic_factor_kv', 'ISO 6336-1 K<sub>v</sub>', 'one', 3, 'Dynamic factor of ISO 6336-1 (method B) for this stage, for comparison with the K_v of the run'],
];

// Bearings: [key, label html, title]
/** @type {[string, string, string][]} */
const BEARING_COLS = [
  ['static_radial_n', 'Static radial', 'Radial bearing force of the static solution (mean mesh load): magnitude in the plane normal to the axis'],
  ['static_axial_n', 'Static axial', 'Axial bearing force of the static solution (along the gear axis, signed)'],
  ['rms_dynamic_radial_n', 'RMS dyn. radial', 'RMS of the mean-removed radial bearing force over the window'],
  ['rms_dynamic_axial_n', 'RMS dyn. axial', 'RMS of the mean-removed axial bearing force over the window'],
  ['max_radial_n', 'Max radial', 'Largest radial bearing force over the window'],
  ['max_axial_n', 'Max axial', 'Largest axial bearing force (magnitude) over the window'],
];

// Tooth contact per stage (the contact model's statistics; the linear model reports them too).
/** Kahraman & Singh (1990) outcome of a run, as the page says it. */
export const CONTACT_OUTCOME_TEXT = {
  no_loss: 'no loss',
  single_sided_impacts: 'single-sided impacts',
  double_sided_impacts: 'double-sided impacts',
  no_contact: 'no contact',
  linear_tension: 'linear spring in tension',
};
/** Outcomes where the teeth lose contact (highlighted). */
const LOST = new Set(['single_sided_impacts', 'double_sided_impacts', 'no_contact', 'linear_tension']);

/** @type {[string, string, string, number, string][]} */
const CONTACT_ROWS = [
  ['response.contact_loss_fraction', 'Contact loss', 'pct', 2, 'Share of the window’s samples with no contact on either flank (F_n = 0): the teeth are apart'],
  ['response.back_contact_fraction', 'Back-side contact', 'pct', 2, 'Share of the window’s samples with contact on the flank opposite the loaded one (the backlash closed: tooth rattle)'],
  ['response.min_mesh_force_n', 'Smallest mesh force F<sub>n</sub>', 'N', 1, 'Smallest normal mesh force over the window, signed on the loaded flank (0 = contact lost; negative = the back side carries it)'],
  ['response.contact_outcome', 'Outcome', 'one', 0, 'Kahraman & Singh (1990): no loss; single-sided impacts (contact lost, the back side never touched); double-sided impacts (the back side touched: rattle); no contact at all; or, with the linear model, a spring in tension (real teeth would separate: run the contact model)'],
];

export const GEAR_ROLE = ['input pinion', 'stage-1 wheel', 'stage-2 pinion', 'output wheel'];
const HAND_TEXT = { right: 'right', left: 'left' };
const OPPOSITE = { right: 'left', left: 'right' };

const FAMILY = { transverse_torsional: 'x–θ', axial: 'z' };

/** Nearest k·f_m (k = 1 … kMax) over both stages: {k, stage, rel}. */
export function nearestOrder(f, fm, kMax = 10) {
  let best = null;
  fm.forEach((m, s) => {
    if (!fin(m) || m <= 0) return;
    const k = Math.min(kMax, Math.max(1, Math.round(f / m)));
    const rel = f / (k * m) - 1;
    if (!best || Math.abs(rel) < Math.abs(best.rel)) best = { k, stage: s, rel };
  });
  return best;
}

export class DynamicsResults {
  /** @param {(sel: string) => HTMLElement} $  a lookup inside the tab panel */
  constructor($) {
    this.$ = $;
    this.#buildCards();
    this.#buildContactTable();
    this.#buildGearTable();
    this.#buildTeTable();
    this.#buildAxialTable();
    this.#buildBearingTable();
  }

  /**
   * Fill everything from a run's report; `params` = the run's parameter set (the seed-coupling note).
   */
  show(report, params) {
    const stages = Array.isArray(report.stages) ? report.stages : [];
    for (const c of this.cardCells) {
      const v = shown(pick(stages[c.s], c.key), c.unit, c.dec);
      c.dd.textContent = v.text;
      c.dd.dataset.value = v.value;
      if (c.key === 'contact_loss_fraction') c.dd.classList.toggle('lost', LOST.has(pick(stages[c.s], 'contact_outcome')));
    }
    this.#showContact(report, params);
    this.gearTable.show(report);
    this.#showForces(report, params);
    this.#showModes(report);
  }

  #buildCards() {
    const box = this.$('#dyn-cards');
    box.innerHTML = '';
    this.cardCells = [];
    for (const s of [0, 1]) {
      const card = el('div', { class: 'card', 'data-stage': String(s) });
      card.append(el('h4', {}, `<span class="swatch s${s + 1}" aria-hidden="true"></span>Stage ${s + 1} <small>gears ${2 * s + 1} → ${2 * s + 2}</small>`));
      const dl = el('dl');
      for (const [key, label, unit, dec, title] of CARD_ROWS) {
        const dt = el('dt', { title }, `${label} <span class="unit">[${UNITS[unit].label}]</span>`);
        const dd = el('dd', { 'data-stage': String(s), 'data-key': key }, '—');
        this.cardCells.push({ dd, s, key, unit, dec });
        dl.append(dt, dd);
      }
      card.append(dl);
      box.append(card);
    }
  }

  /** Contact loss, back-side contact, smallest force and the outcome per stage; lost contact highlighted. */
  #buildContactTable() {
    this.contactTable = new QuantityTable(/** @type {HTMLTableElement} */ (this.$('#dyn-contact')), {
      unitsBy: 'row',
      corner: 'Quantity',
      rows: CONTACT_ROWS.map(([key, label, unit, dec, title]) => ({ key, label, unit, dec, title, attrs: { 'data-key': key } })),
      columns: [0, 1].map((s) => ({ key: `stage${s + 1}`, label: `<span class="swatch s${s + 1}" aria-hidden="true"></span>Stage ${s + 1}`, at: s })),
      cellAttrs: (r, c) => ({ 'data-stage': String(c.at), 'data-key': r.key.replace(/^response\./, '') }),
      value: (report, r, c) => {
        const st = (Array.isArray(report.stages) ? report.stages : [])[c.at];
        const v = pick(st, r.key);
        if (r.key !== 'response.contact_outcome') return v;
        return typeof v === 'string' ? { text: CONTACT_OUTCOME_TEXT[v] ?? v, value: v } : { text: '—', value: '' };
      },
      decorate: (td, report, r, c) => {
        const st = (Array.isArray(report.stages) ? report.stages : [])[c.at];
        const hot = r.key === 'response.back_contact_fraction' ? pick(st, r.key) > 0 : LOST.has(pick(st, 'response.contact_outcome'));
        td.classList.toggle('lost', !!hot);
      },
    });
  }

  #showContact(report, params) {
    this.contactTable.show(report);
    const stages = Array.isArray(report.stages) ? report.stages : [];
    const model = params?.dynamics?.mesh_model === 'contact' ? 'contact' : 'linear';
    this.$('#dyn-contact-model').textContent = model === 'contact' ? 'contact (separation, backlash)' : 'linear spring (never separates)';
    const outcomes = stages.map((st) => pick(st, 'response.contact_outcome'));
    const lost = outcomes.map((o) => LOST.has(o));
    const section = this.$('#dyn-contact-section');
    section.dataset.contact = outcomes.every((o) => typeof o !== 'string') ? '' : lost.some(Boolean) ? 'lost' : 'kept';
    const verdict = this.$('#dyn-contact-verdict');
    const pct = (v) => (fin(v) ? `${formatFixed(v * 100, 2)} %` : '—');
    const parts = stages.map((st, s) => {
      const o = outcomes[s];
      if (typeof o !== 'string') return `stage ${s + 1}: —`;
      if (!lost[s]) return `stage ${s + 1} keeps contact (smallest F_n ${formatFixed(pick(st, 'response.min_mesh_force_n'), 1)} N)`;
      if (o === 'linear_tension') return `stage ${s + 1}: the linear spring goes into tension (real teeth would separate — choose the contact mesh model)`;
      return `stage ${s + 1} loses contact in ${pct(pick(st, 'response.contact_loss_fraction'))} of the window (${CONTACT_OUTCOME_TEXT[o] ?? o}${fin(pick(st, 'response.back_contact_fraction')) && pick(st, 'response.back_contact_fraction') > 0 ? `, back side ${pct(pick(st, 'response.back_contact_fraction'))}` : ''})`;
    });
    verdict.textContent = parts.length ? `${parts.join('; ')}.`.replace(/^./, (c) => c.toUpperCase()) : '';
  }

  #buildGearTable() {
    this.gearTable = new QuantityTable(/** @type {HTMLTableElement} */ (this.$('#dyn-gears')), {
      unitsBy: 'column',
      corner: 'Gear',
      rows: GEAR_ROLE.map((role, g) => ({ key: `gear${g + 1}`, label: `Gear ${g + 1} <small>${role}</small>`, at: g })),
      columns: GEAR_COLS.map(([key, label, unit, dec, title]) => ({ key, label, unit, dec, title })),
      cellAttrs: (r, c) => ({ 'data-gear': String(r.at + 1), 'data-key': c.key }),
      value: (report, r, c) => pick((Array.isArray(report.gears) ? report.gears : [])[r.at], c.key),
    });
  }

  /** Per stage: DTE next to angular TE and normal deflection, forces, K_v next to ISO K_v. */
  #buildTeTable() {
    this.teTable = new QuantityTable(/** @type {HTMLTableElement} */ (this.$('#dyn-te')), {
      unitsBy: 'row',
      corner: 'Quantity',
      rows: TE_ROWS.map(([key, label, unit, dec, title]) => ({ key, label, unit, dec, title, attrs: { 'data-key': key } })),
      columns: [0, 1].map((s) => ({ key: `stage${s + 1}`, label: `<span class="swatch s${s + 1}" aria-hidden="true"></span>Stage ${s + 1}`, at: s })),
      cellAttrs: (r, c) => ({ 'data-stage': String(c.at), 'data-key': r.key }),
      value: (report, r, c) => pick((Array.isArray(report.stages) ? report.stages : [])[c.at], r.key),
    });
  }

  /** Static mesh forces per stage with the hands, and gears 2 and 3 on the intermediate shaft. */
  #buildAxialTable() {
    const t = this.$('#dyn-axial');
    const cap = t.querySelector('caption');
    t.innerHTML = '';
    if (cap) t.append(cap);
    const thead = el('thead');
    const h = el('tr');
    h.append(el('th', { scope: 'col', class: 'q' }, 'Static force'), el('th', { scope: 'col', class: 'u' }, 'Unit'));
    for (const s of [0, 1]) h.append(el('th', { scope: 'col', class: 'stagehead' }, `<span class="swatch s${s + 1}" aria-hidden="true"></span>Stage ${s + 1}`));
    thead.append(h);
    t.append(thead);
    const body = el('tbody');
    this.axialCells = [];
    const rows = [
      ['pinion_hand', 'Helix hand (pinion / wheel)', 'text', 'Hand of the pinion helix; the wheel has the opposite hand'],
      ['static_force_x_n', 'Along the line of action F<sub>x</sub>', 'N', 'Static mesh force along the line of action x'],
      ['static_force_z_n', 'Axial F<sub>z</sub>', 'N', 'Static axial mesh force (F_n sin β_b, sign from the hand)'],
      ['static_force_n_n', 'Normal F<sub>n</sub>', 'N', 'Static mesh force along the flank normal'],
    ];
    for (const [key, label, unit, title] of rows) {
      const tr = el('tr');
      const u = unit === 'text' ? '' : UNITS[unit].label;
      tr.append(el('th', { scope: 'row', title }, `${label}${u ? `<span class="qunit"> [${u}]</span>` : ''}`), el('td', { class: 'u' }, u || '-'));
      for (const s of [0, 1]) {
        const td = el('td', { class: 'v', 'data-stage': String(s), 'data-key': key }, '—');
        this.axialCells.push({ td, s, key, unit });
        tr.append(td);
      }
      body.append(tr);
    }
    t.append(body);
    const shaft = el('tbody', { class: 'shaft' });
    const sh = el('tr', { class: 'section' });
    sh.append(el('th', { scope: 'colgroup', colspan: '4' }, 'Intermediate shaft <small>axial forces of the meshes on gears 2 and 3</small>'));
    shaft.append(sh);
    this.shaftCells = [];
    for (const [key, label, title] of [
      ['gear2_axial_n', 'Gear 2 (stage-1 wheel)', 'Axial force of mesh 1 on gear 2'],
      ['gear3_axial_n', 'Gear 3 (stage-2 pinion)', 'Axial force of mesh 2 on gear 3'],
      ['net_axial_n', 'Net on the shaft', 'Sum: what the intermediate-shaft bearings carry axially'],
    ]) {
      const tr = el('tr', { 'data-key': key });
      tr.append(el('th', { scope: 'row', title }, `${label}<span class="qunit"> [N]</span>`), el('td', { class: 'u' }, 'N'));
      const td = el('td', { class: 'v', colspan: '2', 'data-key': key }, '—');
      this.shaftCells.push({ td, key });
      tr.append(td);
      shaft.append(tr);
    }
    t.append(shaft);
  }

  #buildBearingTable() {
    this.bearingTable = new QuantityTable(/** @type {HTMLTableElement} */ (this.$('#dyn-bearings')), {
      unitsBy: 'column',
      corner: 'Bearing of',
      rows: GEAR_ROLE.map((role, g) => ({ key: `gear${g + 1}`, label: `Gear ${g + 1} <small>${role}</small>`, attrs: { 'data-gear': String(g + 1) }, at: g })),
      columns: BEARING_COLS.map(([key, label, title]) => ({ key, label, unit: 'N', dec: 1, title })),
      cellAttrs: (r, c) => ({ 'data-gear': String(r.at + 1), 'data-key': c.key }),
      value: (report, r, c) => {
        const bearings = Array.isArray(report.bearings) ? report.bearings : [];
        return pick(bearings.find((x) => x?.gear === r.at + 1) ?? bearings[r.at], c.key);
      },
      head: (thead) => {
        const h = el('tr');
        h.append(el('th', { scope: 'col', class: 'q', rowspan: '2' }, 'Bearing of'));
        for (const [group, title] of [
          ['Static', 'Static solution (mean mesh load)'],
          ['RMS dynamic', 'RMS of the mean-removed force over the steady-state window'],
          ['Largest', 'Largest magnitude over the window'],
        ]) h.append(el('th', { scope: 'colgroup', colspan: '2', class: 'grouphead', title }, group));
        const h2 = el('tr');
        for (const [, label, title] of BEARING_COLS) h2.append(el('th', { scope: 'col', title }, `${label.replace(/^(Static|RMS dyn\.|Max) /, '')} <small>[N]</small>`));
        thead.append(h, h2);
      },
    });
  }

  #showForces(report, params) {
    const stages = Array.isArray(report.stages) ? report.stages : [];
    this.$('#dyn-coupling-note').hidden = params?.dynamics?.coupling !== 'seed';
    this.teTable.show(report);
    for (const c of this.axialCells) {
      const st = stages[c.s];
      if (c.unit === 'text') {
        const hand = pick(st, 'pinion_hand');
        c.td.textContent = HAND_TEXT[hand] ? `${HAND_TEXT[hand]} / ${OPPOSITE[hand]}` : '—';
        c.td.dataset.value = HAND_TEXT[hand] ? hand : '';
        continue;
      }
      const v = shown(pick(st, c.key), c.unit, 1);
      c.td.textContent = v.text;
      c.td.dataset.value = v.value;
    }
    const sh = report.intermediate_shaft ?? null;
    for (const c of this.shaftCells) {
      const v = shown(sh?.[c.key], 'N', 1);
      c.td.textContent = v.text;
      c.td.dataset.value = v.value;
    }
    const verdict = this.$('#dyn-shaft');
    const arr2 = sh?.arrangement;
    verdict.dataset.arrangement = arr2 === 'cancel' || arr2 === 'add' ? arr2 : '';
    if (arr2 === 'cancel' || arr2 === 'add') {
      const hands = stages.map((st) => pick(st, 'pinion_hand'));
      const g2 = OPPOSITE[hands[0]];
      const g3 = hands[1];
      const handText = g2 && g3 ? ` Gear 2 is ${g2}-hand and gear 3 ${g3}-hand: ${g2 === g3 ? 'the same hand, so the axial forces on the shaft oppose each other' : 'opposite hands, so the axial forces on the shaft point the same way'}.` : '';
      const n = (k) => (fin(sh?.[k]) ? `${formatFixed(sh[k], 0)} N` : '—');
      verdict.innerHTML = '';
      verdict.append(el('b', {}, arr2 === 'cancel' ? 'The axial forces on the intermediate shaft cancel' : 'The axial forces on the intermediate shaft add'));
      verdict.append(` (gear 2: ${n('gear2_axial_n')}, gear 3: ${n('gear3_axial_n')}, net ${n('net_axial_n')}).${handText}`
        + ` Change a helix hand in the stage parameters to ${arr2 === 'cancel' ? 'see them add' : 'make them cancel'}.`);
    } else {
      verdict.textContent = sh ? '' : 'This build of the core reports no intermediate-shaft axial forces.';
    }
    this.bearingTable.show(report);
  }

  #showModes(report) {
    const t = /** @type {HTMLTableElement} */ (this.$('#dyn-modes'));
    const body = t.tBodies[0] ?? t.appendChild(el('tbody'));
    body.innerHTML = '';
    const f = Array.isArray(report.natural_frequencies_hz) ? report.natural_frequencies_hz : [];
    const fm = (report.stages ?? []).map((s) => s?.mesh_frequency_hz);
    const fam = report.modes?.families ?? [];
    const zeta = report.modes?.modal_damping_ratios ?? [];
    f.forEach((fn, i) => {
      const tr = el('tr', { 'data-mode': String(i + 1) });
      // The strong mesh harmonics (1×, 2×, 3× of either stage); shown when within 10 %, shaded
      // within 5 % (resonance risk at this speed).
      const nearest = nearestOrder(fn, fm, 3);
      const near = nearest && Math.abs(nearest.rel) <= 0.1 ? nearest : null;
      const close = near && Math.abs(near.rel) <= 0.05;
      if (close) tr.classList.add('near');
      const cells = [
        [String(i + 1), ''],
        [formatFixed(fn, 1), String(fn)],
        [FAMILY[fam[i]] ?? (fam[i] ? String(fam[i]) : '—'), ''],
        [fin(zeta[i]) ? formatFixed(zeta[i] * 100, 1) : '—', fin(zeta[i]) ? String(zeta[i]) : ''],
        [fin(fm[0]) ? formatFixed(fn / fm[0], 3) : '—', ''],
        [fin(fm[1]) ? formatFixed(fn / fm[1], 3) : '—', ''],
        [near ? `${near.k}·f<sub>m${near.stage + 1}</sub> ${near.rel >= 0 ? '+' : '−'}${formatFixed(Math.abs(near.rel) * 100, 1)} %` : '—', ''],
      ];
      cells.forEach(([text, value], j) => {
        const td = el(j === 0 ? 'th' : 'td', j === 0 ? { scope: 'row' } : { class: 'v', 'data-col': ['', 'f_hz', 'family', 'zeta', 'ratio_1', 'ratio_2', 'near'][j] });
        if (j === 6) td.innerHTML = text;
        else td.textContent = text;
        if (value) td.dataset.value = value;
        if (j === 6 && close) td.title = `within 5 % of ${near.k} × the stage-${near.stage + 1} mesh frequency: resonance risk`;
        tr.append(td);
      });
      body.append(tr);
    });
    t.dataset.count = String(f.length);
  }
}
