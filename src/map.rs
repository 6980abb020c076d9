//! Two-parameter design maps: a grid of independent simulate runs over two sweep parameters
//! ([`SweepParameter`], the names `sweep` uses), each cell's failure kept to that cell.
//!
//! Cells run y-major (for each y value, every x value), and serialise as
//! `{"x": value, "y": value, "result": <simulate JSON> | null, "error": <error> | null}`, the same
//! `result` as a sweep point (no time histories, no TVMS curves). The axes and the cell count are
//! checked before any cell runs ([`MapPlan::new`]). Running the cells (serially or on a thread pool)
//! is the caller's: the CLI streams them in order so that memory stays bounded.

use crate::design::ReducerParams;
use crate::error::GearError;
use crate::ltca::{LtcaOptions, StageContact};
use crate::sweep::{self, SimulatePoint, StageMeasures, SweepParameter, SweepRange};
use crate::{report, Design};
use serde::Serialize;

/// At most this many cells per map (x points × y points).
pub const MAX_CELLS: usize = 10_000;

/// The parameter names an axis accepts (`--x NAME=start:end:step`); [`SweepParameter::names`].
pub const PARAMETER_NAMES: &str = "beta_deg, beta_stage1_deg, beta_stage2_deg, input_speed_rpm, \
    face_width_stage1_mm, face_width_stage2_mm, pinion_profile_shift_stage1, \
    pinion_profile_shift_stage2, tip_relief_stage1_um, tip_relief_stage2_um, \
    tip_relief_length_stage1_mm, tip_relief_length_stage2_mm, input_torque_nm";

/// An [`GearError::InvalidAxis`] of `flag`.
pub fn axis_error(flag: &str, message: String) -> GearError {
    GearError::InvalidAxis {
        name: flag.to_string(),
        message,
        valid: PARAMETER_NAMES.to_string(),
    }
}

/// One axis: the parameter and its values (display units: degrees, rpm).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapAxis {
    pub parameter: SweepParameter,
    pub values: Vec<f64>,
}

impl MapAxis {
    /// Parse `NAME=start:end:step`; `flag` (`--x`, `--y`) names the axis in errors.
    pub fn parse(text: &str, flag: &str) -> Result<Self, GearError> {
        let Some((name, range)) = text.split_once('=') else {
            return Err(axis_error(
                flag,
                format!("'{text}': expected NAME=start:end:step"),
            ));
        };
        let name = name.trim();
        let field = format!("{flag}.{name}");
        Self::of_range(name, SweepRange::parse(range, &field)?, flag)
    }

    /// The axis `name` over `range` (as parsed from `NAME=start:end:step`); `flag` names the axis.
    pub fn of_range(name: &str, range: SweepRange, flag: &str) -> Result<Self, GearError> {
        let parameter = SweepParameter::from_name(name)
            .ok_or_else(|| axis_error(flag, format!("unknown parameter '{name}'")))?;
        let values = range.values(&format!("{flag}.{name}"))?;
        Ok(Self { parameter, values })
    }
}

/// Whether two parameters set the same value (β of both stages overlaps either stage's).
pub fn overlap(a: SweepParameter, b: SweepParameter) -> bool {
    use SweepParameter::*;
    a == b
        || matches!(
            (a, b),
            (BetaDeg, BetaStage1Deg)
                | (BetaDeg, BetaStage2Deg)
                | (BetaStage1Deg, BetaDeg)
                | (BetaStage2Deg, BetaDeg)
        )
}

/// The display unit of an axis (the unit its `NAME=start:end:step` values are in; "" for a
/// coefficient).
pub fn axis_unit(p: SweepParameter) -> &'static str {
    use SweepParameter::*;
    match p {
        BetaDeg | BetaStage1Deg | BetaStage2Deg => "°",
        InputSpeedRpm => "rpm",
        FaceWidthStage1Mm | FaceWidthStage2Mm => "mm",
        TipReliefLengthStage1Mm | TipReliefLengthStage2Mm => "mm",
        PinionProfileShiftStage1 | PinionProfileShiftStage2 => "",
        TipReliefStage1Um | TipReliefStage2Um => "µm",
        InputTorqueNm => "N·m",
    }
}

