//! Reference: the case-file rules (docs/reference/case-file.md, `src/case/`). Each bad input must
//! give an error naming the file, the key, the line and column where the text has them, and
//! the rule broken.

use std::path::Path;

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

fn error_of(text: &str, overrides: &[&str]) -> CaseError {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match parse(text, Path::new("case.toml"), &overrides) {
        Err(Error::Case(e)) => *e,
        Err(other) => panic!("expected a case error, got {other:?}"),
        Ok(_) => panic!("expected an error for {overrides:?}"),
    }
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).expect("needle in text")]
        .matches('\n')
        .count()
        + 1
}

#[test]
fn the_paper_case_is_valid() {
    let case = parse(PAPER, Path::new("cases/paper.toml"), &[]).unwrap();
    assert_eq!(case.beam.elements, 10);
    assert!((case.aspect_ratio - 10.0).abs() < 1e-12);
    assert!(case.tip_mass.is_some());
}

#[test]
fn a_misspelt_key_is_an_error_at_its_line() {
    let text = PAPER.replace("aspect_ratio = 10.0", "aspect_ratoi = 10.0");
    let e = error_of(&text, &[]);
    assert!(
        e.rule.contains("unknown field `aspect_ratoi`"),
        "{}",
        e.rule
    );
    assert_eq!(e.location.unwrap().0, line_of(&text, "aspect_ratoi"));
    assert_eq!(e.file, Path::new("case.toml"));
}

#[test]
fn an_unknown_table_is_an_error() {
    let text = format!("{PAPER}\n[controll]\ngain = 1.0\n");
    let e = error_of(&text, &[]);
    assert!(e.rule.contains("unknown field `controll`"), "{}", e.rule);
}

#[test]
fn a_syntax_error_names_line_and_column() {
    let text = PAPER.replace("elements = 10", "elements = = 10");
    let e = error_of(&text, &[]);
    let (line, column) = e.location.unwrap();
    assert_eq!(line, line_of(&text, "elements = ="));
    assert!(column > 1);
}

#[test]
fn a_wrong_type_names_the_key() {
    let text = PAPER.replace("elements = 10", "elements = \"ten\"");
    let e = error_of(&text, &[]);
    assert_eq!(e.key.as_deref(), Some("beam.elements"));
    assert!(e.rule.contains("invalid type"), "{}", e.rule);
    assert_eq!(e.location.unwrap().0, line_of(&text, "elements = \"ten\""));
}

#[test]
fn non_positive_or_non_finite_values_are_rejected() {
    for (from, to, key) in [
        (
            "thickness = 2.5e-3",
            "thickness = -2.5e-3",
            "laminate.layers[2].thickness",
        ),
        (
            "thickness = 2.5e-3",
            "thickness = 0.0",
            "laminate.layers[2].thickness",
        ),
        (
            "thickness = 2.5e-3",
            "thickness = nan",
            "laminate.layers[2].thickness",
        ),
        (
            "aspect_ratio = 10.0",
            "aspect_ratio = -1.0",
            "beam.aspect_ratio",
        ),
        (
            "aspect_ratio = 10.0",
            "aspect_ratio = inf",
            "beam.aspect_ratio",
        ),
        (
            "width_ratio = 2.0",
            "width_ratio = 0.0",
            "laminate.width_ratio",
        ),
        (
            "radius_ratio = 0.25",
            "radius_ratio = -0.25",
            "tip_mass.radius_ratio",
        ),
    ] {
        let text = PAPER.replace(from, to);
        let e = error_of(&text, &[]);
        assert_eq!(e.key.as_deref(), Some(key), "{to}: {}", e.rule);
        assert!(e.rule.contains("must be a finite number > 0"), "{}", e.rule);
        assert_eq!(e.location.unwrap().0, line_of(&text, to), "{to}");
    }
}

#[test]
fn zero_or_negative_elements_are_rejected() {
    for bad in ["elements = 0", "elements = -3"] {
        let text = PAPER.replace("elements = 10", bad);
        let e = error_of(&text, &[]);
        assert_eq!(e.key.as_deref(), Some("beam.elements"), "{bad}");
    }
}

