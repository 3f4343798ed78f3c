//! The checks of the regularised loop's adversarial tests (`regularised_adversarial.rs`,
//! `regularised_deflation.rs`): a case, its two independent references, and the case
//! generators.
//!
//! The references:
//!
//! - faer's dense eigenvalues of `closed_loop::regularised_state_matrix`: every dense
//!   eigenvalue must be matched (greedily, nearest first) to a distinct computed root
//!   within its `error_bound` plus the dense solver's own error `64 ε ‖A‖₂ κ + 1e-9 |λ|`
//!   (faer has no balancing; `κ` is the root's condition number from the explicit
//!   eigenvectors, `RegularisedLoop::coordinate`);
//! - a direct evaluation of `f(λ) = 1 + H(λ) λ Σ βₖ/dₖ(λ)` at every root that is not next
//!   to a pole (written here, no pole offsets): the Newton distance `|f/f′|` must be within
//!   the root's `error_bound` plus twice the evaluation's own rounding. This checks the
//!   roots the dense solver cannot resolve (e.g. a root near 0 in a matrix of norm 1e10).
//!
//! Plus ([`check`]): `2N + m` roots, finite values, a conjugate-symmetric set, no `Err`
//! (except "coincident roots" on a nearly defective loop, dense κ > 1e8), no panic,
//! `solve` under 10 s, and a radius ≤ `1e-6 |λ|` on roots with `κ < 1e3` (floored at
//! `1e-12 ×` the largest pole modulus: the near-zero roots are a separate defect of
//! `regularised_adversarial.rs`).
// Each test file uses a part of it; `!(x <= y)` is meant: it is true for NaN as well (a
// non-finite result is a failure).
#![allow(dead_code, clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]

use std::time::Instant;

use faer::c64;
use smartbeam::analysis::closed_loop::regularised_state_matrix;
use smartbeam::analysis::regularised::{solve, Filter, LoopData, RegularisedLoop};
use smartbeam::dynamics::Amplifier;

// ---------------------------------------------------------------------------------------
// Deterministic PRNG (splitmix64).

pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    pub fn log_uniform(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.uniform()).exp()
    }
    pub fn normal(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
}

// ---------------------------------------------------------------------------------------
// A case and its check.

#[derive(Clone, Debug)]
pub struct Case {
    pub omegas: Vec<f64>,
    pub zetas: Vec<f64>,
    pub b: Vec<f64>,
    pub s: Vec<f64>,
    pub g: f64,
    /// `(ω_c rad/s, order)`.
    pub filter: Option<(f64, u8)>,
}

impl Case {
    pub fn new(
        omegas: &[f64],
        zetas: &[f64],
        b: &[f64],
        s: &[f64],
        g: f64,
        filter: Option<(f64, u8)>,
    ) -> Self {
        Case {
            omegas: omegas.to_vec(),
            zetas: zetas.to_vec(),
            b: b.to_vec(),
            s: s.to_vec(),
            g,
            filter,
        }
    }

    /// Sorts the modes by frequency (the API wants ascending `omegas`).
    pub fn sorted(mut self) -> Self {
        let mut idx: Vec<usize> = (0..self.omegas.len()).collect();
        idx.sort_by(|&i, &j| self.omegas[i].total_cmp(&self.omegas[j]));
        let p = |v: &Vec<f64>| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        self.zetas = p(&self.zetas);
        self.b = p(&self.b);
        self.s = p(&self.s);
        self.omegas = p(&self.omegas);
        self
    }

    pub fn data(&self) -> smartbeam::Result<LoopData> {
        let filter = self.filter.map(|(wc, order)| {
            Filter::new(&Amplifier {
                bandwidth: wc / (2.0 * std::f64::consts::PI),
                order,
            })
        });
        LoopData::new(
            self.omegas.clone(),
            self.zetas.clone(),
            self.b.clone(),
            self.s.clone(),
            self.g,
            filter,
        )
    }
}

