//! Measured profiles: a periodic height profile sampled on a uniform grid (CSV `x_um,height_um`,
//! `#` comments; the profile is taken as one period: N samples at spacing dx, period N·dx),
//! reduced to its dominant harmonics (the largest amplitudes of its discrete Fourier transform,
//! i.e. the peaks of its power spectral density) and represented as a [`Superposed`] surface:
//! smooth and exactly periodic, with analytic slopes and curvatures for the contact.

use std::path::Path;

use crate::error::SurfaceError;
use crate::harmonic::Harmonic;
use crate::superposed::Superposed;

/// Reads `x_um,height_um` samples.
pub fn read_profile(path: &Path) -> Result<Vec<(f64, f64)>, SurfaceError> {
    let text =
        fe_core::input_file::read_text(path).map_err(|e| SurfaceError::Profile(format!("{}: {e}", path.display())))?;
    let mut out = Vec::new();
    let mut header_seen = false;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Option<(f64, f64)> = match cells.as_slice() {
            [a, b, ..] => a.parse().ok().zip(b.parse().ok()),
            _ => None,
        };
        match parsed {
            Some(p) if p.0.is_finite() && p.1.is_finite() => out.push(p),
            None if !header_seen && out.is_empty() => header_seen = true,
            _ => {
                return Err(SurfaceError::Profile(format!(
                    "{}:{}: expected two numbers x_um,height_um, got '{line}'",
                    path.display(),
                    i + 1
                )))
            }
        }
    }
    if out.is_empty() {
        return Err(SurfaceError::Profile(format!(
            "{}: no samples (expected lines x_um,height_um)",
            path.display()
        )));
    }
    Ok(out)
}

/// The `count` dominant harmonics of a uniformly sampled periodic profile.
pub fn dominant_harmonics(points: &[(f64, f64)], count: usize) -> Result<(Vec<Harmonic>, f64), SurfaceError> {
    let n = points.len();
    if n < 8 {
        return Err(SurfaceError::Profile(format!(
            "a measured profile needs at least 8 samples, got {n}"
        )));
    }
    let dx = points[1].0 - points[0].0;
    if dx <= 0.0
        || dx.is_nan()
        || points
            .windows(2)
            .any(|w| ((w[1].0 - w[0].0) - dx).abs() > 1e-6 * dx.abs())
    {
        return Err(SurfaceError::Profile(
            "samples must be uniformly spaced in increasing x".into(),
        ));
    }
    let period = dx * n as f64;
    let x0 = points[0].0;
    let mut modes: Vec<Harmonic> = (1..=n / 2)
        .map(|m| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, p) in points.iter().enumerate() {
                let a = std::f64::consts::TAU * (m * j) as f64 / n as f64;
                re += p.1 * a.cos();
                im -= p.1 * a.sin();
            }
            let scale = if 2 * m == n { 1.0 } else { 2.0 } / n as f64;
            let phase = im.atan2(re) - std::f64::consts::TAU * m as f64 * x0 / period;
            Harmonic {
                wavelength_um: period / m as f64,
                amplitude_um: scale * (re * re + im * im).sqrt(),
                phase_rad: phase,
            }
        })
        .collect();
    modes.sort_by(|a, b| b.amplitude_um.total_cmp(&a.amplitude_um));
    modes.truncate(count.max(1));
    let largest = modes.first().map_or(0.0, |h| h.amplitude_um);
    modes.retain(|h| h.amplitude_um > 1e-9 * largest);
    if modes.is_empty() {
        return Err(SurfaceError::Profile("the profile is flat".into()));
    }
    Ok((modes, period))
}

/// A measured profile as a superposed-harmonic surface of its `count` dominant harmonics.
pub fn measured_surface(path: &Path, count: usize) -> Result<Superposed, SurfaceError> {
    let (h, _) = dominant_harmonics(&read_profile(path)?, count)?;
    Superposed::new(&h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fe_core::RoughSurface;

    #[test]
    fn dominant_harmonics_recover_a_two_mode_profile() {
        let n = 256;
        let l = 100.0;
        let points: Vec<(f64, f64)> = (0..n)
            .map(|j| {
                let x = -50.0 + l * j as f64 / n as f64;
                (
                    x,
                    4.0 * (std::f64::consts::TAU * x / l).cos()
                        + 1.0 * (std::f64::consts::TAU * 9.0 * x / l + 0.3).cos()
                        + 0.7,
                )
            })
            .collect();
        let (h, period) = dominant_harmonics(&points, 2).unwrap();
        assert!((period - l).abs() < 1e-9);
        assert!((h[0].amplitude_um - 4.0).abs() < 1e-9 && (h[0].wavelength_um - 100.0).abs() < 1e-9);
        assert!((h[1].amplitude_um - 1.0).abs() < 1e-9 && (h[1].wavelength_um - l / 9.0).abs() < 1e-9);
        let s = Superposed::new(&h).unwrap();
        for &(x, y) in points.iter().step_by(17) {
            assert!((s.height(x) - (y - 0.7)).abs() < 1e-9, "at {x}");
        }
        assert!(dominant_harmonics(&points[..4], 2).is_err());
        let uneven: Vec<(f64, f64)> = points
            .iter()
            .enumerate()
            .map(|(j, p)| (p.0 + if j == 3 { 0.1 } else { 0.0 }, p.1))
            .collect();
        assert!(dominant_harmonics(&uneven, 2).is_err());
    }
}
