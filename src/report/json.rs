//! `summary.json`: the headline numbers of a run, one typed record (the contract of
//! `CASE_FORMAT.md`). Stages not run leave their keys out; keys are written in
//! alphabetical order.

use crate::buckling::Buckling;
use crate::campbell::Campbell;
use crate::modal::basis::ModalBasis;
use crate::statics::StaticSolution;
use crate::Model;
use serde::Serialize;
use std::collections::BTreeMap;

/// Every key `summary.json` may hold. Units are SI unless the name says otherwise.
#[derive(Debug, Default, Serialize)]
pub struct Summary {
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub statics: Option<StaticSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub basis: Option<BasisSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub buckling: Option<BucklingSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub campbell: Option<CampbellSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub response: Option<ResponseSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub load_knots: Option<LoadKnotsSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub fatigue: Option<FatigueSummary>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub simulate: Option<SimulateSummary>,
    /// First speed (rpm) of an unstable range; `null` when the run is stable or has not
    /// reached the Campbell stage (written as soon as a basis exists).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub instability_onset_rpm: Option<Option<f64>>,
    /// `null` when the statics converged; where the load continuation stopped when it
    /// failed by lock-up (MODEL.md §13). Left out before the statics ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lock_up: Option<Option<LockUpSummary>>,
    /// Torque and drag per operation (`[static] operations`, `drillstring td`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub td_operations: Option<BTreeMap<String, TdOperationSummary>>,
    /// The broomstick plot of `drillstring td`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub broomstick: Option<BroomstickSummary>,
    /// Wall-clock seconds of each stage.
    pub timings_s: BTreeMap<String, f64>,
    pub warnings: Vec<String>,
}

/// The mesh.
#[derive(Debug, Serialize)]
pub struct ModelSummary {
    /// Case name.
    pub case: String,
    pub nodes: usize,
    pub elements: usize,
    /// Free dofs.
    pub dofs: usize,
    pub string_length_m: f64,
    pub bha_length_m: f64,
}

/// The static equilibrium.
#[derive(Debug, Serialize)]
pub struct StaticSummary {
    /// N.
    pub hook_load: f64,
    /// N·m.
    pub surface_torque: f64,
    pub static_iterations: usize,
    /// Relative residual at convergence.
    pub static_residual: f64,
    pub contact_nodes: usize,
    pub max_penetration_m: f64,
    /// Whether the solution includes friction.
    pub static_friction: bool,
    /// Contact-law stiffness of each continuation stage (N/m).
    pub lambda_stages: Vec<f64>,
    /// The rig operation of the static solution (`[static] operation`).
    pub static_operation: String,
}

/// The largest WOB that reaches the bit with the friction given, the surface (hook) load
/// it needs and the MD of the largest compression there (N, N, m).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct LockUpSummary {
    pub max_wob: f64,
    pub surface_load: f64,
    pub md: f64,
}

impl LockUpSummary {
    pub fn new(l: &crate::statics::LockUp) -> LockUpSummary {
        LockUpSummary {
            max_wob: l.max_wob,
            surface_load: l.surface_load,
            md: l.md,
        }
    }
}

/// Hook load and surface torque of one operation (docs/torque-drag.md).
#[derive(Debug, Serialize)]
pub struct TdOperationSummary {
    /// Stiff string (N; `null` when its static solve failed, with `stiff_error`).
    pub hook_load: Option<f64>,
    /// Stiff string (N·m).
    pub surface_torque: Option<f64>,
    pub stiff_error: Option<String>,
    /// Where the stiff string's load continuation stopped (lock-up), or `null`.
    pub lock_up: Option<LockUpSummary>,
    /// Soft string (N).
    pub soft_hook_load: f64,
    /// Soft string (N·m).
    pub soft_surface_torque: f64,
}