#[test]
fn non_positive_moduli_of_a_user_material_are_rejected() {
    let text = format!(
        "{PAPER}\n[materials.Soft]\nyoungs_modulus = -1.0\nshear_modulus = 1e9\ndensity = 1000.0\n"
    );
    let e = error_of(&text, &[]);
    assert_eq!(e.key.as_deref(), Some("materials.Soft.youngs_modulus"));
    assert_eq!(
        e.location.unwrap().0,
        line_of(&text, "youngs_modulus = -1.0")
    );
}

#[test]
fn an_unknown_material_lists_the_known_ones() {
    let text = PAPER.replacen("material = \"Al\"", "material = \"Steel\"", 1);
    let e = error_of(&text, &[]);
    assert_eq!(e.key.as_deref(), Some("laminate.layers[2].material"));
    assert!(e.rule.contains("unknown material `Steel`") && e.rule.contains("PZT"));
}

#[test]
fn both_or_neither_width_and_width_ratio_are_rejected() {
    let both = PAPER.replace("width_ratio = 2.0", "width_ratio = 2.0\nwidth = 7.44e-3");
    assert!(error_of(&both, &[]).rule.contains("exactly one of `width`"));
    let neither = PAPER.replace("width_ratio = 2.0", "");
    assert!(error_of(&neither, &[])
        .rule
        .contains("exactly one of `width`"));
}

#[test]
fn an_unknown_theory_is_rejected() {
    let e = error_of(PAPER, &["beam.theory=rayleigh"]);
    assert_eq!(e.key.as_deref(), Some("beam.theory"));
    assert!(e.rule.contains("unknown variant `rayleigh`"));
    assert_eq!(
        e.from_override.as_deref(),
        Some("--set beam.theory=rayleigh")
    );
}

#[test]
fn an_unsymmetric_laminate_is_rejected_with_the_reason() {
    let e = error_of(PAPER, &["laminate.layers[3].thickness=0.4e-3"]);
    assert!(
        e.rule.contains("symmetric about its mid-plane"),
        "{}",
        e.rule
    );
    let e = error_of(PAPER, &["laminate.layers[4].role=host"]);
    assert!(e.rule.contains("symmetric"), "{}", e.rule);
}

#[test]
fn a_sensor_without_permittivity_is_rejected() {
    let text = PAPER
        .replace("material = \"PVF2\"", "material = \"Film\"")
        + "\n[materials.Film]\nyoungs_modulus = 2e9\nshear_modulus = 0.7e9\ndensity = 1780.0\nd31 = 2e-11\n";
    let e = error_of(&text, &[]);
    assert!(e.rule.contains("permittivity"), "{}", e.rule);
}

#[test]
fn overrides_change_values_and_drop_the_tip_mass() {
    let case = parse(
        PAPER,
        Path::new("p.toml"),
        &[
            "beam.theory=euler-bernoulli".into(),
            "beam.length=0.1".into(),
            "tip_mass=none".into(),
        ],
    )
    .unwrap();
    assert_eq!(case.beam.theory, smartbeam::element::Theory::EulerBernoulli);
    assert_eq!(case.beam.length, 0.1);
    assert!(case.tip_mass.is_none());
    let heavy = parse(PAPER, Path::new("p.toml"), &["tip_mass.mass=0.01".into()]).unwrap();
    let tip = heavy.tip_mass.unwrap();
    assert_eq!((tip.mass, tip.offset, tip.rotary_inertia), (0.01, 0.0, 0.0));
}

#[test]
fn a_malformed_override_is_rejected() {
    for bad in [
        "beam.aspect_ratio",
        "laminate.layers[9].thickness=1",
        "beam.elements.x=1",
    ] {
        let e = error_of(PAPER, &[bad]);
        assert_eq!(e.from_override, Some(format!("--set {bad}")));
    }
}

