//! Field units: the `[units]` table of a case, values written with their unit
//! (`od = "6.25 in"`), and the conversion of every dimensional value to the units the
//! program computes in (SI, with angles in degrees and speeds in rpm).
//!
//! The conversion is one pass over the parsed TOML tree, **before** serde reads it into
//! the structs of `file.rs`, so the rest of the program sees SI `f64` only. Three tables
//! hold everything:
//!
//! - [`ATOMS`]: every unit symbol with its exact factor to SI and its source; compound
//!   units (`kft.lbf`, `lbf/in`, `deg/100ft`, `N.m.s/rad`) are products and quotients of
//!   atoms, with integer powers (`ft3`, `m/s2`, `m^2`) and numeric multipliers (`30m`);
//! - [`SYSTEMS`]: the unit of each [`Quantity`] in the systems `si`, `metric`, `oilfield`;
//! - [`KEYS`]: the quantity of every numeric key of the case format. **A new case key
//!   with a unit is one line there** (`("excitations[].amplitude", ...)`); a numeric key
//!   missing from it is an error in any system but plain SI, so a forgotten line cannot
//!   silently read feet as metres.
//!
//! [`UnitSystem`] is the chosen system after its overrides: the case's units for the
//! outputs (terminal, plots, `--output-units case`), through [`UnitSystem::show`].

use std::fmt;

// ---------------------------------------------------------------------------
// Dimensions and units.
// ---------------------------------------------------------------------------

/// Exponents of length, mass, time and plane angle. The angle is kept as its own
/// dimension so that `regularization = "3 deg/30m"` or `ktorsion = "5 N.m"` (a
/// torsional stiffness is per radian) are caught.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dim {
    pub length: i8,
    pub mass: i8,
    pub time: i8,
    pub angle: i8,
}

const fn dim(length: i8, mass: i8, time: i8, angle: i8) -> Dim {
    Dim {
        length,
        mass,
        time,
        angle,
    }
}

impl Dim {
    fn pow(self, p: i8) -> Dim {
        dim(
            self.length * p,
            self.mass * p,
            self.time * p,
            self.angle * p,
        )
    }
    fn times(self, o: Dim) -> Dim {
        // Saturating: a unit of absurd powers gets a dimension that matches nothing.
        dim(
            self.length.saturating_add(o.length),
            self.mass.saturating_add(o.mass),
            self.time.saturating_add(o.time),
            self.angle.saturating_add(o.angle),
        )
    }
}

const NONE: Dim = dim(0, 0, 0, 0);
const LENGTH: Dim = dim(1, 0, 0, 0);
const MASS: Dim = dim(0, 1, 0, 0);
const TIME: Dim = dim(0, 0, 1, 0);
const ANGLE: Dim = dim(0, 0, 0, 1);
const FORCE: Dim = dim(1, 1, -2, 0);
const PRESSURE: Dim = dim(-1, 1, -2, 0);
const VOLUME: Dim = dim(3, 0, 0, 0);
const DENSITY: Dim = dim(-3, 1, 0, 0);
const KINEMATIC_VISCOSITY: Dim = dim(2, 0, -1, 0);
const SPEED: Dim = dim(0, 0, -1, 1);

/// The pound-mass in kg, exact (international yard and pound agreement of 1959; NIST
/// SP 811, 2008, Appendix B.8).
pub const LBM_KG: f64 = 0.45359237;
/// Standard gravity in m/s², exact (3rd CGPM, 1901), which defines the pound-force.
pub const G0: f64 = 9.80665;
/// The foot in m, exact (1959 agreement; NIST SP 811 B.8).
pub const FT_M: f64 = 0.3048;
/// The inch in m, exact (1959 agreement; NIST SP 811 B.8).
pub const IN_M: f64 = 0.0254;
/// The pound-force in N: `lbm × g0` = 4.4482216152605 N, exact (NIST SP 811 B.8).
pub const LBF_N: f64 = 4.4482216152605;
/// One psi in Pa (lbf per square inch).
pub const PSI: f64 = LBF_N / (IN_M * IN_M);
/// The US liquid gallon in m³: 231 in³ = 3.785411784 L, exact (NIST SP 811 B.8).
pub const GAL_M3: f64 = 3.785411784e-3;
/// Specific gravity 1 in kg/m³: the drilling convention of water at 1000 kg/m³ (API RP
/// 13B-1 writes mud weight as SG against fresh water, 8.345 ppg ≈ 1000 kg/m³).
pub const SG_KG_M3: f64 = 1000.0;

/// A unit symbol: its spelling, its factor to the coherent SI unit of its dimension
/// (degrees to radians, ...), its dimension. Compound units are built from these.
pub const ATOMS: &[(&str, f64, Dim)] = &[
    // length
    ("m", 1.0, LENGTH),
    ("mm", 1e-3, LENGTH),
    ("cm", 1e-2, LENGTH),
    ("km", 1e3, LENGTH),
    ("ft", FT_M, LENGTH),
    ("kft", 1e3 * FT_M, LENGTH),
    ("in", IN_M, LENGTH),
    // mass
    ("kg", 1.0, MASS),
    ("g", 1e-3, MASS),
    ("t", 1e3, MASS),
    ("lbm", LBM_KG, MASS),
    // time
    ("s", 1.0, TIME),
    ("min", 60.0, TIME),
    ("h", 3600.0, TIME),
    // force
    ("N", 1.0, FORCE),
    ("daN", 10.0, FORCE),
    ("kN", 1e3, FORCE),
    ("MN", 1e6, FORCE),
    ("kgf", G0, FORCE), // kilogram-force = kg × g0, exact (NIST SP 811 B.8)
    ("lbf", LBF_N, FORCE),
    ("klbf", 1e3 * LBF_N, FORCE),
    // pressure, stress, modulus
    ("Pa", 1.0, PRESSURE),
    ("kPa", 1e3, PRESSURE),
    ("MPa", 1e6, PRESSURE),
    ("GPa", 1e9, PRESSURE),
    ("bar", 1e5, PRESSURE),
    ("psi", LBF_N / (IN_M * IN_M), PRESSURE), // lbf/in², 6894.757... Pa
    ("ksi", 1e3 * LBF_N / (IN_M * IN_M), PRESSURE),
    // volume
    ("L", 1e-3, VOLUME),
    ("gal", GAL_M3, VOLUME),
    ("bbl", 42.0 * GAL_M3, VOLUME), // US oil barrel = 42 US gal, exact (NIST SP 811 B.8)
    // density
    ("ppg", LBM_KG / GAL_M3, DENSITY), // lbm per US gallon, 119.826... kg/m³
    ("sg", SG_KG_M3, DENSITY),
    // kinematic viscosity
    ("cSt", 1e-6, KINEMATIC_VISCOSITY),
    ("St", 1e-4, KINEMATIC_VISCOSITY),
    // angle and speed of rotation
    ("rad", 1.0, ANGLE),
    ("deg", std::f64::consts::PI / 180.0, ANGLE),
    ("°", std::f64::consts::PI / 180.0, ANGLE),
    ("rev", 2.0 * std::f64::consts::PI, ANGLE),
    ("rpm", 2.0 * std::f64::consts::PI / 60.0, SPEED),
    ("Hz", 1.0, dim(0, 0, -1, 0)),
];

