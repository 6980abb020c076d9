//! The optimiser's static path ([`report::static_report`], used by `evaluate` for τ, ΔK, STE p2p
//! and the constraints) gives the numbers of the full dynamic run ([`report::simulate_report`]),
//! bit for bit.
#![cfg(not(target_arch = "wasm32"))]

use geardyn::map::DesignMeasures;
use geardyn::optimize::{evaluate, Constraints, Objective};
use geardyn::sweep::{apply, SweepParameter};
use geardyn::{presets, report, Design, ReducerParams};

fn design(beta1_deg: f64, beta2_deg: f64) -> ReducerParams {
    let p = apply(
        &presets::ev_reducer(),
        SweepParameter::BetaStage1Deg,
        beta1_deg,
    )
    .unwrap();
    apply(&p, SweepParameter::BetaStage2Deg, beta2_deg).unwrap()
}

fn bits<const N: usize>(v: [f64; N]) -> [u64; N] {
    v.map(f64::to_bits)
}

#[test]
fn static_path_equals_the_full_run_bitwise() {
    let cases = [(9.0, 24.0), (15.0, 15.0), (24.0, 10.5)];
    let mut axial = Vec::new();
    for (b1, b2) in cases {
        let p = design(b1, b2);
        let d = Design::new(p.clone()).unwrap();
        let full = report::simulate_report(&d).unwrap();
        let m = DesignMeasures::of(&full);
        let st = report::static_report(&d).unwrap();
        assert_eq!(st.tvms, full.tvms, "β = {b1}/{b2}");
        assert_eq!(st.static_solution, full.dynamics.static_solution);
        assert_eq!(st.intermediate_shaft, full.dynamics.intermediate_shaft);

        let f_max = 2500.0;
        let c = Constraints {
            min_eps_gamma: Some(2.0),
            max_axial_force_n: Some(f_max),
        };
        let stage = |s: usize| m.stages[s].unwrap();
        let tau = evaluate(p.clone(), Objective::Tau, &c).unwrap();
        let dk = evaluate(p.clone(), Objective::DeltaK, &c).unwrap();
        let dte = evaluate(p, Objective::Dte1x, &c).unwrap(); // the full path
        assert_eq!(bits(tau.objective), bits([stage(0).tau, stage(1).tau]));
        assert_eq!(
            bits(dk.objective),
            bits([stage(0).delta_k_n_per_m, stage(1).delta_k_n_per_m])
        );
        for e in [&tau, &dk] {
            assert_eq!(bits(e.eps_gamma), bits(m.eps_gamma));
            assert_eq!(bits(e.eps_gamma), bits(dte.eps_gamma));
            assert_eq!(
                e.intermediate_shaft_axial_n.to_bits(),
                m.intermediate_shaft_axial_n.to_bits()
            );
            assert_eq!(e.violation.to_bits(), dte.violation.to_bits());
        }
        // the violation is the closed form of the constraints
        let a = m.intermediate_shaft_axial_n;
        let expect = (a.abs() - f_max).max(0.0) / f_max
            + m.eps_gamma
                .iter()
                .map(|g| (2.0 - g).max(0.0) / 2.0)
                .sum::<f64>();
        assert_eq!(tau.violation, expect);
        axial.push(a);
    }
    // the designs differ: the comparison is not of one number three times
    assert!(axial[0] != axial[1] && axial[1] != axial[2], "{axial:?}");
    assert!(axial.iter().all(|a| a.abs() > 1.0), "{axial:?}");
}
