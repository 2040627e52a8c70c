//! Mode shapes and orbits (Figs. 11–12): one panel a mode, amplitudes along MD or the
//! lateral orbits at nodes spread along the string.

use super::chart::{
    chart, draw_curves, line_panel, md_label, md_range, plotting_size, render, Area, Axes, Curve,
    Drawn, CAPTION_FONT, C_BLACK, C_BLUE, C_GREEN, C_LIGHT_GREY, C_RED, FONT, MARGIN, NOTE_FONT,
    SIZE, X_LABEL_AREA,
};
use super::PlotError;
use crate::model::dofs::Kind;
use crate::Model;
use faer::c64;
use plotters::prelude::*;
use std::path::Path;

/// One mode shape to draw: the physical shape `X = Phi q` (6 complex dofs per node,
/// nodal frames) of a track at a speed.
#[derive(Debug, Clone)]
pub struct ModeShape {
    pub track: usize,
    pub speed_rpm: f64,
    pub frequency_hz: f64,
    pub kind: Kind,
    pub shape: Vec<c64>,
}

fn mode_label(kind: Kind) -> &'static str {
    match kind {
        Kind::Flexural => "F (flexural)",
        Kind::Torsional => "T (torsional)",
        Kind::Longitudinal => "L (longitudinal)",
    }
}

/// The shape node by node, turned in phase so that its largest lateral dof is real
/// and positive at t = 0 (the largest dof of all when it has no lateral motion).
fn phased(shape: &[c64], nodes: usize) -> Vec<[c64; 6]> {
    let dof = |k: usize, d: usize| shape.get(6 * k + d).copied().unwrap_or(c64::new(0.0, 0.0));
    let largest = |dofs: &[usize]| {
        (0..nodes)
            .flat_map(|k| dofs.iter().map(move |&d| (k, d)))
            .map(|(k, d)| dof(k, d))
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(c64::new(0.0, 0.0))
    };
    let mut reference = largest(&[0, 1]);
    if reference.norm() == 0.0 {
        reference = largest(&[0, 1, 2, 3, 4, 5]);
    }
    let turn = if reference.norm() > 0.0 {
        reference.conj() / reference.norm()
    } else {
        c64::new(1.0, 0.0)
    };
    (0..nodes)
        .map(|k| std::array::from_fn(|d| dof(k, d) * turn))
        .collect()
}

fn shape_caption(s: &ModeShape) -> String {
    format!(
        "track {}: f = {:.4} Hz, {} mode, at {:.0} rpm",
        s.track,
        s.frequency_hz,
        mode_label(s.kind),
        s.speed_rpm
    )
}

/// One panel a mode, stacked, under an optional note line; `draw` fills a panel.
fn mode_panels(
    path: &Path,
    title: &str,
    note: &str,
    shapes: &[ModeShape],
    panel_height: u32,
    draw: impl Fn(&Area, &ModeShape) -> Drawn,
) -> Result<(), PlotError> {
    let note_height = if note.is_empty() { 0 } else { 30 };
    let height = 60 + note_height + panel_height * shapes.len().max(1) as u32;
    render(path, (1000, height), title, |area| {
        let area = if note.is_empty() {
            area.clone()
        } else {
            area.titled(note, (FONT, NOTE_FONT))?
        };
        if shapes.is_empty() {
            area.draw_text(
                "no mode shape asked for",
                &(FONT, 20.0).into_text_style(&area),
                (40, 40),
            )?;
            return Ok(());
        }
        for (a, s) in area.split_evenly((shapes.len(), 1)).iter().zip(shapes) {
            draw(a, s)?;
        }
        Ok(())
    })
}

