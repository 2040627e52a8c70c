//! The static equilibrium (Figs. 6–9): displacements and contact forces along the
//! string, the cross-section at a node, and the element axial force and torque.

use super::chart::{
    chart, draw_curves, md_panels, plot_unit, render, scale_y, side_legend, Axes, Chart, Curve,
    Drawn, Sample, C_BLACK, C_BLUE, C_GREEN, C_GREY, C_ORANGE, C_RED, FONT, MARGIN, NOTE_FONT,
    SIZE, TALL,
};
use super::PlotError;
use crate::case::units::{Quantity, UnitSystem};
use crate::statics::StaticSolution;
use crate::Model;
use plotters::prelude::*;
use std::path::Path;

/// Nodal displacement `dof` (0..6) of every node against its MD.
fn nodal(model: &Model, st: &StaticSolution, dof: usize) -> Vec<(f64, f64)> {
    model
        .mesh
        .nodes
        .iter()
        .enumerate()
        .map(|(k, n)| {
            (
                n.md,
                st.displacements
                    .get(6 * k + dof)
                    .copied()
                    .unwrap_or(f64::NAN),
            )
        })
        .collect()
}

/// The smallest clearance within `window` m of MD of each node: the wall the string
/// meets (at its tool joints when the window is longer than a joint).
fn clearance_envelope(model: &Model, window: f64) -> Vec<(f64, f64)> {
    let nodes = &model.mesh.nodes;
    let mut first = 0;
    nodes
        .iter()
        .map(|n| {
            while nodes[first].md < n.md - window {
                first += 1;
            }
            let j = nodes[first..]
                .iter()
                .take_while(|m| m.md <= n.md + window)
                .map(|m| m.clearance)
                .fold(f64::INFINITY, f64::min);
            (n.md, j)
        })
        .collect()
}

/// Fig. 6: lateral displacements u, v (with the clearance), radial displacement
/// against the clearance, and the axial displacement w, against MD.
pub fn static_displacements(
    model: &Model,
    st: &StaticSolution,
    path: &Path,
) -> Result<(), PlotError> {
    let u = nodal(model, st, 0);
    let v = nodal(model, st, 1);
    let w = nodal(model, st, 2);
    let radial: Vec<(f64, f64)> = u
        .iter()
        .zip(&v)
        .map(|(a, b)| (a.0, a.1.hypot(b.1)))
        .collect();
    // A window longer than half of the longest component (a drill-pipe joint) always
    // holds a tool joint.
    let window = 0.6
        * model
            .case
            .components
            .iter()
            .map(|c| c.length)
            .fold(1.0, f64::max);
    // Displacements in the case's diameter unit (m, mm, in).
    let (ds, dl) = plot_unit(model, Quantity::Diameter);
    let (u, v, w, radial) = (
        scale_y(u, ds),
        scale_y(v, ds),
        scale_y(w, ds),
        scale_y(radial, ds),
    );
    let envelope = scale_y(clearance_envelope(model, window), ds);
    let minus: Vec<(f64, f64)> = envelope.iter().map(|p| (p.0, -p.1)).collect();
    let title = format!(
        "Static displacements ({}, {} friction), nodal frames",
        model.case.name,
        if st.friction { "with" } else { "no" }
    );
    render(path, TALL, &title, |area| {
        md_panels(
            area,
            model,
            vec![
                (
                    "(a) Lateral displacements u, v".into(),
                    format!("u, v ({dl})"),
                    vec![
                        Curve::new("±j0 (smallest nearby)", C_GREY, envelope.clone())
                            .width(1)
                            .dashed(),
                        Curve::new("", C_GREY, minus).width(1).dashed(),
                        Curve::new("u", C_BLUE, u.clone()),
                        Curve::new("v", C_RED, v.clone()),
                    ],
                ),
                (
                    "(b) Radial displacement against the clearance".into(),
                    format!("r = sqrt(u² + v²) ({dl})"),
                    vec![
                        Curve::new("j0 (smallest nearby)", C_GREY, envelope.clone()).width(1),
                        Curve::new("r", C_BLUE, radial),
                    ],
                ),
                (
                    "(c) Axial displacement w".into(),
                    format!("w ({dl})"),
                    vec![Curve::new("w", C_GREEN, w.clone())],
                ),
            ],
        )
    })
}

