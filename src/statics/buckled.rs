//! The buckled equilibrium (MODEL.md §12, "stability of a static solution"): from an
//! unstable straight equilibrium, the way down to the stable one in contact with the wall.
//!
//! Newton cannot leave an unstable equilibrium: off the wall the static problem is linear,
//! so from any perturbation of the straight solution its first step lands back on it.
//! Here each step is instead a shifted Newton step `(J + sigma I) delta = -R` with
//! `sigma = 2 |mu|`, `mu` the lowest eigenvalue of the symmetric tangent at the iterate
//! when it is negative: the implicit Euler step of the gradient flow `dd/dt = -R(d)` with
//! the time step `1 / sigma`. A component along an unstable direction grows by
//! `sigma / (sigma - |mu|) = 2` a step, one along a stable direction of stiffness `k`
//! shrinks by `sigma / (sigma + k)`: the string moves out along its buckling mode until
//! the wall holds it, and settles there. When the tangent is no longer indefinite,
//! `sigma = 0` and the steps are Newton's.
//!
//! In a vertical hole the helix may turn about the hole's axis at no cost: its tangent has
//! a zero eigenvalue, which the test for "no longer indefinite" allows for (a negative
//! eigenvalue smaller than `NEUTRAL` of the tangent's largest entry counts as zero).

use super::newton::{bounded_fraction, lateral_bounds, newton, Converged, Stiffness};
use super::problem::{ContactState, Problem};
use super::stiffness::StaticStiffness;
use super::tangent::StaticTangent;
use crate::fe::contact::ContactLaw;
use crate::linalg::band::{BandMatrix, ScaledSum};
use crate::linalg::eigen;

/// First step of the continuation on the friction coefficients (a fraction of the
/// case's), and the smallest before it gives up.
const FRICTION_STEP: f64 = 0.25;
const MIN_FRICTION_STEP: f64 = 1.0 / 64.0;

/// Newton iterations a stage of the continuation on friction may take (a stage that
/// converges takes a few tens).
const FRICTION_STAGE_ITERATIONS: usize = 60;

/// A node that the buckled equilibrium moved farther than this fraction of its clearance
/// from the straight one has buckled away from it (the push of its rotating friction is
/// left out).
pub(super) const BUCKLED_DEPARTURE: f64 = 0.5;

/// The lateral push of the circumferential friction kept at each node of `problem`: its
/// own where the node moved (`moved`, [`Search::departure`]) less than
/// [`BUCKLED_DEPARTURE`] from the straight equilibrium, none where it buckled away; and
/// how many nodes with circumferential friction lost it.
pub(super) fn held_push(moved: &[f64], problem: &Problem) -> (Vec<f64>, usize) {
    let push: Vec<f64> = moved
        .iter()
        .zip(&problem.push)
        .map(|(&m, &p)| if m > BUCKLED_DEPARTURE { 0.0 } else { p })
        .collect();
    let left_out = push
        .iter()
        .zip(&problem.push)
        .zip(&problem.friction)
        .filter(|((a, b), &mu)| a < b && mu != 0.0)
        .count();
    (push, left_out)
}

/// Steps the search may take.
const MAX_STEPS: usize = 400;

/// Size of the first perturbation along the buckling mode, as a fraction of the clearance
/// of the node it moves most.
const KICK: f64 = 0.1;

/// A negative eigenvalue of the tangent above `-NEUTRAL` times its largest entry is the
/// neutral turn of a helix about the axis of a vertical hole, not an instability.
const NEUTRAL: f64 = 1e-13;

/// The contact laws of the descent, as fractions of the case's regularization: the
/// smooth start's first, the case's last.
const DESCENT_LAWS: [f64; 5] = [SMOOTH, 1e-3, 1e-2, 1e-1, 1.0];

/// Relative residual at which the search hands over to Newton (with its line search, its
/// smooth start and its continuation on the contact law) to converge to the case's
/// tolerance.
const HAND_OVER: f64 = 1e-3;

/// The same with the case's contact law.
const FINAL_HAND_OVER: f64 = 1e-6;

/// Factor by which the shift may fall from one step to the next.
const SHIFT_DECAY: f64 = 0.7;

/// Relative residual of an iterate at rest on an equilibrium (the flow has stopped on an
/// unstable one, on its stable manifold by symmetry).
const AT_REST: f64 = 1e-7;

/// The search runs with the contact law of the smooth start (a transition over ~0.1 mm):
/// with the case's law, full steps chatter as nodes touch and leave the wall.
const SMOOTH: f64 = 1e-4;

