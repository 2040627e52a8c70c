//! The steady-state harmonic equation at one speed and one excitation frequency
//! (MODEL.md §12):
//!
//! `(−ω² M + iω (C_R + C_s + Ω (C_ac + C_fe) + √|ω| C_η1) + K1 + Ω² K_fe) x = F`,
//! `C_R = c_M M_a + c_K (K_a + K_GF + K_GT)`, `ω = order Ω`,
//!
//! with the matrices of the Campbell diagram (§7–8), on the full banded model (complex
//! band LU) or on the pseudo-modal basis (`x = Φ q`, a dense complex solve of the
//! projected equation). The viscous damping `C_η(ω) = √|ω| C_η1` is taken at the
//! excitation frequency; the reduced form projects the whole of `C_η1` (not only its
//! diagonal), so that it converges to the full solve as the basis grows.

use crate::campbell::ReducedSystem;
use crate::linalg::band::{
    max_size, BandMatrix, BandTerms, ComplexBand, ComplexBandLu, FactorError,
};
use crate::linalg::projection::RowBasis;
use crate::modal::basis::ModalBasis;
use crate::modal::system::SystemMatrices;
use crate::Model;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{c64, Mat};

/// Threshold of the partial pivoting of the full solve (see
/// [`ComplexBandLu::factor_terms`]): on the paper's S well it exchanges 0 or 1 rows of
/// 10860 where plain partial pivoting exchanges 1500 to 6800.
const PIVOT_THRESHOLD: f64 = 0.1;

/// The dynamic stiffness at `(Ω, ω)` (rad/s) factorized once, for every excitation of
/// that frequency.
pub enum Factorized<'a> {
    /// The LU of `D` (threshold pivoting), and `D` and its norm for the residual check.
    Full {
        lu: ComplexBandLu,
        matrix: ComplexBand,
        norm: f64,
    },
    /// The dense LU (partial pivoting) of `Φ^T D Φ`.
    Reduced {
        lu: PartialPivLu<c64>,
        phi: &'a [Vec<f64>],
    },
}

/// A worker's storage of its last factorization, for its next one (no allocation).
#[derive(Default)]
pub struct Spare {
    lu: Option<ComplexBandLu>,
    matrix: Option<ComplexBand>,
}

impl Factorized<'_> {
    /// The storage, for the next factorization of the same worker.
    pub fn into_storage(self) -> Spare {
        match self {
            Factorized::Full { lu, matrix, .. } => Spare {
                lu: Some(lu),
                matrix: Some(matrix),
            },
            Factorized::Reduced { .. } => Spare::default(),
        }
    }

    /// `x` on the free dofs for the load `f` on the free dofs; `forwarded` is `f` as
    /// [`factorize`] left it (forward-substituted on the full model).
    pub fn solve(&self, f: &[c64], forwarded: Vec<c64>) -> Vec<c64> {
        match self {
            Factorized::Full { lu, matrix, norm } => {
                let mut x = forwarded;
                lu.back_substitute(&mut x);
                // Iterative refinement while the normwise backward error
                // `|r| / (|D| |x| + |f|)` is above 1e-13 (threshold pivoting trades a
                // bounded growth of the factors for a narrow band): usually no step.
                let size = max_size::<c64>;
                for _ in 0..2 {
                    let mut r: Vec<c64> = matrix.mul_vec(&x);
                    for (ri, fi) in r.iter_mut().zip(f) {
                        *ri = fi - *ri;
                    }
                    if size(&r) <= 1e-13 * (norm * size(&x) + size(f)) {
                        break;
                    }
                    lu.solve_in_place(&mut r);
                    for (xi, di) in x.iter_mut().zip(&r) {
                        *xi += di;
                    }
                }
                x
            }
            Factorized::Reduced { lu, phi } => {
                // q = (Φ^T D Φ)^-1 Φ^T f, x = Φ q.
                let mut q = Mat::<c64>::from_fn(phi.len(), 1, |m, _| {
                    phi[m].iter().zip(f).map(|(a, b)| b * a).sum()
                });
                lu.solve_in_place(q.as_mut());
                let mut x = vec![c64::new(0.0, 0.0); f.len()];
                for (qm, p) in q.col(0).iter().zip(phi.iter()) {
                    for (xi, a) in x.iter_mut().zip(p) {
                        *xi += qm * a;
                    }
                }
                x
            }
        }
    }
}

