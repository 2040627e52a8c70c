//! A stabilizer with a finite blade stiffness (`stiffness` on a `stabilizer` component):
//! its gauge node is held by a lateral spring instead of u = v = 0.
//!
//! Goal: the spring replaces the constraint consistently. Limits checked:
//! - a very stiff spring (1e13 N/m, 1e6 times the collar's own lateral stiffness over a
//!   few metres) gives the frequencies of the rigid gauge to 1e-6 (the spring's
//!   compliance, ~1e-7 relative);
//! - a soft spring (1e3 N/m) lowers every lateral frequency below the rigid-gauge one,
//!   and leaves the axial and torsional ones (the spring is lateral only) to 1e-9.
//!
//! Case: `cases/vertical_pipe_in_mud.toml` with a near-bit stabilizer (1.5 m, 5 elements)
//! between the bit and the collars.

use crate::common;

use drillstring::model::dofs::Kind;

const CASE: &str = include_str!("../../cases/vertical_pipe_in_mud.toml");

fn with_stabilizer(stiffness: Option<f64>) -> String {
    let spring = stiffness
        .map(|k| format!("stiffness = {k:e}\n"))
        .unwrap_or_default();
    let stabilizer = format!(
        "[[string]]\ntype = \"stabilizer\"\nname = \"near-bit stabilizer\"\nlength = 1.5\nod = 0.1588\nid = 0.0714\nelements = 5\n{spring}\n[[string]]\ntype = \"collar\"\nname = \"drill collars\""
    );
    let text = CASE.replacen(
        "[[string]]\ntype = \"collar\"\nname = \"drill collars\"",
        &stabilizer,
        1,
    );
    assert_ne!(text, CASE, "the stabilizer was inserted");
    // Enough modes for the first axial and torsional ones to be in the basis.
    let more = text.replace("modes = 8", "modes = 300");
    assert_ne!(more, text, "the mode count was raised");
    more
}

fn frequencies(kind: Kind, stiffness: Option<f64>) -> Vec<f64> {
    let a = common::analysis("stabilizer.toml", &with_stabilizer(stiffness));
    common::frequencies_of_kind(&a.basis, kind)
}

#[test]
fn a_stiff_blade_spring_is_the_rigid_gauge() {
    let rigid = frequencies(Kind::Flexural, None);
    let stiff = frequencies(Kind::Flexural, Some(1e13));
    for (a, b) in rigid.iter().zip(&stiff) {
        assert!((a - b).abs() <= 1e-6 * a, "{rigid:?} vs {stiff:?}");
    }
}

#[test]
fn a_soft_blade_spring_lowers_only_the_lateral_frequencies() {
    let rigid = frequencies(Kind::Flexural, None);
    let soft = frequencies(Kind::Flexural, Some(1e3));
    assert!(soft[0] < rigid[0] * (1.0 - 1e-4), "{rigid:?} vs {soft:?}");
    for (a, b) in rigid.iter().zip(&soft) {
        assert!(b <= &(a * (1.0 + 1e-9)), "{rigid:?} vs {soft:?}");
    }
    for kind in [Kind::Longitudinal, Kind::Torsional] {
        let (r, s) = (frequencies(kind, None), frequencies(kind, Some(1e3)));
        assert!(
            !r.is_empty() && r.len() == s.len(),
            "{kind:?}: {r:?} vs {s:?}"
        );
        for (a, b) in r.iter().zip(&s) {
            assert!((a - b).abs() <= 1e-9 * a, "{kind:?}: {r:?} vs {s:?}");
        }
    }
}
