//! The Campbell diagram (MODEL.md §8–10; the paper's Eq. 18–20).
//!
//! Every Omega-independent matrix is projected once on the modal basis; for each speed
//! only the small reduced `m`, `c(Omega) = c_M m_a + c_K k_s + Omega (g + c_fe) + c_eta`
//! and `k(Omega) = k1 + Omega² k_fe` are formed and the companion form of
//! `(r² m + r c + k) q = 0` is solved densely. Modes are classified by Eq. 20, tracked
//! across speeds by the NC2O criterion with a one-to-one assignment, and the critical
//! speeds and instability onsets are refined between grid speeds.

use crate::linalg::projection::RowBasis;
use crate::linalg::quadratic;
use crate::linalg::sym_eigen::ModalError;
use crate::modal::basis::ModalBasis;
use crate::modal::kind::{EnergySplit, ModeKind};
use crate::modal::system::SystemMatrices;
use crate::model::dofs::Kind;
use crate::Model;
use faer::{c64, Mat};

/// The reduced matrices of Eq. 19, projected once.
#[derive(Debug, Clone)]
pub struct ReducedSystem {
    pub mass: Mat<f64>,
    pub structural_mass: Mat<f64>,
    pub structural_stiffness: Mat<f64>,
    pub stiffness: Mat<f64>,
    pub gyroscopic: Mat<f64>,
    pub fluid_damping: Mat<f64>,
    pub fluid_stiffness: Mat<f64>,
    /// `C_s` of the support dampers.
    pub support_damping: Mat<f64>,
    /// Diagonal `c_eta` (Sect. 3.2): each mode's viscous damping at its own frequency.
    pub viscous: Vec<f64>,
    /// Coordinates that are (coupled) rigid-body modes, and the root size under which a
    /// root mostly in them is a rigid-body root (1e-6 of the lowest elastic frequency).
    pub rigid: Vec<bool>,
    pub rigid_root_floor: f64,
    pub rayleigh_mass: f64,
    pub rayleigh_stiffness: f64,
}

impl ReducedSystem {
    pub fn new(model: &Model, system: &SystemMatrices, basis: &ModalBasis) -> ReducedSystem {
        let phi = &basis.vectors;
        let viscous = phi
            .iter()
            .zip(&basis.eigenvalues)
            .map(|(p, &l)| l.abs().sqrt().sqrt() * system.viscous_unit.bilinear(p, p))
            .collect();
        let damping = &model.case.damping;
        // A matrix that is zero (no fluid, no dampers) or multiplied by a zero Rayleigh
        // coefficient is not projected: each projection streams the band once per mode.
        let size = phi.len();
        let basis_rows = RowBasis::new(phi);
        let project = |a: &crate::linalg::band::BandMatrix| basis_rows.project(a);
        let project_unless_zero = |a: &crate::linalg::band::BandMatrix, used: bool| {
            if used && a.max_abs() > 0.0 {
                project(a)
            } else {
                Mat::zeros(size, size)
            }
        };
        ReducedSystem {
            mass: project(&system.mass),
            structural_mass: project_unless_zero(&system.structural_mass, damping.mass != 0.0),
            structural_stiffness: project_unless_zero(
                &system.structural_stiffness,
                damping.stiffness != 0.0,
            ),
            stiffness: project(&system.stiffness),
            gyroscopic: project_unless_zero(&system.gyroscopic, true),
            fluid_damping: project_unless_zero(&system.fluid_damping, true),
            fluid_stiffness: project_unless_zero(&system.fluid_stiffness, true),
            support_damping: project_unless_zero(&system.support_damping, true),
            viscous,
            rigid: basis.rigid.clone(),
            rigid_root_floor: 1e-6
                * basis
                    .eigenvalues
                    .iter()
                    .zip(&basis.rigid)
                    .filter(|(&l, &r)| !r && l > 0.0)
                    .map(|(&l, _)| l.sqrt())
                    .fold(f64::INFINITY, f64::min)
                    .min(1e6),
            rayleigh_mass: model.case.damping.mass,
            rayleigh_stiffness: model.case.damping.stiffness,
        }
    }

    pub fn size(&self) -> usize {
        self.mass.nrows()
    }

