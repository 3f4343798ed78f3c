//! The Wittrick–Williams count of the natural frequencies below a trial `λ`: the number of
//! segments, the exact segment dynamic stiffness (from a transfer-matrix exponential), the
//! inertia of the block `LDLᵀ` pivots, and the small 2×2 and 4×4 matrix helpers the count
//! needs.

use std::f64::consts::PI;

use super::error::{AnalyticalError, Result};
use super::params::Params;
use super::small_matrix::symmetric_eigen;

type Mat4 = [[f64; 4]; 4];
pub(super) type Mat2 = [[f64; 2]; 2];

/// Number of equal segments such that every segment's clamped–clamped fundamental
/// frequency exceeds `√2 ω` (so that `J₀ = 0`), for a uniform beam of (dimensionless) length
/// 1 with the parameters `λ⁴ = lam4`, `s² = s2`, `r² = r2` of [`Params`] (normalised with
/// that beam's own length).
///
/// For a segment of dimensionless length `ℓ` with `w = ψ = 0` at both ends (`w` here is
/// `w/L`), the Poincaré inequality `∫g² ≤ (ℓ/π)² ∫g′²` and `w′ = γ − ψ` give, for any
/// `t > 0`,
///
/// ```text
/// ∫w² ≤ (ℓ/π)² [(1 + t) ∫γ² + (1 + 1/t)(ℓ/π)² ∫ψ′²],   r² ∫ψ² ≤ r² (ℓ/π)² ∫ψ′²
/// ⇒ ∫(w² + r²ψ²) ≤ max(A(1 + t), B(1 + 1/t) + C) · ∫(ψ′² + γ²/s²)
/// A = s²ℓ²/π²,  B = ℓ⁴/π⁴,  C = r²ℓ²/π²,
/// ```
///
/// so `λ⁴_cc ≥ 1/K` with `K = min_t max(…) = ½[(A + B + C) + √((A + B + C)² − 4AC)]`.
/// `λ⁴ K ≤ ½` with `x = ℓ²` is the quadratic condition
/// `(a₁c₁ − κb₁) x² − κ(a₁ + c₁) x + κ² ≥ 0`, `κ = 1/(2λ⁴)`, whose smallest positive root
/// bounds `ℓ²`.
///
/// Refused (`TooManySegments`) when that takes 10⁷ segments or more.
pub(super) fn segment_count(lam4: f64, s2: f64, r2: f64) -> Result<usize> {
    let kappa = 0.5 / lam4;
    let a1 = s2 / (PI * PI);
    let c1 = r2 / (PI * PI);
    let b1 = 1.0 / PI.powi(4);
    let disc = (a1 - c1).powi(2) + 4.0 * kappa * b1;
    let x = 2.0 * kappa / ((a1 + c1) + disc.sqrt());
    let n = (1.0 / x.sqrt()).ceil();
    if n.is_nan() || n >= 1e7 {
        return Err(AnalyticalError::TooManySegments { segments: n });
    }
    // A prime number of segments: the elimination passes through tip-side cantilevers of
    // length m/N, and for Euler–Bernoulli without tip body (λ_j ≈ (j − ½)π) a rational
    // m/N = (2j − 1)/(2k − 1) would make one of them share the k-th frequency of the whole
    // beam to O(e^{−λ}), i.e. a near-singular pivot right at the root. With N prime that
    // needs N | 2k − 1, which (checked for k < 3000) never happens with this segment rule
    // near a root.
    let mut n = (n as usize).max(1);
    while !is_prime(n) {
        n += 1;
    }
    Ok(n)
}

fn is_prime(n: usize) -> bool {
    n == 1 || (n >= 2 && (2..).take_while(|d| d * d <= n).all(|d| n % d > 0))
}

fn mat4_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut c = [[0.0; 4]; 4];
    for (ci, ai) in c.iter_mut().zip(a.iter()) {
        for (k, aik) in ai.iter().enumerate() {
            for (cij, bkj) in ci.iter_mut().zip(b[k].iter()) {
                *cij += aik * bkj;
            }
        }
    }
    c
}

