//! The loop's regularisations (structural damping, amplifier bandwidth, modal truncation)
//! against closed forms and independent constructions: one mode with a first-order
//! filter is a cubic and with a Butterworth a quartic (Vieta's formulas on the computed
//! eigenvalues); at `G = 0` every damped pole is `−ζω ± iω√(1−ζ²)` with Rayleigh's
//! `ζ = α/(2ω) + βω/2` (overdamped: a real pair of product `ω²`, sum `−2ζω`); a truncation
//! that keeps every mode is the full loop to 1e-12, and one that keeps `m` modes is the
//! dense eigen-decomposition of the `m`-mode matrix the test builds itself; the structured
//! route against faer's dense eigen-decomposition of the augmented state matrix on the
//! paper's beam, eigenvalues, calibrated gain and settling time.

mod common;

use common::{paper_model, paper_tip_mass, rel};
use faer::{c64, Mat};
use smartbeam::analysis::closed_loop::{ClosedLoop, Verdict, VerdictBasis};
use smartbeam::analysis::modal::modal;
use smartbeam::analysis::options::Route;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{simulate, ResponseOptions};
use smartbeam::control::{ControlLaw, Controller};
use smartbeam::dynamics::{Amplifier, Damping, LoopDynamics, Truncation};
use smartbeam::element::Theory;

fn plant(dynamics: &LoopDynamics, elements: usize, shapes: bool) -> PlantModes {
    let model = paper_model(Theory::Timoshenko, 10.0, elements, Some(paper_tip_mass()));
    let modes = if shapes {
        PlantModes::with_shapes(&model).unwrap()
    } else {
        PlantModes::new(&model).unwrap()
    };
    modes.with_dynamics(dynamics).unwrap()
}

fn model() -> smartbeam::model::Model {
    paper_model(Theory::Timoshenko, 10.0, 10, Some(paper_tip_mass()))
}

/// Elementary symmetric functions e₁ … e_k of the roots (`Π (λ − zᵢ) = λᵏ − e₁λᵏ⁻¹ + …`).
fn elementary(z: &[c64]) -> Vec<c64> {
    let mut e = vec![c64::new(1.0, 0.0)];
    for &x in z {
        let mut next = e.clone();
        next.push(c64::new(0.0, 0.0));
        for k in 1..next.len() {
            next[k] += e[k - 1] * x;
        }
        e = next;
    }
    e
}

/// The Timoshenko-law loop on `model`'s first mode with modal damping `zeta` and an
/// amplifier of `order` at `bandwidth` (Hz), and that mode's `[ω, b, s, ω_c, g = G J1²]`.
fn one_mode_loop(
    model: &smartbeam::model::Model,
    zeta: f64,
    bandwidth: f64,
    order: u8,
    gain: f64,
) -> (ClosedLoop, [f64; 5]) {
    let dynamics = LoopDynamics {
        damping: Damping::Modal { ratio: zeta },
        amplifier: Some(Amplifier { bandwidth, order }),
        truncation: Truncation::Modes(1),
    };
    let modes = PlantModes::new(model)
        .unwrap()
        .with_dynamics(&dynamics)
        .unwrap();
    let closed = ClosedLoop::with_plant(&modes, ControlLaw::Timoshenko, gain).unwrap();
    let j1 = model.section.actuation_coefficient;
    let data = [
        modes.omegas[0],
        modes.channels[0].actuator[0],
        modes.tip_rotation[0],
        2.0 * std::f64::consts::PI * bandwidth,
        gain * j1 * j1,
    ];
    (closed, data)
}

