//! Static equilibrium of the string in the well (MODEL.md §4–6; the paper's Eq. 14–16).
//!
//! `K d = F_s + F_c(d)` is solved by Newton–Raphson with:
//! - **tension stiffening**: `K = K_a + K_GF(F0(d))`, the axial forces of the current
//!   iterate (default; `[static] tension_stiffening = false` gives the paper's `K_a`);
//! - **axis-following torsion** ([`Coupling::AxisFollowingTorsion`]): a node's spin is
//!   about its own tangent for both elements meeting there, so without friction the
//!   torque is −TOB in every element however the well curves, and with friction it grows
//!   by the friction torques and nothing else (surface torque = TOB + their sum);
//! - a start on the well axis (the axial and torsional solution with `u = v = rx = ry = 0`),
//!   the nodes of a strongly inclined hole moved onto its low side, a bound on the
//!   lateral step (half the clearance), a backtracking line search on the residual norm,
//!   a smooth start at `lambda / 10^4` and `lambda / 100` of the contact regularization,
//!   and continuation on `lambda` (from `lambda / 10^4` up to the case's value) when the
//!   direct solve does not converge.
//!
//! The band LU of the Jacobian has no symbolic phase to reuse: each factorization is a
//! single `O(n b²)` sweep.
//!
//! Files: `loads` (`F_s`), `stiffness` (`K_a` and the tension stiffening), `forces`
//! (element forces, the reaction at the top), `problem` (contacts, residual, Jacobian),
//! `start` (the initial iterate), `newton` (one damped Newton solve), `rigid` (rigid-body
//! motions nothing holds); here: the errors, the solution and the continuation driver.

mod buckled;
mod continuation;
mod forces;
pub mod loads;
mod newton;
mod problem;
pub mod rigid;
mod start;
mod stiffness;
pub mod tangent;

pub use forces::element_forces;
pub use loads::{buoyed_weight, static_loads};
pub use stiffness::stiffness;

use crate::case::Case;
use crate::fe::assembly::Coupling;
use crate::fe::contact::{ContactLaw, NodeContact};
use crate::linalg::band::BandMatrix;
use crate::linalg::eigen;
use crate::model::dofs::DofMap;
use crate::model::mesh::Mesh;
use forces::top_reaction;
use loads::loads_with_parts;
use newton::{newton, Converged, NewtonFailure, NewtonSettings, Stiffness, RESIDUAL_TOLERANCE};
use problem::Problem;
use stiffness::StaticStiffness;
pub use tangent::StaticTangent;

#[derive(Debug, thiserror::Error)]
pub enum StaticError {
    #[error("static equilibrium did not converge: {reason} after {iterations} Newton iterations in all (relative residual {residual:.3e}); worst nodes: {worst}")]
    NotConverged {
        reason: String,
        iterations: usize,
        residual: f64,
        worst: String,
    },
    #[error("{message}")]
    LockUp {
        message: String,
        /// `None` where nothing physical can stop the load (no axial drag, or the friction
        /// alone before any bit load): the solver stopped.
        lock_up: Option<LockUp>,
    },
    #[error("static equilibrium: the loads push the string along a rigid-body motion that no constraint or support holds ({motion}; unbalanced force {force:.3e} N): add [[constraints]] or [[supports]], or remove the load")]
    Unheld { motion: String, force: f64 },
    #[error("static equilibrium: the stiffness matrix is singular at free dof {dof} (node {node}, MD {md:.2} m): is the string held (constraints)?")]
    Singular { dof: usize, node: usize, md: f64 },
}

/// Where a continuation in the load stopped short of the case's loads (MODEL.md §13):
/// lock-up, or a stall the run cannot tell from it (the message says which).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockUp {
    /// The largest WOB with an equilibrium (N; 0 for an operation without WOB).
    pub max_wob: f64,
    /// The hook load at that equilibrium (N).
    pub surface_load: f64,
    /// Where the compression is largest at that equilibrium (MD, m).
    pub md: f64,
}

impl StaticError {
    /// The lock-up of a continuation that stopped, if that is the failure.
    pub fn lock_up(&self) -> Option<LockUp> {
        match self {
            StaticError::LockUp { lock_up, .. } => *lock_up,
            _ => None,
        }
    }
}

