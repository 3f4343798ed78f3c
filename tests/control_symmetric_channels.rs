//! Reference: mirror symmetry. A clamped–clamped beam with two patches placed
//! symmetrically about mid-span (bare 0.1 L, patch 0.2 L, bare 0.4 L, patch 0.2 L, bare
//! 0.1 L), driven with equal gains from a symmetric initial state (the static shape under a
//! force at mid-span, `initial.position = 0.5`): the response stays symmetric,
//! `W(x, t) = W(L − x, t)` and `φ(x, t) = −φ(L − x, t)`, so the two patches' rotation
//! differences and voltages are equal at every instant. With unequal gains the symmetry
//! breaks (the check can fail). Also: the initial state is the static shape (a static
//! solve under the point load, scaled), and the energy identity holds per channel.

use smartbeam::analysis::options::Route;

use smartbeam::analysis::closed_loop::ClosedLoop;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::mechanical_energy;
use smartbeam::analysis::statics::{solve_static, StaticLoad};
use smartbeam::control::ControlLaw;
use smartbeam::Case;

const CASE: &str = r#"
[laminates.patched]
width = 7.16e-3
[[laminates.patched.layers]]
material = "PZT"
thickness = 0.5e-3
role = "actuator"
[[laminates.patched.layers]]
material = "Al"
thickness = 2.5e-3
role = "host"
[[laminates.patched.layers]]
material = "PZT"
thickness = 0.5e-3
role = "actuator"
[laminates.bare]
width = 7.16e-3
[[laminates.bare.layers]]
material = "Al"
thickness = 2.5e-3
role = "host"
[beam]
length = 0.05
left = "clamped"
right = "clamped"
[[beam.segments]]
laminate = "bare"
fraction = 0.1
elements = 2
[[beam.segments]]
laminate = "patched"
fraction = 0.2
elements = 4
[[beam.segments]]
laminate = "bare"
fraction = 0.4
elements = 8
[[beam.segments]]
laminate = "patched"
fraction = 0.2
elements = 4
[[beam.segments]]
laminate = "bare"
elements = 2
[initial]
position = 0.5
tip_deflection_ratio = 0.01
[control]
gain = GAIN
"#;

/// Largest mirror asymmetry of W and φ at the nodes and of the two channels' voltages,
/// relative to their largest values, over a few first-mode periods.
fn asymmetry(gain: &str) -> (f64, f64) {
    let case = Case::from_toml(&CASE.replace("GAIN", gain), "symmetric.toml").unwrap();
    let model = case.model().unwrap();
    assert_eq!(model.channels.len(), 2);
    let plant = PlantModes::with_shapes(&model).unwrap();
    let g = match gain.trim_start_matches('[').split(',').next() {
        Some(first) => first.trim().parse::<f64>().unwrap(),
        None => unreachable!(),
    };
    let largest = gain
        .trim_matches(|c| c == '[' || c == ']')
        .split(',')
        .map(|x| x.trim().parse::<f64>().unwrap())
        .fold(g, f64::max);
    let closed =
        ClosedLoop::with_route(&plant, ControlLaw::Timoshenko, largest, Route::Dense).unwrap();
    // The initial state from an independent static solve under the mid-span force.
    let statics = solve_static(
        &model,
        StaticLoad::PointLoad {
            x: 0.5 * model.length,
            force: 1.0,
        },
    )
    .unwrap();
    let w_mid = model
        .state_at(0.5 * model.length, &statics.displacements)
        .deflection;
    let scale = 0.01 * model.length / w_mid;
    let d0: Vec<f64> = statics.displacements.iter().map(|d| d * scale).collect();
    let v0 = vec![0.0; d0.len()];
    let z0 = plant.modal_state(&model, &d0, &v0).unwrap();
    // The library's own initial state (Plant, from the reference row) is the same state.
    let ours = plant.initial_state(0.01, model.length);
    let misfit = z0
        .iter()
        .zip(&ours)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / z0.iter().map(|a| a.abs()).fold(0.0, f64::max);
    assert!(misfit < 1e-9, "initial state {misfit:e}");
    let (c, _) = closed.initial_coordinates(&z0);
    let nodes = model.node_positions();
    let n = nodes.len();
    let period = 2.0 * std::f64::consts::PI / closed.omegas[0];
    let outputs = closed.voltage_outputs();
    let (mut shape, mut voltage, mut w_max, mut v_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let f0 = mechanical_energy(&model, &d0, &v0);
    for i in 0..400 {
        let t = 3.0 * period * i as f64 / 400.0;
        let z = closed.state_at(&c, t);
        let (d, v) = plant.physical_state(&z).unwrap();
        assert!(mechanical_energy(&model, &d, &v) <= f0 * (1.0 + 1e-12));
        let values = model.nodal_values(&d);
        for k in 0..n {
            let (w, p) = values[k];
            let (wm, pm) = values[n - 1 - k];
            shape = shape.max((w - wm).abs()).max((p + pm).abs() * model.length);
            w_max = w_max.max(w.abs());
        }
        let v: Vec<f64> = outputs
            .iter()
            .map(|h| h.iter().zip(&z).map(|(a, b)| a * b).sum())
            .collect();
        voltage = voltage.max((v[0] - v[1]).abs());
        v_max = v_max.max(v[0].abs()).max(v[1].abs());
    }
    assert!(w_max > 0.0 && v_max > 0.0);
    (shape / w_max, voltage / v_max)
}

#[test]
fn equal_gains_on_a_symmetric_beam_keep_the_response_symmetric() {
    let (shape, voltage) = asymmetry("1500.0");
    eprintln!("equal gains: shape asymmetry {shape:e}, voltage asymmetry {voltage:e}");
    assert!(shape < 1e-9 && voltage < 1e-9, "{shape:e} {voltage:e}");
    // The check can fail: unequal gains break the symmetry.
    let (shape, voltage) = asymmetry("[1500.0, 500.0]");
    eprintln!("unequal gains: shape asymmetry {shape:e}, voltage asymmetry {voltage:e}");
    assert!(shape > 1e-4 && voltage > 1e-2, "{shape:e} {voltage:e}");
}

#[test]
fn the_symmetric_beam_runs_end_to_end_and_settles_on_its_reference_point() {
    let case = Case::from_toml(&CASE.replace("GAIN", "1500.0"), "symmetric.toml").unwrap();
    let run = case.simulate_into(None).unwrap();
    let w0 = run.initial_tip_deflection;
    assert!((w0 - 0.01 * 0.05).abs() < 1e-12 * w0, "W(L/2, 0) = {w0}");
    assert!(run.peak_voltage > 0.0);
    // Both channels carry the same voltage: the peak may be reported on either.
    assert!(matches!(run.peak_voltage_channel, Some(1 | 2)));
    assert_eq!(
        run.stability.verdict,
        smartbeam::analysis::closed_loop::Verdict::AsymptoticallyStable
    );
}
