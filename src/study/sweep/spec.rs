//! What a sweep is: its axes (a grid, the first axis slowest), what each point compares,
//! and the shards it can be cut into.

use serde::{Deserialize, Serialize};

use super::axis::{Axis, AxisValue, MAX_POINTS};
use crate::error::{Error, Result};

/// What each point computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Compare {
    /// The case as it is.
    Nothing,
    /// Both theories, each with its own law calibrated to the case's voltage limit.
    Theory,
}

/// A sweep: axes and what to compare.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The axes, slowest first.
    pub axes: Vec<Axis>,
    /// What each point computes.
    pub compare: Compare,
}

/// A slice of a sweep: shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` with `1 ≤ K ≤ N`.
    pub fn parse(spec: &str) -> Result<Shard> {
        let bad = || {
            Error::invalid_key(
                format!("--shard {spec}"),
                "write K/N with 1 ≤ K ≤ N, e.g. 3/8",
            )
        };
        let (k, n) = spec.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// The contiguous block of point indices of this shard among `total` points.
    pub fn range(&self, total: usize) -> std::ops::Range<usize> {
        let start = total * (self.index - 1) / self.count;
        let end = total * self.index / self.count;
        start..end
    }
}

impl SweepSpec {
    /// Number of grid points.
    pub(crate) fn total_points(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Axis values of point `index` (first axis slowest).
    pub fn point(&self, index: usize) -> Vec<AxisValue> {
        let mut rest = index;
        let mut values = vec![AxisValue::Number(0.0); self.axes.len()];
        for (i, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.values.len();
            values[i] = axis.values[rest % n].clone();
            rest /= n;
        }
        values
    }

    /// Checks the spec: at least one axis, no key twice, not too many points.
    pub fn validate(&self) -> Result<()> {
        if self.axes.is_empty() {
            return Err(Error::invalid_key(
                "--over",
                "give at least one axis, e.g. --over beam.aspect_ratio=5:50:0.5",
            ));
        }
        for (i, a) in self.axes.iter().enumerate() {
            if self.axes[..i].iter().any(|b| b.key == a.key) {
                return Err(Error::invalid_key(
                    format!("--over {}", a.key),
                    "the key is swept twice",
                ));
            }
            if self.compare == Compare::Theory && (a.key == "beam.theory" || a.key == "control.law")
            {
                return Err(Error::invalid_key(
                    format!("--over {}", a.key),
                    "--compare theory sets the theory and the law itself",
                ));
            }
        }
        let total = self
            .axes
            .iter()
            .try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()))
            .unwrap_or(usize::MAX);
        if total > MAX_POINTS {
            return Err(Error::invalid_key(
                "--over",
                format!("{total} points are more than {MAX_POINTS}"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_points() {
        for total in [0usize, 1, 7, 91, 182] {
            for count in 1..=9 {
                let mut seen = Vec::new();
                for index in 1..=count {
                    seen.extend(Shard { index, count }.range(total));
                }
                assert_eq!(seen, (0..total).collect::<Vec<_>>());
            }
        }
        assert!(Shard::parse("0/3").is_err() && Shard::parse("4/3").is_err());
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
    }

    #[test]
    fn grid_points_vary_the_first_axis_slowest() {
        let spec = SweepSpec {
            axes: vec![
                Axis::parse("a=1,2").unwrap(),
                Axis::parse("tip_mass=off,on").unwrap(),
            ],
            compare: Compare::Nothing,
        };
        assert_eq!(spec.total_points(), 4);
        assert_eq!(
            spec.point(1),
            vec![AxisValue::Number(1.0), AxisValue::Word("on".into())]
        );
        assert_eq!(
            spec.point(2),
            vec![AxisValue::Number(2.0), AxisValue::Word("off".into())]
        );
    }
}
