//! Static equilibrium of the string in the well (MODEL.md §4–6; the paper's Eq. 14–16).
//!
//! `K d = F_s + F_c(d)` is solved by Newton–Raphson with:
//! - **tension stiffening**: `K = K_a + K_GF(F0(d))`, the axial forces of the current
//!   iterate (default; `[static] tension_stiffening = false` gives the paper's `K_a`);
//! - **axis-following torsion** ([`Coupling::AxisFollowingTorsion`]): a node's spin is
//!   about its own tangent for both elements meeting there, so without friction the
//!   torque is −TOB in every element however the well curves, and with friction it grows
//!   by the friction torques and nothing else (surface torque = TOB + their sum);
//! - a start on the well axis (the axial and torsional solution with `u = v = rx = ry = 0`),
//!   a bound on the lateral step (half the clearance), a backtracking line search on the
//!   residual norm, and continuation on the regularization `lambda` (from `lambda / 10^4`
//!   up to the case's value) when the direct solve does not converge.
//!
//! The band LU of the Jacobian has no symbolic phase to reuse: each factorization is a
//! single `O(n b²)` sweep.

pub mod rigid;

use crate::case::Case;
use crate::fe::assembly::{self, Coupling};
use crate::fe::contact::{ContactLaw, NodeContact};
use crate::fe::element;
use crate::linalg::band::{BandMatrix, ScaledSum};
use crate::linalg::vec3;
use crate::model::dofs::DofMap;
use crate::model::mesh::{Element, Mesh};
use crate::model::section::BeamSection;

#[derive(Debug, thiserror::Error)]
pub enum StaticError {
    #[error("static equilibrium did not converge: {reason} after {iterations} iterations (relative residual {residual:.3e}); worst nodes: {worst}")]
    NotConverged {
        reason: String,
        iterations: usize,
        residual: f64,
        worst: String,
    },
    #[error("static equilibrium: the loads push the string along a rigid-body motion that no constraint or support holds ({motion}; unbalanced force {force:.3e} N): add [[constraints]] or [[supports]], or remove the load")]
    Unheld { motion: String, force: f64 },
    #[error("static equilibrium: the stiffness matrix is singular at free dof {dof} (node {node}, MD {md:.2} m): is the string held (constraints)?")]
    Singular { dof: usize, node: usize, md: f64 },
}

/// The converged static state.
#[derive(Debug, Clone)]
pub struct StaticSolution {
    /// Nodal displacements, full (6 per node, nodal frames; zeros on constrained dofs).
    pub displacements: Vec<f64>,
    /// Contact state of every node (zero where the node cannot touch: constrained).
    pub contacts: Vec<NodeContact>,
    /// Whether each node may touch the wall (u and v free).
    pub contact_candidates: Vec<bool>,
    /// Element axial force `F0 = E S (w2 - w1) / l` (N, tension positive).
    pub axial_force: Vec<f64>,
    /// Element torque `T0 = G Ip (rz2 - rz1) / l` (N.m, about the downhole axis).
    pub torque: Vec<f64>,
    /// Tension at the hook (N).
    pub hook_load: f64,
    /// Torque the rotary table supplies (N.m, positive for a resisting TOB).
    pub surface_torque: f64,
    /// Newton iterations (all continuation stages together).
    pub iterations: usize,
    /// Final `|R| / |F_s|`.
    pub residual: f64,
    /// Largest penetration `G` of a node into the wall (m).
    pub max_penetration: f64,
    pub friction: bool,
    /// Continuation stages of lambda used.
    pub lambda_stages: Vec<f64>,
}

impl StaticSolution {
    pub fn contact_count(&self) -> usize {
        self.contacts.iter().filter(|c| c.gap > 0.0).count()
    }
}

/// Buoyed weight per unit length `q = g (rho S + rho_f pi Ri² - rho_f pi Re²)` (N/m).
pub fn buoyed_weight(case: &Case, section: &BeamSection) -> f64 {
    let rho_f = case.fluid.map(|f| f.density).unwrap_or(0.0);
    let pi = std::f64::consts::PI;
    case.loads.gravity
        * (section.density * section.area + rho_f * pi * section.inner_radius.powi(2)
            - rho_f * pi * section.outer_radius.powi(2))
}

