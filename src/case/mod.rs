//! Case files: the TOML contract of `shared/CASE_FORMAT.md`, read and validated into
//! plain structs that the later stages consume.
//!
//! Every key of the format is accepted, unknown keys are rejected (a typo must not
//! silently change a result), and every check names the file and the key.

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Everything that can be wrong with a case file.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("{file}: {message}")]
    Syntax { file: PathBuf, message: String },
    #[error("{file}: {key}: {message}")]
    Invalid {
        file: PathBuf,
        key: String,
        message: String,
    },
}

fn invalid(file: &Path, key: impl Into<String>, message: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        file: file.to_path_buf(),
        key: key.into(),
        message: message.into(),
    }
}

// ---------------------------------------------------------------------------
// The file as written (serde), with unknown keys rejected.
// ---------------------------------------------------------------------------

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    name: String,
    well: WellFile,
    materials: BTreeMap<String, MaterialFile>,
    fluid: Option<FluidFile>,
    contact: Option<ContactFile>,
    damping: Option<DampingFile>,
    loads: Option<LoadsFile>,
    string: Vec<ComponentFile>,
    constraints: Option<Vec<ConstraintFile>>,
    disks: Option<Vec<DiskFile>>,
    supports: Option<Vec<SupportFile>>,
    #[serde(rename = "static")]
    statics: Option<StaticFile>,
    campbell: Option<CampbellFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WellFile {
    survey: Option<String>,
    stations: Option<Vec<[f64; 3]>>,
    sections: Vec<SectionFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SectionFile {
    name: Option<String>,
    bottom_md: f64,
    diameter: f64,
    friction: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    density: f64,
    young_modulus: f64,
    poisson_ratio: f64,
    shear_factor: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FluidFile {
    density: f64,
    friction_factor: Option<f64>,
    kinematic_viscosity: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactFile {
    stiffness: Option<f64>,
    regularization: Option<f64>,
    enabled: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DampingFile {
    mass: Option<f64>,
    stiffness: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LoadsFile {
    gravity: Option<f64>,
    wob: Option<f64>,
    tob: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ComponentFile {
    #[serde(rename = "type")]
    kind: String,
    name: Option<String>,
    count: Option<i64>,
    length: f64,
    od: f64,
    id: f64,
    elements: Option<i64>,
    material: Option<String>,
    tool_joint: Option<ToolJointFile>,
    stiffness: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ToolJointFile {
    length: f64,
    od: f64,
    id: f64,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum AtFile {
    Name(String),
    Md(f64),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstraintFile {
    at: AtFile,
    dofs: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DiskFile {
    name: Option<String>,
    at: AtFile,
    mass: Option<f64>,
    polar_inertia: Option<f64>,
    diametral_inertia: Option<f64>,
    outer_diameter: Option<f64>,
    bore: Option<f64>,
    width: Option<f64>,
    material: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportFile {
    name: Option<String>,
    at: AtFile,
    kxx: Option<f64>,
    kxy: Option<f64>,
    kyx: Option<f64>,
    kyy: Option<f64>,
    kzz: Option<f64>,
    ktorsion: Option<f64>,
    cxx: Option<f64>,
    cxy: Option<f64>,
    cyx: Option<f64>,
    cyy: Option<f64>,
    czz: Option<f64>,
    ctorsion: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StaticFile {
    friction: Option<bool>,
    tension_stiffening: Option<bool>,
    tolerance: Option<f64>,
    max_iterations: Option<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpeedRangeFile {
    from: f64,
    to: f64,
    step: f64,
}

/// `speeds_rpm`: a range table or a list (read by hand for clear messages).
#[derive(Debug)]
enum SpeedsFile {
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

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampbellFile {
    speeds_rpm: Option<SpeedsFile>,
    modes: Option<i64>,
    excitation_orders: Option<Vec<f64>>,
}

// ---------------------------------------------------------------------------
// The validated case.
// ---------------------------------------------------------------------------

/// A survey station: measured depth (m), inclination and azimuth (degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    pub md: f64,
    pub inc_deg: f64,
    pub azi_deg: f64,
}

/// A well section (casing or open hole), top down.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    pub name: String,
    pub bottom_md: f64,
    /// Inner diameter of the casing or hole (m).
    pub diameter: f64,
    /// Static friction coefficient of a string rotating against this section.
    pub friction: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub name: String,
    pub density: f64,
    pub young_modulus: f64,
    pub poisson_ratio: f64,
    /// beta of the reduced shear section `beta S`.
    pub shear_factor: f64,
}

impl Material {
    pub fn shear_modulus(&self) -> f64 {
        self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// Drilling fluid, inside the pipe and in the annulus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fluid {
    pub density: f64,
    /// f_f of Eq. 13.
    pub friction_factor: f64,
    /// eta (m^2/s).
    pub kinematic_viscosity: f64,
}

/// The regularized elastic stop of Eq. 8–9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSettings {
    /// k_c (N/m).
    pub stiffness: f64,
    /// lambda (1/m).
    pub regularization: f64,
    pub enabled: bool,
}

/// Rayleigh damping `C_ad = c_M M_a + c_K K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    pub mass: f64,
    pub stiffness: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    pub gravity: f64,
    /// Weight on bit (N, positive = compression at the bit).
    pub wob: f64,
    /// Torque on bit (N.m, positive = resisting the rotation).
    pub tob: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ComponentKind {
    Bit,
    Stabilizer,
    Collar,
    Pipe,
    DrillPipe,
}

impl ComponentKind {
    pub fn label(self) -> &'static str {
        match self {
            ComponentKind::Bit => "bit",
            ComponentKind::Stabilizer => "stabilizer",
            ComponentKind::Collar => "collar",
            ComponentKind::Pipe => "pipe",
            ComponentKind::DrillPipe => "drill_pipe",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolJoint {
    pub length: f64,
    pub od: f64,
    pub id: f64,
}

/// One component of the string (listed from the bit upward).
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub kind: ComponentKind,
    pub name: String,
    pub count: usize,
    /// Length of one piece (a drill-pipe joint: tool joints included).
    pub length: f64,
    pub od: f64,
    pub id: f64,
    /// Elements of one piece (a drill-pipe joint: of its body).
    pub elements: usize,
    pub material: Material,
    pub tool_joint: Option<ToolJoint>,
    /// Stabilizer only: lateral stiffness of the blades against the wall (N/m). `None` =
    /// rigid (u = v = 0 at the gauge node).
    pub gauge_stiffness: Option<f64>,
}

/// Where a constraint applies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConstraintAt {
    Top,
    Bit,
    /// The node nearest this MD.
    Md(f64),
}

/// Local dof of a node, in nodal frame: `u, v, w, rx, ry, rz`.
pub const DOF_NAMES: [&str; 6] = ["u", "v", "w", "rx", "ry", "rz"];

/// A rigid disk or point mass at a node (MODEL.md §2 extended; docs/case-format.md).
#[derive(Debug, Clone, PartialEq)]
pub struct Disk {
    pub name: String,
    pub at: ConstraintAt,
    /// kg, on u, v, w.
    pub mass: f64,
    /// `Ip` (kg m²), on rz; gyroscopic `Ip Omega` on (rx, ry).
    pub polar_inertia: f64,
    /// `Id` (kg m²), on rx and ry.
    pub diametral_inertia: f64,
}

/// A spring–damper to ground at a node, in the nodal frame: lateral 2×2 blocks on
/// `(u, v)` (`[[kxx, kxy], [kyx, kyy]]`, force = −k · displacement), axial on `w`,
/// torsional on `rz`.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    pub name: String,
    pub at: ConstraintAt,
    pub lateral_stiffness: [[f64; 2]; 2],
    pub axial_stiffness: f64,
    pub torsional_stiffness: f64,
    pub lateral_damping: [[f64; 2]; 2],
    pub axial_damping: f64,
    pub torsional_damping: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    pub at: ConstraintAt,
    /// Indices into [`DOF_NAMES`].
    pub dofs: Vec<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticSettings {
    pub friction: bool,
    pub tension_stiffening: bool,
    pub tolerance: f64,
    pub max_iterations: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct CampbellSettings {
    pub speeds_rpm: Vec<f64>,
    pub modes: usize,
    pub excitation_orders: Vec<f64>,
}

/// A validated case: what every later stage reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub name: String,
    /// The case file itself (for messages).
    pub file: PathBuf,
    pub stations: Vec<Station>,
    pub sections: Vec<Section>,
    pub fluid: Option<Fluid>,
    pub contact: ContactSettings,
    pub damping: Damping,
    pub loads: Loads,
    pub components: Vec<Component>,
    /// `None` = the paper's defaults (top clamped, bit u = v = 0); `Some(empty)` = none.
    pub constraints: Option<Vec<Constraint>>,
    pub disks: Vec<Disk>,
    pub supports: Vec<Support>,
    pub statics: StaticSettings,
    pub campbell: CampbellSettings,
}

impl Case {
    /// Reads and validates a case file.
    pub fn from_file(path: &Path) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Case::from_str_in(&text, path, dir)
    }

    /// Parses case text; `file` names it in messages, `dir` resolves the survey path.
    pub fn from_str_in(text: &str, file: &Path, dir: &Path) -> Result<Case, CaseError> {
        let raw: CaseFile = toml::from_str(text).map_err(|e| CaseError::Syntax {
            file: file.to_path_buf(),
            message: syntax_message(text, &e),
        })?;
        validate(raw, file, dir)
    }

    /// Total length of the BHA: every component that is not drill pipe.
    pub fn bha_length(&self) -> f64 {
        self.components
            .iter()
            .filter(|c| c.kind != ComponentKind::DrillPipe)
            .map(|c| c.length * c.count as f64)
            .sum()
    }

    /// MD of the bottom of the well (the last section).
    pub fn well_bottom_md(&self) -> f64 {
        self.sections.last().map(|s| s.bottom_md).unwrap_or(0.0)
    }
}

fn syntax_message(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().to_string();
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {message}")
        }
        None => message,
    }
}

fn positive(file: &Path, key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be a positive number, got {value}"),
        ))
    }
}

fn non_negative(file: &Path, key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be zero or positive, got {value}"),
        ))
    }
}

fn count(file: &Path, key: &str, value: i64) -> Result<usize, CaseError> {
    if value >= 1 {
        Ok(value as usize)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be a whole number >= 1, got {value}"),
        ))
    }
}

fn validate(raw: CaseFile, file: &Path, dir: &Path) -> Result<Case, CaseError> {
    if raw.name.trim().is_empty() {
        return Err(invalid(file, "name", "must not be empty"));
    }
    let stations = read_stations(&raw.well, file, dir)?;
    let sections = validate_sections(&raw.well.sections, file)?;
    let last_station = stations.last().map(|s| s.md).unwrap_or(0.0);
    let bottom = sections.last().map(|s| s.bottom_md).unwrap_or(0.0);
    if last_station + 1e-9 < bottom {
        return Err(invalid(
            file,
            "well.survey",
            format!(
                "the survey ends at MD {last_station} m, above the bottom of the last section \
                 ({bottom} m): add a station at or below it"
            ),
        ));
    }

    let materials = validate_materials(&raw.materials, file)?;
    let fluid = match raw.fluid {
        None => None,
        Some(f) => Some(Fluid {
            density: non_negative(file, "fluid.density", f.density)?,
            friction_factor: non_negative(
                file,
                "fluid.friction_factor",
                f.friction_factor.unwrap_or(0.0),
            )?,
            kinematic_viscosity: non_negative(
                file,
                "fluid.kinematic_viscosity",
                f.kinematic_viscosity.unwrap_or(0.0),
            )?,
        }),
    };
    let contact = match raw.contact {
        None => ContactSettings {
            stiffness: 1.0e7,
            regularization: 7.0e7,
            enabled: true,
        },
        Some(c) => ContactSettings {
            stiffness: positive(file, "contact.stiffness", c.stiffness.unwrap_or(1.0e7))?,
            regularization: positive(
                file,
                "contact.regularization",
                c.regularization.unwrap_or(7.0e7),
            )?,
            enabled: c.enabled.unwrap_or(true),
        },
    };
    let damping = match raw.damping {
        None => Damping {
            mass: 0.0,
            stiffness: 0.0,
        },
        Some(d) => Damping {
            mass: non_negative(file, "damping.mass", d.mass.unwrap_or(0.0))?,
            stiffness: non_negative(file, "damping.stiffness", d.stiffness.unwrap_or(0.0))?,
        },
    };
    let loads = match raw.loads {
        None => Loads {
            gravity: 9.81,
            wob: 0.0,
            tob: 0.0,
        },
        Some(l) => {
            let gravity = l.gravity.unwrap_or(9.81);
            if !gravity.is_finite() {
                return Err(invalid(file, "loads.gravity", "must be a finite number"));
            }
            if gravity < 0.0 {
                return Err(invalid(
                    file,
                    "loads.gravity",
                    format!("must be zero or positive (it acts downhole), got {gravity}"),
                ));
            }
            let wob = non_negative(file, "loads.wob", l.wob.unwrap_or(0.0))?;
            let tob = non_negative(file, "loads.tob", l.tob.unwrap_or(0.0))?;
            Loads { gravity, wob, tob }
        }
    };
    let components = validate_components(&raw.string, &materials, file)?;
    let has_drill_pipe = components
        .iter()
        .any(|c| c.kind == ComponentKind::DrillPipe);
    let string_length: f64 = components
        .iter()
        .filter(|c| c.kind != ComponentKind::DrillPipe)
        .map(|c| c.length * c.count as f64)
        .sum();
    if string_length > last_station + 1e-9 {
        return Err(invalid(
            file,
            "string",
            format!(
                "the string ({string_length:.3} m{}) is longer than the well (the survey ends at \
                 MD {last_station} m)",
                if has_drill_pipe {
                    " of BHA below the drill pipe"
                } else {
                    ""
                }
            ),
        ));
    }
    if string_length > bottom + 1e-9 {
        return Err(invalid(
            file,
            "well.sections",
            format!(
                "missing section below MD {bottom} m: the string reaches MD {string_length:.3} m, \
                 the hole is undefined there"
            ),
        ));
    }

    let constraints = match raw.constraints {
        None => None,
        Some(list) => {
            let mut out = Vec::new();
            for (i, c) in list.iter().enumerate() {
                let key = format!("constraints[{}]", i + 1);
                let at = node_at(file, &key, &c.at)?;
                let mut dofs = Vec::new();
                for d in &c.dofs {
                    match DOF_NAMES.iter().position(|n| n == d) {
                        Some(k) => {
                            if !dofs.contains(&k) {
                                dofs.push(k)
                            }
                        }
                        None => {
                            return Err(invalid(
                                file,
                                format!("{key}.dofs"),
                                format!("unknown dof \"{d}\" (expected u, v, w, rx, ry, rz)"),
                            ))
                        }
                    }
                }
                if dofs.is_empty() {
                    return Err(invalid(file, format!("{key}.dofs"), "lists no dof"));
                }
                out.push(Constraint { at, dofs });
            }
            Some(out)
        }
    };

    let statics = {
        let s = raw.statics.unwrap_or(StaticFile {
            friction: None,
            tension_stiffening: None,
            tolerance: None,
            max_iterations: None,
        });
        StaticSettings {
            friction: s.friction.unwrap_or(true),
            tension_stiffening: s.tension_stiffening.unwrap_or(true),
            tolerance: positive(file, "static.tolerance", s.tolerance.unwrap_or(1e-8))?,
            max_iterations: count(
                file,
                "static.max_iterations",
                s.max_iterations.unwrap_or(200),
            )?,
        }
    };

    let campbell = {
        let c = raw.campbell.unwrap_or(CampbellFile {
            speeds_rpm: None,
            modes: None,
            excitation_orders: None,
        });
        let speeds_rpm = match c.speeds_rpm {
            None => (0..=60).map(|k| 10.0 * k as f64).collect(),
            Some(SpeedsFile::Range(SpeedRangeFile { from, to, step })) => {
                let key = "campbell.speeds_rpm";
                non_negative(file, &format!("{key}.from"), from)?;
                positive(file, &format!("{key}.step"), step)?;
                if !(to.is_finite() && to >= from) {
                    return Err(invalid(
                        file,
                        format!("{key}.to"),
                        format!("must be >= from ({from}), got {to}"),
                    ));
                }
                let n = ((to - from) / step + 1e-9).floor() as usize;
                if n > 100_000 {
                    return Err(invalid(file, key, "more than 100000 speeds"));
                }
                let mut v: Vec<f64> = (0..=n).map(|k| from + step * k as f64).collect();
                if let Some(&last) = v.last() {
                    if to - last > 1e-9 * step.max(1.0) {
                        v.push(to);
                    }
                }
                v
            }
            Some(SpeedsFile::List(list)) => {
                if list.is_empty() {
                    return Err(invalid(file, "campbell.speeds_rpm", "is an empty list"));
                }
                for (i, s) in list.iter().enumerate() {
                    non_negative(file, &format!("campbell.speeds_rpm[{}]", i + 1), *s)?;
                    if i > 0 && *s <= list[i - 1] {
                        return Err(invalid(
                            file,
                            "campbell.speeds_rpm",
                            format!("speeds must increase: {} after {}", s, list[i - 1]),
                        ));
                    }
                }
                list
            }
        };
        let modes = count(file, "campbell.modes", c.modes.unwrap_or(10))?;
        if modes > 2000 {
            return Err(invalid(
                file,
                "campbell.modes",
                format!("{modes} modes is more than the 2000 this program reduces to"),
            ));
        }
        let excitation_orders = c.excitation_orders.unwrap_or_else(|| vec![1.0]);
        for (i, k) in excitation_orders.iter().enumerate() {
            positive(file, &format!("campbell.excitation_orders[{}]", i + 1), *k)?;
        }
        CampbellSettings {
            speeds_rpm,
            modes,
            excitation_orders,
        }
    };

    let disks = validate_disks(raw.disks.as_deref().unwrap_or(&[]), &materials, file)?;
    let supports = validate_supports(raw.supports.as_deref().unwrap_or(&[]), file)?;

    Ok(Case {
        name: raw.name,
        file: file.to_path_buf(),
        stations,
        sections,
        fluid,
        contact,
        damping,
        loads,
        components,
        constraints,
        disks,
        supports,
        statics,
        campbell,
    })
}

/// `at = "top" | "bit" | MD` of a constraint, disk or support.
fn node_at(file: &Path, key: &str, at: &AtFile) -> Result<ConstraintAt, CaseError> {
    match at {
        AtFile::Name(s) if s == "top" => Ok(ConstraintAt::Top),
        AtFile::Name(s) if s == "bit" => Ok(ConstraintAt::Bit),
        AtFile::Name(s) => Err(invalid(
            file,
            format!("{key}.at"),
            format!("must be \"top\", \"bit\" or an MD in metres, got \"{s}\""),
        )),
        AtFile::Md(md) => Ok(ConstraintAt::Md(non_negative(
            file,
            &format!("{key}.at"),
            *md,
        )?)),
    }
}

/// A finite number of either sign (cross-coupled support coefficients).
fn finite(file: &Path, key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// The material a part names, or the only one defined.
fn material_named(
    name: Option<&str>,
    materials: &BTreeMap<String, Material>,
    file: &Path,
    key: &str,
) -> Result<Material, CaseError> {
    match name {
        Some(name) => materials.get(name).cloned().ok_or_else(|| {
            invalid(
                file,
                format!("{key}.material"),
                format!(
                    "no material named \"{name}\" (defined: {})",
                    materials.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            )
        }),
        None if materials.len() == 1 => materials
            .values()
            .next()
            .cloned()
            .ok_or_else(|| invalid(file, "materials", "no material is defined")),
        None => Err(invalid(
            file,
            format!("{key}.material"),
            "several materials are defined: name one",
        )),
    }
}

fn validate_disks(
    list: &[DiskFile],
    materials: &BTreeMap<String, Material>,
    file: &Path,
) -> Result<Vec<Disk>, CaseError> {
    let mut out = Vec::new();
    for (i, d) in list.iter().enumerate() {
        let name = d.name.clone().unwrap_or_else(|| format!("disk {}", i + 1));
        let key = format!("disks[{}] '{}'", i + 1, name);
        let at = node_at(file, &key, &d.at)?;
        let direct = d.mass.is_some() || d.polar_inertia.is_some() || d.diametral_inertia.is_some();
        let geometric = d.outer_diameter.is_some()
            || d.bore.is_some()
            || d.width.is_some()
            || d.material.is_some();
        let (mass, polar_inertia, diametral_inertia) = match (direct, geometric) {
            (true, true) => {
                return Err(invalid(
                    file,
                    key,
                    "give either mass, polar_inertia and diametral_inertia, or \
                     outer_diameter, bore, width and material, not both",
                ))
            }
            (false, false) => {
                return Err(invalid(
                    file,
                    key,
                    "needs a mass (with polar_inertia and diametral_inertia) or an \
                     outer_diameter and width",
                ))
            }
            (true, false) => {
                let mass = positive(file, &format!("{key}.mass"), d.mass.unwrap_or(0.0))?;
                let ip = non_negative(
                    file,
                    &format!("{key}.polar_inertia"),
                    d.polar_inertia.unwrap_or(0.0),
                )?;
                let id = non_negative(
                    file,
                    &format!("{key}.diametral_inertia"),
                    d.diametral_inertia.unwrap_or(0.0),
                )?;
                (mass, ip, id)
            }
            (false, true) => {
                let Some(od) = d.outer_diameter else {
                    return Err(invalid(
                        file,
                        format!("{key}.outer_diameter"),
                        "is required with bore, width or material",
                    ));
                };
                let Some(width) = d.width else {
                    return Err(invalid(
                        file,
                        format!("{key}.width"),
                        "is required with outer_diameter",
                    ));
                };
                let od = positive(file, &format!("{key}.outer_diameter"), od)?;
                let width = positive(file, &format!("{key}.width"), width)?;
                let bore = non_negative(file, &format!("{key}.bore"), d.bore.unwrap_or(0.0))?;
                if bore >= od {
                    return Err(invalid(
                        file,
                        format!("{key}.bore"),
                        format!("bore {bore} m is not smaller than outer diameter {od} m"),
                    ));
                }
                let material = material_named(d.material.as_deref(), materials, file, &key)?;
                disk_inertias(material.density, od, bore, width)
            }
        };
        out.push(Disk {
            name,
            at,
            mass,
            polar_inertia,
            diametral_inertia,
        });
    }
    Ok(out)
}

/// Mass and inertias of a rigid disk of density `rho`, outer diameter `od`, bore `bore`
/// and width `w`: `m = rho pi w (D² - d²) / 4`, `Ip = m (D² + d²) / 8`,
/// `Id = Ip / 2 + m w² / 12`.
pub fn disk_inertias(rho: f64, od: f64, bore: f64, w: f64) -> (f64, f64, f64) {
    let m = rho * std::f64::consts::PI * w * (od * od - bore * bore) / 4.0;
    let ip = m * (od * od + bore * bore) / 8.0;
    (m, ip, ip / 2.0 + m * w * w / 12.0)
}

fn validate_supports(list: &[SupportFile], file: &Path) -> Result<Vec<Support>, CaseError> {
    let mut out = Vec::new();
    for (i, s) in list.iter().enumerate() {
        let name = s
            .name
            .clone()
            .unwrap_or_else(|| format!("support {}", i + 1));
        let key = format!("supports[{}] '{}'", i + 1, name);
        let at = node_at(file, &key, &s.at)?;
        let direct = |field: &str, v: Option<f64>| {
            non_negative(file, &format!("{key}.{field}"), v.unwrap_or(0.0))
        };
        let cross =
            |field: &str, v: Option<f64>| finite(file, &format!("{key}.{field}"), v.unwrap_or(0.0));
        let support = Support {
            name,
            at,
            lateral_stiffness: [
                [direct("kxx", s.kxx)?, cross("kxy", s.kxy)?],
                [cross("kyx", s.kyx)?, direct("kyy", s.kyy)?],
            ],
            axial_stiffness: direct("kzz", s.kzz)?,
            torsional_stiffness: direct("ktorsion", s.ktorsion)?,
            lateral_damping: [
                [direct("cxx", s.cxx)?, cross("cxy", s.cxy)?],
                [cross("cyx", s.cyx)?, direct("cyy", s.cyy)?],
            ],
            axial_damping: direct("czz", s.czz)?,
            torsional_damping: direct("ctorsion", s.ctorsion)?,
        };
        let all = support
            .lateral_stiffness
            .iter()
            .chain(&support.lateral_damping)
            .flatten()
            .chain([
                &support.axial_stiffness,
                &support.torsional_stiffness,
                &support.axial_damping,
                &support.torsional_damping,
            ]);
        if all.into_iter().all(|&v| v == 0.0) {
            return Err(invalid(
                file,
                key,
                "has no stiffness and no damping (give kxx, kyy, kzz, ktorsion, cxx, ...)",
            ));
        }
        out.push(support);
    }
    Ok(out)
}

fn read_stations(well: &WellFile, file: &Path, dir: &Path) -> Result<Vec<Station>, CaseError> {
    let (stations, key): (Vec<Station>, String) = match (&well.survey, &well.stations) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                file,
                "well",
                "give either `survey` (a CSV file) or `stations`, not both",
            ))
        }
        (None, None) => {
            return Err(invalid(
                file,
                "well",
                "no trajectory: give `survey` (a CSV file) or `stations`",
            ))
        }
        (None, Some(list)) => (
            list.iter()
                .map(|s| Station {
                    md: s[0],
                    inc_deg: s[1],
                    azi_deg: s[2],
                })
                .collect(),
            "well.stations".to_string(),
        ),
        (Some(path), None) => {
            let csv_path = dir.join(path);
            (
                read_survey_csv(&csv_path, file)?,
                format!("well.survey ({})", csv_path.display()),
            )
        }
    };
    if stations.len() < 2 {
        return Err(invalid(file, key, "needs at least two stations"));
    }
    for (i, s) in stations.iter().enumerate() {
        let at = format!("{key}: station {}", i + 1);
        if !(s.md.is_finite() && s.inc_deg.is_finite() && s.azi_deg.is_finite()) {
            return Err(invalid(file, at, "has a value that is not a number"));
        }
        if !(0.0..=180.0).contains(&s.inc_deg) {
            return Err(invalid(
                file,
                at,
                format!("inclination {} deg is outside 0..180", s.inc_deg),
            ));
        }
        if i == 0 && s.md.abs() > 1e-9 {
            return Err(invalid(
                file,
                at,
                format!("the first station must be at MD 0, got {}", s.md),
            ));
        }
        if i > 0 && s.md <= stations[i - 1].md {
            return Err(invalid(
                file,
                at,
                format!(
                    "survey MD not increasing: {} m after {} m",
                    s.md,
                    stations[i - 1].md
                ),
            ));
        }
    }
    Ok(stations)
}

