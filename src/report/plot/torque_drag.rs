//! Torque and drag figures (docs/torque-drag.md): tension and torque against MD per
//! operation, stiff string solid and soft string dashed, with the buckling limits and
//! the pipe's yield limits; and the broomstick plot, hook load against bit depth. Forces,
//! torques and depths in the case's units (kN, kN.m and m in SI).

use super::chart::{
    chart, curves_range, draw_curves, md_panels, padded, plot_unit, render, Axes, Curve, C_BLACK,
    C_BLUE, C_CYAN, C_GREEN, C_GREY, C_MAGENTA, C_ORANGE, C_RED, SIZE, TALL,
};
use super::PlotError;
use crate::case::units::Quantity;
use crate::torque_drag::broomstick::{Broomstick, OPERATIONS};
use crate::torque_drag::{limits, OperationTd};
use crate::Model;
use plotters::prelude::*;
use std::path::Path;

const OP_COLORS: [RGBColor; 6] = [C_BLUE, C_RED, C_GREEN, C_MAGENTA, C_CYAN, C_BLACK];

/// Tension and torque against MD for the operations: stiff solid, soft dashed; the
/// closed-form sinusoidal and helical buckling limits (as compressions) and the API RP 7G
/// tension and torsional yield limits of the pipe (under the first operation's torque and
/// tension) when the material gives `yield_strength`.
pub fn torque_drag_profiles(
    model: &Model,
    ops: &[OperationTd],
    buckling: Option<&crate::buckling::Buckling>,
    path: &Path,
) -> Result<(), PlotError> {
    let mesh = &model.mesh;
    let mid: Vec<f64> = mesh
        .elements
        .iter()
        .map(|e| 0.5 * (e.md_top + e.md_bottom))
        .collect();
    let series = |v: &[f64], scale: f64| -> Vec<(f64, f64)> {
        mid.iter().zip(v).map(|(&m, &x)| (m, x * scale)).collect()
    };
    let (fs, fl) = plot_unit(model, Quantity::Force);
    let (ts, tl) = plot_unit(model, Quantity::Torque);
    let mut force = Vec::new();
    let mut torque = Vec::new();
    for (k, op) in ops.iter().enumerate() {
        let color = OP_COLORS[k % OP_COLORS.len()];
        let name = op.operation.name();
        // Operations without torque (not rotating, no TOB) stay out of the torque panel.
        let twisted = op.soft.element_torque.iter().any(|&t| t != 0.0);
        match &op.stiff {
            Ok(s) => {
                force.push(Curve::new(name, color, series(&s.axial_force, fs)));
                if twisted {
                    torque.push(Curve::new(name, color, series(&s.torque, ts)));
                }
            }
            Err(_) => {
                force.push(Curve::new(
                    format!("{name} (stiff failed)"),
                    color,
                    Vec::new(),
                ));
            }
        }
        force.push(Curve::new("", color, series(&op.soft.element_tension, fs)).dashed());
        // Lock-up: a line across the operation's soft-string forces at the MD where the
        // load continuation stopped (its largest compression), labelled with that MD.
        if let Some(l) = &op.lock_up {
            let (lo, hi) = op
                .soft
                .element_tension
                .iter()
                .fold((0.0f64, 0.0f64), |(a, b), &f| {
                    (a.min(f * fs), b.max(f * fs))
                });
            let (ds, dl) = plot_unit(model, Quantity::Depth);
            force.push(
                Curve::new(
                    format!("{name}: lock-up at MD {:.0} {dl}", l.md * ds),
                    color,
                    vec![(l.md, lo), (l.md, hi)],
                )
                .width(3),
            );
        }
        if twisted {
            torque.push(Curve::new("", color, series(&op.soft.element_torque, ts)).dashed());
        }
    }
    // The limits of the pipe bodies only: a tool joint's own limits (larger OD, smaller
    // clearance) would draw a spike at every joint.
    let body = |e: usize| {
        let el = &mesh.elements[e];
        model
            .case
            .components
            .get(el.component)
            .is_some_and(|c| (2.0 * el.section.outer_radius - c.od).abs() < 1e-9)
    };
    if let Some(b) = buckling {
        let limit = |f: fn(&crate::buckling::ElementState) -> f64| -> Vec<(f64, f64)> {
            b.elements
                .iter()
                .filter(|e| f(e).is_finite() && body(e.element))
                .map(|e| (0.5 * (e.md_top + e.md_bottom), -f(e) * fs))
                .collect()
        };
        force.push(Curve::new("sinusoidal limit", C_ORANGE, limit(|e| e.f_sinusoidal)).width(1));
        force.push(Curve::new("helical limit", C_GREY, limit(|e| e.f_helical)).width(1));
    }
    // Yield limits under the first operation's loads (stiff, else soft).
    if let Some(first) = ops.first() {
        let (axial, tq): (&[f64], &[f64]) = match &first.stiff {
            Ok(s) => (&s.axial_force, &s.torque),
            Err(_) => (&first.soft.element_tension, &first.soft.element_torque),
        };
        let mut tension_limit = Vec::new();
        let mut torsion_limit = Vec::new();
        for (e, el) in mesh.elements.iter().enumerate() {
            // The pipe bodies (the weakest part; collars are far stronger).
            let pipe = matches!(
                el.kind,
                crate::case::ComponentKind::Pipe | crate::case::ComponentKind::DrillPipe
            );
            if !body(e) || !pipe {
                continue;
            }
            let Some(ym) = model
                .case
                .components
                .get(el.component)
                .and_then(|c| c.material.yield_strength)
            else {
                continue;
            };
            tension_limit.push((mid[e], limits::tension_yield(&el.section, ym, tq[e]) * fs));
            torsion_limit.push((
                mid[e],
                limits::torsional_yield(&el.section, ym, axial[e]) * ts,
            ));
        }
        if !tension_limit.is_empty() {
            force.push(
                Curve::new(
                    "pipe tension yield (API RP 7G)",
                    RGBColor(120, 60, 20),
                    tension_limit,
                )
                .width(1),
            );
            torque.push(
                Curve::new(
                    "pipe torsional yield (API RP 7G)",
                    RGBColor(120, 60, 20),
                    torsion_limit,
                )
                .width(1),
            );
        }
    }
    let title = format!(
        "Torque and drag ({}): stiff string solid, soft string dashed",
        model.case.name
    );
    render(path, TALL, &title, |area| {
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
                    "(b) Torque (resisting the rotation)".into(),
                    format!("torque ({tl})"),
                    torque,
                ),
            ],
        )
    })
}

