//! A warning whose quantities stay typed until it is shown: the stages say what the user
//! should know (`BUCKLED ... critical WOB 49.1 kN ... MD 1200.0-1350.0 m`) without
//! choosing a unit, and each output formats it once in its unit system: the terminal and
//! the report in the case's units, `summary.json` in SI unless `--output-units case`.
//!
//! A quantity is written with the resolution of a number of decimals in its SI display
//! unit (m, kN, kN.m: [`UnitSystem::display`]); another unit gets the decimals that keep
//! that resolution ([`UnitSystem::display_decimals`]).

use super::units::{Quantity, UnitSystem};

#[derive(Debug, Clone, PartialEq)]
enum Part {
    Text(String),
    /// A value in the internal unit of its quantity, and its decimals in the SI display
    /// unit.
    Value(Quantity, f64, i32),
    /// A range `from-to` of one quantity (one unit after both ends).
    Range(Quantity, f64, f64, i32),
}

/// One line of text with typed quantities in it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Warning {
    parts: Vec<Part>,
}

impl Warning {
    /// A warning starting with `text`.
    pub fn new(text: impl Into<String>) -> Warning {
        Warning::default().text(text)
    }

    /// `text` appended.
    pub fn text(mut self, text: impl Into<String>) -> Warning {
        self.parts.push(Part::Text(text.into()));
        self
    }

    /// The value `value` of `q` (internal unit) appended, shown at the resolution of
    /// `si_decimals` decimals in the SI display unit.
    pub fn value(mut self, q: Quantity, value: f64, si_decimals: i32) -> Warning {
        self.parts.push(Part::Value(q, value, si_decimals));
        self
    }

    /// The range `from-to` of `q` appended, one unit after it (`1200.0-1350.0 m`).
    pub fn range(mut self, q: Quantity, from: f64, to: f64, si_decimals: i32) -> Warning {
        self.parts.push(Part::Range(q, from, to, si_decimals));
        self
    }

    /// Every part of `other` appended.
    pub fn then(mut self, other: Warning) -> Warning {
        self.parts.extend(other.parts);
        self
    }

    /// `items` appended, `separator` between them.
    pub fn join(mut self, items: impl IntoIterator<Item = Warning>, separator: &str) -> Warning {
        for (i, item) in items.into_iter().enumerate() {
            if i > 0 {
                self.parts.push(Part::Text(separator.to_string()));
            }
            self.parts.extend(item.parts);
        }
        self
    }

    /// The line in `units`.
    pub fn show(&self, units: &UnitSystem) -> String {
        let mut s = String::new();
        for part in &self.parts {
            match *part {
                Part::Text(ref t) => s.push_str(t),
                Part::Value(q, v, d) => s.push_str(&units.display_fixed(q, v, d)),
                Part::Range(q, from, to, d) => {
                    let decimals = units.display_decimals(q, d);
                    let unit = units.display(q);
                    let shown = |v: f64| v * q.internal().factor / unit.factor + 0.0;
                    s.push_str(&format!(
                        "{:.decimals$}-{:.decimals$} {}",
                        shown(from),
                        shown(to),
                        unit.name
                    ));
                }
            }
        }
        s
    }

    /// The line in SI (the machine contract's units).
    pub fn si(&self) -> String {
        self.show(&UnitSystem::default())
    }
}

impl From<String> for Warning {
    fn from(text: String) -> Warning {
        Warning::new(text)
    }
}

impl From<&str> for Warning {
    fn from(text: &str) -> Warning {
        Warning::new(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::units::System;

    /// 10 klbf = 44482.216152605 N and 1000 ft = 304.8 m exactly (NIST SP 811 B.8).
    #[test]
    fn a_warning_is_shown_in_si_and_in_oilfield_units() {
        let w = Warning::new("critical WOB ")
            .value(Quantity::Force, 44482.216152605, 1)
            .text(", MD ")
            .range(Quantity::Depth, 304.8, 609.6, 1)
            .text(", torque ")
            .value(Quantity::Torque, 1355.8179483314004, 2);
        assert_eq!(
            w.si(),
            "critical WOB 44.5 kN, MD 304.8-609.6 m, torque 1.36 kN.m"
        );
        let oilfield = UnitSystem::new(System::Oilfield);
        assert_eq!(
            w.show(&oilfield),
            "critical WOB 10.00 klbf, MD 1000.0-2000.0 ft, torque 1.000 kft.lbf"
        );
    }

    #[test]
    fn plain_text_and_lists() {
        let list = [(1.0, 2.0), (3.0, 4.0)]
            .iter()
            .map(|&(a, b)| Warning::default().range(Quantity::Depth, a, b, 0));
        let w = Warning::from("MD ").join(list, ", ").then(" (end)".into());
        assert_eq!(w.si(), "MD 1-2 m, 3-4 m (end)");
        let metric = UnitSystem::new(System::Metric);
        assert_eq!(Warning::from("no unit").show(&metric), "no unit");
    }
}
