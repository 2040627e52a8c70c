//! SVG plots for reports (plotters): well trajectory (Fig. 5), static displacements
//! (Fig. 6), contact forces (Fig. 7), cross-section (Fig. 8), axial force and torque
//! (Fig. 9), Campbell diagram (Fig. 10), growth rates, mode shapes and orbits (Fig. 11–12).
//!
//! Every plot is one SVG file drawn by [`render`]; line charts share [`chart`],
//! [`draw_curves`] and [`legend`]. Text is left to the SVG viewer (no font files), so
//! label widths are estimates.

use crate::campbell::Campbell;
use crate::model::dofs::Kind;
use crate::statics::StaticSolution;
use crate::Model;
use faer::c64;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot draw the plot: {message}")]
pub struct PlotError {
    pub path: String,
    pub message: String,
}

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

// ---------------------------------------------------------------------------
// Shared drawing helpers.
// ---------------------------------------------------------------------------

type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
type Chart<'c, 'b> = ChartContext<'c, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type Drawn<T = ()> = Result<T, Box<dyn std::error::Error>>;

const FONT: &str = "sans-serif";
// Sizes as plotters takes them: its SVG backend writes `size / 1.24` px.
const TITLE_FONT: f64 = 32.0;
const CAPTION_FONT: f64 = 23.0;
const TICK_FONT: f64 = 18.0;
const DESC_FONT: f64 = 20.0;
const LEGEND_FONT: f64 = 18.0;
const NOTE_FONT: f64 = 17.0;
/// Margin around each chart and the sizes of its tick-label areas (px).
const MARGIN: u32 = 14;
const X_LABEL_AREA: u32 = 52;
const Y_LABEL_AREA: u32 = 84;
/// Largest numbers of tick labels on the x and y axes.
const X_LABELS: usize = 10;
const Y_LABELS: usize = 8;
/// Width of the legend column at the right of the Campbell and growth-rate charts.
const SIDE_LEGEND: u32 = 270;

const SIZE: (u32, u32) = (1000, 700);
const TALL: (u32, u32) = (1000, 960);

const C_BLUE: RGBColor = RGBColor(31, 90, 200);
const C_RED: RGBColor = RGBColor(214, 39, 40);
const C_GREEN: RGBColor = RGBColor(30, 150, 40);
const C_BLACK: RGBColor = RGBColor(0, 0, 0);
const C_GREY: RGBColor = RGBColor(150, 150, 150);
const C_LIGHT_GREY: RGBColor = RGBColor(200, 200, 200);
const C_CYAN: RGBColor = RGBColor(0, 200, 230);
const C_MAGENTA: RGBColor = RGBColor(220, 0, 220);
const C_ORANGE: RGBColor = RGBColor(240, 130, 0);

/// Creates the SVG, draws the title and hands the area below it to `draw`.
fn render(
    path: &Path,
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area) -> Drawn,
) -> Result<(), PlotError> {
    let run = || -> Drawn {
        let root = SVGBackend::new(path, size).into_drawing_area();
        root.fill(&WHITE)?;
        let body = root.titled(title, (FONT, TITLE_FONT))?;
        draw(&body)?;
        root.present()?;
        Ok(())
    };
    run().map_err(|e| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// The axes of one 2D chart.
struct Axes<'s> {
    caption: &'s str,
    x_desc: &'s str,
    y_desc: &'s str,
    x: (f64, f64),
    y: (f64, f64),
    /// Widen one range so that a unit is as long on both axes.
    equal_aspect: bool,
    /// Plot `-y` (depth downward) and label the ticks with `y`.
    y_down: bool,
    /// Largest number of y tick labels.
    y_labels: usize,
}

impl<'s> Axes<'s> {
    fn new(
        caption: &'s str,
        x_desc: &'s str,
        y_desc: &'s str,
        x: (f64, f64),
        y: (f64, f64),
    ) -> Self {
        Axes {
            caption,
            x_desc,
            y_desc,
            x,
            y,
            equal_aspect: false,
            y_down: false,
            y_labels: Y_LABELS,
        }
    }
}

/// Pixel size of the plotting area a chart of `axes` gets in an area of `(w, h)` px
/// (after its caption).
fn plotting_size((w, h): (u32, u32)) -> (f64, f64) {
    (
        (w as f64 - (2 * MARGIN + Y_LABEL_AREA) as f64).max(10.0),
        (h as f64 - (2 * MARGIN + X_LABEL_AREA) as f64).max(10.0),
    )
}

/// Widens `x` or `y` about its centre so both axes have the same scale.
fn equal_aspect(x: (f64, f64), y: (f64, f64), (pw, ph): (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let scale = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph);
    let widen = |r: (f64, f64), px: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - 0.5 * scale * px, c + 0.5 * scale * px)
    };
    (widen(x, pw), widen(y, ph))
}

/// Decimals of the tick labels plotters puts on `range` (at most `labels` of them).
fn tick_decimals(range: (f64, f64), labels: usize) -> usize {
    let ticks = RangedCoordf64::from(range.0..range.1).key_points(labels);
    let step = match ticks.as_slice() {
        [a, b, ..] => b - a,
        _ => range.1 - range.0,
    };
    if step > 0.0 && step.is_finite() {
        ((-step.log10() - 1e-9).ceil().max(0.0) as usize).min(9)
    } else {
        0
    }
}

