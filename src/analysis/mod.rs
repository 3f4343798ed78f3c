//! Analyses of an assembled [`Model`](crate::model::Model).

pub mod closed_loop;
pub mod exponential;
pub mod modal;
pub mod modal_projections;
pub mod response;
pub mod statics;
