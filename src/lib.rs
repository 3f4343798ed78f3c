//! # smartbeam
//!
//! Modelling, simulation and active control of laminated piezoelectric ("smart") beams,
//! after Aldraihem, Wetherhold & Singh, *Distributed Control of Laminated Beams: Timoshenko
//! Theory vs. Euler–Bernoulli Theory* (the paper; equation numbers refer to it).
//!
//! The pipeline, in the order data flows:
//!
//! 1. [`material::Material`]: Table 1 (PVF2, PZT, Al) or user materials.
//! 2. [`laminate::Laminate`] → [`laminate::Section`]: `I1, I3, EI, kGA, J1` and the
//!    sensor constants (eqs. 8–9, 14, 20).
//! 3. [`element`]: Friedman–Kosmatka Timoshenko and Euler–Bernoulli element matrices
//!    (eqs. 24, 26–28).
//! 4. [`model::Model`]: the cantilever `M Δ″ + K Δ = D J1 V` with an optional
//!    [`model::TipMass`], actuator vector `D`, output rows.
//! 5. [`analysis`]: statics and modal analysis.
//! 6. [`case`]: TOML case files → validated input; [`analytical`]: closed-form references.
//!
//! DOFs: per node `(W, φ)`, deflection (m) and rotation about +y (rad) with `u = zφ`;
//! node 0 is clamped and removed, node `i` has `W` at `2(i−1)` and `φ` at `2(i−1)+1`.
//! Euler–Bernoulli uses the same DOFs with `φ = −W′`. SI units throughout.

// Index loops mirror the matrix formulas they implement (Σ over i, j): keep them.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod analytical;
pub mod band_lu;
pub mod banded;
pub mod budget;
pub mod case;
pub mod cli;
pub mod control;
pub mod dynamics;
pub mod element;
pub mod error;
pub mod laminate;
pub mod linalg;
pub mod material;
pub mod model;
pub mod report;
pub mod study;
pub mod text;

pub use error::{Error, Result};
