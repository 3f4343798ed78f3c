//! Segmented beams, end supports and actuator channels (`[[beam.segments]]`, `beam.left`,
//! `beam.right`, patches) against references written here, independent of the code:
//!
//! - Euler–Bernoulli frequencies for all 16 ordered pairs of end supports, from the
//!   classical frequency equations (e.g. Blevins, *Formulas for Natural Frequency and Mode
//!   Shape*, table 8-1), solved here by bisection:
//!   clamped–clamped and free–free `cos λ cosh λ = 1`, clamped–free `cos λ cosh λ = −1`,
//!   clamped–pinned and pinned–free `tan λ = tanh λ`, clamped–sliding and sliding–free
//!   `tan λ + tanh λ = 0`, pinned–pinned and sliding–sliding `sin λ = 0`, pinned–sliding
//!   `cos λ = 0`; `ω = λ² √(EI/(I1 L⁴))`, with 2 (free–free) or 1 (pinned–free,
//!   sliding–free, sliding–sliding) rigid-body modes reported as exact zeros. (Each
//!   equation is the determinant of the four end conditions on
//!   `W = a cos βx + b sin βx + c cosh βx + d sinh βx`; EB "sliding" holds `W′`, shear free.)
//! - Timoshenko beams whose modes are `W = A sin kx, φ = B cos kx` (pinned–pinned,
//!   `k = nπ/L`; pinned–sliding, `k = (n − ½)π/L`) or `W = A cos kx, φ = B sin kx`
//!   (sliding–sliding, `k = nπ/L`): substituted into `I1 W_tt = kGA (W″ + φ′)`,
//!   `I3 φ_tt = EI φ″ − kGA (W′ + φ)` they give the two-spectrum quadratic
//!   `I1 I3 ω⁴ − (I1 (EI k² + kGA) + I3 kGA k²) ω² + EI kGA k⁴ = 0`; pinned–pinned also
//!   has the thickness-shear mode `W = 0, φ = const`, `ω² = kGA/I3` (k = 0).
//! - Statics of a cantilever under a patch `[x1, x2]` driven by `V`: the patch's end
//!   moments `±J1 V` give a constant curvature `φ′ = J1 V/EI_patch` on the patch and none
//!   elsewhere, no shear force (so Timoshenko = Euler–Bernoulli, `W′ = −φ`):
//!   `φ(x) = J1 V (clamp(x, x1, x2) − x1)/EI`, `W(x) = −∫₀ˣ φ`; at the tip
//!   `φ(L) = J1 V (x2 − x1)/EI`, `W(L) = −J1 V (x2 − x1)(L − (x1 + x2)/2)/EI`, which for
//!   `[0, L]` is the full-coverage result of `statics_cantilever_closed_form.rs`.
//! - A stepped cantilever under a tip load `P` (unit-load method):
//!   `W(L) = P Σ_s ∫_s (L − x)²/EI_s dx + P Σ_s l_s/kGA_s` (shear term Timoshenko only).
//! - Pinned–free beams held by a grounded spring `k` at `x = L`: a simply supported beam on
//!   a pin and a spring; tip load `W(L) = P/k` (rigid rotation); mid-span load
//!   `W(L/2) = P/(4k) + P L³/(48 EI) (+ P L/(4 kGA))`.
//!
//! - Held beams under point loads (Roark): clamped–clamped and pinned–pinned mid-span,
//!   clamped–sliding (guided) end loads.
//!
//! The finite-element results are exact (to rounding) where the exact solution lies in the
//! element's space (the static cases, with nodes on the load points). The Euler–Bernoulli
//! frequencies converge at the cubic-Hermite rate `O(h⁴)`; the Timoshenko ones at `O(h²)`
//! (the Friedman–Kosmatka element's shear strain is constant per element, as in
//! `modal_timoshenko_cantilever_exact.rs`), checked by the rate and by a Richardson
//! extrapolation of the `h²` term, which lands on the exact value.
//!
//! Besides: segments of one laminate are the uniform beam (frequencies, statics, the
//! calibrated closed loop), several channels superpose, mechanisms are refused by statics,
//! case-file errors about segments name their key and line, overrides reach segments and
//! supports; the fingerprint tells layouts and supports apart; the patch rules are checked
//! when the case is read.

mod common;

use common::rel;
use smartbeam::analysis::modal::modal;
use smartbeam::analysis::statics::{solve_static, StaticLoad, StaticResult};
use smartbeam::case::PAPER_CASE_TEXT;
use smartbeam::error::{Error, Quantity};
use smartbeam::laminate::Section;
use smartbeam::support::Support;
use smartbeam::Case;
use std::f64::consts::PI;

const THEORIES: [&str; 2] = ["euler-bernoulli", "timoshenko"];

/// Exact to rounding.
const EXACT: f64 = 1e-12;

const PATCHED_BEAM: &str = include_str!("../cases/patched-beam.toml");

// ---------------------------------------------------------------------------------------
// Builders
// ---------------------------------------------------------------------------------------

/// The paper's case with `key=value` overrides.
fn paper(sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    smartbeam::paper_case()
        .with_set("test", &sets)
        .expect("valid overrides")
}

/// Every angular frequency of the case's model (the banded route), ascending.
fn omegas(case: &Case) -> Vec<f64> {
    modal(&case.model().unwrap(), 0)
        .unwrap()
        .angular_frequencies
}

/// Three stacks of the same width: `patched` (the paper's stack), `thin` (thinner PZT) and
/// `bare` (the aluminium host alone, no actuators).
const LAMINATES: &str = r#"
[laminates.patched]
width = 7.44e-3
[[laminates.patched.layers]]
material = "PVF2"
thickness = 0.11e-3
role = "sensor"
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
[[laminates.patched.layers]]
material = "PVF2"
thickness = 0.11e-3
role = "sensor"

[laminates.thin]
width = 7.44e-3
[[laminates.thin.layers]]
material = "PVF2"
thickness = 0.04e-3
role = "sensor"
[[laminates.thin.layers]]
material = "PZT"
thickness = 0.25e-3
role = "actuator"
[[laminates.thin.layers]]
material = "Al"
thickness = 2.5e-3
role = "host"
[[laminates.thin.layers]]
material = "PZT"
thickness = 0.25e-3
role = "actuator"
[[laminates.thin.layers]]
material = "PVF2"
thickness = 0.04e-3
role = "sensor"

[laminates.bare]
width = 7.44e-3
[[laminates.bare.layers]]
material = "Al"
thickness = 2.5e-3
role = "host"
"#;

/// Beam length of the segmented test beams (m): 10 times the paper's thickness.
const LENGTH: f64 = 0.0372;

/// One `[[beam.segments]]` entry: laminate, fraction of L, elements, patch name.
#[derive(Clone, Copy)]
struct Seg(&'static str, f64, usize, Option<&'static str>);

/// A beam of `LENGTH` made of `segments` with the given theory and supports.
fn segmented_text(theory: &str, left: &str, right: &str, segments: &[Seg]) -> String {
    let mut text = format!(
        "{LAMINATES}\n[beam]\ntheory = \"{theory}\"\nlength = {LENGTH:e}\nleft = \"{left}\"\n\
         right = \"{right}\"\n"
    );
    for Seg(laminate, fraction, elements, patch) in segments {
        text.push_str(&format!(
            "\n[[beam.segments]]\nlaminate = \"{laminate}\"\nfraction = {fraction:e}\n\
             elements = {elements}\n"
        ));
        if let Some(p) = patch {
            text.push_str(&format!("patch = \"{p}\"\n"));
        }
    }
    text
}

