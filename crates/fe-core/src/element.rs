//! Four-node plane-strain quadrilateral with mean dilatation (Q1P0) for near-incompressible
//! rubber.
//!
//! The element energy is (Simo, Taylor & Pister 1985, CMAME 51):
//!
//! `Π_e = Σ_gp w |J0| W_iso(F_gp) + V_e U(θ),  θ = a_e(x) / V_e`
//!
//! with `a_e` the current element area (exact for a bilinear quad: the shoelace formula, a
//! quadratic function of the nodal coordinates) and `V_e` its reference area. Because `θ` is a
//! function of the displacements, the residual and tangent are plain derivatives of one
//! potential and the tangent is symmetric:
//!
//! `r = Σ Bᵀ P w|J0| + U'(θ) ∂a/∂x`,
//! `K = Σ Bᵀ A B w|J0| + U''(θ)/V (∂a/∂x)(∂a/∂x)ᵀ + U'(θ) ∂²a/∂x²`.
//!
//! Under small kinematics `θ = 1 + (∂a/∂X · u)/V` (linear) and the last term drops.
//! [`Volumetric::Full`] evaluates `U(det F)` at every Gauss point instead: the plain
//! displacement Q4, which locks as ν → ½ (kept for the locking test).

use nalgebra::{Matrix2, Matrix4, SMatrix, SVector};

use crate::constitutive::{Constitutive, ConstitutiveError, Kinematics, VolumetricResponse};

/// How the volumetric energy is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Volumetric {
    /// One mean dilatation per element (Q1P0): locking-free.
    #[default]
    MeanDilatation,
    /// `U(det F)` at each of the 2×2 Gauss points: plain displacement Q4 (locks).
    Full,
}

/// Element residual (µm·MPa), tangent (MPa) and energies (µm²·MPa) for nodal displacements.
#[derive(Debug, Clone, Copy)]
pub struct ElementOutput {
    /// Internal force vector, local order (u0, v0, u1, v1, …).
    pub residual: SVector<f64, 8>,
    /// Tangent stiffness (symmetric).
    pub tangent: SMatrix<f64, 8, 8>,
    /// Stored energy of the element.
    pub stored_energy: f64,
    /// Viscous dissipation of the element in this step.
    pub dissipation: f64,
    /// Incremental potential of the element (see [`crate::IsochoricResponse::potential`]).
    pub potential: f64,
}

/// What an element evaluation computes besides the residual.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Request {
    /// The tangent stiffness (else left zero).
    pub tangent: bool,
    /// Stored energy and dissipation (else they may be left zero; the potential is always there).
    pub energies: bool,
}

/// A failed point evaluation with the integration point (4 = element-level volumetric part).
pub type PointFailure = (usize, ConstitutiveError);

const GAUSS: f64 = 0.577_350_269_189_625_8;
const XI: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const ETA: [f64; 4] = [-1.0, -1.0, 1.0, 1.0];

/// Shape-function gradients in the reference configuration at `(ξ, η)` and `det J0`.
fn reference_gradients(coords: &[[f64; 2]; 4], xi: f64, eta: f64) -> ([[f64; 2]; 4], f64) {
    let mut dn = [[0.0; 2]; 4];
    for a in 0..4 {
        dn[a] = [0.25 * XI[a] * (1.0 + ETA[a] * eta), 0.25 * ETA[a] * (1.0 + XI[a] * xi)];
    }
    let mut j = Matrix2::zeros();
    for a in 0..4 {
        for i in 0..2 {
            j[(i, 0)] += coords[a][i] * dn[a][0];
            j[(i, 1)] += coords[a][i] * dn[a][1];
        }
    }
    let det = j.determinant();
    let jinv = j.try_inverse().unwrap_or_else(Matrix2::zeros);
    let mut grad = [[0.0; 2]; 4];
    for a in 0..4 {
        // dN/dX_J = dN/dξ_k (J^-1)_{kJ}
        grad[a] = [
            dn[a][0] * jinv[(0, 0)] + dn[a][1] * jinv[(1, 0)],
            dn[a][0] * jinv[(0, 1)] + dn[a][1] * jinv[(1, 1)],
        ];
    }
    (grad, det)
}

