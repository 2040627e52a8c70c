//! # A uniform pipe hanging in mud in a vertical hole
//!
//! **Source.** The elastic bar under its own weight: S. Timoshenko and J. N. Goodier,
//! *Theory of Elasticity*, 3rd ed., McGraw-Hill 1970, §96 ("a prismatical bar hanging
//! under its own weight"), with the weight per unit length replaced by the buoyed weight
//! of MODEL.md §4 (Archimedes on the pipe wall: mud inside the bore and in the annulus).
//! The nodal exactness of linear bar elements under consistent loads is the classical
//! result of e.g. T. J. R. Hughes, *The Finite Element Method*, Dover 2000, §1.10
//! (1D elements are nodally exact: the Green's function of the bar lies in the space).
//!
//! **Goal.** The axial part of the static solution (MODEL.md §4 and §6): buoyed weight as
//! consistent nodal loads, element axial force `F0 = E S (w2 - w1) / l` (tension
//! positive), the hook load as the reaction of the clamp. The lateral problem must stay
//! trivial: a centred string in a wide vertical hole never touches the wall.
//!
//! **Sketch.**
//!
//! ```text
//!   MD 0    ###  clamped: u v w rx ry rz = 0           hook load H = w_b L
//!            |
//!            |   5 in pipe, 180 elements of 5 m         F0(z) = w_b (L - z)
//!            |   mud rho_f = 1200 inside and outside
//!            |   hole 0.4 m (clearance 0.1365 m)
//!   MD 900   o   free end (no WOB, no TOB)              w(L) = w_b L^2 / (2 E S)
//!   MD 1000  ==  bottom of the hole
//! ```
//!
//! **Boundary conditions.** `[[constraints]] at = "top"`, all six dofs; nothing else (the
//! bottom node is free in all six dofs). Contact stays enabled with friction on: it must
//! find no contact.
//!
//! **Parameters.** Steel rho = 7860 kg/m³, E = 2.1e11 Pa, nu = 0.3; pipe OD 0.127 m,
//! ID 0.1086 m, L = 900 m; g = 9.81 m/s²; mud 1200 kg/m³.
//! `S = pi (0.0635² - 0.0543²) = 3.40473e-3 m²`,
//! `w_b = g (rho - rho_f) S = 9.81 × 6660 × 3.40473e-3 = 222.447 N/m`.
//!
//! **Expected numbers.**
//! - Axial force of every element = buoyed weight below its mid-point:
//!   `F0_e = w_b (L - z_mid,e)`; the top element `w_b (900 - 2.5) = 199.65 kN`, the bottom
//!   one `w_b × 2.5 = 556.1 N`.
//! - Hook load `w_b L = 200.20 kN`.
//! - Elongation of the free end
//!   `w_b L² / (2 E S) = 222.447 × 900² / (2 × 2.1e11 × 3.40473e-3) = 0.126002 m`.
//!
//! **Tolerances.** The brief asks for 0.1 %; the discretization is in fact exact here.
//! The axial field uses linear shape functions and the consistent load of a uniform `q`
//! is `q l / 2` at each node; linear bar elements are then nodally exact (Hughes §1.10),
//! so every nodal `w` is the exact `w(z)` and `E S (w2 - w1) / l` is the mean of the exact,
//! linear `F0(z)` over the element, i.e. its value at the mid-point. What is left is
//! rounding in the band LU (condition number of a 180-element bar ~ 1e5) and the Newton
//! tolerance (the lateral problem is already in equilibrium at the start, so no Newton
//! step changes `w`). We therefore check 1e-9 relative on every element (even the bottom
//! one, whose force is 360 times smaller than the top one) and on the elongation and the
//! hook load; that is far inside 0.1 %, and a change to the load discretization
//! (lumping that is not consistent, a missing half element) would show at 1e-3 or worse.
//! Lateral displacements must stay at zero (no lateral load at all) and every gap be
//! negative.
//!
//! **Measured.** 1 Newton iteration, relative residual 2.5e-12, no contact; largest
//! relative error of `F0` over the 180 elements 1.0e-12; elongation 0.126002443 m and hook
//! load 200202.1497 N, both equal to the closed form to all printed digits.