fn segmented(theory: &str, left: &str, right: &str, segments: &[Seg]) -> Case {
    let text = segmented_text(theory, left, right, segments);
    Case::from_toml(&text, "segments.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn statics(case: &Case, load: StaticLoad) -> StaticResult {
    solve_static(&case.model().unwrap(), load).unwrap()
}

// ---------------------------------------------------------------------------------------
// Independent references
// ---------------------------------------------------------------------------------------

/// The first `count` roots above 0.5 of `f`, located by a scan and refined by bisection.
fn roots(f: impl Fn(f64) -> f64, count: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let step = 1e-2;
    let mut a: f64 = 0.5;
    while out.len() < count {
        let b = a + step;
        if f(a).signum() != f(b).signum() {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid).signum() == f(lo).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            out.push(0.5 * (lo + hi));
        }
        a = b;
        assert!(a < 100.0, "no roots found");
    }
    out
}

/// A frequency equation `f(λ) = 0`.
type Equation = fn(f64) -> f64;

/// The Euler–Bernoulli frequency equations, scaled to stay O(1) (divided by `cosh λ`).
fn cos_cosh_is_one(x: f64) -> f64 {
    x.cos() - 1.0 / x.cosh()
}
fn cos_cosh_is_minus_one(x: f64) -> f64 {
    x.cos() + 1.0 / x.cosh()
}
fn tan_is_tanh(x: f64) -> f64 {
    x.sin() - x.cos() * x.tanh()
}
fn tan_plus_tanh(x: f64) -> f64 {
    x.sin() + x.cos() * x.tanh()
}
fn sine(x: f64) -> f64 {
    x.sin()
}
fn cosine(x: f64) -> f64 {
    x.cos()
}

/// `ω = λ² √(EI/(I1 L⁴))`.
fn eb_omega(s: &Section, length: f64, lambda: f64) -> f64 {
    lambda * lambda * (s.bending_stiffness / (s.mass_per_length * length.powi(4))).sqrt()
}

/// Both roots `ω² ` (lower, upper) of
/// `I1 I3 ω⁴ − (I1 (EI k² + kGA) + I3 kGA k²) ω² + EI kGA k⁴ = 0`.
fn timoshenko_pair(s: &Section, k: f64) -> (f64, f64) {
    let (i1, i3, ei, ga) = (
        s.mass_per_length,
        s.rotary_inertia,
        s.bending_stiffness,
        s.shear_stiffness,
    );
    let a = i1 * i3;
    let b = i1 * (ei * k * k + ga) + i3 * ga * k * k;
    let c = ei * ga * k.powi(4);
    let root = (b * b - 4.0 * a * c).sqrt();
    // The lower root in the cancellation-free form.
    (2.0 * c / (b + root), (b + root) / (2.0 * a))
}

/// The lowest `count` Timoshenko angular frequencies of the sine/cosine families with
/// wavenumbers `k_n = (n − shift) π / L`, `n = 1, 2, …`, both branches, plus `extra`
/// (ω², e.g. the thickness-shear mode), ascending.
fn timoshenko_spectrum(
    s: &Section,
    length: f64,
    shift: f64,
    extra: &[f64],
    count: usize,
) -> Vec<f64> {
    let mut squares: Vec<f64> = extra.to_vec();
    for n in 1..=(2 * count + 4) {
        let k = (n as f64 - shift) * PI / length;
        let (lo, hi) = timoshenko_pair(s, k);
        squares.push(lo);
        squares.push(hi);
    }
    squares.sort_by(f64::total_cmp);
    squares[..count].iter().map(|w2| w2.sqrt()).collect()
}

/// Patch end moments on a cantilever: `(φ(x), W(x))` for a patch `[x1, x2]` of curvature
/// `kappa = J1 V / EI_patch`.
fn patch_shape(kappa: f64, x1: f64, x2: f64, x: f64) -> (f64, f64) {
    let phi = kappa * (x.clamp(x1, x2) - x1);
    let integral = if x <= x1 {
        0.0
    } else if x <= x2 {
        0.5 * (x - x1).powi(2)
    } else {
        0.5 * (x2 - x1).powi(2) + (x2 - x1) * (x - x2)
    };
    (phi, -kappa * integral)
}

// ---------------------------------------------------------------------------------------
// 1. Simply supported Euler–Bernoulli
// ---------------------------------------------------------------------------------------

#[test]
fn pinned_pinned_euler_bernoulli_frequencies_converge_at_the_fourth_order_rate() {
    let meshes = [20usize, 40, 80];
    let mut errors = vec![Vec::new(); 4];
    for &n in &meshes {
        let case = paper(&[
            "beam.theory=euler-bernoulli",
            "beam.left=pinned",
            "beam.right=pinned",
            "tip_mass=none",
            &format!("beam.elements={n}"),
        ]);
        let model = case.model().unwrap();
        assert_eq!(model.rigid_body_modes(), 0);
        let omega = modal(&model, 0).unwrap().angular_frequencies;
        let s = &case.section;
        for (k, e) in errors.iter_mut().enumerate() {
            let exact = eb_omega(s, case.beam.length, (k + 1) as f64 * PI);
            // f_n = (nπ/L)² √(EI/I1) / 2π, written out once more in Hz
            let f_exact = ((k + 1) as f64 * PI / case.beam.length).powi(2)
                * (s.bending_stiffness / s.mass_per_length).sqrt()
                / (2.0 * PI);
            assert!(rel(exact / (2.0 * PI), f_exact) < 1e-14);
            assert!(
                omega[k] >= exact * (1.0 - 1e-12),
                "consistent mass: upper bounds (mode {})",
                k + 1
            );
            e.push(rel(omega[k], exact));
        }
    }
    for (k, e) in errors.iter().enumerate() {
        let rate = (e[1] / e[2]).log2();
        eprintln!(
            "pinned–pinned EB mode {}: rel. errors n=20,40,80: {:.3e} {:.3e} {:.3e}; \
             rate 40→80 = {rate:.3}",
            k + 1,
            e[0],
            e[1],
            e[2]
        );
        assert!((rate - 4.0).abs() < 0.3, "mode {} rate {rate}", k + 1);
        assert!(e[2] < 1e-6, "mode {}: {e:?}", k + 1);
    }
}

// ---------------------------------------------------------------------------------------
// 2. Timoshenko: the two-spectrum quadratic
// ---------------------------------------------------------------------------------------

#[test]
fn the_timoshenko_quadratic_is_the_determinant_of_the_sine_mode_equations() {
    // The derivation in the header, checked numerically: at both roots the 2×2 system
    // (kGA k² − I1 ω²) A + kGA k B = 0, kGA k A + (EI k² + kGA − I3 ω²) B = 0 is singular.
    let s = &paper(&[]).section;
    for k in [10.0, 100.0, 1000.0] {
        let (lo, hi) = timoshenko_pair(s, k);
        for w2 in [lo, hi] {
            let (ga, ei) = (s.shear_stiffness, s.bending_stiffness);
            let a11 = ga * k * k - s.mass_per_length * w2;
            let a12 = ga * k;
            let a22 = ei * k * k + ga - s.rotary_inertia * w2;
            let det = a11 * a22 - a12 * a12;
            let scale = (a11 * a22).abs() + a12 * a12;
            assert!(
                det.abs() < 1e-9 * scale,
                "k = {k}: det {det:e} of {scale:e}"
            );
        }
    }
}