/// Reference positions (µm) of the four Gauss points of the quad with nodes `coords`, in the
/// order the element evaluates them.
pub fn gauss_point_positions(coords: &[[f64; 2]; 4]) -> [[f64; 2]; 4] {
    std::array::from_fn(|gp| {
        let (xi, eta) = (GAUSS * XI[gp], GAUSS * ETA[gp]);
        let mut x = [0.0; 2];
        for a in 0..4 {
            let n = 0.25 * (1.0 + XI[a] * xi) * (1.0 + ETA[a] * eta);
            x[0] += n * coords[a][0];
            x[1] += n * coords[a][1];
        }
        x
    })
}

/// Gradient of the current area `a(x)` of the quad with respect to its nodal coordinates.
fn area_gradient(x: &[[f64; 2]; 4]) -> SVector<f64, 8> {
    let mut g = SVector::<f64, 8>::zeros();
    for a in 0..4 {
        let (next, prev) = ((a + 1) % 4, (a + 3) % 4);
        g[2 * a] = 0.5 * (x[next][1] - x[prev][1]);
        g[2 * a + 1] = 0.5 * (x[prev][0] - x[next][0]);
    }
    g
}

/// Adds `scale ∂²a/∂x²` to `k`: the (constant) Hessian of the quad area,
/// `∂²a/∂x_a∂y_b = ½(δ_{b,a+1} − δ_{b,a−1})` and its transpose (16 entries).
fn add_area_hessian(k: &mut SMatrix<f64, 8, 8>, scale: f64) {
    let half = 0.5 * scale;
    for a in 0..4 {
        let (x, next, prev) = (2 * a, 2 * ((a + 1) % 4) + 1, 2 * ((a + 3) % 4) + 1);
        k[(x, next)] += half;
        k[(next, x)] += half;
        k[(x, prev)] -= half;
        k[(prev, x)] -= half;
    }
}

fn shoelace(x: &[[f64; 2]; 4]) -> f64 {
    (0..4)
        .map(|a| 0.5 * (x[a][0] * x[(a + 1) % 4][1] - x[(a + 1) % 4][0] * x[a][1]))
        .sum()
}

/// Reference geometry of an element, computed once per mesh: the shape-function gradients and
/// `det J0` at the Gauss points, the reference area and its gradient.
///
/// The gradients stand for the `B` matrix that maps nodal displacements `(u0, v0, u1, …)` to
/// `vec(F − I)` in the order (11, 12, 21, 22): `B[2i + J][2a + i] = ∂N_a/∂X_J`, its other
/// entries zero: two nonzeros a column, which the kernel exploits (half of `Bᵀ A B`'s products).
#[derive(Debug, Clone, Copy)]
pub struct ElementGeometry {
    /// `∂N_a/∂X_J` at each Gauss point: `grad[gp][a][J]`, 1/µm.
    pub grad: [[[f64; 2]; 4]; 4],
    /// `det J0` (= Gauss weight × Jacobian; the 2×2 rule has unit weights).
    pub det: [f64; 4],
    /// Reference area V, µm².
    pub volume: f64,
    /// `∂a/∂x` at the reference configuration.
    pub area_gradient: SVector<f64, 8>,
    /// Reference coordinates of the corners, µm (relative to the first corner for a geometry
    /// shared by the elements of one shape, [`crate::shapes`]: everything computed from them
    /// is translation-invariant).
    pub coords: [[f64; 2]; 4],
}

impl ElementGeometry {
    /// Geometry of the quad with reference coordinates `coords`.
    pub fn new(coords: &[[f64; 2]; 4]) -> Self {
        let mut grad = [[[0.0; 2]; 4]; 4];
        let mut det = [0.0; 4];
        for gp in 0..4 {
            (grad[gp], det[gp]) = reference_gradients(coords, GAUSS * XI[gp], GAUSS * ETA[gp]);
        }
        Self {
            grad,
            det,
            volume: det.iter().sum(),
            area_gradient: area_gradient(coords),
            coords: *coords,
        }
    }

