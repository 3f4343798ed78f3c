//! The state-space export of a beam of several channels (`smartbeam export`,
//! `Case::state_space`): a MIMO model with one voltage input per channel, checked against
//! references that do not use the code's modal loop or its export.
//!
//! - Closed-loop eigenvalues (modal and physical coordinates) against the physical
//!   first-order form of `M Δ″ + Σ_j G_j J1_j² D_j r_jᵀ Δ′ + K Δ = 0`, assembled from the
//!   model's `M`, `K`, `D_j`, `r_j` and the case's listed gains (`tests/common`), solved by
//!   faer's dense eigen-decomposition; the physical `A`'s lower blocks against `−M⁻¹K` and
//!   `−M⁻¹C` and its feedback rows against `J1_j r_j`.
//! - Open-loop frequency response from `voltage_j` at frequencies between the modes against
//!   the dynamic-stiffness solve `Δ = (K − ω² M)⁻¹ D_j J1_j` (no modes), every output
//!   (tip, every channel's sensor charges, feedback rates `iω J1_k r_k·Δ`), also through
//!   one amplifier filter per channel (times the filter's own `H(iω)`).
//! - Static gain `D − C A⁻¹ B` from `voltage_j` against `statics` under 1 V on channel j
//!   alone (tip deflection, tip rotation, every channel's sensor charges).
//! - Names: `voltage_1 … voltage_m`, `tip_load`; per-channel outputs suffixed `_j`.

mod common;

use common::{channels_damping, eigenvalue_match, PhysicalLoop};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use smartbeam::control::ControlLaw;
use smartbeam::model::Model;
use smartbeam::{Case, Coordinates, LoopKind, StateSpace, StaticLoad};

fn case_file(name: &str) -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name)).unwrap()
}

/// A three-segment cantilever: patch `a` over 0.4 L, 0.2 L bare, patch `b` over the
/// rest, a tip body; the laminates of `cases/two-channel.toml`.
fn three_segment_toml() -> String {
    let two = case_file("cases/two-channel.toml");
    let laminates = &two[two.find("[laminates.patched]").unwrap()..two.find("[beam]").unwrap()];
    format!(
        "{laminates}
[beam]
length = 0.04
[[beam.segments]]
laminate = \"patched\"
patch = \"a\"
fraction = 0.4
elements = 6
[[beam.segments]]
laminate = \"bare\"
fraction = 0.2
elements = 3
[[beam.segments]]
laminate = \"patched\"
patch = \"b\"
elements = 5

[tip_mass]
mass = 2.0e-3
rotary_inertia = 1.0e-8
"
    )
}

/// A test configuration: the case, its law, the listed gains `G_j`.
struct Config {
    label: &'static str,
    case: Case,
    law: ControlLaw,
    gains: Vec<f64>,
}

fn with_sets(text: &str, file: &str, sets: &[String]) -> Case {
    Case::from_toml(text, file)
        .unwrap()
        .with_set("test", sets)
        .unwrap()
}

/// The beam of `text` (file name `file`) at the listed `gains`, under `law` on the beam of
/// that law's theory (the paper's pairing).
fn config(label: &'static str, text: &str, file: &str, gains: [f64; 2], law: ControlLaw) -> Config {
    // The law's key is also its theory's (`timoshenko`, `euler-bernoulli`).
    let key = law.key();
    let sets = [
        format!("control.gain=[{:?},{:?}]", gains[0], gains[1]),
        format!("control.law={key}"),
        format!("beam.theory={key}"),
    ];
    Config {
        label,
        case: with_sets(text, file, &sets),
        law,
        gains: gains.to_vec(),
    }
}

fn configs() -> Vec<Config> {
    let two = case_file("cases/two-channel.toml");
    let three = three_segment_toml();
    let (t, eb) = (ControlLaw::Timoshenko, ControlLaw::EulerBernoulli);
    vec![
        config(
            "two-channel 21b",
            &two,
            "two-channel.toml",
            [2500.0, 700.0],
            t,
        ),
        config(
            "two-channel EB 21a",
            &two,
            "two-channel.toml",
            [1800.0, 2500.0],
            eb,
        ),
        config(
            "three-segment 21b",
            &three,
            "three-segment.toml",
            [3000.0, 800.0],
            t,
        ),
        config(
            "three-segment EB 21a",
            &three,
            "three-segment.toml",
            [800.0, 3000.0],
            eb,
        ),
    ]
}

