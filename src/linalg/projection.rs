//! Projection of band matrices on a modal basis stored row by row.

use crate::linalg::band::BandMatrix;
use faer::{Mat, MatRef};

/// A modal basis stored row by row (`n × m`, a dof of every mode side by side), the
/// layout in which the band products of the projections stream through contiguous memory
/// (`BandMatrix::mul_rows_of`). Built once for all the projections on the same basis.
pub struct RowBasis {
    rows: usize,
    modes: usize,
    data: Vec<f64>,
}

impl RowBasis {
    pub fn new(phi: &[Vec<f64>]) -> RowBasis {
        let rows = phi.first().map(|p| p.len()).unwrap_or(0);
        let modes = phi.len();
        let mut data = vec![0.0; rows * modes];
        for (row, chunk) in data.chunks_exact_mut(modes.max(1)).enumerate().take(rows) {
            for (x, p) in chunk.iter_mut().zip(phi) {
                *x = p[row];
            }
        }
        RowBasis { rows, modes, data }
    }

    /// Number of modes (columns).
    pub fn modes(&self) -> usize {
        self.modes
    }

    /// The modes' values at free dof `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.modes..(i + 1) * self.modes]
    }

    /// `P[i][j] = phi_i^T A phi_j`: one band product of the whole basis, then one dense
    /// `Phi^T (A Phi)` product, each half of the rows on its own thread (see
    /// [`crate::parallel`]), the two halves' products added.
    pub fn project(&self, a: &BandMatrix) -> Mat<f64> {
        let m = self.modes;
        if m == 0 {
            return Mat::zeros(0, 0);
        }
        let part = |rows: std::ops::Range<usize>| {
            let image = a.mul_rows_of(&self.data, m, rows.clone());
            let basis = MatRef::from_row_major_slice(
                &self.data[rows.start * m..rows.end * m],
                rows.len(),
                m,
            );
            let image = MatRef::from_row_major_slice(&image, rows.len(), m);
            basis.transpose() * image
        };
        let half = self.rows / 2;
        let (top, bottom) =
            crate::parallel::pair(self.rows, || part(0..half), || part(half..self.rows));
        top + bottom
    }
}
