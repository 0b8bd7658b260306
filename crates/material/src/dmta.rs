//! DMTA data: frequency sweeps at several temperatures (isotherms) or a ready master curve,
//! read from CSV (`#` starts a comment line; the first other line names the columns).
//!
//! Isotherms: `temperature_C,frequency_Hz,storage_MPa,loss_MPa`; master curve:
//! `frequency_Hz,storage_MPa,loss_MPa` (extra columns such as `tan_delta` are ignored).

use std::path::Path;

use crate::error::MaterialError;

/// One measured point (tensile moduli, MPa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DmtaPoint {
    /// Frequency, Hz (reduced frequency in a master curve).
    pub frequency_hz: f64,
    /// Storage modulus E', MPa.
    pub storage_mpa: f64,
    /// Loss modulus E'', MPa.
    pub loss_mpa: f64,
}

impl DmtaPoint {
    /// tan δ = E''/E'.
    pub fn tan_delta(&self) -> f64 {
        self.loss_mpa / self.storage_mpa
    }
}

/// A frequency sweep at one temperature, frequencies increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Isotherm {
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Points.
    pub points: Vec<DmtaPoint>,
}

/// What a DMTA file holds.
#[derive(Debug, Clone, PartialEq)]
pub enum DmtaData {
    /// Isotherms, temperatures increasing.
    Isotherms(Vec<Isotherm>),
    /// A master curve at an unknown (user-given) reference temperature.
    Master(Vec<DmtaPoint>),
}

impl DmtaData {
    /// The largest storage modulus E' of the data, MPa.
    pub fn max_storage_mpa(&self) -> f64 {
        let points: Box<dyn Iterator<Item = &DmtaPoint>> = match self {
            DmtaData::Isotherms(isotherms) => Box::new(isotherms.iter().flat_map(|i| i.points.iter())),
            DmtaData::Master(points) => Box::new(points.iter()),
        };
        points.map(|p| p.storage_mpa).fold(0.0, f64::max)
    }
}

fn err(origin: &str, line: usize, what: impl std::fmt::Display) -> MaterialError {
    MaterialError::Invalid(format!("{origin}:{line}: {what}"))
}

/// Column indices of a DMTA file (`temperature` only in isotherm files).
#[derive(Debug, Clone, Copy)]
struct Columns {
    frequency: usize,
    storage: usize,
    loss: usize,
    temperature: Option<usize>,
}

/// A data row: temperature (°C, isotherm files), the point and its 1-based line number.
type Row = (Option<f64>, DmtaPoint, usize);

/// Parses DMTA CSV text (`origin` names the file in errors).
///
/// Phases: the header's columns, the data rows, then the master curve or the isotherms (one
/// per temperature, increasing), each checked for increasing frequencies.
pub fn parse_dmta(text: &str, origin: &str) -> Result<DmtaData, MaterialError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (hline, header) = lines
        .next()
        .ok_or_else(|| err(origin, 1, "no header line (e.g. frequency_Hz,storage_MPa,loss_MPa)"))?;
    let cols = parse_header(header, origin, hline + 1)?;
    let rows = lines
        .map(|(i, line)| parse_row(line, i + 1, &cols, origin))
        .collect::<Result<Vec<Row>, MaterialError>>()?;
    if rows.is_empty() {
        return Err(err(origin, hline + 1, "no data rows"));
    }
    if cols.temperature.is_none() {
        let pts: Vec<(DmtaPoint, usize)> = rows.iter().map(|r| (r.1, r.2)).collect();
        check_sorted(&pts, origin)?;
        return Ok(DmtaData::Master(pts.into_iter().map(|p| p.0).collect()));
    }
    group_isotherms(&rows, origin).map(DmtaData::Isotherms)
}

/// The columns named in the header line (`line`, 1-based; names case-insensitive).
fn parse_header(header: &str, origin: &str, line: usize) -> Result<Columns, MaterialError> {
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    let col = |name: &str| names.iter().position(|n| n.eq_ignore_ascii_case(name));
    match (col("frequency_Hz"), col("storage_MPa"), col("loss_MPa")) {
        (Some(frequency), Some(storage), Some(loss)) => Ok(Columns {
            frequency,
            storage,
            loss,
            temperature: col("temperature_C"),
        }),
        _ => Err(err(
            origin,
            line,
            format!(
                "missing columns: need frequency_Hz, storage_MPa, loss_MPa (and temperature_C for isotherms); found {}",
                names.join(", ")
            ),
        )),
    }
}

