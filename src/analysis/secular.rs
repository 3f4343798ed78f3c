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
//! 2. If step 1 fails (a root left its pole's neighbourhood, two poles sent their roots to
//!    the same place, or roots became real at a large gain), the Aberth–Ehrlich
//!    simultaneous iteration on `p` finds all `2m` roots at once (O(m²) per sweep).
//!
//! # Certificate
//!
//! Step 1 or 2 can only *propose* roots; completeness and accuracy are proven afterwards.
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
    /// Aberth–Ehrlich simultaneous iteration.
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

/// The secular sums of one root: `S₀ = Σ βⱼ/Dⱼ`, `S₁ = Σ βⱼ/Dⱼ²` over the modes `j` other
/// than `skip`, `Dⱼ = λ² + ωⱼ²`.
fn sums(root: &Root, omegas: &[f64], weights: &[f64], active: &[usize], skip: usize) -> (c64, c64) {
    let (mut s0re, mut s0im, mut s1re, mut s1im) = (0.0, 0.0, 0.0, 0.0);
    let e = root.square_offset();
    for &j in active {
        if j == skip {
            continue;
        }
        let d = root.square_plus(e, omegas[j]);
        let (re, im) = reciprocal(d);
        let (tre, tim) = (re * weights[j], im * weights[j]);
        s0re += tre;
        s0im += tim;
        s1re += tre * re - tim * im;
        s1im += tre * im + tim * re;
    }
    (c64::new(s0re, s0im), c64::new(s1re, s1im))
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
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
    start: Option<c64>,
) -> Option<Root> {
    let omega = omegas[k];
    let beta = weights[k];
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
            let (s0, _) = sums(&root, omegas, weights, active, k);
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
        let (s0, s1) = sums(&root, omegas, weights, active, k);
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

/// All roots of `p` by the Aberth–Ehrlich iteration (Gauss–Seidel sweeps), started from
/// `start` (perturbed so that no two coincide); returned in conjugate-symmetric form.
fn aberth(
    start: &[c64],
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> Result<Vec<c64>, String> {
    let count = start.len();
    let scale = omegas[*active.last().expect("active modes")];
    let mut z: Vec<c64> = start
        .iter()
        .enumerate()
        .map(|(i, s)| {
            // A small, asymmetric perturbation breaks ties and the real-axis symmetry.
            let angle = 2.0 * std::f64::consts::PI * (i as f64 * 0.618_033_988_75).fract();
            *s + c64::new(angle.cos(), angle.sin()) * (1e-7 * (s.norm() + 1e-3 * scale))
        })
        .collect();
    let mut done = vec![false; count];
    for _ in 0..MAX_ABERTH_SWEEPS {
        let mut all = true;
        for i in 0..count {
            if done[i] {
                continue;
            }
            let (n, at_rounding) = newton_correction(z[i], omegas, weights, active);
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
                done[i] = true;
            } else {
                all = false;
            }
        }
        if all {
            return symmetrise(&z);
        }
    }
    Err(format!(
        "the Aberth iteration did not converge in {MAX_ABERTH_SWEEPS} sweeps"
    ))
}

/// Conjugate-symmetric form of a root set of a real polynomial: the roots with `Im > 0`,
/// each followed by its conjugate, then the real ones (those whose `|Im|` is at the
/// rounding level of their modulus, paired up by the symmetry of the set).
fn symmetrise(z: &[c64]) -> Result<Vec<c64>, String> {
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
pub fn secular_roots(omegas: &[f64], b: &[f64], c: &[f64], g: f64) -> Result<SecularRoots, String> {
    solve(omegas, b, c, g, true, None)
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
) -> Result<SecularRoots, String> {
    solve(omegas, b, c, g, certified, previous)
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
    let newton: Option<Vec<Root>> = {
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
        let solve = |&k: &usize| newton_from_pole(k, omegas, &weights, &active, starts[k]);
        if active.len() >= 128 {
            active.par_iter().map(solve).collect()
        } else {
            active.iter().map(solve).collect()
        }
    };
    let mut method = RootMethod::Newton;
    if !certified_only {
        if let Some(upper) = &newton {
            let all: Vec<Root> = upper.iter().flat_map(|r| [*r, r.conj()]).collect();
            radii.extend(std::iter::repeat_n(0.0, all.len()));
            roots.extend(all);
            return Ok(SecularRoots {
                roots,
                radii,
                clustered: 0,
                method,
            });
        }
    }
    let mut certified = newton.and_then(|upper| {
        let all: Vec<Root> = upper.iter().flat_map(|r| [*r, r.conj()]).collect();
        let result = certify(&all, omegas, &weights, &active);
        result
            .ok()
            .filter(|(_, clustered)| *clustered == 0)
            .map(|(radii, clustered)| (all, radii, clustered))
    });
    if certified.is_none() {
        // Step 2: Aberth from the perturbed first-order estimates.
        method = RootMethod::Aberth;
        let start: Vec<c64> = active
            .iter()
            .flat_map(|&k| {
                let z = c64::new(-0.5 * weights[k], omegas[k]);
                [z, z.conj()]
            })
            .collect();
        let z = aberth(&start, omegas, &weights, &active)?;
        let all = attach_poles(&z, omegas, &active);
        let (radii, clustered) = if certified_only {
            certify(&all, omegas, &weights, &active)?
        } else {
            (vec![0.0; all.len()], 0)
        };
        certified = Some((all, radii, clustered));
    }
    let (all, found_radii, clustered) = certified.expect("certified or returned");
    roots.extend(all);
    radii.extend(found_radii);
    Ok(SecularRoots {
        roots,
        radii,
        clustered,
        method,
    })
}

/// Pairs every root with a pole (a bijection onto `{±iωₖ}`, both sorted by imaginary part)
/// and stores it as an offset from that pole.
fn attach_poles(z: &[c64], omegas: &[f64], active: &[usize]) -> Vec<Root> {
    let mut poles: Vec<(f64, usize)> = active
        .iter()
        .flat_map(|&k| [(omegas[k], k), (-omegas[k], k)])
        .collect();
    poles.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut order: Vec<usize> = (0..z.len()).collect();
    order.sort_by(|&a, &b| {
        z[a].im
            .total_cmp(&z[b].im)
            .then(z[a].re.total_cmp(&z[b].re))
    });
    let mut roots = vec![
        Root {
            pole: 0.0,
            offset: c64::new(0.0, 0.0),
            mode: 0,
            deflated: false
        };
        z.len()
    ];
    for (rank, &i) in order.iter().enumerate() {
        let (pole, mode) = poles[rank];
        roots[i] = Root {
            pole,
            offset: c64::new(z[i].re, z[i].im - pole),
            mode,
            deflated: false,
        };
    }
    roots
}

/// Certified radii of the roots `all` (each paired with its reference pole, the poles a
/// bijection onto `{±iωₖ : k active}`), and the number of roots in clusters.
fn certify(
    all: &[Root],
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> Result<(Vec<f64>, usize), String> {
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
    for (&i, &(radius, near)) in representatives.iter().zip(&disks) {
        if !radius.is_finite() {
            return Err(format!(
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
    // Isolated disks hold one root each; overlapping ones are merged into clusters.
    let largest = radii.iter().copied().fold(0.0, f64::max);
    let suspects: Vec<usize> = (0..count)
        .filter(|&i| radii[i] + largest >= nearest[i])
        .collect();
    if suspects.is_empty() {
        return Ok((radii, 0));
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
    for (a, &i) in suspects.iter().enumerate() {
        for &j in &suspects[a + 1..] {
            let distance = (all[i].value() - all[j].value()).norm();
            if distance <= radii[i] + radii[j] {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                parent[ri] = rj;
            }
        }
    }
    let mut clustered = 0;
    let mut cluster_radius = radii.clone();
    for &i in &suspects {
        let members: Vec<usize> = suspects
            .iter()
            .copied()
            .filter(|&j| find(&mut parent, j) == find(&mut parent, i))
            .collect();
        if members.len() > 1 {
            clustered += 1;
            // Every member lies within (distance to zᵢ + its radius) of zᵢ.
            cluster_radius[i] = members
                .iter()
                .map(|&j| (all[i].value() - all[j].value()).norm() + radii[j] + radii[i])
                .fold(0.0, f64::max);
        }
    }
    Ok((cluster_radius, clustered))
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
    // Π_{j≠i} (zᵢ − πⱼ)/(zᵢ − zⱼ), rescaled to stay in range.
    let (mut pre, mut pim) = (1.0f64, 0.0f64);
    let mut exponent = 0i64;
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
        let qre = (nre * dre + nim * dim) / dd;
        let qim = (nim * dre - nre * dim) / dd;
        let (a, b) = (pre * qre - pim * qim, pre * qim + pim * qre);
        pre = a;
        pim = b;
        let n_floor = nre.abs().max(nim.abs());
        let d_floor = dre.abs().max(dim.abs());
        let offset_size = zj.offset.re.abs() + zj.offset.im.abs();
        product_error += 12.0
            + 2.0 * (delta_size + dp.abs()) / n_floor
            + 2.0 * (delta_size + offset_size + dp.abs()) / d_floor;
        if j % 32 == 0 {
            rescale(&mut pre, &mut pim, &mut exponent);
        }
    }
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
fn rescale(re: &mut f64, im: &mut f64, exponent: &mut i64) {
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
mod tests {
    use super::*;

    #[test]
    fn one_mode_is_the_damped_oscillator() {
        // λ² + g b² λ + ω² = 0.
        for (omega, b, g) in [
            (3.0, 0.5, 0.1),
            (1e4, 2e3, 8e-5),
            (2.0, 1.0, 3.0),
            (1.0, 1.0, 1.9),
        ] {
            let roots = secular_roots(&[omega], &[b], &[b], g).unwrap();
            let beta = g * b * b;
            let disc = beta * beta - 4.0 * omega * omega;
            let exact = if disc < 0.0 {
                [
                    c64::new(-beta / 2.0, (-disc).sqrt() / 2.0),
                    c64::new(-beta / 2.0, -(-disc).sqrt() / 2.0),
                ]
            } else {
                [
                    c64::new((-beta + disc.sqrt()) / 2.0, 0.0),
                    c64::new((-beta - disc.sqrt()) / 2.0, 0.0),
                ]
            };
            for e in exact {
                let best = roots
                    .roots
                    .iter()
                    .zip(&roots.radii)
                    .map(|(r, radius)| ((r.value() - e).norm(), *radius))
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .unwrap();
                assert!(best.0 <= 1e-13 * omega, "{omega} {b} {g}: {best:?}");
                assert!(best.0 <= best.1, "not enclosed: {best:?}");
            }
        }
    }

    #[test]
    fn overdamped_mode_goes_through_aberth() {
        let roots = secular_roots(&[1.0, 5.0], &[1.0, 0.3], &[1.0, 0.3], 20.0).unwrap();
        assert_eq!(roots.method, RootMethod::Aberth);
        assert_eq!(roots.roots.len(), 4);
        assert!(roots.roots.iter().filter(|r| r.value().im == 0.0).count() >= 2);
    }
}