/// A unit as written (`"kft.lbf"`): its factor to the coherent SI unit and dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub name: String,
    pub factor: f64,
    pub dim: Dim,
}

/// What is wrong with a unit or a value string.
#[derive(Debug, Clone, PartialEq)]
pub enum UnitError {
    /// A symbol that is not in [`ATOMS`].
    Unknown(String),
    /// `lb`: pound-mass or pound-force.
    Ambiguous(String),
    /// Not `NUMBER UNIT`.
    Malformed(String),
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            UnitError::Unknown(s) => write!(f, "unknown unit \"{s}\""),
            UnitError::Ambiguous(s) => write!(
                f,
                "\"{s}\" is ambiguous: write lbm (pound-mass) or lbf (pound-force)"
            ),
            UnitError::Malformed(s) => write!(
                f,
                "\"{s}\" is not a number followed by a unit (e.g. \"6.25 in\", or with a \
                 fraction \"6 1/4 in\")"
            ),
        }
    }
}

impl Unit {
    /// Parses a unit expression: factors joined by `.` `*` or `·`, one optional `/`
    /// after which every factor divides; a factor is an optional whole-number multiplier,
    /// a symbol of [`ATOMS`] and an optional integer power (`ft3`, `s^2`, `30m`, `1/s`).
    pub fn parse(text: &str) -> Result<Unit, UnitError> {
        let name = text.trim();
        if name.is_empty() {
            return Err(UnitError::Malformed(text.to_string()));
        }
        let mut parts = name.splitn(2, '/');
        let numerator = parts.next().unwrap_or("");
        let denominator = parts.next();
        if denominator.is_some_and(|d| d.contains('/')) {
            return Err(UnitError::Unknown(name.to_string()));
        }
        let mut factor = 1.0;
        let mut d = NONE;
        for (side, sign) in [(Some(numerator), 1i8), (denominator, -1i8)] {
            let Some(side) = side else { continue };
            for token in side.split(['.', '*', '·']) {
                let (f, td) = parse_factor(token.trim(), name)?;
                factor *= if sign > 0 { f } else { 1.0 / f };
                d = d.times(td.pow(sign));
            }
        }
        Ok(Unit {
            name: name.to_string(),
            factor,
            dim: d,
        })
    }
}

/// One factor of a unit expression: `[multiplier]symbol[^][power]`.
fn parse_factor(token: &str, whole: &str) -> Result<(f64, Dim), UnitError> {
    let unknown = || UnitError::Unknown(whole.to_string());
    let digits = token.chars().take_while(|c| c.is_ascii_digit()).count();
    let (multiplier, rest) = token.split_at(digits);
    let multiplier: f64 = if multiplier.is_empty() {
        1.0
    } else {
        multiplier.parse().map_err(|_| unknown())?
    };
    if multiplier <= 0.0 || !multiplier.is_finite() {
        return Err(unknown());
    }
    let rest = rest.trim();
    if rest.is_empty() {
        // A pure number: `1` of `1/s`.
        return if digits > 0 && multiplier > 0.0 {
            Ok((multiplier, NONE))
        } else {
            Err(unknown())
        };
    }
    let power_at = rest
        .find(|c: char| c.is_ascii_digit() || c == '^' || c == '-')
        .unwrap_or(rest.len());
    let (symbol, power) = rest.split_at(power_at);
    let power: i8 = match power.trim_start_matches('^') {
        "" => 1,
        p => p.parse().map_err(|_| unknown())?,
    };
    // Powers beyond any physical unit would overflow the dimension exponents.
    if !(-6..=6).contains(&power) {
        return Err(unknown());
    }
    if symbol == "lb" {
        return Err(UnitError::Ambiguous(whole.to_string()));
    }
    let (_, f, d) = ATOMS
        .iter()
        .find(|(s, _, _)| *s == symbol)
        .ok_or_else(unknown)?;
    Ok((multiplier * f.powi(power as i32), d.pow(power)))
}

/// Splits `"6.25 in"` into its number and its unit (the space may be left out). A
/// number may be written with a fraction as field sheets do: `"6 1/2 in"`, `"13 3/8 in"`,
/// `"1/2 in"` (a whole number, a space, then digits `/` digits and a space before the
/// unit).
pub fn parse_value(text: &str) -> Result<(f64, Unit), UnitError> {
    if let Some(parsed) = parse_fraction(text) {
        return parsed;
    }
    let t = text.trim();
    let malformed = || UnitError::Malformed(text.to_string());
    let b = t.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let start_digits = i;
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i == start_digits {
        return Err(malformed());
    }
    // An exponent only when followed by a digit: `2e5 Pa`, not the `e` of a unit.
    if i + 1 < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let value: f64 = t[..i].parse().map_err(|_| malformed())?;
    let unit = t[i..].trim();
    let starts_well = unit
        .chars()
        .next()
        .is_some_and(|c| c.is_alphanumeric() || c == '°');
    if !starts_well || !value.is_finite() {
        return Err(malformed());
    }
    Ok((value, Unit::parse(unit)?))
}

/// A digit before a `/` and a digit after it: a number written with a fraction.
fn looks_like_a_fraction(text: &str) -> bool {
    let b = text.as_bytes();
    (1..b.len().saturating_sub(1))
        .any(|i| b[i] == b'/' && b[i - 1].is_ascii_digit() && b[i + 1].is_ascii_digit())
}

/// `"[W ]N/D unit"`: a whole number `W` (optional), a fraction `N/D` of digits, then a
/// space and the unit; `None` when `text` is not of that form.
fn parse_fraction(text: &str) -> Option<Result<(f64, Unit), UnitError>> {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let words: Vec<&str> = text.split_whitespace().collect();
    let (whole, fraction, unit) = match words.as_slice() {
        [w, f, unit @ ..] if digits(w) && f.contains('/') && !unit.is_empty() => {
            (w.parse::<f64>().ok()?, *f, unit.join(" "))
        }
        [f, unit @ ..] if f.contains('/') && !unit.is_empty() => (0.0, *f, unit.join(" ")),
        _ => return None,
    };
    let (n, d) = fraction.split_once('/')?;
    if !(digits(n) && digits(d)) {
        return None;
    }
    let (n, d): (f64, f64) = (n.parse().ok()?, d.parse().ok()?);
    if d == 0.0 {
        return Some(Err(UnitError::Malformed(text.to_string())));
    }
    Some(Unit::parse(&unit).map(|u| (whole + n / d, u)))
}

// ---------------------------------------------------------------------------
// Quantities and systems.
// ---------------------------------------------------------------------------

