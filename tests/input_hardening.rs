//! Reference: issue 7, section 4: hostile or mistaken input must end in a clear refusal
//! (exit 2 naming the key or flag) or work; never a panic, an abort, a silent huge file or
//! a misleading message. Most cases run the command line in-process through
//! `smartbeam::cli::run_cli`, the same entry point as the binary.

mod common;

use std::path::{Path, PathBuf};

use smartbeam::cli::run_cli;
use smartbeam::error::{CaseError, Error};
use smartbeam::Case;

const PAPER: &str = include_str!("../cases/paper.toml");

/// `text` (named `file`) with `overrides` as `--set` ones: the case, then [`Case::with_set`].
fn parse(text: &str, file: &Path, overrides: &[String]) -> smartbeam::Result<Case> {
    let case = Case::from_toml(text, &file.to_string_lossy())?;
    if overrides.is_empty() {
        return Ok(case);
    }
    case.with_set("--set", overrides)
}

/// Runs the command line in-process from the repository root: (exit code, stdout, stderr).
fn cli(args: &[&str]) -> (u8, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let mut all = vec!["smartbeam"];
    all.extend_from_slice(args);
    let code = run_cli(all, &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

fn paper_path() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/paper.toml")
        .display()
        .to_string()
}

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("hardening", name)
}

fn case_error(text: &str, overrides: &[&str]) -> CaseError {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match parse(text, Path::new("case.toml"), &overrides) {
        Err(Error::Case(e)) => *e,
        Err(other) => panic!("expected a case error, got {other:?}"),
        Ok(_) => panic!("expected an error for {overrides:?}"),
    }
}

// ------------------------------------------------------------------ 1. resource budget

#[test]
fn modal_refuses_a_billion_elements_naming_the_key_and_the_estimate() {
    let case = paper_path();
    for elements in ["beam.elements=1000000000", "beam.elements=100000"] {
        let (code, out, err) = cli(&["modal", &case, "--set", elements]);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty());
        assert!(
            err.contains("beam.elements")
                && err.contains("of memory")
                && err.contains("--memory-limit"),
            "{err}"
        );
    }
}

