//! The regularised Coulomb law shared by the contact adapters: a tangential penalty spring
//! `ε_t` while sticking, `|t| = µ p` while slipping (Wriggers, *Computational Contact
//! Mechanics*, 2006, §5.2: the return mapping of the slip).

use fe_core::TangentialResponse;

/// Return mapping at tangential gap `slip` (µm, from the stick point) under pressure `p`
/// (MPa): trial traction `t = −ε_t g_t`; stick while `|t| ≤ µ p`, else slip with
/// `t = sign(t_trial) µ p`.
pub fn return_mapping(slip: f64, pressure: f64, mu: f64, stiffness: f64) -> TangentialResponse {
    let trial = -stiffness * slip;
    let limit = mu * pressure;
    if trial.abs() <= limit {
        TangentialResponse {
            traction: trial,
            slip_stiffness: -stiffness,
            pressure_factor: 0.0,
            sticks: true,
            elastic_slip: slip,
        }
    } else {
        let sign = trial.signum();
        let traction = sign * limit;
        TangentialResponse {
            traction,
            slip_stiffness: 0.0,
            pressure_factor: sign * mu,
            sticks: false,
            elastic_slip: -traction / stiffness,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn return_mapping_works() {
        // Stick: the spring.
        let s = return_mapping(1e-3, 1.0, 0.3, 100.0);
        assert!(s.sticks && (s.traction + 0.1).abs() < 1e-15 && s.slip_stiffness == -100.0);
        // Slip: the traction is µp against the slip, its derivative in p is ∓µ.
        let s = return_mapping(1e-2, 2.0, 0.3, 100.0);
        assert!(!s.sticks && (s.traction + 0.6).abs() < 1e-15 && s.pressure_factor == -0.3);
        // The stick point follows: the elastic part of the slip carries the limit traction.
        assert!(
            (s.elastic_slip - 6e-3).abs() < 1e-15
                && (return_mapping(s.elastic_slip, 2.0, 0.3, 100.0).traction - s.traction).abs() < 1e-15
        );
        let s = return_mapping(-1e-2, 2.0, 0.3, 100.0);
        assert!((s.traction - 0.6).abs() < 1e-15 && s.slip_stiffness == 0.0);
    }

    /// The traction is continuous at the stick/slip limit and its derivatives are those of
    /// the branch it is on (central differences).
    #[test]
    fn return_mapping_derivatives_match_finite_differences() {
        let (mu, eps, h) = (0.25, 50.0, 1e-7);
        for (slip, p) in [(1e-3, 1.0), (2e-2, 1.0), (-3e-2, 0.5)] {
            let r = return_mapping(slip, p, mu, eps);
            let ds = (return_mapping(slip + h, p, mu, eps).traction - return_mapping(slip - h, p, mu, eps).traction)
                / (2.0 * h);
            let dp = (return_mapping(slip, p + h, mu, eps).traction - return_mapping(slip, p - h, mu, eps).traction)
                / (2.0 * h);
            assert!(
                (ds - r.slip_stiffness).abs() < 1e-6 * eps,
                "{slip} {p}: {ds} vs {}",
                r.slip_stiffness
            );
            assert!(
                (dp - r.pressure_factor).abs() < 1e-6,
                "{slip} {p}: {dp} vs {}",
                r.pressure_factor
            );
        }
        let at_limit = mu * 1.0 / eps;
        let below = return_mapping(at_limit * (1.0 - 1e-12), 1.0, mu, eps).traction;
        let above = return_mapping(at_limit * (1.0 + 1e-12), 1.0, mu, eps).traction;
        assert!((below - above).abs() < 1e-10);
    }
}
