//! The time-domain solver of `drillstring simulate` (MODEL.md §13, docs/time-domain.md):
//! the prestressed string's motion about its static equilibrium on the full band model,
//! with the wall's nonlinear contact and friction at every node.
//!
//! `M x'' + C(Omega) x' + K(Omega) x = f_wall(x, x') − f_wall,static + f_ext(t)`, integrated
//! by the generalized-alpha method ([`integrator`]) with Newton on the wall forces each
//! step: the band LU of the iteration matrix is kept while Newton converges with it and
//! refactorized when the contacts change or the iterations slow down; a step that does
//! not converge is halved. The rotation about the string's axis is the top's: the
//! element frames do not turn with the string, the spin angle is a state (`theta`), the
//! torsional dofs carry the twist relative to the rigid rotation at the top speed, and
//! the gyroscopic and fluid terms use the top's speed.
//!
//! Files: `integrator` (the method's constants), `linear` (the matrices at a speed),
//! `wall` (contact and friction), `friction` (the regularized Coulomb law), `loads` (the
//! excitations in time), `probes` (where the results are read and what they say); the
//! stick-slip pieces (docs/stick-slip.md): `top` (the top drive), `bit` (the bit–rock
//! law and its delay), `measures` (severity, period, bounce, ROP, MSE).

pub mod bit;
pub mod friction;
pub mod integrator;
pub mod linear;
pub mod loads;
pub mod measures;
pub mod probes;
pub mod top;
pub mod wall;

use crate::case::SimulateSettings;
use crate::fe::contact::ContactLaw;
use crate::linalg::band::{BandLu, BandMatrix};
use crate::modal::system::SystemMatrices;
use crate::statics::StaticSolution;
use crate::Model;
use friction::Friction;
use integrator::GeneralizedAlpha;
use linear::{Diagonals, Linear};
use probes::{Recorder, Whirl};
use std::time::Instant;
use wall::{Wall, WallNode, WallState};

/// Why a simulation stopped.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    #[error("simulate: no converged step at t = {time:.6} s (step halved to {step:.3e} s; largest residual at node {node}, MD {md:.2} m): {reason}")]
    NotConverged {
        time: f64,
        step: f64,
        node: usize,
        md: f64,
        reason: String,
    },
    #[error("simulate: {0}")]
    Input(String),
}

/// The results of a run (SI; rows at the output interval).
#[derive(Debug, Clone)]
pub struct Simulation {
    pub time: Vec<f64>,
    pub top_rpm: Vec<f64>,
    pub bit_rpm: Vec<f64>,
    /// N·m, positive resisting the rotation (as the statics').
    pub surface_torque: Vec<f64>,
    pub bit_torque: Vec<f64>,
    pub hook_load: Vec<f64>,
    pub wob: Vec<f64>,
    /// J: `½ x'ᵀ M x' + ½ xᵀ K x` of the motion about the equilibrium.
    pub energy: Vec<f64>,
    /// m: the bit's axial position from its start, downward (with `[simulate] bit`).
    pub bit_position: Vec<f64>,
    /// The bit touching the rock at the row (always `true` without a bit law).
    pub bit_on_bottom: Vec<bool>,
    /// The stick-slip and bit-bounce measures over the last half of the run.
    pub stick_slip: measures::StickSlip,
    pub probes: Vec<probes::ProbeSeries>,
    pub whirl: Vec<Whirl>,
    /// N: the largest normal contact force of any node at any step.
    pub max_contact_force: f64,
    /// Pa: the largest bending stress (static plus dynamic) at an output time.
    pub max_bending_stress: f64,
    /// Pa: half the range of the bending stress over the last 10 % of the run, the
    /// largest along the string.
    pub alternating_bending_stress: f64,
    /// Along the string (every node): MD, largest contact force, alternating stress.
    pub envelope: probes::Envelope,
    pub steps: usize,
    pub newton_iterations: usize,
    pub factorizations: usize,
    pub halvings: usize,
    /// Wall seconds of the integration.
    pub wall_seconds: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
}

/// Steps of halving before a run gives up.
const MAX_HALVINGS: u32 = 14;
/// Newton iterations of a step, all factorizations together.
const MAX_ITERATIONS: usize = 40;
/// Iterations with one factorization before it is refreshed.
const STALE_ITERATIONS: usize = 6;
/// Newton's stop: the correction below this fraction of the step's increment, or below
/// `NEWTON_FLOOR` times the largest displacement of the run (round-off size).
const NEWTON_TOLERANCE: f64 = 1e-9;
const NEWTON_FLOOR: f64 = 1e-13;
/// The shortest fraction of a Newton correction taken (see the relaxation in the loop).
const MIN_RELAXATION: f64 = 1.0 / 16.0;
/// Good steps at a halved step before it is doubled again.
const GOOD_STEPS: usize = 4;