/// The converged static state.
#[derive(Debug, Clone)]
pub struct StaticSolution {
    /// Nodal displacements, full (6 per node, nodal frames; zeros on constrained dofs).
    pub displacements: Vec<f64>,
    /// Contact state of every node (zero where the node cannot touch: constrained).
    pub contacts: Vec<NodeContact>,
    /// Whether each node may touch the wall (u and v free).
    pub contact_candidates: Vec<bool>,
    /// Element axial force `F0 = E S (w2 - w1) / l` (N, tension positive).
    pub axial_force: Vec<f64>,
    /// Element torque `T0 = G Ip (rz2 - rz1) / l` (N.m, about the downhole axis).
    pub torque: Vec<f64>,
    /// Tension at the hook (N): the axial force of the top reaction, along the string.
    pub hook_load: f64,
    /// Torque the rotary table supplies (N.m, positive for a resisting TOB).
    pub surface_torque: f64,
    /// Newton iterations (all continuation stages together).
    pub iterations: usize,
    /// Final `|R| / |F_s|`.
    pub residual: f64,
    /// The relative residual the arithmetic can attain on this solution,
    /// `sqrt(2b + 1) eps || |K| |d| + |F| || / |F_s|`: the equilibrium is accepted when the
    /// residual is below the larger of this and 1e-7 (docs/robustness.md).
    pub residual_floor: f64,
    /// Largest penetration `G` of a node into the wall (m).
    pub max_penetration: f64,
    pub friction: bool,
    /// Continuation stages of lambda used.
    pub lambda_stages: Vec<f64>,
    /// Whether the equilibrium is stable, and whether the string buckled to reach it.
    pub stability: Stability,
}

/// The stability of the static solution (MODEL.md §12): the inertia of the symmetric
/// tangent `K_a + K_GF(F0) + K_b` at the equilibrium, with what the critical WOB needs.
#[derive(Debug, Clone)]
pub struct Stability {
    /// The string buckled: the straight equilibrium was unstable and this solution is
    /// the stable one in contact reached from it (`buckled`).
    pub buckled: bool,
    /// Nodes of a rotating buckled section whose circumferential friction acts by its
    /// torque alone, its lateral push left out (MODEL.md §13, `buckled`).
    pub push_left_out: usize,
    /// Why no buckled equilibrium was found, when the straight one is unstable and the
    /// search for it failed (the solution is then the unstable one).
    pub search_failure: Option<String>,
    /// When buckled: each node's lateral distance from where the straight (unstable)
    /// equilibrium had it, as a fraction of its clearance (0 for a node that cannot touch).
    pub departure: Option<Vec<f64>>,
    /// Negative eigenvalues of the tangent (`None`: no trusted factorization).
    pub negative: Option<usize>,
    /// Where the lowest unstable mode moves the string most (MD, m).
    pub unstable_md: Option<f64>,
    /// Element axial forces of a 1 N WOB alone on the equilibrium (`None` when the bit is
    /// held axially or the tangent is singular).
    pub unit_wob_axial_force: Option<Vec<f64>>,
    /// The tangent of the straight equilibrium (for the critical WOB, `crate::buckling`).
    pub tangent: std::sync::Arc<StaticTangent>,
    /// Newton found the straight equilibrium (false: it did not converge past buckling,
    /// and the buckled search ran from Newton's start; `tangent` is then the start's).
    pub straight_found: bool,
}

impl Stability {
    /// The equilibrium found is unstable: the string is past buckling.
    pub fn is_unstable(&self) -> bool {
        self.negative.is_some_and(|c| c > 0)
    }
}

impl StaticSolution {
    pub fn contact_count(&self) -> usize {
        self.contacts.iter().filter(|c| c.gap > 0.0).count()
    }
}

/// The smooth start: (regularization as a fraction of the case's lambda, relative
/// residual that ends the stage). The first stage only has to find the contact set; the
/// second, at a transition a hundred times sharper, converges what the first left near
/// its smooth transition (fewer Newton iterations in all than one stage: see
/// docs/performance.md).
const SMOOTH_STAGES: [(f64, f64); 2] = [(1e-4, 1e-2), (1e-2, 1e-4)];

/// Newton iterations the smooth start may take. Extended-reach strings need about 90
/// (the lateral step bound makes the first ones creep where the string hangs free in a
/// long hold); a smooth start cut short is thrown away and the solve begins again from
/// the axis, which costs more than it saves.
const SMOOTH_START_ITERATIONS: usize = 100;

/// Searches for the buckled equilibrium, each from where the last ended (see `buckled`).
const BUCKLED_ROUNDS: usize = 3;

/// Solves the static equilibrium of `case` on `mesh` with constraints `dofs`.
pub fn solve(case: &Case, mesh: &Mesh, dofs: &DofMap) -> Result<StaticSolution, StaticError> {
    solve_from(case, mesh, dofs, None)
}

