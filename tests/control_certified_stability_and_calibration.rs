//! References: (1) the structure of a collocated loop — `A + Aᵀ = diag(0, −2 G J1² b bᵀ) ⪯ 0`,
//! so `Re λ ≤ 0` exactly, with `Re λ < 0` for every mode iff every plant mode is observable
//! through the feedback (`bₖ ≠ 0`, Hautus test on the undamped modes); (2) first-order
//! perturbation of a lightly damped mode, `Re λₖ ≈ −½ G J1² bₖ²` when `G J1² bₖ²` is small
//! against the frequency gaps; (3) brute force: a geometric scan of gains below the
//! calibrated one.
//!
//! Test goal: stability verdicts that hold on fine meshes (where the least-damped `Re λ`
//! shrinks below any fixed threshold of ‖A‖), results that never contradict themselves,
//! errors instead of garbage at extreme gains, and a calibrated gain that is the smallest
//! one reaching the limit.

mod common;

use common::{dense_loop, paper_model, paper_tip_mass};
use smartbeam::analysis::closed_loop::{ClosedLoop, Sign, Solution, Verdict, VerdictBasis};
use smartbeam::analysis::response::{
    calibrate_gain, peak_voltage, simulate, ResponseOptions, Settling,
};
use smartbeam::control::{ControlLaw, Controller};
use smartbeam::element::Theory;

#[test]
fn fine_mesh_collocated_loop_is_asymptotically_stable_not_marginal() {
    // 500 elements (2000 states): the least-damped Re λ is about −6e-4 1/s, below the old
    // marginal threshold 1e-12 ‖A‖_F = 3.8e-3 1/s, which called this loop "marginal".
    let model = paper_model(Theory::Timoshenko, 10.0, 500, Some(paper_tip_mass()));
    let gain = 1633.0;
    let controller = Controller::new(ControlLaw::Timoshenko, Some(gain), None, false).unwrap();
    let options = ResponseOptions {
        record_history: false,
        ..ResponseOptions::default()
    };
    let sim = simulate(&model, &controller, &options).unwrap();
    let s = &sim.stability;
    assert_eq!(s.basis, VerdictBasis::Structure);
    assert_eq!(s.verdict, Verdict::AsymptoticallyStable, "{}", s.describe());
    assert!(s.growing_modes.is_empty());
    assert!(s.max_real_part < 0.0);
    // Independent: the least-damped eigenvalue against −½ G J1² bₖ² for the mode with the
    // smallest |bₖ| (weak damping, first-order perturbation); b = Φᵀ D from the plant modes.
    let plant = smartbeam::analysis::plant_modes::PlantModes::with_shapes(&model).unwrap();
    let j1 = model.section.actuation_coefficient;
    let b_min = plant
        .project(&model.channels[0].actuator)
        .unwrap()
        .iter()
        .map(|b| b.abs())
        .fold(f64::INFINITY, f64::min);
    let estimate = -0.5 * gain * j1 * j1 * b_min * b_min;
    assert!(
        (s.max_real_part - estimate).abs() <= 0.05 * estimate.abs(),
        "least-damped Re λ {} vs first-order estimate {estimate}",
        s.max_real_part
    );
    // And it settles, consistently with the verdict.
    assert_eq!(sim.settling, Settling::Settled);
    assert!(sim.settling_time.is_some());
}

