//! A rigid rotor on springs, and a free–free beam: disks, supports and rigid-body modes
//! against closed forms (Friswell et al., *Dynamics of Rotating Machines*, 2010, §3.5:
//! the rigid rotor on flexible supports; Blevins, *Formulas for Natural Frequency and
//! Mode Shape*, Table 8-1: the free–free beam, beta L = 4.73004).
//!
//! Goal: the disk's mass, diametral and polar inertia and its gyroscopic term, the lateral,
//! axial and torsional support springs, and the handling of an unconstrained model.
//!
//! ```text
//!   k, kzz, kt            disk m, Ip, Id              k
//!   [~]-------------------[]-------------------[~]      rigid, massless shaft 2a = 1 m
//!   top (MD 0)          MD 0.5                bit (MD 1)
//! ```
//!
//! The shaft is a steel tube made stiff (E = 2.1e14 Pa: in series with the 1e5 N/m
//! supports its bending flexibility lowers the bounce frequency by ~3e-5), with no
//! constraint at all. (A stiffer shaft would put 12 decades between the softest and the
//! stiffest terms of K, beyond what a factorization in double precision resolves for the
//! shaft's own modes.) Its mass is part of the rigid body:
//! the consistent Timoshenko mass integrates a rigid motion exactly, so with the shaft's
//! `m_s = rho A L`, `Id_s = m_s L² / 12 + rho I L`, `Ip_s = 2 rho I L` the closed forms
//! (k lateral stiffness of each support, a = 0.5 m, M = m + m_s, Id' = Id + Id_s,
//! Ip' = Ip + Ip_s) are:
//! - bounce (double): w² = 2 k / M;
//! - conical: Id' w² ∓ Ip' Omega w - 2 k a² = 0 (forward and backward whirl);
//! - axial: w² = kzz / M; torsional: w² = kt / Ip'.
//!
//! Tolerance 1e-4 relative (the shaft's flexibility, ~3e-5).

use crate::common;

use drillstring::model::dofs::Kind;
use drillstring::statics::{self, StaticError};
use std::f64::consts::PI;

const MASS: f64 = 10.0;
const IP: f64 = 0.2;
const ID: f64 = 0.1;
const K: f64 = 1.0e5;
const KZZ: f64 = 2.0e4;
const KT: f64 = 1.0e3;

/// The shaft's share of the rigid body: (mass, Id about its centre, Ip).
fn shaft() -> (f64, f64, f64) {
    let (area, inertia) = (
        common::tube_area(0.05, 0.0),
        common::tube_inertia(0.05, 0.0),
    );
    let m = 7860.0 * area;
    (m, m / 12.0 + 7860.0 * inertia, 2.0 * 7860.0 * inertia)
}

/// Mass, diametral and polar inertia of the whole rigid rotor.
fn body() -> (f64, f64, f64) {
    let (ms, ids, ips) = shaft();
    (MASS + ms, ID + ids, IP + ips)
}

fn rigid_rotor(gravity: f64, with_axial_spring: bool) -> String {
    let kzz = if with_axial_spring {
        format!("kzz = {KZZ:e}")
    } else {
        String::new()
    };
    format!(
        r#"
name = "rigid_rotor"
constraints = []
[well]
stations = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 2.0
diameter = 1.0
friction = 0.0
[materials.rigid]
density = 7860.0
young_modulus = 2.1e14
poisson_ratio = 0.3
[contact]
enabled = false
[loads]
gravity = {gravity:e}
[[string]]
type = "pipe"
length = 1.0
od = 0.05
id = 0.0
elements = 10
[[disks]]
name = "disk"
at = 0.5
mass = {MASS:e}
polar_inertia = {IP:e}
diametral_inertia = {ID:e}
[[supports]]
name = "top bearing"
at = "top"
kxx = {K:e}
kyy = {K:e}
{kzz}
ktorsion = {KT:e}
[[supports]]
name = "bottom bearing"
at = "bit"
kxx = {K:e}
kyy = {K:e}
[campbell]
speeds_rpm = [0.0, 3000.0]
modes = 6
"#
    )
}

fn close(found: f64, expected: f64) -> bool {
    (found - expected).abs() <= 1e-4 * expected
}

