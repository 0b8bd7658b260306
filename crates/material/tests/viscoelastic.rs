//! Verification of the finite-strain generalized Maxwell law: consistent tangent, small-strain
//! limits (relaxation, sinusoidal dissipation, E' and tan δ), objectivity, the relaxed and
//! instantaneous limits, energy balance, and no NaN on hard cases.

use fe_core::Constitutive;
use material::linear_viscoelastic::LinearViscoelastic;
use material::prony::{PronySeries, PronyTerm};
use material::tangent_check::tangent_check_from;
use material::{MooneyRivlin, Viscoelastic};
use nalgebra::{Matrix2, Rotation2};
use std::f64::consts::{PI, TAU};

fn law(terms: &[PronyTerm], bulk: f64) -> Viscoelastic {
    Viscoelastic::new(
        MooneyRivlin::new(8.0, 2.0, bulk).unwrap(),
        PronySeries::new(terms).unwrap(),
        None,
        25.0,
    )
    .unwrap()
}

/// n terms log-spaced over `decades` decades starting at 1e-12 s, fractions summing to 0.95.
fn spectrum(n: usize, decades: f64) -> Vec<PronyTerm> {
    (0..n)
        .map(|i| PronyTerm {
            fraction: 0.95 / n as f64,
            tau_s: 1e-12 * 10f64.powf(decades * i as f64 / (n.max(2) - 1) as f64),
        })
        .collect()
}

fn linear(l: &Viscoelastic) -> LinearViscoelastic {
    LinearViscoelastic {
        shear: l.instantaneous_shear_modulus(),
        bulk: 1e12,
        prony: l.prony().clone(),
        shift: None,
    }
}

/// Steps `law` through deformation gradients `fs` with time step `dt`; returns the responses.
fn drive(l: &Viscoelastic, fs: &[Matrix2<f64>], dt: f64) -> (Vec<fe_core::IsochoricResponse>, Vec<f64>) {
    let mut h = vec![0.0; l.history_len()];
    let mut hn = h.clone();
    let mut out = Vec::new();
    for f in fs {
        out.push(l.isochoric(f, dt, &h, &mut hn).unwrap());
        std::mem::swap(&mut h, &mut hn);
    }
    (out, h)
}

#[test]
fn algorithmic_tangent_matches_finite_differences() {
    let states = [
        Matrix2::new(2.0, 0.0, 0.0, 0.6),
        Matrix2::new(0.5, 0.0, 0.0, 1.8),
        Matrix2::new(1.0, 0.8, 0.0, 1.0),
        Matrix2::new(1.2, -0.3, 0.2, 0.9),
    ];
    for terms in [
        vec![PronyTerm {
            fraction: 0.9,
            tau_s: 1.0,
        }],
        spectrum(40, 24.0),
    ] {
        let l = law(&terms, 1e4);
        for ratio in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
            // dt relative to the (middle) relaxation time.
            let dt = ratio * terms[terms.len() / 2].tau_s;
            // A non-trivial history: one step to a different state first.
            let (_, old) = drive(&l, &[Matrix2::new(1.1, 0.1, -0.05, 0.95)], dt);
            for f in &states {
                let err = tangent_check_from(&l, f, dt, 1e-6, &old);
                assert!(err < 1e-6, "{} terms, Δt/τ = {ratio:e}, F = {f}: {err:e}", terms.len());
            }
        }
    }
}

