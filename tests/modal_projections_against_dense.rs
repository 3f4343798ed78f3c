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

use faer::linalg::solvers::Solve;
use faer::Mat;

/// Measured differences (max over the modes), see `differences`.
struct Measured {
    /// max_k |ω_k − ω_k^dense| / ω_k^dense.
    frequency_raw: f64,
    /// The same divided by `1 + λ_k / λ_1`: the dense route's own eigenvalues carry a
    /// relative error `≈ ε λ_k / λ_1` (K-Cholesky reduction, `crate::numeric::band_eigen` docs).
    frequency: f64,
    /// max_k |ω_k − ω_k^RQ| / (ω_k^RQ (1 + |y|ᵀ|K||y| / yᵀKy)), ω^RQ the Rayleigh quotient
    /// of the refined dense vector `y` (accurate where `xᵀKx` has no cancellation).
    frequency_vs_refined: f64,
    /// Per row: max_k |p_k − p_k^dense| / max_k |p_k^dense|.
    projection_raw: [f64; 4],
    /// Per row: the same against the refined dense vectors.
    projection: [f64; 4],
    /// |Σ (φᵀ f)² / ω² − fᵀ K⁻¹ f| / fᵀ K⁻¹ f for the unit tip load f.
    compliance: f64,
    residual: f64,
}

fn rows(model: &Model) -> [&[f64]; 4] {
    [
        &model.channels[0].actuator,
        &model.tip_rotation_row,
        &model.tip_slope_row,
        &model.tip_deflection_row,
    ]
}

fn matvec(a: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| (0..n).map(|j| a[(i, j)] * x[j]).sum())
        .collect()
}

/// One step of dense inverse iteration (faer's dense LU, independent of `band_lu`) from the
/// dense mode shape `phi` with the shift `σ = RQ(phi)`: the dense vectors of the high modes
/// carry errors `≈ ε ‖C‖ / gap` of the reduced problem, this removes them. Returns the
/// M-normalised vector (sign of `phi`), its Rayleigh quotient and `|y|ᵀ|K||y| / yᵀKy`.
fn refine(model: &Model, phi: &[f64]) -> (Vec<f64>, f64, f64) {
    let n = phi.len();
    let (k, m) = (&model.stiffness, &model.mass);
    let sigma = dot(phi, &matvec(k, phi)) / dot(phi, &matvec(m, phi));
    let a = Mat::from_fn(n, n, |i, j| k[(i, j)] - sigma * m[(i, j)]);
    let mphi = matvec(m, phi);
    let rhs = Mat::from_fn(n, 1, |i, _| mphi[i]);
    let sol = a.partial_piv_lu().solve(&rhs);
    let mut y: Vec<f64> = (0..n).map(|i| sol[(i, 0)]).collect();
    let s = dot(&y, &matvec(m, &y)).sqrt() * dot(&y, &mphi).signum();
    y.iter_mut().for_each(|v| *v /= s);
    let ky = matvec(k, &y);
    let yky = dot(&y, &ky);
    let rq = yky / dot(&y, &matvec(m, &y));
    let abs_y: Vec<f64> = y.iter().map(|v| v.abs()).collect();
    let abs_k = Mat::from_fn(n, n, |i, j| k[(i, j)].abs());
    let cond = dot(&abs_y, &matvec(&abs_k, &abs_y)) / yky;
    (y, rq, cond)
}

fn max_scaled(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    got.iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs() / scale)
        .fold(0.0, f64::max)
}