/// Figs. 11–12 (shapes): the amplitudes |u|, |v|, |w| along MD, normalized by the
/// largest of them and of the twist at the pipe surface |rz| Re.
pub fn mode_shapes(model: &Model, shapes: &[ModeShape], path: &Path) -> Result<(), PlotError> {
    let nodes = &model.mesh.nodes;
    let title = format!("Mode shape amplitudes, nodal frames ({})", model.case.name);
    mode_panels(path, &title, "", shapes, 330, |area, s| {
        let x = phased(&s.shape, nodes.len());
        // The twist is drawn as the displacement it gives at the pipe surface, |rz| Re,
        // on the same scale as the translations, so a mode with little torsion shows
        // little of it.
        let twist = |k: usize, z: &[c64; 6]| z[5].norm() * nodes[k].outer_radius;
        let scale = x
            .iter()
            .enumerate()
            .flat_map(|(k, d)| d[..3].iter().map(|z| z.norm()).chain([twist(k, d)]))
            .fold(0.0, f64::max);
        let inverse = if scale > 0.0 { 1.0 / scale } else { 0.0 };
        let depth = model.case.units.scale(crate::case::units::Quantity::Depth);
        let part = |d: usize| -> Vec<(f64, f64)> {
            nodes
                .iter()
                .zip(&x)
                .enumerate()
                .map(|(k, (n, z))| {
                    let value = if d == 5 { twist(k, z) } else { z[d].norm() };
                    (n.md * depth, value * inverse)
                })
                .collect()
        };
        let curves = [
            Curve::new("|u|", C_BLUE, part(0)),
            Curve::new("|v|", C_GREEN, part(1)).dashed(),
            Curve::new("|w|", C_BLACK, part(2)),
            Curve::new("|rz| Re (twist at the surface)", C_RED, part(5)).width(1),
        ];
        let caption = shape_caption(s);
        let md_desc = md_label(model);
        let axes = Axes::new(
            &caption,
            &md_desc,
            "normalized amplitude",
            md_range(model),
            (0.0, 1.15),
        );
        line_panel(area, &axes, &curves)
    })
}

