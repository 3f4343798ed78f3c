//! Signals that are exact sums of complex exponentials, `y(t) = Re Σₖ aₖ e^{λₖ t}`.
//!
//! Every output of the linear closed loop has this form (eigen-decomposition of the state
//! matrix), so its value, its derivative, its peak and its last crossing of a level can be
//! found on the continuous signal, without time-step error.
//!
//! # What is guaranteed
//!
//! Both searches ([`ExponentialSum::peak_abs`], [`ExponentialSum::last_crossing`]) are
//! certified by rigorous bounds of `|y|` on time blocks `[a, b]` (midpoint `m`, half-width
//! `r`), not by sampling:
//!
//! ```text
//! |y(t)| ≤ |y_S(m)| + r |y_S′(m)| + ½ r² Σ_S |aₖ| |λₖ|² e^{Re λₖ t̂ₖ}  +  Σ_F |aₖ| e^{Re λₖ t̂ₖ}
//! ```
//!
//! for all `t ∈ [a, b]`, where `t̂ₖ` is `a` for a decaying and `b` for a growing component,
//! `S` are the components slow on the block (`|λₖ| r ≤ √2`, bounded by Taylor's theorem
//! with the second-derivative remainder) and `F` the fast ones (bounded by their modulus,
//! which is then the smaller bound). After `t` the tail is bounded by
//! `T(t) = Σ_{Re λ<0} |aₖ| e^{Re λₖ t} + Σ_{Re λ=0} |aₖ|` when no component grows.
//! Floating-point rounding in these sums is covered by a margin `δ` ([`ROUNDING_MARGIN`]
//! `· (K + 4)` times the sum of the moduli of the `K` terms, about 1e-14 of it for the
//! paper's signals).
//!
//! - **Peak**: branch and bound on the maximum. A block is discarded only when its bound
//!   cannot beat the best value found; the search ends when no block can, so the true
//!   maximum lies in `[value, upper_bound]` with `upper_bound ≤ value (1 + PEAK_TOLERANCE)`.
//! - **Last crossing** of a level `ℓ`: from the first time `T_E` at which `T(T_E) < ℓ`
//!   (the band holds for ever after it), blocks are walked backward and cleared when their
//!   bound is below `ℓ`, otherwise split (the later half first). The first point found with
//!   `|y| ≥ ℓ` is bisected against the cleared region after it, each bisection step either
//!   sampling `|y| ≥ ℓ` or clearing its later half by bounds. The returned `t*` satisfies:
//!   `|y(t)| < ℓ` for every `t > t*`, and some `t ∈ [t* − τ, t*]` has `|y(t)| ≥ ℓ`, with
//!   `τ = TIME_TOLERANCE · t*`, up to the rounding margin: a maximum that reaches only
//!   `ℓ − δ − O(τ |y′|)`, which no bound in floating point can separate from `ℓ`, counts as
//!   reaching it (and the time is then the end of the block that could not be cleared).
//!
//! The guarantee is for the exponential sum as given (its amplitudes and exponents come from
//! an eigen-decomposition whose own accuracy is checked by residuals elsewhere). Every
//! search is bounded in work ([`MAX_BLOCKS`]); running out is an error, never a guess.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use faer::c64;
use serde::Serialize;

use crate::error::{Error, Result};

/// Amplitudes below this fraction of the total are ignored when choosing a block width for
/// the *local* follower [`ExponentialSum::peak_near`] (a heuristic, never used for a
/// certified answer).
const NEGLIGIBLE: f64 = 1e-7;

/// Grid points per half period of the fastest significant component ([`peak_near`] only).
///
/// [`peak_near`]: ExponentialSum::peak_near
const POINTS_PER_HALF_PERIOD: f64 = 8.0;

/// Samples between restarts of the exponential recurrence of [`ExponentialSum::peak_near`]'s
/// scan.
const RECURRENCE_RESTART: usize = 32;

/// Relative accuracy of located crossings (in time): `τ = TIME_TOLERANCE · t`.
pub const TIME_TOLERANCE: f64 = 1e-12;

/// Relative accuracy of a certified peak: `upper_bound ≤ value · (1 + PEAK_TOLERANCE)`.
/// (The gain calibration asks for 1e-7 on the peak, so this leaves three digits.)
pub const PEAK_TOLERANCE: f64 = 1e-10;

/// Block bounds evaluated by one search at most: a search that needs more is an error.
pub const MAX_BLOCKS: usize = 2_000_000;