/// Fig. 7: normal contact force, friction force and friction torque at the nodes.
pub fn contact_forces(model: &Model, st: &StaticSolution, path: &Path) -> Result<(), PlotError> {
    let nodes = &model.mesh.nodes;
    let series = |f: &dyn Fn(&_) -> f64| -> Vec<(f64, f64)> {
        nodes
            .iter()
            .zip(&st.contacts)
            .map(|(n, c)| (n.md, f(c)))
            .collect()
    };
    // N and N.m in SI (the contact forces are small), else the case's units.
    let units = &model.case.units;
    let (fs, fl) = (units.scale(Quantity::Force), units.label(Quantity::Force));
    let (ts, tl) = (units.scale(Quantity::Torque), units.label(Quantity::Torque));
    let normal = scale_y(series(&|c| c.normal_force), fs);
    let friction = scale_y(series(&|c| c.friction_force), fs);
    let torque = scale_y(series(&|c| c.friction_torque), ts);
    let title = format!(
        "Contact forces ({}, {} friction, {} nodes in contact)",
        model.case.name,
        if st.friction { "with" } else { "no" },
        st.contact_count()
    );
    render(path, SIZE, &title, |area| {
        md_panels(
            area,
            model,
            vec![
                (
                    "(a) Normal contact force and friction force".into(),
                    format!("force ({fl})"),
                    vec![
                        Curve::new("normal force", C_RED, normal.clone()).width(1),
                        Curve::new("friction force", C_BLUE, friction.clone()).width(1),
                    ],
                ),
                (
                    "(b) Friction torque about the nodal axis".into(),
                    format!("torque ({tl})"),
                    vec![Curve::new("friction torque", C_GREEN, torque.clone()).width(1)],
                ),
            ],
        )
    })
}

/// The lengths of Fig. 8: in mm in SI and metric, else in the case's diameter unit (in).
struct Lengths {
    /// From m.
    scale: f64,
    label: String,
    /// The decimals of 0.1 mm.
    decimals: usize,
}

impl Lengths {
    fn of(units: &UnitSystem) -> Lengths {
        if units.is_si() {
            Lengths {
                scale: 1e3,
                label: "mm".to_string(),
                decimals: 1,
            }
        } else {
            Lengths {
                scale: units.scale(Quantity::Diameter),
                label: units.label(Quantity::Diameter),
                decimals: units.decimals(Quantity::Diameter, 4),
            }
        }
    }
}

/// One static state drawn in Fig. 8.
struct State<'a> {
    name: &'static str,
    color: RGBColor,
    solution: &'a StaticSolution,
    /// The pipe's centre `(u, v)` in the nodal frame, in the figure's lengths.
    offset: (f64, f64),
}

impl<'a> State<'a> {
    fn new(
        name: &'static str,
        color: RGBColor,
        solution: &'a StaticSolution,
        k: usize,
        lengths: &Lengths,
    ) -> State<'a> {
        let d = |i: usize| {
            let x = solution.displacements.get(6 * k + i).copied();
            lengths.scale * x.unwrap_or(0.0)
        };
        State {
            name,
            color,
            solution,
            offset: (d(0), d(1)),
        }
    }
}

/// Fig. 8: the cross-section at the node nearest `md` in its nodal frame: the hole,
/// the pipe at its static offset with (blue) and without (black) friction, and the
/// directions of the offsets (the contact directions when the pipe touches).
pub fn cross_section(
    model: &Model,
    with_friction: &StaticSolution,
    without_friction: Option<&StaticSolution>,
    md: f64,
    path: &Path,
) -> Result<(), PlotError> {
    let k = model.mesh.node_nearest(md);
    let node = &model.mesh.nodes[k];
    let units = &model.case.units;
    let lengths = Lengths::of(units);
    let hole = lengths.scale * node.hole_radius;
    let pipe = lengths.scale * node.outer_radius;
    let section = model
        .well
        .sections
        .get(node.section)
        .map(|s| s.name.as_str())
        .unwrap_or("");
    let state = |name, color, solution| State::new(name, color, solution, k, &lengths);
    let mut states = vec![state("with friction", C_BLUE, with_friction)];
    if let Some(st) = without_friction {
        states.push(state("no friction", C_BLACK, st));
    }
    let title = format!(
        "Cross-section at MD {} ({}, node {k}, {section})",
        units.fixed(Quantity::Depth, node.md, 1),
        model.case.name
    );
    let mut text = node_notes(model, k, &lengths, section);
    for st in &states {
        text.extend(state_notes(st, k, &lengths, units));
    }
    render(path, SIZE, &title, |area| {
        let (left, right) = area.split_horizontally(680);
        let lim = 1.08 * hole;
        let ll = &lengths.label;
        let (x_desc, y_desc) = (
            format!("x, nodal frame ({ll})"),
            format!("y, nodal frame ({ll})"),
        );
        let mut axes = Axes::new("", &x_desc, &y_desc, (-lim, lim), (-lim, lim));
        axes.equal_aspect = true;
        let mut c = chart(&left, &axes)?;
        let entries = draw_section(&mut c, &states, k, hole, pipe, lim)?;
        side_legend(&right, &entries)?;
        let style = TextStyle::from((FONT, NOTE_FONT).into_font()).color(&BLACK);
        let top = MARGIN as i32 + 28 * entries.len() as i32 + 20;
        for (i, (indent, line)) in text.iter().enumerate() {
            right.draw_text(line, &style, (8 + 16 * indent, top + 21 * i as i32))?;
        }
        Ok(())
    })
}