#[test]
fn one_mode_with_a_first_order_amplifier_is_the_cubic() {
    // (λ + ω_c)(λ² + 2ζωλ + ω²) + ω_c g b s λ = 0.
    let model = model();
    for (zeta, bandwidth, gain) in [(0.0, 2e4, 1700.0), (0.01, 5e3, 1e4), (0.3, 1e5, 50.0)] {
        let (closed, [w, b, s, wc, g]) = one_mode_loop(&model, zeta, bandwidth, 1, gain);
        assert_eq!(closed.eigenvalues.len(), 3);
        let expected = [
            wc + 2.0 * zeta * w,
            w * w + 2.0 * zeta * w * wc + wc * g * b * s,
            wc * w * w,
        ];
        let e = elementary(&closed.eigenvalues);
        for k in 0..3 {
            // a₂ = −e₁, a₁ = e₂, a₀ = −e₃.
            let signed = if k % 2 == 0 { -e[k + 1] } else { e[k + 1] };
            assert!(
                (signed.re - expected[k]).abs() <= 1e-11 * expected[k].abs()
                    && signed.im.abs() <= 1e-11 * expected[k].abs(),
                "ζ {zeta}, f_c {bandwidth}: coefficient {k}: {signed:?} vs {}",
                expected[k]
            );
        }
        // Each eigenvalue inside its certified disk around a root of the cubic: the
        // residual of the cubic is within the disk's reach.
        for (l, r) in closed.eigenvalues.iter().zip(&closed.error_bounds) {
            let p =
                ((l + wc) * (l * l + l * (2.0 * zeta * w) + w * w) + l * (wc * g * b * s)).norm();
            let scale = (l.norm() + wc) * (l.norm_sqr() + w * w);
            assert!(p <= 1e-12 * scale, "residual {p:e} of {l:?}");
            assert!(*r < 1e-9 * l.norm(), "radius {r:e}");
        }
        assert_eq!(closed.basis, VerdictBasis::ErrorBounds);
    }
}

#[test]
fn one_mode_with_a_butterworth_amplifier_is_the_quartic() {
    // (λ² + √2ω_cλ + ω_c²)(λ² + 2ζωλ + ω²) + ω_c² g b s λ = 0.
    let model = model();
    let (zeta, bandwidth, gain) = (0.02, 2e4, 3000.0);
    let (closed, [w, b, s, wc, g]) = one_mode_loop(&model, zeta, bandwidth, 2, gain);
    assert_eq!(closed.eigenvalues.len(), 4);
    let r2 = std::f64::consts::SQRT_2;
    // Coefficients a₃ … a₀ of λ⁴ + a₃λ³ + a₂λ² + a₁λ + a₀.
    let c = 2.0 * zeta * w;
    let expected = [
        r2 * wc + c,
        wc * wc + r2 * wc * c + w * w,
        wc * wc * c + r2 * wc * w * w + wc * wc * g * b * s,
        wc * wc * w * w,
    ];
    let e = elementary(&closed.eigenvalues);
    for k in 0..4 {
        let signed = if k % 2 == 0 { -e[k + 1] } else { e[k + 1] };
        assert!(
            (signed.re - expected[k]).abs() <= 1e-11 * expected[k].abs(),
            "coefficient {k}: {signed:?} vs {}",
            expected[k]
        );
    }
}

