//! How the report writes a dimensional number: every one goes through [`quantity`], so
//! that the units of the case (issue 17, items 1–3) can be switched on in one place.
//! For now everything is SI, with the precisions the terminal summary uses.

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
}

/// `value` (SI) as the report writes it: the number, a no-break space (the unit does not
/// wrap onto the next line of a table cell), the unit.
/// Not finite values (an infinite critical force where there is no clearance) are
/// written as words, never as a misleading number.
pub fn quantity(q: Quantity, value: f64) -> String {
    if value.is_nan() {
        return "not a number".into();
    }
    if value.is_infinite() {
        return if value > 0.0 { "infinite" } else { "-infinite" }.into();
    }
    // `+ 0.0` turns a -0.0 (a weightless case's hook load) into 0.0.
    let v = value + 0.0;
    let (number, unit) = match q {
        Quantity::Force => (format!("{:.1}", v / 1e3 + 0.0), "kN"),
        Quantity::SmallForce => (format!("{v:.1}"), "N"),
        Quantity::Torque => (format!("{:.2}", v / 1e3 + 0.0), "kN·m"),
        Quantity::Depth => (format!("{v:.1}"), "m"),
        Quantity::Length => (format!("{v:.3}"), "m"),
        Quantity::Diameter => (format!("{v:.4}"), "m"),
        Quantity::Penetration => (format!("{v:.2e}"), "m"),
        Quantity::Speed => (speed_digits(v), "rpm"),
        Quantity::Frequency => (format!("{v:.4}"), "Hz"),
        Quantity::Density => (format!("{v:.0}"), "kg/m³"),
        Quantity::DoglegSeverity => (format!("{v:.2}"), "°/30\u{a0}m"),
        Quantity::Acceleration => (format!("{v:.2}"), "m/s²"),
        Quantity::Mass => (format!("{v:.4}"), "kg"),
        Quantity::Inertia => (format!("{v:.4e}"), "kg·m²"),
        Quantity::Stiffness => (format!("{v:.3e}"), "N/m"),
        Quantity::Viscosity => (format!("{v:.3e}"), "m²/s"),
    };
    format!("{number}\u{a0}{unit}")
}

/// A speed to one decimal, or to three significant digits below 1 rpm, so that an onset
/// just above rest (0.018 rpm) does not read as 0.0 rpm (the terminal summary's rule).
fn speed_digits(rpm: f64) -> String {
    if rpm == 0.0 || rpm.abs() >= 1.0 {
        format!("{rpm:.1}")
    } else {
        let digits = (2.0 - rpm.abs().log10().floor()).clamp(1.0, 12.0) as usize;
        format!("{rpm:.digits$}")
    }
}

#[cfg(test)]
mod tests {
    use super::{quantity, Quantity};

    #[test]
    fn numbers_carry_their_unit_and_precision() {
        let q = |k, v| quantity(k, v).replace('\u{a0}', " ");
        assert_eq!(quantity(Quantity::Force, 49050.0), "49.0\u{a0}kN"); // 49.05 is 49.04999...
        assert_eq!(q(Quantity::Force, 49060.0), "49.1 kN");
        assert_eq!(q(Quantity::Force, -0.0), "0.0 kN");
        assert_eq!(q(Quantity::Torque, 4905.0), "4.91 kN·m");
        assert_eq!(q(Quantity::Speed, 0.017927), "0.0179 rpm");
        assert_eq!(q(Quantity::Speed, 101.55), "101.5 rpm"); // 101.549999...
        assert_eq!(q(Quantity::Diameter, 0.2159), "0.2159 m");
        assert_eq!(quantity(Quantity::Force, f64::INFINITY), "infinite");
        assert_eq!(quantity(Quantity::Force, f64::NAN), "not a number");
    }
}
