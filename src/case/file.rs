//! The case file as written: serde structs mirroring the TOML of `docs/case-format.md`,
//! with unknown keys rejected. `validate` turns them into the structs of [`super`].

use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CaseFile {
    pub(super) name: String,
    pub(super) well: WellFile,
    pub(super) materials: BTreeMap<String, MaterialFile>,
    pub(super) fluid: Option<FluidFile>,
    pub(super) contact: Option<ContactFile>,
    pub(super) damping: Option<DampingFile>,
    pub(super) loads: Option<LoadsFile>,
    pub(super) string: Vec<ComponentFile>,
    pub(super) constraints: Option<Vec<ConstraintFile>>,
    pub(super) disks: Option<Vec<DiskFile>>,
    pub(super) supports: Option<Vec<SupportFile>>,
    #[serde(rename = "static")]
    pub(super) statics: Option<StaticFile>,
    pub(super) campbell: Option<CampbellFile>,
    pub(super) td: Option<TdFile>,
    pub(super) excitations: Option<Vec<ExcitationFile>>,
    pub(super) response: Option<ResponseFile>,
    pub(super) map: Option<MapFile>,
    pub(super) fatigue: Option<FatigueFile>,
    pub(super) simulate: Option<SimulateFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WellFile {
    pub(super) survey: Option<String>,
    pub(super) stations: Option<Vec<[f64; 3]>>,
    pub(super) sections: Vec<SectionFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SectionFile {
    pub(super) name: Option<String>,
    pub(super) bottom_md: f64,
    pub(super) diameter: f64,
    pub(super) friction: f64,
    /// A number or "couette" (read by `validate::swirl_of`).
    pub(super) swirl_ratio: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialFile {
    pub(super) density: f64,
    pub(super) young_modulus: f64,
    pub(super) poisson_ratio: f64,
    pub(super) shear_factor: Option<f64>,
    pub(super) yield_strength: Option<f64>,
    pub(super) endurance_limit: Option<f64>,
    pub(super) grade: Option<String>,
    pub(super) fatigue: Option<MaterialFatigueFile>,
}

/// `[materials.x] fatigue = { ... }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialFatigueFile {
    pub(super) curve: String,
    pub(super) coefficient: Option<f64>,
    pub(super) exponent: Option<f64>,
    pub(super) endurance_limit: Option<f64>,
    pub(super) tensile_strength: Option<f64>,
    pub(super) mean_stress: Option<String>,
    pub(super) scf_body: Option<f64>,
    pub(super) scf_connection: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FluidFile {
    pub(super) density: f64,
    pub(super) friction_factor: Option<f64>,
    pub(super) kinematic_viscosity: Option<f64>,
    /// A number or "couette" (read by `validate::swirl_of`).
    pub(super) swirl_ratio: Option<toml::Value>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ContactFile {
    pub(super) stiffness: Option<f64>,
    pub(super) regularization: Option<f64>,
    pub(super) enabled: Option<bool>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DampingFile {
    pub(super) mass: Option<f64>,
    pub(super) stiffness: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LoadsFile {
    pub(super) gravity: Option<f64>,
    /// A number, or a table against rpm `{ rpm = [...], value = [...] }` (read by
    /// `validate::load_of` for messages naming the key).
    pub(super) wob: Option<toml::Value>,
    pub(super) tob: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ComponentFile {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) name: Option<String>,
    pub(super) count: Option<i64>,
    pub(super) length: f64,
    pub(super) od: f64,
    pub(super) id: f64,
    pub(super) elements: Option<i64>,
    pub(super) material: Option<String>,
    pub(super) tool_joint: Option<ToolJointFile>,
    pub(super) stiffness: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ToolJointFile {
    pub(super) length: f64,
    pub(super) od: f64,
    pub(super) id: f64,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum AtFile {
    Name(String),
    Md(f64),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ConstraintFile {
    pub(super) at: AtFile,
    pub(super) dofs: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DiskFile {
    pub(super) name: Option<String>,
    pub(super) at: AtFile,
    pub(super) mass: Option<f64>,
    pub(super) polar_inertia: Option<f64>,
    pub(super) diametral_inertia: Option<f64>,
    pub(super) outer_diameter: Option<f64>,
    pub(super) bore: Option<f64>,
    pub(super) width: Option<f64>,
    pub(super) material: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SupportFile {
    pub(super) name: Option<String>,
    pub(super) at: AtFile,
    pub(super) kxx: Option<f64>,
    pub(super) kxy: Option<f64>,
    pub(super) kyx: Option<f64>,
    pub(super) kyy: Option<f64>,
    pub(super) kzz: Option<f64>,
    pub(super) ktorsion: Option<f64>,
    pub(super) cxx: Option<f64>,
    pub(super) cxy: Option<f64>,
    pub(super) cyx: Option<f64>,
    pub(super) cyy: Option<f64>,
    pub(super) czz: Option<f64>,
    pub(super) ctorsion: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StaticFile {
    pub(super) friction: Option<bool>,
    pub(super) tension_stiffening: Option<bool>,
    pub(super) tolerance: Option<f64>,
    pub(super) max_iterations: Option<i64>,
    pub(super) operation: Option<String>,
    pub(super) operations: Option<Vec<String>>,
    pub(super) trip_speed: Option<f64>,
    pub(super) rpm: Option<f64>,
    pub(super) off_bottom_torque: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SpeedRangeFile {
    pub(super) from: f64,
    pub(super) to: f64,
    pub(super) step: f64,
}

/// `speeds_rpm`: a range table or a list (read by hand for clear messages).
#[derive(Debug)]
pub(super) enum SpeedsFile {
    Range(SpeedRangeFile),
    List(Vec<f64>),
}

impl<'de> Deserialize<'de> for SpeedsFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error as _;
        let value = toml::Value::deserialize(d)?;
        match value {
            toml::Value::Array(items) => items
                .into_iter()
                .map(|v| match v {
                    toml::Value::Float(x) => Ok(x),
                    toml::Value::Integer(i) => Ok(i as f64),
                    other => Err(D::Error::custom(format!(
                        "speeds_rpm: {other} is not a number"
                    ))),
                })
                .collect::<Result<Vec<f64>, _>>()
                .map(SpeedsFile::List),
            toml::Value::Table(t) => SpeedRangeFile::deserialize(toml::Value::Table(t))
                .map(SpeedsFile::Range)
                .map_err(|e| D::Error::custom(format!("speeds_rpm: {}", e.message()))),
            other => Err(D::Error::custom(format!(
                "speeds_rpm must be {{ from, to, step }} or a list of speeds, got {other}"
            ))),
        }
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CampbellFile {
    pub(super) speeds_rpm: Option<SpeedsFile>,
    pub(super) modes: Option<i64>,
    pub(super) excitation_orders: Option<Vec<f64>>,
    pub(super) kinds: Option<KindsFile>,
}

/// `[campbell] kinds = { F = n, T = n, L = n }`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct KindsFile {
    #[serde(rename = "F")]
    pub(super) flexural: Option<i64>,
    #[serde(rename = "T")]
    pub(super) torsional: Option<i64>,
    #[serde(rename = "L")]
    pub(super) longitudinal: Option<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TdFile {
    pub(super) bit_depths: Option<SpeedRangeFile>,
    pub(super) friction_factors: Option<Vec<f64>>,
    pub(super) hook_load_readings: Option<String>,
    pub(super) readings_operation: Option<String>,
    pub(super) stiff_step: Option<f64>,
}

/// `[[excitations]]`: a harmonic force or torque of the forced response.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ExcitationFile {
    pub(super) name: Option<String>,
    pub(super) kind: String,
    pub(super) at: Option<AtFile>,
    pub(super) order: Option<f64>,
    pub(super) amplitude: Option<f64>,
    pub(super) mass_eccentricity: Option<f64>,
    pub(super) phase_deg: Option<f64>,
}

/// `[response]`: what the forced response writes and how it judges a speed.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ResponseFile {
    pub(super) probes: Option<Vec<f64>>,
    pub(super) stress_limit: Option<f64>,
    pub(super) growth_rate_limit: Option<f64>,
    pub(super) model: Option<String>,
    pub(super) separation_margin: Option<f64>,
    pub(super) amplification_factor_limit: Option<f64>,
    pub(super) instability: Option<String>,
}

/// `[map]`: the WOB values of `drillstring map`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MapFile {
    pub(super) wob: Vec<f64>,
}

/// `[fatigue]`: the drilling schedule of the fatigue stage.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FatigueFile {
    pub(super) dynamic: Option<String>,
    pub(super) step: Option<f64>,
    pub(super) schedule: Option<Vec<ScheduleFile>>,
}

/// `[[fatigue.schedule]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScheduleFile {
    pub(super) from_md: f64,
    pub(super) to_md: f64,
    pub(super) rop: f64,
    pub(super) rpm: f64,
    pub(super) wob: Option<f64>,
    pub(super) operation: Option<String>,
}

/// `[simulate]`: the time-domain run of `drillstring simulate`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SimulateFile {
    pub(super) duration: f64,
    pub(super) output_interval: Option<f64>,
    pub(super) time_step: Option<f64>,
    pub(super) tolerance: Option<f64>,
    pub(super) speed_rpm: Option<SpeedFile>,
    pub(super) probes: Option<Vec<f64>>,
    pub(super) initial: Option<String>,
    pub(super) kick: Option<KickFile>,
    pub(super) friction: Option<SimulateFrictionFile>,
    pub(super) spectral_radius: Option<f64>,
    pub(super) restitution: Option<f64>,
    pub(super) top: Option<TopFile>,
    pub(super) bit: Option<BitFile>,
}

/// `[simulate] top`: `{ mode = "speed" }` or `{ mode = "pi", inertia, kp, ki, kd, speed_rpm }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TopFile {
    pub(super) mode: String,
    pub(super) inertia: Option<f64>,
    pub(super) kp: Option<f64>,
    pub(super) ki: Option<f64>,
    pub(super) kd: Option<f64>,
    pub(super) speed_rpm: Option<SpeedFile>,
}

/// `[simulate] bit`: the mode and the Richard–Germay–Detournay parameters.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BitFile {
    pub(super) mode: String,
    pub(super) rop: Option<f64>,
    pub(super) wob: Option<f64>,
    pub(super) radius: Option<f64>,
    pub(super) blades: Option<f64>,
    pub(super) epsilon: Option<f64>,
    pub(super) zeta: Option<f64>,
    pub(super) sigma: Option<f64>,
    pub(super) wear_length: Option<f64>,
    pub(super) mu: Option<f64>,
    pub(super) gamma: Option<f64>,
}

/// `speed_rpm`: a number or `{ time = [...], rpm = [...] }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum SpeedFile {
    Constant(f64),
    Table { time: Vec<f64>, rpm: Vec<f64> },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct KickFile {
    pub(super) at: f64,
    pub(super) velocity: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SimulateFrictionFile {
    #[serde(rename = "static")]
    pub(super) static_factor: Option<f64>,
    pub(super) dynamic: Option<f64>,
    pub(super) ratio: Option<f64>,
    pub(super) velocity: Option<f64>,
    pub(super) regularization: Option<f64>,
}
