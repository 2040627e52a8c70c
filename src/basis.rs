//! The prestressed system and its modal basis (MODEL.md §7, the paper's Eq. 17).
//!
//! `K1 = K_a + K_GF + K_GT + K_b` with the axial forces and torques of the static
//! solution and the contact stiffness of the nodes in contact; `M = M_a + M_fi + M_fe`.
//! All matrices use the full linear frame coupling (torsion and bending of a curved
//! string couple in the dynamics). The basis is the lowest modes of `sym(K1) phi = w² M phi`.

use crate::assembly::{self, Coupling};
use crate::banded::BandMatrix;
use crate::element::{self, Mat12};
use crate::kind::{EnergySplit, ModeKind};
use crate::modal::{self, ModalError};
use crate::statics::StaticSolution;
use crate::Model;

/// Omega-independent global matrices of Eq. 18 (band, nodal frames, free dofs).
#[derive(Debug, Clone)]
pub struct SystemMatrices {
    /// `M = M_a + M_fi + M_fe`.
    pub mass: BandMatrix,
    /// `M_a` (for Rayleigh damping).
    pub structural_mass: BandMatrix,
    /// `K_a + K_GF + K_GT` (for Rayleigh damping).
    pub structural_stiffness: BandMatrix,
    /// `K1 = K_a + K_GF + K_GT + K_b`.
    pub stiffness: BandMatrix,
    /// `C_ac` (times Omega).
    pub gyroscopic: BandMatrix,
    /// `C_fe` (times Omega).
    pub fluid_damping: BandMatrix,
    /// `K_fe` (times Omega²).
    pub fluid_stiffness: BandMatrix,
    /// Viscous fluid damping at unit frequency: `c_eta(w) = sqrt(w) phi^T C1 phi`.
    pub viscous_unit: BandMatrix,
}

fn add(a: &mut Mat12, b: &Mat12) {
    for i in 0..12 {
        for j in 0..12 {
            a[i][j] += b[i][j];
        }
    }
}

impl SystemMatrices {
    pub fn new(model: &Model, statics: &StaticSolution) -> SystemMatrices {
        let mesh = &model.mesh;
        let dofs = &model.dofs;
        let fluid = model.case.fluid;
        let full = Coupling::Full;
        let structural_mass = assembly::assemble(mesh, dofs, full, |e| {
            let el = &mesh.elements[e];
            Some(element::mass(&el.section, el.length))
        });
        let mass = assembly::assemble(mesh, dofs, full, |e| {
            let el = &mesh.elements[e];
            let mut m = element::mass(&el.section, el.length);
            if let Some(f) = &fluid {
                add(
                    &mut m,
                    &element::inner_fluid_mass(&el.section, el.length, f.density),
                );
                if let Some(outer) = element::outer_fluid(&el.section, el.length, el.hole_radius, f)
                {
                    add(&mut m, &outer.mass);
                }
            }
            Some(m)
        });
        let structural_stiffness = assembly::assemble(mesh, dofs, full, |e| {
            let el = &mesh.elements[e];
            let mut k = element::stiffness(&el.section, el.length);
            add(
                &mut k,
                &element::geometric_stiffness_axial(el.length, statics.axial_force[e]),
            );
            add(
                &mut k,
                &element::geometric_stiffness_torque(el.length, statics.torque[e]),
            );
            Some(k)
        });
        let mut stiffness = structural_stiffness.clone();
        for (node, c) in statics.contacts.iter().enumerate() {
            if !statics.contact_candidates[node] || c.gap <= 0.0 {
                continue;
            }
            for a in 0..2 {
                for b in 0..2 {
                    if let (Some(i), Some(j)) =
                        (dofs.free_index[6 * node + a], dofs.free_index[6 * node + b])
                    {
                        stiffness.add(i, j, c.normal_stiffness[a][b]);
                    }
                }
            }
        }
        let gyroscopic = assembly::assemble(mesh, dofs, full, |e| {
            let el = &mesh.elements[e];
            Some(element::gyroscopic(&el.section, el.length))
        });
        let outer = |e: usize| {
            let el = &mesh.elements[e];
            fluid.and_then(|f| element::outer_fluid(&el.section, el.length, el.hole_radius, &f))
        };
        let fluid_damping = assembly::assemble(mesh, dofs, full, |e| outer(e).map(|o| o.damping));
        let fluid_stiffness =
            assembly::assemble(mesh, dofs, full, |e| outer(e).map(|o| o.stiffness));
        let viscous_unit = assembly::assemble(mesh, dofs, full, |e| {
            let el = &mesh.elements[e];
            let f = fluid?;
            let c = element::viscous_damping_per_length(
                &f,
                el.section.outer_radius,
                el.hole_radius,
                1.0,
            );
            (c > 0.0)
                .then(|| element::scaled(&element::lateral_mass_shape(&el.section, el.length), c))
        });
        SystemMatrices {
            mass,
            structural_mass,
            structural_stiffness,
            stiffness,
            gyroscopic,
            fluid_damping,
            fluid_stiffness,
            viscous_unit,
        }
    }
}

