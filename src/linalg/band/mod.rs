//! Banded matrices in node order and their factorizations.
//!
//! A string is a chain: with the dofs numbered node by node, every element matrix lands in
//! a band of half-width 11 (two nodes × 6 dof), whatever the length of the string. A band
//! LDLᵀ or LU then costs `O(n b²)` with no fill outside the band and no symbolic phase, so
//! a 2000 m string factorizes in well under a millisecond. This beats a general sparse
//! factorization for this structure and needs no ordering.
//!
//! One storage for both scalars ([`Scalar`]: `f64`, and `c64` for the dynamic stiffness
//! of the forced response); the factorizations each have a file: the LDLᵀ of a symmetric
//! matrix and its inertia (`ldlt.rs`), the row-pivoted LU (`lu.rs`, one kernel for both
//! scalars), the complex combination of real matrices factorized row by row as it is
//! formed (`terms.rs`); `scaled_sum.rs` forms the Newton tangent's geometric terms and
//! `scalar.rs` holds what differs between the scalars and the one choice of the SIMD
//! kernels.

mod ldlt;
mod lu;
mod scalar;
mod scaled_sum;
mod terms;

pub use ldlt::BandLdlt;
pub use lu::BandLu;
pub use scalar::{Scalar, Simd};
pub use scaled_sum::ScaledSum;
pub use terms::BandTerms;

use faer::c64;

/// The complex band matrix of the forced response's dynamic stiffness.
pub type ComplexBand = BandMatrix<c64>;
/// Its LU.
pub type ComplexBandLu = BandLu<c64>;

/// `a · b` with eight independent accumulators, so that the sum vectorizes (a plain
/// iterator sum of f64 is sequential: the additions cannot be reassociated).
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let chunks = n / 8;
    for c in 0..chunks {
        let (x, y) = (&a[8 * c..8 * c + 8], &b[8 * c..8 * c + 8]);
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[4]) + (acc[1] + acc[5]) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    for k in 8 * chunks..n {
        s += a[k] * b[k];
    }
    s
}

/// `len` zeros, written. `vec![0.0; len]` asks the allocator for zeroed memory, which
/// on fresh pages maps the shared zero page: the first `+=` then faults twice a page
/// (read, then copy on write), and the second fault flushes the other core's TLB. A band
/// matrix is always accumulated into, so writing the zeros at once (one fault a page,
/// a new mapping, no flush) is cheaper (figures in docs/performance.md).
pub fn written_zeros(len: usize) -> Vec<f64> {
    written(len, 0.0)
}

/// `len` copies of `zero`, written (see [`written_zeros`]).
fn written<T: Clone>(len: usize, zero: T) -> Vec<T> {
    let mut v = Vec::with_capacity(len);
    v.resize(len, zero);
    v
}

/// `max_i (|Re x_i| + |Im x_i|)` (`max_i |x_i|` for real numbers): the size
/// [`Scalar::size`] a vector.
pub fn max_size<T: Scalar>(x: &[T]) -> f64 {
    x.iter().map(|&z| z.size()).fold(0.0, f64::max)
}

/// A square matrix with `half_bandwidth` diagonals on each side of the main one.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix<T = f64> {
    n: usize,
    half_bandwidth: usize,
    /// Row-major: row `i` holds columns `i - b ..= i + b` at offsets `0 ..= 2b`.
    data: Vec<T>,
}

/// Some consecutive rows of a [`BandMatrix`] (see [`BandMatrix::split_rows_mut`]).
pub struct BandRows<'a> {
    data: &'a mut [f64],
    first: usize,
    half_bandwidth: usize,
}

impl BandRows<'_> {
    /// [`BandMatrix::add_block`] for a block whose rows are all in these rows (panics
    /// otherwise: the caller splits the elements by rows).
    pub fn add_block<const N: usize>(&mut self, idx: &[Option<usize>; N], m: &[[f64; N]; N]) {
        add_block_rows(self.data, self.half_bandwidth, self.first, idx, m);
    }
}

