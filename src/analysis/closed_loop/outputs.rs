//! The loop's exact outputs: the modal coordinates of an initial state ([`ModalCoordinates`]),
//! every output as an [`ExponentialSum`] by residues, the state and its energy at a time.

use faer::c64;

use crate::numeric::exponential_sum::ExponentialSum;
use crate::numeric::secular::{self};

use super::problem::*;

impl ClosedLoop {
    /// The relative error of the initial-value identity of the output `h = z₀`,
    /// `Σₖ aₖ = ‖z₀‖²`, relative to `max(‖z₀‖², Σ |aₖ|)` (large only for a nearly defective
    /// `A`); 0 for an uncertified estimate, whose answer is checked when it is certified.
    pub(super) fn initial_value_error(&self, z0: &[f64], coordinates: &ModalCoordinates) -> f64 {
        if !self.certified {
            return 0.0;
        }
        let y = self.output(z0, coordinates);
        let at_zero: f64 = y.amplitudes.iter().map(|a| a.re).sum();
        let size: f64 = y.amplitudes.iter().map(|a| a.norm()).sum();
        let target: f64 = z0.iter().map(|x| x * x).sum();
        (at_zero - target).abs() / target.max(size).max(f64::MIN_POSITIVE)
    }

    /// The modal coordinates of an initial state `z₀` ([`ModalCoordinates`]), and the relative
    /// error with which they reproduce it: `‖V c − z₀‖ / ‖z₀‖` (dense), or for the
    /// structured route the error of the initial-value identity `Σₖ aₖ = h·z₀` of the output
    /// `h = z₀`, relative to `max(‖z₀‖², Σ |aₖ|)` (large only for a nearly defective `A`).
    pub fn initial_coordinates(&self, z0: &[f64]) -> (ModalCoordinates, f64) {
        // A plant state is extended by the amplifier's states, at rest.
        let mut padded;
        let z0 = if z0.len() < self.state_size() {
            padded = z0.to_vec();
            padded.resize(self.state_size(), 0.0);
            &padded[..]
        } else {
            z0
        };
        match &self.solution {
            Solution::Regularised(solved) => self.regularised_coordinates(solved, z0),
            Solution::Dense(dense) => self.dense_coordinates(dense, z0),
            Solution::Structured(roots) => self.structured_coordinates(roots, z0),
        }
    }

    /// The exact output `h · z(t)` for initial coordinates `c`, as a sum of exponentials.
    ///
    /// The signal is real, so the eigenvalues come in conjugate pairs with conjugate
    /// amplitudes: each pair is kept once, `2 Re(a e^{λt})` for `Im λ > 0`, halving the work
    /// of every later evaluation.
    pub fn output(&self, h: &[f64], c: &ModalCoordinates) -> ExponentialSum {
        self.outputs(&[h], c).pop().expect("one output")
    }

