//! Eigenvalues of the rank-one damped modal loop by its secular equation, each one
//! enclosed in a certified disk.
//!
//! In mass-normalised modal coordinates the closed loop is `q″ + g b cᵀ q′ + Ω² q = 0`
//! (`g = G J1²`, `b = Φᵀ D`, `c = Φᵀ r`, [`crate::analysis::closed_loop`]). With the scaled
//! state `z = [Ω q; q′]` its state matrix is `A = S + u vᵀ`, `S = [[0, Ω], [−Ω, 0]]`,
//! `u = [0; −g b]`, `v = [0; c]`, so that
//!
//! ```text
//! det(λ − A) = p(λ) = Πₖ (λ² + ωₖ²) · f(λ),    f(λ) = 1 + λ Σₖ βₖ / (λ² + ωₖ²),   βₖ = g bₖ cₖ
//! ```
//!
//! (matrix determinant lemma). A mode with `βₖ = 0` keeps `λ = ±iωₖ` exactly (it is
//! *deflated*: `A` is block triangular in it); the other `2m` eigenvalues are the roots of
//! `f`, i.e. of the monic polynomial `p` restricted to the non-deflated modes.
//!
//! # Finding the roots
//!
//! Each root is stored as an offset from a pole, `λ = i·pole + δ`, so that the differences
//! `λ − iωⱼ = δ + i(pole − ωⱼ)` that decide the secular sums keep their accuracy however
//! close a root sits to its pole (a weakly coupled mode moves by `δ ≈ −βₖ/2`, which may be
//! ten orders of magnitude below `ωₖ`).
//!
//! 1. Newton from every pole: for the root that leaves `iωₖ`, Newton's method on the
//!    pole-free function `Fₖ(λ) = (λ² + ωₖ²) f(λ)` from the first-order estimate
//!    `δ = −βₖ / (2 rₖ(iωₖ))` (`rₖ` the secular function without mode `k`). O(m) per step,
//!    a few steps per root: O(m²) for all. This is the continuation from `g = 0` to first
//!    order, and it is what the paper's loops need (their damping ratios are ≤ 1 %).
//! 2. The modes for which step 1 fails (a root left its pole's neighbourhood or became
//!    real at a large gain), or whose roots the certificate cannot resolve (two poles sent
//!    their roots to the same place; without the certificate, coincident roots), are
//!    recomputed by the Aberth–Ehrlich iteration on `p` with the other roots held fixed
//!    (O(m) per free root and sweep: [`RootMethod::Mixed`]), when they are at most a
//!    quarter of the modes; the new roots are paired with the freed modes' poles by
//!    `attach_poles`.
//! 3. If that fails too, Aberth–Ehrlich on all `2m` roots at once (O(m²) per sweep).
//!
//! # Certificate
//!
//! Steps 1–3 can only *propose* roots; completeness and accuracy are proven afterwards.
//! For distinct approximations `z₁ … z_{2m}` of the roots of the monic `p` of degree `2m`,
//! with the Weierstrass corrections `Wᵢ = p(zᵢ) / Π_{j≠i} (zᵢ − zⱼ)`,
//!
//! ```text
//! p(λ) = Πⱼ (λ − zⱼ) · (1 + Σᵢ Wᵢ / (λ − zᵢ))     (Lagrange interpolation at the zⱼ)
//! ```
//!
//! so the roots of `p` are the eigenvalues of `diag(z) − W 1ᵀ`, and by Gerschgorin's
//! theorem they lie in the union of the disks `|λ − zᵢ| ≤ 2m |Wᵢ|`, every connected
//! component of `k` disks holding exactly `k` roots (Braess–Hadeler; Carstensen 1991). A
//! disk that meets no other therefore holds exactly one eigenvalue: no root is missed and
//! none is counted twice, and its radius is a rigorous error bound. `Wᵢ` is evaluated as
//! `(zᵢ − πᵢ) f(zᵢ) · Π_{j≠i} (zᵢ − πⱼ)/(zᵢ − zⱼ)`, every root paired with a pole `πⱼ`
//! (the poles are the other factor of `p`), so that no product over- or underflows; an
//! upper bound of the rounding of every factor and sum is added before the radius is
//! formed (and the radius then doubled). Overlapping disks are merged, and each of their
//! roots gets the radius of the merged cluster. Cost O(m²), shared by conjugate pairs.
//!
//! What the certificate does not cover: the modal data `ω, b, c` themselves (the
//! eigenvalues are those of the loop *built from* the computed plant modes, as for the
//! dense route).

use faer::c64;

/// Most Newton steps per root before step 1 gives up on it.
const MAX_NEWTON_STEPS: usize = 60;

/// Most Aberth sweeps.
const MAX_ABERTH_SWEEPS: usize = 400;

/// One eigenvalue `λ = i·pole + offset` of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The reference pole `±ωₖ` (1/s): `λ` is measured from `i·pole`.
    pub pole: f64,
    /// `λ − i·pole` (1/s).
    pub offset: c64,
    /// The plant mode the reference pole belongs to.
    pub mode: usize,
    /// `true` for a deflated mode (`βₖ = 0`): `λ = ±iωₖ` exactly.
    pub deflated: bool,
}

impl Root {
    /// `λ` (1/s).
    pub fn value(&self) -> c64 {
        c64::new(self.offset.re, self.pole + self.offset.im)
    }

