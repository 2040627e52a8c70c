//! The critical WOB (MODEL.md §12): the smallest `lambda > 0` for which the static tangent
//! `K_a + K_GF(F_dead + lambda F_unit) + K_b` is singular, around the static state of the
//! case, found by a safeguarded Newton search on the inertia of the band LDLᵀ (each count
//! is a Sturm count of the pencil `(K_a + K_GF(F_dead) + K_b, -K_GF(F_unit))`;
//! `statics::tangent::critical_search`), with its first buckling mode.

use crate::statics::tangent::{self, CriticalFactor};
use crate::statics::StaticSolution;
use crate::Model;

/// The search goes up to this many times the string's buoyed weight, or the case's WOB
/// where that is larger.
pub const RANGE: f64 = 10.0;

/// The critical WOB, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalWob {
    /// N.
    pub value: Option<f64>,
    /// Why `value` is `None`.
    pub reason: Option<String>,
    /// Where the first buckling mode moves the string most (MD, m).
    pub mode_md: Option<f64>,
}

impl CriticalWob {
    fn none(reason: String) -> CriticalWob {
        CriticalWob {
            value: None,
            reason: Some(reason),
            mode_md: None,
        }
    }
}

/// The critical WOB of `model` around its static solution.
pub fn critical_wob(model: &Model, statics: &StaticSolution) -> CriticalWob {
    let stability = &statics.stability;
    if !stability.straight_found {
        return CriticalWob::none(
            "Newton found no straight equilibrium to judge it on (the string is past buckling)"
                .into(),
        );
    }
    let Some(unit) = &stability.unit_wob_axial_force else {
        return CriticalWob::none(if stability.tangent.bit_axial.is_none() {
            "the bit is held axially: a WOB loads nothing".into()
        } else {
            "the static tangent is singular: no unit-WOB response".into()
        });
    };
    // The WOB of the solution's operation (0 off bottom).
    let wob = model.case.statics.bit_loads(&model.case.loads).0;
    let weight: f64 = model
        .mesh
        .elements
        .iter()
        .map(|el| crate::statics::buoyed_weight(&model.case, &el.section).abs() * el.length)
        .sum();
    // Not tied to the case's WOB (issue 25): up to ten times the string's weight, or the
    // case's WOB where that is larger.
    let (upper, scale_name) = if wob > weight {
        (RANGE * wob, "the case's WOB")
    } else {
        (RANGE * weight, "the string's buoyed weight")
    };
    if upper.is_nan() || upper <= 0.0 {
        return CriticalWob::none(
            "the case has no WOB and the string no weight: nothing sets the range of the search"
                .into(),
        );
    }
    let dead: Vec<f64> = statics
        .axial_force
        .iter()
        .zip(unit)
        .map(|(f, u)| f - wob * u)
        .collect();
    let t = &stability.tangent;
    let search = tangent::critical_search(t, &dead, unit, upper);
    match search.factor {
        CriticalFactor::Found(lambda) => {
            // The first buckling mode: the tangent's null vector at the critical WOB.
            let mode_md = search
                .mode
                .map(|phi| crate::statics::peak_lateral_md(&model.mesh, &model.dofs, &phi));
            CriticalWob {
                value: Some(lambda),
                reason: None,
                mode_md,
            }
        }
        CriticalFactor::UnstableWithout(count) => CriticalWob::none(format!(
            "the string is unstable without WOB ({count} negative eigenvalue(s) of the static tangent with the WOB taken off)"
        )),
        CriticalFactor::NoneBelow(u) => CriticalWob::none(format!(
            "no buckling below {:.1} kN ({RANGE} times {scale_name})",
            u / 1e3
        )),
        CriticalFactor::Undetermined => CriticalWob::none(
            "the inertia of the static tangent could not be determined (an untrusted LDLᵀ)"
                .into(),
        ),
    }
}
