//! Deflation of coupled modes that share a pole exactly, after LAPACK's `dlaed2` (the
//! symmetric rank-one update `D + ρ z zᵀ`: two equal diagonal entries are rotated so that
//! one component of `z` vanishes and its entry is an eigenvalue), for complex poles and the
//! non-symmetric weights `βₖ = g bₖ sₖ`.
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