#[test]
fn eigenvalue_signs_come_with_error_bounds() {
    // Non-collocated loop (Euler–Bernoulli law on the Timoshenko beam with the tip mass, the
    // paper's Figure 5): every sign is decided by |Re λ| > bound, and the bounds are tiny.
    let model = paper_model(Theory::Timoshenko, 10.0, 10, Some(paper_tip_mass()));
    let structured = ClosedLoop::new(&model, ControlLaw::EulerBernoulli, 1726.0).unwrap();
    let closed = dense_loop(&model, ControlLaw::EulerBernoulli, 1726.0);
    for route in [&structured, &closed] {
        let s = route.stability();
        assert_eq!(s.basis, VerdictBasis::ErrorBounds);
        for ((l, bound), sign) in s.eigenvalues.iter().zip(&s.error_bounds).zip(&s.signs) {
            assert!(*bound > 0.0 && *bound < 1e-5 * l[0].hypot(l[1]));
            match sign {
                Sign::Positive => assert!(l[0] > *bound),
                Sign::Negative => assert!(l[0] < -bound),
                other => panic!("{other:?} at {l:?}"),
            }
        }
        assert_eq!(s.verdict, Verdict::Unstable);
        assert_eq!(s.growing_modes.len(), 3);
    }
    // The left eigenvectors are V⁻¹: V⁻¹ V = I.
    let Solution::Dense(dense) = &closed.solution else {
        panic!("dense route")
    };
    let size = closed.eigenvalues.len();
    let inverse = dense
        .left_eigenvectors
        .as_ref()
        .expect("non-collocated: V⁻¹");
    for i in 0..size {
        for j in 0..size {
            let mut sum = faer::c64::new(0.0, 0.0);
            for k in 0..size {
                sum += inverse[(i, k)] * dense.eigenvectors[(k, j)];
            }
            let expected = if i == j { 1.0 } else { 0.0 };
            assert!((sum - faer::c64::new(expected, 0.0)).norm() < 1e-9);
        }
    }
}

#[test]
fn structural_condition_numbers_equal_those_from_the_inverse() {
    // Collocated: Aᵀ = P A P (P = diag(I, −I)) gives the left eigenvectors without V⁻¹.
    // Reference: κₖ from the rows of V⁻¹ computed here.
    use faer::linalg::solvers::DenseSolveCore;
    let model = paper_model(Theory::Timoshenko, 10.0, 10, Some(paper_tip_mass()));
    for gain in [1.0, 1633.0, 1e5] {
        let closed = dense_loop(&model, ControlLaw::Timoshenko, gain);
        let Solution::Dense(dense) = &closed.solution else {
            panic!("dense route")
        };
        assert!(dense.left_eigenvectors.is_none());
        let inverse = dense.eigenvectors.partial_piv_lu().inverse();
        // The structured route's κ from its explicit eigenvectors, matched by eigenvalue.
        let structured = ClosedLoop::new(&model, ControlLaw::Timoshenko, gain).unwrap();
        let size = closed.eigenvalues.len();
        for k in 0..size {
            let (mut xx, mut yy) = (0.0, 0.0);
            for i in 0..size {
                xx += dense.eigenvectors[(i, k)].norm_sqr();
                yy += inverse[(k, i)].norm_sqr();
            }
            let reference = (xx * yy).sqrt();
            let kappa = closed.condition_numbers[k];
            assert!(
                (kappa - reference).abs() <= 1e-6 * reference,
                "G = {gain}, k = {k}: {kappa} vs {reference}"
            );
            let lambda = closed.eigenvalues[k];
            let twin = (0..size)
                .min_by(|&a, &b| {
                    (structured.eigenvalues[a] - lambda)
                        .norm()
                        .total_cmp(&(structured.eigenvalues[b] - lambda).norm())
                })
                .unwrap();
            let kappa = structured.condition_numbers[twin];
            assert!(
                (kappa - reference).abs() <= 1e-6 * reference,
                "structured, G = {gain}, k = {k}: {kappa} vs {reference}"
            );
        }
    }
}

