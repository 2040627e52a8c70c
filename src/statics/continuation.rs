//! Continuation in the load (issue 25, MODEL.md §13): where the direct solve finds no
//! equilibrium, the operation's loads are reached in steps from the string hanging with
//! no bit load and no friction.
//!
//! The path has two legs on one parameter `t` from 0 to 2: on the first (`t` ≤ 1) the
//! friction coefficients grow to the case's (`t μ`) with no bit load; on the second the
//! bit loads (WOB, TOB) grow to the case's (`(t − 1) WOB`) with the full friction, so
//! that the largest WOB reached is one the case's friction lets through. `t = 0` is the
//! hanging string, a linear problem but for the contacts, which the direct solve always
//! finds. Each step starts Newton from the last equilibrium; a step that converges in few
//! iterations makes the next one longer, a failed one is halved. Where the tangent of an
//! equilibrium turns indefinite (the string buckles), the buckled search (`buckled`) takes
//! the string from that equilibrium to the stable one in contact, and the steps go on from
//! there. When the step falls below [`MIN_STEP`] no equilibrium was found beyond the last
//! one: lock-up (the friction takes what the surface pushes) or a stall of Newton in the
//! buckled string, which the run cannot tell apart; it says so, with the largest load
//! reached.

use super::buckled;
use super::newton::{newton, Converged, NewtonSettings};
use super::problem::Problem;
use super::tangent::StaticTangent;
use super::Solver;
use crate::fe::contact::ContactLaw;
use crate::linalg::eigen;

/// First step of the load parameter, its largest, and the smallest before the
/// continuation stops (lock-up).
const FIRST_STEP: f64 = 0.125;
const MAX_STEP: f64 = 0.25;
const MIN_STEP: f64 = 1.0 / 1024.0;

/// Newton iterations a step may take; a step that takes at most [`EASY`] grows the next.
const STEP_ITERATIONS: usize = 60;
const EASY: usize = 8;

/// What the continuation needs besides the solver of the case.
pub(super) struct Continuation<'a> {
    /// The problem of the case (`t = 1`).
    pub(super) problem: &'a Problem<'a>,
    /// The bit loads of the case's operation alone (full vector).
    pub(super) bit_loads: Vec<f64>,
    pub(super) search: buckled::Search<'a>,
}

/// The end of a continuation that reached the case's loads.
pub(super) struct Reached {
    pub(super) converged: Converged,
    /// The string buckled on the way (the last equilibrium before is `straight`).
    pub(super) buckled: bool,
    /// The last equilibrium with a positive definite tangent (free dofs).
    pub(super) straight: Vec<f64>,
    /// Nodes whose circumferential friction acts by its torque alone (`buckled`).
    pub(super) push_left_out: usize,
}

/// The continuation stopped short of the case's loads.
pub(super) struct Stopped {
    /// The share of the case's friction coefficients reached (1 on the second leg).
    pub(super) friction: f64,
    /// The share of the case's bit loads reached with that friction.
    pub(super) bit_load: f64,
    /// That equilibrium (free dofs).
    pub(super) displacements: Vec<f64>,
    /// Why the next step failed.
    pub(super) reason: String,
}