/// The hole, each state's pipe and the direction of its offset, and the well axis, on
/// a chart of equal axes `(-lim, lim)`; returns the legend's entries.
fn draw_section<'c, 'b: 'c>(
    c: &mut Chart<'c, 'b>,
    states: &[State],
    k: usize,
    hole: f64,
    pipe: f64,
    lim: f64,
) -> Drawn<Vec<(String, Sample)>> {
    let wall_color = RGBColor(90, 70, 40);
    // Circles as SVG circles (true scale: the chart has equal axes).
    let px_per_mm =
        (c.backend_coord(&(lim, 0.0)).0 - c.backend_coord(&(-lim, 0.0)).0) as f64 / (2.0 * lim);
    let radius = |mm: f64| (mm * px_per_mm).round().max(1.0) as u32;
    c.draw_series([
        Circle::new((0.0, 0.0), radius(hole), RGBColor(245, 240, 228).filled()),
        Circle::new((0.0, 0.0), radius(hole), wall_color.stroke_width(3)),
    ])?;
    let mut entries = vec![(
        "hole wall".to_string(),
        Sample::Line(wall_color.stroke_width(3), false),
    )];
    let mut directions = Vec::new();
    for st in states {
        let (name, color) = (st.name, st.color);
        let (u, v) = st.offset;
        let r = u.hypot(v);
        let contact = st.solution.contacts.get(k).copied().unwrap_or_default();
        c.draw_series([
            Circle::new((u, v), radius(pipe), color.mix(0.12).filled()),
            Circle::new((u, v), radius(pipe), color.stroke_width(2)),
        ])?;
        entries.push((
            format!("pipe, {name}"),
            Sample::Line(color.stroke_width(2), false),
        ));
        if r > 1e-9 {
            directions.push(
                Curve::new("", color, vec![(0.0, 0.0), (hole * u / r, hole * v / r)])
                    .width(1)
                    .dashed(),
            );
            let what = if contact.gap > 0.0 {
                "contact"
            } else {
                "offset"
            };
            entries.push((
                format!("{what} direction, {name}"),
                Sample::Line(color.stroke_width(1), true),
            ));
        }
    }
    draw_curves(c, &directions)?;
    let mut centres = vec![((0.0, 0.0), C_ORANGE)];
    centres.extend(states.iter().map(|st| (st.offset, st.color)));
    c.draw_series(
        centres
            .iter()
            .map(|(p, col)| Circle::new(*p, 4, col.filled())),
    )?;
    c.draw_series(std::iter::once(Cross::new(
        (0.0, 0.0),
        9,
        C_ORANGE.stroke_width(2),
    )))?;
    entries.push(("well axis".into(), Sample::Dot(C_ORANGE, 5)));
    Ok(entries)
}

/// The (indent, text) notes of the node under the legend: where it is, the radii, the
/// clearance and the nodal axes.
fn node_notes(model: &Model, k: usize, lengths: &Lengths, section: &str) -> Vec<(i32, String)> {
    let node = &model.mesh.nodes[k];
    let units = &model.case.units;
    let (ls, ll, d1) = (lengths.scale, &lengths.label, lengths.decimals);
    let (hole, pipe) = (ls * node.hole_radius, ls * node.outer_radius);
    let frame = model.mesh.node_frames[k];
    let axis = |name: &str, a: [f64; 3]| {
        (
            1,
            format!("{name} = ({:.3}, {:.3}, {:.3})", a[0], a[1], a[2]),
        )
    };
    vec![
        (
            0,
            format!(
                "node {k}, MD {}, {section}",
                units.fixed(Quantity::Depth, node.md, 2)
            ),
        ),
        (
            0,
            format!("hole radius {hole:.d1$} {ll}, pipe radius {pipe:.d1$} {ll}"),
        ),
        (
            0,
            format!("clearance j0 = {:.d1$} {ll}", ls * node.clearance),
        ),
        (0, "nodal axes in (North, East, TVD):".to_string()),
        axis("x", frame[0]),
        axis("y", frame[1]),
        axis("z", frame[2]),
    ]
}

