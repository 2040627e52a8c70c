//! Case files: the TOML contract of `docs/case-format.md`, read and validated into
//! plain structs that the later stages consume.
//!
//! Every key of the format is accepted, unknown keys are rejected (a typo must not
//! silently change a result), and every check names the file and the key.
//!
//! - `file`: the serde structs of the file as written;
//! - `validate`: the checks turning them into the structs below;
//! - `survey`: the stations, from an inline table or a CSV file;
//! - `units`: the `[units]` table and values with their unit, converted to SI on the
//!   parsed tree before `file` reads it;
//! - `warning`: a warning with typed quantities, shown in a unit system.

mod file;
mod survey;
pub mod units;
mod validate;
pub mod warning;

pub use warning::Warning;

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
    /// `swirl_ratio` of this section, overriding `[fluid] swirl_ratio`.
    pub swirl: Option<Swirl>,
}

/// How fast the fluid of the annulus turns, as a fraction `s` of the pipe's speed
/// (MODEL.md §13 "Swirl ratio"): the outer-fluid matrices use `s Ω` where the paper uses
/// `Ω/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Swirl {
    /// A given `s` (the paper's 0.5 by default).
    Ratio(f64),
    /// The area mean of laminar Couette flow between each element and its hole
    /// (`model::mesh::couette_swirl_ratio`).
    Couette,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub name: String,
    pub density: f64,
    pub young_modulus: f64,
    pub poisson_ratio: f64,
    /// beta of the reduced shear section `beta S`, when the case gives it; otherwise each
    /// section takes Cowper's value for its own hollow circle
    /// ([`crate::model::section::cowper_shear_factor`]).
    pub shear_factor: Option<f64>,
    /// Minimum yield strength (Pa), for the tension and torsion limits of the
    /// torque-and-drag figure (API RP 7G); `None` when the case does not give it.
    pub yield_strength: Option<f64>,
    /// Endurance (fatigue) limit of the alternating bending stress (Pa): the default limit
    /// of the forced response's safe speeds for the elements of this material; `None`
    /// when the case does not give it.
    pub endurance_limit: Option<f64>,
    /// API 5DP drill-pipe grade (`grade = "S-135"`), for the fatigue stage's strengths and
    /// RP 7G endurance lines (`crate::fatigue`); `None` when the case does not give it.
    pub grade: Option<Grade>,
    /// The S-N curve, mean-stress correction and stress concentration factors of the
    /// fatigue stage (`fatigue = { ... }`, or the grade's defaults); `None` without either.
    pub fatigue: Option<MaterialFatigue>,
}

/// API Spec 5DP drill-pipe grades.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grade {
    E75,
    X95,
    G105,
    S135,
}

impl Grade {
    pub const ALL: [Grade; 4] = [Grade::E75, Grade::X95, Grade::G105, Grade::S135];

    pub fn name(self) -> &'static str {
        match self {
            Grade::E75 => "E-75",
            Grade::X95 => "X-95",
            Grade::G105 => "G-105",
            Grade::S135 => "S-135",
        }
    }

    pub fn from_name(name: &str) -> Option<Grade> {
        Grade::ALL.into_iter().find(|g| g.name() == name)
    }

    /// Minimum yield and minimum tensile strength (psi) of API Spec 5DP, Table C.4.
    fn strengths_psi(self) -> (f64, f64) {
        match self {
            Grade::E75 => (75_000.0, 100_000.0),
            Grade::X95 => (95_000.0, 105_000.0),
            Grade::G105 => (105_000.0, 115_000.0),
            Grade::S135 => (135_000.0, 145_000.0),
        }
    }

    /// The endurance limit at zero tension of API RP 7G's permissible-dogleg lines (psi):
    /// grade E 18 000 (its quadratic at zero tension), grade S 20 000; none for X and G.
    pub fn rp7g_endurance_psi(self) -> Option<f64> {
        match self {
            Grade::E75 => Some(18_000.0),
            Grade::S135 => Some(20_000.0),
            Grade::X95 | Grade::G105 => None,
        }
    }

    /// Minimum yield strength (Pa).
    pub fn yield_strength(self) -> f64 {
        self.strengths_psi().0 * units::PSI
    }

    /// Minimum tensile strength (Pa).
    pub fn tensile_strength(self) -> f64 {
        self.strengths_psi().1 * units::PSI
    }
}

