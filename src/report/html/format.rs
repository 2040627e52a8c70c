//! How the report writes a dimensional number: every one goes through [`quantity`], with
//! the units of the case (`model.case.units`, `[units]` of the case file). A plain SI
//! case is written as the terminal summary writes it (forces in kN, torques in kN·m);
//! any other system (oilfield, metric, or SI with overrides) in the case's unit of each
//! quantity, at a resolution no coarser than the SI one ([`UnitSystem::decimals`]).

use crate::case::units::{Quantity as Unit, UnitSystem};

/// What a number measures (its SI value is what the stages compute).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Hook load, WOB, critical compression (N; shown in kN).
    Force,
    /// Contact and friction forces at a node (N).
    SmallForce,
    /// Surface torque, TOB (N·m; shown in kN·m).
    Torque,
    /// Measured or vertical depth along the well (m).
    Depth,
    /// Length of a component or string (m).
    Length,
    /// Outer/inner diameter, hole diameter, clearance (m).
    Diameter,
    /// Penetration into the wall (m).
    Penetration,
    /// Rotation speed (rpm).
    Speed,
    /// Natural frequency (Hz).
    Frequency,
    /// Mass density (kg/m³).
    Density,
    /// Dogleg severity (°/30 m).
    DoglegSeverity,
    /// Gravity (m/s²).
    Acceleration,
    /// Mass of a disk (kg).
    Mass,
    /// Moment of inertia of a disk (kg·m²).
    Inertia,
    /// Lateral, axial or contact stiffness (N/m).
    Stiffness,
    /// Kinematic viscosity (m²/s).
    Viscosity,
    /// The contact regularization lambda (1/m).
    InverseLength,
    /// Torsional stiffness of a support (N·m/rad).
    TorsionalStiffness,
    /// Alternating bending stress, stress limit (Pa; shown in MPa).
    Stress,
    /// Unbalance `m e` (kg·m).
    MassEccentricity,
}

/// How a quantity is written: its SI text (decimals or exponent digits, unit shown and
/// the SI value's divisor to it: a division, as the terminal and the browser test write
/// `x / 1e3`, since `49050 * 1e-3` rounds up to 49.1 where `49050 / 1e3` gives 49.0), the quantity of the case's units it is, and the
/// resolution of the SI text as decimals of the internal unit (for other systems).
struct Rule {
    si_unit: &'static str,
    si_divisor: f64,
    digits: usize,
    exponent: bool,
    unit: Unit,
    internal_decimals: i32,
}

const fn fixed(si_unit: &'static str, si_divisor: f64, digits: usize, unit: Unit, d: i32) -> Rule {
    Rule {
        si_unit,
        si_divisor,
        digits,
        exponent: false,
        unit,
        internal_decimals: d,
    }
}

const fn exp(si_unit: &'static str, digits: usize, unit: Unit) -> Rule {
    Rule {
        si_unit,
        si_divisor: 1.0,
        digits,
        exponent: true,
        unit,
        internal_decimals: 0,
    }
}

fn rule(q: Quantity) -> Rule {
    match q {
        Quantity::Force => fixed("kN", 1e3, 1, Unit::Force, -2),
        Quantity::SmallForce => fixed("N", 1.0, 1, Unit::Force, 1),
        Quantity::Torque => fixed("kN·m", 1e3, 2, Unit::Torque, -1),
        Quantity::Depth => fixed("m", 1.0, 1, Unit::Depth, 1),
        Quantity::Length => fixed("m", 1.0, 3, Unit::Depth, 3),
        Quantity::Diameter => fixed("m", 1.0, 4, Unit::Diameter, 4),
        Quantity::Penetration => exp("m", 2, Unit::Diameter),
        Quantity::Speed => fixed("rpm", 1.0, 1, Unit::Speed, 1),
        Quantity::Frequency => fixed("Hz", 1.0, 4, Unit::Frequency, 4),
        Quantity::Density => fixed("kg/m³", 1.0, 0, Unit::Density, 0),
        Quantity::DoglegSeverity => fixed("°/30\u{a0}m", 1.0, 2, Unit::DoglegSeverity, 2),
        Quantity::Acceleration => fixed("m/s²", 1.0, 2, Unit::Acceleration, 2),
        Quantity::Mass => fixed("kg", 1.0, 4, Unit::Mass, 4),
        Quantity::Inertia => exp("kg·m²", 4, Unit::Inertia),
        Quantity::Stiffness => exp("N/m", 3, Unit::Stiffness),
        Quantity::Viscosity => exp("m²/s", 3, Unit::KinematicViscosity),
        Quantity::InverseLength => exp("1/m", 3, Unit::InverseLength),
        Quantity::TorsionalStiffness => exp("N·m/rad", 3, Unit::TorsionalStiffness),
        Quantity::Stress => fixed("MPa", 1e6, 1, Unit::Pressure, -5),
        Quantity::MassEccentricity => fixed("kg·m", 1.0, 4, Unit::MassEccentricity, 4),
    }
}