use crate::common;

use drillstring::statics;

const CASE: &str = r#"
name = "hanging_string_in_mud"

[well]
stations = [[0.0, 0.0, 0.0], [1000.0, 0.0, 0.0]]

[[well.sections]]
name = "wide hole"
bottom_md = 1000.0
diameter = 0.4
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[loads]
gravity = 9.81
wob = 0.0
tob = 0.0

[[string]]
type = "pipe"
name = "5 in pipe"
length = 900.0
od = 0.127
id = 0.1086
elements = 180

[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]
"#;

const LENGTH: f64 = 900.0;

#[test]
fn axial_force_elongation_and_hook_load_of_a_hanging_string() {
    let (model, st) = common::statics_of("hanging_string_in_mud.toml", CASE);
    let mesh = &model.mesh;
    println!(
        "iterations {}, residual {:.3e}, contacts {}",
        st.iterations,
        st.residual,
        st.contact_count()
    );

    // Closed-form buoyed weight per metre, against the library's.
    let (re, ri) = (0.0635f64, 0.0543f64);
    let area = std::f64::consts::PI * (re * re - ri * ri);
    let w_b = 9.81 * (7860.0 - 1200.0) * area;
    let section = &mesh.elements[0].section;
    let w_lib = statics::buoyed_weight(&model.case, section);
    assert!(
        (w_lib - w_b).abs() < 1e-12 * w_b,
        "buoyed weight {w_lib} vs {w_b}"
    );
    println!("w_b = {w_b:.6} N/m, S = {area:.6e} m^2");

    assert_eq!(mesh.elements.len(), 180);
    assert!((mesh.string_length() - LENGTH).abs() < 1e-9);

    // Every element: F0 = w_b (L - z_mid).
    let mut worst: f64 = 0.0;
    for (e, el) in mesh.elements.iter().enumerate() {
        let z_mid = 0.5 * (el.md_top + el.md_bottom);
        let expected = w_b * (LENGTH - z_mid);
        let err = (st.axial_force[e] - expected).abs() / expected;
        worst = worst.max(err);
        assert!(
            err < 1e-9,
            "element {e} (MD {:.1}-{:.1}): F0 {} N, buoyed weight below the mid-point {} N",
            el.md_top,
            el.md_bottom,
            st.axial_force[e],
            expected
        );
    }
    println!("largest relative error of F0 over the elements: {worst:.3e}");

    // Elongation of the free end.
    let bit = mesh.bit_node;
    let elongation = st.displacements[6 * bit + 2];
    let e_s = section.young_modulus * section.area;
    let expected = w_b * LENGTH * LENGTH / (2.0 * e_s);
    println!("elongation {elongation:.9} m, closed form {expected:.9} m");
    assert!((elongation - expected).abs() < 1e-9 * expected);

    // Hook load = the whole buoyed weight.
    let weight = w_b * LENGTH;
    println!(
        "hook load {:.6} N, buoyed weight {weight:.6} N",
        st.hook_load
    );
    assert!((st.hook_load - weight).abs() < 1e-9 * weight);
    assert!(st.surface_torque.abs() < 1e-9 * weight);

    // The lateral problem is trivial: centred, no contact.
    let lateral = (0..mesh.nodes.len())
        .flat_map(|k| [0, 1, 3, 4].map(|a| st.displacements[6 * k + a].abs()))
        .fold(0.0f64, f64::max);
    assert!(lateral < 1e-12, "lateral displacement {lateral}");
    assert_eq!(st.contact_count(), 0);
    for (k, c) in st.contacts.iter().enumerate() {
        if !st.contact_candidates[k] {
            continue; // the clamped top node cannot touch
        }
        assert!(
            c.gap < 0.0 && c.normal_force == 0.0,
            "node {k} touches: {c:?}"
        );
    }
}
