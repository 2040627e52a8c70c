//! # A uniform pipe lying on the low side of a straight inclined hole
//!
//! **Source.** The soft-string torque-and-drag model: C. A. Johancsik, D. B. Friesen and
//! R. Dawson, "Torque and drag in directional wells — prediction and measurement",
//! J. Pet. Tech. 36(6), 1984 (SPE 11380): in a straight hole of inclination I the string
//! lies on the low side with a normal force `w_b sin I` per metre and a rotating string
//! picks up `mu N Re` of torque, so `T_surface - TOB = mu w_b L sin I Re`. MODEL.md §5
//! refines the normal force for the static friction law of Eq. 15: the friction force
//! `mu N` is tangential, so the contact point climbs the wall by `atan(mu)` against the
//! rotation until normal and friction force together balance the lateral weight:
//! `N sqrt(1 + mu²) = W_lateral`.
//!
//! **Goal.** Check the contact forces of the static solution (MODEL.md §5–6) against that
//! balance, in direction (the string rests down-dip, turned by exactly `atan(mu)` with
//! friction) and magnitude, node by node away from the ends and in total, and the surface
//! torque against the friction torques (exact) and against Johancsik (a few per cent).
//!
//! **Sketch** (vertical section; the whole hole inclined from the surface, azimuth North).
//!
//! ```text
//!   MD 0  ###  clamped, six dofs, on the hole axis
//!           \\
//!            \\     hole 8 1/2 in (0.2159 m), mu = 0.3, mud 1200 kg/m^3
//!      I = 60 \\    5 in pipe (OD 0.127 m) on the low side: clearance 0.04445 m
//!   from vertical\\    500 elements of 2 m
//!                 \\
//!   MD 1000        o  bit node: u = v = 0 (on the axis), no WOB, TOB = 1000 N.m
//! ```
//!
//! **Boundary conditions.** The paper's defaults (no `[[constraints]]`): all six dofs of
//! the top node, `u, v` of the bit node. Both ends are held on the hole axis, so near each
//! end a span of string hangs between the support and the point where it touches down.
//!
//! **Parameters.** Survey `[[0, 60, 0], [1000, 60, 0]]`; one open-hole section, diameter
//! 0.2159 m, mu 0.3; pipe OD 0.127 m, ID 0.1086 m, L = 1000 m, no tool joints; steel
//! 7860 kg/m³, E 2.1e11 Pa, nu 0.3; mud 1200 kg/m³; kc 1e7 N/m, lambda 7e7 1/m.
//! `w_b = 9.81 (7860 - 1200) pi (0.0635² - 0.0543²) = 222.447 N/m`;
//! `W_lat = w_b L sin 60° = 192.645 kN`; `Re = 0.0635 m`.
//!
//! **Expected numbers.**
//! - Without friction: every contact node's direction (`u, v` of its frame mapped to the
//!   global frame with `model.mesh.node_frames[k]`) is the down-dip direction
//!   `(-cos I, 0, sin I)`; away from the ends each node's normal force is its share of the
//!   lateral weight, `w_b l sin I = 385.29 N` (l = 2 m); the sum of the normal forces is
//!   `W_lat` minus what the two supports carry.
//! - With friction: the direction is turned by `atan(0.3) = 16.70°` about the string axis,
//!   against the rotation (the string rotates positively about its downhole axis; the
//!   signed angle from down-dip to the contact direction, about the nodal z axis, is
//!   `-atan(mu)`: from `W_lat = f (e_r + mu e_t)` with `e_t = z × e_r`);
//!   away from the ends `N = w_b l sin I / sqrt(1 + mu²) = 369.15 N`; the sum of the normal
//!   forces is `W_lat / sqrt(1 + mu²) = 184.52 kN` minus the supports' share.
//! - Exact global balance (both cases): the lateral forces on the string (weight, contact
//!   forces, normal plus friction, and the reactions of the two supports, computed from the
//!   element stiffnesses) sum to zero.
//! - `surface torque - TOB = |sum of friction torques|` exactly, and it is close to
//!   Johancsik's `mu w_b L sin I Re = 0.3 × 192645 × 0.0635 = 3670.0 N.m`.
//!
//! **Tolerances.**
//! - Node by node away from the ends (more than 150 m from either): 1e-6 relative. There
//!   the solution is a uniform offset (a rigid translation: `K d = 0`; the consistent
//!   end moments `±q l²/12` of neighbouring equal elements cancel), so the nodal balance
//!   `F_c + F_s = 0` and the contact angle are exact. How far the ends disturb it depends
//!   on the direction: radially the wall is stiff (`kc / l = 5e6 N/m²`, decay length
//!   `(4 E I l / kc)^(1/4)` ~ 1 m), but around the wall the only stiffness is the
//!   pendulum stiffness of the contact, `f / r` ~ 8.7 kN/m a node, so with friction (which
//!   pushes the end spans sideways) the disturbance decays over `sqrt(T l r / f)` ~ 5 m
//!   under the tension T ~ 1e5 N near the top and `(4 E I l r / f)^(1/4)` ~ 6 m near the
//!   bit. Measured: 2e-5 rad of the contact angle at 50 m from an end, 6e-13 beyond 150 m.
//! - Global balance with the reactions: 1e-6 of `W_lat` (Newton residual < 1e-7 |F_s|).
//! - Friction torques against the surface torque: 1e-6 relative (as in `bit_loads.rs`).
//! - Sum of normal forces against `W_lat / sqrt(1 + mu²)` (or `W_lat`): 3 %. The supports
//!   carry the suspended spans near the ends. At the top a taut cable with tension
//!   `T = w_b L cos I = 111 kN` leaves the clamp on the axis and touches down, tangent to
//!   the wall, after `x = sqrt(2 T j0 / (w_b sin I))` = 7.2 m; a cable's touchdown takes no
//!   concentrated force, so the clamp carries the whole span, `w_b sin I x` = 1.4 kN, and
//!   more through its bending stiffness. Near the bit, where the tension is low, bending
//!   holds a few metres of string on the pin. Measured: 2.00 kN at the top and 0.88 kN at
//!   the bit, 1.5 % of `W_lat`.
//! - Johancsik's estimate: 6 %. It ignores the `1/sqrt(1 + mu²) = 0.9578` factor
//!   (−4.2 %) and the end spans (−1.5 %); once the factor is taken into account, 2 %.
//!
//! **Measured** (`cargo test --release --test integration inclined_hole_soft_string:: -- --nocapture`).
//! 501 nodes, 491 in contact. Without friction: 12 Newton iterations (the nodes start on
//! the low side of the hole, then the smooth start), relative
//! residual ~1e-11; contact direction = down-dip to 9e-16 rad; interior nodal balance 1.0e-11;
//! sum of normal forces 189764.1 N = 0.98505 `W_lat` (`W_lat` = 192644.6 N; supports
//! 2880.5 N; global imbalance 1.6e-10 N). With friction: 14 iterations, residual
//! 1e-11 to 2e-10; contact direction `-atan(mu)` from down-dip to 6e-13 rad; sum of normal forces
//! 181769.5 N = 0.98509 `W_lat / sqrt(1 + mu²)`; surface torque 4462.710 N.m,
//! `surface torque - TOB` = sum of friction torques = 3462.710 N.m (3e-12 relative) =
//! 0.94355 × Johancsik's 3669.880 N.m (0.98509 after the `sqrt(1 + mu²)` factor).