impl TdOperationSummary {
    pub fn table(ops: &[crate::torque_drag::OperationTd]) -> BTreeMap<String, TdOperationSummary> {
        ops.iter()
            .map(|op| {
                let stiff = op.stiff.as_ref();
                (
                    op.operation.name().to_string(),
                    TdOperationSummary {
                        hook_load: stiff.ok().map(|s| s.hook_load),
                        surface_torque: stiff.ok().map(|s| s.surface_torque),
                        stiff_error: stiff.err().cloned(),
                        lock_up: op.lock_up.as_ref().map(LockUpSummary::new),
                        soft_hook_load: op.soft.hook_load,
                        soft_surface_torque: op.soft.surface_torque,
                    },
                )
            })
            .collect()
    }
}

/// The broomstick plot (docs/torque-drag.md).
#[derive(Debug, Serialize)]
pub struct BroomstickSummary {
    pub friction_factors: Vec<f64>,
    pub bit_depths: usize,
    /// Stiff-string static solves and their wall-clock seconds.
    pub stiff_solves: usize,
    pub stiff_seconds: f64,
    pub stiff_failures: Vec<String>,
    /// Least-squares friction factor of the rig readings (soft string), `null` without
    /// readings.
    pub fitted_friction_factor: Option<f64>,
    /// Operation of the readings and the RMS misfit at the fitted factor (N).
    pub fit_operation: Option<String>,
    pub fit_rms: Option<f64>,
    /// The same fit on the stiff string's curves (interpolated between the computed
    /// depths and friction factors), `null` when it cannot be made.
    pub fitted_friction_factor_stiff: Option<f64>,
    pub fit_rms_stiff: Option<f64>,
}

impl BroomstickSummary {
    pub fn new(b: &crate::torque_drag::broomstick::Broomstick, model: &Model) -> Self {
        let mut depths: Vec<f64> = b.points.iter().map(|p| p.bit_md).collect();
        depths.sort_by(f64::total_cmp);
        depths.dedup();
        BroomstickSummary {
            friction_factors: model.case.td.friction_factors.clone(),
            bit_depths: depths.len(),
            stiff_solves: b.stiff_solves,
            stiff_seconds: b.stiff_seconds,
            stiff_failures: b.failures.iter().map(|w| w.si()).collect(),
            fitted_friction_factor: b.fit.as_ref().map(|f| f.friction_factor),
            fit_operation: b.fit.as_ref().map(|f| f.operation.name().to_string()),
            fit_rms: b.fit.as_ref().map(|f| f.rms),
            fitted_friction_factor_stiff: b.stiff_fit.as_ref().map(|f| f.friction_factor),
            fit_rms_stiff: b.stiff_fit.as_ref().map(|f| f.rms),
        }
    }
}

/// Drill-pipe fatigue (`docs/fatigue.md`).
#[derive(Debug, Serialize)]
pub struct FatigueSummary {
    /// The largest Miner sum of a joint over the schedule.
    pub max_fatigue_damage: f64,
    /// That joint (1 = the lowest drill-pipe joint); `null` when no joint is damaged.
    pub max_fatigue_joint: Option<usize>,
    /// Static solves of the schedule's bit-depth steps.
    pub fatigue_steps: usize,
}

impl FatigueSummary {
    pub fn new(f: &crate::fatigue::Fatigue) -> FatigueSummary {
        FatigueSummary {
            max_fatigue_damage: f.max_damage,
            max_fatigue_joint: f.max_joint,
            fatigue_steps: f.steps,
        }
    }
}

/// Stability and buckling (`docs/buckling.md`).
#[derive(Debug, Serialize)]
pub struct BucklingSummary {
    /// The static equilibrium found is unstable (negative eigenvalues of its tangent):
    /// the string is past buckling.
    pub buckled: bool,
    /// MD ranges `[top, bottom]` (m) whose compression exceeds the closed-form
    /// sinusoidal critical force (`buckling.csv`).
    pub buckled_ranges: Vec<[f64; 2]>,
    /// N; `null` with `critical_wob_reason` when there is none in the range searched.
    pub critical_wob: Option<f64>,
    pub critical_wob_reason: Option<String>,
    /// N: the value linearized about the case's own state (MODEL.md §12).
    pub critical_wob_linearized: Option<f64>,
    /// MD (m) where the first buckling mode moves the string most.
    pub critical_wob_md: Option<f64>,
    /// Negative eigenvalues of the static tangent (`null`: not determined).
    pub static_tangent_negative: Option<usize>,
}

