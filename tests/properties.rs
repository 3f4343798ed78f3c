//! Property tests of the command line on generated input (issue 7, section 5), through the
//! in-process entry point `smartbeam::cli::run_cli`:
//!
//! - case files built from the schema with random and extreme values;
//! - random mutations of `cases/paper.toml` (deleted, duplicated and swapped lines, random
//!   bytes);
//! - random `--set` and `--over` strings.
//!
//! Properties, for every input: no panic; at most a few seconds; exit code 0, 1 or 2; and an
//! exit-2 message names a key, a flag or a line. The commands are the cheap ones (`section`,
//! `static`, `modal`), with `simulate`, `stability` and tiny `sweep`s now and then; a time
//! limit (`--time-limit`) keeps any accidental large mesh a refusal rather than a long run.
//! Case counts are set so that the whole file runs in well under a minute on 2 cores.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

const PAPER: &str = include_str!("../cases/paper.toml");

/// The longest any one generated input may take.
const MAX_SECONDS: f64 = 5.0;

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        max_shrink_iters: 200,
        ..Config::default()
    }
}

/// Limits that keep every generated run cheap: what exceeds them is refused (exit 2).
const LIMITS: [&str; 6] = [
    "--time-limit",
    "0.5",
    "--memory-limit",
    "256M",
    "--output-limit",
    "2M",
];

/// Runs the command line in-process and checks the properties; returns the exit code.
fn check(args: &[String]) -> std::result::Result<u8, TestCaseError> {
    let mut all: Vec<String> = vec!["smartbeam".into()];
    all.extend(LIMITS.iter().map(|s| s.to_string()));
    all.extend_from_slice(args);
    if std::env::var_os("SMARTBEAM_PROPERTY_TRACE").is_some() {
        eprintln!("{all:?}");
    }
    let start = Instant::now();
    let mut out = Vec::new();
    let mut err = Vec::new();
    let result = catch_unwind(AssertUnwindSafe(|| {
        smartbeam::cli::run_cli(all.clone(), &mut out, &mut err)
    }));
    let elapsed = start.elapsed();
    let err = String::from_utf8_lossy(&err).into_owned();
    let code = match result {
        Ok(code) => code,
        Err(_) => return Err(TestCaseError::fail(format!("panicked on {all:?}: {err}"))),
    };
    prop_assert!(
        elapsed < Duration::from_secs_f64(MAX_SECONDS),
        "{all:?} took {elapsed:?}"
    );
    prop_assert!(code <= 2, "{all:?}: exit code {code}: {err}");
    if code == 2 {
        prop_assert!(
            names_key_flag_or_line(&err),
            "{all:?}: exit 2 without a key, flag or line: {err}"
        );
    }
    Ok(code)
}

/// Whether a message names a flag (`--set`), a case key (`beam.elements`, `tip_mass`) or a
/// line (`case.toml:12:5`).
fn names_key_flag_or_line(message: &str) -> bool {
    const ROOTS: [&str; 8] = [
        "laminate",
        "beam",
        "tip_mass",
        "materials",
        "control",
        "initial",
        "simulation",
        "merge",
    ];
    let has_line = message.split(':').collect::<Vec<_>>().windows(3).any(|w| {
        w[1].chars().all(|c| c.is_ascii_digit())
            && !w[1].is_empty()
            && w[2].chars().take_while(|c| c.is_ascii_digit()).count() > 0
    });
    message.contains("--") || has_line || ROOTS.iter().any(|root| message.contains(root))
}

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("properties", name)
}

fn write_case(dir: &Path, bytes: &[u8]) -> String {
    let path = dir.join("case.toml");
    std::fs::write(&path, bytes).unwrap();
    path.display().to_string()
}

