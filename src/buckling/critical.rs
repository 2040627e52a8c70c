//! The critical WOB. Linearized (MODEL.md §12): the smallest `lambda > 0` for which the
//! static tangent `K_a + K_GF(F_dead + lambda F_unit) + K_b` is singular, around a static
//! state, found by a safeguarded Newton search on the inertia of the band LDLᵀ (each count
//! is a Sturm count of the pencil `(K_a + K_GF(F_dead) + K_b, -K_GF(F_unit))`;
//! `linalg::eigen::Pencil::critical_search` on `StaticTangent::pencil`), with its first
//! buckling mode. At its own state
//! (MODEL.md §13, what `critical_wob` reports): the fixed point `W = lambda(W)` of that
//! search about the equilibrium at `W`, by under-relaxed iteration from the case's state.

use crate::linalg::eigen::CriticalFactor;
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
    /// The value linearized about the case's own state (MODEL.md §12), when found.
    pub linearized: Option<f64>,
}

impl CriticalWob {
    fn none(reason: String) -> CriticalWob {
        CriticalWob {
            value: None,
            reason: Some(reason),
            mode_md: None,
            linearized: None,
        }
    }
}

/// Share of the gap `lambda(W) − W` each iteration of the fixed point moves the WOB by:
/// under-relaxed, so that the iterates stay on the stable side of the critical WOB, where
/// the straight equilibrium converges.
const RELAXATION: f64 = 0.9;

/// The iterates stay this far (relative) below the value about the last state: the
/// straight equilibrium converges slowly as the tangent nears singular (on the paper S
/// well, 15 Newton iterations at 10 % below the critical WOB, 355–497 at 5 % and below),
/// and the value about a state that near is the fixed point but for the slope of the value
/// in the WOB times the margin (docs/buckling.md).
const MARGIN: f64 = 0.1;

/// The fixed point has converged when two successive values differ by less than this
/// (relative), or when the WOB is this close to the value about its own state.
const FIXED_POINT_TOLERANCE: f64 = 1e-3;

/// Static solves the fixed point may take.
const FIXED_POINT_SOLVES: usize = 8;

/// The critical WOB of `model` at its own state (MODEL.md §13): the fixed point of the
/// linearized search, started from the case's static solution. Where an iterate's statics
/// fails, the last value found stands, and `reason` says why it is not the fixed point.
pub fn critical_wob(model: &Model, statics: &StaticSolution) -> CriticalWob {
    let first = linearized(model, statics);
    let case = &model.case;
    let on_bottom = case.statics.bit_on_bottom(&case.loads);
    let wob = case.statics.bit_loads(&case.loads).0;
    let (Some(lambda), true) = (first.value, on_bottom) else {
        return first;
    };
    let mut best = CriticalWob {
        linearized: Some(lambda),
        ..first
    };
    let mut at = (wob, lambda);
    let mut warm = statics.displacements.clone();
    for _ in 0..FIXED_POINT_SOLVES {
        let (w, l) = at;
        // The iterates stay MARGIN below the value about the last state; once there, the
        // fixed point is known to the slope of the value in the WOB times that margin.
        let next = (w + RELAXATION * (l - w)).min((1.0 - MARGIN) * l);
        if next <= w * (1.0 + FIXED_POINT_TOLERANCE) {
            break;
        }
        let mut c = case.clone();
        c.loads.wob = next;
        // Warm-started only: a state Newton reaches slowly is not worth a cold solve here;
        // the value about the last state stands, and the reason says so.
        let solved = crate::statics::solve_warm(&c, &model.mesh, &model.dofs, &warm);
        let st = match solved {
            Ok(st) if !st.stability.is_unstable() && st.stability.straight_found => st,
            Ok(_) | Err(_) => {
                best.reason = Some(format!(
                    "linearized about the equilibrium at a WOB of {:.1} kN: no stable straight equilibrium was found at {:.1} kN to iterate on",
                    w / 1e3,
                    next / 1e3
                ));
                break;
            }
        };
        let found = linearized_at(model, &st, next);
        let Some(value) = found.value else {
            best.reason = found.reason;
            break;
        };
        let converged = (value - l).abs() <= FIXED_POINT_TOLERANCE * value;
        best = CriticalWob {
            linearized: Some(lambda),
            ..found
        };
        warm = st.displacements;
        at = (next, value);
        if converged {
            break;
        }
    }
    best
}

/// The critical WOB of `model` linearized about its static solution (MODEL.md §12).
pub fn linearized(model: &Model, statics: &StaticSolution) -> CriticalWob {
    linearized_at(
        model,
        statics,
        model.case.statics.bit_loads(&model.case.loads).0,
    )
}

/// [`linearized`] about `statics`, the equilibrium of `model` at a WOB of `wob`.
fn linearized_at(model: &Model, statics: &StaticSolution, wob: f64) -> CriticalWob {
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
    let search = t.pencil(&dead, unit).critical_search(upper);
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
                linearized: Some(lambda),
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