/// Floating-point rounding margin per term: a bound or tail sum over `K` terms gets
/// `ROUNDING_MARGIN · (K + 4) · Σ|terms|` added (the classical `γ_K ≈ K ε` summation bound,
/// with 8 ulps per term for the exponentials and products).
pub const ROUNDING_MARGIN: f64 = 8.0 * f64::EPSILON;

/// A component is slow on a block (Taylor-bounded) when `|λ| r ≤ SLOW_LIMIT`: beyond it
/// the second-order remainder `½ (|λ| r)²` exceeds the modulus bound 1.
const SLOW_LIMIT: f64 = std::f64::consts::SQRT_2;

/// `y(t) = Re Σₖ aₖ e^{λₖ t}`.
#[derive(Debug, Clone)]
pub struct ExponentialSum {
    /// Complex amplitudes `aₖ`.
    pub amplitudes: Vec<c64>,
    /// Complex exponents `λₖ` (1/s).
    pub rates: Vec<c64>,
}

/// Per-component data of the block bounds, computed once per search.
struct Terms {
    moduli: Vec<f64>,
    speeds: Vec<f64>,
}

/// A located maximum of `|y|`, with its certificate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Time of the maximum (s).
    pub time: f64,
    /// `|y|` there: the largest value found, attained at `time`.
    pub value: f64,
    /// A rigorous upper bound of `|y|` over the whole window searched:
    /// `value ≤ max |y| ≤ upper_bound` (equal to `value` when not certified, for the local
    /// follower [`ExponentialSum::peak_near`]).
    pub upper_bound: f64,
}

/// The bound of `|y|` on one block, and the sample at its midpoint.
#[derive(Debug, Clone, Copy)]
struct BlockBound {
    bound: f64,
    /// The part of `bound` that only covers rounding: no refinement removes it.
    margin: f64,
    middle: f64,
    /// `|y(middle)|` when every term was slow on the block (else [`ExponentialSum::middle_value`]
    /// computes it).
    value_middle: Option<f64>,
}

/// A block waiting in the branch and bound of the peak, ordered by its bound.
#[derive(Debug, Clone, Copy)]
struct Block {
    bound: f64,
    margin: f64,
    start: f64,
    end: f64,
}

impl PartialEq for Block {
    fn eq(&self, other: &Self) -> bool {
        self.bound.total_cmp(&other.bound) == Ordering::Equal
    }
}
impl Eq for Block {}
impl PartialOrd for Block {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Block {
    fn cmp(&self, other: &Self) -> Ordering {
        self.bound.total_cmp(&other.bound)
    }
}

/// What a backward clearing of `[lo, hi]` found.
#[derive(Debug, Clone, Copy)]
enum Clearance {
    /// `|y| < level` on all of `[lo, hi]`.
    All,
    /// `|y(point)| ≥ level`, and `|y| < level` on `[cleared_from, hi]`.
    Found { point: f64, cleared_from: f64 },
    /// A block of width `≤ τ` ending at `at` could not be cleared although no sample reached
    /// the level: a maximum touching the level (within the bound's slack); `|y| < level`
    /// after `at`.
    Touch { at: f64 },
}

fn search_error(stage: &'static str, detail: String) -> Error {
    Error::Numerical { stage, detail }
}

impl ExponentialSum {
    /// `y(t)`.
    pub fn value(&self, t: f64) -> f64 {
        self.amplitudes
            .iter()
            .zip(&self.rates)
            .map(|(a, l)| (a * (l * t).exp()).re)
            .sum()
    }

    /// `dy/dt = Re Σ aₖ λₖ e^{λₖ t}`.
    pub fn derivative(&self) -> ExponentialSum {
        ExponentialSum {
            amplitudes: self
                .amplitudes
                .iter()
                .zip(&self.rates)
                .map(|(a, l)| a * l)
                .collect(),
            rates: self.rates.clone(),
        }
    }

    /// The envelope `E(t) = Σ |aₖ| e^{Re λₖ t} ≥ |y(t)|`.
    pub fn envelope(&self, t: f64) -> f64 {
        self.amplitudes
            .iter()
            .zip(&self.rates)
            .map(|(a, l)| a.norm() * (l.re * t).exp())
            .sum()
    }

    /// Whether some component grows (`Re λ > 0` with a non-zero amplitude): then `|y|`
    /// is unbounded and never settles.
    pub fn grows(&self) -> bool {
        self.amplitudes
            .iter()
            .zip(&self.rates)
            .any(|(a, l)| l.re > 0.0 && a.norm() > 0.0)
    }

