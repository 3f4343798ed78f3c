//! What the paper's study and its regularisations both run: Figure 4 on one mesh (with
//! the claims tested on it), and the Timoshenko beam of the Figure 5 question.

use serde::Serialize;

use crate::case::{Case, STUDY_ORIGIN};
use crate::control::ControlLaw;
use crate::error::Result;
use crate::study::claims::{check_claims, ClaimCheck};
use crate::study::sweep::{run_sweep, SweepResult, SweepSpec};

/// Figure 4 on one mesh: of the convergence study, or of a regularisation
/// ([`RegularisedStudy::meshes`](crate::study::regularisations::RegularisedStudy::meshes)).
#[derive(Debug, Clone, Serialize)]
pub struct Figure4Mesh {
    /// Elements.
    pub elements: usize,
    /// The whole Figure 4 sweep (both tip-mass settings) on this mesh.
    pub sweep: SweepResult,
    /// The paper's trend claims tested on it.
    pub claims: Vec<ClaimCheck>,
}

impl Figure4Mesh {
    /// The claims tested on `sweep`, Figure 4 on a mesh of `elements`.
    pub(crate) fn of(elements: usize, sweep: SweepResult) -> Self {
        let claims = check_claims(&sweep);
        Figure4Mesh {
            elements,
            sweep,
            claims,
        }
    }

    /// Figure 4 (`spec`) on `case` with its mesh set to `elements`.
    pub(crate) fn run(
        case: &Case,
        elements: usize,
        spec: &SweepSpec,
        tick: &(dyn Fn() + Sync),
        interrupted: &(dyn Fn() -> bool + Sync),
    ) -> Result<Self> {
        let case = case.with_set(STUDY_ORIGIN, &[format!("beam.elements={elements}")])?;
        let sweep = run_sweep(&case, spec, None, tick, interrupted)?;
        Ok(Figure4Mesh::of(elements, sweep))
    }
}

/// The Timoshenko beam of `base` at `aspect_ratio` under `law`, with or without the tip mass,
/// gain calibrated to the case's limit.
pub(crate) fn timoshenko_beam_under(
    base: &Case,
    aspect_ratio: f64,
    tip_mass: bool,
    law: ControlLaw,
    elements: usize,
) -> Result<Case> {
    let mut sets = vec![
        "beam.theory=\"timoshenko\"".to_string(),
        format!("beam.aspect_ratio={aspect_ratio}"),
        format!("beam.elements={elements}"),
        format!("control.law=\"{}\"", law.key()),
    ];
    if !tip_mass {
        sets.push("tip_mass=none".into());
    }
    base.with_set(STUDY_ORIGIN, &sets)
}
