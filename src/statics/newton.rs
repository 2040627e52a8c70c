//! Damped Newton–Raphson on the static problem: a lateral step bound and a non-monotone
//! backtracking line search on the residual norm.

use super::problem::{ContactState, Problem};
use crate::fe::contact::ContactLaw;
use crate::linalg::band::BandMatrix;
use crate::model::dofs::DofMap;

/// Stopping rules of one Newton solve.
#[derive(Clone, Copy)]
pub(super) struct NewtonSettings {
    /// Relative step `|delta d| / |d|` under which (with a small residual) it has converged.
    pub(super) tolerance: f64,
    /// Relative residual `|R| / |F_s|` under which (with a small step) it has converged.
    pub(super) residual: f64,
    pub(super) max_iterations: usize,
}

/// Why a Newton solve stopped without converging.
pub(super) enum NewtonFailure {
    Singular(crate::linalg::band::FactorError),
    Stalled {
        reason: String,
        residual: f64,
        /// The round-off floor of the residual at the last iterate, relative.
        floor: f64,
        worst: String,
    },
}

impl NewtonFailure {
    pub(super) fn describe(&self) -> String {
        match self {
            NewtonFailure::Singular(e) => e.to_string(),
            NewtonFailure::Stalled {
                reason,
                residual,
                floor,
                ..
            } => {
                format!("{reason}, relative residual {residual:.3e} (round-off floor {floor:.1e})")
            }
        }
    }
}

/// Writes (or adds) a matrix that depends on a displacement vector.
pub(super) type MatrixOf<'a> = &'a dyn Fn(&[f64], &mut BandMatrix);

/// The stiffness of the static problem as a function of the iterate.
pub(super) struct Stiffness<'a> {
    /// `K(F0(d))` of a free-dof iterate into the matrix.
    pub(super) at: MatrixOf<'a>,
    /// Where `K` depends on `d` (tension stiffening): adds the rest of the tangent of
    /// `K(F0(d)) d` for a full displacement vector. `None`: `K` is constant.
    pub(super) tangent: Option<MatrixOf<'a>>,
}

/// A converged Newton solve.
pub(super) struct Converged {
    pub(super) displacements: Vec<f64>,
    /// `|R| / |F_s|`.
    pub(super) residual: f64,
    /// The round-off floor of the residual, relative ([`Problem::residual_floor`]).
    pub(super) floor: f64,
}

/// Residuals the non-monotone line search compares a trial step with.
const NON_MONOTONE_MEMORY: usize = 8;

/// Largest lateral step of a node in one iteration, as a fraction of its clearance.
const STEP_BOUND: f64 = 0.5;

/// A residual at its round-off floor that the last iteration reduced by less than this
/// factor has stalled there (converging, Newton divides it by far more).
const STALL_RATIO: f64 = 0.5;

/// Relative residual below which the Jacobian includes the tangent of the tension
/// stiffening ([`Stiffness::tangent`]; quadratic convergence near the solution). Farther
/// out `F0` is frozen at the iterate (a fixed point on the tension), which is the more
/// robust: from the well axis the first step of a string with no wall can sag by
/// kilometres, where the exact tangent of `F0(d) K_GF d` diverges (seed 37 of the
/// robustness suite: 200 iterations without converging, against 5 with the switch).
const EXACT_TANGENT_RESIDUAL: f64 = 1e-2;

/// Relative residual below which (with a small step) the equilibrium is accepted.
pub(super) const RESIDUAL_TOLERANCE: f64 = 1e-7;

