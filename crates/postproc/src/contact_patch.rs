//! Contact patches of the contact face: edges, contact fraction, penetration depth, pressures.
//!
//! A node is in contact when its pressure is positive. The contact pressure has a square-root
//! edge (Westergaard: `p² ∝ a − |x|` near the edge). The two outermost contact nodes of a
//! penalty or augmented-Lagrange solution are the least accurate ones (the last one often
//! touches with a vanishing pressure, one spacing beyond the true edge), so each edge is found
//! where a quadratic least-squares fit of `p²` through the 3rd to 6th outermost nodes reaches
//! zero (patches of at least 8 nodes; smaller ones: midway between the last contact node and
//! the first free one). This places the edge to a small fraction of the node spacing; counting
//! nodes would only give it to one spacing.
//!
//! Penetration depth (DESIGN.md §4): height of the highest point of the rigid surface minus
//! the height of the surface at the lowest contact edge.

use fe_core::contact_assembly::ContactNode;
use fe_core::contact_geometry::Placement;
use fe_core::RoughSurface;

/// One contact patch, µm (right > left; `right` may exceed the cell when the patch wraps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPatch {
    /// Left edge, µm.
    pub left: f64,
    /// Right edge, µm.
    pub right: f64,
    /// Contact nodes in the patch.
    pub nodes: usize,
}

/// What the contact face tells at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSummary {
    /// Patches.
    pub patches: Vec<ContactPatch>,
    /// Contact length / period.
    pub contact_fraction: f64,
    /// Penetration depth, µm.
    pub penetration_um: f64,
    /// Mean contact pressure over the period (total normal force / period), MPa.
    pub mean_pressure_mpa: f64,
    /// Largest nodal pressure, MPa.
    pub max_pressure_mpa: f64,
}

/// Edge from the inner nodes `inner` (positions and pressures, from the 3rd outermost contact
/// node inward); `x_free` is the first free node beyond the patch, `x_outer` the outermost
/// contact node.
fn edge(inner: &[(f64, f64)], x_outer: f64, x_free: f64) -> f64 {
    let midway = 0.5 * (x_outer + x_free);
    let Some(&(x0, _)) = inner.first() else { return midway };
    let dir = (x_free - x0).signum();
    // Least squares p² ≈ c0 + c1 t + c2 t², t = distance from x0 towards the edge.
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for &(x, p) in inner {
        let t = (x - x0) * dir;
        let phi = nalgebra::Vector3::new(1.0, t, t * t);
        m += phi * phi.transpose();
        r += phi * (p * p);
    }
    let Some(c) = m.try_inverse().map(|mi| mi * r) else {
        return midway;
    };
    let reach = (x_free - x0).abs();
    // Smallest positive root within reach of the quadratic (or of the line if c2 ≈ 0).
    let roots: Vec<f64> = if c[2].abs() < 1e-14 * (c[1].abs() + c[0].abs()) {
        vec![-c[0] / c[1]]
    } else {
        let disc = c[1] * c[1] - 4.0 * c[2] * c[0];
        if disc < 0.0 {
            vec![]
        } else {
            let q = -0.5 * (c[1] + c[1].signum() * disc.sqrt());
            vec![q / c[2], c[0] / q]
        }
    };
    match roots
        .into_iter()
        .filter(|t| t.is_finite() && *t >= 0.0 && *t <= reach)
        .reduce(f64::min)
    {
        Some(t) => x0 + dir * t,
        None => midway,
    }
}

