//! # A pipe buckled into a helix in a horizontal hole: pitch and contact force
//!
//! **References.** Lubinski, Althouse & Logan (1962, JPT 14(6)), helical buckling of
//! tubing sealed in packers: a pipe compressed by `F` and held in a cylinder of radial
//! clearance `r` lies in a helix of pitch `p = 2π sqrt(2 EI / F)`. Mitchell (1986, SPE
//! Drilling Engineering 1(3)), the same helix in a horizontal hole: the wall's contact
//! force per length is `w_c = r F² / (4 EI) + w cos θ`, whose average over a pitch is
//! `r F² / (4 EI)` (θ, the angle from the low side, turns through 2π in a pitch).
//!
//! **Case.** 200 m of 5 in pipe (OD 0.127, ID 0.1086 m, steel 7850 kg/m³, E 2.1e11 Pa) in
//! an 8½ in (0.2159 m) horizontal hole from the surface, no fluid, no friction, top clamped
//! and bit pinned at the hole centre (the default constraints). EI = 1.2478e6 N m²,
//! w = 262.19 N/m, r = 0.04445 m: Dawson–Paslay `F_s` = 171.6 kN, Chen's helical load
//! `F_h = 2√2 sqrt(EI w / r)` = 242.7 kN. WOB = 485.4 kN = 2 `F_h`, the same compression
//! all along (no axial weight in a horizontal hole): `p` = 14.247 m, `r F²/(4 EI)` =
//! 2098.3 N/m.
//!
//! **What is checked.** The straight equilibrium is unstable; the statics finds the stable
//! buckled one in contact (MODEL.md §12, `statics::buckled`): every node of the middle on
//! the wall, and a helix; `buckled_ranges` from the solved shape is one range over the
//! pipe, and the element states read from the geometry are helical over at least 80 % of
//! the middle, and not where the helix changes hand (there the force alone would say
//! helical). The solved string turns one way over long stretches and the
//! other way over others (both hands are equilibria; the turn reverses where a stretch
//! meets the next): the check is on the longest stretch of one hand between 20 m and
//! 180 m, trimmed by half a pitch at each end, over a whole number of pitches.
//!
//! **Tolerances.** Mesh: 400 elements (0.5 m, 28 a pitch) and 800 gave a pitch of
//! 14.368 and 14.366 m and a contact force of 2075.7 and 2072.8 N/m over 10–90 m: converged
//! to 1e-4 and 1.5e-3. The solution's pitch is 0.8 % above Lubinski's, its contact force
//! within 1.2 % of Mitchell's average; both references are for a uniform helix, and the
//! weight (w / w_c = 0.125 here) makes this one non-uniform (Mitchell's `w cos θ` term
//! shifts the contact along the turn). Hence 2 % on the pitch and 3 % on the force.

use crate::common;

use std::f64::consts::PI;

const LENGTH: f64 = 200.0;
const WOB: f64 = 485_400.0;
const EI: f64 =
    2.1e11 * PI / 64.0 * (0.127f64 * 0.127 * 0.127 * 0.127 - 0.1086 * 0.1086 * 0.1086 * 0.1086);
const CLEARANCE: f64 = (0.2159 - 0.127) / 2.0;

fn case() -> String {
    format!(
        r#"
name = "helical_buckling_horizontal"

[well]
stations = [[0.0, 90.0, 0.0], [{LENGTH:?}, 90.0, 0.0]]

[[well.sections]]
bottom_md = {LENGTH:?}
diameter = 0.2159
friction = 0.0

[materials.steel]
density = 7850.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[loads]
gravity = 9.81
wob = {WOB:?}
tob = 0.0

[static]
friction = false

[[string]]
type = "pipe"
length = {LENGTH:?}
od = 0.127
id = 0.1086
elements = 400
"#
    )
}

