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
    /// Where the load continuation stopped when the stiff string failed by lock-up.
    pub lock_up: Option<statics::LockUp>,
    pub soft: SoftString,
}

/// `case` for `operation` (the rest unchanged).
pub fn case_for(case: &Case, operation: Operation) -> Case {
    let mut c = case.clone();
    c.statics.operation = operation;
    c
}

/// The static solution of `case` (an operation's, from [`case_for`]) on `mesh`, with the
/// free dofs and the bit's contact radii of that operation: the default bit constraint
/// holds on bottom only (`DofMap::new`), and off bottom the bit touches the wall at its
/// face only (`Mesh::for_bit`), so two operations of one string may differ at the bit.
pub fn solve_operation(case: &Case, mesh: &Mesh) -> Result<StaticSolution, StaticError> {
    solve_operation_from(case, mesh, None)
}

/// [`solve_operation`] started from `warm`, the full displacements of another
/// operation's solution on the same mesh (`statics::solve_from`).
pub fn solve_operation_from(
    case: &Case,
    mesh: &Mesh,
    warm: Option<&[f64]>,
) -> Result<StaticSolution, StaticError> {
    let on_bottom = case.statics.bit_on_bottom(&case.loads);
    let mesh = if mesh.bit_on_bottom == on_bottom {
        std::borrow::Cow::Borrowed(mesh)
    } else {
        std::borrow::Cow::Owned(mesh.clone().for_bit(on_bottom))
    };
    statics::solve_from(case, &mesh, &DofMap::new(case, &mesh), warm)
}

/// The solutions already found for one string, kept to start the static solves of its
/// other operations (`statics::solve_from`). A solution starts an operation whose
/// friction has the same circumferential share at every node: that share sets the angle
/// at which each contact sits on the wall (`tan φ = c mu`), and from a start at another
/// angle Newton has to slide every contact round the wall, which costs more than a cold
/// start (benches/td_warm_start.rs compares the two; docs/torque-drag.md).
#[derive(Debug, Default)]
pub struct WarmStarts {
    /// The circumferential share of every node and the full displacements.
    solutions: Vec<(Vec<f64>, Vec<f64>)>,
}

impl WarmStarts {
    fn shares(case: &Case, mesh: &Mesh) -> Vec<f64> {
        mesh.nodes
            .iter()
            .map(|n| case.statics.friction_split(n.outer_radius).circumferential)
            .collect()
    }

    /// A start for `case` (an operation's), if a solution with its friction angle is kept.
    pub fn start(&self, case: &Case, mesh: &Mesh) -> Option<&[f64]> {
        let shares = Self::shares(case, mesh);
        self.solutions
            .iter()
            .rev()
            .find(|(s, _)| s.iter().zip(&shares).all(|(a, b)| (a - b).abs() <= 1e-12))
            .map(|(_, d)| d.as_slice())
    }

    /// Keeps the solution `st` of `case` for the operations after it.
    pub fn keep(&mut self, case: &Case, mesh: &Mesh, st: &StaticSolution) {
        self.solutions
            .push((Self::shares(case, mesh), st.displacements.clone()));
    }
}

/// Stiff and soft string of every operation of `[static] operations`; `first` is the
/// run's own static solution (of `[static] operation`, the first of the list), reused.
/// Each operation's static solve starts from the last solution found before it with the
/// same friction angle ([`WarmStarts`]), else cold; the equilibrium is that of a cold
/// start, to the Newton tolerance.
pub fn analyse(model: &Model, first: Option<&StaticSolution>) -> Vec<OperationTd> {
    let mut warm = WarmStarts::default();
    if let Some(st) = first {
        warm.keep(&model.case, &model.mesh, st);
    }
    model
        .case
        .statics
        .operations
        .iter()
        .map(|&op| {
            let case = case_for(&model.case, op);
            let mut lock_up = None;
            let stiff = match first {
                Some(st) if op == model.case.statics.operation => Ok(StiffTd::new(st)),
                _ => solve_operation_from(&case, &model.mesh, warm.start(&case, &model.mesh))
                    .map(|st| {
                        warm.keep(&case, &model.mesh, &st);
                        StiffTd::new(&st)
                    })
                    .map_err(|e| {
                        lock_up = e.lock_up();
                        e.to_string()
                    }),
            };
            OperationTd {
                operation: op,
                stiff,
                lock_up,
                soft: soft_string::solve(&case, &model.well, &model.mesh),
            }
        })
        .collect()
}