#[test]
fn results_never_contradict_their_verdict() {
    let options = ResponseOptions::default();
    for (theory, law, tip) in [
        (
            Theory::Timoshenko,
            ControlLaw::Timoshenko,
            Some(paper_tip_mass()),
        ),
        (
            Theory::Timoshenko,
            ControlLaw::EulerBernoulli,
            Some(paper_tip_mass()),
        ),
        (Theory::Timoshenko, ControlLaw::EulerBernoulli, None),
        (Theory::EulerBernoulli, ControlLaw::EulerBernoulli, None),
    ] {
        let model = paper_model(theory, 10.0, 10, tip);
        for gain in [0.0, 1.0, 100.0, 1633.0, 1e5, 1e8, 1e10] {
            let controller = Controller::new(law, Some(gain), None, false).unwrap();
            let sim = match simulate(&model, &controller, &options) {
                Ok(sim) => sim,
                Err(e) if e.is_numerical() => continue, // refused: fine, never garbage
                Err(e) => panic!("{e}"),
            };
            let v = sim.stability.verdict;
            let what = format!("{theory}, {law}, G = {gain:e}: {v:?}, {:?}", sim.settling);
            assert!(sim.peak_voltage.is_finite(), "{what}");
            match sim.settling_time {
                Some(_) => {
                    assert_eq!(sim.settling, Settling::Settled, "{what}");
                    assert_ne!(v, Verdict::Unstable, "{what}");
                    assert!(sim.tip_deflection_error.is_some(), "{what}");
                }
                None => assert_ne!(sim.settling, Settling::Settled, "{what}"),
            }
            if v == Verdict::Unstable {
                assert_eq!(sim.settling, Settling::Never, "{what}");
                assert!(!sim.stability.growing_modes.is_empty(), "{what}");
            }
            if v == Verdict::AsymptoticallyStable {
                assert!(sim.stability.growing_modes.is_empty(), "{what}");
            }
            if gain == 0.0 {
                assert_eq!(v, Verdict::Marginal, "{what}");
                assert_eq!(sim.settling, Settling::NotWithinHorizon, "{what}");
            }
        }
    }
}

/// Independent reference for `G → ∞` under the collocated law: the feedback then holds the
/// tip rotation at its initial value, and the actuator moment is the multiplier that does
/// it. With the tip-rotation DOF `c` held and the free DOFs `f`:
/// `M_ff y″ + K_ff y = −K_fc φ₀`, `y(0)` from the static shape, `y′(0) = 0`, and
/// `J1 V = M_cf y″ + K_cf y + K_cc φ₀`. Its peak `|V|` by dense sampling.
fn pinned_tip_peak_voltage(model: &smartbeam::model::Model) -> f64 {
    use faer::linalg::solvers::{DenseSolveCore, Solve};
    use faer::Mat;
    use smartbeam::analysis::response::initial_state;
    let n = model.dofs();
    let c = n - 1;
    // The actuator acts on the tip rotation only (the patch spans the clamped beam).
    // (to round-off: the element rotation shapes are nodal at both ends).
    assert!(
        model.channels[0].actuator[..c]
            .iter()
            .all(|x| x.abs() < 1e-12)
            && model.channels[0].actuator[c] != 0.0
    );
    assert!(model.tip_rotation_row[..c].iter().all(|x| *x == 0.0));
    let (d0, _) = initial_state(model, 0.05).unwrap();
    let m = n - 1;
    let (kff, mff) = (
        Mat::<f64>::from_fn(m, m, |i, j| model.stiffness[(i, j)]),
        Mat::<f64>::from_fn(m, m, |i, j| model.mass[(i, j)]),
    );
    let phi0 = d0[c];
    // Mass-normalised modes of the held beam: L = chol(M_ff), C = L⁻¹ K_ff L⁻ᵀ.
    let l = mff.llt(faer::Side::Lower).unwrap().L().to_owned();
    let linv = l.partial_piv_lu().inverse();
    let cmat = &linv * &kff * linv.transpose();
    let eig = cmat.self_adjoint_eigen(faer::Side::Lower).unwrap();
    let x = linv.transpose() * eig.U();
    let omega2: Vec<f64> = (0..m).map(|k| eig.S()[k]).collect();
    // Static equilibrium with φ held, and the modal amplitudes of y(0) − y_s.
    let rhs = Mat::<f64>::from_fn(m, 1, |i, _| -model.stiffness[(i, c)] * phi0);
    let ys = kff.partial_piv_lu().solve(&rhs);
    let dy = Mat::<f64>::from_fn(m, 1, |i, _| d0[i] - ys[(i, 0)]);
    let amplitudes = x.transpose() * &mff * &dy;
    let row =
        |y: &dyn Fn(usize) -> f64, mat: &Mat<f64>| (0..m).map(|i| mat[(c, i)] * y(i)).sum::<f64>();
    let constant = row(&|i| ys[(i, 0)], &model.stiffness) + model.stiffness[(c, c)] * phi0;
    // Per mode: (K_cf − ω² M_cf) xₖ aₖ.
    let weights: Vec<f64> = (0..m)
        .map(|k| {
            let xk = |i: usize| x[(i, k)];
            (row(&xk, &model.stiffness) - omega2[k] * row(&xk, &model.mass)) * amplitudes[(k, 0)]
        })
        .collect();
    let j1 = model.section.actuation_coefficient * model.channels[0].actuator[c];
    let omegas: Vec<f64> = omega2.iter().map(|w| w.sqrt()).collect();
    let fastest = omegas.iter().copied().fold(0.0, f64::max);
    let slowest = omegas.iter().copied().fold(f64::INFINITY, f64::min);
    let step = 2.0 * std::f64::consts::PI / fastest / 400.0;
    let end = 1.5 * 2.0 * std::f64::consts::PI / slowest;
    let mut peak: f64 = 0.0;
    let mut t = 0.0;
    while t < end {
        let v = constant
            + (0..m)
                .map(|k| weights[k] * (omegas[k] * t).cos())
                .sum::<f64>();
        peak = peak.max((v / j1).abs());
        t += step;
    }
    peak
}

