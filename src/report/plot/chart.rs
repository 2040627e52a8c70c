//! The chart toolkit the figures share: the SVG file and its title (`render`), the axes
//! and tick labels of a 2D chart (`Axes`, `chart`), curves and their legends (in the
//! emptiest corner of the chart or in a column at its side), fonts, sizes, colours and
//! data ranges. Text is left to the SVG viewer (no font files), so label widths are
//! estimates.

use super::PlotError;
use crate::case::units::{Quantity, UnitSystem};
use crate::Model;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

pub(super) type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
pub(super) type Chart<'c, 'b> =
    ChartContext<'c, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
pub(super) type Drawn<T = ()> = Result<T, Box<dyn std::error::Error>>;

pub(super) const FONT: &str = "sans-serif";
// Sizes as plotters takes them: its SVG backend writes `size / 1.24` px.
const TITLE_FONT: f64 = 32.0;
pub(super) const CAPTION_FONT: f64 = 23.0;
const TICK_FONT: f64 = 18.0;
const DESC_FONT: f64 = 20.0;
const LEGEND_FONT: f64 = 18.0;
pub(super) const NOTE_FONT: f64 = 17.0;
/// Margin around each chart and the sizes of its tick-label areas (px).
pub(super) const MARGIN: u32 = 14;
pub(super) const X_LABEL_AREA: u32 = 52;
const Y_LABEL_AREA: u32 = 84;
/// Largest numbers of tick labels on the x and y axes.
const X_LABELS: usize = 10;
const Y_LABELS: usize = 8;
/// Width of the legend column of `chart_with_side_legend`.
const SIDE_LEGEND: u32 = 270;

/// Figure sizes (px): most figures, and the three stacked panels of Fig. 6.
pub(super) const SIZE: (u32, u32) = (1000, 700);
pub(super) const TALL: (u32, u32) = (1000, 960);

pub(super) const C_BLUE: RGBColor = RGBColor(31, 90, 200);
pub(super) const C_RED: RGBColor = RGBColor(214, 39, 40);
pub(super) const C_GREEN: RGBColor = RGBColor(30, 150, 40);
pub(super) const C_BLACK: RGBColor = RGBColor(0, 0, 0);
pub(super) const C_GREY: RGBColor = RGBColor(150, 150, 150);
pub(super) const C_LIGHT_GREY: RGBColor = RGBColor(200, 200, 200);
pub(super) const C_CYAN: RGBColor = RGBColor(0, 200, 230);
pub(super) const C_MAGENTA: RGBColor = RGBColor(220, 0, 220);
pub(super) const C_ORANGE: RGBColor = RGBColor(240, 130, 0);

/// Creates the SVG, draws the title and hands the area below it to `draw`.
pub(super) fn render(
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
pub(super) struct Axes<'s> {
    pub(super) caption: &'s str,
    pub(super) x_desc: &'s str,
    pub(super) y_desc: &'s str,
    pub(super) x: (f64, f64),
    pub(super) y: (f64, f64),
    /// Widen one range so that a unit is as long on both axes.
    pub(super) equal_aspect: bool,
    /// Plot `-y` (depth downward) and label the ticks with `y`.
    pub(super) y_down: bool,
    /// Largest number of y tick labels.
    pub(super) y_labels: usize,
}

impl<'s> Axes<'s> {
    pub(super) fn new(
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
pub(super) fn plotting_size((w, h): (u32, u32)) -> (f64, f64) {
    (
        (w as f64 - (2 * MARGIN + Y_LABEL_AREA) as f64).max(10.0),
        (h as f64 - (2 * MARGIN + X_LABEL_AREA) as f64).max(10.0),
    )
}

/// Widens `x` or `y` about its centre so both axes have the same scale.
pub(super) fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    (pw, ph): (f64, f64),
) -> ((f64, f64), (f64, f64)) {
    let scale = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph);
    let widen = |r: (f64, f64), px: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - 0.5 * scale * px, c + 0.5 * scale * px)
    };
    (widen(x, pw), widen(y, ph))
}