#[test]
fn small_strain_relaxation_reproduces_e_of_t() {
    let terms = vec![
        PronyTerm {
            fraction: 0.5,
            tau_s: 1e-3,
        },
        PronyTerm {
            fraction: 0.3,
            tau_s: 1e-1,
        },
        PronyTerm {
            fraction: 0.15,
            tau_s: 10.0,
        },
    ];
    let l = law(&terms, 1e9);
    let lv = linear(&l);
    let eps = 1e-5;
    // Isochoric plane-strain extension: σ11 − σ22 = 4 G(t) ε; for an incompressible solid under
    // uniaxial stress that is (4/3) E(t).
    let f = Matrix2::new(1.0 + eps, 0.0, 0.0, 1.0 / (1.0 + eps));
    let mut h = vec![0.0; l.history_len()];
    let mut hn = h.clone();
    let r0 = l.isochoric(&f, 0.0, &h, &mut hn).unwrap();
    std::mem::swap(&mut h, &mut hn);
    let measured0 = 0.75 * (r0.stress[(0, 0)] - r0.stress[(1, 1)]) / eps;
    assert!((measured0 / lv.relaxation_modulus(0.0, 25.0).unwrap() - 1.0).abs() < 1e-3);
    let mut t = 0.0;
    for dt in [1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0] {
        let r = l.isochoric(&f, dt, &h, &mut hn).unwrap();
        std::mem::swap(&mut h, &mut hn);
        t += dt;
        let measured = 0.75 * (r.stress[(0, 0)] - r.stress[(1, 1)]) / eps;
        let exact = lv.relaxation_modulus(t, 25.0).unwrap();
        assert!(
            (measured / exact - 1.0).abs() < 1e-3,
            "t = {t}: E = {measured} vs {exact}"
        );
    }
}

#[test]
fn sinusoidal_shear_dissipates_pi_gamma2_g_loss_and_gives_e_prime_and_tan_delta() {
    for (tau, omega) in [(1e-2, 30.0), (1e-2, 100.0), (1e-2, 400.0)] {
        let l = law(
            &[PronyTerm {
                fraction: 0.8,
                tau_s: tau,
            }],
            1e9,
        );
        let lv = linear(&l);
        let f_hz = omega / TAU;
        let gamma0 = 1e-4;
        let (steps, cycles) = (400, 12);
        let dt = TAU / omega / steps as f64;
        let fs: Vec<Matrix2<f64>> = (1..=steps * cycles)
            .map(|k| Matrix2::new(1.0, gamma0 * (omega * dt * k as f64).sin(), 0.0, 1.0))
            .collect();
        let (out, _) = drive(&l, &fs, dt);
        let last = &out[steps * (cycles - 1)..];
        let dissipated: f64 = last.iter().map(|r| r.dissipation).sum();
        let (g_storage, g_loss) = lv.shear_modulus(f_hz, 25.0).unwrap();
        let expected = PI * gamma0 * gamma0 * g_loss;
        assert!(
            (dissipated / expected - 1.0).abs() < 5e-3,
            "ω = {omega}: {dissipated:e} vs {expected:e}"
        );
        // Amplitude and phase of σ12 = γ0 (G' sin ωt + G'' cos ωt).
        let (mut a, mut b) = (0.0, 0.0);
        for (k, r) in last.iter().enumerate() {
            let phase = omega * dt * (steps * (cycles - 1) + k + 1) as f64;
            a += r.stress[(0, 1)] * phase.sin() * 2.0 / steps as f64;
            b += r.stress[(0, 1)] * phase.cos() * 2.0 / steps as f64;
        }
        let (gs, gl) = (a / gamma0, b / gamma0);
        assert!(
            (gs / g_storage - 1.0).abs() < 5e-3 && (gl / g_loss - 1.0).abs() < 5e-3,
            "G' {gs} vs {g_storage}, G'' {gl} vs {g_loss}"
        );
        // Plane-strain isochoric extension ε11 = −ε22 = ε0 sin ωt: |dev ε|² = 2ε², so a cycle
        // dissipates 4π G'' ε0² = (4/3) π ε0² E''(ω) (the plane-strain form of π ε0² E'').
        let eps0 = 1e-4;
        let fe: Vec<Matrix2<f64>> = (1..=steps * cycles)
            .map(|k| {
                let e = eps0 * (omega * dt * k as f64).sin();
                Matrix2::new(1.0 + e, 0.0, 0.0, 1.0 / (1.0 + e))
            })
            .collect();
        let (oute, _) = drive(&l, &fe, dt);
        let de: f64 = oute[steps * (cycles - 1)..].iter().map(|r| r.dissipation).sum();
        let e_loss = lv.tensile_modulus(f_hz, 25.0).unwrap().loss;
        let expected_e = 4.0 / 3.0 * PI * eps0 * eps0 * e_loss;
        assert!(
            (de / expected_e - 1.0).abs() < 5e-3,
            "extension ω = {omega}: {de:e} vs {expected_e:e}"
        );
        // Incompressible: E' = 3 G', tan δ(E) = tan δ(G).
        let e = lv.tensile_modulus(f_hz, 25.0).unwrap();
        assert!((3.0 * gs / e.storage - 1.0).abs() < 5e-3);
        assert!(((gl / gs) / e.tan_delta() - 1.0).abs() < 5e-3);
    }
}

