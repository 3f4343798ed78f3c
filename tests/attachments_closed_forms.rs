//! Point masses and grounded springs along the beam (`[[masses]]`, `[[springs]]`) against
//! closed forms: static flexibilities of a cantilever with springs (exact for both element
//! theories when the spring sits on a node), a point mass at the tip against the tip mass,
//! convergence of an attachment inside an element, the closed loop's two routes, and the
//! input rules.

use smartbeam::analysis::statics::StaticLoad;
use smartbeam::case::PAPER_CASE_TEXT;
use smartbeam::Case;

const THEORIES: [&str; 2] = ["timoshenko", "euler-bernoulli"];

/// The paper's case with extra TOML tables and overrides.
fn case(extra: &str, sets: &[&str]) -> Case {
    let text = format!("{PAPER_CASE_TEXT}\n{extra}\n");
    let base = Case::from_toml(&text, "attachments.toml").expect("valid case");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    base.with_set("test", &sets).expect("valid overrides")
}

/// Flexibility `δ(x, y)`: deflection at `x` under a unit load at `y ≥ x` of the cantilever
/// (shear term for Timoshenko).
fn flexibility(case: &Case, x: f64, y: f64) -> f64 {
    let s = &case.section;
    let bending = x * x * (3.0 * y - x) / (6.0 * s.bending_stiffness);
    if case.beam.theory.key() == "timoshenko" {
        bending + x / s.shear_stiffness
    } else {
        bending
    }
}

fn tip_deflection(case: &Case, load: f64) -> f64 {
    case.statics(StaticLoad::TipLoad(load))
        .unwrap()
        .tip_deflection
}

#[test]
fn a_tip_spring_adds_its_stiffness_to_the_tip_stiffness() {
    for theory in THEORIES {
        let plain = case("", &[&format!("beam.theory={theory}"), "tip_mass=none"]);
        let l = plain.beam.length;
        let c = flexibility(&plain, l, l);
        let k = 2.5 / c;
        let sprung = case(
            &format!("[[springs]]\nposition = 1.0\ntranslational = {k:e}\n"),
            &[&format!("beam.theory={theory}"), "tip_mass=none"],
        );
        let exact = 1.0 / (1.0 / c + k);
        let w = tip_deflection(&sprung, 1.0);
        assert!(
            (w - exact).abs() < 1e-10 * exact,
            "{theory}: {w:e} vs {exact:e}"
        );
        // and without the spring, the plain cantilever
        assert!((tip_deflection(&plain, 1.0) - c).abs() < 1e-10 * c);
    }
}

#[test]
fn a_rotational_tip_spring_under_the_actuation_moment() {
    // Uniform actuation is a pure end moment J1 V: φ(L) = J1 V L / (EI + k_r L), exact for
    // both theories (no shear force anywhere).
    for theory in THEORIES {
        let sets = [&format!("beam.theory={theory}")[..], "tip_mass=none"];
        let plain = case("", &sets);
        let (ei, l) = (plain.section.bending_stiffness, plain.beam.length);
        let kr = 0.7 * ei / l;
        let sprung = case(
            &format!("[[springs]]\nx = {l:e}\nrotational = {kr:e}\n"),
            &sets,
        );
        let free = plain
            .statics(StaticLoad::Voltage(100.0))
            .unwrap()
            .tip_rotation;
        let held = sprung
            .statics(StaticLoad::Voltage(100.0))
            .unwrap()
            .tip_rotation;
        let j1v = plain.section.actuation_coefficient * 100.0;
        assert!((free.abs() - (j1v * l / ei).abs()).abs() < 1e-10 * free.abs());
        let ratio = held / free;
        let exact = ei / (ei + kr * l);
        assert!(
            (ratio - exact).abs() < 1e-10,
            "{theory}: {ratio} vs {exact}"
        );
    }
}

#[test]
fn a_spring_on_an_inner_node_by_superposition() {
    // W(L) = P δ(L,L) − R δ(a,L), R = k W(a) = k P δ(a,L) / (1 + k δ(a,a)).
    for theory in THEORIES {
        let sets = [&format!("beam.theory={theory}")[..], "tip_mass=none"];
        let plain = case("", &sets);
        let l = plain.beam.length;
        let a = 0.4 * l; // node 4 of 10
        let k = 3.0 / flexibility(&plain, a, a);
        let sprung = case(
            &format!("[[springs]]\nposition = 0.4\ntranslational = {k:e}\n"),
            &sets,
        );
        let dal = flexibility(&plain, a, l);
        let reaction = k * dal / (1.0 + k * flexibility(&plain, a, a));
        let exact = flexibility(&plain, l, l) - reaction * dal;
        let w = tip_deflection(&sprung, 1.0);
        assert!(
            (w - exact).abs() < 1e-10 * exact,
            "{theory}: {w:e} vs {exact:e}"
        );
    }
}

