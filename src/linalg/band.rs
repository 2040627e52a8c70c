//! Banded matrices in node order and their factorizations.
//!
//! A string is a chain: with the dofs numbered node by node, every element matrix lands in
//! a band of half-width 11 (two nodes × 6 dof), whatever the length of the string. A band
//! LDLᵀ or LU then costs `O(n b²)` with no fill outside the band and no symbolic phase, so
//! a 2000 m string factorizes in well under a millisecond. This beats a general sparse
//! factorization for this structure and needs no ordering.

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
    let mut v = Vec::with_capacity(len);
    v.resize(len, 0.0);
    v
}

/// A square matrix with `half_bandwidth` diagonals on each side of the main one.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix {
    n: usize,
    half_bandwidth: usize,
    /// Row-major: row `i` holds columns `i - b ..= i + b` at offsets `0 ..= 2b`.
    data: Vec<f64>,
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

impl BandMatrix {
    pub fn zeros(n: usize, half_bandwidth: usize) -> BandMatrix {
        BandMatrix {
            n,
            half_bandwidth,
            data: written_zeros(n * (2 * half_bandwidth + 1)),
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
    pub fn values(&self) -> &[f64] {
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
    pub fn copy_from(&mut self, other: &BandMatrix) {
        self.n = other.n;
        self.half_bandwidth = other.half_bandwidth;
        self.data.clone_from(&other.data);
    }

    /// Entry `(i, j)`; zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.index(i, j).map(|k| self.data[k]).unwrap_or(0.0)
    }

    /// Adds `value` at `(i, j)`. Panics outside the band: assembly guarantees it.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        match self.index(i, j) {
            Some(k) => self.data[k] += value,
            None => panic!(
                "entry ({i}, {j}) outside the band of half-width {}",
                self.half_bandwidth
            ),
        }
    }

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

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        self.mul_vec_into(x, &mut y);
        y
    }

    /// `y = A x` into a given buffer (each half of the rows on its own thread for a
    /// large matrix: see [`crate::parallel`]; every entry is computed the same way).
    pub fn mul_vec_into(&self, x: &[f64], y: &mut [f64]) {
        let half = self.n / 2;
        let (top, bottom) = y.split_at_mut(half);
        crate::parallel::pair(
            self.n,
            || self.mul_vec_rows(x, top, 0),
            || self.mul_vec_rows(x, bottom, half),
        );
    }

    /// Rows `first ..` of `A x` (as many as `y` holds).
    fn mul_vec_rows(&self, x: &[f64], y: &mut [f64], first: usize) {
        let b = self.half_bandwidth;
        let w = 2 * b + 1;
        let n = self.n;
        let rows = self.data[first * w..].chunks_exact(w);
        for (i, (yi, row)) in (first..).zip(y.iter_mut().zip(rows)) {
            if i >= b && i + b < n {
                // Interior row: the whole band, no bounds to clip.
                *yi = dot(row, &x[i - b..i + b + 1]);
            } else {
                let j0 = i.saturating_sub(b);
                let j1 = (i + b).min(n - 1);
                *yi = (j0..=j1).map(|j| row[j + b - i] * x[j]).sum();
            }
        }
    }

    /// `Y = A X` for a dense `n × m` block `X` stored row by row (row-major, `x[i m + j]`),
    /// returned the same way. Each output row is a combination of 2b + 1 consecutive
    /// rows of `X`, one contiguous block: the products stream through memory once, and
    /// vectorize along the rows of `X` (the modes), however many columns there are. This
    /// is the kernel of the projections `Phi^T A Phi` on a modal basis.
    pub fn mul_rows(&self, x: &[f64], m: usize) -> Vec<f64> {
        self.mul_rows_of(x, m, 0..self.n)
    }

    /// The rows `rows` of [`BandMatrix::mul_rows`] (`rows.len() × m`, row-major).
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

    /// LDLᵀ of a symmetric band matrix (the lower triangle is read), without pivoting.
    /// Its inertia (the count of negative pivots) is the number of negative eigenvalues
    /// (Sylvester's law), which makes it the Sturm count of `K - sigma M`.
    pub fn ldlt(&self) -> Result<BandLdlt, FactorError> {
        let n = self.n;
        let b = self.half_bandwidth;
        let mut l = vec![0.0; n * b];
        let mut d = vec![0.0; n];
        let mut work = vec![0.0; b];
        let scale = self.max_abs().max(f64::MIN_POSITIVE);
        for i in 0..n {
            let k0 = i.saturating_sub(b);
            // work[k - k0] = L(i, k) d_k for k < i.
            let band_row = &self.data[i * (2 * b + 1)..(i + 1) * (2 * b + 1)];
            for j in k0..i {
                let mut s = band_row[j + b - i];
                let kk0 = k0.max(j.saturating_sub(b));
                if kk0 < j {
                    s -= dot(&work[kk0 - k0..j - k0], &l[j * b + kk0 + b - j..j * b + b]);
                }
                let lij = s / d[j];
                l[i * b + j + b - i] = lij;
                work[j - k0] = lij * d[j];
            }
            let mut di = band_row[b];
            if k0 < i {
                di -= dot(&work[..i - k0], &l[i * b + k0 + b - i..i * b + b]);
            }
            if di == 0.0 || !di.is_finite() || di.abs() < 1e-300 * scale {
                return Err(FactorError::Singular { row: i, pivot: di });
            }
            d[i] = di;
        }
        Ok(BandLdlt { n, b, l, d })
    }

    /// LU with partial pivoting (rows), for non-symmetric band matrices.
    pub fn lu(&self) -> Result<BandLu, FactorError> {
        self.lu_plus(&[], None)
    }

    /// LU of `A + E`, where `E` has the entries `additions` (row, column, value; each
    /// position at most once, inside the band), in the storage of a previous
    /// factorization `spare` of the same shape if given. A Newton loop factorizes
    /// `K - dF/dd` at every iteration this way with no allocation and no copy of `K`.
    pub fn lu_plus(
        &self,
        additions: &[(usize, usize, f64)],
        spare: Option<BandLu>,
    ) -> Result<BandLu, FactorError> {
        let n = self.n;
        let kl = self.half_bandwidth;
        let ku = self.half_bandwidth;
        // Row i holds columns i - kl ..= i + kl + ku (room for the fill of pivoting).
        let w = 2 * kl + ku + 1;
        let (mut a, mut pivots, mut multipliers, mut row_end) = match spare {
            Some(lu) if lu.n == n && lu.kl == kl && lu.ku == ku => {
                (lu.a, lu.pivots, lu.multipliers, lu.row_end)
            }
            _ => (
                vec![0.0; n * w],
                vec![0usize; n],
                vec![0.0; n * kl],
                vec![0usize; n],
            ),
        };
        // Row i of the band holds columns i - b ..= i + b at offsets 0 ..= 2b (zeros
        // outside the matrix), which is where the working row starts too.
        // The fill columns beyond are not cleared: a row's columns past `row_end` are
        // zeroed when an exchange first pushes the edge there (rarely: only pivoting does).
        let bw = 2 * kl + 1;
        for (row, band) in a.chunks_exact_mut(w).zip(self.data.chunks_exact(bw)) {
            row[..bw].copy_from_slice(band);
        }
        let at = |i: usize, j: usize| i * w + (j + kl - i);
        for &(i, j, value) in additions {
            assert!(
                i < n && j < n && j + kl >= i && j <= i + kl,
                "entry ({i}, {j}) outside the band"
            );
            a[at(i, j)] += value;
        }
        // The last column of each row that may be non-zero: the band's edge, pushed out
        // only by row exchanges. The eliminations skip the zeros beyond it (exact: they
        // would subtract zeros), a third of the work of the full fill width.
        for (i, end) in row_end.iter_mut().enumerate() {
            *end = (i + kl).min(n - 1);
        }
        // The scale of A + E for the singularity test: its largest diagonal entry (every
        // multiplier read by a solve is written below).
        let scale = (0..n)
            .map(|i| a[at(i, i)].abs())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let mut p = k;
            let mut best = a[at(k, k)].abs();
            for i in k + 1..=last_row {
                let v = a[at(i, k)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            pivots[k] = p;
            if best == 0.0 || !best.is_finite() || best < 1e-300 * scale {
                return Err(FactorError::Singular {
                    row: k,
                    pivot: best,
                });
            }
            let last_col = (k + kl + ku).min(n - 1);
            let len = last_col - k + 1;
            if p != k {
                let (head, tail) = a.split_at_mut(p * w);
                let row_k = &mut head[k * w + kl..k * w + kl + len];
                let off = k + kl - p;
                let row_p = &mut tail[off..off + len];
                row_k.swap_with_slice(row_p);
                row_end.swap(k, p);
            }
            let end_k = row_end[k].max(k);
            // Row k, columns k ..= end_k: what can be non-zero.
            let used = end_k - k + 1;
            let (head, tail) = a.split_at_mut((k + 1) * w);
            let row_k = &head[k * w + kl..k * w + kl + used];
            let pivot = row_k[0];
            for i in k + 1..=last_row {
                // Row i, columns k ..= end_k, as a contiguous slice.
                let off = (i - k - 1) * w + (k + kl - i);
                let row_i = &mut tail[off..off + used];
                if row_end[i] < end_k {
                    // Columns past the row's edge: not yet written in this factorization.
                    row_i[row_end[i] + 1 - k..].fill(0.0);
                }
                let m = row_i[0] / pivot;
                multipliers[k * kl + (i - k - 1)] = m;
                row_i[0] = 0.0;
                if m != 0.0 {
                    for (x, y) in row_i[1..].iter_mut().zip(&row_k[1..]) {
                        *x -= m * y;
                    }
                    row_end[i] = row_end[i].max(end_k);
                }
            }
        }
        Ok(BandLu {
            n,
            kl,
            ku,
            a,
            pivots,
            multipliers,
            row_end,
        })
    }
}