#[test]
fn extreme_gains_reach_the_pinned_tip_limit_or_are_errors() {
    // As G → ∞ the collocated feedback pins the tip rotation; the peak voltage tends to the
    // pinned-tip limit (computed independently above) and the least-damped rate decays like
    // 1/G. The dense route lost its accuracy here (formerly: peaks of inf or 8.8e144 V, Re λ
    // up to +7.7e11 1/s for a dissipative loop); the certified structured route either
    // delivers the limit or says it cannot.
    let model = paper_model(Theory::Timoshenko, 10.0, 10, Some(paper_tip_mass()));
    let limit = pinned_tip_peak_voltage(&model);
    let mut delivered = Vec::new();
    for gain in [1e12, 1e14, 1e16, 1e20, 1e25, 1e30, 1e300] {
        let controller = Controller::new(ControlLaw::Timoshenko, Some(gain), None, false).unwrap();
        let start = std::time::Instant::now();
        let options = ResponseOptions {
            record_history: false,
            ..ResponseOptions::default()
        };
        match simulate(&model, &controller, &options) {
            Ok(sim) => {
                // The reported errors must cover the distance to the limit, up to the finite
                // gain's own offset (1.7e-2 V at G = 1e12, inside the 1e-6 of the limit
                // allowed): the certified part (eigenvalue errors, search gap) and the
                // estimate of the effect of rounding-level model errors, which dominates
                // here (the voltage is G times a rate pinned near zero: at G = 1e16 a
                // relative change of 4 ε in K and M moves it by about 1e-4).
                let error = sim.peak_voltage_error.unwrap() + sim.peak_voltage_data_error.unwrap();
                eprintln!(
                    "G = {gain:e}: peak {} V, limit {limit} V, difference {:.2e} V, reported \
                     error {:.2e} V (certified {:.2e} V)",
                    sim.peak_voltage,
                    (sim.peak_voltage - limit).abs(),
                    error,
                    sim.peak_voltage_error.unwrap()
                );
                assert!(
                    (sim.peak_voltage - limit).abs() <= 1e-6 * limit + error,
                    "G = {gain:e}: peak {} V vs pinned-tip limit {limit} V, reported error \
                     {error:e} V",
                    sim.peak_voltage
                );
                assert!(error <= 1e-3 * limit, "G = {gain:e}: error {error:e} V");
                assert_eq!(sim.stability.verdict, Verdict::AsymptoticallyStable);
                assert_ne!(sim.settling, Settling::Settled, "G = {gain:e}");
                delivered.push((gain, sim.stability.max_real_part));
            }
            Err(e) => assert!(e.is_numerical(), "G = {gain:e}: {e}"),
        }
        assert!(
            start.elapsed().as_secs_f64() < 5.0,
            "G = {gain:e} took too long"
        );
    }
    assert!(delivered.len() >= 2, "{delivered:?}");
    // Re λ_max · G is constant in the limit.
    let (g0, r0) = delivered[0];
    for (g, r) in &delivered[1..] {
        assert!(
            ((r * g) - (r0 * g0)).abs() <= 1e-6 * (r0 * g0).abs(),
            "{delivered:?}"
        );
    }
}