fn strings(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

// ------------------------------------------------------------------ generators

/// Numbers as written in TOML, ordinary and extreme.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-3.0f64..3.0).prop_map(|e| format!("{:e}", 10f64.powf(e))),
        1 => (-1e3f64..1e3).prop_map(|v| format!("{v:e}")),
        2 => prop::sample::select(vec![
            "0", "-0.0", "1", "-1", "nan", "inf", "-inf", "1e308", "1e-308", "5e-324",
            "1.7976931348623157e308", "9223372036854775807", "-9223372036854775808",
            "2.5e-3", "0.5e-3", "0.11e-3", "10.0", "2.0", "1e6", "1e-6", "\"5\"", "true",
            "[1, 2]", "{}",
        ])
        .prop_map(str::to_string),
    ]
}

/// A voltage limit: ordinary, unreachable (1e12 V: the calibration walks up to gains where
/// the loop loses its accuracy and must say so), or zero and negative.
fn voltage_limit() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (0.0f64..12.0).prop_map(|e| format!("{:e}", 10f64.powf(e))),
        1 => prop::sample::select(vec!["0", "-500", "nan", "\"500\""]).prop_map(str::to_string),
    ]
}

/// A value for an override: a number, a word, `none`, or something odd.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => number(),
        2 => prop::sample::select(vec![
            "none", "timoshenko", "euler-bernoulli", "rayleigh", "host", "actuator",
            "sensor", "PZT", "Al", "PVF2", "Steel", "\"\"", "true", "false", "[", "]",
            "{mass = 0.01}", "'quoted'", "\"unterminated", "1,2", "=", "", " ", "é∂ü",
        ])
        .prop_map(str::to_string),
        1 => "[ -~]{0,12}",
    ]
}

/// A key of the schema, a near miss, or garbage.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => prop::sample::select(vec![
            "laminate.width", "laminate.width_ratio", "laminate.layers",
            "laminate.layers[0].thickness", "laminate.layers[1].thickness",
            "laminate.layers[2].thickness", "laminate.layers[3].role",
            "laminate.layers[4].material", "laminate.layers[9].thickness",
            "beam.theory", "beam.aspect_ratio", "beam.length", "beam.elements",
            "beam.shear_correction", "tip_mass", "tip_mass.material", "tip_mass.radius",
            "tip_mass.radius_ratio", "tip_mass.mass", "tip_mass.offset",
            "tip_mass.rotary_inertia", "control.law", "control.gain",
            "control.voltage_limit", "control.saturate", "initial.tip_deflection_ratio",
            "simulation.end_time", "simulation.output_step", "simulation.time_step",
            "materials.PZT.d31", "materials.Foo.density", "materials.PVF2.permittivity",
            "beam", "control", "laminate", "materials",
        ])
        .prop_map(str::to_string),
        1 => prop::sample::select(vec![
            "", ".", "beam.", ".beam", "beam..x", "beam.foo", "laminate.layers[x]",
            "laminate.layers[-1].thickness", "laminate.layers[99999999999999999999]",
            "beam.elements.x", "tip_mass[0]", "a.b.c.d.e",
        ])
        .prop_map(str::to_string),
        1 => "[a-z_.\\[\\]0-9]{0,16}",
    ]
}

/// Keys that may be safely changed for a case that stays cheap to compute.
fn cheap_set() -> impl Strategy<Value = String> {
    (key(), value()).prop_map(|(k, v)| {
        // Keep meshes small where the value is a plain count (large ones are refused by
        // the limits anyway, but cost an estimate only).
        format!("{k}={v}")
    })
}

/// One layer table.
fn layer() -> impl Strategy<Value = (String, String, String)> {
    (
        prop::sample::select(vec!["PVF2", "PZT", "Al", "Steel", "Soft"]),
        number(),
        prop::sample::select(vec!["host", "actuator", "sensor", "wire"]),
    )
        .prop_map(|(m, t, r)| (format!("\"{m}\""), t, format!("\"{r}\"")))
}