#[test]
fn energy_balance_closes_at_small_strain() {
    let l = law(
        &spectrum(10, 8.0)
            .iter()
            .map(|t| PronyTerm {
                tau_s: t.tau_s * 1e10,
                ..*t
            })
            .collect::<Vec<_>>(),
        1e9,
    );
    let (steps, dt) = (2000, 1e-3);
    // From F = I at t = 0 (zero stress, a zero first step).
    let fs: Vec<Matrix2<f64>> = (0..=steps)
        .map(|k| {
            let t = k as f64 * dt;
            Matrix2::new(
                1.0 + 1e-4 * (7.0 * t).sin(),
                1e-4 * (3.0 * t).sin() * t,
                0.0,
                1.0 - 5e-5 * t,
            )
        })
        .collect();
    let (out, _) = drive(&l, &fs, dt);
    // External work ∫ P : dF (trapezoid).
    let (work, dissipated) = stress_work(&fs, &out, 1, fs.len());
    let stored = out.last().unwrap().stored_energy;
    let balance = (work - stored - dissipated) / work.abs();
    assert!(
        dissipated > 0.05 * work,
        "the path should dissipate: {dissipated:e} of {work:e}"
    );
    assert!(
        balance.abs() < 1e-3,
        "work {work:e}, stored {stored:e}, dissipated {dissipated:e}: {balance:e}"
    );
}

#[test]
fn viscoelastic_law_is_objective() {
    let l = law(&spectrum(5, 6.0), 1e4);
    let f1 = Matrix2::new(1.2, 0.2, -0.1, 0.9);
    let f2 = Matrix2::new(1.3, 0.1, 0.05, 0.85);
    let (_, old) = drive(&l, &[f1], 1e-9);
    let mut hn = vec![0.0; l.history_len()];
    let r = l.isochoric(&f2, 1e-8, &old, &mut hn).unwrap();
    let q = Rotation2::new(0.9).into_inner();
    let rq = l.isochoric(&(q * f2), 1e-8, &old, &mut hn).unwrap();
    assert!((rq.stored_energy - r.stored_energy).abs() < 1e-12 * r.stored_energy.abs().max(1.0));
    assert!((rq.stress - q * r.stress).norm() < 1e-10 * r.stress.norm());
    assert!((rq.dissipation - r.dissipation).abs() < 1e-12 * r.dissipation.abs().max(1e-12));
}