#[test]
fn the_memory_limit_flag_sets_the_budget() {
    let case = paper_path();
    let (code, _, err) = cli(&["section", &case, "--memory-limit", "1K"]);
    assert_eq!(code, 0, "section allocates no model: {err}");
    let (code, _, err) = cli(&["modal", &case, "--memory-limit", "1K"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("beam.elements") && err.contains("1.02 kB"),
        "{err}"
    );
    let (code, _, err) = cli(&["modal", &case, "--set", "beam.elements=3000"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = cli(&["modal", &case, "--memory-limit", "lots"]);
    assert_eq!(code, 2);
    assert!(err.contains("--memory-limit"), "{err}");
}

#[test]
fn a_closed_loop_too_slow_for_the_time_limit_is_refused() {
    let case = paper_path();
    // The dense route is O(N³): hours at 2000 elements.
    let (code, _, err) = cli(&[
        "simulate",
        &case,
        "--set",
        "beam.elements=2000",
        "--set",
        "simulation.closed_loop=\"dense\"",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("beam.elements") && err.contains("--time-limit") && err.contains("hours"),
        "{err}"
    );
    // The structured route is O(N²): about a minute, refused under a one-second limit.
    let (code, _, err) = cli(&[
        "simulate",
        &case,
        "--set",
        "beam.elements=2000",
        "--time-limit",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("beam.elements") && err.contains("--time-limit"),
        "{err}"
    );
    let (code, _, err) = cli(&["stability", &case, "--time-limit", "1e-6"]);
    assert_eq!(code, 2);
    assert!(err.contains("--time-limit"), "{err}");
}

// ------------------------------------------------------------------ 2. sweeps go on

#[test]
fn a_hundred_thousand_threads_are_refused_before_any_work() {
    // (They used to be spawned, one OS thread each, before the first point ran.)
    for command in ["sweep", "paper"] {
        let dir = scratch(&format!("threads-{command}"));
        let _ = std::fs::remove_dir_all(&dir);
        let mut args = vec![command];
        let path = paper_path();
        if command == "sweep" {
            args.extend([path.as_str(), "--over", "beam.elements=10"]);
        }
        args.extend([
            "--threads",
            "100000",
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ]);
        let (code, out, err) = cli(&args);
        assert_eq!(code, 2, "{command}: {out}{err}");
        assert!(
            err.contains("--threads: must be at most 1024 (got 100000)"),
            "{command}: {err}"
        );
        assert!(!dir.exists(), "{command}: wrote {}", dir.display());
    }
}

#[test]
fn sweep_finishes_other_points_when_one_is_too_large() {
    let dir = scratch("sweep-large");
    let (code, out, err) = cli(&[
        "sweep",
        &paper_path(),
        "--over",
        "beam.elements=10,100000",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(err.contains("1 of 2 points"), "{err}");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(
        lines[1].starts_with("10,on,") && lines[1].ends_with(",ok"),
        "{csv}"
    );
    assert!(
        lines[2].starts_with("100000,on,,,,,,,,\"refused: beam.elements: "),
        "{csv}"
    );
}

#[test]
fn sweep_refuses_an_invalid_point_and_runs_the_valid_ones() {
    let dir = scratch("sweep-invalid");
    let (code, _, err) = cli(&[
        "sweep",
        &paper_path(),
        "--over",
        "beam.aspect_ratio=-3,10",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert!(
        csv.contains("-3,on,,,,,,,,refused: beam.aspect_ratio: must be a finite number > 0"),
        "{csv}"
    );
    assert!(csv.contains("\n10,on,") && csv.contains(",ok\n"), "{csv}");
}

#[test]
fn paper_mesh_study_keeps_the_other_meshes_when_one_is_refused() {
    let dir = scratch("paper-meshes");
    let (code, _, err) = cli(&[
        "paper",
        "--aspect-ratios",
        "10",
        "--meshes",
        "5,100000",
        "--no-regularisations",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    // Figure 4 on the base mesh (2 points) and on 5 and 100000 elements (2 + 2, the
    // latter refused), the mesh study (8 runs, 4 refused)
    assert!(err.contains("6 of 14 points"), "{err}");
    let meshes = std::fs::read_to_string(dir.join("figure4_meshes.csv")).unwrap();
    assert_eq!(
        meshes.matches("refused: beam.elements: ").count(),
        2,
        "{meshes}"
    );
    let mesh = std::fs::read_to_string(dir.join("mesh_study.csv")).unwrap();
    assert_eq!(mesh.lines().count(), 1 + 8, "{mesh}");
    assert_eq!(mesh.matches(",ok\n").count(), 4, "{mesh}");
    assert_eq!(
        mesh.matches("refused: beam.elements: ").count(),
        4,
        "{mesh}"
    );
    assert!(dir.join("report.md").exists());
}

// ------------------------------------------------------------------ 3. histories

#[test]
fn simulate_without_out_keeps_no_history_of_a_long_end_time() {
    let start = std::time::Instant::now();
    let (code, out, err) = cli(&[
        "simulate",
        &paper_path(),
        "--set",
        "simulation.end_time=1e6",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("2 % settling time"), "{out}");
    let (code, _, err) = cli(&[
        "simulate",
        &paper_path(),
        "--set",
        "simulation.output_step=1e-12",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(start.elapsed().as_secs_f64() < 20.0);
}

#[test]
fn simulate_refuses_a_response_csv_larger_than_the_output_limit() {
    let dir = scratch("too-large");
    for (set, key) in [
        ("simulation.end_time=10", "simulation.end_time"),
        ("simulation.end_time=1e6", "simulation.end_time"),
        ("simulation.output_step=1e-12", "simulation.output_step"),
    ] {
        let (code, _, err) = cli(&[
            "simulate",
            &paper_path(),
            "--set",
            set,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(
            err.contains(key) && err.contains("--output-limit") && err.contains(" MB"),
            "{set}: {err}"
        );
        assert!(!dir.join("response.csv").exists(), "{set}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(leftovers.is_empty(), "no temporary file is left behind");
}

#[test]
fn a_streamed_response_csv_equals_the_in_memory_one() {
    use smartbeam::analysis::response::simulate;
    use smartbeam::report::response::response_csv;
    for sets in [
        vec![],
        vec![
            "--set",
            "control.saturate=true",
            "--set",
            "control.gain=9000",
        ],
    ] {
        let dir = scratch(&format!("stream-{}", sets.len()));
        let mut args = vec!["simulate", "cases/paper.toml"];
        args.extend_from_slice(&sets);
        let case_file = paper_path();
        args[1] = &case_file;
        let out = dir.to_str().unwrap().to_string();
        args.extend_from_slice(&["--out", &out]);
        let (code, _, err) = cli(&args);
        assert_eq!(code, 0, "{err}");
        let streamed = std::fs::read_to_string(dir.join("response.csv")).unwrap();
        let overrides: Vec<String> = sets
            .iter()
            .filter(|s| **s != "--set")
            .map(|s| s.to_string())
            .collect();
        let case = parse(PAPER, Path::new("p.toml"), &overrides).unwrap();
        let sim = simulate(&case.model().unwrap(), &case.controller, &case.response).unwrap();
        assert_eq!(streamed, response_csv(&sim).unwrap(), "{sets:?}");
        assert!(dir.join("response.png").exists() && dir.join("response.svg").exists());
    }
}

#[test]
fn the_plot_decimation_keeps_every_extreme_of_a_long_history() {
    use smartbeam::report::response::{Decimator, PLOT_BUCKETS};
    let n = 50 * PLOT_BUCKETS + 17;
    let mut decimator = Decimator::new();
    let signal = |i: usize| ((i as f64) * 0.37).sin() * (1.0 + (i % 1013) as f64);
    for i in 0..n {
        let w = signal(i);
        decimator.push(vec![i as f64, w, 0.0, -2.0 * w, 0.0, 0.0]);
    }
    let h = decimator.finish(0);
    assert!(h.time.len() <= 4 * 2 * PLOT_BUCKETS, "{}", h.time.len());
    assert!(h.time.windows(2).all(|t| t[0] < t[1]), "time order");
    let (max, min) = (0..n)
        .map(signal)
        .fold((f64::MIN, f64::MAX), |(a, b), w| (a.max(w), b.min(w)));
    let kept_max = h.tip_deflection.iter().cloned().fold(f64::MIN, f64::max);
    let kept_min = h.tip_deflection.iter().cloned().fold(f64::MAX, f64::min);
    assert_eq!((kept_max, kept_min), (max, min));
    // Every kept row is a true sample.
    for (t, w) in h.time.iter().zip(&h.tip_deflection) {
        assert_eq!(*w, signal(*t as usize));
    }
    // A short history is kept whole.
    let mut short = Decimator::new();
    for i in 0..1000 {
        short.push(vec![i as f64, signal(i), 0.0, 0.0, 0.0, 0.0]);
    }
    assert_eq!(short.finish(0).time.len(), 1000);
}

// ------------------------------------------------------------------ 5. merge

#[test]
fn merge_refuses_shards_made_from_different_base_cases_naming_the_shard() {
    let root = scratch("merge");
    let shard = |k: &str, extra: &[&str]| {
        let dir = root.join(k);
        let mut args = vec![
            "sweep".to_string(),
            paper_path(),
            "--over".into(),
            "beam.aspect_ratio=8,10".into(),
            "--shard".into(),
            format!("{k}/2"),
            "--quiet".into(),
            "--out".into(),
            dir.display().to_string(),
        ];
        args.extend(extra.iter().map(|s| s.to_string()));
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = cli(&refs);
        assert_eq!(code, 0, "{err}");
        dir
    };
    let one = shard("1", &[]);
    let two = shard(
        "2",
        &[
            "--set",
            "control.voltage_limit=100",
            "--set",
            "beam.elements=20",
        ],
    );
    let merged = root.join("merged");
    let (code, _, err) = cli(&[
        "merge",
        one.to_str().unwrap(),
        two.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("{}", two.join("sweep.json").display()))
            && err.contains("different base case"),
        "{err}"
    );
    assert!(!merged.join("sweep.csv").exists());
    // The same base case merges.
    let two = shard("2", &[]);
    let (code, _, err) = cli(&[
        "merge",
        one.to_str().unwrap(),
        two.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}

// ------------------------------------------------------------------ 6. closed pipes

/// A stdout whose reader has gone.
struct ClosedPipe;

impl std::io::Write for ClosedPipe {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(std::io::ErrorKind::BrokenPipe.into())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Err(std::io::ErrorKind::BrokenPipe.into())
    }
}

#[test]
fn a_closed_stdout_ends_every_command_quietly() {
    let case = paper_path();
    let dir = scratch("pipe");
    let out = dir.to_str().unwrap();
    for args in [
        vec!["stability", &case, "--json"],
        vec!["modal", &case, "--json"],
        vec!["modal", &case],
        vec!["section", &case],
        vec!["static", &case, "--tip-load", "1"],
        vec!["simulate", &case],
        vec!["init"],
        vec![
            "sweep",
            &case,
            "--over",
            "beam.aspect_ratio=10",
            "--quiet",
            "--out",
            out,
        ],
        vec!["--help"],
    ] {
        let mut err = Vec::new();
        let mut all = vec!["smartbeam"];
        all.extend_from_slice(&args);
        let code = run_cli(all, &mut ClosedPipe, &mut err);
        assert_eq!(code, 0, "{args:?}: {}", String::from_utf8_lossy(&err));
        assert!(
            err.is_empty(),
            "{args:?}: {}",
            String::from_utf8_lossy(&err)
        );
    }
}

#[test]
fn the_binary_piped_into_head_exits_quietly() {
    for command in ["stability", "modal"] {
        let script = format!(
            "set -o pipefail; '{}' {command} cases/paper.toml --json | head -c 100 > /dev/null",
            env!("CARGO_BIN_EXE_smartbeam")
        );
        let out = std::process::Command::new("bash")
            .args(["-c", &script])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{command}: {err}");
        assert!(err.is_empty(), "{command}: {err}");
    }
}

// ------------------------------------------------------------------ 7. override order

#[test]
fn the_order_of_overrides_does_not_change_the_case() {
    let sets = [
        "control.gain=3000",
        "control.voltage_limit=500",
        "control.saturate=true",
    ];
    let orders = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    for order in orders {
        let overrides: Vec<String> = order.iter().map(|&i| sets[i].to_string()).collect();
        let case = parse(PAPER, Path::new("p.toml"), &overrides)
            .unwrap_or_else(|e| panic!("{overrides:?}: {e}"));
        assert_eq!(
            case.controller.gain,
            smartbeam::control::Gain::Fixed(3000.0),
            "{overrides:?}"
        );
        assert_eq!(case.controller.saturation, Some(500.0), "{overrides:?}");
    }
    // Both of a pair in one command line without saturation contradict each other, in
    // either order.
    for pair in [
        ["control.gain=3000", "control.voltage_limit=500"],
        ["control.voltage_limit=500", "control.gain=3000"],
    ] {
        let e = case_error(PAPER, &pair);
        assert!(e.rule.contains("not both"), "{pair:?}: {}", e.rule);
    }
    // Removing the tip mass wins over setting a key in it, in either order.
    for pair in [
        ["tip_mass=none", "tip_mass.mass=0.01"],
        ["tip_mass.mass=0.01", "tip_mass=none"],
    ] {
        let overrides: Vec<String> = pair.iter().map(|s| s.to_string()).collect();
        assert!(parse(PAPER, Path::new("p.toml"), &overrides)
            .unwrap()
            .tip_mass
            .is_none());
    }
    // One key twice is refused: which one would win depends on the order.
    let e = case_error(PAPER, &["beam.aspect_ratio=5", "beam.aspect_ratio=6"]);
    assert!(e.rule.contains("given twice"), "{}", e.rule);
}

#[test]
fn the_saturated_case_runs_with_its_overrides_in_any_order() {
    let case = paper_path();
    let (code, _, err) = cli(&[
        "simulate",
        &case,
        "--set",
        "control.gain=3000",
        "--set",
        "control.voltage_limit=500",
        "--set",
        "control.saturate=true",
    ]);
    assert_eq!(code, 0, "{err}");
}

// ------------------------------------------------------------------ 8. no layers

#[test]
fn an_empty_layer_list_names_laminate_layers() {
    let start = PAPER.find("[[laminate.layers]]").unwrap();
    let end = PAPER.find("[beam]").unwrap();
    let text = format!("{}layers = []\n\n{}", &PAPER[..start], &PAPER[end..]);
    let e = case_error(&text, &[]);
    assert_eq!(e.key.as_deref(), Some("laminate.layers"), "{}", e.rule);
    assert!(e.rule.contains("at least one layer"), "{}", e.rule);
}

// ------------------------------------------------------------------ 9. messages

#[test]
fn out_onto_an_existing_file_says_it_is_not_a_directory() {
    let dir = scratch("out-file");
    let file = dir.join("taken");
    std::fs::write(&file, "x").unwrap();
    let (code, _, err) = cli(&["modal", &paper_path(), "--out", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("is a file, not a directory") && !err.contains("os error"),
        "{err}"
    );
}

#[test]
fn an_override_with_an_empty_key_says_so() {
    let (code, _, err) = cli(&["modal", &paper_path(), "--set", "=3"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("the key is empty") && !err.contains(": : "),
        "{err}"
    );
}

#[test]
fn an_unknown_swept_key_is_blamed_on_over_not_set() {
    let dir = scratch("over-foo");
    let (code, _, err) = cli(&[
        "sweep",
        &paper_path(),
        "--over",
        "beam.foo=1,2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--over beam.foo=1") && !err.contains("--set"),
        "{err}"
    );
}

#[test]
fn a_bad_aspect_ratio_range_of_paper_names_its_flag() {
    let (code, _, err) = cli(&["paper", "--aspect-ratios", "5:1:1", "--out", "/nonexistent"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--aspect-ratios 5:1:1") && !err.contains("--over"),
        "{err}"
    );
}

#[test]
fn a_table_set_to_a_number_says_what_is_expected() {
    let e = case_error(PAPER, &["beam=3"]);
    assert!(
        e.rule.contains("a table with keys `theory`") && !e.rule.contains("BeamInput"),
        "{}",
        e.rule
    );
}

#[test]
fn an_override_error_shows_the_override_not_a_rewritten_line() {
    let e = case_error(PAPER, &["beam.aspect_ratio=-5"]);
    assert_eq!(e.source, "--set beam.aspect_ratio=-5");
    assert_eq!(&e.source[e.span.clone().unwrap()], "-5");
    assert_eq!(e.location, None);
    let (_, _, err) = cli(&["modal", &paper_path(), "--set", "beam.aspect_ratio=-5"]);
    assert!(
        err.contains("command line") && err.contains("--set beam.aspect_ratio=-5"),
        "{err}"
    );
    // An error at a key of the file after an override elsewhere is shown on the file as
    // written (line numbers of the file, not of a rewrite).
    let text = PAPER.replace("elements = 10", "elements = 0");
    let e = case_error(&text, &["tip_mass=none"]);
    let line = text[..text.find("elements = 0").unwrap()]
        .matches('\n')
        .count()
        + 1;
    assert_eq!(e.location.map(|l| l.0), Some(line));
    assert_eq!(e.source, text);
    // The command line reads the file and its --set overrides in one pass: the same.
    let file = scratch("located-after-override").join("case.toml");
    std::fs::write(&file, &text).unwrap();
    let file = file.display().to_string();
    let (code, _, err) = cli(&["modal", &file, "--set", "tip_mass=none"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("{file}:{line}:")) && err.contains("beam.elements"),
        "{err}"
    );
}

#[test]
fn an_asymmetric_stack_blames_the_layer_the_user_changed() {
    for (layer, mirror) in [(1, 3), (3, 1), (0, 4)] {
        let set = format!("laminate.layers[{layer}].thickness=0.4e-3");
        let e = case_error(PAPER, &[&set]);
        assert_eq!(
            e.key.as_deref(),
            Some(format!("laminate.layers[{layer}]").as_str()),
            "{set}: {}",
            e.rule
        );
        assert!(
            e.rule.contains(&format!("layer {}", layer.min(mirror)))
                && e.rule.contains(&format!("layer {}", layer.max(mirror))),
            "{}",
            e.rule
        );
    }
}

// ------------------------------------------------------------------ 10. warnings, refusals

#[test]
fn a_voltage_on_a_beam_without_actuators_is_refused() {
    let (code, _, err) = cli(&[
        "static",
        &paper_path(),
        "--voltage",
        "10",
        "--set",
        "laminate.layers[1].role=host",
        "--set",
        "laminate.layers[3].role=host",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--voltage") && err.contains("no actuator"),
        "{err}"
    );
}

#[test]
fn questionable_values_are_warned_about_by_the_library_and_printed_by_the_cli() {
    let case = parse(
        PAPER,
        Path::new("p.toml"),
        &[
            "beam.aspect_ratio=1e-6".into(),
            "initial.tip_deflection_ratio=10".into(),
        ],
    )
    .unwrap();
    assert_eq!(case.warnings.len(), 2, "{:?}", case.warnings);
    assert!(case.warnings[0].starts_with("beam.aspect_ratio: L/h = 1e-6 "));
    assert!(case.warnings[1].starts_with("initial.tip_deflection_ratio: "));
    let slender = parse(
        PAPER,
        Path::new("p.toml"),
        &["beam.aspect_ratio=1e6".into()],
    )
    .unwrap();
    assert!(
        slender.warnings[0].contains("control.gain"),
        "{:?}",
        slender.warnings
    );
    assert!(parse(PAPER, Path::new("p.toml"), &[])
        .unwrap()
        .warnings
        .is_empty());
    let (code, _, err) = cli(&["section", &paper_path(), "--set", "beam.aspect_ratio=1e-6"]);
    assert_eq!(code, 0);
    assert!(err.starts_with("warning: beam.aspect_ratio: "), "{err}");
}

#[test]
fn a_failed_calibration_says_what_to_change() {
    let (code, _, err) = cli(&["simulate", &paper_path(), "--set", "beam.aspect_ratio=1e6"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("at L/h = 1.0000e6 ")
            && err.contains("lower beam.aspect_ratio")
            && err.contains("control.gain"),
        "{err}"
    );
}

#[test]
fn modal_with_zero_modes_is_refused() {
    let (code, out, err) = cli(&["modal", &paper_path(), "--modes", "0"]);
    assert_eq!(code, 2);
    assert!(out.is_empty() && err.contains("--modes"), "{err}");
}

#[test]
fn an_unsettled_response_has_no_unit_after_its_sentence() {
    let (code, out, _) = cli(&["simulate", &paper_path(), "--set", "control.law=none"]);
    assert_eq!(code, 0);
    let line = out
        .lines()
        .find(|l| l.starts_with("2 % settling time"))
        .unwrap();
    assert!(line.contains("not settled within"), "{line}");
    let units = line.split_whitespace().filter(|w| *w == "s").count();
    assert_eq!(units, 1, "one unit, inside the sentence: {line}");
}

// ------------------------------------------------------------------ the entry point

#[test]
fn help_and_version_exit_0_and_usage_errors_exit_2() {
    let (code, out, _) = cli(&["--help"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("--memory-limit") && out.contains("--output-limit"),
        "{out}"
    );
    let (code, out, _) = cli(&["--version"]);
    assert_eq!(code, 0);
    assert!(out.contains(env!("CARGO_PKG_VERSION")));
    let (code, _, err) = cli(&["frobnicate"]);
    assert_eq!(code, 2);
    assert!(err.contains("frobnicate"), "{err}");
}
