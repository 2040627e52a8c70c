//! The row-pivoted LU of a band matrix, real or complex: one kernel ([`factor`]) for the
//! Newton steps of the statics (`K − ∂F/∂d`, the contact terms added to the rows as they
//! are filled) and the dynamic stiffness `−ω² M + iω C + K` of the forced response
//! (MODEL.md §12; the matrices combined row by row, [`super::terms`]).
//!
//! Row `i` of the factorization holds columns `i − kl ..= i + kl + ku` (room for the fill
//! of partial pivoting inside the band), and each row's last possibly non-zero column is
//! tracked so that the eliminations skip the zeros beyond it. The cost is
//! `O(n kl (kl + 1))` multiply-adds when no row is exchanged, `O(n kl (2 kl + 1))` at worst.

use super::scalar::{Eliminate, Scalar, Simd, Step};
use super::{BandMatrix, FactorError};

/// Row-pivoted LU of a band matrix.
#[derive(Debug, Clone)]
pub struct BandLu<T = f64> {
    pub(super) n: usize,
    pub(super) kl: usize,
    pub(super) ku: usize,
    /// The factorization's working rows (see [`factor`]) and a copy of the pivot row:
    /// kept for the next factorization.
    ring: Vec<f64>,
    scratch: Vec<f64>,
    pub(super) pivots: Vec<usize>,
    pub(super) multipliers: Vec<T>,
    row_end: Vec<usize>,
    /// Row `k` of `U`, columns `k ..= row_end[k]`: `u[u_start[k]..u_start[k + 1]]`.
    pub(super) u: Vec<T>,
    u_start: Vec<usize>,
}

/// How a factorization reads its matrix ([`factor`]).
pub(super) struct Rows<E, F> {
    /// The largest diagonal entry's size (the scale of the singularity test).
    pub scale: f64,
    /// `end(i)`: the last column of row `i` that may be non-zero (`i + kl` at most).
    pub end: E,
    /// `fill(i, row)` writes row `i` (`2 kl + 1` entries a plane, columns
    /// `i − kl ..= i + kl`; the planes `w` apart, `row` holding all of them), called in
    /// row order just before the elimination first reads that row.
    pub fill: F,
}

/// The row-pivoted LU of an `n × n` matrix of half-bandwidth `kl` whose rows `rows`
/// gives, with threshold partial pivoting: row `k` stays the pivot row unless its
/// diagonal entry is below `threshold` times the largest entry of the column below it
/// (`threshold = 1`: plain partial pivoting; 0.1, as sparse LU codes use, bounds each
/// step's growth by 11 instead of 2 and exchanges far fewer rows, each of which widens
/// the band of `U`). `spare`: the storage of a previous factorization, used when the
/// shape agrees (no allocation). Each of `rhs` goes through the forward substitution of
/// [`BandLu::solve_in_place`] as the elimination goes (the same operations, while the
/// multipliers are in the cache); [`BandLu::back_substitute`] finishes it.
///
/// The rows being eliminated, `k ..= k + kl` at step `k`, live in a ring of `kl + 1`
/// rows or more (a power of two: row `i` in slot `i & (slots - 1)`, `T::PLANES` planes of
/// columns `i - kl ..= i + kl + ku`), which stays in the cache; each row of `U` is
/// copied out, packed, when its step is done. The fill columns of a slot are not
/// cleared: a row's columns past its last non-zero one are zeroed when an exchange
/// first pushes the edge there (rarely: only pivoting does).
pub(super) fn factor<T: Scalar>(
    simd: Simd,
    n: usize,
    kl: usize,
    threshold: f64,
    spare: Option<BandLu<T>>,
    rows: Rows<impl Fn(usize) -> usize, impl FnMut(usize, &mut [f64])>,
    rhs: &mut [&mut [T]],
) -> Result<BandLu<T>, FactorError> {
    let Rows {
        scale,
        end,
        mut fill,
    } = rows;
    let ku = kl;
    let w = 2 * kl + ku + 1;
    let planes = T::PLANES;
    let slot = planes * w;
    let slots = (kl + 1).next_power_of_two();
    let mask = slots - 1;
    let mut lu = BandLu::storage(spare, n, kl, slots);
    let BandLu {
        ring,
        scratch,
        pivots,
        multipliers,
        row_end,
        u,
        u_start,
        ..
    } = &mut lu;
    for (i, e) in row_end.iter_mut().enumerate() {
        *e = end(i);
    }
    u.clear();
    u_start.clear();
    // Row i's column j (first plane).
    let at = |i: usize, j: usize| (i & mask) * slot + (j + kl - i);
    let size = |ring: &[f64], i: usize, j: usize| T::read(&ring[at(i, j)..], w, 0).size();
    let scale = scale.max(f64::MIN_POSITIVE);
    let mut filled = 0;
    for k in 0..n {
        let last_row = (k + kl).min(n - 1);
        while filled <= last_row {
            let base = (filled & mask) * slot;
            fill(filled, &mut ring[base..base + slot]);
            filled += 1;
        }
        let (p, best) = choose_pivot(k, last_row, threshold, |i| size(ring, i, k));
        pivots[k] = p;
        if best == 0.0 || !best.is_finite() || best < 1e-300 * scale {
            return Err(FactorError::Singular {
                row: k,
                pivot: best,
            });
        }
        if p != k {
            // Columns k ..= k + kl + ku of rows k and p (different slots).
            let len = (k + kl + ku).min(n - 1) - k + 1;
            swap_rows(ring, at(k, k), at(p, k), len, planes, w);
            row_end.swap(k, p);
        }
        let end_k = row_end[k].max(k);
        let used = end_k - k + 1;
        // Row k is final: packed into `u`, and into `scratch` for the elimination.
        let rk = at(k, k);
        u_start.push(u.len());
        for plane in 0..planes {
            let o = plane * w;
            scratch[o..o + used].copy_from_slice(&ring[rk + o..rk + o + used]);
        }
        u.extend((0..used).map(|j| T::read(scratch, w, j)));
        let step = Step {
            k,
            kl,
            w,
            mask,
            end_k,
            last_row,
        };
        let m = &mut multipliers[k * kl..(k + 1) * kl];
        simd.run(Eliminate {
            step: &step,
            pivot_row: scratch,
            ring,
            row_end,
            multipliers: m,
        });
        for x in rhs.iter_mut() {
            forward_step(x, k, p, &m[..last_row - k]);
        }
    }
    u_start.push(u.len());
    Ok(lu)
}

