//! # 02 — Static tip deflection against the closed form, both theories
//!
//! A cantilever under a tip force `P` deflects at the tip by `W(L) = P L³ / (3 EI)`
//! (Euler–Bernoulli) plus the shear deflection `P L / kGA` (Timoshenko), where `EI` and
//! `kGA` are the laminate's bending and shear stiffnesses (eqs. 8–9 of the paper). The
//! Friedman–Kosmatka element reproduces both exactly, whatever the mesh: here the paper's
//! beam (10 elements, no tip mass) under P = 1 N, against the closed forms to 1e-10.
//!
//! Run: `cargo run --release --example 02_static_tip_deflection`
use smartbeam::{paper_case, StaticLoad};

fn main() -> smartbeam::Result<()> {
    let p = 1.0; // N, in +z
    let mut worst: f64 = 0.0;
    for theory in ["timoshenko", "euler-bernoulli"] {
        let set = [format!("beam.theory={theory}"), "tip_mass=none".to_string()];
        let case = paper_case().with_set("example 02", &set)?;
        let props = case.section_properties();
        let (ei, kga, l) = (
            props.section.bending_stiffness,
            props.section.shear_stiffness,
            props.length,
        );
        let shear = if theory == "timoshenko" {
            p * l / kga
        } else {
            0.0
        };
        let exact = p * l.powi(3) / (3.0 * ei) + shear;
        let fe = case.statics(StaticLoad::TipLoad(p))?.tip_deflection;
        let error = (fe - exact).abs() / exact;
        println!("{theory:>15}: W(L) = {fe:.6e} m, closed form {exact:.6e} m, error {error:.1e}");
        worst = worst.max(error);
    }
    assert!(
        worst < 1e-10,
        "tip deflection off the closed form by {worst:.2e}"
    );
    println!("OK: both theories equal the closed form to {worst:.1e}");
    Ok(())
}