/// A physical quantity of the case format or of an output, with the unit the program
/// computes in (its *internal* unit: SI, but degrees for angles and rpm for speeds,
/// as the case format writes them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// MD, TVD, lengths of components and sections.
    Depth,
    /// Diameters, and the small lengths of the outputs (clearances, displacements).
    Diameter,
    /// WOB, hook load, axial force.
    Force,
    /// TOB, surface torque, torque along the string.
    Torque,
    /// Mud density.
    Density,
    /// Steel (material) density.
    MaterialDensity,
    /// Elastic modulus, stress, pressure.
    Pressure,
    KinematicViscosity,
    /// Lateral stiffness (contact, stabilizer blades, supports), force per length.
    Stiffness,
    /// Per length (the contact regularization lambda).
    InverseLength,
    /// Per second (Rayleigh c_M, growth rates).
    Rate,
    /// Seconds (Rayleigh c_K).
    Time,
    /// Gravity.
    Acceleration,
    Mass,
    /// Mass moment of inertia.
    Inertia,
    /// Force per velocity (support damping).
    Damping,
    /// Torque per radian.
    TorsionalStiffness,
    /// Torque per radian per second.
    TorsionalDamping,
    /// Mass times length (unbalance).
    MassEccentricity,
    /// Inclination, azimuth, phase.
    Angle,
    /// Speed of rotation.
    Speed,
    /// Axial speed of the string (tripping, reaming): m/s internally.
    AxialSpeed,
    /// Dogleg severity (an output).
    DoglegSeverity,
    /// Frequency (an output, Hz in every system).
    Frequency,
}

/// The overridable name of each quantity in `[units]`, and its internal unit.
const QUANTITIES: &[(Quantity, &str, &str)] = &[
    (Quantity::Depth, "depth", "m"),
    (Quantity::Diameter, "diameter", "m"),
    (Quantity::Force, "force", "N"),
    (Quantity::Torque, "torque", "N.m"),
    (Quantity::Density, "density", "kg/m3"),
    (Quantity::MaterialDensity, "material_density", "kg/m3"),
    (Quantity::Pressure, "pressure", "Pa"),
    (Quantity::KinematicViscosity, "kinematic_viscosity", "m2/s"),
    (Quantity::Stiffness, "stiffness", "N/m"),
    (Quantity::InverseLength, "inverse_length", "1/m"),
    (Quantity::Rate, "rate", "1/s"),
    (Quantity::Time, "time", "s"),
    (Quantity::Acceleration, "acceleration", "m/s2"),
    (Quantity::Mass, "mass", "kg"),
    (Quantity::Inertia, "inertia", "kg.m2"),
    (Quantity::Damping, "damping", "N.s/m"),
    (
        Quantity::TorsionalStiffness,
        "torsional_stiffness",
        "N.m/rad",
    ),
    (Quantity::TorsionalDamping, "torsional_damping", "N.m.s/rad"),
    (Quantity::MassEccentricity, "mass_eccentricity", "kg.m"),
    (Quantity::Angle, "angle", "deg"),
    (Quantity::Speed, "speed", "rpm"),
    (Quantity::AxialSpeed, "axial_speed", "m/s"),
    (Quantity::DoglegSeverity, "dogleg_severity", "deg/30m"),
    (Quantity::Frequency, "frequency", "Hz"),
];

/// A unit system of the case format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum System {
    Si,
    Metric,
    Oilfield,
}

impl System {
    pub fn name(self) -> &'static str {
        match self {
            System::Si => "si",
            System::Metric => "metric",
            System::Oilfield => "oilfield",
        }
    }
}

/// The unit of a quantity in a system: `Unit(u)`, or `Ambiguous(shown, alternatives)`
/// where the field writes both (oilfield WOB in lbf and in klbf; metric mud in kg/m³
/// and in SG): a bare number is then refused, and outputs use `shown`.
#[derive(Debug, Clone, Copy)]
enum SystemUnit {
    Unit(&'static str),
    Ambiguous(&'static str, &'static str),
}
use SystemUnit::{Ambiguous, Unit as U};

/// The units of each system (drilling conventions: IADC drilling manual, API RP 7G):
/// `(quantity, si, metric, oilfield)`.
const SYSTEMS: &[(Quantity, SystemUnit, SystemUnit, SystemUnit)] = &[
    (Quantity::Depth, U("m"), U("m"), U("ft")),
    (Quantity::Diameter, U("m"), U("mm"), U("in")),
    (
        Quantity::Force,
        U("N"),
        U("kN"),
        Ambiguous("klbf", "lbf or klbf"),
    ),
    (
        Quantity::Torque,
        U("N.m"),
        U("kN.m"),
        Ambiguous("kft.lbf", "ft.lbf or kft.lbf"),
    ),
    (
        Quantity::Density,
        U("kg/m3"),
        Ambiguous("kg/m3", "kg/m3 or sg"),
        U("ppg"),
    ),
    (
        Quantity::MaterialDensity,
        U("kg/m3"),
        U("kg/m3"),
        U("lbm/ft3"),
    ),
    (Quantity::Pressure, U("Pa"), U("MPa"), U("psi")),
    (Quantity::KinematicViscosity, U("m2/s"), U("cSt"), U("cSt")),
    (Quantity::Stiffness, U("N/m"), U("kN/m"), U("lbf/in")),
    (Quantity::InverseLength, U("1/m"), U("1/m"), U("1/ft")),
    (Quantity::Rate, U("1/s"), U("1/s"), U("1/s")),
    (Quantity::Time, U("s"), U("s"), U("s")),
    (Quantity::Acceleration, U("m/s2"), U("m/s2"), U("ft/s2")),
    (Quantity::Mass, U("kg"), U("kg"), U("lbm")),
    (Quantity::Inertia, U("kg.m2"), U("kg.m2"), U("lbm.ft2")),
    (Quantity::Damping, U("N.s/m"), U("kN.s/m"), U("lbf.s/in")),
    (
        Quantity::TorsionalStiffness,
        U("N.m/rad"),
        U("kN.m/rad"),
        U("ft.lbf/rad"),
    ),
    (
        Quantity::TorsionalDamping,
        U("N.m.s/rad"),
        U("kN.m.s/rad"),
        U("ft.lbf.s/rad"),
    ),
    (
        Quantity::MassEccentricity,
        U("kg.m"),
        U("kg.m"),
        U("lbm.in"),
    ),
    (Quantity::Angle, U("deg"), U("deg"), U("deg")),
    (Quantity::Speed, U("rpm"), U("rpm"), U("rpm")),
    // Tripping speeds: the rig's m/min and ft/min.
    (Quantity::AxialSpeed, U("m/s"), U("m/min"), U("ft/min")),
    (
        Quantity::DoglegSeverity,
        U("deg/30m"),
        U("deg/30m"),
        U("deg/100ft"),
    ),
    (Quantity::Frequency, U("Hz"), U("Hz"), U("Hz")),
];

impl Quantity {
    /// Every quantity, in the order of [`QUANTITIES`].
    pub fn all() -> impl Iterator<Item = Quantity> {
        QUANTITIES.iter().map(|q| q.0)
    }