/// A tick label with `decimals` decimals (no "-0").
fn tick_text(v: f64, decimals: usize) -> String {
    if v != 0.0 && (v.abs() >= 1e7 || decimals > 6) {
        return format!("{v:.2e}");
    }
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Builds a chart on `area`: caption, axes, grid, tick labels and axis names.
fn chart<'c, 'b>(area: &Area<'b>, axes: &Axes) -> Drawn<Chart<'c, 'b>> {
    let area = if axes.caption.is_empty() {
        area.clone()
    } else {
        area.titled(axes.caption, (FONT, CAPTION_FONT))?
    };
    let (mut x, mut y) = (axes.x, axes.y);
    if axes.y_down {
        y = (-y.1, -y.0);
    }
    if axes.equal_aspect {
        (x, y) = equal_aspect(x, y, plotting_size(area.dim_in_pixel()));
    }
    let mut chart = ChartBuilder::on(&area)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let (x_dec, y_dec, down) = (
        tick_decimals(x, X_LABELS),
        tick_decimals(y, axes.y_labels),
        axes.y_down,
    );
    let x_fmt = move |v: &f64| tick_text(*v, x_dec);
    let y_fmt = move |v: &f64| tick_text(if down { -*v } else { *v }, y_dec);
    chart
        .configure_mesh()
        .x_desc(axes.x_desc)
        .y_desc(axes.y_desc)
        .label_style((FONT, TICK_FONT))
        .axis_desc_style((FONT, DESC_FONT))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(242, 242, 242))
        .x_labels(X_LABELS)
        .y_labels(axes.y_labels)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()?;
    Ok(chart)
}

/// One polyline of a chart.
#[derive(Clone)]
struct Curve {
    label: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
    dashed: bool,
}

impl Curve {
    fn new(label: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Curve {
            label: label.into(),
            points,
            color,
            width: 2,
            dashed: false,
        }
    }
    fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
    fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

fn finite(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// A short legend sample of a line.
fn legend_line<DB: DrawingBackend>(
    x: i32,
    y: i32,
    style: ShapeStyle,
    dashed: bool,
) -> DynElement<'static, DB, (i32, i32)> {
    if dashed {
        DashedPathElement::new(vec![(x, y), (x + 24, y)], 7, 4, style).into_dyn()
    } else {
        PathElement::new(vec![(x, y), (x + 24, y)], style).into_dyn()
    }
}

/// Draws the curves (non-finite points dropped), each with its legend entry.
fn draw_curves<'c, 'b: 'c>(chart: &mut Chart<'c, 'b>, curves: &[Curve]) -> Drawn {
    for c in curves {
        let style = c.color.stroke_width(c.width);
        let points: Vec<(f64, f64)> = c.points.iter().copied().filter(finite).collect();
        let anno = if c.dashed {
            chart.draw_series(DashedLineSeries::new(points, 9, 6, style))?
        } else {
            chart.draw_series(LineSeries::new(points, style))?
        };
        if !c.label.is_empty() {
            let dashed = c.dashed;
            anno.label(c.label.as_str())
                .legend(move |(x, y)| legend_line(x, y, style, dashed));
        }
    }
    Ok(())
}

/// The legend box of the labelled series drawn so far.
fn legend<'c, 'b: 'c>(chart: &mut Chart<'c, 'b>, position: SeriesLabelPosition) -> Drawn {
    chart
        .configure_series_labels()
        .position(position)
        .margin(12)
        .legend_area_size(30)
        .label_font((FONT, LEGEND_FONT))
        .background_style(WHITE.mix(0.88))
        .border_style(RGBColor(140, 140, 140))
        .draw()?;
    Ok(())
}

/// The sample drawn before a label of a side legend.
#[derive(Clone, Copy)]
enum Sample {
    Line(ShapeStyle, bool),
    Dot(RGBColor, u32),
    Ring(RGBColor, u32),
    Band(RGBColor),
}