#[test]
fn relaxed_and_instantaneous_limits() {
    let terms = spectrum(10, 6.0);
    let l = law(&terms, 1e4);
    let base = MooneyRivlin::new(8.0, 2.0, 1e4)
        .unwrap()
        .response(&Matrix2::new(1.3, 0.2, 0.0, 0.8))
        .unwrap();
    let f = Matrix2::new(1.3, 0.2, 0.0, 0.8);
    // Δt ≪ all τ: the instantaneous response W0.
    let (fast, _) = drive(&l, &[f], 1e-20);
    assert!((fast[0].stress - base.stress).norm() < 1e-6 * base.stress.norm());
    // The branch energies |dev Q|²/(4 G_i) are the small-strain measure: at small strain the
    // instantaneous stored energy is W0.
    let small = Matrix2::new(1.0 + 1e-4, 2e-4, 0.0, 1.0 - 1e-4);
    let w0 = MooneyRivlin::new(8.0, 2.0, 1e4)
        .unwrap()
        .response(&small)
        .unwrap()
        .stored_energy;
    let (fast_small, _) = drive(&l, &[small], 1e-20);
    assert!(
        (fast_small[0].stored_energy / w0 - 1.0).abs() < 1e-3,
        "{} vs {w0}",
        fast_small[0].stored_energy
    );
    // Then Δt ≫ all τ: the relaxed response e∞ W0.
    let (slow, _) = drive(&l, &[f, f], 1e12);
    let e_inf = l.prony().relaxed_fraction();
    assert!((slow[1].stress - e_inf * base.stress).norm() < 1e-9 * base.stress.norm());
    assert!((slow[1].stored_energy / (e_inf * base.stored_energy) - 1.0).abs() < 1e-9);
}

#[test]
fn hard_cases_give_no_nan() {
    for n in [40, 100] {
        let terms = spectrum(n, 24.0);
        let l = law(&terms, 1e4 * 20.0);
        for f in [
            Matrix2::new(0.5, 0.0, 0.0, 1.0),
            Matrix2::new(2.0, 0.0, 0.0, 1.0),
            Matrix2::new(0.7, 0.3, -0.2, 0.75),
        ] {
            for dt in [0.0, 1e-15, 1e-12, 1e-6, 1.0, 1e6, 1e12, 1e15] {
                let (out, h) = drive(&l, &[Matrix2::identity(), f, f], dt);
                for r in &out {
                    assert!(r.stress.iter().all(|v| v.is_finite()) && r.tangent.iter().all(|v| v.is_finite()));
                    assert!(r.stored_energy.is_finite() && r.dissipation.is_finite() && r.dissipation >= -1e-12);
                }
                assert!(h.iter().all(|v| v.is_finite()));
            }
        }
    }
}

/// The incremental potential the Newton line search minimises: its central-difference
/// F-derivative is the stress (history fixed), from a non-trivial history, 40 terms; the
/// stress-only path gives the same stress, tangent, potential and history as the full one.
#[test]
fn incremental_potential_is_the_stress_potential_and_the_stress_path_matches() {
    let l = law(&spectrum(40, 24.0), 2e3);
    let (_, h) = drive(
        &l,
        &[Matrix2::new(1.1, 0.2, 0.0, 0.95), Matrix2::new(1.3, 0.1, -0.1, 0.8)],
        1e-3,
    );
    let f = Matrix2::new(1.2, 0.3, -0.05, 0.85);
    for dt in [1e-9, 1e-3, 1.0, 1e6] {
        let mut hn = h.clone();
        let full = l.isochoric(&f, dt, &h, &mut hn).unwrap();
        let mut hs = h.clone();
        let fast = l.isochoric_stress(&f, dt, &h, &mut hs).unwrap();
        assert_eq!(hn, hs);
        assert_eq!(full.stress, fast.stress);
        assert_eq!(full.tangent, fast.tangent);
        assert_eq!(full.potential, fast.potential);
        let d = 1e-6;
        let scale = full.stress.abs().max();
        for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let mut fp = f;
            fp[(i, j)] += d;
            let mut fm = f;
            fm[(i, j)] -= d;
            let wp = l.isochoric_stress(&fp, dt, &h, &mut hs).unwrap().potential;
            let wm = l.isochoric_stress(&fm, dt, &h, &mut hs).unwrap().potential;
            let fd = (wp - wm) / (2.0 * d);
            assert!(
                (fd - full.stress[(i, j)]).abs() < 1e-6 * scale,
                "dt = {dt}, P{i}{j}: ∂W/∂F = {fd} vs {}",
                full.stress[(i, j)]
            );
        }
    }
}