#[test]
fn bad_control_input_is_rejected_with_the_rule() {
    for (sets, key, words) in [
        (
            vec!["control.gain=-5", "control.voltage_limit=none"],
            "control.gain",
            "≥ 0",
        ),
        (
            vec!["control.voltage_limit=0"],
            "control.voltage_limit",
            "> 0",
        ),
        (
            vec!["control.voltage_limit=-500"],
            "control.voltage_limit",
            "> 0",
        ),
        (
            vec!["control.saturate=true"],
            "control.saturate",
            "explicit `gain`",
        ),
        (
            vec!["control.law=none", "control.gain=100"],
            "control.law",
            "takes no gain",
        ),
        (
            vec!["control.law=lqr"],
            "control.law",
            "unknown variant `lqr`",
        ),
        (
            vec!["initial.tip_deflection_ratio=0"],
            "initial.tip_deflection_ratio",
            "> 0",
        ),
        (vec!["simulation.end_time=-1"], "simulation.end_time", "> 0"),
        (vec!["control.gainn=3"], "control.gainn", "unknown field"),
    ] {
        let e = error_of(PAPER, &sets);
        assert_eq!(e.key.as_deref(), Some(key), "{sets:?}: {}", e.rule);
        assert!(e.rule.contains(words), "{sets:?}: {}", e.rule);
    }
    // Both gain and voltage_limit written in the file (no saturate) contradict each other.
    let text = PAPER.replace(
        "voltage_limit = 500.0",
        "voltage_limit = 500.0\ngain = 1000.0",
    );
    let e = error_of(&text, &[]);
    assert!(e.rule.contains("not both"), "{}", e.rule);
}

#[test]
fn control_overrides_switch_between_gain_and_calibration() {
    use smartbeam::control::Gain;
    let fixed = parse(PAPER, Path::new("p.toml"), &["control.gain=1200".into()]).unwrap();
    assert_eq!(fixed.controller.gain, Gain::Fixed(1200.0));
    let clipped = parse(
        PAPER,
        Path::new("p.toml"),
        &["control.saturate=true".into(), "control.gain=9000".into()],
    )
    .unwrap();
    assert_eq!(clipped.controller.saturation, Some(500.0));
    let default = parse(PAPER, Path::new("p.toml"), &[]).unwrap();
    assert_eq!(
        default.controller.gain,
        Gain::Calibrated {
            voltage_limit: 500.0
        }
    );
}

/// The library names what is wrong in physics terms; the same rule broken through a case
/// names the case-file key (the one map is `case::key_of`).
#[test]
fn the_library_names_quantities_the_case_names_keys() {
    use smartbeam::control::{ControlLaw, Controller};
    use smartbeam::error::{LayerField, Quantity};
    use smartbeam::laminate::{Laminate, Layer, Role};
    use smartbeam::material::builtin_material;

    let direct = Controller::new(ControlLaw::Timoshenko, Some(-1.0), None, false).unwrap_err();
    match &direct {
        Error::Invalid { quantity, rule } => {
            assert_eq!(*quantity, Quantity::Gain);
            assert!(rule.contains("a negative gain"), "{rule}");
        }
        other => panic!("{other:?}"),
    }
    assert!(direct.to_string().starts_with("gain G: "), "{direct}");
    let via_case = error_of(PAPER, &["control.gain=-1"]);
    assert_eq!(via_case.key.as_deref(), Some("control.gain"));

    let pzt = builtin_material("PZT").expect("built in");
    let layer = |thickness| Layer {
        material: pzt.clone(),
        thickness,
        role: Role::Host,
    };
    let direct = Laminate::new(vec![layer(1e-3), layer(0.0), layer(1e-3)], 1e-2).unwrap_err();
    let thickness = Quantity::Layer {
        index: 1,
        field: LayerField::Thickness,
    };
    assert!(matches!(&direct, Error::Invalid { quantity, .. } if *quantity == thickness));
    assert!(
        direct.to_string().starts_with("layer 1 thickness (m): "),
        "{direct}"
    );
    assert_eq!(
        smartbeam::case::key_of(&thickness),
        "laminate.layers[1].thickness"
    );
}
