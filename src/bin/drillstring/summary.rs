//! The terminal text of each command: the case check and the run summary.

use drillstring::case::units::{Quantity, UnitSystem};
use drillstring::case::ComponentKind;
use drillstring::{Model, Run};
use std::fmt::Write as _;
use std::path::Path;

/// What `check` prints: mesh, string, components, sections, clearances, constraints,
/// disks and supports, in the case's units (`[units]`).
pub fn check(model: &Model) -> String {
    let mut s = String::new();
    mesh_lines(model, &mut s);
    component_lines(model, &mut s);
    section_lines(model, &mut s);
    well_lines(model, &mut s);
    constraint_lines(model, &mut s);
    disk_lines(model, &mut s);
    support_lines(model, &mut s);
    s
}

/// The case, the mesh and the string.
fn mesh_lines(model: &Model, s: &mut String) {
    let mesh = &model.mesh;
    let u = &model.case.units;
    let depth = |x: f64, d: i32| u.fixed(Quantity::Depth, x, d);
    let _ = writeln!(
        s,
        "case       {}  ({})",
        model.case.name,
        model.case.file.display()
    );
    let _ = writeln!(
        s,
        "mesh       {} nodes, {} elements, {} dofs ({} free), half bandwidth {}",
        mesh.nodes.len(),
        mesh.elements.len(),
        mesh.dof_count(),
        model.dofs.free_count(),
        model.dofs.half_bandwidth
    );
    let _ = writeln!(
        s,
        "string     {}, BHA {}, bit at MD {}, TVD {}",
        depth(mesh.string_length(), 3),
        depth(model.case.bha_length(), 3),
        depth(mesh.nodes[mesh.bit_node].md, 3),
        depth(mesh.nodes[mesh.bit_node].position[2], 3)
    );
}

/// The components from the bit upward, drill pipe as joints.
fn component_lines(model: &Model, s: &mut String) {
    let mesh = &model.mesh;
    let u = &model.case.units;
    let depth = |x: f64, d: i32| u.fixed(Quantity::Depth, x, d);
    let dia = |x: f64| u.fixed(Quantity::Diameter, x, 4);
    let _ = writeln!(s, "components (from the bit upward):");
    for (ci, c) in model.case.components.iter().enumerate() {
        let (elements, length) = mesh
            .elements
            .iter()
            .filter(|e| e.component == ci)
            .fold((0, 0.0), |(n, l), e| (n + 1, l + (e.md_bottom - e.md_top)));
        // Drill pipe is repeated up to the surface, the top joint cut to fit.
        let joints = if c.kind == ComponentKind::DrillPipe {
            let whole = (length / c.length + 1e-6).floor();
            let top = length - whole * c.length;
            if top > 1e-4 {
                format!(
                    "{} joints ({} x {}, the top one cut to {})",
                    whole + 1.0,
                    whole,
                    depth(c.length, 3),
                    depth(top, 3)
                )
            } else {
                format!("{whole} joints x {}", depth(c.length, 3))
            }
        } else {
            format!("{} x {}", c.count, depth(c.length, 3))
        };
        let _ = writeln!(
            s,
            "  {:<11} {:<20} {joints}, OD {}, ID {}, {elements} elements",
            c.kind.label(),
            c.name,
            dia(c.od),
            dia(c.id),
        );
    }
}

/// The hole sections and the clearance of their nodes.
fn section_lines(model: &Model, s: &mut String) {
    let mesh = &model.mesh;
    let u = &model.case.units;
    let depth = |x: f64, d: i32| u.fixed(Quantity::Depth, x, d);
    let dia = |x: f64| u.fixed(Quantity::Diameter, x, 4);
    let _ = writeln!(s, "well sections (top down):");
    for (i, sec) in model.well.sections.iter().enumerate() {
        let clear: Vec<f64> = mesh
            .nodes
            .iter()
            .filter(|n| n.section == i)
            .map(|n| n.clearance)
            .collect();
        let (lo, hi) = clear
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
                (a.min(c), b.max(c))
            });
        let _ = writeln!(
            s,
            "  {:<12} to MD {:>10}, diameter {}, friction {:.2}, clearance {}",
            sec.name,
            depth(sec.bottom_md, 1),
            dia(sec.diameter),
            sec.friction,
            if clear.is_empty() {
                "(no node)".to_string()
            } else {
                let d = u.decimals(Quantity::Diameter, 4);
                format!(
                    "{:.d$} .. {}",
                    u.from_internal(Quantity::Diameter, lo),
                    dia(hi)
                )
            }
        );
    }
}