/// Newton's stop on the residual: scaled by the inverse diagonal of the iteration matrix
/// (an estimate of the correction it would give), below this fraction of the step's
/// increment (docs/time-domain.md: on the paper S well a stale tangent leaves 1e-8–5e-8
/// after one solve, a fresh one 3e-10; the outputs move by less than 4e-7 of their range
/// from a stop at 1e-10).
const RESIDUAL_TOLERANCE: f64 = 1e-8;

/// The factorized iteration matrix and what it was made for.
struct Iteration {
    lu: BandLu,
    h: f64,
    omega: f64,
    touching: Vec<bool>,
    /// The wall's entries added to the linear part when it was factorized.
    terms: Vec<(usize, usize, f64)>,
}

/// `C(Omega)` and `K(Omega)` at one speed, and both by diagonals for the residual.
struct AtSpeed {
    omega: f64,
    damping: BandMatrix,
    stiffness: BandMatrix,
    /// `C`, `K`.
    diagonals: [Diagonals; 2],
}

impl AtSpeed {
    fn new(linear: &Linear, omega: f64) -> AtSpeed {
        let (c, k) = linear.at(omega);
        AtSpeed {
            omega,
            diagonals: [Diagonals::of(&c), Diagonals::of(&k)],
            damping: c,
            stiffness: k,
        }
    }
}

/// The linear part of the iteration matrix, `J = c_m M + c_c C + c_k K`, for a step and
/// a speed, and the inverse of its diagonal (the scale of Newton's residual test).
struct Tangent {
    h: f64,
    omega: f64,
    matrix: BandMatrix,
    inverse_diagonal: Vec<f64>,
}

impl Tangent {
    fn new(mass: &BandMatrix, at: &AtSpeed, h: f64, [cm, cc, ck]: [f64; 3]) -> Tangent {
        let j = mass
            .plus_scaled(&at.damping, cc / cm)
            .plus_scaled(&at.stiffness, ck / cm);
        let matrix = j.plus_scaled(&j, cm - 1.0);
        let inverse_diagonal = (0..matrix.size())
            .map(|i| {
                let v = matrix.get(i, i).abs();
                // A zero diagonal: that dof is left to the correction test.
                if v > 0.0 {
                    1.0 / v
                } else {
                    1e300
                }
            })
            .collect();
        Tangent {
            h,
            omega: at.omega,
            matrix,
            inverse_diagonal,
        }
    }
}

