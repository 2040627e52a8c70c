//! The harmonic load vector of an excitation (MODEL.md §12).
//!
//! Complex notation: a load `F` on a dof means `f(t) = Re(F e^{iωt})`. A lateral force of
//! amplitude `A` rotating with the speed is `F_u = A e^{iφ}`, `F_v = −i A e^{iφ}` (so
//! `f_u = A cos(ωt + φ)`, `f_v = A sin(ωt + φ)`; with `ω = order Ω < 0` it turns
//! backward). An unbalance is such a force with `A = m e ω²`. The axial force and the
//! torque at the bit act like the WOB and the TOB: `F_w = −A e^{iφ}`, `F_rz = −A e^{iφ}`.

use crate::case::units::Quantity;
use crate::case::{Excitation, ExcitationKind, Warning, DOF_NAMES};
use crate::Model;
use faer::c64;

/// The node an excitation acts on and its loads on the local dofs `(dof, value)`.
pub fn nodal_load(model: &Model, x: &Excitation, omega: f64) -> (usize, Vec<(usize, c64)>) {
    let node = model.mesh.node_at(x.at);
    let phase = c64::from_polar(1.0, x.phase_deg.to_radians());
    let minus_i = c64::new(0.0, -1.0);
    let loads = match x.kind {
        ExcitationKind::Unbalance => {
            let f = x.amplitude * omega * omega;
            vec![(0, phase * f), (1, minus_i * phase * f)]
        }
        ExcitationKind::Lateral => {
            vec![(0, phase * x.amplitude), (1, minus_i * phase * x.amplitude)]
        }
        ExcitationKind::Axial => vec![(2, -phase * x.amplitude)],
        ExcitationKind::Torsional => vec![(5, -phase * x.amplitude)],
    };
    (node, loads)
}

/// The load on the free dofs at `omega = order Ω` (rad/s).
pub fn load_vector(model: &Model, x: &Excitation, omega: f64) -> Vec<c64> {
    let mut f = vec![c64::new(0.0, 0.0); model.dofs.free_count()];
    let (node, loads) = nodal_load(model, x, omega);
    for (dof, value) in loads {
        if let Some(i) = model.dofs.free_index[6 * node + dof] {
            f[i] += value;
        }
    }
    f
}

/// A warning when some loaded dofs of an excitation are constrained: that part of the
/// load goes into the constraint and drives nothing.
pub fn constrained_warning(model: &Model, index: usize, x: &Excitation) -> Option<Warning> {
    let (node, loads) = nodal_load(model, x, 1.0);
    let held: Vec<&str> = loads
        .iter()
        .filter(|(dof, _)| !model.dofs.is_free(node, *dof))
        .map(|(dof, _)| DOF_NAMES[*dof])
        .collect();
    (!held.is_empty()).then(|| {
        Warning::new(format!(
            "excitations[{}] '{}': dof {} of node {node} (MD ",
            index + 1,
            x.name,
            held.join(", "),
        ))
        .value(Quantity::Depth, model.mesh.nodes[node].md, 2)
        .text(format!(
            ") {} constrained: that part of the load goes into the constraint and drives no \
             response",
            if held.len() == 1 { "is" } else { "are" }
        ))
    })
}
