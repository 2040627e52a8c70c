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

use crate::statics::StaticSolution;
use crate::Model;

/// What the buckling stage finds on a static solution.
#[derive(Debug, Clone)]
pub struct Buckling {
    pub critical: CriticalWob,
    /// Negative eigenvalues of the static tangent at the equilibrium (`None`: not
    /// determined).
    pub negative: Option<usize>,
    /// The equilibrium found is unstable: the string is past buckling.
    pub unstable: bool,
    /// Where the lowest unstable mode moves the string most (MD, m).
    pub unstable_md: Option<f64>,
    /// Every element's axial force, critical forces and state.
    pub elements: Vec<ElementState>,
    /// MD ranges (top, bottom) of the elements past the sinusoidal critical force.
    pub buckled_ranges: Vec<(f64, f64)>,
    /// One line each: what the user should know.
    pub warnings: Vec<String>,
}

/// The buckling stage on the static solution `statics` of `model`.
pub fn analyse(model: &Model, statics: &StaticSolution) -> Buckling {
    let critical = critical::critical_wob(model, statics);
    let elements = states::element_states(model, statics);
    let buckled_ranges = states::ranges_past_sinusoidal(&elements);
    let stability = &statics.stability;
    let unstable = stability.is_unstable();
    let mut warnings = Vec::new();
    if unstable {
        let at = stability
            .unstable_md
            .map(|md| format!(", its lowest mode largest near MD {md:.1} m"))
            .unwrap_or_default();
        let critical_text = match critical.value {
            Some(v) => format!(" (critical WOB {:.1} kN)", v / 1e3),
            None => String::new(),
        };
        warnings.push(format!(
            "BUCKLED: the static equilibrium found is unstable ({} negative eigenvalue(s) of the tangent K_a + K_GF + K_b{at}){critical_text}: the string is past buckling and lies against the wall; the buckled equilibrium is not solved (docs/buckling.md), so the statics and the Campbell diagram are those of the straight, unstable string",
            stability.negative.unwrap_or(0)
        ));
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
        let md = |r: &(f64, f64)| format!("{:.1}-{:.1} m", r.0, r.1);
        let list: Vec<String> = buckled_ranges.iter().take(4).map(md).collect();
        let more = if buckled_ranges.len() > 4 {
            ", ..."
        } else {
            ""
        };
        warnings.push(format!(
            "compression above the closed-form critical force in {sinusoidal} element(s) (sinusoidal) and {helical} (helical), MD {}{more} (buckling.csv)",
            list.join(", ")
        ));
    }
    Buckling {
        critical,
        negative: stability.negative,
        unstable,
        unstable_md: stability.unstable_md,
        elements,
        buckled_ranges,
        warnings,
    }
}