/// Static loads `F_s` (full vector, nodal frames): buoyed weight as consistent nodal
/// loads, and at the bit an axial force −WOB and a torque −TOB.
pub fn static_loads(case: &Case, mesh: &Mesh, coupling: Coupling) -> Vec<f64> {
    loads_with_parts(
        case,
        mesh,
        coupling,
        &crate::model::parts::Parts::new(case, mesh),
    )
}

/// [`static_loads`] with the lumped parts already built.
fn loads_with_parts(
    case: &Case,
    mesh: &Mesh,
    coupling: Coupling,
    parts: &crate::model::parts::Parts,
) -> Vec<f64> {
    let mut f = vec![0.0; mesh.dof_count()];
    for (e, el) in mesh.elements.iter().enumerate() {
        let q = buoyed_weight(case, &el.section);
        let local = vec3::mul_vec(&el.frame, [0.0, 0.0, q]);
        let load = element::uniform_load(el.length, local);
        assembly::add_element_load(mesh, e, coupling, &load, &mut f);
    }
    // Disks and point masses: their weight (not buoyed) at their node.
    for &(node, mass) in &parts.point_masses {
        let local = vec3::mul_vec(
            &mesh.node_frames[node],
            [0.0, 0.0, mass * case.loads.gravity],
        );
        for (d, value) in local.iter().enumerate() {
            f[6 * node + d] += value;
        }
    }
    let bit = mesh.bit_node;
    f[6 * bit + 2] -= case.loads.wob;
    f[6 * bit + 5] -= case.loads.tob;
    f
}

/// Element axial forces and torques from a full displacement vector.
pub fn element_forces(mesh: &Mesh, coupling: Coupling, full: &[f64]) -> (Vec<f64>, Vec<f64>) {
    mesh.elements
        .iter()
        .enumerate()
        .map(|(e, el)| {
            let q = assembly::element_dofs(mesh, e, coupling, full);
            (axial_force(el, &q), element_torque(el, &q))
        })
        .unzip()
}

/// `F0 = E S (w2 - w1) / l` from the element's dofs in its own frame.
fn axial_force(el: &Element, q: &[f64; 12]) -> f64 {
    let s = &el.section;
    s.young_modulus * s.area * (q[6 + element::W] - q[element::W]) / el.length
}

/// `T0 = G Ip (rz2 - rz1) / l` from the element's dofs in its own frame.
fn element_torque(el: &Element, q: &[f64; 12]) -> f64 {
    let s = &el.section;
    s.shear_modulus * s.polar_inertia * (q[6 + element::RZ] - q[element::RZ]) / el.length
}

/// `K_a` in the given coupling.
pub fn stiffness(mesh: &Mesh, dofs: &DofMap, coupling: Coupling) -> BandMatrix {
    StaticStiffness::new(mesh, coupling).assemble(mesh, dofs)
}

/// The element stiffnesses of the static problem in nodal frames, computed once:
/// `K(F0) = K_a + sum_e F0_e K_GF^e(1)` is then formed at every Newton iteration by
/// additions only (see [`StaticStiffness::geometric`]).
struct StaticStiffness {
    transforms: Vec<element::Mat12>,
    elastic: Vec<element::Mat12>,
    geometric_unit: Vec<element::Mat12>,
}

impl StaticStiffness {
    fn new(mesh: &Mesh, coupling: Coupling) -> StaticStiffness {
        let transforms: Vec<element::Mat12> = (0..mesh.elements.len())
            .map(|e| assembly::element_transform(mesh, e, coupling))
            .collect();
        let elastic = mesh
            .elements
            .iter()
            .zip(&transforms)
            .map(|(el, t)| {
                element::congruence_blocks(&element::stiffness(&el.section, el.length), t)
            })
            .collect();
        let geometric_unit = mesh
            .elements
            .iter()
            .zip(&transforms)
            .map(|(el, t)| {
                element::congruence_blocks(&element::geometric_stiffness_axial(el.length, 1.0), t)
            })
            .collect();
        StaticStiffness {
            transforms,
            elastic,
            geometric_unit,
        }
    }

    /// `K_a` (the tension stiffening is added by [`StaticStiffness::geometric`]).
    fn assemble(&self, mesh: &Mesh, dofs: &DofMap) -> BandMatrix {
        let mut k = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
        for (el, m) in mesh.elements.iter().zip(&self.elastic) {
            assembly::add_element(&mut k, dofs, el.top, m);
        }
        k
    }

