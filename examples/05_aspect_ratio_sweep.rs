//! # 05 — A sweep over the aspect ratio: when does shear matter?
//!
//! Sweeping one case key is a loop over `Case::with_set` (the CLI's `sweep --over` does the
//! same, in parallel). Here the key is `beam.aspect_ratio` and the quantity the ratio of the
//! Timoshenko to the Euler–Bernoulli static tip deflection under a tip load, which the
//! closed forms give as `1 + 3 EI / (kGA L²)`: for the paper's laminate shear adds 0.03 %
//! at L/h = 50 and 18.5 % at L/h = 2. Every point is checked against that formula (1e-10).
//!
//! Run: `cargo run --release --example 05_aspect_ratio_sweep`
use smartbeam::{paper_case, StaticLoad};

fn main() -> smartbeam::Result<()> {
    let base = paper_case().with_set("example 05", &["tip_mass=none".into()])?;
    let mut worst: f64 = 0.0;
    println!("  L/h   W_T / W_EB   1 + 3EI/(kGA L²)");
    for ratio in [2.0, 3.0, 5.0, 10.0, 20.0, 50.0] {
        let at = |theory: &str| {
            base.with_set(
                "sweep",
                &[
                    format!("beam.aspect_ratio={ratio}"),
                    format!("beam.theory={theory}"),
                ],
            )
        };
        let (timo, eb) = (at("timoshenko")?, at("euler-bernoulli")?);
        let w = |c: &smartbeam::Case| {
            c.statics(StaticLoad::TipLoad(1.0))
                .map(|r| r.tip_deflection)
        };
        let fe = w(&timo)? / w(&eb)?;
        let s = timo.section_properties();
        let exact = 1.0
            + 3.0 * s.section.bending_stiffness / (s.section.shear_stiffness * s.length.powi(2));
        println!("{ratio:5}   {fe:10.6}   {exact:10.6}");
        worst = worst.max((fe - exact).abs() / exact);
    }
    assert!(worst < 1e-10, "ratio off the closed form by {worst:.2e}");
    println!("OK: every point within {worst:.1e} of the closed form");
    Ok(())
}