/// A legend of its own in `area` (for charts whose legend would hide data).
fn side_legend(area: &Area, entries: &[(String, Sample)]) -> Drawn {
    let style =
        TextStyle::from((FONT, LEGEND_FONT).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let (x0, y0, row) = (12, (MARGIN + 6) as i32, 28);
    let height = row * entries.len() as i32 + 12;
    let (w, _) = area.dim_in_pixel();
    area.draw(&Rectangle::new(
        [(x0 - 8, y0 - 14), (w as i32 - 6, y0 + height - 14)],
        RGBColor(140, 140, 140),
    ))?;
    for (i, (label, sample)) in entries.iter().enumerate() {
        let y = y0 + row * i as i32;
        match *sample {
            Sample::Line(style, dashed) => area.draw(&legend_line(x0, y, style, dashed))?,
            Sample::Dot(color, r) => area.draw(&Circle::new((x0 + 12, y), r, color.filled()))?,
            Sample::Ring(color, r) => {
                area.draw(&Circle::new((x0 + 12, y), r, color.stroke_width(2)))?
            }
            Sample::Band(color) => area.draw(&Rectangle::new(
                [(x0, y - 7), (x0 + 24, y + 7)],
                color.filled(),
            ))?,
        }
        area.draw(&Text::new(label.clone(), (x0 + 34, y), style.clone()))?;
    }
    Ok(())
}

/// Which 6 px cells of a chart's plotting area the curves (and placed labels) cover:
/// to put legends and labels where they hide the least.
struct Occupancy {
    origin: (f64, f64),
    size: (usize, usize),
    cells: Vec<bool>,
}

/// A box in backend pixels: left, top, width, height.
type PixelBox = (f64, f64, f64, f64);

impl Occupancy {
    const CELL: f64 = 6.0;

    fn new(chart: &Chart, curves: &[Curve]) -> Occupancy {
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        let size = (
            ((xs.end - xs.start) as f64 / Self::CELL).ceil() as usize + 1,
            ((ys.end - ys.start) as f64 / Self::CELL).ceil() as usize + 1,
        );
        let mut o = Occupancy {
            origin: (xs.start as f64, ys.start as f64),
            size,
            cells: vec![false; size.0 * size.1],
        };
        for c in curves {
            let pixels: Vec<(f64, f64)> = c
                .points
                .iter()
                .filter(|p| finite(p))
                .map(|p| {
                    let q = chart.backend_coord(p);
                    (q.0 as f64, q.1 as f64)
                })
                .collect();
            if let [only] = pixels.as_slice() {
                o.mark(*only);
            }
            for s in pixels.windows(2) {
                let length = (s[1].0 - s[0].0).hypot(s[1].1 - s[0].1);
                let steps = (length / (0.5 * Self::CELL)).ceil().min(1e4) as usize;
                for t in 0..=steps {
                    let f = t as f64 / steps.max(1) as f64;
                    o.mark((
                        s[0].0 + f * (s[1].0 - s[0].0),
                        s[0].1 + f * (s[1].1 - s[0].1),
                    ));
                }
            }
        }
        o
    }

    fn mark(&mut self, p: (f64, f64)) {
        let (i, j) = (
            (p.0 - self.origin.0) / Self::CELL,
            (p.1 - self.origin.1) / Self::CELL,
        );
        if i >= 0.0 && j >= 0.0 && (i as usize) < self.size.0 && (j as usize) < self.size.1 {
            self.cells[j as usize * self.size.0 + i as usize] = true;
        }
    }

    /// Cell index ranges of a box (clipped to the area) and whether it sticks out.
    fn span(
        &self,
        (x, y, w, h): PixelBox,
    ) -> (std::ops::Range<usize>, std::ops::Range<usize>, bool) {
        let cells = |from: f64, size: f64, n: usize| {
            let a = (from / Self::CELL).floor();
            let b = ((from + size) / Self::CELL).ceil();
            (
                a.max(0.0) as usize..(b.max(0.0) as usize).min(n),
                a < 0.0 || b as usize > n,
            )
        };
        let (i, out_x) = cells(x - self.origin.0, w, self.size.0);
        let (j, out_y) = cells(y - self.origin.1, h, self.size.1);
        (i, j, out_x || out_y)
    }

    /// Covered cells under a box; a box sticking out of the area counts as covered.
    fn covered(&self, b: PixelBox) -> usize {
        let (i, j, out) = self.span(b);
        let n = j
            .flat_map(|j| i.clone().map(move |i| (i, j)))
            .filter(|&(i, j)| self.cells[j * self.size.0 + i])
            .count();
        n + if out { 10_000 } else { 0 }
    }

    fn mark_box(&mut self, b: PixelBox) {
        let (i, j, _) = self.span(b);
        for j in j {
            for i in i.clone() {
                self.cells[j * self.size.0 + i] = true;
            }
        }
    }
}

/// Estimated pixel size of a line of text at font `size` (plotters' units).
fn text_size(text: &str, size: f64) -> (f64, f64) {
    let px = size / 1.24;
    (0.57 * px * text.chars().count() as f64, 1.2 * px)
}

/// The legend where it hides the least of the curves: at the candidate place with the
/// fewest covered cells under its box (sized from the labels as plotters lays them out:
/// `legend` margins, estimated text widths).
fn legend_in_free_corner<'c, 'b: 'c>(chart: &mut Chart<'c, 'b>, curves: &[Curve]) -> Drawn {
    let labels: Vec<&str> = curves
        .iter()
        .map(|c| c.label.as_str())
        .filter(|l| !l.is_empty())
        .collect();
    let widest = labels
        .iter()
        .map(|l| text_size(l, LEGEND_FONT).0)
        .fold(0.0, f64::max);
    let (w, h) = (
        widest + 30.0 + 24.0,
        1.18 * LEGEND_FONT / 1.24 * labels.len().max(1) as f64 + 24.0,
    );
    let occupancy = Occupancy::new(chart, curves);
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let (x0, x1, y0, y1) = (
        xs.start as f64,
        xs.end as f64,
        ys.start as f64,
        ys.end as f64,
    );
    let (left, right, top, bottom) = (x0 + 5.0, x1 - 5.0 - w, y0 + 5.0, y1 - 5.0 - h);
    let (centre, middle) = (0.5 * (x0 + x1 - w), 0.5 * (y0 + y1 - h));
    let candidates = [
        (SeriesLabelPosition::UpperRight, right, top),
        (SeriesLabelPosition::UpperLeft, left, top),
        (SeriesLabelPosition::LowerRight, right, bottom),
        (SeriesLabelPosition::LowerLeft, left, bottom),
        (SeriesLabelPosition::UpperMiddle, centre, top),
        (SeriesLabelPosition::LowerMiddle, centre, bottom),
        (SeriesLabelPosition::MiddleRight, right, middle),
        (SeriesLabelPosition::MiddleLeft, left, middle),
    ];
    let best = candidates
        .into_iter()
        .min_by_key(|&(_, x, y)| occupancy.covered((x - 4.0, y - 4.0, w + 8.0, h + 8.0)))
        .map(|c| c.0)
        .unwrap_or(SeriesLabelPosition::UpperRight);
    legend(chart, best)
}