/// An S-N curve: cycles to failure against a fully reversed stress amplitude
/// (`crate::fatigue::sn_curve` evaluates it; docs/fatigue.md gives the sources).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SnCurve {
    /// Basquin: `σ_a = σ_f' (2N)^b`, infinite life at or below the endurance limit.
    Basquin {
        /// σ_f' (Pa).
        coefficient: f64,
        /// b (< 0).
        exponent: f64,
        /// σ_e (Pa); `None`: no endurance limit.
        endurance_limit: Option<f64>,
    },
    /// Shigley's estimated curve: `S = a N^b` through `(10³, f S_ut)` and `(10⁶, S_e)`,
    /// `f` = 0.9, infinite life at or below `S_e`.
    Shigley {
        /// S_ut (Pa).
        tensile_strength: f64,
        /// S_e (Pa).
        endurance_limit: f64,
    },
}

/// Shigley's fraction `f` of the tensile strength at 10³ cycles (`SnCurve::Shigley`).
pub const SHIGLEY_FRACTION: f64 = 0.9;

/// The mean-stress correction of the S-N curve's amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeanStress {
    /// `σ_ar = σ_a / (1 − σ_m / S_ut)`.
    Goodman,
    /// `σ_ar = σ_a / (1 − (σ_m / S_ut)²)`.
    Gerber,
    /// `σ_ar = σ_a`.
    None,
}

/// A material's fatigue data (`[materials.x] fatigue = { ... }`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialFatigue {
    pub curve: SnCurve,
    pub mean_stress: MeanStress,
    /// S_ut (Pa) of the mean-stress correction (`None` only with `mean_stress = "none"`).
    pub tensile_strength: Option<f64>,
    /// Stress concentration factor of the pipe body (the slip area below the box).
    pub scf_body: f64,
    /// Stress concentration factor of the connection (the tool joints' sections).
    pub scf_connection: f64,
    /// Endurance limit (Pa) at zero mean stress, for the permissible dogleg of a grade
    /// without an RP 7G line (the curve's own, `None` for a Basquin curve without one).
    pub endurance_limit: Option<f64>,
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
    /// `[fluid] swirl_ratio`: the swirl of every section that does not give its own.
    pub swirl: Swirl,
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

/// A bit load against rotary speed (`wob` or `tob` written as
/// `{ rpm = [...], value = [...] }`; docs/speed-dependent-loads.md): piecewise linear
/// between its points, defined from its first to its last rpm only (no extrapolation).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadTable {
    /// rpm, strictly increasing, >= 0.
    pub rpm: Vec<f64>,
    /// N or N·m, >= 0.
    pub value: Vec<f64>,
}

impl LoadTable {
    /// First and last rpm of the table.
    pub fn range(&self) -> (f64, f64) {
        (
            self.rpm.first().copied().unwrap_or(0.0),
            self.rpm.last().copied().unwrap_or(0.0),
        )
    }

    /// The load at `rpm` (linear between the points; `None` outside the table).
    pub fn at(&self, rpm: f64) -> Option<f64> {
        let (lo, hi, t) = hat_weights(&self.rpm, rpm)?;
        Some((1.0 - t) * self.value[lo] + t * self.value[hi])
    }
}

/// The interval of the increasing `knots` holding `x` and the weight of its upper end:
/// `x = (1 − t) knots[lo] + t knots[hi]`, `t` = 0 exactly at a knot (`lo = hi` there).
/// `None` outside `[first, last]`.
pub fn hat_weights(knots: &[f64], x: f64) -> Option<(usize, usize, f64)> {
    let (&first, &last) = (knots.first()?, knots.last()?);
    if !(x >= first && x <= last) {
        return None;
    }
    if let Some(k) = knots.iter().position(|&r| r == x) {
        return Some((k, k, 0.0));
    }
    let hi = knots.iter().position(|&r| r > x)?;
    let lo = hi.checked_sub(1)?;
    Some((lo, hi, (x - knots[lo]) / (knots[hi] - knots[lo])))
}

