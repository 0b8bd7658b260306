//! The branches' memory along the rows: `M = Σ_i e_i w_i ∗ S_iso` from the trial `S_iso`, the
//! local factors `g`, and the dissipation's work form.

use rayon::prelude::*;

use super::kernel::RowKernel;
use super::law::slot;
use super::rows::Row;
use crate::state::CellState;

/// The rows and, per row, one kernel per branch.
#[derive(Debug, Clone)]
pub struct Memory {
    rows: Vec<Row>,
    kernels: Vec<Vec<RowKernel>>,
    fractions: Vec<f64>,
    relaxed_fraction: f64,
    /// Per row and point, `g = 1 − Σ e_i w_i(own)`.
    factors: Vec<Vec<f64>>,
}

/// One point's slot in the element history.
#[inline]
fn offset(state: &CellState, element: usize, gp: usize) -> usize {
    element * state.history_slot + gp * slot::LEN
}

impl Memory {
    /// The memory of branches with fractions `fractions` and memory lengths `lengths` (µm,
    /// `v τ_i`) on `rows`.
    pub fn new(rows: Vec<Row>, fractions: &[f64], lengths: &[f64]) -> Self {
        let kernels: Vec<Vec<RowKernel>> = rows
            .par_iter()
            .map(|r| {
                lengths
                    .iter()
                    .map(|&ell| RowKernel::new(&r.spacings, &r.interval_kind, ell))
                    .collect()
            })
            .collect();
        let factors = rows
            .iter()
            .zip(&kernels)
            .map(|(r, ks)| {
                (0..r.points.len())
                    .map(|k| {
                        1.0 - ks
                            .iter()
                            .zip(fractions)
                            .map(|(kr, e)| e * kr.self_weight()[k])
                            .sum::<f64>()
                    })
                    .collect()
            })
            .collect();
        Self {
            rows,
            kernels,
            relaxed_fraction: 1.0 - fractions.iter().sum::<f64>(),
            fractions: fractions.to_vec(),
            factors,
        }
    }