/// Figs. 11–12 (orbits): at nodes spread along the string (the largest orbit of each
/// of equal MD slots), the ellipse traced by `(Re(u e^{it}), Re(v e^{it}))`, drawn at the
/// node's MD with u horizontal and v vertical on the same scale; green, v at t = 0
/// along the string.
pub fn orbits(model: &Model, shapes: &[ModeShape], path: &Path) -> Result<(), PlotError> {
    const ORBITS: usize = 12;
    let nodes = &model.mesh.nodes;
    let length = model.mesh.string_length().max(1e-9);
    let spacing = length / ORBITS as f64;
    let title = format!("Lateral orbits, nodal frames ({})", model.case.name);
    // Panels just tall enough for v in +-1.5 at the pixel scale of the orbits' u.
    let (pw, _) = plotting_size(SIZE);
    let unit_px = 0.45 * pw / (ORBITS as f64 + 1.2);
    let caption_px = 1.8 * CAPTION_FONT / 1.24;
    let panel = (3.0 * unit_px + caption_px) as u32 + 2 * MARGIN + X_LABEL_AREA;
    let note = "blue: orbit at a node (thick: the first 60 deg of motion from t = 0; dot: t = 0); \
                green: v along the string at t = 0";
    mode_panels(path, &title, note, shapes, panel, |area, s| {
        let x = phased(&s.shape, nodes.len());
        let lateral: Vec<f64> = x.iter().map(|d| d[0].norm().hypot(d[1].norm())).collect();
        let largest = lateral.iter().cloned().fold(0.0, f64::max);
        let norm = if largest > 0.0 { 1.0 / largest } else { 0.0 };
        // One orbit in each of ORBITS equal MD slots: at its node of largest lateral
        // amplitude (an evenly spaced node would often fall on a node of the shape).
        let mut picked: Vec<usize> = Vec::new();
        for i in 0..ORBITS {
            // The middle 80 % of the slot, keeping neighbouring orbits apart.
            let (lo, hi) = (spacing * (i as f64 + 0.1), spacing * (i as f64 + 0.9));
            let best = (0..nodes.len())
                .filter(|&k| nodes[k].md >= lo && nodes[k].md <= hi)
                .max_by(|&a, &b| lateral[a].total_cmp(&lateral[b]));
            match best {
                Some(k) if lateral[k] > 0.01 * largest => picked.push(k),
                Some(_) => picked.push(model.mesh.node_nearest(0.5 * (lo + hi))),
                None => {}
            }
        }
        let caption = shape_caption(s);
        let area = area.titled(&caption, (FONT, CAPTION_FONT))?;
        // u is drawn along MD: `half_width` of MD a unit, the pixel length of a unit of v.
        // MD drawn in the case's depth unit (`depth` times metres).
        let depth = model.case.units.scale(crate::case::units::Quantity::Depth);
        let x_range = (-0.6 * spacing * depth, (length + 0.6 * spacing) * depth);
        let (pw, ph) = plotting_size(area.dim_in_pixel());
        let px_per_m = pw / (x_range.1 - x_range.0);
        let mut half_width = 0.45 * spacing * depth;
        let mut y_lim = 0.5 * ph / (half_width * px_per_m);
        if y_lim < 1.12 {
            y_lim = 1.12;
            half_width = 0.5 * ph / (y_lim * px_per_m);
        }
        let x_desc = format!(
            "MD ({}); orbits: u horizontal, v vertical, same scale",
            model.case.units.label(crate::case::units::Quantity::Depth)
        );
        let mut axes = Axes::new("", &x_desc, "v (normalized)", x_range, (-y_lim, y_lim));
        axes.y_labels = 5;
        let mut c = chart(&area, &axes)?;
        let at = |k: usize, t: f64| {
            let e = c64::new(t.cos(), t.sin());
            let (u, v) = ((x[k][0] * e).re * norm, (x[k][1] * e).re * norm);
            (nodes[k].md * depth + half_width * u, v)
        };
        // v at t = 0 at every node, unshifted (shifting by u would fold the line back
        // wherever u changes faster along MD than the orbits' scale).
        let shape: Vec<(f64, f64)> = nodes
            .iter()
            .zip(&x)
            .map(|(n, d)| (n.md * depth, d[1].re * norm))
            .collect();
        let mut curves = vec![
            Curve::new("", C_LIGHT_GREY, vec![(x_range.0, 0.0), (x_range.1, 0.0)]).width(1),
            Curve::new("", C_GREEN, shape).width(1),
        ];
        for &k in &picked {
            let orbit: Vec<(f64, f64)> = (0..=72)
                .map(|j| at(k, std::f64::consts::TAU * j as f64 / 72.0))
                .collect();
            let start: Vec<(f64, f64)> = (0..=12)
                .map(|j| at(k, std::f64::consts::FRAC_PI_3 * j as f64 / 12.0))
                .collect();
            curves.push(Curve::new("", C_BLUE, orbit).width(1));
            curves.push(Curve::new("", C_BLUE, start).width(3));
        }
        draw_curves(&mut c, &curves)?;
        c.draw_series(
            picked
                .iter()
                .map(|&k| Circle::new(at(k, 0.0), 3, C_BLUE.filled())),
        )?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_case::{campbell, check, done, model, out_dir, statics};
    use super::*;

    #[test]
    fn mode_shapes_and_orbits_draw_svgs_with_their_titles() {
        let model = model();
        let (st, _) = statics(&model);
        let (_, shapes) = campbell(&model, &st);
        let dir = out_dir("modes");
        let p = |name: &str| dir.join(name);
        mode_shapes(&model, &shapes, &p("shapes.svg")).unwrap();
        orbits(&model, &shapes, &p("orbits.svg")).unwrap();
        check(&p("shapes.svg"), "Mode shape amplitudes");
        check(&p("shapes.svg"), "track 1: f =");
        check(&p("orbits.svg"), "Lateral orbits");
        done(&dir);
    }
}