/// [`hat_weights`] at `x`, or the end knot's `(k, k, 0)` outside (for rounding at the end
/// knots and the at-rest checks: user speeds are validated inside the tables).
pub fn knot_weights(knots: &[f64], x: f64) -> (usize, usize, f64) {
    let last = knots.len().saturating_sub(1);
    match hat_weights(knots, x) {
        Some(w) => w,
        None if knots.first().is_some_and(|&f| x < f) => (0, 0, 0.0),
        None => (last, last, 0.0),
    }
}

/// A knot of the speed-dependent loads: the statics, prestress and basis are solved
/// with these loads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadKnot {
    pub rpm: f64,
    /// N.
    pub wob: f64,
    /// N·m.
    pub tob: f64,
}

/// Speed-dependent WOB and TOB: tables against rpm, interpolated between knots
/// (docs/speed-dependent-loads.md).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedLoads {
    /// The tables as written (`None`: that load is the constant of `Loads`).
    pub wob: Option<LoadTable>,
    pub tob: Option<LoadTable>,
    /// The union of the tables' rpm within the range where both are defined, with the
    /// loads there; the first knot's loads are `Case::loads` (the static outputs').
    pub knots: Vec<LoadKnot>,
}

impl SpeedLoads {
    /// rpm of the knots.
    pub fn knot_rpm(&self) -> Vec<f64> {
        self.knots.iter().map(|k| k.rpm).collect()
    }

    /// The distinct (wob, tob) pairs of the knots in order of first appearance, and the
    /// index of each knot's pair (a load repeated at two knots is solved once).
    pub fn distinct_loads(&self) -> (Vec<(f64, f64)>, Vec<usize>) {
        let mut loads: Vec<(f64, f64)> = Vec::new();
        let index = self
            .knots
            .iter()
            .map(|k| match loads.iter().position(|&l| l == (k.wob, k.tob)) {
                Some(i) => i,
                None => {
                    loads.push((k.wob, k.tob));
                    loads.len() - 1
                }
            })
            .collect();
        (loads, index)
    }

    /// Whether the loads change with speed (more than one distinct pair).
    pub fn varies(&self) -> bool {
        self.distinct_loads().0.len() > 1
    }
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

/// Mass and inertias of a rigid disk of density `rho`, outer diameter `od`, bore `bore`
/// and width `w`: `m = rho pi w (D² - d²) / 4`, `Ip = m (D² + d²) / 8`,
/// `Id = Ip / 2 + m w² / 12`.
pub fn disk_inertias(rho: f64, od: f64, bore: f64, w: f64) -> (f64, f64, f64) {
    let m = rho * std::f64::consts::PI * w * (od * od - bore * bore) / 4.0;
    let ip = m * (od * od + bore * bore) / 8.0;
    (m, ip, ip / 2.0 + m * w * w / 12.0)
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

#[derive(Debug, Clone, PartialEq)]
pub struct StaticSettings {
    pub friction: bool,
    pub tension_stiffening: bool,
    pub tolerance: f64,
    pub max_iterations: usize,
    /// The rig operation the static solution is for (docs/torque-drag.md).
    pub operation: Operation,
    /// The operations of the torque-and-drag table (`td.csv`); the first is `operation`.
    pub operations: Vec<Operation>,
    /// Axial speed of the string for `rotating_while_tripping` (m/s, positive = into the
    /// hole, negative = pulling out).
    pub trip_speed: f64,
    /// Rotary speed for `rotating_while_tripping` (rpm).
    pub rpm: Option<f64>,
    /// Torque on bit of the off-bottom operations (N.m; default 0).
    pub off_bottom_torque: f64,
    /// The pipe is straight when unloaded: the bending of its centre line is loaded as an
    /// initial curvature (`statics::loads::centre_line_dofs`) instead of being stress-free
    /// (MODEL.md §2). No file key: the fatigue stage sets it on its own solves
    /// (docs/fatigue.md), where a tool joint must not follow the hole's curvature for free.
    pub straight_pipe: bool,
}

/// A rig operation: which loads act at the bit and which way the string slides against
/// the wall (the direction of the friction force, opposing the contact point's velocity).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operation {
    /// Drilling with the string rotating: the case's WOB and TOB, friction
    /// circumferential (the paper's Eq. 15; the default).
    RotatingOnBottom,
    /// Rotating off bottom: WOB 0, TOB = `off_bottom_torque`, friction circumferential.
    RotatingOffBottom,
    /// Pick-up: the string pulled out, not rotating; WOB 0, TOB 0, friction axial
    /// (downhole, opposing the upward motion).
    TrippingOut,
    /// Slack-off: the string lowered, not rotating; WOB 0, TOB 0, friction axial (uphole).
    TrippingIn,
    /// Drilling with a motor, the string not rotating: the case's WOB, TOB 0 at the string
    /// (the motor's reactive torque is not modelled), friction axial (uphole).
    Sliding,
    /// Rotating and moving axially (reaming, back-reaming): WOB 0, TOB =
    /// `off_bottom_torque`, friction split between axial and circumferential by the ratio
    /// of `trip_speed` to the contact point's surface speed `Ω Re`.
    RotatingWhileTripping,
}

impl Operation {
    pub const ALL: [Operation; 6] = [
        Operation::RotatingOnBottom,
        Operation::RotatingOffBottom,
        Operation::TrippingOut,
        Operation::TrippingIn,
        Operation::Sliding,
        Operation::RotatingWhileTripping,
    ];

