//! Finite-difference check of a law's tangent: `max |A − ΔP/ΔF| / max |A|` with central
//! differences of step `h` on each component of `F` (history frozen at the same old state).

use fe_core::Constitutive;
use nalgebra::Matrix2;

/// Largest relative deviation between the analytic tangent at `f` and central differences.
pub fn tangent_check(law: &dyn Constitutive, f: &Matrix2<f64>, dt: f64, h: f64) -> f64 {
    let n = law.history_len();
    let mut old = vec![0.0; n];
    law.init_history(&mut old);
    tangent_check_from(law, f, dt, h, &old)
}

/// As [`tangent_check`], from the history `old`.
pub fn tangent_check_from(law: &dyn Constitutive, f: &Matrix2<f64>, dt: f64, h: f64, old: &[f64]) -> f64 {
    let mut new = vec![0.0; old.len()];
    let Ok(base) = law.isochoric(f, dt, old, &mut new) else {
        return f64::INFINITY;
    };
    let scale = base.tangent.abs().max().max(1e-300);
    let mut worst: f64 = 0.0;
    for k in 0..4 {
        let (i, j) = (k / 2, k % 2);
        let (mut fp, mut fm) = (*f, *f);
        fp[(i, j)] += h;
        fm[(i, j)] -= h;
        let (Ok(p), Ok(m)) = (
            law.isochoric(&fp, dt, old, &mut new),
            law.isochoric(&fm, dt, old, &mut new),
        ) else {
            return f64::INFINITY;
        };
        for r in 0..4 {
            let (a, b) = (r / 2, r % 2);
            let fd = (p.stress[(a, b)] - m.stress[(a, b)]) / (2.0 * h);
            worst = worst.max((fd - base.tangent[(r, k)]).abs() / scale);
        }
    }
    worst
}
