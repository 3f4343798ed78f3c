//! The search both secular solvers share: Newton from every pole, the Aberth–Ehrlich
//! iteration on the roots Newton missed (the others held fixed), then on all of them, each
//! candidate set certified (or checked) and its roots attached to poles.
//!
//! ```text
//! 1. Newton from every start (one per conjugate pair of poles; in parallel from 128)
//!    → the failures, and the starts whose roots coincide (a cheap screen), to recompute;
//!    none: certify the roots with their conjugates; accepted → done (Newton)
//!          else the starts of the unresolved roots are to recompute
//! 2. few to recompute (≤ a quarter; any number when the solver says its roots are worth
//!    holding, `always_mixed`: deflated clusters): Aberth on their roots, the others held
//!    fixed, pair conjugates, attach to the freed poles, certify; accepted → done (Mixed)
//! 3. Aberth on all roots, pair, attach, certify → done (Aberth), or the error
//! ```
//!
//! What each solver supplies ([`Secular`]) is where their mathematics differ: the Newton
//! iteration and its function, the starts, the conjugate pairing (exact symmetry of real
//! undamped poles, or a tolerant pairing near the real axis), the attachment (a bijection by
//! dynamic programming, or nearest first), and the certificate and what it accepts.

use faer::c64;

/// Which step of the search found the roots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Step {
    /// Newton from every pole.
    Newton,
    /// Newton, and Aberth–Ehrlich on the roots it missed.
    Mixed,
    /// Aberth–Ehrlich on all roots.
    Aberth,
}

/// Roots with their radii and how many are in clusters.
pub(super) type Certified<R> = (Vec<R>, Vec<f64>, usize);

/// A secular equation as the search sees it. `key`s name the Newton starts: one per
/// conjugate pair of poles (a mode for the real poles, an upper pole for the general ones).
pub(super) trait Secular: Sync {
    /// A root as the solver stores it (an offset from its pole).
    type Root: Copy + Send;
    /// A set the certificate did not accept, and what it knows of it.
    type Rejected;
    /// Why the last step failed.
    type Error;

    /// The starts, in order.
    fn keys(&self) -> &[usize];
    /// Newton from the start `key` (at `position` in [`Secular::keys`]).
    fn newton(&self, position: usize, key: usize) -> Option<Self::Root>;
    /// The start a root of [`Secular::newton`] came from.
    fn key(&self, root: &Self::Root) -> usize;
    /// The starts whose Newton roots coincide with another's (the screen before the
    /// certificate, or none when the certificate finds them).
    fn coincident(&self, found: &[Self::Root]) -> Vec<usize>;
    /// Newton's roots, each followed by its conjugate (a root on a real pole alone).
    fn with_conjugates(&self, found: &[Self::Root]) -> Vec<Self::Root>;
    /// `λ` of a root.
    fn value(&self, root: &Self::Root) -> c64;
    /// The Aberth starts of the roots of the starts `bad`, and the poles
    /// [`Secular::attach`] pairs them with.
    fn restart(&self, bad: &[usize]) -> (Vec<c64>, Vec<usize>);
    /// The Aberth starts of all roots (from Newton's roots `found` where the solver wants
    /// them), and all the poles.
    fn start_all(&self, found: &[Self::Root]) -> (Vec<c64>, Vec<usize>);
    /// Aberth–Ehrlich on `z[i]`, `i ∈ free`, the others held fixed.
    fn aberth(&self, z: &mut [c64], free: &[usize]) -> Result<(), Self::Error>;
    /// The roots `z` in conjugate-symmetric order (pairs `Im > 0` first, then real ones).
    fn pair(&self, z: &[c64]) -> Result<Vec<c64>, Self::Error>;
    /// The roots `z` (as [`Secular::pair`] orders them) attached to the poles `poles`.
    fn attach(&self, z: &[c64], poles: &[usize]) -> Result<Vec<Self::Root>, Self::Error>;
    /// The certified set, or what was not accepted (steps 1 and 2).
    fn check(&self, all: Vec<Self::Root>) -> Result<Certified<Self::Root>, Self::Rejected>;
    /// The starts whose roots the certificate could not resolve (any order).
    fn unresolved(&self, rejected: Self::Rejected) -> Vec<usize>;
    /// The certificate of the last step: clusters accepted, a failure an error.
    fn check_last(&self, all: Vec<Self::Root>) -> Result<Certified<Self::Root>, Self::Error>;
    /// Whether step 2 is tried however many starts are to recompute (else for a quarter
    /// of them at most): the general-pole solver's deflated clusters, whose inner roots
    /// are worth holding fixed.
    fn always_mixed(&self) -> bool {
        false
    }
}

/// The search of the module docs.
pub(super) fn search<S: Secular>(solver: &S) -> Result<(Certified<S::Root>, Step), S::Error> {
    let keys = solver.keys();
    let newton = |(position, &key): (usize, &usize)| solver.newton(position, key);
    let found: Vec<Option<S::Root>> = {
        use rayon::prelude::*;
        if keys.len() >= 128 {
            keys.par_iter().enumerate().map(newton).collect()
        } else {
            keys.iter().enumerate().map(newton).collect()
        }
    };
    let mut bad: Vec<usize> = keys
        .iter()
        .zip(&found)
        .filter(|(_, r)| r.is_none())
        .map(|(&key, _)| key)
        .collect();
    let found: Vec<S::Root> = found.into_iter().flatten().collect();
    bad.extend(solver.coincident(&found));
    bad.sort_unstable();
    bad.dedup();
    if bad.is_empty() {
        match solver.check(solver.with_conjugates(&found)) {
            Ok(certified) => return Ok((certified, Step::Newton)),
            Err(rejected) => {
                bad = solver.unresolved(rejected);
                bad.sort_unstable();
                bad.dedup();
            }
        }
    }
    // Step 2: Aberth on the bad starts' roots only, the others held fixed (O(m) per free
    // root and sweep), when they are few (or the solver holds deflated roots).
    if !bad.is_empty() && (4 * bad.len() <= keys.len() || solver.always_mixed()) {
        let kept: Vec<S::Root> = found
            .iter()
            .filter(|r| bad.binary_search(&solver.key(r)).is_err())
            .copied()
            .collect();
        let fixed = solver.with_conjugates(&kept);
        let mut z: Vec<c64> = fixed.iter().map(|r| solver.value(r)).collect();
        let (starts, freed) = solver.restart(&bad);
        z.extend(starts);
        let free: Vec<usize> = (fixed.len()..z.len()).collect();
        let recomputed = solver
            .aberth(&mut z, &free)
            .and_then(|()| solver.pair(&z[fixed.len()..]))
            .and_then(|free_roots| solver.attach(&free_roots, &freed));
        if let Ok(recomputed) = recomputed {
            let mut all = fixed;
            all.extend(recomputed);
            if let Ok(certified) = solver.check(all) {
                return Ok((certified, Step::Mixed));
            }
        }
    }
    // Step 3: Aberth on all roots.
    let (mut z, poles) = solver.start_all(&found);
    let free: Vec<usize> = (0..z.len()).collect();
    solver.aberth(&mut z, &free)?;
    let z = solver.pair(&z)?;
    let all = solver.attach(&z, &poles)?;
    Ok((solver.check_last(all)?, Step::Aberth))
}