    /// The name in the case file and in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Operation::RotatingOnBottom => "rotating_on_bottom",
            Operation::RotatingOffBottom => "rotating_off_bottom",
            Operation::TrippingOut => "tripping_out",
            Operation::TrippingIn => "tripping_in",
            Operation::Sliding => "sliding",
            Operation::RotatingWhileTripping => "rotating_while_tripping",
        }
    }

    pub fn from_name(name: &str) -> Option<Operation> {
        Operation::ALL.into_iter().find(|op| op.name() == name)
    }
}

/// How the friction force of a contact is split (MODEL.md §5 extended,
/// docs/torque-drag.md): the contact point's velocity relative to the wall is
/// `v_axial e_z + Ω Re e_t`; the Coulomb force `mu N` opposes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionSplit {
    /// Fraction of `mu N` acting circumferentially (opposing a positive rotation), in [0, 1].
    pub circumferential: f64,
    /// Signed fraction of `mu N` acting along the node's z axis (downhole positive), in
    /// [-1, 1]: +1 when the string moves up (pick-up), -1 when it moves down.
    pub axial: f64,
}

impl StaticSettings {
    /// The friction split at a contact of outer radius `re` (m) for this operation.
    pub fn friction_split(&self, re: f64) -> FrictionSplit {
        let (circumferential, axial) = match self.operation {
            Operation::RotatingOnBottom | Operation::RotatingOffBottom => (1.0, 0.0),
            Operation::TrippingOut => (0.0, 1.0),
            Operation::TrippingIn | Operation::Sliding => (0.0, -1.0),
            Operation::RotatingWhileTripping => {
                let surface = self.rpm.unwrap_or(0.0) * std::f64::consts::PI / 30.0 * re;
                let v = self.trip_speed;
                let speed = surface.hypot(v);
                if speed > 0.0 {
                    (surface / speed, -v / speed)
                } else {
                    (1.0, 0.0)
                }
            }
        };
        FrictionSplit {
            circumferential,
            axial,
        }
    }

    /// Whether the bit is on bottom in this operation: drilling (`rotating_on_bottom`,
    /// and `sliding` with a WOB). Off bottom (tripping, rotating off bottom, rotating
    /// while tripping, sliding with no WOB) the default constraints leave the bit's
    /// lateral dofs free: it lies in the hole and meets the wall like any node
    /// (`crate::model::dofs::DofMap::new`, docs/torque-drag.md).
    pub fn bit_on_bottom(&self, loads: &Loads) -> bool {
        match self.operation {
            Operation::RotatingOnBottom => true,
            Operation::Sliding => loads.wob > 0.0,
            Operation::RotatingOffBottom
            | Operation::RotatingWhileTripping
            | Operation::TrippingOut
            | Operation::TrippingIn => false,
        }
    }