    /// `vec(F − I) = B u` (11, 12, 21, 22) at Gauss point `gp` for nodal displacements `u`.
    #[inline]
    pub fn displacement_gradient(&self, gp: usize, u: &[f64; 8]) -> [f64; 4] {
        let g = &self.grad[gp];
        let mut h = [0.0; 4];
        for (a, ga) in g.iter().enumerate() {
            for i in 0..2 {
                h[2 * i] += u[2 * a + i] * ga[0];
                h[2 * i + 1] += u[2 * a + i] * ga[1];
            }
        }
        h
    }

    /// The deformation gradient `F` at Gauss point `gp` for nodal displacements `u`.
    #[inline]
    pub fn deformation_gradient(&self, gp: usize, u: &[f64; 8]) -> Matrix2<f64> {
        let h = self.displacement_gradient(gp, u);
        Matrix2::new(1.0 + h[0], h[1], h[2], 1.0 + h[3])
    }

    /// Adds `w Bᵀ p` to `r` at Gauss point `gp` (`p` = vec P, 11, 12, 21, 22).
    #[inline]
    fn add_forces(&self, gp: usize, w: f64, p: &[f64; 4], r: &mut SVector<f64, 8>) {
        for (a, ga) in self.grad[gp].iter().enumerate() {
            for i in 0..2 {
                r[2 * a + i] += w * (ga[0] * p[2 * i] + ga[1] * p[2 * i + 1]);
            }
        }
    }

    /// Adds `w Bᵀ A B` to `k` at Gauss point `gp`: with `B`'s two nonzeros a column,
    /// `(A B)[r][2b + j] = Σ_L A[r][2j + L] ∂N_b/∂X_L`, then
    /// `K[2a + i][c] += Σ_J ∂N_a/∂X_J (A B)[2i + J][c]`.
    #[inline]
    fn add_stiffness(&self, gp: usize, w: f64, a: &Matrix4<f64>, k: &mut SMatrix<f64, 8, 8>) {
        let g = &self.grad[gp];
        let mut ab = [[0.0; 8]; 4];
        for (r, row) in ab.iter_mut().enumerate() {
            for (b, gb) in g.iter().enumerate() {
                for j in 0..2 {
                    row[2 * b + j] = w * (a[(r, 2 * j)] * gb[0] + a[(r, 2 * j + 1)] * gb[1]);
                }
            }
        }
        for c in 0..8 {
            for (a, ga) in g.iter().enumerate() {
                for i in 0..2 {
                    k[(2 * a + i, c)] += ga[0] * ab[2 * i][c] + ga[1] * ab[2 * i + 1][c];
                }
            }
        }
    }
}

/// Residual, tangent and energies of one element (computing its geometry on the fly).
///
/// `history_old`/`history_new` hold `4 · law.history_len()` values (one block per Gauss point).
/// `want_tangent = false` skips the tangent (left zero).
#[allow(clippy::too_many_arguments)]
pub fn q4_element(
    coords: &[[f64; 2]; 4],
    u: &[f64; 8],
    law: &dyn Constitutive,
    volumetric: Volumetric,
    dt: f64,
    history_old: &[f64],
    history_new: &mut [f64],
    want_tangent: bool,
) -> Result<ElementOutput, PointFailure> {
    q4_element_with(
        &ElementGeometry::new(coords),
        u,
        law,
        volumetric,
        dt,
        history_old,
        history_new,
        Request {
            tangent: want_tangent,
            energies: true,
        },
    )
}