#[test]
fn without_feedback_the_damped_poles_are_the_closed_form() {
    let model = model();
    let exact = modal(&model, 0).unwrap().angular_frequencies;
    for damping in [
        Damping::Modal { ratio: 0.01 },
        Damping::Modal { ratio: 0.5 },
        // ζ = α/(2ω) + βω/2 reaches 1 near 1.1 MHz: modes on both sides.
        Damping::Rayleigh {
            alpha: 40.0,
            beta: 2.9e-7,
        },
    ] {
        let dynamics = LoopDynamics {
            damping,
            ..Default::default()
        };
        for shapes in [false, true] {
            let modes = plant(&dynamics, 10, shapes);
            let route = if shapes {
                Route::Dense
            } else {
                Route::Structured
            };
            let closed =
                ClosedLoop::with_route(&modes, ControlLaw::Timoshenko, 0.0, route).unwrap();
            let stability = closed.stability();
            assert_eq!(stability.verdict, Verdict::AsymptoticallyStable);
            for &w in &exact {
                let zeta = damping.ratio(w);
                let poles: Vec<c64> = if zeta < 1.0 {
                    let p = c64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt());
                    vec![p, p.conj()]
                } else {
                    let r = (zeta * zeta - 1.0).sqrt();
                    vec![
                        c64::new(-w * (zeta - r), 0.0),
                        c64::new(-w * (zeta + r), 0.0),
                    ]
                };
                for p in poles {
                    let nearest = closed
                        .eigenvalues
                        .iter()
                        .map(|l| (l - p).norm())
                        .fold(f64::INFINITY, f64::min);
                    // The plant frequencies themselves agree to ~1e-13 between routes.
                    assert!(
                        nearest <= 1e-10 * p.norm(),
                        "{damping:?} ({route:?}): pole {p:?} missed by {nearest:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn keeping_every_mode_is_the_full_loop() {
    let model = model();
    let base = ResponseOptions {
        record_history: false,
        ..Default::default()
    };
    let controller = Controller::new(ControlLaw::Timoshenko, None, Some(500.0), false).unwrap();
    let full = simulate(&model, &controller, &base).unwrap();
    for truncation in [Truncation::Modes(20), Truncation::MaxFrequency(1e12)] {
        let options = ResponseOptions {
            dynamics: LoopDynamics {
                truncation,
                ..Default::default()
            },
            ..base
        };
        let kept = simulate(&model, &controller, &options).unwrap();
        assert!(rel(kept.gain, full.gain) <= 1e-12, "{truncation:?}");
        assert!(rel(kept.peak_voltage, full.peak_voltage) <= 1e-12);
        assert!(rel(kept.settling_time.unwrap(), full.settling_time.unwrap()) <= 1e-12);
    }
}

#[test]
fn a_truncated_loop_is_the_loop_on_the_kept_modes() {
    // Built here from the dense modal analysis: the m lowest modes, A = [[0, Ω], [−Ω, −g b sᵀ]].
    let model = model();
    let plant_full = modal(&model, 6).unwrap();
    let dofs = model.dofs();
    let project = |row: &[f64], k: usize| -> f64 {
        (0..dofs)
            .map(|i| plant_full.mode_shapes[k][i] * row[i])
            .sum()
    };
    let kept = 6;
    let j1 = model.section.actuation_coefficient;
    let gain = 1700.0;
    let g = gain * j1 * j1;
    let omegas = &plant_full.angular_frequencies[..kept];
    let b: Vec<f64> = (0..kept)
        .map(|k| project(&model.channels[0].actuator, k))
        .collect();
    let s: Vec<f64> = (0..kept)
        .map(|k| project(&model.tip_rotation_row, k))
        .collect();
    let a = Mat::<f64>::from_fn(2 * kept, 2 * kept, |i, j| match (i < kept, j < kept) {
        (true, false) if j - kept == i => omegas[i],
        (false, true) if i - kept == j => -omegas[j],
        (false, false) => -g * b[i - kept] * s[j - kept],
        _ => 0.0,
    });
    let eigen = faer::linalg::solvers::Eigen::new_from_real(a.as_ref()).unwrap();
    let reference: Vec<c64> = (0..2 * kept).map(|k| eigen.S()[k]).collect();
    let f_max = omegas[kept - 1] / (2.0 * std::f64::consts::PI) * 1.0001;
    let dynamics = LoopDynamics {
        truncation: Truncation::MaxFrequency(f_max),
        ..Default::default()
    };
    let modes = plant(&dynamics, 10, false);
    assert_eq!(modes.len(), kept);
    let closed = ClosedLoop::with_plant(&modes, ControlLaw::Timoshenko, gain).unwrap();
    for r in &reference {
        let nearest = closed
            .eigenvalues
            .iter()
            .map(|l| (l - r).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest <= 1e-9 * r.norm(), "{r:?} missed by {nearest:e}");
    }
}

#[test]
fn structured_and_dense_routes_agree_with_regularisations() {
    let model = paper_model(Theory::Timoshenko, 10.0, 20, Some(paper_tip_mass()));
    let settings = [
        LoopDynamics {
            damping: Damping::Modal { ratio: 0.01 },
            ..Default::default()
        },
        LoopDynamics {
            damping: Damping::Rayleigh {
                alpha: 20.0,
                beta: 1e-8,
            },
            ..Default::default()
        },
        LoopDynamics {
            amplifier: Some(Amplifier {
                bandwidth: 2e4,
                order: 1,
            }),
            ..Default::default()
        },
        LoopDynamics {
            damping: Damping::Modal { ratio: 0.005 },
            amplifier: Some(Amplifier {
                bandwidth: 5e4,
                order: 2,
            }),
            truncation: Truncation::MaxFrequency(1e6),
        },
    ];
    for dynamics in settings {
        for law in [ControlLaw::Timoshenko, ControlLaw::EulerBernoulli] {
            let controller = Controller::new(law, None, Some(500.0), false).unwrap();
            let mut results = Vec::new();
            for route in [Route::Structured, Route::Dense] {
                let options = ResponseOptions {
                    record_history: false,
                    route,
                    dynamics,
                    ..Default::default()
                };
                results.push(simulate(&model, &controller, &options).unwrap());
            }
            let (s, d) = (&results[0], &results[1]);
            assert!(
                rel(s.gain, d.gain) <= 1e-8,
                "{dynamics:?} {law:?}: {} {}",
                s.gain,
                d.gain
            );
            assert_eq!(
                s.stability.verdict, d.stability.verdict,
                "{dynamics:?} {law:?}"
            );
            match (s.settling_time, d.settling_time) {
                (Some(a), Some(b)) => assert!(rel(a, b) <= 1e-8, "{a} {b}"),
                (None, None) => {}
                other => panic!("{dynamics:?} {law:?}: settling {other:?}"),
            }
            // Every dense eigenvalue in a structured disk (with the dense bound added).
            let ls = &s.stability;
            for (l, bound) in d
                .stability
                .eigenvalues
                .iter()
                .zip(&d.stability.error_bounds)
            {
                let l = c64::new(l[0], l[1]);
                let hit =
                    ls.eigenvalues.iter().zip(&ls.error_bounds).any(|(m, r)| {
                        (c64::new(m[0], m[1]) - l).norm() <= r + bound + 1e-9 * l.norm()
                    });
                assert!(hit, "{dynamics:?} {law:?}: {l:?} not matched");
            }
        }
    }
}

#[test]
fn a_filter_removes_the_energy_guarantee_and_can_destabilise() {
    // A Butterworth amplifier at 20 kHz adds phase lag at the 390 kHz shear-spectrum
    // modes of the paper's beam: the collocated loop, stable by Lyapunov without it,
    // becomes unstable (certified). The first-order filter at the same cut-off does not.
    let gain = 1950.0;
    let verdicts: Vec<(u8, Verdict, f64)> = [1u8, 2]
        .iter()
        .map(|&order| {
            let dynamics = LoopDynamics {
                amplifier: Some(Amplifier {
                    bandwidth: 2e4,
                    order,
                }),
                ..Default::default()
            };
            let structured =
                ClosedLoop::with_plant(&plant(&dynamics, 10, false), ControlLaw::Timoshenko, gain)
                    .unwrap()
                    .stability();
            let dense = ClosedLoop::with_route(
                &plant(&dynamics, 10, true),
                ControlLaw::Timoshenko,
                gain,
                Route::Dense,
            )
            .unwrap()
            .stability();
            assert_eq!(structured.basis, VerdictBasis::ErrorBounds);
            assert_eq!(structured.verdict, dense.verdict, "order {order}");
            assert!(
                (structured.max_real_part - dense.max_real_part).abs()
                    <= structured.max_real_part_error + dense.max_real_part_error + 1e-6
            );
            (order, structured.verdict, structured.max_real_part)
        })
        .collect();
    assert_eq!(verdicts[0].1, Verdict::AsymptoticallyStable, "{verdicts:?}");
    assert_eq!(verdicts[1].1, Verdict::Unstable, "{verdicts:?}");
}

#[test]
fn bad_regularisation_input_names_the_key() {
    for (sets, key) in [
        (
            vec!["damping.modal_ratio=0.01", "damping.rayleigh=[1,1e-9]"],
            "damping.",
        ),
        (vec!["damping.modal_ratio=-0.01"], "damping.modal_ratio"),
        (vec!["damping.rayleigh=[1]"], "damping.rayleigh"),
        (vec!["control.filter_order=2"], "control.filter_order"),
        (
            vec!["control.bandwidth=2e4", "control.filter_order=3"],
            "control.filter_order",
        ),
        (vec!["control.bandwidth=0"], "control.bandwidth"),
        (vec!["beam.modes=0"], "beam.modes"),
        (vec!["beam.max_frequency=1"], "beam.max_frequency"),
        (
            vec![
                "damping.modal_ratio=0.01",
                "control.saturate=true",
                "control.gain=1000",
            ],
            "control.saturate",
        ),
    ] {
        let mut args = vec!["simulate", "cases/paper.toml"];
        for s in &sets {
            args.extend(["--set", s]);
        }
        let out = common::run_smartbeam(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{sets:?}: {stderr}");
        assert!(stderr.contains(key), "{sets:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{sets:?}: no half output");
    }
}
