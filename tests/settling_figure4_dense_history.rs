//! Reference: brute force. For every point of the paper's Figure 4 (L/h = 5 … 50 step 0.5,
//! with and without the tip sphere, both theories with their own law calibrated to 500 V,
//! 10 elements), the tip deflection `W(L,t)` is rebuilt from the closed loop's eigenpairs
//! and sampled densely after the reported 2 % settling time.
//!
//! Test goal: no sample after the settling time lies outside the band `0.02 |W(L,0)|`, and
//! the band is reached within one sample before it (the settling time is the *last*
//! crossing, neither early nor late). The two cases that the former sampled search got
//! wrong are pinned to the values of an independent dense scan (issue 7: 0.146869 s and
//! 46.81 ms reported, 0.148264 s and 46.93 ms true).

mod common;

use common::{paper_model, paper_tip_mass};
use rayon::prelude::*;
use smartbeam::analysis::closed_loop::ClosedLoop;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{initial_state, simulate, ResponseOptions};
use smartbeam::control::{ControlLaw, Controller};
use smartbeam::element::Theory;
use smartbeam::model::TipMass;

/// Samples per first-mode period of the dense history.
const SAMPLES_PER_PERIOD: f64 = 400.0;

struct Checked {
    settling: f64,
    /// Largest |W(L,t)| / level over the dense samples after the settling time.
    worst_after: f64,
    /// |W| / level at the sample just before the settling time (within one sample step).
    just_before: f64,
}

fn check(theory: Theory, aspect: f64, tip: Option<TipMass>) -> Checked {
    let model = paper_model(theory, aspect, 10, tip);
    let law = ControlLaw::designed_for(theory);
    let controller = Controller::new(law, None, Some(500.0), false).unwrap();
    let options = ResponseOptions {
        record_history: false,
        ..ResponseOptions::default()
    };
    let sim = simulate(&model, &controller, &options).unwrap();
    let settling = sim.settling_time.expect("every Figure 4 case settles");
    // Rebuilt from the public closed-loop API: eigenpairs → modal coordinates → W(L,t),
    // then plain sampling (what is checked is the search, not the eigen-solve).
    let plant = PlantModes::with_shapes(&model).unwrap();
    let closed = ClosedLoop::with_plant(&plant, law, sim.gain).unwrap();
    let (d0, v0) = initial_state(&model, 0.05).unwrap();
    let (c, _) = closed.initial_coordinates(&plant.modal_state(&model, &d0, &v0).unwrap());
    let signal = closed.output(&closed.displacement_output(&plant.tip_deflection), &c);
    let tip = |t: f64| signal.value(t);
    let level = 0.02 * tip(0.0).abs();
    let period = 2.0 * std::f64::consts::PI / closed.omegas[0];
    let step = period / SAMPLES_PER_PERIOD;
    let mut worst_after: f64 = 0.0;
    let mut t = settling + 1e-12 * settling;
    while t < 1.5 * settling {
        worst_after = worst_after.max(tip(t).abs() / level);
        t += step;
    }
    // Just before: the lobe that ends at the settling time peaks within a quarter period;
    // sample it densely.
    let mut just_before: f64 = 0.0;
    let mut s = settling - 0.25 * period;
    while s < settling {
        just_before = just_before.max(tip(s).abs() / level);
        s += step / 10.0;
    }
    Checked {
        settling,
        worst_after,
        just_before,
    }
}

#[test]
fn no_dense_sample_after_the_settling_time_leaves_the_band_on_figure_4() {
    let mut points = Vec::new();
    for i in 0..=90 {
        let aspect = 5.0 + 0.5 * i as f64;
        for tip in [None, Some(paper_tip_mass())] {
            for theory in Theory::ALL {
                points.push((theory, aspect, tip));
            }
        }
    }
    let failures: Vec<String> = points
        .par_iter()
        .filter_map(|&(theory, aspect, tip)| {
            let r = check(theory, aspect, tip);
            let what = format!(
                "{theory}, L/h = {aspect}, tip {}: settling {} s",
                tip.is_some(),
                r.settling
            );
            if r.worst_after >= 1.0 {
                Some(format!(
                    "{what}: |W| reaches {} × level after it",
                    r.worst_after
                ))
            } else if r.just_before < 1.0 - 1e-6 {
                Some(format!(
                    "{what}: only {} × level in the quarter period before it",
                    r.just_before
                ))
            } else {
                None
            }
        })
        .collect();
    assert_eq!(points.len(), 364);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn settling_times_the_sampled_search_got_wrong_match_an_independent_scan() {
    // Issue 7: an independent scan of response.csv at output_step = 1e-6 s.
    let timoshenko = check(Theory::Timoshenko, 23.0, None);
    assert!(
        (timoshenko.settling - 0.148264).abs() < 2e-6,
        "{}",
        timoshenko.settling
    );
    let euler_bernoulli = check(Theory::EulerBernoulli, 6.5, None);
    assert!(
        (euler_bernoulli.settling - 0.04693).abs() < 1e-5,
        "{}",
        euler_bernoulli.settling
    );
}