/// [`solve`] with a warm start: `warm`, the full displacements of another solution of the
/// same mesh (another operation's, say), starts the Newton iterations instead of the
/// string on the axis (its values on the dofs `dofs` holds are dropped). The equilibrium
/// is the same; only the cost changes. A warm start that does not converge is thrown
/// away and the solve runs again from the usual start.
pub fn solve_from(
    case: &Case,
    mesh: &Mesh,
    dofs: &DofMap,
    warm: Option<&[f64]>,
) -> Result<StaticSolution, StaticError> {
    match warm.filter(|w| w.len() == 6 * mesh.nodes.len()) {
        Some(w) => {
            // A warm start that needs many iterations is no gain: each Newton solve of the
            // attempt gets at most WARM_START_ITERATIONS, so that a failed attempt costs a
            // fraction of the cold solve that follows it.
            warm_attempt(case, mesh, dofs, w, WARM_START_ITERATIONS)
                .or_else(|_| solve_with_start(case, mesh, dofs, None))
        }
        None => solve_with_start(case, mesh, dofs, None),
    }
}

/// A warm-started attempt alone, each Newton solve capped tighter than [`solve_from`]'s,
/// with no cold solve after it: for a caller that has a cheaper answer than a cold solve
/// when the warm start fails (the critical WOB's fixed point, `crate::buckling::critical`).
pub fn solve_warm(
    case: &Case,
    mesh: &Mesh,
    dofs: &DofMap,
    warm: &[f64],
) -> Result<StaticSolution, StaticError> {
    warm_attempt(case, mesh, dofs, warm, NEAR_ITERATIONS)
}

/// The solve started from `warm` with each Newton solve given at most `cap` iterations.
fn warm_attempt(
    case: &Case,
    mesh: &Mesh,
    dofs: &DofMap,
    warm: &[f64],
    cap: usize,
) -> Result<StaticSolution, StaticError> {
    let mut quick = case.clone();
    quick.statics.max_iterations = case.statics.max_iterations.min(cap);
    solve_with_start(&quick, mesh, dofs, Some(warm))
}

/// Newton iterations each solve of [`solve_warm`] may take: a start next to the
/// equilibrium converges in fewer (15–37 on the paper S well's critical-WOB iterates), and
/// one that takes more is where the caller's cheaper answer serves better.
const NEAR_ITERATIONS: usize = 20;

/// Newton iterations each solve of a warm-started attempt may take ([`solve_from`]).
const WARM_START_ITERATIONS: usize = 60;

