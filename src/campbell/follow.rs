//! Mode following: the root that continues a given mode at another speed, by inverse
//! iteration on the reduced pencil, or by a full solve and NC2O when that fails; and the
//! continuous path of one root over a speed range, in steps small enough that each one
//! stays on the same root.

use super::CampbellError;
use crate::modal::kind::EnergySplit;
use faer::{c64, Mat};

use super::sweep::dot_h;
use super::{nc2o, solve_speed, Campbell, Mode, ReducedSystem};

/// Solves at `speed` and returns the mode that continues `reference`.
pub(super) fn follow(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    reference: &Mode,
    speed: f64,
) -> Result<Mode, CampbellError> {
    if let Some(m) = follow_by_inverse_iteration(reduced, Some(energy), reference, speed) {
        if nc2o(reference, &m) > 0.5 {
            return Ok(m);
        }
    }
    follow_by_full_solve(reduced, energy, reference, speed)
}

/// The mode at `speed` with the largest NC2O against `reference`, from a full solve.
fn follow_by_full_solve(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    reference: &Mode,
    speed: f64,
) -> Result<Mode, CampbellError> {
    #[cfg(test)]
    tests::FULL_SOLVES.with(|n| n.set(n.get() + 1));
    let s = solve_speed(reduced, energy, speed)?;
    let best = s
        .modes
        .into_iter()
        .map(|m| (nc2o(reference, &m), m))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, m)| m);
    best.ok_or(CampbellError::NoRoot { speed_rpm: speed })
}

/// NC2O between the modes of two consecutive steps of [`follow_path`] below which the step
/// is halved: the root has changed too much over it to be sure it is the same one (two
/// roots veering, or a backward whirl passing near f = 0).
pub(super) const PATH_NC2O: f64 = 0.9;

/// Smallest step of [`follow_path`], rpm: below it a step is taken whatever its NC2O.
const PATH_MIN_STEP_RPM: f64 = 1e-4;

/// Follows `reference` (the mode at `from`) continuously towards `to`, in steps of at
/// most `max_step` rpm, each halved until the mode at its end has an NC2O of at least
/// [`PATH_NC2O`] with the one at its start and doubled again after a step taken. Stops at
/// the first step whose end satisfies `stop`, and returns that step's two ends (start,
/// end), or the mode at `to` when it is reached first.
pub(super) fn follow_path(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    (from, reference): (f64, &Mode),
    to: f64,
    max_step: f64,
    stop: &dyn Fn(&Mode) -> bool,
) -> Result<PathEnd, CampbellError> {
    let direction = if to >= from { 1.0 } else { -1.0 };
    let max_step = max_step.max(PATH_MIN_STEP_RPM);
    let mut here = (from, reference.clone());
    let mut step = max_step;
    while (to - here.0) * direction > 0.0 {
        let next_speed = if (to - here.0).abs() <= step {
            to
        } else {
            here.0 + direction * step
        };
        let taken = (next_speed - here.0).abs();
        // Inverse iteration from this step's mode first. When it does not give a root
        // this close to it (it lands on another root, or converges to none, as where two
        // roots meet), the step is too long: halved at once, without the full solve that
        // would only confirm it. At the smallest step the full solve decides.
        let next = match follow_by_inverse_iteration(reduced, Some(energy), &here.1, next_speed) {
            Some(m) if nc2o(&here.1, &m) >= PATH_NC2O => m,
            _ if taken > 2.0 * PATH_MIN_STEP_RPM => {
                step = 0.5 * taken;
                continue;
            }
            _ => follow_by_full_solve(reduced, energy, &here.1, next_speed)?,
        };
        if stop(&next) {
            return Ok(PathEnd::Stopped((here, (next_speed, next))));
        }
        here = (next_speed, next);
        step = (2.0 * taken).min(max_step);
    }
    Ok(PathEnd::Reached(here))
}

/// One step of a followed path: the speed and mode at its start and at its end.
pub(super) type PathStep = ((f64, Mode), (f64, Mode));

/// How a followed path ended.
pub(super) enum PathEnd {
    /// At the step whose end satisfies the stop condition.
    Stopped(PathStep),
    /// At the far speed, with the mode there.
    Reached((f64, Mode)),
}

