use super::*;
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{Mat, Par, Side};

/// faer's implicit tridiagonal QR (the reference for [`sterf`]).
fn faer_tridiagonal_eigenvalues(diag: &[f64], sub: &[f64]) -> Vec<f64> {
    use faer::diag::DiagRef;
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{self, ComputeEigenvectors, SelfAdjointEvdParams};
    let n = diag.len();
    let params: SelfAdjointEvdParams = faer::Auto::<f64>::auto();
    let mut buffer = MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        Par::Seq,
        params.into(),
    ));
    let mut s = faer::diag::Diag::<f64>::zeros(n);
    evd::tridiagonal_self_adjoint_evd(
        DiagRef::from_slice(diag),
        DiagRef::from_slice(sub),
        s.as_mut(),
        None,
        Par::Seq,
        MemStack::new(&mut buffer),
        params.into(),
    )
    .unwrap();
    let mut v: Vec<f64> = (0..n).map(|i| s[i]).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The root-free QR against faer's QR: random, graded (both directions), split
/// (zero off-diagonals), constant (tightly clustered spectrum), tiny and huge scales,
/// the 1 × 1 and 2 × 2 cases.
#[test]
fn root_free_qr_matches_faer() {
    let mut rng = Rng(21);
    let mut cases: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    for &n in &[1usize, 2, 3, 4, 7, 30, 200, 601] {
        let d: Vec<f64> = (0..n).map(|_| rng.sym()).collect();
        let e: Vec<f64> = (0..n.saturating_sub(1)).map(|_| rng.sym()).collect();
        cases.push((d.clone(), e.clone()));
        // graded, large at the top and at the bottom
        let g = |i: usize| 10f64.powf(-(i as f64) * 12.0 / n as f64);
        let dg: Vec<f64> = (0..n).map(|i| g(i) * (1.5 + rng.sym())).collect();
        let eg: Vec<f64> = (0..n.saturating_sub(1)).map(|i| g(i) * rng.sym()).collect();
        cases.push((
            dg.iter().rev().copied().collect(),
            eg.iter().rev().copied().collect(),
        ));
        cases.push((dg, eg));
        // split into blocks
        let es: Vec<f64> = e
            .iter()
            .enumerate()
            .map(|(i, v)| if i % 5 == 2 { 0.0 } else { *v })
            .collect();
        cases.push((d.clone(), es));
        // tridiag(1, 2, 1): eigenvalues 2 + 2 cos(kπ/(n+1)), clustered at the ends
        cases.push((vec![2.0; n], vec![1.0; n.saturating_sub(1)]));
    }
    // scales near over- and underflow (where faer's QR loses accuracy: against the
    // scaled eigenvalues of the unscaled matrix)
    for &n in &[2usize, 5, 601] {
        let d: Vec<f64> = (0..n).map(|_| rng.sym()).collect();
        let e: Vec<f64> = (0..n - 1).map(|_| rng.sym()).collect();
        let want = faer_tridiagonal_eigenvalues(&d, &e);
        for scale in [1e-300, 1e300] {
            let ds: Vec<f64> = d.iter().map(|v| v * scale).collect();
            let es: Vec<f64> = e.iter().map(|v| v * scale).collect();
            let got = tridiagonal_eigenvalues(&ds, &es).unwrap();
            let err = got
                .iter()
                .zip(&want)
                .map(|(a, b)| (a / scale - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-13, "n = {n}, scale {scale:e}: {err:e}");
        }
    }
    for (d, e) in &cases {
        let n = d.len();
        let got = tridiagonal_eigenvalues(d, e).unwrap();
        let want = faer_tridiagonal_eigenvalues(d, e);
        let norm = d.iter().chain(e).fold(0.0f64, |a, v| a.max(v.abs()));
        let err = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            err <= 20.0 * f64::EPSILON * norm * (n as f64).sqrt().max(1.0),
            "n = {n}: max |Δλ| = {err:e}, ‖T‖ = {norm:e}"
        );
        assert!(got.windows(2).all(|w| w[0] <= w[1]));
    }
    // the exact spectrum of tridiag(1, 2, 1)
    let n = 50;
    let got = tridiagonal_eigenvalues(&[2.0; 50], &[1.0; 49]).unwrap();
    for (k, g) in got.iter().enumerate() {
        let exact = 2.0 - 2.0 * ((k + 1) as f64 * std::f64::consts::PI / (n as f64 + 1.0)).cos();
        assert!((g - exact).abs() < 1e-14, "{g} vs {exact}");
    }
    assert!(tridiagonal_eigenvalues(&[], &[]).unwrap().is_empty());
}