/// A stacked panel of curves against MD with its legend.
fn line_panel(area: &Area, axes: &Axes, curves: &[Curve]) -> Drawn {
    let mut c = chart(area, axes)?;
    draw_curves(&mut c, curves)?;
    if curves.iter().any(|c| !c.label.is_empty()) {
        legend_in_free_corner(&mut c, curves)?;
    }
    Ok(())
}

/// Smallest and largest finite values (0, 1 when there is none).
fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

/// A range widened by `frac` of its span on both sides; a degenerate one made visible.
fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let d = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - frac * span, hi + frac * span)
}

/// The range of all the curves' points.
fn curves_range(curves: &[Curve]) -> ((f64, f64), (f64, f64)) {
    let pts = || {
        curves
            .iter()
            .flat_map(|c| c.points.iter())
            .filter(|p| finite(p))
    };
    (extent(pts().map(|p| p.0)), extent(pts().map(|p| p.1)))
}

/// The MD axis range of the string.
fn md_range(model: &Model) -> (f64, f64) {
    (0.0, model.mesh.string_length().max(1e-9))
}

/// The MD axis name.
const MD: &str = "MD, curvilinear position from the surface (m)";

fn mode_label(kind: Kind) -> &'static str {
    match kind {
        Kind::Flexural => "F (flexural)",
        Kind::Torsional => "T (torsional)",
        Kind::Longitudinal => "L (longitudinal)",
    }
}

// ---------------------------------------------------------------------------
// Fig. 5: the well trajectory.
// ---------------------------------------------------------------------------

/// Plan view, vertical section and a 3D view of the well's centre line, with the
/// bottoms of the well sections (casing shoes, then the hole bottom).
pub fn well_trajectory(model: &Model, path: &Path) -> Result<(), PlotError> {
    let well = &model.well;
    let bottom = well.bottom_md().max(model.mesh.string_length()).max(1e-9);
    let n = 800;
    let line: Vec<[f64; 3]> = (0..=n)
        .map(|i| well.position_at(bottom * i as f64 / n as f64))
        .collect();
    let shoes: Vec<(String, [f64; 3])> = well
        .sections
        .iter()
        .map(|s| {
            (
                format!("{} ({:.0} m)", s.name, s.bottom_md),
                well.position_at(s.bottom_md),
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
    let section_desc = format!("horizontal departure along azimuth {azimuth_deg:.0} deg (m)");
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
            "East (m)",
            "North (m)",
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
            "TVD (m)",
            true,
            section,
            &section_shoes,
        )?;
        well_3d(&view_3d, &line, &shoes)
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
fn well_3d(area: &Area, line: &[[f64; 3]], shoes: &[(String, [f64; 3])]) -> Drawn {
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
    texts.push(name("East (m)", [0.5 * le, 0.0, lt], (0, 40), HPos::Center));
    texts.push(name("North (m)", [le, 0.5 * ln, lt], (20, 36), HPos::Left));
    texts.push(name("TVD (m)", [0.0, 0.0, 0.0], (0, -22), HPos::Center));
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

// ---------------------------------------------------------------------------
// Fig. 6–9: the static equilibrium.
// ---------------------------------------------------------------------------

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

/// Stacked panels of curves against MD, one `Axes` and curve set a panel.
fn md_panels(area: &Area, model: &Model, panels: Vec<(String, String, Vec<Curve>)>) -> Drawn {
    let areas = area.split_evenly((panels.len().max(1), 1));
    for (a, (caption, y_desc, curves)) in areas.iter().zip(&panels) {
        let (_, y) = curves_range(curves);
        let axes = Axes::new(caption, MD, y_desc, md_range(model), padded(y, 0.06));
        line_panel(a, &axes, curves)?;
    }
    Ok(())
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
    let envelope = clearance_envelope(model, window);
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
                    "u, v (m)".into(),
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
                    "r = sqrt(u² + v²) (m)".into(),
                    vec![
                        Curve::new("j0 (smallest nearby)", C_GREY, envelope.clone()).width(1),
                        Curve::new("r", C_BLUE, radial),
                    ],
                ),
                (
                    "(c) Axial displacement w".into(),
                    "w (m)".into(),
                    vec![Curve::new("w", C_GREEN, w.clone())],
                ),
            ],
        )
    })
}