    /// Its name in `[units]`.
    pub fn name(self) -> &'static str {
        QUANTITIES
            .iter()
            .find(|q| q.0 == self)
            .map(|q| q.1)
            .unwrap_or("?")
    }

    /// The unit the program computes in.
    pub fn internal(self) -> Unit {
        let name = QUANTITIES
            .iter()
            .find(|q| q.0 == self)
            .map(|q| q.2)
            .unwrap_or("1");
        // The internal spellings are in this file and parse (tested).
        Unit::parse(name).unwrap_or(Unit {
            name: name.into(),
            factor: 1.0,
            dim: NONE,
        })
    }

    fn by_name(name: &str) -> Option<Quantity> {
        QUANTITIES.iter().find(|q| q.1 == name).map(|q| q.0)
    }

    fn in_system(self, system: System) -> SystemUnit {
        let row = SYSTEMS.iter().find(|r| r.0 == self);
        match (row, system) {
            (Some(r), System::Si) => r.1,
            (Some(r), System::Metric) => r.2,
            (Some(r), System::Oilfield) => r.3,
            (None, _) => U("1"),
        }
    }
}

/// The units of a case: its system, after the overrides of `[units]`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitSystem {
    pub system: System,
    /// Per quantity: the unit a bare number reads in (`None`: ambiguous in this system,
    /// a bare number is an error), and the unit the outputs show.
    units: Vec<(Quantity, Option<Unit>, Unit)>,
}

impl Default for UnitSystem {
    fn default() -> Self {
        UnitSystem::new(System::Si)
    }
}

impl UnitSystem {
    /// A system without overrides.
    pub fn new(system: System) -> UnitSystem {
        let parse = |name: &str| {
            Unit::parse(name).unwrap_or(Unit {
                name: name.into(),
                factor: 1.0,
                dim: NONE,
            })
        };
        let units = Quantity::all()
            .map(|q| match q.in_system(system) {
                U(u) => (q, Some(parse(u)), parse(u)),
                Ambiguous(shown, _) => (q, None, parse(shown)),
            })
            .collect();
        UnitSystem { system, units }
    }

    /// Is this plain SI, where every bare number already reads in the internal unit?
    pub fn is_si(&self) -> bool {
        self.units.iter().all(|(q, input, _)| {
            input
                .as_ref()
                .is_some_and(|u| u.factor == q.internal().factor)
        })
    }

    fn entry(&self, q: Quantity) -> Option<&(Quantity, Option<Unit>, Unit)> {
        self.units.iter().find(|e| e.0 == q)
    }

    /// Sets the unit of a quantity (an override of `[units]`).
    pub fn set(&mut self, q: Quantity, unit: Unit) {
        if let Some(e) = self.units.iter_mut().find(|e| e.0 == q) {
            e.1 = Some(unit.clone());
            e.2 = unit;
        }
    }

    /// The unit the outputs show a quantity in.
    pub fn unit(&self, q: Quantity) -> Unit {
        self.entry(q).map(|e| e.2.clone()).unwrap_or(q.internal())
    }

    /// The unit a bare number of this quantity reads in (`None`: ambiguous).
    pub fn input_unit(&self, q: Quantity) -> Option<Unit> {
        self.entry(q).and_then(|e| e.1.clone())
    }

    /// Its spelling, for labels: `"ft"`.
    pub fn label(&self, q: Quantity) -> String {
        self.unit(q).name
    }

    /// An internal value in the case's unit.
    pub fn from_internal(&self, q: Quantity, value: f64) -> f64 {
        value * q.internal().factor / self.unit(q).factor
    }

    /// A value in the case's unit, in the internal one.
    pub fn to_internal(&self, q: Quantity, value: f64) -> f64 {
        value * self.unit(q).factor / q.internal().factor
    }

    /// The factor `case value = internal value × factor` (for scaling plot data).
    pub fn scale(&self, q: Quantity) -> f64 {
        q.internal().factor / self.unit(q).factor
    }

    /// An internal value shown in the case's unit with its symbol: with a precision
    /// (`format!("{:.1}", units.show(Quantity::Force, 529e3))` = `"119.0 klbf"`).
    pub fn show(&self, q: Quantity, value: f64) -> Shown {
        Shown {
            value: self.from_internal(q, value),
            unit: self.label(q),
        }
    }

    /// Decimals to show a value in the case's unit at a resolution no coarser than
    /// `internal_decimals` decimals give in the internal unit (0.0001 m: 0.1 mm,
    /// 0.001 in, 0.0001 ft; 100 N: 0.01 klbf).
    pub fn decimals(&self, q: Quantity, internal_decimals: i32) -> usize {
        let ratio = self.unit(q).factor / q.internal().factor;
        let shift = (ratio.log10() - 1e-9).ceil() as i32;
        (internal_decimals + shift).clamp(0, 12) as usize
    }

    /// An internal value in the case's unit, with its symbol, at the resolution of
    /// `internal_decimals` decimals in the internal unit: `fixed(Depth, 2000.0, 3)` is
    /// `"2000.000 m"` in SI, `"6561.68 ft"` in oilfield.
    pub fn fixed(&self, q: Quantity, value: f64, internal_decimals: i32) -> String {
        let d = self.decimals(q, internal_decimals);
        format!("{:.d$}", self.show(q, value))
    }

    /// An internal value in the case's unit with its symbol, as a user writes it: the
    /// shortest text of the value rounded to 10 significant digits, so that the float
    /// noise of a conversion or a sum goes (`2435.3520000000003 m` is `"2435.352 m"`,
    /// 91.44 m in oilfield `"300 ft"`).
    pub fn written(&self, q: Quantity, value: f64) -> String {
        let v = self.from_internal(q, value) + 0.0;
        let rounded: f64 = format!("{v:.9e}").parse().unwrap_or(v);
        format!("{} {}", rounded + 0.0, self.label(q))
    }

    /// A column name with its unit: `md [ft]`.
    pub fn column(&self, name: &str, q: Quantity) -> String {
        format!("{name} [{}]", self.label(q))
    }

    /// The unit a message or a figure shows `q` in: the case's unit, except that plain
    /// SI shows forces in kN, torques in kN.m and stresses in MPa (a WOB read in N has
    /// too many digits).
    pub fn display(&self, q: Quantity) -> Unit {
        let si_scale = |name: &str| Unit::parse(name).ok();
        let scaled = match q {
            Quantity::Force if self.is_si() => si_scale("kN"),
            Quantity::Torque if self.is_si() => si_scale("kN.m"),
            Quantity::Pressure if self.is_si() => si_scale("MPa"),
            _ => None,
        };
        scaled.unwrap_or_else(|| self.unit(q))
    }