/// What the search needs of the static problem.
#[derive(Clone, Copy)]
pub(super) struct Search<'a> {
    pub(super) problem: &'a Problem<'a>,
    pub(super) law: ContactLaw,
    pub(super) stiffness: &'a Stiffness<'a>,
    /// `K_a` with supports and grounds.
    pub(super) elastic: &'a BandMatrix,
    pub(super) geometric: &'a ScaledSum,
    pub(super) static_stiffness: &'a StaticStiffness,
}

/// Why the search did not reach a stable equilibrium in contact.
#[derive(Debug)]
pub(super) struct NotFound {
    pub(super) reason: String,
}

impl Search<'_> {
    /// The stable equilibrium past buckling and the fraction of the friction coefficients
    /// it holds with, from the unstable `straight` one and its lowest mode: the descent of [`Search::descend`] and Newton's solve (with its smooth
    /// start and continuation, `solver`) without friction, then continuation on the
    /// friction coefficients up to the case's. Friction is left out of the descent: its
    /// circumferential forces all turn a helix the same way about the hole, along the
    /// direction in which a vertical hole holds it least, and from a shape far from
    /// equilibrium Newton stalls on them (the buckling issue's vertical string: relative
    /// residual 4e-2 after 800 iterations, against convergence without them).
    pub(super) fn equilibrium(
        &self,
        solver: &super::Solver,
        straight: &[f64],
        mode: &[f64],
        iterations: &mut usize,
    ) -> Result<(Converged, usize, Vec<f64>), NotFound> {
        let problem = self.problem;
        // The friction of a stage: the circumferential friction (torque and lateral push)
        // scaled by `fraction` and `push` at each node, the axial drag by `axial`.
        let with_friction = |fraction: f64, axial: f64, push: &[f64]| Problem {
            mesh: problem.mesh,
            dofs: problem.dofs,
            candidates: problem.candidates.clone(),
            friction: problem.friction.iter().map(|mu| fraction * mu).collect(),
            push: push.to_vec(),
            axial_friction: problem.axial_friction.iter().map(|mu| axial * mu).collect(),
            loads: problem.loads.clone(),
            load_norm: problem.load_norm,
        };
        let no_push = vec![0.0; problem.push.len()];
        // The descent keeps the axial drag: in tripping and sliding it is what puts the
        // string in compression, and without it the string may not be buckled at all.
        let frictionless = with_friction(0.0, 1.0, &no_push);
        let search = Search {
            problem: &frictionless,
            ..*self
        };
        // The descent with the smoothest law under which the straight equilibrium is
        // still unstable (the atan tail of a smooth law is a lateral spring at every node,
        // 5 kN/m with lambda / 10^4 at 28 mm from the wall, enough to hold a string just
        // past its critical WOB), then with sharper ones up to the case's (as Newton's
        // continuation on lambda), each from the last.
        let law = |fraction: f64| ContactLaw {
            regularization: solver.final_law.regularization * fraction,
            ..solver.final_law
        };
        // (Judged off the axis: at a node on the axis the contact law has no tail.)
        let mut kicked = straight.to_vec();
        search.kick(&mut kicked, mode)?;
        let first = DESCENT_LAWS
            .iter()
            .position(|&fraction| {
                Search {
                    law: law(fraction),
                    ..search
                }
                .unstable_at(&kicked)
            })
            .ok_or_else(|| NotFound {
                reason: "a step off the axis already holds: the atan tail of the regularized contact law is a lateral spring that outweighs the instability, so the string is within the law's regularization of its critical WOB".into(),
            })?;
        let mut d = Search {
            law: law(DESCENT_LAWS[first]),
            ..search
        }
        .descend(&kicked, None, HAND_OVER, iterations)?;
        for &fraction in &DESCENT_LAWS[first + 1..] {
            let stage = Search {
                law: law(fraction),
                ..search
            };
            // The last, with the case's law, far enough for Newton only to polish.
            let hand_over = if fraction == 1.0 {
                FINAL_HAND_OVER
            } else {
                HAND_OVER
            };
            d = stage.descend(&d, None, hand_over, iterations)?;
        }
        let converged = newton(
            &frictionless,
            &solver.final_law,
            solver.stiffness,
            d,
            &solver.settings,
            iterations,
        )
        .map_err(|e| NotFound {
            reason: format!(
                "Newton from the buckled shape, without the rotating friction: {}",
                e.describe()
            ),
        })?;
        if problem.friction.iter().all(|&mu| mu == 0.0) {
            return Ok((converged, 0, problem.push.clone()));
        }
        // The lateral push of the circumferential friction acts where the string stays
        // where the straight equilibrium had it (held there by its weight or the bend, as
        // anywhere else) and is left out where it buckled away from it: a helix turning
        // about a vertical hole has nothing that holds that push, and the turn it gives
        // all contact points alike has no static equilibrium (MODEL.md §13). The torque
        // and the axial drag of every contact act in full (docs/buckling.md).
        let (push, held) = held_push(&self.departure(straight, &converged.displacements), problem);
        // Continuation on the friction coefficients (torque and drag first, then the
        // push), the step halved on a failure; the case's friction must be reached.
        let stage_settings = super::NewtonSettings {
            max_iterations: solver
                .settings
                .max_iterations
                .min(FRICTION_STAGE_ITERATIONS),
            ..solver.settings
        };
        let converged = continuation(
            solver,
            &stage_settings,
            |fraction| with_friction(fraction, 1.0, &no_push),
            converged,
            "rotating friction's torque",
            iterations,
        )?;
        let converged = continuation(
            solver,
            &stage_settings,
            |fraction| {
                let scaled: Vec<f64> = push.iter().map(|p| fraction * p).collect();
                with_friction(1.0, 1.0, &scaled)
            },
            converged,
            "lateral push of the rotating friction where the string did not buckle",
            iterations,
        )?;
        Ok((converged, held, push))
    }

    /// Each node's lateral distance between `a` and `b` (free dofs), as a fraction of its
    /// clearance (0 for a node that cannot touch).
    pub(super) fn departure(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let (mesh, dofs) = (self.problem.mesh, self.problem.dofs);
        (0..mesh.nodes.len())
            .map(|k| {
                let (Some(iu), Some(iv)) = (dofs.free_index[6 * k], dofs.free_index[6 * k + 1])
                else {
                    return 0.0;
                };
                if !self.problem.candidates[k] {
                    return 0.0;
                }
                (b[iu] - a[iu]).hypot(b[iv] - a[iv]) / mesh.nodes[k].clearance.max(1e-6)
            })
            .collect()
    }

    /// From the unstable equilibrium `straight` and its lowest mode `mode` (free dofs), an
    /// iterate near a stable equilibrium (relative residual below [`HAND_OVER`], tangent
    /// not indefinite), for Newton to finish.
    pub(super) fn descend(
        &self,
        start: &[f64],
        mode: Option<&[f64]>,
        hand_over: f64,
        iterations: &mut usize,
    ) -> Result<Vec<f64>, NotFound> {
        let problem = self.problem;
        let dofs = problem.dofs;
        let n = dofs.free_count();
        let mut d = start.to_vec();
        if let Some(mode) = mode {
            self.kick(&mut d, mode)?;
        }
        let mut k = BandMatrix::zeros(n, dofs.half_bandwidth);
        let mut state = ContactState { nodes: Vec::new() };
        let mut r = vec![0.0; n];
        let mut terms = Vec::new();
        let mut lu_storage = None;
        let mut last_sigma: f64 = 0.0;
        let lateral = lateral_bounds(problem);
        for step_count in 0..MAX_STEPS {
            let full = dofs.expand(&d);
            problem.contacts_into(&self.law, &full, &mut state);
            (self.stiffness.at)(&d, &mut k);
            problem.residual_into(&k, &d, &state, &mut r);
            let relative = Problem::norm(&r) / problem.load_norm;
            let k_t = self.tangent(&full, &state);
            let neutral = NEUTRAL * k_t.max_abs();
            let lowest = match eigen::inertia(&k_t) {
                Some(0) => None,
                _ => eigen::lowest_eigenpair(&k_t, 0.0).filter(|(mu, _)| *mu < -neutral),
            };
            if std::env::var("DS_DEBUG").is_ok() {
                eprintln!(
                    "buckled search {step_count}: r {relative:.3e} lowest {:?} contacts {}",
                    lowest.as_ref().map(|l| l.0),
                    state.nodes.iter().filter(|c| c.gap > 0.0).count()
                );
            }
            let sigma = match &lowest {
                None if relative < hand_over => return Ok(d),
                // Stable but not converged: the shift decays towards Newton's steps (a
                // sudden zero shift lets near-neutral directions, such as the turn of a
                // helix about a vertical hole, take huge steps that chatter).
                None => SHIFT_DECAY * last_sigma,
                // At rest on an unstable equilibrium again (a planar buckled shape in a
                // vertical hole, say, that the helix is below): push along its mode.
                Some((_, phi)) if relative < AT_REST => {
                    self.kick(&mut d, phi)?;
                    continue;
                }
                Some((mu, _)) => (-2.0 * mu).max(SHIFT_DECAY * last_sigma),
            };
            last_sigma = sigma;
            *iterations += 1;
            problem.jacobian_contact_terms(&state, &mut terms);
            if sigma > 0.0 {
                terms.extend((0..n).map(|i| (i, i, sigma)));
            }
            let lu = k.lu_plus(&terms, lu_storage.take()).map_err(|e| NotFound {
                reason: format!("the shifted tangent is singular ({e})"),
            })?;
            let mut step: Vec<f64> = r.iter().map(|x| -x).collect();
            lu.solve_in_place(&mut step);
            lu_storage = Some(lu);
            let alpha = bounded_fraction(&lateral, &step);
            for (x, s) in d.iter_mut().zip(&step) {
                *x += alpha * s;
            }
            if !d.iter().all(|x| x.is_finite()) {
                return Err(NotFound {
                    reason: "the search diverged (non-finite displacement)".into(),
                });
            }
        }
        Err(NotFound {
            reason: format!("no stable equilibrium within {MAX_STEPS} steps of the search"),
        })
    }

    /// Whether the symmetric tangent at `d` (free dofs) has a negative eigenvalue under
    /// this search's contact law.
    fn unstable_at(&self, d: &[f64]) -> bool {
        let problem = self.problem;
        let full = problem.dofs.expand(d);
        let state = problem.contacts(&self.law, &full);
        eigen::inertia(&self.tangent(&full, &state)).is_some_and(|c| c > 0)
    }

    /// The symmetric tangent `K_a + K_GF(F0) + K_b` at the full displacements `full`, whose
    /// contacts are `state`.
    fn tangent(&self, full: &[f64], state: &ContactState) -> BandMatrix {
        let axial = self.static_stiffness.axial_forces(self.problem.mesh, full);
        StaticTangent::new(
            self.problem,
            self.elastic,
            self.geometric.clone(),
            &state.nodes,
        )
        .at(&axial)
    }

    /// Adds `mode`, scaled so that the node it moves most moves by [`KICK`] of its
    /// clearance.
    fn kick(&self, d: &mut [f64], mode: &[f64]) -> Result<(), NotFound> {
        let (mesh, dofs) = (self.problem.mesh, self.problem.dofs);
        let mut largest: f64 = 0.0;
        for (node, nd) in mesh.nodes.iter().enumerate() {
            if !self.problem.candidates[node] {
                continue;
            }
            if let (Some(iu), Some(iv)) = (dofs.free_index[6 * node], dofs.free_index[6 * node + 1])
            {
                let lateral = mode[iu].hypot(mode[iv]);
                largest = largest.max(lateral / nd.clearance.max(1e-6));
            }
        }
        if !(largest > 0.0 && largest.is_finite()) {
            return Err(NotFound {
                reason: "the buckling mode does not move the string laterally".into(),
            });
        }
        let scale = KICK / largest;
        for (x, m) in d.iter_mut().zip(mode) {
            *x += scale * m;
        }
        Ok(())
    }
}

