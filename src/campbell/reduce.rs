//! The reduction of Eq. 19: every Omega-independent matrix projected once on the modal
//! basis, the speed-dependent `c(Omega)` and `k(Omega)` formed from them (with
//! speed-dependent loads, the stiffness interpolated between the load knots), and the way
//! back from reduced coordinates to a physical shape.

use super::CampbellError;
use crate::linalg::band::BandMatrix;
use crate::linalg::projection::RowBasis;
use crate::linalg::quadratic;
use crate::modal::basis::ModalBasis;
use crate::modal::system::SystemMatrices;
use crate::Model;
use faer::{c64, Mat};

use super::Mode;

/// The reduced matrices of Eq. 19, projected once.
#[derive(Debug, Clone)]
pub struct ReducedSystem {
    pub mass: Mat<f64>,
    pub structural_mass: Mat<f64>,
    pub structural_stiffness: Mat<f64>,
    pub stiffness: Mat<f64>,
    pub gyroscopic: Mat<f64>,
    pub fluid_damping: Mat<f64>,
    pub fluid_stiffness: Mat<f64>,
    /// `C_s` of the support dampers.
    pub support_damping: Mat<f64>,
    /// Diagonal `c_eta` (Sect. 3.2): each mode's viscous damping at its own frequency.
    pub viscous: Vec<f64>,
    /// Coordinates that are (coupled) rigid-body modes, and the root size under which a
    /// root mostly in them is a rigid-body root (1e-6 of the lowest elastic frequency).
    pub rigid: Vec<bool>,
    pub rigid_root_floor: f64,
    pub rayleigh_mass: f64,
    pub rayleigh_stiffness: f64,
    /// Speed-dependent loads: the knots' reduced stiffnesses, interpolated in
    /// [`ReducedSystem::at_speed`] (`None`: the one `stiffness` above at every speed).
    pub load_knots: Option<LoadKnots>,
}

/// The load knots of speed-dependent WOB / TOB (docs/speed-dependent-loads.md): at each
/// knot the reduced `K1` and `K_a + K_GF + K_GT` of that knot's statics, projected on the
/// common basis. Between knots both are interpolated linearly in rpm with the loads' own
/// hat weights; the other reduced matrices do not depend on the statics.
#[derive(Debug, Clone)]
pub struct LoadKnots {
    /// rpm of the knots, strictly increasing.
    pub rpm: Vec<f64>,
    pub stiffness: Vec<Mat<f64>>,
    pub structural_stiffness: Vec<Mat<f64>>,
}

impl ReducedSystem {
    pub fn new(model: &Model, system: &SystemMatrices, basis: &ModalBasis) -> ReducedSystem {
        let phi = &basis.vectors;
        let viscous = phi
            .iter()
            .zip(&basis.eigenvalues)
            .map(|(p, &l)| l.abs().sqrt().sqrt() * system.viscous_unit.bilinear(p, p))
            .collect();
        let damping = &model.case.damping;
        // A matrix that is zero (no fluid, no dampers) or multiplied by a zero Rayleigh
        // coefficient is not projected: each projection streams the band once per mode.
        let size = phi.len();
        let basis_rows = RowBasis::new(phi);
        let project = |a: &BandMatrix| basis_rows.project(a);
        let project_unless_zero = |a: &BandMatrix, used: bool| {
            if used && a.max_abs() > 0.0 {
                project(a)
            } else {
                Mat::zeros(size, size)
            }
        };
        ReducedSystem {
            mass: project(&system.mass),
            structural_mass: project_unless_zero(&system.structural_mass, damping.mass != 0.0),
            structural_stiffness: project_unless_zero(
                &system.structural_stiffness,
                damping.stiffness != 0.0,
            ),
            stiffness: project(&system.stiffness),
            gyroscopic: project_unless_zero(&system.gyroscopic, true),
            fluid_damping: project_unless_zero(&system.fluid_damping, true),
            fluid_stiffness: project_unless_zero(&system.fluid_stiffness, true),
            support_damping: project_unless_zero(&system.support_damping, true),
            viscous,
            rigid: basis.rigid.clone(),
            rigid_root_floor: 1e-6
                * basis
                    .eigenvalues
                    .iter()
                    .zip(&basis.rigid)
                    .filter(|(&l, &r)| !r && l > 0.0)
                    .map(|(&l, _)| l.sqrt())
                    .fold(f64::INFINITY, f64::min)
                    .min(1e6),
            rayleigh_mass: model.case.damping.mass,
            rayleigh_stiffness: model.case.damping.stiffness,
            load_knots: None,
        }
    }

