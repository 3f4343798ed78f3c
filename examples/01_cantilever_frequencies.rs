//! # 01 — Cantilever frequencies against the exact Euler–Bernoulli frequency equation
//!
//! A uniform Euler–Bernoulli cantilever of bending stiffness `EI` and mass per length `I1`
//! vibrates at `ω_n = (β_n L)² √(EI / (I1 L⁴))`, where `β_n L` are the roots of the
//! frequency equation `1 + cos(βL) cosh(βL) = 0` (1.875104, 4.694091, 7.854757, …).
//! Here the paper's laminate (no tip mass) is meshed with 40 Hermite elements and its four
//! lowest finite-element frequencies are compared with the roots, found independently by
//! bisection. The elements converge as h⁴: on 40 elements the four agree to 1e-5.
//!
//! Run: `cargo run --release --example 01_cantilever_frequencies`
use smartbeam::paper_case;

fn main() -> smartbeam::Result<()> {
    let set = [
        "beam.theory=euler-bernoulli",
        "tip_mass=none",
        "beam.elements=40",
    ];
    let case = paper_case().with_set("example 01", &set.map(String::from))?;
    let props = case.section_properties();
    let (ei, i1, l) = (
        props.section.bending_stiffness,
        props.section.mass_per_length,
        props.length,
    );
    let fe = case.frequencies(4)?;
    // Roots of 1 + cos x cosh x = 0, one in each interval ((n − 1)π, nπ).
    let root = |n: f64| {
        let f = |x: f64| 1.0 + x.cos() * x.cosh();
        let (mut a, mut b) = ((n - 1.0) * std::f64::consts::PI, n * std::f64::consts::PI);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if f(a) * f(m) <= 0.0 {
                b = m
            } else {
                a = m
            }
        }
        0.5 * (a + b)
    };
    let mut worst: f64 = 0.0;
    for (k, f_fe) in fe.frequencies_hz.iter().enumerate() {
        let beta_l = root(k as f64 + 1.0);
        let exact = beta_l.powi(2) * (ei / (i1 * l.powi(4))).sqrt() / (2.0 * std::f64::consts::PI);
        let error = (f_fe - exact).abs() / exact;
        println!("mode {}: βL = {beta_l:.6}, exact {exact:10.2} Hz, FE {f_fe:10.2} Hz, error {error:.1e}", k + 1);
        worst = worst.max(error);
    }
    assert!(
        worst < 1e-5,
        "FE frequencies off the exact ones by {worst:.2e}"
    );
    println!("OK: four lowest frequencies within {worst:.1e} of the frequency equation");
    Ok(())
}
