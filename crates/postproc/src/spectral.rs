//! Spectral (periodic boundary-element) steady sliding of a rigid periodic profile over a
//! linear viscoelastic half-plane, in the frame moving with the surface (small strain).
//!
//! The surface moves at −v under the rubber, so a pressure mode `p_k e^{ikx}` loads the
//! material at `ω = k v`. The normal surface displacement (into the rubber) answers mode by mode
//! (Johnson §2.9 for the elastic half-plane, with the correspondence principle):
//!
//! `w_k = 2 p_k / (|k| E*(kv)),   E*(ω) = plane-strain complex modulus, E*(−ω) = conj E*(ω)`,
//!
//! and the mean mode is the rigid approach `c`. Unilateral contact: gap
//! `g = w + c − s ≥ 0`, `p ≥ 0`, `g p = 0`, `mean p = p̄`. Solved by the constrained conjugate
//! gradient of Polonsky & Keer ([`crate::polonsky_keer`], one loop, two FFT pairs an
//! iteration); should it not converge, by the earlier active-set iteration: on the current
//! contact set the linear system `(K p)_A + c = s_A`, `mean p = p̄` (non-symmetric for a
//! viscoelastic E*) solved by BiCGSTAB with FFT matrix–vector products, points with negative
//! pressure leaving the set and points that penetrate joining it until it no longer changes.
//!
//! Friction on the rubber: `F_x = −∫ p s' dx` (normal tractions on inclined flanks), so
//! `µ = −F_x / F_y` (positive when it opposes the sliding).

use std::sync::Arc;

use fe_core::RoughSurface;
use nalgebra::Complex;
use rustfft::{Fft, FftPlanner};

/// A spectral solution.
#[derive(Debug, Clone)]
pub struct SpectralSolution {
    /// Grid x, µm (cell frame, x ∈ [−L/2, L/2)).
    pub x: Vec<f64>,
    /// Pressure, MPa.
    pub pressure: Vec<f64>,
    /// Rubber surface height `w + c`, µm.
    pub surface_height: Vec<f64>,
    /// Rigid profile height `s`, µm (top at 0).
    pub profile: Vec<f64>,
    /// µ = −F_x/F_y.
    pub mu: f64,
    /// Active-set iterations (0: solved by the Polonsky–Keer iteration alone).
    pub active_set_iterations: usize,
    /// Polonsky–Keer iterations, plus the BiCGSTAB iterations when the active set ran.
    pub linear_iterations: usize,
}

/// Why a spectral solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectralError {
    /// Bad input.
    #[error("spectral: {0}")]
    Invalid(String),
    /// No convergence.
    #[error("spectral: {0} did not converge; try more points or a smaller speed range")]
    NotConverged(String),
}

struct Operator {
    n: usize,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    /// `2/(|k| E*(kv))` per FFT bin (bin 0: 0).
    compliance: Vec<Complex<f64>>,
    buf: Vec<Complex<f64>>,
}

impl crate::polonsky_keer::Compliance for Operator {
    fn apply(&mut self, v: &[f64], out: &mut [f64]) {
        Operator::apply(self, v, out);
    }
}

impl Operator {
    fn apply(&mut self, p: &[f64], out: &mut [f64]) {
        for (b, &v) in self.buf.iter_mut().zip(p) {
            *b = Complex::new(v, 0.0);
        }
        self.fwd.process(&mut self.buf);
        for (b, c) in self.buf.iter_mut().zip(&self.compliance) {
            *b *= c;
        }
        self.inv.process(&mut self.buf);
        let scale = 1.0 / self.n as f64;
        for (o, b) in out.iter_mut().zip(&self.buf) {
            *o = b.re * scale;
        }
    }
}

/// Settings of the spectral solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralSettings {
    /// Grid points over the period (a power of two is fastest).
    pub points: usize,
    /// Relative tolerance of the linear solves.
    pub tolerance: f64,
    /// Active-set iteration cap.
    pub max_active_set: usize,
}