    /// The same reduction with speed-dependent loads: knot `k` at `rpm[k]` has the
    /// system matrices `systems[index[k]]` (a load repeated at several knots is projected
    /// once), all projected on `basis` (the basis this system was reduced on).
    pub fn with_load_knots(
        mut self,
        basis: &ModalBasis,
        rpm: Vec<f64>,
        systems: &[&SystemMatrices],
        index: &[usize],
    ) -> ReducedSystem {
        let rows = RowBasis::new(&basis.vectors);
        let size = basis.vectors.len();
        let projected: Vec<(Mat<f64>, Mat<f64>)> = systems
            .iter()
            .map(|s| {
                let structural = if self.rayleigh_stiffness != 0.0 {
                    rows.project(&s.structural_stiffness)
                } else {
                    Mat::zeros(size, size)
                };
                (rows.project(&s.stiffness), structural)
            })
            .collect();
        let pick = |k: usize| &projected[index[k]];
        self.load_knots = Some(LoadKnots {
            stiffness: (0..rpm.len()).map(|k| pick(k).0.clone()).collect(),
            structural_stiffness: (0..rpm.len()).map(|k| pick(k).1.clone()).collect(),
            rpm,
        });
        self
    }

    /// The reduced `K1` and `K_a + K_GF + K_GT` at `omega` rad/s: the one pair without
    /// load knots; with them, `(1 − t) K_lo + t K_hi` between the knots holding the speed.
    /// Outside the knots (only the at-rest buckling check asks there, and rounding at the
    /// end knots: the sweep is validated inside the tables), the end knot's.
    pub fn stiffness_at(
        &self,
        omega: f64,
    ) -> (
        std::borrow::Cow<'_, Mat<f64>>,
        std::borrow::Cow<'_, Mat<f64>>,
    ) {
        use std::borrow::Cow;
        let Some(knots) = &self.load_knots else {
            return (
                Cow::Borrowed(&self.stiffness),
                Cow::Borrowed(&self.structural_stiffness),
            );
        };
        let rpm = omega * 30.0 / std::f64::consts::PI;
        let (lo, hi, t) = crate::case::knot_weights(&knots.rpm, rpm);
        if t == 0.0 {
            return (
                Cow::Borrowed(&knots.stiffness[lo]),
                Cow::Borrowed(&knots.structural_stiffness[lo]),
            );
        }
        let blend = |m: &[Mat<f64>]| {
            Mat::from_fn(m[lo].nrows(), m[lo].ncols(), |i, j| {
                (1.0 - t) * m[lo][(i, j)] + t * m[hi][(i, j)]
            })
        };
        (
            Cow::Owned(blend(&knots.stiffness)),
            Cow::Owned(blend(&knots.structural_stiffness)),
        )
    }

    pub fn size(&self) -> usize {
        self.mass.nrows()
    }

    /// `c(Omega)` and `k(Omega)` at `omega` rad/s.
    pub fn at_speed(&self, omega: f64) -> (Mat<f64>, Mat<f64>) {
        let n = self.size();
        let (stiffness, structural_stiffness) = self.stiffness_at(omega);
        let c = Mat::from_fn(n, n, |i, j| {
            self.rayleigh_mass * self.structural_mass[(i, j)]
                + self.rayleigh_stiffness * structural_stiffness[(i, j)]
                + self.support_damping[(i, j)]
                + omega * (self.gyroscopic[(i, j)] + self.fluid_damping[(i, j)])
                + if i == j { self.viscous[i] } else { 0.0 }
        });
        let k = Mat::from_fn(n, n, |i, j| {
            stiffness[(i, j)] + omega * omega * self.fluid_stiffness[(i, j)]
        });
        (c, k)
    }
}

/// Whether the reduced system at rest has a real non-negative root (buckled).
pub fn buckled_at_rest(reduced: &ReducedSystem) -> Result<bool, CampbellError> {
    let (c, k) = reduced.at_speed(0.0);
    let q = quadratic::quadratic_eigen(&reduced.mass, &c, &k).map_err(|source| {
        CampbellError::Quadratic {
            speed_rpm: 0.0,
            source,
        }
    })?;
    let scale = q
        .roots
        .iter()
        .map(|r| r.norm())
        .fold(0.0, f64::max)
        .max(1e-30);
    // Rigid-body roots (r = 0) are not buckling.
    let rigid_floor = if reduced.rigid.iter().any(|&r| r) {
        reduced.rigid_root_floor
    } else {
        0.0
    };
    // A real root: its imaginary part is rounding. A double real root (the two planes of
    // a straight string) is computed as a pair `a ± i b` with `b` of order
    // `sqrt(eps) scale`, hence the tolerance 1e-6 rather than a multiple of eps.
    Ok(q.roots
        .iter()
        .any(|r| r.im.abs() <= 1e-6 * scale && r.re >= -1e-12 * scale && r.norm() > rigid_floor))
}

/// The physical shape `X = Phi q` of a mode: 6 complex dofs per node, nodal frames,
/// zeros on constrained dofs.
pub fn physical_shape(model: &Model, basis: &ModalBasis, mode: &Mode) -> Vec<c64> {
    let q = mode.coordinates();
    let mut free = vec![c64::new(0.0, 0.0); model.dofs.free_count()];
    for (qm, phi) in q.iter().zip(&basis.vectors) {
        for (x, p) in free.iter_mut().zip(phi) {
            *x += qm * p;
        }
    }
    let mut full = vec![c64::new(0.0, 0.0); model.mesh.dof_count()];
    for (k, &f) in model.dofs.full_index.iter().enumerate() {
        full[f] = free[k];
    }
    full
}
