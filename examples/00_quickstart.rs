//! # 00 — Quick start (the README's Rust example)
//!
//! The paper's beam without its tip mass: the static tip deflection under a 1 N tip force,
//! checked against the Timoshenko closed form `P L³/(3 EI) + P L/kGA`, then the closed
//! loop under rate feedback with the gain calibrated to a 500 V peak and its 2 % settling
//! time. `python/tests/test_docs.py` checks that the README shows exactly this code.
//!
//! Run: `cargo run --release --example 00_quickstart`
use smartbeam::{paper_case, StaticLoad};

fn main() -> smartbeam::Result<()> {
    // The paper's beam without its tip sphere; or smartbeam::Case::load("my_beam.toml")?
    let case = paper_case().with_set("quick start", &["tip_mass=none".into()])?;
    let s = case.section_properties();
    let (ei, kga, l) = (
        s.section.bending_stiffness,
        s.section.shear_stiffness,
        s.length,
    );
    let w = case.statics(StaticLoad::TipLoad(1.0))?.tip_deflection;
    let exact = l.powi(3) / (3.0 * ei) + l / kga; // Timoshenko cantilever, P = 1 N
    assert!(
        (w - exact).abs() < 1e-10 * exact,
        "W(L) = {w}, closed form {exact}"
    );
    let run = case.simulate()?; // rate feedback, gain calibrated to a 500 V peak
    let settling = run.settling_time.expect("the collocated loop settles");
    println!(
        "W(L) = {w:.4e} m/N; G = {:.1}, peak {:.1} V, settles in {settling:.4} s",
        run.gain, run.peak_voltage
    );
    println!("OK: tip deflection equals the closed form");
    Ok(())
}
