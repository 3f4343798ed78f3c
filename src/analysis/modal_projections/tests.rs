use super::*;
use crate::element::Theory;
use crate::laminate::{Laminate, Layer, Role, DEFAULT_SHEAR_CORRECTION};
use crate::material::builtin_material;
use crate::model::{Beam, TipMass};
use crate::numeric::inverse_iteration::CLUSTER_RELATIVE;

fn paper_model(theory: Theory, elements: usize) -> Model {
    let layer = |name: &str, t: f64, role: Role| Layer {
        material: builtin_material(name).unwrap(),
        thickness: t,
        role,
    };
    let layers = vec![
        layer("PVF2", 0.11e-3, Role::Sensor),
        layer("PZT", 0.5e-3, Role::Actuator),
        layer("Al", 2.5e-3, Role::Host),
        layer("PZT", 0.5e-3, Role::Actuator),
        layer("PVF2", 0.11e-3, Role::Sensor),
    ];
    let section = Laminate::new(layers, 2.0 * 3.72e-3)
        .unwrap()
        .section(DEFAULT_SHEAR_CORRECTION)
        .unwrap();
    let beam = Beam {
        theory,
        length: 10.0 * section.thickness,
        elements,
    };
    Model::new(
        &section,
        &beam,
        Some(TipMass::sphere(2840.0, 3.72e-3 / 4.0)),
    )
    .unwrap()
}

#[test]
fn few_solves_per_mode_and_rayleigh_quotients_for_the_high_modes() {
    let model = paper_model(Theory::Timoshenko, 40);
    let rows: [&[f64]; 1] = [&model.channels[0].actuator];
    let (p, stats) = modal_projections_with_stats(&model, &rows).unwrap();
    let n = model.dofs();
    assert_eq!(p.angular_frequencies.len(), n);
    assert!(p.angular_frequencies.windows(2).all(|w| w[0] < w[1]));
    assert!(stats.solves <= 4 * n, "{stats:?}");
    assert!(stats.rayleigh_quotient_modes > 0 && stats.rayleigh_quotient_modes < n);
    assert!(stats.clusters >= n / 2, "{stats:?}");
    assert!(stats.band_error_ratio < 1.0, "{stats:?}");
    assert!(stats.shift_updates <= n / 10, "{stats:?}");
}