/// Fig. 7: normal contact force, friction force and friction torque at the nodes.
pub fn contact_forces(model: &Model, st: &StaticSolution, path: &Path) -> Result<(), PlotError> {
    let nodes = &model.mesh.nodes;
    let series = |f: &dyn Fn(&crate::fe::contact::NodeContact) -> f64| -> Vec<(f64, f64)> {
        nodes
            .iter()
            .zip(&st.contacts)
            .map(|(n, c)| (n.md, f(c)))
            .collect()
    };
    let normal = series(&|c| c.normal_force);
    let friction = series(&|c| c.friction_force);
    let torque = series(&|c| c.friction_torque);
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
                    "force (N)".into(),
                    vec![
                        Curve::new("normal force", C_RED, normal.clone()).width(1),
                        Curve::new("friction force", C_BLUE, friction.clone()).width(1),
                    ],
                ),
                (
                    "(b) Friction torque about the nodal axis".into(),
                    "torque (N.m)".into(),
                    vec![Curve::new("friction torque", C_GREEN, torque.clone()).width(1)],
                ),
            ],
        )
    })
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
    let hole = 1e3 * node.hole_radius;
    let pipe = 1e3 * node.outer_radius;
    let section = model
        .well
        .sections
        .get(node.section)
        .map(|s| s.name.as_str())
        .unwrap_or("");
    let mut states = vec![("with friction", C_BLUE, with_friction)];
    if let Some(st) = without_friction {
        states.push(("no friction", C_BLACK, st));
    }
    let offset = |st: &StaticSolution| {
        let d = |i: usize| 1e3 * st.displacements.get(6 * k + i).copied().unwrap_or(0.0);
        (d(0), d(1))
    };
    let title = format!(
        "Cross-section at MD {:.1} m ({}, node {k}, {section})",
        node.md, model.case.name
    );
    let frame = model.mesh.node_frames[k];
    let wall_color = RGBColor(90, 70, 40);
    render(path, SIZE, &title, |area| {
        let (left, right) = area.split_horizontally(680);
        let lim = 1.08 * hole;
        let mut axes = Axes::new(
            "",
            "x, nodal frame (mm)",
            "y, nodal frame (mm)",
            (-lim, lim),
            (-lim, lim),
        );
        axes.equal_aspect = true;
        let mut c = chart(&left, &axes)?;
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
        // (indent, text) lines of the notes under the legend.
        let mut text = vec![
            (0, format!("node {k}, MD {:.2} m, {section}", node.md)),
            (
                0,
                format!("hole radius {hole:.1} mm, pipe radius {pipe:.1} mm"),
            ),
            (0, format!("clearance j0 = {:.1} mm", 1e3 * node.clearance)),
            (0, "nodal axes in (North, East, TVD):".to_string()),
            (
                1,
                format!(
                    "x = ({:.3}, {:.3}, {:.3})",
                    frame[0][0], frame[0][1], frame[0][2]
                ),
            ),
            (
                1,
                format!(
                    "y = ({:.3}, {:.3}, {:.3})",
                    frame[1][0], frame[1][1], frame[1][2]
                ),
            ),
            (
                1,
                format!(
                    "z = ({:.3}, {:.3}, {:.3})",
                    frame[2][0], frame[2][1], frame[2][2]
                ),
            ),
        ];
        let mut directions = Vec::new();
        for (name, color, st) in &states {
            let (u, v) = offset(st);
            let r = u.hypot(v);
            let angle = v.atan2(u).to_degrees();
            let contact = st.contacts.get(k).copied().unwrap_or_default();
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
                    Curve::new("", *color, vec![(0.0, 0.0), (hole * u / r, hole * v / r)])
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
            text.push((0, format!("{name}:")));
            text.push((1, format!("u = {u:.2} mm, v = {v:.2} mm")));
            text.push((1, format!("r = {r:.2} mm at {angle:.1} deg from x")));
            text.push((1, format!("gap G = r - j0 = {:.3} mm", 1e3 * contact.gap)));
            text.push((
                1,
                format!(
                    "normal {:.1} N, friction {:.1} N",
                    contact.normal_force, contact.friction_force
                ),
            ));
        }
        draw_curves(&mut c, &directions)?;
        let mut centres = vec![((0.0, 0.0), C_ORANGE)];
        centres.extend(states.iter().map(|(_, color, st)| (offset(st), *color)));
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
        side_legend(&right, &entries)?;
        let style = TextStyle::from((FONT, NOTE_FONT).into_font()).color(&BLACK);
        let top = MARGIN as i32 + 28 * entries.len() as i32 + 20;
        for (i, (indent, line)) in text.iter().enumerate() {
            right.draw_text(line, &style, (8 + 16 * indent, top + 21 * i as i32))?;
        }
        Ok(())
    })
}

/// Fig. 9: element axial force and torque against the elements' mid-MD, with friction
/// (solid) and without (dashed).
pub fn axial_force_and_torque(
    model: &Model,
    with_friction: &StaticSolution,
    without_friction: Option<&StaticSolution>,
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
    let mut force = vec![Curve::new(
        "with friction",
        C_BLUE,
        series(&with_friction.axial_force, 1e-3),
    )];
    let mut torque = vec![Curve::new(
        "with friction",
        C_BLUE,
        series(&with_friction.torque, 1e-3),
    )];
    if let Some(st) = without_friction {
        force.push(Curve::new("no friction", C_BLACK, series(&st.axial_force, 1e-3)).dashed());
        torque.push(Curve::new("no friction", C_BLACK, series(&st.torque, 1e-3)).dashed());
    }
    let title = format!("Element axial force and torque ({})", model.case.name);
    render(path, SIZE, &title, |area| {
        md_panels(
            area,
            model,
            vec![
                (
                    "(a) Axial force (tension positive)".into(),
                    "axial force (kN)".into(),
                    force,
                ),
                (
                    "(b) Torque about the downhole axis".into(),
                    "torque (kN.m)".into(),
                    torque,
                ),
            ],
        )
    })
}

// ---------------------------------------------------------------------------
// Fig. 10: Campbell diagram and growth rates.
// ---------------------------------------------------------------------------

/// The point categories of the Campbell diagram: kind and stability, with colours.
const CATEGORIES: [(&str, RGBColor); 5] = [
    ("F modes (flexural)", C_BLUE),
    ("T modes (torsional)", C_RED),
    ("L modes (longitudinal)", C_BLACK),
    ("unstable F modes", C_CYAN),
    ("unstable T / L modes", C_MAGENTA),
];