/// Adds the block `m` at the global indices `idx` to the rows `first ..` stored in `data`.
fn add_block_rows<const N: usize>(
    data: &mut [f64],
    b: usize,
    first: usize,
    idx: &[Option<usize>; N],
    m: &[[f64; N]; N],
) {
    let w = 2 * b + 1;
    for (i, gi) in idx.iter().enumerate() {
        let Some(gi) = *gi else { continue };
        // Column j of row gi is at (gi - first) * w + j + b - gi.
        let base = (gi - first) * w + b;
        for (j, gj) in idx.iter().enumerate() {
            let Some(gj) = *gj else { continue };
            let v = m[i][j];
            if v != 0.0 {
                assert!(
                    gj + b >= gi && gj <= gi + b,
                    "entry ({gi}, {gj}) outside the band"
                );
                data[base + gj - gi] += v;
            }
        }
    }
}

/// Failure of a band factorization.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FactorError {
    #[error("the matrix is singular at row {row} (pivot {pivot:e})")]
    Singular { row: usize, pivot: f64 },
}

impl<T: Scalar> BandMatrix<T> {
    pub fn zeros(n: usize, half_bandwidth: usize) -> BandMatrix<T> {
        BandMatrix {
            n,
            half_bandwidth,
            data: written(n * (2 * half_bandwidth + 1), T::ZERO),
        }
    }

    pub fn size(&self) -> usize {
        self.n
    }

    pub fn half_bandwidth(&self) -> usize {
        self.half_bandwidth
    }

    /// The stored band, row-major: row `i` holds columns `i - b ..= i + b` at offsets
    /// `0 ..= 2b` (zeros outside the matrix). Two matrices of one shape store the same
    /// entry at the same offset.
    pub fn values(&self) -> &[T] {
        &self.data
    }

    fn index(&self, i: usize, j: usize) -> Option<usize> {
        let b = self.half_bandwidth;
        if i >= self.n || j >= self.n || j + b < i || j > i + b {
            return None;
        }
        Some(i * (2 * b + 1) + (j + b - i))
    }

    /// Overwrites `self` with `other`, reusing the storage when the shapes agree.
    pub fn copy_from(&mut self, other: &BandMatrix<T>) {
        self.n = other.n;
        self.half_bandwidth = other.half_bandwidth;
        self.data.clone_from(&other.data);
    }

    /// Entry `(i, j)`; zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> T {
        self.index(i, j).map_or(T::ZERO, |k| self.data[k])
    }

    /// Adds `value` at `(i, j)`. Panics outside the band: assembly guarantees it.
    pub fn add(&mut self, i: usize, j: usize, value: T) {
        match self.index(i, j) {
            Some(k) => self.data[k] += value,
            None => panic!(
                "entry ({i}, {j}) outside the band of half-width {}",
                self.half_bandwidth
            ),
        }
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[T]) -> Vec<T> {
        let mut y = vec![T::ZERO; self.n];
        self.mul_vec_into(x, &mut y);
        y
    }

    /// `y = A x` into a given buffer (each half of the rows on its own thread for a
    /// large matrix: see [`crate::parallel`]; every entry is computed the same way).
    pub fn mul_vec_into(&self, x: &[T], y: &mut [T]) {
        let half = self.n / 2;
        let (top, bottom) = y.split_at_mut(half);
        crate::parallel::pair(
            self.n,
            || self.mul_vec_rows(x, top, 0),
            || self.mul_vec_rows(x, bottom, half),
        );
    }

    /// Rows `first ..` of `A x` (as many as `y` holds).
    fn mul_vec_rows(&self, x: &[T], y: &mut [T], first: usize) {
        let b = self.half_bandwidth;
        let w = 2 * b + 1;
        let n = self.n;
        let rows = self.data[first * w..].chunks_exact(w);
        for (i, (yi, row)) in (first..).zip(y.iter_mut().zip(rows)) {
            if i >= b && i + b < n {
                // Interior row: the whole band, no bounds to clip.
                *yi = T::dot(row, &x[i - b..i + b + 1]);
            } else {
                let j0 = i.saturating_sub(b);
                let j1 = (i + b).min(n - 1);
                *yi = (j0..=j1).map(|j| row[j + b - i] * x[j]).sum();
            }
        }
    }
}

