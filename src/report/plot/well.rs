//! The well trajectory (Fig. 5): plan view, vertical section and an oblique 3D view of
//! the centre line, with the bottom of each well section.

use super::chart::{
    chart, curves_range, draw_curves, equal_aspect, extent, padded, render, text_size,
    tick_decimals, tick_text, Area, Axes, Curve, Drawn, Occupancy, CAPTION_FONT, C_BLUE,
    C_LIGHT_GREY, C_RED, FONT, MARGIN,
};
use super::PlotError;
use crate::case::units::Quantity;
use crate::Model;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Plan view, vertical section and a 3D view of the well's centre line, with the
/// bottoms of the well sections (casing shoes, then the hole bottom).
pub fn well_trajectory(model: &Model, path: &Path) -> Result<(), PlotError> {
    let well = &model.well;
    let bottom = well.bottom_md().max(model.mesh.string_length()).max(1e-9);
    let n = 800;
    // Positions in the case's depth unit.
    let (depth, unit) = (
        model.case.units.scale(Quantity::Depth),
        model.case.units.label(Quantity::Depth),
    );
    let at = |md: f64| well.position_at(md).map(|x| x * depth);
    let line: Vec<[f64; 3]> = (0..=n).map(|i| at(bottom * i as f64 / n as f64)).collect();
    let shoes: Vec<(String, [f64; 3])> = well
        .sections
        .iter()
        .map(|s| {
            (
                format!("{} ({:.0} {unit})", s.name, s.bottom_md * depth),
                at(s.bottom_md),
            )
        })
        .collect();
    // The vertical section is drawn along the azimuth of the bottom of the well.
    let end = line[n];
    let azimuth = if end[0].hypot(end[1]) > 1e-6 {
        end[1].atan2(end[0])
    } else {
        0.0
    };
    let departure = |p: &[f64; 3]| p[0] * azimuth.cos() + p[1] * azimuth.sin();
    let mut azimuth_deg = azimuth.to_degrees();
    if azimuth_deg < 0.0 {
        azimuth_deg += 360.0;
    }
    let section_desc = format!("horizontal departure along azimuth {azimuth_deg:.0} deg ({unit})");
    let (east, north, tvd) = (
        format!("East ({unit})"),
        format!("North ({unit})"),
        format!("TVD ({unit})"),
    );
    let title = format!(
        "Well trajectory: {} (dots: bottom of each well section, at its MD)",
        model.case.name
    );
    render(path, (1500, 640), &title, |area| {
        let (views, view_3d) = area.split_horizontally(880);
        let panels = views.split_evenly((1, 2));
        let plan: Vec<(f64, f64)> = line.iter().map(|p| (p[1], p[0])).collect();
        let plan_shoes: Vec<(String, (f64, f64))> = shoes
            .iter()
            .map(|(l, p)| (l.clone(), (p[1], p[0])))
            .collect();
        well_view(
            &panels[0],
            "(a) Plan view",
            &east,
            &north,
            false,
            plan,
            &plan_shoes,
        )?;
        let section: Vec<(f64, f64)> = line.iter().map(|p| (departure(p), p[2])).collect();
        let section_shoes: Vec<(String, (f64, f64))> = shoes
            .iter()
            .map(|(l, p)| (l.clone(), (departure(p), p[2])))
            .collect();
        well_view(
            &panels[1],
            "(b) Vertical section",
            &section_desc,
            &tvd,
            true,
            section,
            &section_shoes,
        )?;
        well_3d(&view_3d, &line, &shoes, &unit)
    })
}

