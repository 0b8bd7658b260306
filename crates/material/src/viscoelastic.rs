//! Finite-strain generalized Maxwell rubber (Simo 1987, CMAME 60; Holzapfel 1996, IJNME 39) in
//! the energy-fraction form of MSC.Marc, on a Mooney-Rivlin (or neo-Hooke) instantaneous base.
//!
//! Branch stresses `Q_i` (second Piola–Kirchhoff, four components 11, 22, 12, 33) follow
//! `Q̇_i + Q_i/τ_i = e_i Ṡ_iso`; with `ξ = Δt/τ_i` the update
//!
//! `Q_i⁺ = e^{−ξ} Q_i + e_i (1 − e^{−ξ})/ξ (S_iso⁺ − S_iso)`
//!
//! is exact for a linear-in-time `S_iso` and stable for any Δt. Total isochoric stress
//! `S = e∞ S_iso + Σ Q_i`, `P = F S`; the algorithmic tangent is
//! `A = g A_iso + δ_ik (S − g S_iso)_JL` with `g = e∞ + Σ e_i (1 − e^{−ξ})/ξ`.
//!
//! Energy bookkeeping. Stored: `e∞ W_iso + Σ κ |dev Q_i|²/(4 G_i)`, `G_i = e_i G0`, with
//! `κ = 4 G0 W_iso/|dev S_iso|²` (→ 1 in small strain, the measure of DESIGN §2; with it an
//! unrelaxed branch, `Q_i = e_i S_iso`, stores exactly `e_i W_iso` and a relaxed one nothing).
//! Dissipated in a step: the branches' stress work less the change of their stored energy,
//! `Σ [∫ Q_i : dE − Δψ_i]`, the work weighted as on the update's path,
//! `∫ Q_i : dE = γ Q_i : ΔE + 2 e_i (1 − γ)/ξ ∫ (S_iso − S_iso,old) : dE`, `γ = (1 − e^{−ξ})/ξ`,
//! where `∫ (S_iso − S_iso,old) : dE = ΔW_iso − S_iso,old : ΔE` is exact on any path. In small
//! strain (`S_iso = 2 G0 dev E`) this is the rate integral `∫ |dev Q_i|²/(2 G_i τ_i) dt` of
//! DESIGN §2 exactly. At finite strain it is not: the model's exact branch energy,
//! `e_i [W(E) − W(E*) − S(E*) : (E − E*)]` with `S_iso(E*) = S_iso(E) − Q_i/e_i`, needs the
//! inverse of `E ↦ S_iso(E)`, which an isochoric `W` does not have, and the rate integral with
//! the small-strain measure then overshoots the energy a closed strain cycle loses (its loop
//! area `∮ Q_i : dE`) by 10–14 % at 30 % strain amplitude (tests/viscoelastic.rs) and by 3 %
//! over the A+B sliding run at 1 MPa (docs/paper-study.md). The work form books every closed cycle's loop
//! area exactly whatever the measure; only the split of an open path between stored and
//! dissipated carries the measure's finite-strain error.
//!
//! Folded history. Within a step the decayed branch stresses are fixed, so the Newton
//! iterations need only their sum: `S = e∞ S_iso⁺ + H + (g − e∞)(S_iso⁺ − S_iso)` with
//! `H = Σ e^{−ξ_i} Q_i` (Simo 1987, §4). The energy pass, which books the converged state,
//! updates every stored branch and also folds `H` for its own time step into the history, and
//! [`Constitutive::fold_history`] refolds a committed history for another time step once per
//! step; a stress-only pass at the folded time step then costs O(1) instead of O(n) per point
//! and leaves the branches unwritten (a procedure commits only the history of an energy pass,
//! or of a stress-only pass at the solution completed by [`Constitutive::book_step`], which
//! updates the branches from the `S_iso` and strain state that pass wrote). Without a fold for
//! its time step it updates the branches as the energy pass does.
//!
//! Instant branches. A branch with `Δt ≥ 746 τ_i` has relaxed within the step (`e^{−ξ} = 0`
//! exactly): its stress is `e_i τ_i/Δt ΔS_iso`, and such branches are neither stored nor
//! looped over but summed through three moments of the spectrum, from the last update's
//! `ΔS_iso` and time step kept in the history ([`crate::instant_branches`]). The branches are
//! stored in order of `τ`, the instant ones first, so that a pass reads only the others; their
//! slots are held at zero, so that a history is the same bits whichever buffer it was written
//! into (a checkpoint, a resumed run and an uninterrupted one compare equal).

