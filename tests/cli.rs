//! End-to-end tests of the `smartbeam` binary: JSON keys promised in the README, exit code 2
//! with a located message for bad input, CSV output, and `init` writing the paper's case.

mod common;

use std::path::PathBuf;
use std::process::Output;

fn smartbeam(args: &[&str]) -> Output {
    common::run_smartbeam(args)
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = smartbeam(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("cli", name)
}

#[test]
fn section_json_has_the_documented_keys() {
    let v = json(&["section", "cases/paper.toml", "--json"]);
    // I1, I3, EI, kGA, J1 under their physical names, with the case and the status.
    let s = &v["section"];
    for key in [
        "mass_per_length",
        "rotary_inertia",
        "bending_stiffness",
        "shear_stiffness",
        "actuation_coefficient",
        "shear_correction",
        "thickness",
        "width",
    ] {
        assert!(s[key].as_f64().is_some(), "missing section.{key}");
    }
    assert_eq!(s["sensors"].as_array().unwrap().len(), 2);
    assert_eq!(v["sensor_capacitances"].as_array().unwrap().len(), 2);
    assert!((s["width"].as_f64().unwrap() - 7.44e-3).abs() < 1e-15);
    assert_eq!(v["status"], "ok");
    assert_eq!(v["case"]["elements"], 10);
    assert_eq!(v["case"]["stack"][1]["material"], "PZT");
}

#[test]
fn static_json_gives_the_exact_tip_deflection() {
    let s = json(&["section", "cases/paper.toml", "--json"]);
    let s = &s["section"];
    let (ei, kga, h) = (
        s["bending_stiffness"].as_f64().unwrap(),
        s["shear_stiffness"].as_f64().unwrap(),
        s["thickness"].as_f64().unwrap(),
    );
    let v = json(&["static", "cases/paper.toml", "--tip-load", "2.0", "--json"]);
    let l = 10.0 * h;
    let exact = 2.0 * l.powi(3) / (3.0 * ei) + 2.0 * l / kga;
    let w = v["tip_deflection"].as_f64().unwrap();
    assert!((w - exact).abs() < 1e-12 * exact);
    assert!(
        v["tip_rotation"].as_f64().unwrap() < 0.0,
        "positive load ⇒ negative φ(L)"
    );
    let v = json(&["static", "cases/paper.toml", "--voltage", "-100", "--json"]);
    assert!(v["tip_rotation"].as_f64().is_some());
}

#[test]
fn modal_json_lists_ascending_frequencies_for_both_theories() {
    for theory in ["timoshenko", "euler-bernoulli"] {
        let set = format!("beam.theory={theory}");
        let v = json(&[
            "modal",
            "cases/paper.toml",
            "--json",
            "--modes",
            "4",
            "--set",
            &set,
        ]);
        let f: Vec<f64> = v["frequencies_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(f.len(), 4);
        assert!(f.windows(2).all(|w| w[0] < w[1]));
        assert!(
            f[0] > 1000.0 && f[0] < 2000.0,
            "{theory}: first mode {}",
            f[0]
        );
    }
}

#[test]
fn modal_out_writes_mode_shapes_as_csv() {
    let dir = scratch("modal");
    let out = smartbeam(&[
        "modal",
        "cases/paper.toml",
        "--modes",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let mut reader = csv::Reader::from_path(dir.join("mode_shapes.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    assert_eq!(header.len(), 1 + 2 * 3);
    assert_eq!(&header[1], "mode1_deflection");
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 11, "11 nodes including the clamp");
    assert_eq!(rows[0][1].parse::<f64>().unwrap(), 0.0);
    assert!(dir.join("frequencies.csv").exists());
}

#[test]
fn bad_input_exits_with_code_2_and_names_file_key_and_line() {
    let dir = scratch("bad");
    let text = include_str!("../cases/paper.toml").replace("elements = 10", "elements = -4");
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let out = smartbeam(&["modal", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("beam.elements") && err.contains(":41:"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    // Missing file, bad override, usage error: all exit 2, none panics.
    for args in [
        vec!["modal", "no/such/case.toml"],
        vec!["modal", "cases/paper.toml", "--set", "beam.aspect_ratio=-5"],
        vec!["static", "cases/paper.toml"],
        vec!["modal", "cases/paper.toml", "--set", "nonsense"],
    ] {
        let out = smartbeam(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    }
}

#[test]
fn init_writes_the_paper_case_and_refuses_to_overwrite() {
    let dir = scratch("init");
    let path = dir.join("new.toml");
    let out = smartbeam(&["init", "--preset", "paper", path.to_str().unwrap()]);
    assert!(out.status.success());
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        include_str!("../cases/paper.toml")
    );
    let again = smartbeam(&["init", path.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
    // The written case runs.
    assert!(smartbeam(&["modal", path.to_str().unwrap()])
        .status
        .success());
}
