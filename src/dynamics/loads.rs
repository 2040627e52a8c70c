//! The excitations of `[[excitations]]` in time (MODEL.md §12–13): the same forces as
//! the forced response, turning with the spin angle `theta` (`theta' = Omega`): a
//! lateral force of order `k` and amplitude `A` at phase `phi` is
//! `f_u = A cos(k theta + phi)`, `f_v = A sin(k theta + phi)` (forward for `k > 0`); an
//! unbalance `m e` gives `A = m e (k Omega)²` plus, while the speed changes, the
//! tangential part `m e k Omega'` along `(−sin, cos)`; axial forces and torques act like
//! the WOB and TOB: `f_w = −A cos(k theta + phi)`, `f_rz = −A cos(k theta + phi)`.
//! A change of the top's speed also loads every element with the inertia of the rigid
//! spin, `−M r Omega'` (`r` the unit spin of every node about its axis), the held
//! rotations included: a node next to the clamped top is also loaded through its mass
//! coupling with the top's rz (`ρ I_p l / 6` of the top element), which the free-dof mass
//! matrix alone leaves out (the structural mass `M_a` of each element with a held rz).

use crate::case::ExcitationKind;
use crate::fe::assembly::{self, Coupling};
use crate::fe::element;
use crate::linalg::band::BandMatrix;
use crate::Model;

struct TimeLoad {
    kind: ExcitationKind,
    order: f64,
    amplitude: f64,
    phase: f64,
    /// Free indices of u, v, w, rz of the node.
    index: [Option<usize>; 4],
}

pub struct TimeLoads {
    loads: Vec<TimeLoad>,
    /// The unit rigid spin on the free dofs.
    spin: Vec<f64>,
    /// `M_free,held r_held`: the free dofs' mass coupling with the held rotations.
    held: Vec<f64>,
}

impl TimeLoads {
    pub fn new(model: &Model) -> TimeLoads {
        let dofs = &model.dofs;
        let loads = model
            .case
            .excitations
            .iter()
            .map(|x| {
                let node = model.mesh.node_at(x.at);
                let idx = |a: usize| dofs.free_index[6 * node + a];
                TimeLoad {
                    kind: x.kind,
                    order: x.order,
                    amplitude: x.amplitude,
                    phase: x.phase_deg.to_radians(),
                    index: [idx(0), idx(1), idx(2), idx(5)],
                }
            })
            .collect();
        let mut spin = vec![0.0; dofs.free_count()];
        for (i, &full) in dofs.full_index.iter().enumerate() {
            if full % 6 == 5 {
                spin[i] = 1.0;
            }
        }
        let mut held = vec![0.0; dofs.free_count()];
        for (e, el) in model.mesh.elements.iter().enumerate() {
            let ends = [el.top, el.bottom];
            let held_rz: Vec<usize> = (0..2)
                .filter(|&k| dofs.free_index[6 * ends[k] + 5].is_none())
                .collect();
            if held_rz.is_empty() {
                continue;
            }
            // M_nodal = Tᵀ M_e T; its columns of the held rz, on the free rows.
            let t = assembly::element_transform(&model.mesh, e, Coupling::Full);
            let m = element::mass(&el.section, el.length);
            for &k in &held_rz {
                let col = 6 * k + 5;
                let mt: Vec<f64> = (0..12)
                    .map(|i| (0..12).map(|j| m[i][j] * t[j][col]).sum())
                    .collect();
                for a in 0..12 {
                    let Some(i) = dofs.free_index[6 * ends[a / 6] + a % 6] else {
                        continue;
                    };
                    held[i] += (0..12).map(|b| t[b][a] * mt[b]).sum::<f64>();
                }
            }
        }
        TimeLoads { loads, spin, held }
    }

    /// Adds the excitations at speed `omega`, its rate `omega_rate` and spin angle
    /// `theta` to `f`.
    pub fn add(&self, omega: f64, omega_rate: f64, theta: f64, f: &mut [f64]) {
        for l in &self.loads {
            let angle = l.order * theta + l.phase;
            let (s, c) = angle.sin_cos();
            let mut put = |a: usize, value: f64| {
                if let Some(i) = l.index[a] {
                    f[i] += value;
                }
            };
            match l.kind {
                ExcitationKind::Unbalance => {
                    let w = l.order * omega;
                    let radial = l.amplitude * w * w;
                    let tangential = l.amplitude * l.order * omega_rate;
                    put(0, radial * c - tangential * s);
                    put(1, radial * s + tangential * c);
                }
                ExcitationKind::Lateral => {
                    put(0, l.amplitude * c);
                    put(1, l.amplitude * s);
                }
                ExcitationKind::Axial => put(2, -l.amplitude * c),
                ExcitationKind::Torsional => put(3, -l.amplitude * c),
            }
        }
    }

    /// Adds `−M r omega_rate` (the inertia of the rigid spin's acceleration).
    pub fn add_spin_inertia(&self, mass: &BandMatrix, omega_rate: f64, f: &mut [f64]) {
        if omega_rate == 0.0 {
            return;
        }
        let mr = mass.mul_vec(&self.spin);
        for ((fi, m), h) in f.iter_mut().zip(&mr).zip(&self.held) {
            *fi -= (m + h) * omega_rate;
        }
    }
}
