//! `fe_core::sliding::slide_monitored` as a library: a slide stopped at a step boundary and
//! resumed from its `SlideCheckpoint` ends in the uninterrupted slide's state and record, bit
//! for bit; a slide whose linear solver fails for good reports where (time, slide, step,
//! each attempt's residual) and hands its monitor the record up to the last converged step.

mod common;

use contact::Penalty;
use fe_core::dofs::TopCondition;
use fe_core::element::Volumetric;
use fe_core::indentation::{indent, IndentationSettings};
use fe_core::linear_solver::SolveStats;
use fe_core::mesh::{CellMesh, MeshSettings};
use fe_core::model::{CellModel, CellParts};
use fe_core::sliding::{
    slide_monitored, Boundary, SlideBegin, SlideCheckpoint, SlideEnd, SlideMonitor, SlidingReport, SlidingSettings,
    SlidingStart, Unmonitored,
};
use fe_core::solvers::FaerLdlt;
use fe_core::sparse::CscMatrix;
use fe_core::{CellState, Constitutive, FeError, LinearSolver, SolverError};
use postproc::friction::ForceEstimator;

/// The common two-term rubber with a third, fast branch (τ = 1e−8 s) that relaxes within every
/// slide step (Δt ≥ 746 τ: an instant branch, which the law does not store), so that the
/// resumed and the uninterrupted states are compared with instant branches in them.
fn rubber() -> material::Viscoelastic {
    common::rubber(&[(0.6, 1e-3), (0.2, 1e-1), (0.1, 1e-8)])
}

/// A viscoelastic cell (λ = 20 µm, 20 µm high, three Prony terms) indented to 0.5 MPa on a
/// sine of amplitude 0.5 µm, with a Coulomb interface of friction `mu` (0: frictionless).
fn indented(mu: f64) -> (CellModel, CellState) {
    let law = rubber();
    let lambda = 20.0;
    let mesh = CellMesh::build(&MeshSettings::new(lambda, 20.0, 0.5)).unwrap();
    let stiffness = contact::default_stiffness(10.0, law.plane_strain_modulus(), 0.5);
    let parts = CellParts {
        mesh,
        law: Box::new(law),
        contact: Some(Box::new(Penalty::new(stiffness).unwrap().with_friction(mu).unwrap())),
        surface: Box::new(surface::Sine::new(lambda, 0.5).unwrap()),
        volumetric: Volumetric::MeanDilatation,
        top: TopCondition::SharedVertical,
    };
    let mut model = CellModel::new(parts).unwrap();
    let (state, _) = indent(
        &mut model,
        &mut FaerLdlt::default(),
        0.5,
        &IndentationSettings::default(),
    )
    .unwrap();
    (model, state)
}

fn settings() -> SlidingSettings {
    SlidingSettings {
        speed: 1e4,
        acceleration_time: 1e-3,
        slide_increment: 0.5,
        max_periods: 2,
        min_periods: 2,
        steady_tolerance: 1e-3,
        relative_tolerance: 1e-8,
        relative_increment_tolerance: fe_core::sliding::DEFAULT_RELATIVE_INCREMENT_TOLERANCE,
        newton: Default::default(),
    }
}

fn observe(_: &CellModel, _: &CellState) -> (f64, f64) {
    (0.0, 0.0)
}

/// Stops at step `at`, keeping the checkpoint; records what `failed` was given.
struct StopAt {
    at: usize,
    kept: Option<SlideCheckpoint>,
    failed: Option<SlidingReport>,
}

impl SlideMonitor for StopAt {
    fn boundary(&mut self, steps: usize) -> Boundary {
        if steps == self.at {
            Boundary::Stop
        } else {
            Boundary::Continue
        }
    }
    fn checkpoint(&mut self, c: &SlideCheckpoint) -> Result<(), FeError> {
        self.kept = Some(c.clone());
        Ok(())
    }
    fn failed(&mut self, report: &SlidingReport) {
        self.failed = Some(report.clone());
    }
}

fn start(state: CellState) -> SlideBegin {
    SlideBegin::Start(state, SlidingStart::default())
}

/// LDLᵀ, or LU for the non-symmetric tangent of a Coulomb interface.
fn solver(mu: f64) -> Box<dyn LinearSolver> {
    if mu > 0.0 {
        Box::new(fe_core::solvers::FaerLu::default())
    } else {
        Box::new(FaerLdlt::default())
    }
}

