//! A step's Newton solve relaxed in stages: a homotopy from the predictor to the step's own
//! problem.

use crate::error::FeError;
use crate::linear_solver::LinearSolver;
use crate::newton::{self, CellStep, Converged, NewtonSettings, NonlinearSystem};
use crate::sparse::CscMatrix;
use crate::state::{ResidualOffset, StepLoad};

/// Newton on the step from the predictor `u`, directly (`stages` = 1) or through `stages`
/// problems `R(u) − (1 − k/stages) R(u_pred) = 0`, k = 1…stages, each started from the last
/// one's solution: the predictor's out-of-balance force is released in equal parts, like a
/// load in load steps. On surface B (λ = 11.11 µm) the friction force building up in the
/// acceleration shears the 500 µm block, and the face must roll over an asperity of 3 µm
/// curvature radius by tenths of a µm per step; a single Newton solve then overshoots into the
/// stiff penalty, where the released parts converge. Iterations and times are summed.
pub fn solve_in_stages(
    system: &mut CellStep,
    solver: &mut dyn LinearSolver,
    matrix: &mut CscMatrix,
    u: &mut [f64],
    ns: &NewtonSettings,
    stages: usize,
) -> Result<Converged, FeError> {
    if stages <= 1 {
        return newton::solve(system, solver, matrix, u, &[], ns);
    }
    let mut r0 = vec![0.0; u.len()];
    system.evaluate(u, &mut r0, None, false)?;
    r0.iter_mut().for_each(|r| *r = -*r);
    let mut total = Converged::default();
    for k in 1..=stages {
        let scale = 1.0 - k as f64 / stages as f64;
        let mut staged = CellStep {
            model: &mut *system.model,
            state: &mut *system.state,
            load: StepLoad {
                offset: (k < stages).then_some(ResidualOffset { force: &r0, scale }),
                ..system.load
            },
        };
        let c = newton::solve(&mut staged, solver, matrix, u, &[], ns)?;
        total.iterations += c.iterations;
        total.chord_iterations += c.chord_iterations;
        total.factorisation_seconds += c.factorisation_seconds;
        total.solve_seconds += c.solve_seconds;
        total.residual_norm = c.residual_norm;
        total.loose |= c.loose;
        total.evaluation = c.evaluation;
    }
    Ok(total)
}