/// The folded history (Simo's `H = Σ e^{−ξ_i} Q_i`, the module doc): a stress-only pass of a
/// prepared law from a history folded for its time step (by the energy pass of the step before,
/// or refolded by `fold_history` for another one) gives the stress, tangent and potential of
/// the full branch update to round-off, on 40 terms over 24 decades and time steps from 1e−9 to
/// 1e6 s; with the fold's time step changed by one part in 1e12 it falls back to the update.
#[test]
fn the_folded_history_gives_the_full_update() {
    let mut l = law(&spectrum(40, 24.0), 2e3);
    let f = Matrix2::new(1.2, 0.3, -0.05, 0.85);
    let path = [Matrix2::new(1.1, 0.2, 0.0, 0.95), Matrix2::new(1.3, 0.1, -0.1, 0.8)];
    for dt in [1e-9, 1e-3, 1.0, 1e6] {
        l.prepare_time_step(dt);
        // Folded by the energy pass at `dt`.
        let (_, folded) = drive(&l, &path, dt);
        // Folded at another time step, then refolded.
        let (_, mut refolded) = drive(&l, &path, 0.37 * dt);
        l.fold_history(dt, &mut refolded);
        let mut hn = folded.clone();
        let full = l.isochoric(&f, dt, &folded, &mut hn).unwrap();
        let mut unfolded = folded.clone();
        l.fold_history(dt * (1.0 + 1e-12), &mut unfolded);
        let full_refolded = l.isochoric(&f, dt, &refolded, &mut hn).unwrap();
        for (history, reference) in [(&folded, &full), (&refolded, &full_refolded), (&unfolded, &full)] {
            let mut hs = history.clone();
            let fast = l.isochoric_stress(&f, dt, history, &mut hs).unwrap();
            let scale = reference.stress.abs().max();
            assert!(
                (fast.stress - reference.stress).abs().max() <= 1e-13 * scale,
                "dt {dt}: stress {} against {}",
                fast.stress,
                reference.stress
            );
            assert!((fast.tangent - reference.tangent).abs().max() <= 1e-13 * reference.tangent.abs().max());
            assert!((fast.potential - reference.potential).abs() <= 1e-13 * reference.potential.abs().max(1.0));
        }
        // The fold is a cache: the branches it was made from are the energy pass's.
        assert_ne!(full.stress, full_refolded.stress);
    }
}

/// Booking a converged step without the law at `F` (`book_step`, what the energy pass of a
/// Newton solve does now): after a stress-only pass at the solution, into a trial buffer that
/// holds an older step's values (the swapped buffers of a procedure), it completes the history
/// to the full update's bit for bit and gives its stored energy and dissipation to the bit, on
/// 40 terms over 24 decades, from a history folded for the step's time step (the folded pass
/// leaves the branches unwritten) and from one folded for another (the pass updates them).
#[test]
fn a_booked_step_is_the_full_update() {
    let mut l = law(&spectrum(40, 24.0), 2e3);
    let f = Matrix2::new(1.2, 0.3, -0.05, 0.85);
    let path = [Matrix2::new(1.1, 0.2, 0.0, 0.95), Matrix2::new(1.3, 0.1, -0.1, 0.8)];
    for dt in [1e-9, 1e-3, 1.0, 1e6] {
        l.prepare_time_step(dt);
        for fold_dt in [dt, 0.37 * dt] {
            let (_, old) = drive(&l, &path, fold_dt);
            let mut full_history = old.clone();
            let full = l.isochoric(&f, dt, &old, &mut full_history).unwrap();
            let (_, stale) = drive(&l, &path[..1], 3.0 * dt);
            let mut booked_history = stale;
            l.isochoric_stress(&f, dt, &old, &mut booked_history).unwrap();
            let booked = l
                .book_step(dt, &old, &mut booked_history)
                .expect("the law books its steps");
            assert_eq!(booked_history, full_history, "dt {dt}, folded at {fold_dt}: history");
            assert_eq!(booked.stored, full.stored_energy, "dt {dt}: stored energy");
            assert_eq!(booked.dissipation, full.dissipation, "dt {dt}: dissipation");
            assert!(booked.dissipation != 0.0 && booked.stored > 0.0);
        }
    }
    // An elastic law has nothing to book.
    let elastic = MooneyRivlin::new(8.0, 2.0, 2e3).unwrap();
    assert_eq!(elastic.book_step(1.0, &[], &mut []), None);
}