/// The value an axis has in `base`, in its display unit (β of both stages: stage 1's; tip relief:
/// the stage's pinion's, as the axis sets both gears of the stage to one value).
pub fn axis_value(base: &ReducerParams, p: SweepParameter) -> f64 {
    use SweepParameter::*;
    let st = |i: usize| &base.stages[i];
    match p {
        BetaDeg | BetaStage1Deg => st(0).beta_rad.to_degrees(),
        BetaStage2Deg => st(1).beta_rad.to_degrees(),
        InputSpeedRpm => base.operating.input_speed_rpm,
        FaceWidthStage1Mm => st(0).face_width_m * 1e3,
        FaceWidthStage2Mm => st(1).face_width_m * 1e3,
        PinionProfileShiftStage1 => st(0).pinion.x_n,
        PinionProfileShiftStage2 => st(1).pinion.x_n,
        TipReliefStage1Um => st(0).pinion.flank.tip_relief_m * 1e6,
        TipReliefStage2Um => st(1).pinion.flank.tip_relief_m * 1e6,
        TipReliefLengthStage1Mm => st(0).pinion.flank.tip_relief_length_m * 1e3,
        TipReliefLengthStage2Mm => st(1).pinion.flank.tip_relief_length_m * 1e3,
        InputTorqueNm => base.operating.input_torque_nm,
    }
}

/// One axis as a map set-up offers it: the parameter, its unit, its value in the base design and a
/// default range around it (display units; about five values).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "MapAxisInfo"))]
pub struct AxisInfo {
    pub parameter: SweepParameter,
    pub unit: &'static str,
    pub value: f64,
    pub start: f64,
    pub end: f64,
    pub step: f64,
}

/// `v` rounded to two significant digits: k · 10^n or k / 10^n with k and 10^n exact integers,
/// so the result is the double nearest the decimal (`7.0`, not `7.000000000000001`).
fn two_digits(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let n = v.abs().log10().floor() as i32 - 1;
    if n >= 0 {
        let p = 10f64.powi(n);
        (v / p).round() * p
    } else {
        let p = 10f64.powi(-n);
        (v * p).round() / p
    }
}

/// Every axis ([`SweepParameter::ALL`]) with its default range for `base`: β 9…24° step 3 (the
/// seed's range); speed, face width and torque 0.5…1.5 × (face width 0.6…1.4 ×) the base value in
/// quarter (fifth) steps, two significant digits; pinion profile shift the base ± 0.4 in steps of
/// 0.2 (kept inside the valid x_n range); tip relief 0…40 µm step 10 and its length 0…m_n step
/// m_n/4 (on a base without relief, a relief amount needs a length, and a length an amount).
pub fn axis_defaults(base: &ReducerParams) -> Vec<AxisInfo> {
    use crate::params::limits::{X_N_MAX, X_N_MIN};
    use SweepParameter::*;
    SweepParameter::ALL
        .iter()
        .map(|&p| {
            let v = axis_value(base, p);
            let around = |lo: f64, hi: f64, n: f64, fallback: [f64; 3]| {
                if v.is_finite() && v != 0.0 {
                    let (a, b) = (two_digits(lo * v), two_digits(hi * v));
                    let (a, b) = (a.min(b), a.max(b));
                    [a, b, two_digits((b - a) / n)]
                } else {
                    fallback
                }
            };
            let [start, end, step] = match p {
                BetaDeg | BetaStage1Deg | BetaStage2Deg => [9.0, 24.0, 3.0],
                InputSpeedRpm => around(0.5, 1.5, 4.0, [500.0, 6000.0, 500.0]),
                InputTorqueNm => around(0.5, 1.5, 4.0, [50.0, 150.0, 25.0]),
                FaceWidthStage1Mm | FaceWidthStage2Mm => around(0.6, 1.4, 4.0, [10.0, 50.0, 10.0]),
                PinionProfileShiftStage1 | PinionProfileShiftStage2 => {
                    let c = (v * 100.0).round() / 100.0;
                    let a = (c - 0.4).max(X_N_MIN);
                    let b = (c + 0.4).min(X_N_MAX);
                    [
                        (a * 100.0).round() / 100.0,
                        (b * 100.0).round() / 100.0,
                        0.2,
                    ]
                }
                TipReliefStage1Um | TipReliefStage2Um => [0.0, 40.0, 10.0],
                TipReliefLengthStage1Mm | TipReliefLengthStage2Mm => {
                    let s = usize::from(p == TipReliefLengthStage2Mm);
                    let m = two_digits(base.stages[s].m_n_m * 1e3);
                    [0.0, m, two_digits(m / 4.0)]
                }
            };
            AxisInfo {
                parameter: p,
                unit: axis_unit(p),
                value: v,
                start,
                end,
                step,
            }
        })
        .collect()
}

