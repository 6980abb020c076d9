// The page's flank plumbing without a browser: share links lay a link's flanks over the preset
// (www/share.js overlay + www/fields.js withFlankKeys) and the form drops default flanks
// (pruneFlanks), so old links load unchanged and a link with flanks round-trips; the wasm
// `flank_sketch` export returns the removal of src/flank.rs (checked against closed forms) and the
// core's typed errors.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { overlay } from '../../www/share.js';
import { withFlankKeys, pruneFlanks, FLANK_DEFAULT } from '../../www/fields.js';
import { loadWasm } from './common.mjs';

const wasm = await loadWasm();

const thrown = (f) => {
  try {
    f();
  } catch (e) {
    return e;
  }
  return null;
};

test('share overlay: a link with flanks round-trips, an old link without flanks loads unchanged', () => {
  const preset = wasm.preset('ev-reducer');
  const base = withFlankKeys(preset);
  for (const st of base.stages) {
    assert.deepEqual(st.pinion.flank, { ...FLANK_DEFAULT, pitch_deviations_m: [] });
    assert.equal(st.backlash_m, 0);
  }
  // As the form writes it: a full flank object on gear 1, 17 pitch deviations, stage-2 backlash.
  const link = structuredClone(preset);
  link.stages[0].pinion.flank = {
    ...FLANK_DEFAULT,
    tip_relief_m: 2e-5,
    tip_relief_length_m: 4e-3,
    tip_relief_shape: 'parabolic',
    pitch_deviations_m: Array.from({ length: 17 }, (_, i) => 5e-6 * Math.sin(2.4 * i)),
  };
  link.stages[1].backlash_m = 5e-5;
  link.stages[1].misalignment_m = -7e-6;
  const { params, problems } = overlay(base, link);
  assert.deepEqual(problems, []);
  assert.deepEqual(pruneFlanks(structuredClone(params)), link, 'the same parameter set');
  assert.doesNotThrow(() => wasm.geometry(params), 'the core takes the overlaid set (default flanks included)');
  // Before issue 11: no flank keys anywhere.
  const old = overlay(base, structuredClone(preset));
  assert.deepEqual(old.problems, []);
  assert.deepEqual(pruneFlanks(old.params), preset);
  // A list of objects where numbers belong is the wrong shape: kept from the base, reported.
  const bad = structuredClone(link);
  bad.stages[0].pinion.flank.pitch_deviations_m = [{ a: 1 }];
  const b = overlay(base, bad);
  assert.deepEqual(b.problems, ['stages[0].pinion.flank.pitch_deviations_m']);
  assert.deepEqual(b.params.stages[0].pinion.flank.pitch_deviations_m, []);
});

test('pruneFlanks drops exactly the defaults', () => {
  const p = withFlankKeys(wasm.preset('ev-reducer'));
  p.stages[1].wheel.flank.root_relief_shape = 'parabolic'; // not a default: kept (as the core serialises it)
  p.stages[0].misalignment_m = -0; // zero either sign: dropped
  pruneFlanks(p);
  assert.equal(p.stages[0].pinion.flank, undefined);
  assert.equal(p.stages[0].misalignment_m, undefined);
  assert.equal(p.stages[1].wheel.flank.root_relief_shape, 'parabolic');
});

test('flank_sketch: the removal of src/flank.rs (closed forms) and the typed errors', () => {
  const p = wasm.preset('ev-reducer');
  const ga = wasm.geometry(p).stages[0].path_of_contact_m;
  const b = p.stages[0].face_width_m;
  p.stages[0].wheel.flank = {
    tip_relief_m: 20e-6, tip_relief_length_m: 4e-3, tip_relief_shape: 'parabolic',
    end_relief_m: 6e-6, end_relief_length_m: 5e-3, lead_slope_m: 4e-6,
  };
  const sk = wasm.flank_sketch(p, 0, 'wheel');
  assert.equal(sk.path_of_contact_m, ga);
  assert.equal(sk.face_width_m, b);
  const s = sk.profile_s_m;
  assert.equal(s[0], 0);
  assert.equal(s[s.length - 1], ga);
  assert.ok(s.includes(ga - 4e-3), 'the relief start is a sample');
  s.forEach((x, i) => {
    const u = ga - x; // from the tip end
    const expect = u < 4e-3 ? 20e-6 * (1 - u / 4e-3) ** 2 : 0;
    assert.ok(Math.abs(sk.profile_removal_m[i] - expect) < 1e-18, `profile at ${x}: ${sk.profile_removal_m[i]} vs ${expect}`);
  });
  sk.lead_y_m.forEach((y, i) => {
    const d = Math.min(y, b - y);
    const expect = 4e-6 * (y / b - 0.5) + (d < 5e-3 ? 6e-6 * (1 - d / 5e-3) : 0);
    assert.ok(Math.abs(sk.lead_removal_m[i] - expect) < 1e-18, `lead at ${y}: ${sk.lead_removal_m[i]} vs ${expect}`);
  });
  // The unmodified pinion: zero everywhere.
  const p0 = wasm.flank_sketch(p, 0, 'pinion');
  assert.ok(p0.profile_removal_m.every((v) => v === 0) && p0.lead_removal_m.every((v) => v === 0));
  // Typed errors: a relief longer than the path of contact names its field and range; bad arguments.
  p.stages[0].wheel.flank.tip_relief_length_m = 2 * ga;
  const e = thrown(() => wasm.flank_sketch(p, 0, 'wheel'));
  assert.equal(e?.kind, 'InvalidParameter');
  assert.equal(e.parameter, 'stages[0].wheel.flank.tip_relief_length_m');
  assert.equal(e.max, ga);
  assert.equal(thrown(() => wasm.flank_sketch(p, 2, 'wheel'))?.parameter, 'stage');
  assert.equal(thrown(() => wasm.flank_sketch(p, 1, /** @type {any} */ ('gear')))?.parameter, 'gear');
});