/// `base + sum_e c_e G_e` for fixed sparse matrices `G_e` (an element's geometric
/// stiffness per unit axial force) and coefficients `c_e` that change at every Newton
/// iteration: the positions of the entries in the band are found once, and each sum is a
/// copy of `base` and a stream of multiply-adds, each half of the rows on its own thread.
#[derive(Debug, Clone)]
pub struct ScaledSum {
    n: usize,
    half_bandwidth: usize,
    /// For each half of the rows: (position in the half's data, coefficient, value), in
    /// the order the entries were given.
    halves: [Vec<(u32, u32, f64)>; 2],
    /// The first row of the second half.
    split: usize,
}

impl ScaledSum {
    /// `entries`: (row, column, coefficient index, value), all inside the band of a
    /// matrix shaped like `shape`.
    pub fn new(
        shape: &BandMatrix,
        entries: impl Iterator<Item = (usize, usize, usize, f64)>,
    ) -> ScaledSum {
        let split = shape.n / 2;
        let w = 2 * shape.half_bandwidth + 1;
        let mut halves: [Vec<(u32, u32, f64)>; 2] = [Vec::new(), Vec::new()];
        for (i, j, c, value) in entries {
            let Some(at) = shape.index(i, j) else {
                panic!(
                    "entry ({i}, {j}) outside the band of half-width {}",
                    shape.half_bandwidth
                );
            };
            let (half, offset) = if i < split { (0, 0) } else { (1, split * w) };
            // 32 bits hold a position in half a band of up to 370 million dofs (a string
            // of 60 000 km at 1 m elements, terabytes of matrices): kept small, as these
            // lists are streamed at every iteration.
            halves[half].push(((at - offset) as u32, c as u32, value));
        }
        ScaledSum {
            n: shape.n,
            half_bandwidth: shape.half_bandwidth,
            halves,
            split,
        }
    }