/// The full model's matrices grouped by how they scale with `(Ω, ω)`, combined once:
/// `D = K1 + Ω² K_fe − ω² M + i (ω C_0 + ω Ω C_1 + ω √|ω| C_η1)`, with the constant
/// damping `C_0 = c_M M_a + c_K (K_a + K_GF + K_GT) + C_s` and `C_1 = C_ac + C_fe`. A zero
/// matrix (no fluid, no damper) is left out of the per-speed sums. `terms` holds the
/// same matrices side by side, row by row, for the one-pass assembly and factorization
/// ([`ComplexBandLu::factor_terms`]).
pub struct FullMatrices<'a> {
    /// Speed-dependent loads: `K1` and `c_K KS` interpolated between the knots.
    knots: Option<FullKnots<'a>>,
    fluid_stiffness: Option<&'a BandMatrix>,
    constant_damping: Option<BandMatrix>,
    speed_damping: Option<BandMatrix>,
    viscous_unit: Option<&'a BandMatrix>,
    terms: BandTerms,
}

/// Speed-dependent loads (docs/speed-dependent-loads.md): each knot's `K1` and
/// `K_a + K_GF + K_GT` on the full model; at a speed between knots both are the linear
/// interpolation of the knots' with the loads' hat weights.
pub struct FullKnots<'a> {
    /// rpm of the knots, strictly increasing.
    pub rpm: Vec<f64>,
    pub stiffness: Vec<&'a BandMatrix>,
    pub structural_stiffness: Vec<&'a BandMatrix>,
    /// `c_K`.
    pub rayleigh_stiffness: f64,
}

fn nonzero(a: &BandMatrix) -> Option<&BandMatrix> {
    (a.max_abs() > 0.0).then_some(a)
}

/// `sum_k c_k A_k` of the non-zero terms, `None` when all are zero.
fn sum(terms: &[(&BandMatrix, f64)]) -> Option<BandMatrix> {
    let mut out: Option<BandMatrix> = None;
    for &(a, c) in terms {
        if c == 0.0 || a.max_abs() == 0.0 {
            continue;
        }
        out = Some(match out {
            None => a.plus_scaled(a, c - 1.0), // c A
            Some(o) => o.plus_scaled(a, c),
        });
    }
    out
}

impl<'a> FullMatrices<'a> {
    pub fn new(model: &Model, system: &'a SystemMatrices) -> FullMatrices<'a> {
        FullMatrices::build(model, system, None)
    }

    /// The same with speed-dependent loads: `system` is the first knot's (its mass,
    /// gyroscopic, fluid and support terms do not depend on the loads); the stiffness and
    /// the Rayleigh `c_K` term come from `knots` at each speed.
    pub fn with_knots(
        model: &Model,
        system: &'a SystemMatrices,
        knots: FullKnots<'a>,
    ) -> FullMatrices<'a> {
        FullMatrices::build(model, system, Some(knots))
    }

    fn build(
        model: &Model,
        system: &'a SystemMatrices,
        knots: Option<FullKnots<'a>>,
    ) -> FullMatrices<'a> {
        let d = &model.case.damping;
        let fluid_stiffness = nonzero(&system.fluid_stiffness);
        // With knots the `c_K KS` term is each knot's, weighted in `coefficients`.
        let structural = if knots.is_some() { 0.0 } else { d.stiffness };
        let constant_damping = sum(&[
            (&system.structural_mass, d.mass),
            (&system.structural_stiffness, structural),
            (&system.support_damping, 1.0),
        ]);
        let speed_damping = sum(&[(&system.gyroscopic, 1.0), (&system.fluid_damping, 1.0)]);
        let viscous_unit = nonzero(&system.viscous_unit);
        // The order of `coefficients`.
        let mut real: Vec<&BandMatrix> = match &knots {
            None => vec![&system.stiffness],
            Some(k) => k.stiffness.clone(),
        };
        real.push(&system.mass);
        real.extend(fluid_stiffness);
        let mut imaginary: Vec<&BandMatrix> = Vec::new();
        imaginary.extend(constant_damping.as_ref());
        if let Some(k) = knots.as_ref().filter(|k| k.rayleigh_stiffness != 0.0) {
            imaginary.extend(k.structural_stiffness.iter().copied());
        }
        imaginary.extend(speed_damping.as_ref());
        imaginary.extend(viscous_unit);
        let terms = BandTerms::new(&real, &imaginary);
        FullMatrices {
            knots,
            fluid_stiffness,
            constant_damping,
            speed_damping,
            viscous_unit,
            terms,
        }
    }

    /// The coefficients of `terms` at `(speed, omega)`.
    fn coefficients(&self, speed: f64, omega: f64) -> Vec<f64> {
        // The knots' hat weights at this speed.
        let weights = self.knots.as_ref().map(|k| {
            let rpm = speed * 30.0 / std::f64::consts::PI;
            let (lo, hi, t) = crate::case::knot_weights(&k.rpm, rpm);
            let mut w = vec![0.0; k.rpm.len()];
            w[lo] += 1.0 - t;
            w[hi] += t;
            w
        });
        let mut c = weights.clone().unwrap_or_else(|| vec![1.0]);
        c.push(-omega * omega);
        c.extend(self.fluid_stiffness.map(|_| speed * speed));
        c.extend(self.constant_damping.as_ref().map(|_| omega));
        if let (Some(k), Some(w)) = (&self.knots, &weights) {
            if k.rayleigh_stiffness != 0.0 {
                c.extend(w.iter().map(|w| omega * k.rayleigh_stiffness * w));
            }
        }
        c.extend(self.speed_damping.as_ref().map(|_| omega * speed));
        c.extend(self.viscous_unit.map(|_| omega * omega.abs().sqrt()));
        c
    }
}

