//! The periodic memory kernel of one Maxwell branch along one reference row.
//!
//! In the surface frame the rubber flows along its reference rows `ξ₂ = const` at speed `v`
//! (`ξ₁` increasing downstream), and a branch stress obeys `v ∂Q/∂ξ₁ + Q/τ = v e ∂S_iso/∂ξ₁`.
//! Its periodic solution is `Q = e (S_iso − w ∗ S_iso)` with the normalised exponential kernel
//! `w(s) = e^{−s/ℓ}/ℓ`, `ℓ = vτ` (µm), acting upstream and wrapped around the period `W`:
//!
//! `(w ∗ S)(ξ) = ∫₀^∞ w(s) S(ξ − s) ds`.
//!
//! For `S` piecewise linear between a row's points `ξ_k` the convolution `A_k = (w ∗ S)(ξ_k)`
//! obeys exactly, with `x = (ξ_{k+1} − ξ_k)/ℓ`,
//!
//! `A_{k+1} = e^{−x} A_k + β(x) S_{k+1} + γ(x) S_k`,
//! `γ(x) = (1 − (1 + x) e^{−x})/x`, `β(x) = 1 − e^{−x} − γ(x)`,
//!
//! the transient's update with `Δt = Δξ/v` (see `material::viscoelastic`). Closing it around
//! the period fixes `A_0`: one pass from `A_0 = 0` gives the particular sum `P`, and
//! `A_0 = P/P₁` with `P₁` the same pass on `S ≡ 1`, so that the weights sum to one exactly and a
//! uniform `S` leaves `Q = 0` to round-off. Nothing cancels for any `W/ℓ`: at `W/ℓ = 1e−17`
//! (`A` the row's trapezoidal mean, `Q → e (S − S̄)`) `P` and `P₁` are both ~1e−17 and accurate
//! to the last bits, at `W/ℓ = 1e3` (`A → S`, `Q → 0`) `e^{−x}` underflows harmlessly.

/// `γ(x) = (1 − (1 + x) e^{−x})/x`: the weight of the interval's upstream end; `x/2` for small
/// `x` (series below 1e−3), `1/x` for large.
pub fn upstream_weight(x: f64) -> f64 {
    if x < 1e-3 {
        x * (0.5 - x * (1.0 / 3.0 - x * (1.0 / 8.0 - x * (1.0 / 30.0 - x / 144.0))))
    } else {
        (-(-x).exp_m1() - x * (-x).exp()) / x
    }
}

/// The recursion coefficients of one interval: decay `e^{−x}`, downstream weight `β`,
/// upstream weight `γ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// `e^{−x}`.
    pub decay: f64,
    /// `β(x)`, the weight of the downstream point.
    pub downstream: f64,
    /// `γ(x)`, the weight of the upstream point.
    pub upstream: f64,
}

impl Interval {
    /// The coefficients of an interval of length `dx` (µm) for memory length `ell` (µm).
    pub fn new(dx: f64, ell: f64) -> Self {
        let x = dx / ell;
        let up = upstream_weight(x);
        Self {
            decay: (-x).exp(),
            downstream: -(-x).exp_m1() - up,
            upstream: up,
        }
    }
}

/// One branch's kernel on one row: the coefficients of each interval (interval `k` runs from
/// point `k` to point `k + 1`, the last one across the periodic seam) and the closure
/// normaliser.
#[derive(Debug, Clone, PartialEq)]
pub struct RowKernel {
    /// Distinct interval coefficients.
    kinds: Vec<Interval>,
    /// Per interval, its entry in `kinds`.
    interval_kind: Vec<u16>,
    /// `1/P₁`: the closure factor.
    closure: f64,
    /// Per point, the weight of its own value in `A` (for the local tangent).
    self_weight: Vec<f64>,
}

impl RowKernel {
    /// The kernel of memory length `ell` (µm) on the row whose distinct interval lengths are
    /// `spacings` (µm), interval `k` having length `spacings[interval_kind[k]]`.
    pub fn new(spacings: &[f64], interval_kind: &[u16], ell: f64) -> Self {
        let kinds: Vec<Interval> = spacings.iter().map(|&dx| Interval::new(dx, ell)).collect();
        let n = interval_kind.len();
        let mut k = Self {
            kinds,
            interval_kind: interval_kind.to_vec(),
            closure: 1.0,
            self_weight: vec![0.0; n],
        };
        let p1 = k.particular(|_| 1.0);
        k.closure = 1.0 / p1;
        // Own weight of point j: its direct share in the interval ending at it, plus its share
        // in the interval starting at it carried once around the period (the loop decay).
        let loop_decay: f64 = (0..n).map(|i| k.kind(i).decay.ln()).sum::<f64>().exp();
        for j in 0..n {
            let into = k.kind((j + n - 1) % n);
            let out = k.kind(j);
            let around = if out.decay > 0.0 { loop_decay / out.decay } else { 0.0 };
            k.self_weight[j] = k.closure * (into.downstream + out.upstream * around);
        }
        k
    }

    #[inline]
    fn kind(&self, interval: usize) -> &Interval {
        &self.kinds[self.interval_kind[interval] as usize]
    }

    /// `A_N` from `A_0 = 0` over the whole period for the point values `s(k)`.
    #[inline]
    fn particular(&self, s: impl Fn(usize) -> f64) -> f64 {
        let n = self.interval_kind.len();
        let mut a = 0.0;
        for k in 0..n {
            let c = self.kind(k);
            a = c.decay * a + c.downstream * s((k + 1) % n) + c.upstream * s(k);
        }
        a
    }

    /// Points on the row.
    pub fn len(&self) -> usize {
        self.interval_kind.len()
    }

    /// Whether the row is empty.
    pub fn is_empty(&self) -> bool {
        self.interval_kind.is_empty()
    }

