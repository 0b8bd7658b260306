//! The Prony band fold (`material::band`): the folded law answers a strain history inside the
//! band as the full one does, to the bound the fold's margin sets, and folds nothing it
//! should keep.

use material::band::{band_error, fold_to_band};
use material::prony::PronyTerm;
use material::spec::{BaseSpec, MaterialSpec};
use nalgebra::Matrix2;
use std::f64::consts::TAU;

/// 40 terms over 24 decades from 1e-12 s, fractions summing to 0.95 (e∞ = 0.05), on a
/// Mooney-Rivlin base.
fn forty_terms() -> MaterialSpec {
    MaterialSpec::Viscoelastic {
        base: BaseSpec::MooneyRivlin {
            c10_mpa: 400.0,
            c01_mpa: 25.0,
            bulk_mpa: 2000.0,
        },
        prony: (0..40)
            .map(|i| PronyTerm {
                fraction: 0.95 / 40.0,
                tau_s: 1e-12 * 10f64.powf(24.0 * i as f64 / 39.0),
            })
            .collect(),
        shift: None,
    }
}

/// σ12 and the dissipation of each step of sinusoidal shear of amplitude `gamma0` at `omega`
/// (rad/s), `steps` steps a cycle, `cycles` cycles.
fn shear_run(spec: &MaterialSpec, gamma0: f64, omega: f64, steps: usize, cycles: usize) -> Vec<(f64, f64)> {
    let law = spec.build(25.0, None).unwrap();
    let dt = TAU / omega / steps as f64;
    let mut h = vec![0.0; law.history_len()];
    law.init_history(&mut h);
    let mut hn = h.clone();
    (1..=steps * cycles)
        .map(|k| {
            let f = Matrix2::new(1.0, gamma0 * (omega * dt * k as f64).sin(), 0.0, 1.0);
            let r = law.isochoric(&f, dt, &h, &mut hn).unwrap();
            std::mem::swap(&mut h, &mut hn);
            (r.stress[(0, 1)], r.dissipation)
        })
        .collect()
}

#[test]
fn the_band_fold_keeps_the_response_inside_the_band() {
    let full = forty_terms();
    let (omega, steps, cycles) = (100.0, 64, 3);
    let dt = TAU / omega / steps as f64;
    let duration = dt * (steps * cycles) as f64;
    let series = full.linear_viscoelastic(None).unwrap().prony;
    let mut errors = Vec::new();
    for margin in [10.0, 1000.0] {
        let (shortest, longest) = (dt / margin, duration * margin);
        let (folded, fold) = fold_to_band(&full, 25.0, shortest, longest).unwrap();
        assert_eq!(fold.kept + fold.relaxed + fold.glassy, 40);
        assert!(fold.relaxed >= 8 && fold.glassy >= 8 && fold.kept < 20, "{fold:?}");
        // The base lost exactly the relaxed fractions.
        assert!((fold.base_scale - (1.0 - 0.95 / 40.0 * fold.relaxed as f64)).abs() < 1e-14);
        // Small strain: a folded term changes g*(ω) by at most e_i min(ωτ_i, 1/(ωτ_i))
        // (module docs); their sum over the band's worst frequency, relative to |g*| there,
        // bounds the fold's error.
        let gone: Vec<&PronyTerm> = series
            .terms()
            .iter()
            .filter(|t| t.tau_s < shortest || t.tau_s > longest)
            .collect();
        let change = |w: f64| {
            gone.iter()
                .map(|t| t.fraction * (w * t.tau_s).min(1.0 / (w * t.tau_s)))
                .sum::<f64>()
        };
        let bound = (0..=64)
            .map(|k| {
                let w = (1.0 / duration) * (duration / dt).powf(k as f64 / 64.0);
                let (re, im) = series.complex_modulus(w, 1.0);
                change(w) / re.hypot(im)
            })
            .fold(0.0, f64::max);
        let err = band_error(&full, &folded, 25.0, 1.0 / duration, 1.0 / dt).unwrap();
        assert!(err <= bound, "margin {margin}: |Δg*|/|g*| {err:e} > {bound:e}");
        // Finite strain (γ = 0.3): the stress within the small-strain bound, and a cycle's
        // dissipation within the loss bound at the test frequency.
        let loss_bound = change(omega) / series.complex_modulus(omega, 1.0).1;
        let a = shear_run(&full, 0.3, omega, steps, cycles);
        let b = shear_run(&folded, 0.3, omega, steps, cycles);
        let peak = a.iter().map(|x| x.0.abs()).fold(0.0, f64::max);
        let stress_err = a.iter().zip(&b).map(|(x, y)| (x.0 - y.0).abs()).fold(0.0, f64::max) / peak;
        let last = |r: &[(f64, f64)]| r[steps * (cycles - 1)..].iter().map(|x| x.1).sum::<f64>();
        let diss_err = (last(&b) / last(&a) - 1.0).abs();
        eprintln!(
            "margin {margin}: {fold:?}, g* {err:.2e} (bound {bound:.2e}), stress {stress_err:.2e}, dissipation {diss_err:.2e} (bound {loss_bound:.2e})"
        );
        assert!(stress_err < bound, "margin {margin}: stress {stress_err:e} ≥ {bound:e}");
        assert!(
            diss_err < loss_bound,
            "margin {margin}: dissipation {diss_err:e} ≥ {loss_bound:e}"
        );
        errors.push((err, stress_err, diss_err));
    }
    // The errors fall at least as fast as the margin grows (first order in 1/margin), and
    // the wide margin (the `Accurate` preset's) is below 1e-4.
    let (wide, narrow) = (errors[1], errors[0]);
    for (w, n) in [(wide.0, narrow.0), (wide.1, narrow.1), (wide.2, narrow.2)] {
        assert!(w < n / 100.0 && w < 1e-4, "{w:e} against {n:e}");
    }
}

#[test]
fn the_band_fold_leaves_what_it_must_keep() {
    let full = forty_terms();
    // An unbounded band folds nothing.
    let (same, fold) = fold_to_band(&full, 25.0, 0.0, f64::INFINITY).unwrap();
    assert_eq!(same, full);
    assert_eq!((fold.kept, fold.relaxed, fold.glassy), (40, 0, 0));
    // A band above every term with no relaxed part left (e∞ = 0) would leave no modulus:
    // nothing is folded.
    let MaterialSpec::Viscoelastic { base, prony, shift } = full.clone() else {
        unreachable!()
    };
    let all: Vec<PronyTerm> = prony
        .iter()
        .map(|t| PronyTerm {
            fraction: 1.0 / 40.0,
            ..*t
        })
        .collect();
    let no_relaxed = MaterialSpec::Viscoelastic {
        base,
        prony: all,
        shift,
    };
    let (kept, fold) = fold_to_band(&no_relaxed, 25.0, 1e20, 1e30).unwrap();
    assert_eq!(kept, no_relaxed);
    assert_eq!((fold.kept, fold.base_scale), (40, 1.0));
    // An elastic law is returned as it is.
    let elastic = MaterialSpec::NeoHooke {
        c10_mpa: 1.0,
        bulk_mpa: 100.0,
    };
    assert_eq!(fold_to_band(&elastic, 25.0, 1.0, 2.0).unwrap().0, elastic);
}