    /// `λ − iω` (1/s), accurate when `λ` is close to `iω`.
    pub fn minus_pole(&self, omega: f64) -> c64 {
        c64::new(self.offset.re, (self.pole - omega) + self.offset.im)
    }

    /// `λ² + ω²` (1/s²), accurate near either pole `±iω`.
    pub fn shifted_square(&self, omega: f64) -> c64 {
        self.minus_pole(omega) * self.minus_pole(-omega)
    }

    /// `λ² + ω² = (ω − pole)(ω + pole) + (2i·pole·δ + δ²)`: the constant part
    /// `2i·pole·δ + δ²` of this root, for [`Root::square_plus`].
    pub fn square_offset(&self) -> c64 {
        c64::new(0.0, 2.0 * self.pole) * self.offset + self.offset * self.offset
    }

    /// `λ² + ω²` from [`Root::square_offset`] (accurate near `±iω`, no cancellation).
    #[inline]
    pub fn square_plus(&self, e: c64, omega: f64) -> c64 {
        c64::new((omega - self.pole) * (omega + self.pole) + e.re, e.im)
    }

    fn conj(&self) -> Root {
        Root {
            pole: -self.pole,
            offset: self.offset.conj(),
            ..*self
        }
    }
}

/// How the roots were found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RootMethod {
    /// No feedback reaches any mode: all roots are the poles.
    Deflated,
    /// Newton from every pole.
    Newton,
    /// Newton from most poles, Aberth–Ehrlich for the roots Newton missed or could not
    /// resolve (the others held fixed).
    Mixed,
    /// Aberth–Ehrlich simultaneous iteration on all roots.
    Aberth,
}

/// All `2N` eigenvalues of the loop with their certified radii.
#[derive(Debug, Clone)]
pub struct SecularRoots {
    /// Every eigenvalue: conjugate pairs adjacent (`Im λ > 0` first), real ones once.
    pub roots: Vec<Root>,
    /// `|λ_true − λ| ≤ radii[k]` (1/s), with exactly one eigenvalue in each isolated disk
    /// (0 for a deflated mode).
    pub radii: Vec<f64>,
    /// Roots in clusters of overlapping disks (their radius is the cluster's).
    pub clustered: usize,
    /// How they were found.
    pub method: RootMethod,
}

/// The secular sums of one root: `S₀ = Σ βⱼ/Dⱼ`, `S₁ = Σ βⱼ/Dⱼ²` over the coupled modes
/// (`coupled`: their frequencies and weights, contiguous) other than the one at position
/// `skip`, `Dⱼ = λ² + ωⱼ²`.
fn sums(root: &Root, coupled: (&[f64], &[f64]), skip: usize) -> (c64, c64) {
    let e = root.square_offset();
    let (omegas, weights) = coupled;
    let ([a0], [a1]) = cauchy_sums(
        root.pole,
        e,
        &omegas[..skip],
        [&weights[..skip]],
        [&weights[..skip]],
    );
    let ([b0], [b1]) = cauchy_sums(
        root.pole,
        e,
        &omegas[skip + 1..],
        [&weights[skip + 1..]],
        [&weights[skip + 1..]],
    );
    (a0 + b0, a1 + b1)
}

/// The Cauchy sums of one root `λ = i·pole + δ` (`e` its [`Root::square_offset`]) over the
/// modes of `omegas`: `Σᵢ uᵢ / Dᵢ` for each `u` in `first` and `Σᵢ uᵢ / Dᵢ²` for each `u`
/// in `second`, `Dᵢ = λ² + ωᵢ²` formed as [`Root::square_plus`] does (no cancellation
/// near the pole). The O(m) kernel of every O(m²) stage of the structured route (Newton,
/// residues, initial coordinates); written on `LANES` independent accumulators so that
/// the compiler can keep several terms in flight (and in SIMD registers) at once.
#[inline]
pub(crate) fn cauchy_sums<const R: usize, const Q: usize>(
    pole: f64,
    e: c64,
    omegas: &[f64],
    first: [&[f64]; R],
    second: [&[f64]; Q],
) -> ([c64; R], [c64; Q]) {
    const LANES: usize = 4;
    let m = omegas.len();
    debug_assert!(first.iter().chain(&second).all(|u| u.len() == m));
    let mut f_re = [[0.0f64; LANES]; R];
    let mut f_im = [[0.0f64; LANES]; R];
    let mut s_re = [[0.0f64; LANES]; Q];
    let mut s_im = [[0.0f64; LANES]; Q];
    let full = m - m % LANES;
    let mut term = |i: usize, lane: usize| {
        let w = omegas[i];
        let (d_re, d_im) = ((w - pole) * (w + pole) + e.re, e.im);
        let scale = 1.0 / (d_re * d_re + d_im * d_im);
        let (re, im) = (d_re * scale, -d_im * scale);
        for r in 0..R {
            let u = first[r][i];
            f_re[r][lane] += u * re;
            f_im[r][lane] += u * im;
        }
        if Q > 0 {
            let (re2, im2) = (re * re - im * im, 2.0 * re * im);
            for q in 0..Q {
                let u = second[q][i];
                s_re[q][lane] += u * re2;
                s_im[q][lane] += u * im2;
            }
        }
    };
    for base in (0..full).step_by(LANES) {
        for lane in 0..LANES {
            term(base + lane, lane);
        }
    }
    for i in full..m {
        term(i, i - full);
    }
    let total = |re: &[f64; LANES], im: &[f64; LANES]| {
        c64::new(
            (re[0] + re[1]) + (re[2] + re[3]),
            (im[0] + im[1]) + (im[2] + im[3]),
        )
    };
    (
        std::array::from_fn(|r| total(&f_re[r], &f_im[r])),
        std::array::from_fn(|q| total(&s_re[q], &s_im[q])),
    )
}

