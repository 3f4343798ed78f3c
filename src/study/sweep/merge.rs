//! Joining the shards of a sweep: they must come from the same sweep of the same base case
//! (fingerprint) and cover every point exactly once. The refusals are a [`MergeError`]
//! that names the shard by its place in the list, so that a caller can name it its own way
//! (the command line by its directory).

use super::result::{PointResult, SweepResult};
use crate::error::Error;

/// Why shards do not merge. `shard` numbers count from 1 in the order given.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// No shard at all.
    #[error("give at least one shard directory")]
    NoShards,
    /// A shard was made from another base case or program version than shard 1.
    #[error(
        "shard {shard} of the list was made from a different base case or program version \
         than shard 1 (fingerprint {} against {}): run every shard with the same case file, \
         the same --set overrides and the same smartbeam",
        fingerprint_text(fingerprint),
        fingerprint_text(first)
    )]
    DifferentBaseCase {
        /// The shard that differs.
        shard: usize,
        /// Its fingerprint (empty: an older `sweep.json` without one).
        fingerprint: String,
        /// The fingerprint of shard 1.
        first: String,
    },
    /// A shard's axes or comparison differ from shard 1's.
    #[error(
        "shard {shard} of the list comes from a different sweep than shard 1 (axes or \
         comparison differ)"
    )]
    DifferentSweep {
        /// The shard that differs.
        shard: usize,
    },
    /// A row's point index lies beyond the sweep's points.
    #[error("point {point} is outside the sweep")]
    OutsideSweep {
        /// The point's index in the whole grid.
        point: usize,
    },
    /// Two shards hold the same point.
    #[error("point {point} appears in two shards")]
    Twice {
        /// The point's index in the whole grid.
        point: usize,
    },
    /// Points no shard holds.
    #[error("{missing} of {total} points are missing (first: {first}); a shard is absent")]
    Missing {
        /// How many.
        missing: usize,
        /// Points of the sweep.
        total: usize,
        /// The first missing point's index.
        first: usize,
    },
}

impl From<MergeError> for Error {
    fn from(error: MergeError) -> Self {
        Error::invalid_key("merge", error.to_string())
    }
}

/// Joins shard results into the whole sweep. Checked first: every shard was made from the
/// base case of shard 1 (their fingerprints); then that they are shards of one sweep and
/// cover every point exactly once.
pub fn merge(parts: Vec<SweepResult>) -> Result<SweepResult, MergeError> {
    let several_channels = parts.iter().any(|p| p.several_channels);
    let first = parts.first().ok_or(MergeError::NoShards)?;
    let (spec, total) = (first.spec.clone(), first.total_points);
    let base_case = first.base_case.clone();
    if let Some((number, part)) = parts
        .iter()
        .enumerate()
        .find(|(_, p)| p.base_case != base_case)
    {
        return Err(MergeError::DifferentBaseCase {
            shard: number + 1,
            fingerprint: part.base_case.clone(),
            first: base_case,
        });
    }
    let mut rows: Vec<Option<PointResult>> = vec![None; total];
    for (number, part) in parts.iter().enumerate() {
        if part.spec != spec || part.total_points != total {
            return Err(MergeError::DifferentSweep { shard: number + 1 });
        }
        for row in &part.rows {
            let slot = rows
                .get_mut(row.index)
                .ok_or(MergeError::OutsideSweep { point: row.index })?;
            if slot.is_some() {
                return Err(MergeError::Twice { point: row.index });
            }
            *slot = Some(row.clone());
        }
    }
    let mut missing = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_none())
        .map(|(i, _)| i);
    if let Some(first) = missing.next() {
        return Err(MergeError::Missing {
            missing: 1 + missing.count(),
            total,
            first,
        });
    }
    Ok(SweepResult {
        spec,
        total_points: total,
        shard: None,
        rows: rows.into_iter().map(|r| r.expect("checked")).collect(),
        base_case,
        several_channels,
    })
}

fn fingerprint_text(fingerprint: &str) -> &str {
    if fingerprint.is_empty() {
        "none (an older sweep.json)"
    } else {
        fingerprint
    }
}

#[cfg(test)]
mod tests {
    use super::super::axis::Axis;
    use super::super::result::Outcome;
    use super::super::spec::{Compare, Shard, SweepSpec};
    use super::*;

    /// Shard `index` of 2 of a sweep of 4 points (rows failed, so that nothing runs).
    fn shard(index: usize, base_case: &str) -> SweepResult {
        let spec = SweepSpec {
            axes: vec![Axis::parse("beam.aspect_ratio=5,6,7,8").unwrap()],
            compare: Compare::Nothing,
        };
        let shard = Shard { index, count: 2 };
        SweepResult {
            rows: shard
                .range(4)
                .map(|i| PointResult {
                    index: i,
                    values: spec.point(i),
                    tip_mass: true,
                    outcome: Outcome::Failed("test".into()),
                })
                .collect(),
            spec,
            total_points: 4,
            shard: Some(shard),
            base_case: base_case.into(),
            several_channels: false,
        }
    }

    #[test]
    fn shards_merge_only_when_they_belong_together() {
        let whole = merge(vec![shard(1, "f"), shard(2, "f")]).unwrap();
        assert_eq!(whole.rows.len(), 4);
        assert_eq!(whole.shard, None);
        assert_eq!(merge(Vec::new()).unwrap_err(), MergeError::NoShards);
        assert_eq!(
            merge(vec![shard(1, "f"), shard(2, "")]).unwrap_err(),
            MergeError::DifferentBaseCase {
                shard: 2,
                fingerprint: String::new(),
                first: "f".into()
            }
        );
        assert_eq!(
            merge(vec![shard(1, "f"), shard(1, "f")]).unwrap_err(),
            MergeError::Twice { point: 0 }
        );
        let missing = merge(vec![shard(2, "f")]).unwrap_err();
        assert_eq!(
            Error::from(missing).to_string(),
            "merge: 2 of 4 points are missing (first: 0); a shard is absent"
        );
    }
}
