//! Output files: CSV tables and `summary.json` (the contract of `CASE_FORMAT.md`).
//!
//! Numbers are written with Rust's shortest round-trip formatting, so the same case gives
//! the same bytes on every run.

pub mod plot;

use crate::campbell::Campbell;
use crate::modal::basis::ModalBasis;
use crate::statics::StaticSolution;
use crate::Model;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot write: {message}")]
pub struct OutputError {
    pub path: PathBuf,
    pub message: String,
}

/// Writes `text` to `dir/name`.
pub fn write_file(dir: &Path, name: &str, text: &str) -> Result<PathBuf, OutputError> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| OutputError {
        path: path.clone(),
        message: e.to_string(),
    })?;
    Ok(path)
}

/// Creates the output directory.
pub fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })
}

fn table(header: &str, rows: impl Iterator<Item = String>) -> String {
    let mut s = String::with_capacity(1 << 16);
    s.push_str(header);
    s.push('\n');
    for r in rows {
        s.push_str(&r);
        s.push('\n');
    }
    s
}

/// `mesh_nodes.csv`: node positions and clearances (plus inclination, azimuth, DLS).
pub fn mesh_nodes_csv(model: &Model) -> String {
    table(
        "node,md,north,east,tvd,outer_diameter,hole_diameter,clearance,inclination_deg,azimuth_deg,dls_deg_per_30m,section",
        model.mesh.nodes.iter().enumerate().map(|(k, n)| {
            let (inc, azi) = model.well.angles_at(n.md);
            format!(
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                k,
                n.md,
                n.position[0],
                n.position[1],
                n.position[2],
                2.0 * n.outer_radius,
                2.0 * n.hole_radius,
                n.clearance,
                inc,
                azi,
                model.well.dogleg_severity_at(n.md),
                csv_text(&model.well.sections[n.section].name)
            )
        }),
    )
}

fn csv_text(s: &str) -> String {
    if s.contains(',') || s.contains('"') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `static_nodes.csv`.
pub fn static_nodes_csv(model: &Model, st: &StaticSolution) -> String {
    table(
        "node,md,u,v,w,rx,ry,rz,gap,normal_force,friction_force,friction_torque,in_contact",
        model.mesh.nodes.iter().enumerate().map(|(k, n)| {
            let d = &st.displacements[6 * k..6 * k + 6];
            let c = &st.contacts[k];
            let gap = if st.contact_candidates[k] {
                c.gap
            } else {
                (d[0] * d[0] + d[1] * d[1]).sqrt() - n.clearance
            };
            format!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{}",
                k,
                n.md,
                d[0],
                d[1],
                d[2],
                d[3],
                d[4],
                d[5],
                gap,
                c.normal_force,
                c.friction_force,
                c.friction_torque,
                u8::from(st.contact_candidates[k] && c.gap > 0.0)
            )
        }),
    )
}

/// `static_elements.csv`.
pub fn static_elements_csv(model: &Model, st: &StaticSolution) -> String {
    table(
        "element,md_top,md_bottom,axial_force,torque",
        model.mesh.elements.iter().enumerate().map(|(e, el)| {
            format!(
                "{},{},{},{},{}",
                e, el.md_top, el.md_bottom, st.axial_force[e], st.torque[e]
            )
        }),
    )
}

/// `modes.csv`: the basis modes at rest, the rigid-body modes first.
pub fn modes_csv(basis: &ModalBasis) -> String {
    let rigid = basis.rigid_modes.iter().map(|r| (0.0, &r.kind, true));
    let frequencies = basis.frequencies_hz();
    let others = frequencies
        .iter()
        .zip(&basis.kinds)
        .zip(&basis.rigid)
        .map(|((&f, k), &r)| (f, k, r));
    table(
        "mode,frequency_hz,kind,n_f,n_t,n_l,rigid",
        rigid.chain(others).enumerate().map(|(m, (f, k, r))| {
            format!(
                "{},{},{},{},{},{},{}",
                m + 1,
                f,
                k.kind.letter(),
                k.n_f,
                k.n_t,
                k.n_l,
                u8::from(r)
            )
        }),
    )
}

