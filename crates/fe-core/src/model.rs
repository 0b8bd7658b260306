//! The periodic rubber cell as a nonlinear system: global assembly of the element kernels,
//! the node-to-rigid-surface contact and the top load.
//!
//! Residual convention: `R(u) = f_int(u) − f_contact(u) − f_ext`, with `f_ext` the downward
//! total load `P` on the shared top unknown; the tangent is `∂R/∂u` (symmetric).

use std::time::Instant;

use rayon::prelude::*;

use crate::constitutive::Constitutive;
use crate::contact_geometry::{project, Placement};
use crate::contact_law::ContactLaw;
use crate::dofs::{DofMap, TopCondition};
use crate::element::{q4_element_with, ElementGeometry, ElementOutput, Request, Volumetric};
use crate::error::FeError;
use crate::mesh::CellMesh;
use crate::rough_surface::RoughSurface;
use crate::sparse::CscMatrix;

/// How local degrees of freedom scatter into the global system.
#[derive(Debug, Clone)]
struct Scatter {
    /// Global unknowns touched.
    globals: Vec<usize>,
    /// `T[local][g]` (row-major, `n_local × globals.len()`).
    weights: Vec<f64>,
    /// Position in the CSC values of (globals[i], globals[j]), row-major.
    positions: Vec<usize>,
    /// Every local value is one global unknown with weight 1 (no ties): `direct[l]` is the
    /// index into `globals` of local `l`, or `None` for a fixed local value.
    direct: Option<Vec<Option<usize>>>,
}

impl Scatter {
    fn new(locals: &[&Vec<(usize, f64)>]) -> Self {
        let mut globals: Vec<usize> = locals.iter().flat_map(|c| c.iter().map(|&(d, _)| d)).collect();
        globals.sort_unstable();
        globals.dedup();
        let ng = globals.len();
        let mut weights = vec![0.0; locals.len() * ng];
        for (l, comb) in locals.iter().enumerate() {
            for &(d, w) in comb.iter() {
                let g = globals.binary_search(&d).unwrap_or(0);
                weights[l * ng + g] += w;
            }
        }
        let direct = locals
            .iter()
            .map(|c| match c.as_slice() {
                [] => Some(None),
                [(d, w)] if *w == 1.0 => Some(globals.binary_search(d).ok()),
                _ => None,
            })
            .collect::<Option<Vec<Option<usize>>>>();
        Self {
            globals,
            weights,
            positions: Vec::new(),
            direct,
        }
    }

    fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.globals
            .iter()
            .flat_map(move |&r| self.globals.iter().map(move |&c| (r, c)))
    }

    fn locate(&mut self, m: &CscMatrix) {
        let g = &self.globals;
        self.positions = g
            .iter()
            .flat_map(|&r| g.iter().map(move |&c| m.position(r, c).unwrap_or(0)))
            .collect();
    }

    /// Local values `x_l = Σ_g T[l][g] u[g]`.
    fn gather(&self, u: &[f64], out: &mut [f64]) {
        let ng = self.globals.len();
        if let Some(direct) = &self.direct {
            for (o, g) in out.iter_mut().zip(direct) {
                *o = g.map_or(0.0, |g| u[self.globals[g]]);
            }
            return;
        }
        for (l, o) in out.iter_mut().enumerate() {
            *o = (0..ng).map(|g| self.weights[l * ng + g] * u[self.globals[g]]).sum();
        }
    }

    /// `R += Tᵀ r`, `K += Tᵀ k T` (k is `nl × nl`, row-major).
    fn add(&self, r: &[f64], k: Option<&[f64]>, residual: &mut [f64], matrix: Option<&mut CscMatrix>) {
        let ng = self.globals.len();
        let nl = r.len();
        if let Some(direct) = &self.direct {
            for (l, g) in direct.iter().enumerate() {
                if let Some(g) = g {
                    residual[self.globals[*g]] += r[l];
                }
            }
            if let (Some(k), Some(m)) = (k, matrix) {
                for (l, gl) in direct.iter().enumerate() {
                    let Some(gl) = gl else { continue };
                    for (q, gq) in direct.iter().enumerate() {
                        if let Some(gq) = gq {
                            m.values[self.positions[gl * ng + gq]] += k[l * nl + q];
                        }
                    }
                }
            }
            return;
        }
        for g in 0..ng {
            residual[self.globals[g]] += (0..nl).map(|l| self.weights[l * ng + g] * r[l]).sum::<f64>();
        }
        if let (Some(k), Some(m)) = (k, matrix) {
            // kt = k T (nl × ng), then Tᵀ kt.
            let mut kt = [0.0; 8 * 16];
            for l in 0..nl {
                for g in 0..ng {
                    kt[l * ng + g] = (0..nl).map(|q| k[l * nl + q] * self.weights[q * ng + g]).sum();
                }
            }
            for gi in 0..ng {
                for gj in 0..ng {
                    let v: f64 = (0..nl).map(|l| self.weights[l * ng + gi] * kt[l * ng + gj]).sum();
                    m.values[self.positions[gi * ng + gj]] += v;
                }
            }
        }
    }
}

