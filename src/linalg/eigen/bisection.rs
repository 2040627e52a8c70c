//! The lowest eigenpair of a symmetric band matrix by bisection on its trusted inertia
//! and inverse iteration (the statics' check of an equilibrium's stability and the
//! direction out of an unstable one), and the null vector of a singular one (a buckling
//! mode at its critical load).

use super::inertia::{inertia, shifted};
use crate::linalg::band::{dot, BandMatrix};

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
        let norm = dot(&x, &x).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        x.iter_mut().for_each(|v| *v /= norm);
        let mut y = x.clone();
        f.solve_in_place(&mut y);
        let ax = a.mul_vec(&x);
        let rayleigh = dot(&x, &ax);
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
    let norm = dot(&x, &x).sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return None;
    }
    x.iter_mut().for_each(|v| *v /= norm);
    Some((value, x))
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
        let norm = dot(&x, &x).sqrt();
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
    use crate::linalg::eigen::test_matrices::chain;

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
