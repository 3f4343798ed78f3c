//! The closed loop at scale (issue 8): the structured route (banded plant projections,
//! secular equation, residues) side by side with the dense route it replaces (all mode
//! shapes, dense 2N × 2N eigen-decomposition), in the same run, with the ratios printed.
//!
//! A plain harness (not divan) so that the two routes share one table: each entry is the
//! median of a few wall-clock runs on rayon's default pool. Run with
//! `cargo bench --bench closed_loop` (about 3 minutes; the dense route dominates);
//! `SMARTBEAM_BENCH_QUICK=1` skips the dense runs above 100 elements and the 80-element
//! Figure 4 sweep. Results in `benches/README.md`.

use std::time::{Duration, Instant};

use smartbeam::analysis::options::Route;

use smartbeam::analysis::closed_loop::ClosedLoop;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{simulate, ResponseOptions};
use smartbeam::control::Controller;
use smartbeam::study::sweep::{run_sweep, Axis, Compare, SweepSpec};
use smartbeam::Case;

fn paper_case(overrides: &[&str]) -> Case {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let case = Case::from_toml(include_str!("../cases/paper.toml"), "cases/paper.toml").unwrap();
    if overrides.is_empty() {
        return case;
    }
    case.with_set("--set", &overrides).unwrap()
}

/// Median wall-clock time of `runs` calls.
fn median(runs: usize, mut f: impl FnMut()) -> Duration {
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .collect();
    times.sort();
    times[times.len() / 2]
}

fn seconds(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 1e-3 {
        format!("{:.0} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.1} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

fn row(what: &str, structured: Duration, dense: Option<Duration>) {
    match dense {
        Some(d) => println!(
            "| {what} | {} | {} | {:.1}× |",
            seconds(structured),
            seconds(d),
            d.as_secs_f64() / structured.as_secs_f64()
        ),
        None => println!("| {what} | {} | – | – |", seconds(structured)),
    }
}

/// `simulate` of the calibrated paper case (summary, no history) on `route`.
fn simulate_calibrated(elements: usize, route: Route, runs: usize) -> Duration {
    simulate_calibrated_with(elements, route, runs, &[])
}

/// [`simulate_calibrated`] with extra case overrides (a regularisation).
fn simulate_calibrated_with(
    elements: usize,
    route: Route,
    runs: usize,
    extra: &[&str],
) -> Duration {
    let elements_key = format!("beam.elements={elements}");
    let mut overrides = vec![elements_key.as_str()];
    overrides.extend_from_slice(extra);
    let case = paper_case(&overrides);
    let options = ResponseOptions {
        record_history: false,
        route,
        ..case.response
    };
    median(runs, || {
        simulate(&case.model().unwrap(), &case.controller, &options).unwrap();
    })
}

/// Closed-loop eigenvalues and verdict at a fixed gain, from the model (plant modes
/// included).
fn stability(elements: usize, route: Route, runs: usize) -> Duration {
    let case = paper_case(&[&format!("beam.elements={elements}")]);
    let law = case.controller.law;
    median(runs, || {
        let model = case.model().unwrap();
        let plant = match route {
            Route::Structured => PlantModes::new(&model).unwrap(),
            Route::Dense => PlantModes::with_shapes(&model).unwrap(),
        };
        let closed = ClosedLoop::with_route(&plant, law, 1633.0, route).unwrap();
        std::hint::black_box(closed.stability());
    })
}

fn figure4(elements: usize, runs: usize) -> Duration {
    let base = paper_case(&[&format!("beam.elements={elements}")]);
    let spec = SweepSpec {
        axes: vec![
            Axis::parse("beam.aspect_ratio=5:50:0.5").unwrap(),
            Axis::parse("tip_mass=off,on").unwrap(),
        ],
        compare: Compare::Theory,
    };
    median(runs, || {
        run_sweep(&base, &spec, None, &|| {}, &|| false).unwrap();
    })
}

/// The saturated loop (Newmark, 500 V clip) over 0.2 s of response.
fn saturated(elements: usize, runs: usize) -> Duration {
    let case = paper_case(&[
        &format!("beam.elements={elements}"),
        "control.gain=1633",
        "control.voltage_limit=500",
        "control.saturate=true",
        "simulation.end_time=0.2",
    ]);
    let controller: Controller = case.controller;
    let options = ResponseOptions {
        record_history: false,
        ..case.response
    };
    median(runs, || {
        simulate(&case.model().unwrap(), &controller, &options).unwrap();
    })
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let quick = std::env::var("SMARTBEAM_BENCH_QUICK").is_ok();
    let dense_up_to = if quick { 100 } else { 200 };
    println!("| run | structured | dense | dense / structured |");
    println!("|---|---|---|---|");
    for elements in [10, 100, 200, 1000] {
        let runs = if elements >= 1000 { 3 } else { 5 };
        let s = simulate_calibrated(elements, Route::Structured, runs);
        let d = (elements <= dense_up_to).then(|| {
            simulate_calibrated(elements, Route::Dense, if elements >= 200 { 1 } else { 3 })
        });
        row(&format!("simulate, calibrated, {elements} elements"), s, d);
    }
    // The regularised loops (issue 9): the general-pole secular route against the dense
    // eigen-decomposition of the augmented state matrix; the ideal loop's row above is the
    // reference for the structured cost.
    for (name, extra) in [
        ("ζ = 1 %", "damping.modal_ratio=0.01"),
        ("20 kHz amplifier", "control.bandwidth=20000"),
    ] {
        for elements in [10, 100, 200] {
            let s = simulate_calibrated_with(elements, Route::Structured, 3, &[extra]);
            let d = (elements <= dense_up_to.min(100))
                .then(|| simulate_calibrated_with(elements, Route::Dense, 1, &[extra]));
            row(
                &format!("simulate, calibrated, {name}, {elements} elements"),
                s,
                d,
            );
        }
    }
    for elements in [100, 1000] {
        let s = stability(elements, Route::Structured, 3);
        let d = (elements <= dense_up_to).then(|| stability(elements, Route::Dense, 1));
        row(&format!("stability at G = 1633, {elements} elements"), s, d);
    }
    row(
        "Figure 4 sweep, 10 elements (364 calibrated cases)",
        figure4(10, 3),
        None,
    );
    if !quick {
        row("Figure 4 sweep, 80 elements", figure4(80, 1), None);
    }
    row(
        "saturated loop, 1000 elements, 0.2 s",
        saturated(1000, 1),
        None,
    );
}