/// A case file built from the schema, with random and extreme values; the stack is
/// mirrored most of the time (else nearly every case would stop at the symmetry rule).
fn schema_case() -> impl Strategy<Value = String> {
    let laminate = (
        prop::option::of(number()),
        prop::option::of(number()),
        prop::collection::vec(layer(), 0..4),
        any::<bool>(),
        prop::option::of(layer()),
    );
    let beam = (
        prop::option::of(prop::sample::select(vec![
            "\"timoshenko\"",
            "\"euler-bernoulli\"",
            "\"rayleigh\"",
        ])),
        prop::option::of(number()),
        prop::option::of(number()),
        prop::option::of(prop::sample::select(vec![
            "1",
            "2",
            "3",
            "10",
            "0",
            "-1",
            "1000000000",
            "4e3",
            "\"x\"",
        ])),
        prop::option::of(number()),
    );
    let tip = prop::option::of((
        prop::option::of(prop::sample::select(vec!["\"Al\"", "\"PZT\"", "\"Steel\""])),
        prop::option::of(number()),
        prop::option::of(number()),
        prop::option::of(number()),
        prop::option::of(number()),
    ));
    let control = (
        prop::option::of(prop::sample::select(vec![
            "\"timoshenko\"",
            "\"euler-bernoulli\"",
            "\"none\"",
            "\"lqr\"",
        ])),
        // Gains up to 1e32: extreme gains must be refused quickly, never hang.
        prop::option::of((-2.0f64..32.0).prop_map(|e| format!("{:e}", 10f64.powf(e)))),
        prop::option::of(voltage_limit()),
        prop::option::of(any::<bool>()),
    );
    let rest = (
        prop::option::of(number()),
        prop::option::of(number()),
        prop::option::of(number()),
        prop::option::of(number()),
        prop::option::of((number(), number(), number())),
    );
    (laminate, beam, tip, control, rest).prop_map(
        |((width, ratio, half, middle, odd), beam, tip, control, rest)| {
            let mut t = String::from("[laminate]\n");
            if let Some(w) = width {
                t += &format!("width = {w}\n");
            }
            if let Some(r) = ratio {
                t += &format!("width_ratio = {r}\n");
            }
            let mut layers = half.clone();
            if middle {
                layers.push((
                    "\"Al\"".into(),
                    "2.5e-3".into(),
                    "\"host\"".into(),
                ));
            }
            layers.extend(half.iter().rev().cloned());
            if let Some(o) = odd {
                layers.push(o);
            }
            for (m, th, r) in layers {
                t += &format!("\n[[laminate.layers]]\nmaterial = {m}\nthickness = {th}\nrole = {r}\n");
            }
            let (theory, aspect, length, elements, shear) = beam;
            t += "\n[beam]\n";
            for (k, v) in [
                ("theory", theory.map(str::to_string)),
                ("aspect_ratio", aspect),
                ("length", length),
                ("elements", elements.map(str::to_string)),
                ("shear_correction", shear),
            ] {
                if let Some(v) = v {
                    t += &format!("{k} = {v}\n");
                }
            }
            if let Some((material, radius, radius_ratio, mass, offset)) = tip {
                t += "\n[tip_mass]\n";
                for (k, v) in [
                    ("material", material.map(str::to_string)),
                    ("radius", radius),
                    ("radius_ratio", radius_ratio),
                    ("mass", mass),
                    ("offset", offset),
                ] {
                    if let Some(v) = v {
                        t += &format!("{k} = {v}\n");
                    }
                }
            }
            let (law, gain, limit, saturate) = control;
            t += "\n[control]\n";
            for (k, v) in [
                ("law", law.map(str::to_string)),
                ("gain", gain),
                ("voltage_limit", limit),
                ("saturate", saturate.map(|b| b.to_string())),
            ] {
                if let Some(v) = v {
                    t += &format!("{k} = {v}\n");
                }
            }
            let (deflection, end, output, step, material) = rest;
            if let Some(d) = deflection {
                t += &format!("\n[initial]\ntip_deflection_ratio = {d}\n");
            }
            t += "\n[simulation]\n";
            for (k, v) in [("end_time", end), ("output_step", output), ("time_step", step)] {
                if let Some(v) = v {
                    t += &format!("{k} = {v}\n");
                }
            }
            if let Some((y, g, rho)) = material {
                t += &format!(
                    "\n[materials.Soft]\nyoungs_modulus = {y}\nshear_modulus = {g}\ndensity = {rho}\nd31 = -1e-10\npermittivity = 1e-8\n"
                );
            }
            t
        },
    )
}

