//! The two scalars of the band matrices, real (`f64`: the static stiffness, the modal
//! pencil) and complex (`c64`: the dynamic stiffness of the forced response), and the one
//! choice of the SIMD kernels for this CPU.
//!
//! The LU kernel ([`super::lu`]) is written once over [`Scalar`]; what differs between
//! the two is the arithmetic of one elimination step and the order of a dot product's
//! additions: the real one sums in eight accumulators (it vectorizes), the complex one
//! in turn; each order is part of the results' bits.

use super::dot;
use faer::c64;
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, Sub, SubAssign};
use std::sync::OnceLock;

/// A scalar of a band matrix.
///
/// The LU keeps the rows it is eliminating in a ring of `f64` (see [`super::lu`]): a
/// value takes [`Scalar::PLANES`] planes of a row of `w` entries there (the real part at
/// `j`, the imaginary part at `w + j`), so that each plane streams through the vector
/// units on its own.
pub trait Scalar:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
    + SubAssign
    + std::iter::Sum
    + 'static
{
    const ZERO: Self;
    /// The `f64` planes of a value in the LU's working rows.
    const PLANES: usize;

    /// The pivot size: `|x|`, or `|re| + |im|` for a complex number (as LAPACK's
    /// `zgbtrf` uses, cheaper than the modulus).
    fn size(self) -> f64;

    /// `a · b`: for `f64` the eight-accumulator [`dot`] (the order the real products have
    /// always summed in), for `c64` the plain sequential sum.
    fn dot(a: &[Self], b: &[Self]) -> Self;

    /// `s − a · b`: for `f64` the subtraction of [`Scalar::dot`], for `c64` each product
    /// subtracted in turn (the orders of the back substitutions of each scalar).
    fn minus_dot(s: Self, a: &[Self], b: &[Self]) -> Self;

    /// Entry `j` of a working row of `w` entries a plane.
    fn read(row: &[f64], w: usize, j: usize) -> Self;

    /// Step `k` of the elimination ([`Step`]): for each row `i` below row `k`,
    /// `m = a_ik / a_kk` into `multipliers[i - k - 1]`, and `row_i -= m row_k` over the
    /// columns `k + 1 ..= end_k`. `pivot_row` holds row `k`'s columns `k ..= end_k`, plane
    /// after plane (`w` apart), `ring` the working rows.
    fn eliminate(
        step: &Step,
        pivot_row: &[f64],
        ring: &mut [f64],
        row_end: &mut [usize],
        multipliers: &mut [Self],
    );
}

/// Where step `k` of the elimination works: rows `k + 1 ..= last_row` (row `i` at slot
/// `i & mask` of the ring, `PLANES` planes of `w` entries a slot) lose their column `k`
/// against row `k`, whose last non-zero column is `end_k`.
pub struct Step {
    pub k: usize,
    pub kl: usize,
    pub w: usize,
    pub mask: usize,
    pub end_k: usize,
    pub last_row: usize,
}

impl Step {
    /// Where row `i`'s column `k` starts in the ring (its first plane).
    #[inline(always)]
    fn offset(&self, i: usize, planes: usize) -> usize {
        (i & self.mask) * planes * self.w + (self.k + self.kl - i)
    }
}

impl Scalar for f64 {
    const ZERO: f64 = 0.0;
    const PLANES: usize = 1;

    #[inline(always)]
    fn size(self) -> f64 {
        self.abs()
    }

    #[inline(always)]
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        dot(a, b)
    }

    #[inline(always)]
    fn minus_dot(s: f64, a: &[f64], b: &[f64]) -> f64 {
        s - dot(a, b)
    }

    #[inline(always)]
    fn read(row: &[f64], _w: usize, j: usize) -> f64 {
        row[j]
    }

    #[inline(always)]
    fn eliminate(
        step: &Step,
        pivot_row: &[f64],
        ring: &mut [f64],
        row_end: &mut [usize],
        multipliers: &mut [f64],
    ) {
        let (k, end_k) = (step.k, step.end_k);
        let used = end_k - k + 1;
        let pivot = pivot_row[0];
        let y = &pivot_row[1..used];
        for i in k + 1..=step.last_row {
            let off = step.offset(i, 1);
            let x = &mut ring[off..off + used];
            if row_end[i] < end_k {
                // Columns past the row's edge: not yet written in this factorization.
                x[row_end[i] + 1 - k..].fill(0.0);
            }
            let m = x[0] / pivot;
            multipliers[i - k - 1] = m;
            x[0] = 0.0;
            if m != 0.0 {
                for (a, b) in x[1..].iter_mut().zip(y) {
                    *a -= m * b;
                }
                row_end[i] = row_end[i].max(end_k);
            }
        }
    }
}