#[derive(Debug, Default)]
pub struct Outcome {
    pub problems: Vec<String>,
    /// Worst `|λ_dense − λ| / (error_bound + dense tolerance)`.
    pub worst_dense: f64,
    /// Worst `|f/f′| / (error_bound + 2 rounding/|f′|)` of the direct evaluation.
    pub worst_direct: f64,
    /// Worst `radius / |λ|` over roots with `κ < 1e3` and `|λ| ≥ 1e-6 ×` the pole scale.
    pub worst_radius: f64,
    /// The same over all roots with `κ < 1e3` (includes the near-zero roots).
    pub worst_radius_any: f64,
    pub clustered: usize,
    /// Roots found from the deflation of nearly equal poles.
    pub deflated: usize,
    pub seconds: f64,
    /// `solve` refused ("coincident roots") a nearly defective loop (dense κ > 1e8).
    pub refused_near_defective: bool,
}

/// The largest eigenvalue condition number of the dense state matrix.
pub fn dense_max_condition(data: &LoopData) -> f64 {
    use faer::linalg::solvers::DenseSolveCore;
    let a = regularised_state_matrix(data);
    let Ok(eigen) = faer::linalg::solvers::Eigen::new_from_real(a.as_ref()) else {
        return f64::INFINITY;
    };
    let u = eigen.U();
    let y = u.partial_piv_lu().inverse();
    (0..u.ncols())
        .map(|i| u.col(i).norm_l2() * y.row(i).norm_l2())
        .fold(0.0, f64::max)
}

/// `(f, f′, rounding bound of f)` of `f(λ) = 1 + H(λ) λ Σ βₖ/dₖ(λ)` evaluated directly at
/// `λ` (no pole offsets; `dₖ = (λ − pₖ)(λ − p̄ₖ)` from the data's poles).
pub fn direct_f(data: &LoopData, lambda: c64) -> (c64, c64, f64) {
    let eps = f64::EPSILON;
    let one = c64::new(1.0, 0.0);
    let (mut s, mut ds, mut err, mut abs_sum) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0), 0.0, 0.0);
    for k in 0..data.modes() {
        let beta = data.g * data.actuator[k] * data.feedback[k];
        if beta == 0.0 {
            continue;
        }
        let (p0, p1) = (data.pole(2 * k), data.pole(2 * k + 1));
        let (a, c) = (lambda - p0, lambda - p1);
        let t = (a * c).inv() * beta;
        s += t;
        ds -= t * (a.inv() + c.inv());
        let rel = 8.0
            + lambda.norm() / a.norm()
            + lambda.norm() / c.norm()
            + p0.norm() / a.norm()
            + p1.norm() / c.norm();
        err += eps * rel * t.norm();
        abs_sum += t.norm();
    }
    let (mut h, mut dlog, mut h_rel) = (one, c64::new(0.0, 0.0), 0.0);
    if let Some(f) = &data.filter {
        h = c64::new(f.numerator, 0.0);
        for p in f.poles.iter().take(f.count()) {
            let e = lambda - p;
            h /= e;
            dlog += e.inv();
            h_rel += eps * (4.0 + (lambda.norm() + p.norm()) / e.norm());
        }
    }
    let f = one + h * lambda * s;
    let f_prime = h * (one - lambda * dlog) * s + h * lambda * ds;
    let hl = (h * lambda).norm();
    let bound = 4.0 * eps
        + hl * (err + (h_rel + 8.0 * eps) * abs_sum + 2.0 * data.modes() as f64 * eps * abs_sum);
    (f, f_prime, bound)
}

/// The dense solver's error model: `DENSE_FACTOR ε ‖A‖₂ κ`, plus `1e-9 |λ|`.
pub const DENSE_FACTOR: f64 = 64.0;

