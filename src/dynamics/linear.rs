//! The linear part of the equations of motion about the static equilibrium (MODEL.md
//! §13): `M x'' + C(Omega) x' + K(Omega) x`, with
//! `C = c_M M_a + c_K (K_a + K_GF + K_GT) + C_s + Omega (C_ac + C_fe) + sqrt(Omega) C_eta1`
//! and `K = K_a + K_GF + K_GT + K_s + Omega² K_fe`: the Campbell's matrices (§7–8) without
//! the linearized contact stiffness `K_b`, since the wall acts through its nonlinear law
//! on the actual gap ([`super::wall`]). The viscous boundary-layer damping, which the
//! frequency domain takes at each frequency, is taken at the top's speed (the
//! synchronous whirl; docs/time-domain.md).

use crate::linalg::band::BandMatrix;
use crate::modal::system::SystemMatrices;
use crate::model::parts::Parts;
use crate::Model;

/// The speed-independent pieces, combined once.
pub struct Linear {
    pub mass: BandMatrix,
    /// `c_M M_a + c_K (K_a + K_GF + K_GT) + C_s`.
    damping: BandMatrix,
    /// `C_ac + C_fe` (times Omega).
    speed_damping: BandMatrix,
    /// `C_eta1` (times sqrt(Omega)).
    viscous: BandMatrix,
    /// `K_a + K_GF + K_GT + K_s`.
    stiffness: BandMatrix,
    /// `K_fe` (times Omega²).
    fluid_stiffness: BandMatrix,
}

impl Linear {
    pub fn new(model: &Model, system: &SystemMatrices) -> Linear {
        let d = &model.case.damping;
        let mut damping = system
            .support_damping
            .plus_scaled(&system.structural_mass, d.mass);
        if d.stiffness != 0.0 {
            damping = damping.plus_scaled(&system.structural_stiffness, d.stiffness);
        }
        let mut stiffness = system.structural_stiffness.clone();
        Parts::add_to(&model.parts.stiffness, &mut stiffness, &model.dofs);
        Linear {
            mass: system.mass.clone(),
            damping,
            speed_damping: system.gyroscopic.plus_scaled(&system.fluid_damping, 1.0),
            viscous: system.viscous_unit.clone(),
            stiffness,
            fluid_stiffness: system.fluid_stiffness.clone(),
        }
    }

    /// `C(Omega)` and `K(Omega)` (Omega in rad/s, the top's speed).
    pub fn at(&self, omega: f64) -> (BandMatrix, BandMatrix) {
        let c = self
            .damping
            .plus_scaled(&self.speed_damping, omega)
            .plus_scaled(&self.viscous, omega.abs().sqrt());
        let k = self
            .stiffness
            .plus_scaled(&self.fluid_stiffness, omega * omega);
        (c, k)
    }

    /// Adds `(mass, damping, stiffness)` on the diagonal of free dof `i` (the top
    /// drive's inertia and controller, `super::top`).
    pub fn add_diagonal(&mut self, i: usize, (mass, damping, stiffness): (f64, f64, f64)) {
        self.mass.add(i, i, mass);
        self.damping.add(i, i, damping);
        self.stiffness.add(i, i, stiffness);
    }
}