/// SplitMix64.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in (−1, 1).
    fn sym(&mut self) -> f64 {
        2.0 * self.next_f64() - 1.0
    }
}

/// Random symmetric, strictly diagonally dominant (hence SPD) matrix of half-bandwidth b.
fn random_spd_band(n: usize, b: usize, rng: &mut Rng) -> Mat<f64> {
    let mut a = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        for i in j + 1..n.min(j + b + 1) {
            let v = rng.sym();
            a[(i, j)] = v;
            a[(j, i)] = v;
        }
    }
    for i in 0..n {
        let off: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum();
        a[(i, i)] = off + 0.5 + rng.next_f64();
    }
    a
}

/// Dense reference: `C = L⁻¹ M L⁻ᵀ` with `K = L Lᵀ`, λ = 1/μ ascending.
fn dense_reference(k: MatRef<'_, f64>, m: MatRef<'_, f64>) -> Vec<f64> {
    let l = k.llt(Side::Lower).expect("K is SPD").L().to_owned();
    let mut x = m.to_owned();
    solve_lower_triangular_in_place(l.as_ref(), x.as_mut(), Par::Seq);
    let mut c = x.transpose().to_owned();
    solve_lower_triangular_in_place(l.as_ref(), c.as_mut(), Par::Seq);
    let mu = c.self_adjoint_eigenvalues(Side::Lower).expect("EVD");
    let mut lambda: Vec<f64> = mu.iter().map(|&m| 1.0 / m).collect();
    lambda.sort_by(f64::total_cmp);
    lambda
}

fn max_rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(0.0, f64::max)
}