fn differences(model: &Model) -> Measured {
    let rows = rows(model);
    let got = modal_projections(model, &rows).unwrap();
    let dense = modal(model, model.dofs()).unwrap();
    let n = model.dofs();
    assert_eq!(got.angular_frequencies.len(), n);
    assert!(got.projections.iter().all(|p| p.len() == n));
    let w = &dense.angular_frequencies;
    let lambda_1 = w[0] * w[0];
    let mut m = Measured {
        frequency_raw: 0.0,
        frequency: 0.0,
        frequency_vs_refined: 0.0,
        projection_raw: [0.0; 4],
        projection: [0.0; 4],
        compliance: 0.0,
        residual: got.max_residual,
    };
    let refined: Vec<(Vec<f64>, f64, f64)> = dense
        .mode_shapes
        .iter()
        .map(|phi| refine(model, phi))
        .collect();
    for k in 0..n {
        let rel = (got.angular_frequencies[k] - w[k]).abs() / w[k];
        m.frequency_raw = m.frequency_raw.max(rel);
        m.frequency = m.frequency.max(rel / (1.0 + w[k] * w[k] / lambda_1));
        let (_, rq, cond) = &refined[k];
        let w_rq = rq.sqrt();
        let rel = (got.angular_frequencies[k] - w_rq).abs() / w_rq;
        m.frequency_vs_refined = m.frequency_vs_refined.max(rel / (1.0 + cond));
    }
    for (r, row) in rows.iter().enumerate() {
        let want: Vec<f64> = dense.mode_shapes.iter().map(|s| dot(row, s)).collect();
        m.projection_raw[r] = max_scaled(&got.projections[r], &want);
        let want: Vec<f64> = refined.iter().map(|(y, _, _)| dot(row, y)).collect();
        m.projection[r] = max_scaled(&got.projections[r], &want);
    }
    // Completeness: Σ (φᵀ f)² / ω² = fᵀ K⁻¹ f = tip deflection under a unit tip load.
    let sum: f64 = got.projections[3]
        .iter()
        .zip(&got.angular_frequencies)
        .map(|(p, w)| p * p / (w * w))
        .sum();
    let statics = solve_static(model, StaticLoad::TipLoad(1.0)).unwrap();
    m.compliance = (sum - statics.tip_deflection).abs() / statics.tip_deflection;
    m
}

/// Tolerances: `frequency` (ω vs dense, divided by `1 + λ_k/λ_1`), `frequency_vs_refined`,
/// `projection_raw` (vs the dense shapes), `projection` (vs the refined dense shapes),
/// `compliance`.
struct Tolerances {
    frequency: f64,
    frequency_vs_refined: f64,
    projection_raw: f64,
    projection: f64,
    compliance: f64,
}

fn check(elements: usize, tol: Tolerances) {
    for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
        for tip in [Some(paper_tip_mass()), None] {
            let model = paper_model(theory, 10.0, elements, tip);
            let d = differences(&model);
            eprintln!(
                "{theory:?}, {elements} el., tip mass {}: ω raw {:.1e}, scaled {:.1e}, vs \
                 refined {:.1e}; projections (actuator, tip rotation, tip slope, tip deflection) \
                 vs dense {:.1e} {:.1e} {:.1e} {:.1e}, vs refined {:.1e} {:.1e} {:.1e} {:.1e}; \
                 compliance {:.1e}; max residual {:.1e}",
                tip.is_some(),
                d.frequency_raw,
                d.frequency,
                d.frequency_vs_refined,
                d.projection_raw[0],
                d.projection_raw[1],
                d.projection_raw[2],
                d.projection_raw[3],
                d.projection[0],
                d.projection[1],
                d.projection[2],
                d.projection[3],
                d.compliance,
                d.residual
            );
            assert!(d.frequency < tol.frequency, "ω: {:.2e}", d.frequency);
            assert!(
                d.frequency_vs_refined < tol.frequency_vs_refined,
                "ω vs refined: {:.2e}",
                d.frequency_vs_refined
            );
            for r in 0..4 {
                assert!(
                    d.projection_raw[r] < tol.projection_raw,
                    "row {r}: projection differs from dense by {:.2e}",
                    d.projection_raw[r]
                );
                assert!(
                    d.projection[r] < tol.projection,
                    "row {r}: projection differs from refined dense by {:.2e}",
                    d.projection[r]
                );
            }
            assert!(
                d.compliance < tol.compliance,
                "completeness identity off by {:.2e}",
                d.compliance
            );
            assert!(d.residual < 1e-15, "residual {:.2e}", d.residual);
        }
    }
}