impl Default for SpectralSettings {
    fn default() -> Self {
        Self {
            points: 4096,
            tolerance: 1e-10,
            max_active_set: 200,
        }
    }
}

/// The complementarity error at which Polonsky–Keer hands a viscoelastic solve over to the
/// active set.
const PK_HANDOFF: f64 = 1e-5;
/// Most Polonsky–Keer iterations before that handover.
const PK_HANDOFF_ITERATIONS: usize = 400;
/// The relative tolerance of the active set's solves while the set still changes; once it
/// holds at this tolerance, one solve to the settings' tolerance and a last check of the set
/// finish (an inexact active-set method: the intermediate sets are discarded anyway).
const LOOSE_SET_TOLERANCE: f64 = 1e-6;

/// Most grid points a spectral solve takes: 2²² (65 536 resolve the study's narrowest
/// contacts; each point costs about 1 kB of FFT buffers and iterates).
pub const MAX_POINTS: usize = 1 << 22;

impl SpectralSettings {
    /// Checks the grid: 16 ≤ points ≤ [`MAX_POINTS`].
    pub fn validate(&self) -> Result<(), SpectralError> {
        let n = self.points;
        if n < 16 {
            return Err(SpectralError::Invalid(format!("points must be at least 16, got {n}")));
        }
        if n > MAX_POINTS {
            return Err(SpectralError::Invalid(format!(
                "points = {n} is more than {MAX_POINTS} (2^22); 65536 resolve the study's narrowest contacts"
            )));
        }
        Ok(())
    }
}