use fe_core::{
    Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, MaxwellBranches, StepEnergies, VolumetricResponse,
};
use nalgebra::Matrix2;

use crate::error::MaterialError;
use crate::hyperelastic::MooneyRivlin;
use crate::instant_branches::SortedBranches;
use crate::prony::PronySeries;
use crate::shift::Shift;
use crate::volumetric;

/// Components stored per stress: 11, 22, 12, 33.
const NS: usize = 4;
/// Stored for the step work: Green–Lagrange strain 11, 22, 12 (E33 = 0) and the base's
/// isochoric energy `W_iso`.
const NE: usize = 4;
/// A point's history: first what every pass reads (`S_iso`, the strain state, the folded
/// decayed branch stress `H = Σ e^{−ξ_i} Q_i` (11, 22, 12, 33) and the time step it was folded
/// for (−1: none): 13 values, two or three cache lines), then the last branch update's
/// `ΔS_iso` and time step (the instant branches' stress, module doc), then the stored branch
/// stresses `Q_i` in order of `τ`, which a stress-only pass reads only when its time step has
/// no fold.
const STATE_AT: usize = NS;
/// Offset of the fold `H`.
const FOLD_AT: usize = NS + NE;
/// Offset of the fold's time step.
const FOLD_DT_AT: usize = FOLD_AT + NS;
/// Offset of the last branch update's `ΔS_iso` (MPa).
const LAST_DS_AT: usize = FOLD_DT_AT + 1;
/// Offset of the last branch update's time step (s; 0 before the first).
const LAST_DT_AT: usize = LAST_DS_AT + NS;
/// Offset of the first branch stress.
const BRANCHES_AT: usize = LAST_DT_AT + 1;

/// The values of branch `i` in a point's history.
#[inline]
fn branch(i: usize) -> std::ops::Range<usize> {
    BRANCHES_AT + NS * i..BRANCHES_AT + NS * (i + 1)
}
/// The time step of a history without a fold.
const NO_FOLD: f64 = -1.0;

/// Viscoelastic rubber at a fixed temperature.
#[derive(Debug, Clone, PartialEq)]
pub struct Viscoelastic {
    base: MooneyRivlin,
    prony: PronySeries,
    shift: Option<Shift>,
    temperature_c: f64,
    /// `a_T τ_i`, s, in the series' order.
    times: Vec<f64>,
    /// The branches in order of `a_T τ_i` (the history's), each with `1/(4 G_i)`,
    /// `G_i = e_i G0` (0 for a branch without stiffness, 1/MPa: the branch energy's
    /// compliance, so that the energy pass multiplies instead of dividing), and the moments of
    /// the instant ones.
    branches: SortedBranches,
    log10_shift: f64,
    /// Per-branch factors for the prepared time step.
    prepared: Option<PreparedStep>,
}

/// The per-branch factors of one time step (`Viscoelastic::respond`), in the history's order.
#[derive(Debug, Clone, PartialEq)]
struct PreparedStep {
    dt: f64,
    factors: Vec<BranchFactors>,
    /// `g = e∞ + Σ e_i γ_i`.
    g_alg: f64,
    /// How many branches are instant at `dt`.
    instant: usize,
}

/// `e^{−ξ}`, `γ = (1 − e^{−ξ})/ξ` and `(1 − γ)/ξ` of one branch, `ξ = Δt/τ`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BranchFactors {
    decay: f64,
    gamma: f64,
    ramp: f64,
}

fn branch_factors(dt: f64, tau: f64) -> BranchFactors {
    let xi = dt.max(0.0) / tau;
    BranchFactors {
        decay: (-xi).exp(),
        gamma: gamma(xi),
        ramp: ramp(xi),
    }
}

/// Branch `i`'s factors at `dt`: the prepared step's (when it is for `dt`), else computed.
#[inline]
fn factors_of(prepared: Option<&PreparedStep>, i: usize, dt: f64, tau: f64) -> BranchFactors {
    prepared.map_or_else(|| branch_factors(dt, tau), |p| p.factors[i])
}