fn read_survey_csv(path: &Path, case_file: &Path) -> Result<Vec<Station>, CaseError> {
    let key = format!("well.survey ({})", path.display());
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(|e| invalid(case_file, &key, format!("cannot read the survey: {e}")))?;
    let headers = reader
        .headers()
        .map_err(|e| invalid(case_file, &key, format!("cannot read the header: {e}")))?
        .clone();
    let column = |name: &str| -> Result<usize, CaseError> {
        headers
            .iter()
            .position(|h| h.eq_ignore_ascii_case(name))
            .ok_or_else(|| {
                invalid(
                    case_file,
                    &key,
                    format!("the header has no column `{name}` (expected md,inc,azi)"),
                )
            })
    };
    let (c_md, c_inc, c_azi) = (column("md")?, column("inc")?, column("azi")?);
    let mut stations = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let row = i + 2;
        let record = record.map_err(|e| invalid(case_file, &key, format!("line {row}: {e}")))?;
        let field = |c: usize, name: &str| -> Result<f64, CaseError> {
            let text = record.get(c).unwrap_or("");
            text.parse::<f64>().map_err(|_| {
                invalid(
                    case_file,
                    &key,
                    format!("line {row}: {name} \"{text}\" is not a number"),
                )
            })
        };
        stations.push(Station {
            md: field(c_md, "md")?,
            inc_deg: field(c_inc, "inc")?,
            azi_deg: field(c_azi, "azi")?,
        });
    }
    Ok(stations)
}

