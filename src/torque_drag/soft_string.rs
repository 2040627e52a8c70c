//! The soft-string torque-and-drag model (Johancsik, Friesen and Dawson, SPE 11380,
//! 1984), written as the differential equations it discretizes and integrated exactly
//! enough to be a reference (docs/torque-drag.md).
//!
//! The string lies along the well axis with no bending stiffness. With `s` the MD
//! (downhole), `t` the unit tangent, `κ = dt/ds` the curvature vector, `T` the tension and
//! `w` the buoyed weight per metre (along global +Z, down), the balance of an element
//! `d(T t)/ds + w e_Z + n + f = 0` gives the normal force per metre and the two equations
//! integrated from the bit up:
//! - `N = |T κ + w (e_Z - t_Z t)|` (in a vertical plane `|T dθ/ds - w sin θ|`);
//! - `dT/ds = -w t_Z - a mu N`, `dM/ds = -c mu N r`,
//!
//! where `(c, a)` is the operation's split of the Coulomb force `mu N` between the
//! circumferential and the axial (downhole positive) directions
//! ([`crate::case::StaticSettings::friction_split`]), and `r` the contact radius (the
//! tool joint's for a drill pipe, else the largest OD at the element's ends). At the
//! bit `T = -WOB`, `M = TOB`; a lumped mass adds its weight `m g e_Z` as a point load.
//!
//! The equations are integrated element by element (and split at survey stations,
//! where the curvature jumps, and at section boundaries, where the friction factor
//! jumps) by the classical fourth-order Runge–Kutta method with
//! steps of at most [`MAX_STEP`]; the result is exact to ~1e-9 relative for the
//! curvatures of real wells (checked against the closed form of a build in
//! tests/integration/soft_string_build_capstan.rs).

use crate::case::Case;
use crate::linalg::vec3::{self, Vec3};
use crate::model::mesh::Mesh;
use crate::model::parts::Parts;
use crate::model::well::Well;

/// Largest Runge–Kutta step (m).
pub const MAX_STEP: f64 = 1.0;

/// Tension and torque along the string, soft-string model, for one operation.
#[derive(Debug, Clone)]
pub struct SoftString {
    /// Tension at each node (N, tension positive), nodes top down.
    pub node_tension: Vec<f64>,
    /// Torque at each node (N.m, the magnitude the string carries, positive resisting).
    pub node_torque: Vec<f64>,
    /// Normal force of each element (N, integrated over its length; point loads of
    /// lumped masses at its bottom node included).
    pub element_normal_force: Vec<f64>,
    /// Mean tension of each element (N): the mean of its two ends.
    pub element_tension: Vec<f64>,
    /// Mean torque of each element (N.m).
    pub element_torque: Vec<f64>,
    /// Tension at the top node (N).
    pub hook_load: f64,
    /// Torque at the top node (N.m).
    pub surface_torque: f64,
}

/// The per-metre properties of one element for the integration.
struct Segment {
    weight: f64,
    radius: f64,
}

