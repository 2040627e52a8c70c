//! The Jeffcott (Laval) rotor of the forced-response tests: a disk of mass `M` at the
//! middle of a light pinned–pinned solid shaft (Friswell et al., *Dynamics of Rotating
//! Machines*, §3.2; the header of `jeffcott_unbalance_response.rs` derives the closed
//! form). Its constants, its mid-span stiffness and critical speed, and the case text
//! (shared by the unbalance response, the CLI's response files and the operating map).
//!
//! ```text
//!   o  top, MD 0: u = v = w = rz = 0 (pinned, no axial or spin motion)
//!   |
//!   |  solid shaft D = 0.05 m, L = 1 m, density 1e-3 kg/m³ ("massless")
//!   #  disk "disk", MD 0.5 m: point mass M = 20 kg, unbalance m e = 1e-3 kg·m
//!   |
//!   o  bit, MD 1 m: u = v = 0 (pinned)
//! ```

use std::f64::consts::PI;

/// Shaft length (m) and diameter (m).
pub const L: f64 = 1.0;
pub const D: f64 = 0.05;
/// Young's modulus (Pa), Poisson's ratio, shear factor.
pub const E: f64 = 2.1e11;
pub const NU: f64 = 0.3;
pub const KAPPA: f64 = 0.9;
/// Disk mass (kg), unbalance `m e` (kg·m), damping ratio of `c_M = 2 ζ ω_n`.
pub const MASS: f64 = 20.0;
pub const ME: f64 = 1e-3;
pub const ZETA: f64 = 0.02;

/// `I = π D⁴/64` (m⁴).
pub fn inertia() -> f64 {
    PI * D.powi(4) / 64.0
}

/// Mid-span stiffness, Timoshenko with shear: `1/k = L³/(48 E I) + L/(4 κ G A)` (N/m).
pub fn stiffness() -> f64 {
    let a = PI * D * D / 4.0;
    let g = E / (2.0 * (1.0 + NU));
    1.0 / (L.powi(3) / (48.0 * E * inertia()) + L / (4.0 * KAPPA * g * a))
}

/// `ω_n = √(k/M)` (rad/s).
pub fn natural() -> f64 {
    (stiffness() / MASS).sqrt()
}

/// The case `name`: the shaft on `elements` elements, Rayleigh mass damping
/// `damping_mass` (`c_M`, 1/s), the disk "disk" with the unbalance "disk unbalance",
/// then `tables` (`[response]`, `[campbell]`, `[map]` as the test wants them).
pub fn case_text(name: &str, elements: usize, damping_mass: f64, tables: &str) -> String {
    format!(
        r#"
name = "{name}"
[well]
stations = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 1.0
diameter = 1.0
friction = 0.0
[materials.steel]
density = 1e-3
young_modulus = {E:e}
poisson_ratio = {NU}
shear_factor = {KAPPA}
[contact]
enabled = false
[damping]
mass = {damping_mass:e}
[loads]
gravity = 0.0
[[string]]
type = "pipe"
length = {L}
od = {D}
id = 0.0
elements = {elements}
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rz"]
[[constraints]]
at = "bit"
dofs = ["u", "v"]
[[disks]]
name = "disk"
at = 0.5
mass = {MASS}
[[excitations]]
name = "disk unbalance"
kind = "unbalance"
at = 0.5
mass_eccentricity = {ME:e}
{tables}"#
    )
}
