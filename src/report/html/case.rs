//! The case section: what was analysed (the well and its sections, the string, loads,
//! fluid, lumped parts, settings), from the validated case and its mesh.

use super::format::{quantity, Quantity};
use super::markup::{facts, Table};
use crate::case::{ComponentKind, ConstraintAt};
use crate::Model;

/// The case section, with the well figure(s) already inlined in `figures`.
pub fn section(model: &Model, figures: &str) -> String {
    let u = &model.case.units;
    let case = &model.case;
    let mesh = &model.mesh;
    let bit = &mesh.nodes[mesh.bit_node];
    let max_dls = mesh
        .nodes
        .iter()
        .map(|n| model.well.dogleg_severity_at(n.md))
        .fold(0.0, f64::max);
    let max_inc = case
        .stations
        .iter()
        .map(|st| st.inc_deg)
        .fold(0.0, f64::max);
    let mut well = vec![
        ("Case", case.name.clone()),
        ("Case file", case.file.display().to_string()),
        (
            "Survey",
            format!(
                "{} stations to MD {}, largest inclination {max_inc:.1}°",
                case.stations.len(),
                quantity(u, Quantity::Depth, model.well.survey_end_md())
            ),
        ),
        (
            "Largest dogleg severity on the string",
            quantity(u, Quantity::DoglegSeverity, max_dls),
        ),
        (
            "String",
            format!(
                "{} long, BHA {}",
                quantity(u, Quantity::Length, mesh.string_length()),
                quantity(u, Quantity::Length, case.bha_length())
            ),
        ),
        (
            "Bit",
            format!(
                "MD {}, TVD {}",
                quantity(u, Quantity::Depth, bit.md),
                quantity(u, Quantity::Depth, bit.position[2])
            ),
        ),
        (
            "Mesh",
            format!(
                "{} nodes, {} elements, {} free dofs (half bandwidth {})",
                mesh.nodes.len(),
                mesh.elements.len(),
                model.dofs.free_count(),
                model.dofs.half_bandwidth
            ),
        ),
        (
            "Loads at the bit",
            format!(
                "WOB {}, TOB {}, gravity {}",
                quantity(u, Quantity::Force, case.loads.wob),
                quantity(u, Quantity::Torque, case.loads.tob),
                quantity(u, Quantity::Acceleration, case.loads.gravity)
            ),
        ),
        (
            "Fluid",
            match &case.fluid {
                Some(f) => format!(
                    "density {}, friction factor {}, kinematic viscosity {}",
                    quantity(u, Quantity::Density, f.density),
                    f.friction_factor,
                    quantity(u, Quantity::Viscosity, f.kinematic_viscosity)
                ),
                None => "none".into(),
            },
        ),
        (
            "Contact",
            if case.contact.enabled {
                format!(
                    "stiffness {}, regularization {}",
                    quantity(u, Quantity::Stiffness, case.contact.stiffness),
                    quantity(u, Quantity::InverseLength, case.contact.regularization)
                )
            } else {
                "off".into()
            },
        ),
        (
            "Rayleigh damping",
            format!(
                "c_M {} 1/s, c_K {} s",
                case.damping.mass, case.damping.stiffness
            ),
        ),
        (
            "Static settings",
            format!(
                "friction {}, tension stiffening {}, tolerance {:e}",
                on_off(case.statics.friction),
                on_off(case.statics.tension_stiffening),
                case.statics.tolerance
            ),
        ),
        ("Campbell settings", campbell_settings(model)),
    ];
    well.push(("Constraints", constraints(model)));

    let mut s = String::from("<section id=\"case\">\n<h2>The case</h2>\n");
    s.push_str(&facts(&well));
    s.push_str("<h3>Well sections (top down)</h3>\n");
    s.push_str(&sections_table(model).html());
    s.push_str("<h3>String (from the bit upward)</h3>\n");
    s.push_str(&string_table(model).html());
    let parts = parts_table(model);
    if !parts.is_empty() {
        s.push_str("<h3>Disks and supports</h3>\n");
        s.push_str(&parts.html());
    }
    s.push_str(figures);
    s.push_str("</section>\n");
    s
}

fn on_off(b: bool) -> &'static str {
    if b {
        "on"
    } else {
        "off"
    }
}

fn campbell_settings(model: &Model) -> String {
    let u = &model.case.units;
    let c = &model.case.campbell;
    let (lo, hi) = c
        .speeds_rpm
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let orders: Vec<String> = c.excitation_orders.iter().map(|o| o.to_string()).collect();
    format!(
        "{} speeds from {} to {}, {} basis modes, excitation orders {}",
        c.speeds_rpm.len(),
        quantity(u, Quantity::Speed, lo),
        quantity(u, Quantity::Speed, hi),
        c.modes,
        if orders.is_empty() {
            "none".into()
        } else {
            orders.join(", ")
        }
    )
}