fn solve_with_start(
    case: &Case,
    mesh: &Mesh,
    dofs: &DofMap,
    warm: Option<&[f64]>,
) -> Result<StaticSolution, StaticError> {
    let coupling = Coupling::AxisFollowingTorsion;
    let friction_on = case.statics.friction;
    let candidates: Vec<bool> = (0..mesh.nodes.len())
        .map(|k| case.contact.enabled && dofs.is_free(k, 0) && dofs.is_free(k, 1))
        .collect();
    // The Coulomb force mu N split by the operation between the circumferential and the
    // axial directions (the contact point's velocity, docs/torque-drag.md).
    let (friction, axial_friction): (Vec<f64>, Vec<f64>) = mesh
        .nodes
        .iter()
        .map(|n| {
            let mu = if friction_on { n.friction } else { 0.0 };
            let split = case.statics.friction_split(n.outer_radius);
            (mu * split.circumferential, mu * split.axial)
        })
        .unzip();
    let parts = crate::model::parts::Parts::new(case, mesh);
    let loads = loads_with_parts(case, mesh, coupling, &parts);
    let load_norm = Problem::norm(&dofs.restrict(&loads)).max(1e-30);
    let problem = Problem {
        mesh,
        dofs,
        candidates,
        push: vec![1.0; mesh.nodes.len()],
        friction,
        axial_friction,
        loads,
        load_norm,
    };
    let static_stiffness = StaticStiffness::new(mesh, coupling);
    // Supports and stabilizer springs, and grounding springs on a few dofs when rigid
    // motions are free (see `rigid`): a load with no component along those motions gives
    // the same solution with those dofs at zero, whatever the grounding stiffness; a load
    // that has one shows up as a force in the grounding springs, checked below.
    let mut supports = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
    crate::model::parts::Parts::add_to(&parts.stiffness, &mut supports, dofs);
    let mut k_a = static_stiffness.assemble(mesh, dofs);
    let unit_mass = {
        let mut m = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
        for i in 0..dofs.free_count() {
            m.add(i, i, 1.0);
        }
        m
    };
    let free_motions = rigid::free_motions(mesh, dofs, &supports, &unit_mass);
    let grounds: Vec<(usize, f64)> = rigid::pin_dofs(&free_motions)
        .into_iter()
        .map(|i| (i, k_a.get(i, i).abs().max(1.0)))
        .collect();
    let add_parts = |k: &mut BandMatrix| {
        if !parts.stiffness.is_empty() {
            k.add_band(&supports);
        }
        for &(i, g) in &grounds {
            k.add(i, i, g);
        }
    };
    add_parts(&mut k_a);
    let singular = |e: crate::linalg::band::FactorError| {
        let crate::linalg::band::FactorError::Singular { row, .. } = e;
        let full = dofs.full_index.get(row).copied().unwrap_or(0);
        StaticError::Singular {
            dof: row,
            node: full / 6,
            md: mesh.nodes[full / 6].md,
        }
    };

    let d = match warm {
        Some(w) => dofs.restrict(w),
        None => start::initial_iterate(case, mesh, dofs, &k_a, &problem.loads, &problem.candidates)
            .map_err(singular)?,
    };

    let geometric = static_stiffness.geometric(mesh, dofs, &k_a);
    let tension = case.statics.tension_stiffening;
    let stiffness_at = |d: &[f64], k: &mut BandMatrix| {
        if tension {
            let axial = static_stiffness.axial_forces(mesh, &dofs.expand(d));
            geometric.evaluate(&k_a, &axial, k);
        } else {
            k.copy_from(&k_a);
        }
    };
    let tension_tangent = |full: &[f64], jacobian: &mut BandMatrix| {
        static_stiffness.add_tension_tangent(mesh, dofs, full, jacobian)
    };
    let stiffness = Stiffness {
        at: &stiffness_at,
        tangent: tension.then_some(&tension_tangent as newton::MatrixOf),
    };
    let final_law = ContactLaw {
        stiffness: case.contact.stiffness,
        regularization: case.contact.regularization,
    };
    // The symmetric tangent at an iterate (free dofs), with its full displacements and
    // contact state (MODEL.md §12).
    let tangent_at = |d: &[f64]| {
        let full = dofs.expand(d);
        let state = problem.contacts(&final_law, &full);
        let axial = static_stiffness.axial_forces(mesh, &full);
        let tangent = StaticTangent::new(&problem, &k_a, geometric.clone(), &state.nodes);
        let k_t = tangent.at(&axial);
        (full, state, tangent, k_t)
    };
    let past_buckling = |d: &[f64]| eigen::inertia_near(&tangent_at(d).3).is_some_and(|c| c > 0);
    let solver = Solver {
        problem: &problem,
        final_law,
        settings: NewtonSettings {
            tolerance: case.statics.tolerance,
            residual: RESIDUAL_TOLERANCE,
            max_iterations: case.statics.max_iterations,
        },
        contact: case.contact.enabled,
        stiffness: &stiffness,
        singular: &singular,
        unstable: Some(&past_buckling),
    };
    let mut iterations = 0;
    // Past buckling Newton may find no straight equilibrium at all (robustness seed 226: a
    // horizontal well at 1.2 times its critical WOB stalls at 3e-4). Then the start is
    // judged instead: where its tangent is unstable, the buckled search below runs from
    // it, and the Newton failure stands only if that search fails too.
    let (
        Converged {
            displacements: d_final,
            residual,
            floor: residual_floor,
        },
        stages,
        straight_failure,
    ) = match solver.equilibrium(d.clone(), &mut iterations) {
        Ok((converged, stages)) => (converged, stages, None),
        Err(e @ StaticError::NotConverged { .. }) if case.contact.enabled => (
            Converged {
                displacements: d.clone(),
                residual: f64::NAN,
                floor: f64::NAN,
            },
            Vec::new(),
            Some(e),
        ),
        Err(e) => return Err(e),
    };
    check_grounds(&grounds, &d_final, &free_motions, dofs, mesh, load_norm)?;

    // Stability (MODEL.md §12): the inertia of the symmetric tangent at the equilibrium.
    let stability_at = |d: &[f64]| {
        let (full, state, tangent, k_t) = tangent_at(d);
        let negative = eigen::inertia_near(&k_t);
        let lowest = match negative {
            Some(c) if c > 0 => eigen::lowest_eigenpair(&k_t, 0.0),
            _ => None,
        };
        (full, state, tangent, k_t, negative, lowest)
    };
    let (mut full, mut state, tangent, k_t, mut negative, mut lowest) = stability_at(&d_final);
    // The axial forces of a 1 N WOB alone on the straight equilibrium (MODEL.md §12):
    // the linear response of its tangent to that load. The critical WOB is that of the
    // straight string, with this tangent (kept in `Stability`), buckled or not.
    let unit_wob_axial_force = tangent.bit_axial.and_then(|bit| {
        let lu = k_t.lu().ok()?;
        let mut x = vec![0.0; tangent.size()];
        x[bit] = -1.0;
        lu.solve_in_place(&mut x);
        let unit = static_stiffness.axial_forces(mesh, &dofs.expand(&x));
        unit.iter().all(|f| f.is_finite()).then_some(unit)
    });
    let straight_tangent = std::sync::Arc::new(tangent.clone());
    let mut straight_full = full.clone();
    let (mut residual, mut residual_floor) = (residual, residual_floor);
    let mut buckled = false;
    let mut push_left_out = 0;
    // Past buckling: the stable equilibrium in contact with the wall (see `buckled`). A
    // search may end on another unstable equilibrium (a planar shape above which the helix
    // lies): it starts again from there, a few times.
    // When no search succeeds, the straight equilibrium stands, unstable, with the reason
    // (`Stability::search_failure`).
    let mut rounds = 0;
    let mut search_failure = None;
    let search = buckled::Search {
        problem: &problem,
        law: final_law,
        stiffness: &stiffness,
        elastic: &k_a,
        geometric: &geometric,
        static_stiffness: &static_stiffness,
    };
    while let (true, Some((_, mode))) = (case.contact.enabled, lowest.as_ref()) {
        if rounds == BUCKLED_ROUNDS {
            search_failure = Some(format!(
                "{BUCKLED_ROUNDS} searches each ended on an equilibrium with unstable directions"
            ));
            break;
        }
        rounds += 1;
        let start = dofs.restrict(&full);
        match search.equilibrium(&solver, &start, mode, &mut iterations) {
            Ok((polished, left_out, _)) => {
                push_left_out = left_out;
                (full, state, _, _, negative, lowest) = stability_at(&polished.displacements);
                residual = polished.residual;
                residual_floor = polished.floor;
                buckled = true;
            }
            Err(e) => {
                search_failure = Some(e.reason);
                break;
            }
        }
    }
    let mut straight_found = straight_failure.is_none();
    if let Some(failure) = straight_failure {
        if !buckled || search_failure.is_some() {
            // No equilibrium from the start, straight or buckled: the loads reached in
            // steps from the hanging string (`continuation`).
            let run = continuation::Continuation {
                problem: &problem,
                bit_loads: bit_load_vector(case, mesh, coupling, &parts),
                search,
            };
            let reached = run
                .run(&solver, d.clone(), &mut iterations)
                .map_err(|stopped| {
                    lock_up(
                        case,
                        mesh,
                        dofs,
                        &static_stiffness,
                        &problem,
                        tension,
                        &failure,
                        &stopped,
                    )
                })?;
            (full, state, _, _, negative, lowest) = stability_at(&reached.converged.displacements);
            residual = reached.converged.residual;
            residual_floor = reached.converged.floor;
            buckled = reached.buckled;
            push_left_out = reached.push_left_out;
            straight_full = dofs.expand(&reached.straight);
            search_failure = None;
            straight_found = !reached.buckled;
        }
    }
    // A search that ended on an unstable equilibrium leaves it, not the straight one: the
    // result is then that, flagged unstable.
    let unstable_md = lowest
        .as_ref()
        .map(|(_, phi)| peak_lateral_md(mesh, dofs, phi));
    let buckled = buckled && search_failure.is_none();
    let departure = buckled.then(|| {
        (0..mesh.nodes.len())
            .map(|k| {
                if !problem.candidates[k] {
                    return 0.0;
                }
                let du = full[6 * k] - straight_full[6 * k];
                let dv = full[6 * k + 1] - straight_full[6 * k + 1];
                du.hypot(dv) / mesh.nodes[k].clearance.max(1e-6)
            })
            .collect()
    });
    let stability = Stability {
        buckled,
        search_failure,
        push_left_out,
        departure,
        negative,
        unstable_md,
        unit_wob_axial_force,
        tangent: straight_tangent,
        straight_found,
    };
    let (axial_force, torque) = element_forces(mesh, coupling, &full);
    let (hook_load, surface_torque) = top_reaction(
        &static_stiffness,
        &full,
        tension.then_some(axial_force[0]),
        &problem.loads,
        &state.nodes[0],
    );
    let max_penetration = state
        .nodes
        .iter()
        .map(|c| c.gap)
        .fold(f64::NEG_INFINITY, f64::max)
        .max(0.0);
    Ok(StaticSolution {
        displacements: full,
        contacts: state.nodes,
        contact_candidates: problem.candidates.clone(),
        axial_force,
        torque,
        hook_load,
        surface_torque,
        iterations,
        residual,
        residual_floor,
        max_penetration,
        friction: friction_on,
        lambda_stages: stages,
        stability,
    })
}

