//! # Added mass of a pipe in a concentric annulus of still fluid
//!
//! **Reference.** The added mass of a cylinder of radius Rfi moving inside a concentric
//! rigid cylinder of radius Rfe filled with an ideal fluid of density rho_f (potential
//! flow): `m_a = rho_f pi Rfi² (Rfe² + Rfi²) / (Rfe² − Rfi²)` per unit length
//! (Fritz, "The effect of liquids on the dynamic motions of immersed solids", J. Eng.
//! Ind. 94, 1972; Chen, Wambsganss & Jendrzejczyk 1976; the paper's Eq. 12, MODEL.md §3).
//! The fluid inside the bore moves with the pipe: `m_fi = rho_f pi Ri²`. The bending
//! frequencies of a pinned–pinned beam are `f_n = (n² pi / (2 L²)) sqrt(EI / m)` for an
//! Euler–Bernoulli beam (Blevins, *Formulas for Natural Frequency and Mode Shape*,
//! Table 8-1), so adding a mass per length that moves with the lateral translation only
//! scales every bending frequency by
//!
//! ```text
//!   f_wet / f_dry = sqrt(m / (m + m_a + m_fi)),   m = rho S.
//! ```
//!
//! **Goal.** Check the assembled fluid masses `M_fi` and `M_fe` (element::added_mass,
//! element::inner_fluid_mass, element::outer_fluid, basis::SystemMatrices::mass): the
//! lateral (F) frequencies of the same pipe, wet and dry, must be in that ratio; the
//! torsional and axial frequencies must not change (the fluid acts on the lateral
//! translations only).
//!
//! **Why the ratio is not exact, and why the tolerances are what they are.** The fluid
//! loads the translations, not the rotary inertia `rho I` of the sections. For the
//! n-th bending mode of a pinned–pinned Rayleigh beam (k = n pi / L)
//!
//! ```text
//!   w_n² = EI k⁴ / (m_t + rho I k²),   m_t = m (dry) or m + m_a + m_fi (wet),
//! ```
//!
//! so the ratio with rotary inertia is `sqrt((m + rho I k²) / (m + m_a + m_fi + rho I k²))`,
//! which differs from the simple ratio by the relative amount
//! `(m_a + m_fi) / (2 (m + m_a + m_fi)) * (rho I k² / m) = 0.31 (k r_g)²`, `r_g² = I / S`.
//! For this slender tube (r_g = 41.8 mm, L = 20 m) `(k r_g)²` is 4.3e-5 n²: the
//! difference is 1.3e-5 on mode 1 and 2.1e-4 on mode 4. Shear deformation changes the
//! frequencies but not their ratio at first order (it does not depend on the mass), and
//! the fluid matrices use the same shear-consistent translational shape as `M_a`, so the
//! finite-element discretization error is the same wet and dry and cancels in the ratio.
//! Hence:
//! - against the simple ratio (the brief): 0.5 %, 20 times the largest expected
//!   difference (2.1e-4 on mode 4) — it only catches a wrong or missing fluid mass;
//! - against the Rayleigh ratio: 2e-5, which leaves room for the second-order shear
//!   effect on the rotary-inertia correction and for the eigensolver (measured: −3e-9 on
//!   mode 1 up to −8.3e-7 on mode 4, growing as n⁴ like (k r_g)⁴ E / (beta G)), but fails
//!   if the fluid mass were applied to the rotations, or if the annulus used a different
//!   shape than `M_a` (the ratio would then depend on the mesh).
//! - Dry f_1 against Euler–Bernoulli: 1e-3. Shear and rotary inertia lower it by about
//!   (k r_g)² (1 + E / (beta G)) / 2 = 8.4e-5 (measured −8.3e-5).
//! - Torsional and axial frequencies: unchanged to 1e-9 (same matrices, same solver).
//!
//! **Sketch.**
//!
//! ```text
//!   MD 0    o  top: u = v = w = rz = 0 (pinned, axially and torsionally held)
//!           |
//!           |  5 in drill-pipe body, 40 elements of 0.5 m, in an 8 1/2 in hole
//!           |  full of still mud (no rotation, no friction, no viscosity)
//!           |
//!   MD 20   o  bit: u = v = 0 (pinned)
//! ```
//!
//! **Boundary conditions.** Top node: u, v, w, rz fixed; bottom (bit) node: u, v fixed.
//! Gravity 0, no weight on bit: no prestress. Contact off. No damping.
//!
//! **Parameters.** Steel rho = 7860 kg/m³, E = 2.1e11 Pa, nu = 0.3, beta = 0.9;
//! OD 0.127 m, ID 0.1086 m (Rfi = 0.0635 m, Ri = 0.0543 m); hole 0.2159 m
//! (Rfe = 0.10795 m); mud rho_f = 1200 kg/m³.
//!
//! **Expected numbers.** m = 26.761 kg/m, m_a = 31.287 kg/m, m_fi = 11.116 kg/m,
//! simple ratio 0.622032; dry f_1 = 0.84790 Hz (Euler–Bernoulli 0.84797 Hz), wet
//! f_1 = 0.52743 Hz; measured ratios 0.622041 (mode 1) to 0.622163 (mode 4), i.e.
//! +1.3e-5 to +2.1e-4 above the simple ratio. The first four bending pairs are compared,
//! mode by mode and copy by copy; the first torsional (40.07 Hz) and axial (64.62 Hz)
//! modes are in the 24-mode basis both dry and wet.