/// Damped Newton–Raphson with a lateral step bound and a backtracking line search.
///
/// Converged when the relative step is below `settings.tolerance` and the relative
/// residual below `settings.residual`, or when the residual is at its round-off floor
/// ([`Problem::residual_floor`]): no iterate can then do better, and the step is noise.
pub(super) fn newton(
    problem: &Problem,
    law: &ContactLaw,
    stiffness: &Stiffness,
    mut d: Vec<f64>,
    settings: &NewtonSettings,
    iterations: &mut usize,
) -> Result<Converged, NewtonFailure> {
    let dofs = problem.dofs;
    let mesh = problem.mesh;
    let lateral = lateral_bounds(problem);
    let mut last_step = f64::INFINITY;
    let mut relative = f64::INFINITY;
    let mut floor = 0.0;
    let mut previous_r_norm = f64::INFINITY;
    let mut history: Vec<f64> = Vec::new();
    // Work storage reused by every iteration and line-search trial (the matrices are
    // megabytes on a long string: allocating them per iteration costs page faults).
    let (n, b) = (dofs.free_count(), dofs.half_bandwidth);
    // `k` is always `K(F0(d))` of the current `d`; `k_trial` that of a line-search trial.
    let mut k = BandMatrix::zeros(n, b);
    (stiffness.at)(&d, &mut k);
    let mut jacobian = BandMatrix::zeros(n, b);
    let mut contact_terms = Vec::new();
    let mut lu_storage = None;
    let mut full = vec![0.0; mesh.dof_count()];
    let mut state = ContactState { nodes: Vec::new() };
    let mut trial_state = ContactState { nodes: Vec::new() };
    let mut r = vec![0.0; n];
    let mut trial_r_vec = vec![0.0; n];
    let mut trial = vec![0.0; n];
    for _ in 0..settings.max_iterations {
        expand_into(dofs, &d, &mut full);
        problem.contacts_into(law, &full, &mut state);
        problem.residual_into(&k, &d, &state, &mut r);
        let r_norm = Problem::norm(&r);
        relative = r_norm / problem.load_norm;
        let floor_norm = problem.residual_floor(&k, &d, &state);
        floor = floor_norm / problem.load_norm;
        // At the floor, and the last iteration no longer reduced the residual: the step
        // is noise, and no iterate can do better.
        let at_floor = r_norm <= floor_norm && r_norm >= STALL_RATIO * previous_r_norm;
        if (last_step < settings.tolerance && relative < settings.residual) || at_floor {
            return Ok(Converged {
                displacements: d,
                residual: relative,
                floor,
            });
        }
        *iterations += 1;
        problem.jacobian_contact_terms(&state, &mut contact_terms);
        previous_r_norm = r_norm;
        let matrix = match stiffness.tangent {
            Some(tangent) if relative < EXACT_TANGENT_RESIDUAL => {
                jacobian.copy_from(&k);
                tangent(&full, &mut jacobian);
                &jacobian
            }
            _ => &k,
        };
        let lu = matrix
            .lu_plus(&contact_terms, lu_storage.take())
            .map_err(NewtonFailure::Singular)?;
        let mut step: Vec<f64> = r.iter().map(|x| -x).collect();
        lu.solve_in_place(&mut step);
        lu_storage = Some(lu);
        let alpha = bounded_fraction(&lateral, &step);
        // Non-monotone backtracking line search on |R| (Grippo et al.): a step is
        // accepted against the largest of the last few residuals, so that nodes entering
        // or leaving contact do not force tiny steps one at a time. Each trial's residual
        // is that of the trial, with its own `K(F0)`.
        history.push(r_norm);
        if history.len() > NON_MONOTONE_MEMORY {
            history.remove(0);
        }
        let reference = history.iter().cloned().fold(0.0, f64::max);
        let mut accepted = false;
        let mut trial_alpha = alpha;
        for _ in 0..12 {
            for ((t, a), b) in trial.iter_mut().zip(&d).zip(&step) {
                *t = a + trial_alpha * b;
            }
            expand_into(dofs, &trial, &mut full);
            problem.contacts_into(law, &full, &mut trial_state);
            problem.residual_into(&k, &trial, &trial_state, &mut trial_r_vec);
            let trial_r = Problem::norm(&trial_r_vec);
            if trial_r <= (1.0 - 1e-4 * trial_alpha) * reference
                || trial_r < 1e-3 * RESIDUAL_TOLERANCE * problem.load_norm
            {
                accepted = true;
                break;
            }
            trial_alpha *= 0.5;
        }
        let d_norm = Problem::norm(&d).max(1e-30);
        if std::env::var("DS_DEBUG").is_ok() {
            eprintln!(
                "it {} r {:.3e} floor {:.3e} step {:.3e} alpha0 {:.3e} alpha {:.3e} accepted {} contacts {}",
                *iterations,
                relative,
                floor,
                last_step,
                alpha,
                trial_alpha,
                accepted,
                state.nodes.iter().filter(|c| c.gap > 0.0).count()
            );
        }
        last_step = trial_alpha * Problem::norm(&step) / d_norm;
        if accepted {
            std::mem::swap(&mut d, &mut trial);
            if stiffness.tangent.is_some() {
                (stiffness.at)(&d, &mut k);
            }
        } else {
            // No decrease: take the smallest step to get out of the kink.
            for (a, b) in d.iter_mut().zip(&step) {
                *a += trial_alpha * b;
            }
            if stiffness.tangent.is_some() {
                (stiffness.at)(&d, &mut k);
            }
        }
    }
    let state = problem.contacts(law, &dofs.expand(&d));
    let r = problem.residual(&k, &d, &state);
    Err(NewtonFailure::Stalled {
        reason: format!(
            "no convergence within {} Newton iterations ([static] max_iterations) of this solve",
            settings.max_iterations
        ),
        residual: relative,
        floor,
        worst: problem.worst_nodes(&r),
    })
}

/// The lateral dofs `(u, v)` of every contact candidate, with the step a node may take in
/// one iteration ([`STEP_BOUND`] of its clearance).
pub(super) fn lateral_bounds(problem: &Problem) -> Vec<(usize, usize, f64)> {
    let (mesh, dofs) = (problem.mesh, problem.dofs);
    (0..mesh.nodes.len())
        .filter(|&k| problem.candidates[k])
        .filter_map(|k| {
            let (iu, iv) = (dofs.free_index[6 * k]?, dofs.free_index[6 * k + 1]?);
            Some((iu, iv, STEP_BOUND * mesh.nodes[k].clearance.max(2e-3)))
        })
        .collect()
}

/// The fraction of `step` that keeps every node's lateral step within its bound.
pub(super) fn bounded_fraction(lateral: &[(usize, usize, f64)], step: &[f64]) -> f64 {
    let mut alpha: f64 = 1.0;
    for &(iu, iv, bound) in lateral {
        let s = (step[iu].powi(2) + step[iv].powi(2)).sqrt();
        if s > bound {
            alpha = alpha.min(bound / s);
        }
    }
    alpha
}

/// `full` (zeros on the constrained dofs, which are never written) from free-dof values.
fn expand_into(dofs: &DofMap, free: &[f64], full: &mut [f64]) {
    for (&f, &x) in dofs.full_index.iter().zip(free) {
        full[f] = x;
    }
}