impl BandMatrix<f64> {
    /// Adds the square block `m` whose rows and columns go to the global indices `idx`
    /// (`None`: a dropped, constrained dof). Panics outside the band: assembly
    /// guarantees the band.
    pub fn add_block<const N: usize>(&mut self, idx: &[Option<usize>; N], m: &[[f64; N]; N]) {
        add_block_rows(&mut self.data, self.half_bandwidth, 0, idx, m);
    }

    /// The rows `0 .. row` and `row ..` as two parts that can be assembled at the same
    /// time (each keeps all the columns of its rows).
    pub fn split_rows_mut(&mut self, row: usize) -> (BandRows<'_>, BandRows<'_>) {
        let b = self.half_bandwidth;
        let (top, bottom) = self.data.split_at_mut(row * (2 * b + 1));
        (
            BandRows {
                data: top,
                first: 0,
                half_bandwidth: b,
            },
            BandRows {
                data: bottom,
                first: row,
                half_bandwidth: b,
            },
        )
    }
    /// `Y = A X` for a dense `n × m` block `X` stored row by row (row-major, `x[i m + j]`),
    /// returned the same way. Each output row is a combination of 2b + 1 consecutive
    /// rows of `X`, one contiguous block: the products stream through memory once, and
    /// vectorize along the rows of `X` (the modes), however many columns there are. This
    /// is the kernel of the projections `Phi^T A Phi` on a modal basis. Only the rows
    /// `rows` of `Y` are formed (`rows.len() × m`, row-major).
    pub fn mul_rows_of(&self, x: &[f64], m: usize, rows: std::ops::Range<usize>) -> Vec<f64> {
        let b = self.half_bandwidth;
        let w = 2 * b + 1;
        let n = self.n;
        let mut y = written_zeros(rows.len() * m);
        for ((i, row), yi) in self
            .data
            .chunks_exact(w)
            .enumerate()
            .skip(rows.start)
            .take(rows.len())
            .zip(y.chunks_exact_mut(m))
        {
            let j0 = i.saturating_sub(b);
            let j1 = (i + b).min(n - 1);
            for j in j0..=j1 {
                let a = row[j + b - i];
                if a == 0.0 {
                    continue;
                }
                for (yk, xk) in yi.iter_mut().zip(&x[j * m..(j + 1) * m]) {
                    *yk += a * xk;
                }
            }
        }
        y
    }

    /// `A x` for several vectors at once: each band row is read once for all of them
    /// (each half of the rows on its own thread for a large matrix).
    pub fn mul_vecs(&self, xs: &[&[f64]]) -> Vec<Vec<f64>> {
        let n = self.n;
        let mut ys: Vec<Vec<f64>> = xs.iter().map(|_| vec![0.0; n]).collect();
        let half = n / 2;
        let (mut top, mut bottom): (Vec<&mut [f64]>, Vec<&mut [f64]>) =
            ys.iter_mut().map(|y| y.split_at_mut(half)).unzip();
        crate::parallel::pair(
            n,
            || self.mul_vecs_rows(xs, &mut top, 0),
            || self.mul_vecs_rows(xs, &mut bottom, half),
        );
        ys
    }

    /// Rows `first ..` of [`BandMatrix::mul_vecs`] (as many as each `y` holds).
    fn mul_vecs_rows(&self, xs: &[&[f64]], ys: &mut [&mut [f64]], first: usize) {
        let b = self.half_bandwidth;
        let w = 2 * b + 1;
        let n = self.n;
        let count = ys.first().map_or(0, |y| y.len());
        for (r, row) in self.data[first * w..]
            .chunks_exact(w)
            .take(count)
            .enumerate()
        {
            let i = first + r;
            if i >= b && i + b < n {
                for (y, x) in ys.iter_mut().zip(xs) {
                    y[r] = dot(row, &x[i - b..i + b + 1]);
                }
            } else {
                let j0 = i.saturating_sub(b);
                let j1 = (i + b).min(n - 1);
                for (y, x) in ys.iter_mut().zip(xs) {
                    y[r] = (j0..=j1).map(|j| row[j + b - i] * x[j]).sum();
                }
            }
        }
    }