impl Scalar for c64 {
    const ZERO: c64 = c64 { re: 0.0, im: 0.0 };
    const PLANES: usize = 2;

    #[inline(always)]
    fn size(self) -> f64 {
        self.re.abs() + self.im.abs()
    }

    #[inline(always)]
    fn dot(a: &[c64], b: &[c64]) -> c64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }

    #[inline(always)]
    fn minus_dot(s: c64, a: &[c64], b: &[c64]) -> c64 {
        a.iter().zip(b).fold(s, |s, (x, y)| s - x * y)
    }

    #[inline(always)]
    fn read(row: &[f64], w: usize, j: usize) -> c64 {
        c64::new(row[j], row[w + j])
    }

    /// As `*x -= m * y` on complex numbers computes it, on the real and imaginary planes.
    #[inline(always)]
    fn eliminate(
        step: &Step,
        pivot_row: &[f64],
        ring: &mut [f64],
        row_end: &mut [usize],
        multipliers: &mut [c64],
    ) {
        let (k, w, end_k) = (step.k, step.w, step.end_k);
        let used = end_k - k + 1;
        let (kr, ki) = (&pivot_row[..used], &pivot_row[w..w + used]);
        let inverse_pivot = c64::new(kr[0], ki[0]).inv();
        let (kr, ki) = (&kr[1..], &ki[1..]);
        for i in k + 1..=step.last_row {
            let off = step.offset(i, 2);
            let (xr, xi) = ring[off..off + w + used].split_at_mut(w);
            let (xr, xi) = (&mut xr[..used], &mut xi[..used]);
            if row_end[i] < end_k {
                xr[row_end[i] + 1 - k..].fill(0.0);
                xi[row_end[i] + 1 - k..].fill(0.0);
            }
            let m = c64::new(xr[0], xi[0]) * inverse_pivot;
            multipliers[i - k - 1] = m;
            xr[0] = 0.0;
            xi[0] = 0.0;
            if m != Self::ZERO {
                let (mr, mi) = (m.re, m.im);
                let len = kr.len();
                let (xr, xi) = (&mut xr[1..=len], &mut xi[1..=len]);
                for j in 0..len {
                    let (a, b) = (kr[j], ki[j]);
                    xr[j] -= mr * a - mi * b;
                    xi[j] -= mr * b + mi * a;
                }
                row_end[i] = row_end[i].max(end_k);
            }
        }
    }
}

/// The kernels' instruction set, chosen once for this CPU ([`Simd::detect`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    /// Compiled for the baseline of the target.
    Portable,
    /// The same operations compiled for AVX2: four real or imaginary parts an instruction,
    /// no fused multiply-add, so the results are the same bits.
    Avx2,
}

impl Simd {
    /// AVX2 where the CPU has it (looked up once a process).
    pub fn detect() -> Simd {
        static CHOICE: OnceLock<Simd> = OnceLock::new();
        *CHOICE.get_or_init(|| {
            #[cfg(target_arch = "x86_64")]
            {
                if std::arch::is_x86_feature_detected!("avx2") {
                    return Simd::Avx2;
                }
            }
            Simd::Portable
        })
    }

    /// `kernel.run()` compiled for this instruction set.
    #[inline(always)]
    pub fn run<K: Kernel>(self, kernel: K) -> K::Output {
        #[cfg(target_arch = "x86_64")]
        if self == Simd::Avx2 {
            // SAFETY: `Simd::Avx2` is only chosen where the CPU has AVX2.
            return unsafe { run_avx2(kernel) };
        }
        kernel.run()
    }
}

/// A loop worth compiling for the vector units: its `run` (`#[inline(always)]`, and
/// everything it calls too) is inlined into the function [`Simd::run`] picks.
pub trait Kernel {
    type Output;
    fn run(self) -> Self::Output;
}

/// [`Scalar::eliminate`] as a [`Kernel`].
pub struct Eliminate<'a, T> {
    pub step: &'a Step,
    pub pivot_row: &'a [f64],
    pub ring: &'a mut [f64],
    pub row_end: &'a mut [usize],
    pub multipliers: &'a mut [T],
}

impl<T: Scalar> Kernel for Eliminate<'_, T> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        T::eliminate(
            self.step,
            self.pivot_row,
            self.ring,
            self.row_end,
            self.multipliers,
        )
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}
