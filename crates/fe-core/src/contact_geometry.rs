//! Node-to-rigid-surface geometry: closest-point projection onto `y = s(x − shift) − lift`,
//! signed gap along the true surface normal and its derivatives.
//!
//! For the signed distance `g(x)` to a smooth curve, `∇g = n` and
//! `∇∇g = −κ/(1 − κ g) t ⊗ t`, with the unit normal `n = (−s', 1)/√(1 + s'²)` (pointing into
//! the rubber), tangent `t = (1, s')/√(1 + s'²)` and curvature `κ = s''/(1 + s'²)^{3/2}`.

use crate::rough_surface::RoughSurface;

/// How the rigid surface sits under the cell: `y = s(x − shift) − lift`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Placement {
    /// Horizontal translation of the surface, µm (sliding: the surface moves at −v).
    pub shift: f64,
    /// Vertical offset, µm (the asperity top is placed at y = 0 with `lift = max s`).
    pub lift: f64,
}

/// The projection of a point onto the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Signed gap along the normal (negative: penetration), µm.
    pub gap: f64,
    /// Unit normal at the closest point (into the rubber).
    pub normal: [f64; 2],
    /// Unit tangent.
    pub tangent: [f64; 2],
    /// `−κ/(1 − κ g)` so that `∇∇g = curvature_factor · t ⊗ t`, 1/µm.
    pub curvature_factor: f64,
    /// x of the closest point on the surface (cell frame), µm.
    pub x_surface: f64,
    /// Surface slope `s'` at the closest point.
    pub slope: f64,
    /// Surface second derivative `s''` at the closest point, 1/µm.
    pub second_derivative: f64,
    /// `1/(1 − κ g)`: the closest point moves by `dξ = t·dx/(√(1 + s'²)(1 − κ g))` (1 where
    /// `1 − κ g` vanishes, as for the curvature factor).
    pub closest_point_rate: f64,
}