/// Residual, tangent and energies of one element with precomputed geometry.
///
/// Phases: the four Gauss points ([`Evaluation::gauss_point`]: the isochoric part, plus
/// `U(det F)` under [`Volumetric::Full`]), the element's mean-dilatation volumetric part
/// ([`Evaluation::mean_dilatation`]), then symmetrisation and the finiteness check.
#[allow(clippy::too_many_arguments)]
pub fn q4_element_with(
    geometry: &ElementGeometry,
    u: &[f64; 8],
    law: &dyn Constitutive,
    volumetric: Volumetric,
    dt: f64,
    history_old: &[f64],
    history_new: &mut [f64],
    request: Request,
) -> Result<ElementOutput, PointFailure> {
    let hl = law.history_len();
    let small = law.kinematics() == Kinematics::Small;
    let eval = Evaluation {
        law,
        volumetric,
        dt,
        request,
        small,
    };
    let mut out = ElementOutput {
        residual: SVector::zeros(),
        tangent: SMatrix::zeros(),
        stored_energy: 0.0,
        dissipation: 0.0,
        potential: 0.0,
    };
    let uv = SVector::<f64, 8>::from_column_slice(u);
    for gp in 0..4 {
        let (ho, hn) = (
            &history_old[gp * hl..(gp + 1) * hl],
            &mut history_new[gp * hl..(gp + 1) * hl],
        );
        eval.gauss_point(&mut out, geometry, gp, u, ho, hn)?;
    }
    if volumetric == Volumetric::MeanDilatation {
        eval.mean_dilatation(&mut out, geometry, u, &uv)?;
    }
    finish(out, request.tangent)
}

/// What one element evaluation needs besides the geometry, the displacements and the history.
#[derive(Clone, Copy)]
struct Evaluation<'a> {
    law: &'a dyn Constitutive,
    volumetric: Volumetric,
    /// Time step, s.
    dt: f64,
    request: Request,
    /// Small kinematics (`θ`, `J` linear in the displacements).
    small: bool,
}

impl Evaluation<'_> {
    /// Adds Gauss point `gp` (unit weight, `det J0` µm²) to `out`: `∫ Bᵀ P` and `∫ Bᵀ A B`, with
    /// the point's `U(det F)` under [`Volumetric::Full`]; `ho`/`hn` are the point's history.
    #[inline]
    fn gauss_point(
        &self,
        out: &mut ElementOutput,
        geometry: &ElementGeometry,
        gp: usize,
        u: &[f64; 8],
        ho: &[f64],
        hn: &mut [f64],
    ) -> Result<(), PointFailure> {
        let h = geometry.displacement_gradient(gp, u);
        let f = Matrix2::new(1.0 + h[0], h[1], h[2], 1.0 + h[3]);
        let w = geometry.det[gp]; // Gauss weights are 1 for the 2×2 rule.
        let (mut p, mut a) = self.isochoric_point(out, &f, w, ho, hn).map_err(|e| (gp, e))?;
        if self.volumetric == Volumetric::Full {
            let (vol, dj, d2j) = self.volumetric_point(&SVector::from(h), &f).map_err(|e| (gp, e))?;
            out.stored_energy += w * vol.energy;
            out.potential += w * vol.energy;
            p += vol.pressure * dj;
            a += vol.stiffness * dj * dj.transpose() + vol.pressure * d2j;
        }
        geometry.add_forces(gp, w, &p.into(), &mut out.residual);
        if self.request.tangent {
            geometry.add_stiffness(gp, w, &a, &mut out.tangent);
        }
        Ok(())
    }

    /// The law's isochoric response at `F`: adds its energies (× `w`, µm²) to `out` and returns
    /// `vec P` (11, 12, 21, 22; MPa) and `A = ∂P/∂F` (MPa).
    #[inline]
    fn isochoric_point(
        &self,
        out: &mut ElementOutput,
        f: &Matrix2<f64>,
        w: f64,
        ho: &[f64],
        hn: &mut [f64],
    ) -> Result<(SVector<f64, 4>, Matrix4<f64>), ConstitutiveError> {
        let iso = if self.request.energies {
            self.law.isochoric(f, self.dt, ho, hn)
        } else {
            self.law.isochoric_stress(f, self.dt, ho, hn)
        }?;
        let p = SVector::<f64, 4>::new(
            iso.stress[(0, 0)],
            iso.stress[(0, 1)],
            iso.stress[(1, 0)],
            iso.stress[(1, 1)],
        );
        out.stored_energy += w * iso.stored_energy;
        out.dissipation += w * iso.dissipation;
        out.potential += w * iso.potential;
        Ok((p, iso.tangent))
    }

    /// `U(J)` at a Gauss point ([`Volumetric::Full`]) with `∂J/∂F` and `∂²J/∂F²`; `h = vec(F − I)`.
    #[inline]
    fn volumetric_point(
        &self,
        h: &SVector<f64, 4>,
        f: &Matrix2<f64>,
    ) -> Result<(VolumetricResponse, SVector<f64, 4>, Matrix4<f64>), ConstitutiveError> {
        let (j, dj, d2j) = jacobian_and_derivatives(h, f, self.small);
        if !self.small && j <= 0.0 {
            return Err(ConstitutiveError::InvertedElement { det_f: j });
        }
        Ok((self.law.volumetric(j), dj, d2j))
    }

    /// Adds the element's mean-dilatation part `V U(θ)` to `out`: residual `U'(θ) ∂a/∂x`,
    /// tangent `U''(θ)/V (∂a/∂x)(∂a/∂x)ᵀ + U'(θ) ∂²a/∂x²` (failure reported at point 4).
    #[inline]
    fn mean_dilatation(
        &self,
        out: &mut ElementOutput,
        geometry: &ElementGeometry,
        u: &[f64; 8],
        uv: &SVector<f64, 8>,
    ) -> Result<(), PointFailure> {
        let volume = geometry.volume;
        let (theta, grad, hess) = dilatation(geometry, u, uv, self.small);
        if !self.small && theta <= 0.0 {
            return Err((4, ConstitutiveError::InvertedElement { det_f: theta }));
        }
        let vol = self.law.volumetric(theta);
        out.stored_energy += volume * vol.energy;
        out.potential += volume * vol.energy;
        out.residual += vol.pressure * grad;
        if self.request.tangent {
            out.tangent += (vol.stiffness / volume) * grad * grad.transpose();
            if hess {
                add_area_hessian(&mut out.tangent, vol.pressure);
            }
        }
        Ok(())
    }
}