/// The reduced matrices the forced response needs besides [`ReducedSystem`]: the
/// projected viscous damping at unit frequency and the basis itself.
pub struct ReducedResponse {
    pub viscous_unit: Mat<f64>,
    pub phi: Vec<Vec<f64>>,
}

impl ReducedResponse {
    pub fn new(system: &SystemMatrices, basis: &ModalBasis) -> ReducedResponse {
        let n = basis.vectors.len();
        let viscous_unit = if system.viscous_unit.max_abs() > 0.0 {
            RowBasis::new(&basis.vectors).project(&system.viscous_unit)
        } else {
            Mat::zeros(n, n)
        };
        ReducedResponse {
            viscous_unit,
            phi: basis.vectors.clone(),
        }
    }

    /// The reduced dynamic stiffness `Φ^T D(Ω, ω) Φ` (dense).
    pub fn dynamic_stiffness(&self, r: &ReducedSystem, speed: f64, omega: f64) -> Mat<c64> {
        let n = r.size();
        let viscous = omega.abs().sqrt();
        // With speed-dependent loads, the knots' interpolated stiffness at this speed.
        let (stiffness, structural_stiffness) = r.stiffness_at(speed);
        Mat::from_fn(n, n, |i, j| {
            let k = stiffness[(i, j)] + speed * speed * r.fluid_stiffness[(i, j)]
                - omega * omega * r.mass[(i, j)];
            let c = r.rayleigh_mass * r.structural_mass[(i, j)]
                + r.rayleigh_stiffness * structural_stiffness[(i, j)]
                + r.support_damping[(i, j)]
                + speed * (r.gyroscopic[(i, j)] + r.fluid_damping[(i, j)])
                + viscous * self.viscous_unit[(i, j)];
            c64::new(k, omega * c)
        })
    }
}

/// Factorizes the dynamic stiffness at `(speed, omega)` on the model asked for. On the
/// full model each of `loads` is forward-substituted as the factorization goes (for
/// [`Factorized::solve`]); the reduced model leaves them alone.
pub fn factorize<'a>(
    full: &FullMatrices,
    reduced: Option<(&ReducedSystem, &'a ReducedResponse)>,
    speed: f64,
    omega: f64,
    spare: Spare,
    loads: &mut [&mut [c64]],
) -> Result<Factorized<'a>, FactorError> {
    match reduced {
        None => {
            // The dynamic stiffness `D` then its LU, in one pass over the rows.
            let storage = spare.lu.zip(spare.matrix);
            let c = full.coefficients(speed, omega);
            let (lu, matrix, norm) =
                ComplexBandLu::factor_terms(&full.terms, &c, PIVOT_THRESHOLD, storage, loads)?;
            Ok(Factorized::Full { lu, matrix, norm })
        }
        Some((r, extra)) => Ok(Factorized::Reduced {
            lu: dense_lu(&extra.dynamic_stiffness(r, speed, omega))?,
            phi: &extra.phi,
        }),
    }
}

/// The LU with partial pivoting of a dense matrix; singular where a pivot is zero or not
/// finite.
fn dense_lu(a: &Mat<c64>) -> Result<PartialPivLu<c64>, FactorError> {
    let lu = a.partial_piv_lu();
    let u = lu.U();
    for k in 0..u.nrows() {
        let pivot = u[(k, k)].re.abs() + u[(k, k)].im.abs();
        if pivot == 0.0 || !pivot.is_finite() {
            return Err(FactorError::Singular { row: k, pivot });
        }
    }
    Ok(lu)
}