    /// Decimals to show `q` in its [`display`](Self::display) unit at a resolution no
    /// coarser than `si_decimals` decimals give in the SI display unit (m, kN, kN.m,
    /// ...): 1 decimal of kN is 2 of klbf, 1 decimal of m is 1 of ft.
    pub fn display_decimals(&self, q: Quantity, si_decimals: i32) -> usize {
        let si = UnitSystem::default().display(q).factor;
        let ratio = self.display(q).factor / si;
        let shift = if ratio.is_finite() && ratio > 0.0 {
            (ratio.log10() - 1e-9).ceil() as i32
        } else {
            0
        };
        (si_decimals + shift).clamp(0, 12) as usize
    }

    /// An internal value in the display unit with its symbol, at the resolution of
    /// `si_decimals` decimals in the SI display unit: `display_fixed(Force, 44482.2, 1)`
    /// is `"44.5 kN"` in SI and `"10.00 klbf"` in oilfield.
    pub fn display_fixed(&self, q: Quantity, value: f64, si_decimals: i32) -> String {
        let d = self.display_decimals(q, si_decimals);
        let unit = self.display(q);
        let shown = value * q.internal().factor / unit.factor + 0.0;
        format!("{shown:.d$} {}", unit.name)
    }
}

/// A value and its unit, displayed as `"11.03 klbf"` (the precision applies to the value).
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    pub value: f64,
    pub unit: String,
}

impl fmt::LowerExp for Shown {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let v = self.value + 0.0;
        match f.precision() {
            Some(p) => write!(f, "{v:.p$e} {}", self.unit),
            None => write!(f, "{v:e} {}", self.unit),
        }
    }
}

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        // + 0.0 turns a -0.0 into 0.0.
        let v = self.value + 0.0;
        match f.precision() {
            Some(p) => write!(f, "{v:.p$} {}", self.unit),
            None => write!(f, "{v} {}", self.unit),
        }
    }
}

// ---------------------------------------------------------------------------
// The quantity of every numeric key of the case format.
// ---------------------------------------------------------------------------

