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