    /// The rows.
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// The smallest and largest local factor `g`.
    pub fn factor_range(&self) -> (f64, f64) {
        self.factors
            .iter()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &g| (a.min(g), b.max(g)))
    }

    /// One row's trial values at `field` (three components).
    fn gather(&self, state: &CellState, r: usize, field: usize) -> [Vec<f64>; 3] {
        let row = &self.rows[r];
        std::array::from_fn(|c| {
            row.points
                .iter()
                .map(|&(e, gp)| state.history_trial[offset(state, e, gp) + field + c])
                .collect()
        })
    }

    /// `M` of every row from the trial `S_iso` of `state`, per row and component.
    fn memory_stress(&self, state: &CellState) -> Vec<[Vec<f64>; 3]> {
        (0..self.rows.len())
            .into_par_iter()
            .map(|r| {
                let s = self.gather(state, r, slot::STRESS);
                let n = self.rows[r].points.len();
                let mut m: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n]);
                for (kern, &e) in self.kernels[r].iter().zip(&self.fractions) {
                    for c in 0..3 {
                        kern.convolve_add(&s[c], e, &mut m[c]);
                    }
                }
                m
            })
            .collect()
    }

    /// Writes `M` (from the trial `S_iso` of the last evaluation) and `g` into the committed
    /// history of `state`, leaving the proportional mode.
    pub fn update(&self, state: &mut CellState) {
        let memory = self.memory_stress(state);
        for ((row, m), g) in self.rows.iter().zip(&memory).zip(&self.factors) {
            for (k, &(e, gp)) in row.points.iter().enumerate() {
                let o = offset(state, e, gp);
                let h = &mut state.history_committed[o..o + slot::LEN];
                h[slot::MEMORY] = m[0][k];
                h[slot::MEMORY + 1] = m[1][k];
                h[slot::MEMORY + 2] = m[2][k];
                h[slot::FACTOR] = g[k];
                h[slot::PROPORTIONAL] = 0.0;
            }
        }
    }

    /// Sets `M = 0` (not proportional) at every point, so that an evaluation gives the
    /// instantaneous part `S_iso` alone (the single-pass residual, `super::smooth_residual`).
    pub fn clear(&self, state: &mut CellState) {
        for row in &self.rows {
            for &(e, gp) in &row.points {
                let o = offset(state, e, gp);
                state.history_committed[o + slot::MEMORY..o + slot::MEMORY + 3].fill(0.0);
                state.history_committed[o + slot::PROPORTIONAL] = 0.0;
            }
        }
    }

    /// The memory stress `M` (11, 22, 12) at point `gp` of element `e` in the committed
    /// history of `state` (after [`Memory::update`]).
    pub fn stress_at(state: &CellState, e: usize, gp: usize) -> [f64; 3] {
        let o = offset(state, e, gp) + slot::MEMORY;
        [
            state.history_committed[o],
            state.history_committed[o + 1],
            state.history_committed[o + 2],
        ]
    }

    /// Sets every point to the proportional mode with factor `g`.
    pub fn set_proportional(&self, state: &mut CellState, g: f64) {
        for row in &self.rows {
            for &(e, gp) in &row.points {
                let o = offset(state, e, gp);
                state.history_committed[o + slot::FACTOR] = g;
                state.history_committed[o + slot::PROPORTIONAL] = 1.0;
            }
        }
    }

    /// The dissipation per unit slide (µm·MPa = N/m, the friction force the branches' losses
    /// are worth): `Σ_rows t ∮ Σ_i Q_i : dE`, `Σ_i Q_i = (1 − e∞) S_iso − M`, trapezoidal along
    /// each row across the seam, from the trial `S_iso`, `E` and the committed `M` of `state`
    /// (consistent after [`Memory::update`] and an evaluation at the same displacements).
    pub fn dissipation_force(&self, state: &CellState) -> f64 {
        (0..self.rows.len())
            .into_par_iter()
            .map(|r| self.row_segments(state, r).map(|(_, _, w)| w).sum::<f64>())
            .collect::<Vec<f64>>()
            .iter()
            .sum()
    }

    /// [`Memory::dissipation_force`] split over `elements` elements (µm·MPa per unit slide):
    /// each row segment's work goes half to the element of each of its end points. Over one
    /// period `λ` of slide an element dissipates `λ` times its share.
    pub fn dissipation_by_element(&self, state: &CellState, elements: usize) -> Vec<f64> {
        let mut out = vec![0.0; elements];
        for r in 0..self.rows.len() {
            for (a, b, w) in self.row_segments(state, r) {
                out[a] += 0.5 * w;
                out[b] += 0.5 * w;
            }
        }
        out
    }

    /// Row `r`'s segments `k → k + 1` (closed across the seam) with the elements of their end
    /// points and their work `t (Q_k + Q_j)/2 : (E_j − E_k)`.
    fn row_segments<'a>(&'a self, state: &'a CellState, r: usize) -> impl Iterator<Item = (usize, usize, f64)> + 'a {
        let row = &self.rows[r];
        let s = self.gather(state, r, slot::STRESS);
        let strain = self.gather(state, r, slot::STRAIN);
        let n = row.points.len();
        let q = move |k: usize, c: usize| {
            let (e, gp) = row.points[k];
            let m = state.history_committed[offset(state, e, gp) + slot::MEMORY + c];
            (1.0 - self.relaxed_fraction) * s[c][k] - m
        };
        (0..n).map(move |k| {
            let j = (k + 1) % n;
            let work: f64 = [(0, 1.0), (1, 1.0), (2, 2.0)]
                .iter()
                .map(|&(c, weight)| weight * 0.5 * (q(k, c) + q(j, c)) * (strain[c][j] - strain[c][k]))
                .sum();
            (row.points[k].0, row.points[j].0, row.thickness * work)
        })
    }
}