/// The per-branch update of the module doc, written out: Simo's `Q_i⁺ = e^{−ξ} Q_i + e_i γ ΔS_iso`
/// for every branch, `S = e∞ S_iso + Σ Q_i`, `P = F S`, the stored energy
/// `e∞ W_iso + Σ κ |dev Q_i|²/(4 G_i)` and the step work `γ Q_i : ΔE + 2 e_i (1 − γ)/ξ ∫ ΔS_iso : dE`.
struct BranchByBranch {
    q: Vec<[f64; 4]>,
    s_iso: [f64; 4],
    state: [f64; 4],
}

impl BranchByBranch {
    /// One step to `f` after `dt`: `(P, stored energy, dissipation)`.
    fn step(&mut self, l: &Viscoelastic, f: &Matrix2<f64>, dt: f64) -> (Matrix2<f64>, f64, f64) {
        let (base, s33) = l.base().response_with_out_of_plane(f).unwrap();
        let s2 = f.try_inverse().unwrap() * base.stress;
        let s_new = [s2[(0, 0)], s2[(1, 1)], 0.5 * (s2[(0, 1)] + s2[(1, 0)]), s33];
        let c = f.transpose() * f;
        let state_new = [
            0.5 * (c[(0, 0)] - 1.0),
            0.5 * (c[(1, 1)] - 1.0),
            0.5 * c[(0, 1)],
            base.stored_energy,
        ];
        let g0 = l.instantaneous_shear_modulus();
        let dev2 = |s: &[f64; 4]| {
            let m = (s[0] + s[1] + s[3]) / 3.0;
            (s[0] - m).powi(2) + (s[1] - m).powi(2) + (s[3] - m).powi(2) + 2.0 * s[2] * s[2]
        };
        let kappa = |s: &[f64; 4], w: f64| {
            if dev2(s) > (1e-6 * g0).powi(2) {
                4.0 * g0 * w / dev2(s)
            } else {
                1.0
            }
        };
        let work = |s: &[f64; 4], e: &[f64; 3]| s[0] * e[0] + s[1] * e[1] + 2.0 * s[2] * e[2];
        let de = [0, 1, 2].map(|k| state_new[k] - self.state[k]);
        let base_work = state_new[3] - self.state[3] - work(&self.s_iso, &de);
        let (k_old, k_new) = (kappa(&self.s_iso, self.state[3]), kappa(&s_new, state_new[3]));
        let e_inf = l.prony().relaxed_fraction();
        let (mut total, mut stored, mut dissipation) = (s_new.map(|v| e_inf * v), e_inf * state_new[3], 0.0);
        for ((term, &tau), q) in l.prony().terms().iter().zip(l.relaxation_times()).zip(&mut self.q) {
            let (e, xi) = (term.fraction, dt / tau);
            let gamma = if xi < 1e-8 {
                1.0 - 0.5 * xi
            } else {
                -(-xi).exp_m1() / xi
            };
            let ramp = if xi < 1e-3 {
                0.5 - xi / 6.0 + xi * xi / 24.0
            } else {
                (xi + (-xi).exp_m1()) / (xi * xi)
            };
            let q_new: [f64; 4] = std::array::from_fn(|k| (-xi).exp() * q[k] + e * gamma * (s_new[k] - self.s_iso[k]));
            let g_i = e * g0;
            let (w_old, w_new) = (k_old * dev2(q) / (4.0 * g_i), k_new * dev2(&q_new) / (4.0 * g_i));
            dissipation += gamma * work(q, &de) + 2.0 * e * ramp * base_work - (w_new - w_old);
            stored += w_new;
            total.iter_mut().zip(&q_new).for_each(|(t, q)| *t += q);
            *q = q_new;
        }
        (self.s_iso, self.state) = (s_new, state_new);
        (
            f * Matrix2::new(total[0], total[2], total[2], total[1]),
            stored,
            dissipation,
        )
    }
}

