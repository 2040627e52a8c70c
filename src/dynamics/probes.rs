//! Where the results of a run are read and what they say: the probes (default: the
//! bit, each stabilizer, the middle of each free span of the statics), the time series
//! at the top and the bit, the bending moments and stresses along the string, and the
//! kind of whirl at each probe.
//!
//! - Positions are static plus dynamic, in the hole's frame: x towards the high side
//!   (the nodal x axis in a vertical hole), y = z × x about the downhole axis.
//! - The bending moment at a node is the mean of the end moments of the two elements
//!   meeting there (`K_a,e q_e`, static part with the statics' axis-following torsion,
//!   dynamic part with the full frame coupling), as the forced response's recovery;
//!   the stress is `|M| R / I` with the larger `R / I` of those elements.
//! - Whirl, over the last half of the run: the angle of the probe about its mean
//!   position, unwrapped; `none` when the motion's rms radius is below 1e-6 of the
//!   clearance (1 mm at least) or nearly planar (the orbit's roundness
//!   `kappa = 2 A / (r_rms² Theta)`, A the area swept about the mean and Theta the angle
//!   turned, is `2ab/(a² + b²)` for an ellipse of semi-axes a, b: 1 for a circle, 0 for a
//!   line; `none` below 0.2, b/a < 0.1), `forward` / `backward` when at least 80 % of
//!   the sampled increments of the angle turn the same way (positive: with the
//!   rotation), `chaotic` otherwise; the frequency is the mean angular velocity over
//!   2 pi, signed.

use crate::case::SimulateSettings;
use crate::fe::assembly::{self, Coupling};
use crate::fe::element::{self, Mat12};
use crate::linalg::band::BandMatrix;
use crate::linalg::vec3;
use crate::statics::StaticSolution;
use crate::Model;

use super::wall::WallState;
use super::Simulation;

/// The kind of a probe's whirl.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WhirlKind {
    None,
    Forward,
    Backward,
    Chaotic,
}

