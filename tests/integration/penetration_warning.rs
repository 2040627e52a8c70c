//! # A contact law that lets the string sink millimetres into the wall is warned of
//!
//! **Source.** MODEL.md §5: the regularized normal force `f(G) = Kc(G) G + kc/(pi² lambda)`
//! with `Kc(G) -> kc` for `lambda G >> 1`, at each node. A node carries the lateral load of
//! half of each element beside it, so its penetration under a given load per metre grows
//! with the element length: `G = (q l - kc/(pi² lambda)) / kc`. Robustness seeds 279 and 348
//! (docs/robustness.md) sank 5.3 and 11.7 mm into the wall under node forces of 53 and 117
//! kN on 28.5 m elements; halving the elements of 348 gave 6.1, then 3.2 mm.
//!
//! **Problem.** A uniform 5 in pipe lying on the low side of a straight hole inclined 60°
//! from the surface (as in `inclined_hole_soft_string.rs`), no friction, mud 1200 kg/m³:
//! `q = w_b sin 60° = 222.447 × 0.866025 = 192.645 N/m` on the wall, far from the ends a
//! uniform offset (the element's end moments cancel), so every interior node carries
//! exactly `q l`. A soft wall, `kc = 2e5 N/m`, `lambda = 7e7 1/m` (tail 2.9e-4 N):
//! - 2 m elements: `G = 385.29 / 2e5 = 1.926 mm` in the interior; the deepest node, next
//!   to the bit held on the axis (bending holds a few metres of string on it), is below
//!   the 5 mm of `statics::PENETRATION_WARNING_M`: no warning;
//! - 8 m elements: `G = 1541.2 / 2e5 = 7.706 mm` in the interior: the warning, naming the
//!   deepest node's depth and force and the cure.
//!
//! **Tolerance.** The interior penetration against the closed form: 1e-6 relative (the
//! uniform offset is exact; `Kc(G)` differs from `kc` by `kc / (pi² lambda G)` ~ 2e-7 of
//! it at these depths, included in the closed form through the law itself).

use crate::common;

use common::statics_of;
use drillstring::fe::contact::ContactLaw;
use drillstring::Run;

const Q: f64 = 222.447_f64 * 0.866_025_403_784_438_6;

fn case_text(elements: usize) -> String {
    format!(
        r#"
name = "penetration_warning"

[well]
stations = [[0.0, 60.0, 0.0], [1000.0, 60.0, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = 1000.0
diameter = 0.2159
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[contact]
stiffness = 2.0e5
regularization = 7.0e7

[loads]
gravity = 9.81
wob = 0.0
tob = 0.0

[[string]]
type = "pipe"
name = "5 in pipe"
length = 1000.0
od = 0.127
id = 0.1086
elements = {elements}

[static]
friction = false
"#
    )
}

/// The interior nodes' largest penetration (m), `G` of `f(G) = q l`, the deepest node's
/// penetration and force, and the run's warnings shown in SI.
fn penetration(elements: usize) -> (f64, f64, (f64, f64), Vec<String>) {
    let text = case_text(elements);
    let file = format!("penetration_warning_{elements}.toml");
    let (model, st) = statics_of(&file, &text);
    let l = 1000.0 / elements as f64;
    let law = ContactLaw {
        stiffness: 2.0e5,
        regularization: 7.0e7,
    };
    // Solve f(G) = q l for G by Newton on the law itself (the closed form's `Kc(G)`).
    let load = Q * l;
    let mut g = load / law.stiffness;
    for _ in 0..50 {
        let (f, df) = law.force_magnitude(g);
        g -= (f - load) / df;
    }
    let interior = model
        .mesh
        .nodes
        .iter()
        .zip(&st.contacts)
        .filter(|(n, _)| n.md > 150.0 && n.md < 850.0)
        .map(|(_, c)| c.gap)
        .fold(f64::NEG_INFINITY, f64::max);
    let deepest = st
        .contacts
        .iter()
        .max_by(|a, b| a.gap.total_cmp(&b.gap))
        .map(|c| (c.gap, c.normal_force))
        .expect("contacts");
    let mut run = Run::new(model.case.clone()).expect("model");
    run.statics().expect("statics");
    let units = &run.model.case.units;
    let warnings = run.warnings.iter().map(|w| w.show(units)).collect();
    (interior, g, deepest, warnings)
}

#[test]
fn a_few_millimetres_pass_silently() {
    let (found, exact, (deepest, _), warnings) = penetration(500);
    assert!(
        (found - exact).abs() <= 1e-6 * exact,
        "{found} against {exact}"
    );
    assert!((exact - 1.926e-3).abs() < 1e-6, "{exact}");
    assert!(deepest < 5e-3, "{deepest}");
    assert!(
        !warnings.iter().any(|w| w.starts_with("contact:")),
        "{warnings:?}"
    );
}

#[test]
fn more_than_five_millimetres_are_warned_with_the_cause_and_the_cure() {
    let (found, exact, (deepest, force), warnings) = penetration(125);
    assert!(
        (found - exact).abs() <= 1e-6 * exact,
        "{found} against {exact}"
    );
    assert!((exact - 7.706e-3).abs() < 1e-6, "{exact}");
    let warning = warnings
        .iter()
        .find(|w| w.starts_with("contact: the string sinks"))
        .unwrap_or_else(|| panic!("no penetration warning in {warnings:?}"));
    // The deepest node's depth and force, at the warning's resolution (0.1 mm; 0.1 kN).
    assert!(deepest >= found, "{deepest} {found}");
    assert!(warning.contains(&format!("{deepest:.4} m")), "{warning}");
    assert!(
        warning.contains(&format!("{:.1} kN", force / 1e3)),
        "{warning}"
    );
    assert!(
        warning.contains("contact.stiffness 200000 N/m"),
        "{warning}"
    );
    assert!(warning.contains("shorter elements"), "{warning}");
}