/// Solves steady sliding at speed `speed` (µm/s) and mean pressure `mean_pressure` (MPa);
/// `modulus(ω)` is the plane-strain complex modulus at angular frequency ω ≥ 0 (rad/s).
pub fn solve_spectral(
    surface: &dyn RoughSurface,
    modulus: &dyn Fn(f64) -> Complex<f64>,
    speed: f64,
    mean_pressure: f64,
    settings: &SpectralSettings,
    warm_start: Option<&[f64]>,
) -> Result<SpectralSolution, SpectralError> {
    let n = settings.points;
    settings.validate()?;
    if !(mean_pressure.is_finite() && mean_pressure > 0.0) {
        return Err(SpectralError::Invalid(format!(
            "mean pressure must be positive, got {mean_pressure}"
        )));
    }
    let l = surface.period();
    let dx = l / n as f64;
    let x: Vec<f64> = (0..n).map(|j| -0.5 * l + j as f64 * dx).collect();
    let top = surface.max_height();
    let s: Vec<f64> = x.iter().map(|&xi| surface.height(xi) - top).collect();
    let mut planner = FftPlanner::new();
    let compliance: Vec<Complex<f64>> = (0..n)
        .map(|b| {
            if b == 0 {
                return Complex::new(0.0, 0.0);
            }
            let m = if b <= n / 2 { b as f64 } else { b as f64 - n as f64 };
            let k = std::f64::consts::TAU * m / l;
            let omega = k * speed;
            let e = modulus(omega.abs());
            let e = if omega < 0.0 { e.conj() } else { e };
            Complex::new(2.0, 0.0) / (k.abs() * e)
        })
        .collect();
    if compliance.iter().any(|c| !c.re.is_finite() || !c.im.is_finite()) {
        return Err(SpectralError::Invalid(
            "the modulus is zero or not finite at some frequency".into(),
        ));
    }
    let mut op = Operator {
        n,
        fwd: planner.plan_fft_forward(n),
        inv: planner.plan_fft_inverse(n),
        compliance,
        buf: vec![Complex::new(0.0, 0.0); n],
    };
    let fx_over_fy = |p: &[f64]| {
        let fx: f64 = -(0..n).map(|j| p[j] * surface.slope(x[j])).sum::<f64>() * dx;
        let fy: f64 = p.iter().sum::<f64>() * dx;
        -fx / fy
    };
    // The elastic (symmetric) operator: Polonsky–Keer to the tolerance. The viscoelastic one:
    // Polonsky–Keer finds the contact set fast but converges slowly once the loss modulus's
    // non-symmetry spoils its conjugate directions, so it hands over, at PK_HANDOFF, to the
    // active-set iteration, which then starts on (nearly) the final set.
    let symmetric = op.compliance.iter().all(|c| c.im == 0.0);
    let (tolerance, cap) = if symmetric {
        (1e-2 * settings.tolerance, (4 * n).max(2000))
    } else {
        (PK_HANDOFF, PK_HANDOFF_ITERATIONS)
    };
    let contact = crate::polonsky_keer::solve(&mut op, &s, mean_pressure, tolerance, cap, warm_start);
    if symmetric && contact.converged {
        let mu = fx_over_fy(&contact.pressure);
        return Ok(SpectralSolution {
            surface_height: contact.displacement.iter().map(|w| w + contact.approach).collect(),
            profile: s,
            x,
            pressure: contact.pressure,
            mu,
            active_set_iterations: 0,
            linear_iterations: contact.iterations,
        });
    }
    tracing::debug!(
        iterations = contact.iterations,
        error = contact.error,
        "spectral: Polonsky–Keer hands over to the active set"
    );
    let pk_iterations = contact.iterations;
    let warm_start = Some(&contact.pressure[..]);
    // Initial active set: the top of the profile (or the warm start's contact).
    let mut active: Vec<bool> = match warm_start {
        Some(p) if p.len() == n && p.iter().any(|&v| v > 0.0) => p.iter().map(|&v| v > 0.0).collect(),
        _ => s
            .iter()
            .map(|&v| v > -0.05 * surface.peak_to_valley().max(1e-12))
            .collect(),
    };
    let mut p = contact.pressure.clone();
    let mut c = contact.approach;
    let mut linear_iterations = pk_iterations;
    let mut w = vec![0.0; n];
    let mut tolerance = settings.tolerance.max(LOOSE_SET_TOLERANCE);
    let mut it = 0;
    while it < settings.max_active_set {
        it += 1;
        let its = solve_restricted(&mut op, &s, &active, mean_pressure, tolerance, &mut p, &mut c)?;
        linear_iterations += its;
        // Leave: negative pressure. Join: penetration.
        op.apply(&p, &mut w);
        let mut changed = false;
        let scale = surface.peak_to_valley().max(1e-12);
        for j in 0..n {
            if active[j] && p[j] < 0.0 {
                active[j] = false;
                changed = true;
            } else if !active[j] && w[j] + c - s[j] < -1e-9 * scale {
                active[j] = true;
                changed = true;
            }
        }
        if !changed && tolerance > settings.tolerance {
            // The tight solve on the settled set does not count as a set iteration.
            tolerance = settings.tolerance;
            it -= 1;
            continue;
        }
        if !changed {
            let mu = fx_over_fy(&p);
            return Ok(SpectralSolution {
                surface_height: w.iter().map(|wi| wi + c).collect(),
                profile: s,
                x,
                pressure: p.iter().map(|v| v.max(0.0)).collect(),
                mu,
                active_set_iterations: it,
                linear_iterations,
            });
        }
        for j in 0..n {
            if !active[j] {
                p[j] = 0.0;
            }
        }
    }
    Err(SpectralError::NotConverged(format!(
        "the active set (after {} iterations)",
        settings.max_active_set
    )))
}