    /// `out = base + sum_e c_e G_e`.
    pub fn evaluate(&self, base: &BandMatrix, coefficients: &[f64], out: &mut BandMatrix) {
        assert!(base.n == self.n && base.half_bandwidth == self.half_bandwidth);
        out.n = self.n;
        out.half_bandwidth = self.half_bandwidth;
        out.data.resize(base.data.len(), 0.0);
        let at = self.split * (2 * self.half_bandwidth + 1);
        let (top, bottom) = out.data.split_at_mut(at);
        let (base_top, base_bottom) = base.data.split_at(at);
        let fill = |data: &mut [f64], base: &[f64], entries: &[(u32, u32, f64)]| {
            data.copy_from_slice(base);
            for &(k, c, value) in entries {
                data[k as usize] += coefficients[c as usize] * value;
            }
        };
        crate::parallel::pair(
            self.n,
            || fill(top, base_top, &self.halves[0]),
            || fill(bottom, base_bottom, &self.halves[1]),
        );
    }
}

/// `A = L D L^T` of a symmetric band matrix.
#[derive(Debug, Clone)]
pub struct BandLdlt {
    n: usize,
    b: usize,
    /// Row `i`: `L(i, k)` for `k = i-b .. i-1` at offsets `k + b - i` (contiguous).
    l: Vec<f64>,
    d: Vec<f64>,
}

impl BandLdlt {
    /// Number of negative pivots = number of negative eigenvalues of the matrix.
    pub fn negative_count(&self) -> usize {
        self.d.iter().filter(|&&x| x < 0.0).count()
    }