/// The pseudo-modal basis.
#[derive(Debug, Clone)]
pub struct ModalBasis {
    /// `w_m²` of `sym(K1) phi = w² M phi`, ascending.
    pub eigenvalues: Vec<f64>,
    /// `phi_m` on the free dofs, M-orthonormal.
    pub vectors: Vec<Vec<f64>>,
    /// Modes asked for by the case.
    pub requested: usize,
    /// Kind of each basis mode at rest.
    pub kinds: Vec<ModeKind>,
    /// Reduced energy matrices for the kinds.
    pub energy: EnergySplit,
    /// Sturm check: (shift, eigenvalues below it).
    pub sturm: (f64, usize),
    pub solver_cycles: usize,
    pub max_residual: f64,
}

/// Relative gap below which two eigenvalues are one double eigenvalue (a pair that the
/// basis must not split: the reduced model needs both copies of a whirling pair).
const PAIR_TOLERANCE: f64 = 1e-4;

impl ModalBasis {
    pub fn new(model: &Model, system: &SystemMatrices) -> Result<ModalBasis, ModalError> {
        let requested = model.case.campbell.modes;
        let k_sym = system.stiffness.symmetric_part();
        let n = model.dofs.free_count();
        let ask = (requested + 2).min(n);
        let pairs = modal::lowest_eigenpairs(&k_sym, &system.mass, ask)?;
        // Keep the requested modes, plus the twin of a double eigenvalue cut in half.
        let mut keep = requested.min(pairs.values.len());
        while keep < pairs.values.len() {
            let (a, b) = (pairs.values[keep - 1], pairs.values[keep]);
            if (b - a).abs() <= PAIR_TOLERANCE * a.abs().max(b.abs()) {
                keep += 1;
            } else {
                break;
            }
        }
        let vectors: Vec<Vec<f64>> = pairs.vectors[..keep].to_vec();
        let energy = EnergySplit::new(model, &vectors);
        let kinds = (0..keep)
            .map(|m| energy.classify_basis_mode(m, keep))
            .collect();
        Ok(ModalBasis {
            eigenvalues: pairs.values[..keep].to_vec(),
            vectors,
            requested,
            kinds,
            energy,
            sturm: pairs.sturm,
            solver_cycles: pairs.cycles,
            max_residual: pairs.max_residual,
        })
    }

    pub fn len(&self) -> usize {
        self.vectors.len()
    }

    pub fn is_empty(&self) -> bool {
        self.vectors.is_empty()
    }

    /// Natural frequencies at rest (Hz); a negative eigenvalue gives a negative value.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues
            .iter()
            .map(|&l| l.signum() * l.abs().sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }
}
