//! Deflation of coupled poles that are equal or nearly equal, after LAPACK's `dlaed2` (the
//! symmetric rank-one update `D + ρ z zᵀ`: two equal diagonal entries are rotated so that
//! one component of `z` vanishes and its entry is an eigenvalue; two entries whose rotation
//! leaves an off-diagonal `|(dⱼ − dᵢ) c s| ≤ tol` are deflated with that perturbation),
//! for complex poles and the non-symmetric weights `βₖ = g bₖ sₖ`.
//!
//! # Equal poles (exact)
//!
//! Two coupled modes `k < l` with a bitwise-equal pole `p` (same `ω` and `ζ`: both poles;
//! or the fast pole of one overdamped mode equal to the slow pole of another) have, in the
//! span of their coordinates, the eigenvectors `[ωₘ; p]` of both plant blocks at `p`. The
//! combination that the loop does not see, and its left partner that the actuator does not
//! excite,
//!
//! ```text
//! right  v = sₗ eₖ ⊗ [ωₖ; p] − sₖ eₗ ⊗ [ωₗ; p]        (sᵀq′ = 0: no feedback, x = 0)
//! left   y = bₗ eₖ ⊗ [−ωₖ; p] − bₖ eₗ ⊗ [−ωₗ; p]      (yᵀ b = 0: no input)
//! yᵀv   = bₗsₗ (p² − ωₖ²) + bₖsₖ (p² − ωₗ²)
//! ```
//!
//! make `p` an exact eigenvalue (no perturbation: radius 0) unless `yᵀv = 0` (a defective
//! loop, refused). In the determinant `det(λ − A) = d_H Πⱼ dⱼ f` the factor `(λ − p)`
//! appears twice in `Πⱼ dⱼ` and once in the poles of `f` (residues add), so `p` is a simple
//! root of the polynomial and the other roots are those of `P(λ)/(λ − p)`: the copy `l`'s
//! pole leaves the list of poles, and `Fᵢ = (λ − p) f` of the kept copy takes mode `l`'s
//! term `βₗ/((λ − p)(λ − qₗ))` as `βₗ/(λ − qₗ)` (like its own mode's), finite at `p`.
//! Three or more coupled modes on one pole are refused (their deflated eigenvectors would
//! need a biorthogonal basis).
//!
//! # Nearly equal poles (`near.rs`)
//!
//! With simple poles `f` is `1 + Σ_π ρ_π / (λ − π)` over the coupled poles, `ρ_π = F_π(π)`
//! its residues. About a cluster `C` of upper (or real) mode poles within `1e-5 |p|` of each
//! other (single linkage; split at its widest gap when it fails below),
//!
//! ```text
//! f(λ) = a(λ) + Σ_{j∈C} ρⱼ / (λ − pⱼ),   a(λ) = 1 + Σ_{π∉C} ρ_π / (λ − π),
//! |a(λ) − a(p)| ≤ V(r) = Σ_{π∉C} |ρ_π| r / (D_π (D_π − r))   for |λ − p| ≤ r < D_π/2
//! ```
//!
//! (`p` the cluster's last pole, `D_π = |p − π|`). Rotating the cluster's coordinates as
//! `dlaed2` does, only the combination with the total residue `S = Σ ρⱼ` couples to the
//! loop; the `n − 1` others are, to first order, the roots of `Σ ρⱼ / (λ − pⱼ) = 0`, i.e.
//! the eigenvalues of the compression `(I − ρ′1ᵀ/S) diag(pⱼ − p)` (`ρ′` without the last
//! pole). For a pair this is `dlaed2`'s rotated entry `(ρ₂ p₁ + ρ₁ p₂)/(ρ₁ + ρ₂)`, with the
//! dropped off-diagonal `e = (p₂ − p₁) √(ρ₁ρ₂)/S`; but the rotated entry is not an
//! eigenvalue to within `|e|` here (the loop is not Hermitian: no Weyl bound), it is one to
//! within `e² |G|`, `G` the kept combination's resolvent, `≈ |a/S|`: `|(p₂ − p₁)² ρ₁ρ₂ a/S³|`.
//! In general the local model `a(p) + Σ ρⱼ/(λ − pⱼ) = 0` is solved (the pair's quadratic
//! without cancellation, its companion matrix `diag(pⱼ − p) − ρ1ᵀ/a`, or the compression
//! when `|S/a| > 1e6 ×` the cluster's size), and each root `x` is displaced from the true
//! one by at most about `(V + |a|ₙ)/|R′(x)|` (`R′ = −Σ ρⱼ/(x − pⱼ)²`; `|a|ₙ = |a|` for the
//! compression, which drops `a`, else 0) plus the eigensolver's `16 n ε ‖M‖`.
//!
//! The cluster is deflated when it is coupled (some `|ρⱼ| ≥ 1e-3 |a| gapⱼ`: below that each
//! root stays within `1e-3` of its gap of its own pole, where Newton from the pole finds
//! it), isolated (no other pole within twice its radius) and that displacement is at most
//! `τ = 1e-2` of every inner root's separation from the other roots and poles. Then the
//! `n − 1` inner roots are Newton's starts from the cluster's poles (nearest first), and
//! the pole left over takes the coupled root: from the local model's value when that is
//! accurate too, else by Newton on `Fⱼ Π_{k∈C∖j} (λ − pₖ) / Π (λ − zₖ)` (the cluster's
//! other poles multiplied in, its inner roots divided out).
//!
//! The deflation gives starting values only: Newton polishes every root on the undeflated
//! `Fⱼ`, and the Weierstrass–Gerschgorin certificate of the undeflated determinant (with
//! its rounding) gives the radii. So the perturbation of the deflation is inside the
//! reported bound whatever its size, for any weights (non-collocated, of mixed sign): a
//! disk that meets no other holds exactly one eigenvalue, a cluster of `k` disks `k`. What
//! is not deflated is left to the search as before: clusters with `Σ ρ ≈ 0`, of more than
//! 512 poles, next to another pole or filter pole, real clusters whose local roots are a
//! complex pair (Newton from a real pole stays real), weakly coupled ones. Newton's roots
//! from poles within `1e-5 |p|` of each other are judged coincident on their offsets
//! (`roots::coincident_poles`), not at `64 ε |λ|`.

