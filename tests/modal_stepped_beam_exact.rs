//! Reference: the exact natural frequencies of a stepped beam (`analytical::SteppedBeam`:
//! exact segment dynamic stiffness, Wittrick–Williams count, bisection), independent of the
//! finite elements. Test goal: the finite-element model of
//! segmented beams (bare–patched–bare, `cases/patched-beam.toml`, and other supports)
//! converges to them at the elements' rates, O(h⁴) Euler–Bernoulli and O(h²) Timoshenko
//! (the Friedman–Kosmatka element's shear strain is constant per element), with the
//! Richardson extrapolation of the leading term landing on the exact value.

// Index loops over the modes mirror the tables they check.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{log_log_slope, rel};
use smartbeam::analysis::modal::modal;
use smartbeam::analytical::{SteppedBeam, UniformBeam};
use smartbeam::element::Theory;
use smartbeam::Case;

const PATCHED: &str = include_str!("../cases/patched-beam.toml");

/// The case with every segment's elements multiplied by `refine` and the given overrides.
fn case(theory: Theory, refine: usize, sets: &[&str]) -> Case {
    let base = Case::from_toml(PATCHED, "patched-beam.toml").unwrap();
    let mut all: Vec<String> = vec![format!("beam.theory={}", theory.key())];
    for (i, s) in base.layout.segments.iter().enumerate() {
        all.push(format!(
            "beam.segments[{i}].elements={}",
            s.elements * refine
        ));
    }
    all.extend(sets.iter().map(|s| s.to_string()));
    base.with_set("test", &all).unwrap()
}

fn exact(case: &Case, count: usize) -> Vec<f64> {
    let segments: Vec<UniformBeam> = case
        .layout
        .segments
        .iter()
        .map(|s| UniformBeam {
            mass_per_length: s.section.mass_per_length,
            rotary_inertia_per_length: s.section.rotary_inertia,
            bending_stiffness: s.section.bending_stiffness,
            shear_stiffness: s.section.shear_stiffness,
            length: s.length,
        })
        .collect();
    let beam = SteppedBeam::new(
        case.beam.theory.into(),
        &segments,
        case.layout.left,
        case.layout.right,
        None,
    )
    .unwrap();
    beam.frequencies(count).unwrap()
}

#[test]
fn stepped_beams_converge_to_the_exact_frequencies_at_the_element_rates() {
    let supports: [&[&str]; 3] = [
        &[],
        &["beam.left=pinned", "beam.right=pinned"],
        &["beam.right=clamped"],
    ];
    for theory in Theory::ALL {
        for sets in supports {
            let modes = 4;
            let reference = exact(&case(theory, 1, sets), modes);
            let mut errors: Vec<Vec<f64>> = vec![Vec::new(); modes];
            let mut finest = Vec::new();
            let refinements = [1, 2, 4];
            for refine in refinements {
                let c = case(theory, refine, sets);
                let found = modal(&c.model().unwrap(), 0).unwrap().angular_frequencies;
                for k in 0..modes {
                    errors[k].push(rel(found[k], reference[k]));
                    assert!(
                        found[k] >= reference[k] * (1.0 - 1e-9),
                        "above the exact value"
                    );
                }
                finest = found;
            }
            let elements: Vec<f64> = refinements.iter().map(|r| (20 * r) as f64).collect();
            let expected = match theory {
                Theory::EulerBernoulli => 4.0,
                Theory::Timoshenko => 2.0,
            };
            for k in 0..modes {
                let (coarse, fine) = (errors[k][1], errors[k][2]);
                if coarse < 1e-7 {
                    // Near the round-off floor of the eigenvalues (≈ ε n⁴ for EB): no rate.
                    eprintln!("{theory} {sets:?} mode {}: error {fine:.2e} (floor)", k + 1);
                    assert!(fine < 1e-7, "{theory} {sets:?} mode {k}: {fine:e}");
                    continue;
                }
                let rate = -log_log_slope(&elements[1..], &errors[k][1..]);
                // Richardson: the leading h^p term removed from the two finest meshes.
                let factor = 2f64.powf(expected);
                let extrapolated = (fine * factor - coarse) / (factor - 1.0);
                eprintln!(
                    "{theory} {sets:?} mode {}: error {fine:.2e} at {} elements, rate \
                     {rate:.2}, extrapolated {extrapolated:.1e}",
                    k + 1,
                    elements[2]
                );
                assert!(
                    (rate - expected).abs() < 0.15,
                    "{theory} {sets:?} mode {k}: {rate}"
                );
                assert!(
                    extrapolated.abs() < 0.05 * fine,
                    "{theory} {sets:?} mode {k}"
                );
            }
            assert!(rel(finest[0], reference[0]) < 1e-4);
        }
    }
}
