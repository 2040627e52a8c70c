//! The inertia of a symmetric band matrix (Sylvester's law on a band LDLᵀ without
//! pivoting, which keeps the band: a pivoted symmetric-indefinite factorization fills
//! it), and when to trust it: the factors are those of a matrix near the one factorized
//! only while their pivot growth `max_i sum_k L_ik² |d_k|` stays below [`PIVOT_GROWTH`]
//! times the largest entry. The statics' stability checks, the Sturm check of the modal
//! basis and the critical-factor search all count through [`trusted`].

use crate::linalg::band::{BandLdlt, BandMatrix};

/// Pivot growth of an LDLᵀ above which its inertia is not trusted, relative to the
/// largest entry of the matrix.
pub const PIVOT_GROWTH: f64 = 1e6;

/// Whether the LDLᵀ `f` of `a` counts `a`'s negative eigenvalues: its pivot growth is
/// finite and below [`PIVOT_GROWTH`] times the largest entry of `a`.
pub fn trusted(f: &BandLdlt, a: &BandMatrix) -> bool {
    let growth = f.pivot_growth();
    growth.is_finite() && growth <= PIVOT_GROWTH * a.max_abs()
}

/// The number of negative eigenvalues of a symmetric band matrix, or `None` when the
/// factorization breaks down or its pivot growth makes the count untrustworthy (see
/// [`inertia_near`] for a count that shifts off such points).
pub fn inertia(a: &BandMatrix) -> Option<usize> {
    trusted_ldlt(a).map(|f| f.negative_count())
}

#[cfg(test)]
thread_local! {
    /// Band LDLᵀ factorizations of [`trusted_ldlt`] on this thread.
    pub(super) static FACTORIZATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// The band LDLᵀ of `a` when its inertia is [`trusted`].
fn trusted_ldlt(a: &BandMatrix) -> Option<BandLdlt> {
    #[cfg(test)]
    FACTORIZATIONS.with(|n| n.set(n.get() + 1));
    let f = a.ldlt().ok()?;
    trusted(&f, a).then_some(f)
}

/// The inertia of `a + s I` for the first small shift `s` (relative to the largest
/// entry, from 0 up) whose factorization is trusted: the count of eigenvalues below `-s`,
/// that is of the clearly negative ones.
pub fn inertia_near(a: &BandMatrix) -> Option<usize> {
    trusted_ldlt_near(a).map(|(f, _)| f.negative_count())
}

/// The trusted LDLᵀ of `a + s I` of [`inertia_near`], with its shift `s`.
pub(super) fn trusted_ldlt_near(a: &BandMatrix) -> Option<(BandLdlt, f64)> {
    let scale = a.max_abs().max(f64::MIN_POSITIVE);
    [0.0, 1e-12, 1e-10, 1e-9].iter().find_map(|&t| {
        let s = t * scale;
        let f = if s == 0.0 {
            trusted_ldlt(a)
        } else {
            trusted_ldlt(&shifted(a, s))
        };
        f.map(|f| (f, s))
    })
}

/// `a + s I`.
pub(super) fn shifted(a: &BandMatrix, s: f64) -> BandMatrix {
    let mut b = a.clone();
    if s != 0.0 {
        for i in 0..b.size() {
            b.add(i, i, s);
        }
    }
    b
}

/// `(s, number of eigenvalues of (K, M) below s)` for a shift `s` inside the gap
/// `(below, above)` between two computed eigenvalues, by the trusted inertia of
/// `K - s M`. A shift where a leading block is nearly singular (a large growth or a zero
/// pivot) is moved within the gap: the midpoint first, then points nearer each end.
/// `None` when no such shift gives a trusted count.
pub(super) fn sturm_count(
    k: &BandMatrix,
    m: &BandMatrix,
    below: f64,
    above: f64,
) -> Option<(f64, usize)> {
    for t in [0.5, 0.3, 0.7, 0.15, 0.85, 0.05, 0.95] {
        let s = below + t * (above - below);
        let a = k.plus_scaled(m, -s);
        let Ok(f) = a.ldlt() else { continue };
        if trusted(&f, &a) {
            return Some((s, f.negative_count()));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::eigen::test_matrices::chain;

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
}