fn validate_sections(list: &[SectionFile], file: &Path) -> Result<Vec<Section>, CaseError> {
    if list.is_empty() {
        return Err(invalid(
            file,
            "well.sections",
            "no section: the hole is undefined",
        ));
    }
    let mut out: Vec<Section> = Vec::new();
    for (i, s) in list.iter().enumerate() {
        let key = format!("well.sections[{}]", i + 1);
        let name = s
            .name
            .clone()
            .unwrap_or_else(|| format!("section {}", i + 1));
        positive(file, &format!("{key}.bottom_md"), s.bottom_md)?;
        positive(file, &format!("{key}.diameter"), s.diameter)?;
        non_negative(file, &format!("{key}.friction"), s.friction)?;
        if let Some(prev) = out.last() {
            if s.bottom_md <= prev.bottom_md {
                return Err(invalid(
                    file,
                    format!("{key}.bottom_md"),
                    format!(
                        "section '{name}' ends at {} m, not below the section above it ({} m): \
                         sections are listed top down",
                        s.bottom_md, prev.bottom_md
                    ),
                ));
            }
        }
        out.push(Section {
            name,
            bottom_md: s.bottom_md,
            diameter: s.diameter,
            friction: s.friction,
        });
    }
    Ok(out)
}

fn validate_materials(
    map: &BTreeMap<String, MaterialFile>,
    file: &Path,
) -> Result<BTreeMap<String, Material>, CaseError> {
    if map.is_empty() {
        return Err(invalid(file, "materials", "no material is defined"));
    }
    let mut out = BTreeMap::new();
    for (name, m) in map {
        let key = format!("materials.{name}");
        let material = Material {
            name: name.clone(),
            density: positive(file, &format!("{key}.density"), m.density)?,
            young_modulus: positive(file, &format!("{key}.young_modulus"), m.young_modulus)?,
            poisson_ratio: m.poisson_ratio,
            shear_factor: positive(
                file,
                &format!("{key}.shear_factor"),
                m.shear_factor.unwrap_or(0.9),
            )?,
        };
        if !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
            return Err(invalid(
                file,
                format!("{key}.poisson_ratio"),
                format!("must lie in (-1, 0.5), got {}", m.poisson_ratio),
            ));
        }
        out.insert(name.clone(), material);
    }
    Ok(out)
}

