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
/// clearance). A gap shorter than [`RANGE_GAP`] or than the local helical pitch
/// `2π sqrt(2 EI / |F|)` of a compressed element does not end a range: a helix or a snake
/// on the low side of an inclined hole comes back past where the straight string lay once
/// a turn or a wave.
pub fn ranges_of_buckled_shape(
    model: &Model,
    statics: &StaticSolution,
    departure: &[f64],
) -> Vec<(f64, f64)> {
    let mut ranges: Vec<(f64, f64)> = Vec::new();
    for (e, el) in model.mesh.elements.iter().enumerate() {
        let moved = |k: usize| departure.get(k).is_some_and(|&d| d > DEPARTED);
        // An element in tension is never buckled, however far its neighbours moved it.
        if !(moved(el.top) && moved(el.bottom)) || statics.axial_force[e] >= 0.0 {
            continue;
        }
        let compression = -statics.axial_force[e];
        let pitch = if compression > 0.0 {
            let ei = el.section.young_modulus * el.section.inertia;
            2.0 * std::f64::consts::PI * (2.0 * ei / compression).sqrt()
        } else {
            0.0
        };
        let (top, bottom) = (el.md_top, el.md_bottom);
        match ranges.last_mut() {
            Some(last) if top - last.1 < RANGE_GAP.max(pitch) => last.1 = bottom,
            _ => ranges.push((top, bottom)),
        }
    }
    ranges
}

/// The least swing of the contact angle (rad) over a pitch of a buckled element: a string
/// lying on the wall at one angle, as the rotating friction sets it, swings by none.
const SWING: f64 = 0.2;

/// The state of the elements of a solved buckled shape, read from the geometry (the
/// buckling issue: "from the solved geometry where the string is buckled"): in each range
/// of `ranges`, an element whose contact angle `atan2(v, u)` turns, over a window of one
/// local helical pitch `p = 2π sqrt(2 EI / |F|)` (Lubinski) centred on it, at a rate of at
/// least half a turn a pitch is `helical`; one that does not (the angle swings back and
/// forth, a snake on the wall) is `sinusoidal`; one in tension, or whose contact angle
/// swings by less than [`SWING`] over the window, is not buckled. Elements outside the
/// ranges keep their state from the force.
pub fn states_from_geometry(
    model: &Model,
    statics: &StaticSolution,
    ranges: &[(f64, f64)],
    elements: &mut [ElementState],
) {
    let mesh = &model.mesh;
    let d = &statics.displacements;
    for &(top, bottom) in ranges {
        // The nodes of the range and their unwrapped contact angle.
        let nodes: Vec<usize> = (0..mesh.nodes.len())
            .filter(|&k| mesh.nodes[k].md >= top && mesh.nodes[k].md <= bottom)
            .collect();
        if nodes.len() < 3 {
            continue;
        }
        let mut angle: Vec<f64> = Vec::with_capacity(nodes.len());
        for &k in &nodes {
            let raw = d[6 * k + 1].atan2(d[6 * k]);
            let next = match angle.last() {
                Some(&last) => {
                    last + (raw - last + std::f64::consts::PI)
                        .rem_euclid(2.0 * std::f64::consts::PI)
                        - std::f64::consts::PI
                }
                None => raw,
            };
            angle.push(next);
        }
        let md: Vec<f64> = nodes.iter().map(|&k| mesh.nodes[k].md).collect();
        for state in elements
            .iter_mut()
            .filter(|s| s.md_top >= top && s.md_bottom <= bottom)
        {
            if state.axial_force >= 0.0 {
                state.state = State::None;
                continue;
            }
            let el = &mesh.elements[state.element];
            let ei = el.section.young_modulus * el.section.inertia;
            let compression = -state.axial_force;
            let pitch = 2.0 * std::f64::consts::PI * (2.0 * ei / compression).sqrt();
            let middle = 0.5 * (state.md_top + state.md_bottom);
            let window: Vec<usize> = (0..nodes.len())
                .filter(|&i| (md[i] - middle).abs() <= 0.5 * pitch)
                .collect();
            let (Some(&first), Some(&last)) = (window.first(), window.last()) else {
                continue;
            };
            // Lying at one angle (set by the weight and the rotating friction) is not
            // buckled: the contact point must swing or turn over the window.
            let (low, high) = angle[first..=last]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            if high - low < SWING {
                state.state = State::None;
                continue;
            }
            let length = md[last] - md[first];
            let rate = if length > 0.0 {
                (angle[last] - angle[first]).abs() / length
            } else {
                0.0
            };
            state.state = if rate * pitch >= std::f64::consts::PI {
                State::Helical
            } else {
                State::Sinusoidal
            };
        }
    }
}