/// One 2D view of the well at true scale, with its section bottoms.
fn well_view(
    area: &Area,
    caption: &str,
    x_desc: &str,
    y_desc: &str,
    y_down: bool,
    line: Vec<(f64, f64)>,
    shoes: &[(String, (f64, f64))],
) -> Drawn {
    let curves = [Curve::new("", C_BLUE, line)];
    let (x, y) = curves_range(&curves);
    let mut axes = Axes::new(caption, x_desc, y_desc, padded(x, 0.08), padded(y, 0.05));
    axes.equal_aspect = true;
    axes.y_down = y_down;
    let mut c = chart(area, &axes)?;
    let sign = if y_down { -1.0 } else { 1.0 };
    let curves = [Curve {
        points: curves[0].points.iter().map(|p| (p.0, sign * p.1)).collect(),
        ..Curve::new("", C_BLUE, Vec::new())
    }];
    draw_curves(&mut c, &curves)?;
    // Each label beside its dot where it covers the least of the line and of the
    // labels placed before it.
    let mut occupancy = Occupancy::new(&c, &curves);
    let places = [
        (9, -12, HPos::Left),
        (9, 14, HPos::Left),
        (-9, -12, HPos::Right),
        (-9, 14, HPos::Right),
    ];
    let mut labels = Vec::new();
    for (label, p) in shoes {
        let p = (p.0, sign * p.1);
        let q = c.backend_coord(&p);
        let (tw, th) = text_size(label, 15.0);
        let text_box = |&(dx, dy, h): &(i32, i32, HPos)| {
            let left = if matches!(h, HPos::Left) {
                q.0 + dx
            } else {
                q.0 + dx - tw as i32
            };
            (left as f64, (q.1 + dy) as f64 - 0.5 * th, tw, th)
        };
        let place = places
            .iter()
            .min_by_key(|pl| occupancy.covered(text_box(pl)))
            .copied()
            .unwrap_or(places[0]);
        occupancy.mark_box(text_box(&place));
        occupancy.mark((q.0 as f64, q.1 as f64));
        labels.push((p, label.clone(), place));
    }
    c.draw_series(labels.into_iter().map(|(p, label, (dx, dy, h))| {
        let style = TextStyle::from((FONT, 15.0).into_font()).pos(Pos::new(h, VPos::Center));
        EmptyElement::at(p)
            + Circle::new((0, 0), 5, C_RED.filled())
            + Text::new(label, (dx, dy), style)
    }))?;
    Ok(())
}

/// A parallel oblique projection onto the page of a point of the unit view box: east
/// to the right and a little down, north to the right and up (away from the viewer),
/// depth straight down.
fn oblique([e, n, t]: [f64; 3]) -> (f64, f64) {
    (0.94 * e + 0.50 * n, -0.34 * e + 0.45 * n - t)
}