/// Euler–Bernoulli cantilever (cubic Hermite elements, consistent mass), node 0
/// clamped; DOFs `(w, θ)` per free node, half-bandwidth 3.
fn cantilever(n_el: usize, length: f64, ei: f64, rho_a: f64) -> (Mat<f64>, Mat<f64>) {
    let h = length / n_el as f64;
    let ke = [
        [12.0, 6.0 * h, -12.0, 6.0 * h],
        [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
        [-12.0, -6.0 * h, 12.0, -6.0 * h],
        [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
    ];
    let me = [
        [156.0, 22.0 * h, 54.0, -13.0 * h],
        [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
        [54.0, 13.0 * h, 156.0, -22.0 * h],
        [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
    ];
    let (kf, mf) = (ei / (h * h * h), rho_a * h / 420.0);
    let n = 2 * n_el;
    let mut k = Mat::<f64>::zeros(n, n);
    let mut m = Mat::<f64>::zeros(n, n);
    for e in 0..n_el {
        for a in 0..4 {
            for b in 0..4 {
                // global DOF 2e + a, minus the two clamped DOFs of node 0
                if 2 * e + a < 2 || 2 * e + b < 2 {
                    continue;
                }
                let (i, j) = (2 * e + a - 2, 2 * e + b - 2);
                k[(i, j)] += kf * ke[a][b];
                m[(i, j)] += mf * me[a][b];
            }
        }
    }
    (k, m)
}

/// Accumulates `X` with `Xᵀ K X = I`, `Xᵀ M X = C`.
struct Track(Mat<f64>);

impl Tracker for Track {
    fn congruence(&mut self, i: usize, srow: &[f64]) {
        let x = &mut self.0;
        for r in 0..x.nrows() {
            let xi = x[(r, i)] / srow[0];
            x[(r, i)] = xi;
            for (d, &sid) in srow.iter().enumerate().skip(1) {
                x[(r, i - d)] -= sid * xi;
            }
        }
    }

    fn flip(&mut self) {
        let x = &mut self.0;
        let n = x.ncols();
        for j in 0..n / 2 {
            for r in 0..x.nrows() {
                let t = x[(r, j)];
                x[(r, j)] = x[(r, n - 1 - j)];
                x[(r, n - 1 - j)] = t;
            }
        }
    }

    fn rotation(&mut self, p: usize, c: f64, s: f64) {
        let x = &mut self.0;
        for r in 0..x.nrows() {
            let (u, v) = (x[(r, p)], x[(r, p + 1)]);
            x[(r, p)] = c * u + s * v;
            x[(r, p + 1)] = c * v - s * u;
        }
    }
}

/// Copy of `a` with symmetric garbage outside the half-bandwidth `b`.
fn with_garbage_outside_band(a: &Mat<f64>, b: usize, rng: &mut Rng) -> Mat<f64> {
    let n = a.nrows();
    let mut g = a.clone();
    for j in 0..n {
        for i in j + b + 1..n {
            let v = 1e3 * rng.sym();
            g[(i, j)] = v;
            g[(j, i)] = v;
        }
    }
    g
}

#[test]
fn random_pencils_match_dense_reference() {
    let mut rng = Rng(42);
    let mut worst: f64 = 0.0;
    for &b in &[1, 2, 3, 5] {
        for &n in &[1, 2, 5, 17, 64, 300] {
            let k = random_spd_band(n, b, &mut rng);
            let m = random_spd_band(n, b, &mut rng);
            let want = dense_reference(k.as_ref(), m.as_ref());
            // entries outside the band must be ignored
            let kg = with_garbage_outside_band(&k, b, &mut rng);
            let mg = with_garbage_outside_band(&m, b, &mut rng);
            let got = banded_generalized_eigenvalues(kg.as_ref(), mg.as_ref(), b).unwrap();
            let err = max_rel_err(&got, &want);
            worst = worst.max(err);
            assert!(err < 1e-12, "b = {b}, n = {n}: max rel err {err:e}");
        }
    }
    eprintln!("random pencils: worst max rel err {worst:.1e}");
}

/// Max |Xᵀ K X − I|, max |Xᵀ M X − C| inside the half-bandwidth `bw`, max |Xᵀ M X|
/// outside it, and ‖C‖_F.
fn check_congruence(
    k: &Mat<f64>,
    m: &Mat<f64>,
    x: &Mat<f64>,
    c: &BulgeBand,
    bw: usize,
) -> (f64, f64, f64, f64) {
    let n = k.nrows();
    let xkx = x.transpose() * k * x;
    let xmx = x.transpose() * m * x;
    let (mut e_id, mut e_in, mut e_out, mut norm2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..n {
        for j in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            e_id = e_id.max((xkx[(i, j)] - id).abs());
            norm2 += xmx[(i, j)] * xmx[(i, j)];
            if i.abs_diff(j) <= bw {
                e_in = e_in.max((xmx[(i, j)] - c.get(i, j)).abs());
            } else {
                e_out = e_out.max(xmx[(i, j)].abs());
            }
        }
    }
    (e_id, e_in, e_out, norm2.sqrt())
}

#[test]
fn reduction_is_a_banded_congruence() {
    let mut rng = Rng(7);
    let (mut w_id, mut w_in, mut w_out) = (0.0f64, 0.0f64, 0.0f64);
    for &b in &[0, 1, 2, 3, 5] {
        for &n in &[1, 2, 3, 8, 17, 40] {
            let k = random_spd_band(n, b, &mut rng);
            let m = random_spd_band(n, b, &mut rng);
            let b = b.min(n - 1);
            let mut track = Track(Mat::<f64>::identity(n, n));
            let mut c = reduce_to_standard(k.as_ref(), m.as_ref(), b, &mut track).unwrap();
            for (step, bw) in [(1, b), (2, 1)] {
                if step == 2 {
                    tridiagonalize(&mut c, &mut track);
                }
                let (e_id, e_in, e_out, norm) = check_congruence(&k, &m, &track.0, &c, bw);
                let ctx = format!("step {step}, b = {b}, n = {n}: XᵀKX − I {e_id:.1e}, in band {e_in:.1e}, outside {e_out:.1e}, ‖C‖ {norm:.1e}");
                assert!(e_id < 1e-13, "{ctx}");
                assert!(e_in <= 1e-14 * norm, "{ctx}");
                assert!(e_out <= 1e-14 * norm, "{ctx}");
                w_id = w_id.max(e_id);
                w_in = w_in.max(e_in / norm);
                w_out = w_out.max(e_out / norm);
            }
        }
    }
    eprintln!("congruence: max |XᵀKX − I| {w_id:.1e}, in band {w_in:.1e} ‖C‖, outside band {w_out:.1e} ‖C‖");
}

/// Relative errors of the lowest four cantilever eigenvalues (L = EI = ρA = 1, so
/// λ = (βL)⁴).
fn cantilever_exact_errors(lambda: &[f64]) -> [f64; 4] {
    const BETA_L: [f64; 4] = [
        1.875104068711961,
        4.694091132974175,
        7.854757438237613,
        10.995540734875467,
    ];
    let mut errors = [0.0; 4];
    for (j, bl) in BETA_L.iter().enumerate() {
        let exact = bl.powi(4);
        errors[j] = ((lambda[j] - exact) / exact).abs();
    }
    errors
}

fn sci(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| format!("{v:.1e}")).collect();
    format!("[{}]", items.join(", "))
}

#[test]
fn cantilever_matches_dense_reference_and_exact_values() {
    for &n_el in &[10usize, 100, 500] {
        let (k, m) = cantilever(n_el, 1.0, 1.0, 1.0);
        let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 3).unwrap();
        let want = dense_reference(k.as_ref(), m.as_ref());
        let lambda_min = want[0];
        let ratio = want[want.len() - 1] / lambda_min;
        // both routes share the rounding of the Cholesky factor of K: ≈ ε n_el⁴ relative
        // to μ_max = 1/λ_min
        let tol = f64::EPSILON * (n_el as f64).powi(4);
        let mu_err = got
            .iter()
            .zip(&want)
            .map(|(g, w)| (1.0 / g - 1.0 / w).abs() * lambda_min)
            .fold(0.0, f64::max);
        let rel_all = max_rel_err(&got, &want);
        let rel_low = max_rel_err(&got[..4], &want[..4]);
        let exact = cantilever_exact_errors(&got);
        let exact_dense = cantilever_exact_errors(&want);
        eprintln!(
            "cantilever n_el = {n_el}: λmax/λmin {ratio:.1e}; vs dense: all λ {rel_all:.1e}, \
             lowest 4 {rel_low:.1e}, |Δμ|/μmax {mu_err:.1e} (tol {tol:.1e}); vs exact: \
             banded {}, dense {}",
            sci(&exact),
            sci(&exact_dense)
        );
        assert!(mu_err <= tol);
        assert!(rel_low <= tol);
        if n_el == 10 {
            assert!(rel_all <= 1e-10);
        }
        if n_el == 100 {
            assert!(exact[0] <= 2e-9);
        }
        if n_el == 500 {
            assert!(exact[0] <= tol);
            assert!(exact[1..].iter().all(|&e| e <= 1e-8));
        }
    }
}

#[test]
fn stiff_graded_spectrum_keeps_lowest_eigenvalue() {
    let mut rng = Rng(99);
    let n = 300;
    for decreasing in [true, false] {
        let a = random_spd_band(n, 3, &mut rng);
        let m = random_spd_band(n, 3, &mut rng);
        // K = D A D with D graded over 10^4.75: λmax/λmin ≈ 10¹⁰
        let d = |i: usize| {
            let t = i as f64 / (n - 1) as f64;
            10f64.powf(-4.75 * if decreasing { t } else { 1.0 - t })
        };
        let k = Mat::<f64>::from_fn(n, n, |i, j| d(i) * a[(i, j)] * d(j));
        let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 3).unwrap();
        let want = dense_reference(k.as_ref(), m.as_ref());
        let ratio = want[n - 1] / want[0];
        let low = ((got[0] - want[0]) / want[0]).abs();
        let low10 = max_rel_err(&got[..10], &want[..10]);
        eprintln!(
            "graded K (decreasing = {decreasing}): λmax/λmin {ratio:.1e}, lowest λ rel err \
             {low:.1e}, lowest 10 {low10:.1e}"
        );
        assert!(ratio > 3e9 && ratio < 3e11);
        assert!(low <= 1e-12);
    }
}

#[test]
fn edge_cases() {
    let empty = Mat::<f64>::zeros(0, 0);
    assert!(
        banded_generalized_eigenvalues(empty.as_ref(), empty.as_ref(), 3)
            .unwrap()
            .is_empty()
    );

    // n = 1
    let k = Mat::<f64>::from_fn(1, 1, |_, _| 6.0);
    let m = Mat::<f64>::from_fn(1, 1, |_, _| 4.0);
    let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 0).unwrap();
    assert_eq!(got.len(), 1);
    assert!((got[0] - 1.5).abs() <= 1e-15);
    let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 7).unwrap();
    assert!((got[0] - 1.5).abs() <= 1e-15);

    // bandwidth 0: diagonal pencil; off-diagonal entries are ignored
    let mut rng = Rng(5);
    let n = 9;
    let kd: Vec<f64> = (0..n).map(|_| 1.0 + rng.next_f64()).collect();
    let md: Vec<f64> = (0..n).map(|_| 1.0 + rng.next_f64()).collect();
    let k = Mat::<f64>::from_fn(n, n, |i, j| if i == j { kd[i] } else { 0.3 });
    let m = Mat::<f64>::from_fn(n, n, |i, j| if i == j { md[i] } else { -0.2 });
    let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 0).unwrap();
    let mut want: Vec<f64> = kd.iter().zip(&md).map(|(k, m)| k / m).collect();
    want.sort_by(f64::total_cmp);
    assert!(max_rel_err(&got, &want) <= 1e-15);

    // bandwidth ≥ n: dense pencils
    for &n in &[2, 6, 13] {
        let k = random_spd_band(n, n, &mut rng);
        let m = random_spd_band(n, n, &mut rng);
        let want = dense_reference(k.as_ref(), m.as_ref());
        for b in [n - 1, n, n + 5] {
            let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), b).unwrap();
            assert!(max_rel_err(&got, &want) <= 1e-13, "n = {n}, b = {b}");
        }
    }

    // a bandwidth larger than the true one gives the same eigenvalues
    let k = random_spd_band(30, 2, &mut rng);
    let m = random_spd_band(30, 2, &mut rng);
    let want = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 2).unwrap();
    let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 4).unwrap();
    assert!(max_rel_err(&got, &want) <= 1e-13);
}