#[test]
fn stocky_timoshenko_beams_converge_to_the_two_spectrum_frequencies() {
    // L/h = 5: shear matters (the EB frequency of mode 1 is several per cent higher).
    let count = 6;
    let meshes = [10usize, 20, 40, 80];
    // (left, right, wavenumber shift, thickness-shear mode, rigid-body modes)
    let families: [(&str, &str, f64, bool, usize); 3] = [
        ("pinned", "pinned", 0.0, true, 0),
        ("pinned", "sliding", 0.5, false, 0),
        ("sliding", "sliding", 0.0, false, 1),
    ];
    for (left, right, shift, shear_mode, rigid) in families {
        let mut errors: Vec<Vec<f64>> = vec![Vec::new(); count];
        let mut exact = Vec::new();
        for &n in &meshes {
            let case = paper(&[
                "beam.theory=timoshenko",
                "beam.aspect_ratio=5",
                &format!("beam.left={left}"),
                &format!("beam.right={right}"),
                "tip_mass=none",
                &format!("beam.elements={n}"),
            ]);
            let s = &case.section;
            let extra: Vec<f64> = if shear_mode {
                vec![s.shear_stiffness / s.rotary_inertia]
            } else {
                vec![]
            };
            exact = timoshenko_spectrum(s, case.beam.length, shift, &extra, count);
            let omega = omegas(&case);
            for z in &omega[..rigid] {
                assert_eq!(*z, 0.0, "{left}–{right}: rigid-body mode reported as 0");
            }
            for (k, e) in errors.iter_mut().enumerate() {
                // signed: the consistent mass gives upper bounds
                let error = omega[rigid + k] / exact[k] - 1.0;
                assert!(error > -1e-12, "{left}–{right} mode {}: {error:e}", k + 1);
                e.push(error);
            }
            if n == 10 {
                // Not the Euler–Bernoulli value: the shear and rotary inertia show.
                let eb = eb_omega(s, case.beam.length, (1.0 - shift) * PI);
                assert!(eb > 1.01 * exact[0], "{left}–{right}: {eb} vs {}", exact[0]);
            }
        }
        for (k, e) in errors.iter().enumerate() {
            let rate = (e[2] / e[3]).log2();
            // Richardson extrapolation of the O(h²) term from n = 40, 80: what is left is
            // the distance to the exact value beyond the leading error term.
            let fe = |i: usize| exact[k] * (1.0 + e[i]);
            let extrapolated = (4.0 * fe(3) - fe(2)) / 3.0;
            let e_richardson = rel(extrapolated, exact[k]);
            eprintln!(
                "Timoshenko {left}–{right} L/h=5 mode {} (ω = {:.6e}): rel. errors \
                 n=10,20,40,80: {:.3e} {:.3e} {:.3e} {:.3e}; rate 40→80 = {rate:.3}; \
                 Richardson 40/80: {e_richardson:.2e}",
                k + 1,
                exact[k],
                e[0],
                e[1],
                e[2],
                e[3]
            );
            for pair in e.windows(2) {
                assert!(pair[1] < pair[0], "{left}–{right} mode {}: {e:?}", k + 1);
            }
            assert!(
                (rate - 2.0).abs() < 0.1,
                "{left}–{right} mode {} rate {rate}",
                k + 1
            );
            assert!(e[3] < 2e-3, "{left}–{right} mode {}: {e:?}", k + 1);
            assert!(
                e_richardson < 5e-6,
                "{left}–{right} mode {}: {e_richardson}",
                k + 1
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// 3. All 16 pairs of end supports, Euler–Bernoulli
// ---------------------------------------------------------------------------------------

#[test]
fn the_literature_roots_are_those_of_the_frequency_equations() {
    // Blevins, table 8-1 (6–7 digits), against the bisection roots used below.
    let checks: [(Equation, [f64; 3]); 4] = [
        (cos_cosh_is_one, [4.730041, 7.853205, 10.995608]),
        (cos_cosh_is_minus_one, [1.875104, 4.694091, 7.854757]),
        (tan_is_tanh, [3.926602, 7.068583, 10.210176]),
        (tan_plus_tanh, [2.365020, 5.497804, 8.639380]),
    ];
    for (f, table) in checks {
        let found = roots(f, 3);
        for (a, b) in found.iter().zip(table) {
            assert!((a - b).abs() < 2e-6, "{a} vs {b}");
        }
    }
}

#[test]
fn every_pair_of_end_supports_gives_the_classical_euler_bernoulli_frequencies() {
    let table: [(&str, &str, usize, Equation); 16] = [
        ("clamped", "clamped", 0, cos_cosh_is_one),
        ("free", "free", 2, cos_cosh_is_one),
        ("clamped", "free", 0, cos_cosh_is_minus_one),
        ("free", "clamped", 0, cos_cosh_is_minus_one),
        ("clamped", "pinned", 0, tan_is_tanh),
        ("pinned", "clamped", 0, tan_is_tanh),
        ("pinned", "free", 1, tan_is_tanh),
        ("free", "pinned", 1, tan_is_tanh),
        ("clamped", "sliding", 0, tan_plus_tanh),
        ("sliding", "clamped", 0, tan_plus_tanh),
        ("sliding", "free", 1, tan_plus_tanh),
        ("free", "sliding", 1, tan_plus_tanh),
        ("pinned", "pinned", 0, sine),
        ("sliding", "sliding", 1, sine),
        ("pinned", "sliding", 0, cosine),
        ("sliding", "pinned", 0, cosine),
    ];
    let mut worst: f64 = 0.0;
    for (left, right, zeros, equation) in table {
        let case = paper(&[
            "beam.theory=euler-bernoulli",
            &format!("beam.left={left}"),
            &format!("beam.right={right}"),
            "tip_mass=none",
            "beam.elements=80",
        ]);
        let model = case.model().unwrap();
        assert_eq!(model.rigid_body_modes(), zeros, "{left}–{right}");
        let omega = modal(&model, 0).unwrap().angular_frequencies;
        for (k, w) in omega[..zeros].iter().enumerate() {
            assert_eq!(
                *w,
                0.0,
                "{left}–{right}: rigid mode {} is reported as 0",
                k + 1
            );
        }
        let lambdas = roots(equation, 3);
        let mut errors = Vec::new();
        for (k, lambda) in lambdas.iter().enumerate() {
            let exact = eb_omega(&case.section, case.beam.length, *lambda);
            let fe = omega[zeros + k];
            // Consistent mass: upper bounds, up to the rounding of the assembled K, which
            // moves the lowest ω² by about ε (n/λ)⁴ ≈ 1e-10 relative at n = 80.
            assert!(
                fe >= exact * (1.0 - 1e-9),
                "{left}–{right}: upper bound {:e}",
                fe / exact - 1.0
            );
            errors.push(rel(fe, exact));
        }
        eprintln!(
            "EB {left}–{right} (n = 80): {zeros} zero(s), then λ = {:.6} {:.6} {:.6}, rel. \
             errors {:.2e} {:.2e} {:.2e}",
            lambdas[0], lambdas[1], lambdas[2], errors[0], errors[1], errors[2]
        );
        for e in &errors {
            assert!(*e < 1e-6, "{left}–{right}: {errors:?}");
            worst = worst.max(*e);
        }
    }
    eprintln!("EB supports: worst rel. error of the 3 lowest elastic modes {worst:.2e}");
}

#[test]
fn a_mirrored_beam_has_the_same_frequencies() {
    // left ↔ right of a segmented beam: the same structure seen from the other end.
    for theory in THEORIES {
        for (left, right) in [
            ("clamped", "free"),
            ("pinned", "sliding"),
            ("clamped", "pinned"),
        ] {
            let forward = [
                Seg("bare", 0.2, 3, None),
                Seg("patched", 0.5, 6, None),
                Seg("thin", 0.3, 4, None),
            ];
            let mut backward = forward;
            backward.reverse();
            let a = omegas(&segmented(theory, left, right, &forward));
            let b = omegas(&segmented(theory, right, left, &backward));
            for (x, y) in a.iter().zip(&b).take(12) {
                assert!(rel(*x, *y) < 1e-10, "{theory} {left}–{right}: {x} vs {y}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// 4. Mechanisms and springs
// ---------------------------------------------------------------------------------------

#[test]
fn statics_refuses_every_load_on_a_mechanism() {
    let mechanisms = [
        ("free", "free", 2),
        ("pinned", "free", 1),
        ("free", "pinned", 1),
        ("sliding", "free", 1),
        ("free", "sliding", 1),
        ("sliding", "sliding", 1),
    ];
    for theory in THEORIES {
        for (left, right, rigid) in mechanisms {
            let case = paper(&[
                &format!("beam.theory={theory}"),
                &format!("beam.left={left}"),
                &format!("beam.right={right}"),
            ]);
            let model = case.model().unwrap();
            assert_eq!(model.rigid_body_modes(), rigid, "{left}–{right}");
            let loads = [
                StaticLoad::TipLoad(1.0),
                StaticLoad::Voltage(100.0),
                StaticLoad::ChannelVoltages(vec![100.0]),
                StaticLoad::PointLoad {
                    x: 0.5 * model.length,
                    force: 1.0,
                },
            ];
            for load in loads {
                match solve_static(&model, load.clone()) {
                    Err(Error::Invalid { quantity, rule }) => {
                        assert_eq!(
                            quantity,
                            Quantity::Supports,
                            "{left}–{right} {load:?}: {rule}"
                        );
                        assert!(rule.contains("mechanism"), "{rule}");
                    }
                    other => panic!("{theory} {left}–{right} {load:?}: {other:?}"),
                }
                match case.statics(load.clone()) {
                    Err(Error::Case(e)) => {
                        assert_eq!(e.key.as_deref(), Some("beam"), "{e:?}");
                        assert!(e.rule.contains("rigid-body motion"), "{}", e.rule);
                    }
                    other => panic!("{theory} {left}–{right} {load:?}: {other:?}"),
                }
            }
        }
    }
    // Not mechanisms: every other pair holds the beam.
    for (left, right) in [
        ("pinned", "pinned"),
        ("pinned", "sliding"),
        ("sliding", "clamped"),
    ] {
        let case = paper(&[&format!("beam.left={left}"), &format!("beam.right={right}")]);
        assert!(case
            .statics(StaticLoad::PointLoad {
                x: 0.01,
                force: 1.0
            })
            .is_ok());
    }
}

#[test]
fn a_grounded_tip_spring_holds_a_pinned_free_beam() {
    for theory in THEORIES {
        let base = paper(&[
            &format!("beam.theory={theory}"),
            "tip_mass=none",
            "beam.left=pinned",
            "beam.right=free",
        ]);
        let s = base.section.clone();
        let l = base.beam.length;
        let k = 0.8 * 48.0 * s.bending_stiffness / l.powi(3);
        let text = format!(
            "{}\n[[springs]]\nposition = 1.0\ntranslational = {k:e}\n",
            PAPER_CASE_TEXT
        );
        let sets: Vec<String> = [
            format!("beam.theory={theory}"),
            "tip_mass=none".into(),
            "beam.left=pinned".into(),
            "beam.right=free".into(),
        ]
        .to_vec();
        let case = Case::from_toml(&text, "spring.toml")
            .unwrap()
            .with_set("test", &sets)
            .unwrap();
        let model = case.model().unwrap();
        assert_eq!(model.rigid_body_modes(), 0);
        let p = 2.0;
        // Tip load: straight into the spring, the beam rotates rigidly about the pin.
        let r = solve_static(&model, StaticLoad::TipLoad(p)).unwrap();
        let e_tip = rel(r.tip_deflection, p / k);
        let e_rot = rel(r.tip_rotation, -p / (k * l));
        // Mid-span load: a simply supported beam on a pin and a spring.
        let r = solve_static(
            &model,
            StaticLoad::PointLoad {
                x: 0.5 * l,
                force: p,
            },
        )
        .unwrap();
        let mid = r.shape[r.shape.len() / 2];
        assert!((mid.x - 0.5 * l).abs() < 1e-15 * l);
        let mut exact = p / (4.0 * k) + p * l.powi(3) / (48.0 * s.bending_stiffness);
        if theory == "timoshenko" {
            exact += p * l / (4.0 * s.shear_stiffness);
        }
        let e_mid = rel(mid.deflection, exact);
        let e_spring = rel(r.tip_deflection, p / (2.0 * k));
        eprintln!(
            "{theory} pinned–free + tip spring: rel. errors W(L) {e_tip:.1e}, φ(L) \
             {e_rot:.1e}; mid-span load W(L/2) {e_mid:.1e}, W(L) {e_spring:.1e}"
        );
        for e in [e_tip, e_rot, e_mid, e_spring] {
            assert!(e < 1e-11, "{theory}: {e}");
        }
        // The mechanism without the spring is refused; the sprung beam has no zero mode.
        assert!(solve_static(&base.model().unwrap(), StaticLoad::TipLoad(p)).is_err());
        assert!(omegas(&case)[0] > 0.0);
    }
}

#[test]
fn a_grounded_tip_spring_holds_a_sliding_free_beam() {
    // Sliding at x = 0 holds φ: the tip load goes into the spring, the beam translates.
    let s = paper(&[]).section;
    let k = 3.0 * s.bending_stiffness / LENGTH.powi(3);
    let text = format!("{PAPER_CASE_TEXT}\n[[springs]]\nposition = 1.0\ntranslational = {k:e}\n");
    let mut worst: f64 = 0.0;
    for theory in THEORIES {
        let sets: Vec<String> = vec![
            format!("beam.theory={theory}"),
            "tip_mass=none".into(),
            "beam.left=sliding".into(),
        ];
        let case = Case::from_toml(&text, "spring.toml")
            .unwrap()
            .with_set("test", &sets)
            .unwrap();
        assert!(rel(case.beam.length, LENGTH) < 1e-14);
        let r = statics(&case, StaticLoad::TipLoad(1.5));
        let w = 1.5 / k;
        for point in &r.shape {
            worst = worst.max(rel(point.deflection, w));
            worst = worst.max(point.rotation.abs() * LENGTH / w);
        }
        assert!(worst < 1e-11, "{theory}: {worst:e}");
    }
    eprintln!(
        "sliding–free + tip spring, tip load: rigid translation P/k, max rel. error {worst:.1e}"
    );
}

// ---------------------------------------------------------------------------------------
// 5. Patch moments and stepped beams
// ---------------------------------------------------------------------------------------

/// The patch closed form checked on a cantilever `case` whose only channel is the patch
/// `[x1, x2]` of `section`: tip and every node. Returns the largest relative error.
fn check_patch(case: &Case, section: &Section, x1: f64, x2: f64, voltage: f64) -> f64 {
    let model = case.model().unwrap();
    assert_eq!(model.channels.len(), 1);
    let l = model.length;
    let channel = &model.channels[0];
    assert!((channel.start - x1).abs() < 1e-14 * l && (channel.end - x2).abs() < 1e-14 * l);
    let r = solve_static(&model, StaticLoad::Voltage(voltage)).unwrap();
    let j1v = section.actuation_coefficient * voltage;
    let kappa = j1v / section.bending_stiffness;
    let tip_rotation = j1v * (x2 - x1) / section.bending_stiffness;
    let tip_deflection = -j1v * (x2 - x1) * (l - 0.5 * (x1 + x2)) / section.bending_stiffness;
    let mut worst = rel(r.tip_rotation, tip_rotation).max(rel(r.tip_deflection, tip_deflection));
    // No shear force: W′ = −φ for both theories.
    worst = worst.max(rel(r.tip_slope, -tip_rotation));
    worst = worst.max(rel(r.channels[0].rotation_difference, tip_rotation));
    for point in &r.shape {
        let (phi, w) = patch_shape(kappa, x1, x2, point.x);
        worst = worst.max((point.rotation - phi).abs() / tip_rotation.abs());
        worst = worst.max((point.deflection - w).abs() / tip_deflection.abs());
    }
    worst
}

#[test]
fn a_full_length_patch_is_the_known_full_coverage_case() {
    // The sign convention, anchored on the uniform paper beam: φ(L) = J1 V L/EI,
    // W(L) = −J1 V L²/(2 EI) (statics_cantilever_closed_form.rs).
    for theory in THEORIES {
        let case = paper(&[&format!("beam.theory={theory}"), "tip_mass=none"]);
        let s = case.section.clone();
        let worst = check_patch(&case, &s, 0.0, case.beam.length, 250.0);
        eprintln!("{theory} uniform paper beam, patch [0, L]: max rel. error {worst:.1e}");
        assert!(worst < EXACT, "{theory}: {worst}");
    }
}

#[test]
fn a_patch_applies_its_moment_between_its_ends_only() {
    let l = LENGTH;
    let layouts: [(&str, Vec<Seg>, f64, f64); 4] = [
        (
            "middle",
            vec![
                Seg("bare", 0.2, 1, None),
                Seg("patched", 0.5, 1, None),
                Seg("bare", 0.3, 1, None),
            ],
            0.2,
            0.7,
        ),
        (
            "root",
            vec![Seg("patched", 0.4, 1, None), Seg("bare", 0.6, 1, None)],
            0.0,
            0.4,
        ),
        (
            "tip",
            vec![Seg("bare", 0.6, 1, None), Seg("patched", 0.4, 1, None)],
            0.6,
            1.0,
        ),
        (
            "middle, finer mesh",
            vec![
                Seg("bare", 0.15, 3, None),
                Seg("patched", 0.35, 4, Some("p")),
                Seg("patched", 0.25, 2, Some("p")),
                Seg("bare", 0.25, 5, None),
            ],
            0.15,
            0.75,
        ),
    ];
    for theory in THEORIES {
        for (name, segments, f1, f2) in &layouts {
            let case = segmented(theory, "clamped", "free", segments);
            let patched = case
                .layout
                .segments
                .iter()
                .find(|s| s.laminate == "patched")
                .unwrap()
                .section
                .clone();
            // the patched stack is the paper's
            assert!(
                rel(
                    patched.bending_stiffness,
                    paper(&[]).section.bending_stiffness
                ) < 1e-14
            );
            let worst = check_patch(&case, &patched, f1 * l, f2 * l, -180.0);
            eprintln!("{theory} patch at the {name} [{f1}, {f2}] L: max rel. error {worst:.1e}");
            // One element per segment: to rounding; 14 elements: the rounding of a larger
            // system.
            let tolerance = if name.contains("finer") { 1e-11 } else { EXACT };
            assert!(worst < tolerance, "{theory} {name}: {worst}");
        }
    }
}

#[test]
fn a_stepped_cantilever_under_a_tip_load() {
    // One element per segment is exact for both theories (nodal loads, piecewise-uniform
    // section); the bending term of each segment ∫ (L − x)² dx/EI_s.
    let segments = [
        Seg("patched", 0.3, 1, None),
        Seg("bare", 0.25, 1, None),
        Seg("thin", 0.45, 1, None),
    ];
    for theory in THEORIES {
        let case = segmented(theory, "clamped", "free", &segments);
        let l = case.beam.length;
        let p = 1.7;
        let mut exact = 0.0;
        let mut start = 0.0;
        for (seg, s) in segments.iter().zip(&case.layout.segments) {
            let end = start + seg.1 * l;
            let bending = ((l - start).powi(3) - (l - end).powi(3)) / 3.0;
            exact += p * bending / s.section.bending_stiffness;
            if theory == "timoshenko" {
                exact += p * (end - start) / s.section.shear_stiffness;
            }
            start = end;
        }
        let r = statics(&case, StaticLoad::TipLoad(p));
        let e = rel(r.tip_deflection, exact);
        eprintln!("{theory} stepped cantilever, tip load: rel. error {e:.1e}");
        assert!(e < EXACT, "{theory}: {} vs {exact}", r.tip_deflection);
        // and the three sections really differ
        let ei: Vec<f64> = case
            .layout
            .segments
            .iter()
            .map(|s| s.section.bending_stiffness)
            .collect();
        assert!(ei[0] > 1.5 * ei[1] && ei[2] > 1.1 * ei[1], "{ei:?}");
    }
}

// ---------------------------------------------------------------------------------------
// 6. Segments of one laminate are the uniform beam
// ---------------------------------------------------------------------------------------

/// The paper's case cut into segments of 0.2, 0.5, 0.3 L with 2, 5, 3 elements (the same
/// element length as the paper's 10), all of the paper's laminate; `named`: the laminate
/// as `[laminates.paper]`, else the segments use `[laminate]`; `patch`: one patch name on
/// all three (one channel over the whole beam), else each segment is its own channel.
fn paper_in_segments(named: bool, patch: bool) -> String {
    let mut text = String::new();
    let mut removed = 0;
    for line in PAPER_CASE_TEXT.lines() {
        if line.trim_start().starts_with("elements = ") {
            removed += 1;
            continue;
        }
        text.push_str(line);
        text.push('\n');
    }
    assert_eq!(removed, 1, "the paper case gives beam.elements once");
    if named {
        assert!(text.contains("[laminate]\n") && text.contains("[[laminate.layers]]"));
        text = text
            .replace("[laminate]\n", "[laminates.paper]\n")
            .replace("[[laminate.layers]]", "[[laminates.paper.layers]]");
    }
    for (fraction, elements) in [(0.2, 2), (0.5, 5), (0.3, 3)] {
        text.push_str(&format!(
            "\n[[beam.segments]]\nfraction = {fraction}\nelements = {elements}\n"
        ));
        if named {
            text.push_str("laminate = \"paper\"\n");
        }
        if patch {
            text.push_str("patch = \"all\"\n");
        }
    }
    text
}

#[test]
fn segments_of_one_laminate_are_the_uniform_beam() {
    for theory in THEORIES {
        let set = vec![format!("beam.theory={theory}")];
        let uniform = smartbeam::paper_case().with_set("test", &set).unwrap();
        let reference = omegas(&uniform);
        let tip = uniform.statics(StaticLoad::TipLoad(1.0)).unwrap();
        let volt = uniform.statics(StaticLoad::Voltage(100.0)).unwrap();
        let run = uniform.simulate().unwrap();
        assert_eq!(run.status, "settled");
        for named in [false, true] {
            let text = paper_in_segments(named, true);
            let case = Case::from_toml(&text, "segments.toml")
                .unwrap()
                .with_set("test", &set)
                .unwrap();
            assert_eq!(case.layout.segments.len(), 3);
            assert_eq!(case.beam.elements, 10);
            let model = case.model().unwrap();
            assert_eq!(model.channels.len(), 1);
            let omega = omegas(&case);
            assert_eq!(omega.len(), reference.len());
            let errs: Vec<f64> = omega
                .iter()
                .zip(&reference)
                .map(|(a, b)| rel(*a, *b))
                .collect();
            let e_freq = errs.iter().copied().fold(0.0, f64::max);
            let t = case.statics(StaticLoad::TipLoad(1.0)).unwrap();
            let v = case.statics(StaticLoad::Voltage(100.0)).unwrap();
            let e_static = [
                rel(t.tip_deflection, tip.tip_deflection),
                rel(t.tip_rotation, tip.tip_rotation),
                rel(v.tip_deflection, volt.tip_deflection),
                rel(v.tip_rotation, volt.tip_rotation),
                rel(v.sensor_voltages[0], volt.sensor_voltages[0]),
            ]
            .into_iter()
            .fold(0.0, f64::max);
            let sim = case.simulate().unwrap();
            assert_eq!(sim.status, "settled");
            let e_sim = [
                rel(sim.gain, run.gain),
                rel(sim.peak_voltage, run.peak_voltage),
                rel(sim.settling_time.unwrap(), run.settling_time.unwrap()),
            ];
            eprintln!(
                "{theory} 3 segments (named laminate: {named}) vs uniform: frequencies \
                 {e_freq:.1e}, statics {e_static:.1e}, gain {:.1e}, peak voltage {:.1e}, \
                 settling time {:.1e} (G = {:.6e}, peak {:.6} V, settling {:.6e} s)",
                e_sim[0],
                e_sim[1],
                e_sim[2],
                sim.gain,
                sim.peak_voltage,
                sim.settling_time.unwrap()
            );
            assert!(e_freq < EXACT, "{theory}: frequencies {e_freq}");
            assert!(e_static < EXACT, "{theory}: statics {e_static}");
            for e in e_sim {
                assert!(e < EXACT, "{theory}: simulate {e_sim:?}");
            }
        }
    }
}

#[test]
fn three_channels_of_one_laminate_under_one_voltage_are_the_uniform_beam() {
    // Without a patch name each segment is a channel; the same voltage on all three: the
    // inner end moments cancel, the uniform beam's end moment remains.
    let uniform = paper(&[]);
    let text = paper_in_segments(false, false);
    let case = Case::from_toml(&text, "segments.toml").unwrap();
    let model = case.model().unwrap();
    let names: Vec<&str> = model.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["segments[0]", "segments[1]", "segments[2]"]);
    let a = uniform.statics(StaticLoad::Voltage(100.0)).unwrap();
    let b = case.statics(StaticLoad::Voltage(100.0)).unwrap();
    assert!(rel(b.tip_rotation, a.tip_rotation) < EXACT);
    assert!(rel(b.tip_deflection, a.tip_deflection) < EXACT);
    let sum: f64 = b.channels.iter().map(|c| c.rotation_difference).sum();
    assert!(rel(sum, a.tip_rotation) < EXACT);
    for (x, y) in omegas(&case).iter().zip(omegas(&uniform)) {
        assert!(rel(*x, y) < EXACT);
    }
    // Three channels, each feeding back its own rotation difference: a different loop
    // from the uniform beam's (the loop of several channels is checked in
    // control_several_channels.rs); it runs, settles and names the channel of the peak.
    let run = case.simulate_into(None).unwrap();
    assert_eq!(run.status, "settled");
    assert!(run
        .peak_voltage_channel
        .is_some_and(|c| (1..=3).contains(&c)));
}

// ---------------------------------------------------------------------------------------
// 7. Case-file errors
// ---------------------------------------------------------------------------------------

/// The patched-beam case with its `[[beam.segments]]` replaced by `segments` (TOML).
fn patched_with_segments(segments: &str) -> String {
    let start = PATCHED_BEAM.find("[[beam.segments]]").unwrap();
    let end = PATCHED_BEAM.find("[control]").unwrap();
    format!(
        "{}{segments}\n{}",
        &PATCHED_BEAM[..start],
        &PATCHED_BEAM[end..]
    )
}

/// `text.replace(from, to)`, checking `from` occurs exactly once.
fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` once");
    text.replace(from, to)
}

/// The error of a case, from reading it or else from assembling its model: `(error,
/// at_model)`.
fn case_error(text: &str) -> (Error, bool) {
    match Case::from_toml(text, "bad.toml") {
        Err(e) => (e, false),
        Ok(case) => (case.model().expect_err("an invalid case"), true),
    }
}

#[test]
fn segment_errors_name_their_key_and_line() {
    let seg =
        |lam: &str, extra: &str| format!("[[beam.segments]]\nlaminate = \"{lam}\"\n{extra}\n");
    let cases: Vec<(&str, String, &str, &str)> = vec![
        (
            "fractions not adding up to 1",
            replace_once(PATCHED_BEAM, "elements = 6", "fraction = 0.2\nelements = 6"),
            "beam.segments",
            "add up to 1",
        ),
        (
            "two segments without fraction",
            replace_once(PATCHED_BEAM, "fraction = 0.5\n", ""),
            "beam.segments[2].fraction",
            "only one segment may take the rest",
        ),
        (
            "unknown laminate",
            replace_once(
                PATCHED_BEAM,
                "laminate = \"patched\"",
                "laminate = \"patchd\"",
            ),
            "beam.segments[1].laminate",
            "no laminate `patchd`",
        ),
        (
            "beam.elements with segments",
            replace_once(
                PATCHED_BEAM,
                "right = \"free\"",
                "right = \"free\"\nelements = 20",
            ),
            "beam.elements",
            "in each segment",
        ),
        (
            "a patch name on segments that are not contiguous",
            patched_with_segments(&format!(
                "{}{}{}",
                seg("patched", "fraction = 0.2\nelements = 2\npatch = \"p\""),
                seg("bare", "fraction = 0.3\nelements = 2"),
                seg("patched", "elements = 2\npatch = \"p\""),
            )),
            "beam.segments[2].patch",
            "not contiguous",
        ),
        (
            "a patch on a laminate without actuators",
            patched_with_segments(&format!(
                "{}{}",
                seg("bare", "fraction = 0.4\nelements = 2\npatch = \"p\""),
                seg("patched", "elements = 2"),
            )),
            "beam.segments[0].patch",
            "no actuator pair",
        ),
        (
            "a patch over two laminates",
            segmented_text(
                "timoshenko",
                "clamped",
                "free",
                &[
                    Seg("bare", 0.2, 1, None),
                    Seg("patched", 0.3, 1, Some("p")),
                    Seg("thin", 0.5, 1, Some("p")),
                ],
            ),
            "beam.segments[2].patch",
            "spans laminates `patched` and `thin`",
        ),
        (
            "a fraction above 1",
            replace_once(PATCHED_BEAM, "fraction = 0.5\n", "fraction = 1.5\n"),
            "beam.segments[1].fraction",
            "0 < fraction ≤ 1",
        ),
        (
            "fraction and length",
            replace_once(
                PATCHED_BEAM,
                "fraction = 0.5\n",
                "fraction = 0.5\nlength = 0.01\n",
            ),
            "beam.segments[1].fraction",
            "not both",
        ),
        (
            "a rest segment with nothing left",
            replace_once(PATCHED_BEAM, "fraction = 0.5\n", "fraction = 0.8\n"),
            "beam.segments[2]",
            "takes the rest of L",
        ),
        (
            "no elements",
            replace_once(PATCHED_BEAM, "elements = 10", "elements = 0"),
            "beam.segments[1].elements",
            "at least 1",
        ),
        (
            "a segment without a laminate and no [laminate]",
            replace_once(PATCHED_BEAM, "laminate = \"patched\"\n", ""),
            "beam.segments[1].laminate",
            "no [laminate] table",
        ),
        (
            "an unknown support",
            replace_once(PATCHED_BEAM, "left = \"clamped\"", "left = \"hinged\""),
            "beam.left",
            "",
        ),
        (
            "nothing to control",
            replace_once(
                PATCHED_BEAM,
                "laminate = \"patched\"",
                "laminate = \"bare\"",
            ),
            "control.law",
            "nothing to control",
        ),
    ];
    for (what, text, key, rule) in cases {
        let (error, at_model) = case_error(&text);
        let message = error.to_string();
        eprintln!(
            "{what}{}: {message}",
            if at_model { " (at model())" } else { "" }
        );
        assert!(error.is_input_error(), "{what}: {message}");
        assert!(
            message.contains(key),
            "{what}: `{message}` should name {key}"
        );
        assert!(
            message.contains(rule),
            "{what}: `{message}` should say `{rule}`"
        );
        assert!(message.contains("bad.toml"), "{what}: {message}");
        match &error {
            Error::Case(e) => {
                assert_eq!(e.key.as_deref(), Some(key), "{what}");
                // located on a line of the file, inside the [beam] part or after it
                let (line, _) = e.location.unwrap_or_else(|| panic!("{what}: no location"));
                let beam_line = text[..text.find("[beam]").unwrap()].matches('\n').count() + 1;
                if key.starts_with("beam") {
                    assert!(
                        line >= beam_line,
                        "{what}: line {line} before [beam] ({beam_line})"
                    );
                }
            }
            other => panic!("{what}: not a located case error: {other:?}"),
        }
    }
}

#[test]
fn a_segment_error_points_at_the_offending_segment() {
    // The unknown laminate of segment 1: the error is on the line of its `laminate`.
    let text = replace_once(
        PATCHED_BEAM,
        "laminate = \"patched\"",
        "laminate = \"patchd\"",
    );
    let (error, _) = case_error(&text);
    let Error::Case(e) = error else {
        panic!("a case error")
    };
    let line = text[..text.find("\"patchd\"").unwrap()]
        .matches('\n')
        .count()
        + 1;
    assert_eq!(e.location.map(|l| l.0), Some(line), "{e:?}");
    // Non-contiguous patch: the error is on the third segment's `patch`.
    let text = patched_with_segments(
        "[[beam.segments]]\nlaminate = \"patched\"\nfraction = 0.2\nelements = 2\npatch = \"p\"\n\
         [[beam.segments]]\nlaminate = \"bare\"\nfraction = 0.3\nelements = 2\n\
         [[beam.segments]]\nlaminate = \"patched\"\nelements = 2\npatch = \"q\"\n\
         [[beam.segments]]\nlaminate = \"patched\"\nfraction = 0.1\nelements = 2\npatch = \"p\"\n",
    );
    let (error, _) = case_error(&text);
    let Error::Case(e) = error else {
        panic!("a case error")
    };
    assert_eq!(e.key.as_deref(), Some("beam.segments[3].patch"));
    let last = text.rfind("patch = \"p\"").unwrap();
    let line = text[..last].matches('\n').count() + 1;
    assert_eq!(e.location.map(|l| l.0), Some(line), "{e:?}");
}

// ---------------------------------------------------------------------------------------
// 8. Overrides reach the segments and supports
// ---------------------------------------------------------------------------------------

#[test]
fn overrides_reach_segments_and_supports() {
    let base = Case::from_toml(PATCHED_BEAM, "patched-beam.toml").unwrap();
    let l = base.beam.length;
    let lengths =
        |case: &Case| -> Vec<f64> { case.layout.segments.iter().map(|s| s.length / l).collect() };
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
    assert!(
        close(&lengths(&base), &[0.2, 0.5, 0.3]),
        "{:?}",
        lengths(&base)
    );
    let moved = base
        .with_set("test", &["beam.segments[1].fraction=0.3".into()])
        .unwrap();
    assert!(
        close(&lengths(&moved), &[0.2, 0.3, 0.5]),
        "{:?}",
        lengths(&moved)
    );
    let model = moved.model().unwrap();
    let channel = &model.channels[0];
    assert!((channel.start - 0.2 * l).abs() < 1e-14 * l);
    assert!(
        (channel.end - 0.5 * l).abs() < 1e-14 * l,
        "{}",
        channel.end / l
    );
    let patched = moved.layout.segments[1].section.clone();
    let worst = check_patch(&moved, &patched, 0.2 * l, 0.5 * l, 100.0);
    eprintln!(
        "--set beam.segments[1].fraction=0.3: patch [0.2, 0.5] L, max rel. error {worst:.1e}"
    );
    assert!(worst < EXACT);
    // Its capacitance follows the patch length.
    let c = model.channels[0].sensor_capacitances[0];
    let per_length = patched.sensors[0].capacitance_per_length;
    assert!(rel(c, per_length * 0.3 * l) < 1e-14);

    let pinned = base.with_set("test", &["beam.left=pinned".into()]).unwrap();
    assert_eq!(pinned.layout.left, Support::Pinned);
    assert_eq!(pinned.layout.right, Support::Free);
    assert_eq!(pinned.model().unwrap().rigid_body_modes(), 1);
    assert_eq!(omegas(&pinned)[0], 0.0);
    let both = base
        .with_set(
            "test",
            &["beam.left=pinned".into(), "beam.right=pinned".into()],
        )
        .unwrap();
    assert_eq!(both.layout.right, Support::Pinned);
    assert!(both.statics(StaticLoad::Voltage(100.0)).is_ok());

    let relaminated = base
        .with_set("test", &["beam.segments[2].laminate=patched".into()])
        .unwrap();
    let names: Vec<String> = relaminated
        .model()
        .unwrap()
        .channels
        .iter()
        .map(|c| c.name.clone())
        .collect();
    assert_eq!(names, ["segments[1]", "segments[2]"]);

    let out_of_range = base
        .with_set("test", &["beam.segments[3].fraction=0.1".into()])
        .expect_err("there are three segments");
    assert!(
        out_of_range.to_string().contains("out of range"),
        "{out_of_range}"
    );
    let bad_support = base
        .with_set("test", &["beam.right=hinged".into()])
        .expect_err("no such support");
    assert!(
        bad_support.to_string().contains("beam.right"),
        "{bad_support}"
    );
}

// ---------------------------------------------------------------------------------------
// 9. Several channels
// ---------------------------------------------------------------------------------------

/// A patch `[x1, x2]` (fractions of L) and its laminate.
type Patch = (f64, f64, &'static str);

#[test]
fn channel_voltages_superpose_and_each_patch_bends_only_itself() {
    // Two separated patches of different stacks, and two adjacent patches of one stack.
    let layouts: [(Vec<Seg>, [Patch; 2]); 2] = [
        (
            vec![
                Seg("bare", 0.1, 1, None),
                Seg("patched", 0.3, 1, Some("A")),
                Seg("bare", 0.2, 1, None),
                Seg("thin", 0.3, 1, Some("B")),
                Seg("bare", 0.1, 1, None),
            ],
            [(0.1, 0.4, "patched"), (0.6, 0.9, "thin")],
        ),
        (
            vec![
                Seg("bare", 0.2, 2, None),
                Seg("patched", 0.3, 3, Some("A")),
                Seg("patched", 0.3, 2, Some("B")),
                Seg("bare", 0.2, 1, None),
            ],
            [(0.2, 0.5, "patched"), (0.5, 0.8, "patched")],
        ),
    ];
    let v = 120.0;
    for theory in THEORIES {
        for (segments, patches) in &layouts {
            let case = segmented(theory, "clamped", "free", segments);
            let model = case.model().unwrap();
            let names: Vec<&str> = model.channels.iter().map(|c| c.name.as_str()).collect();
            assert_eq!(names, ["A", "B"]);
            let l = model.length;
            let section = |name: &str| {
                case.layout
                    .segments
                    .iter()
                    .find(|s| s.laminate == name)
                    .unwrap()
                    .section
                    .clone()
            };
            let first = solve_static(&model, StaticLoad::ChannelVoltages(vec![v, 0.0])).unwrap();
            let second = solve_static(&model, StaticLoad::ChannelVoltages(vec![0.0, v])).unwrap();
            let both = solve_static(&model, StaticLoad::Voltage(v)).unwrap();
            let scale = both
                .displacements
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()));
            let superposition = first
                .displacements
                .iter()
                .zip(&second.displacements)
                .zip(&both.displacements)
                .map(|((a, b), c)| (a + b - c).abs() / scale)
                .fold(0.0, f64::max);
            let mut worst: f64 = 0.0;
            let mut tip_rotation = 0.0;
            let mut tip_deflection = 0.0;
            for (j, (f1, f2, laminate)) in patches.iter().enumerate() {
                let s = section(laminate);
                let (x1, x2) = (f1 * l, f2 * l);
                let c = &model.channels[j];
                assert!((c.start - x1).abs() < 1e-14 * l && (c.end - x2).abs() < 1e-14 * l);
                let exact = s.actuation_coefficient * v * (x2 - x1) / s.bending_stiffness;
                tip_rotation += exact;
                tip_deflection += -exact * (l - 0.5 * (x1 + x2));
                let alone = if j == 0 { &first } else { &second };
                worst = worst.max(rel(alone.channels[j].rotation_difference, exact));
                worst = worst.max(rel(both.channels[j].rotation_difference, exact));
                // The other channel is not bent by this one.
                let other = &alone.channels[1 - j];
                worst = worst.max(other.rotation_difference.abs() / exact.abs());
                assert_eq!(other.voltage, 0.0);
                assert_eq!(alone.channels[j].voltage, v);
            }
            worst = worst
                .max(rel(both.tip_rotation, tip_rotation))
                .max(rel(both.tip_deflection, tip_deflection));
            eprintln!(
                "{theory} two channels {patches:?}: superposition {superposition:.1e}, \
                 closed forms {worst:.1e}"
            );
            assert!(superposition < EXACT, "{theory}: {superposition}");
            assert!(worst < EXACT, "{theory}: {worst}");
            // The two stacks differ in the first layout: the closed form tells them apart.
            if patches[1].2 == "thin" {
                let (a, b) = (section("patched"), section("thin"));
                let ratio = |s: &Section| s.actuation_coefficient / s.bending_stiffness;
                assert!(rel(ratio(&a), ratio(&b)) > 0.1);
            }
            // One voltage per channel, or an error naming `voltage`.
            match solve_static(&model, StaticLoad::ChannelVoltages(vec![v])) {
                Err(Error::Invalid { quantity, rule }) => {
                    assert_eq!(quantity, Quantity::Voltage);
                    assert!(rule.contains("2 channels"), "{rule}");
                }
                other => panic!("{other:?}"),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Statics of held beams
// ---------------------------------------------------------------------------------------

#[test]
fn held_beams_under_point_loads() {
    // Unit-load closed forms (e.g. Roark, table 8.1), shear terms for Timoshenko:
    // clamped–clamped, mid-span P: W(L/2) = P L³/(192 EI) + P L/(4 kGA);
    // pinned–pinned, mid-span P:   W(L/2) = P L³/(48 EI)  + P L/(4 kGA);
    // clamped–sliding, end P:      W(L)   = P L³/(12 EI)  + P L/kGA (guided end, φ(L) = 0).
    let p = 0.9;
    for theory in THEORIES {
        for (left, right, at_tip, bending, shear) in [
            ("clamped", "clamped", false, 1.0 / 192.0, 0.25),
            ("pinned", "pinned", false, 1.0 / 48.0, 0.25),
            ("clamped", "sliding", true, 1.0 / 12.0, 1.0),
            ("sliding", "clamped", false, 1.0 / 12.0, 1.0),
        ] {
            let case = paper(&[
                &format!("beam.theory={theory}"),
                &format!("beam.left={left}"),
                &format!("beam.right={right}"),
                "tip_mass=none",
            ]);
            let s = &case.section;
            let l = case.beam.length;
            let mut exact = bending * p * l.powi(3) / s.bending_stiffness;
            if theory == "timoshenko" {
                exact += shear * p * l / s.shear_stiffness;
            }
            let (x, node) = match (at_tip, left) {
                (true, _) => (l, 10),
                (false, "sliding") => (0.0, 0),
                (false, _) => (0.5 * l, 5),
            };
            let r = statics(&case, StaticLoad::PointLoad { x, force: p });
            let w = r.shape[node].deflection;
            let e = rel(w, exact);
            eprintln!(
                "{theory} {left}–{right}, P at x = {:.1} L: rel. error {e:.1e}",
                x / l
            );
            assert!(e < 1e-11, "{theory} {left}–{right}: {w:e} vs {exact:e}");
        }
    }
    // A single element held at both ends has no free DOF: refused with the key `beam`.
    let one = paper(&["beam.left=clamped", "beam.right=clamped", "beam.elements=1"]);
    match one.model() {
        Err(Error::Case(e)) => assert_eq!(e.key.as_deref(), Some("beam")),
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------
// The fingerprint of a segmented case
// ---------------------------------------------------------------------------------------

#[test]
fn the_fingerprint_tells_segment_layouts_and_supports_apart() {
    let base = Case::from_toml(PATCHED_BEAM, "patched-beam.toml").unwrap();
    // The same case read twice: the same fingerprint (the check can pass).
    let again = Case::from_toml(PATCHED_BEAM, "patched-beam.toml").unwrap();
    assert_eq!(base.fingerprint(), again.fingerprint());
    // A change that the fingerprint does see.
    let longer = base
        .with_set("test", &["beam.aspect_ratio=12".into()])
        .unwrap();
    assert_ne!(base.fingerprint(), longer.fingerprint());
    let mut same = Vec::new();
    for set in [
        "beam.left=pinned",
        "beam.right=sliding",
        "beam.segments[1].fraction=0.3",
        "beam.segments[2].laminate=patched",
        "laminates.patched.width_ratio=2.5",
    ] {
        let variant = base.with_set("test", &[set.into()]).unwrap();
        // the variant is a different beam ...
        let (a, b) = (omegas(&base), omegas(&variant));
        assert!(rel(a[1], b[1]) > 1e-6, "{set}: the same beam?");
        // ... and must not pass for the base case
        if variant.fingerprint() == base.fingerprint() {
            same.push(set);
        }
    }
    assert!(
        same.is_empty(),
        "different beams with the fingerprint {} of the base case: {same:?}",
        base.fingerprint()
    );
}

#[test]
fn patch_rules_are_checked_when_the_case_is_read() {
    let bad = [
        patched_with_segments(
            "[[beam.segments]]\nlaminate = \"bare\"\nfraction = 0.4\nelements = 2\npatch = \"p\"\n\
             [[beam.segments]]\nlaminate = \"patched\"\nelements = 2\n",
        ),
        patched_with_segments(
            "[[beam.segments]]\nlaminate = \"patched\"\nfraction = 0.2\nelements = 2\npatch = \"p\"\n\
             [[beam.segments]]\nlaminate = \"bare\"\nfraction = 0.3\nelements = 2\n\
             [[beam.segments]]\nlaminate = \"patched\"\nelements = 2\npatch = \"p\"\n",
        ),
        segmented_text(
            "timoshenko",
            "clamped",
            "free",
            &[
                Seg("patched", 0.3, 1, Some("p")),
                Seg("thin", 0.7, 1, Some("p")),
            ],
        ),
    ];
    let mut accepted = Vec::new();
    for (i, text) in bad.iter().enumerate() {
        // refused, naming the segment's patch key ...
        let (error, _) = case_error(text);
        assert!(error.to_string().contains(".patch"), "{error}");
        // ... when the case is read
        if Case::from_toml(text, "bad.toml").is_ok() {
            accepted.push(i);
        }
    }
    assert!(accepted.is_empty(), "read as valid cases: {accepted:?}");
}