/// `exp(A)` by scaling and squaring of the Taylor series.
fn mat4_exp(a: &Mat4) -> Mat4 {
    let norm = a
        .iter()
        .map(|row| row.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.25 {
        scale *= 0.5;
        squarings += 1;
    }
    let mut x = *a;
    for row in x.iter_mut() {
        for v in row.iter_mut() {
            *v *= scale;
        }
    }
    let mut result = [[0.0; 4]; 4];
    let mut term = [[0.0; 4]; 4];
    for i in 0..4 {
        result[i][i] = 1.0;
        term[i][i] = 1.0;
    }
    for k in 1..=20 {
        term = mat4_mul(&term, &x);
        let inv = 1.0 / k as f64;
        for (row_t, row_r) in term.iter_mut().zip(result.iter_mut()) {
            for (t, r) in row_t.iter_mut().zip(row_r.iter_mut()) {
                *t *= inv;
                *r += *t;
            }
        }
    }
    for _ in 0..squarings {
        result = mat4_mul(&result, &result);
    }
    result
}

fn mat2_mul(a: &Mat2, b: &Mat2) -> Mat2 {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

fn mat2_sub(a: &Mat2, b: &Mat2) -> Mat2 {
    [
        [a[0][0] - b[0][0], a[0][1] - b[0][1]],
        [a[1][0] - b[1][0], a[1][1] - b[1][1]],
    ]
}

pub(super) fn mat2_inv(a: &Mat2) -> Mat2 {
    let mut det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if det == 0.0 {
        // Exactly singular (measure zero): any tiny perturbation keeps the inertia count.
        det = f64::MIN_POSITIVE;
    }
    [
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ]
}

/// Number of negative eigenvalues of a symmetric 2×2 matrix.
fn negative_eigenvalues(a: &Mat2) -> usize {
    let off = 0.5 * (a[0][1] + a[1][0]);
    let det = a[0][0] * a[1][1] - off * off;
    let trace = a[0][0] + a[1][1];
    if det < 0.0 {
        1
    } else if det > 0.0 {
        if trace < 0.0 {
            2
        } else {
            0
        }
    } else {
        usize::from(trace < 0.0)
    }
}

/// Exact dynamic stiffness of one segment in local coordinates (see `modes_below`):
/// blocks `(K₁₁, K₁₂, K₂₁, K₂₂)` relating the end forces `(−V, −M)(0), (V, M)(1)` to the end
/// displacements `(w, ψ)(0), (w, ψ)(1)`.
///
/// Kept out of line: with rustc 1.95 / opt-level 3, an earlier version of this function
/// inlined into `modes_below_with` was miscompiled (wrong, asymmetric `K`; correct with
/// `-C llvm-args=-vectorize-slp=false`, `-C codegen-units=1` or `opt-level=2`), hence also
/// the symmetry check below (an `Asymmetric` error).
#[inline(never)]
pub(super) fn segment_stiffness(lam4: f64, s2: f64, r2: f64) -> Result<(Mat2, Mat2, Mat2, Mat2)> {
    // y = (w, ψ, V, M):  w′ = s²V − ψ,  ψ′ = M,  V′ = −λ⁴w,  M′ = V − λ⁴r²ψ.
    // Balance V by σ (ỹ = diag(1, 1, σ, 1) y) so that all entries are O(1).
    let sigma = if lam4 > 1e-200 {
        (s2.max(1.0) / lam4).sqrt()
    } else {
        1.0
    };
    let a: Mat4 = [
        [0.0, -1.0, s2 / sigma, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [-lam4 * sigma, 0.0, 0.0, 0.0],
        [0.0, -lam4 * r2, 1.0 / sigma, 0.0],
    ];
    let mut t = mat4_exp(&a);
    // Undo the balancing: T = S⁻¹ T̃ S (row 2 divided by σ, column 2 multiplied by σ).
    for v in t[2].iter_mut() {
        *v /= sigma;
    }
    for row in t.iter_mut() {
        row[2] *= sigma;
    }
    let block =
        |r: usize, c: usize| -> Mat2 { [[t[r][c], t[r][c + 1]], [t[r + 1][c], t[r + 1][c + 1]]] };
    let (t11, t12, t21, t22) = (block(0, 0), block(0, 2), block(2, 0), block(2, 2));
    let t12_inv = mat2_inv(&t12);
    let k11 = mat2_mul(&t12_inv, &t11);
    let k12 = [
        [-t12_inv[0][0], -t12_inv[0][1]],
        [-t12_inv[1][0], -t12_inv[1][1]],
    ];
    let k21 = mat2_sub(&t21, &mat2_mul(&t22, &k11));
    let k22 = mat2_mul(&t22, &t12_inv);
    // K is symmetric (the segment Lagrangian is a quadratic form). A violation beyond
    // rounding would mean a wrong transfer matrix and hence a wrong mode count: refuse.
    let size = [k11, k12, k22]
        .iter()
        .flatten()
        .flatten()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let asymmetry = (k11[0][1] - k11[1][0])
        .abs()
        .max((k22[0][1] - k22[1][0]).abs())
        .max((0..2).fold(0.0_f64, |m, i| {
            m.max((k12[i][0] - k21[0][i]).abs())
                .max((k12[i][1] - k21[1][i]).abs())
        }));
    if asymmetry.is_nan() || size.is_nan() || asymmetry > 1e-6 * size {
        return Err(AnalyticalError::Asymmetric { asymmetry, size });
    }
    let sym = |m: Mat2| -> Mat2 {
        let off = 0.5 * (m[0][1] + m[1][0]);
        [[m[0][0], off], [off, m[1][1]]]
    };
    let k12 = [
        [0.5 * (k12[0][0] + k21[0][0]), 0.5 * (k12[0][1] + k21[1][0])],
        [0.5 * (k12[1][0] + k21[0][1]), 0.5 * (k12[1][1] + k21[1][1])],
    ];
    let k21 = [[k12[0][0], k12[1][0]], [k12[0][1], k12[1][1]]];
    Ok((sym(k11), k12, k21, sym(k22)))
}

/// Wittrick–Williams count of natural frequencies below `λ` (dimensionless).
///
/// The beam is cut into `N` segments of length `ℓ = 1/N`. In each segment the local
/// coordinate `η = ξ/ℓ` and `w̄ = (w/L)/ℓ` turn `ℓ` times the dimensionless Lagrangian
/// `∫(ψ′² + γ²/s² − λ⁴(w² + r²ψ²)) dξ` into the same form on `[0, 1]` with
/// `λ̄⁴ = λ⁴ℓ⁴`, `s̄² = s²/ℓ²`, `r̄² = r²/ℓ²`; the tip body contributes
/// `−ℓλ⁴ [μ(ℓw̄ − ĉψ)² + ĵψ²]` at the last node. The inertia of the assembled block
/// tridiagonal matrix is the sum of the inertias of its 2×2 Schur-complement pivots.
pub(super) fn modes_below(p: &Params, lam: f64) -> Result<usize> {
    if lam <= 0.0 {
        return Ok(0);
    }
    modes_below_with(p, lam, segment_count(lam.powi(4), p.s2, p.r2)?)
}

/// `modes_below` with a given number of segments `n` (valid when `n ≥ segment_count`).
fn modes_below_with(p: &Params, lam: f64, n: usize) -> Result<usize> {
    let lam4 = lam.powi(4);
    let l = 1.0 / n as f64;
    let (k11, k12, k21, k22) = segment_stiffness(lam4 * l.powi(4), p.s2 / (l * l), p.r2 / (l * l))?;
    let tip_factor = l * lam4;
    let tip: Mat2 = [
        [tip_factor * p.mu * l * l, -tip_factor * p.mu * p.c * l],
        [
            -tip_factor * p.mu * p.c * l,
            tip_factor * (p.mu * p.c * p.c + p.j),
        ],
    ];
    let run = Run {
        blocks: Blocks { k11, k12, k21, k22 },
        count: n,
    };
    // Eliminating from the tip (node N) towards the clamp (node 0) makes the leading blocks
    // tip-side cantilevers of length (N − i + 1)ℓ, whose spectra do not systematically
    // coincide with that of the whole cantilever. (Eliminating from the clamp instead passes
    // through the clamped–clamped beam, whose high frequencies agree with the cantilever's
    // to O(e^{−λ}) and would make the count noisy right next to each root.)
    Ok(chain_negative_eigenvalues(
        &[run],
        &tip,
        [true, true],
        [false, false],
        0,
        false,
    ))
}

/// The 2×2 blocks of one sub-segment's dynamic stiffness `[[K₁₁, K₁₂], [K₂₁, K₂₂]]` (rows
/// and columns: left node `(w, ψ)`, right node `(w, ψ)`), in the chain's node units.
#[derive(Debug, Clone, Copy)]
pub(super) struct Blocks {
    pub(super) k11: Mat2,
    pub(super) k12: Mat2,
    pub(super) k21: Mat2,
    pub(super) k22: Mat2,
}

/// `count` consecutive sub-segments with the same blocks.
#[derive(Debug, Clone, Copy)]
pub(super) struct Run {
    pub(super) blocks: Blocks,
    pub(super) count: usize,
}

fn mat2_add(a: &Mat2, b: &Mat2) -> Mat2 {
    [
        [a[0][0] + b[0][0], a[0][1] + b[0][1]],
        [a[1][0] + b[1][0], a[1][1] + b[1][1]],
    ]
}

/// Number of negative eigenvalues of the assembled block-tridiagonal dynamic stiffness of a
/// chain of sub-segments (`runs`, left to right), with `end` subtracted from the last node's
/// diagonal block (the tip body's `ω²` times mass matrix, in the node units) and the DOFs
/// `left` / `right` (`[w, ψ]`) of the end nodes deleted (replaced by decoupled unit rows,
/// which adds positive eigenvalues only).
///
/// Block `LDLᵀ` of the nodes reordered so that both ends are eliminated first and node `meet`
/// (`0 ≤ meet ≤ N`, the number of sub-segments `N`) last (a "twisted" factorization, no
/// fill-in): from the right `S_N = D_N − end`, `S_i = D_i − K₁₂ S_{i+1}⁻¹ K₂₁` down to
/// `meet + 1`, from the left `S_0 = D_0`, `S_i = D_i − K₂₁ S_{i−1}⁻¹ K₁₂` up to `meet − 1`,
/// and `S_meet` with both couplings removed. The count is the sum of the pivots' negative
/// eigenvalues (Sylvester's law of inertia).
///
/// A pivot `S_i` belongs to the structure eliminated so far with the next node clamped. When
/// that structure resonates very close to `ω`, `S_i` is nearly singular and the unpivoted
/// elimination amplifies rounding, so the count can be off by one right next to a natural
/// frequency of the whole beam that (nearly) coincides with it. With `merge`, such a pivot
/// (`|det S| ≤ 10⁻³ max|S_ij|²`) is instead combined with the next node into one 4×4 pivot
/// (whose inertia and inverse come from its Jacobi eigen-decomposition), as in symmetric
/// indefinite factorizations with 2×2 pivots; that structure is one node longer and
/// generically far from resonance. Without `merge` (and with `meet = 0`, the left end
/// clamped) the operations are exactly those of the uniform cantilever's count.
pub(super) fn chain_negative_eigenvalues(
    runs: &[Run],
    end: &Mat2,
    left: [bool; 2],
    right: [bool; 2],
    meet: usize,
    merge: bool,
) -> usize {
    let subs: Vec<&Blocks> = runs
        .iter()
        .flat_map(|r| std::iter::repeat_n(&r.blocks, r.count))
        .collect();
    let n = subs.len();
    if n == 0 {
        return 0;
    }
    let meet = meet.min(n);
    // Node diagonal blocks and sub-segment couplings, with the held DOFs replaced by
    // decoupled unit rows and columns.
    let hold = |mut d: Mat2, held: [bool; 2]| {
        for k in 0..2 {
            if held[k] {
                d[k] = [0.0; 2];
                d[0][k] = 0.0;
                d[1][k] = 0.0;
                d[k][k] = 1.0;
            }
        }
        d
    };
    let node = |i: usize| -> Mat2 {
        if i == 0 {
            hold(subs[0].k11, left)
        } else if i == n {
            hold(mat2_sub(&subs[n - 1].k22, end), right)
        } else {
            mat2_add(&subs[i - 1].k22, &subs[i].k11)
        }
    };
    // (K₁₂, K₂₁) of sub-segment i: rows / columns (left node, right node).
    let coupling = |i: usize| -> (Mat2, Mat2) {
        let (mut k12, mut k21) = (subs[i].k12, subs[i].k21);
        for k in 0..2 {
            if i == 0 && left[k] {
                k12[k] = [0.0; 2];
                k21[0][k] = 0.0;
                k21[1][k] = 0.0;
            }
            if i == n - 1 && right[k] {
                k12[0][k] = 0.0;
                k12[1][k] = 0.0;
                k21[k] = [0.0; 2];
            }
        }
        (k12, k21)
    };
    let mut count = 0;
    let mut diagonal = node(meet);
    let mut pending: Vec<(Mat2, Mat2, Mat2)> = Vec::new();
    // From the right: path N, N − 1, …, meet + 1; link j couples N − j to N − j − 1, and
    // (block(next, current), block(current, next)) = (K₁₂, K₂₁) of sub-segment N − j − 1.
    if meet < n {
        let (c, tail) = sweep(n - meet, |j| node(n - j), |j| coupling(n - j - 1), merge);
        count += c;
        match tail {
            SweepEnd::Committed(correction) => diagonal = mat2_sub(&diagonal, &correction),
            SweepEnd::Pending(p) => pending.push(p),
        }
    }
    // From the left: path 0, 1, …, meet − 1; (block(next, current), block(current, next)) =
    // (K₂₁, K₁₂) of sub-segment j.
    if meet > 0 {
        let link = |j: usize| {
            let (k12, k21) = coupling(j);
            (k21, k12)
        };
        let (c, tail) = sweep(meet, node, link, merge);
        count += c;
        match tail {
            SweepEnd::Committed(correction) => diagonal = mat2_sub(&diagonal, &correction),
            SweepEnd::Pending(p) => pending.push(p),
        }
    }
    if pending.is_empty() {
        return count + negative_eigenvalues(&diagonal);
    }
    // The last pivot: node `meet` with the nearly singular last pivots of the sweeps.
    let size = 2 * (1 + pending.len());
    let mut f = vec![vec![0.0; size]; size];
    let mut put = |r0: usize, c0: usize, m: &Mat2| {
        for r in 0..2 {
            for c in 0..2 {
                f[r0 + r][c0 + c] = m[r][c];
            }
        }
    };
    put(0, 0, &diagonal);
    for (k, (pivot, to_meet, from_meet)) in pending.iter().enumerate() {
        let o = 2 * (k + 1);
        put(o, o, pivot);
        put(0, o, to_meet);
        put(o, 0, from_meet);
    }
    let (values, _) = symmetric_eigen(f);
    count + values.iter().filter(|&&v| v < 0.0).count()
}

/// Pivots with `|det S| ≤ MERGE_BELOW · max|S_ij|²` are merged with the next node.
const MERGE_BELOW: f64 = 1e-3;

fn ill_conditioned(s: &Mat2) -> bool {
    let size = s.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    let off = 0.5 * (s[0][1] + s[1][0]);
    let det = s[0][0] * s[1][1] - off * off;
    det.is_nan() || det.abs() <= MERGE_BELOW * size * size
}

/// How a sweep ends: the correction `K(meet, p) S_p⁻¹ K(p, meet)` to subtract from the
/// meeting node's diagonal block, or (last pivot nearly singular, merging on) that pivot
/// with `(K(meet, p), K(p, meet))`, to be factored together with the meeting node.
enum SweepEnd {
    Committed(Mat2),
    Pending((Mat2, Mat2, Mat2)),
}

/// Block elimination along a path of `m ≥ 1` nodes `p_0, p_1, …` ending next to the meeting
/// node `p_m`: `diag(j)` is the diagonal block of `p_j`, `link(j) = (K(p_{j+1}, p_j),
/// K(p_j, p_{j+1}))`. Returns the negative eigenvalues of the pivots and how it ends.
fn sweep(
    m: usize,
    diag: impl Fn(usize) -> Mat2,
    link: impl Fn(usize) -> (Mat2, Mat2),
    merge: bool,
) -> (usize, SweepEnd) {
    let mut count = 0;
    let mut s = diag(0);
    let mut j = 0;
    loop {
        let (down, up) = link(j);
        if merge && ill_conditioned(&s) {
            if j + 1 == m {
                return (count, SweepEnd::Pending((s, down, up)));
            }
            // 4×4 pivot on p_j, p_{j+1}.
            let d1 = diag(j + 1);
            let mut b = vec![vec![0.0; 4]; 4];
            for r in 0..2 {
                for c in 0..2 {
                    b[r][c] = s[r][c];
                    b[r][2 + c] = up[r][c];
                    b[2 + r][c] = down[r][c];
                    b[2 + r][2 + c] = d1[r][c];
                }
            }
            let (values, vectors) = symmetric_eigen(b);
            count += values.iter().filter(|&&v| v < 0.0).count();
            // Block of B⁻¹ = V Λ⁻¹ Vᵀ for p_{j+1}.
            let mut x = [[0.0; 2]; 2];
            for (k, &v) in values.iter().enumerate() {
                let v = if v == 0.0 { f64::MIN_POSITIVE } else { v };
                for r in 0..2 {
                    for c in 0..2 {
                        x[r][c] += vectors[2 + r][k] * vectors[2 + c][k] / v;
                    }
                }
            }
            let (down2, up2) = link(j + 1);
            let correction = mat2_mul(&mat2_mul(&down2, &x), &up2);
            if j + 2 == m {
                return (count, SweepEnd::Committed(correction));
            }
            s = mat2_sub(&diag(j + 2), &correction);
            j += 2;
        } else {
            count += negative_eigenvalues(&s);
            let inv = mat2_inv(&s);
            let correction = mat2_mul(&mat2_mul(&down, &inv), &up);
            if j + 1 == m {
                return (count, SweepEnd::Committed(correction));
            }
            s = mat2_sub(&diag(j + 1), &correction);
            j += 1;
        }
    }
}

/// Sign (`−1`, `0` or `1`) of the determinant of the same matrix as
/// [`chain_negative_eigenvalues`] (held DOFs deleted), by banded Gaussian elimination with
/// partial pivoting.
///
/// Row interchanges make this backward stable, unlike the unpivoted block `LDLᵀ` of the
/// count, whose rounding is amplified where a leading pivot is nearly singular (a partial
/// structure resonating close to `ω`). With the number of sub-segments fixed so that no
/// sub-segment resonates below the bracket's upper end, the determinant is continuous there
/// and changes sign exactly at the natural frequencies, so bisecting on this sign locates an
/// isolated root to the conditioning of the problem rather than to the count's noise.
pub(super) fn chain_determinant_sign(
    runs: &[Run],
    end: &Mat2,
    left: [bool; 2],
    right: [bool; 2],
) -> f64 {
    // Band storage: DOF i = 2·node + (0: w, 1: ψ); row i keeps columns i − 3 ..= i + 6 (the
    // three sub-diagonals of the block-tridiagonal matrix, its three super-diagonals and the
    // three more the row interchanges can fill in) at index j + 3 − i.
    const KL: usize = 3;
    const WIDTH: usize = 10;
    let subsegments: usize = runs.iter().map(|r| r.count).sum();
    if subsegments == 0 {
        return 1.0;
    }
    let n = 2 * (subsegments + 1);
    let mut a = vec![[0.0_f64; WIDTH]; n];
    let idx = |i: usize, j: usize| j + KL - i;
    let mut first = 0;
    for run in runs {
        let b = &run.blocks;
        for j in first..first + run.count {
            let blocks = [[&b.k11, &b.k12], [&b.k21, &b.k22]];
            for (bi, row) in blocks.iter().enumerate() {
                for (bj, block) in row.iter().enumerate() {
                    for (r, block_row) in block.iter().enumerate() {
                        for (c, value) in block_row.iter().enumerate() {
                            let (gi, gj) = (2 * (j + bi) + r, 2 * (j + bj) + c);
                            a[gi][idx(gi, gj)] += value;
                        }
                    }
                }
            }
        }
        first += run.count;
    }
    let last = n - 2;
    for r in 0..2 {
        for c in 0..2 {
            a[last + r][idx(last + r, last + c)] -= end[r][c];
        }
    }
    let held = [(0, left), (last, right)];
    for (node_dof, which) in held {
        for (d, &is_held) in which.iter().enumerate() {
            if is_held {
                let i = node_dof + d;
                for j in i.saturating_sub(KL)..(i + KL + 1).min(n) {
                    a[i][idx(i, j)] = 0.0;
                    a[j][idx(j, i)] = 0.0;
                }
                a[i][idx(i, i)] = 1.0;
            }
        }
    }
    let mut sign = 1.0;
    for k in 0..n {
        let rows = k..(k + KL + 1).min(n);
        let pivot = rows
            .max_by(|&i, &j| a[i][idx(i, k)].abs().total_cmp(&a[j][idx(j, k)].abs()))
            .unwrap_or(k);
        let cols = k..(k + 2 * KL + 1).min(n);
        if pivot != k {
            for j in cols.clone() {
                let t = a[k][idx(k, j)];
                a[k][idx(k, j)] = a[pivot][idx(pivot, j)];
                a[pivot][idx(pivot, j)] = t;
            }
            sign = -sign;
        }
        let p = a[k][idx(k, k)];
        if p == 0.0 || !p.is_finite() {
            return 0.0;
        }
        if p < 0.0 {
            sign = -sign;
        }
        for i in k + 1..(k + KL + 1).min(n) {
            let factor = a[i][idx(i, k)] / p;
            if factor != 0.0 {
                for j in cols.clone().skip(1) {
                    let u = a[k][idx(k, j)];
                    a[i][idx(i, j)] -= factor * u;
                }
            }
        }
    }
    sign
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::beam::{SegmentTheory as Theory, TipBody, UniformBeam};
    use crate::analytical::cantilever::{determinant, Cantilever};
    use crate::analytical::test_beams::{heavy, lambda, rect, BODY};

    /// Strictly ascending, and the Wittrick–Williams count and the sign of the closed-form
    /// determinant agree between and around every root.
    fn check_spectrum(p: &Params, lams: &[f64], what: &str) {
        for (k, &l) in lams.iter().enumerate() {
            assert!(l.is_finite() && l > 0.0, "{what}: mode {}", k + 1);
            if k > 0 {
                assert!(
                    l > lams[k - 1] * (1.0 + 1e-9),
                    "{what}: modes {k}, {}",
                    k + 1
                );
            }
            assert_eq!(
                modes_below(p, l * (1.0 - 1e-9)).unwrap(),
                k,
                "{what}: below mode {}",
                k + 1
            );
            assert_eq!(
                modes_below(p, l * (1.0 + 1e-9)).unwrap(),
                k + 1,
                "{what}: above {}",
                k + 1
            );
            // Exactly one sign change of Δ between the neighbouring midpoints.
            let left = if k == 0 {
                0.5 * l
            } else {
                0.5 * (lams[k - 1] + l)
            };
            let right = match lams.get(k + 1) {
                Some(&next) => 0.5 * (l + next),
                None => l * (1.0 + 1e-6),
            };
            let (fl, fr) = (determinant(p, left), determinant(p, right));
            assert!(fl * fr < 0.0, "{what}: mode {}: no sign change", k + 1);
        }
    }

    #[test]
    fn root_counts_across_slenderness_and_tip_bodies() {
        // L/h from 2 to 100 (40 values, geometric), 20 modes, with and without tip bodies
        // (including a pure rotary inertia and a negative offset), well above the cut-off
        // for thick beams. Reference for completeness: Wittrick–Williams count, checked
        // against the Chebyshev collocation spectra (see header) for L/h = 2, 3, 5, 10, 20,
        // 50, 100 with tips none/body/heavy, where the first 12 values agreed.
        for i in 0..40 {
            let slenderness = 2.0 * 50f64.powf(i as f64 / 39.0);
            let beam = rect(slenderness);
            let m1l = beam.mass_per_length * beam.length;
            let tips = [
                None,
                Some(BODY),
                Some(heavy(&beam)),
                Some(TipBody {
                    mass: 0.0,
                    offset: 0.0,
                    rotary_inertia: 0.5 * m1l * beam.length.powi(2),
                }),
                Some(TipBody {
                    mass: 0.3 * m1l,
                    offset: -0.05,
                    rotary_inertia: 1e-4,
                }),
            ];
            for tip in tips {
                for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
                    let p = Params::new(&beam, tip.as_ref(), theory).unwrap();
                    let cantilever = Cantilever::new(theory, &beam, tip.as_ref()).unwrap();
                    let omega = cantilever.frequencies(20).unwrap();
                    assert_eq!(omega.len(), 20);
                    let lams: Vec<f64> = omega.iter().map(|&w| lambda(&beam, w)).collect();
                    check_spectrum(
                        &p,
                        &lams,
                        &format!("L/h = {slenderness:.3}, {tip:?}, {theory:?}"),
                    );
                }
            }
        }
    }

    #[test]
    fn count_function_public_wrappers() {
        let beam = rect(3.0);
        let timoshenko = Cantilever::new(Theory::Timoshenko, &beam, Some(&BODY)).unwrap();
        let omega = timoshenko.frequencies(10).unwrap();
        for (k, w) in omega.iter().enumerate() {
            assert_eq!(timoshenko.modes_below(w * (1.0 - 1e-9)).unwrap(), k);
        }
        assert_eq!(timoshenko.modes_below(0.0).unwrap(), 0);
        let euler_bernoulli = Cantilever::new(Theory::EulerBernoulli, &beam, None).unwrap();
        let omega = euler_bernoulli.frequencies(10).unwrap();
        for (k, w) in omega.iter().enumerate() {
            assert_eq!(
                euler_bernoulli.modes_below(w * (1.0 + 1e-9)).unwrap(),
                k + 1
            );
        }
        let bare = Cantilever::new(Theory::Timoshenko, &beam, None).unwrap();
        assert!(bare.frequencies(0).unwrap().is_empty());
        let no_rotary = UniformBeam {
            rotary_inertia_per_length: 0.0,
            ..beam
        };
        let no_rotary = Cantilever::new(Theory::Timoshenko, &no_rotary, None).unwrap();
        assert_eq!(no_rotary.cutoff_frequency(), f64::INFINITY);
    }
}