fn category(kind: Kind, stable: bool) -> usize {
    match (kind, stable) {
        (Kind::Flexural, true) => 0,
        (Kind::Torsional, true) => 1,
        (Kind::Longitudinal, true) => 2,
        (Kind::Flexural, false) => 3,
        (_, false) => 4,
    }
}

/// Draws every track of `value(mode)` against speed: a thin grey line a track and
/// points coloured by kind and stability; adds their legend entries.
fn track_points<'c, 'b: 'c>(
    c: &mut Chart<'c, 'b>,
    campbell: &Campbell,
    value: impl Fn(&crate::campbell::Mode) -> f64,
    entries: &mut Vec<(String, Sample)>,
) -> Drawn {
    let track_style = C_LIGHT_GREY.stroke_width(1);
    for t in 0..campbell.track_count() {
        let line = campbell
            .speeds
            .iter()
            .filter_map(|s| s.modes.get(t).map(|m| (s.speed_rpm, value(m))))
            .filter(finite);
        c.draw_series(LineSeries::new(line, track_style))?;
    }
    entries.push((
        "mode tracking (NC2O)".into(),
        Sample::Line(track_style, false),
    ));
    let mut groups: Vec<Vec<(f64, f64)>> = vec![Vec::new(); CATEGORIES.len()];
    for s in &campbell.speeds {
        for m in &s.modes {
            let p = (s.speed_rpm, value(m));
            if finite(&p) {
                groups[category(m.kind.kind, m.stable())].push(p);
            }
        }
    }
    for ((label, color), points) in CATEGORIES.iter().zip(&groups) {
        if !points.is_empty() {
            c.draw_series(points.iter().map(|&p| Circle::new(p, 2, color.filled())))?;
            entries.push((label.to_string(), Sample::Dot(*color, 4)));
        }
    }
    Ok(())
}

fn speed_range(campbell: &Campbell) -> (f64, f64) {
    padded(extent(campbell.speeds.iter().map(|s| s.speed_rpm)), 0.02)
}

/// A dotted vertical line at the first speed where a track is unstable.
fn onset_line<'c, 'b: 'c>(
    c: &mut Chart<'c, 'b>,
    campbell: &Campbell,
    y: (f64, f64),
    entries: &mut Vec<(String, Sample)>,
) -> Drawn {
    if let Some(onset) = campbell.instability_onset_rpm() {
        let style = C_MAGENTA.stroke_width(2);
        c.draw_series(DashedLineSeries::new(
            vec![(onset, y.0), (onset, y.1)],
            3,
            4,
            style,
        ))?;
        entries.push((
            format!("instability onset {onset:.1} rpm"),
            Sample::Line(style, true),
        ));
    }
    Ok(())
}

/// A chart of `axes` with a legend column at its right, filled by `draw`.
fn chart_with_side_legend<'b>(
    area: &Area<'b>,
    axes: &Axes,
    draw: impl FnOnce(&mut Chart<'b, 'b>, &mut Vec<(String, Sample)>) -> Drawn,
) -> Drawn {
    let (w, _) = area.dim_in_pixel();
    let (left, right) = area.split_horizontally(w.saturating_sub(SIDE_LEGEND));
    let mut c = chart(&left, axes)?;
    let mut entries = Vec::new();
    draw(&mut c, &mut entries)?;
    side_legend(&right, &entries)
}

/// Fig. 10: frequency against speed for every track, the excitation lines
/// `f = k rpm / 60` and the critical speeds at their crossings.
pub fn campbell_diagram(model: &Model, c: &Campbell, path: &Path) -> Result<(), PlotError> {
    let f_max = extent(
        c.speeds
            .iter()
            .flat_map(|s| s.modes.iter().map(|m| m.frequency_hz)),
    )
    .1;
    let y = (0.0, if f_max > 0.0 { 1.08 * f_max } else { 1.0 });
    let x = speed_range(c);
    let title = format!("Campbell diagram ({})", model.case.name);
    let axes = Axes::new("", "rotation speed (rpm)", "frequency (Hz)", x, y);
    render(path, SIZE, &title, |area| {
        chart_with_side_legend(area, &axes, |chart, entries| {
            track_points(chart, c, |m| m.frequency_hz, entries)?;
            let style = C_BLACK.stroke_width(1);
            for &k in &model.case.campbell.excitation_orders {
                // The line f = k rpm / 60, cut at the top of the chart.
                let (start, end) = (x.0.max(0.0), x.1.min(y.1 * 60.0 / k));
                if end <= start {
                    continue;
                }
                chart.draw_series(DashedLineSeries::new(
                    vec![(start, k * start / 60.0), (end, k * end / 60.0)],
                    8,
                    5,
                    style,
                ))?;
                let label = if k == 1.0 {
                    "critical line f = rpm / 60".to_string()
                } else {
                    format!("f = {k} rpm / 60")
                };
                entries.push((label, Sample::Line(style, true)));
            }
            if !c.critical_speeds.is_empty() {
                chart.draw_series(c.critical_speeds.iter().map(|s| {
                    Circle::new((s.speed_rpm, s.frequency_hz), 6, C_BLACK.stroke_width(2))
                }))?;
                entries.push((
                    format!("critical speeds ({})", c.critical_speeds.len()),
                    Sample::Ring(C_BLACK, 6),
                ));
            }
            onset_line(chart, c, y, entries)
        })
    })
}