/// A checked map: two axes on different parameters, at most [`MAX_CELLS`] cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapPlan {
    pub x: MapAxis,
    pub y: MapAxis,
}

impl MapPlan {
    /// Parse and check both axes (`--x`, `--y` texts) before any work starts.
    pub fn new(x: &str, y: &str) -> Result<Self, GearError> {
        Self::of_axes(MapAxis::parse(x, "--x")?, MapAxis::parse(y, "--y")?)
    }

    /// Check two axes (the x axis named `--x`, the y axis `--y` in errors).
    pub fn of_axes(x: MapAxis, y: MapAxis) -> Result<Self, GearError> {
        if overlap(x.parameter, y.parameter) {
            return Err(axis_error(
                "--y",
                format!(
                    "'{}' sets the same value as --x '{}'; choose two different parameters",
                    field_name(y.parameter),
                    field_name(x.parameter)
                ),
            ));
        }
        let cells = x.values.len() * y.values.len();
        if cells > MAX_CELLS {
            return Err(GearError::InvalidParameter {
                name: "--y".into(),
                value: cells as f64,
                min: 1.0,
                max: MAX_CELLS as f64,
                range: format!("at most {MAX_CELLS} cells (x points × y points)"),
                unit: String::new(),
            });
        }
        Ok(Self { x, y })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.x.values.len() * self.y.values.len()
    }

    /// Never true for a checked plan (each axis has at least one value).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The (x, y) of cell `i` (y-major: `i = iy · nx + ix`).
    pub fn point(&self, i: usize) -> (f64, f64) {
        let nx = self.x.values.len();
        (self.x.values[i % nx], self.y.values[i / nx])
    }

    /// One simulate run of cell `i`.
    pub fn run_cell(&self, base: &ReducerParams, i: usize) -> MapCell {
        self.run_cell_with(base, i, None)
    }

    /// One simulate run of cell `i`, and with `ltca` the STE p2p of each stage at the design load
    /// (the cell's `ste_p2p_m`).
    pub fn run_cell_with(
        &self,
        base: &ReducerParams,
        i: usize,
        ltca: Option<&LtcaOptions>,
    ) -> MapCell {
        let (x, y) = self.point(i);
        let design = sweep::apply(base, self.x.parameter, x)
            .and_then(|p| sweep::apply(&p, self.y.parameter, y))
            .and_then(Design::new);
        let ste_p2p_m = match (&design, ltca) {
            (Ok(d), Some(o)) => Some(ste_p2p_m(d, o)),
            _ => None,
        };
        let result = design.and_then(|d| {
            let notes = report::simulate_notes(&d);
            report::simulate_report(&d).map(|report| SimulatePoint { report, notes })
        });
        MapCell {
            x,
            y,
            result,
            ste_p2p_m,
        }
    }
}

/// The serialised name of a parameter (`beta_stage1_deg`, …).
fn field_name(p: SweepParameter) -> &'static str {
    p.field().trim_start_matches("sweep.")
}