    /// `sum_e F0_e K_GF^e(1)` with its positions in the band found once: at each Newton
    /// iteration `K(F0)` is `K_a` (with the supports) plus this sum for the new `F0`.
    fn geometric(&self, mesh: &Mesh, dofs: &DofMap, shape: &BandMatrix) -> ScaledSum {
        let entries = mesh.elements.iter().enumerate().flat_map(move |(e, el)| {
            let g = &self.geometric_unit[e];
            let idx: [Option<usize>; 12] = std::array::from_fn(|i| dofs.free_index[6 * el.top + i]);
            (0..12).flat_map(move |i| {
                (0..12).filter_map(move |j| match (idx[i], idx[j]) {
                    (Some(gi), Some(gj)) if g[i][j] != 0.0 => Some((gi, gj, e, g[i][j])),
                    _ => None,
                })
            })
        });
        ScaledSum::new(shape, entries)
    }

    /// Element axial forces (`E S (w2 - w1) / l`) of a full displacement vector (each
    /// half of the string on its own thread).
    fn axial_forces(&self, mesh: &Mesh, full: &[f64]) -> Vec<f64> {
        let forces = |range: std::ops::Range<usize>| -> Vec<f64> {
            mesh.elements[range.clone()]
                .iter()
                .zip(&self.transforms[range])
                .map(|(el, t)| {
                    // Only the two axial dofs of the element frame are needed.
                    let top = 6 * el.top;
                    let mut q = [0.0; 12];
                    for i in [element::W, 6 + element::W] {
                        q[i] = (0..12).map(|j| t[i][j] * full[top + j]).sum();
                    }
                    axial_force(el, &q)
                })
                .collect()
        };
        let (count, half) = (mesh.elements.len(), mesh.elements.len() / 2);
        let (mut top, bottom) =
            crate::parallel::pair(mesh.dof_count(), || forces(0..half), || forces(half..count));
        top.extend(bottom);
        top
    }
}

/// One evaluation of the contact forces at every candidate node.
struct ContactState {
    nodes: Vec<NodeContact>,
}

struct Problem<'a> {
    mesh: &'a Mesh,
    dofs: &'a DofMap,
    candidates: Vec<bool>,
    friction: Vec<f64>,
    loads: Vec<f64>,
    load_norm: f64,
}