    /// The tail bound `T(t) = Σ_{Re λ<0} |aₖ| e^{Re λₖ t} + Σ_{Re λ=0} |aₖ|` (with the
    /// rounding margin): `|y(s)| ≤ T(t)` for every `s ≥ t` when nothing [grows](Self::grows).
    pub fn tail_bound(&self, t: f64) -> f64 {
        let sum: f64 = self
            .amplitudes
            .iter()
            .zip(&self.rates)
            .map(|(a, l)| a.norm() * (l.re.min(0.0) * t).exp())
            .sum();
        sum * (1.0 + ROUNDING_MARGIN * (self.amplitudes.len() + 4) as f64)
    }

    fn total(&self) -> f64 {
        self.amplitudes.iter().map(|a| a.norm()).sum()
    }

    /// An error unless every amplitude and exponent is finite.
    fn check_finite(&self, stage: &'static str) -> Result<()> {
        let finite = |z: &c64| z.re.is_finite() && z.im.is_finite();
        if self.amplitudes.iter().all(finite) && self.rates.iter().all(finite) {
            Ok(())
        } else {
            Err(search_error(
                stage,
                "the signal's amplitudes or exponents are not finite (overflow in the \
                 closed-loop solution)"
                    .into(),
            ))
        }
    }

    /// Whether `|y|` provably stays below `level` from `end` on: nothing grows and the tail
    /// bound is below the level at `end`. Exactly when [`last_crossing`](Self::last_crossing)
    /// returns a time.
    pub fn settles_by(&self, level: f64, end: f64) -> bool {
        !self.grows() && self.tail_bound(end) < level
    }

    fn terms(&self) -> Terms {
        Terms {
            moduli: self.amplitudes.iter().map(|a| a.norm()).collect(),
            speeds: self.rates.iter().map(|l| l.norm()).collect(),
        }
    }

    /// The rigorous bound of `|y|` on `[a, b]` (module docs), and `y` at the midpoint.
    fn block_bound(
        &self,
        terms: &Terms,
        a: f64,
        b: f64,
        stage: &'static str,
    ) -> Result<BlockBound> {
        let middle = 0.5 * (a + b);
        let r = 0.5 * (b - a);
        let mut slow = c64::new(0.0, 0.0);
        let mut slow_rate = c64::new(0.0, 0.0);
        let (mut curvature, mut fast, mut moduli) = (0.0, 0.0, 0.0);
        let mut fast_terms = 0usize;
        for (k, (amplitude, lambda)) in self.amplitudes.iter().zip(&self.rates).enumerate() {
            let worst = if lambda.re > 0.0 { b } else { a };
            let modulus = terms.moduli[k] * (lambda.re * worst).exp();
            moduli += modulus;
            let speed = terms.speeds[k];
            if speed * r <= SLOW_LIMIT {
                let term = amplitude * (lambda * middle).exp();
                slow += term;
                slow_rate += term * lambda;
                curvature += modulus * speed * speed;
            } else {
                // Only its modulus enters the bound: the complex exponential (the costly
                // part) is computed only if the block's midpoint value is asked for.
                fast += modulus;
                fast_terms += 1;
            }
        }
        let margin = ROUNDING_MARGIN * (self.amplitudes.len() + 4) as f64 * moduli;
        let bound =
            slow.re.abs() + r * slow_rate.re.abs() + 0.5 * r * r * curvature + fast + margin;
        if !bound.is_finite() {
            return Err(search_error(
                stage,
                format!("the bound of |y| overflows on [{a:e}, {b:e}] s"),
            ));
        }
        Ok(BlockBound {
            bound,
            margin,
            middle,
            value_middle: (fast_terms == 0).then_some(slow.re.abs()),
        })
    }

    /// `|y|` at the midpoint of `block`.
    fn middle_value(&self, block: &BlockBound) -> f64 {
        block
            .value_middle
            .unwrap_or_else(|| self.value(block.middle).abs())
    }

