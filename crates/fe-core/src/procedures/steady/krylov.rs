//! The Newton step of the steady state as a faer linear operator: the Jacobian of the
//! non-local residual applied by a directional difference (Jacobian-free Newton–Krylov, Knoll
//! & Keyes 2004, JCP 193), preconditioned by the factorised local tangent, solved by restarted
//! GMRES (`faer_gmres`).
//!
//! The contact face is linearised exactly instead: its forces have a kink where a node's gap
//! changes sign, and a difference across it is not linear in the direction (measured on A+B at
//! 150 °C, seven patches: GMRES claimed 7e−4 while the true residual of its step was 6.6 times
//! the right-hand side, and Newton stalled). The residual splits into a smooth part, differenced,
//! and the contact part, applied by its assembled tangent ([`ContactLinearisation`]).

use std::sync::Mutex;

use faer::dyn_stack::{MemStack, StackReq};
use faer::matrix_free::LinOp;
use faer::{MatMut, MatRef, Par};

use crate::error::FeError;
use crate::linear_solver::LinearSolver;
use crate::sparse::CscMatrix;

/// Something whose residual can be evaluated at trial displacements.
pub trait Residual: Send {
    /// Writes `R(u)` into `r`.
    fn residual(&mut self, u: &[f64], r: &mut [f64]) -> Result<(), FeError>;
}

struct JacobianInner<'a> {
    system: &'a mut dyn Residual,
    u: Vec<f64>,
    /// The displacement scale of the differences, `1e−3 + ‖u‖∞` (µm).
    u_scale: f64,
    r0: Vec<f64>,
    trial: Vec<f64>,
    r: Vec<f64>,
    evaluations: usize,
    error: Option<FeError>,
}

/// The contact face's exact linearisation: its assembled tangent `K_c` at `u` and the face's
/// horizontal unknowns with their weights in the surface gauge (the surface follows
/// `s = Σ_j w_j u_j`), so that `J_c v = K_c (v − e₁ s(v))`.
#[derive(Debug)]
pub struct ContactLinearisation<'a> {
    /// `∂R_c/∂u` at fixed surface position.
    pub tangent: &'a CscMatrix,
    /// `(unknown, w_j)` of the face's horizontal displacements.
    pub gauge: Vec<(usize, f64)>,
}

impl ContactLinearisation<'_> {
    /// Adds `J_c v` to `out`.
    fn apply_add(&self, v: &[f64], out: &mut [f64], scratch: &mut Vec<f64>) {
        scratch.clear();
        scratch.extend_from_slice(v);
        let s: f64 = self.gauge.iter().map(|&(d, w)| w * v[d]).sum();
        self.gauge.iter().for_each(|&(d, _)| scratch[d] -= s);
        let mut kv = vec![0.0; v.len()];
        self.tangent.mul_vec(scratch, &mut kv);
        out.iter_mut().zip(&kv).for_each(|(o, k)| *o += k);
    }
}

/// `v ↦ (R_s(u + εv) − R_s(u))/ε + J_c v` at a fixed `u`: the smooth part of the residual
/// differenced, the contact part (if any) linearised exactly.
pub struct Jacobian<'a> {
    inner: Mutex<JacobianInner<'a>>,
    contact: Option<ContactLinearisation<'a>>,
    n: usize,
}

impl std::fmt::Debug for Jacobian<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Jacobian({}×{})", self.n, self.n)
    }
}

impl<'a> Jacobian<'a> {
    /// The Jacobian of `system` at `u`, whose (smooth) residual is `r0`, plus the contact's
    /// exact linearisation when `system` leaves the contact out.
    pub fn new(system: &'a mut dyn Residual, u: &[f64], r0: &[f64], contact: Option<ContactLinearisation<'a>>) -> Self {
        let n = u.len();
        Self {
            contact,
            inner: Mutex::new(JacobianInner {
                system,
                u_scale: 1e-3 + u.iter().fold(0.0f64, |a, &b| a.max(b.abs())),
                u: u.to_vec(),
                r0: r0.to_vec(),
                trial: vec![0.0; n],
                r: vec![0.0; n],
                evaluations: 0,
                error: None,
            }),
            n,
        }
    }