#[test]
fn rigid_rotor_frequencies_at_rest() {
    let a = common::analysis("rigid_rotor.toml", &rigid_rotor(0.0, true));
    let w: Vec<f64> = a
        .basis
        .frequencies_hz()
        .iter()
        .map(|f| 2.0 * PI * f)
        .collect();
    let (mass, id, ip) = body();
    let bounce = (2.0 * K / mass).sqrt();
    let conical = (2.0 * K * 0.25 / id).sqrt();
    let axial = (KZZ / mass).sqrt();
    let torsional = (KT / ip).sqrt();
    let mut expected = vec![bounce, bounce, conical, conical, axial, torsional];
    expected.sort_by(f64::total_cmp);
    assert_eq!(w.len(), 6, "{w:?}");
    for (f, e) in w.iter().zip(&expected) {
        assert!(close(*f, *e), "{w:?} vs {expected:?}");
    }
    // Every dof is held by a spring: no rigid-body mode.
    assert!(a.basis.rigid_modes.is_empty() && a.basis.rigid.iter().all(|&r| !r));
    // Kinds from the disk's kinetic and the supports' strain energy.
    let kinds: Vec<Kind> = a.basis.kinds.iter().map(|k| k.kind).collect();
    let of = |value: f64| {
        let i = w.iter().position(|&x| close(x, value)).expect("found");
        kinds[i]
    };
    assert_eq!(of(axial), Kind::Longitudinal);
    assert_eq!(of(torsional), Kind::Torsional);
    assert_eq!(of(bounce), Kind::Flexural);
}

#[test]
fn conical_whirl_splits_by_the_disk_gyroscopic_moment() {
    let a = common::analysis("rigid_rotor.toml", &rigid_rotor(0.0, true));
    let c = common::campbell(&a);
    let (mass, id, ip) = body();
    let spin = 3000.0 * 2.0 * PI / 60.0;
    let kt = 2.0 * K * 0.25;
    let root = (ip * ip * spin * spin + 4.0 * id * kt).sqrt();
    let forward = (ip * spin + root) / (2.0 * id);
    let backward = (-ip * spin + root) / (2.0 * id);
    let at = &c.speeds[1];
    let w: Vec<f64> = at.modes.iter().map(|m| 2.0 * PI * m.frequency_hz).collect();
    for expected in [forward, backward, (2.0 * K / mass).sqrt()] {
        assert!(
            w.iter().any(|&x| close(x, expected)),
            "{expected} not in {w:?}"
        );
    }
}

#[test]
fn a_free_axial_motion_is_a_rigid_body_mode_and_gravity_along_it_is_an_error() {
    // Without the axial spring nothing holds the rotor along its axis.
    let a = common::analysis("rigid_rotor.toml", &rigid_rotor(0.0, false));
    let rigid: Vec<Kind> = a.basis.rigid_modes.iter().map(|r| r.kind.kind).collect();
    assert_eq!(rigid, vec![Kind::Longitudinal]);
    // The requested six modes are elastic, the rigid one comes on top (the basis may
    // widen by one to keep both copies of the shaft's first bending pair).
    assert!(a.basis.len() >= 6 && a.basis.rigid.iter().all(|&r| !r));
    assert!(a.basis.frequencies_hz().iter().all(|&f| f > 1.0));
    // Gravity along the free axis: no equilibrium, a clear error.
    let model = drillstring::Model::new(common::case_from_toml(
        "rigid_rotor.toml",
        &rigid_rotor(9.81, false),
    ))
    .expect("model");
    match statics::solve(&model.case, &model.mesh, &model.dofs) {
        Err(e @ StaticError::Unheld { .. }) => {
            let text = e.to_string();
            assert!(text.contains("rigid-body motion"), "{text}");
        }
        other => panic!("expected an unheld-load error, got {other:?}"),
    }
}