/// The clearance, the dogleg severity and the gauge nodes.
fn well_lines(model: &Model, s: &mut String) {
    let mesh = &model.mesh;
    let u = &model.case.units;
    let depth = |x: f64, d: i32| u.fixed(Quantity::Depth, x, d);
    let dia = |x: f64| u.fixed(Quantity::Diameter, x, 4);
    let (lo, hi) = mesh
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), n| {
            (a.min(n.clearance), b.max(n.clearance))
        });
    let _ = writeln!(s, "clearance  min {}, max {}", dia(lo), dia(hi));
    let max_dls = mesh
        .nodes
        .iter()
        .map(|n| model.well.dogleg_severity_at(n.md))
        .fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "well       max dogleg severity {}, survey to MD {}",
        u.fixed(Quantity::DoglegSeverity, max_dls, 2),
        depth(model.well.survey_end_md(), 1)
    );
    let gauges: Vec<String> = mesh
        .gauge_nodes
        .iter()
        .map(|&g| format!("node {g} (MD {})", depth(mesh.nodes[g].md, 2)))
        .collect();
    let _ = writeln!(
        s,
        "gauges     {}",
        if gauges.is_empty() {
            "none".to_string()
        } else {
            gauges.join(", ")
        }
    );
}

/// The constrained dofs of each node.
fn constraint_lines(model: &Model, s: &mut String) {
    let mesh = &model.mesh;
    let fixed: Vec<String> = (0..mesh.nodes.len())
        .filter_map(|k| {
            let names = model.dofs.constrained_names(k);
            (!names.is_empty()).then(|| format!("node {k}: {}", names.join(" ")))
        })
        .collect();
    let _ = writeln!(
        s,
        "constraints {}",
        if fixed.is_empty() {
            "none (held by supports only, or free)".to_string()
        } else {
            fixed.join("; ")
        }
    );
}

/// The lumped disks.
fn disk_lines(model: &Model, s: &mut String) {
    let mesh = &model.mesh;
    let u = &model.case.units;
    let depth = |x: f64, d: i32| u.fixed(Quantity::Depth, x, d);
    for d in &model.case.disks {
        let node = mesh.node_at(d.at);
        let _ = writeln!(
            s,
            "disk       '{}' at node {node} (MD {}): m {:.4}, Ip {:.4e}, Id {:.4e}",
            d.name,
            depth(mesh.nodes[node].md, 3),
            u.show(Quantity::Mass, d.mass),
            u.show(Quantity::Inertia, d.polar_inertia),
            u.show(Quantity::Inertia, d.diametral_inertia)
        );
    }
}

/// The lumped supports.
fn support_lines(model: &Model, s: &mut String) {
    let mesh = &model.mesh;
    let u = &model.case.units;
    let depth = |x: f64, d: i32| u.fixed(Quantity::Depth, x, d);
    for p in &model.case.supports {
        let node = mesh.node_at(p.at);
        let k = p.lateral_stiffness;
        let c = p.lateral_damping;
        let (ks, cs) = (u.scale(Quantity::Stiffness), u.scale(Quantity::Damping));
        let _ = writeln!(
            s,
            "support    '{}' at node {node} (MD {}): k [{:e} {:e}; {:e} {:e}] {}, kzz {:e}, ktorsion {:e}, c [{:e} {:e}; {:e} {:e}] {}, czz {:e}, ctorsion {:e}",
            p.name,
            depth(mesh.nodes[node].md, 3),
            k[0][0] * ks,
            k[0][1] * ks,
            k[1][0] * ks,
            k[1][1] * ks,
            u.label(Quantity::Stiffness),
            u.show(Quantity::Stiffness, p.axial_stiffness),
            u.show(Quantity::TorsionalStiffness, p.torsional_stiffness),
            c[0][0] * cs,
            c[0][1] * cs,
            c[1][0] * cs,
            c[1][1] * cs,
            u.label(Quantity::Damping),
            u.show(Quantity::Damping, p.axial_damping),
            u.show(Quantity::TorsionalDamping, p.torsional_damping)
        );
    }
}

