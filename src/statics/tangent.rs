//! The symmetric tangent stiffness of the static problem at an equilibrium (MODEL.md §12,
//! "stability of a static solution"): `K_a + K_GF(F0) + K_b`, with the supports and the
//! grounding springs of the rigid motions nothing holds, in the static coupling
//! (axis-following torsion). Its inertia says whether the equilibrium is stable; with the
//! axial forces of another load it gives the critical WOB (`crate::buckling`).

use super::problem::Problem;
use crate::fe::contact::NodeContact;
use crate::linalg::band::{BandMatrix, ScaledSum};

/// Pivot growth of an LDLᵀ above which its inertia is not trusted, relative to the
/// largest entry of the matrix (as for the Sturm check of the modal basis).
const INERTIA_GROWTH: f64 = 1e6;

/// `K_a + K_b` at a state and the positions of `sum_e F_e K_GF^e(1)`.
#[derive(Debug, Clone)]
pub struct StaticTangent {
    /// `K_a`, the supports, the grounding springs and the symmetric contact tangent.
    base: BandMatrix,
    geometric: ScaledSum,
    /// Free index of the bit's axial dof (`None` when it is constrained).
    pub bit_axial: Option<usize>,
}

impl StaticTangent {
    /// `elastic`: `K_a` with supports and grounds; `contacts`: the state's contacts.
    pub(super) fn new(
        problem: &Problem,
        elastic: &BandMatrix,
        geometric: ScaledSum,
        contacts: &[NodeContact],
    ) -> StaticTangent {
        let mut base = elastic.clone();
        add_contact_tangent(problem, contacts, &mut base);
        StaticTangent {
            base,
            geometric,
            bit_axial: problem.dofs.free_index[6 * problem.mesh.bit_node + 2],
        }
    }

    /// `K_a + K_b + sum_e axial_e K_GF^e(1)`.
    pub fn at(&self, axial: &[f64]) -> BandMatrix {
        let mut out = BandMatrix::zeros(self.base.size(), self.base.half_bandwidth());
        self.geometric.evaluate(&self.base, axial, &mut out);
        out
    }

    pub fn size(&self) -> usize {
        self.base.size()
    }
}

/// The symmetric part of the normal contact tangent `-dFn/d(u, v)` of every candidate
/// node (friction, which makes the Jacobian non-symmetric, is left out: it does no work
/// in a static perturbation about the axis of the hole).
fn add_contact_tangent(problem: &Problem, contacts: &[NodeContact], k: &mut BandMatrix) {
    for (node, c) in contacts.iter().enumerate() {
        if !problem.candidates[node] {
            continue;
        }
        let idx = |a: usize| problem.dofs.free_index[6 * node + a];
        for a in 0..2 {
            for b in 0..2 {
                if let (Some(i), Some(j)) = (idx(a), idx(b)) {
                    let s = 0.5 * (c.normal_stiffness[a][b] + c.normal_stiffness[b][a]);
                    k.add(i, j, s);
                }
            }
        }
    }
}

/// The number of negative eigenvalues of a symmetric band matrix (Sylvester's law on a
/// band LDLᵀ), or `None` when the factorization breaks down or its pivot growth makes
/// the count untrustworthy (see [`inertia_near`] for a count that shifts off such points).
pub fn inertia(a: &BandMatrix) -> Option<usize> {
    let f = a.ldlt().ok()?;
    let growth = f.pivot_growth();
    (growth.is_finite() && growth <= INERTIA_GROWTH * a.max_abs()).then(|| f.negative_count())
}

/// The inertia of `a + s I` for the first small shift `s` (relative to the largest
/// entry, from 0 up) whose factorization is trusted: the count of eigenvalues below `-s`,
/// that is of the clearly negative ones.
pub fn inertia_near(a: &BandMatrix) -> Option<usize> {
    let scale = a.max_abs().max(f64::MIN_POSITIVE);
    [0.0, 1e-12, 1e-10, 1e-9]
        .iter()
        .find_map(|&t| inertia(&shifted(a, t * scale)))
}

fn shifted(a: &BandMatrix, s: f64) -> BandMatrix {
    let mut b = a.clone();
    if s != 0.0 {
        for i in 0..b.size() {
            b.add(i, i, s);
        }
    }
    b
}