/// The broomstick plot: hook load against bit depth (down), one colour per operation,
/// the shade darkening with the friction factor; soft string dashed, stiff solid (at its
/// depths); the rig readings as dots.
/// The rig floor's name of a broomstick operation.
fn rig_name(op: crate::case::Operation) -> &'static str {
    use crate::case::Operation::*;
    match op {
        TrippingOut => "pick-up",
        TrippingIn => "slack-off",
        RotatingOffBottom => "rotating off bottom",
        other => other.name(),
    }
}

pub fn broomstick(model: &Model, b: &Broomstick, path: &Path) -> Result<(), PlotError> {
    let factors = &model.case.td.friction_factors;
    let (fs, fl) = plot_unit(model, Quantity::Force);
    let (ds, dl) = plot_unit(model, Quantity::Depth);
    let mut curves = Vec::new();
    for (k, op) in OPERATIONS.iter().enumerate() {
        let base = OP_COLORS[k];
        for (i, &mu) in factors.iter().enumerate() {
            // Lighter for a small friction factor.
            let t = if factors.len() > 1 {
                0.55 * (1.0 - i as f64 / (factors.len() - 1) as f64)
            } else {
                0.0
            };
            let mix = |c: u8| (c as f64 + (255.0 - c as f64) * t).round() as u8;
            let color = RGBColor(mix(base.0), mix(base.1), mix(base.2));
            let pts = |stiff: bool| -> Vec<(f64, f64)> {
                b.points
                    .iter()
                    .filter(|p| p.operation == *op && p.friction_factor == mu)
                    .filter_map(|p| {
                        let h = if stiff { p.stiff? } else { p.soft };
                        // Depth down: the chart plots -y (`Axes::y_down`).
                        Some((h * fs, -p.bit_md * ds))
                    })
                    .collect()
            };
            let label = format!("{} mu {mu}", rig_name(*op));
            curves.push(Curve::new(label, color, pts(true)));
            curves.push(Curve::new("", color, pts(false)).dashed());
        }
    }
    if let Some(f) = &b.fit {
        let fitted: Vec<(f64, f64)> = b
            .fitted_curve
            .iter()
            .map(|&(md, h)| (h * fs, -md * ds))
            .collect();
        let label = format!(
            "fitted mu {:.3} ({}, soft string)",
            f.friction_factor,
            rig_name(f.operation)
        );
        curves.push(Curve::new(label, C_BLACK, fitted).width(3));
    }
    let readings: Vec<(f64, f64)> = model
        .case
        .td
        .hook_load_readings
        .iter()
        .map(|&(md, h)| (h * fs, -md * ds))
        .collect();
    let ((x0, x1), (y0, _)) = curves_range(&curves);
    let deepest = readings.iter().map(|r| -r.1).fold(-y0, f64::max);
    let x = padded(
        (
            x0.min(readings.iter().map(|r| r.0).fold(x0, f64::min)),
            x1.max(readings.iter().map(|r| r.0).fold(x1, f64::max)),
        ),
        0.04,
    );
    let y = (0.0, deepest * 1.02);
    let title = match &b.fit {
        Some(f) => format!(
            "Broomstick plot ({}): fitted friction factor {:.3} ({})",
            model.case.name,
            f.friction_factor,
            rig_name(f.operation)
        ),
        None => format!("Broomstick plot ({})", model.case.name),
    };
    let (x_desc, y_desc) = (format!("hook load ({fl})"), format!("bit MD ({dl})"));
    render(path, SIZE, &title, |area| {
        let axes = Axes {
            y_down: true,
            ..Axes::new(
                "stiff string solid, soft string dashed",
                &x_desc,
                &y_desc,
                x,
                y,
            )
        };
        let mut c = chart(area, &axes)?;
        draw_curves(&mut c, &curves)?;
        if !readings.is_empty() {
            c.draw_series(
                readings
                    .iter()
                    .map(|&(h, md)| Circle::new((h, md), 4, C_BLACK.filled())),
            )?
            .label("rig readings")
            .legend(|(x, y)| Circle::new((x + 12, y), 4, C_BLACK.filled()));
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(10)
            .label_font(("sans-serif", 15.0))
            .background_style(WHITE.mix(0.88))
            .border_style(RGBColor(140, 140, 140))
            .draw()?;
        Ok(())
    })
}