/// BiCGSTAB on the active set for `(K p)_A + c = s_A`, `mean p = p̄`; unknowns `[p_A, c]`.
fn solve_restricted(
    op: &mut Operator,
    s: &[f64],
    active: &[bool],
    mean_pressure: f64,
    tol: f64,
    p: &mut [f64],
    c: &mut f64,
) -> Result<usize, SpectralError> {
    let n = s.len();
    let idx: Vec<usize> = (0..n).filter(|&j| active[j]).collect();
    if idx.is_empty() {
        return Err(SpectralError::NotConverged("the contact set became empty".into()));
    }
    let m = idx.len() + 1;
    let scale_c = 1.0; // c is in µm like w
    let mut full = vec![0.0; n];
    let mut out = vec![0.0; n];
    // The constraint row is scaled so that it weighs like a displacement equation.
    let row_scale = {
        let mut e = vec![0.0; n];
        e[0] = 1.0;
        op.apply(&e, &mut out);
        out[0].abs().max(1e-300) * n as f64 / idx.len() as f64
    };
    let mut matvec = |v: &[f64], r: &mut [f64]| {
        full.iter_mut().for_each(|f| *f = 0.0);
        for (k, &j) in idx.iter().enumerate() {
            full[j] = v[k];
        }
        op.apply(&full, &mut out);
        for (k, &j) in idx.iter().enumerate() {
            r[k] = out[j] + scale_c * v[m - 1];
        }
        r[m - 1] = row_scale * v[..m - 1].iter().sum::<f64>() / n as f64;
    };
    let mut b: Vec<f64> = idx.iter().map(|&j| s[j]).collect();
    b.push(row_scale * mean_pressure);
    let mut xv: Vec<f64> = idx.iter().map(|&j| p[j]).collect();
    xv.push(*c / scale_c);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let bnorm = dot(&b, &b).sqrt().max(1e-300);
    let mut r = vec![0.0; m];
    matvec(&xv, &mut r);
    for k in 0..m {
        r[k] = b[k] - r[k];
    }
    let r0 = r.clone();
    let (mut rho, mut alpha, mut omega) = (1.0, 1.0, 1.0);
    let mut v = vec![0.0; m];
    let mut pv = vec![0.0; m];
    let mut sv = vec![0.0; m];
    let mut t = vec![0.0; m];
    let max_it = 20 * m + 1000;
    for it in 1..=max_it {
        if dot(&r, &r).sqrt() <= tol * bnorm {
            for (k, &j) in idx.iter().enumerate() {
                p[j] = xv[k];
            }
            *c = xv[m - 1] * scale_c;
            return Ok(it - 1);
        }
        let rho_new = dot(&r0, &r);
        if rho_new.abs() < 1e-300 {
            break;
        }
        let beta = (rho_new / rho) * (alpha / omega);
        rho = rho_new;
        for k in 0..m {
            pv[k] = r[k] + beta * (pv[k] - omega * v[k]);
        }
        matvec(&pv, &mut v);
        alpha = rho / dot(&r0, &v);
        for k in 0..m {
            sv[k] = r[k] - alpha * v[k];
        }
        matvec(&sv, &mut t);
        let tt = dot(&t, &t);
        omega = if tt > 0.0 { dot(&t, &sv) / tt } else { 0.0 };
        for k in 0..m {
            xv[k] += alpha * pv[k] + omega * sv[k];
            r[k] = sv[k] - omega * t[k];
        }
        if omega == 0.0 {
            break;
        }
    }
    Err(SpectralError::NotConverged(format!(
        "BiCGSTAB on {} contact points",
        m - 1
    )))
}