fn dev_norm2(s: &[f64]) -> f64 {
    const THIRD: f64 = 1.0 / 3.0;
    let m = (s[0] + s[1] + s[3]) * THIRD;
    (s[0] - m).powi(2) + (s[1] - m).powi(2) + (s[3] - m).powi(2) + 2.0 * s[2] * s[2]
}

/// `κ = 4 G0 W_iso/|dev S_iso|²`, the scale of the branch energy measure `κ |dev Q|²/(4 G_i)`:
/// 1 in small strain, and with it a branch at rest (`Q = 0`) stores nothing and an unrelaxed
/// one (`Q_i = e_i S_iso`) stores exactly `e_i W_iso`. Below a strain of about 1e−6, where
/// `W_iso` is lost to round-off, the small-strain value 1.
fn measure_scale(g0: f64, s_iso: &[f64], w_iso: f64) -> f64 {
    let dev2 = dev_norm2(s_iso);
    if dev2 > (1e-6 * g0).powi(2) {
        (4.0 * g0 * w_iso / dev2).max(0.0)
    } else {
        1.0
    }
}

/// `S : E` of a stress (11, 22, 12, 33) and a plane strain (11, 22, 12).
fn work(s: &[f64], e: &[f64]) -> f64 {
    s[0] * e[0] + s[1] * e[1] + 2.0 * s[2] * e[2]
}

/// `(1 − e^{−ξ})/ξ`, accurate for small ξ.
fn gamma(xi: f64) -> f64 {
    if xi < 1e-8 {
        1.0 - 0.5 * xi
    } else {
        -(-xi).exp_m1() / xi
    }
}

/// `(1 − γ(ξ))/ξ = (ξ − 1 + e^{−ξ})/ξ²`: the step-mean weight of the stress increment in a
/// branch, `1/2` for `ξ → 0` (trapezoid), `1/ξ` for `ξ → ∞`; series below `ξ = 1e−3`.
fn ramp(xi: f64) -> f64 {
    if xi < 1e-3 {
        0.5 - xi / 6.0 + xi * xi / 24.0 - xi * xi * xi / 120.0
    } else {
        (xi + (-xi).exp_m1()) / (xi * xi)
    }
}

impl Viscoelastic {
    /// A viscoelastic law at temperature `temperature_c` (°C).
    pub fn new(
        base: MooneyRivlin,
        prony: PronySeries,
        shift: Option<Shift>,
        temperature_c: f64,
    ) -> Result<Self, MaterialError> {
        if let Some(s) = &shift {
            s.validate()?;
        }
        let log10_shift = match &shift {
            Some(s) => s.log10_shift(temperature_c)?,
            None => 0.0,
        };
        let a_t = 10f64.powf(log10_shift);
        let times: Vec<f64> = prony.terms().iter().map(|t| a_t * t.tau_s).collect();
        let g0 = 2.0 * (base.c10 + base.c01);
        let fractions: Vec<f64> = prony.terms().iter().map(|t| t.fraction).collect();
        let quarter_compliances: Vec<f64> = fractions
            .iter()
            .map(|&e| if e > 0.0 { 0.25 / (e * g0) } else { 0.0 })
            .collect();
        let branches = SortedBranches::new(&fractions, &times, &quarter_compliances);
        Ok(Self {
            base,
            prony,
            shift,
            temperature_c,
            times,
            branches,
            log10_shift,
            prepared: None,
        })
    }

    /// The instantaneous base.
    pub fn base(&self) -> &MooneyRivlin {
        &self.base
    }

    /// The Prony series (times at the reference temperature).
    pub fn prony(&self) -> &PronySeries {
        &self.prony
    }

    /// `log10 a_T` at the law's temperature.
    pub fn log10_shift(&self) -> f64 {
        self.log10_shift
    }

    /// Relaxation times at the law's temperature, s.
    pub fn relaxation_times(&self) -> &[f64] {
        &self.times
    }

