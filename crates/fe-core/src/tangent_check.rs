//! Finite-difference check of the assembled tangent: the element kernels, the contact face
//! (normal, curvature and Coulomb stick/slip terms) and the ties, all at once.
//!
//! `e = ‖(R(u + h d) − R(u − h d))/(2h) − K d‖ / ‖K d‖` for a pseudo-random direction `d`
//! with `‖d‖∞ = 1` (fixed seed, so a check is repeatable). Central differences are
//! second-order accurate: `e` falls like h² until round-off (`~ε_mach ‖R‖/(h ‖K d‖)`) takes
//! over, so a consistent tangent shows `e` of 1e−10…1e−9 at a well-chosen h, and a missing
//! term shows as an `e` that does not fall with h (a missing Coulomb term: 3e−7…1e−6, flat). A step must not cross a stick/slip or
//! contact/no-contact switch, or the difference measures the jump.

use crate::error::FeError;
use crate::model::CellModel;
use crate::state::{CellState, StepLoad};

/// One finite-difference check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentCheck {
    /// Step h, µm.
    pub step_um: f64,
    /// `‖(R(u + hd) − R(u − hd))/(2h) − K d‖ / ‖K d‖`.
    pub relative_error: f64,
    /// Face nodes in contact at `u`.
    pub nodes_in_contact: usize,
    /// Of those, the nodes whose Coulomb interface slips.
    pub nodes_slipping: usize,
}

/// A sliding state to check at: the interface's stick points committed where the nodes of
/// `state` are (friction on), and the step that moves the surface on by `ds` µm over `dt` s
/// from there (with a Coulomb interface, small `ds` leave the contact's middle sticking and
/// its low-pressure edges slipping).
pub fn sliding_probe(model: &CellModel, state: &mut CellState, ds: f64, dt: f64) -> StepLoad<'static> {
    let start = StepLoad {
        shift: state.shift,
        load: state.load,
        friction: true,
        ..StepLoad::default()
    };
    let u = state.u.clone();
    model.commit_contact(state, &start, &u);
    StepLoad {
        dt,
        shift: state.shift - ds,
        ..start
    }
}

/// The pseudo-random direction of the check (entries in [−1, 1]).
fn direction(n: usize) -> Vec<f64> {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    (0..n)
        .map(|_| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % 2001) as f64 / 1000.0 - 1.0
        })
        .collect()
}

/// Checks the tangent at trial displacements `u` from `state` under `step` with step `h` µm
/// (see the module docs). The state's trial history is overwritten; its committed state is
/// untouched.
pub fn tangent_check(
    model: &mut CellModel,
    state: &mut CellState,
    step: &StepLoad,
    u: &[f64],
    h: f64,
) -> Result<TangentCheck, FeError> {
    let n = model.size();
    let d = direction(n);
    let mut k = model.matrix();
    let mut r = vec![0.0; n];
    let ev = model.evaluate(state, step, u, &mut r, Some(&mut k), false)?;
    let mut kd = vec![0.0; n];
    k.mul_vec(&d, &mut kd);
    let up: Vec<f64> = u.iter().zip(&d).map(|(a, b)| a + h * b).collect();
    let um: Vec<f64> = u.iter().zip(&d).map(|(a, b)| a - h * b).collect();
    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
    model.evaluate(state, step, &up, &mut rp, None, false)?;
    model.evaluate(state, step, &um, &mut rm, None, false)?;
    let num: f64 = (0..n).map(|i| ((rp[i] - rm[i]) / (2.0 * h) - kd[i]).powi(2)).sum();
    let den: f64 = kd.iter().map(|v| v * v).sum();
    Ok(TangentCheck {
        step_um: h,
        relative_error: (num / den.max(1e-300)).sqrt(),
        nodes_in_contact: ev.nodes_in_contact,
        nodes_slipping: model.slipping_nodes(state, step, u),
    })
}

/// The check at each of `steps` (µm), for a convergence table.
pub fn tangent_check_ladder(
    model: &mut CellModel,
    state: &mut CellState,
    step: &StepLoad,
    u: &[f64],
    steps: &[f64],
) -> Result<Vec<TangentCheck>, FeError> {
    steps.iter().map(|&h| tangent_check(model, state, step, u, h)).collect()
}