/// A pencil with exactly double (coupling 0) or very close (coupling 1e-9) eigenvalues:
/// two copies of the same banded block. Projections onto a double eigenvalue's plane are
/// not unique, the completeness identities are: `Σ_k (φ_kᵀ a)(φ_kᵀ b) = aᵀ M⁻¹ b` and
/// `Σ_k (φ_kᵀ a)² / λ_k = aᵀ K⁻¹ a`.
#[test]
fn clusters_of_double_eigenvalues() {
    use faer::linalg::solvers::Solve;
    for coupling in [0.0, 1e-9, 1e-5] {
        let mut model = paper_model(Theory::Timoshenko, 20);
        let n = model.dofs();
        let half = n / 2;
        let block = |i: usize, j: usize| -> (f64, f64) {
            // K: pentadiagonal SPD, M: tridiagonal SPD (same for both halves)
            let d = i.abs_diff(j);
            let k = match d {
                0 => 6.0 + 0.01 * (i % 7) as f64,
                1 => -2.5,
                2 => 0.5,
                _ => 0.0,
            };
            let m = match d {
                0 => 1.0 + 0.1 * (i % 3) as f64,
                1 => 0.2,
                _ => 0.0,
            };
            (k, m)
        };
        model.stiffness = faer::Mat::from_fn(n, n, |i, j| {
            if (i < half) == (j < half) {
                block(i % half, j % half).0
            } else if (i == half - 1 && j == half) || (i == half && j == half - 1) {
                -coupling
            } else {
                0.0
            }
        });
        model.mass = faer::Mat::from_fn(n, n, |i, j| {
            if (i < half) == (j < half) {
                block(i % half, j % half).1
            } else {
                0.0
            }
        });
        let a: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin() + 0.1).collect();
        let b: Vec<f64> = (0..n).map(|i| (0.7 * i as f64).cos()).collect();
        let rows: [&[f64]; 2] = [&a, &b];
        let (p, stats) = modal_projections_with_stats(&model, &rows).unwrap();
        let l: Vec<f64> = p.angular_frequencies.iter().map(|w| w * w).collect();
        let min_gap = l
            .windows(2)
            .map(|w| (w[1] - w[0]) / w[1])
            .fold(1.0, f64::min);
        eprintln!("coupling {coupling}: {stats:?}, smallest relative gap {min_gap:.1e}");
        if coupling == 0.0 {
            assert_eq!(stats.clusters, n / 2, "{stats:?}");
        }
        if coupling < 1e-6 {
            assert!(stats.largest_cluster >= 2, "{stats:?}");
        }
        let lambdas: Vec<f64> = p.angular_frequencies.iter().map(|w| w * w).collect();
        let solve = |mat: &faer::Mat<f64>, r: &[f64]| -> Vec<f64> {
            let rhs = faer::Mat::from_fn(n, 1, |i, _| r[i]);
            let x = mat.partial_piv_lu().solve(&rhs);
            (0..n).map(|i| x[(i, 0)]).collect()
        };
        let m_inv_b = solve(&model.mass, &b);
        let k_inv_a = solve(&model.stiffness, &a);
        let want_ab = crate::model::dot(&a, &m_inv_b);
        let got_ab: f64 = p.projections[0]
            .iter()
            .zip(&p.projections[1])
            .map(|(x, y)| x * y)
            .sum();
        let want_k = crate::model::dot(&a, &k_inv_a);
        let got_k: f64 = p.projections[0]
            .iter()
            .zip(&lambdas)
            .map(|(x, l)| x * x / l)
            .sum();
        let scale_ab = crate::model::dot(&a, &solve(&model.mass, &a)).sqrt()
            * crate::model::dot(&b, &m_inv_b).sqrt();
        // Pairs outside clusters (relative gap g > CLUSTER_RELATIVE) are computed
        // independently: their M-orthogonality, hence the identities, hold to ≈ ε / g.
        let min_singleton_gap = l
            .windows(2)
            .map(|w| (w[1] - w[0]) / w[1])
            .filter(|g| *g > CLUSTER_RELATIVE)
            .fold(1.0, f64::min);
        let tol = 1e-12 + 10.0 * f64::EPSILON / min_singleton_gap;
        assert!(
            (got_ab - want_ab).abs() < tol * scale_ab,
            "coupling {coupling}: aᵀM⁻¹b {got_ab} vs {want_ab} (tolerance {tol:.1e})"
        );
        eprintln!(
            "coupling {coupling}: identities off by {:.1e}, {:.1e} (tolerance {tol:.1e})",
            (got_ab - want_ab).abs() / scale_ab,
            (got_k - want_k).abs() / want_k
        );
        assert!(
            (got_k - want_k).abs() < tol * want_k,
            "coupling {coupling}: aᵀK⁻¹a {got_k} vs {want_k}"
        );
        assert!(p.max_residual < 1e-14, "{}", p.max_residual);
        // Eigenvalues against the dense route (K-Cholesky, all shapes).
        let dense = crate::analysis::modal::modal(&model, 0).unwrap();
        for (x, y) in p.angular_frequencies.iter().zip(&dense.angular_frequencies) {
            assert!((x - y).abs() < 1e-12 * y, "{x} vs {y}");
        }
    }
}

