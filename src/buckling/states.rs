//! The buckling state of every element from its axial force and the closed-form
//! critical forces of its section in its local hole (`criteria`; MODEL.md §12 and the
//! buckling issue: Dawson–Paslay and Chen in inclined holes, Lubinski–Wu in vertical
//! ones, the bend's lateral load in curved ones).

use super::criteria::{Bend, SectionInHole, State};
use crate::linalg::vec3;
use crate::statics::StaticSolution;
use crate::Model;

/// One element's row of `buckling.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementState {
    pub element: usize,
    pub md_top: f64,
    pub md_bottom: f64,
    /// N, tension positive.
    pub axial_force: f64,
    /// Critical compressions (N, positive; infinite where the body has no clearance).
    pub f_sinusoidal: f64,
    pub f_helical: f64,
    pub state: State,
}

/// The section of element `e` in its hole: EI and buoyed weight of its own section, the
/// radial clearance of that section's outer diameter, the inclination of its chord and
/// the hole's curvature there (the change of the chord direction between its
/// neighbours, with the direction it bends toward from the high side).
pub fn section_in_hole(model: &Model, e: usize) -> SectionInHole {
    let mesh = &model.mesh;
    let el = &mesh.elements[e];
    let s = &el.section;
    let tangent = |k: usize| mesh.elements[k].frame[2];
    let t = tangent(e);
    let inclination = t[2].clamp(-1.0, 1.0).acos();
    let (before, after) = (e.saturating_sub(1), (e + 1).min(mesh.elements.len() - 1));
    let bend = if after > before {
        let span = 0.5 * (mesh.elements[before].length + mesh.elements[after].length)
            + if after - before == 2 { el.length } else { 0.0 };
        let change = vec3::sub(tangent(after), tangent(before));
        let curvature = vec3::norm(change) / span.max(f64::MIN_POSITIVE);
        // The high side: "up" (-tvd) without its component along the string.
        let up = [0.0, 0.0, -1.0];
        let high = vec3::sub(up, vec3::scale(t, vec3::dot(up, t)));
        let toolface = if vec3::norm(high) > 1e-9 && curvature > 0.0 {
            let h = vec3::normalized(high);
            let side = vec3::normalized(vec3::cross(t, h));
            vec3::dot(change, side).atan2(vec3::dot(change, h))
        } else {
            0.0
        };
        Bend {
            curvature,
            toolface,
        }
    } else {
        Bend::STRAIGHT
    };
    SectionInHole {
        bending_stiffness: s.young_modulus * s.inertia,
        buoyed_weight: crate::statics::buoyed_weight(&model.case, s),
        radial_clearance: el.hole_radius - s.outer_radius,
        inclination,
        bend,
    }
}

/// Every element's state under the static axial force.
pub fn element_states(model: &Model, statics: &StaticSolution) -> Vec<ElementState> {
    model
        .mesh
        .elements
        .iter()
        .enumerate()
        .map(|(e, el)| {
            let section = section_in_hole(model, e);
            let limits = section.limits();
            let axial_force = statics.axial_force[e];
            ElementState {
                element: e,
                md_top: el.md_top,
                md_bottom: el.md_bottom,
                axial_force,
                f_sinusoidal: limits.sinusoidal,
                f_helical: limits.helical,
                state: super::criteria::state(axial_force, &limits),
            }
        })
        .collect()
}

/// Gaps (m) shorter than this do not end a range: a tool joint, stiffer than the pipe
/// body on either side of it, does not stop the body from buckling.
const RANGE_GAP: f64 = 1.0;

/// MD ranges (top, bottom) of the elements past the sinusoidal critical force.
pub fn ranges_past_sinusoidal(elements: &[ElementState]) -> Vec<(f64, f64)> {
    let mut ranges: Vec<(f64, f64)> = Vec::new();
    for e in elements.iter().filter(|e| e.state != State::None) {
        match ranges.last_mut() {
            Some(last) if e.md_top - last.1 < RANGE_GAP => last.1 = e.md_bottom,
            _ => ranges.push((e.md_top, e.md_bottom)),
        }
    }
    ranges
}

/// A node of a buckled solution is part of the buckled shape when it has moved by more
/// than this fraction of its clearance from the straight equilibrium.
const DEPARTED: f64 = 0.5;

/// MD ranges (top, bottom) of the elements whose two nodes the buckled solution moved
/// away from the straight equilibrium (`departure`: per node, a fraction of the
/// clearance), gaps under [`RANGE_GAP`] merged.
pub fn ranges_of_buckled_shape(model: &Model, departure: &[f64]) -> Vec<(f64, f64)> {
    let mut ranges: Vec<(f64, f64)> = Vec::new();
    for el in &model.mesh.elements {
        let moved = |k: usize| departure.get(k).is_some_and(|&d| d > DEPARTED);
        if !(moved(el.top) && moved(el.bottom)) {
            continue;
        }
        let (top, bottom) = (el.md_top, el.md_bottom);
        match ranges.last_mut() {
            Some(last) if top - last.1 < RANGE_GAP => last.1 = bottom,
            _ => ranges.push((top, bottom)),
        }
    }
    ranges
}