/// `1/z` as `(re, im)`, without the overflow guards of a general complex division (the
/// secular sums stay far inside the range of `f64`).
#[inline]
pub(crate) fn reciprocal(z: c64) -> (f64, f64) {
    let scale = 1.0 / (z.re * z.re + z.im * z.im);
    (z.re * scale, -z.im * scale)
}

/// Newton on `Fₖ = Dₖ f` for the root leaving `iωₖ`; `None` when it does not converge
/// near that pole.
fn newton_from_pole(
    k: usize,
    position: usize,
    coupled: (&[f64], &[f64]),
    start: Option<c64>,
) -> Option<Root> {
    let omega = coupled.0[position];
    let beta = coupled.1[position];
    let mut root = Root {
        pole: omega,
        offset: c64::new(0.0, 0.0),
        mode: k,
        deflated: false,
    };
    root.offset = match start {
        Some(offset) => offset,
        None => {
            // First-order start: δ = −βₖ / (2 rₖ(iωₖ)).
            let (s0, _) = sums(&root, coupled, position);
            let lambda = root.value();
            let r = c64::new(1.0, 0.0) + lambda * s0;
            -(r.inv() * (0.5 * beta))
        }
    };
    // The root must stay in the upper half-plane's neighbourhood of its pole; whether two
    // poles sent their roots to the same place is for the certificate to find.
    let reach = omega;
    for _ in 0..MAX_NEWTON_STEPS {
        let lambda = root.value();
        let (s0, s1) = sums(&root, coupled, position);
        let dk = root.shifted_square(omega);
        let r = c64::new(1.0, 0.0) + lambda * s0;
        let f_value = dk * r + lambda * beta;
        // r′ = S₀ − 2λ² S₁; F′ = 2λ r + Dₖ r′ + βₖ.
        let r_prime = s0 - lambda * lambda * s1 * 2.0;
        let f_prime = lambda * r * 2.0 + dk * r_prime + c64::new(beta, 0.0);
        let step = f_value / f_prime;
        if !(step.re.is_finite() && step.im.is_finite()) {
            return None;
        }
        root.offset -= step;
        if root.offset.norm() > reach {
            return None;
        }
        if step.norm() <= 4.0 * f64::EPSILON * lambda.norm() {
            // (Quadratic convergence: the step just taken was at the rounding level.)
            return Some(root);
        }
    }
    None
}

/// `p(z)/p′(z)` for the monic `p` of the non-deflated modes,
/// `f / (f′ + f Σ 2z/Dⱼ)`, and whether `f(z)` is at its rounding level (the backward
/// error of `z` is then as small as the data allow).
fn newton_correction(z: c64, omegas: &[f64], weights: &[f64], active: &[usize]) -> (c64, bool) {
    let mut s0 = c64::new(0.0, 0.0);
    let mut s1 = c64::new(0.0, 0.0);
    let mut log_derivative = c64::new(0.0, 0.0);
    let mut size = 0.0;
    let z2 = z * z;
    for &j in active {
        let (re, im) = reciprocal(z2 + omegas[j] * omegas[j]);
        let inv = c64::new(re, im);
        let t = inv * weights[j];
        size += t.re.abs() + t.im.abs();
        s0 += t;
        s1 += t * inv;
        log_derivative += inv * 2.0;
    }
    let f = c64::new(1.0, 0.0) + z * s0;
    let f_prime = s0 - z2 * s1 * 2.0;
    // p/p′ = f / (f′ + f Σ 2z/Dⱼ), finite (0 at a root) wherever p′ ≠ 0.
    let denominator = f_prime + f * z * log_derivative;
    let (re, im) = reciprocal(denominator);
    let at_rounding =
        f.norm() <= 8.0 * (active.len() as f64 + 4.0) * f64::EPSILON * (1.0 + z.norm() * size);
    (f * c64::new(re, im), at_rounding)
}

