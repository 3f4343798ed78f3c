//! The greedy matching of dense eigenvalues to certified ones, shared by the secular
//! kernel's unit tests (`src/numeric/secular/against_dense.rs`) and the closed-loop tests
//! (`tests/closed_loop_structured_against_dense.rs`), each including this file.

use faer::c64;

/// Matches every dense eigenvalue to a distinct structured one (greedy by distance) and
/// returns the largest `|λ_dense − λ_structured| / max(|λ|, floor)` and the largest
/// distance beyond the structured radius plus `slack · max(|λ|, floor)`.
pub(crate) fn compare(
    dense: &[c64],
    structured: &[(c64, f64)],
    floor: f64,
    slack: f64,
) -> (f64, f64) {
    assert_eq!(dense.len(), structured.len());
    let mut used = vec![false; structured.len()];
    let (mut worst, mut outside): (f64, f64) = (0.0, 0.0);
    for d in dense {
        let (k, distance) = structured
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, (s, _))| (k, (s - d).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        used[k] = true;
        let scale = d.norm().max(floor);
        worst = worst.max(distance / scale);
        outside = outside.max(distance - structured[k].1 - slack * scale);
    }
    (worst, outside)
}
