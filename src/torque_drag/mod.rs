//! Torque and drag for the rig operations (docs/torque-drag.md): the stiff string (the
//! static solution with contacts, `crate::statics`, friction following the contact
//! point's velocity) beside the soft string (Johancsik, `soft_string`), per operation;
//! the pipe's tension and torsional yield limits (API RP 7G, `limits`); and the
//! broomstick plot, hook load against bit depth (`broomstick`).

pub mod broomstick;
pub mod limits;
pub mod soft_string;

use crate::case::{Case, Operation};
use crate::model::dofs::DofMap;
use crate::model::mesh::Mesh;
use crate::statics::{self, StaticError, StaticSolution};
use crate::Model;
pub use soft_string::SoftString;

/// What the stiff string gives for one operation.
#[derive(Debug, Clone)]
pub struct StiffTd {
    pub hook_load: f64,
    /// Torque the rotary table supplies (N.m, positive resisting).
    pub surface_torque: f64,
    /// Element axial force (N, tension positive).
    pub axial_force: Vec<f64>,
    /// Element torque as a magnitude resisting the rotation (N.m): `-T0` of the statics.
    pub torque: Vec<f64>,
    /// Sum of the contact normal forces (N).
    pub normal_force: f64,
    pub iterations: usize,
}

impl StiffTd {
    pub fn new(st: &StaticSolution) -> StiffTd {
        StiffTd {
            hook_load: st.hook_load,
            surface_torque: st.surface_torque,
            axial_force: st.axial_force.clone(),
            torque: st.torque.iter().map(|t| -t).collect(),
            normal_force: st.contacts.iter().map(|c| c.normal_force).sum(),
            iterations: st.iterations,
        }
    }
}

/// Stiff and soft string for one operation.
#[derive(Debug, Clone)]
pub struct OperationTd {
    pub operation: Operation,
    /// The stiff-string solution, or why it failed (one line).
    pub stiff: Result<StiffTd, String>,
    pub soft: SoftString,
}

/// `case` for `operation` (the rest unchanged).
pub fn case_for(case: &Case, operation: Operation) -> Case {
    let mut c = case.clone();
    c.statics.operation = operation;
    c
}

/// The static solution of `case` (an operation's, from [`case_for`]) on `mesh`, with the
/// free dofs of that operation: the default bit constraint holds on bottom only
/// (`DofMap::new`), so two operations of one string may differ in the bit's dofs.
pub fn solve_operation(case: &Case, mesh: &Mesh) -> Result<StaticSolution, StaticError> {
    statics::solve(case, mesh, &DofMap::new(case, mesh))
}

/// Stiff and soft string of every operation of `[static] operations`; `first` is the
/// run's own static solution (of `[static] operation`, the first of the list), reused.
pub fn analyse(model: &Model, first: Option<&StaticSolution>) -> Vec<OperationTd> {
    model
        .case
        .statics
        .operations
        .iter()
        .map(|&op| {
            let case = case_for(&model.case, op);
            let stiff = match first {
                Some(st) if op == model.case.statics.operation => Ok(StiffTd::new(st)),
                _ => solve_operation(&case, &model.mesh)
                    .map(|st| StiffTd::new(&st))
                    .map_err(|e| e.to_string()),
            };
            OperationTd {
                operation: op,
                stiff,
                soft: soft_string::solve(&case, &model.well, &model.mesh),
            }
        })
        .collect()
}