/// Whether the symmetric tangent at an iterate (free dofs) is indefinite.
type PastBuckling<'a> = dyn Fn(&[f64]) -> bool + 'a;

/// What the Newton solves of one case share: the problem, the case's contact law and
/// stopping rules, and the stiffness of an iterate.
#[derive(Clone, Copy)]
struct Solver<'a> {
    problem: &'a Problem<'a>,
    final_law: ContactLaw,
    settings: NewtonSettings,
    contact: bool,
    stiffness: &'a Stiffness<'a>,
    singular: &'a dyn Fn(crate::linalg::band::FactorError) -> StaticError,
    /// Whether the symmetric tangent at an iterate (free dofs) is indefinite: the string
    /// there is past buckling (`None`: not judged).
    unstable: Option<&'a PastBuckling<'a>>,
}

impl Solver<'_> {
    /// The error of a failed Newton solve after `iterations` in all, its reason written
    /// by `reason(newton's reason, round-off floor)`.
    fn failure(
        &self,
        failure: NewtonFailure,
        iterations: usize,
        reason: impl FnOnce(String, f64) -> String,
    ) -> StaticError {
        match failure {
            NewtonFailure::Singular(err) => (self.singular)(err),
            NewtonFailure::Stalled {
                reason: why,
                residual,
                floor,
                worst,
            } => StaticError::NotConverged {
                reason: reason(why, floor),
                iterations,
                residual,
                worst,
            },
        }
    }

    /// An equilibrium from the iterate `d`: the smooth start, the solve with the case's
    /// contact law and, when that fails, continuation on lambda. Returns the solution, its
    /// relative residual and the lambdas of the stages that converged (the case's last).
    fn equilibrium(
        &self,
        mut d: Vec<f64>,
        iterations: &mut usize,
    ) -> Result<(Converged, Vec<f64>), StaticError> {
        let (problem, settings, final_law) = (self.problem, &self.settings, self.final_law);
        // A smooth start: the contact law with lambda / 10^4 (a transition over ~0.1 mm
        // instead of nanometres) finds the contact set in fewer iterations; its solution,
        // converged loosely, starts a stage at lambda / 100, whose solution starts the solve
        // with the case's lambda (see SMOOTH_STAGES). A stage that does not converge is
        // skipped (the next starts from the last converged one).
        let mut stages = Vec::new();
        let mut smooth_failure = None;
        if self.contact {
            for &(fraction, residual) in &SMOOTH_STAGES {
                let law = ContactLaw {
                    regularization: final_law.regularization * fraction,
                    ..final_law
                };
                let stage = NewtonSettings {
                    tolerance: 1e-4,
                    residual,
                    max_iterations: settings.max_iterations.min(SMOOTH_START_ITERATIONS),
                };
                match newton(problem, &law, self.stiffness, d.clone(), &stage, iterations) {
                    Ok(converged) => {
                        d = converged.displacements;
                        stages.push(law.regularization);
                    }
                    Err(failure) => smooth_failure = smooth_failure.or(Some(failure)),
                }
            }
        }
        // A smooth start whose straight shape is past buckling: Newton's continuation on
        // the contact law below cannot find a stable straight equilibrium there (the
        // horizontal well's slack-off: 600 iterations), the buckled search can.
        // Judged only once a solve has failed: a solve that converges pays nothing for it.
        let past_buckling = |d: &[f64]| self.contact && self.unstable.is_some_and(|f| f(d));
        if let Some(failure) = smooth_failure.filter(|_| stages.is_empty() && past_buckling(&d)) {
            // Not even the smooth law finds a straight shape: none to polish.
            return Err(self.failure(failure, *iterations, |reason, floor| {
                format!("{reason} (the smooth start), round-off floor {floor:.1e}; the straight string is past buckling")
            }));
        }
        stages.push(final_law.regularization);
        let first_failure = match newton(
            problem,
            &final_law,
            self.stiffness,
            d.clone(),
            settings,
            iterations,
        ) {
            Ok(converged) => return Ok((converged, stages)),
            // Without contact there is no contact law to smooth: the direct solve is all.
            Err(failure) if !self.contact => {
                return Err(self.failure(failure, *iterations, |reason, floor| {
                    format!("{reason}, contact disabled; round-off floor {floor:.1e}")
                }));
            }
            Err(failure) if past_buckling(&d) => {
                return Err(self.failure(failure, *iterations, |reason, floor| {
                    format!("{reason}, round-off floor {floor:.1e}; the straight string is past buckling")
                }));
            }
            Err(failure) => failure,
        };
        // Continuation on lambda: a smooth law first, then sharper ones.
        let stages: Vec<f64> = (0..=4)
            .rev()
            .map(|k| final_law.regularization / 10f64.powi(k))
            .collect();
        let mut last = None;
        for (s, &lambda) in stages.iter().enumerate() {
            let law = ContactLaw {
                regularization: lambda,
                ..final_law
            };
            match newton(
                problem,
                &law,
                self.stiffness,
                d.clone(),
                settings,
                iterations,
            ) {
                Ok(converged) => {
                    d = converged.displacements.clone();
                    last = Some(converged);
                }
                Err(e) => {
                    if s + 1 == stages.len() || *iterations >= 4 * settings.max_iterations {
                        return Err(self.failure(e, *iterations, |reason, floor| {
                            format!(
                                "{reason}, round-off floor {floor:.1e} (lambda continuation stage {}/{}, lambda {lambda:e}; the direct solve failed too: {})",
                                s + 1,
                                stages.len(),
                                first_failure.describe()
                            )
                        }));
                    }
                }
            }
        }
        match last {
            Some(converged) => Ok((converged, stages)),
            None => Err(StaticError::NotConverged {
                reason: "no continuation stage converged".into(),
                iterations: *iterations,
                residual: f64::NAN,
                worst: String::new(),
            }),
        }
    }
}