    /// `y = A^T x`.
    pub fn mul_transpose_vec(&self, x: &[f64]) -> Vec<f64> {
        let b = self.half_bandwidth;
        let w = 2 * b + 1;
        let mut y = vec![0.0; self.n];
        for i in 0..self.n {
            let row = &self.data[i * w..(i + 1) * w];
            let j0 = i.saturating_sub(b);
            let j1 = (i + b).min(self.n - 1);
            for j in j0..=j1 {
                y[j] += row[j + b - i] * x[i];
            }
        }
        y
    }

    /// `(A + A^T) / 2`.
    pub fn symmetric_part(&self) -> BandMatrix {
        let mut out = self.clone();
        for i in 0..self.n {
            for j in i.saturating_sub(self.half_bandwidth)..i {
                let s = 0.5 * (self.get(i, j) + self.get(j, i));
                let (a, b) = (out.index(i, j), out.index(j, i));
                if let (Some(a), Some(b)) = (a, b) {
                    out.data[a] = s;
                    out.data[b] = s;
                }
            }
        }
        out
    }

    /// `A + c B` (same shape).
    pub fn plus_scaled(&self, other: &BandMatrix, c: f64) -> BandMatrix {
        assert_eq!(self.n, other.n);
        assert_eq!(self.half_bandwidth, other.half_bandwidth);
        let mut out = self.clone();
        for (a, b) in out.data.iter_mut().zip(&other.data) {
            *a += c * b;
        }
        out
    }

    /// Replaces row and column `i` by those of the identity (a dof held at zero).
    pub fn pin(&mut self, i: usize) {
        let b = self.half_bandwidth;
        for j in i.saturating_sub(b)..=(i + b).min(self.n - 1) {
            let v = if i == j { 1.0 } else { 0.0 };
            if let Some(k) = self.index(i, j) {
                self.data[k] = v;
            }
            if let Some(k) = self.index(j, i) {
                self.data[k] = v;
            }
        }
    }

    /// `x^T A y`.
    pub fn bilinear(&self, x: &[f64], y: &[f64]) -> f64 {
        let ay = self.mul_vec(y);
        dot(x, &ay)
    }

    /// `self += other` (same size; `other`'s band must fit in this one).
    pub fn add_band(&mut self, other: &BandMatrix) {
        let b = other.half_bandwidth;
        for i in 0..other.n {
            for j in i.saturating_sub(b)..(i + b + 1).min(other.n) {
                let v = other.get(i, j);
                if v != 0.0 {
                    self.add(i, j, v);
                }
            }
        }
    }

    /// The matrix of the absolute values of the entries.
    pub fn abs(&self) -> BandMatrix {
        BandMatrix {
            n: self.n,
            half_bandwidth: self.half_bandwidth,
            data: self.data.iter().map(|v| v.abs()).collect(),
        }
    }

    /// Largest absolute entry.
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0f64, |a, &b| a.max(b.abs()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pseudo-random number in `[-0.5, 0.5)` from `seed` (a linear congruential step).
    pub(super) fn uniform(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }

    /// A deterministic pseudo-random band matrix.
    pub(super) fn sample(n: usize, b: usize, symmetric: bool, shift: f64) -> BandMatrix {
        let mut a = BandMatrix::zeros(n, b);
        let mut seed = 12345u64;
        let mut next = || uniform(&mut seed);
        for i in 0..n {
            for j in i.saturating_sub(b)..=(i + b).min(n - 1) {
                if symmetric && j > i {
                    continue;
                }
                let v = next();
                a.add(i, j, v);
                if symmetric && j < i {
                    a.add(j, i, v);
                }
            }
            a.add(i, i, shift);
        }
        a
    }

    pub(super) fn residual(a: &BandMatrix, x: &[f64], rhs: &[f64]) -> f64 {
        let ax = a.mul_vec(x);
        ax.iter()
            .zip(rhs)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    }
}