#[test]
fn a_spring_inside_an_element_converges_to_the_closed_form() {
    let sets = ["beam.theory=euler-bernoulli", "tip_mass=none"];
    let plain = case("", &sets);
    let l = plain.beam.length;
    let a = 0.43 * l;
    let k = 3.0 / flexibility(&plain, a, a);
    let dal = flexibility(&plain, a, l);
    let exact = flexibility(&plain, l, l) - k * dal / (1.0 + k * flexibility(&plain, a, a)) * dal;
    let mut errors = Vec::new();
    for elements in [5, 10, 20, 40, 80] {
        let sprung = case(
            &format!("[[springs]]\nposition = 0.43\ntranslational = {k:e}\n"),
            &[sets[0], sets[1], &format!("beam.elements={elements}")],
        );
        errors.push((tip_deflection(&sprung, 1.0) - exact).abs() / exact);
    }
    for pair in errors.windows(2) {
        assert!(pair[1] < pair[0], "not converging: {errors:?}");
    }
    assert!(errors[4] < 1e-4, "{errors:?}");
}

#[test]
fn a_point_mass_at_the_tip_is_the_tip_mass() {
    let with_tip = case("", &[]);
    let tip = with_tip.tip_mass.expect("the paper's sphere");
    let as_point = case(
        &format!(
            "[[masses]]\nposition = 1.0\nmass = {:e}\noffset = {:e}\nrotary_inertia = {:e}\n",
            tip.mass, tip.offset, tip.rotary_inertia
        ),
        &["tip_mass=none"],
    );
    let (a, b) = (with_tip.model().unwrap(), as_point.model().unwrap());
    let n = a.dofs();
    for i in 0..n {
        for j in 0..n {
            let scale = a.mass[(i, i)].abs().max(a.mass[(j, j)].abs());
            assert!((a.mass[(i, j)] - b.mass[(i, j)]).abs() <= 1e-15 * scale);
            assert_eq!(a.stiffness[(i, j)], b.stiffness[(i, j)]);
        }
    }
    let fa = with_tip.frequencies(6).unwrap();
    let fb = as_point.frequencies(6).unwrap();
    for (x, y) in fa.frequencies_hz.iter().zip(&fb.frequencies_hz) {
        assert!((x - y).abs() < 1e-12 * x, "{x} vs {y}");
    }
}

#[test]
fn an_inner_point_mass_lowers_every_frequency_and_the_loop_routes_agree() {
    let extra = "[[masses]]\nposition = 0.55\nmass = 2e-5\nrotary_inertia = 1e-12\n\
                 [[springs]]\nposition = 0.3\ntranslational = 50.0\n";
    let plain = case("", &["tip_mass=none"]);
    let loaded = case(
        "[[masses]]\nposition = 0.55\nmass = 2e-5\n",
        &["tip_mass=none"],
    );
    let fp = plain.frequencies(8).unwrap();
    let fl = loaded.frequencies(8).unwrap();
    for (p, l) in fp.frequencies_hz.iter().zip(&fl.frequencies_hz) {
        assert!(l < p, "a mass must lower every frequency: {l} vs {p}");
    }
    // The collocated loop stays dissipative: certified stable, and the structured secular
    // route equals the dense eigen-decomposition.
    let both = case(extra, &["control.gain=1500"]);
    let dense = case(
        extra,
        &["control.gain=1500", "simulation.closed_loop=dense"],
    );
    let (s, d) = (both.stability().unwrap(), dense.stability().unwrap());
    assert_eq!(s.status, "asymptotically_stable");
    assert_eq!(d.status, "asymptotically_stable");
    let key = |l: &[f64; 2]| (l[1], l[0]);
    let mut a = s.eigenvalues.clone();
    let mut b = d.eigenvalues.clone();
    a.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
    b.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
    for (x, y) in a.iter().zip(&b) {
        let scale = x[0].hypot(x[1]);
        assert!(
            (x[0] - y[0]).abs() + (x[1] - y[1]).abs() < 1e-8 * scale,
            "{x:?} vs {y:?}"
        );
    }
    let run = both.simulate().unwrap();
    assert_eq!(run.status, "settled");
    // dF/dt = −G J1² (Δφ̇)² ≤ 0 along the exact history
    let h = &run.history;
    assert!(h.energy_rate.iter().all(|r| *r <= 1e-12 * h.energy[0]));
    for w in h.energy.windows(2) {
        assert!(w[1] <= w[0] * (1.0 + 1e-12));
    }
}

#[test]
fn attachment_input_rules() {
    let cases = [
        (
            "[[masses]]\nposition = 1.5\nmass = 1e-3\n",
            "masses[0].position",
        ),
        ("[[masses]]\nmass = 1e-3\n", "masses[0]"),
        (
            "[[masses]]\nposition = 0.5\nx = 0.01\nmass = 1e-3\n",
            "masses[0].position",
        ),
        (
            "[[masses]]\nposition = 0.5\nmass = -1e-3\n",
            "masses[0].mass",
        ),
        (
            "[[springs]]\nposition = 0.5\ntranslational = -1.0\n",
            "springs[0].translational",
        ),
        (
            "[[springs]]\nx = 1.0\nrotational = 1.0\n",
            "springs[0].position",
        ),
        (
            "[[springs]]\nposition = 0.5\nstiffness = 1.0\n",
            "stiffness",
        ),
    ];
    for (extra, key) in cases {
        let text = format!("{PAPER_CASE_TEXT}\n{extra}");
        let error = Case::from_toml(&text, "bad.toml").expect_err(extra);
        let message = error.to_string();
        assert!(error.is_input_error(), "{extra}: {message}");
        assert!(message.contains(key), "{extra}: {message} (expected {key})");
        assert!(message.contains("bad.toml:"), "{message}");
    }
}