/// STE p2p of each stage at the design load (LTCA with `opts`; stage 2's pinion torque is the input
/// torque times stage 1's ratio, as in [`crate::ltca::ltca_report`]) [m].
pub fn ste_p2p_m(design: &Design, opts: &LtcaOptions) -> Result<[f64; 2], GearError> {
    let params = design.params();
    let s1 = &params.stages[0];
    let t_in = params.operating.input_torque_nm;
    let torque = [t_in, t_in * f64::from(s1.wheel.z) / f64::from(s1.pinion.z)];
    let mut ste = [0.0; 2];
    for (i, (g, s)) in design.geometry().iter().zip(&params.stages).enumerate() {
        let c = StageContact::new(g, s, &params.material, &params.tvms, opts.points);
        ste[i] = c.ste_p2p_at(&[torque[i]], opts, &format!("stages[{i}]"))?[0];
    }
    Ok(ste)
}

/// One map cell: its two values and the simulate report, or the error of this cell.
#[derive(Debug, Clone, PartialEq)]
pub struct MapCell {
    pub x: f64,
    pub y: f64,
    pub result: Result<SimulatePoint, GearError>,
    /// STE p2p per stage when the map asked for it (`None`: not asked, or an invalid design).
    pub ste_p2p_m: Option<Result<[f64; 2], GearError>>,
}

/// The numbers a map table or the optimiser reads of one design, per stage (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignMeasures {
    /// τ, ΔK, RMS dynamic F_x/F_z, DTE 1× (`None`: the run gave no response for that stage).
    pub stages: [Option<StageMeasures>; 2],
    /// RMS of the dynamic normal mesh force [N].
    pub rms_mesh_force_n: [Option<f64>; 2],
    /// ISO 6336-1 method B K_v [-].
    pub kv: [f64; 2],
    /// Total contact ratio ε_γ [-].
    pub eps_gamma: [f64; 2],
    /// Static net axial force on the intermediate shaft (gears 2 and 3) [N].
    pub intermediate_shaft_axial_n: f64,
}

impl DesignMeasures {
    /// The measures of a simulate report.
    pub fn of(r: &report::SimulateReport) -> Self {
        let doc = r.document(false, Vec::new());
        Self {
            stages: std::array::from_fn(|s| doc.stages.get(s).and_then(StageMeasures::of)),
            rms_mesh_force_n: std::array::from_fn(|s| {
                r.dynamics.stages[s]
                    .response
                    .as_ref()
                    .map(|x| x.rms_dynamic_force_n_n)
            }),
            kv: std::array::from_fn(|s| doc.stages[s].iso_dynamic_factor_kv),
            eps_gamma: std::array::from_fn(|s| doc.stages[s].geometry.geometry.eps_gamma),
            intermediate_shaft_axial_n: r.dynamics.intermediate_shaft.net_axial_n,
        }
    }
}

/// The serialised form of a [`MapCell`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapCellDocument<'a> {
    pub x: f64,
    pub y: f64,
    pub result: Option<report::SimulateDocument<'a>>,
    pub error: Option<serde_json::Value>,
    /// Only when the map asked for STE p2p (`--measure ste_p2p`): `[stage 1, stage 2]` [m], or
    /// `null` with `ste_error` when the LTCA of the cell failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ste_p2p_m: Option<Option<[f64; 2]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ste_error: Option<serde_json::Value>,
}

impl MapCell {
    /// The cell as serialised: the simulate document without TVMS curves, or the error object.
    pub fn document(&self) -> MapCellDocument<'_> {
        let (result, error) = match &self.result {
            Ok(r) => (Some(r.report.document(false, r.notes.clone())), None),
            Err(e) => (None, Some(e.to_json())),
        };
        MapCellDocument {
            x: self.x,
            y: self.y,
            result,
            error,
            ste_p2p_m: self.ste_p2p_m.as_ref().map(|r| r.as_ref().ok().copied()),
            ste_error: self
                .ste_p2p_m
                .as_ref()
                .and_then(|r| r.as_ref().err().map(GearError::to_json)),
        }
    }

    /// Every measure of the cell's design (`None`: an invalid design).
    pub fn design_measures(&self) -> Option<DesignMeasures> {
        self.result
            .as_ref()
            .ok()
            .map(|r| DesignMeasures::of(&r.report))
    }

    /// The summary measures of each stage (`None`: an invalid design or a run without results).
    pub fn measures(&self) -> [Option<StageMeasures>; 2] {
        match &self.result {
            Ok(r) => {
                let doc = r.report.document(false, Vec::new());
                std::array::from_fn(|s| doc.stages.get(s).and_then(StageMeasures::of))
            }
            Err(_) => [None, None],
        }
    }
}