    /// Pivot growth: `max_i sum_k L_ik² |d_k|` (`L_ii = 1`), the largest diagonal entry
    /// of `|L| |D| |L|ᵀ`, which bounds all its entries. It equals the largest diagonal
    /// entry of `A` for a positive definite `A`; a large value flags an unstable
    /// factorization of an indefinite one.
    pub fn pivot_growth(&self) -> f64 {
        let b = self.b;
        (0..self.n)
            .map(|i| {
                let k0 = i.saturating_sub(b);
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                row.iter()
                    .zip(&self.d[k0..i])
                    .map(|(l, d)| l * l * d.abs())
                    .sum::<f64>()
                    + self.d[i].abs()
            })
            .fold(0.0, |a: f64, g| if g > a || g.is_nan() { g } else { a })
    }

    /// Solves `A x = rhs` in place.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let k0 = i.saturating_sub(b);
            if k0 < i {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                x[i] -= dot(row, &x[k0..i]);
            }
        }
        for (xi, di) in x.iter_mut().zip(&self.d) {
            *xi /= di;
        }
        for i in (0..n).rev() {
            let k0 = i.saturating_sub(b);
            let xi = x[i];
            if k0 < i && xi != 0.0 {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                for (xk, lk) in x[k0..i].iter_mut().zip(row) {
                    *xk -= lk * xi;
                }
            }
        }
    }
}

impl BandLdlt {
    /// Solves `A x = rhs` for several right-hand sides at once. The substitutions are
    /// sequential in the row index; interleaving the right-hand sides gives the processor
    /// independent chains to work on.
    /// Two or more right-hand sides of a large matrix are split in two groups, one per
    /// thread (each solved exactly as alone).
    pub fn solve_many(&self, xs: &mut [Vec<f64>]) {
        if xs.len() >= 2 {
            let (first, second) = xs.split_at_mut(xs.len() / 2);
            crate::parallel::pair(
                self.n,
                || self.solve_group(first),
                || self.solve_group(second),
            );
        } else {
            self.solve_group(xs);
        }
    }

    fn solve_group(&self, xs: &mut [Vec<f64>]) {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let k0 = i.saturating_sub(b);
            if k0 < i {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                for x in xs.iter_mut() {
                    x[i] -= dot(row, &x[k0..i]);
                }
            }
        }
        for x in xs.iter_mut() {
            for (xi, di) in x.iter_mut().zip(&self.d) {
                *xi /= di;
            }
        }
        for i in (0..n).rev() {
            let k0 = i.saturating_sub(b);
            if k0 < i {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                for x in xs.iter_mut() {
                    let xi = x[i];
                    if xi != 0.0 {
                        for (xk, lk) in x[k0..i].iter_mut().zip(row) {
                            *xk -= lk * xi;
                        }
                    }
                }
            }
        }
    }
}

/// Row-pivoted LU of a band matrix.
#[derive(Debug, Clone)]
pub struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    a: Vec<f64>,
    pivots: Vec<usize>,
    multipliers: Vec<f64>,
    /// Last column of each row of `U` that may be non-zero.
    row_end: Vec<usize>,
}