impl BucklingSummary {
    pub fn new(b: &Buckling) -> BucklingSummary {
        BucklingSummary {
            buckled: b.unstable || b.buckled,
            buckled_ranges: b.buckled_ranges.iter().map(|r| [r.0, r.1]).collect(),
            critical_wob: b.critical.value,
            critical_wob_reason: b.critical.reason.clone(),
            critical_wob_linearized: b.critical.linearized,
            critical_wob_md: b.critical.mode_md,
            static_tangent_negative: b.negative,
        }
    }
}

/// The modal basis.
#[derive(Debug, Serialize)]
pub struct BasisSummary {
    pub basis_modes: usize,
    pub basis_modes_requested: usize,
    pub basis_frequencies_hz: Vec<f64>,
    pub basis_sturm_check: SturmCheck,
    pub basis_max_residual: f64,
}

/// The Sturm count that confirms no basis mode was missed.
#[derive(Debug, Serialize)]
pub struct SturmCheck {
    /// `w²` (rad²/s²) of the shift.
    pub shift: f64,
    pub eigenvalues_below: usize,
}

/// The Campbell diagram.
#[derive(Debug, Serialize)]
pub struct CampbellSummary {
    pub tracks: usize,
    pub speeds: usize,
    pub critical_speeds: usize,
    pub unstable_ranges: usize,
    pub buckled_at_rest: bool,
    /// Each instability range with its severity (as `instability.csv`).
    pub instability_severity: Vec<SeveritySummary>,
}

/// An instability range and how violent it is (`campbell::Severity`; the severity
/// fields left out where none was found).
#[derive(Debug, Serialize)]
pub struct SeveritySummary {
    pub track: usize,
    pub kind: String,
    pub from_rpm: f64,
    pub to_rpm: f64,
    /// 1/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_growth_rate: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at_rpm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub efolding_time_s: Option<f64>,
    /// Left out at rest.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub growth_per_revolution: Option<f64>,
}

/// Speed-dependent loads (`docs/speed-dependent-loads.md`, `loads.csv`).
#[derive(Debug, Serialize)]
pub struct LoadKnotsSummary {
    /// Knots of the load tables (rows of `loads.csv`).
    pub load_knots: usize,
    /// Distinct (WOB, TOB) among them: the static solves and bases made.
    pub load_knots_distinct: usize,
    /// `[first, last]` rpm of the knots.
    pub load_knots_speed_rpm: [f64; 2],
}

impl LoadKnotsSummary {
    /// `None` without knots (constant loads, or not solved).
    pub fn new(knots: &[crate::pipeline::KnotStatics]) -> Option<LoadKnotsSummary> {
        let (first, last) = (knots.first()?, knots.last()?);
        Some(LoadKnotsSummary {
            load_knots: knots.len(),
            load_knots_distinct: knots.iter().map(|k| k.distinct).max().map_or(0, |d| d + 1),
            load_knots_speed_rpm: [first.rpm, last.rpm],
        })
    }
}

/// The forced response (`docs/forced-response.md`).
#[derive(Debug, Serialize)]
pub struct ResponseSummary {
    /// "full" or "reduced".
    pub response_model: String,
    pub response_excitations: usize,
    /// Pa: the largest alternating bending stress of the sweep, the excitations' stresses
    /// summed at each node; `null` without excitations.
    pub response_worst_stress_pa: Option<f64>,
    pub response_worst_stress_rpm: Option<f64>,
    pub response_worst_stress_md: Option<f64>,
    /// Pa: the limit of the safe speeds.
    pub response_stress_limit_pa: f64,
    /// `[from, to]` (rpm) of each safe window.
    pub safe_windows_rpm: Vec<[f64; 2]>,
    /// The sweep cut into runs of speeds with the same verdict (as `safe_windows.csv`).
    pub verdict_ranges: Vec<VerdictRangeSummary>,
}