    /// WOB and TOB (N, N.m) of this operation, from the case's `[loads]`.
    pub fn bit_loads(&self, loads: &Loads) -> (f64, f64) {
        match self.operation {
            Operation::RotatingOnBottom => (loads.wob, loads.tob),
            Operation::RotatingOffBottom | Operation::RotatingWhileTripping => {
                (0.0, self.off_bottom_torque)
            }
            Operation::TrippingOut | Operation::TrippingIn => (0.0, 0.0),
            Operation::Sliding => (loads.wob, 0.0),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct CampbellSettings {
    pub speeds_rpm: Vec<f64>,
    pub modes: usize,
    pub excitation_orders: Vec<f64>,
    /// `[campbell] kinds`: at least this many modes of each kind in the basis
    /// (flexural, torsional, longitudinal; 0 = no demand).
    pub kinds: [usize; 3],
}

/// `[td]`: bit depths and friction factors of the broomstick plot.
#[derive(Debug, Clone, PartialEq)]
pub struct TdSettings {
    /// Bit depths (MD, m), increasing; `None` = 10 depths from a tenth of the string's
    /// length to all of it.
    pub bit_depths: Option<Vec<f64>>,
    /// Friction factors, one curve each (applied to every well section).
    pub friction_factors: Vec<f64>,
    /// Rig readings `(bit MD m, hook load N)` to overlay and fit the friction factor to.
    pub hook_load_readings: Vec<(f64, f64)>,
    /// The line of each reading in its file (for messages).
    pub readings_rows: Vec<u64>,
    /// The readings' file, when given.
    pub readings_file: Option<PathBuf>,
    /// The operation the readings were taken in (tripping_out by default).
    pub readings_operation: Operation,
    /// Spacing of the stiff-string points (m); `None`: at every bit depth.
    pub stiff_step: Option<f64>,
}

/// `[fatigue]`: what the fatigue stage adds to the static bending stress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FatigueDynamic {
    /// The static rotating bending stress alone.
    None,
    /// Plus the forced response's alternating stress (docs/fatigue.md).
    Response,
}

/// One interval of the drilling schedule (`[[fatigue.schedule]]`): the bit drills from
/// `from_md` to `to_md` at `rop`, the string turning at `rpm`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleInterval {
    pub from_md: f64,
    pub to_md: f64,
    /// Rate of penetration (m/s).
    pub rop: f64,
    pub rpm: f64,
    /// WOB of the interval (N); `None`: the case's.
    pub wob: Option<f64>,
    /// The rig operation of the interval's static solves (rotating on bottom by default).
    pub operation: Operation,
}

/// `[fatigue]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FatigueSettings {
    pub dynamic: FatigueDynamic,
    pub schedule: Vec<ScheduleInterval>,
    /// Bit-depth step of the schedule's static solves (m).
    pub step: f64,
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
    /// WOB and TOB: the constants, or the first knot's of `speed_loads`.
    pub loads: Loads,
    /// `wob` / `tob` tables against rpm (`None`: constant loads).
    pub speed_loads: Option<SpeedLoads>,
    pub components: Vec<Component>,
    /// `None` = the paper's defaults (top clamped, bit u = v = 0); `Some(empty)` = none.
    pub constraints: Option<Vec<Constraint>>,
    pub disks: Vec<Disk>,
    pub supports: Vec<Support>,
    pub statics: StaticSettings,
    pub campbell: CampbellSettings,
    /// `[td]`: the broomstick plot of `drillstring td` (defaults when absent).
    pub td: TdSettings,
    /// The case's units (`[units]`): every value above is already SI; these are for
    /// showing results in the units the case was written in.
    pub units: units::UnitSystem,
    /// The harmonic excitations of the forced response (none: no response is run).
    pub excitations: Vec<Excitation>,
    pub response: ResponseSettings,
    /// `[map] wob`: the WOB values (N) of an operating map (empty: none given).
    pub map_wob: Vec<f64>,
    /// `[fatigue]` (`None`: no fatigue stage).
    pub fatigue: Option<FatigueSettings>,
    /// `[simulate]`: the time-domain run of `drillstring simulate` (`None`: not given;
    /// only that command reads it).
    pub simulate: Option<SimulateSettings>,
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
        let syntax = |e: toml::de::Error| CaseError::Syntax {
            file: file.to_path_buf(),
            message: syntax_message(text, &e),
        };
        // Units first, on the parsed tree (`units.rs`); serde then reads SI numbers.
        let mut tree: toml::Table = toml::from_str(text).map_err(syntax)?;
        let had_units = tree.contains_key("units");
        let (units, changed) =
            units::convert(&mut tree).map_err(|e| invalid(file, e.key, e.message))?;
        let raw: file::CaseFile = if changed || had_units {
            match toml::Value::Table(tree.clone()).try_into() {
                Ok(raw) => raw,
                // The tree's errors carry no place: read its text again to name the key.
                Err(e) => return Err(keyed(file, &toml::to_string(&tree).unwrap_or_default(), e)),
            }
        } else {
            // Nothing converted: read the text itself, whose errors carry their place.
            toml::from_str(text).map_err(|e| keyed(file, text, e))?
        };
        validate::validate(raw, file, dir, units)
    }

    /// Total length of the BHA: every component that is not drill pipe.
    pub fn bha_length(&self) -> f64 {
        self.components
            .iter()
            .filter(|c| c.kind != ComponentKind::DrillPipe)
            .map(|c| c.length * c.count as f64)
            .sum()
    }
}