/// The soft-string solution of `case` (its `[static] operation`, friction, WOB and TOB)
/// on the string of `mesh` in `well`.
pub fn solve(case: &Case, well: &Well, mesh: &Mesh) -> SoftString {
    let parts = Parts::new(case, mesh);
    let mut point_mass = vec![0.0; mesh.nodes.len()];
    for &(node, mass) in &parts.point_masses {
        point_mass[node] += mass;
    }
    let friction_on = case.statics.friction && case.contact.enabled;
    let mu_at = |md: f64| {
        if friction_on {
            well.section_at(md).friction
        } else {
            0.0
        }
    };
    let (wob, tob) = case.statics.bit_loads(&case.loads);
    let g = case.loads.gravity;
    let n_nodes = mesh.nodes.len();
    let mut node_tension = vec![0.0; n_nodes];
    let mut node_torque = vec![0.0; n_nodes];
    let mut element_normal_force = vec![0.0; mesh.elements.len()];
    let mut state = [-wob, tob];
    let bit = mesh.bit_node;
    node_tension[bit] = state[0];
    node_torque[bit] = state[1];
    // Elements bottom up (the mesh is top down and in one chain: element e joins nodes
    // e.top and e.bottom).
    for (e, el) in mesh.elements.iter().enumerate().rev() {
        let mut normal = 0.0;
        // A lumped mass at the element's bottom node: its weight, with the normal force
        // and friction of that point load.
        let m = point_mass[el.bottom];
        if m > 0.0 {
            let t = well.tangent_at(el.md_bottom);
            let lateral = vec3::norm(vec3::sub([0.0, 0.0, m * g], vec3::scale(t, m * g * t[2])));
            let split = case
                .statics
                .friction_split(mesh.nodes[el.bottom].outer_radius);
            let mu = mu_at(el.md_bottom);
            state[0] += m * g * t[2] + split.axial * mu * lateral;
            state[1] += split.circumferential * mu * lateral * mesh.nodes[el.bottom].outer_radius;
            normal += lateral;
            node_tension[el.bottom] = state[0];
            node_torque[el.bottom] = state[1];
        }
        // The contact radius: a drill pipe touches the wall at its tool joints (the
        // stiff string finds all its contacts there, docs/torque-drag.md), otherwise
        // the largest OD at the element's ends.
        let joint = case
            .components
            .get(el.component)
            .and_then(|c| c.tool_joint)
            .map(|tj| 0.5 * tj.od)
            .unwrap_or(0.0);
        let segment = Segment {
            weight: crate::statics::buoyed_weight(case, &el.section),
            radius: mesh.nodes[el.top]
                .outer_radius
                .max(mesh.nodes[el.bottom].outer_radius)
                .max(joint),
        };
        let split = case.statics.friction_split(segment.radius);
        // Breakpoints: the element's ends, the survey stations inside it (where the
        // curvature jumps) and the section boundaries inside it (a casing shoe: where the
        // friction factor jumps), bottom up.
        let mut cuts: Vec<f64> = vec![el.md_bottom];
        let mut inner: Vec<f64> = well
            .stations_between(el.md_top, el.md_bottom)
            .chain(well.boundaries_between(el.md_top, el.md_bottom))
            .collect();
        inner.sort_by(|a, b| b.total_cmp(a));
        inner.dedup();
        cuts.extend(inner);
        cuts.push(el.md_top);
        for pair in cuts.windows(2) {
            let (s0, s1) = (pair[0], pair[1]);
            let steps = ((s0 - s1) / MAX_STEP).ceil().max(1.0) as usize;
            let h = (s1 - s0) / steps as f64; // negative: upwards
            for k in 0..steps {
                let s = s0 + h * k as f64;
                // The curvature of the interval holding the step (not the station's).
                let interval = s + 0.5 * h;
                let rhs = |s: f64, y: [f64; 3]| {
                    derivative(well, interval, s, y, &segment, split, mu_at(interval))
                };
                let y = [state[0], state[1], normal];
                let k1 = rhs(s, y);
                let k2 = rhs(s + 0.5 * h, axpy(y, 0.5 * h, k1));
                let k3 = rhs(s + 0.5 * h, axpy(y, 0.5 * h, k2));
                let k4 = rhs(s + h, axpy(y, h, k3));
                for i in 0..3 {
                    let dy = h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                    match i {
                        0 | 1 => state[i] += dy,
                        _ => normal += dy,
                    }
                }
            }
        }
        // `normal` integrates dN_total/ds = -N going up: the sign flips.
        element_normal_force[e] = normal.abs();
        node_tension[el.top] = state[0];
        node_torque[el.top] = state[1];
    }
    let element_tension: Vec<f64> = mesh
        .elements
        .iter()
        .map(|el| 0.5 * (node_tension[el.top] + node_tension[el.bottom]))
        .collect();
    let element_torque: Vec<f64> = mesh
        .elements
        .iter()
        .map(|el| 0.5 * (node_torque[el.top] + node_torque[el.bottom]))
        .collect();
    SoftString {
        hook_load: node_tension[0],
        surface_torque: node_torque[0],
        node_tension,
        node_torque,
        element_normal_force,
        element_tension,
        element_torque,
    }
}

fn axpy(y: [f64; 3], h: f64, k: [f64; 3]) -> [f64; 3] {
    [y[0] + h * k[0], y[1] + h * k[1], y[2] + h * k[2]]
}

/// `d(T, M, ∫N)/ds` at `s` (the normal force integrated downhole so the element total
/// is its change, sign aside). `interval` is an MD inside the survey interval the step
/// lies in: at its ends the curvature is that interval's.
fn derivative(
    well: &Well,
    interval: f64,
    s: f64,
    y: [f64; 3],
    segment: &Segment,
    split: crate::case::FrictionSplit,
    mu: f64,
) -> [f64; 3] {
    let (t, kappa) = geometry(well, interval, s);
    let w = segment.weight;
    let lateral: Vec3 = vec3::add(
        vec3::scale(kappa, y[0]),
        vec3::sub([0.0, 0.0, w], vec3::scale(t, w * t[2])),
    );
    let n = vec3::norm(lateral);
    [
        -w * t[2] - split.axial * mu * n,
        -split.circumferential * mu * n * segment.radius,
        -n,
    ]
}

/// Tangent and curvature at `s` on the survey interval holding `interval` (an arc is
/// continued past its ends, so that a step touching a station sees one smooth arc).
fn geometry(well: &Well, interval: f64, s: f64) -> (Vec3, Vec3) {
    // Inside the interval the well's own functions are exact; at the step's ends, which
    // may be the stations themselves, the arc's tangent and curvature are continuous, so
    // evaluating at `s` clamped into the interval's closed range is the same arc.
    let kappa = well.curvature_at(interval);
    let t0 = well.tangent_at(interval);
    let ds = s - interval;
    if ds == 0.0 {
        return (t0, kappa);
    }
    // On a circular arc of curvature k: t(s0 + ds) = t0 cos(k ds) + (κ/k) sin(k ds),
    // κ(s0 + ds) = κ cos(k ds) - k t0 sin(k ds).
    let k = vec3::norm(kappa);
    if k == 0.0 {
        return (t0, kappa);
    }
    let (sn, cs) = (k * ds).sin_cos();
    (
        vec3::add(vec3::scale(t0, cs), vec3::scale(kappa, sn / k)),
        vec3::sub(vec3::scale(kappa, cs), vec3::scale(t0, k * sn)),
    )
}