/// Decimals of the tick labels plotters puts on `range` (at most `labels` of them).
pub(super) fn tick_decimals(range: (f64, f64), labels: usize) -> usize {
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
pub(super) fn tick_text(v: f64, decimals: usize) -> String {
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
pub(super) fn chart<'c, 'b>(area: &Area<'b>, axes: &Axes) -> Drawn<Chart<'c, 'b>> {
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
pub(super) struct Curve {
    pub(super) label: String,
    pub(super) points: Vec<(f64, f64)>,
    pub(super) color: RGBColor,
    pub(super) width: u32,
    pub(super) dashed: bool,
}

impl Curve {
    pub(super) fn new(label: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Curve {
            label: label.into(),
            points,
            color,
            width: 2,
            dashed: false,
        }
    }
    pub(super) fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
    pub(super) fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

pub(super) fn finite(p: &(f64, f64)) -> bool {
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
pub(super) fn draw_curves<'c, 'b: 'c>(chart: &mut Chart<'c, 'b>, curves: &[Curve]) -> Drawn {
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
pub(super) enum Sample {
    Line(ShapeStyle, bool),
    Dot(RGBColor, u32),
    Ring(RGBColor, u32),
    Band(RGBColor),
}

/// A legend of its own in `area` (for charts whose legend would hide data).
pub(super) fn side_legend(area: &Area, entries: &[(String, Sample)]) -> Drawn {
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

/// A chart of `axes` with a legend column at its right, filled by `draw`.
pub(super) fn chart_with_side_legend<'b>(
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

/// Which 6 px cells of a chart's plotting area the curves (and placed labels) cover:
/// to put legends and labels where they hide the least.
pub(super) struct Occupancy {
    origin: (f64, f64),
    size: (usize, usize),
    cells: Vec<bool>,
}

/// A box in backend pixels: left, top, width, height.
type PixelBox = (f64, f64, f64, f64);

impl Occupancy {
    const CELL: f64 = 6.0;

    pub(super) fn new(chart: &Chart, curves: &[Curve]) -> Occupancy {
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

    pub(super) fn mark(&mut self, p: (f64, f64)) {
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
    pub(super) fn covered(&self, b: PixelBox) -> usize {
        let (i, j, out) = self.span(b);
        let n = j
            .flat_map(|j| i.clone().map(move |i| (i, j)))
            .filter(|&(i, j)| self.cells[j * self.size.0 + i])
            .count();
        n + if out { 10_000 } else { 0 }
    }

    pub(super) fn mark_box(&mut self, b: PixelBox) {
        let (i, j, _) = self.span(b);
        for j in j {
            for i in i.clone() {
                self.cells[j * self.size.0 + i] = true;
            }
        }
    }
}

/// Estimated pixel size of a line of text at font `size` (plotters' units).
pub(super) fn text_size(text: &str, size: f64) -> (f64, f64) {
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
pub(super) fn line_panel(area: &Area, axes: &Axes, curves: &[Curve]) -> Drawn {
    let mut c = chart(area, axes)?;
    draw_curves(&mut c, curves)?;
    if curves.iter().any(|c| !c.label.is_empty()) {
        legend_in_free_corner(&mut c, curves)?;
    }
    Ok(())
}

/// Stacked panels of curves against MD, one `Axes` and curve set a panel.
pub(super) fn md_panels(
    area: &Area,
    model: &Model,
    panels: Vec<(String, String, Vec<Curve>)>,
) -> Drawn {
    let areas = area.split_evenly((panels.len().max(1), 1));
    // MD in the case's depth unit (the curves come with MD in metres).
    let depth = model.case.units.scale(Quantity::Depth);
    let md_desc = md_label(model);
    for (a, (caption, y_desc, curves)) in areas.iter().zip(panels) {
        let curves: Vec<Curve> = curves
            .into_iter()
            .map(|mut c| {
                for p in &mut c.points {
                    p.0 *= depth;
                }
                c
            })
            .collect();
        let (_, y) = curves_range(&curves);
        let axes = Axes::new(
            &caption,
            &md_desc,
            &y_desc,
            md_range(model),
            padded(y, 0.06),
        );
        line_panel(a, &axes, &curves)?;
    }
    Ok(())
}

/// The factor and unit of a plotted quantity in the case's units (`[units]`); in SI,
/// forces, torques and stresses in kN, kN.m and MPa, the figures' scale
/// (`UnitSystem::display`).
pub(super) fn plot_unit(model: &Model, q: Quantity) -> (f64, String) {
    units_scale(&model.case.units, q)
}

/// [`plot_unit`] for a figure drawn from a case alone.
pub(super) fn units_scale(units: &UnitSystem, q: Quantity) -> (f64, String) {
    let unit = units.display(q);
    (q.internal().factor / unit.factor, unit.name)
}

/// Points with their y values multiplied by `scale`.
pub(super) fn scale_y(points: Vec<(f64, f64)>, scale: f64) -> Vec<(f64, f64)> {
    points.into_iter().map(|(x, y)| (x, y * scale)).collect()
}

/// Smallest and largest finite values (0, 1 when there is none).
pub(super) fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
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
pub(super) fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let d = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - frac * span, hi + frac * span)
}

/// The range of all the curves' points.
pub(super) fn curves_range(curves: &[Curve]) -> ((f64, f64), (f64, f64)) {
    let pts = || {
        curves
            .iter()
            .flat_map(|c| c.points.iter())
            .filter(|p| finite(p))
    };
    (extent(pts().map(|p| p.0)), extent(pts().map(|p| p.1)))
}

/// The MD axis range of the string, in the case's depth unit.
pub(super) fn md_range(model: &Model) -> (f64, f64) {
    let depth = model.case.units.scale(Quantity::Depth);
    (0.0, depth * model.mesh.string_length().max(1e-9))
}

/// The MD axis name, in the case's depth unit.
pub(super) fn md_label(model: &Model) -> String {
    format!(
        "MD, curvilinear position from the surface ({})",
        model.case.units.label(Quantity::Depth)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unwritable_path_is_an_error() {
        let path = Path::new("/nonexistent_dir_for_plots/well.svg");
        let err = render(path, SIZE, "title", |_| Ok(())).unwrap_err();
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