/// A serde error of the case's structure (a wrong type, a missing or unknown key), named
/// by the key it is at (`string[1].count: invalid type: floating point `5.0`, expected
/// usize`); the line of `text` only when no key holds it.
fn keyed(file: &Path, text: &str, e: toml::de::Error) -> CaseError {
    let e = match e.span() {
        Some(_) => e,
        None => toml::from_str::<file::CaseFile>(text).err().unwrap_or(e),
    };
    match e.span().and_then(|s| key_at(text, s.start)) {
        Some(key) => invalid(file, key, e.message().trim()),
        None => CaseError::Syntax {
            file: file.to_path_buf(),
            message: syntax_message(text, &e),
        },
    }
}

/// The dotted key of the innermost value of `text` whose span holds the byte `at`
/// (array elements counted from 1, as every message of the case counts them).
fn key_at(text: &str, at: usize) -> Option<String> {
    use toml::de::{DeTable, DeValue};
    fn value(v: &toml::Spanned<DeValue>, at: usize, path: &str, best: &mut Option<String>) {
        if v.span().contains(&at) {
            *best = Some(path.to_string());
        }
        match v.get_ref() {
            DeValue::Table(t) => table(t, at, path, best),
            DeValue::Array(a) => {
                for (i, item) in a.iter().enumerate() {
                    value(item, at, &format!("{path}[{}]", i + 1), best);
                }
            }
            _ => {}
        }
    }
    fn table(t: &DeTable, at: usize, path: &str, best: &mut Option<String>) {
        for (k, v) in t.iter() {
            let key = match path {
                "" => k.get_ref().to_string(),
                _ => format!("{path}.{}", k.get_ref()),
            };
            if k.span().contains(&at) {
                *best = Some(key.clone());
            }
            value(v, at, &key, best);
        }
    }
    let root = DeTable::parse(text).ok()?;
    let mut best = None;
    table(root.get_ref(), at, "", &mut best);
    best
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

/// What drives a forced response (MODEL.md §12, docs/forced-response.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExcitationKind {
    /// A rotating force `m e ω²` (`amplitude` holds `m e`, kg·m).
    Unbalance,
    /// A rotating lateral force (N), forward for a positive order.
    Lateral,
    /// An axial force (N) along the nodal z axis.
    Axial,
    /// A torque (N·m) about the nodal z axis.
    Torsional,
}

