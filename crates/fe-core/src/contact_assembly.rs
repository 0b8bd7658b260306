//! The contact face: every face node projected onto the rigid surface, its normal and
//! tangential tractions from the [`ContactLaw`], their tangent, and what a converged step
//! commits (stick points, friction work, augmented-Lagrange multipliers).
//!
//! Normal part: force `p L n` on the rubber (tributary length L, unit normal n), tangent
//! `L (k n⊗n − p κ_g t⊗t)` with `k = −∂p/∂g` and `κ_g` the curvature factor of the gap's
//! Hessian ([`crate::contact_geometry`]). Coulomb interface: the tangential gap
//! `g_t = (ξ − ξ0)√(1 + s'²)` along the surface from the committed stick point ξ0 (surface
//! frame) gives the law's traction `t_T` (force `t_T L t`), with tangent
//! `−L t ⊗ (∂t_T/∂g_t c t − ∂t_T/∂p k n) + L t_T κ_g n ⊗ t`, where
//! `c = (1 + (ξ − ξ0) s's''/(1 + s'²))/(1 − κ g)` carries the motion of the closest point
//! and the last term the turning of `t`; a slipping node's stick point follows it so that
//! `|t_T| = µ p`.

use crate::contact_geometry::project;
use crate::contact_law::ContactLaw;
use crate::model::{CellModel, Evaluation};
use crate::sparse::CscMatrix;
use crate::state::{CellState, StepLoad};

/// The tangential gap (µm) that puts a node of a [`StepLoad::full_slip`] step on the slipping
/// branch of any Coulomb law: far beyond the elastic slip `µ p/ε_t`.
const FULL_SLIP: f64 = 1e6;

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

/// A face node's contact state, its 2×2 tangent (row-major; non-symmetric with a Coulomb
/// interface, sticking or slipping) and its trial stick point.
struct NodeResponse {
    node: ContactNode,
    tangent: [f64; 4],
    stick: Option<f64>,
}