    /// Adds `scale · (w ∗ s)` at every point to `out`.
    pub fn convolve_add(&self, s: &[f64], scale: f64, out: &mut [f64]) {
        let n = self.len();
        let mut a = self.closure * self.particular(|k| s[k]);
        out[0] += scale * a;
        for k in 0..n - 1 {
            let c = self.kind(k);
            a = c.decay * a + c.downstream * s[k + 1] + c.upstream * s[k];
            out[k + 1] += scale * a;
        }
    }

    /// The weight of each point's own value in its convolution.
    pub fn self_weight(&self) -> &[f64] {
        &self.self_weight
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A uniform row of `n` points over the period `w`.
    fn uniform(n: usize, w: f64, ell: f64) -> RowKernel {
        RowKernel::new(&[w / n as f64], &vec![0; n], ell)
    }

    /// `w ∗ cos(kξ) = Re[e^{ikξ}/(1 + ikℓ)]` (the periodic solution of the branch ODE).
    fn closed_form(xi: f64, k: f64, ell: f64) -> f64 {
        let d = 1.0 + (k * ell).powi(2);
        (xi * k).cos() / d + (k * ell) * (xi * k).sin() / d
    }

    /// Largest error of `S − w ∗ S` (the branch stress over e) for `S = cos(2πξ/W)` on `n`
    /// points, against the closed form.
    fn branch_error(n: usize, ell: f64) -> f64 {
        let w = 100.0;
        let k = 2.0 * PI / w;
        let kern = uniform(n, w, ell);
        let xs: Vec<f64> = (0..n).map(|i| i as f64 * w / n as f64).collect();
        let s: Vec<f64> = xs.iter().map(|x| (k * x).cos()).collect();
        let mut a = vec![0.0; n];
        kern.convolve_add(&s, 1.0, &mut a);
        xs.iter()
            .zip(&s)
            .zip(&a)
            .map(|((&x, &si), &ai)| ((si - ai) - ((k * x).cos() - closed_form(x, k, ell))).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn row_recursion_matches_the_periodic_closed_form_and_converges_like_h_squared() {
        // W/ℓ from 1e−17 (the slowest branch of a 40-term fit: S − S̄) to 1e3 (relaxed: 0).
        for w_over_ell in [1e-17, 1e-3, 0.3, 1.0, 6.0, 40.0, 1e3] {
            let ell = 100.0 / w_over_ell;
            let (coarse, fine) = (branch_error(200, ell), branch_error(400, ell));
            assert!(fine < 3e-4, "W/ℓ = {w_over_ell}: error {fine:.3e}");
            // O(h²) where the piecewise-linear error is visible; round-off level otherwise.
            // O(h²) once the points resolve ℓ (Δ = 0.25 µm); round-off level where the
            // piecewise-linear error vanishes.
            let resolved = ell > 10.0 * 0.25;
            assert!(
                fine < 1e-12 || !resolved || coarse / fine > 3.5,
                "W/ℓ = {w_over_ell}: {coarse:.3e} → {fine:.3e}"
            );
        }
    }

    #[test]
    fn weights_sum_to_one_for_every_memory_length() {
        // Uneven spacing (Gauss points alternate 0.42/0.58 of an element).
        let spacings = [0.42, 0.58];
        let kinds: Vec<u16> = (0..300).map(|i| (i % 2) as u16).collect();
        for w_over_ell in [1e-17, 1e-6, 1.0, 1e2, 1e6] {
            let ell = 150.0 / w_over_ell;
            let kern = RowKernel::new(&spacings, &kinds, ell);
            let mut a = vec![0.0; 300];
            kern.convolve_add(&[2.5; 300], 1.0, &mut a);
            for v in a {
                assert!((v - 2.5).abs() < 1e-13, "W/ℓ = {w_over_ell}: {v}");
            }
            let total_self: f64 = kern.self_weight().iter().sum();
            assert!(total_self.is_finite() && (0.0..=300.0 + 1e-9).contains(&total_self));
        }
    }

    #[test]
    fn limits_are_the_row_mean_and_the_point_itself() {
        let n = 64;
        let s: Vec<f64> = (0..n).map(|i| ((i * 7) % 13) as f64).collect();
        let mean = s.iter().sum::<f64>() / n as f64;
        let mut slow = vec![0.0; n];
        uniform(n, 10.0, 1e18).convolve_add(&s, 1.0, &mut slow);
        slow.iter()
            .for_each(|&v| assert!((v - mean).abs() < 1e-12 * mean, "{v} vs {mean}"));
        let mut fast = vec![0.0; n];
        uniform(n, 10.0, 1e-9).convolve_add(&s, 1.0, &mut fast);
        fast.iter()
            .zip(&s)
            .for_each(|(&v, &si)| assert!((v - si).abs() < 1e-6 * mean));
        // Own weights: 1/n for an infinitely slow branch, 1 for an instantaneous one.
        assert!((uniform(n, 10.0, 1e18).self_weight()[3] - 1.0 / n as f64).abs() < 1e-12);
        assert!((uniform(n, 10.0, 1e-9).self_weight()[3] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn upstream_weight_is_smooth_across_its_series_switch() {
        let x: f64 = 1e-3;
        let series = x * (0.5 - x * (1.0 / 3.0 - x * (1.0 / 8.0 - x * (1.0 / 30.0 - x / 144.0))));
        let direct = (-(-x).exp_m1() - x * (-x).exp()) / x;
        assert!((series - direct).abs() < 1e-12 * direct, "{series} {direct}");
        assert!((upstream_weight(1e-20) - 0.5e-20).abs() < 1e-34);
        assert!((upstream_weight(1e4) - 1e-4).abs() < 1e-15);
    }
}