/// `J`, `∂J/∂F` and `∂²J/∂F²` (order 11, 12, 21, 22): `det F` at finite strain, `1 + tr(F − I)`
/// (second derivative zero) under small kinematics.
#[inline]
fn jacobian_and_derivatives(
    h: &SVector<f64, 4>,
    f: &Matrix2<f64>,
    small: bool,
) -> (f64, SVector<f64, 4>, Matrix4<f64>) {
    if small {
        (
            1.0 + h[0] + h[3],
            SVector::<f64, 4>::new(1.0, 0.0, 0.0, 1.0),
            Matrix4::zeros(),
        )
    } else {
        let mut d2 = Matrix4::zeros();
        d2[(0, 3)] = 1.0;
        d2[(3, 0)] = 1.0;
        d2[(1, 2)] = -1.0;
        d2[(2, 1)] = -1.0;
        (
            f.determinant(),
            SVector::<f64, 4>::new(f[(1, 1)], -f[(1, 0)], -f[(0, 1)], f[(0, 0)]),
            d2,
        )
    }
}

/// The mean dilatation `θ = a(x)/V`, its gradient `∂a/∂x` (µm) and whether the (constant)
/// area Hessian enters ([`add_area_hessian`]: at finite strain); under small kinematics
/// `θ = 1 + (∂a/∂X · u)/V`.
#[inline]
pub(crate) fn dilatation(
    geometry: &ElementGeometry,
    u: &[f64; 8],
    uv: &SVector<f64, 8>,
    small: bool,
) -> (f64, SVector<f64, 8>, bool) {
    let volume = geometry.volume;
    let reference_grad = geometry.area_gradient;
    if small {
        (1.0 + reference_grad.dot(uv) / volume, reference_grad, false)
    } else {
        let mut x = geometry.coords;
        for (n, xn) in x.iter_mut().enumerate() {
            xn[0] += u[2 * n];
            xn[1] += u[2 * n + 1];
        }
        (shoelace(&x) / volume, area_gradient(&x), true)
    }
}