impl Problem<'_> {
    fn contacts(&self, law: &ContactLaw, full: &[f64]) -> ContactState {
        let mut state = ContactState { nodes: Vec::new() };
        self.contacts_into(law, full, &mut state);
        state
    }

    /// [`Problem::contacts`] into `state`, reusing its storage.
    fn contacts_into(&self, law: &ContactLaw, full: &[f64], state: &mut ContactState) {
        let count = self.mesh.nodes.len();
        state.nodes.resize(count, NodeContact::default());
        let evaluate = |first: usize, out: &mut [NodeContact]| {
            for (k, c) in (first..).zip(out.iter_mut()) {
                let node = &self.mesh.nodes[k];
                *c = if self.candidates[k] {
                    law.evaluate(
                        full[6 * k],
                        full[6 * k + 1],
                        node.clearance,
                        self.friction[k],
                        node.outer_radius,
                    )
                } else {
                    NodeContact::default()
                };
            }
        };
        let half = count / 2;
        let (top, bottom) = state.nodes.split_at_mut(half);
        crate::parallel::pair(
            self.mesh.dof_count(),
            || evaluate(0, top),
            || evaluate(half, bottom),
        );
    }

    /// Residual `K d - F_s - F_c(d)` on the free dofs.
    fn residual(&self, k: &BandMatrix, d: &[f64], state: &ContactState) -> Vec<f64> {
        let mut r = vec![0.0; d.len()];
        self.residual_into(k, d, state, &mut r);
        r
    }

    /// [`Problem::residual`] into `r` (the length of `d`).
    fn residual_into(&self, k: &BandMatrix, d: &[f64], state: &ContactState, r: &mut [f64]) {
        k.mul_vec_into(d, r);
        for (ri, &full) in r.iter_mut().zip(&self.dofs.full_index) {
            *ri -= self.loads[full];
        }
        for (node, c) in state.nodes.iter().enumerate() {
            if !self.candidates[node] {
                continue;
            }
            for (a, value) in [
                (0usize, c.force[0]),
                (1, c.force[1]),
                (5, c.friction_torque),
            ] {
                if let Some(i) = self.dofs.free_index[6 * node + a] {
                    r[i] -= value;
                }
            }
        }
    }

    /// The contact part of the Jacobian `K - dF_c/dd`: the entries `-dF_c/dd` to add to
    /// `K`, each `(row, column)` at most once (the factorization adds them to its copy of
    /// `K`, which saves a copy of the whole matrix).
    fn jacobian_contact_terms(&self, state: &ContactState, terms: &mut Vec<(usize, usize, f64)>) {
        terms.clear();
        for (node, c) in state.nodes.iter().enumerate() {
            if !self.candidates[node] {
                continue;
            }
            let idx = |a: usize| self.dofs.free_index[6 * node + a];
            for a in 0..2 {
                for b in 0..2 {
                    if let (Some(ia), Some(ib)) = (idx(a), idx(b)) {
                        terms.push((ia, ib, -c.force_jacobian[a][b]));
                    }
                }
                if let (Some(it), Some(ib)) = (idx(5), idx(a)) {
                    terms.push((it, ib, -c.torque_gradient[a]));
                }
            }
        }
    }

    fn norm(v: &[f64]) -> f64 {
        crate::linalg::band::dot(v, v).sqrt()
    }

    /// The nodes with the largest residual, for messages.
    fn worst_nodes(&self, r: &[f64]) -> String {
        let mut per_node = vec![0.0; self.mesh.nodes.len()];
        for (i, &full) in self.dofs.full_index.iter().enumerate() {
            per_node[full / 6] += r[i] * r[i];
        }
        let mut order: Vec<usize> = (0..per_node.len()).collect();
        order.sort_by(|&a, &b| per_node[b].total_cmp(&per_node[a]));
        order
            .iter()
            .take(3)
            .map(|&n| {
                format!(
                    "node {} (MD {:.1} m, residual {:.3e} N)",
                    n,
                    self.mesh.nodes[n].md,
                    per_node[n].sqrt()
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Solves the static equilibrium of `case` on `mesh` with constraints `dofs`.
pub fn solve(case: &Case, mesh: &Mesh, dofs: &DofMap) -> Result<StaticSolution, StaticError> {
    let coupling = Coupling::AxisFollowingTorsion;
    let friction_on = case.statics.friction;
    let candidates: Vec<bool> = (0..mesh.nodes.len())
        .map(|k| case.contact.enabled && dofs.is_free(k, 0) && dofs.is_free(k, 1))
        .collect();
    let friction: Vec<f64> = mesh
        .nodes
        .iter()
        .map(|n| if friction_on { n.friction } else { 0.0 })
        .collect();
    let parts = crate::model::parts::Parts::new(case, mesh);
    let loads = loads_with_parts(case, mesh, coupling, &parts);
    let load_norm = Problem::norm(&dofs.restrict(&loads)).max(1e-30);
    let problem = Problem {
        mesh,
        dofs,
        candidates,
        friction,
        loads,
        load_norm,
    };
    let static_stiffness = StaticStiffness::new(mesh, coupling);
    // Supports and stabilizer springs, and grounding springs on a few dofs when rigid
    // motions are free (see `rigid`): a load with no component along those motions gives
    // the same solution with those dofs at zero, whatever the grounding stiffness; a load
    // that has one shows up as a force in the grounding springs, checked below.
    let mut supports = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
    crate::model::parts::Parts::add_to(&parts.stiffness, &mut supports, dofs);
    let mut k_a = static_stiffness.assemble(mesh, dofs);
    let unit_mass = {
        let mut m = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
        for i in 0..dofs.free_count() {
            m.add(i, i, 1.0);
        }
        m
    };
    let free_motions = crate::statics::rigid::free_motions(mesh, dofs, &supports, &unit_mass);
    let grounds: Vec<(usize, f64)> = crate::statics::rigid::pin_dofs(&free_motions)
        .into_iter()
        .map(|i| (i, k_a.get(i, i).abs().max(1.0)))
        .collect();
    let add_parts = |k: &mut BandMatrix| {
        if !parts.stiffness.is_empty() {
            k.add_band(&supports);
        }
        for &(i, g) in &grounds {
            k.add(i, i, g);
        }
    };
    add_parts(&mut k_a);
    let singular = |e: crate::linalg::band::FactorError| {
        let crate::linalg::band::FactorError::Singular { row, .. } = e;
        let full = dofs.full_index.get(row).copied().unwrap_or(0);
        StaticError::Singular {
            dof: row,
            node: full / 6,
            md: mesh.nodes[full / 6].md,
        }
    };

    // Start on the well axis: the axial and torsional solution, lateral dofs held at 0.
    let mut k_axis = k_a.clone();
    let mut rhs = dofs.restrict(&problem.loads);
    for (i, &full) in dofs.full_index.iter().enumerate() {
        if !matches!(full % 6, 2 | 5) {
            k_axis.pin(i);
            rhs[i] = 0.0;
        }
    }
    k_axis.lu().map_err(singular)?.solve_in_place(&mut rhs);
    let mut d = rhs;
    low_side_start(case, mesh, dofs, &problem.candidates, &mut d);

    let geometric = case
        .statics
        .tension_stiffening
        .then(|| static_stiffness.geometric(mesh, dofs, &k_a));
    let stiffness_at = |d: &[f64], k: &mut BandMatrix| match &geometric {
        Some(g) => {
            let axial = static_stiffness.axial_forces(mesh, &dofs.expand(d));
            g.evaluate(&k_a, &axial, k);
        }
        None => k.copy_from(&k_a),
    };
    let tension = geometric.is_some();

    let final_law = ContactLaw {
        stiffness: case.contact.stiffness,
        regularization: case.contact.regularization,
    };
    let settings = NewtonSettings {
        tolerance: case.statics.tolerance,
        residual: RESIDUAL_TOLERANCE,
        max_iterations: case.statics.max_iterations,
    };
    let mut iterations = 0;
    // A smooth start: the contact law with lambda / 10^4 (a transition over ~0.1 mm
    // instead of nanometres) finds the contact set in fewer iterations; its solution,
    // converged loosely, starts a stage at lambda / 100, whose solution starts the solve
    // with the case's lambda (see SMOOTH_STAGES). A stage that does not converge is
    // skipped (the next starts from the last converged one).
    // The lambdas of the stages that converged, the case's own last.
    let mut stages = Vec::new();
    if case.contact.enabled {
        for &(fraction, residual) in &SMOOTH_STAGES {
            let law = ContactLaw {
                regularization: final_law.regularization * fraction,
                ..final_law
            };
            let stage = NewtonSettings {
                tolerance: 1e-4,
                residual,
                max_iterations: settings.max_iterations.min(SMOOTH_START_ITERATIONS),
            };
            if let Ok((next, _)) = newton(
                &problem,
                &law,
                &stiffness_at,
                d.clone(),
                &stage,
                &mut iterations,
            ) {
                d = next;
                stages.push(law.regularization);
            }
        }
    }
    stages.push(final_law.regularization);
    let direct = newton(
        &problem,
        &final_law,
        &stiffness_at,
        d.clone(),
        &settings,
        &mut iterations,
    );
    let (d_final, residual) = match direct {
        Ok(result) => result,
        Err(first_failure) => {
            // Continuation on lambda: a smooth law first, then sharper ones.
            stages = (0..=4)
                .rev()
                .map(|k| final_law.regularization / 10f64.powi(k))
                .collect();
            let mut last = None;
            for (s, &lambda) in stages.iter().enumerate() {
                let law = ContactLaw {
                    regularization: lambda,
                    ..final_law
                };
                match newton(
                    &problem,
                    &law,
                    &stiffness_at,
                    d.clone(),
                    &settings,
                    &mut iterations,
                ) {
                    Ok((next, res)) => {
                        d = next;
                        last = Some(res);
                    }
                    Err(e) => {
                        if s + 1 == stages.len() || iterations >= 4 * settings.max_iterations {
                            return Err(match e {
                                NewtonFailure::Singular(err) => singular(err),
                                NewtonFailure::Stalled { reason, residual, worst } => {
                                    StaticError::NotConverged {
                                        reason: format!(
                                            "{reason} (lambda continuation stage {}/{}, lambda {lambda:e}; the direct solve failed too: {})",
                                            s + 1,
                                            stages.len(),
                                            first_failure.describe()
                                        ),
                                        iterations,
                                        residual,
                                        worst,
                                    }
                                }
                            });
                        }
                    }
                }
            }
            match last {
                Some(res) => (d, res),
                None => {
                    return Err(StaticError::NotConverged {
                        reason: "no continuation stage converged".into(),
                        iterations,
                        residual: f64::NAN,
                        worst: String::new(),
                    })
                }
            }
        }
    };

    // The grounding springs must carry nothing: otherwise the loads have no equilibrium.
    if let Some(&(i, g)) = grounds.iter().max_by(|a, b| {
        (a.1 * d_final[a.0])
            .abs()
            .total_cmp(&(b.1 * d_final[b.0]).abs())
    }) {
        let force = (g * d_final[i]).abs();
        if force > 1e-6 * load_norm {
            let full = dofs.full_index[i];
            return Err(StaticError::Unheld {
                motion: format!(
                    "{} free rigid-body motion(s), e.g. along dof {} of node {} at MD {:.2} m",
                    free_motions.len(),
                    crate::case::DOF_NAMES[full % 6],
                    full / 6,
                    mesh.nodes[full / 6].md
                ),
                force,
            });
        }
    }
    let full = dofs.expand(&d_final);
    let state = problem.contacts(&final_law, &full);
    let (axial_force, torque) = element_forces(mesh, coupling, &full);
    let (hook_load, surface_torque) = top_reaction(
        mesh,
        &static_stiffness,
        &full,
        tension.then_some(axial_force[0]),
        &problem.loads,
    );
    let max_penetration = state
        .nodes
        .iter()
        .map(|c| c.gap)
        .fold(f64::NEG_INFINITY, f64::max)
        .max(0.0);
    Ok(StaticSolution {
        displacements: full,
        contacts: state.nodes,
        contact_candidates: problem.candidates.clone(),
        axial_force,
        torque,
        hook_load,
        surface_torque,
        iterations,
        residual,
        max_penetration,
        friction: friction_on,
        lambda_stages: stages,
    })
}

struct NewtonSettings {
    tolerance: f64,
    /// Relative residual `|R| / |F_s|` under which (with a small step) it has converged.
    residual: f64,
    max_iterations: usize,
}

enum NewtonFailure {
    Singular(crate::linalg::band::FactorError),
    Stalled {
        reason: String,
        residual: f64,
        worst: String,
    },
}

impl NewtonFailure {
    fn describe(&self) -> String {
        match self {
            NewtonFailure::Singular(e) => e.to_string(),
            NewtonFailure::Stalled {
                reason, residual, ..
            } => {
                format!("{reason}, relative residual {residual:.3e}")
            }
        }
    }
}

/// Inclination above which a node starts on the low side of the hole (see
/// [`low_side_start`]).
const LOW_SIDE_INCLINATION_DEG: f64 = 60.0;

/// The neighbourhood whose widest part sets a node's low-side start (m, and nodes).
const LOW_SIDE_REACH_M: f64 = 10.0;
const LOW_SIDE_WINDOW: usize = 40;

/// Moves the start of the nodes of a strongly inclined hole onto the low side of the hole
/// (in contact, by the penetration that carries the node's lateral weight), as a soft
/// string lies there. From the well axis, the Newton step of a long, nearly horizontal
/// string with no contact yet is a sag of kilometres; the lateral step bound then cuts
/// it to 1e-7 of itself and the contacts are found a few nodes an iteration (about 50
/// creeping iterations on a 10 km extended-reach string). Only the start changes: the
/// equilibrium is the same.
fn low_side_start(case: &Case, mesh: &Mesh, dofs: &DofMap, candidates: &[bool], d: &mut [f64]) {
    if case.loads.gravity <= 0.0 || !case.contact.enabled {
        return;
    }
    let threshold = LOW_SIDE_INCLINATION_DEG.to_radians().sin();
    for (k, node) in mesh.nodes.iter().enumerate() {
        if !candidates[k] {
            continue;
        }
        let (Some(iu), Some(iv)) = (dofs.free_index[6 * k], dofs.free_index[6 * k + 1]) else {
            continue;
        };
        // Downward vertical in the nodal frame; its lateral part points to the low side.
        let g = vec3::mul_vec(&mesh.node_frames[k], [0.0, 0.0, 1.0]);
        let lateral = (g[0] * g[0] + g[1] * g[1]).sqrt();
        if lateral < threshold {
            continue;
        }
        // Lateral weight of the half elements around the node, carried by the wall.
        let weight: f64 = mesh
            .elements
            .iter()
            .skip(k.saturating_sub(1))
            .take(2)
            .filter(|el| el.top == k || el.bottom == k)
            .map(|el| 0.5 * el.length * buoyed_weight(case, &el.section).abs())
            .sum::<f64>()
            * lateral;
        // On the line of the widest parts nearby (tool joints, stabilizer-free collars):
        // the smallest clearance within a pipe joint's length either side.
        let clearance = mesh
            .nodes
            .iter()
            .skip(k.saturating_sub(LOW_SIDE_WINDOW))
            .take(2 * LOW_SIDE_WINDOW + 1)
            .filter(|n| (n.md - node.md).abs() <= LOW_SIDE_REACH_M)
            .map(|n| n.clearance)
            .fold(node.clearance, f64::min);
        let penetration = if clearance < node.clearance {
            0.0
        } else {
            weight / case.contact.stiffness
        };
        let offset = clearance + penetration;
        d[iu] = offset * g[0] / lateral;
        d[iv] = offset * g[1] / lateral;
    }
}

/// The smooth start: (regularization as a fraction of the case's lambda, relative
/// residual that ends the stage). The first stage only has to find the contact set; the
/// second, at a transition a hundred times sharper, converges what the first left near
/// its smooth transition. Newton iterations in all, with one stage (1e-4, to 1e-4)
/// against these two, on the paper S / 3D wells and the ER strings of 2, 5, 10 and 20 km
/// of docs/performance.md (10 km also without friction): 20 / 20 / 52 / 24 / 65 / 29 (39)
/// -> 20 / 18 / 51 / 22 / 60 / 28 (31).
const SMOOTH_STAGES: [(f64, f64); 2] = [(1e-4, 1e-2), (1e-2, 1e-4)];

/// Newton iterations the smooth start may take. Extended-reach strings need about 90
/// (the lateral step bound makes the first ones creep where the string hangs free in a
/// long hold); a smooth start stopped at 50 was thrown away and the solve began again
/// from the axis (10 km string: 144 iterations in all instead of 93).
const SMOOTH_START_ITERATIONS: usize = 100;

/// Residuals the non-monotone line search compares a trial step with.
const NON_MONOTONE_MEMORY: usize = 8;

/// Largest lateral step of a node in one iteration, as a fraction of its clearance.
const STEP_BOUND: f64 = 0.5;

/// Relative residual below which (with a small step) the equilibrium is accepted.
const RESIDUAL_TOLERANCE: f64 = 1e-7;

/// Damped Newton–Raphson with a lateral step bound and a backtracking line search.
fn newton(
    problem: &Problem,
    law: &ContactLaw,
    stiffness_at: &dyn Fn(&[f64], &mut BandMatrix),
    mut d: Vec<f64>,
    settings: &NewtonSettings,
    iterations: &mut usize,
) -> Result<(Vec<f64>, f64), NewtonFailure> {
    let dofs = problem.dofs;
    let mesh = problem.mesh;
    // Lateral dofs of contact candidates, with the step they may take in one iteration.
    let lateral: Vec<(usize, usize, f64)> = (0..mesh.nodes.len())
        .filter(|&k| problem.candidates[k])
        .filter_map(|k| {
            let (iu, iv) = (dofs.free_index[6 * k]?, dofs.free_index[6 * k + 1]?);
            Some((iu, iv, STEP_BOUND * mesh.nodes[k].clearance.max(2e-3)))
        })
        .collect();
    let mut last_step = f64::INFINITY;
    let mut relative = f64::INFINITY;
    let mut history: Vec<f64> = Vec::new();
    // Work storage reused by every iteration and line-search trial (the matrices are
    // megabytes on a long string: allocating them anew each time cost page faults).
    let (n, b) = (dofs.free_count(), dofs.half_bandwidth);
    let mut k = BandMatrix::zeros(n, b);
    let mut contact_terms = Vec::new();
    let mut lu_storage = None;
    let mut full = vec![0.0; mesh.dof_count()];
    let mut state = ContactState { nodes: Vec::new() };
    let mut trial_state = ContactState { nodes: Vec::new() };
    let mut r = vec![0.0; n];
    let mut trial_r_vec = vec![0.0; n];
    let mut trial = vec![0.0; n];
    for _ in 0..settings.max_iterations {
        stiffness_at(&d, &mut k);
        expand_into(dofs, &d, &mut full);
        problem.contacts_into(law, &full, &mut state);
        problem.residual_into(&k, &d, &state, &mut r);
        let r_norm = Problem::norm(&r);
        relative = r_norm / problem.load_norm;
        if last_step < settings.tolerance && relative < settings.residual {
            return Ok((d, relative));
        }
        *iterations += 1;
        problem.jacobian_contact_terms(&state, &mut contact_terms);
        let lu = k
            .lu_plus(&contact_terms, lu_storage.take())
            .map_err(NewtonFailure::Singular)?;
        let mut step: Vec<f64> = r.iter().map(|x| -x).collect();
        lu.solve_in_place(&mut step);
        lu_storage = Some(lu);
        // Bound the lateral step.
        let mut alpha: f64 = 1.0;
        for &(iu, iv, bound) in &lateral {
            let s = (step[iu].powi(2) + step[iv].powi(2)).sqrt();
            if s > bound {
                alpha = alpha.min(bound / s);
            }
        }
        // Non-monotone backtracking line search on |R| (Grippo et al.): a step is
        // accepted against the largest of the last few residuals, so that nodes entering
        // or leaving contact do not force tiny steps one at a time. Eight residuals:
        // 65 iterations instead of 75 with five on the 10 km string of
        // docs/performance.md (the paper wells and the 2, 5 and 20 km strings the same; a
        // monotone search, one residual, takes 429).
        history.push(r_norm);
        if history.len() > NON_MONOTONE_MEMORY {
            history.remove(0);
        }
        let reference = history.iter().cloned().fold(0.0, f64::max);
        let mut accepted = false;
        let mut trial_alpha = alpha;
        for _ in 0..12 {
            for ((t, a), b) in trial.iter_mut().zip(&d).zip(&step) {
                *t = a + trial_alpha * b;
            }
            expand_into(dofs, &trial, &mut full);
            problem.contacts_into(law, &full, &mut trial_state);
            problem.residual_into(&k, &trial, &trial_state, &mut trial_r_vec);
            let trial_r = Problem::norm(&trial_r_vec);
            if trial_r <= (1.0 - 1e-4 * trial_alpha) * reference
                || trial_r < 1e-3 * RESIDUAL_TOLERANCE * problem.load_norm
            {
                accepted = true;
                break;
            }
            trial_alpha *= 0.5;
        }
        let d_norm = Problem::norm(&d).max(1e-30);
        if std::env::var("DS_DEBUG").is_ok() {
            eprintln!(
                "it {} r {:.3e} alpha0 {:.3e} alpha {:.3e} accepted {} contacts {}",
                *iterations,
                relative,
                alpha,
                trial_alpha,
                accepted,
                state.nodes.iter().filter(|c| c.gap > 0.0).count()
            );
        }
        if accepted {
            last_step = trial_alpha * Problem::norm(&step) / d_norm;
            std::mem::swap(&mut d, &mut trial);
        } else {
            // No decrease: take the smallest step to get out of the kink.
            for (a, b) in d.iter_mut().zip(&step) {
                *a += trial_alpha * b;
            }
            last_step = trial_alpha * Problem::norm(&step) / d_norm;
        }
    }
    stiffness_at(&d, &mut k);
    let state = problem.contacts(law, &dofs.expand(&d));
    let r = problem.residual(&k, &d, &state);
    Err(NewtonFailure::Stalled {
        reason: format!(
            "no convergence within the limit of {} Newton iterations ([static] max_iterations)",
            settings.max_iterations
        ),
        residual: relative,
        worst: problem.worst_nodes(&r),
    })
}

/// `full` (zeros on the constrained dofs, which are never written) from free-dof values.
fn expand_into(dofs: &DofMap, free: &[f64], full: &mut [f64]) {
    for (&f, &x) in dofs.full_index.iter().zip(free) {
        full[f] = x;
    }
}

/// Hook load and surface torque: the reaction at the top node, `K d - F_s` there.
fn top_reaction(
    mesh: &Mesh,
    cache: &StaticStiffness,
    full: &[f64],
    top_axial_force: Option<f64>,
    loads: &[f64],
) -> (f64, f64) {
    // The top element's nodal-frame stiffness, as assembled in the Newton iterations.
    let mut nodal = cache.elastic[0];
    if let Some(f0) = top_axial_force {
        for i in 0..12 {
            for j in 0..12 {
                nodal[i][j] += f0 * cache.geometric_unit[0][i][j];
            }
        }
    }
    let mut reaction = [0.0; 6];
    for (i, r) in reaction.iter_mut().enumerate() {
        *r = (0..12).map(|j| nodal[i][j] * full[j]).sum::<f64>() - loads[i];
    }
    let global = vec3::mul_transpose_vec(
        &mesh.node_frames[0],
        [reaction[0], reaction[1], reaction[2]],
    );
    (-global[2], reaction[5])
}