/// The pivot of column `k` among the rows `k ..= last_row` whose sizes `size(i)` gives,
/// with threshold partial pivoting ([`factor`]): the row and its size.
fn choose_pivot(
    k: usize,
    last_row: usize,
    threshold: f64,
    size: impl Fn(usize) -> f64,
) -> (usize, f64) {
    let diagonal = size(k);
    let mut p = k;
    let mut best = diagonal;
    for i in k + 1..=last_row {
        let v = size(i);
        if v > best {
            best = v;
            p = i;
        }
    }
    if diagonal >= threshold * best && diagonal > 0.0 {
        p = k;
        best = diagonal;
    }
    (p, best)
}

/// Exchanges `len` columns of two working rows that start at `a` and `b` in the ring
/// (different slots), plane by plane (`w` apart).
fn swap_rows(ring: &mut [f64], a: usize, b: usize, len: usize, planes: usize, w: usize) {
    let (low, high) = (a.min(b), a.max(b));
    let (head, tail) = ring.split_at_mut(high);
    for plane in 0..planes {
        let o = plane * w;
        head[low + o..low + o + len].swap_with_slice(&mut tail[o..o + len]);
    }
}

/// Step `k` of the forward substitution `L y = P x` in place: the exchange of rows `k`
/// and `p`, then row `k`'s multipliers `m` (rows `k + 1 ..`) applied.
#[inline]
fn forward_step<T: Scalar>(x: &mut [T], k: usize, p: usize, m: &[T]) {
    if p != k {
        x.swap(k, p);
    }
    let xk = x[k];
    if xk != T::ZERO && !m.is_empty() {
        for (xi, m) in x[k + 1..=k + m.len()].iter_mut().zip(m) {
            *xi -= *m * xk;
        }
    }
}

impl<T: Scalar> BandLu<T> {
    /// The storage of an LU of `n` rows and half-bandwidth `kl` with a ring of `slots`
    /// working rows ([`factor`]): `spare`'s when its shape agrees.
    fn storage(spare: Option<BandLu<T>>, n: usize, kl: usize, slots: usize) -> BandLu<T> {
        let ku = kl;
        match spare {
            Some(lu) if lu.n == n && lu.kl == kl && lu.ku == ku => lu,
            _ => {
                let slot = T::PLANES * (2 * kl + ku + 1);
                BandLu {
                    n,
                    kl,
                    ku,
                    ring: vec![0.0; slots * slot],
                    scratch: vec![0.0; slot],
                    pivots: vec![0usize; n],
                    multipliers: vec![T::ZERO; n * kl],
                    row_end: vec![0usize; n],
                    u: Vec::with_capacity(n * (kl + 1)),
                    u_start: Vec::with_capacity(n + 1),
                }
            }
        }
    }

    /// Solves `A x = rhs` in place.
    pub fn solve_in_place(&self, x: &mut [T]) {
        let (n, kl) = (self.n, self.kl);
        for k in 0..n {
            let end = (k + kl).min(n - 1);
            forward_step(
                x,
                k,
                self.pivots[k],
                &self.multipliers[k * kl..k * kl + (end - k)],
            );
        }
        self.back_substitute(x);
    }