    /// [`output`](Self::output) of several output vectors at once (sharing the per-mode
    /// work of the structured route).
    pub fn outputs(&self, hs: &[&[f64]], c: &ModalCoordinates) -> Vec<ExponentialSum> {
        use rayon::prelude::*;
        let representatives: Vec<(usize, f64)> = self.pair_representatives().collect();
        // The structured route's residues, `h · rₖ = ρₖ (−g) Σᵢ bᵢ (hᵢ ωᵢ + h_{N+i} λₖ)/Dᵢ`
        // over the coupled modes (bᵢ ≠ 0), as Cauchy sums of the weights p = bᵢ hᵢ ωᵢ and
        // q = bᵢ h_{N+i}: the same terms as `residues`, without a call per component.
        let n = self.modes_count();
        let b = &self.single_channel().modal_actuator;
        let coupled: Vec<usize> = (0..n).filter(|&i| b[i] != 0.0).collect();
        let coupled_omegas: Vec<f64> = coupled.iter().map(|&i| self.omegas[i]).collect();
        let weights: Vec<(Vec<f64>, Vec<f64>)> = hs
            .iter()
            .map(|h| {
                (
                    coupled
                        .iter()
                        .map(|&i| b[i] * h[i] * self.omegas[i])
                        .collect(),
                    coupled.iter().map(|&i| b[i] * h[n + i]).collect(),
                )
            })
            .collect();
        let g = self.single_channel().damping();
        let amplitude = |&(k, weight): &(usize, f64)| -> Vec<c64> {
            if let Solution::Structured(roots) = &self.solution {
                let root = &roots[k];
                if !root.deflated {
                    let (lambda, e) = (root.value(), root.square_offset());
                    let scale = c.weights[k] * (-g * weight);
                    let mut values = Vec::with_capacity(hs.len());
                    for pair in weights.chunks(2) {
                        if let [(p1, q1), (p2, q2)] = pair {
                            let ([a, b, c, d], []) = secular::cauchy_sums(
                                root.pole,
                                e,
                                &coupled_omegas,
                                [p1, q1, p2, q2],
                                [],
                            );
                            values.push((a + lambda * b) * scale);
                            values.push((c + lambda * d) * scale);
                        } else {
                            let (p, q) = &pair[0];
                            let ([a, b], []) =
                                secular::cauchy_sums(root.pole, e, &coupled_omegas, [p, q], []);
                            values.push((a + lambda * b) * scale);
                        }
                    }
                    return values;
                }
            }
            let mut values = vec![c64::new(0.0, 0.0); hs.len()];
            self.residues(k, c, |i, r| {
                for (value, h) in values.iter_mut().zip(hs) {
                    *value += r * h[i];
                }
            });
            values.iter().map(|v| v * weight).collect()
        };
        let amplitudes: Vec<Vec<c64>> = if representatives.len() * hs.len() >= 512 {
            representatives.par_iter().map(amplitude).collect()
        } else {
            representatives.iter().map(amplitude).collect()
        };
        let rates: Vec<c64> = representatives
            .iter()
            .map(|&(k, _)| self.output_rate(k))
            .collect();
        (0..hs.len())
            .map(|o| ExponentialSum {
                amplitudes: amplitudes.iter().map(|a| a[o]).collect(),
                rates: rates.clone(),
            })
            .collect()
    }

    /// Calls `visit(i, rᵢ)` with every nonzero component `rᵢ` (index into `z`, 2N) of the
    /// residue vector of eigenvalue `k` in the state `z(t) = Σₖ rₖ e^{λₖt}`.
    pub(super) fn residues(
        &self,
        k: usize,
        c: &ModalCoordinates,
        mut visit: impl FnMut(usize, c64),
    ) {
        let n = self.modes_count();
        let roots = match &self.solution {
            Solution::Regularised(solved) => {
                let weight = c.weights[k];
                solved.right(k, |i, v| visit(i, v * weight));
                return;
            }
            Solution::Dense(dense) => {
                let vectors = &dense.eigenvectors;
                for i in 0..vectors.nrows() {
                    visit(i, vectors[(i, k)] * c.weights[k]);
                }
                return;
            }
            Solution::Structured(roots) => roots,
        };
        let root = &roots[k];
        let channel = self.single_channel();
        let (omegas, b, s) = (
            &self.omegas,
            &channel.modal_actuator,
            &channel.modal_feedback,
        );
        let g = self.single_channel().damping();
        let rho = c.weights[k];
        if root.deflated {
            let m = root.mode;
            let z0 = &c.z0;
            // The plant pole's own residue ½[[1, −i], [i, 1]] z₀ₘ.
            let (z1, z2) = (z0[m], z0[n + m]);
            let mut own = (c64::new(0.5 * z1, -0.5 * z2), c64::new(0.5 * z2, 0.5 * z1));
            if s[m] == 0.0 && b[m] != 0.0 {
                // Residue of Q_h at iωₘ times R(iωₘ)/f(iωₘ): −g bₘ ½(−i, 1).
                let x = c.extra[k] * (-g * b[m] * 0.5);
                own.0 += c64::new(0.0, -1.0) * x;
                own.1 += x;
            }
            visit(m, own.0);
            visit(n + m, own.1);
            if rho != c64::new(0.0, 0.0) {
                let w = omegas[m];
                for i in (0..n).filter(|&i| i != m && b[i] != 0.0) {
                    let d = (omegas[i] - w) * (omegas[i] + w);
                    let x = rho * (-g * b[i] / d);
                    visit(i, x * omegas[i]);
                    visit(n + i, x * c64::new(0.0, w));
                }
            }
            return;
        }
        let lambda = root.value();
        let e = root.square_offset();
        for i in 0..n {
            if b[i] == 0.0 {
                continue;
            }
            let x = rho * fast_inverse(root.square_plus(e, omegas[i])) * (-g * b[i]);
            visit(i, x * omegas[i]);
            visit(n + i, x * lambda);
        }
    }