/// The notes of one state at node `k`: its offset, gap and contact forces.
fn state_notes(st: &State, k: usize, lengths: &Lengths, units: &UnitSystem) -> Vec<(i32, String)> {
    let (ls, ll) = (lengths.scale, &lengths.label);
    let (d2, d3) = (lengths.decimals + 1, lengths.decimals + 2);
    let (u, v) = st.offset;
    let r = u.hypot(v);
    let angle = v.atan2(u).to_degrees();
    let contact = st.solution.contacts.get(k).copied().unwrap_or_default();
    vec![
        (0, format!("{}:", st.name)),
        (1, format!("u = {u:.d2$} {ll}, v = {v:.d2$} {ll}")),
        (1, format!("r = {r:.d2$} {ll} at {angle:.1} deg from x")),
        (
            1,
            format!("gap G = r - j0 = {:.d3$} {ll}", ls * contact.gap),
        ),
        (
            1,
            format!(
                "normal {}, friction {}",
                units.fixed(Quantity::Force, contact.normal_force, 1),
                units.fixed(Quantity::Force, contact.friction_force, 1)
            ),
        ),
    ]
}

/// Fig. 9: element axial force and torque against the elements' mid-MD, with friction
/// (solid) and without (dashed).
pub fn axial_force_and_torque(
    model: &Model,
    with_friction: &StaticSolution,
    without_friction: Option<&StaticSolution>,
    buckling: Option<&crate::buckling::Buckling>,
    path: &Path,
) -> Result<(), PlotError> {
    let mid = |e: &crate::model::mesh::Element| 0.5 * (e.md_top + e.md_bottom);
    let series = |v: &[f64], scale: f64| -> Vec<(f64, f64)> {
        model
            .mesh
            .elements
            .iter()
            .zip(v)
            .map(|(e, x)| (mid(e), x * scale))
            .collect()
    };
    let (fs, fl) = plot_unit(model, Quantity::Force);
    let (ts, tl) = plot_unit(model, Quantity::Torque);
    let mut force = vec![Curve::new(
        "with friction",
        C_BLUE,
        series(&with_friction.axial_force, fs),
    )];
    let mut torque = vec![Curve::new(
        "with friction",
        C_BLUE,
        series(&with_friction.torque, ts),
    )];
    // The closed-form critical compressions of each element's section in its hole, as
    // negative forces (compression is negative): where the axial force is below a line,
    // that state is past its criterion (`buckling.csv`).
    if let Some(b) = buckling {
        let limit = |f: fn(&crate::buckling::ElementState) -> f64| -> Vec<(f64, f64)> {
            b.elements
                .iter()
                .filter(|e| f(e).is_finite())
                .map(|e| (0.5 * (e.md_top + e.md_bottom), -f(e) * fs))
                .collect()
        };
        force.push(Curve::new("sinusoidal limit", C_ORANGE, limit(|e| e.f_sinusoidal)).dashed());
        force.push(Curve::new("helical limit", C_RED, limit(|e| e.f_helical)).dashed());
    }
    if let Some(st) = without_friction {
        force.push(Curve::new("no friction", C_BLACK, series(&st.axial_force, fs)).dashed());
        torque.push(Curve::new("no friction", C_BLACK, series(&st.torque, ts)).dashed());
    }
    let title = format!("Element axial force and torque ({})", model.case.name);
    render(path, SIZE, &title, |area| {
        md_panels(
            area,
            model,
            vec![
                (
                    "(a) Axial force (tension positive)".into(),
                    format!("axial force ({fl})"),
                    force,
                ),
                (
                    "(b) Torque about the downhole axis".into(),
                    format!("torque ({tl})"),
                    torque,
                ),
            ],
        )
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_case::{check, done, model, out_dir, statics};
    use super::*;

    #[test]
    fn every_static_figure_draws_an_svg_with_its_title() {
        let model = model();
        let (st, no_friction) = statics(&model);
        let dir = out_dir("statics");
        let p = |name: &str| dir.join(name);
        static_displacements(&model, &st, &p("disp.svg")).unwrap();
        contact_forces(&model, &st, &p("contact.svg")).unwrap();
        cross_section(&model, &st, Some(&no_friction), 25.0, &p("section.svg")).unwrap();
        cross_section(&model, &st, None, 60.0, &p("section_alone.svg")).unwrap();
        let b = crate::buckling::analyse(&model, &st);
        axial_force_and_torque(&model, &st, Some(&no_friction), Some(&b), &p("force.svg")).unwrap();
        check(&p("disp.svg"), "Static displacements (plot_test");
        check(&p("contact.svg"), "Contact forces (plot_test");
        check(&p("section.svg"), "Cross-section at MD");
        check(&p("section_alone.svg"), "Cross-section at MD");
        check(
            &p("force.svg"),
            "Element axial force and torque (plot_test)",
        );
        done(&dir);
    }
}