/// One run of speeds with the same verdict: `reason` empty when safe, else `stress`,
/// `growth`, `resonance` joined by `;`.
#[derive(Debug, Serialize)]
pub struct VerdictRangeSummary {
    pub from_rpm: f64,
    pub to_rpm: f64,
    pub reason: String,
}

impl ResponseSummary {
    pub fn new(r: &crate::response::Response) -> ResponseSummary {
        ResponseSummary {
            response_model: match r.model {
                crate::case::ResponseModel::Full => "full".into(),
                crate::case::ResponseModel::Reduced => "reduced".into(),
            },
            response_excitations: r.excitations.len(),
            response_worst_stress_pa: r.worst.map(|w| w.stress_pa),
            response_worst_stress_rpm: r.worst.map(|w| w.speed_rpm),
            response_worst_stress_md: r.worst.map(|w| w.md),
            response_stress_limit_pa: r.stress_limit,
            safe_windows_rpm: r.safe_windows.iter().map(|&(a, b)| [a, b]).collect(),
            verdict_ranges: r
                .verdict_ranges
                .iter()
                .map(|v| VerdictRangeSummary {
                    from_rpm: v.from_rpm,
                    to_rpm: v.to_rpm,
                    reason: v.reasons.text(),
                })
                .collect(),
        }
    }
}

impl Summary {
    /// The summary of the stages given (`None` for a stage not run).
    pub fn new(
        model: &Model,
        statics: Option<&StaticSolution>,
        basis: Option<&ModalBasis>,
        campbell: Option<&Campbell>,
    ) -> Summary {
        Summary {
            model: Some(ModelSummary {
                case: model.case.name.clone(),
                nodes: model.mesh.nodes.len(),
                elements: model.mesh.elements.len(),
                dofs: model.dofs.free_count(),
                string_length_m: model.mesh.string_length(),
                bha_length_m: model.case.bha_length(),
            }),
            statics: statics.map(|st| StaticSummary {
                hook_load: st.hook_load,
                surface_torque: st.surface_torque,
                static_iterations: st.iterations,
                static_residual: st.residual,
                contact_nodes: st.contact_count(),
                max_penetration_m: st.max_penetration,
                static_friction: st.friction,
                lambda_stages: st.lambda_stages.clone(),
                static_operation: model.case.statics.operation.name().to_string(),
            }),
            basis: basis.map(|b| BasisSummary {
                basis_modes: b.len(),
                basis_modes_requested: b.requested,
                basis_frequencies_hz: b.frequencies_hz(),
                basis_sturm_check: SturmCheck {
                    shift: b.sturm.0,
                    eigenvalues_below: b.sturm.1,
                },
                basis_max_residual: b.max_residual,
            }),
            buckling: None,
            campbell: campbell.map(|c| CampbellSummary {
                tracks: c.track_count(),
                speeds: c.speeds.len(),
                critical_speeds: c.critical_speeds.len(),
                unstable_ranges: c.instabilities.len(),
                buckled_at_rest: c.buckled_at_rest,
                instability_severity: c
                    .instabilities
                    .iter()
                    .zip(&c.severity)
                    .map(|(r, &v)| SeveritySummary {
                        track: r.track,
                        kind: r.kind.letter().to_string(),
                        from_rpm: r.from_rpm,
                        to_rpm: r.to_rpm,
                        max_growth_rate: v.map(|v| v.max_growth_rate),
                        at_rpm: v.map(|v| v.at_rpm),
                        efolding_time_s: v.map(|v| v.efolding_time_s),
                        growth_per_revolution: v.and_then(|v| v.growth_per_revolution),
                    })
                    .collect(),
            }),
            response: None,
            load_knots: None,
            fatigue: None,
            simulate: None,
            instability_onset_rpm: match (campbell, basis) {
                (Some(c), _) => Some(c.instability_onset_rpm()),
                (None, Some(_)) => Some(None),
                (None, None) => None,
            },
            lock_up: statics.map(|_| None),
            td_operations: None,
            broomstick: None,
            timings_s: BTreeMap::new(),
            warnings: Vec::new(),
        }
    }