/// Branches that relax within a step (`Δt ≥ 746 τ`, decay exactly 0) are summed through the
/// spectrum's moments and not stored (`material::instant_branches`): on 40 terms over 24 decades
/// along a path whose time step jumps between 0, 1e−9 and 1e6 s (0 to 25 branches instant at a
/// step, branches turning instant and back), the stress, the stored energy and the dissipation
/// are the branch-by-branch update's to 1e−12, from the energy pass and from a stress-only pass
/// on a history refolded for the next time step, the terms given out of `τ`'s order; the
/// history written is the same bits in a stale buffer as in a fresh one.
#[test]
fn instant_branches_are_the_branch_by_branch_update() {
    // Out of τ's order, which the law sorts its branches into.
    let mut terms = spectrum(40, 24.0);
    terms.reverse();
    terms.swap(3, 29);
    let mut l = law(&terms, 2e3);
    let dts = [1e-9, 1.0, 1e-6, 1e3, 0.0, 1e-3, 1e6, 1e-9, 10.0, 10.0, 1e-4, 1e2];
    let mut reference = BranchByBranch {
        q: vec![[0.0; 4]; 40],
        s_iso: [0.0; 4],
        state: [0.0; 4],
    };
    let (mut h, mut hn) = (vec![0.0; l.history_len()], vec![0.0; l.history_len()]);
    l.init_history(&mut h);
    l.init_history(&mut hn);
    for (k, &dt) in dts.iter().enumerate() {
        let t = 0.3 * (k as f64 + 1.0).sin();
        let f = Matrix2::new(1.0 + 0.4 * t, 0.5 * t.cos(), -0.1 * t, 1.0 / (1.0 + 0.4 * t) + 0.05);
        let (p, stored, dissipation) = reference.step(&l, &f, dt);
        l.prepare_time_step(dt);
        // A stress-only pass from the history refolded for this step.
        let mut refolded = h.clone();
        l.fold_history(dt, &mut refolded);
        let mut scratch = hn.clone();
        let fast = l.isochoric_stress(&f, dt, &refolded, &mut scratch).unwrap();
        let full = l.isochoric(&f, dt, &h, &mut hn).unwrap();
        // The same state whichever buffer it is written into (the instant slots held at zero).
        let mut fresh = vec![0.0; l.history_len()];
        l.init_history(&mut fresh);
        l.isochoric(&f, dt, &h, &mut fresh).unwrap();
        assert_eq!(
            hn, fresh,
            "step {k}, dt {dt}: the history depends on the buffer written into"
        );
        let scale = p.abs().max();
        for (name, got) in [("energy pass", full.stress), ("stress-only pass", fast.stress)] {
            assert!(
                (got - p).abs().max() <= 1e-12 * scale,
                "step {k}, dt {dt}: {name} {got} against {p}"
            );
        }
        assert!(
            (full.stored_energy - stored).abs() <= 1e-12 * stored.abs(),
            "step {k}: stored"
        );
        assert!(
            (full.dissipation - dissipation).abs() <= 1e-12 * stored.abs().max(dissipation.abs()),
            "step {k}, dt {dt}: dissipation {} against {dissipation}",
            full.dissipation
        );
        std::mem::swap(&mut h, &mut hn);
    }
}

/// Stress power `P : ΔF` over the steps `from..to` (trapezoid) and the dissipation booked there.
fn stress_work(fs: &[Matrix2<f64>], out: &[fe_core::IsochoricResponse], from: usize, to: usize) -> (f64, f64) {
    let mut work = 0.0;
    let mut dissipated = 0.0;
    for k in from..to {
        work += 0.5 * ((out[k - 1].stress + out[k].stress).component_mul(&(fs[k] - fs[k - 1]))).sum();
        dissipated += out[k].dissipation;
    }
    (work, dissipated)
}