/// The Aberth–Ehrlich iteration (Gauss–Seidel sweeps) on the approximations `z[i]`,
/// `i ∈ free`, of roots of `p`, started from their values (perturbed so that no two
/// coincide). The other entries of `z` are held fixed: they repel the free ones as in the
/// full iteration, which is then Newton's method on `p / Π_fixed (λ − zⱼ)` with the
/// Ehrlich correction for the free roots (implicit deflation). With every index free it is
/// the classical simultaneous iteration for all roots.
fn aberth(
    z: &mut [c64],
    free: &[usize],
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> Result<(), String> {
    let scale = omegas[*active.last().expect("active modes")];
    aberth_sweeps(z, free, scale, MAX_ABERTH_SWEEPS, |x| {
        newton_correction(x, omegas, weights, active)
    })
}

/// The sweeps of [`aberth`] for any polynomial: `correction(z)` gives `p(z)/p′(z)` and
/// whether `p(z)` is at its rounding level; `scale` sizes the starting perturbation of
/// roots near 0 (the secular equations' largest pole modulus, or the largest start).
pub(crate) fn aberth_sweeps(
    z: &mut [c64],
    free: &[usize],
    scale: f64,
    max_sweeps: usize,
    correction: impl Fn(c64) -> (c64, bool),
) -> Result<(), String> {
    for (rank, &i) in free.iter().enumerate() {
        // A small, asymmetric perturbation breaks ties and the real-axis symmetry.
        let angle = 2.0 * std::f64::consts::PI * (rank as f64 * 0.618_033_988_75).fract();
        let s = z[i];
        z[i] = s + c64::new(angle.cos(), angle.sin()) * (1e-7 * (s.norm() + 1e-3 * scale));
    }
    let mut done = vec![false; free.len()];
    for _ in 0..max_sweeps {
        let mut all = true;
        for (slot, &i) in free.iter().enumerate() {
            if done[slot] {
                continue;
            }
            let (n, at_rounding) = correction(z[i]);
            let (mut rre, mut rim) = (0.0, 0.0);
            let zi = z[i];
            for (j, zj) in z.iter().enumerate() {
                if j != i {
                    let (re, im) = reciprocal(zi - zj);
                    rre += re;
                    rim += im;
                }
            }
            let repulsion = c64::new(rre, rim);
            let step = n / (c64::new(1.0, 0.0) - n * repulsion);
            if !(step.re.is_finite() && step.im.is_finite()) {
                return Err("the Aberth iteration produced a non-finite step".into());
            }
            z[i] -= step;
            if at_rounding || step.norm_sqr() <= (4.0 * f64::EPSILON).powi(2) * z[i].norm_sqr() {
                done[slot] = true;
            } else {
                all = false;
            }
        }
        if all {
            return Ok(());
        }
    }
    Err(format!(
        "the Aberth iteration did not converge in {max_sweeps} sweeps"
    ))
}

/// Conjugate-symmetric form of a root set of a real polynomial: the roots with `Im > 0`,
/// each followed by its conjugate, then the real ones (those whose `|Im|` is at the
/// rounding level of their modulus, paired up by the symmetry of the set).
pub(crate) fn symmetrise(z: &[c64]) -> Result<Vec<c64>, String> {
    let tolerance = |x: &c64| 1e-9 * x.norm();
    let mut upper: Vec<c64> = z.iter().filter(|x| x.im > tolerance(x)).copied().collect();
    let lower = z.iter().filter(|x| x.im < -tolerance(x)).count();
    let mut real: Vec<c64> = z
        .iter()
        .filter(|x| x.im.abs() <= tolerance(x))
        .map(|x| c64::new(x.re, 0.0))
        .collect();
    if upper.len() != lower {
        return Err(format!(
            "the roots are not conjugate-symmetric ({} above the real axis, {lower} below)",
            upper.len()
        ));
    }
    upper.sort_by(|a, b| a.im.total_cmp(&b.im));
    real.sort_by(|a, b| a.re.total_cmp(&b.re));
    let mut out = Vec::with_capacity(z.len());
    for u in upper {
        out.push(u);
        out.push(u.conj());
    }
    out.extend(real);
    Ok(out)
}

/// Eigenvalues of `q″ + g b cᵀ q′ + Ω² q = 0` (ascending positive `omegas`), certified.
///
/// Errors (with a message) when the roots cannot be found or certified: repeated
/// frequencies among coupled modes, non-finite data, or a failed iteration. The caller
/// then has the dense route.
pub fn secular_roots(omegas: &[f64], b: &[f64], c: &[f64], g: f64) -> crate::Result<SecularRoots> {
    solve(omegas, b, c, g, true, None).map_err(numerical)
}

/// The stage of this module's failures.
pub const STAGE: &str = "closed-loop eigenvalues (secular equation)";

fn numerical(detail: String) -> crate::Error {
    crate::Error::Numerical {
        stage: STAGE,
        detail,
    }
}

/// [`secular_roots`] with its two options:
///
/// - `certified = false`: no certificate (radii 0): Newton from every pole (Aberth if it
///   fails), for a search that only proposes a gain and certifies its answer afterwards.
///   Two poles may have sent their roots to the same place: nothing is proven.
/// - `previous = Some((roots, previous_g))`: each Newton iteration starts from the offset
///   of the root of the same mode at the gain `previous_g`, scaled by `g / previous_g` (the
///   first-order dependence on the gain), a step or two from the answer when the gains are
///   close. The result is the same; only the start differs.
pub fn secular_roots_with(
    omegas: &[f64],
    b: &[f64],
    c: &[f64],
    g: f64,
    certified: bool,
    previous: Option<(&[Root], f64)>,
) -> crate::Result<SecularRoots> {
    solve(omegas, b, c, g, certified, previous).map_err(numerical)
}

fn solve(
    omegas: &[f64],
    b: &[f64],
    c: &[f64],
    g: f64,
    certified_only: bool,
    hint: Option<(&[Root], f64)>,
) -> Result<SecularRoots, String> {
    let n = omegas.len();
    if b.len() != n || c.len() != n {
        return Err(format!(
            "{n} frequencies but {} actuator and {} feedback entries",
            b.len(),
            c.len()
        ));
    }
    if !g.is_finite() || omegas.iter().chain(b).chain(c).any(|x| !x.is_finite()) {
        return Err("non-finite modal data or gain".into());
    }
    if omegas.iter().any(|w| *w <= 0.0) || omegas.windows(2).any(|w| w[1] < w[0]) {
        return Err("the plant frequencies must be positive and ascending".into());
    }
    let weights: Vec<f64> = (0..n).map(|k| g * b[k] * c[k]).collect();
    let active: Vec<usize> = (0..n).filter(|&k| weights[k] != 0.0).collect();
    if active.windows(2).any(|w| omegas[w[0]] == omegas[w[1]]) {
        return Err("repeated plant frequency among the modes the feedback couples".into());
    }
    let mut roots: Vec<Root> = Vec::with_capacity(2 * n);
    let mut radii: Vec<f64> = Vec::with_capacity(2 * n);
    for k in (0..n).filter(|&k| weights[k] == 0.0) {
        let root = Root {
            pole: omegas[k],
            offset: c64::new(0.0, 0.0),
            mode: k,
            deflated: true,
        };
        roots.push(root);
        roots.push(root.conj());
        radii.extend([0.0, 0.0]);
    }
    if active.is_empty() {
        return Ok(SecularRoots {
            roots,
            radii,
            clustered: 0,
            method: RootMethod::Deflated,
        });
    }
    // Step 1: Newton from every pole.
    let newton: Vec<Option<Root>> = {
        use rayon::prelude::*;
        // Continuation: the previous offsets of the roots that left each pole, scaled.
        let mut starts: Vec<Option<c64>> = vec![None; n];
        if let Some((previous, previous_g)) = hint {
            if previous_g > 0.0 && g > 0.0 {
                for r in previous {
                    if !r.deflated && r.pole > 0.0 && r.pole == omegas[r.mode] {
                        starts[r.mode] = Some(r.offset * (g / previous_g));
                    }
                }
            }
        }
        let coupled_omegas: Vec<f64> = active.iter().map(|&k| omegas[k]).collect();
        let coupled_weights: Vec<f64> = active.iter().map(|&k| weights[k]).collect();
        let coupled = (&coupled_omegas[..], &coupled_weights[..]);
        let solve =
            |(position, &k): (usize, &usize)| newton_from_pole(k, position, coupled, starts[k]);
        if active.len() >= 128 {
            active.par_iter().enumerate().map(solve).collect()
        } else {
            active.iter().enumerate().map(solve).collect()
        }
    };
    let pairs =
        |found: &[Root]| -> Vec<Root> { found.iter().flat_map(|r| [*r, r.conj()]).collect() };
    let mut failed: Vec<usize> = active
        .iter()
        .zip(&newton)
        .filter(|(_, r)| r.is_none())
        .map(|(&k, _)| k)
        .collect();
    let mut found: Vec<Root> = newton.into_iter().flatten().collect();
    if !certified_only {
        // Without the certificate, at least no two poles may have sent their roots to the
        // same place: such pairs are recomputed (a cheap sort instead of the O(m²) proof).
        let coincident = coincident_modes(&found);
        if !coincident.is_empty() {
            found.retain(|r| coincident.binary_search(&r.mode).is_err());
            failed.extend(coincident);
            failed.sort_unstable();
        }
    }
    // The deflated roots followed by `all`, the answer.
    let answer = |all: Vec<Root>, found_radii: Vec<f64>, clustered: usize, method| {
        let (mut roots, mut radii) = (roots.clone(), radii.clone());
        roots.extend(all);
        radii.extend(found_radii);
        SecularRoots {
            roots,
            radii,
            clustered,
            method,
        }
    };
    // Unproven roots (radii 0) without the certificate, else only isolated disks.
    let check = |all: Vec<Root>| -> std::result::Result<(Vec<Root>, Vec<f64>), Certificate> {
        if !certified_only {
            let zeros = vec![0.0; all.len()];
            return Ok((all, zeros));
        }
        let certificate = certify(&all, omegas, &weights, &active);
        if certificate.isolated() {
            Ok((all, certificate.radii))
        } else {
            Err(certificate)
        }
    };
    if failed.is_empty() {
        let all = pairs(&found);
        let modes: Vec<usize> = all.iter().map(|r| r.mode).collect();
        match check(all) {
            Ok((all, found_radii)) => return Ok(answer(all, found_radii, 0, RootMethod::Newton)),
            Err(certificate) => {
                // Recompute the modes whose roots the certificate could not resolve (two
                // poles that sent their roots to the same place, typically).
                let mut unresolved: Vec<usize> = modes
                    .iter()
                    .zip(&certificate.unresolved)
                    .filter(|(_, u)| **u)
                    .map(|(&k, _)| k)
                    .collect();
                unresolved.sort_unstable();
                unresolved.dedup();
                found.retain(|r| unresolved.binary_search(&r.mode).is_err());
                failed = unresolved;
            }
        }
    }
    // Step 2: Aberth–Ehrlich on the roots of the failed modes only, Newton's roots held
    // fixed (O(m) per root and sweep), when they are few.
    if !failed.is_empty() && 4 * failed.len() <= active.len() {
        let start = |k: usize| c64::new(-0.5 * weights[k], omegas[k]);
        let fixed = pairs(&found);
        let mut z: Vec<c64> = fixed.iter().map(Root::value).collect();
        z.extend(failed.iter().flat_map(|&k| [start(k), start(k).conj()]));
        let free: Vec<usize> = (fixed.len()..z.len()).collect();
        let recomputed = aberth(&mut z, &free, omegas, &weights, &active)
            .and_then(|()| symmetrise(&z[fixed.len()..]))
            .and_then(|free_roots| attach_poles(&free_roots, omegas, &failed));
        if let Ok(recomputed) = recomputed {
            let mut all = fixed;
            all.extend(recomputed);
            if let Ok((all, found_radii)) = check(all) {
                return Ok(answer(all, found_radii, 0, RootMethod::Mixed));
            }
        }
    }
    // Step 3: Aberth on all roots, from the perturbed first-order estimates.
    let mut z: Vec<c64> = active
        .iter()
        .flat_map(|&k| {
            let z = c64::new(-0.5 * weights[k], omegas[k]);
            [z, z.conj()]
        })
        .collect();
    let free: Vec<usize> = (0..z.len()).collect();
    aberth(&mut z, &free, omegas, &weights, &active)?;
    let all = attach_poles(&symmetrise(&z)?, omegas, &active)?;
    let (found_radii, clustered) = if certified_only {
        let certificate = certify(&all, omegas, &weights, &active);
        if let Some(error) = certificate.error {
            return Err(error);
        }
        (certificate.radii, certificate.clustered)
    } else {
        (vec![0.0; all.len()], 0)
    };
    Ok(answer(all, found_radii, clustered, RootMethod::Aberth))
}

/// The modes (sorted) of the roots in `found` that coincide with another one to `1e-9` of
/// their modulus: Newton from two poles converged to the same root.
fn coincident_modes(found: &[Root]) -> Vec<usize> {
    let mut order: Vec<(c64, usize)> = found.iter().map(|r| (r.value(), r.mode)).collect();
    order.sort_by(|a, b| a.0.im.total_cmp(&b.0.im));
    let mut modes = Vec::new();
    for (a, &(z, k)) in order.iter().enumerate() {
        let tolerance = 1e-9 * z.norm();
        for &(w, l) in &order[a + 1..] {
            if w.im - z.im > tolerance {
                break;
            }
            if (w - z).norm() <= tolerance {
                modes.extend([k, l]);
            }
        }
    }
    modes.sort_unstable();
    modes.dedup();
    modes
}

/// Pairs every root of the conjugate-symmetric set `z` (as [`symmetrise`] orders it: each
/// root with `Im > 0` followed by its conjugate, then the real ones) with a pole of the
/// modes `modes` (ascending frequencies), a bijection onto `{±iωₖ : k ∈ modes}`, and stores
/// it as an offset from that pole.
///
/// With `u` roots above the real axis and `m` modes, `d = m − u` modes have sent their
/// pair of roots to the real axis. The upper roots go, in order of their imaginary parts,
/// to the poles `+iωₖ` of an increasing choice of `u` of the modes, the one with the
/// least total distance `Σ |zᵢ − iωₖ|` (dynamic programming over the `d` skipped modes,
/// `O(m d)`); each conjugate to `−iωₖ`. The real roots (by increasing `|λ|`) go in twos to
/// the skipped modes (by increasing `ω`). Every pairing gives the same roots; this one keeps
/// each root near its pole, so that the offsets stay small and the continuation in the gain
/// starts each mode from its own root.
fn attach_poles(z: &[c64], omegas: &[f64], modes: &[usize]) -> Result<Vec<Root>, String> {
    let upper: Vec<c64> = z.iter().copied().filter(|x| x.im > 0.0).collect();
    let mut real: Vec<c64> = z.iter().copied().filter(|x| x.im == 0.0).collect();
    let (u, m) = (upper.len(), modes.len());
    if u > m || real.len() != 2 * (m - u) || z.len() != 2 * m {
        return Err(format!(
            "{} roots ({u} above the real axis, {} on it) for {m} modes",
            z.len(),
            real.len()
        ));
    }
    let d = m - u;
    // assigned[i] = index into `modes` of upper root i.
    let mut assigned: Vec<usize> = (0..u).collect();
    if d > 0 {
        let cost = |i: usize, t: usize| (upper[i] - c64::new(0.0, omegas[modes[t]])).norm();
        let width = d + 1;
        // best[i][s]: least cost of the first i upper roots on the first i + s modes;
        // took[i][s]: whether mode i + s − 1 took root i − 1 (else it was skipped).
        let mut best = vec![f64::INFINITY; (u + 1) * width];
        let mut took = vec![false; (u + 1) * width];
        best[0] = 0.0;
        for i in 0..=u {
            for sk in 0..=d {
                let here = best[i * width + sk];
                if !here.is_finite() {
                    continue;
                }
                let t = i + sk;
                if t >= m {
                    continue;
                }
                if i < u {
                    let next = here + cost(i, t);
                    let slot = (i + 1) * width + sk;
                    if next < best[slot] {
                        best[slot] = next;
                        took[slot] = true;
                    }
                }
                if sk < d {
                    let slot = i * width + sk + 1;
                    if here < best[slot] {
                        best[slot] = here;
                        took[slot] = false;
                    }
                }
            }
        }
        let (mut i, mut sk) = (u, d);
        while i + sk > 0 {
            if took[i * width + sk] {
                i -= 1;
                assigned[i] = i + sk;
            } else {
                sk -= 1;
            }
        }
    }
    let mut used = vec![false; m];
    let mut roots = Vec::with_capacity(z.len());
    for (i, &t) in assigned.iter().enumerate() {
        used[t] = true;
        let k = modes[t];
        let pole = omegas[k];
        let root = Root {
            pole,
            offset: c64::new(upper[i].re, upper[i].im - pole),
            mode: k,
            deflated: false,
        };
        roots.push(root);
        roots.push(root.conj());
    }
    real.sort_by(|a, b| a.re.abs().total_cmp(&b.re.abs()));
    let skipped = (0..m).filter(|&t| !used[t]).map(|t| modes[t]);
    for (pair, k) in real.chunks(2).zip(skipped) {
        for (x, pole) in pair.iter().zip([omegas[k], -omegas[k]]) {
            roots.push(Root {
                pole,
                offset: c64::new(x.re, -pole),
                mode: k,
                deflated: false,
            });
        }
    }
    Ok(roots)
}

/// The certificate of a root set.
struct Certificate {
    /// Certified radius of every root (a cluster's radius for its members).
    radii: Vec<f64>,
    /// Whether each root's own disk reaches halfway to its nearest neighbour: the roots to
    /// recompute when the set is not certified.
    unresolved: Vec<bool>,
    /// How many roots are in clusters.
    clustered: usize,
    /// Why the certificate fails outright (a non-finite enclosure: coincident roots).
    error: Option<String>,
}

impl Certificate {
    /// Every root in its own disk.
    fn isolated(&self) -> bool {
        self.error.is_none() && self.clustered == 0
    }
}

/// Certified radii of the roots `all` (each paired with its reference pole, the poles a
/// bijection onto `{±iωₖ : k active}`), and which roots are in clusters.
fn certify(all: &[Root], omegas: &[f64], weights: &[f64], active: &[usize]) -> Certificate {
    use rayon::prelude::*;
    let count = all.len();
    // A non-real root directly followed by its conjugate (as every routine here stores
    // them) shares its correction, conjugated: compute the first of each pair only.
    let is_pair = |i: usize| {
        i + 1 < count
            && all[i].value().im > 0.0
            && all[i + 1].pole == -all[i].pole
            && all[i + 1].offset == all[i].offset.conj()
    };
    let mut representatives = Vec::with_capacity(count);
    let mut i = 0;
    while i < count {
        representatives.push(i);
        i += if is_pair(i) { 2 } else { 1 };
    }
    let disk = |i: usize| disk_of(i, all, omegas, weights, active);
    let disks: Vec<(f64, f64)> = if count >= 256 {
        representatives.par_iter().map(|&i| disk(i)).collect()
    } else {
        representatives.iter().map(|&i| disk(i)).collect()
    };
    let mut radii = vec![0.0; count];
    let mut nearest = vec![f64::INFINITY; count];
    let mut error = None;
    for (&i, &(radius, near)) in representatives.iter().zip(&disks) {
        if !radius.is_finite() && error.is_none() {
            error = Some(format!(
                "the enclosure of the eigenvalue {:?} is not finite (coincident roots)",
                all[i].value()
            ));
        }
        radii[i] = radius;
        nearest[i] = near;
        if is_pair(i) {
            radii[i + 1] = radius;
            nearest[i + 1] = near;
        }
    }
    // A root whose own disk reaches halfway to its nearest neighbour is not resolved from
    // it (an innocent root inside a far larger disk of another root is).
    let unresolved: Vec<bool> = (0..count).map(|i| 2.0 * radii[i] >= nearest[i]).collect();
    // Isolated disks hold one root each; overlapping ones are merged into clusters.
    let largest = radii.iter().copied().fold(0.0, f64::max);
    let suspects: Vec<usize> = (0..count)
        .filter(|&i| radii[i] + largest >= nearest[i])
        .collect();
    if suspects.is_empty() {
        return Certificate {
            radii,
            unresolved,
            clustered: 0,
            error,
        };
    }
    // Union–find over overlapping pairs among the suspects (an isolated disk meets none).
    let mut parent: Vec<usize> = (0..count).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    // Sweep in the order of the imaginary parts: a pair can only overlap when their
    // imaginary parts are closer than the two radii.
    let mut sorted = suspects.clone();
    sorted.sort_by(|&a, &b| all[a].value().im.total_cmp(&all[b].value().im));
    let reach = suspects.iter().map(|&i| radii[i]).fold(0.0, f64::max);
    let distance_sq = |i: usize, j: usize| (all[i].value() - all[j].value()).norm_sqr();
    for (a, &i) in sorted.iter().enumerate() {
        let zi = all[i].value();
        for &j in &sorted[a + 1..] {
            if all[j].value().im - zi.im > radii[i] + reach {
                break;
            }
            let sum = radii[i] + radii[j];
            if distance_sq(i, j) <= sum * sum {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                parent[ri] = rj;
            }
        }
    }
    let mut clustered = 0;
    let mut cluster_radius = radii.clone();
    let mut groups: Vec<(usize, usize)> = suspects
        .iter()
        .map(|&i| (find(&mut parent, i), i))
        .collect();
    groups.sort_unstable();
    for group in groups.chunk_by(|a, b| a.0 == b.0) {
        if group.len() < 2 {
            continue;
        }
        clustered += group.len();
        let members: Vec<usize> = group.iter().map(|&(_, i)| i).collect();
        if members.len() <= 64 {
            // Every member lies within (distance to zᵢ + its radius) of zᵢ.
            for &i in &members {
                cluster_radius[i] = members
                    .iter()
                    .map(|&j| distance_sq(i, j).sqrt() + radii[j] + radii[i])
                    .fold(0.0, f64::max);
            }
        } else {
            // Through one member c: |zᵢ − zⱼ| + rⱼ ≤ |zᵢ − c| + max_j (|c − zⱼ| + rⱼ).
            let c = members[0];
            let spread = members
                .iter()
                .map(|&j| distance_sq(c, j).sqrt() + radii[j])
                .fold(0.0, f64::max);
            for &i in &members {
                cluster_radius[i] = distance_sq(i, c).sqrt() + spread + radii[i];
            }
        }
    }
    Certificate {
        radii: cluster_radius,
        unresolved,
        clustered,
        error,
    }
}

/// The Gerschgorin radius `2 · (2m) · |Wᵢ|` (upper bound, rounding included, doubled) of
/// root `i`, and its distance to the nearest other root.
fn disk_of(
    i: usize,
    all: &[Root],
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> (f64, f64) {
    let eps = f64::EPSILON;
    let count = all.len();
    let zi = all[i];
    let lambda = zi.value();
    let lambda_norm = lambda.norm();
    // gᵢ = (zᵢ − πᵢ) f(zᵢ) = δ + λ Σⱼ βⱼ δ / Dⱼ, the own pole's term simplified to
    // λ βⱼ / (λ ∓ iωⱼ).
    let delta = zi.offset;
    let e = zi.square_offset();
    let (mut sre, mut sim) = (0.0, 0.0);
    let mut sum_error = 0.0;
    for &j in active {
        let w = omegas[j];
        let (factor, d) = if j == zi.mode {
            let d = zi.minus_pole(-zi.pole);
            (c64::new(1.0, 0.0), d)
        } else {
            (delta, zi.square_plus(e, w))
        };
        let (re, im) = reciprocal(d);
        let t = lambda * factor * c64::new(re * weights[j], im * weights[j]);
        sre += t.re;
        sim += t.im;
        // Relative rounding of λ ∓ iωⱼ (differences of magnitudes ≤ |λ| + ωⱼ), of the
        // square, the products and the reciprocal; |D| ≥ max(|Re D|, |Im D|).
        let d_floor = d.re.abs().max(d.im.abs());
        let d_size = if j == zi.mode {
            lambda_norm + w
        } else {
            (lambda_norm + w) * (lambda_norm + w)
        };
        let t_size = t.re.abs() + t.im.abs();
        sum_error += t_size * (16.0 + 4.0 * d_size / d_floor);
    }
    let sum = c64::new(sre, sim);
    let g_value = delta + sum;
    let terms = active.len() as f64 + 4.0;
    let g_error = eps * (sum_error + terms * (delta.norm() + sum_error / 16.0 + sum.norm()));
    // Π_{j≠i} (zᵢ − πⱼ)/(zᵢ − zⱼ), rescaled to stay in range; two interleaved partial
    // products (even and odd j) so that consecutive factors do not wait for each other.
    let mut partial = [(1.0f64, 0.0f64, 0i64); 2];
    let mut product_error = 0.0;
    let mut nearest_sq = f64::INFINITY;
    let delta_size = delta.re.abs() + delta.im.abs();
    for (j, zj) in all.iter().enumerate() {
        if j == i {
            continue;
        }
        let dp = zi.pole - zj.pole;
        let (nre, nim) = (delta.re, delta.im + dp);
        let (dre, dim) = (delta.re - zj.offset.re, (delta.im - zj.offset.im) + dp);
        let dd = dre * dre + dim * dim;
        nearest_sq = nearest_sq.min(dd);
        // n/d = n conj(d) / |d|².
        let inverse = 1.0 / dd;
        let qre = (nre * dre + nim * dim) * inverse;
        let qim = (nim * dre - nre * dim) * inverse;
        let (pre, pim, exponent) = &mut partial[j & 1];
        let (a, b) = (*pre * qre - *pim * qim, *pre * qim + *pim * qre);
        *pre = a;
        *pim = b;
        // Relative rounding of the factor: 13 roundings of the products, sums and the
        // reciprocal, and those of n and d, relative to their sizes (one division for
        // both: a/x + b/y = (a y + b x)/(x y)).
        let n_floor = nre.abs().max(nim.abs());
        let d_floor = dre.abs().max(dim.abs());
        let offset_size = zj.offset.re.abs() + zj.offset.im.abs();
        let (n_size, d_size) = (delta_size + dp.abs(), delta_size + offset_size + dp.abs());
        product_error += 13.0 + 2.0 * (n_size * d_floor + d_size * n_floor) / (n_floor * d_floor);
        if j % 64 < 2 {
            rescale(pre, pim, exponent);
        }
    }
    for (pre, pim, exponent) in &mut partial {
        rescale(pre, pim, exponent);
    }
    let [(re0, im0, e0), (re1, im1, e1)] = partial;
    let (mut pre, mut pim) = (re0 * re1 - im0 * im1, re0 * im1 + im0 * re1);
    product_error += 2.0; // the joining product
    let mut exponent = e0 + e1;
    rescale(&mut pre, &mut pim, &mut exponent);
    let magnitude = (g_value.norm() + g_error)
        * (pre * pre + pim * pim).sqrt()
        * (1.0 + eps * product_error + 1e-12)
        * 2f64.powi(exponent.clamp(-2000, 2000) as i32);
    let radius = 2.0 * count as f64 * magnitude * 2.0;
    (
        if radius.is_nan() {
            f64::INFINITY
        } else {
            radius
        },
        nearest_sq.sqrt(),
    )
}

/// Keeps a running product near 1 in magnitude, the power of two kept in `exponent`.
pub(crate) fn rescale(re: &mut f64, im: &mut f64, exponent: &mut i64) {
    let magnitude = re.abs().max(im.abs());
    if magnitude == 0.0 || !magnitude.is_finite() {
        return;
    }
    let e = magnitude.log2().round() as i64;
    if e.abs() > 64 {
        let scale = 2f64.powi(-e as i32);
        *re *= scale;
        *im *= scale;
        *exponent += e;
    }
}

#[cfg(test)]
mod tests;