/// One edit of the paper's case.
#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Byte(usize, u8),
    Insert(usize, u8),
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    let one = prop_oneof![
        (0usize..200).prop_map(Mutation::Delete),
        (0usize..200).prop_map(Mutation::Duplicate),
        (0usize..200, 0usize..200).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (0usize..4000, any::<u8>()).prop_map(|(i, b)| Mutation::Byte(i, b)),
        (0usize..4000, any::<u8>()).prop_map(|(i, b)| Mutation::Insert(i, b)),
    ];
    prop::collection::vec(one, 1..5)
}

fn mutate(edits: &[Mutation]) -> Vec<u8> {
    let mut lines: Vec<Vec<u8>> = PAPER.lines().map(|l| l.as_bytes().to_vec()).collect();
    let mut bytes_edits = Vec::new();
    for edit in edits {
        let n = lines.len().max(1);
        match edit {
            Mutation::Delete(i) if !lines.is_empty() => {
                lines.remove(i % n);
            }
            Mutation::Duplicate(i) if !lines.is_empty() => {
                let line = lines[i % n].clone();
                lines.insert(i % n, line);
            }
            Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
            other => bytes_edits.push(other.clone()),
        }
    }
    let mut bytes = lines.join(&b'\n');
    for edit in bytes_edits {
        let n = bytes.len().max(1);
        match edit {
            Mutation::Byte(i, b) if !bytes.is_empty() => bytes[i % n] = b,
            Mutation::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            _ => {}
        }
    }
    bytes
}

/// A cheap command on `case`.
fn cheap_command(case: &str, pick: u8) -> Vec<String> {
    match pick % 5 {
        0 => strings(&["section", case]),
        1 => strings(&["section", case, "--json"]),
        2 => strings(&["static", case, "--tip-load", "1"]),
        3 => strings(&["static", case, "--voltage", "-50", "--json"]),
        _ => strings(&["modal", case, "--modes", "3"]),
    }
}

/// An expensive command, for the few inputs that get one: small meshes (any tip mass, shear
/// correction and gain the case gives, however extreme).
fn closed_loop_command(case: &str, pick: u8) -> Vec<String> {
    let mut args = match pick % 2 {
        0 => strings(&["simulate", case]),
        _ => strings(&["stability", case, "--json"]),
    };
    args.extend(strings(&["--set", "beam.elements=3"]));
    args
}

// ------------------------------------------------------------------ properties

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn schema_built_cases_are_refused_clearly_or_run(text in schema_case(), pick in any::<u8>()) {
        let dir = scratch("schema");
        let case = write_case(&dir, text.as_bytes());
        let args = if pick % 25 == 0 {
            closed_loop_command(&case, pick / 25)
        } else {
            cheap_command(&case, pick)
        };
        check(&args)?;
    }

    #[test]
    fn mutated_paper_cases_are_refused_clearly_or_run(edits in mutations(), pick in any::<u8>()) {
        let dir = scratch("mutated");
        let case = write_case(&dir, &mutate(&edits));
        let args = if pick % 40 == 0 {
            closed_loop_command(&case, pick / 40)
        } else {
            cheap_command(&case, pick)
        };
        check(&args)?;
    }

    #[test]
    fn random_overrides_are_refused_clearly_or_run(
        sets in prop::collection::vec(cheap_set(), 1..4),
        pick in any::<u8>(),
    ) {
        let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper.toml");
        let mut args = cheap_command(&case.display().to_string(), pick);
        for set in &sets {
            args.push(format!("--set={set}"));
        }
        check(&args)?;
    }
}

