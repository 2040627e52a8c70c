//! The forced response's figures: the response against speed (the largest alternating
//! bending stress of each excitation and their sum, on a log scale, with the stress limit
//! and the critical speeds), and the stress and orbit along the string at the speed of
//! the worst stress. The safe windows on the Campbell diagram are in `campbell.rs`.
//! Stresses, amplitudes and MD in the case's units (SI: Pa on the log scale, MPa, mm, m).

use super::chart::{
    chart_with_side_legend, draw_curves, extent, md_panels, padded, plot_unit, render, Axes, Curve,
    Sample, C_BLACK, C_BLUE, C_GREEN, C_GREY, C_MAGENTA, C_ORANGE, C_RED, SIZE, TALL,
};
use super::PlotError;
use crate::campbell::Campbell;
use crate::case::units::Quantity;
use crate::response::{windows, Response};
use crate::Model;
use plotters::prelude::*;
use std::path::Path;

const COLORS: [RGBColor; 5] = [C_BLUE, C_RED, C_GREEN, C_ORANGE, C_MAGENTA];

/// `log10` of a stress already in the figure's unit, with zero drawn at the bottom of
/// the chart (1 of that unit: 1 Pa in SI, 1 psi in oilfield).
fn log_stress(x: f64) -> f64 {
    x.max(1.0).log10()
}

/// The largest alternating bending stress against speed, per excitation and summed, on a
/// log scale; the stress limit dashed; the critical speeds as grey vertical lines.
pub fn response_vs_speed(
    model: &Model,
    r: &Response,
    campbell: Option<&Campbell>,
    path: &Path,
) -> Result<(), PlotError> {
    // The log scale in the case's pressure unit (Pa in SI, psi in oilfield).
    let units = &model.case.units;
    let (ps, pl) = (
        units.scale(Quantity::Pressure),
        units.label(Quantity::Pressure),
    );
    let log_stress = |x: f64| log_stress(x * ps);
    let largest = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let mut curves: Vec<Curve> = r
        .excitations
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let points = r
                .speeds_rpm
                .iter()
                .zip(&r.harmonics)
                .map(|(&rpm, h)| (rpm, log_stress(largest(&h[i].amplitudes.bending_stress))))
                .collect();
            Curve::new(x.name.clone(), COLORS[i % COLORS.len()], points)
        })
        .collect();
    curves.push(
        Curve::new(
            "summed (all excitations)",
            C_BLACK,
            r.speeds_rpm
                .iter()
                .zip(&r.summed_stress)
                .map(|(&rpm, &s)| (rpm, log_stress(s)))
                .collect(),
        )
        .width(3),
    );
    let x = padded(extent(r.speeds_rpm.iter().copied()), 0.02);
    let ys = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .chain(std::iter::once(log_stress(r.stress_limit)));
    let y = padded(extent(ys), 0.06);
    let title = format!("Forced response: bending stress ({})", model.case.name);
    let y_desc = format!("log10 of the largest alternating bending stress ({pl})");
    let axes = Axes::new("", "rotation speed (rpm)", &y_desc, x, y);
    render(path, SIZE, &title, |area| {
        chart_with_side_legend(area, &axes, |chart, entries| {
            if let Some(c) = campbell {
                let style = C_GREY.stroke_width(1);
                for s in &c.critical_speeds {
                    chart.draw_series(DashedLineSeries::new(
                        vec![(s.speed_rpm, y.0), (s.speed_rpm, y.1)],
                        4,
                        4,
                        style,
                    ))?;
                }
                if !c.critical_speeds.is_empty() {
                    entries.push((
                        format!("critical speeds ({})", c.critical_speeds.len()),
                        Sample::Line(style, true),
                    ));
                }
            }
            let limit = log_stress(r.stress_limit);
            let style = C_RED.stroke_width(2);
            chart.draw_series(DashedLineSeries::new(
                vec![(x.0, limit), (x.1, limit)],
                8,
                5,
                style,
            ))?;
            entries.push((
                format!(
                    "limit {}",
                    units.display_fixed(Quantity::Pressure, r.stress_limit, 0)
                ),
                Sample::Line(style, true),
            ));
            draw_curves(chart, &curves)?;
            for c in &curves {
                entries.push((
                    c.label.clone(),
                    Sample::Line(c.color.stroke_width(c.width), false),
                ));
            }
            Ok(())
        })
    })
}

/// The bending stress and the orbit's semi-axis along the string for each excitation and
/// summed, at the speed of the worst summed stress.
pub fn stress_profile(model: &Model, r: &Response, path: &Path) -> Result<(), PlotError> {
    let Some(w) = r.worst else {
        return Ok(());
    };
    let md: Vec<f64> = model.mesh.nodes.iter().map(|n| n.md).collect();
    let along = |v: &[f64], scale: f64| -> Vec<(f64, f64)> {
        md.iter().zip(v).map(|(&m, &x)| (m, x * scale)).collect()
    };
    let harmonics = &r.harmonics[w.speed_index];
    // Stress in MPa in SI, else the case's pressure unit; the orbit in mm in SI, else
    // the case's diameter unit.
    let units = &model.case.units;
    let (ss, sl) = plot_unit(model, Quantity::Pressure);
    let (ls, ll) = if units.is_si() {
        (1e3, "mm".to_string())
    } else {
        plot_unit(model, Quantity::Diameter)
    };
    let mut stress: Vec<Curve> = r
        .excitations
        .iter()
        .zip(harmonics)
        .enumerate()
        .map(|(i, (x, h))| {
            Curve::new(
                x.name.clone(),
                COLORS[i % COLORS.len()],
                along(&h.amplitudes.bending_stress, ss),
            )
        })
        .collect();
    stress.push(
        Curve::new(
            "summed",
            C_BLACK,
            along(&windows::summed_stress_at(r, w.speed_index), ss),
        )
        .width(1),
    );
    let lateral: Vec<Curve> = r
        .excitations
        .iter()
        .zip(harmonics)
        .enumerate()
        .map(|(i, (x, h))| {
            Curve::new(
                x.name.clone(),
                COLORS[i % COLORS.len()],
                along(&h.amplitudes.lateral, ls),
            )
        })
        .collect();
    let title = format!(
        "Stress along the string at {:.1} rpm ({})",
        w.speed_rpm, model.case.name
    );
    render(path, TALL, &title, |area| {
        md_panels(
            area,
            model,
            vec![
                (
                    format!(
                        "alternating bending stress, worst {} at MD {}",
                        units.display_fixed(Quantity::Pressure, w.stress_pa, 1),
                        units.display_fixed(Quantity::Depth, w.md, 1)
                    ),
                    format!("stress ({sl})"),
                    stress,
                ),
                (
                    "lateral amplitude (orbit's major semi-axis)".into(),
                    format!("amplitude ({ll})"),
                    lateral,
                ),
            ],
        )
    })
}