/// The lowest eigenvalue of a symmetric band matrix and its eigenvector (unit norm), by
/// bisection on the inertia of `a - s I` (Gershgorin's bound below, `hint` above: a value
/// with at least one eigenvalue below it) and inverse iteration from the positive definite
/// side of the bracket. `None` when no trusted factorization is found.
pub fn lowest_eigenpair(a: &BandMatrix, hint: f64) -> Option<(f64, Vec<f64>)> {
    let n = a.size();
    let b = a.half_bandwidth();
    // Gershgorin: every eigenvalue is above min_i (a_ii - sum_j |a_ij|).
    let mut lo = f64::INFINITY;
    for i in 0..n {
        let off: f64 = (i.saturating_sub(b)..(i + b + 1).min(n))
            .filter(|&j| j != i)
            .map(|j| a.get(i, j).abs())
            .sum();
        lo = lo.min(a.get(i, i) - off);
    }
    let mut hi = hint;
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        return None;
    }
    let count = |s: f64| inertia(&shifted(a, -s));
    // Keep `count(lo) == 0` and `count(hi) >= 1`; stop when the bracket is small against
    // the eigenvalue it holds.
    for _ in 0..200 {
        if hi - lo <= 1e-7 * lo.abs().max(hi.abs()) {
            break;
        }
        let mid = 0.5 * (lo + hi);
        match count(mid) {
            Some(0) => lo = mid,
            Some(_) => hi = mid,
            // An untrusted factorization right at an eigenvalue: step aside.
            None => match count(mid + 1e-3 * (hi - lo)) {
                Some(0) => lo = mid,
                Some(_) => hi = mid,
                None => return None,
            },
        }
    }
    // Inverse iteration with the shift just below the lowest eigenvalue: a - lo I is
    // positive definite (its LDLᵀ is stable) and the lowest mode dominates.
    let scale = lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
    let shift = lo - 1e-6 * scale;
    let f = shifted(a, -shift).ldlt().ok()?;
    let mut x: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    let mut value = hi;
    for _ in 0..60 {
        let norm = crate::linalg::band::dot(&x, &x).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        x.iter_mut().for_each(|v| *v /= norm);
        let mut y = x.clone();
        f.solve_in_place(&mut y);
        let ax = a.mul_vec(&x);
        let rayleigh = crate::linalg::band::dot(&x, &ax);
        let residual: f64 = ax
            .iter()
            .zip(&x)
            .map(|(p, q)| (p - rayleigh * q).powi(2))
            .sum::<f64>()
            .sqrt();
        value = rayleigh;
        x = y;
        if residual <= 1e-8 * scale {
            break;
        }
    }
    let norm = crate::linalg::band::dot(&x, &x).sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return None;
    }
    x.iter_mut().for_each(|v| *v /= norm);
    Some((value, x))
}

/// The smallest load factor that makes the tangent singular (MODEL.md §12, the critical
/// WOB): the first `lambda` in `(0, upper]` at which `at(dead + lambda unit)` gains a
/// negative eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CriticalFactor {
    /// Found, to a relative `1e-7`.
    Found(f64),
    /// The tangent has negative eigenvalues already at `lambda = 0`.
    UnstableWithout(usize),
    /// Still positive definite at `upper`.
    NoneBelow(f64),
    /// No trusted inertia at some `lambda` of the search.
    Undetermined,
}

/// Relative precision of the critical load factor.
const CRITICAL_PRECISION: f64 = 1e-7;

/// [`CriticalFactor`] by bisection on the inertia (each count is one band LDLᵀ).
pub fn critical_factor(
    tangent: &StaticTangent,
    dead: &[f64],
    unit: &[f64],
    upper: f64,
) -> CriticalFactor {
    let count = |lambda: f64| {
        let axial: Vec<f64> = dead.iter().zip(unit).map(|(d, u)| d + lambda * u).collect();
        inertia_near(&tangent.at(&axial))
    };
    match count(0.0) {
        None => return CriticalFactor::Undetermined,
        Some(0) => {}
        Some(c) => return CriticalFactor::UnstableWithout(c),
    }
    match count(upper) {
        None => return CriticalFactor::Undetermined,
        Some(0) => return CriticalFactor::NoneBelow(upper),
        Some(_) => {}
    }
    let (mut lo, mut hi) = (0.0, upper);
    while hi - lo > CRITICAL_PRECISION * hi {
        let mid = 0.5 * (lo + hi);
        match count(mid) {
            Some(0) => lo = mid,
            Some(_) => hi = mid,
            None => return CriticalFactor::Undetermined,
        }
    }
    CriticalFactor::Found(0.5 * (lo + hi))
}

