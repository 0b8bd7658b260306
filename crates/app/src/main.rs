//! The `hysfric` command line.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use hysfric::fit_cmd::{run_fit, FitRequest};
use hysfric::output::{human_summary, write_run};
use hysfric::{AppError, Scene, Simulation};
use material::fit_pipeline::Window;
use material::prony_fit::FitTarget;

/// hysfric — finite-element prediction of the hysteretic part of rubber friction.
///
/// A 2D plane-strain periodic cell of rubber is pressed onto a rigid rough surface. Scenes are
/// RON files (see README.md, "Scene file"); every key except `surface` and `material` has a
/// default. Units: µm, MPa, s, mm/s, °C.
#[derive(Parser)]
#[command(name = "hysfric", version, about, long_about)]
struct Cli {
    /// Log progress (-v: info, -vv: every sliding step with its force, contact and top
    /// displacement, and every Newton iteration) to stderr.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (or, without one, the built-in default scene) and write its results.
    ///
    /// Writes DIR/summary.json and DIR/contact_pressure.csv and prints a short summary.
    Run {
        /// Scene file (RON). Omit it to run the built-in default scene.
        scene: Option<PathBuf>,
        /// Output directory [default: out/<scene name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scene key with a RON value, e.g. --set loading.pressure_mpa=0.3
        /// or --set 'surface=Sine(wavelength_um: 100.0, amplitude_um: 0.5)'. Repeatable.
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// Validate a scene and print the model it would build (DOFs, elements, surface, material).
    Check {
        /// Scene file (RON). Omit it to check the built-in default scene.
        scene: Option<PathBuf>,
        /// Override a scene key (as for `run`).
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// Write a material's master curves (E', E'', tan δ vs frequency) at several temperatures.
    ///
    /// Writes DIR/curves.csv (temperature_C,frequency_Hz,storage_MPa,loss_MPa,tan_delta) on a
    /// log grid 1e-8…1e16 Hz and DIR/curves.svg with 100 Hz and 900 Hz marked.
    Curves {
        /// Material file (RON), e.g. materials/one_term_example.ron.
        material: PathBuf,
        /// Temperatures, °C, comma separated.
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "-50,25,150",
            allow_hyphen_values = true
        )]
        temps: Vec<f64>,
        /// Output directory [default: out/<material name>].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Fit a Prony series to DMTA data (isotherms or a master curve) and write a material file.
    ///
    /// Isotherms (temperature_C,frequency_Hz,storage_MPa,loss_MPa) are shifted into a master
    /// curve at --tref and a WLF law is fitted; a master curve (frequency_Hz,storage_MPa,loss_MPa)
    /// is taken as it is. Writes MATERIAL.ron, MATERIAL.fit.md (the report) and MATERIAL.fit.svg.
    Fit {
        /// DMTA CSV file.
        data: PathBuf,
        /// Number of Prony terms.
        #[arg(long, default_value_t = 40)]
        terms: usize,
        /// What to fit: storage (E' only), tan-delta, or both (E' and tan δ jointly).
        #[arg(long, default_value = "both")]
        target: String,
        /// Reference temperature of the master curve, °C.
        #[arg(long, allow_hyphen_values = true)]
        tref: f64,
        /// Frequency window of interest LO,HI (Hz) where the fit must be best.
        #[arg(long, value_delimiter = ',')]
        window_hz: Option<Vec<f64>>,
        /// Temperatures (°C) at which the window applies [default: tref].
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        temps: Vec<f64>,
        /// Weight of tan δ against E' in a joint fit.
        #[arg(long, default_value_t = 3.0)]
        weight: f64,
        /// Bulk modulus of the rubber, MPa (does not relax).
        #[arg(long, default_value_t = 2000.0)]
        bulk_mpa: f64,
        /// Optimise the relaxation times too (slower; default: log-spaced over the data's span).
        #[arg(long)]
        free_times: bool,
        /// Material file to write [default: out/<data>_<target><terms>.ron].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Friction master curves µ(v, T) with the spectral (half-plane, small-strain) estimator.
    ///
    /// Writes DIR/mu_curves.csv (temperature_C,speed_mm_s,mu,contact_fraction,penetration_um,wall_s)
    /// and DIR/mu_curves.svg.
    Spectral {
        /// Scene file (RON); its surface, material and pressure are used.
        scene: PathBuf,
        /// Speed range LO..HI in mm/s, log-spaced.
        #[arg(long, default_value = "1e-4..1e2")]
        speeds: String,
        /// Number of speeds.
        #[arg(long, default_value_t = 50)]
        count: usize,
        /// Temperatures, °C.
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "-50,25,150",
            allow_hyphen_values = true
        )]
        temps: Vec<f64>,
        /// Grid points over the period.
        #[arg(long, default_value_t = 4096)]
        points: usize,
        /// Override a scene key (as for `run`).
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
        /// Output directory [default: out/<scene>_spectral].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run many scenes in parallel, resumably, and tabulate µ_force, µ_energy, µ0 and h.
    ///
    /// Each scene writes OUT/<scene>/; scenes whose summary.json exists are skipped. Writes
    /// OUT/table.md and OUT/table.csv.
    Sweep {
        /// Scene files and/or directories of scene files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Parallel jobs [default: number of cores].
        #[arg(long)]
        jobs: Option<usize>,
        /// Output directory.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// Override a key in every scene (as for `run`), e.g. --set mesh.contact_size_um=0.5
        /// for a quicker, coarser study. Repeatable.
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// Time a scene: run it several times and print the median time and its split.
    Bench {
        /// Scene file (RON). Omit it to time the built-in default scene.
        scene: Option<PathBuf>,
        /// Number of runs.
        #[arg(long, default_value_t = 5)]
        repeat: usize,
        /// Override a scene key (as for `run`).
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
    },
}

fn load(scene: &Option<PathBuf>, overrides: &[String]) -> Result<Scene, AppError> {
    match scene {
        Some(path) => Scene::load(path, overrides),
        None => Scene::default_scene(overrides),
    }
}

fn run(cli: Cli) -> Result<(), AppError> {
    match cli.command {
        Command::Run { scene, out, overrides } => {
            let s = load(&scene, &overrides)?;
            let name = scene
                .as_ref()
                .and_then(|p| p.file_stem())
                .map_or("default".into(), |n| n.to_string_lossy().to_string());
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(name));
            if let hysfric::scene::EstimatorSpec::Spectral { points } = s.estimator {
                let r = hysfric::spectral_cmd::run(&s, points, &dir)?;
                println!(
                    "spectral  µ = {:.5e}, contact fraction {:.4}, penetration {:.4} µm, max pressure {:.4} MPa ({} points, {} active-set iterations, {:.3} s)",
                    r.mu_spectral, r.contact_fraction, r.penetration_um, r.max_pressure_mpa, r.points, r.active_set_iterations, r.wall_s
                );
                println!(
                    "written   {}/summary.json, contact_pressure.csv, deformed_profile.csv",
                    dir.display()
                );
                return Ok(());
            }
            let result = Simulation::new(s)?.run()?;
            write_run(&dir, &result)?;
            print!("{}", human_summary(&result));
            println!(
                "written   {}/summary.json, {}/contact_pressure.csv",
                dir.display(),
                dir.display()
            );
        }
        Command::Check { scene, overrides } => {
            let s = load(&scene, &overrides)?;
            if let hysfric::scene::EstimatorSpec::Spectral { points } = s.estimator {
                let surface = s.surface.build_in(s.base_dir.as_deref())?;
                let lv = s.material.linear_viscoelastic(s.base_dir.as_deref())?;
                println!("scene is valid (spectral estimator)");
                println!("surface   {}", surface.describe());
                println!(
                    "material  G0 = {:.4} MPa, K = {} MPa, {} Prony terms",
                    lv.shear,
                    lv.bulk,
                    lv.prony.len()
                );
                println!("grid      {points} points over {} µm", surface.period());
                println!(
                    "loading   p = {} MPa, v = {} mm/s, T = {} °C",
                    s.loading.pressure_mpa, s.loading.speed_mm_s, s.temperature_c
                );
                return Ok(());
            }
            let sim = Simulation::new(s.clone())?;
            let m = sim.model();
            println!("scene is valid");
            println!("surface   {}", m.surface.describe());
            println!("material  {}", m.law.name());
            println!("contact   {}", m.contact.as_ref().map_or("none".into(), |c| c.name()));
            println!("solver    {}", sim.solver_name());
            println!(
                "mesh      {} elements, {} nodes ({} hanging), {} layers, contact element {:.4} µm, max aspect {:.2}",
                m.mesh.elements.len(),
                m.mesh.nodes.len(),
                m.mesh.hanging.len(),
                m.mesh.layers,
                m.mesh.contact_size,
                m.mesh.max_aspect_ratio()
            );
            println!("unknowns  {} DOFs", m.size());
            println!(
                "loading   p = {} MPa, v = {} mm/s, T = {} °C",
                s.loading.pressure_mpa, s.loading.speed_mm_s, s.temperature_c
            );
        }
        Command::Curves { material, temps, out } => {
            let spec = material::spec::MaterialSpec::load(&material).map_err(|e| AppError::Invalid(e.to_string()))?;
            let lv = spec
                .linear_viscoelastic(material.parent())
                .map_err(|e| AppError::Invalid(e.to_string()))?;
            let name = material
                .file_stem()
                .map_or("material".into(), |n| n.to_string_lossy().to_string());
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&name));
            let points = hysfric::curves::curves(&lv, &temps)?;
            hysfric::curves::write_curves(&dir, &points, &temps, &format!("{name}: master curves"))?;
            for &t in &temps {
                for f in [100.0, 900.0] {
                    let m = lv.tensile_modulus(f, t).map_err(|e| AppError::Invalid(e.to_string()))?;
                    println!(
                        "{t:>7} °C {f:>5} Hz: E' = {:.4e} MPa, E'' = {:.4e} MPa, tan δ = {:.4}",
                        m.storage,
                        m.loss,
                        m.tan_delta()
                    );
                }
            }
            println!("written   {}/curves.csv, {}/curves.svg", dir.display(), dir.display());
        }
        Command::Fit {
            data,
            terms,
            target,
            tref,
            window_hz,
            temps,
            weight,
            bulk_mpa,
            free_times,
            out,
        } => {
            let target = match target.as_str() {
                "storage" => FitTarget::Storage,
                "tan-delta" => FitTarget::TanDelta,
                "both" => FitTarget::Both,
                other => {
                    return Err(AppError::Invalid(format!(
                        "--target {other}: use storage, tan-delta or both"
                    )))
                }
            };
            let stem = data
                .file_stem()
                .map_or("fit".into(), |n| n.to_string_lossy().to_string());
            let tname = match target {
                FitTarget::Storage => "storage",
                FitTarget::TanDelta => "tandelta",
                FitTarget::Both => "joint",
            };
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}_{tname}{terms}.ron")));
            let window = match window_hz.as_deref() {
                None => None,
                Some([lo, hi]) => Some(Window {
                    lo_hz: *lo,
                    hi_hz: *hi,
                    temps_c: temps.clone(),
                }),
                Some(_) => return Err(AppError::Invalid("--window-hz takes two frequencies: LO,HI".into())),
            };
            let req = FitRequest {
                data,
                terms,
                target,
                tref_c: tref,
                window,
                weight,
                bulk_mpa,
                free_times,
                out: out.clone(),
            };
            let o = run_fit(&req)?;
            print!("{}", hysfric::fit_cmd::report(&req, &o));
            println!(
                "
written   {} (+ .fit.md, .fit.svg)",
                out.display()
            );
        }
        Command::Spectral {
            scene,
            speeds,
            count,
            temps,
            points,
            overrides,
            out,
        } => {
            let s = Scene::load(&scene, &overrides)?;
            let name = scene
                .file_stem()
                .map_or("scene".into(), |n| n.to_string_lossy().to_string());
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{name}_spectral")));
            let v = hysfric::spectral_cmd::parse_speeds(&speeds, count)?;
            let t = Instant::now();
            let all = hysfric::spectral_cmd::master_curves(&s, points, &v, &temps, &dir)?;
            for temp in &temps {
                let best = all.iter().filter(|r| r.temperature_c == *temp).fold(
                    None::<&hysfric::spectral_cmd::SpectralSummary>,
                    |b, r| match b {
                        Some(b) if b.mu_spectral >= r.mu_spectral => Some(b),
                        _ => Some(r),
                    },
                );
                if let Some(b) = best {
                    println!("{temp:>7} °C: µ max {:.4e} at {:.3e} mm/s", b.mu_spectral, b.speed_mm_s);
                }
            }
            println!(
                "{} solves of {points} points in {:.2} s; written {}/mu_curves.csv, mu_curves.svg",
                all.len(),
                t.elapsed().as_secs_f64(),
                dir.display()
            );
        }
        Command::Sweep {
            inputs,
            jobs,
            out,
            overrides,
        } => {
            let files = hysfric::sweep::collect_scenes(&inputs)?;
            let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            let table = hysfric::sweep::sweep(&files, &out, jobs, &overrides)?;
            print!("{table}");
            println!("written   {}/table.md, {}/table.csv", out.display(), out.display());
        }
        Command::Bench {
            scene,
            repeat,
            overrides,
        } => {
            let s = load(&scene, &overrides)?;
            let mut walls = Vec::new();
            let mut last = None;
            for _ in 0..repeat.max(1) {
                let t = Instant::now();
                let r = Simulation::new(s.clone())?.run()?;
                walls.push(t.elapsed().as_secs_f64());
                last = Some(r);
            }
            walls.sort_by(f64::total_cmp);
            if let Some(r) = last {
                let t = r.summary.timings;
                println!(
                    "{} runs: median {:.4} s, min {:.4} s, max {:.4} s; {} DOFs, {} Newton iterations; last run: mesh {:.4}, assembly {:.4}, factorisation {:.4}, solve {:.4} s",
                    walls.len(),
                    walls[walls.len() / 2],
                    walls[0],
                    walls[walls.len() - 1],
                    r.summary.dofs,
                    r.summary.newton_iterations,
                    t.mesh_s,
                    t.assembly_s,
                    t.factorisation_s,
                    t.solve_s
                );
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| level.into());
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