/// At finite strain a closed strain cycle loses its loop area `∮ P : dF`, whatever the branch
/// energy measure: the booked dissipation of a steady cycle of combined shear and extension
/// (amplitudes up to 60 %) is that area to O(Δt²), one term and 40 terms. (The small-strain rate
/// integral `|dev Q|²/(2 G τ)` of DESIGN §2, booked before, overshoots it by 0.013 % at 1 %,
/// 10 % (one term) and 14 % (40 terms) at 30 %, 50 % and 70 % at 60 % amplitude.)
#[test]
fn finite_strain_cycle_dissipates_its_loop_area() {
    for terms in [
        vec![PronyTerm {
            fraction: 0.8,
            tau_s: 1.0,
        }],
        // 40 terms at 1e−8…1 s: all steady after six 2π-s cycles.
        spectrum(40, 8.0)
            .iter()
            .map(|t| PronyTerm {
                tau_s: t.tau_s * 1e4,
                ..*t
            })
            .collect(),
    ] {
        let l = law(&terms, 1e9);
        for g0 in [0.01, 0.3, 0.6] {
            let (steps, cycles) = (400, 6);
            let dt = TAU / steps as f64;
            let fs: Vec<Matrix2<f64>> = (0..=steps * cycles)
                .map(|k| {
                    let g = g0 * (dt * k as f64).sin();
                    Matrix2::new(1.0 + 0.5 * g, g, 0.0, 1.0 / (1.0 + 0.5 * g))
                })
                .collect();
            let (out, _) = drive(&l, &fs, dt);
            let (area, dissipated) = stress_work(&fs, &out, steps * (cycles - 1) + 1, steps * cycles + 1);
            assert!(area > 0.0, "{} terms, γ0 = {g0}: loop area {area:e}", terms.len());
            assert!(
                (dissipated / area - 1.0).abs() < 1e-4,
                "{} terms, γ0 = {g0}: dissipated {dissipated:e} vs loop area {area:e}",
                terms.len()
            );
        }
    }
}

/// A load applied instantly stores exactly the instantaneous energy `W_iso` and dissipates
/// nothing; held, the branches relax and dissipate `(1 − e∞) W_iso`, leaving `e∞ W_iso` stored.
#[test]
fn instantaneous_load_stores_the_base_energy_and_relaxation_releases_the_branch_part() {
    let terms = spectrum(10, 6.0);
    let l = law(&terms, 1e4);
    let e_inf = l.prony().relaxed_fraction();
    for f in [
        Matrix2::new(1.0, 0.5, 0.0, 1.0),
        Matrix2::new(0.5, 0.0, 0.0, 1.0),
        Matrix2::new(1.3, 0.2, -0.1, 0.8),
    ] {
        let w = MooneyRivlin::new(8.0, 2.0, 1e4)
            .unwrap()
            .response(&f)
            .unwrap()
            .stored_energy;
        let (jump, h) = drive(&l, &[f], 0.0);
        assert!(
            (jump[0].stored_energy / w - 1.0).abs() < 1e-12,
            "{} vs {w}",
            jump[0].stored_energy
        );
        assert!(jump[0].dissipation.abs() < 1e-12 * w);
        let mut hn = h.clone();
        let mut hold = h;
        let mut dissipated = 0.0;
        let mut stored = 0.0;
        for dt in [1e-12, 1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e12] {
            let r = l.isochoric(&f, dt, &hold, &mut hn).unwrap();
            std::mem::swap(&mut hold, &mut hn);
            assert!(r.dissipation >= 0.0);
            dissipated += r.dissipation;
            stored = r.stored_energy;
        }
        assert!((stored / (e_inf * w) - 1.0).abs() < 1e-9);
        assert!(
            (dissipated / ((1.0 - e_inf) * w) - 1.0).abs() < 1e-9,
            "{dissipated} vs {}",
            (1.0 - e_inf) * w
        );
    }
}