    /// The step update; `ENERGIES` adds the stored energy and the step's dissipation.
    ///
    /// Phases: the base's isochoric stress `S_iso` ([`Self::base_step`]), the branch updates
    /// ([`Self::update_branches`]), the history write-back and the algorithmic response
    /// ([`algorithmic_response`]).
    fn respond<const ENERGIES: bool>(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        let (base, step) = self.base_step::<ENERGIES>(f, history_old)?;
        let prepared = self.prepared.as_ref().filter(|p| p.dt == dt);
        let sums = match prepared {
            Some(p) if !ENERGIES && history_old[FOLD_DT_AT] == dt => folded_sums(
                self.prony.relaxed_fraction(),
                p.g_alg,
                &history_old[FOLD_AT..FOLD_DT_AT],
                &step,
            ),
            _ => {
                let (sums, fold) = self.update_branches::<ENERGIES>(dt, history_old, history_new, &step);
                history_new[FOLD_AT..FOLD_DT_AT].copy_from_slice(&fold);
                history_new[FOLD_DT_AT] = dt;
                sums
            }
        };
        history_new[STATE_AT..FOLD_AT].copy_from_slice(&step.state_new);
        history_new[..NS].copy_from_slice(&step.s_new);
        algorithmic_response(f, &base, &step, &sums)
    }

    /// The base's response at `F` and the step quantities the branches need: `S_iso` (MPa) now
    /// and its increment, the strain state and its increment, and (`ENERGIES`) the base's step
    /// work and the energy-measure scales.
    #[inline]
    fn base_step<const ENERGIES: bool>(
        &self,
        f: &Matrix2<f64>,
        history_old: &[f64],
    ) -> Result<(IsochoricResponse, BaseStep), ConstitutiveError> {
        let (base, s33) = self.base.response_with_out_of_plane(f)?;
        let finv = f
            .try_inverse()
            .ok_or(ConstitutiveError::InvertedElement { det_f: f.determinant() })?;
        let s2 = finv * base.stress;
        let s_new = [s2[(0, 0)], s2[(1, 1)], 0.5 * (s2[(0, 1)] + s2[(1, 0)]), s33];
        let c = f.transpose() * f;
        // E11, E22, E12 and W_iso.
        let state_new = [
            0.5 * (c[(0, 0)] - 1.0),
            0.5 * (c[(1, 1)] - 1.0),
            0.5 * c[(0, 1)],
            base.stored_energy,
        ];
        Ok((base, self.step_from::<ENERGIES>(s_new, state_new, history_old)))
    }

    /// The step quantities from the base's `S_iso` (MPa) and strain state now and the history
    /// of the last step ([`Self::base_step`] without the base's evaluation).
    #[inline]
    fn step_from<const ENERGIES: bool>(&self, s_new: [f64; NS], state_new: [f64; NE], history_old: &[f64]) -> BaseStep {
        let s_old = &history_old[..NS];
        let ds: [f64; NS] = std::array::from_fn(|k| s_new[k] - s_old[k]);
        let g0 = 2.0 * (self.base.c10 + self.base.c01);
        let state_old = &history_old[STATE_AT..FOLD_AT];
        let de: [f64; 3] = std::array::from_fn(|k| state_new[k] - state_old[k]);
        // ∫ (S_iso − S_iso,old) : dE over the step, exact on any path (S_iso = ∂W_iso/∂E), and
        // the measure scales; only the energy pass needs them.
        let (base_work, kappa_old, kappa_new) = if ENERGIES {
            (
                state_new[3] - state_old[3] - work(s_old, &de),
                measure_scale(g0, s_old, state_old[3]),
                measure_scale(g0, &s_new, state_new[3]),
            )
        } else {
            (0.0, 1.0, 1.0)
        };
        BaseStep {
            s_new,
            ds,
            state_new,
            de,
            base_work,
            kappa_old,
            kappa_new,
        }
    }