impl Serialize for MapCell {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.document().serialize(serializer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_are_checked_before_work() {
        let m = MapPlan::new("beta_stage1_deg=9:12:3", "beta_stage2_deg=10:14:2").unwrap();
        assert_eq!(m.x.values, vec![9.0, 12.0]);
        assert_eq!(m.y.values, vec![10.0, 12.0, 14.0]);
        assert_eq!(m.len(), 6);
        // y-major
        assert_eq!(m.point(0), (9.0, 10.0));
        assert_eq!(m.point(1), (12.0, 10.0));
        assert_eq!(m.point(5), (12.0, 14.0));
        let err = |x: &str, y: &str| MapPlan::new(x, y).unwrap_err();
        assert_eq!(
            err("nope=1:2:1", "beta_stage2_deg=1:2:1").parameter(),
            "--x"
        );
        assert_eq!(
            err("beta_stage1_deg=1:2:1", "beta_stage1_deg=1:2:1").parameter(),
            "--y"
        );
        assert_eq!(
            err("beta_deg=1:2:1", "beta_stage2_deg=1:2:1").parameter(),
            "--y"
        );
        assert_eq!(
            err("beta_stage1_deg=5:1:1", "beta_stage2_deg=1:2:1").parameter(),
            "--x.beta_stage1_deg.end"
        );
        assert_eq!(
            err("beta_stage1_deg", "beta_stage2_deg=1:2:1").parameter(),
            "--x"
        );
        // 100 × 100 = 10 000 cells is allowed; 101 × 100 is not
        assert!(MapPlan::new("beta_stage1_deg=0:99:1", "beta_stage2_deg=0:99:1").is_ok());
        let e = err("beta_stage1_deg=0:100:1", "beta_stage2_deg=0:99:1");
        assert!(matches!(e, GearError::InvalidParameter { value, .. } if value == 10_100.0));
    }

    #[test]
    fn every_axis_has_a_unit_and_a_default_range_the_core_accepts() {
        let base = crate::presets::ev_reducer();
        let axes = axis_defaults(&base);
        assert_eq!(axes.len(), SweepParameter::ALL.len());
        let by = |p: SweepParameter| axes.iter().find(|a| a.parameter == p).unwrap();
        use SweepParameter::*;
        // The preset (reference/ev-reducer.md): b₁ = 35 mm, x_n = 0, no relief, 100 N·m.
        let b1 = by(FaceWidthStage1Mm);
        assert_eq!((b1.unit, b1.value), ("mm", 35.0));
        assert_eq!((b1.start, b1.end, b1.step), (21.0, 49.0, 7.0));
        let t = by(InputTorqueNm);
        assert_eq!((t.unit, t.start, t.end, t.step), ("N·m", 50.0, 150.0, 25.0));
        let x2 = by(PinionProfileShiftStage2);
        assert_eq!((x2.unit, x2.start, x2.end, x2.step), ("", -0.4, 0.4, 0.2));
        assert_eq!(by(BetaStage1Deg).unit, "°");
        assert_eq!(by(TipReliefStage1Um).unit, "µm");
        for a in &axes {
            // Each default parses as an axis, holds 4…8 values with the base value among them when
            // it is inside the range, and both ends give a parameter set that validates.
            let text = format!("{}={}:{}:{}", a.parameter.name(), a.start, a.end, a.step);
            let ax = MapAxis::parse(&text, "--x").unwrap();
            assert!(
                (4..=8).contains(&ax.values.len()),
                "{text}: {:?}",
                ax.values
            );
            for v in [a.start, a.end] {
                let p = sweep::apply(&base, a.parameter, v).unwrap();
                assert!(p.validate().is_ok(), "{text} at {v}: {:?}", p.validate());
            }
            assert!(a.value.is_finite());
        }
    }
}
