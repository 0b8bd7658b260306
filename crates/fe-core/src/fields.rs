//! Element fields of a committed state for output (ParaView files, reports): the Cauchy
//! stress, the hydrostatic pressure and the von Mises stress of each element, and the viscous
//! dissipation per element of the last energy evaluation.
//!
//! The stress is the law's response at the committed displacements and history with a zero
//! time step (no branch relaxes, `ΔS_iso = 0`: exactly the committed stress), averaged over
//! the four Gauss points with their weights `det J0`. At finite strain `σ = P Fᵀ / det F`.

use nalgebra::{Matrix2, SVector};

use crate::constitutive::Kinematics;
use crate::element::{dilatation, Volumetric};
use crate::error::FeError;
use crate::model::CellModel;
use crate::state::CellState;

/// Stress measures of one element (averaged over its Gauss points), MPa.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementStress {
    /// Cauchy stress σxx, σyy, σxy, σzz (plane strain), MPa.
    pub cauchy: [f64; 4],
    /// Hydrostatic pressure `p = −tr σ / 3` (positive in compression), MPa.
    pub pressure: f64,
    /// von Mises stress `√(3/2 s:s)`, `s = σ + p I`, MPa.
    pub von_mises: f64,
}

impl ElementStress {
    fn from_cauchy(cauchy: [f64; 4]) -> Self {
        let [xx, yy, xy, zz] = cauchy;
        let pressure = -(xx + yy + zz) / 3.0;
        let (sx, sy, sz) = (xx + pressure, yy + pressure, zz + pressure);
        let von_mises = (1.5 * (sx * sx + sy * sy + sz * sz + 2.0 * xy * xy)).sqrt();
        Self {
            cauchy,
            pressure,
            von_mises,
        }
    }
}

impl CellModel {
    /// The stress of every element in the committed configuration of `state`.
    ///
    /// The in-plane isochoric Cauchy stress comes from the law; its out-of-plane component is
    /// taken as `−(σxx + σyy)` of that part (exact for a hyperelastic isochoric stress, which
    /// is deviatoric; the branch stresses of a viscoelastic law are deviatoric to first order
    /// in the strain). The volumetric part `U'(J)` is the element's mean-dilatation pressure
    /// (or the Gauss points' `U'(det F)` under [`Volumetric::Full`]), so that the pressure is
    /// `−U'` exactly.
    pub fn element_stresses(&self, state: &CellState) -> Result<Vec<ElementStress>, FeError> {
        let slot = state.history_slot;
        let hl = self.law.history_len();
        let small = self.law.kinematics() == Kinematics::Small;
        let mut scratch = vec![0.0; hl];
        let mut out = Vec::with_capacity(self.geometry.len());
        for (e, sc) in self.element_scatter.iter().enumerate() {
            let geometry = self.geometry.of(e);
            let ul = crate::assembly::element_unknowns(&self.plan, sc, e, &state.u);
            let uv = SVector::<f64, 8>::from_column_slice(&ul);
            let history = &state.history_committed[e * slot..e * slot + slot];
            let (mut iso, mut vol, mut weight) = (Matrix2::zeros(), 0.0, 0.0);
            for gp in 0..4 {
                let h = geometry.displacement_gradient(gp, &ul);
                let f = Matrix2::new(1.0 + h[0], h[1], h[2], 1.0 + h[3]);
                let response = self
                    .law
                    .isochoric_stress(&f, 0.0, &history[gp * hl..(gp + 1) * hl], &mut scratch)
                    .map_err(|source| FeError::Constitutive {
                        element: e,
                        point: gp,
                        source,
                    })?;
                let sigma = if small {
                    response.stress
                } else {
                    response.stress * f.transpose() / f.determinant()
                };
                let w = geometry.det[gp];
                iso += w * sigma;
                if self.volumetric == Volumetric::Full {
                    let j = if small { 1.0 + h[0] + h[3] } else { f.determinant() };
                    vol += w * self.law.volumetric(j).pressure;
                }
                weight += w;
            }
            iso /= weight;
            let pressure = if self.volumetric == Volumetric::Full {
                vol / weight
            } else {
                let (theta, _, _) = dilatation(geometry, &ul, &uv, small);
                self.law.volumetric(theta).pressure
            };
            let (xx, yy) = (iso[(0, 0)], iso[(1, 1)]);
            let xy = 0.5 * (iso[(0, 1)] + iso[(1, 0)]);
            out.push(ElementStress::from_cauchy([
                xx + pressure,
                yy + pressure,
                xy,
                -(xx + yy) + pressure,
            ]));
        }
        Ok(out)
    }

    /// Starts recording the viscous dissipation of each element at every evaluation that
    /// computes energies ([`CellModel::element_dissipation`]).
    pub fn track_element_dissipation(&mut self) {
        if self.element_dissipation.is_none() {
            self.element_dissipation = Some(vec![0.0; self.mesh.elements.len()]);
        }
    }

    /// The viscous dissipation of each element (µm²·MPa per unit depth) in the last evaluation
    /// that computed energies — after a converged step, that step's — when
    /// [`CellModel::track_element_dissipation`] is on.
    pub fn element_dissipation(&self) -> Option<&[f64]> {
        self.element_dissipation.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A uniaxial plane-strain Cauchy stress: pressure and von Mises from their definitions.
    #[test]
    fn pressure_and_von_mises_of_a_known_stress() {
        // σxx = −3, σzz = −1 (plane strain, ν = 1/4 of a linear solid), σyy = σxy = 0.
        let s = ElementStress::from_cauchy([-3.0, 0.0, 0.0, -1.0]);
        assert!((s.pressure - 4.0 / 3.0).abs() < 1e-14);
        // s = (−5/3, 4/3, 1/3): 3/2 (25 + 16 + 1)/9 = 7.
        assert!((s.von_mises - 7f64.sqrt()).abs() < 1e-14);
        let shear = ElementStress::from_cauchy([0.0, 0.0, 2.0, 0.0]);
        assert!((shear.von_mises - 3f64.sqrt() * 2.0).abs() < 1e-14);
    }
}