    /// Updates the branch stresses `Q_i` into `history_new` and sums `S = e∞ S_iso + Σ Q_i`,
    /// `g = e∞ + Σ e_i γ_i` and (`ENERGIES`) the stored energy and the step's dissipation;
    /// also returns the updated branches' fold `Σ e^{−ξ_i} Q_i⁺` for the same time step.
    ///
    /// The branches instant both now and at the last update are summed through their moments;
    /// the others one by one, a branch instant at the last update with its stress from that
    /// update's `ΔS_iso`, and only those not instant now are written (module doc).
    #[inline]
    fn update_branches<const ENERGIES: bool>(
        &self,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
        step: &BaseStep,
    ) -> (BranchSums, [f64; NS]) {
        let b = &self.branches;
        let e_inf = self.prony.relaxed_fraction();
        let prepared = self.prepared.as_ref().filter(|p| p.dt == dt);
        let now = prepared.map_or_else(|| b.instant_count(dt), |p| p.instant);
        let dt_last = history_old[LAST_DT_AT];
        let last = b.instant_count(dt_last);
        let both = now.min(last);
        let ds_last: [f64; NS] = std::array::from_fn(|k| history_old[LAST_DS_AT + k]);
        let instant_memory = b.memory_factor(both, dt);
        let mut sums = BranchSums {
            total: std::array::from_fn(|k| e_inf * step.s_new[k] + instant_memory * step.ds[k]),
            g_alg: prepared.map_or_else(|| self.memory_sum(dt, now, None), |p| p.g_alg),
            stored: 0.0,
            dissipation: 0.0,
        };
        if ENERGIES {
            let w_new = b.stored_energy(both, dt, step.kappa_new, dev_norm2(&step.ds));
            let w_old = b.stored_energy(both, dt_last, step.kappa_old, dev_norm2(&ds_last));
            let step_work = b.step_work(both, dt, dt_last, work(&ds_last, &step.de), step.base_work);
            sums.stored = e_inf * step.state_new[3] + w_new;
            sums.dissipation = step_work - (w_new - w_old);
        }
        let mut fold = [0.0; NS];
        for k in both..b.len() {
            let (e, tau) = (b.fraction(k), b.time(k));
            let q_old: [f64; NS] = if k < last {
                instant_stress(e, tau, dt_last, &ds_last)
            } else {
                std::array::from_fn(|j| history_old[branch(k).start + j])
            };
            let bf = factors_of(prepared, k, dt, tau);
            let (decay, gam) = (bf.decay, bf.gamma);
            let q_new: [f64; NS] = std::array::from_fn(|j| decay * q_old[j] + e * gam * step.ds[j]);
            if k >= now {
                history_new[branch(k)].copy_from_slice(&q_new);
            }
            for ((t, h), q) in sums.total.iter_mut().zip(fold.iter_mut()).zip(&q_new) {
                *t += q;
                *h += decay * q;
            }
            if ENERGIES && e > 0.0 {
                let (w_new, dissipated) = branch_energies(step, e, b.quarter_compliance(k), &bf, &q_old, &q_new);
                sums.stored += w_new;
                sums.dissipation += dissipated;
            }
        }
        // The slots instant at this buffer's own last update are zero already; those instant
        // now and stored then are cleared, so that every instant slot is zero.
        let zero_from = b.instant_count(history_new[LAST_DT_AT]);
        if zero_from < now {
            history_new[branch(zero_from).start..branch(now).start].fill(0.0);
        }
        history_new[LAST_DS_AT..LAST_DT_AT].copy_from_slice(&step.ds);
        history_new[LAST_DT_AT] = dt;
        (sums, fold)
    }

    /// `g = e∞ + Σ e_i γ_i` at `dt`, with the first `instant` branches through their moment
    /// and the others from `factors` (or computed); the same bits on every path.
    fn memory_sum(&self, dt: f64, instant: usize, factors: Option<&[BranchFactors]>) -> f64 {
        let b = &self.branches;
        (instant..b.len()).fold(self.prony.relaxed_fraction() + b.memory_factor(instant, dt), |g, k| {
            let gam = factors.map_or_else(|| branch_factors(dt, b.time(k)).gamma, |f| f[k].gamma);
            g + b.fraction(k) * gam
        })
    }
}

/// The stress (MPa) of a branch `(e, τ)` that was instant at the last update, after `dt_last`
/// (s) with the base's increment `ds_last`: `e γ(Δt_last/τ) ΔS_iso,last`, as that update
/// computed it (module doc).
#[inline]
fn instant_stress(e: f64, tau: f64, dt_last: f64, ds_last: &[f64; NS]) -> [f64; NS] {
    let c = e * gamma(dt_last / tau);
    std::array::from_fn(|j| c * ds_last[j])
}

/// The branch sums of a stress-only pass from the fold `h = Σ e^{−ξ_i} Q_i` of the committed
/// branches at this time step: `S = e∞ S_iso⁺ + H + (g − e∞) ΔS_iso`, no energies.
#[inline]
fn folded_sums(e_inf: f64, g_alg: f64, h: &[f64], step: &BaseStep) -> BranchSums {
    let memory = g_alg - e_inf;
    BranchSums {
        total: std::array::from_fn(|k| e_inf * step.s_new[k] + h[k] + memory * step.ds[k]),
        g_alg,
        stored: 0.0,
        dissipation: 0.0,
    }
}

