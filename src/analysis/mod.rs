//! Analyses of an assembled [`Model`](crate::model::Model).

pub mod closed_loop;
pub mod modal;
pub mod modal_projections;
pub mod options;
pub mod plant_modes;
pub mod regularised;
pub mod response;
pub mod state_space;
pub mod statics;

// (Transitional, until the general-pole solver joins `numeric::secular`: its file still
// names the rank-one solver by this path.)
pub(crate) use crate::numeric::secular;
