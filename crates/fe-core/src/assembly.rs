//! Global assembly of the element kernels: every element's residual and tangent at the trial
//! displacements, computed in parallel and scattered in element order (so that the sums, and
//! the results, do not depend on the thread count).

use rayon::prelude::*;

use crate::element::{q4_element_with, stress_forces, ElementOutput, Request};
use crate::error::FeError;
use crate::model::{CellModel, Evaluation};
use crate::sparse::CscMatrix;
use crate::state::CellState;

impl CellModel {
    /// Adds every element's residual (and tangent) at `u` after a time step `dt` (s) from the
    /// committed history of `state` into `residual` (`tangent`), writing the trial history;
    /// returns the elements' energies and potential. With `per_element`, each element's
    /// dissipation is written there too.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble_elements(
        &self,
        state: &mut CellState,
        dt: f64,
        u: &[f64],
        residual: &mut [f64],
        mut tangent: Option<&mut CscMatrix>,
        energies: bool,
        mut per_element: Option<&mut [f64]>,
    ) -> Result<Evaluation, FeError> {
        let request = Request {
            tangent: tangent.is_some(),
            energies,
        };
        let slot = state.history_slot;
        debug_assert_eq!(
            state.history_committed.len(),
            slot * self.geometry.len(),
            "a state of another model"
        );
        let hl = self.history_len;
        let (law, vol) = (self.law.as_ref(), self.volumetric);
        let outputs: Vec<Result<ElementOutput, FeError>> = self
            .geometry
            .par_iter()
            .zip(self.element_scatter.par_iter())
            .zip(state.history_committed.par_chunks_mut(slot))
            .zip(state.history_trial.par_chunks_mut(slot))
            .enumerate()
            .map(|(e, (((el, sc), h_old), h_new))| {
                if !energies && hl > 0 {
                    h_old[..hl].chunks_mut(hl / 4).for_each(|h| law.fold_history(dt, h));
                }
                let mut ul = [0.0; 8];
                sc.gather(u, &mut ul);
                q4_element_with(el, &ul, law, vol, dt, &h_old[..hl], &mut h_new[..hl], request).map_err(
                    |(point, source)| FeError::Constitutive {
                        element: e,
                        point,
                        source,
                    },
                )
            })
            .collect();
        let mut eval = Evaluation {
            has_energies: energies || self.history_len == 0,
            ..Evaluation::default()
        };
        for (e, (out, sc)) in outputs.into_iter().zip(&self.element_scatter).enumerate() {
            let out = out?;
            if let Some(d) = per_element.as_deref_mut() {
                d[e] = out.dissipation;
            }
            eval.stored_energy += out.stored_energy;
            eval.potential += out.potential;
            eval.potential_scale += out.potential.abs();
            eval.dissipation += out.dissipation;
            // The element tangent is exactly symmetric (element::finish), so its column-major
            // storage reads as the row-major slice `Scatter::add` takes.
            sc.add(
                out.residual.as_slice(),
                Some(out.tangent.as_slice()),
                residual,
                tangent.as_deref_mut(),
            );
        }
        Ok(eval)
    }

    /// Adds `scale ∫ Bᵀ vec(P)` of the symmetric in-plane stress `stress(element, gp)` =
    /// (S11, S22, S12) over every element at displacements `u` (`P = F S`, or `S` under small
    /// kinematics) to `residual`: computed in parallel and scattered in element order.
    pub(crate) fn add_stress_forces(
        &self,
        u: &[f64],
        stress: &(dyn Fn(usize, usize) -> [f64; 3] + Sync),
        scale: f64,
        residual: &mut [f64],
    ) {
        let small = self.law.kinematics() == crate::constitutive::Kinematics::Small;
        let forces: Vec<[f64; 8]> = self
            .geometry
            .par_iter()
            .zip(self.element_scatter.par_iter())
            .enumerate()
            .map(|(e, (el, sc))| {
                let mut ul = [0.0; 8];
                sc.gather(u, &mut ul);
                let f = stress_forces(el, &ul, small, |gp| stress(e, gp));
                std::array::from_fn(|i| scale * f[i])
            })
            .collect();
        for (f, sc) in forces.iter().zip(&self.element_scatter) {
            sc.add(f, None, residual, None);
        }
    }
}