/// One data row (`lineno`, 1-based): the point (frequency, moduli positive) and the temperature.
fn parse_row(line: &str, lineno: usize, cols: &Columns, origin: &str) -> Result<Row, MaterialError> {
    let cells: Vec<&str> = line.split(',').map(str::trim).collect();
    let get = |c: usize, name: &str| -> Result<f64, MaterialError> {
        let cell = cells
            .get(c)
            .ok_or_else(|| err(origin, lineno, format!("missing value for {name}")))?;
        cell.parse::<f64>()
            .map_err(|_| err(origin, lineno, format!("{name} '{cell}' is not a number")))
    };
    let p = DmtaPoint {
        frequency_hz: get(cols.frequency, "frequency_Hz")?,
        storage_mpa: get(cols.storage, "storage_MPa")?,
        loss_mpa: get(cols.loss, "loss_MPa")?,
    };
    for (name, v) in [
        ("frequency_Hz", p.frequency_hz),
        ("storage_MPa", p.storage_mpa),
        ("loss_MPa", p.loss_mpa),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(err(origin, lineno, format!("{name} must be positive, got {v}")));
        }
    }
    let temp = match cols.temperature {
        Some(c) => Some(get(c, "temperature_C")?),
        None => None,
    };
    Ok((temp, p, lineno))
}

/// Checks that the frequencies of `pts` (point, line number) strictly increase.
fn check_sorted(pts: &[(DmtaPoint, usize)], origin: &str) -> Result<(), MaterialError> {
    for w in pts.windows(2) {
        if w[1].0.frequency_hz == w[0].0.frequency_hz {
            return Err(err(
                origin,
                w[1].1,
                format!("duplicate frequency {} Hz", w[1].0.frequency_hz),
            ));
        }
        if w[1].0.frequency_hz < w[0].0.frequency_hz {
            return Err(err(
                origin,
                w[1].1,
                "frequencies must increase (within each temperature)",
            ));
        }
    }
    Ok(())
}

/// The rows grouped into isotherms, temperatures increasing, file order within each.
fn group_isotherms(rows: &[Row], origin: &str) -> Result<Vec<Isotherm>, MaterialError> {
    let mut temps: Vec<f64> = rows.iter().filter_map(|r| r.0).collect();
    temps.sort_by(f64::total_cmp);
    temps.dedup();
    let mut isotherms = Vec::new();
    for temp in temps {
        let pts: Vec<(DmtaPoint, usize)> = rows.iter().filter(|r| r.0 == Some(temp)).map(|r| (r.1, r.2)).collect();
        check_sorted(&pts, origin)?;
        isotherms.push(Isotherm {
            temperature_c: temp,
            points: pts.into_iter().map(|p| p.0).collect(),
        });
    }
    Ok(isotherms)
}

/// Reads a DMTA CSV file.
pub fn read_dmta(path: &Path) -> Result<DmtaData, MaterialError> {
    let text =
        fe_core::input_file::read_text(path).map_err(|e| MaterialError::Invalid(format!("{}: {e}", path.display())))?;
    parse_dmta(&text, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dmta_csv_works() {
        let d = parse_dmta(
            "# c\ntemperature_C,frequency_Hz,storage_MPa,loss_MPa\n0,1,10,1\n0,10,12,1.5\n5,1,9,0.9\n",
            "a.csv",
        )
        .unwrap();
        let DmtaData::Isotherms(iso) = d else { panic!() };
        assert_eq!(iso.len(), 2);
        assert_eq!(iso[0].points.len(), 2);
        let m = parse_dmta(
            "frequency_Hz,storage_MPa,loss_MPa,tan_delta\n1,10,1,0.1\n2,11,1,0.09\n",
            "m.csv",
        )
        .unwrap();
        assert!(matches!(m, DmtaData::Master(ref p) if p.len() == 2 && (p[0].tan_delta() - 0.1).abs() < 1e-15));
    }

    #[test]
    fn dmta_csv_handles_errors() {
        let cases = [
            ("frequency_Hz,storage_MPa\n1,2\n", "a.csv:1: missing columns"),
            (
                "frequency_Hz,storage_MPa,loss_MPa\n1,x,3\n",
                "a.csv:2: storage_MPa 'x' is not a number",
            ),
            (
                "frequency_Hz,storage_MPa,loss_MPa\n1,2,-3\n",
                "a.csv:2: loss_MPa must be positive",
            ),
            (
                "frequency_Hz,storage_MPa,loss_MPa\n# c\n2,2,3\n1,2,3\n",
                "a.csv:4: frequencies must increase",
            ),
            (
                "frequency_Hz,storage_MPa,loss_MPa\n1,2,3\n1,2,3\n",
                "a.csv:3: duplicate frequency",
            ),
            (
                "frequency_Hz,storage_MPa,loss_MPa\n1,2\n",
                "a.csv:2: missing value for loss_MPa",
            ),
        ];
        for (text, msg) in cases {
            let e = parse_dmta(text, "a.csv").unwrap_err().to_string();
            assert!(e.contains(msg), "{e} should contain {msg}");
        }
    }
}