/// The grounding springs must carry nothing: otherwise the loads have no equilibrium.
fn check_grounds(
    grounds: &[(usize, f64)],
    d: &[f64],
    free_motions: &[Vec<f64>],
    dofs: &DofMap,
    mesh: &Mesh,
    load_norm: f64,
) -> Result<(), StaticError> {
    let Some(&(i, g)) = grounds
        .iter()
        .max_by(|a, b| (a.1 * d[a.0]).abs().total_cmp(&(b.1 * d[b.0]).abs()))
    else {
        return Ok(());
    };
    let force = (g * d[i]).abs();
    if force > 1e-6 * load_norm {
        let full = dofs.full_index[i];
        return Err(StaticError::Unheld {
            motion: format!(
                "{} free rigid-body motion(s), e.g. along dof {} of node {} at MD {:.2} m",
                free_motions.len(),
                crate::case::DOF_NAMES[full % 6],
                full / 6,
                mesh.nodes[full / 6].md
            ),
            force,
        });
    }
    Ok(())
}

/// MD of the node with the largest lateral displacement in `x` (free dofs).
pub fn peak_lateral_md(mesh: &Mesh, dofs: &DofMap, x: &[f64]) -> f64 {
    let lateral = |node: usize| {
        let get = |a: usize| dofs.free_index[6 * node + a].map(|i| x[i]).unwrap_or(0.0);
        get(0).hypot(get(1))
    };
    (0..mesh.nodes.len())
        .max_by(|&a, &b| lateral(a).total_cmp(&lateral(b)))
        .map(|n| mesh.nodes[n].md)
        .unwrap_or(f64::NAN)
}

