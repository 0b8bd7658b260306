//! Plane-strain invariants of `C = FᵀF` (with `F33 = 1`) and their derivatives with respect to
//! `vec F = (F11, F12, F21, F22)`:
//!
//! `I1 = |F|² + 1`, `I2 = |F|² + J²`, `J = det F`,
//! `∂I1/∂F = 2F`, `∂J/∂F = cof F`, `∂I2/∂F = 2F + 2J cof F`,
//! `∂²I1 = 2𝕀`, `∂²J` = the constant permutation matrix of the 2×2 determinant,
//! `∂²I2 = 2𝕀 + 2 cof ⊗ cof + 2J ∂²J`.
//!
//! A law written as `W(I1, I2, J)` then gets `P` and `A = ∂P/∂F` by the chain rule
//! ([`chain_rule`]).

use nalgebra::{Matrix2, Matrix4, Vector4};

/// Invariants and their first and second derivatives.
#[derive(Debug, Clone, Copy)]
pub struct Invariants {
    /// `I1`, `I2`, `J`.
    pub values: [f64; 3],
    /// First derivatives.
    pub first: [Vector4<f64>; 3],
    /// Second derivatives.
    pub second: [Matrix4<f64>; 3],
}

/// `vec F` in the order (11, 12, 21, 22).
pub fn vec_f(f: &Matrix2<f64>) -> Vector4<f64> {
    Vector4::new(f[(0, 0)], f[(0, 1)], f[(1, 0)], f[(1, 1)])
}

/// The constant `∂²J/∂F∂F` of `J = F11 F22 − F12 F21`.
pub fn det_hessian() -> Matrix4<f64> {
    let mut d = Matrix4::zeros();
    d[(0, 3)] = 1.0;
    d[(3, 0)] = 1.0;
    d[(1, 2)] = -1.0;
    d[(2, 1)] = -1.0;
    d
}

/// Invariants of the plane-strain `C` at `f`.
pub fn invariants(f: &Matrix2<f64>) -> Invariants {
    let fv = vec_f(f);
    let j = f.determinant();
    let cof = Vector4::new(f[(1, 1)], -f[(1, 0)], -f[(0, 1)], f[(0, 0)]);
    let n2 = fv.norm_squared();
    let id = Matrix4::identity();
    let dj2 = det_hessian();
    Invariants {
        values: [n2 + 1.0, n2 + j * j, j],
        first: [2.0 * fv, 2.0 * fv + 2.0 * j * cof, cof],
        second: [2.0 * id, 2.0 * id + 2.0 * cof * cof.transpose() + 2.0 * j * dj2, dj2],
    }
}

/// `P = Σ W_a ∂a`, `A = Σ W_a ∂²a + Σ W_ab ∂a ⊗ ∂b` for `W(I1, I2, J)` with gradient `dw` and
/// Hessian `ddw` (3×3, symmetric).
pub fn chain_rule(inv: &Invariants, dw: [f64; 3], ddw: [[f64; 3]; 3]) -> (Matrix2<f64>, Matrix4<f64>) {
    let mut p = Vector4::zeros();
    let mut a = Matrix4::zeros();
    for i in 0..3 {
        p += dw[i] * inv.first[i];
        a += dw[i] * inv.second[i];
        for (k, first_k) in inv.first.iter().enumerate() {
            if ddw[i][k] != 0.0 {
                a += ddw[i][k] * inv.first[i] * first_k.transpose();
            }
        }
    }
    (Matrix2::new(p[0], p[1], p[2], p[3]), a)
}