// Tolerances: about 4× the largest difference measured over the four cases of a size
// (Timoshenko / Euler–Bernoulli, with / without tip mass; release build, 2026-12-15):
//
// | elements | ω scaled | ω vs refined | proj. vs dense | proj. vs refined | compliance |
// |---|---|---|---|---|---|
// | 10  | 9.6e-14 | 2.0e-16 | 9.5e-11 | 3.2e-13 | 4.2e-13 |
// | 50  | 3.7e-12 | 3.8e-16 | 4.7e-9  | 7.8e-12 | 1.9e-12 |
// | 200 | 1.0e-9  | 7.7e-16 | 6.2e-7  | 4.5e-9  | 5.0e-9  |
//
// The raw differences from the dense route are dominated by the dense route's own errors in
// the high modes (its eigenvalues: ε λ_k / λ_1 relative, its shapes: residuals up to 1e-11
// against ≤ 1e-16 here); against the refined dense vectors they shrink by 10²–10⁴. What is
// left at 200 Euler–Bernoulli elements (1e-9 in ω_1, 4.5e-9 in the tip-deflection
// projection of mode 1, 5e-9 in the compliance) is the conditioning of the lowest modes of
// the fine mesh (ε n_el⁴ ≈ 4e-7 is the documented limit of the K-Cholesky route; the static
// FE tip deflection itself differs from the nodally exact P L³ / 3 EI by 1.3e-8).

#[test]
fn ten_elements() {
    check(
        10,
        Tolerances {
            frequency: 5e-13,
            frequency_vs_refined: 1e-15,
            projection_raw: 5e-10,
            projection: 2e-12,
            compliance: 2e-12,
        },
    );
}

#[test]
fn fifty_elements() {
    check(
        50,
        Tolerances {
            frequency: 2e-11,
            frequency_vs_refined: 2e-15,
            projection_raw: 2e-8,
            projection: 4e-11,
            compliance: 1e-11,
        },
    );
}

#[test]
fn two_hundred_elements() {
    check(
        200,
        Tolerances {
            frequency: 5e-9,
            frequency_vs_refined: 4e-15,
            projection_raw: 3e-6,
            projection: 2e-8,
            compliance: 2e-8,
        },
    );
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

/// Where the differences are: `cargo test --release --test modal_projections_against_dense
/// -- --ignored --nocapture diagnose`.
#[test]
#[ignore = "diagnostic printout"]
fn diagnose() {
    for (theory, elements, tip) in [
        (Theory::EulerBernoulli, 200, Some(paper_tip_mass())),
        (Theory::EulerBernoulli, 200, None),
    ] {
        let model = paper_model(theory, 10.0, elements, tip);
        let rows = rows(&model);
        let got = modal_projections(&model, &rows).unwrap();
        let dense = modal(&model, model.dofs()).unwrap();
        let n = model.dofs();
        let refined: Vec<(Vec<f64>, f64, f64)> = dense
            .mode_shapes
            .iter()
            .map(|phi| refine(&model, phi))
            .collect();
        for r in [0, 3] {
            let want: Vec<f64> = refined.iter().map(|(y, _, _)| dot(rows[r], y)).collect();
            let dw: Vec<f64> = dense.mode_shapes.iter().map(|y| dot(rows[r], y)).collect();
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let mut worst: Vec<(f64, usize)> = (0..n)
                .map(|k| ((got.projections[r][k] - want[k]).abs() / scale, k))
                .collect();
            worst.sort_by(|a, b| b.0.total_cmp(&a.0));
            for &(d, k) in worst.iter().take(3) {
                eprintln!(
                    "{theory:?} tip {} row {r} mode {k}: ours {:.12e} refined {:.12e} dense {:.12e} (diff {d:.1e}), ω ours {:.12e} dense {:.12e} rq {:.12e}",
                    tip.is_some(),
                    got.projections[r][k],
                    want[k],
                    dw[k],
                    got.angular_frequencies[k],
                    dense.angular_frequencies[k],
                    refined[k].1.sqrt()
                );
            }
        }
        let st = solve_static(&model, StaticLoad::TipLoad(1.0)).unwrap();
        let exact = model.length.powi(3) / (3.0 * model.section.bending_stiffness);
        eprintln!(
            "static tip deflection {:.15e}, PL³/3EI {:.15e}",
            st.tip_deflection, exact
        );
        let sum: f64 = got.projections[3]
            .iter()
            .zip(&got.angular_frequencies)
            .map(|(p, w)| p * p / (w * w))
            .sum();
        let sumd: f64 = dense
            .mode_shapes
            .iter()
            .zip(&dense.angular_frequencies)
            .map(|(p, w)| p[n - 2] * p[n - 2] / (w * w))
            .sum();
        eprintln!("modal sums: ours {sum:.15e} dense {sumd:.15e}");
    }
}