#[test]
fn helix_pitch_and_contact_force_against_lubinski_and_mitchell() {
    let mut run =
        drillstring::Run::new(common::case_from_toml("helix.toml", &case())).expect("model");
    let st = run.statics().expect("the buckled equilibrium").clone();
    assert!(
        st.stability.buckled,
        "the statics solved the buckled string"
    );
    assert_eq!(
        st.stability.negative,
        Some(0),
        "the buckled equilibrium is stable"
    );
    let b = run.buckling.clone().expect("buckling stage");
    assert!(b.buckled && !b.buckled_ranges.is_empty());
    // One buckled range from the geometry, over (nearly) the whole pipe: the helix comes
    // back to the low side once a turn, which does not end it.
    assert_eq!(b.buckled_ranges.len(), 1, "{:?}", b.buckled_ranges);
    let (top, bottom) = b.buckled_ranges[0];
    assert!(top < 10.0 && bottom > 190.0, "{top}-{bottom} m");
    // The states read from the solved geometry: helical along the middle but where the
    // helix changes hand (a few metres at each of two places).
    let middle: Vec<_> = b
        .elements
        .iter()
        .filter(|e| e.md_top >= 20.0 && e.md_bottom <= 180.0)
        .collect();
    let helical = middle
        .iter()
        .filter(|e| e.state == drillstring::buckling::criteria::State::Helical)
        .count();
    assert!(
        helical * 10 >= middle.len() * 8,
        "{helical} of {} elements helical",
        middle.len()
    );
    // Where the hand changes the angle swings back: not helical there, although the
    // closed-form criterion on the force (2 F_h everywhere) says helical: the states are
    // the geometry's.
    assert!(helical < middle.len(), "every element helical");
    let critical = b
        .critical
        .value
        .expect("critical WOB of the straight string");
    assert!(critical < WOB, "{critical}");

    let nodes = &run.model.mesh.nodes;
    let md: Vec<f64> = nodes.iter().map(|n| n.md).collect();
    let (u, v): (Vec<f64>, Vec<f64>) = (0..nodes.len())
        .map(|k| (st.displacements[6 * k], st.displacements[6 * k + 1]))
        .unzip();
    // On the wall in the middle.
    for k in 0..nodes.len() {
        if (20.0..=180.0).contains(&md[k]) {
            let radius = u[k].hypot(v[k]);
            assert!(
                (radius - CLEARANCE).abs() < 0.01 * CLEARANCE,
                "node at MD {} m: {radius} m from the axis",
                md[k]
            );
        }
    }
    // The angle from the low side, unwrapped along the string.
    let mut angle = vec![v[0].atan2(u[0])];
    for k in 1..nodes.len() {
        let raw = v[k].atan2(u[k]);
        let last = angle[k - 1];
        let step = (raw - last + PI).rem_euclid(2.0 * PI) - PI;
        angle.push(last + step);
    }
    // The longest stretch of one hand in the middle.
    let middle: Vec<usize> = (0..nodes.len())
        .filter(|&k| (20.0..=180.0).contains(&md[k]))
        .collect();
    let (mut best, mut start) = ((0, 0), middle[0]);
    for w in middle.windows(2) {
        let (a, b) = (w[0], w[1]);
        let turning = |k: usize| (angle[k + 1] - angle[k]).signum();
        if b + 1 < nodes.len() && turning(b) != turning(a) {
            start = b;
        }
        if md[b] - md[start] > md[best.1] - md[best.0] {
            best = (start, b);
        }
    }
    let pitch = 2.0 * PI * (2.0 * EI / WOB).sqrt();
    assert!(
        md[best.1] - md[best.0] > 3.0 * pitch,
        "longest one-handed stretch only {:.1}-{:.1} m",
        md[best.0],
        md[best.1]
    );
    // Trim half a pitch at each end, keep a whole number of solved pitches.
    let first = (best.0..=best.1)
        .find(|&k| md[k] >= md[best.0] + 0.5 * pitch)
        .expect("trimmed start");
    let turns = ((angle[best.1] - angle[first]).abs() / (2.0 * PI) - 0.5).floor();
    assert!(turns >= 2.0, "{turns} turns");
    let last = (first..=best.1)
        .find(|&k| (angle[k] - angle[first]).abs() >= 2.0 * PI * turns)
        .expect("a whole number of turns");
    let solved_pitch = (md[last] - md[first]) / turns;
    assert!(
        (solved_pitch / pitch - 1.0).abs() < 0.02,
        "pitch {solved_pitch:.3} m against Lubinski's {pitch:.3} m"
    );
    // Contact force per length over those turns: each node's force stands for its share
    // of the length (half of each element meeting there).
    let mut force = 0.0;
    for k in first..=last {
        let share = if k == first {
            0.5 * (md[k + 1] - md[k])
        } else if k == last {
            0.5 * (md[k] - md[k - 1])
        } else {
            0.5 * (md[k + 1] - md[k - 1])
        };
        force += st.contacts[k].normal_force * share / (0.5 * (md[k + 1] - md[k - 1]));
    }
    let per_length = force / (md[last] - md[first]);
    let mitchell = CLEARANCE * WOB * WOB / (4.0 * EI);
    assert!(
        (per_length / mitchell - 1.0).abs() < 0.03,
        "contact force {per_length:.1} N/m against Mitchell's {mitchell:.1} N/m"
    );
}
