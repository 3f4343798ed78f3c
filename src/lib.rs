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
//! ## The dozen things to know, in the order data flows
//!
//! 1. [`Case`]: a TOML case file ([`Case::load`], [`paper_case`]) validated, with one
//!    override entry point ([`Case::with_set`], the CLI's `--set`).
//! 2. [`material::Material`] → [`laminate::Laminate`] → [`laminate::Section`]: Table 1's
//!    PVF2, PZT and Al, the stack's `I1, I3, EI, kGA, J1` and the sensor constants
//!    (eqs. 8–9, 14, 20).
//! 3. [`model::Model`]: Friedman–Kosmatka Timoshenko or Euler–Bernoulli elements
//!    ([`element`], eqs. 24, 26–28) assembled into `M Δ″ + K Δ = Σ_j D_j J1_j V_j`:
//!    segments, [`support::Support`]s at both ends, a tip mass, point masses and springs,
//!    the actuator channels `D_j` and the output rows.
//! 4. [`control::ControlLaw`] and [`control::Gain`]: the laws of eqs. 21a, 21b and a fixed
//!    or calibrated gain; [`control::Feedback`], the law as the loop sees it: what it
//!    measures ([`control::Measured`]) and the states it adds to each channel
//!    ([`control::AddedStates`], today the amplifier's low-pass).
//! 5. [`dynamics::LoopDynamics`]: what the paper leaves out of the loop (structural
//!    damping, the amplifier's low-pass, a modal truncation).
//! 6. [`analysis::plant_modes::PlantModes`]: the plant's frequencies and projections, what
//!    the closed loop needs of the beam.
//! 7. [`analysis::closed_loop::LoopProblem`] → [`analysis::closed_loop::ClosedLoop`]: the
//!    loop solved on a route ([`analysis::options::Route`]) into a
//!    [`analysis::closed_loop::Solution`], with certified eigenvalues and a stability
//!    verdict ([`analysis::closed_loop::Stability`]).
//! 8. [`analysis::response::simulate`] → [`analysis::response::Simulation`]: the exact
//!    response (certified peak voltage and settling time) or the saturated Newmark run,
//!    and its [`analysis::response::TimeHistory`].
//! 9. [`StateSpace`]: `A, B, C, D` of the open or closed loop for control toolboxes.
//! 10. [`Described`]: what every one-call analysis of a [`Case`] returns (the result, the
//!     [`CaseSummary`] of its inputs, a status), serialisable with serde.
//! 11. [`study`]: parameter sweeps ([`study::sweep`]) and the paper's study
//!     ([`study::paper`]); [`analytical`]: the closed-form references the tests check against.
//! 12. [`Error`]: every refusal, typed: an input error names the [`Quantity`] (through a
//!     [`Case`], its case-file key and where it stands in the file).
//!
//! `report` and `cli` (feature `cli`) are the tables, CSV files, figures and the command
//! line over these.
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
mod quantity;
#[cfg(feature = "cli")]
pub mod report;
pub mod study;
pub mod support;
pub(crate) mod text;

pub use analysis::state_space::{Coordinates, LoopKind, StateSpace};
pub use analysis::statics::StaticLoad;
pub use case::{paper_case, Case, CaseSummary, Described};
pub use error::{Error, Quantity, Result};

/// The Rust how-to's code, compiled and run as doctests (`docs/how-to/rust-api.md`), so that
/// the guide cannot drift from the API.
#[cfg(doctest)]
#[doc = include_str!("../docs/how-to/rust-api.md")]
struct RustApiGuide;
