//! The model's notes and its departures from the paper, in short: the departures as a
//! list kept here (each checked against `docs/model-notes.md` by a test below, so that a
//! note the docs drop is dropped here too), then the topics of the notes, read from the
//! headings of `docs/model-notes.md` as it was when the program was built.

use super::markup::escape;
use std::fmt::Write as _;

const MODEL_NOTES: &str = include_str!("../../../docs/model-notes.md");

/// Where the program deliberately departs from the paper (the model of
/// `shared/MODEL.md`): (phrase of `docs/model-notes.md` it is recorded under,
/// what it means in one sentence).
const DEPARTURES: [(&str, &str); 6] = [
    (
        "Shear-consistent Timoshenko element",
        "mass, rotary inertia (rho I, not the paper's rho Ip), gyroscopic matrix and bending stiffness from the same shear-deformable shape functions.",
    ),
    (
        "Tension stiffening",
        "the static stiffness includes the geometric stiffness of the current axial forces, so a hanging string is held near the axis by its tension.",
    ),
    (
        "Axis-following torsion",
        "in the statics, torsion is a chain of springs along the curved string: without friction the torque is the TOB everywhere.",
    ),
    (
        "kc/(π² λ)",
        "the constant outward force the atan contact law leaves far from the wall (14 mN with the paper's values) is cancelled.",
    ),
    (
        "c_eta",
        "the fluid's viscous damping grows as the square root of frequency: assembled once and scaled for each basis mode.",
    ),
    (
        "Rigid-body modes",
        "a string or rotor free axially or in torsion has rigid-body modes at 0 Hz, kept out of the critical speeds and instability ranges.",
    ),
];

/// The headings of the model notes (`##` and `###`), without their module paths.
fn topics() -> Vec<String> {
    MODEL_NOTES
        .lines()
        .filter(|l| l.starts_with("## ") || l.starts_with("### "))
        .map(|l| {
            let title = l.trim_start_matches('#').trim();
            // "Statics (`src/statics.rs`)" -> "Statics".
            match title.find(" (`") {
                Some(i) => title[..i].to_string(),
                None => title.to_string(),
            }
        })
        .collect()
}

pub fn section() -> String {
    let mut s = String::from("<section id=\"model-notes\">\n<h2>Model notes</h2>\n");
    s.push_str(
        "<p>The model is the paper's (a prestressed finite-element string in its well, \
         contacts with friction, a pseudo-modal basis and the Campbell diagram of the \
         reduced system); the program departs from it on purpose in these points \
         (the full notes: <code>docs/model-notes.md</code> of the program's source):</p>\n<ul>\n",
    );
    for (name, what) in DEPARTURES {
        let _ = writeln!(
            s,
            "<li><strong>{}</strong>: {}</li>",
            escape(name),
            escape(what)
        );
    }
    s.push_str("</ul>\n<p>Topics of the model notes: ");
    s.push_str(&escape(&topics().join("; ")));
    s.push_str(".</p>\n</section>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::{topics, DEPARTURES, MODEL_NOTES};

    #[test]
    fn every_departure_is_recorded_in_the_model_notes() {
        for (name, _) in DEPARTURES {
            assert!(
                MODEL_NOTES.contains(name),
                "docs/model-notes.md no longer mentions {name:?}"
            );
        }
        let t = topics();
        assert!(t.iter().any(|x| x == "Statics"), "{t:?}");
        assert!(t.iter().all(|x| !x.contains('`')), "{t:?}");
    }
}
