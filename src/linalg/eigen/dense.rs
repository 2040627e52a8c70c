//! The dense fallback of the banded eigensolver ([`super::krylov`]): every
//! eigenpair of a small symmetric pencil `K phi = w² M phi`, in the M-orthogonal
//! complement of deflated rigid-body modes.
//!
//! Method: Cholesky `M = L Lᵀ` (faer, dense), then the self-adjoint EVD (faer) of the
//! shift-inverted pencil in those coordinates, `S = Lᵀ P (K - sigma M)^-1 Pᵀ L`, whose
//! eigenvalues are `nu = 1 / (w² - sigma)` (`P` projects off the rigid modes; they get
//! `nu = 0`). The inverse, not `L^-1 K L^-T`, is decomposed because a dense EVD is
//! accurate to rounding of its largest eigenvalue: on `K` that is the axial stiffness,
//! ten decades above the lowest `w²` of a long string, which would lose most of its
//! digits; on the inverse the largest eigenvalues are the wanted ones. `(K - sigma M)^-1`
//! is applied column by column through the band LDLᵀ of the iterative solver. The
//! vectors come back as `phi = L^-T u`. Cost: `O(n³)`, a few seconds at 3000 dofs.

use super::Deflation;
use crate::linalg::band::{dot, BandLdlt, BandMatrix};
use faer::linalg::triangular_solve::solve_upper_triangular_in_place;
use faer::{Mat, Par, Side};

/// The elastic spectrum, ascending, and the first vectors (M-orthonormal).
pub(crate) struct DensePairs {
    /// Every eigenvalue of the complement of the rigid modes, ascending.
    pub values: Vec<f64>,
    /// The vectors of the first `take` of them.
    pub vectors: Vec<Vec<f64>>,
}

/// Every eigenvalue of `(K, M)` in the complement of `deflation`'s modes and the first
/// `take` vectors, from `factor` = the LDLᵀ of `K - shift M` (grounded at shift 0 where
/// rigid modes are deflated), which must be positive definite on that complement.
pub(crate) fn lowest(
    m: &BandMatrix,
    deflation: &Deflation,
    shift: f64,
    factor: &BandLdlt,
    take: usize,
) -> Result<DensePairs, String> {
    let n = m.size();
    let elastic = n.saturating_sub(deflation.modes.len());
    let m_dense = Mat::<f64>::from_fn(n, n, |i, j| m.get(i, j));
    let llt = m_dense
        .llt(Side::Lower)
        .map_err(|e| format!("the mass matrix is not positive definite ({e:?})"))?;
    let l = llt.L();
    // X = P A^-1 Pᵀ L, column by column.
    let mut columns: Vec<Vec<f64>> = (0..n)
        .map(|j| {
            let mut c = l.col(j).iter().copied().collect::<Vec<f64>>();
            deflation.project_load(&mut c);
            c
        })
        .collect();
    factor.solve_many(&mut columns);
    for c in columns.iter_mut() {
        deflation.project(c);
    }
    let x = Mat::<f64>::from_fn(n, n, |i, j| columns[j][i]);
    drop(columns);
    let s = l.transpose() * &x;
    let s = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    let eig = s
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| format!("the symmetric eigendecomposition failed ({e:?})"))?;
    // Largest nu first: the lowest eigenvalues; the rigid modes (nu = 0) last.
    let nu: Vec<f64> = (0..n).rev().map(|i| eig.S()[i]).collect();
    if let Some(bad) = nu[..elastic].iter().find(|&&v| v.is_nan() || v <= 0.0) {
        return Err(format!(
            "a non-positive eigenvalue {bad:e} of the inverted pencil: the shift {shift:e} is not below the spectrum"
        ));
    }
    let values: Vec<f64> = nu[..elastic].iter().map(|&v| shift + 1.0 / v).collect();
    // phi = L^-T u (a triangular solve: `X u / nu` would amplify the rounding of a high
    // mode's u along the low modes by nu_1 / nu).
    let take = take.min(elastic);
    let u = eig.U();
    let mut phis = Mat::<f64>::from_fn(n, take, |i, j| u[(i, n - 1 - j)]);
    solve_upper_triangular_in_place(l.transpose(), phis.as_mut(), Par::Seq);
    let vectors = (0..take)
        .map(|j| {
            let mut phi = phis.col_as_slice(j).to_vec();
            let mphi = m.mul_vec(&phi);
            let norm = dot(&phi, &mphi).max(0.0).sqrt();
            for p in phi.iter_mut() {
                *p /= norm;
            }
            phi
        })
        .collect();
    Ok(DensePairs { values, vectors })
}
