//! The buckling stage: stability of the static solution, the critical WOB, the states
//! along the string (MODEL.md §12, `docs/buckling.md`).
//!
//! Files: `criteria` (the closed-form sinusoidal and helical critical forces of a
//! section in its hole), `critical` (the critical WOB from the static tangent),
//! `states` (the state of every element); here: the stage's result.

pub mod criteria;
pub mod critical;
pub mod states;

pub use critical::CriticalWob;
pub use states::ElementState;

use crate::case::units::Quantity::{Depth, Force};
use crate::case::Warning;
use crate::statics::StaticSolution;
use crate::Model;

/// What the buckling stage finds on a static solution.
#[derive(Debug, Clone)]
pub struct Buckling {
    pub critical: CriticalWob,
    /// Negative eigenvalues of the static tangent at the equilibrium (`None`: not
    /// determined).
    pub negative: Option<usize>,
    /// The equilibrium found is unstable: the string is past buckling (and no buckled
    /// equilibrium was solved: contact disabled).
    pub unstable: bool,
    /// The straight equilibrium was unstable and the statics solved the buckled one, in
    /// contact with the wall (`statics::buckled`).
    pub buckled: bool,
    /// Where the lowest unstable mode moves the string most (MD, m).
    pub unstable_md: Option<f64>,
    /// Every element's axial force, critical forces and state.
    pub elements: Vec<ElementState>,
    /// MD ranges (top, bottom) of the buckled shape when solved, else of the elements past
    /// the sinusoidal critical force.
    pub buckled_ranges: Vec<(f64, f64)>,
    /// One line each: what the user should know (shown in the case's units).
    pub warnings: Vec<Warning>,
}

/// The buckling stage on the static solution `statics` of `model`.
pub fn analyse(model: &Model, statics: &StaticSolution) -> Buckling {
    let critical = critical::critical_wob(model, statics);
    let mut elements = states::element_states(model, statics);
    let stability = &statics.stability;
    let buckled_ranges = match &stability.departure {
        Some(departure) => {
            let ranges = states::ranges_of_buckled_shape(model, statics, departure);
            states::states_from_geometry(model, statics, &ranges, &mut elements);
            // The ranges span the elements the geometry finds buckled in them.
            let inside: Vec<states::ElementState> = elements
                .iter()
                .filter(|e| ranges.iter().any(|r| e.md_top >= r.0 && e.md_bottom <= r.1))
                .cloned()
                .collect();
            states::ranges_past_sinusoidal(&inside)
        }
        None => states::ranges_past_sinusoidal(&elements),
    };
    let unstable = stability.is_unstable();
    let mut warnings = Vec::new();
    let critical_text = match critical.value {
        Some(v) => Warning::new(" (critical WOB ").value(Force, v, 1).text(")"),
        None => Warning::default(),
    };
    // The first four MD ranges, "1200.0-1350.0 m, ...".
    let md_list = || {
        let ranges = buckled_ranges
            .iter()
            .take(4)
            .map(|r| Warning::default().range(Depth, r.0, r.1, 1));
        Warning::default().join(ranges, ", ")
    };
    if stability.buckled {
        warnings.push(
            Warning::new(if stability.straight_found {
                "BUCKLED: the straight equilibrium is unstable"
            } else {
                "BUCKLED: Newton found no straight equilibrium (past buckling)"
            })
            .then(critical_text.clone())
            .text("; the statics solved the buckled string in contact with the wall, MD ")
            .then(md_list())
            .text(" (buckled_ranges)"),
        );
        if stability.push_left_out > 0 {
            warnings.push(format!(
                "the rotating buckled string: at {} node(s) that buckled away from the straight equilibrium the circumferential friction acts by its torque and leaves out its lateral push, which nothing holds there (a helix turning about the hole); torque and drag carry the full friction (docs/buckling.md)",
                stability.push_left_out
            ).into());
        }
    }
    if unstable {
        let why = match &stability.search_failure {
            Some(reason) => format!("no stable buckled equilibrium was found ({reason})"),
            None => "with contact disabled no buckled equilibrium is solved".into(),
        };
        let at = stability
            .unstable_md
            .map(|md| Warning::new(", its lowest mode largest near MD ").value(Depth, md, 1))
            .unwrap_or_default();
        warnings.push(
            Warning::new(format!(
                "BUCKLED: the static equilibrium found is unstable ({} negative eigenvalue(s) of the tangent K_a + K_GF + K_b",
                stability.negative.unwrap_or(0)
            ))
            .then(at)
            .text(")")
            .then(critical_text)
            .text(format!(": the string is past buckling, and {why}; the statics and the Campbell diagram are those of this unstable equilibrium")),
        );
    } else if stability.negative.is_none() {
        warnings.push("the stability of the static equilibrium could not be judged: the LDLᵀ of its tangent is not trusted".into());
    }
    let helical = elements
        .iter()
        .filter(|e| e.state == criteria::State::Helical)
        .count();
    let sinusoidal = elements
        .iter()
        .filter(|e| e.state == criteria::State::Sinusoidal)
        .count();
    if helical + sinusoidal > 0 {
        let more = if buckled_ranges.len() > 4 {
            ", ..."
        } else {
            ""
        };
        warnings.push(
            Warning::new(format!(
                "compression above the closed-form critical force in {sinusoidal} element(s) (sinusoidal) and {helical} (helical), MD "
            ))
            .then(md_list())
            .text(format!("{more} (buckling.csv)")),
        );
    }
    Buckling {
        critical,
        negative: stability.negative,
        unstable,
        buckled: stability.buckled,
        unstable_md: stability.unstable_md,
        elements,
        buckled_ranges,
        warnings,
    }
}