/// The root near `reference.root` at `speed` by two-sided inverse iteration on the
/// companion matrix, shifted at the reference root, from the reference's own left and
/// right vectors: a factorization instead of a full eigendecomposition (classified by
/// `energy`, or of the reference's kind without it). `None` when it has
/// not converged (relative residual above 1e-9) after five factorizations.
///
/// The companion matrix `A = [0 I; -m^-1 k, -m^-1 c]` is never formed: a solve with
/// `A - s I` is one with the pencil `Q(s) = s² m + s c + k` of the reduced size `n`
/// (a factorization 8 times cheaper than one of size `2n`):
///
/// - `(A - s I) [a; b] = [x1; x2]`: `a = -Q(s)^-1 (m x2 + (c + s m) x1)`, `b = s a + x1`;
/// - `(A - s I)^H [a; b] = [w1; w2]`: `beta = -Q(s)^-H (w1 + conj(s) w2)`, `b = m beta`,
///   `a = w2 + (c^T + conj(s) m) beta`.
pub(super) fn follow_by_inverse_iteration(
    reduced: &ReducedSystem,
    energy: Option<&EnergySplit>,
    reference: &Mode,
    speed: f64,
) -> Option<Mode> {
    use faer::linalg::solvers::Solve;
    let omega = speed * 2.0 * std::f64::consts::PI / 60.0;
    let (c, k) = reduced.at_speed(omega);
    let m = &reduced.mass;
    let n = m.nrows();
    let dim = 2 * n;
    // `y = a x` for a real matrix `a` (`transpose`: `a^T x`) and a complex vector `x`,
    // column by column (faer stores columns contiguously).
    let mul = |a: &Mat<f64>, x: &[c64], transpose: bool| -> Vec<c64> {
        if transpose {
            (0..n)
                .map(|i| {
                    let column = a.col_as_slice(i);
                    let (mut re, mut im) = (0.0, 0.0);
                    for (aji, xj) in column.iter().zip(x) {
                        re += aji * xj.re;
                        im += aji * xj.im;
                    }
                    c64::new(re, im)
                })
                .collect()
        } else {
            let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
            for (j, xj) in x.iter().enumerate() {
                for ((r, i), aij) in re.iter_mut().zip(im.iter_mut()).zip(a.col_as_slice(j)) {
                    *r += aij * xj.re;
                    *i += aij * xj.im;
                }
            }
            re.into_iter()
                .zip(im)
                .map(|(r, i)| c64::new(r, i))
                .collect()
        }
    };
    let column = |v: &[c64]| Mat::<c64>::from_fn(n, 1, |i, _| v[i]);
    let normalize = |v: &mut [c64]| {
        let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if norm > 0.0 && norm.is_finite() {
            for z in v.iter_mut() {
                *z /= norm;
            }
        }
    };
    let mass_lu = m.partial_piv_lu();
    // `A z` = [z2; -m^-1 (k z1 + c z2)].
    let apply = |z: &[c64]| -> Vec<c64> {
        let (z1, z2) = z.split_at(n);
        let f: Vec<c64> = mul(&k, z1, false)
            .iter()
            .zip(mul(&c, z2, false))
            .map(|(a, b)| -(a + b))
            .collect();
        let re = mass_lu.solve(Mat::<f64>::from_fn(n, 1, |i, _| f[i].re));
        let im = mass_lu.solve(Mat::<f64>::from_fn(n, 1, |i, _| f[i].im));
        z2.iter()
            .copied()
            .chain((0..n).map(|i| c64::new(re[(i, 0)], im[(i, 0)])))
            .collect()
    };
    let mut z = reference.right.clone();
    let mut w = reference.left.clone();
    normalize(&mut z);
    normalize(&mut w);
    // Two-sided Rayleigh quotient iteration: the shift is updated after each pair of
    // solves (cubic convergence), five factorizations at most (near a double real root,
    // where a backward whirl's frequency reaches zero, it converges only linearly; each
    // factorization costs a fiftieth of the full eigensolve it then falls back on).
    let mut root = reference.root;
    let mut residual = f64::INFINITY;
    for _ in 0..5 {
        let s = root;
        let pencil = Mat::<c64>::from_fn(n, n, |i, j| {
            (s * s) * m[(i, j)] + s * c[(i, j)] + c64::new(k[(i, j)], 0.0)
        });
        let lu = pencil.partial_piv_lu();
        for _ in 0..2 {
            let (x1, x2) = z.split_at(n);
            let mx2 = mul(m, x2, false);
            let cx1 = mul(&c, x1, false);
            let mx1 = mul(m, x1, false);
            let rhs: Vec<c64> = (0..n).map(|i| mx2[i] + cx1[i] + s * mx1[i]).collect();
            let a = lu.solve(column(&rhs));
            let a: Vec<c64> = (0..n).map(|i| -a[(i, 0)]).collect();
            let b: Vec<c64> = (0..n).map(|i| s * a[i] + x1[i]).collect();
            z = a.into_iter().chain(b).collect();
            normalize(&mut z);

            let (w1, w2) = w.split_at(n);
            let rhs: Vec<c64> = (0..n).map(|i| w1[i] + s.conj() * w2[i]).collect();
            let beta = lu.solve_adjoint(column(&rhs));
            let beta: Vec<c64> = (0..n).map(|i| -beta[(i, 0)]).collect();
            let b = mul(m, &beta, false);
            let ct_beta = mul(&c, &beta, true);
            let m_beta = &b;
            let a: Vec<c64> = (0..n)
                .map(|i| w2[i] + ct_beta[i] + s.conj() * m_beta[i])
                .collect();
            w = a.into_iter().chain(b).collect();
            normalize(&mut w);
        }
        let az = apply(&z);
        let wz = dot_h(&w, &z);
        if wz.norm() < 1e-12 {
            return None;
        }
        root = dot_h(&w, &az) / wz;
        residual = az
            .iter()
            .zip(&z)
            .map(|(a, b)| (a - root * b).norm_sqr())
            .sum::<f64>()
            .sqrt()
            / root.norm().max(1e-300);
        if residual < 1e-10 {
            break;
        }
    }
    if residual.is_nan() || residual >= 1e-9 {
        return None;
    }
    // Keep the member of the conjugate pair with f >= 0, as the sweep does.
    if root.im < 0.0 {
        root = root.conj();
        for v in z.iter_mut().chain(w.iter_mut()) {
            *v = v.conj();
        }
    }
    debug_assert_eq!(z.len(), dim);
    // Without `energy` the kind is the reference's (a walk's intermediate steps, whose
    // kind nobody reads: classifying them was a tenth of a walk's time).
    let kind = energy.map_or(reference.kind, |e| e.classify(&z[..n]));
    let mut mode = Mode::new(root, kind, z, w);
    mode.mark_rigid(&reduced.rigid, reduced.rigid_root_floor);
    Some(mode)
}