use faer::c64;

use crate::numeric::secular::error::GeneralPolesError;

/// `twins[j] = Some(i)`: pole `j` (of a coupled mode) equals pole `i < j` of another
/// coupled mode bitwise, and is deflated onto it.
pub(super) fn twins(
    mode_poles: &[[c64; 2]],
    coupled: &[bool],
) -> Result<Vec<Option<usize>>, GeneralPolesError> {
    use std::collections::HashMap;
    let mut seen: HashMap<(u64, u64), (usize, bool)> = HashMap::new();
    let mut twins = vec![None; 2 * mode_poles.len()];
    for (k, poles) in mode_poles.iter().enumerate() {
        if !coupled[k] {
            continue;
        }
        for (side, p) in poles.iter().enumerate() {
            let j = 2 * k + side;
            // `+ 0.0` makes −0 and +0 one key.
            let key = ((p.re + 0.0).to_bits(), (p.im + 0.0).to_bits());
            match seen.get_mut(&key) {
                None => {
                    seen.insert(key, (j, false));
                }
                Some((i, taken)) => {
                    if *i / 2 == k {
                        continue;
                    }
                    if *taken {
                        return Err(GeneralPolesError::SharedPole {
                            pole: *p,
                            first: *i / 2,
                            mode: k,
                        });
                    }
                    *taken = true;
                    twins[j] = Some(*i);
                }
            }
        }
    }
    Ok(twins)
}

/// `(index, v, y)` of the deflated eigenvalue `p` of pole `j` of mode `l`, twin of a pole of
/// mode `k` (module docs), and `yᵀv`.
pub(crate) fn deflated_vectors(
    n: usize,
    (k, l): (usize, usize),
    omegas: &[f64],
    actuator: &[f64],
    feedback: &[f64],
    p: c64,
) -> (Vec<(usize, c64, c64)>, c64) {
    let (c_k, c_l) = (feedback[l], -feedback[k]);
    let (d_k, d_l) = (actuator[l], -actuator[k]);
    let (wk, wl) = (omegas[k], omegas[l]);
    let vectors = vec![
        (k, c64::new(c_k * wk, 0.0), c64::new(-d_k * wk, 0.0)),
        (n + k, p * c_k, p * d_k),
        (l, c64::new(c_l * wl, 0.0), c64::new(-d_l * wl, 0.0)),
        (n + l, p * c_l, p * d_l),
    ];
    let p2 = p * p;
    let yv = (p2 - wk * wk) * (c_k * d_k) + (p2 - wl * wl) * (c_l * d_l);
    (vectors, yv)
}
