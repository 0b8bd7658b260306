//! `hysfric check --tangent`: the assembled tangent of a scene against central differences of
//! its residual, at a sliding state (the indented cell with the surface moved on by a
//! thousandth of a face element, the Coulomb interface acting) — elements, contact face and
//! interface all at once (`fe_core::tangent_check`).

use fe_core::indentation::indent;
use fe_core::tangent_check::{sliding_probe, tangent_check_ladder, TangentCheck};

use crate::error::AppError;
use crate::simulation::Simulation;
use crate::wiring;

/// Relative error above which the tangent is reported inconsistent: a consistent tangent
/// gives 1e−10…1e−9 at the best step (tests/tangent.rs); a missing Coulomb term gave
/// 3.4e−7…1.1e−6.
pub const TANGENT_TOLERANCE: f64 = 1e-7;

impl Simulation {
    /// Indents the scene's cell, moves the surface on by 10⁻³ of a face element with the
    /// interface's stick points where the nodes are, and checks the tangent there with steps
    /// of 10⁻⁴, 10⁻⁵ and 10⁻⁶ face elements.
    pub fn tangent_check(mut self) -> Result<Vec<TangentCheck>, AppError> {
        let settings = wiring::indentation_settings(self.scene());
        let pressure = self.scene().loading.pressure_mpa;
        let speed = 1e3 * self.scene().loading.speed_mm_s;
        let (model, solver) = self.model_and_solver();
        let (mut state, _) = indent(model, solver, pressure, &settings)?;
        let h = model.mesh.contact_size;
        let ds = 1e-3 * h;
        let dt = if speed > 0.0 { ds / speed } else { settings.duration_s };
        let step = sliding_probe(model, &mut state, ds, dt);
        let u = state.u.clone();
        Ok(tangent_check_ladder(
            model,
            &mut state,
            &step,
            &u,
            &[1e-4 * h, 1e-5 * h, 1e-6 * h],
        )?)
    }
}

/// The check's table, and whether the best step meets [`TANGENT_TOLERANCE`].
pub fn report(ladder: &[TangentCheck]) -> (String, bool) {
    let mut text = String::from("tangent   finite-difference check at a sliding state\n");
    for c in ladder {
        text += &format!(
            "          h = {:.3e} µm: relative error {:.3e} ({} nodes in contact, {} slipping)\n",
            c.step_um, c.relative_error, c.nodes_in_contact, c.nodes_slipping
        );
    }
    let best = ladder.iter().map(|c| c.relative_error).fold(f64::INFINITY, f64::min);
    let ok = best <= TANGENT_TOLERANCE;
    text += &if ok {
        format!("          consistent: best {best:.2e} ≤ {TANGENT_TOLERANCE:.0e}\n")
    } else {
        format!("          INCONSISTENT: best {best:.2e} > {TANGENT_TOLERANCE:.0e} (a missing tangent term)\n")
    };
    (text, ok)
}