/// Runs the `[simulate]` table of the case from the static equilibrium `statics`, with
/// `progress(simulated_s, duration_s, real_time_factor)` called now and then.
pub fn simulate(
    model: &Model,
    statics: &StaticSolution,
    system: &SystemMatrices,
    progress: &dyn Fn(f64, f64, f64),
) -> Result<Simulation, DynamicsError> {
    let clock = Instant::now();
    let settings: &SimulateSettings = model
        .case
        .simulate
        .as_ref()
        .ok_or_else(|| DynamicsError::Input("the case has no [simulate] table".into()))?;
    // A PI top drive or a constant hook load frees dofs of the top: the matrices of
    // that model (the same static state).
    let freed = top::dynamic_model(model, settings);
    let freed_system = freed.as_ref().map(|m| SystemMatrices::new(m, statics));
    let model = freed.as_ref().unwrap_or(model);
    let system = freed_system.as_ref().unwrap_or(system);
    let top = top::Top::new(model, settings)?;
    let mut bit = bit::Bit::new(model, settings)?;
    let n = model.dofs.free_count();
    let mesh = &model.mesh;
    let mut linear = Linear::new(model, system);
    if let Some(i) = top.rotation {
        linear.add_diagonal(i, top.diagonal);
    }
    let wall = wall_of(model, statics, settings, &linear.mass);
    let method = GeneralizedAlpha::new(settings.spectral_radius);
    let excitations = loads::TimeLoads::new(model);
    let mut recorder = Recorder::new(model, statics, settings);

    let omega_at = |t: f64| settings.speed.rpm_at(t) * std::f64::consts::PI / 30.0;
    // The state at t = 0: the static equilibrium, at rest but for the kick.
    let mut t = 0.0;
    let mut theta = 0.0;
    let mut x = vec![0.0; n];
    let mut v = vec![0.0; n];
    if let Some(k) = settings.kick {
        let node = mesh.node_nearest(k.at);
        let dir = probes::high_side(model, node);
        for (a, d) in dir.iter().enumerate() {
            if let Some(i) = model.dofs.free_index[6 * node + a] {
                v[i] = k.velocity * d;
            } else if d.abs() > 1e-12 {
                return Err(DynamicsError::Input(format!(
                    "simulate.kick.at: the node at MD {:.2} m is held laterally (constrained): kick a free node",
                    mesh.nodes[node].md
                )));
            }
        }
    }
    if let Some(b) = bit.as_ref().filter(|b| b.is_free_axially()) {
        // A constant hook load: the string descends at the initial ROP.
        for (i, &full) in model.dofs.full_index.iter().enumerate() {
            if full % 6 == 2 {
                v[i] += b.initial_rop();
            }
        }
    }
    let mut state = WallState::default();
    let mut q0 = vec![0.0; n];
    let omega0 = omega_at(0.0);
    wall.add_forces(&x, &v, omega0, &mut q0, &mut state, None);
    let mut bit_state = bit::BitState::default();
    if let Some(b) = bit.as_mut() {
        bit_state = b.add_forces(0.0, (theta, omega0), &x, &v, &mut q0, None);
        b.accept(0.0, theta, &x);
    }
    // a0 = M^-1 (f - C v - K x).
    let (c0, k0) = linear.at(omega0);
    let mut a = {
        let mut rhs = q0.clone();
        excitations.add(omega0, 0.0, theta, &mut rhs);
        let cv = c0.mul_vec(&v);
        for (r, c) in rhs.iter_mut().zip(&cv) {
            *r -= c;
        }
        let lu = linear
            .mass
            .lu()
            .map_err(|e| DynamicsError::Input(format!("the mass matrix is singular: {e}")))?;
        lu.solve_in_place(&mut rhs);
        rhs
    };
    recorder.record(model, t, omega0, &x, &v, &state, &linear.mass, &k0);
    recorder.bit_row(bit.as_ref().map(|_| &bit_state));

    let h_nominal = settings.time_step;
    let mut h = h_nominal;
    let mut good = 0usize;
    let mut halving_level = 0u32;
    let mut iteration: Option<Iteration> = None;
    let mut speed: Option<AtSpeed> = None;
    let mut tangent: Option<Tangent> = None;
    let mass_diagonals = Diagonals::of(&linear.mass);
    let (mut steps, mut newton_iterations, mut factorizations, mut halvings) = (0, 0, 0, 0);
    let mut next_output = settings.output_interval;
    let mut last_progress = 0.0;
    let mut x1 = vec![0.0; n];
    let mut v1 = vec![0.0; n];
    let mut a1 = vec![0.0; n];
    let mut q1 = vec![0.0; n];
    let mut q2 = vec![0.0; n];
    let mut r = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut xm = vec![0.0; n];
    let mut vm = vec![0.0; n];
    let mut acc = vec![0.0; n];
    let mut f_ext = vec![0.0; n];
    let mut a_prev = vec![0.0; n];
    let mut h_prev = h_nominal;
    let mut terms: Vec<(usize, usize, f64)> = Vec::new();
    // The bit at the last evaluation of the step (kept when the step is accepted).
    let mut bit_trial = bit_state;
    let mut scale = 1e-6f64;
    let duration = settings.duration;
    let end_eps = 1e-9 * settings.output_interval;
    while t < duration - end_eps {
        // The step, landing on the next output time (a step within round-off of the
        // remaining time is the step itself, so that landing does not change the
        // iteration matrix).
        let remaining = next_output - t;
        let land = remaining <= h * (1.0 + 1e-9);
        let h_step = if land && (remaining - h).abs() > 1e-9 * h {
            remaining
        } else {
            h
        };
        let tm = t + (1.0 - method.alpha_f) * h_step;
        let omega = omega_at(tm);
        let omega_rate = (omega_at(t + h_step) - omega_at(t)) / h_step;
        let theta_m = theta + (1.0 - method.alpha_f) * h_step * 0.5 * (omega_at(t) + omega);
        if speed.as_ref().is_none_or(|m| m.omega != omega) {
            speed = Some(AtSpeed::new(&linear, omega));
        }
        let Some(at) = speed.as_ref() else {
            unreachable!()
        };
        let [cm, cc, ck] = method.coefficients(h_step);
        if tangent
            .as_ref()
            .is_none_or(|j| j.h != h_step || j.omega != omega)
        {
            tangent = Some(Tangent::new(&linear.mass, at, h_step, [cm, cc, ck]));
        }
        let Some(jl) = tangent.as_ref() else {
            unreachable!()
        };
        f_ext.iter_mut().for_each(|y| *y = 0.0);
        excitations.add(omega, omega_rate, theta_m, &mut f_ext);
        excitations.add_spin_inertia(&linear.mass, omega_rate, &mut f_ext);
        // The end of the step: its time (the output time when landing on it), the
        // set-point's speed and rigid angle there (the bit's reference).
        let t1 = if land { next_output } else { t + h_step };
        let omega1 = omega_at(t + h_step);
        let theta1 = theta + h_step * 0.5 * (omega_at(t) + omega1);
        let af = method.alpha_f;
        let am = method.alpha_m;
        // The predictor, the wall there and the residual
        // R = M a_m + C v_m + K x_m − q_m − f_ext in one pass over the three matrices.
        // Predictor: the acceleration extrapolated from the last two steps into Newmark's
        // displacement (constant acceleration at the first step).
        if steps > 0 {
            let ratio = h_step / h_prev;
            let b = method.beta;
            for i in 0..n {
                let ap = a[i] + ratio * (a[i] - a_prev[i]);
                x1[i] = x[i] + h_step * v[i] + h_step * h_step * ((0.5 - b) * a[i] + b * ap);
            }
        } else {
            for i in 0..n {
                x1[i] = x[i] + h_step * v[i] + 0.5 * h_step * h_step * a[i];
            }
        }
        method.rates(h_step, (&x, &v, &a), &x1, &mut v1, &mut a1);
        if let Some(s) = nonlinear_forces(
            (&wall, bit.as_ref()),
            (t1, theta1, omega1, omega),
            (&x1, &v1),
            &mut q1,
            &mut state,
            (ck, cc, &mut terms),
        ) {
            bit_trial = s;
        }
        for i in 0..n {
            xm[i] = (1.0 - af) * x1[i] + af * x[i];
            vm[i] = (1.0 - af) * v1[i] + af * v[i];
            acc[i] = (1.0 - am) * a1[i] + am * a[i];
        }
        linear::mul3(
            [&mass_diagonals, &at.diagonals[0], &at.diagonals[1]],
            [&acc, &vm, &xm],
            &mut r,
        );
        for i in 0..n {
            r[i] -= (1.0 - af) * q1[i] + af * q0[i] + f_ext[i];
        }
        let mut converged = false;
        let mut stale = 0usize;
        let mut last_norm = f64::INFINITY;
        let mut relax = 1.0f64;
        let mut reason = String::from("Newton did not converge");
        for it in 0..MAX_ITERATIONS {
            if r.iter().any(|y| !y.is_finite()) {
                reason = "the residual is not finite".into();
                break;
            }
            // Converged when the residual, scaled by the iteration matrix's diagonal (the
            // size of the correction it would give), is below the tolerance: no solve
            // for the last iteration.
            let inc = x1
                .iter()
                .zip(&x)
                .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            let estimate = r
                .iter()
                .zip(&jl.inverse_diagonal)
                .fold(0.0f64, |m, (p, q)| m.max((p * q).abs()));
            if estimate <= RESIDUAL_TOLERANCE * inc + NEWTON_FLOOR * scale {
                converged = true;
                break;
            }
            let need = iteration
                .as_ref()
                .is_none_or(|f| f.h != h_step || f.omega != omega || stale >= STALE_ITERATIONS);
            let refactor = need
                || iteration
                    .as_ref()
                    .is_some_and(|f| f.touching != state.touching && it == 0);
            if refactor {
                let spare = iteration.take().map(|f| f.lu);
                match jl.matrix.lu_plus(&terms, spare) {
                    Ok(lu) => {
                        factorizations += 1;
                        iteration = Some(Iteration {
                            lu,
                            h: h_step,
                            omega,
                            touching: state.touching.clone(),
                            terms: terms.clone(),
                        });
                        stale = 0;
                    }
                    Err(e) => {
                        reason = format!("the iteration matrix is singular ({e})");
                        break;
                    }
                }
            }
            let Some(f) = iteration.as_ref() else { break };
            for i in 0..n {
                d[i] = -r[i];
            }
            f.lu.solve_in_place(&mut d);
            newton_iterations += 1;
            stale += 1;
            let mut dn = 0.0f64;
            for i in 0..n {
                d[i] *= relax;
                x1[i] += d[i];
                dn = dn.max(d[i].abs());
            }
            if !dn.is_finite() {
                reason = "the correction is not finite".into();
                break;
            }
            method.rates(h_step, (&x, &v, &a), &x1, &mut v1, &mut a1);
            if let Some(s) = nonlinear_forces(
                (&wall, bit.as_ref()),
                (t1, theta1, omega1, omega),
                (&x1, &v1),
                &mut q2,
                &mut state,
                (ck, cc, &mut terms),
            ) {
                bit_trial = s;
            }
            // The residual at the corrected state without a product: the factorized
            // matrix is J + W (W its wall and bit terms), so (J + W) d = −relax R gives
            // J d = −relax R − W d and R' = (1 − relax) R − W d − (1 − af) (q' − q).
            for i in 0..n {
                r[i] = (1.0 - relax) * r[i] - (1.0 - af) * (q2[i] - q1[i]);
            }
            for &(i, j, value) in &f.terms {
                r[i] -= value * d[j];
            }
            std::mem::swap(&mut q1, &mut q2);
            let inc = x1
                .iter()
                .zip(&x)
                .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            // The stop on the correction is on the full Newton step: a relaxed correction
            // is small because it is relaxed, not because the step has converged.
            if dn / relax <= NEWTON_TOLERANCE * inc + NEWTON_FLOOR * scale {
                converged = true;
                break;
            }
            // Slow contraction: a fresh tangent at the next iteration; no contraction with
            // a fresh tangent (Newton cycling on the saturated friction law): shorter
            // corrections from then on.
            if dn > 0.5 * last_norm {
                if refactor && dn > 0.9 * last_norm {
                    relax = (0.5 * relax).max(MIN_RELAXATION);
                }
                stale = STALE_ITERATIONS;
            }
            last_norm = dn;
        }
        if !converged {
            halving_level += 1;
            halvings += 1;
            if halving_level > MAX_HALVINGS {
                let worst = (0..n)
                    .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()))
                    .unwrap_or(0);
                let full = model.dofs.full_index.get(worst).copied().unwrap_or(0);
                return Err(DynamicsError::NotConverged {
                    time: t,
                    step: h_step,
                    node: full / 6,
                    md: mesh.nodes[full / 6].md,
                    reason,
                });
            }
            h = h_step * 0.5;
            good = 0;
            continue;
        }
        // Accept: x1, its rates and the wall and bit forces there are those of the last
        // evaluation.
        if let Some(tol) = settings.tolerance {
            // Zienkiewicz–Xie's local error estimate h² |beta − 1/6| |a1 − a0|.
            let e = h_step
                * h_step
                * (method.beta - 1.0 / 6.0).abs()
                * a1.iter()
                    .zip(&a)
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0, f64::max);
            let allowed = tol * scale;
            if e > allowed && h_step > h_nominal * 0.5f64.powi(MAX_HALVINGS as i32) {
                h = h_step * (0.9 * (allowed / e).cbrt()).clamp(0.2, 0.9);
                halvings += 1;
                continue;
            }
            let grow = if e > 0.0 {
                (0.9 * (allowed / e).cbrt()).clamp(0.5, 2.0)
            } else {
                2.0
            };
            h = (h_step * grow).min(settings.output_interval);
        }
        std::mem::swap(&mut x, &mut x1);
        std::mem::swap(&mut v, &mut v1);
        a_prev.copy_from_slice(&a);
        h_prev = h_step;
        std::mem::swap(&mut a, &mut a1);
        std::mem::swap(&mut q0, &mut q1);
        theta = theta1;
        t = t1;
        steps += 1;
        if let Some(b) = bit.as_mut() {
            bit_state = bit_trial;
            b.accept(t, theta, &x);
        }
        scale = scale.max(x.iter().fold(0.0, |m, y| m.max(y.abs())));
        recorder.track(&state);
        if settings.tolerance.is_none() && h < h_nominal {
            good += 1;
            if good >= GOOD_STEPS {
                h = (2.0 * h).min(h_nominal);
                halving_level = halving_level.saturating_sub(1);
                good = 0;
            }
        } else if settings.tolerance.is_none() {
            halving_level = 0;
        }
        if (t - next_output).abs() <= end_eps || t >= next_output {
            let omega_now = omega_at(t);
            let fresh;
            let k_now = match speed.as_ref() {
                Some(m) if m.omega == omega_now => &m.stiffness,
                _ => {
                    fresh = linear.at(omega_now).1;
                    &fresh
                }
            };
            recorder.record(model, t, omega_now, &x, &v, &state, &linear.mass, k_now);
            recorder.bit_row(bit.as_ref().map(|_| &bit_state));
            next_output += settings.output_interval;
            if next_output > duration {
                next_output = duration;
            }
            let wall_s = clock.elapsed().as_secs_f64();
            if wall_s - last_progress > 0.5 {
                last_progress = wall_s;
                progress(t, duration, t / wall_s.max(1e-9));
            }
        }
    }
    let wall_seconds = clock.elapsed().as_secs_f64();
    let real_time_factor = duration / wall_seconds.max(1e-9);
    progress(t, duration, real_time_factor);
    let mut sim = recorder.finish(
        model,
        probes::Counters {
            steps,
            newton_iterations,
            factorizations,
            halvings,
            wall_seconds,
            real_time_factor,
        },
    );
    let on_bottom = settings
        .bit
        .filter(|b| b.mode != crate::case::BitMode::OffBottom);
    sim.stick_slip = measures::measure(&sim, 0.5 * duration, on_bottom.map(|b| b.radius));
    Ok(sim)
}

