//! Inverse iteration on a banded symmetric-definite pencil `K x = λ M x`: every `ω_k` and
//! the projections `φ_kᵀ r` of its mass-normalised vector on a few rows, no vector kept.
//! The method (refinement rule, clusters, residual check) is described in
//! [`crate::analysis::modal_projections`], which applies it to a model's `K` and `M`.

use faer::MatRef;

use crate::error::{Error, Result};
use crate::numeric::band_lu::{BandLu, BandLuError};
use crate::numeric::dense;
use crate::numeric::sym_band::{dot, factor_shifted, start_vector_into, SymBand};

mod rows;
use rows::{banded_groups, signed_projections, sparse_rows};

/// Largest accepted relative eigenpair residual `‖(K − ω² M) x‖ / (‖K‖∞ ‖x‖)`.
pub const RESIDUAL_TOLERANCE: f64 = 1e-11;

/// Gap (in units of the eigenvalue error bounds) below which refined neighbours are
/// recomputed as a cluster (pass 2).
const CLUSTER_FACTOR: f64 = 10.0;
/// Relative gap below which neighbours always form a cluster (exactly multiple eigenvalues
/// come out of the banded route separated by a few rounding errors).
pub(crate) const CLUSTER_RELATIVE: f64 = 1e-8;

/// Inverse iterations per mode at most; the iteration stops earlier once the M-norm change
/// of the vector is below [`CONVERGED`].
const MAX_ITERATIONS: usize = 8;
const CONVERGED: f64 = 1e-11;
/// An M-norm change above this after the second solve switches to Rayleigh-quotient shifts.
const SLOW: f64 = 1e-6;

const STAGE: &str = "modal projections";

/// Frequencies and modal projections of all modes.
#[derive(Debug, Clone)]
pub struct ModalProjections {
    /// ω_k (rad/s), all N = n_dofs, ascending.
    pub angular_frequencies: Vec<f64>,
    /// `projections[r][k] = φ_kᵀ rows[r]`, φ_k mass-normalised with the sign convention of
    /// `modal()` (tip deflection ≥ 0, else the largest-magnitude entry positive).
    pub projections: Vec<Vec<f64>>,
    /// Largest relative eigenpair residual ‖(K − ω_k² M) x_k‖₂ / (‖K‖∞ ‖x_k‖₂).
    pub max_residual: f64,
}

/// Statistics of a run (for the tests and timing notes).
#[derive(Debug, Clone, Default)]
pub(crate) struct Stats {
    pub(crate) largest_cluster: usize,
    pub clusters: usize,
    pub solves: usize,
    pub factorisations: usize,
    pub rayleigh_quotient_modes: usize,
    /// max |θ_RQ − λ_band| / (β_band λ_band) over the modes that use the Rayleigh quotient:
    /// how tight the a-priori bound of the banded eigenvalues is.
    pub band_error_ratio: f64,
    /// Modes whose shift was updated to the Rayleigh quotient (slow convergence).
    pub shift_updates: usize,
    /// Groups recomputed as clusters after the first pass.
    pub second_pass_clusters: usize,
}

impl Stats {
    /// Adds the counts of `other` (a thread's share of the first pass).
    fn absorb(&mut self, other: &Stats) {
        self.largest_cluster = self.largest_cluster.max(other.largest_cluster);
        self.clusters += other.clusters;
        self.solves += other.solves;
        self.factorisations += other.factorisations;
        self.rayleigh_quotient_modes += other.rayleigh_quotient_modes;
        self.band_error_ratio = self.band_error_ratio.max(other.band_error_ratio);
        self.shift_updates += other.shift_updates;
        self.second_pass_clusters += other.second_pass_clusters;
    }
}