/// Growth rate alpha of every track against speed, the unstable half-plane shaded.
pub fn growth_rates(model: &Model, c: &Campbell, path: &Path) -> Result<(), PlotError> {
    let (lo, hi) = extent(
        c.speeds
            .iter()
            .flat_map(|s| s.modes.iter().map(|m| m.growth_rate)),
    );
    let y = padded((lo.min(0.0), hi.max(0.0)), 0.06);
    let x = speed_range(c);
    let title = format!("Growth rates of the tracks ({})", model.case.name);
    let axes = Axes::new("", "rotation speed (rpm)", "growth rate alpha (1/s)", x, y);
    render(path, SIZE, &title, |area| {
        chart_with_side_legend(area, &axes, |chart, entries| {
            let band = RGBColor(255, 222, 222);
            if y.1 > 0.0 {
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x.0, 0.0), (x.1, y.1)],
                    band.filled(),
                )))?;
                entries.push(("unstable: alpha > 0".into(), Sample::Band(band)));
            }
            chart.draw_series(LineSeries::new(
                vec![(x.0, 0.0), (x.1, 0.0)],
                C_BLACK.stroke_width(2),
            ))?;
            track_points(chart, c, |m| m.growth_rate, entries)?;
            onset_line(chart, c, y, entries)
        })
    })
}