/// What `static`, `modal` and `campbell` print: one line a stage, the warnings, the
/// time and where the files are.
pub fn run(run: &Run, dir: &Path) -> String {
    let mut s = String::new();
    let m = &run.model;
    let _ = writeln!(
        s,
        "{}: {} nodes, {} elements, {} free dofs",
        m.case.name,
        m.mesh.nodes.len(),
        m.mesh.elements.len(),
        m.dofs.free_count()
    );
    statics_lines(run, &mut s);
    torque_drag_lines(run, &mut s);
    basis_lines(run, &mut s);
    campbell_lines(run, &mut s);
    if let Some(r) = &run.response {
        let _ = writeln!(s, "forced response: {}", response_line(r, &m.case.units));
    }
    if let Some(sim) = &run.simulation {
        simulate_lines(sim, &m.case.units, &mut s);
    }
    for w in &run.warnings {
        let _ = writeln!(s, "warning: {}", w.show(&run.model.case.units));
    }
    let _ = writeln!(s, "time {:.3} s; files in {}", run.elapsed(), dir.display());
    s
}

/// The static solution, the buckling state and the speed-dependent loads.
fn statics_lines(run: &Run, s: &mut String) {
    let m = &run.model;
    if let Some(st) = &run.statics {
        let _ = writeln!(
            s,
            "static ({}{}): converged in {} iterations (residual {:.1e}); hook load {}, surface torque {}, {} nodes in contact, max penetration {:.2e}",
            if !run.model.case.contact.enabled {
                "no contact"
            } else if st.friction {
                "with friction"
            } else {
                "no friction"
            },
            // The operation when it is not the paper's (rotating on bottom).
            match run.model.case.statics.operation {
                drillstring::case::Operation::RotatingOnBottom => String::new(),
                op => format!(", {}", op.name()),
            },
            st.iterations,
            st.residual,
            force(&m.case.units, st.hook_load),
            torque(&m.case.units, st.surface_torque),
            st.contact_count(),
            m.case.units.show(Quantity::Diameter, st.max_penetration)
        );
    }
    if let Some(b) = &run.buckling {
        let _ = writeln!(s, "buckling: {}", buckling_line(b, &m.case.units));
    }
    if let (Some(first), Some(last)) = (run.load_knots.first(), run.load_knots.last()) {
        // Speed-dependent loads: the static line above is the first knot's.
        let distinct = run.load_knots.iter().map(|k| k.distinct).max().unwrap_or(0) + 1;
        let _ = writeln!(
            s,
            "speed-dependent loads: {} knots from {} to {} rpm, {distinct} static solve(s) (the static results above are at {} rpm; loads.csv)",
            run.load_knots.len(),
            first.rpm,
            last.rpm,
            first.rpm
        );
    }
}

/// Each rig operation's hook load and surface torque, stiff and soft string.
fn torque_drag_lines(run: &Run, s: &mut String) {
    let m = &run.model;
    if let Some(ops) = &run.torque_drag {
        for op in ops {
            let u = &m.case.units;
            let stiff = match &op.stiff {
                Ok(st) => format!(
                    "hook load {}, surface torque {}",
                    force(u, st.hook_load),
                    torque(u, st.surface_torque)
                ),
                Err(_) => "stiff string failed (see warnings)".to_string(),
            };
            let _ = writeln!(
                s,
                "td {:<24} {stiff}; soft string {}, {}",
                op.operation.name(),
                force(u, op.soft.hook_load),
                torque(u, op.soft.surface_torque)
            );
        }
    }
}