/// Contact state of one face node at the current iterate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactNode {
    /// Reference x, µm.
    pub x_ref: f64,
    /// Current position, µm.
    pub position: [f64; 2],
    /// Signed normal gap, µm.
    pub gap: f64,
    /// Contact pressure, MPa.
    pub pressure: f64,
    /// Force on the rubber from the surface, µm·MPa.
    pub force: [f64; 2],
    /// x of the closest point on the surface, µm.
    pub x_surface: f64,
    /// Tributary length, µm.
    pub tributary: f64,
}

/// Energies and forces of an evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Evaluation {
    /// Stored strain energy, µm²·MPa.
    pub stored_energy: f64,
    /// Viscous dissipation of the step, µm²·MPa.
    pub dissipation: f64,
    /// Total contact force on the rubber, µm·MPa.
    pub contact_force: [f64; 2],
    /// Total incremental potential `Π = W_alg + Φ_contact − f_ext·u` (µm²·MPa) whose gradient
    /// is the residual (`W_alg`: the laws' [`crate::IsochoricResponse::potential`]; the stored
    /// energy for elastic laws).
    pub potential: f64,
    /// `Σ |terms of Π|`, the scale of its round-off.
    pub potential_scale: f64,
    /// Energy stored in the contact penalty springs, µm²·MPa.
    pub contact_energy: f64,
    /// `stored_energy` and `dissipation` were computed (see [`CellModel::evaluate_with`]).
    pub has_energies: bool,
    /// Face nodes carrying contact pressure.
    pub nodes_in_contact: usize,
}

/// Everything the cell model is built from.
pub struct CellParts {
    /// The mesh.
    pub mesh: CellMesh,
    /// The rubber.
    pub law: Box<dyn Constitutive>,
    /// The contact law (None: no contact, loads only).
    pub contact: Option<Box<dyn ContactLaw>>,
    /// The rigid surface.
    pub surface: Box<dyn RoughSurface>,
    /// Volumetric integration.
    pub volumetric: Volumetric,
    /// Top boundary condition.
    pub top: TopCondition,
}

