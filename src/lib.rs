//! # smartbeam
//!
//! Modelling, simulation and active control of laminated piezoelectric ("smart") beams,
//! after Aldraihem, Wetherhold & Singh, *Distributed Control of Laminated Beams: Timoshenko
//! Theory vs. Euler–Bernoulli Theory* (the paper; equation numbers refer to it).
//!
//! ## From a case to a settling time
//!
//! ```
//! // The paper's beam (or smartbeam::Case::load("cases/paper.toml")?), made shorter.
//! let case = smartbeam::paper_case().with_set("example", &["beam.aspect_ratio=8".into()])?;
//! let run = case.simulate()?;                 // the gain calibrated to 500 V peak
//! assert_eq!(run.status, "settled");
//! let settling = run.settling_time.expect("a stable loop settles");
//! assert!(settling > 0.01 && settling < 0.1, "{settling} s");
//! println!("{}", run.to_json());              // what `smartbeam simulate --json` prints
//! # Ok::<(), smartbeam::Error>(())
//! ```
//!
//! Every one-call analysis of a [`Case`] ([`case`]) returns a [`Described`] result that
//! carries the case's summary and a status: [`Case::section_properties`], [`Case::modal`],
//! [`Case::frequencies`], [`Case::statics`], [`Case::simulate`], [`Case::stability`],
//! [`Case::state_space`] (A, B, C, D for control toolboxes). Studies: [`study::sweep`],
//! [`study::paper`].
//!
//! ## The pipeline, in the order data flows
//!
//! 1. [`material::Material`]: Table 1 (PVF2, PZT, Al) or user materials.
//! 2. [`laminate::Laminate`] → [`laminate::Section`]: `I1, I3, EI, kGA, J1` and the
//!    sensor constants (eqs. 8–9, 14, 20).
//! 3. [`element`]: Friedman–Kosmatka Timoshenko and Euler–Bernoulli element matrices
//!    (eqs. 24, 26–28).
//! 4. [`model::Model`]: the beam `M Δ″ + K Δ = Σ_j D_j J1_j V_j` (segments of named
//!    laminates, [`support::Support`]s at both ends, an optional [`model::TipMass`], point
//!    masses and springs), the actuator channels `D_j`, output rows.
//! 5. [`analysis`]: statics, modes, the plant modes of the closed loop, the closed loop's
//!    certified eigenvalues ([`analysis::closed_loop`]), its exact response
//!    ([`analysis::response`]), the state-space model ([`analysis::state_space`]).
//! 6. [`control`]: the laws (eqs. 21a, 21b) and the gain.
//! 7. [`case`]: TOML case files → a validated [`Case`] and its one-call analyses; [`analytical`]: closed-form references.
//! 8. [`study`]: sweeps and the paper's study; `report` (feature `cli`): tables, CSV,
//!    figures; `cli` (feature `cli`): the command line.
//!
//! With `default-features = false` the crate is the numerical library alone (no clap,
//! plotters, indicatif, miette, csv): case files, models, analyses, studies, serde results.
//!
//! DOFs: per node `(W, φ)`, deflection (m) and rotation about +y (rad) with `u = zφ`;
//! the DOFs the end supports hold ([`support`]) are removed and the rest numbered node by
//! node: for the paper's cantilever node 0 is clamped, node `i` has `W` at `2(i−1)` and `φ`
//! at `2(i−1)+1`.
//! Euler–Bernoulli uses the same DOFs with `φ = −W′`. SI units throughout.

// Index loops mirror the matrix formulas they implement (Σ over i, j): keep them.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod analytical;
pub mod budget;
pub mod case;
#[cfg(feature = "cli")]
pub mod cli;
pub mod control;
pub mod dynamics;
pub mod element;
pub mod error;
pub mod laminate;
pub mod material;
pub mod model;
pub mod numeric;
#[cfg(feature = "cli")]
pub mod report;
pub mod study;
pub mod support;
pub(crate) mod text;

pub use analysis::state_space::{Coordinates, LoopKind, StateSpace};
pub use analysis::statics::StaticLoad;
pub use case::{paper_case, Case, CaseSummary, Described};
pub use error::{Error, Result};