    /// `c(Omega)` and `k(Omega)` at `omega` rad/s.
    pub fn at_speed(&self, omega: f64) -> (Mat<f64>, Mat<f64>) {
        let n = self.size();
        let c = Mat::from_fn(n, n, |i, j| {
            self.rayleigh_mass * self.structural_mass[(i, j)]
                + self.rayleigh_stiffness * self.structural_stiffness[(i, j)]
                + self.support_damping[(i, j)]
                + omega * (self.gyroscopic[(i, j)] + self.fluid_damping[(i, j)])
                + if i == j { self.viscous[i] } else { 0.0 }
        });
        let k = Mat::from_fn(n, n, |i, j| {
            self.stiffness[(i, j)] + omega * omega * self.fluid_stiffness[(i, j)]
        });
        (c, k)
    }
}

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
    right: Vec<c64>,
    /// Left eigenvector of the companion form.
    left: Vec<c64>,
}

impl Mode {
    /// A root `r = 2 pi (alpha + j f)` with its kind and companion eigenvectors.
    fn new(root: c64, kind: ModeKind, right: Vec<c64>, left: Vec<c64>) -> Mode {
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
    fn mark_rigid(&mut self, rigid: &[bool], floor: f64) {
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

fn dot_h(w: &[c64], z: &[c64]) -> c64 {
    let mut s = c64::new(0.0, 0.0);
    for (a, b) in w.iter().zip(z) {
        s += a.conj() * b;
    }
    s
}

/// NC2O (Mogenier et al.): normalized cross complex orthogonality of mode `a` and mode
/// `b` from the bi-orthogonality of left and right eigenvectors; 1 for the same mode,
/// 0 for two different modes of the same system.
pub fn nc2o(a: &Mode, b: &Mode) -> f64 {
    let cross = dot_h(&a.left, &b.right).norm() * dot_h(&b.left, &a.right).norm();
    let own = dot_h(&a.left, &a.right).norm() * dot_h(&b.left, &b.right).norm();
    if own > 0.0 {
        cross / own
    } else {
        0.0
    }
}

/// NC2O of every mode of `a` against every mode of `b`, with the cross products
/// `W_a^H Z_b` and `W_b^H Z_a` as two matrix products.
pub fn nc2o_matrix(a: &[Mode], b: &[Mode]) -> Vec<Vec<f64>> {
    let dim = a.first().map(|m| m.right.len()).unwrap_or(0);
    let stack = |modes: &[Mode], left: bool| {
        Mat::<c64>::from_fn(dim, modes.len(), |p, j| {
            if left {
                modes[j].left[p]
            } else {
                modes[j].right[p]
            }
        })
    };
    let (wa, za, wb, zb) = (
        stack(a, true),
        stack(a, false),
        stack(b, true),
        stack(b, false),
    );
    let ab = wa.adjoint() * &zb;
    let ba = wb.adjoint() * &za;
    let own_a: Vec<f64> = a.iter().map(|m| dot_h(&m.left, &m.right).norm()).collect();
    let own_b: Vec<f64> = b.iter().map(|m| dot_h(&m.left, &m.right).norm()).collect();
    (0..a.len())
        .map(|i| {
            (0..b.len())
                .map(|j| {
                    let own = own_a[i] * own_b[j];
                    if own > 0.0 {
                        ab[(i, j)].norm() * ba[(j, i)].norm() / own
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}

/// Solves Eq. 19 at one speed and keeps one root of each conjugate pair.
pub fn solve_speed(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speed_rpm: f64,
) -> Result<SpeedSolution, ModalError> {
    let omega = speed_rpm * 2.0 * std::f64::consts::PI / 60.0;
    let (c, k) = reduced.at_speed(omega);
    let q = quadratic::quadratic_eigen(&reduced.mass, &c, &k)?;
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

/// One-to-one assignment maximizing the total score (Hungarian algorithm, O(n³)).
/// `score[i][j]`: row i (previous speed) against column j (next speed). Returns for
/// each row the column assigned to it.
pub fn assign(score: &[Vec<f64>]) -> Vec<usize> {
    let n = score.len();
    if n == 0 {
        return Vec::new();
    }
    let cost = |i: usize, j: usize| 1.0 - score[i][j];
    // Potentials formulation (1-based with a dummy row/column 0).
    let inf = f64::INFINITY;
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![inf; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![0; n];
    for j in 1..=n {
        if p[j] > 0 {
            out[p[j] - 1] = j - 1;
        }
    }
    out
}

/// The modes of consecutive speeds, re-ordered so that index `t` is track `t`. The NC2O
/// matrices of consecutive speeds (independent of the tracks' order: it only permutes
/// their rows) are computed on `threads` workers first; the assignments, which chain from
/// speed to speed, follow in order. The same result for any number of threads.
pub fn track_on(solutions: &mut [SpeedSolution], threads: usize) {
    let steps: Vec<usize> = (1..solutions.len()).collect();
    let score_of = |&s: &usize| nc2o_matrix(&solutions[s - 1].modes, &solutions[s].modes);
    let mut scores = parallel_map(&steps, threads, &score_of);
    if scores.len() != steps.len() {
        // A worker failed: the same matrices, one after the other.
        scores = steps.iter().map(score_of).collect();
    }
    // order[t]: the solver's index, at the current speed, of track t's mode.
    let mut order: Vec<usize> = (0..solutions.first().map_or(0, |s| s.modes.len())).collect();
    for (&s, raw) in steps.iter().zip(&scores) {
        let score: Vec<Vec<f64>> = order.iter().map(|&i| raw[i].clone()).collect();
        order = assign(&score);
        let modes = std::mem::take(&mut solutions[s].modes);
        solutions[s].modes = order.iter().map(|&j| modes[j].clone()).collect();
    }
}

/// A crossing of a track with an excitation line `f = order * rpm / 60`.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalSpeed {
    pub track: usize,
    pub order: f64,
    pub speed_rpm: f64,
    pub frequency_hz: f64,
    pub kind: Kind,
}

/// A speed range where a track is unstable (alpha > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct InstabilityRange {
    pub track: usize,
    pub kind: Kind,
    pub from_rpm: f64,
    /// End of the range (the last speed of the sweep when it stays unstable).
    pub to_rpm: f64,
    /// Whether `from_rpm` was refined (false when the track is unstable from the first speed).
    pub onset_refined: bool,
}

/// The Campbell diagram: the tracked sweep and what is read from it.
#[derive(Debug, Clone)]
pub struct Campbell {
    pub speeds: Vec<SpeedSolution>,
    pub critical_speeds: Vec<CriticalSpeed>,
    pub instabilities: Vec<InstabilityRange>,
    /// Buckled at rest: a real non-negative root at Omega = 0 (MODEL.md §7).
    pub buckled_at_rest: bool,
}

impl Campbell {
    /// Lowest speed at which any track becomes unstable.
    pub fn instability_onset_rpm(&self) -> Option<f64> {
        self.instabilities
            .iter()
            .map(|r| r.from_rpm)
            .fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.min(b))))
    }

    pub fn track_count(&self) -> usize {
        self.speeds.first().map(|s| s.modes.len()).unwrap_or(0)
    }
}

/// Whether the reduced system at rest has a real non-negative root (buckled).
pub fn buckled_at_rest(reduced: &ReducedSystem) -> Result<bool, ModalError> {
    let (c, k) = reduced.at_speed(0.0);
    let q = quadratic::quadratic_eigen(&reduced.mass, &c, &k)?;
    let scale = q
        .roots
        .iter()
        .map(|r| r.norm())
        .fold(0.0, f64::max)
        .max(1e-30);
    // Rigid-body roots (r = 0) are not buckling.
    let rigid_floor = if reduced.rigid.iter().any(|&r| r) {
        reduced.rigid_root_floor
    } else {
        0.0
    };
    Ok(q.roots
        .iter()
        .any(|r| r.im.abs() <= 1e-9 * scale && r.re >= -1e-12 * scale && r.norm() > rigid_floor))
}

/// The sweep over the case's speeds, in parallel over `threads` workers.
pub fn sweep(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speeds_rpm: &[f64],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SpeedSolution>, ModalError> {
    let threads = threads.clamp(1, speeds_rpm.len().max(1));
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = speeds_rpm.len();
    let chunks: Vec<Result<Vec<SpeedSolution>, ModalError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let done = &done;
                scope.spawn(move || {
                    // Interleaved speeds keep the workers equally loaded.
                    let mut out = Vec::new();
                    for (i, &s) in speeds_rpm.iter().enumerate() {
                        if i % threads != t {
                            continue;
                        }
                        out.push(solve_speed(reduced, energy, s)?);
                        let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                        progress(d, total);
                    }
                    Ok(out)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or(Err(ModalError::Dense)))
            .collect()
    });
    let mut per_thread = Vec::new();
    for c in chunks {
        per_thread.push(c?.into_iter());
    }
    let mut all = Vec::with_capacity(total);
    for i in 0..total {
        if let Some(s) = per_thread[i % threads].next() {
            all.push(s);
        }
    }
    Ok(all)
}

/// Solves at `speed` and returns the mode that continues `reference`.
fn follow(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    reference: &Mode,
    speed: f64,
) -> Result<Mode, ModalError> {
    if let Some(m) = follow_by_inverse_iteration(reduced, energy, reference, speed) {
        if nc2o(reference, &m) > 0.5 {
            return Ok(m);
        }
    }
    let s = solve_speed(reduced, energy, speed)?;
    let best = s
        .modes
        .into_iter()
        .map(|m| (nc2o(reference, &m), m))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, m)| m);
    best.ok_or(ModalError::Dense)
}

/// The root near `reference.root` at `speed` by two-sided inverse iteration on the
/// companion matrix, shifted at the reference root, from the reference's own left and
/// right vectors: a factorization instead of a full eigendecomposition. `None` when it has
/// not converged (relative residual above 1e-9) after five factorizations.
///
/// The companion matrix `A = [0 I; -m^-1 k, -m^-1 c]` is never formed: a solve with
/// `A - s I` is one with the pencil `Q(s) = s² m + s c + k` of the reduced size `n`
/// (a factorization 8 times cheaper than one of size `2n`):
///
/// - `(A - s I) [a; b] = [x1; x2]`: `a = -Q(s)^-1 (m x2 + (c + s m) x1)`, `b = s a + x1`;
/// - `(A - s I)^H [a; b] = [w1; w2]`: `beta = -Q(s)^-H (w1 + conj(s) w2)`, `b = m beta`,
///   `a = w2 + (c^T + conj(s) m) beta`.
fn follow_by_inverse_iteration(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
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
    let kind = energy.classify(&z[..n]);
    let mut mode = Mode::new(root, kind, z, w);
    mode.mark_rigid(&reduced.rigid, reduced.rigid_root_floor);
    Some(mode)
}

/// Root of `h(speed)` between `a` (value `ha`) and `b` (value `hb`) of opposite signs, by
/// the Illinois variant of regula falsi, following one mode.
#[allow(clippy::too_many_arguments)]
fn refine(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    reference: &Mode,
    (mut a, mut ha): (f64, f64),
    (mut b, mut hb): (f64, f64),
    h: &dyn Fn(&Mode, f64) -> f64,
    tolerance_rpm: f64,
) -> Result<(f64, Mode), ModalError> {
    let mut best = reference.clone();
    let mut x = a;
    let mut side = 0;
    for _ in 0..20 {
        x = if hb != ha {
            (a * hb - b * ha) / (hb - ha)
        } else {
            0.5 * (a + b)
        };
        if !(x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        let mode = follow(reduced, energy, &best, x)?;
        let hx = h(&mode, x);
        best = mode;
        if hx == 0.0 || (b - a).abs() < tolerance_rpm {
            break;
        }
        if (hx > 0.0) == (hb > 0.0) {
            b = x;
            hb = hx;
            if side == -1 {
                ha *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            ha = hx;
            if side == 1 {
                hb *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() < tolerance_rpm {
            break;
        }
    }
    Ok((x, best))
}

/// What a refinement between two grid speeds looks for.
#[derive(Debug, Clone, Copy)]
enum Crossing {
    /// `f = order * rpm / 60`.
    Excitation(f64),
    /// `alpha = 0`, the track becoming unstable (`true`) or stable again (`false`).
    Stability(bool),
}

/// One bracket to refine: track `track` between two speeds where the crossing value
/// changes sign, with the track's mode at both.
#[derive(Debug, Clone)]
struct Bracket {
    track: usize,
    a: (f64, Mode),
    b: (f64, Mode),
    crossing: Crossing,
}

fn crossing_value(crossing: Crossing, mode: &Mode, rpm: f64) -> f64 {
    match crossing {
        Crossing::Excitation(order) => mode.frequency_hz - order * rpm / 60.0,
        Crossing::Stability(_) => mode.instability_margin(),
    }
}

/// `f` over `items` on `threads` workers, results in the order of `items`.
fn parallel_map<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: &(dyn Fn(&T) -> R + Sync),
) -> Vec<R> {
    let threads = threads.clamp(1, items.len().max(1));
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|w| {
                scope.spawn(move || {
                    items
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| i % threads == w)
                        .map(|(i, x)| (i, f(x)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
        for h in handles {
            // A worker that panicked leaves its items unset; they are reported below.
            if let Ok(results) = h.join() {
                for (i, r) in results {
                    all[i] = Some(r);
                }
            }
        }
        all.into_iter().flatten().collect()
    })
}

/// Sub-steps looked at inside a grid interval where a track's frequency may pass through
/// zero (see [`analyse`]).
const ZERO_FREQUENCY_SUBSTEPS: usize = 8;

/// Critical speeds and instability ranges of a tracked sweep, refined between grid speeds
/// (the refinements run in parallel on `threads` workers).
///
/// A track whose frequency passes through zero between two grid speeds (a backward whirl
/// pushed down by the fluid) can be unstable over a window narrower than the grid (a
/// real positive root, divergence) while both grid speeds are stable. Wherever a track's
/// frequency at an end of an interval is smaller than its change over the interval, the
/// interval is searched at [`ZERO_FREQUENCY_SUBSTEPS`] sub-speeds, following the mode.
pub fn analyse(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speeds: &[SpeedSolution],
    orders: &[f64],
    threads: usize,
) -> Result<(Vec<CriticalSpeed>, Vec<InstabilityRange>), ModalError> {
    let tracks = speeds.first().map(|s| s.modes.len()).unwrap_or(0);
    let mut brackets = Vec::new();
    let mut critical = Vec::new();
    let mut suspicious = Vec::new();
    for t in 0..tracks {
        for w in speeds.windows(2) {
            let (ma, mb) = (&w[0].modes[t], &w[1].modes[t]);
            let (sa, sb) = (w[0].speed_rpm, w[1].speed_rpm);
            // Rigid-body roots have no critical speed and no stability to lose.
            if ma.rigid || mb.rigid {
                continue;
            }
            for &order in orders {
                let crossing = Crossing::Excitation(order);
                let (ha, hb) = (
                    crossing_value(crossing, ma, sa),
                    crossing_value(crossing, mb, sb),
                );
                if ha == 0.0 && sa > 0.0 {
                    critical.push(CriticalSpeed {
                        track: t,
                        order,
                        speed_rpm: sa,
                        frequency_hz: ma.frequency_hz,
                        kind: ma.kind.kind,
                    });
                }
                if ha * hb < 0.0 {
                    brackets.push(Bracket {
                        track: t,
                        a: (sa, ma.clone()),
                        b: (sb, mb.clone()),
                        crossing,
                    });
                }
            }
            let (ga, gb) = (ma.instability_margin(), mb.instability_margin());
            if (ga > 0.0) != (gb > 0.0) {
                brackets.push(Bracket {
                    track: t,
                    a: (sa, ma.clone()),
                    b: (sb, mb.clone()),
                    crossing: Crossing::Stability(gb > 0.0),
                });
            } else if ga <= 0.0
                && gb <= 0.0
                && ma.frequency_hz.min(mb.frequency_hz) < (mb.frequency_hz - ma.frequency_hz).abs()
            {
                suspicious.push((t, sa, ma.clone(), sb));
            }
        }
    }
    // Search the intervals where a frequency may pass through zero.
    let searched = parallel_map(&suspicious, threads, &|(t, sa, ma, sb): &(
        usize,
        f64,
        Mode,
        f64,
    )|
     -> Result<
        Vec<Bracket>,
        ModalError,
    > {
        let mut found = Vec::new();
        let mut samples = vec![(*sa, ma.clone())];
        for k in 1..=ZERO_FREQUENCY_SUBSTEPS {
            let s = sa + (sb - sa) * k as f64 / ZERO_FREQUENCY_SUBSTEPS as f64;
            let previous = samples.last().cloned().ok_or(ModalError::Dense)?;
            let mode = follow(reduced, energy, &previous.1, s)?;
            let (ga, gb) = (previous.1.instability_margin(), mode.instability_margin());
            if (ga > 0.0) != (gb > 0.0) {
                found.push(Bracket {
                    track: *t,
                    a: previous.clone(),
                    b: (s, mode.clone()),
                    crossing: Crossing::Stability(gb > 0.0),
                });
            }
            samples.push((s, mode));
        }
        if found.is_empty() {
            // The divergence window sits where the frequency touches zero: find the
            // lowest frequency around the lowest sample (golden section) and look there.
            let k = (0..samples.len())
                .min_by(|&i, &j| {
                    samples[i]
                        .1
                        .frequency_hz
                        .total_cmp(&samples[j].1.frequency_hz)
                })
                .unwrap_or(0);
            let (lo, hi) = (k.saturating_sub(1), (k + 1).min(samples.len() - 1));
            if lo < k && k < hi {
                let golden = 0.5 * (5f64.sqrt() - 1.0);
                let (mut x0, mut x1) = (samples[lo].0, samples[hi].0);
                let mut best = samples[k].clone();
                // Golden section, one new speed an iteration (the inner point kept is
                // the other one of the next interval).
                let (mut c, mut d) = (x1 - golden * (x1 - x0), x0 + golden * (x1 - x0));
                let mut mc = follow(reduced, energy, &best.1, c)?;
                let mut md = follow(reduced, energy, &best.1, d)?;
                for (x, mode) in [(c, &mc), (d, &md)] {
                    if mode.frequency_hz < best.1.frequency_hz {
                        best = (x, mode.clone());
                    }
                }
                for _ in 0..16 {
                    if !best.1.stable() {
                        break;
                    }
                    if mc.frequency_hz < md.frequency_hz {
                        x1 = d;
                        (d, md) = (c, mc);
                        c = x1 - golden * (x1 - x0);
                        mc = follow(reduced, energy, &best.1, c)?;
                        if mc.frequency_hz < best.1.frequency_hz {
                            best = (c, mc.clone());
                        }
                    } else {
                        x0 = c;
                        (c, mc) = (d, md);
                        d = x0 + golden * (x1 - x0);
                        md = follow(reduced, energy, &best.1, d)?;
                        if md.frequency_hz < best.1.frequency_hz {
                            best = (d, md.clone());
                        }
                    }
                }
                if !best.1.stable() {
                    found.push(Bracket {
                        track: *t,
                        a: samples[lo].clone(),
                        b: best.clone(),
                        crossing: Crossing::Stability(true),
                    });
                    found.push(Bracket {
                        track: *t,
                        a: best,
                        b: samples[hi].clone(),
                        crossing: Crossing::Stability(false),
                    });
                }
            }
        }
        Ok(found)
    });
    if searched.len() != suspicious.len() {
        return Err(ModalError::Dense);
    }
    for r in searched {
        brackets.extend(r?);
    }
    // Refine every bracket; each is independent.
    let refined = parallel_map(&brackets, threads, &|b: &Bracket| {
        let crossing = b.crossing;
        let h = move |m: &Mode, rpm: f64| crossing_value(crossing, m, rpm);
        let ((sa, ma), (sb, mb)) = (&b.a, &b.b);
        // A thousandth of the bracket, at most 1e-4 rpm finer.
        let tolerance = (1e-3 * (sb - sa)).max(1e-4);
        refine(
            reduced,
            energy,
            ma,
            (*sa, h(ma, *sa)),
            (*sb, h(mb, *sb)),
            &h,
            tolerance,
        )
    });
    if refined.len() != brackets.len() {
        return Err(ModalError::Dense);
    }
    // Stability events per track, in speed order, pair into ranges.
    let mut events: Vec<(usize, f64, bool, Kind)> = Vec::new();
    for (b, r) in brackets.iter().zip(refined) {
        let (x, mode) = r?;
        match b.crossing {
            Crossing::Excitation(order) => critical.push(CriticalSpeed {
                track: b.track,
                order,
                speed_rpm: x,
                frequency_hz: mode.frequency_hz,
                kind: mode.kind.kind,
            }),
            Crossing::Stability(becomes_unstable) => {
                events.push((b.track, x, becomes_unstable, b.a.1.kind.kind))
            }
        }
    }
    events.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut unstable = Vec::new();
    let mut start: Vec<Option<(f64, bool)>> = (0..tracks)
        .map(|t| {
            speeds
                .first()
                .filter(|s| !s.modes[t].stable() && !s.modes[t].rigid)
                .map(|s| (s.speed_rpm, false))
        })
        .collect();
    for (track, x, becomes_unstable, kind) in events {
        if becomes_unstable {
            start[track] = Some((x, true));
        } else if let Some((from, refined)) = start[track].take() {
            unstable.push(InstabilityRange {
                track,
                kind,
                from_rpm: from,
                to_rpm: x,
                onset_refined: refined,
            });
        }
    }
    if let Some(last) = speeds.last() {
        for (t, s) in start.into_iter().enumerate() {
            if let Some((from, refined)) = s {
                unstable.push(InstabilityRange {
                    track: t,
                    kind: last.modes[t].kind.kind,
                    from_rpm: from,
                    to_rpm: last.speed_rpm,
                    onset_refined: refined,
                });
            }
        }
    }
    critical.sort_by(|a, b| {
        a.speed_rpm
            .total_cmp(&b.speed_rpm)
            .then(a.track.cmp(&b.track))
    });
    unstable.sort_by(|a, b| {
        a.from_rpm
            .total_cmp(&b.from_rpm)
            .then(a.track.cmp(&b.track))
    });
    Ok((critical, unstable))
}

/// The whole Campbell stage: reduce, sweep, track, analyse.
pub fn campbell(
    model: &Model,
    reduced: &ReducedSystem,
    basis: &ModalBasis,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Campbell, ModalError> {
    let energy = &basis.energy;
    let mut speeds = sweep(
        reduced,
        energy,
        &model.case.campbell.speeds_rpm,
        threads,
        progress,
    )?;
    track_on(&mut speeds, threads);
    let (critical_speeds, instabilities) = analyse(
        reduced,
        energy,
        &speeds,
        &model.case.campbell.excitation_orders,
        threads,
    )?;
    Ok(Campbell {
        speeds,
        critical_speeds,
        instabilities,
        buckled_at_rest: buckled_at_rest(reduced)?,
    })
}

/// The mode of `track` at any `speed_rpm`, continued from the nearest grid speed.
pub fn mode_at(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    campbell: &Campbell,
    track: usize,
    speed_rpm: f64,
) -> Result<Mode, ModalError> {
    let nearest = campbell
        .speeds
        .iter()
        .min_by(|a, b| {
            (a.speed_rpm - speed_rpm)
                .abs()
                .total_cmp(&(b.speed_rpm - speed_rpm).abs())
        })
        .ok_or(ModalError::Dense)?;
    let reference = nearest.modes.get(track).ok_or(ModalError::Dense)?;
    if nearest.speed_rpm == speed_rpm {
        return Ok(reference.clone());
    }
    follow(reduced, energy, reference, speed_rpm)
}

/// The physical shape `X = Phi q` of a mode: 6 complex dofs per node, nodal frames,
/// zeros on constrained dofs.
pub fn physical_shape(model: &Model, basis: &ModalBasis, mode: &Mode) -> Vec<c64> {
    let q = mode.coordinates();
    let mut free = vec![c64::new(0.0, 0.0); model.dofs.free_count()];
    for (qm, phi) in q.iter().zip(&basis.vectors) {
        for (x, p) in free.iter_mut().zip(phi) {
            *x += qm * p;
        }
    }
    let mut full = vec![c64::new(0.0, 0.0); model.mesh.dof_count()];
    for (k, &f) in model.dofs.full_index.iter().enumerate() {
        full[f] = free[k];
    }
    full
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignment_finds_the_best_permutation() {
        let score = vec![
            vec![0.1, 0.9, 0.0],
            vec![0.8, 0.2, 0.1],
            vec![0.0, 0.3, 0.7],
        ];
        assert_eq!(assign(&score), vec![1, 0, 2]);
        // The greedy choice (row 0 takes its best) is not always the optimum.
        let score = vec![vec![0.9, 0.8], vec![0.85, 0.1]];
        assert_eq!(assign(&score), vec![1, 0]);
    }
}