/// The assembled periodic cell.
pub struct CellModel {
    /// Mesh.
    pub mesh: CellMesh,
    /// Degrees of freedom.
    pub dofs: DofMap,
    /// Material law.
    pub law: Box<dyn Constitutive>,
    /// Contact law.
    pub contact: Option<Box<dyn ContactLaw>>,
    /// Rigid surface.
    pub surface: Box<dyn RoughSurface>,
    /// Where the surface sits.
    pub placement: Placement,
    /// Total downward load on the top, µm·MPa (N/m).
    pub load: f64,
    /// Nodal forces on the contact face (µm·MPa), aligned with `mesh.bottom` (a test load).
    pub face_forces: Option<Vec<[f64; 2]>>,
    /// Time step of the current increment, s.
    pub dt: f64,
    /// Per face node, the augmented-Lagrange multiplier, MPa.
    pub multipliers: Vec<f64>,
    /// Per face node, the committed stick point of the Coulomb interface (x in the surface's
    /// own frame, µm); out of contact, the surface point under the node (so that a node coming
    /// into contact during sliding starts from the slip over its step); `None` before the
    /// interface acts.
    pub stick_points: Vec<Option<f64>>,
    /// Interface friction work so far (ALLFD), µm²·MPa.
    pub friction_work: f64,
    /// Whether the Coulomb interface acts (the indentation runs frictionless: it imposes no
    /// tangential motion, and stick–slip chatter at the growing contact edge would only stall
    /// Newton there; sliding switches it on).
    pub friction_active: bool,
    /// A constant out-of-balance force: `(f, scale)` adds `scale · f` (µm·MPa per unknown) to
    /// the residual and `scale · f·u` to the potential. Used to
    /// relax a step's predictor residual in stages (a homotopy from the predictor, where
    /// `f = −R(u_pred)` and `scale = 1` make it the solution, to the step's own problem at
    /// `scale = 0`); `None` in every ordinary solve.
    pub residual_offset: Option<(Vec<f64>, f64)>,
    /// Seconds spent assembling.
    pub assembly_seconds: f64,
    volumetric: Volumetric,
    geometry: Vec<ElementGeometry>,
    element_scatter: Vec<Scatter>,
    node_scatter: Vec<Scatter>,
    tributary: Vec<f64>,
    pattern: CscMatrix,
    history_len: usize,
    history_committed: Vec<f64>,
    history_trial: Vec<f64>,
}

impl CellModel {
    /// Numbers the unknowns and builds the sparsity pattern.
    pub fn new(parts: CellParts) -> Result<Self, FeError> {
        let CellParts {
            mesh,
            law,
            contact,
            surface,
            volumetric,
            top,
        } = parts;
        if (surface.period() - mesh.width).abs() > 1e-9 * mesh.width {
            return Err(FeError::Invalid(format!(
                "cell width {} µm differs from the surface period {} µm",
                mesh.width,
                surface.period()
            )));
        }
        let dofs = DofMap::new(&mesh, top)?;
        let mut element_scatter: Vec<Scatter> = mesh
            .elements
            .iter()
            .map(|e| {
                let locals: Vec<&Vec<(usize, f64)>> = e
                    .nodes
                    .iter()
                    .flat_map(|&n| [&dofs.node_dofs[n][0], &dofs.node_dofs[n][1]])
                    .collect();
                Scatter::new(&locals)
            })
            .collect();
        let mut node_scatter: Vec<Scatter> = mesh
            .bottom
            .iter()
            .map(|&n| Scatter::new(&[&dofs.node_dofs[n][0], &dofs.node_dofs[n][1]]))
            .collect();
        let mut pairs: Vec<(usize, usize)> = element_scatter.iter().flat_map(|s| s.pairs()).collect();
        pairs.extend(node_scatter.iter().flat_map(|s| s.pairs()));
        pairs.extend((0..dofs.n_free).map(|i| (i, i)));
        let pattern = CscMatrix::from_pattern(dofs.n_free, &pairs);
        element_scatter.iter_mut().for_each(|s| s.locate(&pattern));
        node_scatter.iter_mut().for_each(|s| s.locate(&pattern));
        let history_len = 4 * law.history_len();
        let slot = history_len.max(1);
        let mut history_committed = vec![0.0; slot * mesh.elements.len()];
        if history_len > 0 {
            for chunk in history_committed.chunks_mut(slot) {
                for gp in 0..4 {
                    law.init_history(&mut chunk[gp * law.history_len()..(gp + 1) * law.history_len()]);
                }
            }
        }
        let history_trial = history_committed.clone();
        let tributary = mesh.bottom_tributary_lengths();
        let geometry = mesh.elements.iter().map(|e| ElementGeometry::new(&e.coords)).collect();
        let placement = Placement {
            shift: 0.0,
            lift: surface.max_height(),
        };
        let n_face = mesh.bottom.len();
        Ok(Self {
            mesh,
            dofs,
            law,
            contact,
            surface,
            placement,
            load: 0.0,
            face_forces: None,
            dt: 0.0,
            multipliers: vec![0.0; n_face],
            stick_points: vec![None; n_face],
            friction_work: 0.0,
            friction_active: true,
            residual_offset: None,
            assembly_seconds: 0.0,
            volumetric,
            geometry,
            element_scatter,
            node_scatter,
            tributary,
            pattern,
            history_len,
            history_committed,
            history_trial,
        })
    }