/// Penetration of a node into the wall (m) above which the user is warned
/// ([`penetration_warning`]): the regularized law of MODEL.md §5 holds 10 kN at 1 mm with
/// the paper's `k_c`, so a few mm is a contact force of tens of kN on one node.
pub const PENETRATION_WARNING_M: f64 = 5e-3;

/// A warning when the deepest node in contact sinks more than [`PENETRATION_WARNING_M`]
/// into the wall: that is the law's compliance under the node's force (`G ≈ F / k_c`),
/// not a clearance, and since a node carries the contact of its elements' length, the
/// cure is shorter elements there or a stiffer `contact.stiffness`
/// (docs/model-notes.md, "Penetration of the contact law").
pub fn penetration_warning(
    case: &Case,
    mesh: &Mesh,
    st: &StaticSolution,
) -> Option<crate::case::Warning> {
    use crate::case::units::Quantity;
    let (node, c) = st
        .contacts
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.gap.total_cmp(&b.1.gap))?;
    if c.gap.is_nan() || c.gap <= PENETRATION_WARNING_M {
        return None;
    }
    let md = mesh.nodes.get(node)?.md;
    Some(
        crate::case::Warning::new("contact: the string sinks ")
            .value(Quantity::Diameter, c.gap, 4)
            .text(" into the wall at MD ")
            .value(Quantity::Depth, md, 1)
            .text(" under a contact force of ")
            .value(Quantity::Force, c.normal_force, 1)
            .text(" (contact.stiffness ")
            .value(Quantity::Stiffness, case.contact.stiffness, 0)
            .text("): the contact law's compliance, which grows with the force a node carries and so with the element length; shorter elements there or a stiffer contact.stiffness reduce it"),
    )
}

