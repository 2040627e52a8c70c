//! The stages wired once: case → model → statics → modal basis → reduction → Campbell.

use crate::campbell;
use crate::case::Case;
use crate::modal::{basis, system};
use crate::statics;
use crate::{Error, Model};

/// The whole pipeline up to the reduced system, for callers that want every stage:
/// statics, prestressed system matrices, modal basis and its projection.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub model: Model,
    pub statics: statics::StaticSolution,
    pub system: system::SystemMatrices,
    pub basis: basis::ModalBasis,
    pub reduced: campbell::ReducedSystem,
}

impl Analysis {
    /// Runs statics, assembly, the modal basis and the reduction for a case.
    pub fn new(case: Case) -> Result<Analysis, Error> {
        let model = Model::new(case)?;
        let statics = statics::solve(&model.case, &model.mesh, &model.dofs)?;
        let system = system::SystemMatrices::new(&model, &statics);
        let basis = basis::ModalBasis::new(&model, &system)?;
        let reduced = campbell::ReducedSystem::new(&model, &system, &basis);
        Ok(Analysis {
            model,
            statics,
            system,
            basis,
            reduced,
        })
    }

    /// The Campbell diagram over the case's speeds on `threads` workers.
    pub fn campbell(&self, threads: usize) -> Result<campbell::Campbell, Error> {
        Ok(campbell::campbell(
            &self.model,
            &self.reduced,
            &self.basis,
            threads,
            &|_, _| {},
        )?)
    }
}