#[test]
fn an_unreachable_voltage_limit_is_an_error_that_says_what_to_change() {
    // The peak voltage levels off near 3.6e4 V as the gain grows: 1e6 V is never reached.
    let model = paper_model(Theory::Timoshenko, 10.0, 10, Some(paper_tip_mass()));
    let err = calibrate_gain(
        &model,
        ControlLaw::Timoshenko,
        1e6,
        &ResponseOptions::default(),
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(err.is_numerical());
    assert!(text.contains("control.voltage_limit"), "{text}");
}

#[test]
fn calibrated_gain_is_the_smallest_reaching_the_limit_by_brute_force() {
    // Brute force: a geometric scan (ratio 1.02) of gains from the proven lower bound (or a
    // decade below the answer) up to the calibrated gain; none may reach the limit.
    let options = ResponseOptions::default();
    for (theory, law, aspect, tip) in [
        (
            Theory::Timoshenko,
            ControlLaw::Timoshenko,
            5.0,
            Some(paper_tip_mass()),
        ),
        (Theory::Timoshenko, ControlLaw::Timoshenko, 30.0, None),
        (
            Theory::EulerBernoulli,
            ControlLaw::EulerBernoulli,
            5.0,
            Some(paper_tip_mass()),
        ),
        (
            Theory::EulerBernoulli,
            ControlLaw::EulerBernoulli,
            20.0,
            None,
        ),
        (Theory::Timoshenko, ControlLaw::EulerBernoulli, 10.0, None),
    ] {
        let model = paper_model(theory, aspect, 10, tip);
        let cal = calibrate_gain(&model, law, 500.0, &options).unwrap();
        let what = format!("{theory}, {law}, L/h = {aspect}, tip {}", tip.is_some());
        if law == ControlLaw::Timoshenko || theory == Theory::EulerBernoulli {
            let lower = cal
                .lower_bound
                .expect("collocated loops have a lower bound");
            assert!(lower < cal.gain, "{what}");
            let (p, _) = peak_voltage(&model, law, lower, &options).unwrap();
            assert!(p < 500.0, "{what}: the lower bound reaches {p} V");
        }
        let start = cal.lower_bound.unwrap_or(cal.gain / 10.0);
        let mut g = start;
        let mut scanned = 0;
        while g < cal.gain * (1.0 - 1e-6) {
            let (p, _) = peak_voltage(&model, law, g, &options).unwrap();
            assert!(
                p < 500.0,
                "{what}: G = {g} < {} already reaches {p} V",
                cal.gain
            );
            g *= 1.02;
            scanned += 1;
        }
        assert!(scanned > 10, "{what}: only {scanned} gains scanned");
        let (p, _) = peak_voltage(&model, law, cal.gain * (1.0 - 1e-6), &options).unwrap();
        assert!(p < 500.0, "{what}");
    }
}