/// Closest-point projection of `(x, y)` (Newton on the stationarity of the squared distance).
pub fn project(surface: &dyn RoughSurface, placement: Placement, x: f64, y: f64) -> Projection {
    let s = |xi: f64| surface.height(xi - placement.shift) - placement.lift;
    let mut xi = x;
    for _ in 0..30 {
        let (h, d1, d2) = (
            s(xi),
            surface.slope(xi - placement.shift),
            surface.second_derivative(xi - placement.shift),
        );
        let f = (xi - x) + (h - y) * d1;
        let df = 1.0 + d1 * d1 + (h - y) * d2;
        let step = if df > 0.1 { f / df } else { f / (1.0 + d1 * d1) };
        // Stay within an eighth of the shortest wavelength per step: on steep profiles a full
        // step can jump to another flank.
        let limit = 0.125 * surface.shortest_wavelength();
        let step = step.clamp(-limit, limit);
        xi -= step;
        if step.abs() < 1e-13 * (1.0 + x.abs()) {
            break;
        }
    }
    // The sign of the gap must be the side of the graph the point is on; a projection that
    // landed on a far flank (a local, not the global, closest point) falls back to the point
    // straight below or above.
    let below = y - s(x);
    let trial_gap = {
        let d1 = surface.slope(xi - placement.shift);
        let n = (1.0 + d1 * d1).sqrt();
        ((x - xi) * -d1 + (y - s(xi))) / n
    };
    if trial_gap * below < 0.0 && below.abs() > 1e-12 {
        xi = x;
    }
    let (h, d1, d2) = (
        s(xi),
        surface.slope(xi - placement.shift),
        surface.second_derivative(xi - placement.shift),
    );
    let norm = (1.0 + d1 * d1).sqrt();
    let normal = [-d1 / norm, 1.0 / norm];
    let tangent = [1.0 / norm, d1 / norm];
    let gap = (x - xi) * normal[0] + (y - h) * normal[1];
    let kappa = d2 / norm.powi(3);
    let denom = 1.0 - kappa * gap;
    let (curvature_factor, closest_point_rate) = if denom.abs() > 1e-12 {
        (-kappa / denom, 1.0 / denom)
    } else {
        (0.0, 1.0)
    };
    Projection {
        gap,
        normal,
        tangent,
        curvature_factor,
        x_surface: xi,
        slope: d1,
        second_derivative: d2,
        closest_point_rate,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y = cos(2πx/λ)`: unit amplitude, wavelength λ (µm).
    struct Cosine(f64);
    impl RoughSurface for Cosine {
        fn describe(&self) -> String {
            format!("cosine λ = {}", self.0)
        }
        fn period(&self) -> f64 {
            self.0
        }
        fn shortest_wavelength(&self) -> f64 {
            self.0
        }
        fn height(&self, x: f64) -> f64 {
            (std::f64::consts::TAU * x / self.0).cos()
        }
        fn slope(&self, x: f64) -> f64 {
            -std::f64::consts::TAU / self.0 * (std::f64::consts::TAU * x / self.0).sin()
        }
        fn second_derivative(&self, x: f64) -> f64 {
            -(std::f64::consts::TAU / self.0).powi(2) * (std::f64::consts::TAU * x / self.0).cos()
        }
        fn max_height(&self) -> f64 {
            1.0
        }
    }

    const WAVE: Cosine = Cosine(10.0);

    #[test]
    fn gap_gradient_and_hessian_match_finite_differences() {
        let pl = Placement { shift: 0.7, lift: 1.0 };
        for &(x, y) in &[(0.3, -0.2), (2.0, -0.9), (4.1, -1.7), (5.5, -2.1), (-1.2, 0.1)] {
            let p = project(&WAVE, pl, x, y);
            let eps = 1e-5;
            let g = |dx: f64, dy: f64| project(&WAVE, pl, x + dx, y + dy).gap;
            let gx = (g(eps, 0.0) - g(-eps, 0.0)) / (2.0 * eps);
            let gy = (g(0.0, eps) - g(0.0, -eps)) / (2.0 * eps);
            assert!(
                (gx - p.normal[0]).abs() < 1e-7 && (gy - p.normal[1]).abs() < 1e-7,
                "grad at {x},{y}"
            );
            let e2 = 1e-4;
            let hxx = (g(e2, 0.0) - 2.0 * g(0.0, 0.0) + g(-e2, 0.0)) / (e2 * e2);
            let hyy = (g(0.0, e2) - 2.0 * g(0.0, 0.0) + g(0.0, -e2)) / (e2 * e2);
            let hxy = (g(e2, e2) - g(e2, -e2) - g(-e2, e2) + g(-e2, -e2)) / (4.0 * e2 * e2);
            let c = p.curvature_factor;
            let t = p.tangent;
            assert!((hxx - c * t[0] * t[0]).abs() < 1e-4, "hxx {hxx} vs {}", c * t[0] * t[0]);
            assert!((hyy - c * t[1] * t[1]).abs() < 1e-4, "hyy");
            assert!((hxy - c * t[0] * t[1]).abs() < 1e-4, "hxy");
        }
    }

    #[test]
    fn gap_sign_follows_the_side_of_a_steep_profile() {
        // Surface B's wavelength: slope kA = 0.57.
        let steep = Cosine(11.11);
        let pl = Placement { shift: 0.3, lift: 1.0 };
        for i in 0..200 {
            for dy in [-0.8, -0.2, -0.01, 0.01, 0.2, 1.5, 4.0] {
                let x = -5.555 + 11.11 * i as f64 / 200.0;
                let y = steep.height(x - 0.3) - 1.0 + dy;
                let p = project(&steep, pl, x, y);
                assert!(p.gap * dy > 0.0, "x {x}, dy {dy}: gap {}", p.gap);
                assert!(
                    p.gap.abs() <= dy.abs() + 1e-9,
                    "the normal gap cannot exceed the vertical one"
                );
            }
        }
    }

    #[test]
    fn point_on_surface_has_zero_gap() {
        let pl = Placement { shift: 0.0, lift: 1.0 };
        let x = 1.3;
        let y = WAVE.height(x) - 1.0;
        assert!(project(&WAVE, pl, x, y).gap.abs() < 1e-12);
        assert!(project(&WAVE, pl, x, y + 0.1).gap > 0.0);
    }
}