    /// Residual evaluations done, and the first failure of one.
    pub fn finish(self) -> (usize, Option<FeError>) {
        let inner = self.inner.into_inner().unwrap_or_else(|p| p.into_inner());
        (inner.evaluations, inner.error)
    }
}

impl LinOp<f64> for Jacobian<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        let mut guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let inner = &mut *guard;
        for col in 0..rhs.ncols() {
            let v_max = (0..self.n).map(|i| rhs[(i, col)].abs()).fold(0.0, f64::max);
            if v_max == 0.0 || inner.error.is_some() {
                let fill = if v_max == 0.0 { 0.0 } else { f64::NAN };
                (0..self.n).for_each(|i| out[(i, col)] = fill);
                continue;
            }
            // ε ‖v‖∞ = 1e−5 of the displacement scale. With the contact's kinks out of the
            // difference the rest is smooth, and round-off is the larger error: a
            // right-preconditioned direction mixes the glassy and the ~300× softer relaxed
            // modes, whose small parts a 1e−7 step drowned (default scene, first Newton step:
            // the GMRES step's true residual 0.98 of the right-hand side at 1e−7, 0.010 at 1e−5).
            let eps = 1e-5 * inner.u_scale / v_max;
            for i in 0..self.n {
                inner.trial[i] = inner.u[i] + eps * rhs[(i, col)];
            }
            inner.evaluations += 1;
            let JacobianInner { system, trial, r, .. } = inner;
            if let Err(e) = system.residual(trial, r) {
                inner.error = Some(e);
                (0..self.n).for_each(|i| out[(i, col)] = f64::NAN);
                continue;
            }
            for i in 0..self.n {
                out[(i, col)] = (inner.r[i] - inner.r0[i]) / eps;
            }
            if let Some(c) = &self.contact {
                let v: Vec<f64> = (0..self.n).map(|i| rhs[(i, col)]).collect();
                let mut jv = vec![0.0; self.n];
                c.apply_add(&v, &mut jv, &mut inner.trial);
                (0..self.n).for_each(|i| out[(i, col)] += jv[i]);
            }
        }
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}

/// The factorised local tangent as a preconditioner.
pub struct LocalTangent<'a> {
    solver: Mutex<&'a mut dyn LinearSolver>,
    n: usize,
    rhs: Mutex<(Vec<f64>, Vec<f64>)>,
}

impl std::fmt::Debug for LocalTangent<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LocalTangent({})", self.n)
    }
}

impl<'a> LocalTangent<'a> {
    /// `solver` must hold the factorised local tangent of size `n`.
    pub fn new(solver: &'a mut dyn LinearSolver, n: usize) -> Self {
        Self {
            solver: Mutex::new(solver),
            n,
            rhs: Mutex::new((vec![0.0; n], vec![0.0; n])),
        }
    }
}

impl LinOp<f64> for LocalTangent<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        let mut solver = self.solver.lock().unwrap_or_else(|p| p.into_inner());
        let mut buffers = self.rhs.lock().unwrap_or_else(|p| p.into_inner());
        let (b, x) = &mut *buffers;
        for col in 0..rhs.ncols() {
            (0..self.n).for_each(|i| b[i] = rhs[(i, col)]);
            if solver.solve(b, x).is_err() {
                x.iter_mut().for_each(|v| *v = f64::NAN);
            }
            (0..self.n).for_each(|i| out[(i, col)] = x[i]);
        }
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}

/// `J M⁻¹`: right preconditioning, so that GMRES minimises the true residual `‖b − J x‖`
/// (left preconditioning would weigh it by `M⁻¹`, whose glassy local tangent shrinks the
/// relaxed modes' errors ~300× and stops GMRES early); the solution is `x = M⁻¹ z`.
#[derive(Debug)]
pub struct RightPreconditioned<'j, 'a, 'p> {
    /// The operator.
    pub jacobian: &'j Jacobian<'a>,
    /// The preconditioner.
    pub preconditioner: &'j LocalTangent<'p>,
}

impl LinOp<f64> for RightPreconditioned<'_, '_, '_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.jacobian.n
    }
    fn ncols(&self) -> usize {
        self.jacobian.n
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        let mut y = faer::Mat::<f64>::zeros(rhs.nrows(), rhs.ncols());
        self.preconditioner.apply(y.as_mut(), rhs, par, stack);
        self.jacobian.apply(out, y.as_ref(), par, stack);
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}