impl Continuation<'_> {
    /// The shares of friction and bit loads at load parameter `t` (module doc).
    fn shares(t: f64) -> (f64, f64) {
        (t.min(1.0), (t - 1.0).clamp(0.0, 1.0))
    }

    /// The problem at load parameter `t` with the lateral push `push` of each node.
    fn at(&self, t: f64, push: &[f64]) -> Problem<'_> {
        let p = self.problem;
        let (mu, bit) = Self::shares(t);
        let loads: Vec<f64> = p
            .loads
            .iter()
            .zip(&self.bit_loads)
            .map(|(l, b)| l - (1.0 - bit) * b)
            .collect();
        let load_norm = Problem::norm(&p.dofs.restrict(&loads)).max(1e-30);
        Problem {
            mesh: p.mesh,
            dofs: p.dofs,
            candidates: p.candidates.clone(),
            friction: p.friction.iter().map(|f| mu * f).collect(),
            push: push.to_vec(),
            axial_friction: p.axial_friction.iter().map(|f| mu * f).collect(),
            loads,
            load_norm,
        }
    }

    /// Whether the symmetric tangent at `d` (free dofs) of `problem` is indefinite, and
    /// its lowest mode then.
    fn unstable(&self, problem: &Problem, law: &ContactLaw, d: &[f64]) -> Option<Vec<f64>> {
        let full = problem.dofs.expand(d);
        let state = problem.contacts(law, &full);
        let axial = self
            .search
            .static_stiffness
            .axial_forces(problem.mesh, &full);
        let t = StaticTangent::new(
            problem,
            self.search.elastic,
            self.search.geometric.clone(),
            &state.nodes,
        );
        let k_t = t.at(&axial);
        match eigen::inertia_near(&k_t) {
            Some(c) if c > 0 => eigen::lowest_eigenpair(&k_t, 0.0).map(|(_, phi)| phi),
            _ => None,
        }
    }

    /// From the start `d0` (free dofs) to the case's loads.
    pub(super) fn run(
        &self,
        solver: &Solver,
        d0: Vec<f64>,
        iterations: &mut usize,
    ) -> Result<Reached, Stopped> {
        let law = solver.final_law;
        let mut push = self.problem.push.clone();
        let hanging = self.at(0.0, &push);
        let stopped = |t: f64, d: &[f64], reason: String| {
            let (friction, bit_load) = Self::shares(t);
            Stopped {
                friction,
                bit_load,
                displacements: d.to_vec(),
                reason,
            }
        };
        // No bit load: the first leg is the whole path.
        let end = match self.bit_loads.iter().any(|&b| b != 0.0) {
            true => 2.0,
            false => 1.0,
        };
        let first = Solver {
            problem: &hanging,
            unstable: None,
            ..*solver
        };
        let (mut converged, _) = first
            .equilibrium(d0.clone(), iterations)
            .map_err(|e| stopped(0.0, &d0, format!("the hanging string: {e}")))?;
        let mut straight = converged.displacements.clone();
        let (mut t, mut step) = (0.0, FIRST_STEP);
        let mut buckled = false;
        let mut critical_fraction = None;
        let mut push_left_out = 0;
        let settings = NewtonSettings {
            max_iterations: solver.settings.max_iterations.min(STEP_ITERATIONS),
            ..solver.settings
        };
        while t < end {
            let next = (t + step).min(end);
            let problem = self.at(next, &push);
            let before = *iterations;
            let attempt = newton(
                &problem,
                &law,
                solver.stiffness,
                converged.displacements.clone(),
                &settings,
                iterations,
            );
            let mut result = attempt.map_err(|e| e.describe());
            if let Ok(c) = &result {
                if let Some(mode) = self.unstable(&problem, &law, &c.displacements) {
                    critical_fraction.get_or_insert(t);
                    // Past buckling at this load: the stable equilibrium in contact.
                    let stage_solver = Solver {
                        problem: &problem,
                        ..*solver
                    };
                    let search = buckled::Search {
                        problem: &problem,
                        ..self.search
                    };
                    // A search that fails just past the critical load (where the
                    // instability is weaker than the contact law's regularization can
                    // tell) leaves the unstable equilibrium, and the next step tries again.
                    if let Ok((c2, left_out, p)) =
                        search.equilibrium(&stage_solver, &c.displacements, &mode, iterations)
                    {
                        push_left_out = left_out;
                        push = p;
                        buckled = true;
                        result = Ok(c2);
                    }
                }
            }
            match result {
                Ok(c) => {
                    if critical_fraction.is_none() {
                        straight = c.displacements.clone();
                    }
                    if buckled {
                        // The helix grows with the load: the push is left out at every
                        // node it has taken away from the straight equilibrium.
                        let moved = self.search.departure(&straight, &c.displacements);
                        (push, push_left_out) = buckled::held_push(&moved, self.problem);
                    }
                    converged = c;
                    t = next;
                    if *iterations - before <= EASY {
                        step = (2.0 * step).min(MAX_STEP);
                    }
                }
                Err(reason) => {
                    step *= 0.5;
                    if step < MIN_STEP {
                        return Err(stopped(t, &converged.displacements, reason));
                    }
                }
            }
        }
        Ok(Reached {
            converged,
            buckled,
            straight,
            push_left_out,
        })
    }
}