impl SpectralSolution {
    /// The solution as contact-face nodes, for [`crate::contact_patch::summarize`].
    pub fn contact_nodes(&self, surface: &dyn RoughSurface) -> Vec<fe_core::contact_assembly::ContactNode> {
        let dx = if self.x.len() > 1 {
            self.x[1] - self.x[0]
        } else {
            surface.period()
        };
        self.x
            .iter()
            .zip(&self.pressure)
            .zip(&self.surface_height)
            .zip(&self.profile)
            .map(|(((&x, &p), &h), &s)| fe_core::contact_assembly::ContactNode {
                x_ref: x,
                position: [x, h],
                gap: h - s,
                pressure: p,
                force: [-p * dx * surface.slope(x), p * dx],
                x_surface: x,
                tributary: dx,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_form::*;
    use crate::contact_patch::summarize;
    use fe_core::contact_geometry::Placement;

    struct Cos(f64, f64);
    impl RoughSurface for Cos {
        fn describe(&self) -> String {
            "cos".into()
        }
        fn period(&self) -> f64 {
            self.0
        }
        fn shortest_wavelength(&self) -> f64 {
            self.0
        }
        fn height(&self, x: f64) -> f64 {
            self.1 * (std::f64::consts::TAU * x / self.0).cos()
        }
        fn slope(&self, x: f64) -> f64 {
            -self.1 * std::f64::consts::TAU / self.0 * (std::f64::consts::TAU * x / self.0).sin()
        }
        fn second_derivative(&self, x: f64) -> f64 {
            -self.1 * (std::f64::consts::TAU / self.0).powi(2) * (std::f64::consts::TAU * x / self.0).cos()
        }
        fn max_height(&self) -> f64 {
            self.1
        }
    }

    #[test]
    fn elastic_limit_reproduces_westergaard_and_converges() {
        let (lambda, a, es) = (100.0, 0.1, 10.0);
        let surf = Cos(lambda, a);
        let pstar = westergaard_full_contact_pressure(es, a, lambda);
        for ratio in [0.05, 0.3, 0.8] {
            let mut errs = Vec::new();
            for n in [512, 1024, 2048, 4096] {
                let sol = solve_spectral(
                    &surf,
                    &|_| Complex::new(es, 0.0),
                    0.0,
                    ratio * pstar,
                    &SpectralSettings {
                        points: n,
                        ..Default::default()
                    },
                    None,
                )
                .unwrap();
                let s = summarize(
                    &sol.contact_nodes(&surf),
                    lambda,
                    &surf,
                    Placement { shift: 0.0, lift: a },
                );
                let a_ex = westergaard_half_width(ratio * pstar, pstar, lambda);
                let err = (0.5 * s.contact_fraction * lambda - a_ex) / a_ex;
                errs.push(err.abs());
                assert!(sol.mu.abs() < 1e-10, "elastic µ = {}", sol.mu);
            }
            println!("p/p* = {ratio}: half-width errors {errs:?}");
            // Measured at N = 4096: 2.1e−4, 9.7e−5, 1.0e−5; asserted at 4.5e−4.
            assert!(errs[3] < 4.5e-4, "{errs:?}");
            assert!(errs[3] < errs[0], "{errs:?}");
        }
    }

    #[test]
    fn full_contact_viscoelastic_sliding_matches_closed_form() {
        // One Maxwell branch (plane strain): E*(ω) = E∞ + E1 iωτ/(1 + iωτ).
        let (lambda, a, tau) = (100.0, 0.05, 1e-3);
        let modulus = |w: f64| {
            Complex::new(4.0, 0.0) + Complex::new(36.0, 0.0) * Complex::new(0.0, w * tau) / Complex::new(1.0, w * tau)
        };
        let surf = Cos(lambda, a);
        let k = std::f64::consts::TAU / lambda;
        for speed in [1e3, 1.6e4, 1e5] {
            let e = modulus(k * speed);
            let pbar = 2.0 * 0.5 * k * a * e.norm();
            let exact = full_contact_sliding_friction(lambda, a, e.im, 0.0, pbar);
            let sol = solve_spectral(
                &surf,
                &modulus,
                speed,
                pbar,
                &SpectralSettings {
                    points: 256,
                    ..Default::default()
                },
                None,
            )
            .unwrap();
            assert!(sol.pressure.iter().all(|&p| p > 0.0), "contact must stay closed");
            println!(
                "v = {speed} µm/s: µ = {:.6e}, exact {:.6e}, relative error {:.2e}",
                sol.mu,
                exact,
                sol.mu / exact - 1.0
            );
            // Measured: 2.2e−10, 6.7e−12, 4.4e−12; asserted at 5e−10.
            assert!((sol.mu / exact - 1.0).abs() < 5e-10, "{} vs {exact}", sol.mu);
            // Reversing the speed reverses the friction force.
            let back = solve_spectral(
                &surf,
                &modulus,
                -speed,
                pbar,
                &SpectralSettings {
                    points: 256,
                    ..Default::default()
                },
                None,
            )
            .unwrap();
            assert!((back.mu + sol.mu).abs() < 1e-9 * sol.mu.abs());
        }
    }
}
