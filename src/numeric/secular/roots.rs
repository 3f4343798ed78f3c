//! The results of the rank-one secular solver: a [`Root`] stored as an offset from its
//! pole, how it was found ([`RootMethod`]), and the certified set ([`SecularRoots`]).

use faer::c64;

/// One eigenvalue `λ = i·pole + offset` of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The reference pole `±ωₖ` (1/s): `λ` is measured from `i·pole`.
    pub pole: f64,
    /// `λ − i·pole` (1/s).
    pub offset: c64,
    /// The plant mode the reference pole belongs to.
    pub mode: usize,
    /// `true` for a deflated mode (`βₖ = 0`): `λ = ±iωₖ` exactly.
    pub deflated: bool,
}

impl Root {
    /// `λ` (1/s).
    pub fn value(&self) -> c64 {
        c64::new(self.offset.re, self.pole + self.offset.im)
    }

    /// `λ − iω` (1/s), accurate when `λ` is close to `iω`.
    pub fn minus_pole(&self, omega: f64) -> c64 {
        c64::new(self.offset.re, (self.pole - omega) + self.offset.im)
    }

    /// `λ² + ω²` (1/s²), accurate near either pole `±iω`.
    pub fn shifted_square(&self, omega: f64) -> c64 {
        self.minus_pole(omega) * self.minus_pole(-omega)
    }

    /// `λ² + ω² = (ω − pole)(ω + pole) + (2i·pole·δ + δ²)`: the constant part
    /// `2i·pole·δ + δ²` of this root, for [`Root::square_plus`].
    pub fn square_offset(&self) -> c64 {
        c64::new(0.0, 2.0 * self.pole) * self.offset + self.offset * self.offset
    }

    /// `λ² + ω²` from [`Root::square_offset`] (accurate near `±iω`, no cancellation).
    #[inline]
    pub fn square_plus(&self, e: c64, omega: f64) -> c64 {
        c64::new((omega - self.pole) * (omega + self.pole) + e.re, e.im)
    }

    pub(super) fn conj(&self) -> Root {
        Root {
            pole: -self.pole,
            offset: self.offset.conj(),
            ..*self
        }
    }
}

/// How the roots were found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RootMethod {
    /// No feedback reaches any mode: all roots are the poles.
    Deflated,
    /// Newton from every pole.
    Newton,
    /// Newton from most poles, Aberth–Ehrlich for the roots Newton missed or could not
    /// resolve (the others held fixed).
    Mixed,
    /// Aberth–Ehrlich simultaneous iteration on all roots.
    Aberth,
}

/// All `2N` eigenvalues of the loop with their certified radii.
#[derive(Debug, Clone)]
pub struct SecularRoots {
    /// Every eigenvalue: conjugate pairs adjacent (`Im λ > 0` first), real ones once.
    pub roots: Vec<Root>,
    /// `|λ_true − λ| ≤ radii[k]` (1/s), with exactly one eigenvalue in each isolated disk
    /// (0 for a deflated mode).
    pub radii: Vec<f64>,
    /// Roots in clusters of overlapping disks (their radius is the cluster's); read by the
    /// tests of the search.
    #[cfg_attr(not(test), allow(dead_code))]
    pub clustered: usize,
    /// How they were found; read by the tests of the search.
    #[cfg_attr(not(test), allow(dead_code))]
    pub method: RootMethod,
}