impl BandLu {
    /// Solves `A x = rhs` in place.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let w = 2 * kl + ku + 1;
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                x.swap(k, p);
            }
            let xk = x[k];
            let end = (k + kl).min(n - 1);
            if xk != 0.0 && end > k {
                let multipliers = &self.multipliers[k * kl..k * kl + (end - k)];
                for (xi, m) in x[k + 1..=end].iter_mut().zip(multipliers) {
                    *xi -= m * xk;
                }
            }
        }
        for k in (0..n).rev() {
            let end = self.row_end[k];
            debug_assert!(end <= (k + kl + ku).min(n - 1));
            let row = &self.a[k * w + kl..k * w + kl + (end - k) + 1];
            let s = x[k]
                - if end > k {
                    dot(&row[1..], &x[k + 1..=end])
                } else {
                    0.0
                };
            x[k] = s / row[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random band matrix.
    fn sample(n: usize, b: usize, symmetric: bool, shift: f64) -> BandMatrix {
        let mut a = BandMatrix::zeros(n, b);
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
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

    fn residual(a: &BandMatrix, x: &[f64], rhs: &[f64]) -> f64 {
        let ax = a.mul_vec(x);
        ax.iter()
            .zip(rhs)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn ldlt_solves_and_counts_negative_eigenvalues() {
        let a = sample(60, 5, true, 0.0);
        let f = a.ldlt().expect("factor");
        let rhs: Vec<f64> = (0..60).map(|i| (i as f64).sin()).collect();
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        assert!(residual(&a, &x, &rhs) < 1e-9);
        // Inertia against a dense symmetric eigensolver.
        let dense = faer::Mat::<f64>::from_fn(60, 60, |i, j| a.get(i, j));
        let eig = dense
            .self_adjoint_eigenvalues(faer::Side::Lower)
            .expect("eigen");
        let negatives = eig.iter().filter(|&&v| v < 0.0).count();
        assert_eq!(f.negative_count(), negatives);
    }

    #[test]
    fn block_products_and_solves_equal_the_single_ones() {
        let a = sample(50, 4, true, 6.0);
        let f = a.ldlt().expect("factor");
        let xs: Vec<Vec<f64>> = (0..3)
            .map(|r| (0..50).map(|i| ((i * (r + 2)) as f64).sin()).collect())
            .collect();
        let refs: Vec<&[f64]> = xs.iter().map(|x| &x[..]).collect();
        let products = a.mul_vecs(&refs);
        let mut solved = xs.clone();
        f.solve_many(&mut solved);
        for (r, x) in xs.iter().enumerate() {
            assert_eq!(products[r], a.mul_vec(x));
            let mut single = x.clone();
            f.solve_in_place(&mut single);
            assert_eq!(solved[r], single);
        }
    }

    #[test]
    fn lu_solves_a_nonsymmetric_band_system_that_needs_pivoting() {
        let mut a = sample(80, 4, false, 0.0);
        // A zero leading pivot forces a row exchange.
        let a00 = a.get(0, 0);
        a.add(0, 0, -a00);
        let f = a.lu().expect("factor");
        let rhs: Vec<f64> = (0..80).map(|i| 1.0 + (i as f64 * 0.3).cos()).collect();
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        assert!(residual(&a, &x, &rhs) < 1e-9, "{}", residual(&a, &x, &rhs));
    }

    #[test]
    fn lu_reused_storage_and_pivoting_fill_give_the_same_solution() {
        // Every row pivots (a zero diagonal), so the fill columns are reached; the second
        // factorization reuses the first one's storage, whose fill columns hold its values.
        let mut a = sample(60, 3, false, 0.0);
        for i in 0..60 {
            let aii = a.get(i, i);
            a.add(i, i, -aii);
        }
        let rhs: Vec<f64> = (0..60).map(|i| (i as f64 * 0.7).sin() + 0.5).collect();
        let first = a.lu().expect("factor");
        let mut x1 = rhs.clone();
        first.solve_in_place(&mut x1);
        let second = a.lu_plus(&[], Some(first)).expect("factor again");
        let mut x2 = rhs.clone();
        second.solve_in_place(&mut x2);
        assert!(residual(&a, &x1, &rhs) < 1e-9);
        assert_eq!(x1, x2);
    }

    #[test]
    fn scaled_sum_and_split_rows_assemble_what_single_additions_do() {
        let (n, b) = (40, 5);
        let base = sample(n, b, false, 1.0);
        // Entries of three "elements" spread over the whole matrix, across the split.
        let entries: Vec<(usize, usize, usize, f64)> = (0..n)
            .flat_map(|i| {
                (i.saturating_sub(b)..=(i + b).min(n - 1))
                    .filter(move |j| (i + j) % 3 != 0)
                    .map(move |j| (i, j, (i + 2 * j) % 3, 0.1 * (i as f64) - 0.05 * j as f64))
            })
            .collect();
        let coefficients = [2.0, -0.5, 3.25];
        let mut expected = base.clone();
        for &(i, j, c, v) in &entries {
            expected.add(i, j, coefficients[c] * v);
        }
        let sum = ScaledSum::new(&base, entries.iter().copied());
        let mut out = BandMatrix::zeros(1, 1);
        sum.evaluate(&base, &coefficients, &mut out);
        for i in 0..n {
            for j in 0..n {
                assert!(
                    (out.get(i, j) - expected.get(i, j)).abs() < 1e-14,
                    "({i}, {j})"
                );
            }
        }
        // Blocks added to the two halves of the rows, as the parallel assembly does.
        let block = [[1.0, 2.0], [3.0, 4.0]];
        let mut whole = BandMatrix::zeros(n, b);
        let mut halves = BandMatrix::zeros(n, b);
        let split = 20;
        for top in [3, 30] {
            let idx = [Some(top), Some(top + 1)];
            whole.add_block(&idx, &block);
            let (mut upper, mut lower) = halves.split_rows_mut(split);
            if top + 1 < split {
                upper.add_block(&idx, &block);
            } else {
                lower.add_block(&idx, &block);
            }
        }
        assert_eq!(whole, halves);
    }
}
