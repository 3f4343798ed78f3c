//! Finding the roots: Newton from every pole, Aberth–Ehrlich for the roots Newton missed,
//! the attachment of every root to a pole, and the entry points [`secular_roots`] and
//! [`secular_roots_with`].

use faer::c64;

use super::certificate::{certify, Certificate};
use super::error::{AberthError, SecularError};
use super::kernels::{aberth_sweeps, cauchy_sums, reciprocal, symmetrise};
use super::roots::{Root, RootMethod, SecularRoots};
use super::skeleton::{search, Certified, Secular, Step};

/// Most Newton steps per root before step 1 gives up on it.
pub(super) const MAX_NEWTON_STEPS: usize = 60;

/// Most Aberth sweeps.
pub(super) const MAX_ABERTH_SWEEPS: usize = 400;

/// The secular sums of one root: `S₀ = Σ βⱼ/Dⱼ`, `S₁ = Σ βⱼ/Dⱼ²` over the coupled modes
/// (`coupled`: their frequencies and weights, contiguous) other than the one at position
/// `skip`, `Dⱼ = λ² + ωⱼ²`.
pub(super) fn sums(root: &Root, coupled: (&[f64], &[f64]), skip: usize) -> (c64, c64) {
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

/// Newton on `Fₖ = Dₖ f` for the root leaving `iωₖ`; `None` when it does not converge
/// near that pole.
pub(super) fn newton_from_pole(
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
pub(super) fn newton_correction(
    z: c64,
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> (c64, bool) {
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
pub(super) fn aberth(
    z: &mut [c64],
    free: &[usize],
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> Result<(), AberthError> {
    let scale = omegas[*active.last().expect("active modes")];
    aberth_sweeps(z, free, scale, MAX_ABERTH_SWEEPS, |x| {
        newton_correction(x, omegas, weights, active)
    })
}

/// Eigenvalues of `q″ + g b cᵀ q′ + Ω² q = 0` (ascending positive `omegas`), certified.
///
/// Errors (with a message) when the roots cannot be found or certified: repeated
/// frequencies among coupled modes, non-finite data, or a failed iteration. The caller
/// then has the dense route. (The tests' shorthand for [`secular_roots_with`], certified.)
#[cfg(test)]
pub(crate) fn secular_roots(
    omegas: &[f64],
    b: &[f64],
    c: &[f64],
    g: f64,
) -> crate::Result<SecularRoots> {
    solve(omegas, b, c, g, true, None).map_err(numerical)
}

/// The stage of this module's failures.
pub const STAGE: &str = "closed-loop eigenvalues (secular equation)";

pub(super) fn numerical(error: SecularError) -> crate::Error {
    crate::Error::Numerical {
        stage: STAGE,
        detail: error.to_string(),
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

pub(super) fn solve(
    omegas: &[f64],
    b: &[f64],
    c: &[f64],
    g: f64,
    certified_only: bool,
    hint: Option<(&[Root], f64)>,
) -> Result<SecularRoots, SecularError> {
    let n = omegas.len();
    if b.len() != n || c.len() != n {
        return Err(SecularError::Lengths {
            frequencies: n,
            actuator: b.len(),
            feedback: c.len(),
        });
    }
    if !g.is_finite() || omegas.iter().chain(b).chain(c).any(|x| !x.is_finite()) {
        return Err(SecularError::NonFinite);
    }
    if omegas.iter().any(|w| *w <= 0.0) || omegas.windows(2).any(|w| w[1] < w[0]) {
        return Err(SecularError::Frequencies);
    }
    let weights: Vec<f64> = (0..n).map(|k| g * b[k] * c[k]).collect();
    let active: Vec<usize> = (0..n).filter(|&k| weights[k] != 0.0).collect();
    if active.windows(2).any(|w| omegas[w[0]] == omegas[w[1]]) {
        return Err(SecularError::Repeated);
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
    let solver = RealPoles {
        omegas,
        weights: &weights,
        coupled_omegas: active.iter().map(|&k| omegas[k]).collect(),
        coupled_weights: active.iter().map(|&k| weights[k]).collect(),
        active: &active,
        starts,
        certified: certified_only,
    };
    let ((all, found_radii, clustered), step) = search(&solver)?;
    roots.extend(all);
    radii.extend(found_radii);
    Ok(SecularRoots {
        roots,
        radii,
        clustered,
        method: match step {
            Step::Newton => RootMethod::Newton,
            Step::Mixed => RootMethod::Mixed,
            Step::Aberth => RootMethod::Aberth,
        },
    })
}

/// The real-pole secular equation as the [`search`] sees it: the coupled (`active`) modes,
/// their weights `βₖ = g bₖ cₖ`, the continuation's starts, and whether to certify.
struct RealPoles<'a> {
    omegas: &'a [f64],
    weights: &'a [f64],
    /// Frequencies and weights of the active modes, contiguous (Newton's sums).
    coupled_omegas: Vec<f64>,
    coupled_weights: Vec<f64>,
    active: &'a [usize],
    /// Newton's start offset per mode (`None`: the first-order estimate).
    starts: Vec<Option<c64>>,
    certified: bool,
}

impl RealPoles<'_> {
    /// The first-order estimate `−βₖ/2 + iωₖ` of the root leaving mode `k`'s pole.
    fn first_order(&self, k: usize) -> c64 {
        c64::new(-0.5 * self.weights[k], self.omegas[k])
    }
}

impl Secular for RealPoles<'_> {
    type Root = Root;
    /// The modes of the roots and their certificate.
    type Rejected = (Vec<usize>, Certificate);
    type Error = SecularError;

    fn keys(&self) -> &[usize] {
        self.active
    }

    fn newton(&self, position: usize, k: usize) -> Option<Root> {
        let coupled = (&self.coupled_omegas[..], &self.coupled_weights[..]);
        newton_from_pole(k, position, coupled, self.starts[k])
    }

    fn key(&self, root: &Root) -> usize {
        root.mode
    }

    /// Without the certificate, at least no two poles may have sent their roots to the
    /// same place: such pairs are recomputed (a cheap sort instead of the O(m²) proof).
    fn coincident(&self, found: &[Root]) -> Vec<usize> {
        if self.certified {
            Vec::new()
        } else {
            coincident_modes(found)
        }
    }

    fn with_conjugates(&self, found: &[Root]) -> Vec<Root> {
        found.iter().flat_map(|r| [*r, r.conj()]).collect()
    }

    fn value(&self, root: &Root) -> c64 {
        root.value()
    }

    fn restart(&self, bad: &[usize]) -> (Vec<c64>, Vec<usize>) {
        let z = bad
            .iter()
            .flat_map(|&k| [self.first_order(k), self.first_order(k).conj()])
            .collect();
        (z, bad.to_vec())
    }

    /// From the perturbed first-order estimates (not Newton's roots).
    fn start_all(&self, _found: &[Root]) -> (Vec<c64>, Vec<usize>) {
        let z = self
            .active
            .iter()
            .flat_map(|&k| {
                let z = self.first_order(k);
                [z, z.conj()]
            })
            .collect();
        (z, self.active.to_vec())
    }

    fn aberth(&self, z: &mut [c64], free: &[usize]) -> Result<(), SecularError> {
        Ok(aberth(z, free, self.omegas, self.weights, self.active)?)
    }

    fn pair(&self, z: &[c64]) -> Result<Vec<c64>, SecularError> {
        Ok(symmetrise(z)?)
    }

    fn attach(&self, z: &[c64], modes: &[usize]) -> Result<Vec<Root>, SecularError> {
        attach_poles(z, self.omegas, modes)
    }

    /// Unproven roots (radii 0) without the certificate, else only isolated disks.
    fn check(&self, all: Vec<Root>) -> Result<Certified<Root>, Self::Rejected> {
        if !self.certified {
            let zeros = vec![0.0; all.len()];
            return Ok((all, zeros, 0));
        }
        let modes: Vec<usize> = all.iter().map(|r| r.mode).collect();
        let certificate = certify(&all, self.omegas, self.weights, self.active);
        if certificate.isolated() {
            Ok((all, certificate.radii, 0))
        } else {
            Err((modes, certificate))
        }
    }

    /// The modes whose roots the certificate could not resolve (two poles that sent their
    /// roots to the same place, typically).
    fn unresolved(&self, (modes, certificate): Self::Rejected) -> Vec<usize> {
        modes
            .iter()
            .zip(&certificate.unresolved)
            .filter(|(_, u)| **u)
            .map(|(&k, _)| k)
            .collect()
    }

    fn check_last(&self, all: Vec<Root>) -> Result<Certified<Root>, SecularError> {
        if !self.certified {
            let zeros = vec![0.0; all.len()];
            return Ok((all, zeros, 0));
        }
        let certificate = certify(&all, self.omegas, self.weights, self.active);
        if let Some(error) = certificate.error {
            return Err(error);
        }
        Ok((all, certificate.radii, certificate.clustered))
    }
}

/// The modes (sorted) of the roots in `found` that coincide with another one to `1e-9` of
/// their modulus: Newton from two poles converged to the same root.
pub(super) fn coincident_modes(found: &[Root]) -> Vec<usize> {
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
pub(super) fn attach_poles(
    z: &[c64],
    omegas: &[f64],
    modes: &[usize],
) -> Result<Vec<Root>, SecularError> {
    let upper: Vec<c64> = z.iter().copied().filter(|x| x.im > 0.0).collect();
    let mut real: Vec<c64> = z.iter().copied().filter(|x| x.im == 0.0).collect();
    let (u, m) = (upper.len(), modes.len());
    if u > m || real.len() != 2 * (m - u) || z.len() != 2 * m {
        return Err(SecularError::Attachment {
            roots: z.len(),
            above: u,
            on_axis: real.len(),
            modes: m,
        });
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