/// `campbell.csv`: every track at every speed.
pub fn campbell_csv(c: &Campbell) -> String {
    let mut s = String::from(
        "speed_rpm,track,frequency_hz,growth_rate,damping_ratio,kind,stable,n_f,n_t,n_l,rigid\n",
    );
    for sp in &c.speeds {
        for (t, m) in sp.modes.iter().enumerate() {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                sp.speed_rpm,
                t,
                m.frequency_hz,
                m.growth_rate,
                m.damping_ratio,
                m.kind.kind.letter(),
                u8::from(m.stable()),
                m.kind.n_f,
                m.kind.n_t,
                m.kind.n_l,
                u8::from(m.rigid)
            );
        }
    }
    s
}

/// `critical_speeds.csv`.
pub fn critical_speeds_csv(c: &Campbell) -> String {
    table(
        "track,order,speed_rpm,frequency_hz,kind",
        c.critical_speeds.iter().map(|x| {
            format!(
                "{},{},{},{},{}",
                x.track,
                x.order,
                x.speed_rpm,
                x.frequency_hz,
                x.kind.letter()
            )
        }),
    )
}

/// `instability.csv`.
pub fn instability_csv(c: &Campbell) -> String {
    table(
        "track,kind,from_rpm,to_rpm",
        c.instabilities.iter().map(|x| {
            format!(
                "{},{},{},{}",
                x.track,
                x.kind.letter(),
                x.from_rpm,
                x.to_rpm
            )
        }),
    )
}

/// Everything `summary.json` may hold; stages not run stay `None`.
#[derive(Debug, Default)]
pub struct Summary<'a> {
    pub model: Option<&'a Model>,
    pub statics: Option<&'a StaticSolution>,
    pub basis: Option<&'a ModalBasis>,
    pub campbell: Option<&'a Campbell>,
    pub timings: Vec<(&'static str, f64)>,
    pub warnings: Vec<String>,
}

/// `summary.json`.
pub fn summary_json(s: &Summary) -> String {
    use serde_json::{json, Map, Value};
    let mut out = Map::new();
    if let Some(model) = s.model {
        out.insert("case".into(), json!(model.case.name));
        out.insert("nodes".into(), json!(model.mesh.nodes.len()));
        out.insert("elements".into(), json!(model.mesh.elements.len()));
        out.insert("dofs".into(), json!(model.dofs.free_count()));
        out.insert("string_length_m".into(), json!(model.mesh.string_length()));
        out.insert("bha_length_m".into(), json!(model.case.bha_length()));
    }
    if let Some(st) = s.statics {
        out.insert("hook_load".into(), json!(st.hook_load));
        out.insert("surface_torque".into(), json!(st.surface_torque));
        out.insert("static_iterations".into(), json!(st.iterations));
        out.insert("static_residual".into(), json!(st.residual));
        out.insert("contact_nodes".into(), json!(st.contact_count()));
        out.insert("max_penetration_m".into(), json!(st.max_penetration));
        out.insert("static_friction".into(), json!(st.friction));
        out.insert("lambda_stages".into(), json!(st.lambda_stages));
    }
    if let Some(b) = s.basis {
        out.insert("basis_modes".into(), json!(b.len()));
        out.insert("basis_modes_requested".into(), json!(b.requested));
        out.insert("basis_frequencies_hz".into(), json!(b.frequencies_hz()));
        out.insert(
            "basis_sturm_check".into(),
            json!({"shift": b.sturm.0, "eigenvalues_below": b.sturm.1}),
        );
        out.insert("basis_max_residual".into(), json!(b.max_residual));
    }
    if let Some(c) = s.campbell {
        out.insert(
            "instability_onset_rpm".into(),
            match c.instability_onset_rpm() {
                Some(v) => json!(v),
                None => Value::Null,
            },
        );
        out.insert("tracks".into(), json!(c.track_count()));
        out.insert("speeds".into(), json!(c.speeds.len()));
        out.insert("critical_speeds".into(), json!(c.critical_speeds.len()));
        out.insert("unstable_ranges".into(), json!(c.instabilities.len()));
        out.insert("buckled_at_rest".into(), json!(c.buckled_at_rest));
    } else if s.basis.is_some() {
        out.insert("instability_onset_rpm".into(), Value::Null);
    }
    let mut timings = Map::new();
    for (k, v) in &s.timings {
        timings.insert((*k).to_string(), json!(v));
    }
    out.insert("timings_s".into(), Value::Object(timings));
    out.insert("warnings".into(), json!(s.warnings));
    let mut text = serde_json::to_string_pretty(&Value::Object(out)).unwrap_or_default();
    text.push('\n');
    text
}