/// Continuation on a fraction of the friction from 0 to 1 (`stage_of` the problem at a
/// fraction), each stage from the last, the step halved on a failure: the equilibrium
/// with the whole of it, or why none was found (`what` names what was being added).
fn continuation<'a>(
    solver: &super::Solver,
    settings: &super::NewtonSettings,
    stage_of: impl Fn(f64) -> Problem<'a>,
    converged: Converged,
    what: &str,
    iterations: &mut usize,
) -> Result<Converged, NotFound> {
    let (mut converged, mut done, mut step) = (converged, 0.0, FRICTION_STEP);
    while done < 1.0 {
        let fraction = (done + step).min(1.0);
        match newton(
            &stage_of(fraction),
            &solver.final_law,
            solver.stiffness,
            converged.displacements.clone(),
            settings,
            iterations,
        ) {
            Ok(next) => {
                converged = next;
                done = fraction;
                step = (1.5 * step).min(1.0);
            }
            Err(_) if step > MIN_FRICTION_STEP => step *= 0.5,
            Err(e) => {
                return Err(NotFound {
                    reason: format!(
                        "the buckled string holds only {:.0} % of the {what} ({})",
                        100.0 * done,
                        e.describe()
                    ),
                })
            }
        }
    }
    Ok(converged)
}
