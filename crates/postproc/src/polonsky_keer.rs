//! The constrained conjugate-gradient contact solver of Polonsky & Keer (1999, Wear 231,
//! 206–219, "A numerical method for solving rough contact problems based on the multi-level
//! multi-summation and conjugate gradient techniques"), on the spectral half-plane operator.
//!
//! The contact problem is the minimum of `½ pᵀK p − pᵀs` over `p ≥ 0` with `mean p = p̄`:
//! its gradient is the gap without the rigid approach, `g = K p − s`, and the approach `c` is
//! the multiplier of the mean, `−mean_{p>0} g`. One loop does it all (no outer active set):
//! a conjugate-gradient step on the points in contact, a projection onto `p ≥ 0`, the points
//! out of contact that the surface penetrates put back in with a steepest-descent step (and
//! the conjugacy restarted), and the pressure rescaled to the load. Each iteration costs two
//! operator products (FFT pairs), so the cost grows like N log N.
//!
//! For a viscoelastic rubber `K` is not symmetric (its odd part, from the loss modulus, is
//! the sliding's asymmetry); its quadratic form is still the symmetric part's, positive
//! definite, so the step length `τ = gᵀt / tᵀK t` stays a descent step, and the conjugacy is
//! Polak–Ribière's with restarts (`β = max(0, gᵀ(g − g_old)/g_oldᵀg_old)`), which falls back to
//! steepest descent (convergent for an operator with a positive definite symmetric part)
//! wherever the non-symmetry spoils the conjugate directions.

/// What [`solve`] needs of the operator: `out = K v` for a real periodic `v`.
pub trait Compliance {
    /// Applies the compliance operator to `v` (MPa → µm).
    fn apply(&mut self, v: &[f64], out: &mut [f64]);
}

/// The converged pressure and what it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Pressure per point, MPa (≥ 0, mean p̄).
    pub pressure: Vec<f64>,
    /// `K p`, µm.
    pub displacement: Vec<f64>,
    /// The rigid approach `c` (the gap is `K p + c − s`), µm.
    pub approach: f64,
    /// Iterations (each two operator products).
    pub iterations: usize,
    /// The last complementarity error (see [`solve`]).
    pub error: f64,
    /// Whether it met the tolerance (else this is the last iterate, at the iteration cap).
    pub converged: bool,
}

/// Solves the unilateral contact of profile `s` (µm, any offset) at mean pressure
/// `mean_pressure` (MPa) with `op`, from `start` (a pressure, e.g. a neighbouring solve's) or
/// the uniform pressure. Converged when the complementarity error
/// `Σ p |g − mean_{p>0} g| / (Σ p · (max s − min s))` is below `tolerance` and no point out of
/// contact is penetrated by more than `tolerance` of the profile's height; at
/// `max_iterations` the last iterate is returned, marked not converged.
pub fn solve(
    op: &mut dyn Compliance,
    s: &[f64],
    mean_pressure: f64,
    tolerance: f64,
    max_iterations: usize,
    start: Option<&[f64]>,
) -> Contact {
    let n = s.len();
    let height = {
        let (lo, hi) = s
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        (hi - lo).max(1e-300)
    };
    let mut p: Vec<f64> = match start {
        Some(p0) if p0.len() == n && p0.iter().any(|&v| v > 0.0) => p0.iter().map(|&v| v.max(0.0)).collect(),
        _ => vec![mean_pressure; n],
    };
    rescale(&mut p, mean_pressure);
    let mut u = vec![0.0; n];
    let mut g = vec![0.0; n];
    let mut g_old = vec![0.0; n];
    let mut t = vec![0.0; n];
    let mut r = vec![0.0; n];
    let mut g_norm_old = 0.0;
    let mut restart = true;
    let mut was_in = vec![false; n];
    for it in 1.. {
        op.apply(&p, &mut u);
        for j in 0..n {
            g[j] = u[j] - s[j];
        }
        let (sum, count) = (0..n)
            .filter(|&j| p[j] > 0.0)
            .fold((0.0, 0usize), |(a, c), j| (a + g[j], c + 1));
        let mean_g = if count > 0 { sum / count as f64 } else { 0.0 };
        g.iter_mut().for_each(|v| *v -= mean_g);
        // Converged: complementarity on the contact, no penetration outside it.
        let total: f64 = p.iter().sum();
        let complementarity: f64 = p.iter().zip(&g).map(|(pj, gj)| pj * gj.abs()).sum::<f64>() / (total * height);
        let penetration = (0..n).filter(|&j| p[j] <= 0.0).map(|j| -g[j]).fold(0.0, f64::max) / height;
        let error = complementarity.max(penetration);
        if error <= tolerance || it > max_iterations {
            return Contact {
                pressure: p,
                displacement: u,
                approach: -mean_g,
                iterations: it - 1,
                error,
                converged: error <= tolerance,
            };
        }
        let g_norm: f64 = (0..n).filter(|&j| p[j] > 0.0).map(|j| g[j] * g[j]).sum();
        let beta = if restart || g_norm_old <= 0.0 {
            0.0
        } else {
            let pr: f64 = (0..n).filter(|&j| p[j] > 0.0).map(|j| g[j] * (g[j] - g_old[j])).sum();
            (pr / g_norm_old).max(0.0)
        };
        for j in 0..n {
            t[j] = if p[j] > 0.0 { g[j] + beta * t[j] } else { 0.0 };
        }
        g_norm_old = g_norm;
        g_old.copy_from_slice(&g);
        op.apply(&t, &mut r);
        let (sum, count) = (0..n)
            .filter(|&j| p[j] > 0.0)
            .fold((0.0, 0usize), |(a, c), j| (a + r[j], c + 1));
        let mean_r = if count > 0 { sum / count as f64 } else { 0.0 };
        let (gt, rt) = (0..n)
            .filter(|&j| p[j] > 0.0)
            .fold((0.0, 0.0), |(a, b), j| (a + g[j] * t[j], b + (r[j] - mean_r) * t[j]));
        let tau = if rt > 0.0 { gt / rt } else { 0.0 };
        was_in.iter_mut().zip(&p).for_each(|(w, &v)| *w = v > 0.0);
        for j in 0..n {
            if was_in[j] {
                p[j] = (p[j] - tau * t[j]).max(0.0);
            }
        }
        // Points out of contact that the surface penetrates re-enter; the conjugacy restarts.
        restart = false;
        for j in 0..n {
            if !was_in[j] && g[j] < 0.0 {
                p[j] = -tau * g[j];
                restart = true;
            }
        }
        if tau <= 0.0 {
            restart = true;
        }
        rescale(&mut p, mean_pressure);
    }
    unreachable!("the loop returns at the iteration cap")
}

