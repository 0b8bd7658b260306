//! `hysfric bench --passes`: what the parts of one sliding step cost, measured in one process.
//!
//! After the scene's indentation, the parts of a sliding step (the scene's slide increment and
//! time step, from the indented field) run in turn `--repeat` times: an assembly pass with the
//! tangent (a Newton iteration's trial), one without (a chord step's trial), the energy pass
//! it replaced and the booking of the energies that replaces it, a numeric factorisation and a
//! solve. Interleaving them makes their ratios hold while the machine's speed drifts; the
//! medians are printed in milliseconds and in factorisations. The factorisation and the solve
//! are also timed with a reference backend beside the run's own, and the two solutions are
//! compared: the whole (one-thread) LDLᵀ beside the LDLᵀ, which may be the two-way one
//! (`fe_core::solvers::two_way`), and faer's LU beside GMRES on the symmetric part's LDLᵀ
//! (a Coulomb interface, `fe_core::solvers::SymmetricPartGmres`).

use std::time::Instant;

use fe_core::indentation::indent;
use fe_core::{LinearSolver, StepLoad};

use crate::cli::BenchArgs;
use crate::error::AppError;
use crate::simulation::Simulation;
use crate::wiring;

/// The parts timed, in the order they run each round (and the names it prints).
pub const PASS_PARTS: [&str; 8] = [
    "assembly with tangent",
    "assembly without tangent",
    "energy pass (evaluation)",
    "energy booking",
    "numeric factorisation",
    "solve",
    "reference factorisation",
    "reference solve",
];

pub fn passes(args: &BenchArgs) -> Result<(), AppError> {
    let scene = super::load(args.scene.as_deref(), &args.overrides)?;
    let mut simulation = Simulation::new(scene.clone())?;
    let (model, solver) = simulation.model_and_solver();
    let sliding = wiring::sliding_settings(&scene, model.surface.as_ref(), model.mesh.contact_size);
    if sliding.speed <= 0.0 {
        return Err(AppError::Invalid(
            "bench --passes times a sliding step: the scene needs loading.speed_mm_s > 0".into(),
        ));
    }
    let (mut state, _) = indent(
        model,
        solver,
        scene.loading.pressure_mpa,
        &wiring::indentation_settings(&scene),
    )?;
    let ds = sliding.slide_increment;
    let step = StepLoad {
        dt: ds / sliding.speed,
        shift: state.shift - ds,
        load: state.load,
        friction: model.has_interface_friction(),
        ..StepLoad::default()
    };
    let u = state.u.clone();
    let n = u.len();
    let (mut r, mut x, mut k) = (vec![0.0; n], vec![0.0; n], model.matrix());
    // The reference beside the run's own backend (none beside the LU or the iterative CG).
    let (mut reference, reference_name): (Option<Box<dyn LinearSolver>>, &str) = match solver.name() {
        "faer-ldlt" => (Some(Box::new(fe_core::solvers::FaerLdlt::whole())), "the whole LDLᵀ"),
        "ldlt-gmres" => (Some(Box::new(fe_core::solvers::FaerLu::default())), "faer's LU"),
        _ => (None, ""),
    };
    let mut x_whole: Vec<f64> = vec![0.0; n];
    let rounds = args.repeat.max(3) as usize;
    let mut times: Vec<Vec<f64>> = vec![Vec::with_capacity(rounds); PASS_PARTS.len()];
    // One round more than counted: the first warms the caches and the symbolic analysis.
    for round in 0..=rounds {
        let mut t = [0.0; PASS_PARTS.len()];
        let clock = Instant::now();
        model.evaluate(&mut state, &step, &u, &mut r, Some(&mut k), false)?;
        t[0] = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let stress_only = model.evaluate(&mut state, &step, &u, &mut r, None, false)?;
        t[1] = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        model.evaluate(&mut state, &step, &u, &mut x, None, true)?;
        t[2] = clock.elapsed().as_secs_f64();
        // Booking reads what the stress-only pass wrote: run it again first, untimed.
        model.evaluate(&mut state, &step, &u, &mut x, None, false)?;
        let clock = Instant::now();
        let booked = model.book_energies(&mut state, &step, &stress_only);
        t[3] = clock.elapsed().as_secs_f64();
        if booked.is_none() {
            t[3] = f64::NAN;
        }
        [t[4], t[5]] = factorise_and_solve(&mut *solver, &k, &r, &mut x)?;
        [t[6], t[7]] = match reference.as_mut() {
            Some(reference) => factorise_and_solve(reference.as_mut(), &k, &r, &mut x_whole)?,
            None => [f64::NAN; 2],
        };
        if round > 0 {
            times.iter_mut().zip(t).for_each(|(v, t)| v.push(t));
        }
    }
    let medians: Vec<f64> = times
        .iter_mut()
        .map(|v| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        })
        .collect();
    let factorisation = medians[4];
    let scale = x_whole.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let difference = x.iter().zip(&x_whole).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    let agreement = match reference {
        Some(_) => format!(
            ", its solution off the reference's ({reference_name}) by {:.1e} (largest difference over largest entry)",
            if scale > 0.0 { difference / scale } else { difference }
        ),
        None => String::new(),
    };
    println!(
        "{} DOFs, {} elements, slide increment {:.4} µm, {} rounds (medians; {} thread(s)); backend {}{}:",
        n,
        model.mesh.elements.len(),
        ds,
        rounds,
        rayon::current_num_threads(),
        solver.name(),
        agreement,
    );
    for (i, (part, m)) in PASS_PARTS.iter().zip(&medians).enumerate() {
        if m.is_nan() && i >= 6 {
            println!(
                "  {part:<26} not timed: no reference beside the run's backend {}",
                solver.name()
            );
        } else if m.is_nan() {
            println!("  {part:<26} not available for this law (the energy pass runs instead)");
        } else {
            println!(
                "  {part:<26} {:>9.3} ms  {:>6.2} factorisations",
                1e3 * m,
                m / factorisation
            );
        }
    }
    Ok(())
}

/// Seconds of one numeric factorisation of `k` by `solver` and of one solve of `k x = r`.
fn factorise_and_solve(
    solver: &mut dyn LinearSolver,
    k: &fe_core::sparse::CscMatrix,
    r: &[f64],
    x: &mut [f64],
) -> Result<[f64; 2], AppError> {
    let clock = Instant::now();
    solver.factorize(k).map_err(fe_core::FeError::from)?;
    let factorisation = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    solver.solve(r, x).map_err(fe_core::FeError::from)?;
    Ok([factorisation, clock.elapsed().as_secs_f64()])
}