impl ExcitationKind {
    /// The name in the case file.
    pub fn label(self) -> &'static str {
        match self {
            ExcitationKind::Unbalance => "unbalance",
            ExcitationKind::Lateral => "bit_lateral",
            ExcitationKind::Axial => "bit_axial",
            ExcitationKind::Torsional => "bit_torsional",
        }
    }
}

/// One harmonic excitation at `ω = order Ω`.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    pub name: String,
    pub kind: ExcitationKind,
    pub at: ConstraintAt,
    /// Multiple of the rotation speed; negative = a backward-rotating lateral force.
    pub order: f64,
    /// N, N·m, or kg·m (`m e` of an unbalance).
    pub amplitude: f64,
    /// Phase φ of the force `F cos(ωt + φ)`, degrees.
    pub phase_deg: f64,
}

/// Full banded model or pseudo-modal basis for the forced response.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResponseModel {
    Full,
    Reduced,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ResponseSettings {
    /// MDs (m) whose amplitudes are written at every speed.
    pub probes: Vec<f64>,
    /// Pa: the summed alternating bending stress a safe speed stays below: the explicit
    /// `[response] stress_limit`, else the fallback 1e8 for the elements whose material
    /// has no `endurance_limit` (`response::windows::node_limits`).
    pub stress_limit: f64,
    /// Whether `stress_limit` was written in the case (it then applies to every element,
    /// whatever the materials' endurance limits).
    pub stress_limit_given: bool,
    /// 1/s: the growth rate a safe speed stays at or below.
    pub growth_rate_limit: f64,
    pub model: ResponseModel,
    /// `[response] separation_margin` (fraction, default 0.10): an excitation of order k
    /// is resonant at a speed when `|k rpm/60 − f_i| < margin · f_i` for a mode i
    /// (MODEL.md §13, docs/forced-response.md).
    pub separation_margin: f64,
    /// `[response] amplification_factor_limit` (default 2.5, API 617 / API 684): a mode
    /// whose amplification factor `1/(2ζ)` is below it is critically damped and needs no
    /// separation margin.
    pub amplification_factor_limit: f64,
    /// `[response] instability`: how unstable speeds are judged.
    pub instability: InstabilityJudgement,
}

/// `[response] instability`: how a speed with a growing mode is judged. Only the linear
/// judgement (the growth rate of the Campbell diagram against `growth_rate_limit`) exists:
/// `"simulate"` needs the time-domain solver, which this build does not have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstabilityJudgement {
    Linear,
}

/// The top's speed against time (`[simulate] speed_rpm`).
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedSchedule {
    /// A constant speed (rpm).
    Constant(f64),
    /// Piecewise linear in time between the points (s, rpm), constant before the first
    /// and after the last.
    Table { time: Vec<f64>, rpm: Vec<f64> },
}

impl SpeedSchedule {
    /// The speed (rpm) at time `t` (s).
    pub fn rpm_at(&self, t: f64) -> f64 {
        match self {
            SpeedSchedule::Constant(rpm) => *rpm,
            SpeedSchedule::Table { time, rpm } => {
                let n = time.len();
                if t <= time[0] {
                    return rpm[0];
                }
                if t >= time[n - 1] {
                    return rpm[n - 1];
                }
                let k = time.partition_point(|&x| x <= t).clamp(1, n - 1);
                let (t0, t1) = (time[k - 1], time[k]);
                rpm[k - 1] + (rpm[k] - rpm[k - 1]) * (t - t0) / (t1 - t0)
            }
        }
    }
}

/// A lateral velocity given to one node at the start (`[simulate] kick`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kick {
    /// MD (m) of the node kicked (the nearest node).
    pub at: f64,
    /// m/s, towards the high side of the hole (the nodal x axis in a vertical hole).
    pub velocity: f64,
}