/// `SMARTBEAM_ELEMENTS`, default 1000 (the ignored timing and dump tools).
fn elements_from_env() -> usize {
    std::env::var("SMARTBEAM_ELEMENTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000)
}

/// The rows the closed loop projects onto: actuator, tip deflection, rotation and slope,
/// first sensor charge.
fn output_rows(model: &Model) -> Vec<&[f64]> {
    vec![
        &model.channels[0].actuator,
        &model.tip_deflection_row,
        &model.tip_rotation_row,
        &model.tip_slope_row,
        &model.channels[0].sensor_charge_rows[0],
    ]
}

/// Regression dump: `SMARTBEAM_DUMP=file` writes the frequencies and projections (1000
/// elements unless `SMARTBEAM_ELEMENTS`) if `file` does not exist, else compares against
/// it and prints the largest relative differences.
#[test]
#[ignore = "regression dump; run in release mode with --ignored --nocapture"]
fn modal_projections_dump() {
    let Ok(path) = std::env::var("SMARTBEAM_DUMP") else {
        return;
    };
    let elements = elements_from_env();
    let model = paper_model(Theory::Timoshenko, elements);
    let rows = output_rows(&model);
    let p = modal_projections(&model, &rows).unwrap();
    let mut values = p.angular_frequencies.clone();
    for r in &p.projections {
        values.extend_from_slice(r);
    }
    let path = std::path::Path::new(&path);
    if !path.exists() {
        let text: Vec<String> = values.iter().map(|v| format!("{:e}", v)).collect();
        std::fs::write(path, text.join("\n")).unwrap();
        return;
    }
    let old: Vec<f64> = std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(old.len(), values.len());
    let n = p.angular_frequencies.len();
    let freq = (0..n)
        .map(|k| (values[k] - old[k]).abs() / old[k])
        .fold(0.0, f64::max);
    eprintln!("frequencies: max relative difference {freq:.2e}");
    for r in 0..rows.len() {
        let range = n * (r + 1)..n * (r + 2);
        let scale = old[range.clone()]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = range
            .map(|i| (values[i] - old[i]).abs())
            .fold(0.0, f64::max);
        eprintln!("row {r}: max difference / max |p| = {:.2e}", diff / scale);
    }
}

/// `SMARTBEAM_ELEMENTS=10000 cargo test --release --lib -- --ignored --nocapture
/// modal_projections_timing`
#[test]
#[ignore = "timing; run in release mode with --ignored --nocapture"]
fn modal_projections_timing() {
    let elements = elements_from_env();
    let model = paper_model(Theory::Timoshenko, elements);
    let rows = output_rows(&model);
    // Process CPU time (user + system, all threads) from /proc/self/stat, in seconds.
    let cpu = || -> f64 {
        let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
        let fields: Vec<&str> = stat
            .rsplit_once(')')
            .map_or("", |(_, rest)| rest)
            .split_whitespace()
            .collect();
        let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok());
        ticks(11)
            .zip(ticks(12))
            .map_or(f64::NAN, |(u, s)| (u + s) / 100.0)
    };
    let repeat: usize = std::env::var("SMARTBEAM_REPEAT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (mut banded_wall, mut banded_cpu, mut total_wall, mut total_cpu) =
        (vec![], vec![], vec![], vec![]);
    for _ in 0..repeat {
        let (t, c) = (std::time::Instant::now(), cpu());
        let lambdas = crate::numeric::band_eigen::banded_generalized_eigenvalues(
            model.stiffness.as_ref(),
            model.mass.as_ref(),
            HALF_BANDWIDTH,
        )
        .unwrap();
        banded_wall.push(t.elapsed().as_secs_f64());
        banded_cpu.push(cpu() - c);
        let (t, c) = (std::time::Instant::now(), cpu());
        let (p, stats) = modal_projections_with_stats(&model, &rows).unwrap();
        total_wall.push(t.elapsed().as_secs_f64());
        total_cpu.push(cpu() - c);
        eprintln!(
            "{elements} elements ({} DOFs): modal_projections {:.3} s wall, {:.2} s CPU \
             (banded eigenvalues alone {:.3} s wall, {:.2} s CPU), max residual {:.1e}, \
             λ ratio {:.1e}, {stats:?}",
            model.dofs(),
            total_wall.last().unwrap(),
            total_cpu.last().unwrap(),
            banded_wall.last().unwrap(),
            banded_cpu.last().unwrap(),
            p.max_residual,
            lambdas[lambdas.len() - 1] / lambdas[0]
        );
    }
    eprintln!(
        "median of {repeat}: modal_projections {:.3} s wall, {:.2} s CPU; banded \
         eigenvalues {:.3} s wall, {:.2} s CPU",
        median(total_wall),
        median(total_cpu),
        median(banded_wall),
        median(banded_cpu)
    );
}
