//! Eigenvalues and inertia of symmetric band matrices and pencils: the lowest
//! eigenpairs of `K phi = w² M phi` by block shift-invert Krylov (`krylov.rs`) with its
//! dense fallback (`dense.rs`), both in the complement of deflated rigid modes
//! ([`Deflation`]); the trusted LDLᵀ inertia and the Sturm count (`inertia.rs`); the
//! lowest eigenpair by bisection on the inertia (`bisection.rs`); the critical factor of
//! an affine pencil `K(0) + lambda K1` (`pencil.rs`, the critical WOB).

mod bisection;
mod dense;
mod inertia;
mod krylov;
mod pencil;

pub use bisection::{lowest_eigenpair, null_vector};
pub use inertia::{inertia, inertia_near, trusted, PIVOT_GROWTH};
pub use krylov::{
    lowest_eigenpairs, lowest_eigenpairs_deflated, same_eigenvalue, Eigenpairs, ModalError,
    PAIR_TOLERANCE,
};
pub use pencil::{CriticalFactor, CriticalSearch, Pencil};

use crate::linalg::band::dot;

/// `y += a x`.
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// Rigid-body modes to keep out of the eigensolver (see `rigid`): the operator works in
/// their M-orthogonal complement, where the stiffness is regular.
#[derive(Debug, Clone, Default)]
pub struct Deflation {
    /// M-orthonormal rigid-body modes (free dofs).
    pub modes: Vec<Vec<f64>>,
    /// Their images `M r`.
    pub mass_images: Vec<Vec<f64>>,
    /// Grounding springs `(free dof, stiffness)` that make `K` regular at shift 0
    /// without changing `K^-1 f` for an `f` orthogonal to the modes (up to a rigid motion,
    /// which the projection removes).
    pub grounds: Vec<(usize, f64)>,
}

impl Deflation {
    /// `P x = x - sum_j r_j (M r_j . x)`: the M-orthogonal projection off the rigid modes.
    pub(crate) fn project(&self, x: &mut [f64]) {
        for (r, mr) in self.modes.iter().zip(&self.mass_images) {
            let c = dot(mr, x);
            axpy(x, -c, r);
        }
    }

    /// `P^T f = f - sum_j M r_j (r_j . f)`: a load with no work on the rigid modes
    /// (`P^T M x = M P x`).
    pub(crate) fn project_load(&self, f: &mut [f64]) {
        for (r, mr) in self.modes.iter().zip(&self.mass_images) {
            let c = dot(r, f);
            axpy(f, -c, mr);
        }
    }
}

/// Small matrices with known spectra for the unit tests.
#[cfg(test)]
mod test_matrices {
    use crate::linalg::band::BandMatrix;

    /// `a b` for band matrices (the product's band is the sum of theirs).
    pub(super) fn product(a: &BandMatrix, b: &BandMatrix) -> BandMatrix {
        let n = a.size();
        let w = a.half_bandwidth() + b.half_bandwidth();
        let mut p = BandMatrix::zeros(n, w);
        for i in 0..n {
            for j in i.saturating_sub(w)..(i + w + 1).min(n) {
                let lo = i.max(j).saturating_sub(w);
                let v: f64 = (lo..(i.min(j) + w + 1).min(n))
                    .map(|k| a.get(i, k) * b.get(k, j))
                    .sum();
                if v != 0.0 {
                    p.add(i, j, v);
                }
            }
        }
        p
    }

    /// `tridiag(-1, 2 + c, -1)` of size n: eigenvalues `c + 2 - 2 cos(k pi / (n + 1))`.
    pub(super) fn chain(n: usize, c: f64) -> BandMatrix {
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
}