impl CellModel {
    /// The response of every face node at `u` under `step` with the multipliers and stick
    /// points of `state`.
    fn face_response(&self, state: &CellState, step: &StepLoad, u: &[f64], law: &dyn ContactLaw) -> Vec<NodeResponse> {
        let placement = self.placement(step.shift);
        let coulomb = self.coulomb(step);
        self.mesh
            .bottom
            .iter()
            .enumerate()
            .map(|(i, &n)| {
                let mut d = [0.0; 2];
                self.node_scatter[i].gather(u, &mut d);
                let [x0, y0] = self.mesh.nodes[n];
                let (x, y) = (x0 + d[0], y0 + d[1]);
                let p = project(self.surface.as_ref(), placement, x, y);
                let resp = law.normal(p.gap, state.multipliers[i]);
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
                let xi = p.x_surface - placement.shift;
                let mut stick = coulomb.then_some(xi);
                if coulomb && resp.pressure > 0.0 {
                    let xi0 = if step.full_slip {
                        xi - FULL_SLIP
                    } else {
                        state.stick_points[i].unwrap_or(xi)
                    };
                    let (s1, s2) = (p.slope, p.second_derivative);
                    let arc = (1.0 + s1 * s1).sqrt();
                    if let Some(r) = law.tangential((xi - xi0) * arc, resp.pressure) {
                        // ∂g_t/∂x = c t: the closest point moves by dξ = t·dx/(N(1 − κg)),
                        // and g_t = (ξ − ξ0) N(ξ) with N = √(1 + s'²), N' = s' s''/N.
                        let c = (1.0 + (xi - xi0) * s1 * s2 / (arc * arc)) * p.closest_point_rate;
                        for a in 0..2 {
                            for b in 0..2 {
                                // −L t ⊗ ∂t_T/∂x − L t_T ∂t/∂x, with ∂t/∂x = −κ_g n ⊗ t.
                                k[2 * a + b] += l * (-r.slip_stiffness) * c * t[a] * t[b]
                                    + l * r.pressure_factor * resp.stiffness * t[a] * nv[b]
                                    + l * r.traction * p.curvature_factor * nv[a] * t[b];
                            }
                        }
                        stick = Some(if r.sticks { xi0 } else { xi - r.elastic_slip / arc });
                        force[0] += l * r.traction * t[0];
                        force[1] += l * r.traction * t[1];
                    }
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
                NodeResponse {
                    node,
                    tangent: k,
                    stick,
                }
            })
            .collect()
    }

    /// Adds the contact face's residual (and tangent) at `u` and its energy, force and
    /// potential to `eval`.
    pub(crate) fn assemble_contact(
        &self,
        state: &CellState,
        step: &StepLoad,
        u: &[f64],
        residual: &mut [f64],
        mut tangent: Option<&mut CscMatrix>,
        eval: &mut Evaluation,
    ) {
        let Some(c) = self.contact.as_deref() else { return };
        let want_tangent = tangent.is_some();
        for (i, r) in self.face_response(state, step, u, c).into_iter().enumerate() {
            let phi = self.tributary[i] * c.potential(r.node.gap, state.multipliers[i]);
            eval.potential += phi;
            eval.contact_energy += phi;
            eval.potential_scale += phi;
            eval.contact_force[0] += r.node.force[0];
            eval.contact_force[1] += r.node.force[1];
            eval.nodes_in_contact += usize::from(r.node.pressure > 0.0);
            let k = want_tangent.then_some(&r.tangent[..]);
            self.node_scatter[i].add(
                &[-r.node.force[0], -r.node.force[1]],
                k,
                residual,
                tangent.as_deref_mut(),
            );
        }
    }

    /// Accepts the interface state at the converged `u`: the stick points move to their trial
    /// positions and the friction work `Σ µ p L |Δξ0| √(1 + s'²)` of the slipping nodes is added
    /// to the state's friction work. Nothing happens for a frictionless interface or while
    /// the step's friction is off.
    pub fn commit_contact(&self, state: &mut CellState, step: &StepLoad, u: &[f64]) {
        let Some(c) = self.contact.as_deref() else { return };
        if !self.coulomb(step) {
            return;
        }
        let mu = c.friction_coefficient();
        for (i, r) in self.face_response(state, step, u, c).into_iter().enumerate() {
            if let (Some(old), Some(new)) = (state.stick_points[i], r.stick) {
                let arc = (1.0 + self.surface.slope(new).powi(2)).sqrt();
                state.friction_work += mu * r.node.pressure * r.node.tributary * (new - old).abs() * arc;
            }
            state.stick_points[i] = r.stick;
        }
    }

    /// Whether a Coulomb interface acts in `step`: the contact law has friction and the step
    /// switches it on.
    pub fn coulomb(&self, step: &StepLoad) -> bool {
        step.friction && self.has_interface_friction()
    }

    /// Whether the contact law has interface friction (µ > 0).
    pub fn has_interface_friction(&self) -> bool {
        self.contact.as_ref().is_some_and(|c| c.friction_coefficient() > 0.0)
    }

    /// Face nodes in contact whose Coulomb interface slips at `u` under `step` (their stick
    /// point would move).
    pub fn slipping_nodes(&self, state: &CellState, step: &StepLoad, u: &[f64]) -> usize {
        let Some(c) = self.contact.as_deref() else { return 0 };
        self.face_response(state, step, u, c)
            .iter()
            .zip(&state.stick_points)
            .filter(|(r, old)| r.node.pressure > 0.0 && old.is_some() && r.stick != **old)
            .count()
    }

    /// Contact state of the face nodes at trial displacements `u` under `step` (empty without
    /// a contact law).
    pub fn contact_nodes_at(&self, state: &CellState, step: &StepLoad, u: &[f64]) -> Vec<ContactNode> {
        match self.contact.as_deref() {
            Some(c) => self
                .face_response(state, step, u, c)
                .into_iter()
                .map(|r| r.node)
                .collect(),
            None => Vec::new(),
        }
    }

    /// Contact state of the face nodes in the committed configuration of `state` (its
    /// displacements, surface position and friction switch).
    pub fn contact_nodes(&self, state: &CellState) -> Vec<ContactNode> {
        let step = StepLoad {
            shift: state.shift,
            load: state.load,
            friction: state.friction,
            full_slip: state.full_slip,
            ..StepLoad::default()
        };
        self.contact_nodes_at(state, &step, &state.u)
    }

    /// Augmented-Lagrange update of the multipliers of `state` from the gaps at `u` under
    /// `step`. Returns the largest penetration before the update (µm, ≥ 0) and the relative
    /// change of the multipliers `‖λ_new − λ_old‖ / ‖λ_new‖`.
    pub fn augment(&self, state: &mut CellState, step: &StepLoad, u: &[f64]) -> (f64, f64) {
        let Some(c) = self.contact.as_deref() else {
            return (0.0, 0.0);
        };
        let nodes = self.face_response(state, step, u, c);
        let mut max_pen: f64 = 0.0;
        let (mut change, mut norm) = (0.0, 0.0);
        for (i, r) in nodes.iter().enumerate() {
            max_pen = max_pen.max(-r.node.gap);
            let new = c.augmented_multiplier(r.node.gap, state.multipliers[i]);
            change += (new - state.multipliers[i]).powi(2);
            norm += new * new;
            state.multipliers[i] = new;
        }
        (max_pen, if norm > 0.0 { (change / norm).sqrt() } else { 0.0 })
    }
}