/// The modal basis and its rigid-body modes.
fn basis_lines(run: &Run, s: &mut String) {
    if let Some(b) = &run.basis {
        let f = b.frequencies_hz();
        let _ = writeln!(
            s,
            "modal basis: {} modes, {:.4} .. {:.4} Hz at rest (Sturm check: {} eigenvalues below {:.4e})",
            b.len(),
            f.first().copied().unwrap_or(0.0),
            f.last().copied().unwrap_or(0.0),
            b.sturm.1,
            b.sturm.0
        );
        let rigid: Vec<&str> = b.rigid_kinds().iter().map(|k| k.letter()).collect();
        if !rigid.is_empty() {
            let _ = writeln!(
                s,
                "rigid-body modes: {} at 0 Hz ({}), nothing holds them; kept out of the critical speeds and instability ranges",
                rigid.len(),
                rigid.join(", ")
            );
        }
    }
}

/// The critical speeds and the instability ranges.
fn campbell_lines(run: &Run, s: &mut String) {
    if let Some(c) = &run.campbell {
        let lowest = first_of(
            c.critical_speeds.iter().map(|x| {
                format!(
                    "{:.1} rpm ({} track {}, order {})",
                    x.speed_rpm,
                    x.kind.letter(),
                    x.track,
                    x.order
                )
            }),
            5,
            "in all",
        );
        let _ = writeln!(
            s,
            "critical speeds: {}",
            if lowest.is_empty() {
                "none in the range".into()
            } else {
                lowest
            }
        );
        if c.instabilities.is_empty() {
            let _ = writeln!(s, "stability: stable over the whole speed range");
        } else {
            let ranges = first_of(
                c.instabilities.iter().zip(&c.severity).map(|(r, sev)| {
                    let severity = match sev {
                        Some(v) => format!(
                            ", alpha up to {:.3} 1/s at {:.1} rpm (e-folding {:.3} s{})",
                            v.max_growth_rate,
                            v.at_rpm,
                            v.efolding_time_s,
                            match v.growth_per_revolution {
                                Some(g) => format!(", {g:.3} per revolution"),
                                None => String::new(),
                            }
                        ),
                        None => ", between two grid speeds".into(),
                    };
                    format!(
                        "track {} ({}) {:.1}-{:.1} rpm{severity}",
                        r.track,
                        r.kind.letter(),
                        r.from_rpm,
                        r.to_rpm
                    )
                }),
                6,
                "ranges",
            );
            let _ = writeln!(
                s,
                "UNSTABLE from {} rpm: {ranges}",
                onset_text(c.instability_onset_rpm().unwrap_or(f64::NAN))
            );
        }
    }
}

/// The first `limit` items joined by commas, then " ... (N <what>)" when there are more.
fn first_of(items: impl ExactSizeIterator<Item = String>, limit: usize, what: &str) -> String {
    let total = items.len();
    let head: Vec<String> = items.take(limit).collect();
    if total > limit {
        format!("{} ... ({total} {what})", head.join(", "))
    } else {
        head.join(", ")
    }
}

/// A force in the case's units: kN in SI (one decimal), else its force unit.
fn force(u: &UnitSystem, x: f64) -> String {
    if u.is_si() {
        // + 0.0 turns a -0.0 of a weightless case into 0.0.
        format!("{:.1} kN", x / 1e3 + 0.0)
    } else {
        u.fixed(Quantity::Force, x, -2)
    }
}

/// A torque in the case's units: kN.m in SI (two decimals), else its torque unit.
fn torque(u: &UnitSystem, x: f64) -> String {
    if u.is_si() {
        format!("{:.2} kN.m", x / 1e3 + 0.0)
    } else {
        u.fixed(Quantity::Torque, x, -1)
    }
}