/// Analyses the face nodes (in increasing reference x, periodic with `period`).
pub fn summarize(
    nodes: &[ContactNode],
    period: f64,
    surface: &dyn RoughSurface,
    placement: Placement,
) -> ContactSummary {
    let n = nodes.len();
    let total_force: f64 = nodes.iter().map(|c| c.force[1]).sum();
    let max_pressure = nodes.iter().map(|c| c.pressure).fold(0.0, f64::max);
    let on: Vec<bool> = nodes.iter().map(|c| c.pressure > 0.0).collect();
    let mut patches = Vec::new();
    if n > 0 && on.iter().all(|&b| b) {
        let x0 = nodes[0].position[0];
        patches.push(ContactPatch {
            left: x0,
            right: x0 + period,
            nodes: n,
        });
    } else if n > 0 {
        // Unwrapped current x of node index k (k may run past n).
        let x = |k: usize| nodes[k % n].position[0] + period * (k / n) as f64;
        let p = |k: usize| nodes[k % n].pressure;
        for s in 0..n {
            if !on[s] || on[(s + n - 1) % n] {
                continue;
            }
            let mut e = s;
            while on[(e + 1) % n] {
                e += 1;
            }
            // Indices in the unwrapped sequence: free node before s is s−1 (use s + n − 1 − n).
            let (s_u, e_u) = (s + n, e + n);
            let count = e - s + 1;
            let window = |from: usize, step: isize| -> Vec<(f64, f64)> {
                if count < 8 {
                    return Vec::new();
                }
                (2..6)
                    .map(|k| (from as isize + step * k) as usize)
                    .map(|k| (x(k), p(k)))
                    .collect()
            };
            let left = edge(&window(s_u, 1), x(s_u), x(s_u - 1));
            let right = edge(&window(e_u, -1), x(e_u), x(e_u + 1));
            patches.push(ContactPatch {
                left: left - period,
                right: right - period,
                nodes: e - s + 1,
            });
        }
    }
    let length: f64 = patches.iter().map(|p| p.right - p.left).sum();
    let lowest = patches
        .iter()
        .flat_map(|p| [p.left, p.right])
        .map(|x| surface.height(x - placement.shift))
        .fold(f64::INFINITY, f64::min);
    let penetration = if patches.is_empty() {
        0.0
    } else if patches.len() == 1 && patches[0].nodes == n {
        surface.peak_to_valley()
    } else {
        surface.max_height() - lowest
    };
    ContactSummary {
        patches,
        contact_fraction: (length / period).min(1.0),
        penetration_um: penetration,
        mean_pressure_mpa: total_force / period,
        max_pressure_mpa: max_pressure,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Cos;
    impl RoughSurface for Cos {
        fn describe(&self) -> String {
            "cos".into()
        }
        fn period(&self) -> f64 {
            100.0
        }
        fn shortest_wavelength(&self) -> f64 {
            100.0
        }
        fn height(&self, x: f64) -> f64 {
            (std::f64::consts::TAU * x / 100.0).cos()
        }
        fn slope(&self, _x: f64) -> f64 {
            0.0
        }
        fn second_derivative(&self, _x: f64) -> f64 {
            0.0
        }
        fn max_height(&self) -> f64 {
            1.0
        }
    }

    fn nodes_with(pressure: impl Fn(f64) -> f64) -> Vec<ContactNode> {
        (0..400)
            .map(|i| {
                let x = -50.0 + 0.25 * i as f64;
                let p = pressure(x);
                ContactNode {
                    x_ref: x,
                    position: [x, 0.0],
                    gap: 0.0,
                    pressure: p,
                    force: [0.0, p * 0.25],
                    x_surface: x,
                    tributary: 0.25,
                }
            })
            .collect()
    }

    #[test]
    fn square_root_edges_are_located_between_nodes() {
        let a = 10.1; // not on a node
        let nodes = nodes_with(|x| if x.abs() < a { (a * a - x * x).sqrt() } else { 0.0 });
        let s = summarize(&nodes, 100.0, &Cos, Placement::default());
        assert_eq!(s.patches.len(), 1);
        let p = s.patches[0];
        assert!((p.left + a).abs() < 0.01 && (p.right - a).abs() < 0.01, "{p:?}");
        assert!((s.contact_fraction - 2.0 * a / 100.0).abs() < 2e-4);
        let h = 1.0 - (std::f64::consts::TAU * a / 100.0).cos();
        assert!((s.penetration_um - h).abs() < 1e-3);
    }

    #[test]
    fn wrapping_patch_and_extremes_work() {
        // A patch centred on the periodic seam x = ±50.
        let nodes = nodes_with(|x| if x.abs() > 45.05 { 1.0 + (x.abs() - 45.05) } else { 0.0 });
        let s = summarize(&nodes, 100.0, &Cos, Placement::default());
        assert_eq!(s.patches.len(), 1);
        assert!((s.contact_fraction - 0.099).abs() < 0.003, "{}", s.contact_fraction);
        let none = summarize(&nodes_with(|_| 0.0), 100.0, &Cos, Placement::default());
        assert_eq!((none.contact_fraction, none.penetration_um), (0.0, 0.0));
        let full = summarize(&nodes_with(|_| 1.0), 100.0, &Cos, Placement::default());
        assert_eq!(full.contact_fraction, 1.0);
        assert!((full.mean_pressure_mpa - 1.0).abs() < 1e-12);
    }
}