/// Symmetrises the tangent (when computed) and rejects a non-finite residual.
#[inline]
fn finish(mut out: ElementOutput, want_tangent: bool) -> Result<ElementOutput, PointFailure> {
    if want_tangent {
        out.tangent = 0.5 * (out.tangent + out.tangent.transpose());
    }
    if !out.residual.iter().all(|v| v.is_finite()) {
        return Err((0, ConstitutiveError::Invalid("non-finite element force".into())));
    }
    Ok(out)
}

/// `∫ Bᵀ vec(P)` of one element at nodal displacements `u` for a symmetric in-plane second
/// Piola–Kirchhoff stress `stress(gp)` = (S11, S22, S12) given at each Gauss point:
/// `P = F S` at finite strain, `P = S` under small kinematics (µm·MPa). The nodal forces of a
/// stress that does not come from the law (the steady state's memory stress).
pub fn stress_forces(
    geometry: &ElementGeometry,
    u: &[f64; 8],
    small: bool,
    stress: impl Fn(usize) -> [f64; 3],
) -> SVector<f64, 8> {
    let mut forces = SVector::<f64, 8>::zeros();
    for gp in 0..4 {
        let [s11, s22, s12] = stress(gp);
        let s = Matrix2::new(s11, s12, s12, s22);
        let p = if small {
            s
        } else {
            geometry.deformation_gradient(gp, u) * s
        };
        let pv = [p[(0, 0)], p[(0, 1)], p[(1, 0)], p[(1, 1)]];
        geometry.add_forces(gp, geometry.det[gp], &pv, &mut forces);
    }
    forces
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constitutive::IsochoricResponse;

    /// The forces of the law's own stress `S = F⁻¹ P` are the element's isochoric residual
    /// (the law with no volumetric energy: K = 0, full integration).
    #[test]
    fn stress_forces_of_the_laws_stress_are_its_residual() {
        let law = TestNeoHooke { c10: 0.7, k: 0.0 };
        let coords = [[0.0, 0.0], [1.2, 0.1], [1.1, 0.9], [-0.1, 1.0]];
        let u = [0.03, -0.02, 0.05, 0.01, -0.04, 0.06, 0.02, -0.03];
        let geometry = ElementGeometry::new(&coords);
        let out = q4_element_with(
            &geometry,
            &u,
            &law,
            Volumetric::Full,
            0.0,
            &[],
            &mut [],
            Request {
                tangent: false,
                energies: false,
            },
        )
        .unwrap();
        let forces = stress_forces(&geometry, &u, false, |gp| {
            let f = geometry.deformation_gradient(gp, &u);
            let p = law.isochoric(&f, 0.0, &[], &mut []).unwrap().stress;
            let s = f.try_inverse().unwrap() * p;
            [s[(0, 0)], s[(1, 1)], 0.5 * (s[(0, 1)] + s[(1, 0)])]
        });
        let scale = out.residual.norm();
        assert!(scale > 1e-3);
        assert!(
            (forces - out.residual).norm() < 1e-12 * scale,
            "{forces} against {}",
            out.residual
        );
    }

    /// Compressible neo-Hookean test law in invariant form, Finite kinematics.
    struct TestNeoHooke {
        c10: f64,
        k: f64,
    }
    impl Constitutive for TestNeoHooke {
        fn name(&self) -> String {
            "test".into()
        }
        fn kinematics(&self) -> Kinematics {
            Kinematics::Finite
        }
        fn isochoric(
            &self,
            f: &Matrix2<f64>,
            _dt: f64,
            _o: &[f64],
            _n: &mut [f64],
        ) -> Result<IsochoricResponse, ConstitutiveError> {
            // W = c10 (J^{-2/3} (|F|² + 1) − 3)
            let j = f.determinant();
            let i1 = f.norm_squared() + 1.0;
            let fv = SVector::<f64, 4>::new(f[(0, 0)], f[(0, 1)], f[(1, 0)], f[(1, 1)]);
            let cof = SVector::<f64, 4>::new(f[(1, 1)], -f[(1, 0)], -f[(0, 1)], f[(0, 0)]);
            let jm = j.powf(-2.0 / 3.0);
            // dW/dF = c10 (jm 2F − 2/3 jm i1 /J cof)
            let p = self.c10 * (2.0 * jm * fv - (2.0 / 3.0) * jm * i1 / j * cof);
            let mut d2j = Matrix4::zeros();
            d2j[(0, 3)] = 1.0;
            d2j[(3, 0)] = 1.0;
            d2j[(1, 2)] = -1.0;
            d2j[(2, 1)] = -1.0;
            let djm = -2.0 / 3.0 * jm / j; // d jm / dJ
            let a = self.c10
                * (2.0 * jm * Matrix4::identity() + 2.0 * djm * (fv * cof.transpose() + cof * fv.transpose())
                    - (2.0 / 3.0) * i1 * (djm / j - jm / (j * j)) * cof * cof.transpose()
                    - (2.0 / 3.0) * jm * i1 / j * d2j);
            Ok(IsochoricResponse::elastic(
                Matrix2::new(p[0], p[1], p[2], p[3]),
                a,
                self.c10 * (jm * i1 - 3.0),
            ))
        }
        fn volumetric(&self, j: f64) -> VolumetricResponse {
            VolumetricResponse {
                energy: 0.5 * self.k * (j - 1.0).powi(2),
                pressure: self.k * (j - 1.0),
                stiffness: self.k,
            }
        }
        fn instantaneous_shear_modulus(&self) -> f64 {
            2.0 * self.c10
        }
        fn bulk_modulus(&self) -> f64 {
            self.k
        }
    }

    fn element_energy(
        coords: &[[f64; 2]; 4],
        u: &[f64; 8],
        law: &dyn Constitutive,
        v: Volumetric,
    ) -> (f64, ElementOutput) {
        let out = q4_element(coords, u, law, v, 0.0, &[], &mut [], true).unwrap();
        (out.stored_energy, out)
    }

    #[test]
    fn element_residual_and_tangent_are_derivatives_of_its_energy() {
        let law = TestNeoHooke { c10: 0.5, k: 200.0 };
        let coords = [[0.0, 0.0], [1.2, 0.1], [1.1, 0.9], [-0.1, 1.0]];
        let u = [0.01, -0.02, 0.05, 0.03, -0.04, 0.06, 0.02, -0.03];
        for v in [Volumetric::MeanDilatation, Volumetric::Full] {
            let (_, out) = element_energy(&coords, &u, &law, v);
            let eps = 1e-6;
            for k in 0..8 {
                let (mut up, mut um) = (u, u);
                up[k] += eps;
                um[k] -= eps;
                let (ep, op) = element_energy(&coords, &up, &law, v);
                let (em, om) = element_energy(&coords, &um, &law, v);
                let fd_r = (ep - em) / (2.0 * eps);
                assert!(
                    (fd_r - out.residual[k]).abs() < 1e-6 * (1.0 + out.residual[k].abs()),
                    "{v:?} r[{k}]"
                );
                for l in 0..8 {
                    let fd_k = (op.residual[l] - om.residual[l]) / (2.0 * eps);
                    let scale = out.tangent.abs().max();
                    assert!((fd_k - out.tangent[(l, k)]).abs() < 1e-6 * scale, "{v:?} K[{l},{k}]");
                }
            }
        }
    }

    #[test]
    fn rigid_rotation_gives_no_force() {
        let law = TestNeoHooke { c10: 0.5, k: 1e3 };
        let coords = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let mut u = [0.0; 8];
        for a in 0..4 {
            let [x, y] = coords[a];
            u[2 * a] = c * x - s * y - x + 0.7;
            u[2 * a + 1] = s * x + c * y - y - 0.2;
        }
        let out = q4_element(&coords, &u, &law, Volumetric::MeanDilatation, 0.0, &[], &mut [], false).unwrap();
        assert!(out.residual.norm() < 1e-12, "{}", out.residual.norm());
    }

    #[test]
    fn inverted_element_is_an_error() {
        let law = TestNeoHooke { c10: 0.5, k: 1e3 };
        let coords = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let u = [0.0, 0.0, 0.0, 0.0, 0.0, -2.0, 0.0, -2.0];
        assert!(q4_element(&coords, &u, &law, Volumetric::MeanDilatation, 0.0, &[], &mut [], false).is_err());
    }
}