fn whole_slide(mu: f64) -> (CellState, SlidingReport) {
    let (mut model, state) = indented(mu);
    let end = slide_monitored(
        &mut model,
        solver(mu).as_mut(),
        start(state),
        &settings(),
        &observe,
        &ForceEstimator,
        &mut Unmonitored,
    )
    .unwrap();
    let SlideEnd::Finished(state, report) = end else {
        panic!("an unmonitored slide runs to its end")
    };
    (state, report)
}

/// Frictionless, and with a Coulomb interface of µ_i = 0.3 (stick points, LU); stopped in the
/// constant-speed periods (step 17) and, for the frictionless cell, in the acceleration
/// (step 3).
#[test]
fn a_resumed_slide_ends_where_the_whole_one_does() {
    for (mu, at) in [(0.0, 17), (0.0, 3), (0.3, 17)] {
        resumed_equals_whole(mu, at);
    }
}

fn resumed_equals_whole(mu: f64, at: usize) {
    let (whole_state, whole) = whole_slide(mu);
    assert!(whole.steps > 40, "{} steps", whole.steps);
    // Stop at step 17 (inside the constant-speed periods), then resume on a fresh model, as
    // a resumed run rebuilds it from the scene.
    let (mut model, state) = indented(mu);
    let mut monitor = StopAt {
        at,
        kept: None,
        failed: None,
    };
    let s = settings();
    let end = slide_monitored(
        &mut model,
        solver(mu).as_mut(),
        start(state),
        &s,
        &observe,
        &ForceEstimator,
        &mut monitor,
    )
    .unwrap();
    let SlideEnd::Stopped(stopped) = end else {
        panic!("the monitor stopped it")
    };
    assert_eq!(Some(&stopped), monitor.kept.as_ref());
    assert_eq!(stopped.report.steps, at);
    assert!((stopped.slid_um() - whole.history.samples[at].slide_um).abs() < 1e-12);
    let (mut fresh, _) = indented(mu);
    let end = slide_monitored(
        &mut fresh,
        solver(mu).as_mut(),
        SlideBegin::Resume(Box::new(stopped)),
        &s,
        &observe,
        &ForceEstimator,
        &mut Unmonitored,
    )
    .unwrap();
    let SlideEnd::Finished(state, report) = end else {
        panic!("runs to its end")
    };
    let untimed = |mut r: SlidingReport| {
        r.factorisation_seconds = 0.0;
        r.solve_seconds = 0.0;
        r
    };
    assert_eq!(
        untimed(report),
        untimed(whole),
        "the record, bit for bit (timings aside)"
    );
    assert_eq!(state, whole_state, "the state, bit for bit");
}

/// FaerLdlt that refuses every factorisation after the first `allowed`.
struct Failing {
    inner: FaerLdlt,
    allowed: usize,
}

impl LinearSolver for Failing {
    fn name(&self) -> &str {
        "failing"
    }
    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        if self.allowed == 0 {
            return Err(SolverError::Factorisation {
                solver: "failing".into(),
                reason: "a test double".into(),
            });
        }
        self.allowed -= 1;
        self.inner.factorize(a)
    }
    fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
        self.inner.solve(b, x)
    }
}

#[test]
fn a_failed_slide_says_where_and_keeps_its_record() {
    let (_, whole) = whole_slide(0.0);
    let (mut model, state) = indented(0.0);
    let mut solver = Failing {
        inner: FaerLdlt::default(),
        allowed: 40,
    };
    let mut monitor = StopAt {
        at: usize::MAX,
        kept: None,
        failed: None,
    };
    let err = slide_monitored(
        &mut model,
        &mut solver,
        start(state),
        &settings(),
        &observe,
        &ForceEstimator,
        &mut monitor,
    )
    .unwrap_err();
    let FeError::SlideFailed {
        step,
        slid_um,
        residuals,
        ..
    } = &err
    else {
        panic!("{err}")
    };
    let kept = monitor.failed.expect("the monitor got the record");
    assert_eq!(*step, kept.steps + 1);
    assert!(kept.steps > 0, "some steps converged before the solver failed");
    assert_eq!(residuals.len(), 10, "one per attempt: {err}");
    assert!((slid_um - kept.history.samples.last().unwrap().slide_um).abs() < 1e-12);
    // What was computed is what the whole slide computed up to there.
    assert_eq!(
        kept.history.samples[..],
        whole.history.samples[..kept.history.samples.len()]
    );
    let message = err.to_string();
    assert!(
        message.contains(&format!("(step {step}")) && message.contains("a test double"),
        "{message}"
    );
}