/// What a numeric key holds.
#[derive(Debug, Clone, Copy)]
pub enum KeyKind {
    /// A value of this quantity.
    Q(Quantity),
    /// A value of this quantity, or a word (`at = "top"`) left to the validation.
    OrWord(Quantity),
    /// A pure number (friction coefficient, count, tolerance): no unit.
    Plain,
    /// An array whose i-th element has the i-th quantity (`[md, inc, azi]`).
    Columns(&'static [Quantity]),
    /// The quantity depends on the value of a sibling key: `(sibling, [(value, q)])`.
    BySibling(&'static str, &'static [(&'static str, Quantity)]),
}
use KeyKind::{BySibling, Columns, OrWord, Plain, Q};

/// Every numeric key of the case format and what it holds. Paths: `.` between table
/// keys, `[]` for the elements of an array (of tables or of numbers), `*` for a key
/// named by the user (`materials.*`). **A new key is one line here**; a key missing
/// from this table is refused in any system but plain SI (see the module doc).
pub const KEYS: &[(&str, KeyKind)] = &[
    (
        "well.stations[]",
        Columns(&[Quantity::Depth, Quantity::Angle, Quantity::Angle]),
    ),
    ("well.sections[].bottom_md", Q(Quantity::Depth)),
    ("well.sections[].diameter", Q(Quantity::Diameter)),
    ("well.sections[].friction", Plain),
    ("well.sections[].swirl_ratio", Plain),
    ("materials.*.density", Q(Quantity::MaterialDensity)),
    ("materials.*.young_modulus", Q(Quantity::Pressure)),
    ("materials.*.poisson_ratio", Plain),
    ("materials.*.shear_factor", Plain),
    ("materials.*.yield_strength", Q(Quantity::Pressure)),
    ("materials.*.endurance_limit", Q(Quantity::Pressure)),
    ("materials.*.fatigue.coefficient", Q(Quantity::Pressure)),
    ("materials.*.fatigue.exponent", Plain),
    ("materials.*.fatigue.endurance_limit", Q(Quantity::Pressure)),
    (
        "materials.*.fatigue.tensile_strength",
        Q(Quantity::Pressure),
    ),
    ("materials.*.fatigue.scf_body", Plain),
    ("materials.*.fatigue.scf_connection", Plain),
    ("fluid.density", Q(Quantity::Density)),
    ("fluid.friction_factor", Plain),
    ("fluid.swirl_ratio", Plain),
    ("fluid.kinematic_viscosity", Q(Quantity::KinematicViscosity)),
    ("contact.stiffness", Q(Quantity::Stiffness)),
    ("contact.regularization", Q(Quantity::InverseLength)),
    ("damping.mass", Q(Quantity::Rate)),
    ("damping.stiffness", Q(Quantity::Time)),
    ("loads.gravity", Q(Quantity::Acceleration)),
    ("loads.wob", Q(Quantity::Force)),
    ("loads.tob", Q(Quantity::Torque)),
    // Speed-dependent loads: `{ rpm = [...], value = [...] }`.
    ("loads.wob.rpm[]", Q(Quantity::Speed)),
    ("loads.wob.value[]", Q(Quantity::Force)),
    ("loads.tob.rpm[]", Q(Quantity::Speed)),
    ("loads.tob.value[]", Q(Quantity::Torque)),
    ("string[].count", Plain),
    ("string[].length", Q(Quantity::Depth)),
    ("string[].od", Q(Quantity::Diameter)),
    ("string[].id", Q(Quantity::Diameter)),
    ("string[].elements", Plain),
    ("string[].stiffness", Q(Quantity::Stiffness)),
    ("string[].tool_joint.length", Q(Quantity::Depth)),
    ("string[].tool_joint.od", Q(Quantity::Diameter)),
    ("string[].tool_joint.id", Q(Quantity::Diameter)),
    ("constraints[].at", OrWord(Quantity::Depth)),
    ("disks[].at", OrWord(Quantity::Depth)),
    ("disks[].mass", Q(Quantity::Mass)),
    ("disks[].polar_inertia", Q(Quantity::Inertia)),
    ("disks[].diametral_inertia", Q(Quantity::Inertia)),
    ("disks[].outer_diameter", Q(Quantity::Diameter)),
    ("disks[].bore", Q(Quantity::Diameter)),
    ("disks[].width", Q(Quantity::Depth)),
    ("supports[].at", OrWord(Quantity::Depth)),
    ("supports[].kxx", Q(Quantity::Stiffness)),
    ("supports[].kxy", Q(Quantity::Stiffness)),
    ("supports[].kyx", Q(Quantity::Stiffness)),
    ("supports[].kyy", Q(Quantity::Stiffness)),
    ("supports[].kzz", Q(Quantity::Stiffness)),
    ("supports[].ktorsion", Q(Quantity::TorsionalStiffness)),
    ("supports[].cxx", Q(Quantity::Damping)),
    ("supports[].cxy", Q(Quantity::Damping)),
    ("supports[].cyx", Q(Quantity::Damping)),
    ("supports[].cyy", Q(Quantity::Damping)),
    ("supports[].czz", Q(Quantity::Damping)),
    ("supports[].ctorsion", Q(Quantity::TorsionalDamping)),
    ("static.tolerance", Plain),
    ("static.max_iterations", Plain),
    ("static.trip_speed", Q(Quantity::AxialSpeed)),
    ("static.rpm", Q(Quantity::Speed)),
    ("static.off_bottom_torque", Q(Quantity::Torque)),
    ("td.bit_depths.from", Q(Quantity::Depth)),
    ("td.bit_depths.to", Q(Quantity::Depth)),
    ("td.bit_depths.step", Q(Quantity::Depth)),
    ("td.friction_factors[]", Plain),
    ("td.stiff_step", Q(Quantity::Depth)),
    ("campbell.speeds_rpm[]", Q(Quantity::Speed)),
    ("campbell.speeds_rpm.from", Q(Quantity::Speed)),
    ("campbell.speeds_rpm.to", Q(Quantity::Speed)),
    ("campbell.speeds_rpm.step", Q(Quantity::Speed)),
    ("campbell.modes", Plain),
    ("campbell.kinds.F", Plain),
    ("campbell.kinds.T", Plain),
    ("campbell.kinds.L", Plain),
    ("campbell.excitation_orders[]", Plain),
    // The forced response's keys (docs/case-format.md): one line each.
    ("excitations[].at", OrWord(Quantity::Depth)),
    (
        "excitations[].mass_eccentricity",
        Q(Quantity::MassEccentricity),
    ),
    ("excitations[].phase_deg", Q(Quantity::Angle)),
    ("excitations[].order", Plain),
    (
        "excitations[].amplitude",
        BySibling(
            "kind",
            &[
                ("bit_lateral", Quantity::Force),
                ("bit_axial", Quantity::Force),
                ("bit_torsional", Quantity::Torque),
            ],
        ),
    ),
    ("response.probes[]", OrWord(Quantity::Depth)),
    ("response.stress_limit", Q(Quantity::Pressure)),
    ("response.growth_rate_limit", Q(Quantity::Rate)),
    ("response.separation_margin", Plain),
    ("response.amplification_factor_limit", Plain),
    ("map.wob[]", Q(Quantity::Force)),
    // Fatigue (docs/fatigue.md): the rate of penetration is in m/s in every system.
    ("fatigue.step", Q(Quantity::Depth)),
    ("fatigue.schedule[].from_md", Q(Quantity::Depth)),
    ("fatigue.schedule[].to_md", Q(Quantity::Depth)),
    ("fatigue.schedule[].rop", Plain),
    ("fatigue.schedule[].rpm", Q(Quantity::Speed)),
    ("fatigue.schedule[].wob", Q(Quantity::Force)),
    ("simulate.duration", Q(Quantity::Time)),
    ("simulate.output_interval", Q(Quantity::Time)),
    ("simulate.time_step", Q(Quantity::Time)),
    ("simulate.tolerance", Plain),
    ("simulate.speed_rpm", Q(Quantity::Speed)),
    ("simulate.speed_rpm.time[]", Q(Quantity::Time)),
    ("simulate.speed_rpm.rpm[]", Q(Quantity::Speed)),
    ("simulate.probes[]", Q(Quantity::Depth)),
    ("simulate.kick.at", Q(Quantity::Depth)),
    ("simulate.kick.velocity", Plain),
    ("simulate.friction.static", Plain),
    ("simulate.friction.dynamic", Plain),
    ("simulate.friction.ratio", Plain),
    ("simulate.friction.velocity", Plain),
    ("simulate.friction.regularization", Plain),
    ("simulate.spectral_radius", Plain),
    ("simulate.restitution", Plain),
    ("simulate.top.inertia", Q(Quantity::Inertia)),
    ("simulate.top.kp", Q(Quantity::TorsionalDamping)),
    ("simulate.top.ki", Q(Quantity::TorsionalStiffness)),
    ("simulate.top.kd", Q(Quantity::Inertia)),
    ("simulate.top.speed_rpm", Q(Quantity::Speed)),
    ("simulate.top.speed_rpm.time[]", Q(Quantity::Time)),
    ("simulate.top.speed_rpm.rpm[]", Q(Quantity::Speed)),
    ("simulate.bit.rop", Q(Quantity::AxialSpeed)),
    ("simulate.bit.wob", Q(Quantity::Force)),
    ("simulate.bit.radius", Q(Quantity::Diameter)),
    ("simulate.bit.blades", Plain),
    ("simulate.bit.epsilon", Q(Quantity::Pressure)),
    ("simulate.bit.zeta", Plain),
    ("simulate.bit.sigma", Q(Quantity::Pressure)),
    ("simulate.bit.wear_length", Q(Quantity::Diameter)),
    ("simulate.bit.mu", Plain),
    ("simulate.bit.gamma", Plain),
];

/// Tables whose keys are names chosen by the user (`[materials.steel]`).
const NAMED_TABLES: &[&str] = &["materials"];

fn key_kind(pattern: &str) -> Option<KeyKind> {
    KEYS.iter().find(|k| k.0 == pattern).map(|k| k.1)
}

// ---------------------------------------------------------------------------
// The conversion pass.
// ---------------------------------------------------------------------------

/// A unit problem: the key (as the user wrote it, `string[3].od`) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyError {
    pub key: String,
    pub message: String,
}

fn key_error(key: &str, message: impl Into<String>) -> KeyError {
    KeyError {
        key: key.to_string(),
        message: message.into(),
    }
}

/// Reads the `[units]` table (removing it from the tree) and converts every
/// dimensional value of the tree to the internal units. Returns the case's units, and
/// whether anything changed (so that an SI case keeps serde's line numbers).
pub fn convert(root: &mut toml::Table) -> Result<(UnitSystem, bool), KeyError> {
    let units = match root.remove("units") {
        None => UnitSystem::default(),
        Some(toml::Value::Table(t)) => read_units_table(&t)?,
        Some(other) => {
            return Err(key_error(
                "units",
                format!("must be a table ([units]), got {other}"),
            ))
        }
    };
    let mut changed = false;
    let mut pass = Pass {
        units: &units,
        si: units.is_si(),
        changed: &mut changed,
    };
    for (key, value) in root.iter_mut() {
        pass.walk(value, key, key, None)?;
    }
    Ok((units, changed))
}

/// The `[units]` table: `system`, then overrides `quantity = "unit"`.
fn read_units_table(t: &toml::Table) -> Result<UnitSystem, KeyError> {
    let system = match t.get("system") {
        None => System::Si,
        Some(toml::Value::String(s)) => match s.as_str() {
            "si" | "SI" => System::Si,
            "metric" => System::Metric,
            "oilfield" => System::Oilfield,
            other => {
                return Err(key_error(
                    "units.system",
                    format!("unknown unit system \"{other}\" (expected si, metric or oilfield)"),
                ))
            }
        },
        Some(other) => {
            return Err(key_error(
                "units.system",
                format!("must be a string (si, metric or oilfield), got {other}"),
            ))
        }
    };
    let mut units = UnitSystem::new(system);
    for (name, value) in t {
        if name == "system" {
            continue;
        }
        let key = format!("units.{name}");
        let Some(q) = Quantity::by_name(name) else {
            let names: Vec<&str> = QUANTITIES.iter().map(|q| q.1).collect();
            return Err(key_error(
                &key,
                format!(
                    "unknown quantity \"{name}\" (expected system or one of: {})",
                    names.join(", ")
                ),
            ));
        };
        let toml::Value::String(text) = value else {
            return Err(key_error(
                &key,
                format!("must be a unit in quotes (e.g. \"ft\"), got {value}"),
            ));
        };
        let unit = Unit::parse(text).map_err(|e| key_error(&key, format!("\"{text}\": {e}")))?;
        let unit = as_rotation(unit, q);
        check_dim(&key, text, &unit, q)?;
        units.set(q, unit);
    }
    Ok(units)
}

/// A frequency written for a speed of rotation (`"5 Hz"`, `"300 1/min"`) is that many
/// revolutions per unit of time: the unit with one revolution per cycle.
fn as_rotation(unit: Unit, q: Quantity) -> Unit {
    if q == Quantity::Speed && unit.dim == dim(0, 0, -1, 0) {
        Unit {
            name: unit.name,
            factor: unit.factor * 2.0 * std::f64::consts::PI,
            dim: SPEED,
        }
    } else {
        unit
    }
}

fn check_dim(key: &str, written: &str, unit: &Unit, q: Quantity) -> Result<(), KeyError> {
    if unit.dim == q.internal().dim {
        Ok(())
    } else {
        Err(key_error(
            key,
            format!(
                "\"{written}\": {} is not a unit of {} (expected e.g. {})",
                unit.name,
                q.name().replace('_', " "),
                example_units(q)
            ),
        ))
    }
}

/// The units of a quantity in the three systems, for messages.
fn example_units(q: Quantity) -> String {
    let mut names: Vec<&str> = Vec::new();
    for s in [System::Si, System::Metric, System::Oilfield] {
        let more: Vec<&str> = match q.in_system(s) {
            U(u) => vec![u],
            Ambiguous(_, alternatives) => alternatives.split(" or ").collect(),
        };
        for u in more {
            if !names.contains(&u) {
                names.push(u);
            }
        }
    }
    names.join(", ")
}

struct Pass<'a> {
    units: &'a UnitSystem,
    si: bool,
    changed: &'a mut bool,
}

impl Pass<'_> {
    /// Converts `value` at `key` (as written: `string[3].od`); `pattern` is its path in
    /// [`KEYS`] (`string[].od`); `parent` the table holding it (for [`BySibling`]).
    fn walk(
        &mut self,
        value: &mut toml::Value,
        key: &str,
        pattern: &str,
        parent_kind: Option<KeyKind>,
    ) -> Result<(), KeyError> {
        let kind = parent_kind.or_else(|| key_kind(pattern));
        match value {
            toml::Value::Table(t) => {
                let named = NAMED_TABLES.contains(&pattern);
                // Resolve BySibling entries first: they need the sibling's value.
                let siblings: Vec<(String, Option<String>)> = t
                    .keys()
                    .map(|k| {
                        let p = if named {
                            format!("{pattern}.*")
                        } else {
                            format!("{pattern}.{k}")
                        };
                        let sibling = match key_kind(&p) {
                            Some(BySibling(s, _)) => {
                                t.get(s).and_then(|v| v.as_str()).map(|v| v.to_string())
                            }
                            _ => None,
                        };
                        (k.clone(), sibling)
                    })
                    .collect();
                for (k, sibling) in siblings {
                    let p = if named {
                        format!("{pattern}.*")
                    } else {
                        format!("{pattern}.{k}")
                    };
                    let resolved = match (key_kind(&p), sibling) {
                        (Some(BySibling(_, map)), Some(s)) => {
                            map.iter().find(|m| m.0 == s).map(|m| Q(m.1))
                        }
                        _ => None,
                    };
                    if let Some(v) = t.get_mut(&k) {
                        self.walk(v, &format!("{key}.{k}"), &p, resolved)?;
                    }
                }
                Ok(())
            }
            toml::Value::Array(items) => {
                let columns = match kind {
                    Some(Columns(c)) => Some(c),
                    _ => None,
                };
                for (i, item) in items.iter_mut().enumerate() {
                    let k = format!("{key}[{}]", i + 1);
                    match columns {
                        Some(c) => {
                            // A wrong column count is the validation's.
                            if let Some(&q) = c.get(i) {
                                self.leaf(item, &k, Some(Q(q)))?
                            }
                        }
                        None => {
                            let p = format!("{pattern}[]");
                            // An array of numbers takes the kind of `key[]`.
                            self.walk(item, &k, &p, None)?
                        }
                    }
                }
                Ok(())
            }
            _ => self.leaf(value, key, kind),
        }
    }

    /// A number or a string at a key of the given kind.
    fn leaf(
        &mut self,
        value: &mut toml::Value,
        key: &str,
        kind: Option<KeyKind>,
    ) -> Result<(), KeyError> {
        let number = match value {
            toml::Value::Float(x) => Some(*x),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        match (kind, number) {
            // A number at a key of no known quantity: fine in SI (serde decides whether
            // the key exists); elsewhere the unit it reads in is unknown.
            (None, Some(_)) if self.si => Ok(()),
            (None, Some(x)) => Err(key_error(
                key,
                format!(
                    "{x}: the unit of this key is not known (a misspelt key, or a key missing \
                     from case::units::KEYS), so its number cannot be read in the {} system",
                    self.units.system.name()
                ),
            )),
            // In SI a bare number reads the same whatever the sibling says: the validation
            // names a missing or unknown `kind` itself.
            (Some(BySibling(..)), Some(_)) if self.si => Ok(()),
            (Some(BySibling(sibling, map)), Some(x)) => Err(key_error(
                key,
                format!(
                    "{x}: its unit depends on `{sibling}`, which is missing or not one of {}",
                    map.iter().map(|m| m.0).collect::<Vec<_>>().join(", ")
                ),
            )),
            (Some(Plain) | Some(Columns(_)), Some(_)) | (None, None) => Ok(()),
            (Some(Q(q)) | Some(OrWord(q)), Some(x)) => {
                let Some(unit) = self.units.input_unit(q) else {
                    let alternatives = match q.in_system(self.units.system) {
                        Ambiguous(_, a) => a,
                        U(u) => u,
                    };
                    return Err(key_error(
                        key,
                        format!(
                            "bare number {x} is ambiguous in the {} system ({} {alternatives}): \
                             write the unit (\"{x} {}\") or set `{} = \"...\"` in [units]",
                            self.units.system.name(),
                            q.name().replace('_', " "),
                            alternatives.split(" or ").last().unwrap_or(""),
                            q.name()
                        ),
                    ));
                };
                let internal = q.internal();
                if unit.factor != internal.factor {
                    *value = toml::Value::Float(x * unit.factor / internal.factor);
                    *self.changed = true;
                }
                Ok(())
            }
            (kind, None) => {
                let toml::Value::String(text) = value else {
                    return Ok(()); // booleans, dates: the validation's
                };
                let starts_numeric = text
                    .trim_start()
                    .starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c));
                let q = match kind {
                    Some(Q(q)) => q,
                    Some(OrWord(_)) if !starts_numeric => return Ok(()),
                    Some(OrWord(q)) => q,
                    Some(Plain) if starts_numeric => {
                        return Err(key_error(
                            key,
                            format!("\"{text}\": this key is a pure number and takes no unit"),
                        ))
                    }
                    Some(BySibling(sibling, _)) => {
                        return Err(key_error(
                            key,
                            format!(
                                "\"{text}\": its unit depends on `{sibling}`, which is missing \
                                 or unknown"
                            ),
                        ))
                    }
                    // Other strings (names, paths) are not values.
                    _ => return Ok(()),
                };
                let (x, unit) = parse_value(text).map_err(|e| match e {
                    UnitError::Malformed(_) => key_error(key, e.to_string()),
                    // `6 1/2x in`, `6-1/2 in`: a number with a fraction gone wrong.
                    _ if looks_like_a_fraction(text) => key_error(
                        key,
                        format!(
                            "\"{text}\": {e}; a fraction is written with spaces around it, \
                             \"6 1/4 in\" (or as a decimal, \"6.25 in\")"
                        ),
                    ),
                    _ => key_error(key, format!("\"{text}\": {e}")),
                })?;
                let unit = as_rotation(unit, q);
                check_dim(key, text, &unit, q)?;
                *value = toml::Value::Float(x * unit.factor / q.internal().factor);
                *self.changed = true;
                Ok(())
            }
        }
    }
}

