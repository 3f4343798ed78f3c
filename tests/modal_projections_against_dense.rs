//! The O(n² b) modal projections (`analysis::modal_projections`) against the dense route
//! with all mode shapes (`analysis::modal::modal`), on the paper's beam, and the
//! completeness identity `Σ_k (φ_kᵀ f)² / ω_k² = fᵀ K⁻¹ f` for a unit tip load.
//!
//! Run with `cargo test --release --test modal_projections_against_dense -- --nocapture`
//! to print the measured differences.

mod common;

use common::{paper_model, paper_tip_mass};
use smartbeam::analysis::modal::modal;
use smartbeam::analysis::modal_projections::modal_projections;
use smartbeam::analysis::statics::{solve_static, StaticLoad};
use smartbeam::element::Theory;
use smartbeam::model::{dot, Model};

/// Measured differences (max over all cases of a size), see `differences`.
struct Measured {
    frequency: f64,
    projection: [f64; 4],
    compliance: f64,
    residual: f64,
}

fn rows(model: &Model) -> [&[f64]; 4] {
    [
        &model.actuator,
        &model.tip_rotation_row,
        &model.tip_slope_row,
        &model.tip_deflection_row,
    ]
}

fn differences(model: &Model) -> Measured {
    let rows = rows(model);
    let got = modal_projections(model, &rows).unwrap();
    let dense = modal(model, model.dofs()).unwrap();
    let n = model.dofs();
    assert_eq!(got.angular_frequencies.len(), n);
    let frequency = got
        .angular_frequencies
        .iter()
        .zip(&dense.angular_frequencies)
        .map(|(a, b)| (a - b).abs() / b)
        .fold(0.0, f64::max);
    let mut projection = [0.0; 4];
    for (r, row) in rows.iter().enumerate() {
        let want: Vec<f64> = dense.mode_shapes.iter().map(|s| dot(row, s)).collect();
        let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        projection[r] = got.projections[r]
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs() / scale)
            .fold(0.0, f64::max);
    }
    // Completeness: Σ (φᵀ f)² / ω² = fᵀ K⁻¹ f = tip deflection under a unit tip load.
    let sum: f64 = got.projections[3]
        .iter()
        .zip(&got.angular_frequencies)
        .map(|(p, w)| p * p / (w * w))
        .sum();
    let statics = solve_static(model, StaticLoad::TipLoad(1.0)).unwrap();
    let compliance = (sum - statics.tip_deflection).abs() / statics.tip_deflection;
    Measured {
        frequency,
        projection,
        compliance,
        residual: got.max_residual,
    }
}

fn check(elements: usize, frequency_tol: f64, projection_tol: f64, compliance_tol: f64) {
    for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
        for tip in [Some(paper_tip_mass()), None] {
            let model = paper_model(theory, 10.0, elements, tip);
            let d = differences(&model);
            eprintln!(
                "{theory:?}, {elements} elements, tip mass {}: ω {:.1e}, projections \
                 (actuator, tip rotation, tip slope, tip deflection) {:.1e} {:.1e} {:.1e} \
                 {:.1e}, compliance {:.1e}, max residual {:.1e}",
                tip.is_some(),
                d.frequency,
                d.projection[0],
                d.projection[1],
                d.projection[2],
                d.projection[3],
                d.compliance,
                d.residual
            );
            assert!(d.frequency < frequency_tol, "ω differs by {:.2e}", d.frequency);
            for (r, p) in d.projection.iter().enumerate() {
                assert!(*p < projection_tol, "row {r}: projection differs by {p:.2e}");
            }
            assert!(
                d.compliance < compliance_tol,
                "completeness identity off by {:.2e}",
                d.compliance
            );
        }
    }
}

#[test]
fn ten_elements() {
    check(10, 1e-9, 1e-9, 1e-9);
}

#[test]
fn fifty_elements() {
    check(50, 1e-9, 1e-9, 1e-9);
}

#[test]
fn two_hundred_elements() {
    check(200, 1e-9, 1e-9, 1e-9);
}

#[test]
fn rows_of_the_wrong_length_are_errors() {
    let model = paper_model(Theory::Timoshenko, 10.0, 5, None);
    let short = vec![1.0; 3];
    assert!(modal_projections(&model, &[&short]).is_err());
    let mut bad = vec![0.0; model.dofs()];
    bad[0] = f64::NAN;
    assert!(modal_projections(&model, &[&bad]).is_err());
    // No rows: frequencies only.
    let got = modal_projections(&model, &[]).unwrap();
    assert_eq!(got.angular_frequencies.len(), model.dofs());
    assert!(got.projections.is_empty());
}