/// The critical WOB and the stability of the static equilibrium, in one line.
pub fn buckling_line(b: &drillstring::buckling::Buckling, u: &UnitSystem) -> String {
    let critical = match (b.critical.value, &b.critical.reason) {
        (Some(v), _) => format!(
            "critical WOB {}{}",
            force(u, v),
            b.critical
                .mode_md
                .map(|md| format!(
                    " (first mode largest near MD {})",
                    u.fixed(Quantity::Depth, md, 1)
                ))
                .unwrap_or_default()
        ),
        (None, Some(reason)) => format!("critical WOB: none ({reason})"),
        (None, None) => "critical WOB: none".into(),
    };
    let state = if b.buckled {
        "BUCKLED (solved in contact with the wall)"
    } else if b.unstable {
        "BUCKLED (the straight equilibrium is unstable)"
    } else if b.negative.is_none() {
        "stability not determined"
    } else {
        "stable"
    };
    format!("{critical}; static equilibrium {state}")
}

/// An onset speed to one decimal, or to three significant digits below 1 rpm, so that an
/// onset just above rest (0.018 rpm) does not read as "from 0.0 rpm", which would say the
/// string is unstable at rest.
fn onset_text(rpm: f64) -> String {
    if rpm == 0.0 || rpm.abs() >= 1.0 || !rpm.is_finite() {
        format!("{rpm:.1}")
    } else {
        let digits = (2.0 - rpm.abs().log10().floor()).clamp(1.0, 12.0) as usize;
        format!("{rpm:.digits$}")
    }
}

