//! Parameter sweeps: a grid of case overrides, each point simulated (or compared across
//! theories), in parallel, deterministic whatever the thread count, sliceable into shards.
//!
//! An axis is `KEY=start:stop:step` (inclusive of `stop` within round-off), or a list
//! `KEY=a,b,c`. Several axes make a grid, the first axis varying slowest. The special axis
//! `tip_mass=off,on` removes or keeps the case's tip mass.
//!
//! [`axis`] parses axes, [`spec`] holds the grid and its shards, [`run`] runs the points,
//! [`result`] is what they give, [`merge`](mod@merge) joins shards, [`columns`] is the
//! table of a result. Their items are re-exported here.

pub mod axis;
pub mod columns;
pub mod merge;
pub mod result;
pub mod run;
pub mod spec;

pub use axis::{Axis, AxisValue, MAX_POINTS, TIP_MASS_AXIS};
pub use merge::{merge, MergeError};
pub use result::{Outcome, PointResult, Summary, SweepResult};
pub use run::{case_at, run_sweep, status_of_error, summarise, with_theory};
pub use spec::{Compare, Shard, SweepSpec};
