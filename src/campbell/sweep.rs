//! One speed's quadratic eigenproblem (Eq. 19 in companion form, one root of each
//! conjugate pair kept, classified by Eq. 20) and the sweep over the case's speeds.

use super::CampbellError;
use crate::linalg::quadratic;
use crate::modal::kind::{EnergySplit, ModeKind};
use faer::c64;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::ReducedSystem;
use crate::parallel::on_pool;

/// Damping ratio below which (negated) a root counts as unstable.
pub const STABILITY_TOLERANCE: f64 = 1e-8;

/// One mode at one speed.
#[derive(Debug, Clone)]
pub struct Mode {
    /// The root `r = 2 pi (alpha + j f)`.
    pub root: c64,
    pub frequency_hz: f64,
    /// alpha (1/s); stable when <= 0.
    pub growth_rate: f64,
    /// `-Re r / |r|`.
    pub damping_ratio: f64,
    pub kind: ModeKind,
    /// A rigid-body root (zero frequency, mostly in rigid-body coordinates): kept out of
    /// the critical speeds and instability ranges.
    pub rigid: bool,
    /// Right eigenvector of the companion form (`[q; r q]`).
    pub(super) right: Vec<c64>,
    /// Left eigenvector of the companion form.
    pub(super) left: Vec<c64>,
}

impl Mode {
    /// A root `r = 2 pi (alpha + j f)` with its kind and companion eigenvectors.
    pub(super) fn new(root: c64, kind: ModeKind, right: Vec<c64>, left: Vec<c64>) -> Mode {
        let two_pi = 2.0 * std::f64::consts::PI;
        Mode {
            root,
            frequency_hz: root.im.abs() / two_pi,
            growth_rate: root.re / two_pi,
            damping_ratio: if root.norm() > 0.0 {
                -root.re / root.norm()
            } else {
                0.0
            },
            kind,
            rigid: false,
            right,
            left,
        }
    }

    /// Marks a root as rigid-body when it is below `floor` (rad/s) in frequency and more
    /// than half of its coordinates' weight is on rigid-body coordinates.
    pub(super) fn mark_rigid(&mut self, rigid: &[bool], floor: f64) {
        if !rigid.iter().any(|&r| r) || self.root.im.abs() > floor {
            return;
        }
        let q = self.coordinates();
        let total: f64 = q.iter().map(|z| z.norm_sqr()).sum();
        let on_rigid: f64 = q
            .iter()
            .zip(rigid)
            .filter(|(_, &r)| r)
            .map(|(z, _)| z.norm_sqr())
            .sum();
        self.rigid = total > 0.0 && on_rigid > 0.5 * total;
    }

    /// Stable when alpha <= 0, up to rounding: a conservative system's roots sit on the
    /// imaginary axis and the dense eigensolver puts them at |alpha| ~ 1e-10 |r|, so a
    /// mode counts as unstable only when its damping ratio is below -1e-8.
    pub fn stable(&self) -> bool {
        // A rigid-body root (r = 0 up to rounding) has no stability to lose.
        self.rigid || self.instability_margin() <= 0.0
    }

    /// `alpha - 1e-8 |r| / 2 pi`: positive when the mode is unstable.
    pub fn instability_margin(&self) -> f64 {
        self.growth_rate - STABILITY_TOLERANCE * self.root.norm() / (2.0 * std::f64::consts::PI)
    }

    /// Reduced coordinates `q`.
    pub fn coordinates(&self) -> &[c64] {
        &self.right[..self.right.len() / 2]
    }
}

/// All kept modes at one speed, in solver order.
#[derive(Debug, Clone)]
pub struct SpeedSolution {
    pub speed_rpm: f64,
    pub modes: Vec<Mode>,
}

impl SpeedSolution {
    /// The unstable roots at this speed (rigid-body roots have no stability to lose).
    pub fn unstable_count(&self) -> usize {
        self.modes.iter().filter(|m| !m.stable()).count()
    }
}

pub(super) fn dot_h(w: &[c64], z: &[c64]) -> c64 {
    let mut s = c64::new(0.0, 0.0);
    for (a, b) in w.iter().zip(z) {
        s += a.conj() * b;
    }
    s
}

/// Solves Eq. 19 at one speed and keeps one root of each conjugate pair.
pub fn solve_speed(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speed_rpm: f64,
) -> Result<SpeedSolution, CampbellError> {
    let omega = speed_rpm * 2.0 * std::f64::consts::PI / 60.0;
    let (c, k) = reduced.at_speed(omega);
    let q = quadratic::quadratic_eigen(&reduced.mass, &c, &k)
        .map_err(|source| CampbellError::Quadratic { speed_rpm, source })?;
    let n = reduced.size();
    // The n roots with the largest imaginary part: one of each conjugate pair (real roots,
    // if any, fill the rest, the larger real part first).
    let mut order: Vec<usize> = (0..2 * n).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (q.roots[a], q.roots[b]);
        rb.im
            .partial_cmp(&ra.im)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(
                rb.re
                    .partial_cmp(&ra.re)
                    .unwrap_or(std::cmp::Ordering::Equal),
            )
    });
    let coordinates: Vec<Vec<c64>> = order[..n]
        .iter()
        .map(|&i| (0..n).map(|p| q.right[(p, i)]).collect())
        .collect();
    let kinds = energy.classify_many(&coordinates.iter().map(|v| &v[..]).collect::<Vec<_>>());
    let modes = order[..n]
        .iter()
        .zip(kinds)
        .map(|(&i, kind)| {
            let r = q.roots[i];
            let right: Vec<c64> = (0..2 * n).map(|p| q.right[(p, i)]).collect();
            let left: Vec<c64> = (0..2 * n).map(|p| q.left[(p, i)]).collect();
            let mut mode = Mode::new(r, kind, right, left);
            mode.mark_rigid(&reduced.rigid, reduced.rigid_root_floor);
            mode
        })
        .collect();
    Ok(SpeedSolution { speed_rpm, modes })
}

/// The sweep over the case's speeds on `threads` workers, in the order of `speeds_rpm`;
/// `progress(done, total)` after each solved speed. The first failed speed's error, in
/// speed order, is returned; a worker's panic is [`CampbellError::Pool`].
pub fn sweep(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speeds_rpm: &[f64],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SpeedSolution>, CampbellError> {
    let done = AtomicUsize::new(0);
    let total = speeds_rpm.len();
    let solutions: Vec<Result<SpeedSolution, CampbellError>> = on_pool(threads, || {
        speeds_rpm
            .par_iter()
            .map(|&s| {
                let solution = solve_speed(reduced, energy, s)?;
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                Ok(solution)
            })
            .collect()
    })?;
    solutions.into_iter().collect()
}