/// Every `ω_k` and `φ_kᵀ rows[r]` of the pencil `(stiffness, mass)` of half-bandwidth `b`
/// (only the band is read); the rows are checked by the caller (length `n`, finite).
pub(crate) fn band_projections(
    stiffness: MatRef<'_, f64>,
    mass: MatRef<'_, f64>,
    b: usize,
    rows: &[&[f64]],
) -> Result<(ModalProjections, Stats)> {
    let n = stiffness.nrows();
    let lambdas = crate::numeric::band_eigen::banded_generalized_eigenvalues(stiffness, mass, b)
        .map_err(|e| Error::Numerical {
            stage: STAGE,
            detail: e.to_string(),
        })?;
    let sparse = sparse_rows(rows);
    let rows = sparse.as_slice();
    let mut out = ModalProjections {
        angular_frequencies: Vec::with_capacity(n),
        projections: vec![Vec::with_capacity(n); rows.len()],
        max_residual: 0.0,
    };
    if n == 0 {
        return Ok((out, Stats::default()));
    }
    if lambdas[0].is_nan() || lambdas[0] <= 0.0 || lambdas.iter().any(|l| !l.is_finite()) {
        return Err(Error::Numerical {
            stage: STAGE,
            detail: format!(
                "eigenvalues not finite and positive (λ_min = {}, λ_max = {})",
                lambdas[0],
                lambdas[n - 1]
            ),
        });
    }
    let k = SymBand::from_dense(stiffness, b);
    let m = SymBand::from_dense(mass, b);
    let solver = Solver {
        n,
        b,
        k: &k,
        m: &m,
        k_norm: k.norm_inf(),
        lambdas: &lambdas,
    };
    // Pass 1: every mode on its own, except groups of (nearly) multiple banded eigenvalues.
    let mut modes: Vec<Option<ModeResult>> = (0..n).map(|_| None).collect();
    let groups = banded_groups(&lambdas, CLUSTER_RELATIVE);
    let mut stats = solver.first_pass(&groups, rows, &mut modes)?;
    // Pass 2: neighbours whose refined eigenvalues are not separated by much more than their
    // error bounds (or a mode whose iteration left its interval) are recomputed together as
    // a cluster.
    solver.second_pass(&groups, rows, &mut modes, &mut stats)?;
    let eigenvalues = checked_modes(modes, &lambdas, &mut out)?;
    out.angular_frequencies = eigenvalues.iter().map(|l| l.sqrt()).collect();
    Ok((out, stats))
}

/// `(θ, error, ok)` of mode `k`, an error if it was not computed.
fn mode_result(k: usize, modes: &[Option<ModeResult>]) -> Result<(f64, f64, bool)> {
    modes[k]
        .as_ref()
        .map(|m| (m.estimate.theta, m.estimate.error, m.estimate.ok))
        .ok_or_else(|| Error::Numerical {
            stage: STAGE,
            detail: format!("mode {} not computed", k + 1),
        })
}

/// The eigenvalues of the computed modes (sorted, their projections with them), their
/// projections and largest residual into `out`; an error for a mode that left its interval
/// or whose residual is too large.
fn checked_modes(
    modes: Vec<Option<ModeResult>>,
    lambdas: &[f64],
    out: &mut ModalProjections,
) -> Result<Vec<f64>> {
    let n = modes.len();
    let mut eigenvalues = Vec::with_capacity(n);
    for (k, mode) in modes.into_iter().enumerate() {
        let mode = mode.ok_or_else(|| Error::Numerical {
            stage: STAGE,
            detail: format!("mode {} not computed", k + 1),
        })?;
        if !mode.estimate.ok {
            return Err(Error::Numerical {
                stage: STAGE,
                detail: format!(
                    "mode {}: inverse iteration left the mode (eigenvalue {:.6e}, banded \
                     eigenvalue {:.6e})",
                    k + 1,
                    mode.estimate.theta,
                    lambdas[k]
                ),
            });
        }
        if mode.estimate.residual.is_nan() || mode.estimate.residual > RESIDUAL_TOLERANCE {
            return Err(Error::Numerical {
                stage: STAGE,
                detail: format!(
                    "mode {} (λ = {:.6e}): eigenpair residual {:.2e} exceeds \
                     {RESIDUAL_TOLERANCE:.0e}",
                    k + 1,
                    mode.estimate.theta,
                    mode.estimate.residual
                ),
            });
        }
        out.max_residual = out.max_residual.max(mode.estimate.residual);
        for (p, v) in out.projections.iter_mut().zip(&mode.projections) {
            p.push(*v);
        }
        eigenvalues.push(mode.estimate.theta);
    }
    // Refinement keeps the order except, at worst, within round-off inside a cluster.
    if eigenvalues.windows(2).any(|w| w[1] < w[0]) {
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| eigenvalues[a].total_cmp(&eigenvalues[b]));
        eigenvalues = order.iter().map(|&i| eigenvalues[i]).collect();
        for p in &mut out.projections {
            *p = order.iter().map(|&i| p[i]).collect();
        }
    }
    Ok(eigenvalues)
}

