//! Maxwell branches that relax completely within a time step.
//!
//! With `ξ = Δt/τ ≥ 746` the decay `e^{−ξ}` is exactly 0 in double precision, and the branch
//! update of [`crate::viscoelastic`] becomes `Q⁺ = e (τ/Δt) ΔS_iso`: the branch stress
//! follows from the step's increment of the base stress alone, with no memory of the history.
//! Such branches ("instant" at that Δt) are not stored: their stress at the last update is
//! `e τ/Δt_prev ΔS_iso,prev`, which a point's history keeps once for all of them (the last
//! update's `ΔS_iso` and time step). Summed over the branches instant both now and at the last
//! update, with `γ_i = τ_i/Δt`, `γ'_i = τ_i/Δt_prev`, the step quantities of the module doc of
//! [`crate::viscoelastic`] are sums of three moments of the spectrum (prefix sums over the
//! branches in order of `τ`):
//!
//! * stress `Σ Q_i⁺ = (Σ e_i τ_i)/Δt · ΔS_iso`;
//! * stored energy `κ |dev ΔS_iso|² (Σ e_i² τ_i²/(4 G_i))/Δt²` (and at the last update with
//!   `Δt_prev`, `ΔS_iso,prev`);
//! * step work `(Σ e_i τ_i²)/(Δt Δt_prev) · ΔS_iso,prev : ΔE + 2 (Σ e_i τ_i/Δt − Σ e_i τ_i²/Δt²)
//!   ∫ (S_iso − S_iso,old) : dE`, the ramp weight `(ξ − 1)/ξ²` of each branch summed.
//!
//! These are the per-branch formulas with `e^{−ξ} = 0`, summed in another order: the results
//! agree to round-off. On the default scene at 25 °C, 23 of the 40 branches are instant at the
//! sliding time step (2e−4 s): the energy booking and a refold then read 17 branch stresses a
//! point instead of 40.

/// The least `ξ = Δt/τ` at which a branch counts as instant (`e^{−745.2}` underflows to 0).
pub const INSTANT_XI: f64 = 746.0;

/// The branches of a spectrum in order of increasing `τ` (s, at the law's temperature), with
/// the prefix sums of the three moments that the instant ones contribute through.
#[derive(Debug, Clone, PartialEq)]
pub struct SortedBranches {
    /// Energy fractions `e_i`.
    fractions: Vec<f64>,
    /// Relaxation times `τ_i`, s, increasing.
    times: Vec<f64>,
    /// `1/(4 G_i)`, 1/MPa (0 for a branch without stiffness).
    quarter_compliances: Vec<f64>,
    /// `Σ_{j<k} e_j τ_j` (s), `k = 0..=n`.
    e_tau: Vec<f64>,
    /// `Σ_{j<k} e_j τ_j²` (s²).
    e_tau2: Vec<f64>,
    /// `Σ_{j<k} e_j² τ_j²/(4 G_j)` (s²/MPa).
    energy_moment: Vec<f64>,
}

impl SortedBranches {
    /// Sorts `(e_i, τ_i, 1/(4 G_i))` by `τ` (stable: equal times keep their order).
    pub fn new(fractions: &[f64], times: &[f64], quarter_compliances: &[f64]) -> Self {
        let mut order: Vec<usize> = (0..times.len()).collect();
        order.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
        let pick = |v: &[f64]| order.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let (fractions, times, quarter_compliances) = (pick(fractions), pick(times), pick(quarter_compliances));
        let prefix = |term: &dyn Fn(usize) -> f64| {
            let mut sums = vec![0.0; times.len() + 1];
            for k in 0..times.len() {
                sums[k + 1] = sums[k] + term(k);
            }
            sums
        };
        let e_tau = prefix(&|k| fractions[k] * times[k]);
        let e_tau2 = prefix(&|k| fractions[k] * times[k] * times[k]);
        let energy_moment = prefix(&|k| (fractions[k] * times[k]).powi(2) * quarter_compliances[k]);
        Self {
            fractions,
            times,
            quarter_compliances,
            e_tau,
            e_tau2,
            energy_moment,
        }
    }

    /// The energy fraction `e` of the `k`-th branch by `τ`.
    pub fn fraction(&self, k: usize) -> f64 {
        self.fractions[k]
    }

    /// The relaxation time `τ` (s) of the `k`-th branch by `τ`.
    pub fn time(&self, k: usize) -> f64 {
        self.times[k]
    }

    /// The relaxation times (s), increasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// `1/(4 G)` (1/MPa) of the `k`-th branch by `τ`.
    pub fn quarter_compliance(&self, k: usize) -> f64 {
        self.quarter_compliances[k]
    }