    /// The JSON text: pretty-printed, keys in alphabetical order, a final newline.
    pub fn to_json(&self) -> String {
        // Through a `Value`, whose maps are sorted, so the keys of the flattened records
        // come out in one alphabetical order.
        let value = serde_json::to_value(self).unwrap_or_default();
        let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
        text.push('\n');
        text
    }
}

/// The time-domain run (`drillstring simulate`, docs/time-domain.md).
#[derive(Debug, Serialize)]
pub struct SimulateSummary {
    /// Simulated seconds per wall second of the integration.
    pub real_time_factor: f64,
    /// Per probe.
    pub whirl: Vec<WhirlSummary>,
    pub max_contact_force_n: f64,
    pub max_bending_stress_pa: f64,
    /// Half the range over the last 10 % of the run, the largest along the string.
    pub alternating_bending_stress_pa: f64,
    pub simulate_steps: usize,
    pub simulate_newton_iterations: usize,
    pub simulate_factorizations: usize,
    pub simulate_halvings: usize,
    /// Over the last half of the run (docs/stick-slip.md): the bit stops for part of it.
    pub stick_slip: bool,
    /// (max − min) / (2 mean) of the bit rpm.
    pub stick_slip_severity: f64,
    /// The bit rpm's period (null: no oscillation to time).
    pub stick_slip_period_s: Option<f64>,
    /// Max − min of the surface torque.
    pub surface_torque_swing_nm: f64,
    /// The bit leaves the bottom (a bit law on bottom only).
    pub bit_bounce: bool,
    pub bit_bounce_frequency_hz: Option<f64>,
    /// m/s (null without a bit law on bottom).
    pub mean_rop: Option<f64>,
    /// Teale's mechanical specific energy (null without a descent).
    pub mse_pa: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct WhirlSummary {
    pub md: f64,
    /// `none`, `forward`, `backward` or `chaotic`.
    pub kind: String,
    /// Signed (negative: backward).
    pub whirl_frequency_hz: f64,
}

impl SimulateSummary {
    pub fn new(s: &crate::dynamics::Simulation) -> SimulateSummary {
        SimulateSummary {
            real_time_factor: s.real_time_factor,
            whirl: s
                .whirl
                .iter()
                .map(|w| WhirlSummary {
                    md: w.md,
                    kind: w.kind.name().to_string(),
                    whirl_frequency_hz: w.frequency_hz,
                })
                .collect(),
            max_contact_force_n: s.max_contact_force,
            max_bending_stress_pa: s.max_bending_stress,
            alternating_bending_stress_pa: s.alternating_bending_stress,
            simulate_steps: s.steps,
            simulate_newton_iterations: s.newton_iterations,
            simulate_factorizations: s.factorizations,
            simulate_halvings: s.halvings,
            stick_slip: s.stick_slip.stick_slip,
            stick_slip_severity: s.stick_slip.severity,
            stick_slip_period_s: s.stick_slip.period_s,
            surface_torque_swing_nm: s.stick_slip.surface_torque_swing,
            bit_bounce: s.stick_slip.bit_bounce,
            bit_bounce_frequency_hz: s.stick_slip.bit_bounce_frequency_hz,
            mean_rop: s.stick_slip.mean_rop,
            mse_pa: s.stick_slip.mse,
        }
    }
}