/// Per-thread storage: the factorisation and the vectors of a singleton mode (no allocation
/// per mode).
struct Workspace {
    lu: Option<BandLu>,
    x: Vec<f64>,
    mx: Vec<f64>,
    y: Vec<f64>,
    my: Vec<f64>,
}

impl Workspace {
    fn new(n: usize) -> Workspace {
        Workspace {
            lu: None,
            x: vec![0.0; n],
            mx: vec![0.0; n],
            y: vec![0.0; n],
            my: vec![0.0; n],
        }
    }
}

/// One mode's eigenvalue estimate and its checks (a singleton's vector is left in
/// [`Workspace::x`]; a cluster's travels with it, [`Pair`]).
struct Estimate {
    /// The eigenvalue `θ = ω²`.
    theta: f64,
    /// `‖K x − θ M x‖ / (‖K‖ ‖x‖)`.
    residual: f64,
    /// Absolute error bound of `theta` (β of the chosen estimate times the eigenvalue).
    error: f64,
    /// Whether the eigenvalue stayed within half the gap to the neighbouring banded values.
    ok: bool,
}

/// One computed eigenpair of a cluster (the vector still attached).
struct Pair {
    estimate: Estimate,
    x: Vec<f64>,
}

/// What is kept of a mode once its vector is discarded.
struct ModeResult {
    estimate: Estimate,
    projections: Vec<f64>,
}

struct Solver<'a> {
    n: usize,
    b: usize,
    k: &'a SymBand,
    m: &'a SymBand,
    k_norm: f64,
    lambdas: &'a [f64],
}