use crate::common;

use drillstring::fe::assembly::{self, Coupling};
use drillstring::fe::element;
use drillstring::{statics, Model};

const INCLINATION_DEG: f64 = 60.0;
const LENGTH: f64 = 1000.0;
const TOB: f64 = 1000.0;
const MU: f64 = 0.3;
/// Nodes closer than this to either end are left out of the node-by-node checks (m).
const END_ZONE: f64 = 150.0;

fn case_text(friction: bool) -> String {
    format!(
        r#"
name = "inclined_hole_soft_string"

[well]
stations = [[0.0, {INCLINATION_DEG:.1}, 0.0], [{LENGTH:.1}, {INCLINATION_DEG:.1}, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = {LENGTH:.1}
diameter = 0.2159
friction = {MU}

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[loads]
gravity = 9.81
wob = 0.0
tob = {TOB:.1}

[[string]]
type = "pipe"
name = "5 in pipe"
length = {LENGTH:.1}
od = 0.127
id = 0.1086
elements = 500

[static]
friction = {friction}
"#
    )
}

struct Solved {
    model: Model,
    st: statics::StaticSolution,
    /// Static loads `F_s` (full vector, nodal frames).
    loads: Vec<f64>,
}

fn solve(friction: bool) -> Solved {
    let (model, st) = common::statics_of("inclined_hole_soft_string.toml", &case_text(friction));
    println!(
        "friction {friction}: {} iterations, residual {:.3e}, lambda stages {:?}, {} contact \
         nodes, hook load {:.1} N, surface torque {:.4} N.m, max penetration {:.3e} m",
        st.iterations,
        st.residual,
        st.lambda_stages,
        st.contact_count(),
        st.hook_load,
        st.surface_torque,
        st.max_penetration
    );
    let loads = statics::static_loads(&model.case, &model.mesh, Coupling::AxisFollowingTorsion);
    Solved { model, st, loads }
}

/// Reaction of the supports at a constrained node, in its nodal frame: `K d - F_s` there,
/// with `K = K_a + K_GF(F0)` (tension stiffening, the solver's default).
fn reaction(s: &Solved, node: usize) -> [f64; 6] {
    let mesh = &s.model.mesh;
    let mut r = [0.0; 6];
    for (e, el) in mesh.elements.iter().enumerate() {
        let offset = if el.top == node {
            0
        } else if el.bottom == node {
            6
        } else {
            continue;
        };
        let mut k = element::stiffness(&el.section, el.length);
        let kg = element::geometric_stiffness_axial(el.length, s.st.axial_force[e]);
        for i in 0..12 {
            for j in 0..12 {
                k[i][j] += kg[i][j];
            }
        }
        let t = assembly::element_transform(mesh, e, Coupling::AxisFollowingTorsion);
        let nodal = element::congruence(&k, &t);
        for (i, ri) in r.iter_mut().enumerate() {
            *ri += (0..12)
                .map(|j| nodal[offset + i][j] * s.st.displacements[6 * el.top + j])
                .sum::<f64>();
        }
    }
    for (i, ri) in r.iter_mut().enumerate() {
        *ri -= s.loads[6 * node + i];
    }
    r
}

fn buoyed_weight(s: &Solved) -> f64 {
    statics::buoyed_weight(&s.model.case, &s.model.mesh.elements[0].section)
}

/// The down-dip direction (lateral part of "down", normalized) in global coordinates.
fn down_dip() -> [f64; 3] {
    let i = INCLINATION_DEG.to_radians();
    [-i.cos(), 0.0, i.sin()]
}

/// Checks common to both cases; returns the sum of the normal forces.
fn check_balance(s: &Solved, mu: f64) -> f64 {
    let mesh = &s.model.mesh;
    let st = &s.st;
    let w_b = buoyed_weight(s);
    let sin_i = INCLINATION_DEG.to_radians().sin();
    let w_lat = w_b * LENGTH * sin_i;
    let frame0 = mesh.node_frames[0];
    // A straight hole: every nodal frame is the same.
    for f in &mesh.node_frames {
        for a in 0..3 {
            for b in 0..3 {
                assert!((f[a][b] - frame0[a][b]).abs() < 1e-12);
            }
        }
    }
    let d = down_dip();
    let climb = mu.atan();

    // Contact direction and nodal balance.
    let mut worst_angle: f64 = 0.0;
    let mut worst_nodal: f64 = 0.0;
    let mut interior = 0;
    let mut in_contact = 0;
    for (k, node) in mesh.nodes.iter().enumerate() {
        let c = &st.contacts[k];
        if !st.contact_candidates[k] || c.gap <= 0.0 {
            continue;
        }
        in_contact += 1;
        let (u, v) = (st.displacements[6 * k], st.displacements[6 * k + 1]);
        let f = &mesh.node_frames[k];
        // Global direction of the offset, and the down-dip direction in the nodal frame.
        let r = (u * u + v * v).sqrt();
        let global: Vec<f64> = (0..3).map(|g| (u * f[0][g] + v * f[1][g]) / r).collect();
        let d_local = [
            (0..3).map(|g| f[0][g] * d[g]).sum::<f64>(),
            (0..3).map(|g| f[1][g] * d[g]).sum::<f64>(),
        ];
        let cos_angle: f64 = (0..3).map(|g| global[g] * d[g]).sum();
        // Signed angle from down-dip to the contact direction, about the nodal z axis.
        let angle = (d_local[0] * v - d_local[1] * u).atan2(d_local[0] * u + d_local[1] * v);
        if node.md > END_ZONE && node.md < LENGTH - END_ZONE {
            interior += 1;
            assert!(cos_angle > 0.9, "node {k}: not on the low side");
            worst_angle = worst_angle.max((angle + climb).abs());
            // Nodal balance: contact force (normal + friction) against the lateral weight.
            let load = [s.loads[6 * k], s.loads[6 * k + 1]];
            let load_norm = load[0].hypot(load[1]);
            let mismatch = (c.force[0] + load[0]).hypot(c.force[1] + load[1]) / load_norm;
            let normal = (c.normal_force * (1.0 + mu * mu).sqrt() - load_norm).abs() / load_norm;
            worst_nodal = worst_nodal.max(mismatch).max(normal);
            // The load is the node's share of the lateral weight (2 m elements).
            let el = &mesh.elements[k];
            assert!((load_norm - w_b * el.length * sin_i).abs() < 1e-9 * load_norm);
        }
    }
    println!(
        "mu {mu}: {in_contact} nodes in contact ({interior} more than {END_ZONE} m from the ends); \
         largest |angle from down-dip + atan(mu)| = {:.3e} rad (atan(mu) = {climb:.6} rad); \
         largest nodal imbalance {worst_nodal:.3e}",
        worst_angle
    );
    assert!(interior > 300);
    assert!(
        worst_angle < 1e-6,
        "contact direction off by {worst_angle} rad"
    );
    assert!(worst_nodal < 1e-6, "nodal balance off by {worst_nodal}");

    // Exact global lateral balance (all frames equal): weight + contacts + supports = 0.
    let n = mesh.nodes.len();
    let r_top = reaction(s, 0);
    let r_bit = reaction(s, mesh.bit_node);
    let mut sum = [0.0; 2];
    for k in 0..n {
        for a in 0..2 {
            sum[a] += s.loads[6 * k + a] + st.contacts[k].force[a];
        }
    }
    let supports = [r_top[0] + r_bit[0], r_top[1] + r_bit[1]];
    let imbalance = (sum[0] + supports[0]).hypot(sum[1] + supports[1]);
    let weight_lat: [f64; 2] = [
        (0..n).map(|k| s.loads[6 * k]).sum(),
        (0..n).map(|k| s.loads[6 * k + 1]).sum(),
    ];
    println!(
        "W_lat {w_lat:.3} N (from the loads {:.3} N); lateral reactions: top {:.3} N, bit \
         {:.3} N; global imbalance {imbalance:.3e} N",
        weight_lat[0].hypot(weight_lat[1]),
        r_top[0].hypot(r_top[1]),
        r_bit[0].hypot(r_bit[1])
    );
    assert!((weight_lat[0].hypot(weight_lat[1]) - w_lat).abs() < 1e-9 * w_lat);
    assert!(imbalance < 1e-6 * w_lat);

    let normal_sum: f64 = st.contacts.iter().map(|c| c.normal_force).sum();
    let expected = w_lat / (1.0 + mu * mu).sqrt();
    let ratio = normal_sum / expected;
    println!(
        "sum of normal forces {normal_sum:.3} N, W_lat / sqrt(1 + mu^2) = {expected:.3} N, \
         ratio {ratio:.6} (supports carry {:.3} N of lateral weight)",
        supports[0].hypot(supports[1])
    );
    assert!((ratio - 1.0).abs() < 0.03);
    normal_sum
}

#[test]
fn without_friction_the_wall_carries_the_lateral_weight() {
    let s = solve(false);
    check_balance(&s, 0.0);
    assert!((s.st.surface_torque - TOB).abs() < 1e-8 * TOB);
}

#[test]
fn with_friction_the_string_climbs_the_wall_and_picks_up_torque() {
    let s = solve(true);
    let normal_sum = check_balance(&s, MU);
    let st = &s.st;
    let re = s.model.mesh.nodes[1].outer_radius;
    let friction_sum: f64 = st.contacts.iter().map(|c| c.friction_torque).sum();
    let picked_up = st.surface_torque - TOB;
    let exact = (picked_up - friction_sum.abs()).abs() / friction_sum.abs();
    assert!((friction_sum.abs() - MU * re * normal_sum).abs() < 1e-9 * friction_sum.abs());
    let w_b = buoyed_weight(&s);
    let johancsik = MU * w_b * LENGTH * INCLINATION_DEG.to_radians().sin() * re;
    let ratio = picked_up / johancsik;
    let corrected = ratio * (1.0 + MU * MU).sqrt();
    println!(
        "surface torque - TOB {picked_up:.4} N.m, |sum of friction torques| {:.4} N.m \
         (relative difference {exact:.3e}); Johancsik mu w_b L sin I Re = {johancsik:.4} N.m, \
         ratio {ratio:.5}, times sqrt(1 + mu^2): {corrected:.5}",
        friction_sum.abs()
    );
    assert!(exact < 1e-6);
    assert!((ratio - 1.0).abs() < 0.06);
    assert!((corrected - 1.0).abs() < 0.02);
}

/// Hook load (MODEL.md §12): the tension at the surface along the string's axis, the
/// axial component of the top reaction. The bit node is held laterally only and the
/// contact forces are normal and tangential to the string, so the top carries the whole
/// axial weight: `w_b L cos I = 222.447 × 1000 × 0.5 = 111.22 kN` (the vertical component
/// of the top reaction, reported before, was 57.3 kN; the top element's own axial force
/// is lower by the axial weight of the half-element lumped at the top node). Tolerance
/// 1e-6: the static residual is below 1e-9 of the load, and equilibrium along the axis
/// of a straight hole involves no discretization error.
#[test]
fn hook_load_is_the_axial_tension_at_the_surface() {
    for friction in [false, true] {
        let s = solve(friction);
        let expected = buoyed_weight(&s) * LENGTH * INCLINATION_DEG.to_radians().cos();
        let hook = s.st.hook_load;
        assert!(
            (hook - expected).abs() < 1e-6 * expected,
            "friction {friction}: hook load {hook} N, expected {expected} N"
        );
        let top_element = s.st.axial_force[0];
        assert!(
            top_element < hook && top_element > 0.99 * hook,
            "{top_element}"
        );
    }
}