    /// The second half of [`BandLu::solve_in_place`]: `U x = y` in place, for a `y`
    /// forward-substituted already (by [`BandLu::factor_terms`]).
    pub fn back_substitute(&self, x: &mut [T]) {
        for k in (0..self.n).rev() {
            let row = &self.u[self.u_start[k]..self.u_start[k + 1]];
            let s = T::minus_dot(x[k], &row[1..], &x[k + 1..]);
            x[k] = s / row[0];
        }
    }
}

impl BandMatrix<f64> {
    /// LU with partial pivoting (rows), for non-symmetric band matrices.
    pub fn lu(&self) -> Result<BandLu, FactorError> {
        self.lu_plus(&[], None)
    }

    /// LU of `A + E`, where `E` has the entries `additions` (row, column, value; inside
    /// the band; a position given twice gets both, in the order given), in the storage of
    /// a previous factorization `spare` of the same shape if given. A Newton loop
    /// factorizes `K - dF/dd` at every iteration this way with no allocation and no copy
    /// of `K`: the additions are made to each row as the factorization fills it.
    pub fn lu_plus(
        &self,
        additions: &[(usize, usize, f64)],
        spare: Option<BandLu>,
    ) -> Result<BandLu, FactorError> {
        let (n, b) = (self.n, self.half_bandwidth);
        let bw = 2 * b + 1;
        for &(i, j, _) in additions {
            assert!(
                i < n && j < n && j + b >= i && j <= i + b,
                "entry ({i}, {j}) outside the band"
            );
        }
        // The additions by row, each row's in the order given (a counting sort).
        let mut first = vec![0usize; n + 1];
        for &(i, _, _) in additions {
            first[i + 1] += 1;
        }
        for i in 0..n {
            first[i + 1] += first[i];
        }
        let mut by_row = vec![(0usize, 0.0f64); additions.len()];
        let mut next = first.clone();
        for &(i, j, value) in additions {
            by_row[next[i]] = (j + b - i, value);
            next[i] += 1;
        }
        // The scale of A + E for the singularity test: its largest diagonal entry.
        let scale = (0..n)
            .map(|i| {
                let mut d = self.data[i * bw + b];
                for &(offset, value) in &by_row[first[i]..first[i + 1]] {
                    if offset == b {
                        d += value;
                    }
                }
                d.abs()
            })
            .fold(0.0, f64::max);
        let rows = Rows {
            scale,
            end: |i: usize| (i + b).min(n - 1),
            fill: |i: usize, row: &mut [f64]| {
                row[..bw].copy_from_slice(&self.data[i * bw..(i + 1) * bw]);
                for &(offset, value) in &by_row[first[i]..first[i + 1]] {
                    row[offset] += value;
                }
            },
        };
        factor(Simd::detect(), n, b, 1.0, spare, rows, &mut [])
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{residual, sample};
    use super::*;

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
    fn additions_are_the_factorization_of_the_sum() {
        // The same entries added to the matrix first, or to its rows as they are filled
        // (a diagonal position twice: both, in order): the same bits.
        let a = sample(70, 4, false, 0.5);
        let additions: Vec<(usize, usize, f64)> = (0..70)
            .flat_map(|i: usize| {
                [
                    (i, i, 0.25 * (i as f64).cos()),
                    (i, i.saturating_sub(2), 0.3),
                ]
            })
            .chain((0..70).map(|i| (i, i, -0.125)))
            .collect();
        let mut sum = a.clone();
        for &(i, j, v) in &additions {
            sum.add(i, j, v);
        }
        let rhs: Vec<f64> = (0..70).map(|i| (i as f64 * 0.4).sin()).collect();
        let (mut x1, mut x2) = (rhs.clone(), rhs.clone());
        sum.lu().expect("factor").solve_in_place(&mut x1);
        a.lu_plus(&additions, None)
            .expect("factor")
            .solve_in_place(&mut x2);
        assert_eq!(x1, x2);
        assert!(residual(&sum, &x1, &rhs) < 1e-9);
    }

    #[test]
    fn the_avx2_kernel_gives_the_bits_of_the_portable_one() {
        let mut a = sample(90, 5, false, 0.0);
        for i in (0..90).step_by(3) {
            let aii = a.get(i, i);
            a.add(i, i, -aii);
        }
        let (n, b) = (90, 5);
        let bw = 2 * b + 1;
        let run = |simd: Simd| {
            let rows = Rows {
                scale: 1.0,
                end: |i: usize| (i + b).min(n - 1),
                fill: |i: usize, row: &mut [f64]| {
                    row[..bw].copy_from_slice(&a.values()[i * bw..(i + 1) * bw])
                },
            };
            factor(simd, n, b, 1.0, None, rows, &mut []).expect("factor")
        };
        let (fast, portable) = (run(Simd::detect()), run(Simd::Portable));
        assert!(fast.pivots.iter().enumerate().any(|(k, &p)| k != p));
        assert_eq!(fast.pivots, portable.pivots);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&fast.u), bits(&portable.u));
        assert_eq!(bits(&fast.multipliers), bits(&portable.multipliers));
    }
}