    /// Number of branches.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// No branches.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// How many branches (the first, by `τ`) are instant at the time step `dt` (s): those with
    /// `Δt ≥ 746 τ`; none at `Δt = 0` or for a negative or non-finite marker.
    pub fn instant_count(&self, dt: f64) -> usize {
        if dt.is_finite() && dt > 0.0 {
            self.times.partition_point(|&tau| INSTANT_XI * tau <= dt)
        } else {
            0
        }
    }

    /// `Σ e_i γ_i = Σ e_i τ_i/Δt` over the first `m` branches (0 for `m = 0`).
    pub fn memory_factor(&self, m: usize, dt: f64) -> f64 {
        if m == 0 {
            0.0
        } else {
            self.e_tau[m] / dt
        }
    }

    /// The first `m` branches' stored energy `κ |dev ΔS|² Σ e_i² τ_i²/(4 G_i)/Δt²` (MPa), with
    /// `dev_norm2 = |dev ΔS|²`.
    pub fn stored_energy(&self, m: usize, dt: f64, kappa: f64, dev_norm2: f64) -> f64 {
        if m == 0 {
            0.0
        } else {
            kappa * dev_norm2 * self.energy_moment[m] / (dt * dt)
        }
    }

    /// The first `m` branches' step work (MPa): `Σ e_i τ_i²/(Δt Δt_prev) · ΔS_prev : ΔE` with
    /// `old_work = ΔS_prev : ΔE`, plus `2 Σ e_i (τ_i/Δt − τ_i²/Δt²) · base_work`.
    pub fn step_work(&self, m: usize, dt: f64, dt_prev: f64, old_work: f64, base_work: f64) -> f64 {
        if m == 0 {
            0.0
        } else {
            let (s1, s2) = (self.e_tau[m], self.e_tau2[m]);
            s2 / (dt * dt_prev) * old_work + 2.0 * (s1 / dt - s2 / (dt * dt)) * base_work
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The counts follow `Δt ≥ 746 τ`, and at that ratio the decay is exactly 0 (just below
    /// the underflow it is not).
    #[test]
    fn instant_branches_are_those_whose_decay_is_exactly_zero() {
        let times = [1e-9, 1e-6, 1e-3, 1.0];
        let b = SortedBranches::new(&[0.1; 4], &times, &[1.0; 4]);
        assert_eq!(b.instant_count(0.0), 0);
        assert_eq!(b.instant_count(-1.0), 0);
        assert_eq!(b.instant_count(745e-9), 0);
        assert_eq!(b.instant_count(746e-9), 1);
        assert_eq!(b.instant_count(1e-3), 2);
        assert_eq!(b.instant_count(1e6), 4);
        assert_eq!((-(746e-9 / 1e-9_f64)).exp(), 0.0);
        assert!((-744.0_f64).exp() > 0.0);
    }

    /// The moments are the per-branch formulas summed (three branches, by hand), in `τ`'s
    /// order whatever the input order.
    #[test]
    fn the_moments_are_the_branch_sums() {
        let (e, tau, qc) = ([0.2, 0.3, 0.1], [3e-6, 1e-6, 2e-6], [0.5, 2.0, 4.0]);
        let b = SortedBranches::new(&e, &tau, &qc);
        assert_eq!(b.times(), &[1e-6, 2e-6, 3e-6]);
        // Every branch's values move with it: the input's order 1, 2, 0.
        assert_eq!([0, 1, 2].map(|k| b.fraction(k)), [0.3, 0.1, 0.2]);
        assert_eq!([0, 1, 2].map(|k| b.quarter_compliance(k)), [2.0, 4.0, 0.5]);
        let (dt, dt_prev, kappa, dev2, old_work, base_work) = (0.01, 0.02, 0.9, 3.0, 0.7, -0.4);
        let m = 2;
        let picked = [1usize, 2];
        let factor: f64 = picked.iter().map(|&i| e[i] * tau[i] / dt).sum();
        let stored: f64 = picked
            .iter()
            .map(|&i| kappa * dev2 * (e[i] * tau[i] / dt).powi(2) * qc[i])
            .sum();
        let work: f64 = picked
            .iter()
            .map(|&i| {
                let (g, g_prev, xi) = (tau[i] / dt, tau[i] / dt_prev, dt / tau[i]);
                g * e[i] * g_prev * old_work + 2.0 * e[i] * (xi - 1.0) / (xi * xi) * base_work
            })
            .sum();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs();
        assert!(close(b.memory_factor(m, dt), factor));
        assert!(close(b.stored_energy(m, dt, kappa, dev2), stored));
        assert!(close(b.step_work(m, dt, dt_prev, old_work, base_work), work));
        assert_eq!(b.memory_factor(0, 0.0), 0.0);
        assert_eq!(b.step_work(0, 0.0, 0.0, 1.0, 1.0), 0.0);
    }
}