impl Solver<'_> {
    /// Pass 1 of [`band_projections`]: each group of `groups` on its own. The groups are
    /// independent: contiguous runs of them go to the threads of rayon's pool, each with its
    /// own factorisation storage. Returns the pass's statistics.
    fn first_pass(
        &self,
        groups: &[(usize, usize)],
        rows: &[Vec<(usize, f64)>],
        modes: &mut [Option<ModeResult>],
    ) -> Result<Stats> {
        use rayon::prelude::*;
        let n = self.n;
        let runs = (4 * rayon::current_num_threads()).min(groups.len()).max(1);
        let per_run = groups.len().div_ceil(runs);
        let mut slices = Vec::with_capacity(runs);
        let mut rest: &mut [Option<ModeResult>] = modes;
        let mut offset = 0;
        for run in groups.chunks(per_run) {
            let end = run.last().expect("non-empty run").1;
            let (head, tail) = std::mem::take(&mut rest).split_at_mut(end - offset);
            slices.push((run, offset, head));
            rest = tail;
            offset = end;
        }
        let results: Vec<Result<Stats>> = slices
            .into_par_iter()
            .map(|(run, offset, slice)| {
                let mut workspace = Workspace::new(n);
                let mut local = Stats::default();
                for &(lo, hi) in run {
                    self.group_into(lo, hi, rows, &mut workspace, slice, offset, &mut local)?;
                }
                Ok(local)
            })
            .collect();
        let mut stats = Stats::default();
        for local in results {
            stats.absorb(&local?);
        }
        Ok(stats)
    }

    /// Pass 2 of [`band_projections`]: runs of neighbours that pass 1 left too close
    /// together (or a mode that left its interval, with its neighbours), recomputed as one
    /// cluster unless pass 1 already had exactly that group.
    fn second_pass(
        &self,
        groups: &[(usize, usize)],
        rows: &[Vec<(usize, f64)>],
        modes: &mut [Option<ModeResult>],
        stats: &mut Stats,
    ) -> Result<()> {
        let n = self.n;
        let first_pass_clusters: std::collections::HashSet<(usize, usize)> = groups
            .iter()
            .copied()
            .filter(|(start, end)| end - start > 1)
            .collect();
        let mut joined = vec![false; n];
        for k in 0..n {
            let (theta, error, ok) = mode_result(k, modes)?;
            if k > 0 {
                let (previous, previous_error, _) = mode_result(k - 1, modes)?;
                if theta - previous
                    <= CLUSTER_FACTOR * (error + previous_error) + CLUSTER_RELATIVE * theta.abs()
                {
                    joined[k] = true;
                }
            }
            if !ok {
                joined[k] = k > 0;
                if k + 1 < n {
                    joined[k + 1] = true;
                }
            }
        }
        let mut workspace = Workspace::new(n);
        let mut start = 0;
        while start < n {
            let mut end = start + 1;
            while end < n && joined[end] {
                end += 1;
            }
            if end - start > 1 && !first_pass_clusters.contains(&(start, end)) {
                stats.second_pass_clusters += 1;
                self.group_into(start, end, rows, &mut workspace, modes, 0, stats)?;
            }
            start = end;
        }
        Ok(())
    }

    /// Computes modes `lo..hi` (one singleton or one cluster) into `modes` (whose first
    /// entry is mode `offset`), vectors discarded after their projections.
    #[allow(clippy::too_many_arguments)]
    fn group_into(
        &self,
        lo: usize,
        hi: usize,
        rows: &[Vec<(usize, f64)>],
        workspace: &mut Workspace,
        modes: &mut [Option<ModeResult>],
        offset: usize,
        stats: &mut Stats,
    ) -> Result<()> {
        stats.clusters += 1;
        stats.largest_cluster = stats.largest_cluster.max(hi - lo);
        if hi - lo == 1 {
            let single = self.singleton(lo, workspace, stats)?;
            modes[lo - offset] = Some(ModeResult {
                estimate: single,
                projections: signed_projections(rows, &workspace.x),
            });
            return Ok(());
        }
        let pairs = self.cluster(lo, hi, &mut workspace.lu, stats)?;
        for (k, pair) in (lo..hi).zip(pairs) {
            modes[k - offset] = Some(ModeResult {
                projections: signed_projections(rows, &pair.x),
                estimate: pair.estimate,
            });
        }
        Ok(())
    }

    /// LU of `K − σ M` into `lu` (its storage reused when present); an exactly singular
    /// pivot moves σ by 1e-12 (then 1.6e-11, 2.6e-10, 4.1e-9) relative and retries.
    fn factor(&self, sigma: f64, lu: &mut Option<BandLu>, stats: &mut Stats) -> Result<()> {
        let mut s = sigma;
        let mut last = String::new();
        let (k, m) = (self.k, self.m);
        for attempt in 0..4 {
            stats.factorisations += 1;
            // The band of K − s M straight from the two band arrays (b = 3 with a constant
            // width: the column loops unroll).
            let result = if self.b == 3 {
                factor_shifted(lu, self.n, 3, &k.data, &m.data, s)
            } else {
                factor_shifted(lu, self.n, self.b, &k.data, &m.data, s)
            };
            match result {
                Ok(()) => return Ok(()),
                Err(e @ BandLuError::ZeroPivot { .. }) => {
                    last = e.to_string();
                    // Move σ off the eigenvalue by 1e-12, 1.6e-11, 2.6e-10 relative: far below
                    // the gaps that inverse iteration needs, far above the few ulps at which
                    // an exactly singular pivot can recur.
                    s = sigma * (1.0 + 1e-12 * f64::from(1u32 << (4 * attempt)));
                }
                Err(e) => {
                    return Err(Error::Numerical {
                        stage: STAGE,
                        detail: format!("factorising K − σ M (σ = {sigma:e}): {e}"),
                    })
                }
            }
        }
        *lu = None;
        Err(Error::Numerical {
            stage: STAGE,
            detail: format!("K − σ M singular for σ = {sigma:e}: {last}"),
        })
    }

    /// `x ← (K − σ M)⁻¹ M x`.
    fn step(
        &self,
        lu: &Option<BandLu>,
        x: &mut [f64],
        work: &mut [f64],
        stats: &mut Stats,
    ) -> Result<()> {
        stats.solves += 1;
        self.m.matvec(x, work);
        let lu = lu.as_ref().ok_or_else(|| Error::Numerical {
            stage: STAGE,
            detail: "no factorisation".into(),
        })?;
        lu.solve_in_place(work).map_err(|e| Error::Numerical {
            stage: STAGE,
            detail: e.to_string(),
        })?;
        if work.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical {
                stage: STAGE,
                detail: "inverse iteration overflowed".into(),
            });
        }
        x.copy_from_slice(work);
        Ok(())
    }

    /// Scales `x` to `xᵀ M x = 1`.
    fn m_normalise(&self, x: &mut [f64], work: &mut [f64]) -> Result<()> {
        // Pre-scale by the largest entry so that the quadratic form cannot overflow.
        let big = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if !(big > 0.0 && big.is_finite()) {
            return Err(Error::Numerical {
                stage: STAGE,
                detail: "inverse iteration produced a zero or non-finite vector".into(),
            });
        }
        x.iter_mut().for_each(|v| *v /= big);
        self.m.matvec(x, work);
        let q = dot(x, work);
        if q.is_nan() || q <= 0.0 {
            return Err(Error::Numerical {
                stage: STAGE,
                detail: format!("xᵀ M x = {q:e} not positive"),
            });
        }
        let s = 1.0 / q.sqrt();
        x.iter_mut().for_each(|v| *v *= s);
        Ok(())
    }

    fn start_vector(&self, mode: usize) -> Vec<f64> {
        let mut x = vec![0.0; self.n];
        start_vector_into(mode, &mut x);
        x
    }

    /// Rayleigh quotient of `x` and its relative rounding bound `β_RQ`; leaves `K x` in
    /// `kx` and `M x` in `mx`.
    fn rayleigh_quotient(&self, x: &[f64], kx: &mut [f64], mx: &mut [f64]) -> (f64, f64) {
        let (xkx, ak) = self.k.matvec_forms(x, kx);
        let (xmx, am) = self.m.matvec_forms(x, mx);
        let bound = (2 * self.b + 1) as f64 * f64::EPSILON * (ak / xkx.abs() + am / xmx);
        (xkx / xmx, bound)
    }

    /// Relative bound `β_band` of the banded eigenvalue of mode `k`.
    fn band_bound(&self, k: usize) -> f64 {
        f64::EPSILON * (self.lambdas[k] / self.lambdas[0] + 1.0)
    }

    /// Half the distance of the banded eigenvalues `lo..hi` to their outside neighbours.
    fn half_gap(&self, lo: usize, hi: usize) -> f64 {
        let below = if lo > 0 {
            self.lambdas[lo] - self.lambdas[lo - 1]
        } else {
            f64::INFINITY
        };
        let above = if hi < self.n {
            self.lambdas[hi] - self.lambdas[hi - 1]
        } else {
            f64::INFINITY
        };
        0.5 * below.min(above)
    }

    /// One well-separated mode: fixed-shift inverse iteration (σ = banded eigenvalue), then
    /// the eigenvalue rule of the module documentation.
    ///
    /// Usually the banded eigenvalue is far closer to λ_k than the gap and one or two solves
    /// suffice; slow convergence switches to Rayleigh-quotient shifts, and a mode that leaves
    /// its interval is flagged (`ok = false`) for pass 2.
    fn singleton(&self, k: usize, ws: &mut Workspace, stats: &mut Stats) -> Result<Estimate> {
        let lambda = self.lambdas[k];
        self.factor(lambda, &mut ws.lu, stats)?;
        let Workspace { lu, x, mx, y, my } = ws;
        let mut lu = std::borrow::Cow::Borrowed(lu.as_ref().ok_or_else(|| Error::Numerical {
            stage: STAGE,
            detail: "no factorisation".into(),
        })?);
        // x M-normalised and mx = M x throughout.
        start_vector_into(k, x);
        let q = self.m.matvec_dot(x, mx);
        let s = 1.0 / q.sqrt();
        x.iter_mut().for_each(|v| *v *= s);
        mx.iter_mut().for_each(|v| *v *= s);
        for iteration in 0..MAX_ITERATIONS {
            stats.solves += 1;
            y.copy_from_slice(mx);
            lu.solve_in_place(y).map_err(|e| Error::Numerical {
                stage: STAGE,
                detail: e.to_string(),
            })?;
            let big = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if !(big > 0.0 && big.is_finite()) {
                return Err(Error::Numerical {
                    stage: STAGE,
                    detail: format!("mode {}: inverse iteration broke down", k + 1),
                });
            }
            // y ← y / big and yᵀ M x in one pass
            let mut ymx = 0.0;
            for (v, w) in y.iter_mut().zip(mx.iter()) {
                *v /= big;
                ymx += *v * w;
            }
            let q = self.m.matvec_dot(y, my);
            if q.is_nan() || q <= 0.0 {
                return Err(Error::Numerical {
                    stage: STAGE,
                    detail: format!("mode {}: yᵀ M y = {q:e} not positive", k + 1),
                });
            }
            // Scale to M-norm 1 with the sign of the previous iterate.
            let s = ymx.signum() / q.sqrt();
            let mut change = 0.0;
            for (((xi, mxi), yi), myi) in x.iter_mut().zip(mx.iter_mut()).zip(&*y).zip(&*my) {
                let (a, b) = (s * yi, s * myi);
                change += (a - *xi) * (b - *mxi);
                *xi = a;
                *mxi = b;
            }
            let change = change.max(0.0).sqrt();
            if iteration > 0 && change < CONVERGED {
                break;
            }
            if iteration > 0 && change > SLOW && iteration + 1 < MAX_ITERATIONS {
                // Slow convergence: the banded eigenvalue is not close enough; continue with
                // the Rayleigh quotient as shift (Rayleigh-quotient iteration) while it stays
                // inside this mode's interval.
                let (rq, _) = self.rayleigh_quotient(x, y, my);
                if (rq - lambda).abs() < self.half_gap(k, k + 1) {
                    stats.shift_updates += 1;
                    let mut f = Some(BandLu::clone(&lu));
                    self.factor(rq, &mut f, stats)?;
                    if let Some(f) = f {
                        lu = std::borrow::Cow::Owned(f);
                    }
                }
            }
        }
        let (kx, mx) = (y, my);
        let (rq, rq_bound) = self.rayleigh_quotient(x, kx, mx);
        let ok = (rq - lambda).abs() < self.half_gap(k, k + 1);
        let (theta, error) = if rq_bound < self.band_bound(k) {
            stats.rayleigh_quotient_modes += 1;
            if ok {
                stats.band_error_ratio = stats
                    .band_error_ratio
                    .max((rq - lambda).abs() / (self.band_bound(k) * lambda));
            }
            (rq, rq_bound * rq.abs())
        } else {
            (lambda, self.band_bound(k) * lambda)
        };
        let residual = self.residual(theta, x, kx, mx);
        Ok(Estimate {
            theta,
            residual,
            error,
            ok,
        })
    }

    /// `‖x − s p‖_M` with the sign `s` of `pᵀ M x`; flips `x` to match `p`.
    fn aligned_change(&self, x: &mut [f64], p: &[f64], work: &mut [f64], d: &mut [f64]) -> f64 {
        self.m.matvec(p, work);
        if dot(x, work) < 0.0 {
            x.iter_mut().for_each(|v| *v = -*v);
        }
        d.iter_mut()
            .zip(x.iter().zip(p))
            .for_each(|(t, (a, b))| *t = a - b);
        self.m.matvec(d, work);
        dot(d, work).max(0.0).sqrt()
    }

    /// A cluster of close modes `lo..hi`: fixed-shift inverse iteration with
    /// M-orthogonalisation against the earlier vectors of the cluster, then Rayleigh–Ritz.
    fn cluster(
        &self,
        lo: usize,
        hi: usize,
        lu: &mut Option<BandLu>,
        stats: &mut Stats,
    ) -> Result<Vec<Pair>> {
        let c = hi - lo;
        let n = self.n;
        let mut work = vec![0.0; n];
        let mut scratch = vec![0.0; n];
        let mut vectors: Vec<Vec<f64>> = Vec::with_capacity(c);
        let mut m_vectors: Vec<Vec<f64>> = Vec::with_capacity(c);
        let mut last_sigma = f64::NEG_INFINITY;
        for k in lo..hi {
            let mut sigma = self.lambdas[k];
            let min_step = 10.0 * f64::EPSILON * sigma.abs();
            if sigma - last_sigma < min_step {
                sigma = last_sigma + min_step;
            }
            last_sigma = sigma;
            self.factor(sigma, lu, stats)?;
            let mut x = self.start_vector(k);
            self.orthogonalise(&mut x, &vectors, &m_vectors);
            self.m_normalise(&mut x, &mut work)?;
            let mut previous = x.clone();
            for iteration in 0..MAX_ITERATIONS {
                self.step(lu, &mut x, &mut work, stats)?;
                self.m_normalise(&mut x, &mut work)?;
                self.orthogonalise(&mut x, &vectors, &m_vectors);
                self.orthogonalise(&mut x, &vectors, &m_vectors);
                self.m_normalise(&mut x, &mut work)?;
                let change = self.aligned_change(&mut x, &previous, &mut work, &mut scratch);
                if iteration > 1 && change < CONVERGED {
                    break;
                }
                previous.copy_from_slice(&x);
            }
            let mut mx = vec![0.0; n];
            self.m.matvec(&x, &mut mx);
            vectors.push(x);
            m_vectors.push(mx);
        }
        // Rayleigh–Ritz: A = Xᵀ K X (Xᵀ M X = I up to round-off).
        let kx: Vec<Vec<f64>> = vectors
            .iter()
            .map(|x| {
                let mut y = vec![0.0; n];
                self.k.matvec(x, &mut y);
                y
            })
            .collect();
        let a = faer::Mat::from_fn(c, c, |i, j| {
            0.5 * (dot(&vectors[i], &kx[j]) + dot(&vectors[j], &kx[i]))
        });
        let (theta, q) = dense::symmetric_eigen(a.as_ref(), true)?;
        let q = q.ok_or_else(|| Error::Numerical {
            stage: STAGE,
            detail: "no Ritz vectors".into(),
        })?;
        let half_gap = self.half_gap(lo, hi);
        let mut pairs = Vec::with_capacity(c);
        for j in 0..c {
            let mut x = vec![0.0; n];
            for (i, v) in vectors.iter().enumerate() {
                let w = q[(i, j)];
                x.iter_mut().zip(v).for_each(|(s, t)| *s += w * t);
            }
            self.m_normalise(&mut x, &mut work)?;
            let k = lo + j;
            let lambda = self.lambdas[k];
            let (rq, rq_bound) = self.rayleigh_quotient(&x, &mut work, &mut scratch);
            let (value, error) = if rq_bound < self.band_bound(k) {
                stats.rayleigh_quotient_modes += 1;
                (rq, rq_bound * rq.abs())
            } else {
                (lambda, self.band_bound(k) * lambda)
            };
            let miss = (theta[j] - lambda).abs();
            if miss.is_nan() || miss >= half_gap {
                return Err(Error::Numerical {
                    stage: STAGE,
                    detail: format!(
                        "cluster of modes {}..={}: Ritz value {:.6e} does not match the banded \
                         eigenvalue {lambda:.6e}",
                        lo + 1,
                        hi,
                        theta[j]
                    ),
                });
            }
            let residual = self.residual(value, &x, &work, &scratch);
            pairs.push(Pair {
                estimate: Estimate {
                    theta: value,
                    residual,
                    error,
                    ok: true,
                },
                x,
            });
        }
        Ok(pairs)
    }

    /// `x ← x − Σ (vᵀ M x) v` over the stored cluster vectors (`m_v = M v`).
    fn orthogonalise(&self, x: &mut [f64], vectors: &[Vec<f64>], m_vectors: &[Vec<f64>]) {
        for (v, mv) in vectors.iter().zip(m_vectors) {
            let c = dot(mv, x);
            x.iter_mut().zip(v).for_each(|(s, t)| *s -= c * t);
        }
    }

    /// Relative residual `‖(K − θ M) x‖₂ / (‖K‖∞ ‖x‖₂)` from `kx = K x`, `mx = M x`.
    fn residual(&self, theta: f64, x: &[f64], kx: &[f64], mx: &[f64]) -> f64 {
        // ‖K x − θ M x‖² and ‖x‖² in one pass
        let (mut r, mut xx) = (0.0, 0.0);
        for ((a, b), v) in kx.iter().zip(mx).zip(x) {
            r += (a - theta * b).powi(2);
            xx += v * v;
        }
        r.sqrt() / (self.k_norm * xx.sqrt())
    }
}