/// The broomstick lines: its size, the stiff solves' cost and the fitted friction factor,
/// in the case's units `u`.
pub fn broomstick(b: &drillstring::torque_drag::broomstick::Broomstick, u: &UnitSystem) -> String {
    let mut s = String::new();
    let mut depths: Vec<f64> = b.points.iter().map(|p| p.bit_md).collect();
    depths.sort_by(f64::total_cmp);
    depths.dedup();
    let _ = writeln!(
        s,
        "broomstick: {} bit depths ({} to {}){}, {} stiff-string solves in {:.1} s{}",
        depths.len(),
        u.display_fixed(Quantity::Depth, depths.first().copied().unwrap_or(0.0), 0),
        u.display_fixed(Quantity::Depth, depths.last().copied().unwrap_or(0.0), 0),
        match b.dropped.len() {
            0 => String::new(),
            n => format!(
                "; {n} dropped ({}: see warnings)",
                b.dropped
                    .iter()
                    .map(|d| u.display_fixed(Quantity::Depth, d.0, 1))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
        b.stiff_solves,
        b.stiff_seconds,
        match b.failures.len() {
            0 => String::new(),
            n => format!(", {n} failed (see warnings)"),
        }
    );
    if let Some(f) = &b.fit {
        let _ = writeln!(
            s,
            "friction factor fitted to {} {} readings: {:.3} (soft string, RMS misfit {})",
            f.readings,
            f.operation.name(),
            f.friction_factor,
            force(u, f.rms)
        );
    }
    if let Some(f) = &b.stiff_fit {
        let _ = writeln!(
            s,
            "friction factor fitted on the stiff string: {:.3} (interpolated between the computed curves, RMS misfit {})",
            f.friction_factor,
            force(u, f.rms)
        );
    }
    s
}

/// The worst stress and the safe windows of the forced response, in one line, in the
/// case's units `u` (MPa and m in SI).
pub fn response_line(r: &drillstring::response::Response, u: &UnitSystem) -> String {
    let worst = match r.worst {
        Some(w) => format!(
            "worst alternating stress {} at {:.1} rpm, MD {}",
            u.display_fixed(Quantity::Pressure, w.stress_pa, 1),
            w.speed_rpm,
            u.display_fixed(Quantity::Depth, w.md, 1)
        ),
        None => "no excitation".into(),
    };
    let windows = if r.safe_windows.is_empty() {
        "no safe speed".to_string()
    } else {
        first_of(
            r.safe_windows
                .iter()
                .map(|(a, b)| format!("{a:.1}-{b:.1} rpm")),
            6,
            "windows",
        )
    };
    let count =
        |f: fn(&drillstring::response::Reasons) -> bool| r.reasons.iter().filter(|x| f(x)).count();
    let excluded = format!(
        "speeds excluded by stress {}, growth {}, resonance {} of {}",
        count(|x| x.stress),
        count(|x| x.growth),
        count(|x| x.resonance),
        r.speeds_rpm.len()
    );
    format!(
        "{} excitation(s), {} model; {worst}; safe below {}: {windows}; {excluded}",
        r.excitations.len(),
        match r.model {
            drillstring::case::ResponseModel::Full => "full",
            drillstring::case::ResponseModel::Reduced => "reduced",
        },
        u.display_fixed(Quantity::Pressure, r.stress_limit, 1)
    )
}

/// The time-domain run: steps, speed, the largest forces and stresses, the whirl at
/// each probe.
fn simulate_lines(sim: &drillstring::dynamics::Simulation, units: &UnitSystem, s: &mut String) {
    let duration = sim.time.last().copied().unwrap_or(0.0);
    let _ = writeln!(
        s,
        "simulate: {duration:.3} s in {} steps ({} Newton iterations, {} factorizations, {} halvings), {:.2} s wall, real-time factor {:.2}",
        sim.steps,
        sim.newton_iterations,
        sim.factorizations,
        sim.halvings,
        sim.wall_seconds,
        sim.real_time_factor
    );
    let _ = writeln!(
        s,
        "simulate: max contact force {}, max bending stress {:.1}, alternating bending stress {:.2} (last 10 %)",
        force(units, sim.max_contact_force),
        units.show(Quantity::Pressure, sim.max_bending_stress),
        units.show(Quantity::Pressure, sim.alternating_bending_stress)
    );
    let m = &sim.stick_slip;
    let period = m
        .period_s
        .map_or("no oscillation".to_string(), |p| format!("period {p:.3} s"));
    let _ = writeln!(
        s,
        "simulate: stick-slip {} (severity {:.3}, {period}), surface torque swing {:.2} (from {:.2} s)",
        if m.stick_slip { "yes" } else { "no" },
        m.severity,
        units.show(Quantity::Torque, m.surface_torque_swing),
        m.window_start
    );
    if let Some(rop) = m.mean_rop {
        let bounce = m
            .bit_bounce_frequency_hz
            .map_or(String::new(), |f| format!(" at {f:.3} Hz"));
        let mse = m.mse.map_or("none".to_string(), |e| {
            format!("{:.4}", units.show(Quantity::Pressure, e))
        });
        let _ = writeln!(
            s,
            "simulate: bit bounce {}{bounce}, mean ROP {:.5} ({:.2} m/h), MSE {mse}",
            if m.bit_bounce { "yes" } else { "no" },
            units.show(Quantity::AxialSpeed, rop),
            rop * 3600.0
        );
    }
    // The first probes one a line (from the top), then the count of each kind.
    const LISTED: usize = 8;
    for w in sim.whirl.iter().take(LISTED) {
        let _ = writeln!(
            s,
            "  whirl at MD {:.2}: {} ({:.3} Hz)",
            units.show(Quantity::Depth, w.md),
            w.kind.name(),
            w.frequency_hz
        );
    }
    if sim.whirl.len() > LISTED {
        use drillstring::dynamics::probes::WhirlKind;
        let count = |k: WhirlKind| sim.whirl.iter().filter(|w| w.kind == k).count();
        let _ = writeln!(
            s,
            "  whirl at all {} probes: {} none, {} forward, {} backward, {} chaotic (summary.json)",
            sim.whirl.len(),
            count(WhirlKind::None),
            count(WhirlKind::Forward),
            count(WhirlKind::Backward),
            count(WhirlKind::Chaotic)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::onset_text;

    #[test]
    fn an_onset_near_rest_keeps_its_digits() {
        assert_eq!(onset_text(0.017927), "0.0179");
        assert_eq!(onset_text(0.5), "0.500");
        assert_eq!(onset_text(0.0), "0.0");
        assert_eq!(onset_text(101.5), "101.5");
        assert_eq!(onset_text(3.368513), "3.4");
    }
}