/// The unit of a survey CSV column from its header: `md`, `md_ft`, `md [ft]` or
/// `md (ft)`. Returns `None` when the header is not this column, `Some(None)` when it
/// names no unit.
pub fn header_unit(header: &str, column: &str) -> Option<Result<Option<Unit>, UnitError>> {
    let h = header.trim();
    // `get`: a header with a multi-byte character at that place is not this column.
    let (name, rest) = (h.get(..column.len())?, h.get(column.len()..)?);
    if !name.eq_ignore_ascii_case(column) {
        return None;
    }
    let rest = rest.trim();
    if rest.is_empty() {
        return Some(Ok(None));
    }
    let unit = if let Some(u) = rest.strip_prefix('_') {
        u
    } else if let Some(u) = rest.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
        u
    } else {
        rest.strip_prefix('(').and_then(|r| r.strip_suffix(')'))?
    };
    Some(Unit::parse(unit).map(Some))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_internal_and_system_unit_parses_with_its_quantity_dimension() {
        for q in Quantity::all() {
            let internal = Unit::parse(QUANTITIES.iter().find(|r| r.0 == q).unwrap().2)
                .expect("internal unit parses");
            for s in [System::Si, System::Metric, System::Oilfield] {
                let names: Vec<&str> = match q.in_system(s) {
                    U(u) => vec![u],
                    Ambiguous(shown, a) => {
                        let mut v: Vec<&str> = a.split(" or ").collect();
                        v.push(shown);
                        v
                    }
                };
                for n in names {
                    let u = Unit::parse(n).unwrap_or_else(|e| panic!("{n}: {e}"));
                    assert_eq!(u.dim, internal.dim, "{q:?} {n}");
                }
            }
            assert!(SYSTEMS.iter().any(|r| r.0 == q), "{q:?} has no system row");
        }
    }

    #[test]
    fn compound_units_have_the_exact_factors() {
        let f = |s: &str| Unit::parse(s).expect(s).factor;
        assert_eq!(f("ft"), 0.3048);
        assert_eq!(f("kft.lbf"), 304.8 * 4.4482216152605);
        assert!((f("ppg") - 119.82642731689663).abs() < 1e-12);
        assert!((f("psi") - 6894.757293168361).abs() < 1e-9);
        assert!((f("lbm/ft3") - 16.018463373960138).abs() < 1e-12);
        assert!((f("deg/100ft") - std::f64::consts::PI / 180.0 / 30.48).abs() < 1e-18);
        assert_eq!(Unit::parse("m^2/s").expect("m^2/s").dim, dim(2, 0, -1, 0));
        assert_eq!(f("1/ft"), 1.0 / 0.3048);
        assert!(matches!(Unit::parse("lb"), Err(UnitError::Ambiguous(_))));
        assert!(matches!(Unit::parse("furlong"), Err(UnitError::Unknown(_))));
    }

    #[test]
    fn value_strings_split_into_number_and_unit() {
        let (x, u) = parse_value("6.25 in").expect("6.25 in");
        assert_eq!((x, u.name.as_str()), (6.25, "in"));
        let (x, u) = parse_value("2.1e11Pa").expect("2.1e11Pa");
        assert_eq!((x, u.name.as_str()), (2.1e11, "Pa"));
        let (x, u) = parse_value("-3 ft").expect("-3 ft");
        assert_eq!((x, u.name.as_str()), (-3.0, "ft"));
        assert!(parse_value("in 6.25").is_err());
        assert!(parse_value("6.25").is_err());
        assert!(parse_value("6,25 in").is_err());
    }

    #[test]
    fn absurd_units_are_refused_without_panic() {
        for text in [
            "m^100",
            "m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6.m6",
            "m/",
            "/",
            "..",
            "1/0",
            "0m",
        ] {
            let _ = Unit::parse(text);
        }
        assert!(Unit::parse("m^100").is_err());
        assert!(Unit::parse("0m").is_err());
        assert_eq!(header_unit("mé", "md"), None);
        assert!(parse_value("1e999 m").is_err());
    }

    #[test]
    fn survey_headers_name_their_units() {
        let u = |h: &str| header_unit(h, "md").map(|r| r.map(|u| u.map(|u| u.name)));
        assert_eq!(u("md"), Some(Ok(None)));
        assert_eq!(u("md_ft"), Some(Ok(Some("ft".into()))));
        assert_eq!(u("MD [ft]"), Some(Ok(Some("ft".into()))));
        assert_eq!(u("md (m)"), Some(Ok(Some("m".into()))));
        assert_eq!(u("mdx"), None);
        assert_eq!(u("inc"), None);
    }
}