#[test]
fn errors() {
    let mut rng = Rng(1);
    let m = random_spd_band(10, 2, &mut rng);
    // indefinite K (upper and lower half of the split factorisation)
    for bad in [1, 8] {
        let mut k = random_spd_band(10, 2, &mut rng);
        k[(bad, bad)] = -1.0;
        let err = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 2).unwrap_err();
        assert!(
            matches!(err, BandEigenError::NotPositiveDefinite { .. }),
            "{err}"
        );
        assert!(err.to_string().contains("not positive definite"), "{err}");
    }
    // singular K
    let k = Mat::<f64>::zeros(10, 10);
    assert!(banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 2).is_err());
    // shapes
    let k = random_spd_band(10, 2, &mut rng);
    let rect = Mat::<f64>::zeros(10, 9);
    let err = banded_generalized_eigenvalues(rect.as_ref(), m.as_ref(), 2).unwrap_err();
    assert_eq!(err.to_string(), "stiffness matrix is not square (10 × 9)");
    let err = banded_generalized_eigenvalues(k.as_ref(), rect.as_ref(), 2).unwrap_err();
    assert_eq!(
        err.to_string(),
        "mass matrix is 10 × 9, stiffness matrix is 10 × 10"
    );
    // non-finite mass
    let mut mn = m.clone();
    mn[(3, 3)] = f64::NAN;
    assert_eq!(
        banded_generalized_eigenvalues(k.as_ref(), mn.as_ref(), 2).unwrap_err(),
        BandEigenError::NonFinite
    );
}