/// An axis: a list or a range of at most three values, or something malformed.
fn axis() -> impl Strategy<Value = String> {
    // Not control.voltage_limit or control.gain with extreme values (see voltage_limit()),
    // nor tip masses of tonnes or extreme shear corrections (see closed_loop_command()).
    let good_key = prop::sample::select(vec![
        "beam.aspect_ratio",
        "beam.elements",
        "initial.tip_deflection_ratio",
        "laminate.width_ratio",
        "beam.theory",
        "tip_mass",
    ]);
    // Swept values stay moderate (a tiny L/h is slow, not wrong); the malformed ones are
    // still there.
    let moderate = || {
        prop_oneof![
            4 => (0.5f64..60.0).prop_map(|v| format!("{v}")),
            1 => prop::sample::select(vec!["0", "-1", "nan", "x", "", "none", "1e400"])
                .prop_map(str::to_string),
        ]
    };
    let list = prop::collection::vec(moderate(), 1..3).prop_map(|v| v.join(","));
    let limits = prop::collection::vec(voltage_limit(), 1..3)
        .prop_map(|v| format!("control.voltage_limit={}", v.join(",")));
    let radius = prop::collection::vec(
        prop::sample::select(vec!["0.1", "0.25", "0.5", "0", "-1", "nan", "x"]),
        1..3,
    )
    .prop_map(|v| format!("tip_mass.radius_ratio={}", v.join(",")));
    let range = (moderate(), 0u8..3, moderate()).prop_map(|(start, k, step)| {
        match (start.parse::<f64>(), step.parse::<f64>()) {
            (Ok(a), Ok(s)) if a.is_finite() && s.is_finite() && s > 0.0 => {
                format!("{a}:{}:{s}", a + f64::from(k) * s)
            }
            _ => format!("{start}:{step}:{k}"),
        }
    });
    prop_oneof![
        4 => (good_key.clone(), list).prop_map(|(k, v)| format!("{k}={v}")),
        3 => (good_key, range).prop_map(|(k, v)| format!("{k}={v}")),
        1 => Just("tip_mass=off,on".to_string()),
        1 => limits,
        1 => radius,
        1 => (key(), moderate())
            .prop_filter("see good_key", |(k, _)| {
                !k.starts_with("control") && !k.starts_with("tip_mass.") && !k.contains("shear")
            })
            .prop_map(|(k, v)| format!("{k}={v}")),
        1 => "[ -~]{0,20}",
    ]
}

proptest! {
    #![proptest_config(config(200))]

    #[test]
    fn random_sweeps_are_refused_clearly_or_run(
        axes in prop::collection::vec(axis(), 1..3),
        compare in any::<bool>(),
    ) {
        let dir = scratch("sweep");
        let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper.toml");
        let mut args = strings(&[
            "sweep",
            &case.display().to_string(),
            "--set",
            "beam.elements=3",
            "--threads",
            "1",
            "--quiet",
            // A shard skips the figures: the property is about the points.
            "--shard",
            "1/1",
            "--out",
            &dir.display().to_string(),
        ]);
        for a in &axes {
            args.push(format!("--over={a}"));
        }
        if compare {
            args.extend(strings(&["--compare", "theory"]));
        }
        check(&args)?;
    }
}

#[test]
fn the_message_check_recognises_keys_flags_and_lines() {
    assert!(names_key_flag_or_line("case.toml:12:5: unknown field"));
    assert!(names_key_flag_or_line("error: --modes: must be at least 1"));
    assert!(names_key_flag_or_line("beam.elements: must be at least 1"));
    assert!(!names_key_flag_or_line("error: something went wrong"));
}
