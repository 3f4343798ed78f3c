//! Reference: the definition of the output grid (issue 21, item 8). Test goal: every
//! history is sampled at `t_i = i · output_step`, `i = 0 ..= ⌊end / output_step⌋`: equally
//! spaced, the last sample the last grid point at or before the shown window's end, never
//! an extra, shorter last step. (python-control's `initial_response` refuses a time vector
//! that is not equally spaced; `python/tests/test_control_interop.py` feeds it the history
//! as it is.)

fn paper(sets: &[&str]) -> smartbeam::Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    smartbeam::paper_case().with_set("test", &sets).unwrap()
}

/// The times are `i · step` to 1e-12 of the step, and the window is covered to its last
/// grid point (`end − step < t_last ≤ end`).
fn assert_on_grid(time: &[f64], step: f64, end: f64) {
    assert!(time.len() > 10, "{} samples", time.len());
    for (i, t) in time.iter().enumerate() {
        assert!(
            (t - i as f64 * step).abs() <= 1e-12 * step * (i as f64).max(1.0),
            "sample {i}: t = {t:e}, grid {:e}",
            i as f64 * step
        );
    }
    let last = *time.last().unwrap();
    assert!(
        last <= end * (1.0 + 1e-12) && last > end - step,
        "last {last:e}, end {end:e}"
    );
}

#[test]
fn the_exact_history_is_on_the_output_grid_when_the_end_is_not_a_grid_point() {
    // 1e-5 s does not divide 0.0123456 s.
    let run = paper(&[
        "simulation.output_step=1e-5",
        "simulation.end_time=0.0123456",
        "control.gain=1000",
    ])
    .simulate()
    .unwrap();
    let history = &run.result.history;
    assert_on_grid(&history.time, 1e-5, 0.0123456);
    assert_eq!(history.time.len(), 1235);
}

#[test]
fn the_exact_history_of_the_calibrated_paper_case_is_on_its_default_grid() {
    let run = paper(&[]).simulate().unwrap();
    let time = &run.result.history.time;
    let step = time[1] - time[0];
    let end = *time.last().unwrap();
    assert_on_grid(time, step, end);
}

#[test]
fn the_saturated_newmark_history_is_on_the_output_grid() {
    let run = paper(&[
        "control.gain=5000",
        "control.voltage_limit=500",
        "control.saturate=true",
        "simulation.output_step=2e-5",
        "simulation.end_time=0.0101",
    ])
    .simulate()
    .unwrap();
    assert_on_grid(&run.result.history.time, 2e-5, 0.0101);
}
