//! The search for the coupled roots of the regularised loop: Newton from every pole,
//! the Aberth–Ehrlich iteration on the failures (then on all), and the certificate.

use faer::c64;

use super::certificate::{all_isolated, certify};
use super::data::{LoopData, PoleRoot};
use super::exact::exact_roots;
use super::near::{near_deflation, NearDeflation, THRESHOLD};
use super::roots::{
    aberth, attach, coincident_poles, conjugate_pole, exactly_symmetric, newton_from_pole,
    pair_conjugates, polish_near_zero, upper_of,
};
use crate::numeric::secular::error::GeneralPolesError;
use crate::numeric::secular::skeleton::{search, Certified, Secular};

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
    /// Roots found from the deflation of nearly equal poles (conjugates counted): Newton
    /// from their deflated values ([`super::deflation`]).
    pub deflated: usize,
}

/// The roots of the loop `data`: Newton from every pole (continued from `hint`, the roots
/// at gain `hint_g`, when given), Aberth–Ehrlich when that fails, certified unless
/// `certified` is `false`.
pub fn general_roots(
    data: &LoopData,
    certified: bool,
    hint: Option<(&[PoleRoot], f64)>,
) -> Result<GeneralRoots, GeneralPolesError> {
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
    let ((all, radii, clustered), deflated) = coupled_roots(data, certified, &starts)?;
    roots.extend(all);
    all_radii.extend(radii);
    Ok(GeneralRoots {
        roots,
        radii: all_radii,
        clustered,
        deflated,
    })
}

/// The coupled roots ([`general_roots`]) from the Newton starts `starts` (those of the
/// deflated clusters replaced by their deflated values): the [`search`] from the poles
/// with `Im ≥ 0` (the conjugates follow); and how many roots are on deflated starts.
fn coupled_roots(
    data: &LoopData,
    certified: bool,
    starts: &[c64],
) -> Result<(Certified<PoleRoot>, usize), GeneralPolesError> {
    let coupled = data.coupled_poles();
    let upper: Vec<usize> = coupled
        .iter()
        .copied()
        .filter(|&j| data.pole(j).im >= 0.0)
        .collect();
    let near = near_deflation(data, &upper);
    let starts: Vec<c64> = starts
        .iter()
        .zip(&near.starts)
        .map(|(s, deflated)| deflated.unwrap_or(*s))
        .collect();
    let solver = GeneralPoles {
        data,
        certified,
        starts: &starts,
        coupled,
        upper,
        near: &near,
    };
    let ((all, radii, clustered), _) = search(&solver)?;
    let deflated = all
        .iter()
        .filter(|r| near.starts[upper_of(data, r.pole)].is_some())
        .count();
    Ok(((all, radii, clustered), deflated))
}

/// The general-pole secular equation as the [`search`] sees it.
struct GeneralPoles<'a> {
    data: &'a LoopData,
    certified: bool,
    /// Newton's start offset per pole.
    starts: &'a [c64],
    /// The poles of the coupled part.
    coupled: Vec<usize>,
    /// Those with `Im ≥ 0`: Newton's starts.
    upper: Vec<usize>,
    /// The deflated clusters' starts and the roots their left poles repel.
    near: &'a NearDeflation,
}

impl Secular for GeneralPoles<'_> {
    type Root = PoleRoot;
    /// The finished roots and their radii.
    type Rejected = (Vec<PoleRoot>, Vec<f64>);
    type Error = GeneralPolesError;

    fn keys(&self) -> &[usize] {
        &self.upper
    }

    /// Newton from pole `j`; for the pole left to a deflated cluster's coupled combination
    /// on `Fⱼ Π (λ − pₖ) / Π (λ − zₖ)` (smooth over the cluster), and when that fails on
    /// `Fⱼ` itself unless it lands on one of the cluster's inner roots.
    fn newton(&self, _position: usize, j: usize) -> Option<PoleRoot> {
        let (data, start, repel) = (self.data, self.starts[j], &self.near.repel[j]);
        if repel.is_empty() {
            return newton_from_pole(data, j, start, &[]);
        }
        newton_from_pole(data, j, start, repel).or_else(|| {
            let r = newton_from_pole(data, j, start, &[])?;
            let reference = data.reference(&r);
            let on_inner = repel
                .iter()
                .filter(|(_, _, sign)| *sign > 0.0)
                .any(|&(k, d, _)| {
                    let from_root = ((reference - data.pole(k)) + (r.offset - d)).norm();
                    let from_pole = ((data.pole(k) - data.pole(j)) + d).norm();
                    from_root <= THRESHOLD * from_pole
                });
            (!on_inner).then_some(r)
        })
    }

    fn key(&self, root: &PoleRoot) -> usize {
        root.pole
    }

    /// Two poles that sent their roots to the same place.
    fn coincident(&self, found: &[PoleRoot]) -> Vec<usize> {
        coincident_poles(self.data, found, &self.near.member)
    }

    fn with_conjugates(&self, found: &[PoleRoot]) -> Vec<PoleRoot> {
        with_conjugates(self.data, found)
    }

    fn value(&self, root: &PoleRoot) -> c64 {
        self.data.value(root)
    }

    fn restart(&self, bad: &[usize]) -> (Vec<c64>, Vec<usize>) {
        let data = self.data;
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
        let z = freed
            .iter()
            .map(|&j| data.pole(j) + self.starts[j])
            .collect();
        (z, freed)
    }

    /// From Newton's roots where there are some.
    fn start_all(&self, found: &[PoleRoot]) -> (Vec<c64>, Vec<usize>) {
        let data = self.data;
        let z = self
            .coupled
            .iter()
            .map(|&j| match found.iter().find(|r| r.pole == j) {
                Some(r) => data.value(r),
                None => data.pole(j) + self.starts[j],
            })
            .collect();
        (z, self.coupled.clone())
    }

    fn aberth(&self, z: &mut [c64], free: &[usize]) -> Result<(), GeneralPolesError> {
        aberth(self.data, z, free)
    }

    fn pair(&self, z: &[c64]) -> Result<Vec<c64>, GeneralPolesError> {
        pair_conjugates(z)
    }

    fn attach(&self, z: &[c64], poles: &[usize]) -> Result<Vec<PoleRoot>, GeneralPolesError> {
        Ok(attach(self.data, z, poles))
    }

    /// Accepted when no disk is clustered.
    fn check(&self, all: Vec<PoleRoot>) -> Result<Certified<PoleRoot>, Self::Rejected> {
        let (all, radii, clustered) = finish(self.data, self.certified, all);
        if clustered == 0 {
            Ok((all, radii, clustered))
        } else {
            Err((all, radii))
        }
    }

    /// The upper poles of the clustered roots.
    fn unresolved(&self, (all, radii): Self::Rejected) -> Vec<usize> {
        all.iter()
            .zip(&all_isolated(self.data, &all, &radii))
            .filter(|(_, isolated)| !**isolated)
            .map(|(r, _)| upper_of(self.data, r.pole))
            .collect()
    }

    fn always_mixed(&self) -> bool {
        self.near.starts.iter().any(|s| s.is_some())
    }

    fn check_last(&self, all: Vec<PoleRoot>) -> Result<Certified<PoleRoot>, GeneralPolesError> {
        let (all, radii, clustered) = finish(self.data, self.certified, all);
        if radii.iter().any(|r| !r.is_finite()) {
            return Err(GeneralPolesError::InfiniteEnclosure);
        }
        Ok((all, radii, clustered))
    }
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
fn finish(data: &LoopData, certified: bool, all: Vec<PoleRoot>) -> Certified<PoleRoot> {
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
