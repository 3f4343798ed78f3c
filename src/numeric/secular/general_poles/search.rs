//! The search for the coupled roots of the regularised loop: Newton from every pole,
//! the Aberth–Ehrlich iteration on the failures (then on all), and the certificate.

use faer::c64;

use super::certificate::{all_isolated, certify};
use super::data::{LoopData, PoleRoot};
use super::exact::exact_roots;
use super::roots::{
    aberth, attach, coincident_poles, conjugate_pole, exactly_symmetric, newton_from_pole,
    pair_conjugates, polish_near_zero, upper_of,
};

/// A root set with its radii and clustered count.
type Certified = (Vec<PoleRoot>, Vec<f64>, usize);

/// Every eigenvalue of the loop `data`, certified unless `certified` is `false`.
#[derive(Debug, Clone)]
pub struct GeneralRoots {
    /// Every eigenvalue: the exact ones first, then the coupled ones (conjugate pairs
    /// adjacent, `Im > 0` first; real ones once).
    pub roots: Vec<PoleRoot>,
    /// Certified radius of each about the exact `π + δ` (0 for an exact one; 0 everywhere
    /// when not certified).
    pub radii: Vec<f64>,
    /// Roots in clusters of overlapping disks.
    pub clustered: usize,
}

/// The roots of the loop `data`: Newton from every pole (continued from `hint`, the roots
/// at gain `hint_g`, when given), Aberth–Ehrlich when that fails, certified unless
/// `certified` is `false`.
pub fn general_roots(
    data: &LoopData,
    certified: bool,
    hint: Option<(&[PoleRoot], f64)>,
) -> Result<GeneralRoots, String> {
    let (mut roots, mut all_radii) = exact_roots(data)?;
    let mut starts = vec![c64::new(0.0, 0.0); data.state_size()];
    if let Some((previous, previous_g)) = hint {
        if previous_g > 0.0 && data.g > 0.0 {
            let size = starts.len();
            for r in previous
                .iter()
                .filter(|r| !r.exact && !r.origin && r.pole < size)
            {
                starts[r.pole] = r.offset * (data.g / previous_g);
            }
        }
    }
    let (all, radii, clustered) = coupled_roots(data, certified, &starts)?;
    roots.extend(all);
    all_radii.extend(radii);
    Ok(GeneralRoots {
        roots,
        radii: all_radii,
        clustered,
    })
}

/// The coupled roots ([`general_roots`]) from the Newton starts `starts`.
fn coupled_roots(data: &LoopData, certified: bool, starts: &[c64]) -> Result<Certified, String> {
    let coupled = data.coupled_poles();
    // Newton from the poles with Im ≥ 0; the conjugates follow.
    let upper: Vec<usize> = coupled
        .iter()
        .copied()
        .filter(|&j| data.pole(j).im >= 0.0)
        .collect();
    let newton = |&j: &usize| newton_from_pole(data, j, starts[j]);
    let found: Vec<Option<PoleRoot>> = {
        use rayon::prelude::*;
        if upper.len() >= 128 {
            upper.par_iter().map(newton).collect()
        } else {
            upper.iter().map(newton).collect()
        }
    };
    let finish = |all: Vec<PoleRoot>| finish(data, certified, all);
    // The upper poles to recompute: Newton failed, or two poles sent their roots to the
    // same place.
    let good: Vec<PoleRoot> = found.iter().flatten().copied().collect();
    let mut bad: Vec<usize> = upper
        .iter()
        .zip(&found)
        .filter(|(_, r)| r.is_none())
        .map(|(&j, _)| j)
        .collect();
    bad.extend(coincident_poles(data, &good));
    bad.sort_unstable();
    bad.dedup();
    if bad.is_empty() {
        let (all, radii, clustered) = finish(with_conjugates(data, &good));
        if clustered == 0 {
            return Ok((all, radii, clustered));
        }
        // Recompute the clustered roots' poles.
        bad = all
            .iter()
            .zip(&all_isolated(data, &all, &radii))
            .filter(|(_, isolated)| !**isolated)
            .map(|(r, _)| upper_of(data, r.pole))
            .collect();
        bad.sort_unstable();
        bad.dedup();
    }
    // Step 2: Aberth on the bad poles' roots only, the others held fixed (O(M) per free
    // root and sweep), when they are few.
    if !bad.is_empty() && 4 * bad.len() <= upper.len() {
        let kept: Vec<PoleRoot> = good
            .iter()
            .filter(|r| bad.binary_search(&r.pole).is_err())
            .copied()
            .collect();
        let fixed = with_conjugates(data, &kept);
        let freed: Vec<usize> = bad
            .iter()
            .flat_map(|&j| {
                if data.pole(j).im > 0.0 {
                    vec![j, conjugate_pole(data, j)]
                } else {
                    vec![j]
                }
            })
            .collect();
        let mut z: Vec<c64> = fixed.iter().map(|r| data.value(r)).collect();
        z.extend(freed.iter().map(|&j| data.pole(j) + starts[j]));
        let free: Vec<usize> = (fixed.len()..z.len()).collect();
        let recomputed =
            aberth(data, &mut z, &free).and_then(|()| pair_conjugates(&z[fixed.len()..]));
        if let Ok(free_roots) = recomputed {
            let mut all = fixed;
            all.extend(attach(data, &free_roots, &freed));
            let (all, radii, clustered) = finish(all);
            if clustered == 0 {
                return Ok((all, radii, clustered));
            }
        }
    }
    // Step 3: Aberth on all coupled roots, from Newton's roots where there are some.
    let mut z: Vec<c64> = coupled
        .iter()
        .map(|&j| match good.iter().find(|r| r.pole == j) {
            Some(r) => data.value(r),
            None => data.pole(j) + starts[j],
        })
        .collect();
    let free: Vec<usize> = (0..z.len()).collect();
    let hint = |e: String| {
        format!(
            "{e} (nearly repeated open-loop poles, or a complex pair within 1e-9 of the \
             real axis); simulation.closed_loop = \"dense\" solves such loops"
        )
    };
    aberth(data, &mut z, &free).map_err(hint)?;
    let z = pair_conjugates(&z).map_err(hint)?;
    let (all, radii, clustered) = finish(attach(data, &z, &coupled));
    if radii.iter().any(|r| !r.is_finite()) {
        return Err("an eigenvalue enclosure is not finite (coincident roots)".into());
    }
    Ok((all, radii, clustered))
}

/// Newton's roots from upper poles with their conjugates.
fn with_conjugates(data: &LoopData, roots: &[PoleRoot]) -> Vec<PoleRoot> {
    let mut all = Vec::with_capacity(2 * roots.len());
    for r in roots {
        all.push(*r);
        if data.pole(r.pole).im > 0.0 {
            all.push(PoleRoot {
                pole: conjugate_pole(data, r.pole),
                offset: r.offset.conj(),
                ..*r
            });
        }
    }
    all
}

/// A candidate root set made exactly conjugate-symmetric, its near-zero roots polished,
/// and certified (radii 0 when `certified` is false; a non-finite radius makes every root
/// clustered).
fn finish(data: &LoopData, certified: bool, all: Vec<PoleRoot>) -> Certified {
    let mut all = all;
    polish_near_zero(data, &mut all);
    let all = exactly_symmetric(data, &all);
    if !certified {
        let zeros = vec![0.0; all.len()];
        return (all, zeros, 0);
    }
    let (radii, clustered) = certify(data, &all);
    (all, radii, clustered)
}
