//! End-to-end tests of the studies (issue 4): a small sweep through the CLI (files, CSV
//! columns, the ratio column equals EB / Timoshenko row by row, shards + merge equal the
//! whole run byte for byte, the result does not depend on the thread count), and the
//! `paper` command on a reduced grid.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

fn smartbeam(args: &[&str]) -> Output {
    common::run_smartbeam(args)
}

fn ok(args: &[&str]) {
    let out = smartbeam(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("study", name)
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

const AXES: [&str; 4] = [
    "--over",
    "beam.aspect_ratio=6,9,14",
    "--over",
    "tip_mass=off,on",
];

fn sweep(dir: &Path, extra: &[&str]) {
    let mut args = vec!["sweep", "cases/paper.toml"];
    args.extend(AXES);
    args.extend([
        "--compare",
        "theory",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    args.extend(extra);
    ok(&args);
}

#[test]
fn a_compared_sweep_writes_its_files_and_the_ratio_is_eb_over_timoshenko() {
    let dir = scratch("whole");
    sweep(&dir, &[]);
    for file in ["sweep.csv", "sweep.json", "sweep.svg", "sweep.png"] {
        assert!(dir.join(file).metadata().unwrap().len() > 0, "{file}");
    }
    let mut reader = csv::Reader::from_path(dir.join("sweep.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        &header[..11],
        [
            "beam.aspect_ratio",
            "tip_mass",
            "gain_euler_bernoulli",
            "gain_timoshenko",
            "settling_time_euler_bernoulli",
            "settling_time_timoshenko",
            "settling_ratio",
            "stable_euler_bernoulli",
            "stable_timoshenko",
            "verdict_euler_bernoulli",
            "verdict_timoshenko"
        ]
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 6);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(
            &row[column("tip_mass")],
            if i % 2 == 0 { "off" } else { "on" }
        );
        let eb: f64 = row[column("settling_time_euler_bernoulli")]
            .parse()
            .unwrap();
        let t: f64 = row[column("settling_time_timoshenko")].parse().unwrap();
        let ratio: f64 = row[column("settling_ratio")].parse().unwrap();
        assert!((ratio - eb / t).abs() <= 1e-12 * ratio, "row {i}");
        // Settling times are tens of ms for these beams, and both loops are stable.
        assert!(eb > 1e-3 && eb < 1.0 && t > 1e-3 && t < 1.0);
        assert_eq!(&row[column("stable_timoshenko")], "true");
        assert_eq!(&row[column("verdict_timoshenko")], "stable");
        let gain: f64 = row[column("gain_timoshenko")].parse().unwrap();
        assert!(gain > 0.0);
        // the peak and the mode whose crest it is, per theory
        for theory in ["euler_bernoulli", "timoshenko"] {
            let time: f64 = row[column(&format!("peak_time_{theory}"))].parse().unwrap();
            let frequency: f64 = row[column(&format!("peak_frequency_{theory}"))]
                .parse()
                .unwrap();
            let settling = if theory == "timoshenko" { t } else { eb };
            assert!(
                time > 0.0 && time < settling,
                "row {i} {theory}: peak at {time}"
            );
            assert!(frequency > 0.0 && frequency.is_finite(), "row {i} {theory}");
        }
    }
}

#[test]
fn shards_merged_equal_the_whole_sweep_and_threads_do_not_matter() {
    let whole = scratch("reference");
    sweep(&whole, &["--threads", "2"]);
    let single = scratch("single");
    sweep(&single, &["--threads", "1"]);
    assert_eq!(
        read(&whole.join("sweep.csv")),
        read(&single.join("sweep.csv")),
        "1 vs 2 threads"
    );
    let parts: Vec<PathBuf> = (1..=3)
        .map(|k| {
            let dir = scratch(&format!("shard{k}"));
            sweep(&dir, &["--shard", &format!("{k}/3")]);
            dir
        })
        .collect();
    let merged = scratch("merged");
    let mut args = vec!["merge"];
    let names: Vec<String> = parts
        .iter()
        .map(|p| p.to_str().unwrap().to_string())
        .collect();
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    ok(&args);
    assert_eq!(
        read(&merged.join("sweep.csv")),
        read(&whole.join("sweep.csv"))
    );
    // A missing shard is an error, not a silently short file.
    let out = smartbeam(&[
        "merge",
        &names[0],
        &names[2],
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing"));
}

#[test]
fn a_plain_sweep_reports_gain_peak_settling_and_stability() {
    let dir = scratch("plain");
    ok(&[
        "sweep",
        "cases/paper.toml",
        "--over",
        "beam.elements=4,8",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let text = read(&dir.join("sweep.csv"));
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "beam.elements,tip_mass,gain,peak_voltage,settling_time,stable,verdict,peak_time,\
         peak_frequency,status"
    );
    for line in text.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let peak: f64 = cells[3].parse().unwrap();
        assert!((peak - 500.0).abs() < 0.05, "calibrated peak {peak}");
    }
}

#[test]
fn bad_sweep_input_exits_with_code_2() {
    for over in [
        "beam.aspect_ratio=5:1:1",
        "beam.aspect_ratio",
        "tip_mass=maybe",
        "beam.aspect_ratio=-3,-4",
    ] {
        let out = smartbeam(&[
            "sweep",
            "cases/paper.toml",
            "--over",
            over,
            "--out",
            "/tmp/never-written",
            "--quiet",
        ]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{over}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = smartbeam(&[
        "sweep",
        "cases/paper.toml",
        "--over",
        "beam.elements=4",
        "--shard",
        "4/3",
        "--out",
        "/tmp/never-written",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!Path::new("/tmp/never-written").exists());
}

#[test]
fn the_paper_command_writes_figures_data_and_report_on_a_reduced_grid() {
    let dir = scratch("paper");
    ok(&[
        "paper",
        "--aspect-ratios",
        "6,10,20",
        "--meshes",
        "5,10",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    for file in smartbeam::report::paper::FILES {
        assert!(dir.join(file).metadata().unwrap().len() > 0, "{file}");
    }
    let report = read(&dir.join("report.md"));
    for needle in [
        "![Figure 4](figure4.png)",
        "![Figure 5](figure5.png)",
        "## Mesh study",
        "the paper says",
        "shear cut-off",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }
    // Figure 4's data is in the sweep format, both tip-mass settings in one file.
    let csv = read(&dir.join("figure4.csv"));
    assert!(csv.starts_with("beam.aspect_ratio,tip_mass,gain_euler_bernoulli,"));
    assert_eq!(csv.lines().count(), 1 + 3 * 2);
    let mesh = read(&dir.join("mesh_study.csv"));
    assert_eq!(mesh.lines().count(), 1 + 2 * 4);
    // Figure 4 against the mesh: the whole sweep on each mesh, with an elements column.
    let meshes = read(&dir.join("figure4_meshes.csv"));
    assert!(meshes.starts_with("elements,beam.aspect_ratio,tip_mass,gain_euler_bernoulli,"));
    assert_eq!(meshes.lines().count(), 1 + 2 * 3 * 2);
    assert_eq!(meshes.lines().filter(|l| l.starts_with("5,")).count(), 6);
    assert!(report.contains("## Figure 4 against the mesh"));
    // The regularisation study on the same grid and meshes: four settings × two meshes ×
    // (3 L/h × 2 tip-mass settings), its figures, and the Figure 5 question per mesh.
    let regularised = read(&dir.join("figure4_regularised.csv"));
    assert!(regularised.starts_with("regularisation,elements,beam.aspect_ratio,"));
    assert_eq!(regularised.lines().count(), 1 + 4 * 2 * 3 * 2);
    for name in ["damping", "rayleigh", "bandwidth", "truncation"] {
        assert!(dir.join(format!("figure4_{name}.png")).exists(), "{name}");
        assert_eq!(
            regularised
                .lines()
                .filter(|l| l.starts_with(&format!("{name},")))
                .count(),
            12
        );
    }
    for needle in [
        "## Physical regularisations",
        "### The Figure 5 question with regularisations",
        "modal damping ζ = 1 %",
        "stiffness-proportional damping",
        "first-order amplifier, f_c = 20 kHz",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }
    // PNGs are real PNGs.
    let png = std::fs::read(dir.join("figure5.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn the_paper_report_words_the_inputs_it_was_run_on() {
    // issue 9: with a 300 V limit the report said "calibrated so that the largest |V(t)| is
    // 500 V" above a table of 300 V peaks
    let dir = scratch("paper-300");
    ok(&[
        "paper",
        "--aspect-ratios",
        "10",
        "--meshes",
        "10",
        "--set",
        "control.voltage_limit=300",
        "--set",
        "initial.tip_deflection_ratio=0.02",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let report = read(&dir.join("report.md"));
    assert!(report.contains("the largest |V(t)| is 300 V"), "{report}");
    assert!(report.contains("W(L,0) = 2 % of L"), "{report}");
    assert!(report.contains("PVF2/PZT/Al/PZT/PVF2 laminate (0.11/0.5/2.5/0.5/0.11 mm, b = 2h)"));
    assert!(
        !report.contains("500 V"),
        "a fixed 500 V is left in the report"
    );
}