/// `value` (SI) as the report writes it in the case's `units`: the number, a no-break
/// space (the unit does not wrap onto the next line of a table cell), the unit.
/// Not finite values (an infinite critical force where there is no clearance) are
/// written as words, never as a misleading number.
pub fn quantity(units: &UnitSystem, q: Quantity, value: f64) -> String {
    if value.is_nan() {
        return "not a number".into();
    }
    if value.is_infinite() {
        return if value > 0.0 { "infinite" } else { "-infinite" }.into();
    }
    let r = rule(q);
    let (v, digits, unit) = if units.is_si() {
        (value / r.si_divisor, r.digits, r.si_unit.to_string())
    } else {
        let digits = if r.exponent {
            r.digits
        } else {
            units.decimals(r.unit, r.internal_decimals)
        };
        (
            units.from_internal(r.unit, value),
            digits,
            units.label(r.unit),
        )
    };
    // `+ 0.0` turns a -0.0 (a weightless case's hook load) into 0.0.
    let v = v + 0.0;
    let number = if r.exponent {
        format!("{v:.digits$e}")
    } else if q == Quantity::Speed {
        speed_digits(v, digits)
    } else {
        format!("{v:.digits$}")
    };
    format!("{number}\u{a0}{unit}")
}

/// A speed to `digits` decimals (one, in rpm), or to three significant digits below 1,
/// so that an onset just above rest (0.018 rpm) does not read as 0.0 rpm (the terminal
/// summary's rule).
fn speed_digits(rpm: f64, digits: usize) -> String {
    if rpm == 0.0 || rpm.abs() >= 1.0 {
        format!("{rpm:.digits$}")
    } else {
        let digits = (2.0 - rpm.abs().log10().floor()).clamp(1.0, 12.0) as usize;
        format!("{rpm:.digits$}")
    }
}

#[cfg(test)]
mod tests {
    use super::{quantity, Quantity};
    use crate::case::units::{System, UnitSystem};

    #[test]
    fn numbers_carry_their_unit_and_precision() {
        let si = UnitSystem::default();
        let quantity = |k, v| quantity(&si, k, v);
        let q = |k, v| quantity(k, v).replace('\u{a0}', " ");
        assert_eq!(quantity(Quantity::Force, 49050.0), "49.0\u{a0}kN"); // 49.05 is 49.04999...
        assert_eq!(q(Quantity::Force, 49060.0), "49.1 kN");
        assert_eq!(q(Quantity::Force, -0.0), "0.0 kN");
        assert_eq!(q(Quantity::Torque, 4905.0), "4.91 kN·m");
        assert_eq!(q(Quantity::Speed, 0.017927), "0.0179 rpm");
        assert_eq!(q(Quantity::Speed, 101.55), "101.5 rpm"); // 101.549999...
        assert_eq!(q(Quantity::Diameter, 0.2159), "0.2159 m");
        assert_eq!(q(Quantity::Stress, 1.0e8), "100.0 MPa");
        assert_eq!(q(Quantity::Stiffness, 1.0e7), "1.000e7 N/m");
        assert_eq!(quantity(Quantity::Force, f64::INFINITY), "infinite");
        assert_eq!(quantity(Quantity::Force, f64::NAN), "not a number");
    }

    /// Oilfield with force in klbf and torque in kft.lbf (the oilfield paper case).
    /// Expected by hand from the exact factors (NIST SP 811 B.8): 1 lbf = 4.4482216152605
    /// N, 1 ft = 0.3048 m, 1 in = 0.0254 m, 1 ppg = 119.826427 kg/m³, 1 psi = 6894.757 Pa.
    #[test]
    fn an_oilfield_case_is_written_in_its_units() {
        let mut u = UnitSystem::new(System::Oilfield);
        let parse = |s| crate::case::units::Unit::parse(s).expect("unit");
        u.set(crate::case::units::Quantity::Force, parse("klbf"));
        u.set(crate::case::units::Quantity::Torque, parse("kft.lbf"));
        let q = |k, v| quantity(&u, k, v).replace('\u{a0}', " ");
        // 100 N resolution -> 0.01 klbf: 49050 N = 11.0271 klbf.
        assert_eq!(q(Quantity::Force, 49050.0), "11.03 klbf");
        // 10 N·m -> 0.001 kft.lbf: 4905 N·m / 1355.818 N·m = 3.61772 kft.lbf.
        assert_eq!(q(Quantity::Torque, 4905.0), "3.618 kft.lbf");
        // 0.1 m -> 0.1 ft: 2000 m = 6561.6798 ft.
        assert_eq!(q(Quantity::Depth, 2000.0), "6561.7 ft");
        // 0.0001 m -> 0.001 in: 0.2159 m = 8.5 in.
        assert_eq!(q(Quantity::Diameter, 0.2159), "8.500 in");
        // 1 kg/m³ -> 0.001 ppg: 1200 kg/m³ = 10.01449 ppg.
        assert_eq!(q(Quantity::Density, 1200.0), "10.014 ppg");
        // 0.1 MPa -> 1 psi (clamped to whole psi): 100 MPa = 14503.77 psi.
        assert_eq!(q(Quantity::Stress, 1.0e8), "14504 psi");
        // Speeds and frequencies are the same in every system.
        assert_eq!(q(Quantity::Speed, 101.55), "101.5 rpm");
        assert_eq!(q(Quantity::Frequency, 0.5), "0.5000 Hz");
    }
}