/// The loads of the operation's bit (WOB, TOB) alone, full vector: the case's loads less
/// those of the same case with no bit load.
fn bit_load_vector(
    case: &Case,
    mesh: &Mesh,
    coupling: Coupling,
    parts: &crate::model::parts::Parts,
) -> Vec<f64> {
    let mut unloaded = case.clone();
    unloaded.loads.wob = 0.0;
    unloaded.loads.tob = 0.0;
    unloaded.statics.off_bottom_torque = 0.0;
    let all = loads_with_parts(case, mesh, coupling, parts);
    let without = loads_with_parts(&unloaded, mesh, coupling, parts);
    all.iter().zip(&without).map(|(a, b)| a - b).collect()
}

/// The one-line error of a continuation that stopped short of the case's loads: lock-up
/// with the largest WOB that reaches the bit (on bottom), or the share of the friction
/// the string holds (off bottom), with the hook load and the MD of the largest
/// compression at the last equilibrium.
#[allow(clippy::too_many_arguments)]
fn lock_up(
    case: &Case,
    mesh: &Mesh,
    dofs: &DofMap,
    static_stiffness: &StaticStiffness,
    problem: &Problem,
    tension: bool,
    direct: &StaticError,
    stopped: &continuation::Stopped,
) -> StaticError {
    let full = dofs.expand(&stopped.displacements);
    let (axial, _) = element_forces(mesh, Coupling::AxisFollowingTorsion, &full);
    let law = ContactLaw {
        stiffness: case.contact.stiffness,
        regularization: case.contact.regularization,
    };
    let state = problem.contacts(&law, &full);
    let (hook_load, _) = top_reaction(
        static_stiffness,
        &full,
        tension.then_some(axial[0]),
        &problem.loads,
        &state.nodes[0],
    );
    let (peak, compression) = axial
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(e, &f)| (e, f))
        .unwrap_or((0, 0.0));
    let md = mesh
        .elements
        .get(peak)
        .map(|el| 0.5 * (el.md_top + el.md_bottom))
        .unwrap_or(0.0);
    let wob = case.statics.bit_loads(&case.loads).0;
    let (friction, bit_load) = (stopped.friction, stopped.bit_load);
    let axial_friction = problem.axial_friction.iter().any(|&mu| mu != 0.0);
    let at_last = format!(
        "at a hook load of {:.1} kN, the compression largest ({:.1} kN) at MD {:.1} m",
        hook_load / 1e3,
        -compression.min(0.0) / 1e3,
        md
    );
    let message = match (axial_friction, friction < 1.0) {
        // The friction alone, before any bit load, has no equilibrium found.
        (_, true) => format!(
            "static equilibrium of {}: none found with more than {:.1} % of the friction factors (no bit load yet): lock-up, or the solver stalled in the buckled pipe (compare the soft string of td.csv); there {at_last} (the next load step: {})",
            case.statics.operation.name(),
            100.0 * friction,
            stopped.reason
        ),
        // Axial drag in the string at the full friction: past the last equilibrium the
        // friction may take what the surface pushes (lock-up), or Newton stalled on the
        // buckled string: the line says which is known.
        (true, false) => format!(
            "loads.wob: the load continuation found no static equilibrium beyond a WOB of {:.1} kN ({:.1} % of the {:.1} kN asked) with the friction given: lock-up, or the solver stalled in the buckled pipe (compare the soft string of td.csv); at that WOB {at_last} (the next load step: {})",
            bit_load * wob / 1e3,
            100.0 * bit_load,
            wob / 1e3,
            stopped.reason
        ),
        // No axial drag: nothing physical stops the load; the solver did.
        (false, false) => format!(
            "{direct}; continuation in the load from the hanging string then stopped at {:.1} % of the bit loads (WOB {:.1} kN) with the full friction, {at_last}: {}",
            100.0 * bit_load,
            bit_load * wob / 1e3,
            stopped.reason
        ),
    };
    StaticError::LockUp {
        message,
        lock_up: (axial_friction && friction >= 1.0).then_some(LockUp {
            max_wob: bit_load * wob,
            surface_load: hook_load,
            md,
        }),
    }
}