// ---------------------------------------------------------------------------
// Fig. 11–12: mode shapes and orbits.
// ---------------------------------------------------------------------------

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
        let part = |d: usize| -> Vec<(f64, f64)> {
            nodes
                .iter()
                .zip(&x)
                .enumerate()
                .map(|(k, (n, z))| {
                    let value = if d == 5 { twist(k, z) } else { z[d].norm() };
                    (n.md, value * inverse)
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
        let axes = Axes::new(
            &caption,
            MD,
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
        // u is drawn along MD: `half_width` m of MD a unit, the pixel length of a unit of v.
        let x_range = (-0.6 * spacing, length + 0.6 * spacing);
        let (pw, ph) = plotting_size(area.dim_in_pixel());
        let px_per_m = pw / (x_range.1 - x_range.0);
        let mut half_width = 0.45 * spacing;
        let mut y_lim = 0.5 * ph / (half_width * px_per_m);
        if y_lim < 1.12 {
            y_lim = 1.12;
            half_width = 0.5 * ph / (y_lim * px_per_m);
        }
        let mut axes = Axes::new(
            "",
            "MD (m); orbits: u horizontal, v vertical, same scale",
            "v (normalized)",
            x_range,
            (-y_lim, y_lim),
        );
        axes.y_labels = 5;
        let mut c = chart(&area, &axes)?;
        let at = |k: usize, t: f64| {
            let e = c64::new(t.cos(), t.sin());
            let (u, v) = ((x[k][0] * e).re * norm, (x[k][1] * e).re * norm);
            (nodes[k].md + half_width * u, v)
        };
        // v at t = 0 at every node, unshifted (shifting by u would fold the line back
        // wherever u changes faster along MD than the orbits' scale).
        let shape: Vec<(f64, f64)> = nodes
            .iter()
            .zip(&x)
            .map(|(n, d)| (n.md, d[1].re * norm))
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
    use super::*;
    use crate::campbell::{self, ReducedSystem};
    use crate::case::Case;
    use crate::modal::{basis::ModalBasis, system::SystemMatrices};
    use crate::statics;

    const CASE: &str = r#"
name = "plot_test"

[well]
stations = [[0.0, 0.0, 0.0], [20.0, 0.0, 0.0], [80.0, 30.0, 45.0]]

[[well.sections]]
name = "casing"
bottom_md = 30.0
diameter = 0.2224
friction = 0.2

[[well.sections]]
name = "open hole"
bottom_md = 80.0
diameter = 0.2159
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0
friction_factor = 0.013
kinematic_viscosity = 1.0e-6

[loads]
wob = 5000.0
tob = 500.0

[[string]]
type = "bit"
name = "bit"
length = 0.3
od = 0.2159
id = 0.0714
elements = 1

[[string]]
type = "collar"
name = "collars"
count = 2
length = 9.14
od = 0.1588
id = 0.0714
elements = 4

[[string]]
type = "drill_pipe"
name = "pipe"
length = 9.5
od = 0.127
id = 0.1086
elements = 3
tool_joint = { length = 0.3, od = 0.162, id = 0.095 }

[campbell]
speeds_rpm = { from = 0.0, to = 120.0, step = 40.0 }
modes = 4
"#;

    fn check(path: &Path, title: &str) {
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            text.len() > 500,
            "{}: only {} bytes",
            path.display(),
            text.len()
        );
        assert!(
            text.contains(title),
            "{}: no title {title:?}",
            path.display()
        );
    }

    #[test]
    fn every_plot_draws_an_svg_with_its_title() {
        let case = Case::from_str_in(CASE, Path::new("plot_test.toml"), Path::new(".")).unwrap();
        let model = Model::new(case).unwrap();
        let st = statics::solve(&model.case, &model.mesh, &model.dofs).unwrap();
        let mut other = model.case.clone();
        other.statics.friction = !other.statics.friction;
        let no_friction = statics::solve(&other, &model.mesh, &model.dofs).unwrap();
        let system = SystemMatrices::new(&model, &st);
        let basis = ModalBasis::new(&model, &system).unwrap();
        let reduced = ReducedSystem::new(&model, &system, &basis);
        let c = campbell::campbell(&model, &reduced, &basis, 1, &|_, _| {}).unwrap();
        let shapes: Vec<ModeShape> = [0, 1]
            .iter()
            .map(|&t| {
                let mode = campbell::mode_at(&reduced, &basis.energy, &c, t, 60.0).unwrap();
                ModeShape {
                    track: t,
                    speed_rpm: 60.0,
                    frequency_hz: mode.frequency_hz,
                    kind: mode.kind.kind,
                    shape: campbell::physical_shape(&model, &basis, &mode),
                }
            })
            .collect();

        let dir =
            std::env::temp_dir().join(format!("drillstring_plot_test_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = |name: &str| dir.join(name);
        well_trajectory(&model, &p("well.svg")).unwrap();
        static_displacements(&model, &st, &p("disp.svg")).unwrap();
        contact_forces(&model, &st, &p("contact.svg")).unwrap();
        cross_section(&model, &st, Some(&no_friction), 25.0, &p("section.svg")).unwrap();
        cross_section(&model, &st, None, 60.0, &p("section_alone.svg")).unwrap();
        axial_force_and_torque(&model, &st, Some(&no_friction), &p("force.svg")).unwrap();
        campbell_diagram(&model, &c, &p("campbell.svg")).unwrap();
        growth_rates(&model, &c, &p("growth.svg")).unwrap();
        mode_shapes(&model, &shapes, &p("shapes.svg")).unwrap();
        orbits(&model, &shapes, &p("orbits.svg")).unwrap();

        check(&p("well.svg"), "Well trajectory: plot_test");
        check(&p("well.svg"), "open hole (80 m)");
        check(&p("disp.svg"), "Static displacements (plot_test");
        check(&p("contact.svg"), "Contact forces (plot_test");
        check(&p("section.svg"), "Cross-section at MD");
        check(&p("section_alone.svg"), "Cross-section at MD");
        check(
            &p("force.svg"),
            "Element axial force and torque (plot_test)",
        );
        check(&p("campbell.svg"), "Campbell diagram (plot_test)");
        check(&p("growth.svg"), "Growth rates of the tracks (plot_test)");
        check(&p("shapes.svg"), "Mode shape amplitudes");
        check(&p("orbits.svg"), "Lateral orbits");
        check(&p("shapes.svg"), "track 1: f =");
        // DRILLSTRING_KEEP_PLOTS=1 keeps them to look at.
        if std::env::var_os("DRILLSTRING_KEEP_PLOTS").is_none() {
            std::fs::remove_dir_all(&dir).ok();
        } else {
            eprintln!("plots kept in {}", dir.display());
        }
    }

    /// `cargo test --release -- --ignored time_a_large`: the drawing time of the Campbell
    /// and growth-rate plots of 100 tracks at 601 speeds (about 0.1 s for both).
    #[test]
    #[ignore]
    fn time_a_large_campbell_diagram() {
        let case = Case::from_str_in(CASE, Path::new("plot_test.toml"), Path::new(".")).unwrap();
        let model = Model::new(case).unwrap();
        let st = statics::solve(&model.case, &model.mesh, &model.dofs).unwrap();
        let system = SystemMatrices::new(&model, &st);
        let basis = ModalBasis::new(&model, &system).unwrap();
        let reduced = ReducedSystem::new(&model, &system, &basis);
        let mut c = campbell::campbell(&model, &reduced, &basis, 1, &|_, _| {}).unwrap();
        let base = c.speeds[0].modes.clone();
        c.speeds = (0..601)
            .map(|i| crate::campbell::SpeedSolution {
                speed_rpm: i as f64,
                modes: (0..100)
                    .map(|t| {
                        let mut m = base[t % base.len()].clone();
                        m.frequency_hz = 0.01 * t as f64 + 1e-4 * i as f64;
                        m.growth_rate = 1e-3 * (i as f64 - 300.0) * ((t % 3) as f64 - 1.0);
                        m
                    })
                    .collect(),
            })
            .collect();
        let path = std::env::temp_dir().join("drillstring_large_campbell.svg");
        let clock = std::time::Instant::now();
        campbell_diagram(&model, &c, &path).unwrap();
        growth_rates(&model, &c, &path.with_extension("growth.svg")).unwrap();
        eprintln!(
            "two plots of 100 x 601 in {:.3} s",
            clock.elapsed().as_secs_f64()
        );
        std::fs::remove_file(&path).ok();
        std::fs::remove_file(path.with_extension("growth.svg")).ok();
    }

    #[test]
    fn an_unwritable_path_is_an_error() {
        let case = Case::from_str_in(CASE, Path::new("plot_test.toml"), Path::new(".")).unwrap();
        let model = Model::new(case).unwrap();
        let err =
            well_trajectory(&model, Path::new("/nonexistent_dir_for_plots/well.svg")).unwrap_err();
        assert!(err.path.contains("well.svg"));
    }

    #[test]
    fn tick_labels_follow_the_span() {
        assert_eq!(tick_decimals((0.0, 2000.0), 10), 0);
        assert_eq!(tick_decimals((-0.22, 0.13), 8), 2);
        assert_eq!(tick_decimals((0.0, 2.5), 8), 1);
        assert_eq!(tick_text(1500.0, 0), "1500");
        assert_eq!(tick_text(0.05, 2), "0.05");
        assert_eq!(tick_text(-0.0001, 2), "0.00");
        assert_eq!(tick_text(-0.0, 0), "0");
    }
}