impl WhirlKind {
    pub fn name(self) -> &'static str {
        match self {
            WhirlKind::None => "none",
            WhirlKind::Forward => "forward",
            WhirlKind::Backward => "backward",
            WhirlKind::Chaotic => "chaotic",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Whirl {
    pub md: f64,
    pub kind: WhirlKind,
    /// Hz, signed (negative: backward); 0 for `none`.
    pub frequency_hz: f64,
}

/// One probe's rows (at the output times).
#[derive(Debug, Clone, Default)]
pub struct ProbeSeries {
    pub md: f64,
    pub node: usize,
    /// m, hole frame (x to the high side).
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub radius: Vec<f64>,
    /// N.
    pub contact_force: Vec<f64>,
    /// N·m.
    pub bending_moment: Vec<f64>,
    /// Pa.
    pub bending_stress: Vec<f64>,
}

/// Along the string, every node.
#[derive(Debug, Clone, Default)]
pub struct Envelope {
    pub md: Vec<f64>,
    /// N, over every step.
    pub max_contact_force: Vec<f64>,
    /// Pa, over the output times.
    pub max_bending_stress: Vec<f64>,
    /// Pa: half the range over the last 10 % of the run.
    pub alternating_bending_stress: Vec<f64>,
}

pub struct Counters {
    pub steps: usize,
    pub newton_iterations: usize,
    pub factorizations: usize,
    pub halvings: usize,
    pub wall_seconds: f64,
    pub real_time_factor: f64,
}

/// The high-side direction of the hole at `node`, in the node's frame: `(x, y, 0)`.
pub fn high_side(model: &Model, node: usize) -> [f64; 3] {
    let f = &model.mesh.node_frames[node];
    let up = [0.0, 0.0, -1.0];
    let (hx, hy) = (vec3::dot(f[0], up), vec3::dot(f[1], up));
    let n = hx.hypot(hy);
    if n < 1e-9 {
        [1.0, 0.0, 0.0]
    } else {
        [hx / n, hy / n, 0.0]
    }
}

/// The default probes: the bit, each stabilizer's gauge node, and the middle node of
/// each free span between nodes held laterally (constrained or in contact) in the statics.
pub fn default_probe_nodes(model: &Model, statics: &StaticSolution) -> Vec<usize> {
    let mesh = &model.mesh;
    let mut nodes = vec![mesh.bit_node];
    nodes.extend(mesh.gauge_nodes.iter().copied());
    let held: Vec<usize> = (0..mesh.nodes.len())
        .filter(|&k| {
            !(model.dofs.is_free(k, 0) && model.dofs.is_free(k, 1))
                || (statics.contact_candidates[k] && statics.contacts[k].gap > 0.0)
        })
        .collect();
    for w in held.windows(2) {
        if w[1] > w[0] + 1 {
            nodes.push((w[0] + w[1]) / 2);
        }
    }
    nodes.sort_unstable();
    nodes.dedup();
    nodes
}

/// What a run keeps as it goes.
pub struct Recorder {
    probes: Vec<ProbeSeries>,
    /// The hole frame of each probe (high side in nodal coordinates).
    probe_frames: Vec<[f64; 2]>,
    static_full: Vec<f64>,
    /// Each element's `K_a` (element frame) and its static dofs (element frame).
    stiffness: Vec<Mat12>,
    static_dofs: Vec<[f64; 12]>,
    /// Each element's top-node rotation (element ← nodal).
    top_rotation: Vec<[[f64; 3]; 3]>,
    section_modulus_inverse: Vec<f64>,
    /// Wall index of each node (`None`: cannot touch).
    wall_index: Vec<Option<usize>>,
    statics_surface_torque: f64,
    statics_hook_load: f64,
    tob: f64,
    wob: f64,
    window_start: f64,
    out: Simulation,
    stress_min: Vec<f64>,
    stress_max: Vec<f64>,
    duration: f64,
}

impl Recorder {
    pub fn new(model: &Model, statics: &StaticSolution, settings: &SimulateSettings) -> Recorder {
        let mesh = &model.mesh;
        let nodes: Vec<usize> = if settings.probes.is_empty() {
            default_probe_nodes(model, statics)
        } else {
            settings
                .probes
                .iter()
                .map(|&md| mesh.node_nearest(md))
                .collect()
        };
        let probes: Vec<ProbeSeries> = nodes
            .iter()
            .map(|&k| ProbeSeries {
                md: mesh.nodes[k].md,
                node: k,
                ..ProbeSeries::default()
            })
            .collect();
        let probe_frames = nodes
            .iter()
            .map(|&k| {
                let h = high_side(model, k);
                [h[0], h[1]]
            })
            .collect();
        let stiffness: Vec<Mat12> = mesh
            .elements
            .iter()
            .map(|el| element::stiffness(&el.section, el.length))
            .collect();
        let static_dofs = (0..mesh.elements.len())
            .map(|e| {
                assembly::element_dofs(
                    mesh,
                    e,
                    Coupling::AxisFollowingTorsion,
                    &statics.displacements,
                )
            })
            .collect();
        let top_rotation = (0..mesh.elements.len())
            .map(|e| {
                let t = assembly::element_transform(mesh, e, Coupling::Full);
                let mut r = [[0.0; 3]; 3];
                for i in 0..3 {
                    for j in 0..3 {
                        r[i][j] = t[3 + i][3 + j];
                    }
                }
                r
            })
            .collect();
        let mut section_modulus_inverse = vec![0.0f64; mesh.nodes.len()];
        for el in &mesh.elements {
            let r = el.section.outer_radius / el.section.inertia;
            for node in [el.top, el.bottom] {
                section_modulus_inverse[node] = section_modulus_inverse[node].max(r);
            }
        }
        let mut wall_index = vec![None; mesh.nodes.len()];
        let mut w = 0;
        for (k, slot) in wall_index.iter_mut().enumerate() {
            if statics.contact_candidates[k] {
                *slot = Some(w);
                w += 1;
            }
        }
        let count = mesh.nodes.len();
        Recorder {
            probes,
            probe_frames,
            static_full: statics.displacements.clone(),
            stiffness,
            static_dofs,
            top_rotation,
            section_modulus_inverse,
            wall_index,
            statics_surface_torque: statics.surface_torque,
            statics_hook_load: statics.hook_load,
            tob: model.case.loads.tob,
            wob: model.case.loads.wob,
            window_start: 0.9 * settings.duration,
            out: Simulation {
                time: Vec::new(),
                top_rpm: Vec::new(),
                bit_rpm: Vec::new(),
                surface_torque: Vec::new(),
                bit_torque: Vec::new(),
                hook_load: Vec::new(),
                wob: Vec::new(),
                energy: Vec::new(),
                bit_position: Vec::new(),
                bit_on_bottom: Vec::new(),
                stick_slip: super::measures::StickSlip::default(),
                probes: Vec::new(),
                whirl: Vec::new(),
                max_contact_force: 0.0,
                max_bending_stress: 0.0,
                alternating_bending_stress: 0.0,
                envelope: Envelope {
                    md: mesh.nodes.iter().map(|n| n.md).collect(),
                    max_contact_force: vec![0.0; count],
                    max_bending_stress: vec![0.0; count],
                    alternating_bending_stress: vec![0.0; count],
                },
                steps: 0,
                newton_iterations: 0,
                factorizations: 0,
                halvings: 0,
                wall_seconds: 0.0,
                real_time_factor: 0.0,
            },
            stress_min: vec![f64::INFINITY; count],
            stress_max: vec![f64::NEG_INFINITY; count],
            duration: settings.duration,
        }
    }

    /// The largest contact forces, at every accepted step.
    pub fn track(&mut self, state: &WallState) {
        for (k, w) in self.wall_index.iter().enumerate() {
            if let Some(w) = w {
                let f = state.normal.get(*w).copied().unwrap_or(0.0);
                let e = &mut self.out.envelope.max_contact_force[k];
                *e = e.max(f);
            }
        }
    }

    /// One output row at time `t`.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        model: &Model,
        t: f64,
        omega: f64,
        x: &[f64],
        v: &[f64],
        state: &WallState,
        mass: &BandMatrix,
        stiffness: &BandMatrix,
    ) {
        self.track(state);
        let mesh = &model.mesh;
        let dofs = &model.dofs;
        let full = dofs.expand(x);
        let rpm = 30.0 / std::f64::consts::PI;
        let bit = mesh.bit_node;
        let bit_spin = dofs.free_index[6 * bit + 5].map_or(0.0, |i| v[i]);
        // The top's own twist rate when a PI top drive frees it (`super::top`).
        let top_spin = dofs.free_index[5].map_or(0.0, |i| v[i]);
        let o = &mut self.out;
        o.time.push(t);
        o.top_rpm.push((omega + top_spin) * rpm);
        o.bit_rpm.push((omega + bit_spin) * rpm);
        // Element forces of the motion: axial force and torque of the top and bottom
        // elements.
        let last = mesh.elements.len() - 1;
        let forces = |e: usize| {
            let el = &mesh.elements[e];
            let q = assembly::element_dofs(mesh, e, Coupling::Full, &full);
            let s = &el.section;
            (
                s.young_modulus * s.area * (q[6 + element::W] - q[element::W]) / el.length,
                s.shear_modulus * s.polar_inertia * (q[6 + element::RZ] - q[element::RZ])
                    / el.length,
            )
        };
        let (top_axial, top_torque) = forces(0);
        let (_, bottom_torque) = forces(last);
        o.surface_torque
            .push(self.statics_surface_torque - top_torque);
        o.bit_torque.push(self.tob - bottom_torque);
        o.hook_load.push(self.statics_hook_load + top_axial);
        o.wob.push(self.wob);
        o.energy
            .push(0.5 * mass.bilinear(v, v) + 0.5 * stiffness.bilinear(x, x));
        // Bending moments at every node.
        let count = mesh.nodes.len();
        let mut sum = vec![[0.0f64; 2]; count];
        let mut weight = vec![0.0f64; count];
        for (e, el) in mesh.elements.iter().enumerate() {
            let qd = assembly::element_dofs(mesh, e, Coupling::Full, &full);
            let qs = &self.static_dofs[e];
            let k = &self.stiffness[e];
            let g = |i: usize| (0..12).map(|j| k[i][j] * (qs[j] + qd[j])).sum::<f64>();
            // Bottom end: the node's frame is this element's.
            let bottom = [g(6 + element::RX), g(6 + element::RY)];
            sum[el.bottom][0] += bottom[0];
            sum[el.bottom][1] += bottom[1];
            weight[el.bottom] += 1.0;
            // Top end: minus the end moment, back to the node's frame.
            let m = [-g(element::RX), -g(element::RY), -g(element::RZ)];
            let r = &self.top_rotation[e];
            for a in 0..2 {
                sum[el.top][a] += r[0][a] * m[0] + r[1][a] * m[1] + r[2][a] * m[2];
            }
            weight[el.top] += 1.0;
        }
        let in_window = t >= self.window_start;
        let mut moment = vec![0.0; count];
        let mut stress = vec![0.0; count];
        for k in 0..count {
            if weight[k] > 0.0 {
                moment[k] = sum[k][0].hypot(sum[k][1]) / weight[k];
            }
            stress[k] = moment[k] * self.section_modulus_inverse[k];
            let env = &mut o.envelope.max_bending_stress[k];
            *env = env.max(stress[k]);
            if in_window {
                self.stress_min[k] = self.stress_min[k].min(stress[k]);
                self.stress_max[k] = self.stress_max[k].max(stress[k]);
            }
        }
        for (p, h) in self.probes.iter_mut().zip(&self.probe_frames) {
            let k = p.node;
            let u = self.static_full[6 * k] + full[6 * k];
            let w = self.static_full[6 * k + 1] + full[6 * k + 1];
            let (px, py) = (u * h[0] + w * h[1], -u * h[1] + w * h[0]);
            p.x.push(px);
            p.y.push(py);
            p.radius.push(px.hypot(py));
            p.contact_force.push(
                self.wall_index[k]
                    .and_then(|w| state.normal.get(w).copied())
                    .unwrap_or(0.0),
            );
            p.bending_moment.push(moment[k]);
            p.bending_stress.push(stress[k]);
        }
    }

    /// The bit law's WOB, TOB and position at the row just recorded (`None`: no law, the
    /// case's constant WOB and the torque of the bottom element stay).
    pub fn bit_row(&mut self, bit: Option<&super::bit::BitState>) {
        let o = &mut self.out;
        match bit {
            Some(b) => {
                if let Some(w) = o.wob.last_mut() {
                    *w = b.wob;
                }
                if let Some(tq) = o.bit_torque.last_mut() {
                    *tq = b.tob;
                }
                o.bit_position.push(b.position);
                o.bit_on_bottom.push(b.on_bottom);
            }
            None => {
                o.bit_position.push(0.0);
                o.bit_on_bottom.push(true);
            }
        }
    }

    pub fn finish(mut self, model: &Model, counters: Counters) -> Simulation {
        let mesh = &model.mesh;
        let start = 0.5 * self.duration;
        let mut o = self.out;
        o.whirl = self
            .probes
            .iter()
            .map(|p| {
                let clearance = mesh.nodes[p.node].clearance.max(1e-3);
                classify(p, &o.time, start, clearance)
            })
            .collect();
        for k in 0..mesh.nodes.len() {
            if self.stress_max[k] >= self.stress_min[k] {
                o.envelope.alternating_bending_stress[k] =
                    0.5 * (self.stress_max[k] - self.stress_min[k]);
            }
        }
        let max = |v: &[f64]| v.iter().fold(0.0f64, |m, &y| m.max(y));
        o.max_contact_force = max(&o.envelope.max_contact_force);
        o.max_bending_stress = max(&o.envelope.max_bending_stress);
        o.alternating_bending_stress = max(&o.envelope.alternating_bending_stress);
        o.probes = std::mem::take(&mut self.probes);
        o.steps = counters.steps;
        o.newton_iterations = counters.newton_iterations;
        o.factorizations = counters.factorizations;
        o.halvings = counters.halvings;
        o.wall_seconds = counters.wall_seconds;
        o.real_time_factor = counters.real_time_factor;
        o
    }
}

/// The whirl of a probe from the samples at `time >= start` (see the module doc).
pub fn classify(p: &ProbeSeries, time: &[f64], start: f64, clearance: f64) -> Whirl {
    let first = time.partition_point(|&t| t < start);
    let none = Whirl {
        md: p.md,
        kind: WhirlKind::None,
        frequency_hz: 0.0,
    };
    let count = time.len().saturating_sub(first);
    if count < 3 {
        return none;
    }
    let (xs, ys) = (&p.x[first..], &p.y[first..]);
    let cx = xs.iter().sum::<f64>() / count as f64;
    let cy = ys.iter().sum::<f64>() / count as f64;
    let rms = (xs
        .iter()
        .zip(ys)
        .map(|(x, y)| (x - cx).powi(2) + (y - cy).powi(2))
        .sum::<f64>()
        / count as f64)
        .sqrt();
    if rms < 1e-6 * clearance {
        return none;
    }
    let mut total = 0.0;
    let mut area = 0.0;
    let (mut plus, mut minus) = (0usize, 0usize);
    for i in 1..count {
        area += 0.5 * ((xs[i - 1] - cx) * (ys[i] - cy) - (xs[i] - cx) * (ys[i - 1] - cy));
        let a0 = (ys[i - 1] - cy).atan2(xs[i - 1] - cx);
        let a1 = (ys[i] - cy).atan2(xs[i] - cx);
        let mut d = a1 - a0;
        while d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        }
        while d <= -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        total += d;
        if d > 0.0 {
            plus += 1;
        } else if d < 0.0 {
            minus += 1;
        }
    }
    let roundness = if total != 0.0 {
        2.0 * area / (rms * rms * total)
    } else {
        0.0
    };
    if roundness < 0.2 {
        return none;
    }
    let span = time[time.len() - 1] - time[first];
    let frequency_hz = total / span / (2.0 * std::f64::consts::PI);
    let steps = (count - 1) as f64;
    let kind = if plus as f64 >= 0.8 * steps && total > 0.0 {
        WhirlKind::Forward
    } else if minus as f64 >= 0.8 * steps && total < 0.0 {
        WhirlKind::Backward
    } else {
        WhirlKind::Chaotic
    };
    Whirl {
        md: p.md,
        kind,
        frequency_hz,
    }
}