/// The first `count` load factors in `(0, upper]` at which `at(dead + lambda unit)`
/// becomes singular (the `j`-th: where its inertia reaches `j`), ascending; fewer when
/// the range holds fewer, empty when the tangent is not positive definite at 0 or a count
/// is not trusted. The buckling loads of the higher modes, for checks of which mode
/// buckles first.
pub fn critical_factors(
    tangent: &StaticTangent,
    dead: &[f64],
    unit: &[f64],
    upper: f64,
    count: usize,
) -> Vec<f64> {
    let inertia_at = |lambda: f64| {
        let axial: Vec<f64> = dead.iter().zip(unit).map(|(d, u)| d + lambda * u).collect();
        inertia_near(&tangent.at(&axial))
    };
    if inertia_at(0.0) != Some(0) {
        return Vec::new();
    }
    let Some(top) = inertia_at(upper) else {
        return Vec::new();
    };
    let mut roots = Vec::new();
    for j in 1..=count.min(top) {
        let (mut lo, mut hi) = (roots.last().copied().unwrap_or(0.0) * (1.0 - 1e-12), upper);
        while hi - lo > CRITICAL_PRECISION * hi {
            let mid = 0.5 * (lo + hi);
            match inertia_at(mid) {
                Some(c) if c >= j => hi = mid,
                Some(_) => lo = mid,
                None => return roots,
            }
        }
        roots.push(0.5 * (lo + hi));
    }
    roots
}

/// The eigenvector of the eigenvalue of `a` nearest zero (inverse iteration with no
/// shift, unit norm): the buckling mode of a tangent taken at its critical load.
pub fn null_vector(a: &BandMatrix) -> Option<Vec<f64>> {
    let f = a.ldlt().ok()?;
    let n = a.size();
    let mut x: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    for _ in 0..30 {
        f.solve_in_place(&mut x);
        let norm = crate::linalg::band::dot(&x, &x).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        x.iter_mut().for_each(|v| *v /= norm);
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `tridiag(-1, 2 + c, -1)` of size n: eigenvalues `c + 2 - 2 cos(k pi / (n + 1))`.
    fn chain(n: usize, c: f64) -> BandMatrix {
        let mut k = BandMatrix::zeros(n, 1);
        for i in 0..n {
            k.add(i, i, 2.0 + c);
            if i + 1 < n {
                k.add(i, i + 1, -1.0);
                k.add(i + 1, i, -1.0);
            }
        }
        k
    }

    #[test]
    fn inertia_counts_the_negative_eigenvalues() {
        let n = 50;
        let c = -0.5;
        let exact = (1..=n)
            .filter(|&k| {
                c + 2.0 - 2.0 * (k as f64 * std::f64::consts::PI / (n as f64 + 1.0)).cos() < 0.0
            })
            .count();
        assert!(exact > 0);
        assert_eq!(inertia_near(&chain(n, c)), Some(exact));
        assert_eq!(inertia(&chain(n, 0.1)), Some(0));
    }

    #[test]
    fn lowest_eigenpair_of_an_indefinite_chain() {
        let n = 80;
        let c = -0.3;
        let exact = c + 2.0 - 2.0 * (std::f64::consts::PI / (n as f64 + 1.0)).cos();
        let (value, x) = lowest_eigenpair(&chain(n, c), 0.0).expect("eigenpair");
        assert!((value - exact).abs() < 1e-9, "{value} vs {exact}");
        // The lowest mode is a half sine: one sign throughout.
        let first = x[n / 2].signum();
        assert!(x.iter().all(|v| v * first > 0.0));
    }
}