pub fn check(case: &Case) -> Outcome {
    let mut out = Outcome::default();
    let data = match case.data() {
        Ok(d) => d,
        Err(e) => {
            out.problems.push(format!("LoopData::new refused: {e}"));
            return out;
        }
    };
    let m = data.state_size();
    let start = Instant::now();
    let solved = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        solve(data.clone(), true, None)
    }));
    out.seconds = start.elapsed().as_secs_f64();
    if out.seconds > 10.0 {
        out.problems.push(format!(
            "solve took {:.1} s (N = {})",
            out.seconds,
            case.omegas.len()
        ));
    }
    let solved: RegularisedLoop = match solved {
        Err(_) => {
            out.problems.push("solve panicked".into());
            return out;
        }
        Ok(Err(e)) => {
            // A refusal is excused only when the loop is nearly defective: some dense
            // eigenvalue with κ = ‖xᵢ‖‖yᵢ‖/|yᵢᴴxᵢ| > 1e8 (from U and U⁻¹).
            let kappa = dense_max_condition(&data);
            if e.to_string().contains("coincident roots") && kappa > 1e8 {
                out.refused_near_defective = true;
            } else {
                out.problems
                    .push(format!("solve returned Err: {e} (max dense κ {kappa:.1e})"));
            }
            return out;
        }
        Ok(Ok(s)) => s,
    };
    out.clustered = solved.clustered;
    out.deflated = solved.deflated;
    if solved.roots.len() != m || solved.radii.len() != m {
        out.problems.push(format!(
            "{} roots / {} radii, expected 2N + m = {m}",
            solved.roots.len(),
            solved.radii.len()
        ));
        return out;
    }
    let lambdas: Vec<c64> = (0..m).map(|k| solved.eigenvalue(k)).collect();
    let bounds: Vec<f64> = (0..m).map(|k| solved.error_bound(k)).collect();
    let kappas: Vec<f64> = (0..m)
        .map(|k| {
            let kappa = solved.coordinate(k, &[]).1;
            if kappa.is_finite() {
                kappa.max(1.0)
            } else {
                f64::INFINITY
            }
        })
        .collect();
    for k in 0..m {
        if !(lambdas[k].re.is_finite() && lambdas[k].im.is_finite()) || !(bounds[k] >= 0.0) {
            out.problems.push(format!(
                "root {k}: non-finite {:?} ± {:e}",
                lambdas[k], bounds[k]
            ));
            return out;
        }
    }
    let pole_of = |k: usize| data.pole(solved.roots[k].pole);
    let scale = (0..m).map(|j| data.pole(j).norm()).fold(0.0, f64::max);
    // Conjugate symmetry (to the rounding of `π + δ`; exactness and the documented order
    // "pairs adjacent, Im > 0 first": conjugate_pairs_are_exactly_symmetric).
    let mut paired = vec![false; m];
    for k in 0..m {
        let l = lambdas[k];
        if l.im == 0.0 || paired[k] {
            continue;
        }
        let partner = (0..m).find(|&j| {
            let tol =
                1e-12 * l.norm() + 8.0 * f64::EPSILON * (pole_of(k).norm() + pole_of(j).norm());
            j != k && !paired[j] && (lambdas[j] - l.conj()).norm() <= tol
        });
        match partner {
            Some(j) => {
                paired[j] = true;
                paired[k] = true;
            }
            None => out
                .problems
                .push(format!("root {k} = {l:?} has no conjugate")),
        }
    }
    // Dense reference.
    let a = regularised_state_matrix(&data);
    let norm_a = a.norm_l2();
    let eigen = match faer::linalg::solvers::Eigen::new_from_real(a.as_ref()) {
        Ok(e) => e,
        Err(e) => {
            out.problems
                .push(format!("(reference) dense eigen failed: {e:?}"));
            return out;
        }
    };
    let dense: Vec<c64> = (0..m).map(|k| eigen.S()[k]).collect();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(m * m);
    for (i, d) in dense.iter().enumerate() {
        for (k, l) in lambdas.iter().enumerate() {
            pairs.push(((d - l).norm(), i, k));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut dense_of = vec![usize::MAX; m];
    let mut used = vec![false; m];
    for (_, i, k) in pairs {
        if dense_of[i] == usize::MAX && !used[k] {
            dense_of[i] = k;
            used[k] = true;
        }
    }
    let mut reported = 0;
    for i in 0..m {
        let k = dense_of[i];
        let dist = (dense[i] - lambdas[k]).norm();
        let tol = 1e-9 * lambdas[k].norm() + DENSE_FACTOR * f64::EPSILON * norm_a * kappas[k];
        let ratio = dist / (bounds[k] + tol);
        out.worst_dense = out.worst_dense.max(ratio);
        if !(ratio <= 1.0) && reported < 6 {
            reported += 1;
            out.problems.push(format!(
                "dense {:?} vs root {k} = {:?} (pole {}): |Δ| = {dist:.3e} > bound {:.3e} + \
                 dense tol {tol:.3e} (κ = {:.2e})",
                dense[i], lambdas[k], solved.roots[k].pole, bounds[k], kappas[k]
            ));
        }
    }
    // Direct evaluation of f at the roots away from every coupled pole.
    let coupled_poles: Vec<c64> = (0..data.modes())
        .filter(|&k| data.g * data.actuator[k] * data.feedback[k] != 0.0)
        .flat_map(|k| [data.pole(2 * k), data.pole(2 * k + 1)])
        .chain(
            data.filter
                .iter()
                .flat_map(|f| f.poles.into_iter().take(f.count())),
        )
        .collect();
    let mut reported = 0;
    for k in 0..m {
        let l = lambdas[k];
        let size = l.norm();
        if solved.roots[k].exact || size == 0.0 {
            continue;
        }
        let near = coupled_poles
            .iter()
            .map(|p| (l - p).norm())
            .fold(f64::INFINITY, f64::min);
        if !(near > 1e-6 * size) {
            continue;
        }
        let (f, fp, rounding) = direct_f(&data, l);
        let dist = (f / fp).norm();
        let uncertainty = rounding / fp.norm();
        let ratio = dist / (bounds[k] + 2.0 * uncertainty + 1e-300);
        out.worst_direct = out.worst_direct.max(ratio);
        if !(ratio <= 1.0) && reported < 4 {
            reported += 1;
            out.problems.push(format!(
                "direct f at root {k} = {l:?}: Newton distance {dist:.3e} > bound {:.3e} + \
                 2·rounding {:.3e}",
                bounds[k], uncertainty
            ));
        }
    }
    // Radius sanity on well-conditioned roots.
    let mut reported = 0;
    for k in 0..m {
        let size = lambdas[k].norm();
        if kappas[k] >= 1e3 || size == 0.0 {
            continue;
        }
        let rel = solved.radii[k] / size;
        out.worst_radius_any = out.worst_radius_any.max(rel);
        if size >= 1e-6 * scale {
            out.worst_radius = out.worst_radius.max(rel);
        }
        if solved.radii[k] > (1e-6 * size).max(1e-12 * scale) && reported < 4 {
            reported += 1;
            out.problems.push(format!(
                "root {k} = {:?}: radius {:.3e} = {rel:.2e}|λ| with κ = {:.2e}",
                lambdas[k], solved.radii[k], kappas[k]
            ));
        }
    }
    out
}

/// Runs the cases and panics with every problem found; prints the worst ratios.
pub fn assert_all_clean(label: &str, cases: &[Case]) -> Stats {
    let mut stats = Stats::default();
    let mut failures = Vec::new();
    for case in cases {
        let o = check(case);
        if o.problems.is_empty() {
            stats.add(&o);
        } else {
            failures.push((case.clone(), o));
        }
    }
    eprintln!("{label}: {} cases, {stats:?}", cases.len());
    if !failures.is_empty() {
        let mut msg = format!(
            "{label}: {} of {} cases fail\n",
            failures.len(),
            cases.len()
        );
        for (case, o) in failures.iter().take(8) {
            if case.omegas.len() <= 6 {
                msg.push_str(&format!("  {case:?}\n"));
            } else {
                msg.push_str(&format!(
                    "  N = {}, g = {:e}, filter = {:?}\n",
                    case.omegas.len(),
                    case.g,
                    case.filter
                ));
            }
            for p in o.problems.iter().take(3) {
                msg.push_str(&format!("    - {p}\n"));
            }
        }
        panic!("{msg}");
    }
    stats
}

#[derive(Debug, Default)]
pub struct Stats {
    pub cases: usize,
    pub worst_dense: f64,
    pub worst_direct: f64,
    pub worst_radius: f64,
    pub worst_radius_any: f64,
    pub clustered_cases: usize,
    pub deflated_cases: usize,
    pub refused_near_defective: usize,
    pub slowest: f64,
}

impl Stats {
    pub fn add(&mut self, o: &Outcome) {
        self.cases += 1;
        self.worst_dense = self.worst_dense.max(o.worst_dense);
        self.worst_direct = self.worst_direct.max(o.worst_direct);
        self.worst_radius = self.worst_radius.max(o.worst_radius);
        self.worst_radius_any = self.worst_radius_any.max(o.worst_radius_any);
        self.clustered_cases += (o.clustered > 0) as usize;
        self.deflated_cases += (o.deflated > 0) as usize;
        self.refused_near_defective += o.refused_near_defective as usize;
        self.slowest = self.slowest.max(o.seconds);
    }
}

// ---------------------------------------------------------------------------------------
// Case generators.

pub const DAMPINGS: [f64; 8] = [0.0, 1e-4, 0.01, 0.3, 0.999, 1.001, 5.0, 2.0];

#[derive(Clone, Copy, Debug)]
pub enum Spread {
    LogUniform,
    /// Relative gaps 1e-6..1e-3 (10 % of them 0.1..1).
    Clustered,
    /// Pairs with a relative gap from `gaps`.
    NearlyRepeated,
}

#[derive(Clone, Copy, Debug)]
pub enum Damp {
    Fixed(f64),
    Mixed,
    /// `ζ = a/(2ω) + bω/2`, crossing 1 inside the band (or scaled below it).
    Rayleigh,
}

#[derive(Clone, Copy, Debug)]
pub enum FilterAt {
    None,
    Below(u8),
    Among(u8),
    Above(u8),
}

#[derive(Clone, Copy, Debug)]
pub struct Recipe {
    pub n: usize,
    pub spread: Spread,
    pub damp: Damp,
    pub collocated: bool,
    pub decoupled_fraction: f64,
    /// `|βₖ| ~ gamma ω_ref`.
    pub gamma: f64,
    pub filter: FilterAt,
}

pub fn frequencies(rng: &mut Rng, n: usize, spread: Spread, gaps: &[f64]) -> Vec<f64> {
    match spread {
        Spread::LogUniform => (0..n).map(|_| rng.log_uniform(1e2, 1e9)).collect(),
        Spread::Clustered => {
            let mut w = rng.log_uniform(1e2, 1e8);
            let mut out = Vec::with_capacity(n);
            for _ in 0..n {
                out.push(w);
                let gap = if rng.uniform() < 0.1 {
                    rng.log_uniform(1e-1, 1.0)
                } else {
                    rng.log_uniform(1e-6, 1e-3)
                };
                w *= 1.0 + gap;
            }
            out
        }
        Spread::NearlyRepeated => {
            let mut out = Vec::with_capacity(n);
            while out.len() < n {
                let w = rng.log_uniform(1e2, 1e9);
                out.push(w);
                if out.len() < n {
                    out.push(w * (1.0 + rng.pick(gaps)));
                }
            }
            out
        }
    }
}

pub fn build(rng: &mut Rng, r: &Recipe, gaps: &[f64]) -> Case {
    let omegas = frequencies(rng, r.n, r.spread, gaps);
    let zetas: Vec<f64> = match r.damp {
        Damp::Fixed(z) => vec![z; r.n],
        Damp::Mixed => (0..r.n).map(|_| rng.pick(&DAMPINGS)).collect(),
        Damp::Rayleigh => {
            let lo = omegas.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = omegas.iter().copied().fold(0.0, f64::max);
            let w1 = lo * (hi / lo).powf(rng.range(-0.1, 0.4));
            let w2 = lo * (hi / lo).powf(rng.range(0.6, 1.1));
            // a/(2w) + b w/2 = 1 at w1 and w2.
            let bb = 2.0 / (w1 + w2);
            let aa = bb * w1 * w2;
            let zeta_min = (aa * bb).sqrt();
            let scale = rng.pick(&[1.0, 0.2, 0.01 / zeta_min.max(1e-300)]);
            omegas
                .iter()
                .map(|w| scale * (aa / (2.0 * w) + bb * w / 2.0))
                .map(|z| {
                    if (z - 1.0).abs() <= 2e-9 {
                        1.0 + 3e-9
                    } else {
                        z
                    }
                })
                .collect()
        }
    };
    let mut b: Vec<f64> = (0..r.n)
        .map(|_| rng.normal() * rng.log_uniform(0.1, 10.0))
        .collect();
    let mut s: Vec<f64> = if r.collocated {
        b.clone()
    } else {
        (0..r.n)
            .map(|_| rng.normal() * rng.log_uniform(0.1, 10.0))
            .collect()
    };
    for k in 0..r.n {
        if rng.uniform() < r.decoupled_fraction {
            b[k] = 0.0;
            s[k] = 0.0;
        }
    }
    let coupled: Vec<usize> = (0..r.n).filter(|&k| b[k] != 0.0).collect();
    let mean_bs = if coupled.is_empty() {
        1.0
    } else {
        coupled.iter().map(|&k| (b[k] * s[k]).abs()).sum::<f64>() / coupled.len() as f64
    };
    let lo = omegas.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = omegas.iter().copied().fold(0.0, f64::max);
    let w_ref = match rng.below(3) {
        0 => lo,
        1 => hi,
        _ => (lo * hi).sqrt(),
    };
    let g = r.gamma * w_ref / mean_bs;
    let filter = match r.filter {
        FilterAt::None => None,
        FilterAt::Below(o) => Some((lo * rng.log_uniform(1e-3, 0.5), o)),
        FilterAt::Among(o) => Some((rng.log_uniform(lo, hi), o)),
        FilterAt::Above(o) => Some((hi * rng.log_uniform(2.0, 1e3), o)),
    };
    Case {
        omegas,
        zetas,
        b,
        s,
        g,
        filter,
    }
    .sorted()
}

pub fn random_recipe(rng: &mut Rng, max_n: usize, gammas: &[f64]) -> Recipe {
    let n = if rng.uniform() < 0.5 {
        1 + rng.below(6.min(max_n))
    } else {
        1 + rng.below(max_n)
    };
    let spread = match rng.below(3) {
        0 => Spread::LogUniform,
        1 => Spread::Clustered,
        _ => Spread::NearlyRepeated,
    };
    let damp = match rng.below(3) {
        0 => Damp::Fixed(rng.pick(&DAMPINGS)),
        1 => Damp::Mixed,
        _ => Damp::Rayleigh,
    };
    let order = 1 + rng.below(2) as u8;
    let filter = match rng.below(4) {
        0 => FilterAt::None,
        1 => FilterAt::Below(order),
        2 => FilterAt::Among(order),
        _ => FilterAt::Above(order),
    };
    Recipe {
        n,
        spread,
        damp,
        collocated: rng.uniform() < 0.5,
        decoupled_fraction: rng.pick(&[0.0, 0.0, 0.2, 0.7]),
        gamma: rng.pick(gammas),
        filter,
    }
}

pub fn random_cases(
    seed: u64,
    count: usize,
    min_n: usize,
    max_n: usize,
    gammas: &[f64],
    gaps: &[f64],
) -> Vec<Case> {
    let mut rng = Rng(seed);
    (0..count)
        .map(|_| {
            let mut recipe = random_recipe(&mut rng, max_n, gammas);
            recipe.n = recipe.n.max(min_n);
            build(&mut rng, &recipe, gaps)
        })
        .collect()
}

/// Gains (in units of `ω_ref / mean |bₖsₖ|`) of the regression sweeps: from none to
/// gains that send roots far onto the real axis.
pub const GAMMAS: [f64; 11] = [0.0, 1e-12, 1e-8, 1e-4, 1e-2, 0.3, 1.0, 3.0, 30.0, 1e3, 1e6];

/// Relative gaps of nearly repeated pairs that the routine handles (smaller ones, where
/// near-equal real poles also make complex pairs with |Im| < 1e-9|λ|: the tests below).
pub const SAFE_GAPS: [f64; 3] = [1e-8, 1e-7, 1e-6];

pub const SQRT_HALF: f64 = std::f64::consts::FRAC_1_SQRT_2;