/// Scales `p` to the mean `mean_pressure` (uniform when it has none).
fn rescale(p: &mut [f64], mean_pressure: f64) {
    let mean = p.iter().sum::<f64>() / p.len() as f64;
    if mean > 0.0 {
        let f = mean_pressure / mean;
        p.iter_mut().for_each(|v| *v *= f);
    } else {
        p.iter_mut().for_each(|v| *v = mean_pressure);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense operator `K = A Aᵀ + d I` (symmetric positive definite), plus `a` times an
    /// antisymmetric part when asked (a viscoelastic-like non-symmetry).
    struct Dense(Vec<Vec<f64>>);

    impl Compliance for Dense {
        fn apply(&mut self, v: &[f64], out: &mut [f64]) {
            for (o, row) in out.iter_mut().zip(&self.0) {
                *o = row.iter().zip(v).map(|(k, x)| k * x).sum();
            }
        }
    }

    fn operator(n: usize, seed: u64, skew: f64) -> Dense {
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let a: Vec<Vec<f64>> = (0..n).map(|_| (0..n).map(|_| next()).collect()).collect();
        let w: Vec<Vec<f64>> = (0..n).map(|_| (0..n).map(|_| next()).collect()).collect();
        Dense(
            (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            let s: f64 = (0..n).map(|k| a[i][k] * a[j][k]).sum();
                            s + if i == j { 0.1 } else { 0.0 } + skew * (w[i][j] - w[j][i])
                        })
                        .collect()
                })
                .collect(),
        )
    }

    /// The converged pressure meets the contact conditions: p ≥ 0 with mean p̄, the gap
    /// `K p + c − s` zero where p > 0 and non-negative elsewhere; for symmetric operators and
    /// for a mildly non-symmetric one.
    #[test]
    fn the_solution_meets_the_contact_conditions() {
        let n = 24;
        let s: Vec<f64> = (0..n)
            .map(|j| (std::f64::consts::TAU * j as f64 / n as f64).cos())
            .collect();
        for (seed, skew) in [(1, 0.0), (2, 0.0), (3, 0.0), (4, 0.3)] {
            let mut k = operator(n, seed, skew);
            let c = solve(&mut k, &s, 0.5, 1e-12, 20_000, None);
            assert!(c.converged, "seed {seed}: error {:.2e} after {}", c.error, c.iterations);
            let mean = c.pressure.iter().sum::<f64>() / n as f64;
            assert!((mean - 0.5).abs() < 1e-12, "{mean}");
            let in_contact = c.pressure.iter().filter(|&&p| p > 0.0).count();
            assert!(in_contact > 0 && in_contact < n, "partial contact: {in_contact} of {n}");
            let mut ku = vec![0.0; n];
            k.apply(&c.pressure, &mut ku);
            for j in 0..n {
                let gap = ku[j] + c.approach - s[j];
                assert!(c.pressure[j] >= 0.0);
                if c.pressure[j] > 0.0 {
                    assert!(gap.abs() < 1e-9, "seed {seed}: gap {gap:e} at a point in contact");
                } else {
                    assert!(gap > -1e-9, "seed {seed}: penetration {gap:e}");
                }
            }
        }
    }

    /// At the iteration cap the last iterate comes back, marked not converged.
    #[test]
    fn the_cap_returns_the_last_iterate() {
        let n = 24;
        let s: Vec<f64> = (0..n)
            .map(|j| (std::f64::consts::TAU * j as f64 / n as f64).cos())
            .collect();
        let c = solve(&mut operator(n, 1, 0.0), &s, 0.5, 1e-14, 2, None);
        assert!(!c.converged && c.iterations == 2 && c.error > 1e-14);
        assert!((c.pressure.iter().sum::<f64>() / n as f64 - 0.5).abs() < 1e-12);
    }
}