/// The wall's and the bit's forces at `(x, v)` into `q` (cleared first) and their tangent
/// terms into `terms` (cleared first), at time `t` with the bit turned to `theta` at
/// `omega_bit` and the wall's friction at the speed `omega`; the bit's state of that
/// evaluation (`None` without a bit).
fn nonlinear_forces(
    (wall, bit): (&wall::Wall, Option<&bit::Bit>),
    (t, theta, omega_bit, omega): (f64, f64, f64, f64),
    (x, v): (&[f64], &[f64]),
    q: &mut [f64],
    state: &mut wall::WallState,
    (ck, cc, terms): wall::JacobianTerms,
) -> Option<bit::BitState> {
    q.iter_mut().for_each(|y| *y = 0.0);
    terms.clear();
    wall.add_forces(x, v, omega, q, state, Some((ck, cc, &mut *terms)));
    bit.map(|b| b.add_forces(t, (theta, omega_bit), x, v, q, Some((ck, cc, terms))))
}

/// The wall nodes of the model: every node the statics let touch, with the static
/// contact forces, the friction law of `[simulate] friction` and the contact dashpot of
/// `[simulate] restitution`.
fn wall_of(
    model: &Model,
    statics: &StaticSolution,
    settings: &SimulateSettings,
    mass: &BandMatrix,
) -> Wall {
    let dofs = &model.dofs;
    let law = ContactLaw {
        stiffness: model.case.contact.stiffness,
        regularization: model.case.contact.regularization,
    };
    let mut nodes = Vec::new();
    for (k, node) in model.mesh.nodes.iter().enumerate() {
        if !statics.contact_candidates[k] {
            continue;
        }
        let c = &statics.contacts[k];
        let idx = |a: usize| dofs.free_index[6 * k + a];
        let mu_s = settings.friction.static_factor.unwrap_or(node.friction);
        let mu_d = match settings.friction.ratio {
            Some(r) => r * mu_s,
            None => settings.friction.dynamic_factor.unwrap_or(mu_s),
        };
        // With the statics' friction off (a start from rest), the sections' factors still
        // act in time when `[simulate] friction` asks for the law.
        let asked = settings.friction.static_factor.is_some() || settings.friction.ratio.is_some();
        let fr = if statics.friction || asked {
            (mu_s, mu_d)
        } else {
            (0.0, 0.0)
        };
        nodes.push(WallNode {
            node: k,
            index: [idx(0), idx(1), idx(2), idx(5)],
            static_position: [
                statics.displacements[6 * k],
                statics.displacements[6 * k + 1],
            ],
            static_force: [c.force[0], c.force[1], c.axial_friction, c.friction_torque],
            clearance: node.clearance,
            outer_radius: node.outer_radius,
            quiet_radius: wall::quiet_radius(&law, node.clearance),
            // The node's lateral mass: the diagonal of M at u (the disk's and the added
            // fluid mass included).
            damping: idx(0).map_or(0.0, |i| {
                wall::restitution_damping(settings.restitution, law.stiffness, mass.get(i, i))
            }),
            friction: Friction {
                static_factor: fr.0,
                dynamic_factor: fr.1,
                decay: settings.friction.velocity,
                slip: settings.friction.regularization,
            },
        });
    }
    Wall { law, nodes }
}