    /// The eigenvalues that stand for their conjugate pairs, `(k, weight)` with `Im λₖ ≥ 0`
    /// and weight 2 for a pair (`2 Re(a e^{λt})`), 1 for a real eigenvalue: the order of the
    /// components of every [`output`](Self::output).
    pub fn pair_representatives(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.eigenvalues
            .iter()
            .enumerate()
            .filter(|(_, l)| l.im >= 0.0)
            .map(|(k, l)| (k, if l.im > 0.0 { 2.0 } else { 1.0 }))
    }

    /// A first-order bound of how far the eigenvalue errors can move an output `y` of
    /// [`output`](Self::output) anywhere on `[0, window]`:
    ///
    /// ```text
    /// |δy(t)| ≤ Σₖ |aₖ| δλₖ t e^{Re λₖ t} ≤ Σₖ |aₖ| δλₖ min(T, 1/(e |Re λₖ|))
    /// ```
    ///
    /// with `δλₖ` the [`error_bounds`](Self::error_bounds) (`y` must come from `output`).
    pub fn output_error(&self, y: &ExponentialSum, window: f64) -> f64 {
        let bounds = self
            .pair_representatives()
            .map(|(k, _)| self.error_bounds[k]);
        y.amplitudes
            .iter()
            .zip(&y.rates)
            .zip(bounds)
            .map(|((a, l), bound)| {
                let exposure = if l.re < 0.0 {
                    window.min(1.0 / (std::f64::consts::E * -l.re))
                } else {
                    window * (l.re * window).exp()
                };
                a.norm() * bound * exposure
            })
            .sum()
    }

    /// The residue vectors `rₖ` of the state (×2 for a conjugate pair), one per
    /// [`pair_representatives`](Self::pair_representatives): `z(t) = Re Σ rₖ e^{λₖt}`.
    pub fn state_modes(&self, c: &ModalCoordinates) -> Vec<Vec<c64>> {
        let size = self.state_size();
        self.pair_representatives()
            .map(|(k, weight)| {
                let mut r = vec![c64::new(0.0, 0.0); size];
                self.residues(k, c, |i, x| r[i] += x * weight);
                r
            })
            .collect()
    }

    /// The state `z(t)` (O(N²)).
    pub fn state_at(&self, c: &ModalCoordinates, t: f64) -> Vec<f64> {
        let mut z = vec![0.0; self.state_size()];
        for (k, weight) in self.pair_representatives() {
            let phase = (self.eigenvalues[k] * t).exp() * weight;
            self.residues(k, c, |i, r| z[i] += (r * phase).re);
        }
        z
    }

    /// `F(t) = ½ ‖z(t)‖²` (J).
    pub fn energy_at(&self, c: &ModalCoordinates, t: f64) -> f64 {
        0.5 * self.state_at(c, t).iter().map(|x| x * x).sum::<f64>()
    }
}
