//! Lumped parts at nodes: rigid disks and point masses, spring–damper supports to
//! ground, and stabilizers given a finite blade stiffness (docs/case-format.md,
//! `[[disks]]` and `[[supports]]`).
//!
//! Each part is a 6×6 matrix on the six dofs of its node in the nodal frame
//! (`u, v, w, rx, ry, rz`), added to the global band matrices like an element's:
//! - disk: `m` on u, v, w; `Id` on rx, ry; `Ip` on rz (mass), and the gyroscopic
//!   `Ip Omega` on (rx, ry), the limit of the beam element's `C_ac` for a rigid slice
//!   (`G[rx][ry] = Ip`, `G[ry][rx] = -Ip`);
//! - support: `[[kxx, kxy], [kyx, kyy]]` on (u, v), `kzz` on w, `ktorsion` on rz, and the
//!   same for the damping.

use crate::case::Case;
use crate::linalg::band::BandMatrix;
use crate::model::dofs::DofMap;
use crate::model::dofs::Kind;
use crate::model::mesh::Mesh;

pub type Mat6 = [[f64; 6]; 6];

/// Every lumped part of a case, as nodal matrices.
#[derive(Debug, Clone, Default)]
pub struct Parts {
    /// Disk masses and inertias.
    pub mass: Vec<(usize, Mat6)>,
    /// Disk gyroscopic matrices (times Omega).
    pub gyroscopic: Vec<(usize, Mat6)>,
    /// Support and stabilizer springs.
    pub stiffness: Vec<(usize, Mat6)>,
    /// Support dampers.
    pub damping: Vec<(usize, Mat6)>,
    /// Disk masses (kg) for their weight in the statics.
    pub point_masses: Vec<(usize, f64)>,
}

fn lateral_axial_torsional(lateral: [[f64; 2]; 2], axial: f64, torsional: f64) -> Mat6 {
    let mut m = [[0.0; 6]; 6];
    for a in 0..2 {
        for b in 0..2 {
            m[a][b] = lateral[a][b];
        }
    }
    m[2][2] = axial;
    m[5][5] = torsional;
    m
}

impl Parts {
    pub fn new(case: &Case, mesh: &Mesh) -> Parts {
        let mut parts = Parts::default();
        for d in &case.disks {
            let node = mesh.node_at(d.at);
            let mut m = [[0.0; 6]; 6];
            for k in 0..3 {
                m[k][k] = d.mass;
            }
            m[3][3] = d.diametral_inertia;
            m[4][4] = d.diametral_inertia;
            m[5][5] = d.polar_inertia;
            parts.mass.push((node, m));
            let mut g = [[0.0; 6]; 6];
            g[3][4] = d.polar_inertia;
            g[4][3] = -d.polar_inertia;
            parts.gyroscopic.push((node, g));
            parts.point_masses.push((node, d.mass));
        }
        for s in &case.supports {
            let node = mesh.node_at(s.at);
            parts.stiffness.push((
                node,
                lateral_axial_torsional(
                    s.lateral_stiffness,
                    s.axial_stiffness,
                    s.torsional_stiffness,
                ),
            ));
            parts.damping.push((
                node,
                lateral_axial_torsional(s.lateral_damping, s.axial_damping, s.torsional_damping),
            ));
        }
        for (&node, &component) in mesh.gauge_nodes.iter().zip(&mesh.gauge_components) {
            if let Some(k) = case.components[component].gauge_stiffness {
                parts.stiffness.push((
                    node,
                    lateral_axial_torsional([[k, 0.0], [0.0, k]], 0.0, 0.0),
                ));
            }
        }
        parts
    }

    /// Adds nodal matrices to a global band matrix (constrained dofs dropped).
    pub fn add_to(list: &[(usize, Mat6)], global: &mut BandMatrix, dofs: &DofMap) {
        for (node, m) in list {
            for a in 0..6 {
                for b in 0..6 {
                    if m[a][b] == 0.0 {
                        continue;
                    }
                    if let (Some(i), Some(j)) =
                        (dofs.free_index[6 * node + a], dofs.free_index[6 * node + b])
                    {
                        global.add(i, j, m[a][b]);
                    }
                }
            }
        }
    }

    /// The part of nodal matrices that acts on the dofs of one kind (Eq. 20 split):
    /// flexural u, v, rx, ry; longitudinal w; torsional rz.
    pub fn of_kind(list: &[(usize, Mat6)], kind: Kind) -> Vec<(usize, Mat6)> {
        let keep = |d: usize| match kind {
            Kind::Flexural => matches!(d, 0 | 1 | 3 | 4),
            Kind::Longitudinal => d == 2,
            Kind::Torsional => d == 5,
        };
        list.iter()
            .map(|(node, m)| {
                let mut out = [[0.0; 6]; 6];
                for a in 0..6 {
                    for b in 0..6 {
                        if keep(a) && keep(b) {
                            out[a][b] = m[a][b];
                        }
                    }
                }
                (*node, out)
            })
            .collect()
    }
}