/// The base's step quantities (`Viscoelastic::base_step`).
struct BaseStep {
    /// `S_iso` now (11, 22, 12, 33), MPa.
    s_new: [f64; NS],
    /// `S_iso − S_iso,old`, MPa.
    ds: [f64; NS],
    /// E11, E22, E12 and `W_iso` (MPa) now.
    state_new: [f64; NE],
    /// `ΔE` (11, 22, 12).
    de: [f64; 3],
    /// `∫ (S_iso − S_iso,old) : dE`, MPa (0 without energies).
    base_work: f64,
    /// Energy-measure scale `κ` at the last step (1 without energies).
    kappa_old: f64,
    /// Energy-measure scale `κ` now (1 without energies).
    kappa_new: f64,
}

/// The branch sums of a step (`Viscoelastic::update_branches`).
struct BranchSums {
    /// `S = e∞ S_iso + Σ Q_i` (11, 22, 12, 33), MPa.
    total: [f64; NS],
    /// `g = e∞ + Σ e_i γ_i`.
    g_alg: f64,
    /// Stored energy, MPa.
    stored: f64,
    /// Dissipation in the step, MPa.
    dissipation: f64,
}

/// One branch's stored energy `κ |dev Q|²/(4 G_i)` now and its dissipation in the step (MPa):
/// the step work of `Q(s) = Q_old e^{−s/τ} + e (S_iso(s) − S_iso,old)` weighted as on the
/// update's path, less the change of the stored energy (see the module doc).
#[inline]
fn branch_energies(
    step: &BaseStep,
    e: f64,
    quarter_compliance: f64,
    bf: &BranchFactors,
    q_old: &[f64],
    q_new: &[f64; NS],
) -> (f64, f64) {
    let (w_old, w_new) = (
        step.kappa_old * dev_norm2(q_old) * quarter_compliance,
        step.kappa_new * dev_norm2(q_new) * quarter_compliance,
    );
    let step_work = bf.gamma * work(q_old, &step.de) + 2.0 * e * bf.ramp * step.base_work;
    (w_new, step_work - (w_new - w_old))
}

/// `P = F S`, the algorithmic tangent `A = g A_iso + δ_ik (S − g S_iso)_JL` (MPa) and the
/// algorithmic energy `g W_iso(C) + H : E`, `H = S − g S_iso` fixed in the step (E = (C − I)/2,
/// E33 = 0), whose F-derivative is `F (g S_iso + H) = P`.
#[inline]
fn algorithmic_response(
    f: &Matrix2<f64>,
    base: &IsochoricResponse,
    step: &BaseStep,
    sums: &BranchSums,
) -> Result<IsochoricResponse, ConstitutiveError> {
    let (total, g_alg, s_new) = (&sums.total, sums.g_alg, &step.s_new);
    let h: [f64; NS] = std::array::from_fn(|k| total[k] - g_alg * s_new[k]);
    let potential = g_alg * base.stored_energy + work(&h, &step.state_new);
    let s_tot = Matrix2::new(total[0], total[2], total[2], total[1]);
    let s_iso = Matrix2::new(s_new[0], s_new[2], s_new[2], s_new[1]);
    let stress = f * s_tot;
    let mut tangent = g_alg * base.tangent;
    let geometric = s_tot - g_alg * s_iso;
    for i in 0..2 {
        for jj in 0..2 {
            for ll in 0..2 {
                tangent[(2 * i + jj, 2 * i + ll)] += geometric[(jj, ll)];
            }
        }
    }
    if !stress.iter().all(|v| v.is_finite()) {
        return Err(ConstitutiveError::Invalid("non-finite viscoelastic stress".into()));
    }
    Ok(IsochoricResponse {
        stress,
        tangent,
        stored_energy: sums.stored,
        dissipation: sums.dissipation,
        potential,
    })
}

impl Constitutive for Viscoelastic {
    fn name(&self) -> String {
        let shift = match self.shift {
            Some(Shift::Wlf { c1, c2_c, tref_c }) => format!("WLF C1 = {c1}, C2 = {c2_c} °C, Tref = {tref_c} °C"),
            Some(Shift::Arrhenius {
                activation_kj_mol,
                tref_c,
            }) => {
                format!("Arrhenius Ea = {activation_kj_mol} kJ/mol, Tref = {tref_c} °C")
            }
            None => "no temperature shift".into(),
        };
        format!(
            "viscoelastic, base Mooney-Rivlin c10 = {} MPa, c01 = {} MPa, K = {} MPa; {} Prony terms, e∞ = {:.4}; {shift}; \
             at {} °C log10 a_T = {:.3}",
            self.base.c10,
            self.base.c01,
            self.base.bulk,
            self.prony.len(),
            self.prony.relaxed_fraction(),
            self.temperature_c,
            self.log10_shift
        )
    }