    /// An empty matrix with the model's (fixed) sparsity pattern.
    pub fn matrix(&self) -> CscMatrix {
        self.pattern.clone()
    }

    /// Number of free unknowns.
    pub fn size(&self) -> usize {
        self.dofs.n_free
    }

    /// Accepts the trial history of the last evaluation as converged.
    pub fn commit_history(&mut self) {
        self.history_committed.copy_from_slice(&self.history_trial);
    }

    /// Residual (and tangent) at `u` with all energies; `tangent` must have the model's pattern.
    pub fn evaluate(
        &mut self,
        u: &[f64],
        residual: &mut [f64],
        tangent: Option<&mut CscMatrix>,
    ) -> Result<Evaluation, FeError> {
        self.evaluate_with(u, residual, tangent, true)
    }

    /// As [`CellModel::evaluate`]; with `energies = false` a law may skip its stored energy and
    /// dissipation (a 40-term viscoelastic law spends most of its time there), which the
    /// Newton iterations do not need: their line search uses the potential.
    pub fn evaluate_with(
        &mut self,
        u: &[f64],
        residual: &mut [f64],
        mut tangent: Option<&mut CscMatrix>,
        energies: bool,
    ) -> Result<Evaluation, FeError> {
        let start = Instant::now();
        residual.iter_mut().for_each(|r| *r = 0.0);
        if let Some(k) = tangent.as_deref_mut() {
            k.clear();
        }
        let want_tangent = tangent.is_some();
        let request = Request {
            tangent: want_tangent,
            energies,
        };
        self.law.prepare_time_step(self.dt);
        let slot = self.history_len.max(1);
        let hl = self.history_len;
        let (law, vol, dt) = (self.law.as_ref(), self.volumetric, self.dt);
        let outputs: Vec<Result<ElementOutput, FeError>> = self
            .geometry
            .par_iter()
            .zip(self.element_scatter.par_iter())
            .zip(self.history_committed.par_chunks(slot))
            .zip(self.history_trial.par_chunks_mut(slot))
            .enumerate()
            .map(|(e, (((el, sc), h_old), h_new))| {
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
        for (out, sc) in outputs.into_iter().zip(&self.element_scatter) {
            let out = out?;
            eval.stored_energy += out.stored_energy;
            eval.potential += out.potential;
            eval.potential_scale += out.potential.abs();
            eval.dissipation += out.dissipation;
            let k = out.tangent.transpose(); // column-major storage → row-major slice
            sc.add(
                out.residual.as_slice(),
                Some(k.as_slice()),
                residual,
                tangent.as_deref_mut(),
            );
        }
        if let Some(c) = self.contact.as_deref() {
            for (i, state) in self.contact_nodes_with(u, c).into_iter().enumerate() {
                let phi = self.tributary[i] * c.potential(state.0.gap, self.multipliers[i]);
                eval.potential += phi;
                eval.contact_energy += phi;
                eval.potential_scale += phi;
                eval.contact_force[0] += state.0.force[0];
                eval.contact_force[1] += state.0.force[1];
                eval.nodes_in_contact += usize::from(state.0.pressure > 0.0);
                let k = want_tangent.then_some(&state.1[..]);
                self.node_scatter[i].add(
                    &[-state.0.force[0], -state.0.force[1]],
                    k,
                    residual,
                    tangent.as_deref_mut(),
                );
            }
        }
        if let Some(ff) = &self.face_forces {
            for (i, f) in ff.iter().enumerate() {
                self.node_scatter[i].add(&[-f[0], -f[1]], None, residual, None);
                let mut d = [0.0; 2];
                self.node_scatter[i].gather(u, &mut d);
                let w = f[0] * d[0] + f[1] * d[1];
                eval.potential -= w;
                eval.potential_scale += w.abs();
            }
        }
        if let Some((f, scale)) = &self.residual_offset {
            for ((r, fi), ui) in residual.iter_mut().zip(f).zip(u) {
                *r += scale * fi;
                eval.potential += scale * fi * ui;
            }
        }
        if let Some(t) = self.dofs.top_vertical {
            residual[t] += self.load;
            eval.potential += self.load * u[t];
            eval.potential_scale += (self.load * u[t]).abs();
        }
        self.assembly_seconds += start.elapsed().as_secs_f64();
        Ok(eval)
    }

    /// Contact state of every face node at `u` with its 2×2 tangent (row-major; non-symmetric
    /// for a slipping Coulomb interface) and the node's trial stick point.
    ///
    /// Coulomb interface (µ > 0): tangential gap `g_t = (ξ − ξ0)√(1 + s'²)` along the surface
    /// from the committed stick point ξ0 (surface frame), trial traction `t = −ε_t g_t`; stick
    /// while `|t| ≤ µ p` (tangent `ε_t t⊗t`), else slip with `t = ±µ p` (tangent
    /// `±µ k t⊗n`, the normal stiffness k) and the stick point moved so that `|t| = µ p`.
    fn contact_nodes_with(&self, u: &[f64], law: &dyn ContactLaw) -> Vec<(ContactNode, [f64; 4], Option<f64>)> {
        let mu = if self.friction_active {
            law.friction_coefficient()
        } else {
            0.0
        };
        let et = law.tangential_stiffness();
        self.mesh
            .bottom
            .iter()
            .enumerate()
            .map(|(i, &n)| {
                let mut d = [0.0; 2];
                self.node_scatter[i].gather(u, &mut d);
                let [x0, y0] = self.mesh.nodes[n];
                let (x, y) = (x0 + d[0], y0 + d[1]);
                let p = project(self.surface.as_ref(), self.placement, x, y);
                let resp = law.normal(p.gap, self.multipliers[i]);
                let l = self.tributary[i];
                let (nv, t) = (p.normal, p.tangent);
                let mut force = [resp.pressure * l * nv[0], resp.pressure * l * nv[1]];
                let mut k = [0.0; 4];
                for a in 0..2 {
                    for b in 0..2 {
                        k[2 * a + b] =
                            l * (resp.stiffness * nv[a] * nv[b] - resp.pressure * p.curvature_factor * t[a] * t[b]);
                    }
                }
                // Out of contact, a node's stick point is the surface point under it: a node
                // that comes into contact while the surface slides then starts from the
                // slip over the step (as in steady sliding), not from a fresh stick.
                let coulomb = mu > 0.0 && et > 0.0;
                let xi = p.x_surface - self.placement.shift;
                let mut stick = coulomb.then_some(xi);
                if coulomb && resp.pressure > 0.0 {
                    let xi0 = self.stick_points[i].unwrap_or(xi);
                    let arc = (1.0 + self.surface.slope(xi).powi(2)).sqrt();
                    let trial = -et * (xi - xi0) * arc;
                    let limit = mu * resp.pressure;
                    let tt = if trial.abs() <= limit {
                        for a in 0..2 {
                            for b in 0..2 {
                                k[2 * a + b] += l * et * t[a] * t[b];
                            }
                        }
                        stick = Some(xi0);
                        trial
                    } else {
                        let sgn = trial.signum();
                        for a in 0..2 {
                            for b in 0..2 {
                                k[2 * a + b] += l * sgn * mu * resp.stiffness * t[a] * nv[b];
                            }
                        }
                        stick = Some(xi + sgn * limit / (et * arc));
                        sgn * limit
                    };
                    force[0] += l * tt * t[0];
                    force[1] += l * tt * t[1];
                }
                let node = ContactNode {
                    x_ref: x0,
                    position: [x, y],
                    gap: p.gap,
                    pressure: resp.pressure,
                    force,
                    x_surface: p.x_surface,
                    tributary: l,
                };
                (node, k, stick)
            })
            .collect()
    }

    /// Accepts the interface state at the converged `u`: the stick points move to their trial
    /// positions and the friction work `Σ µ p L |Δξ0| √(1 + s'²)` of the slipping nodes is added
    /// to [`CellModel::friction_work`].
    pub fn commit_contact(&mut self, u: &[f64]) {
        let Some(c) = self.contact.as_deref() else { return };
        if c.friction_coefficient() <= 0.0 || !self.friction_active {
            return;
        }
        let mu = c.friction_coefficient();
        let states = self.contact_nodes_with(u, c);
        for (i, (node, _, stick)) in states.into_iter().enumerate() {
            if let (Some(old), Some(new)) = (self.stick_points[i], stick) {
                let arc = (1.0 + self.surface.slope(new).powi(2)).sqrt();
                self.friction_work += mu * node.pressure * node.tributary * (new - old).abs() * arc;
            }
            self.stick_points[i] = stick;
        }
    }

    /// Contact state of the face nodes at `u` (empty without a contact law).
    pub fn contact_nodes(&self, u: &[f64]) -> Vec<ContactNode> {
        match self.contact.as_deref() {
            Some(c) => self.contact_nodes_with(u, c).into_iter().map(|s| s.0).collect(),
            None => Vec::new(),
        }
    }

    /// Augmented-Lagrange update of the multipliers from the gaps at `u`. Returns the largest
    /// penetration before the update (µm, ≥ 0) and the relative change of the multipliers
    /// `‖λ_new − λ_old‖ / ‖λ_new‖`.
    pub fn augment(&mut self, u: &[f64]) -> (f64, f64) {
        let Some(c) = self.contact.as_deref() else {
            return (0.0, 0.0);
        };
        let nodes = self.contact_nodes_with(u, c);
        let mut max_pen: f64 = 0.0;
        let (mut change, mut norm) = (0.0, 0.0);
        for (i, (n, _, _)) in nodes.iter().enumerate() {
            max_pen = max_pen.max(-n.gap);
            let new = c.augmented_multiplier(n.gap, self.multipliers[i]);
            change += (new - self.multipliers[i]).powi(2);
            norm += new * new;
            self.multipliers[i] = new;
        }
        (max_pen, if norm > 0.0 { (change / norm).sqrt() } else { 0.0 })
    }

    /// Displacement of every node, µm.
    pub fn nodal_displacements(&self, u: &[f64]) -> Vec<[f64; 2]> {
        (0..self.mesh.nodes.len())
            .map(|n| [self.dofs.value(n, 0, u), self.dofs.value(n, 1, u)])
            .collect()
    }
}

impl CellModel {
    /// Directional finite-difference check of the assembled tangent at `u`:
    /// `‖(R(u + h d) − R(u − h d))/(2h) − K d‖ / ‖K d‖` for a pseudo-random direction `d` with
    /// `‖d‖∞ = 1` and step `h` (µm).
    pub fn tangent_check(&mut self, u: &[f64], h: f64) -> Result<f64, FeError> {
        let n = self.size();
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let d: Vec<f64> = (0..n)
            .map(|_| {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed % 2001) as f64 / 1000.0 - 1.0
            })
            .collect();
        let mut k = self.matrix();
        let mut r = vec![0.0; n];
        self.evaluate(u, &mut r, Some(&mut k))?;
        let mut kd = vec![0.0; n];
        k.mul_vec(&d, &mut kd);
        let up: Vec<f64> = u.iter().zip(&d).map(|(a, b)| a + h * b).collect();
        let um: Vec<f64> = u.iter().zip(&d).map(|(a, b)| a - h * b).collect();
        let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
        self.evaluate(&up, &mut rp, None)?;
        self.evaluate(&um, &mut rm, None)?;
        let num: f64 = (0..n).map(|i| ((rp[i] - rm[i]) / (2.0 * h) - kd[i]).powi(2)).sum();
        let den: f64 = kd.iter().map(|v| v * v).sum();
        Ok((num / den.max(1e-300)).sqrt())
    }
}