use crate::common;

use common::{StraightPipe, PINNED_ENDS};
use drillstring::modal::basis::ModalBasis;
use drillstring::model::dofs::Kind;
use std::f64::consts::PI;

const LENGTH: f64 = 20.0;
const OD: f64 = 0.127;
const ID: f64 = 0.1086;
const HOLE: f64 = 0.2159;
const RHO: f64 = 7860.0;
const E: f64 = 2.1e11;
const RHO_F: f64 = 1200.0;

fn case_text(with_fluid: bool) -> String {
    let fluid = if with_fluid {
        format!("[fluid]\ndensity = {RHO_F}\nfriction_factor = 0.0\nkinematic_viscosity = 0.0\n")
    } else {
        String::new()
    };
    StraightPipe {
        name: "added_mass_annulus",
        length: LENGTH,
        hole: HOLE,
        od: OD,
        id: ID,
        elements: 40,
        density: RHO,
        young_modulus: E,
        constraints: PINNED_ENDS,
        extra: &format!("{fluid}\n[campbell]\nspeeds_rpm = [0.0]\nmodes = 24"),
        ..StraightPipe::STEEL
    }
    .toml()
}

/// The basis at rest of the dry or wet case.
fn basis(with_fluid: bool) -> ModalBasis {
    common::analysis("added_mass_annulus.toml", &case_text(with_fluid)).basis
}

#[test]
fn bending_frequencies_drop_by_the_added_mass_ratio() {
    let (re, ri, rfe) = (0.5 * OD, 0.5 * ID, 0.5 * HOLE);
    let area = common::tube_area(OD, ID);
    let inertia = common::tube_inertia(OD, ID);
    let m = RHO * area;
    let m_a = RHO_F * PI * re * re * (re * re + rfe * rfe) / (rfe * rfe - re * re);
    let m_fi = RHO_F * PI * ri * ri;
    let simple_ratio = (m / (m + m_a + m_fi)).sqrt();
    println!(
        "m = {m:.4} kg/m, m_a = {m_a:.4} kg/m, m_fi = {m_fi:.4} kg/m, ratio {simple_ratio:.6}"
    );

    let dry = basis(false);
    let wet = basis(true);
    let (dry_f, wet_f) = (
        common::frequencies_of_kind(&dry, Kind::Flexural),
        common::frequencies_of_kind(&wet, Kind::Flexural),
    );
    assert!(
        dry_f.len() >= 8 && wet_f.len() >= 8,
        "dry {:?}\nwet {:?}",
        dry.kinds,
        wet.kinds
    );

    let euler_1 = PI / (2.0 * LENGTH * LENGTH) * (E * inertia / m).sqrt();
    println!(
        "dry f1 = {:.5} Hz (Euler-Bernoulli {euler_1:.5} Hz)",
        dry_f[0]
    );
    assert!((dry_f[0] - euler_1).abs() < 1e-3 * euler_1);

    for pair in 0..4 {
        let n = (pair + 1) as f64;
        let k = n * PI / LENGTH;
        let rotary = RHO * inertia * k * k;
        let rayleigh_ratio = ((m + rotary) / (m + m_a + m_fi + rotary)).sqrt();
        for copy in 0..2 {
            let i = 2 * pair + copy;
            let ratio = wet_f[i] / dry_f[i];
            println!(
                "mode {n} copy {copy}: dry {:.6} Hz, wet {:.6} Hz, ratio {ratio:.7}, \
                 simple {:+.2e}, Rayleigh {:+.2e}",
                dry_f[i],
                wet_f[i],
                common::relative_error(ratio, simple_ratio),
                common::relative_error(ratio, rayleigh_ratio)
            );
            assert!(
                common::relative_error(ratio, simple_ratio).abs() < 5e-3,
                "mode {n}"
            );
            assert!(
                common::relative_error(ratio, rayleigh_ratio).abs() < 2e-5,
                "mode {n}"
            );
        }
    }

    // Torsion and axial motion do not feel the fluid.
    for kind in [Kind::Torsional, Kind::Longitudinal] {
        let (d, w) = (
            common::frequencies_of_kind(&dry, kind),
            common::frequencies_of_kind(&wet, kind),
        );
        assert!(
            !d.is_empty() && !w.is_empty(),
            "no {kind:?} mode in the basis"
        );
        for (a, b) in d.iter().zip(&w) {
            println!("{kind:?}: dry {a:.6} Hz, wet {b:.6} Hz");
            assert!((a - b).abs() < 1e-9 * a, "{kind:?}");
        }
    }
}