fn matrix(rows: &[Vec<f64>]) -> Mat<f64> {
    Mat::<f64>::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// `H(iω) = C (iω − A)⁻¹ B + D` of `ss`, every output for input `input`, as complex numbers
/// (the real form `[[−A, −ω], [ω, −A]] [x_r; x_i] = [b; 0]`).
fn frequency_response(ss: &StateSpace, input: usize, omega: f64) -> Vec<c64> {
    let n = ss.states.len();
    let m = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        let (bi, bj) = (i / n, j / n);
        let (i, j) = (i % n, j % n);
        let eye = f64::from(u8::from(i == j));
        match (bi, bj) {
            (0, 0) | (1, 1) => -ss.a[i][j],
            (0, 1) => -omega * eye,
            _ => omega * eye,
        }
    });
    let rhs = Mat::<f64>::from_fn(2 * n, 1, |i, _| if i < n { ss.b[i][input] } else { 0.0 });
    let x = m.partial_piv_lu().solve(&rhs);
    ss.c.iter()
        .zip(&ss.d)
        .map(|(row, d)| {
            let re: f64 = (0..n).map(|k| row[k] * x[(k, 0)]).sum();
            let im: f64 = (0..n).map(|k| row[k] * x[(n + k, 0)]).sum();
            c64::new(re + d[input], im)
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The reference outputs for `Δ` (complex amplitude `delta`, frequency ω): in the
/// export's output order, from the model's own rows.
fn reference_outputs(
    model: &Model,
    ss: &StateSpace,
    law: ControlLaw,
    delta: &[c64],
    omega: f64,
    input: usize,
    amplifier: c64,
) -> Vec<Option<c64>> {
    let row = |r: &[f64]| -> c64 { delta.iter().zip(r).map(|(d, c)| *d * *c).sum() };
    ss.outputs
        .iter()
        .map(|name| {
            if name == "tip_deflection" {
                return Some(row(&model.tip_deflection_row));
            }
            if name == "tip_rotation" {
                return Some(row(&model.tip_rotation_row));
            }
            let (stem, j) = name.rsplit_once('_').unwrap();
            let j: usize = j.parse::<usize>().unwrap() - 1;
            let ch = &model.channels[j];
            if stem == "feedback_rate" {
                let r = law.channel_feedback_row(ch).unwrap();
                return Some(c64::new(0.0, omega) * row(&r) * ch.actuation_coefficient);
            }
            if stem == "voltage" {
                // The applied voltage of channel j under a unit command on `input`.
                return Some(if j == input {
                    amplifier
                } else {
                    c64::new(0.0, 0.0)
                });
            }
            let sensor = stem.strip_prefix("sensor").unwrap();
            let (k, what) = sensor.split_once('_').unwrap();
            let k: usize = k.parse::<usize>().unwrap() - 1;
            let q = row(&ch.sensor_charge_rows[k]);
            Some(match what {
                "charge" => q,
                "voltage" => q / ch.sensor_capacitances[k],
                _ => panic!("unknown output {name}"),
            })
        })
        .collect()
}

#[test]
fn names_of_a_beam_of_several_channels() {
    let config = &configs()[0];
    let ss = config
        .case
        .state_space(LoopKind::Closed, Coordinates::Modal)
        .unwrap();
    assert_eq!(ss.inputs, ["voltage_1", "voltage_2", "tip_load"]);
    assert_eq!(ss.channels, ["root", "outer"]);
    let expected = [
        "tip_deflection",
        "tip_rotation",
        "sensor1_charge_1",
        "sensor1_voltage_1",
        "sensor2_charge_1",
        "sensor2_voltage_1",
        "sensor1_charge_2",
        "sensor1_voltage_2",
        "sensor2_charge_2",
        "sensor2_voltage_2",
        "feedback_rate_1",
        "feedback_rate_2",
        "voltage_1",
        "voltage_2",
    ];
    assert_eq!(ss.outputs, expected);
    for (g, listed) in ss.channel_gains.iter().zip(&config.gains) {
        assert!((g - listed).abs() <= 1e-14 * listed, "{g} against {listed}");
    }
    let json: serde_json::Value = serde_json::from_str(&ss_json(&config.case)).unwrap();
    assert_eq!(json["channels"], serde_json::json!(["root", "outer"]));
    assert_eq!(json["channel_gains"].as_array().unwrap().len(), 2);
    // The open loop has no gains; one channel keeps its names and no channel keys.
    let open = config
        .case
        .state_space(LoopKind::Open, Coordinates::Modal)
        .unwrap();
    assert!(open.channel_gains.is_empty() && open.gain.is_none());
    let paper = smartbeam::paper_case();
    let one = paper
        .state_space(LoopKind::Closed, Coordinates::Modal)
        .unwrap();
    assert_eq!(one.inputs, ["voltage", "tip_load"]);
    assert!(one.outputs.contains(&"feedback_rate".to_string()));
    let json: serde_json::Value = serde_json::from_str(&one.to_json()).unwrap();
    assert!(json.get("channels").is_none() && json.get("channel_gains").is_none());
}

fn ss_json(case: &Case) -> String {
    case.state_space(LoopKind::Closed, Coordinates::Modal)
        .unwrap()
        .to_json()
}

#[test]
fn closed_loop_eigenvalues_equal_the_physical_second_order_system() {
    for config in configs() {
        let model = config.case.model().unwrap();
        assert_eq!(model.channels.len(), 2);
        let damping = channels_damping(&model, config.law, &config.gains);
        let reference = PhysicalLoop::new(&model, config.law, &config.gains, None).eigenvalues();
        let n = model.dofs();
        let mk = model.mass.partial_piv_lu().solve(&model.stiffness);
        let sigma = mk.norm_l2().sqrt();
        // The loop simulate and stability solve (the code's own, for the record only).
        let stability = config.case.stability().unwrap();
        for coordinates in [Coordinates::Modal, Coordinates::Physical] {
            let ss = config
                .case
                .state_space(LoopKind::Closed, coordinates)
                .unwrap();
            let mut a = matrix(&ss.a);
            if coordinates == Coordinates::Physical {
                // Exact blocks: [0, I; −M⁻¹K, −M⁻¹C] against the test's own solve.
                let mc = model.mass.partial_piv_lu().solve(&damping);
                let block = |r0: usize, c0: usize, reference: &dyn Fn(usize, usize) -> f64| {
                    let (mut diff, mut norm) = (0.0f64, 0.0f64);
                    for i in 0..n {
                        for j in 0..n {
                            let want = reference(i, j);
                            diff = diff.hypot(a[(r0 + i, c0 + j)] - want);
                            norm = norm.hypot(want);
                        }
                    }
                    diff / norm
                };
                let k_err = block(n, 0, &|i, j| -mk[(i, j)]);
                let c_err = block(n, n, &|i, j| -mc[(i, j)]);
                let i_err = block(0, n, &|i, j| f64::from(u8::from(i == j)));
                // The feedback rows y_j = J1_j r_j·Δ′ and the voltages −G_j y_j.
                let mut row_err = 0.0f64;
                for (j, ch) in model.channels.iter().enumerate() {
                    let r = config.law.channel_feedback_row(ch).unwrap();
                    let y = &ss.c[ss.output(&format!("feedback_rate_{}", j + 1)).unwrap()];
                    let v = &ss.c[ss.output(&format!("voltage_{}", j + 1)).unwrap()];
                    let scale = ch.actuation_coefficient.abs() * dot(&r, &r).sqrt();
                    for i in 0..2 * n {
                        let want = if i < n {
                            0.0
                        } else {
                            ch.actuation_coefficient * r[i - n]
                        };
                        row_err = row_err.max((y[i] - want).abs() / scale);
                        let g = config.gains[j];
                        row_err = row_err.max((v[i] + g * want).abs() / (g * scale));
                    }
                }
                eprintln!(
                    "{}: physical A blocks against -M⁻¹K {k_err:.2e}, -M⁻¹C {c_err:.2e}, I \
                     {i_err:.2e}; feedback and voltage rows {row_err:.2e}",
                    config.label
                );
                // T A T⁻¹ with the dense mode shapes: its identity block is Φ Φᵀ M, exact to
                // the shapes' mass-orthonormality (2.4e-7 measured on 20 EB elements, whose
                // stiff spectrum spans the widest range; 4e-10 Timoshenko).
                assert!(k_err < 1e-8, "{k_err:e}");
                assert!(c_err < 1e-6 && i_err < 1e-6, "{c_err:e} {i_err:e}");
                assert!(row_err < 1e-6, "{row_err:e}");
                // Well scaled for faer (it does not balance): [Δ; Δ′/σ].
                for i in 0..2 * n {
                    for j in 0..2 * n {
                        let si = if i < n { 1.0 } else { 1.0 / sigma };
                        let sj = if j < n { 1.0 } else { 1.0 / sigma };
                        a[(i, j)] *= si / sj;
                    }
                }
            }
            let eigen = faer::linalg::solvers::Eigen::new_from_real(a.as_ref()).unwrap();
            let ours: Vec<c64> = (0..a.nrows()).map(|k| eigen.S()[k]).collect();
            assert_eq!(ours.len(), 2 * n);
            let first = reference
                .iter()
                .map(|l| l.norm())
                .fold(f64::INFINITY, f64::min);
            let (worst, worst_damping, compared) = eigenvalue_match(
                ours.iter().filter(|x| x.im.abs() < 50.0 * first),
                &reference,
                0.0,
            );
            // Against the code's own closed loop (stability): the export is that loop.
            let own_eigenvalues: Vec<c64> = stability
                .stability
                .eigenvalues
                .iter()
                .map(|e| c64::new(e[0], e[1]))
                .collect();
            let (own, _, _) = eigenvalue_match(&ours, &own_eigenvalues, 0.0);
            eprintln!(
                "{} ({coordinates:?}, G = {:?}): {compared} eigenvalues against the physical \
                 second-order system, worst relative difference {worst:.2e}, of Re λ \
                 {worst_damping:.2e}; all {} against stability (fixed gains) {own:.2e}",
                config.label,
                config.gains,
                ours.len()
            );
            assert!(compared >= 6);
            assert!(worst < 1e-6, "{worst:e}");
            assert!(worst_damping < 1e-5, "{worst_damping:e}");
        }
    }
}

#[test]
fn open_loop_frequency_response_equals_the_dynamic_stiffness_solve() {
    // (label, case, law, the amplifier's angular cut-off and order)
    type Run = (String, Case, ControlLaw, Option<(f64, u8)>);
    let mut runs: Vec<Run> = configs()
        .into_iter()
        .map(|c| (c.label.to_string(), c.case, c.law, None))
        .collect();
    // One amplifier per channel: the response is the filter's H(iω) times the beam's.
    let two = case_file("cases/two-channel.toml");
    for order in [1u8, 2] {
        let sets = [
            "control.gain=2000".to_string(),
            "control.bandwidth=20000".to_string(),
            format!("control.filter_order={order}"),
        ];
        runs.push((
            format!("two-channel, amplifier of order {order}"),
            with_sets(&two, "two-channel.toml", &sets),
            ControlLaw::Timoshenko,
            Some((2.0 * std::f64::consts::PI * 20000.0, order)),
        ));
    }
    for (label, case, law, amplifier) in runs {
        let model = case.model().unwrap();
        let plant = smartbeam::analysis::plant_modes::PlantModes::with_shapes(&model).unwrap();
        let w = &plant.omegas;
        // Between the modes (where the undamped response is finite), and one high.
        let omegas = [
            0.3 * w[0],
            (w[0] * w[1]).sqrt(),
            (w[1] * w[2]).sqrt(),
            (w[3] * w[4]).sqrt(),
            (w[9] * w[10]).sqrt(),
        ];
        let n = model.dofs();
        for coordinates in [Coordinates::Modal, Coordinates::Physical] {
            let ss = case.state_space(LoopKind::Open, coordinates).unwrap();
            let mut worst = 0.0f64;
            let mut worst_tip = 0.0f64;
            for &omega in &omegas {
                let dynamic = Mat::<f64>::from_fn(n, n, |i, j| {
                    model.stiffness[(i, j)] - omega * omega * model.mass[(i, j)]
                });
                let lu = dynamic.partial_piv_lu();
                let h_amp = match amplifier {
                    None => c64::new(1.0, 0.0),
                    Some((wc, 1)) => c64::new(wc, 0.0) / c64::new(wc, omega),
                    Some((wc, _)) => {
                        c64::new(wc * wc, 0.0)
                            / c64::new(
                                wc * wc - omega * omega,
                                std::f64::consts::SQRT_2 * wc * omega,
                            )
                    }
                };
                for (j, ch) in model.channels.iter().enumerate() {
                    let input = ss.input(&format!("voltage_{}", j + 1)).unwrap();
                    let rhs =
                        Mat::<f64>::from_fn(n, 1, |i, _| ch.actuator[i] * ch.actuation_coefficient);
                    let delta = lu.solve(&rhs);
                    let delta: Vec<c64> = (0..n).map(|i| h_amp * delta[(i, 0)]).collect();
                    let want = reference_outputs(&model, &ss, law, &delta, omega, j, h_amp);
                    let got = frequency_response(&ss, input, omega);
                    for (o, (g, r)) in got.iter().zip(&want).enumerate() {
                        let r = r.unwrap();
                        let err = (g - r).norm() / r.norm().max(f64::MIN_POSITIVE);
                        if r.norm() == 0.0 {
                            assert_eq!(g.norm(), 0.0, "{label}: {}", ss.outputs[o]);
                            continue;
                        }
                        worst = worst.max(err);
                        if o == 0 {
                            worst_tip = worst_tip.max(err);
                        }
                    }
                }
            }
            eprintln!(
                "{label} ({coordinates:?}): H(iω) from voltage_j at {} frequencies against \
                 (K − ω²M)⁻¹ D_j J1_j: tip deflection worst relative error {worst_tip:.2e}, \
                 every output {worst:.2e}",
                omegas.len()
            );
            assert!(worst < 1e-7, "{label}: {worst:e}");
        }
    }
}

#[test]
fn static_gain_equals_statics_under_each_channel_voltage() {
    let two = case_file("cases/two-channel.toml");
    let mut cases: Vec<(String, Case)> = configs()
        .into_iter()
        .map(|c| (c.label.to_string(), c.case))
        .collect();
    cases.push((
        "two-channel, Butterworth amplifier".into(),
        with_sets(
            &two,
            "two-channel.toml",
            &[
                "control.gain=2000".into(),
                "control.bandwidth=20000".into(),
                "control.filter_order=2".into(),
            ],
        ),
    ));
    for (label, case) in cases {
        let model = case.model().unwrap();
        for coordinates in [Coordinates::Modal, Coordinates::Physical] {
            let ss = case.state_space(LoopKind::Open, coordinates).unwrap();
            let a = matrix(&ss.a);
            let b = matrix(&ss.b);
            let x = a.partial_piv_lu().solve(&b); // A⁻¹ B
            let (mut worst_tip, mut worst_sensor) = (0.0f64, 0.0f64);
            for j in 0..model.channels.len() {
                let mut volts = vec![0.0; model.channels.len()];
                volts[j] = 1.0;
                let statics = case.statics(StaticLoad::ChannelVoltages(volts)).unwrap();
                let input = ss.input(&format!("voltage_{}", j + 1)).unwrap();
                let gain = |name: &str| -> f64 {
                    let o = ss.output(name).unwrap();
                    ss.d[o][input]
                        - (0..ss.states.len())
                            .map(|k| ss.c[o][k] * x[(k, input)])
                            .sum::<f64>()
                };
                for (got, want) in [
                    (gain("tip_deflection"), statics.tip_deflection),
                    (gain("tip_rotation"), statics.tip_rotation),
                ] {
                    worst_tip = worst_tip.max((got - want).abs() / want.abs());
                }
                // Sensors: relative to the largest charge (voltage) under this input (a
                // patch of a cantilever that the other channel's moment does not bend
                // has a charge that is zero to rounding).
                let largest =
                    |f: &dyn Fn(&smartbeam::analysis::statics::ChannelStatics) -> Vec<f64>| {
                        statics
                            .channels
                            .iter()
                            .flat_map(f)
                            .fold(0.0f64, |m, v| m.max(v.abs()))
                    };
                let q_scale = largest(&|c| c.sensor_charges.clone());
                let v_scale = largest(&|c| c.sensor_voltages.clone());
                for (k, channel) in statics.channels.iter().enumerate() {
                    for (s, q) in channel.sensor_charges.iter().enumerate() {
                        let got = gain(&format!("sensor{}_charge_{}", s + 1, k + 1));
                        worst_sensor = worst_sensor.max((got - q).abs() / q_scale);
                        let v = channel.sensor_voltages[s];
                        let got = gain(&format!("sensor{}_voltage_{}", s + 1, k + 1));
                        worst_sensor = worst_sensor.max((got - v).abs() / v_scale);
                    }
                    let applied = gain(&format!("voltage_{}", k + 1));
                    let want = if k == j { 1.0 } else { 0.0 };
                    assert!(
                        (applied - want).abs() < 1e-9,
                        "{label}: voltage_{} {applied}",
                        k + 1
                    );
                    let rate = gain(&format!("feedback_rate_{}", k + 1));
                    assert!(rate.abs() < 1e-9, "{label}: a rate at DC {rate:e}");
                }
            }
            eprintln!(
                "{label} ({coordinates:?}): static gain D − C A⁻¹ B from voltage_j against \
                 statics: tip deflection and rotation worst relative error {worst_tip:.2e}, \
                 every sensor (of the largest under that input) {worst_sensor:.2e}"
            );
            assert!(worst_tip < 1e-8, "{label}: {worst_tip:e}");
            assert!(worst_sensor < 1e-8, "{label}: {worst_sensor:e}");
        }
    }
}

#[test]
fn a_calibrated_closed_loop_with_amplifiers_on_several_channels() {
    // One low-pass per channel: the exported closed loop's eigenvalues against the loop
    // assembled in physical coordinates with the filter ODEs, at the calibrated gains.
    for order in [1usize, 2] {
        let case = with_sets(
            &case_file("cases/two-channel.toml"),
            "two-channel.toml",
            &[
                "control.bandwidth=20000".into(),
                format!("control.filter_order={order}"),
            ],
        );
        let ss = case
            .state_space(LoopKind::Closed, Coordinates::Modal)
            .unwrap();
        assert_eq!(ss.channel_gains.len(), 2);
        let model = case.model().unwrap();
        let cutoff = 2.0 * std::f64::consts::PI * 2e4;
        let reference = PhysicalLoop::new(
            &model,
            ControlLaw::Timoshenko,
            &ss.channel_gains,
            Some((order, cutoff)),
        )
        .eigenvalues();
        let a = matrix(&ss.a);
        let eigen = faer::linalg::solvers::Eigen::new_from_real(a.as_ref()).unwrap();
        let first = reference
            .iter()
            .map(|l| l.norm())
            .fold(f64::INFINITY, f64::min);
        let ours: Vec<c64> = (0..a.nrows()).map(|k| eigen.S()[k]).collect();
        let (worst, _, compared) = eigenvalue_match(
            ours.iter()
                .filter(|x| x.norm() <= (50.0 * first).max(3.0 * cutoff)),
            &reference,
            0.0,
        );
        eprintln!(
            "filter order {order}, calibrated G_j = {:?}: {compared} eigenvalues of the \
             export against the physical loop with filters, worst relative {worst:.2e}",
            ss.channel_gains
        );
        assert!(compared >= 8 && worst < 1e-7, "{worst:e}");
    }
}
