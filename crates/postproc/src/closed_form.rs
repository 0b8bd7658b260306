//! Closed-form references (Johnson, *Contact Mechanics*, §13.2; DESIGN.md §5). Units µm, MPa.

use std::f64::consts::PI;

/// Full-contact pressure of a rigid sine `A cos 2πx/λ` on an elastic half-plane:
/// `p* = π E* A / λ` (MPa), with `E* = E/(1 − ν²)`.
pub fn westergaard_full_contact_pressure(plane_strain_modulus: f64, amplitude: f64, wavelength: f64) -> f64 {
    PI * plane_strain_modulus * amplitude / wavelength
}

/// Contact half-width `a` (µm) under mean pressure `p̄`: `p̄/p* = sin²(πa/λ)`; `λ/2` at and
/// above full contact.
pub fn westergaard_half_width(mean_pressure: f64, full_contact_pressure: f64, wavelength: f64) -> f64 {
    let r = (mean_pressure / full_contact_pressure).clamp(0.0, 1.0);
    wavelength / PI * r.sqrt().asin()
}

/// Contact pressure (MPa) at `x` (µm from the asperity top) for half-width `a`:
/// `p(x) = (2p̄ / sin²(πa/λ)) cos(πx/λ) √(sin²(πa/λ) − sin²(πx/λ))`, zero for `|x| > a`.
pub fn westergaard_pressure(x: f64, mean_pressure: f64, half_width: f64, wavelength: f64) -> f64 {
    // Reduce x to (−λ/2, λ/2].
    let x = x - wavelength * (x / wavelength).round();
    let sa = (PI * half_width / wavelength).sin().powi(2);
    let sx = (PI * x / wavelength).sin().powi(2);
    if x.abs() >= half_width || sa <= sx {
        return 0.0;
    }
    2.0 * mean_pressure / sa * (PI * x / wavelength).cos() * (sa - sx).sqrt()
}

/// Penetration depth of the contact edges below the asperity top, `h = A(1 − cos 2πa/λ)` (µm).
pub fn westergaard_penetration(amplitude: f64, half_width: f64, wavelength: f64) -> f64 {
    amplitude * (1.0 - (2.0 * PI * half_width / wavelength).cos())
}

/// Full-contact steady sliding of a linear viscoelastic half-plane over a small-amplitude sine:
/// `µ = (kA)² E''(ω) / (4 (1 − ν²) p̄)` with `k = 2π/λ`, `ω = k v` (DESIGN.md §5).
pub fn full_contact_sliding_friction(
    wavelength: f64,
    amplitude: f64,
    loss_modulus: f64,
    poisson: f64,
    mean_pressure: f64,
) -> f64 {
    let ka = 2.0 * PI / wavelength * amplitude;
    ka * ka * loss_modulus / (4.0 * (1.0 - poisson * poisson) * mean_pressure)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn westergaard_pressure_integrates_to_mean() {
        let (lambda, pbar, pstar) = (100.0, 0.3, 1.0);
        let a = westergaard_half_width(pbar, pstar, lambda);
        let n = 200_000;
        let dx = lambda / n as f64;
        let total: f64 = (0..n)
            .map(|i| westergaard_pressure(-50.0 + (i as f64 + 0.5) * dx, pbar, a, lambda) * dx)
            .sum();
        assert!((total / lambda - pbar).abs() < 1e-4 * pbar, "{}", total / lambda);
        assert!(westergaard_pressure(a + 0.1, pbar, a, lambda) == 0.0);
        // Full contact at p* gives a = λ/2 and h = 2A.
        assert!((westergaard_half_width(1.0, 1.0, lambda) - 50.0).abs() < 1e-12);
        assert!((westergaard_penetration(4.0, 50.0, lambda) - 8.0).abs() < 1e-12);
    }

    #[test]
    fn full_contact_friction_matches_hand_value() {
        // kA = 0.1, E'' = 3, ν = ½, p̄ = 1: µ = 0.01·3/(4·0.75) = 0.01.
        let lambda = 2.0 * PI * 10.0;
        assert!((full_contact_sliding_friction(lambda, 1.0, 3.0, 0.5, 1.0) - 0.01).abs() < 1e-15);
    }
}
