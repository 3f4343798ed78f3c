//! # 03 — The paper's beam under calibrated rate feedback
//!
//! The paper's controller is Lyapunov rate feedback through the PZT pair,
//! `V = −G J1 φ̇(L, t)` (eq. 21b), started from the static tip-load shape with
//! `W(L, 0) = 0.05 L`. The gain `G` is calibrated so that the largest actuator voltage over
//! the response is exactly the amplifiers' 500 V; the 2 % settling time is then the last
//! time `|W(L, t)|` leaves the band `0.02 |W(L, 0)|`. Both are found on the exact
//! (continuous) closed-loop response by certified searches. This example checks the
//! calibration's defining property (peak = 500 V to 1e-6) and that the default structured
//! O(N²) solver agrees with the independent dense eigen-decomposition (1e-8) on the
//! settling time.
//!
//! Run: `cargo run --release --example 03_calibrated_settling`
use smartbeam::paper_case;

fn main() -> smartbeam::Result<()> {
    let case = paper_case(); // Timoshenko beam, L/h = 10, aluminium tip sphere, 500 V
    let run = case.simulate()?;
    let settling = run.settling_time.expect("the paper's loop settles");
    println!(
        "G = {:.1}, peak {:.9} V at t = {:.3e} s, 2 % settling time {settling:.6} s ({})",
        run.gain, run.peak_voltage, run.peak_voltage_time, run.status
    );
    assert!(
        (run.peak_voltage - 500.0).abs() < 500.0 * 1e-6,
        "peak {} V",
        run.peak_voltage
    );

    let dense = case
        .with_set("example 03", &["simulation.closed_loop=dense".into()])?
        .simulate()?;
    let dense_settling = dense.settling_time.expect("the dense route settles too");
    let difference = (settling - dense_settling).abs() / settling;
    println!("dense route: G = {:.1}, settling time {dense_settling:.6} s (relative difference {difference:.1e})", dense.gain);
    assert!(
        difference < 1e-8,
        "the two routes differ by {difference:.2e}"
    );
    assert!(
        case.stability()?.stable,
        "the collocated loop is asymptotically stable"
    );
    println!("OK: peak at the 500 V limit, settling time confirmed by the dense route");
    Ok(())
}