fn constraints(model: &Model) -> String {
    let u = &model.case.units;
    let fixed: Vec<String> = (0..model.mesh.nodes.len())
        .filter_map(|k| {
            let names = model.dofs.constrained_names(k);
            (!names.is_empty()).then(|| {
                format!(
                    "node {k} (MD {}): {}",
                    quantity(u, Quantity::Depth, model.mesh.nodes[k].md),
                    names.join(" ")
                )
            })
        })
        .collect();
    if fixed.is_empty() {
        "none (held by supports only, or free)".into()
    } else {
        fixed.join("; ")
    }
}

/// Each well section with its depth range, diameter, friction and the clearance of the
/// nodes in it.
fn sections_table(model: &Model) -> Table {
    let u = &model.case.units;
    let mut t = Table::new(
        "data",
        &[
            "Section",
            "From MD",
            "To MD",
            "Diameter",
            "Friction",
            "Clearance on the string",
        ],
    );
    let mut top = 0.0;
    for (i, sec) in model.well.sections.iter().enumerate() {
        let (lo, hi, n) = model
            .mesh
            .nodes
            .iter()
            .filter(|n| n.section == i)
            .fold((f64::INFINITY, f64::NEG_INFINITY, 0), |(a, b, n), x| {
                (a.min(x.clearance), b.max(x.clearance), n + 1)
            });
        t.row(vec![
            sec.name.clone(),
            quantity(u, Quantity::Depth, top),
            quantity(u, Quantity::Depth, sec.bottom_md),
            quantity(u, Quantity::Diameter, sec.diameter),
            format!("{:.2}", sec.friction),
            if n == 0 {
                "no node of the string".into()
            } else {
                format!(
                    "{} to {}",
                    quantity(u, Quantity::Diameter, lo),
                    quantity(u, Quantity::Diameter, hi)
                )
            },
        ]);
        top = sec.bottom_md;
    }
    t
}

/// The components as the case lists them, with the drill pipe's joints as meshed.
fn string_table(model: &Model) -> Table {
    let u = &model.case.units;
    let mut t = Table::new(
        "data",
        &[
            "Type",
            "Name",
            "Count",
            "Length",
            "OD",
            "ID",
            "Elements",
            "Material",
            "Tool joint",
        ],
    );
    for (ci, c) in model.case.components.iter().enumerate() {
        let (elements, length) = model
            .mesh
            .elements
            .iter()
            .filter(|e| e.component == ci)
            .fold((0, 0.0), |(n, l), e| (n + 1, l + (e.md_bottom - e.md_top)));
        // Drill pipe is repeated up to the surface, the top joint cut to fit.
        let count = if c.kind == ComponentKind::DrillPipe {
            let whole = (length / c.length + 1e-6).floor();
            let top = length - whole * c.length;
            if top > 1e-4 {
                format!(
                    "{} joints (the top one cut to {})",
                    whole + 1.0,
                    quantity(u, Quantity::Length, top)
                )
            } else {
                format!("{whole} joints")
            }
        } else {
            c.count.to_string()
        };
        t.row(vec![
            c.kind.label().into(),
            c.name.clone(),
            count,
            quantity(u, Quantity::Length, c.length),
            quantity(u, Quantity::Diameter, c.od),
            quantity(u, Quantity::Diameter, c.id),
            elements.to_string(),
            c.material.name.clone(),
            match &c.tool_joint {
                Some(j) => format!(
                    "{} long, OD {}, ID {}",
                    quantity(u, Quantity::Length, j.length),
                    quantity(u, Quantity::Diameter, j.od),
                    quantity(u, Quantity::Diameter, j.id)
                ),
                None => "none".into(),
            },
        ]);
    }
    t
}

/// Lumped disks and supports, one row each.
fn parts_table(model: &Model) -> Table {
    let u = &model.case.units;
    let mut t = Table::new("data", &["Part", "Name", "At", "Properties"]);
    let at = |a: ConstraintAt| {
        let node = model.mesh.node_at(a);
        format!(
            "node {node}, MD {}",
            quantity(u, Quantity::Depth, model.mesh.nodes[node].md)
        )
    };
    for d in &model.case.disks {
        t.row(vec![
            "disk".into(),
            d.name.clone(),
            at(d.at),
            format!(
                "mass {}, Ip {}, Id {}",
                quantity(u, Quantity::Mass, d.mass),
                quantity(u, Quantity::Inertia, d.polar_inertia),
                quantity(u, Quantity::Inertia, d.diametral_inertia)
            ),
        ]);
    }
    for p in &model.case.supports {
        let k = p.lateral_stiffness;
        t.row(vec![
            "support".into(),
            p.name.clone(),
            at(p.at),
            format!(
                "kxx {}, kxy {}, kyx {}, kyy {}, axial {}, torsional {}",
                quantity(u, Quantity::Stiffness, k[0][0]),
                quantity(u, Quantity::Stiffness, k[0][1]),
                quantity(u, Quantity::Stiffness, k[1][0]),
                quantity(u, Quantity::Stiffness, k[1][1]),
                quantity(u, Quantity::Stiffness, p.axial_stiffness),
                quantity(u, Quantity::TorsionalStiffness, p.torsional_stiffness)
            ),
        ]);
    }
    t
}