/// The free–free uniform tube of the last two tests (10 m, OD 0.1 m, ID 0.08 m, 50
/// elements, no constraint, no support, weightless, no contact), with extra tables
/// (`damping`) and the `[campbell]` keys.
fn free_free_tube(damping: &str, campbell: &str) -> String {
    format!(
        r#"
name = "free_free"
constraints = []
[well]
stations = [[0.0, 0.0, 0.0], [20.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 20.0
diameter = 1.0
friction = 0.0
[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3
[contact]
enabled = false
[loads]
gravity = 0.0
{damping}
[[string]]
type = "pipe"
length = 10.0
od = 0.1
id = 0.08
elements = 50
[campbell]
{campbell}
"#
    )
}

/// `(4.73004)² / (2 pi L²) sqrt(EI / rho A)` for the free–free tube (Hz).
fn free_free_bending_hz() -> f64 {
    let (area, inertia) = (
        common::tube_area(0.1, 0.08),
        common::tube_inertia(0.1, 0.08),
    );
    4.73004f64.powi(2) / (2.0 * PI * 100.0) * (2.1e11 * inertia / (7860.0 * area)).sqrt()
}

/// Free–free uniform tube, 10 m, OD 0.1 m, ID 0.08 m, 50 elements, no constraint, no
/// support: six rigid-body modes (two translations and two tilts, F; the axial one, L;
/// the spin, T) and the first bending pair at `f = (4.73004)² / (2 pi L²) sqrt(EI / rho
/// A)`. Tolerance 1.5e-3: the Timoshenko shear and rotary inertia lower it by ~5e-4
/// at this slenderness (L / r_g = 310).
#[test]
fn free_free_beam_has_six_rigid_body_modes_and_the_textbook_bending_frequency() {
    let text = free_free_tube("", "modes = 4");
    let (model, st) = common::statics_of("free_free.toml", &text);
    let system = drillstring::modal::system::SystemMatrices::new(&model, &st);
    let basis = drillstring::modal::basis::ModalBasis::new(&model, &system).expect("basis");
    let mut kinds = basis.rigid_kinds();
    kinds.sort();
    use Kind::*;
    assert_eq!(
        kinds,
        vec![
            Flexural,
            Flexural,
            Flexural,
            Flexural,
            Torsional,
            Longitudinal
        ]
    );
    let elastic: Vec<f64> = basis
        .frequencies_hz()
        .iter()
        .zip(&basis.rigid)
        .filter(|(_, &r)| !r)
        .map(|(&f, _)| f)
        .collect();
    let exact = free_free_bending_hz();
    for f in &elastic[..2] {
        assert!(
            (f - exact).abs() <= 1.5e-3 * exact,
            "{elastic:?} vs {exact}"
        );
    }
}

/// The same free–free tube spinning, with mass damping (c_M = 0.03 1/s): its two tilts and
/// two lateral translations are coupled by the gyroscopic terms, so they stay coordinates
/// of the reduced system; their roots at zero are flagged rigid at every speed, count as
/// stable, and give no critical speed and no instability. The elastic whirl pairs start
/// at the free–free bending frequency.
#[test]
fn a_spinning_free_free_tube_keeps_its_coupled_rigid_modes_out_of_the_results() {
    let text = free_free_tube(
        "[damping]\nmass = 0.03\n",
        "modes = 6\nspeeds_rpm = { from = 0.0, to = 3000.0, step = 100.0 }",
    );
    let a = common::analysis("free_free_spinning.toml", &text);
    assert_eq!(a.basis.rigid.iter().filter(|&&r| r).count(), 4);
    assert_eq!(a.basis.rigid_modes.len(), 2);
    let c = common::campbell(&a);
    for s in &c.speeds {
        let rigid = s.modes.iter().filter(|m| m.rigid).count();
        // Four zero roots at rest; spinning, two stay (the free translations, and one
        // tilt direction per pair whose other root becomes the slow precession).
        assert!((2..=4).contains(&rigid), "{} rpm: {rigid}", s.speed_rpm);
        assert!(s.modes.iter().filter(|m| m.rigid).all(|m| m.stable()));
    }
    assert!(c.instabilities.is_empty(), "{:?}", c.instabilities);
    assert!(c.critical_speeds.iter().all(|x| x.frequency_hz > 1.0));
    let exact = free_free_bending_hz();
    let at_rest: Vec<f64> = c.speeds[0]
        .modes
        .iter()
        .filter(|m| !m.rigid)
        .map(|m| m.frequency_hz)
        .collect();
    assert!(
        at_rest.iter().any(|f| (f - exact).abs() <= 1.5e-3 * exact),
        "{at_rest:?} vs {exact}"
    );
}
