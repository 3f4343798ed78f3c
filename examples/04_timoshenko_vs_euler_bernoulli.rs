//! # 04 — Timoshenko against Euler–Bernoulli on a stubby beam
//!
//! At a small aspect ratio shear deformation and rotary inertia lower the frequencies that
//! Euler–Bernoulli theory predicts. A simply supported beam has closed forms for both: with
//! `α = π/L`, Euler–Bernoulli `ω² = EI α⁴ / I1`, and Timoshenko's lower root of
//! `(I1 I3 / kGA) ω⁴ − (I1 + I3 α² + I1 EI α² / kGA) ω² + EI α⁴ = 0`
//! (`I1` mass and `I3` rotary inertia per length, `kGA` shear stiffness). The paper's
//! laminate at L/h = 3, pinned at both ends, on 40 elements: the FE Timoshenko frequency
//! matches the quadratic to 1e-4 (the elements converge as h²), 14 % below the
//! Euler–Bernoulli one (which matches its own closed form to 1e-5).
//!
//! Run: `cargo run --release --example 04_timoshenko_vs_euler_bernoulli`
use smartbeam::paper_case;

fn main() -> smartbeam::Result<()> {
    let base = [
        "beam.aspect_ratio=3",
        "beam.left=pinned",
        "beam.right=pinned",
        "tip_mass=none",
        "beam.elements=40",
    ];
    let case = |theory: &str| {
        let mut set: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        set.push(format!("beam.theory={theory}"));
        paper_case().with_set("example 04", &set)
    };
    let timo = case("timoshenko")?;
    let eb = case("euler-bernoulli")?;
    let s = timo.section_properties();
    let (ei, kga, i1, i3, l) = (
        s.section.bending_stiffness,
        s.section.shear_stiffness,
        s.section.mass_per_length,
        s.section.rotary_inertia,
        s.length,
    );
    let a = std::f64::consts::PI / l;
    let (qa, qb, qc) = (
        i1 * i3 / kga,
        i1 + i3 * a * a + i1 * ei * a * a / kga,
        ei * a.powi(4),
    );
    let omega2 = (qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    let to_hz = |w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI);
    let (exact_timo, exact_eb) = (to_hz(omega2), to_hz(qc / i1));
    let fe_timo = timo.frequencies(1)?.frequencies_hz[0];
    let fe_eb = eb.frequencies(1)?.frequencies_hz[0];
    println!("Euler–Bernoulli: FE {fe_eb:.2} Hz, closed form {exact_eb:.2} Hz");
    println!("Timoshenko:      FE {fe_timo:.2} Hz, closed form {exact_timo:.2} Hz");
    println!(
        "Timoshenko / Euler–Bernoulli at L/h = 3: {:.4}",
        fe_timo / fe_eb
    );
    let error = (fe_timo - exact_timo).abs() / exact_timo;
    assert!(
        error < 1e-4,
        "Timoshenko frequency off the closed form by {error:.2e}"
    );
    assert!(((fe_eb - exact_eb) / exact_eb).abs() < 1e-5);
    println!("OK: Timoshenko within {error:.1e} of its closed form");
    Ok(())
}