fn validate_components(
    list: &[ComponentFile],
    materials: &BTreeMap<String, Material>,
    file: &Path,
) -> Result<Vec<Component>, CaseError> {
    if list.is_empty() {
        return Err(invalid(file, "string", "the string has no component"));
    }
    let mut out = Vec::new();
    for (i, c) in list.iter().enumerate() {
        let label = c.name.clone().unwrap_or_else(|| c.kind.clone());
        let key = format!("string[{}] '{}'", i + 1, label);
        let kind = match c.kind.as_str() {
            "bit" => ComponentKind::Bit,
            "stabilizer" => ComponentKind::Stabilizer,
            "collar" => ComponentKind::Collar,
            "pipe" => ComponentKind::Pipe,
            "drill_pipe" => ComponentKind::DrillPipe,
            other => {
                return Err(invalid(
                    file,
                    format!("{key}.type"),
                    format!(
                        "unknown component type \"{other}\" (expected bit, stabilizer, collar, \
                         pipe or drill_pipe)"
                    ),
                ))
            }
        };
        let length = positive(file, &format!("{key}.length"), c.length)?;
        let od = positive(file, &format!("{key}.od"), c.od)?;
        let id = non_negative(file, &format!("{key}.id"), c.id)?;
        if id >= od {
            return Err(invalid(
                file,
                format!("{key}.id"),
                format!("inner diameter {id} m is not smaller than outer diameter {od} m"),
            ));
        }
        let elements = count(file, &format!("{key}.elements"), c.elements.unwrap_or(1))?;
        let count_ = count(file, &format!("{key}.count"), c.count.unwrap_or(1))?;
        let material = material_named(c.material.as_deref(), materials, file, &key)?;
        let gauge_stiffness = match (c.stiffness, kind) {
            (Some(k), ComponentKind::Stabilizer) => {
                Some(positive(file, &format!("{key}.stiffness"), k)?)
            }
            (Some(_), _) => {
                return Err(invalid(
                    file,
                    format!("{key}.stiffness"),
                    "only a stabilizer takes a stiffness (other parts: [[supports]])",
                ))
            }
            (None, _) => None,
        };
        let tool_joint = match (&c.tool_joint, kind) {
            (Some(tj), ComponentKind::DrillPipe) => {
                let tkey = format!("{key}.tool_joint");
                let tj = ToolJoint {
                    length: positive(file, &format!("{tkey}.length"), tj.length)?,
                    od: positive(file, &format!("{tkey}.od"), tj.od)?,
                    id: non_negative(file, &format!("{tkey}.id"), tj.id)?,
                };
                if tj.id >= tj.od {
                    return Err(invalid(
                        file,
                        format!("{tkey}.id"),
                        format!(
                            "inner diameter {} m is not smaller than outer diameter {} m",
                            tj.id, tj.od
                        ),
                    ));
                }
                if 2.0 * tj.length >= length {
                    return Err(invalid(
                        file,
                        format!("{tkey}.length"),
                        format!(
                            "two tool joints of {} m do not fit in a joint of {} m",
                            tj.length, length
                        ),
                    ));
                }
                Some(tj)
            }
            (Some(_), _) => {
                return Err(invalid(
                    file,
                    format!("{key}.tool_joint"),
                    "only a drill_pipe has tool joints",
                ))
            }
            (None, _) => None,
        };
        if kind == ComponentKind::DrillPipe {
            if i + 1 != list.len() {
                return Err(invalid(
                    file,
                    format!("{key}.type"),
                    "drill_pipe fills the string up to the surface: it must be the last \
                     (uppermost) component",
                ));
            }
            if c.count.is_some() {
                return Err(invalid(
                    file,
                    format!("{key}.count"),
                    "drill_pipe is repeated up to the surface: it takes no count",
                ));
            }
        }
        out.push(Component {
            kind,
            name: label,
            count: count_,
            length,
            od,
            id,
            elements,
            material,
            tool_joint,
            gauge_stiffness,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
name = "minimal"
[well]
stations = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 100.0
diameter = 0.3
friction = 0.2
[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3
[[string]]
type = "pipe"
length = 50.0
od = 0.1
id = 0.05
elements = 10
"#;

    fn parse(text: &str) -> Result<Case, CaseError> {
        Case::from_str_in(text, Path::new("test.toml"), Path::new("."))
    }

    #[test]
    fn minimal_case_has_the_documented_defaults() {
        let case = parse(MINIMAL).expect("valid");
        assert_eq!(case.contact.stiffness, 1.0e7);
        assert_eq!(case.contact.regularization, 7.0e7);
        assert_eq!(case.loads.gravity, 9.81);
        assert_eq!(case.campbell.modes, 10);
        assert_eq!(case.campbell.speeds_rpm.len(), 61);
        assert!(case.statics.friction && case.statics.tension_stiffening);
        assert_eq!(case.components[0].material.shear_factor, 0.9);
        assert!(case.constraints.is_none());
    }

    #[test]
    fn unknown_key_is_named() {
        let text = MINIMAL.replace("friction = 0.2", "friction = 0.2\nfricton = 0.3");
        let err = parse(&text).expect_err("unknown key").to_string();
        assert!(err.contains("fricton"), "{err}");
    }

    #[test]
    fn speed_range_includes_the_end() {
        let text = format!(
            "{MINIMAL}\n[campbell]\nspeeds_rpm = {{ from = 0.0, to = 25.0, step = 10.0 }}\n"
        );
        let case = parse(&text).expect("valid");
        assert_eq!(case.campbell.speeds_rpm, vec![0.0, 10.0, 20.0, 25.0]);
    }
}
