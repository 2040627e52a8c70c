//! The well trajectory: survey stations from the inline `well.stations` table or from a
//! CSV file (`md,inc,azi`), checked (two or more, MD from 0 and increasing, inclination
//! in 0..180). A CSV header may name its units (`md_ft`, `md [ft]`, `inc [rad]`); a
//! column without one reads in the case's depth unit (MD) or in degrees (angles).

use super::file::WellFile;
use super::units::{header_unit, Quantity, UnitSystem};
use super::{invalid, CaseError, Station};
use std::path::Path;

pub(super) fn read_stations(
    well: &WellFile,
    file: &Path,
    dir: &Path,
    units: &UnitSystem,
) -> Result<Vec<Station>, CaseError> {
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
                read_survey_csv(&csv_path, file, units)?,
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
        if i > 0 {
            let beta = dogleg_deg(&stations[i - 1], s);
            if beta > MAX_DOGLEG_DEG {
                return Err(invalid(
                    file,
                    at,
                    format!(
                        "a dogleg of {beta:.1} deg from the station before (MD {} to {} m) turns \
                         the well back on itself, where its arc is not defined: add stations \
                         between (at most {MAX_DOGLEG_DEG} deg from one to the next)",
                        stations[i - 1].md,
                        s.md
                    ),
                ));
            }
        }
    }
    Ok(stations)
}

/// Largest dogleg between two consecutive stations: the minimum-curvature arc of a
/// turn near 180 deg has no defined plane, and its points lose all their digits.
const MAX_DOGLEG_DEG: f64 = 170.0;

/// Dogleg angle (deg) between two stations' directions.
fn dogleg_deg(a: &Station, b: &Station) -> f64 {
    let (i1, i2) = (a.inc_deg.to_radians(), b.inc_deg.to_radians());
    let azimuth = (b.azi_deg - a.azi_deg).to_radians();
    let cos = i1.cos() * i2.cos() + i1.sin() * i2.sin() * azimuth.cos();
    cos.clamp(-1.0, 1.0).acos().to_degrees()
}

fn read_survey_csv(
    path: &Path,
    case_file: &Path,
    units: &UnitSystem,
) -> Result<Vec<Station>, CaseError> {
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
    // A column by name, with the factor from its unit to the internal one.
    let column = |name: &str, q: Quantity| -> Result<(usize, f64), CaseError> {
        for (i, h) in headers.iter().enumerate() {
            let unit = match header_unit(h, name) {
                None => continue,
                Some(Ok(unit)) => unit,
                Some(Err(e)) => return Err(invalid(case_file, &key, format!("header `{h}`: {e}"))),
            };
            let factor = match unit {
                None if q == Quantity::Depth => match units.input_unit(q) {
                    Some(u) => u.factor / q.internal().factor,
                    None => 1.0,
                },
                None => 1.0,
                Some(u) if u.dim == q.internal().dim => u.factor / q.internal().factor,
                Some(u) => {
                    return Err(invalid(
                        case_file,
                        &key,
                        format!(
                            "header `{h}`: {} is not a unit of {} (e.g. {})",
                            u.name,
                            if q == Quantity::Depth {
                                "length"
                            } else {
                                "angle"
                            },
                            if q == Quantity::Depth {
                                "m, ft"
                            } else {
                                "deg, rad"
                            }
                        ),
                    ))
                }
            };
            return Ok((i, factor));
        }
        Err(invalid(
            case_file,
            &key,
            format!("the header has no column `{name}` (expected md,inc,azi)"),
        ))
    };
    let (c_md, c_inc, c_azi) = (
        column("md", Quantity::Depth)?,
        column("inc", Quantity::Angle)?,
        column("azi", Quantity::Angle)?,
    );
    let mut stations = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let row = i + 2;
        let record = record.map_err(|e| invalid(case_file, &key, format!("line {row}: {e}")))?;
        let field = |(c, factor): (usize, f64), name: &str| -> Result<f64, CaseError> {
            let text = record.get(c).unwrap_or("");
            let x = text.parse::<f64>().map_err(|_| {
                invalid(
                    case_file,
                    &key,
                    format!("line {row}: {name} \"{text}\" is not a number"),
                )
            })?;
            // Factor 1 leaves an SI survey's numbers untouched.
            Ok(if factor == 1.0 { x } else { x * factor })
        };
        stations.push(Station {
            md: field(c_md, "md")?,
            inc_deg: field(c_inc, "inc")?,
            azi_deg: field(c_azi, "azi")?,
        });
    }
    Ok(stations)
}