    /// The first time in `[0, end]` at which the non-increasing `holds` becomes true
    /// (`holds(end)` must be true), to [`TIME_TOLERANCE`]: returns a time where it holds.
    fn first_time_where(&self, end: f64, holds: impl Fn(f64) -> bool) -> f64 {
        if holds(0.0) {
            return 0.0;
        }
        let (mut lo, mut hi) = (0.0, end);
        for _ in 0..2100 {
            if hi - lo <= TIME_TOLERANCE * hi {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if holds(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// A first block width at `t`: a quarter period of the component that dominates there.
    fn chunk_width(&self, t: f64) -> f64 {
        let mut dominant = (0.0, 0.0);
        for (a, l) in self.amplitudes.iter().zip(&self.rates) {
            let size = a.norm() * (l.re * t).exp();
            if size > dominant.0 {
                dominant = (size, l.norm());
            }
        }
        if dominant.1 > 0.0 {
            0.5 * std::f64::consts::PI / dominant.1
        } else {
            f64::INFINITY
        }
    }

    /// The global maximum of `|y(t)|` on `[0, end]`, certified by branch and bound (module
    /// docs): `value ≤ max |y| ≤ upper_bound ≤ value (1 + PEAK_TOLERANCE)` unless rounding
    /// in a heavily cancelling sum stops the refinement earlier (then `upper_bound` says
    /// how far it got).
    ///
    /// # Errors
    /// Non-finite signals, an overflowing bound, or more than [`MAX_BLOCKS`] blocks.
    pub fn peak_abs(&self, end: f64) -> Result<Peak> {
        const STAGE: &str = "peak search";
        self.check_finite(STAGE)?;
        if !(end.is_finite() && end >= 0.0) {
            return Err(search_error(
                STAGE,
                format!("window end {end:e} s is not a finite time ≥ 0"),
            ));
        }
        let mut best = Peak {
            time: 0.0,
            value: self.value(0.0).abs(),
            upper_bound: 0.0,
        };
        let at_end = self.value(end).abs();
        if at_end > best.value {
            best.time = end;
            best.value = at_end;
        }
        if self.total() == 0.0 || end == 0.0 {
            best.upper_bound = best.value;
            return Ok(best);
        }
        // Beyond the first time the tail bound is below the best value nothing can beat it.
        let mut discarded: f64 = 0.0;
        let horizon = if self.grows() || self.tail_bound(end) > best.value {
            end
        } else {
            let cut = self.first_time_where(end, |t| self.tail_bound(t) <= best.value);
            discarded = self.tail_bound(cut);
            cut
        };
        let good_enough = |value: f64| value * (1.0 + PEAK_TOLERANCE);
        let terms = self.terms();
        let mut heap = BinaryHeap::new();
        let mut work = 1usize;
        let mut best_block = (0.0, 0.0);
        let first = self.block_bound(&terms, 0.0, horizon, STAGE)?;
        heap.push(Block {
            bound: first.bound,
            margin: first.margin,
            start: 0.0,
            end: horizon,
        });
        while let Some(block) = heap.pop() {
            if block.bound <= good_enough(best.value) {
                discarded = discarded.max(block.bound);
                break; // every other block's bound is lower still
            }
            if block.bound - block.margin <= good_enough(best.value) {
                // Only the rounding margin keeps it: the rounding floor of this sum.
                discarded = discarded.max(block.bound);
                continue;
            }
            let middle = 0.5 * (block.start + block.end);
            if block.end - block.start <= TIME_TOLERANCE * block.end.abs() || middle <= block.start
            {
                // Rounding floor: the bound cannot be tightened further.
                discarded = discarded.max(block.bound);
                continue;
            }
            for (start, end) in [(block.start, middle), (middle, block.end)] {
                work += 1;
                if work > MAX_BLOCKS {
                    return Err(search_error(
                        STAGE,
                        format!(
                            "not certified within {MAX_BLOCKS} blocks (best {:e} at {:e} s, \
                             bound {:e})",
                            best.value, best.time, block.bound
                        ),
                    ));
                }
                let half = self.block_bound(&terms, start, end, STAGE)?;
                // Its midpoint can beat the best value only if its bound does.
                if half.bound > best.value {
                    let value = self.middle_value(&half);
                    if value > best.value {
                        best.value = value;
                        best.time = half.middle;
                        best_block = (start, end);
                    }
                }
                if half.bound - half.margin > good_enough(best.value) {
                    heap.push(Block {
                        bound: half.bound,
                        margin: half.margin,
                        start,
                        end,
                    });
                } else {
                    discarded = discarded.max(half.bound);
                }
            }
        }
        // Polish the time of the maximum (the value is already within the tolerance; the
        // time of a flat maximum is only known to about its square root).
        if best_block.1 > best_block.0 {
            let polished = self.refine_max(best_block.0, best_block.1);
            if polished.value >= best.value {
                best.time = polished.time;
                best.value = polished.value;
            }
        }
        best.upper_bound = discarded.max(best.value);
        Ok(best)
    }

    /// The local maximum of `|y|` nearest to `time`: a fine-grid scan of `time ± width`
    /// (moved on while its largest sample is on its edge), then Newton refinement
    /// (`refine_max`). A heuristic used to follow a known peak while a
    /// parameter changes slightly (not certified: `upper_bound = value`); the certified
    /// [`peak_abs`](Self::peak_abs) must confirm any final answer.
    pub fn peak_near(&self, time: f64, width: f64) -> Peak {
        const MAX_SHIFTS: usize = 64;
        let total = self.total();
        let mut fastest: f64 = 1e-300;
        for (a, l) in self.amplitudes.iter().zip(&self.rates) {
            if a.norm() * (l.re * time).exp() > NEGLIGIBLE * total {
                fastest = fastest.max(l.norm());
            }
        }
        let step = std::f64::consts::PI / (POINTS_PER_HALF_PERIOD * fastest);
        let (mut a, mut b) = ((time - width).max(0.0), time + width);
        let count = ((b - a) / step).ceil().clamp(2.0, 1e6) as usize;
        let step = (b - a) / count as f64;
        let (mut index, mut value) = (0, -1.0);
        // A maximum on the window's edge is not a local maximum: the window moves on
        // (by its own width, at most MAX_SHIFTS times) until the largest sample is inside
        // it, so that a lobe wider than the window is climbed, not crept along.
        let mut samples = Vec::with_capacity(count + 1);
        for shift in 0..=MAX_SHIFTS {
            (index, value) = (0, -1.0);
            self.samples(a, step, count, &mut samples);
            for (i, v) in samples.iter().enumerate() {
                if v.abs() > value {
                    index = i;
                    value = v.abs();
                }
            }
            let span = b - a;
            if index == count && shift < MAX_SHIFTS {
                (a, b) = (b - step, b - step + span);
            } else if index == 0 && a > 0.0 && shift < MAX_SHIFTS {
                let start = (a + step - span).max(0.0);
                (a, b) = (start, start + span);
            } else {
                break;
            }
        }
        let lo = a + index.saturating_sub(1) as f64 * step;
        let hi = (a + (index + 1) as f64 * step).min(b);
        let refined = self.refine_max(lo, hi);
        if refined.value >= value {
            refined
        } else {
            let time = a + index as f64 * step;
            Peak {
                time,
                value,
                upper_bound: value,
            }
        }
    }

    /// `y(a + j h)`, `j = 0 ..= count`, into `out`: the exponentials by the recurrence
    /// `e^{λ(t+h)} = e^{λt} e^{λh}`, restarted from the exact exponential every
    /// [`RECURRENCE_RESTART`] samples (a heuristic scan: its rounding grows by a few ulps per
    /// step, far below what it is used for).
    fn samples(&self, a: f64, h: f64, count: usize, out: &mut Vec<f64>) {
        out.clear();
        out.resize(count + 1, 0.0);
        for (amplitude, lambda) in self.amplitudes.iter().zip(&self.rates) {
            let factor = (lambda * h).exp();
            let mut z = c64::new(0.0, 0.0);
            for (j, y) in out.iter_mut().enumerate() {
                if j % RECURRENCE_RESTART == 0 {
                    z = amplitude * (lambda * (a + j as f64 * h)).exp();
                }
                *y += z.re;
                z *= factor;
            }
        }
    }

    /// `(y, y′, y″)` at `t`.
    fn value_and_derivatives(&self, t: f64) -> (f64, f64, f64) {
        let (mut y, mut y1, mut y2) = (0.0, 0.0, 0.0);
        for (amplitude, lambda) in self.amplitudes.iter().zip(&self.rates) {
            let z = amplitude * (lambda * t).exp();
            let z1 = z * lambda;
            y += z.re;
            y1 += z1.re;
            y2 += (z1 * lambda).re;
        }
        (y, y1, y2)
    }

    /// The maximum of `|y|` on `[a, b]` (one local maximum inside, as the callers arrange):
    /// Newton's method on `d|y|/dt = 0` from the midpoint, safeguarded by bisection of the
    /// bracket on the sign of `d|y|/dt`, to [`TIME_TOLERANCE`]. Returns the better of the
    /// final point and the midpoint.
    fn refine_max(&self, mut a: f64, mut b: f64) -> Peak {
        let start = 0.5 * (a + b);
        let mut t = start;
        let (y, _, _) = self.value_and_derivatives(start);
        let start_value = y.abs();
        for _ in 0..200 {
            let (y, y1, y2) = self.value_and_derivatives(t);
            let sign = if y < 0.0 { -1.0 } else { 1.0 };
            let (slope, curvature) = (sign * y1, sign * y2);
            if slope > 0.0 {
                a = t;
            } else {
                b = t;
            }
            let newton = t - slope / curvature;
            let next = if curvature < 0.0 && newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
            let done = (next - t).abs() <= TIME_TOLERANCE * t.abs().max(1e-300)
                || (b - a) <= TIME_TOLERANCE * b.abs().max(1e-300);
            t = next;
            if done {
                break;
            }
        }
        let value = self.value(t).abs();
        let (time, value) = if value >= start_value {
            (t, value)
        } else {
            (start, start_value)
        };
        Peak {
            time,
            value,
            upper_bound: value,
        }
    }

    /// The last time at which `|y(t)| ≥ level`: the settling time for a band of
    /// half-width `level`, certified as stated in the module docs (`0` if `|y|` never
    /// reaches the level). `None` when the band is not provably kept from `end` on (a
    /// growing or undamped signal, or one whose tail bound is still above the level at
    /// `end`).
    ///
    /// # Errors
    /// Non-finite signals, an overflowing bound, or more than [`MAX_BLOCKS`] blocks.
    pub fn last_crossing(&self, level: f64, end: f64) -> Result<Option<f64>> {
        const STAGE: &str = "settling time";
        self.check_finite(STAGE)?;
        if !self.settles_by(level, end) {
            return Ok(None);
        }
        if self.tail_bound(0.0) < level {
            return Ok(Some(0.0));
        }
        let settled = self.first_time_where(end, |t| self.tail_bound(t) < level);
        let terms = self.terms();
        let mut work = 0usize;
        match self.clear_backward(&terms, level, 0.0, settled, &mut work)? {
            Clearance::All => Ok(Some(0.0)),
            Clearance::Touch { at } => Ok(Some(at)),
            Clearance::Found {
                point,
                cleared_from,
            } => {
                // |y(lo)| ≥ level; |y| < level on [hi, ∞).
                let (mut lo, mut hi) = (point, cleared_from);
                while hi - lo > TIME_TOLERANCE * hi {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if self.value(mid).abs() >= level {
                        lo = mid;
                        continue;
                    }
                    match self.clear_backward(&terms, level, mid, hi, &mut work)? {
                        Clearance::All => hi = mid,
                        Clearance::Found {
                            point,
                            cleared_from,
                        } => {
                            lo = point;
                            hi = cleared_from;
                        }
                        Clearance::Touch { at } => return Ok(Some(at)),
                    }
                }
                Ok(Some(hi))
            }
        }
    }

    /// Walks `[lo, hi]` backward from `hi` (where `|y| < level` on `[hi, ∞)`), clearing
    /// blocks whose bound is below the level and splitting the others, later half first.
    fn clear_backward(
        &self,
        terms: &Terms,
        level: f64,
        lo: f64,
        hi: f64,
        work: &mut usize,
    ) -> Result<Clearance> {
        const STAGE: &str = "settling time";
        let mut cleared = hi;
        let mut width = self.chunk_width(hi);
        let mut pending: Vec<(f64, f64)> = Vec::new();
        loop {
            let (a, b) = match pending.pop() {
                Some(block) => block,
                None if cleared <= lo => return Ok(Clearance::All),
                None => ((cleared - width).max(lo), cleared),
            };
            *work += 1;
            if *work > MAX_BLOCKS {
                return Err(search_error(
                    STAGE,
                    format!(
                        "the last crossing of {level:e} is not certified within {MAX_BLOCKS} \
                         blocks (searching below {cleared:e} s)"
                    ),
                ));
            }
            let block = self.block_bound(terms, a, b, STAGE)?;
            if block.bound < level {
                cleared = a;
                width = 2.0 * (b - a);
                continue;
            }
            if self.middle_value(&block) >= level {
                return Ok(Clearance::Found {
                    point: block.middle,
                    cleared_from: cleared,
                });
            }
            let middle = block.middle;
            if b - a <= TIME_TOLERANCE * b.abs() || middle <= a || middle >= b {
                return Ok(Clearance::Touch { at: cleared });
            }
            pending.push((a, middle));
            pending.push((middle, b));
        }
    }
}
#[cfg(test)]
mod tests;