/// `cargo test --release -- --ignored --nocapture timing`
#[test]
#[ignore = "timing; run in release mode with --ignored --nocapture"]
fn timing() {
    let mut rng = Rng(11);
    let b = 3;
    for &n in &[200usize, 2000] {
        let k = random_spd_band(n, b, &mut rng);
        let m = random_spd_band(n, b, &mut rng);
        let (kc, mc) = cantilever(n / 2, 1.0, 1.0, 1.0);
        let best_of = |f: &mut dyn FnMut()| {
            (0..5)
                .map(|_| {
                    let t = std::time::Instant::now();
                    f();
                    t.elapsed().as_secs_f64() * 1e3
                })
                .fold(f64::INFINITY, f64::min)
        };
        let random = best_of(&mut || {
            std::hint::black_box(
                banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), b).unwrap(),
            );
        });
        let fe = best_of(&mut || {
            std::hint::black_box(
                banded_generalized_eigenvalues(kc.as_ref(), mc.as_ref(), b).unwrap(),
            );
        });
        let step1 = best_of(&mut || {
            std::hint::black_box(
                reduce_to_standard(k.as_ref(), m.as_ref(), b, &mut NoTracking).unwrap(),
            );
        });
        let mut c = reduce_to_standard(k.as_ref(), m.as_ref(), b, &mut NoTracking).unwrap();
        let t = std::time::Instant::now();
        tridiagonalize(&mut c, &mut NoTracking);
        let step2 = t.elapsed().as_secs_f64() * 1e3;
        let (d, e) = c.tridiagonal();
        let step3 = best_of(&mut || {
            std::hint::black_box(tridiagonal_eigenvalues(&d, &e).unwrap());
        });
        let step3_faer = best_of(&mut || {
            std::hint::black_box(faer_tridiagonal_eigenvalues(&d, &e));
        });
        let t = std::time::Instant::now();
        let want = dense_reference(k.as_ref(), m.as_ref());
        let dense = t.elapsed().as_secs_f64() * 1e3;
        let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), b).unwrap();
        eprintln!(
            "n = {n}, b = {b}: banded {random:.1} ms (step 1 {step1:.1}, step 2 {step2:.1}, \
             root-free tridiagonal QR {step3:.1}, faer's QR {step3_faer:.1}); FE cantilever {fe:.1} ms; dense {dense:.0} ms; \
             max rel err vs dense {:.1e}",
            max_rel_err(&got, &want)
        );
    }
}