/// An oblique 3D view of the centre line (East, North, TVD downward) in a box: the
/// floor and two back walls with grids, the line's shadow on the floor, and the
/// section bottoms. Each axis is scaled to the box, none thinner than 35 % of the
/// largest, so the view is not at true scale.
fn well_3d(area: &Area, line: &[[f64; 3]], shoes: &[(String, [f64; 3])], unit: &str) -> Drawn {
    let area = area.titled("(c) 3D view (axes not to scale)", (FONT, CAPTION_FONT))?;
    // Ranges of east, north and tvd, and the box sides.
    let ranges = [
        padded(extent(line.iter().map(|p| p[1])), 0.05),
        padded(extent(line.iter().map(|p| p[0])), 0.05),
        (
            0.0f64.min(extent(line.iter().map(|p| p[2])).0),
            extent(line.iter().map(|p| p[2])).1.max(1e-9),
        ),
    ];
    let spans = ranges.map(|r| r.1 - r.0);
    let largest = spans.iter().cloned().fold(0.0, f64::max);
    let sides = spans.map(|s| (s / largest).max(0.35));
    let to_box = |enu: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|i| (enu[i] - ranges[i].0) / spans[i] * sides[i])
    };
    let page = |p: &[f64; 3]| oblique(to_box([p[1], p[0], p[2]]));
    let [le, ln, lt] = sides;
    let corners: Vec<(f64, f64)> = (0..8)
        .map(|i| {
            oblique([
                le * (i & 1) as f64,
                ln * ((i >> 1) & 1) as f64,
                lt * ((i >> 2) & 1) as f64,
            ])
        })
        .collect();
    let (x, y) = (
        extent(corners.iter().map(|p| p.0)),
        extent(corners.iter().map(|p| p.1)),
    );
    let (w, h) = area.dim_in_pixel();
    let px = ((w - 2 * MARGIN) as f64, (h - 2 * MARGIN) as f64);
    let span = (x.1 - x.0).max(y.1 - y.0);
    let (x, y) = equal_aspect(
        (x.0 - 0.30 * span, x.1 + 0.22 * span),
        (y.0 - 0.16 * span, y.1 + 0.06 * span),
        px,
    );
    let mut c = ChartBuilder::on(&area)
        .margin(MARGIN)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;

    // Floor (t = lt) and back walls (n = ln, e = 0), with grids at the ticks.
    let panel = |pts: [[f64; 3]; 4]| {
        Polygon::new(pts.map(oblique).to_vec(), RGBColor(248, 248, 248).filled())
    };
    c.draw_series([
        panel([[0.0, 0.0, lt], [le, 0.0, lt], [le, ln, lt], [0.0, ln, lt]]),
        panel([[0.0, ln, 0.0], [le, ln, 0.0], [le, ln, lt], [0.0, ln, lt]]),
        panel([
            [0.0, 0.0, 0.0],
            [0.0, ln, 0.0],
            [0.0, ln, lt],
            [0.0, 0.0, lt],
        ]),
    ])?;
    // Per axis, at a tick of box coordinate f: the grid line over the floor and up a
    // back wall, then the tick label on a front edge (offset and anchor).
    let grid_line = |i: usize, f: f64| -> [[f64; 3]; 3] {
        match i {
            0 => [[f, 0.0, lt], [f, ln, lt], [f, ln, 0.0]],
            1 => [[le, f, lt], [0.0, f, lt], [0.0, f, 0.0]],
            _ => [[0.0, 0.0, f], [0.0, ln, f], [le, ln, f]],
        }
    };
    let anchors = [
        ((0, 8), HPos::Center, VPos::Top),
        ((8, 4), HPos::Left, VPos::Center),
        ((-8, 0), HPos::Right, VPos::Center),
    ];
    let styled =
        |size: f64, h: HPos, v: VPos| TextStyle::from((FONT, size).into_font()).pos(Pos::new(h, v));
    let grid = C_LIGHT_GREY.stroke_width(1);
    let mut lines = Vec::new();
    let mut texts = Vec::new();
    for (i, &(offset, h, v)) in anchors.iter().enumerate() {
        for value in RangedCoordf64::from(ranges[i].0..ranges[i].1).key_points(5usize) {
            let [floor, corner, wall] = grid_line(i, (value - ranges[i].0) / spans[i] * sides[i]);
            lines.push(PathElement::new(
                vec![oblique(floor), oblique(corner), oblique(wall)],
                grid,
            ));
            let text = tick_text(value, tick_decimals(ranges[i], 5));
            texts.push(
                EmptyElement::at(oblique(floor)) + Text::new(text, offset, styled(15.0, h, v)),
            );
        }
    }
    let edge = RGBColor(120, 120, 120).stroke_width(1);
    for (a, b) in [
        ([0.0, 0.0, lt], [le, 0.0, lt]),
        ([le, 0.0, lt], [le, ln, lt]),
        ([0.0, 0.0, 0.0], [0.0, 0.0, lt]),
    ] {
        lines.push(PathElement::new(vec![oblique(a), oblique(b)], edge));
    }
    c.draw_series(lines)?;
    let name = |s: &str, at: [f64; 3], offset: (i32, i32), h: HPos| {
        EmptyElement::at(oblique(at))
            + Text::new(s.to_string(), offset, styled(18.0, h, VPos::Center))
    };
    let (east, north, tvd) = (
        format!("East ({unit})"),
        format!("North ({unit})"),
        format!("TVD ({unit})"),
    );
    texts.push(name(&east, [0.5 * le, 0.0, lt], (0, 40), HPos::Center));
    texts.push(name(&north, [le, 0.5 * ln, lt], (20, 36), HPos::Left));
    texts.push(name(&tvd, [0.0, 0.0, 0.0], (0, -22), HPos::Center));
    c.draw_series(texts)?;

    c.draw_series(LineSeries::new(
        line.iter().map(|p| {
            oblique({
                let mut b = to_box([p[1], p[0], p[2]]);
                b[2] = lt;
                b
            })
        }),
        RGBColor(185, 185, 185).stroke_width(2),
    ))?;
    c.draw_series(LineSeries::new(
        line.iter().map(page),
        C_BLUE.stroke_width(2),
    ))?;
    c.draw_series(shoes.iter().map(|(l, p)| {
        EmptyElement::at(page(p))
            + Circle::new((0, 0), 5, C_RED.filled())
            + Text::new(l.clone(), (8, -18), (FONT, 15.0))
    }))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::test_case::{check, done, model, out_dir};
    use super::*;

    #[test]
    fn draws_the_trajectory_with_its_section_bottoms() {
        let model = model();
        let dir = out_dir("well");
        let path = dir.join("well.svg");
        well_trajectory(&model, &path).unwrap();
        check(&path, "Well trajectory: plot_test");
        check(&path, "open hole (80 m)");
        done(&dir);
    }
}