/// The regularized Coulomb law of the time domain (MODEL.md §13, docs/time-domain.md):
/// `mu(v) = (mu_d + (mu_s - mu_d) exp(-|v| / velocity)) tanh(|v| / regularization)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulateFriction {
    /// `mu_s` (`None`: each well section's friction factor).
    pub static_factor: Option<f64>,
    /// `mu_d` (`None`: the static factor, or `ratio` times it).
    pub dynamic_factor: Option<f64>,
    /// `mu_d / mu_s` at every node (each node's own `mu_s`), instead of `dynamic_factor`.
    pub ratio: Option<f64>,
    /// m/s: the Stribeck decay velocity from `mu_s` to `mu_d`.
    pub velocity: f64,
    /// m/s: the slip velocity of the tanh regularization of the sign.
    pub regularization: f64,
}

/// `[simulate]` (docs/case-format.md, docs/time-domain.md).
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateSettings {
    /// s.
    pub duration: f64,
    /// s: the interval of the rows of `timeseries.csv` and `probes.csv`.
    pub output_interval: f64,
    /// s: the nominal step (halved through hard contact events when Newton needs it).
    pub time_step: f64,
    /// The local error per step the adaptive step keeps to (relative to the largest
    /// displacement), `None`: the fixed `time_step`.
    pub tolerance: Option<f64>,
    pub speed: SpeedSchedule,
    /// MDs (m) of the probes; empty: the defaults (bit, stabilizers, mid free spans).
    pub probes: Vec<f64>,
    pub kick: Option<Kick>,
    pub friction: SimulateFriction,
    /// The generalized-alpha integrator's spectral radius at infinite frequency.
    pub spectral_radius: f64,
    /// The wall contact's coefficient of restitution (0 < e ≤ 1; 1: no contact damping,
    /// MODEL.md §5 as it stands; docs/model-notes.md).
    pub restitution: f64,
    /// `[simulate] top`: how the top turns (`speed` holds the schedule `speed`).
    pub top: TopDrive,
    /// `[simulate] bit` (`None`: the case's WOB and TOB held constant, as issue 28's).
    pub bit: Option<BitSettings>,
}

/// `[simulate] top` (docs/stick-slip.md). In both modes `SimulateSettings::speed` is the
/// set-point: imposed (`Speed`) or followed by a PI controller (`Pi`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TopDrive {
    /// The top's speed imposed (its rotation held to the schedule).
    Speed,
    /// A speed controller on the top drive's inertia:
    /// `J theta'' = kp (Omega_sp - theta') + ki ∫ (Omega_sp - theta') dt
    ///  + kd (Omega_sp' - theta'') - torque of the string`.
    Pi {
        /// kg·m².
        inertia: f64,
        /// N·m·s/rad.
        kp: f64,
        /// N·m/rad.
        ki: f64,
        /// N·m·s²/rad (kg·m²): the derivative gain on the speed error.
        kd: f64,
    },
}

/// What holds the bit axially (`[simulate] bit.mode`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BitMode {
    /// Off bottom: no bit force, only the wall's friction acts.
    OffBottom,
    /// The hook lowered at a constant rate (m/s): the top held to the descent.
    Rop(f64),
    /// A constant hook load (the static one, so that the static WOB is the case's).
    Wob,
}

/// The Richard–Germay–Detournay bit–rock law (MODEL.md §13, docs/stick-slip.md), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BitSettings {
    pub mode: BitMode,
    /// m: the bit radius a.
    pub radius: f64,
    /// The number of blades N.
    pub blades: f64,
    /// Pa: the intrinsic specific energy ε.
    pub epsilon: f64,
    /// The ratio ζ of the vertical to the horizontal cutting force.
    pub zeta: f64,
    /// Pa: the contact stress σ under the wear flats.
    pub sigma: f64,
    /// m: the total wear-flat length l.
    pub wear_length: f64,
    /// The friction coefficient μ of the wear flats.
    pub mu: f64,
    /// The bit's geometry number γ.
    pub gamma: f64,
    /// N: `bit.wob` of mode `wob` as given (it must be the case's static WOB).
    pub wob: Option<f64>,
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
        assert_eq!(case.components[0].material.shear_factor, None);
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
