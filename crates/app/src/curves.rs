//! `hysfric curves`: a material's linear-viscoelastic master curves (E', E'', tan δ) at several
//! temperatures, as CSV and an SVG plot like the reference study's Figures 5–10.

use std::fmt::Write as _;
use std::path::Path;

use material::linear_viscoelastic::LinearViscoelastic;

use crate::error::AppError;
use crate::output::write_atomic;
use crate::plots::{log_x_plot, per_temperature, Panel};

/// Frequencies of the curves: 1e-8 … 1e16 Hz, 10 points per decade.
pub fn frequency_grid() -> Vec<f64> {
    (0..=240).map(|k| 10f64.powf(-8.0 + 0.1 * k as f64)).collect()
}

/// One curve point.
#[derive(Debug, Clone, Copy)]
pub struct CurvePoint {
    /// °C.
    pub temperature_c: f64,
    /// Hz.
    pub frequency_hz: f64,
    /// E', MPa.
    pub storage_mpa: f64,
    /// E'', MPa.
    pub loss_mpa: f64,
}

/// E', E'' on the grid at each temperature.
pub fn curves(lv: &LinearViscoelastic, temperatures: &[f64]) -> Result<Vec<CurvePoint>, AppError> {
    let mut out = Vec::new();
    for &t in temperatures {
        for f in frequency_grid() {
            let m = lv
                .tensile_modulus(f, t)
                .map_err(|e| AppError::Invalid(format!("material: {e}")))?;
            out.push(CurvePoint {
                temperature_c: t,
                frequency_hz: f,
                storage_mpa: m.storage,
                loss_mpa: m.loss,
            });
        }
    }
    Ok(out)
}

/// Writes `curves.csv` and `curves.svg` into `dir`.
pub fn write_curves(dir: &Path, points: &[CurvePoint], temperatures: &[f64], title: &str) -> Result<(), AppError> {
    std::fs::create_dir_all(dir).map_err(|source| AppError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut csv = String::from("temperature_C,frequency_Hz,storage_MPa,loss_MPa,tan_delta\n");
    for p in points {
        let _ = writeln!(
            csv,
            "{},{:.6e},{:.6e},{:.6e},{:.6e}",
            p.temperature_c,
            p.frequency_hz,
            p.storage_mpa,
            p.loss_mpa,
            p.loss_mpa / p.storage_mpa
        );
    }
    write_atomic(&dir.join("curves.csv"), &csv)?;
    let series = |value: &dyn Fn(&CurvePoint) -> f64| {
        per_temperature(
            temperatures,
            points,
            |p| p.temperature_c,
            |p| (p.frequency_hz, value(p)),
        )
    };
    let panels = [
        Panel {
            y_label: "E' (MPa)".into(),
            log_y: true,
            series: series(&|p| p.storage_mpa),
            ..Panel::default()
        },
        Panel {
            y_label: "tan δ".into(),
            log_y: false,
            series: series(&|p| p.loss_mpa / p.storage_mpa),
            ..Panel::default()
        },
    ];
    let svg = log_x_plot(
        title,
        "frequency (Hz)",
        &panels,
        &[(100.0, "100 Hz".into()), (900.0, "900 Hz".into())],
    );
    write_atomic(&dir.join("curves.svg"), &svg)
}