    fn kinematics(&self) -> Kinematics {
        Kinematics::Finite
    }

    fn history_len(&self) -> usize {
        BRANCHES_AT + NS * self.prony.len()
    }

    fn init_history(&self, history: &mut [f64]) {
        history.iter_mut().for_each(|h| *h = 0.0);
        history[FOLD_DT_AT] = NO_FOLD;
        history[LAST_DT_AT] = 0.0;
    }

    fn isochoric(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        self.respond::<true>(f, dt, history_old, history_new)
    }

    fn isochoric_stress(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        self.respond::<false>(f, dt, history_old, history_new)
    }

    fn prepare_time_step(&mut self, dt: f64) {
        if self.prepared.as_ref().is_none_or(|p| p.dt != dt) {
            let factors: Vec<BranchFactors> = self
                .branches
                .times()
                .iter()
                .map(|&tau| branch_factors(dt, tau))
                .collect();
            let instant = self.branches.instant_count(dt);
            let g_alg = self.memory_sum(dt, instant, Some(&factors));
            self.prepared = Some(PreparedStep {
                dt,
                factors,
                g_alg,
                instant,
            });
        }
    }

    fn book_step(&self, dt: f64, history_old: &[f64], history_new: &mut [f64]) -> Option<StepEnergies> {
        // The pass at the solution wrote S_iso and the strain state; the branches and their
        // fold follow from them and the committed history alone (module doc).
        let s_new: [f64; NS] = history_new.get(..NS)?.try_into().ok()?;
        let state_new: [f64; NE] = history_new.get(STATE_AT..FOLD_AT)?.try_into().ok()?;
        let step = self.step_from::<true>(s_new, state_new, history_old);
        let (sums, fold) = self.update_branches::<true>(dt, history_old, history_new, &step);
        history_new[FOLD_AT..FOLD_DT_AT].copy_from_slice(&fold);
        history_new[FOLD_DT_AT] = dt;
        Some(StepEnergies {
            stored: sums.stored,
            dissipation: sums.dissipation,
        })
    }

    fn fold_history(&self, dt: f64, history: &mut [f64]) {
        if history[FOLD_DT_AT] == dt {
            return;
        }
        let b = &self.branches;
        let prepared = self.prepared.as_ref().filter(|p| p.dt == dt);
        let now = prepared.map_or_else(|| b.instant_count(dt), |p| p.instant);
        let dt_last = history[LAST_DT_AT];
        let last = b.instant_count(dt_last);
        let mut fold = [0.0; NS];
        let ds_last: [f64; NS] = std::array::from_fn(|k| history[LAST_DS_AT + k]);
        for k in now..b.len() {
            let tau = b.time(k);
            let decay = factors_of(prepared, k, dt, tau).decay;
            let q: [f64; NS] = if k < last {
                instant_stress(b.fraction(k), tau, dt_last, &ds_last)
            } else {
                std::array::from_fn(|j| history[branch(k).start + j])
            };
            fold.iter_mut().zip(&q).for_each(|(h, q)| *h += decay * q);
        }
        history[FOLD_AT..FOLD_DT_AT].copy_from_slice(&fold);
        history[FOLD_DT_AT] = dt;
    }

    fn instantaneous(&self, f: &Matrix2<f64>) -> Result<IsochoricResponse, ConstitutiveError> {
        self.base.response(f)
    }

    fn maxwell_branches(&self) -> Option<MaxwellBranches> {
        Some(MaxwellBranches {
            fractions: self.prony.terms().iter().map(|t| t.fraction).collect(),
            times_s: self.times.clone(),
        })
    }

    fn volumetric(&self, j: f64) -> VolumetricResponse {
        volumetric::quadratic(self.base.bulk, j)
    }

    fn instantaneous_shear_modulus(&self) -> f64 {
        2.0 * (self.base.c10 + self.base.c01)
    }

    fn bulk_modulus(&self) -> f64 {
        self.base.bulk
    }
}
