//! Global assembly of the element kernels: every element's residual and tangent at the trial
//! displacements, computed in parallel and scattered in element order (so that the sums, and
//! the results, do not depend on the thread count).

use rayon::prelude::*;

use crate::assembly_plan::{AssemblyPlan, BLOCK};
use crate::element::{q4_element_with, stress_forces, Request};
use crate::error::FeError;
use crate::model::{CellModel, Evaluation};
use crate::prefetch::HistoryAhead;
use crate::scatter::Scatter;
use crate::sparse::CscMatrix;
use crate::state::CellState;

impl CellModel {
    /// Adds every element's residual (and tangent) at `u` after a time step `dt` (s) from the
    /// committed history of `state` into `residual` (`tangent`), writing the trial history;
    /// returns the elements' energies and potential. With `per_element`, each element's
    /// dissipation is written there too.
    ///
    /// The kernels write their blocks in parallel and every global entry sums its blocks'
    /// values in element order ([`crate::assembly_plan`]); an element that cannot be evaluated
    /// is reported by its lowest index, whatever the thread count.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble_elements(
        &mut self,
        state: &mut CellState,
        dt: f64,
        u: &[f64],
        residual: &mut [f64],
        tangent: Option<&mut CscMatrix>,
        energies: bool,
        per_element: Option<&mut [f64]>,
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
        let (plan, scatters) = (&self.plan, &self.element_scatter);
        let n_elements = self.geometry.len();
        let blocks = &mut self.blocks[..n_elements * BLOCK];
        let shapes = &self.geometry;
        // The next element's points, for the prefetch of what every pass reads of them.
        let ahead = HistoryAhead::of(state, hl);
        let failure = scatters
            .par_iter()
            .zip(state.history_committed.par_chunks_mut(slot))
            .zip(state.history_trial.par_chunks_mut(slot))
            .zip(blocks.par_chunks_mut(BLOCK))
            .zip(self.element_energies.par_iter_mut())
            .enumerate()
            .map(|(e, ((((sc, h_old), h_new), block), energy))| {
                let el = shapes.of(e);
                ahead.prefetch(e + 1);
                if !energies && hl > 0 {
                    h_old[..hl].chunks_mut(hl / 4).for_each(|h| law.fold_history(dt, h));
                }
                let ul = element_unknowns(plan, sc, e, u);
                match q4_element_with(el, &ul, law, vol, dt, &h_old[..hl], &mut h_new[..hl], request) {
                    Ok(out) => {
                        block[..8].copy_from_slice(out.residual.as_slice());
                        if request.tangent {
                            // The element tangent is exactly symmetric (element::finish), so its
                            // column-major storage reads as the row-major block.
                            block[8..].copy_from_slice(out.tangent.as_slice());
                        }
                        *energy = [out.stored_energy, out.potential, out.dissipation];
                        None
                    }
                    Err((point, source)) => Some((
                        e,
                        FeError::Constitutive {
                            element: e,
                            point,
                            source,
                        },
                    )),
                }
            })
            .reduce(
                || None,
                |a, b| match (a, b) {
                    (Some(a), Some(b)) => Some(if a.0 <= b.0 { a } else { b }),
                    (a, b) => a.or(b),
                },
            );
        if let Some((_, error)) = failure {
            return Err(error);
        }
        plan.transform_tied(scatters, &mut self.blocks, request.tangent);
        plan.sum_into(&self.blocks, residual, tangent);
        let mut eval = Evaluation {
            has_energies: energies || self.history_len == 0,
            ..Evaluation::default()
        };
        for &[stored, potential, dissipation] in &self.element_energies {
            eval.stored_energy += stored;
            eval.potential += potential;
            eval.potential_scale += potential.abs();
            eval.dissipation += dissipation;
        }
        if let Some(d) = per_element {
            copy_dissipation(&self.element_energies, d);
        }
        Ok(eval)
    }

    /// The elements' stored energy and dissipation of the state the last evaluation (a
    /// stress-only one, at the step's solution) left in the trial history of `state`, without
    /// the kernels ([`crate::Constitutive::book_step`]): the trial history is completed to what
    /// an energy evaluation would write, and each element's energies sum as in the kernel (its
    /// Gauss points in order, then the volumetric energy that the last evaluation left in
    /// `element_energies`), so that they are the energy evaluation's to the bit under
    /// [`crate::Volumetric::MeanDilatation`]. `None` when the law cannot book; a law that
    /// declines declines at its first point (the default), and the caller then evaluates with
    /// energies, which rewrites whatever a partial booking wrote. Not idempotent: call it once
    /// after the stress-only pass it completes.
    pub(crate) fn book_elements(&mut self, state: &mut CellState, dt: f64) -> Option<[f64; 2]> {
        let (slot, hl) = (state.history_slot, self.history_len);
        if hl == 0 {
            return None;
        }
        let law = self.law.as_ref();
        let shapes = &self.geometry;
        let ahead = HistoryAhead::of(state, hl);
        let booked = state
            .history_committed
            .par_chunks(slot)
            .zip(state.history_trial.par_chunks_mut(slot))
            .zip(self.element_energies.par_iter_mut())
            .enumerate()
            .map(|(e, ((h_old, h_new), energy))| {
                ahead.prefetch(e + 1);
                let det = &shapes.of(e).det;
                let (mut stored, mut dissipation) = (0.0, 0.0);
                for (gp, &weight) in det.iter().enumerate() {
                    let points = gp * hl / 4..(gp + 1) * hl / 4;
                    let w = law.book_step(dt, &h_old[points.clone()], &mut h_new[points])?;
                    stored += weight * w.stored;
                    dissipation += weight * w.dissipation;
                }
                // The stress-only pass left only the volumetric energy in `stored` (a sum
                // commutes exactly: the kernel's order, `Σ_gp + volumetric`).
                energy[0] += stored;
                energy[2] = dissipation;
                Some(())
            })
            .all(|b| b.is_some());
        if !booked {
            return None;
        }
        let mut sums = [0.0; 2];
        for &[stored, _, dissipation] in &self.element_energies {
            sums[0] += stored;
            sums[1] += dissipation;
        }
        if let Some(d) = self.element_dissipation.as_deref_mut() {
            copy_dissipation(&self.element_energies, d);
        }
        Some(sums)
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
            .element_scatter
            .par_iter()
            .enumerate()
            .map(|(e, sc)| {
                let ul = element_unknowns(&self.plan, sc, e, u);
                let f = stress_forces(self.geometry.of(e), &ul, small, |gp| stress(e, gp));
                std::array::from_fn(|i| scale * f[i])
            })
            .collect();
        for (f, sc) in forces.iter().zip(&self.element_scatter) {
            sc.add(f, None, residual, None);
        }
    }
}

/// Each element's dissipation (the third of its energies) into `per_element`.
fn copy_dissipation(energies: &[[f64; 3]], per_element: &mut [f64]) {
    for (d, energy) in per_element.iter_mut().zip(energies) {
        *d = energy[2];
    }
}

/// The local values of element `e` (scattering through `sc`) from the unknowns `u`: from the
/// plan's flat map when the element has no tied unknowns, else through its ties.
#[inline]
pub(crate) fn element_unknowns(plan: &AssemblyPlan, sc: &Scatter, e: usize, u: &[f64]) -> [f64; 8] {
    plan.gather_direct(e, u).unwrap_or_else(|| {
        let mut ul = [0.0; 8];
        sc.gather(u, &mut ul);
        ul
    })
}
