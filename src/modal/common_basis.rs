//! The common basis of speed-dependent loads (docs/speed-dependent-loads.md): the modal
//! bases of the load knots (each prestressed by its own statics) put together, made
//! M-orthonormal, and rotated to the Ritz vectors of the first knot's `sym(K1)`, so that
//! every speed is reduced on the same coordinates (tracking and MAC unchanged) and the
//! basis reads as the first knot's modes (its eigenvalues, kinds and `c_eta`).

use crate::linalg::band::dot;
use crate::linalg::projection::RowBasis;
use crate::modal::basis::ModalBasis;
use crate::modal::kind::EnergySplit;
use crate::modal::system::SystemMatrices;
use crate::Model;
use faer::{Mat, Side};

/// A knot's mode whose part M-orthogonal to the vectors already kept has an M-norm below
/// this fraction of its own (the modes are M-normalized) is dropped: such a part is the
/// small difference of two knots' nearly equal modes, and it carries the knots' round-off
/// (the statics at its floor: contact forces 3e-7 apart between two inputs an ulp apart)
/// amplified by the inverse of its size. Kept down to 1e-6, those parts moved Ritz values
/// and critical speeds by 1e-6 to 6e-5 between such twins (issue 26); at 5e-3 they agree
/// to 1e-8, and a knot's mode, left out of the span by at most 5e-3, keeps its frequency
/// to 1.7e-4 (second order; docs/speed-dependent-loads.md, "Continuity in the loads").
pub const DEPENDENCE_TOLERANCE: f64 = 5e-3;

/// The common basis of the knots' `bases` (the first knot's first), on the first knot's
/// matrices `first` (the mass matrix does not depend on the loads). Rigid-body modes are
/// the caller's to exclude (every basis here is elastic).
pub fn common_basis(
    model: &Model,
    first: &SystemMatrices,
    bases: &[&ModalBasis],
) -> Result<ModalBasis, String> {
    let mass = &first.mass;
    // Modified Gram–Schmidt in the M inner product, twice per vector ("twice is enough").
    let mut kept: Vec<Vec<f64>> = Vec::new();
    let mut kept_mass: Vec<Vec<f64>> = Vec::new();
    for v in bases.iter().flat_map(|b| b.vectors.iter()) {
        let start = dot(v, &mass.mul_vec(v)).max(0.0).sqrt();
        if start == 0.0 {
            continue;
        }
        let mut w = v.clone();
        for _ in 0..2 {
            for (q, mq) in kept.iter().zip(&kept_mass) {
                let c = dot(mq, &w);
                for (x, y) in w.iter_mut().zip(q) {
                    *x -= c * y;
                }
            }
        }
        let mw = mass.mul_vec(&w);
        let norm = dot(&w, &mw).max(0.0).sqrt();
        if norm < DEPENDENCE_TOLERANCE * start {
            continue;
        }
        w.iter_mut().for_each(|x| *x /= norm);
        kept_mass.push(mw.into_iter().map(|x| x / norm).collect());
        kept.push(w);
    }
    let size = kept.len();
    if size == 0 {
        return Err("the knots' modal bases are empty".into());
    }
    // Rayleigh–Ritz on the first knot's sym(K1): k = Qᵀ sym(K1) Q = U Λ Uᵀ.
    let k = RowBasis::new(&kept).project(&first.stiffness.symmetric_part());
    let k = Mat::<f64>::from_fn(size, size, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
    let eig = k
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| format!("the Ritz eigendecomposition failed ({e:?})"))?;
    let eigenvalues: Vec<f64> = (0..size).map(|j| eig.S()[j]).collect();
    if eigenvalues.iter().any(|l| !l.is_finite()) {
        return Err("the Ritz eigenvalues are not finite".into());
    }
    let u = eig.U();
    let n = kept[0].len();
    let vectors: Vec<Vec<f64>> = (0..size)
        .map(|j| {
            let mut phi = vec![0.0; n];
            for (i, q) in kept.iter().enumerate() {
                let c = u[(i, j)];
                for (x, y) in phi.iter_mut().zip(q) {
                    *x += c * y;
                }
            }
            phi
        })
        .collect();
    let energy = EnergySplit::new(model, &vectors);
    let kinds = (0..size)
        .map(|m| energy.classify_basis_mode(m, size))
        .collect();
    let head = bases[0];
    Ok(ModalBasis {
        rigid_modes: Vec::new(),
        rigid: vec![false; size],
        eigenvalues,
        vectors,
        requested: head.requested,
        for_kinds: head.for_kinds,
        kinds,
        energy,
        sturm: head.sturm,
        solver_cycles: bases.iter().map(|b| b.solver_cycles).sum(),
        max_residual: bases.iter().map(|b| b.max_residual).fold(0.0, f64::max),
    })
}