/// The mode of `track` at any `speed_rpm`, continued from the nearest grid speed.
pub fn mode_at(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    campbell: &Campbell,
    track: usize,
    speed_rpm: f64,
) -> Result<Mode, CampbellError> {
    let nearest = campbell
        .speeds
        .iter()
        .min_by(|a, b| {
            (a.speed_rpm - speed_rpm)
                .abs()
                .total_cmp(&(b.speed_rpm - speed_rpm).abs())
        })
        .ok_or(CampbellError::NoSpeed)?;
    let reference = nearest.modes.get(track).ok_or(CampbellError::NoTrack {
        track,
        tracks: nearest.modes.len(),
    })?;
    if nearest.speed_rpm == speed_rpm {
        return Ok(reference.clone());
    }
    follow(reduced, energy, reference, speed_rpm)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use std::cell::Cell;

    thread_local! {
        /// Full solves of [`follow_by_full_solve`] on this thread.
        pub(in crate::campbell) static FULL_SOLVES: Cell<usize> = const { Cell::new(0) };
    }

    /// One coordinate, `r² + 2 r + k(Omega) = 0`, `k = 0.5 + Omega² / (2 pi²)`: two real
    /// roots below 30 rpm (overdamped), which meet at -1 there (an exceptional point)
    /// and go on as a complex pair.
    fn overdamped_to_complex() -> (ReducedSystem, EnergySplit) {
        let one = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
        let zero = Mat::<f64>::zeros(1, 1);
        let reduced = ReducedSystem {
            mass: one.clone(),
            structural_mass: zero.clone(),
            structural_stiffness: zero.clone(),
            stiffness: Mat::from_fn(1, 1, |_, _| 0.5),
            gyroscopic: zero.clone(),
            fluid_damping: zero.clone(),
            fluid_stiffness: Mat::from_fn(1, 1, |_, _| 0.5 / std::f64::consts::PI.powi(2)),
            support_damping: Mat::from_fn(1, 1, |_, _| 2.0),
            viscous: vec![0.0],
            rigid: vec![false],
            rigid_root_floor: 0.0,
            rayleigh_mass: 0.0,
            rayleigh_stiffness: 0.0,
            load_knots: None,
        };
        let energy = EnergySplit {
            mass: [one.clone(), zero.clone(), zero.clone()],
            stiffness: [one, zero.clone(), zero],
        };
        (reduced, energy)
    }

    /// Across the exceptional point inverse iteration converges to no root; a step there
    /// is halved on the inverse iteration alone (a full solve at each halving was most of
    /// the Campbell time of robustness seeds 7, 24 and 32, docs/robustness.md), and the
    /// path still lands on the root of the full solve past the point.
    #[test]
    fn a_path_through_an_exceptional_point_halves_without_full_solves() {
        let (reduced, energy) = overdamped_to_complex();
        let start = solve_speed(&reduced, &energy, 20.0).expect("solves");
        let reference = &start.modes[0];
        // The larger real root, -1 + sqrt(1 - k).
        assert!(reference.root.im.abs() < 1e-12 && reference.root.re > -1.0);
        FULL_SOLVES.with(|n| n.set(0));
        let complex = |m: &Mode| m.frequency_hz > 0.05;
        let PathEnd::Stopped(((_, before), (speed, after))) =
            follow_path(&reduced, &energy, (20.0, reference), 40.0, 1.0, &complex)
                .expect("follows")
        else {
            panic!("the pair turns complex before 40 rpm");
        };
        assert!(speed > 30.0 && speed <= 40.0, "{speed}");
        assert!(!complex(&before));
        let exact = solve_speed(&reduced, &energy, speed).expect("solves").modes[0].root;
        assert!(
            (after.root - exact).norm() < 1e-9,
            "{} vs {exact}",
            after.root
        );
        let full = FULL_SOLVES.with(|n| n.get());
        assert!(full <= 2, "{full} full solves");
    }
}
