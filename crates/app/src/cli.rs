//! The command line, parsed by clap: one argument struct per subcommand (the help text is
//! these doc comments).

// The doc comments are the `--help` text, written for the terminal: `out/<scene name>` is not
// an HTML tag.
#![allow(rustdoc::invalid_html_tags)]

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use material::prony_fit::FitTarget;

/// hysfric — finite-element prediction of the hysteretic part of rubber friction.
///
/// A 2D plane-strain periodic cell of rubber is pressed onto a rigid rough surface. Scenes are
/// RON files (see docs/usage.md); every key except `surface` and `material` has a
/// default. Units: µm, MPa, s, mm/s, °C.
#[derive(Parser)]
#[command(
    name = "hysfric",
    version,
    about,
    long_about,
    after_help = "A first tour:
  hysfric run                          # default scene: sine A, 40-term EPDM, 25 °C, 10 mm/s
  hysfric example sine --out my.ron    # a commented starter scene to edit
  hysfric run my.ron --out out/my      # results, report.html, plots and ParaView files in out/my
  hysfric sweep scenes/paper --jobs 2  # the study's scenes, with a table and µ(T)
Each subcommand's --help shows its own examples."
)]
pub struct Cli {
    /// More logs on stderr (-v: info, -vv: every sliding step with its force, contact and top
    /// displacement, and every Newton iteration); progress shows without it.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
    /// No progress and no warnings: only errors (and the results a command prints).
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Logs as JSON lines on stderr (one object per event, for log collectors); no progress bar.
    #[arg(long, global = true)]
    pub log_json: bool,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Run a scene (or, without one, the built-in default scene) and write its results.
    ///
    /// Writes DIR/summary.json, DIR/report.html (and .md) with its plots, the CSV tables and
    /// ParaView files (DIR/run.pvd), and prints a short summary.
    /// Ctrl-C or SIGTERM while sliding writes DIR/checkpoint.bin at the end of the step and
    /// stops (exit code 130); `hysfric run SCENE --resume DIR` continues it to the same result.
    #[command(after_help = "Examples:
  hysfric run                                    # the built-in default scene into out/default/
  hysfric run scenes/paper/A_25C_joint40.ron --out out/a25
  hysfric run my.ron --set temperature_c=-35 --set mesh.contact_size_um=0.5
  hysfric run my.ron --set procedure=SteadyState  # the steady state in the surface frame
  hysfric run my.ron --resume out/my             # continue a run stopped by Ctrl-C or a kill
Open DIR/report.html for the results with plots, DIR/run.pvd in ParaView for the fields.")]
    Run(RunArgs),
    /// Validate a scene and print the model it would build (DOFs, elements, surface, material).
    #[command(after_help = "Examples:
  hysfric check scenes/paper/AB_25C_joint40.ron
  hysfric check my.ron --tangent                 # finite-difference check of the tangent")]
    Check(CheckArgs),
    /// Write a material's master curves (E', E'', tan δ vs frequency) at several temperatures.
    ///
    /// Writes DIR/curves.csv (temperature_C,frequency_Hz,storage_MPa,loss_MPa,tan_delta) on a
    /// log grid 1e-8…1e16 Hz and DIR/curves.svg with 100 Hz and 900 Hz marked.
    #[command(after_help = "Example:
  hysfric curves materials/epdm_joint40.ron --temps -50,25,150 --out out/curves")]
    Curves(CurvesArgs),
    /// Fit a Prony series to DMTA data (isotherms or a master curve) and write a material file.
    ///
    /// Isotherms (temperature_C,frequency_Hz,storage_MPa,loss_MPa) are shifted into a master
    /// curve at --tref and a WLF law is fitted; a master curve (frequency_Hz,storage_MPa,loss_MPa)
    /// is taken as it is. Writes MATERIAL.ron, MATERIAL.fit.md (the report) and MATERIAL.fit.svg.
    #[command(after_help = "Examples:
  hysfric fit data/epdm_isotherms.csv --tref -45 --terms 40 --target both --out my/epdm40.ron
  hysfric fit data/epdm_master_m45C.csv --tref -45 --terms 10 --target storage")]
    Fit(FitArgs),
    /// Friction master curves µ(v, T) with the spectral (half-plane, small-strain) estimator.
    ///
    /// Writes DIR/mu_curves.csv (temperature_C,speed_mm_s,mu,contact_fraction,penetration_um,wall_s)
    /// and DIR/mu_curves.svg.
    #[command(after_help = "Example:
  hysfric spectral scenes/paper/A_25C_joint40.ron --speeds 1e-3..1e2 --count 30 --temps -50,25,150")]
    Spectral(SpectralArgs),
    /// Run many scenes as one study, here (in parallel) or as a SLURM job array.
    ///
    /// Every scene is resolved once, with each --set applied and material files inlined, into
    /// OUT/scenes/NNNN.ron; OUT/manifest.json maps each to OUT/<scene>/ and its scene hash.
    /// A scene whose OUT/<scene>/summary.json is a complete run of the same hash is skipped;
    /// one that failed is rerun only with --retry-failed. Writes OUT/table.md and
    /// OUT/table.csv; exits 2 when any scene failed.
    ///
    /// With --slurm DIR nothing runs here: DIR/sweep.sbatch (a job array, one task per scene)
    /// is written beside the manifest, and submitted with --submit. `--collect DIR` builds
    /// the same table from whatever has finished and lists the failed and missing tasks;
    /// `--resubmit` submits only those.
    #[command(after_help = "Examples:
  hysfric sweep scenes/paper --jobs 2 --out out/paper       # here; rerun to finish what is missing
  hysfric sweep scenes/paper --set mesh.contact_size_um=1.0 --slurm /shared/study --array-limit 8 --submit
  hysfric sweep --collect /shared/study --resubmit          # table so far; resubmit failed and lost tasks
  hysfric sweep scenes/paper/A_25C_joint40.ron --set procedure=SteadyState --temperatures 150,25,0,-35,-45,-50
OUT/report.html links every run's report; OUT/mu_temperature.svg plots µ(T) beside the study's Table 3.")]
    Sweep(SweepArgs),
    /// Time a scene: run it several times and print the median time and its split; or, with
    /// --ladder, run the refinement ladder behind the presets' errors and times; or, with
    /// --passes, time the parts of one sliding step.
    #[command(after_help = "Examples:
  hysfric bench --repeat 3 --set mesh.contact_size_um=0.5
  hysfric bench --passes --repeat 30           # one sliding step's parts, in factorisations
  hysfric bench --ladder --out out/ladder       # the presets' errors and times (docs/presets.md)")]
    Bench(BenchArgs),
    /// µ(v) or µ(T) of a scene with the steady-state procedure, by continuation.
    ///
    /// One mesh serves every point (the face graded over all their contact patches) and each
    /// solve starts from the previous point's converged state. Writes DIR/steady_curve.csv
    /// (speed_mm_s or temperature_C, mu_force, mu_energy, contact_fraction, iterations,
    /// linear_iterations, continued, wall_s).
    #[command(after_help = "Examples:
  hysfric steady-curve scenes/paper/A_25C_joint40.ron --speeds 0.1,1,10,100
  hysfric steady-curve scenes/paper/A_25C_joint40.ron --temperatures -50,-35,0,25,150")]
    SteadyCurve(SteadyCurveArgs),
    /// Write a commented starter scene (and the files it refers to); without NAME, list them.
    #[command(after_help = "Examples:
  hysfric example                                  # the list
  hysfric example fit --out my/fit.ron && hysfric run my/fit.ron")]
    Example(ExampleArgs),
}

/// `hysfric example`.
#[derive(Args)]
pub struct ExampleArgs {
    /// Which example; omit it for the list.
    #[arg(value_enum)]
    pub name: Option<ExampleName>,
    /// Write the scene to FILE (its companion files beside it) instead of printing it.
    #[arg(long, value_name = "FILE", requires = "name")]
    pub out: Option<std::path::PathBuf>,
}

/// The starter scenes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExampleName {
    /// A rubber block slid over a rigid sine.
    Sine,
    /// Two superposed harmonics (the study's A+B).
    Superposed,
    /// A measured profile (CSV).
    Measured,
    /// A viscoelastic rubber from a Prony fit.
    Fit,
    /// The steady-state sliding procedure.
    Steady,
}

/// `hysfric steady-curve`.
#[derive(Args)]
pub struct SteadyCurveArgs {
    /// Scene file (RON).
    pub scene: PathBuf,
    /// Speeds, mm/s, comma separated, in the order to solve them (neighbours close together).
    #[arg(
        long,
        value_delimiter = ',',
        conflicts_with = "temperatures",
        required_unless_present = "temperatures"
    )]
    pub speeds: Vec<f64>,
    /// Temperatures, °C, comma separated, in the order to solve them.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub temperatures: Vec<f64>,
    /// Start every point from its own indentation (no continuation; for comparison).
    #[arg(long)]
    pub cold: bool,
    /// Override a scene key (as for `run`).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Output directory [default: out/<scene>_steady_curve].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `hysfric run`.
#[derive(Args)]
pub struct RunArgs {
    /// Scene file (RON). Omit it to run the built-in default scene.
    pub scene: Option<PathBuf>,
    /// Output directory [default: out/<scene name>].
    #[arg(long, conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    /// Continue the interrupted run in DIR from its checkpoint.bin (written every
    /// output.checkpoint_every sliding steps and on Ctrl-C or SIGTERM), into DIR. Give the
    /// same scene and --set as the first run: a checkpoint of another scene is refused.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Continue from OUT/checkpoint.bin when it is a checkpoint of this very scene, else start
    /// afresh (what sweep and SLURM tasks do).
    #[arg(long, conflicts_with = "resume")]
    pub resume_if_found: bool,
    /// Override a scene key with a RON value, e.g. --set loading.pressure_mpa=0.3
    /// or --set 'surface=Sine(wavelength_um: 100.0, amplitude_um: 0.5)'. Repeatable.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Do nothing when the output directory already holds a complete run of this very scene
    /// (the same resolved-scene hash in its summary.json); a failed run or another scene's
    /// is run again.
    #[arg(long)]
    pub skip_done: bool,
}

/// `hysfric check`.
#[derive(Args)]
pub struct CheckArgs {
    /// Scene file (RON). Omit it to check the built-in default scene.
    pub scene: Option<PathBuf>,
    /// Also indent the cell and check the assembled tangent (elements, contact, Coulomb
    /// interface) against central differences of the residual at a sliding state; exits
    /// with code 2 when it is inconsistent.
    #[arg(long)]
    pub tangent: bool,
    /// Override a scene key (as for `run`).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
}

/// The temperatures a curve family is drawn at (`curves`, `spectral`).
#[derive(Args)]
pub struct Temperatures {
    /// Temperatures, °C, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "-50,25,150",
        allow_hyphen_values = true
    )]
    pub temps: Vec<f64>,
}

/// `hysfric curves`.
#[derive(Args)]
pub struct CurvesArgs {
    /// Material file (RON), e.g. materials/one_term_example.ron.
    pub material: PathBuf,
    /// Temperatures.
    #[command(flatten)]
    pub temperatures: Temperatures,
    /// Output directory [default: out/<material name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// What `hysfric fit --target` fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Target {
    /// E' only.
    Storage,
    /// tan δ only.
    TanDelta,
    /// E' and tan δ jointly.
    Both,
}

impl Target {
    /// The tag in the default output file name (`<data>_<tag><terms>.ron`).
    pub fn file_tag(self) -> &'static str {
        match self {
            Target::Storage => "storage",
            Target::TanDelta => "tandelta",
            Target::Both => "joint",
        }
    }
}

impl From<Target> for FitTarget {
    fn from(t: Target) -> Self {
        match t {
            Target::Storage => FitTarget::Storage,
            Target::TanDelta => FitTarget::TanDelta,
            Target::Both => FitTarget::Both,
        }
    }
}

/// `hysfric fit`.
#[derive(Args)]
pub struct FitArgs {
    /// DMTA CSV file.
    pub data: PathBuf,
    /// Number of Prony terms.
    #[arg(long, default_value_t = 40)]
    pub terms: usize,
    /// What to fit: storage (E' only), tan-delta, or both (E' and tan δ jointly).
    #[arg(long, value_enum, default_value_t = Target::Both)]
    pub target: Target,
    /// Reference temperature of the master curve, °C.
    #[arg(long, allow_hyphen_values = true)]
    pub tref: f64,
    /// Frequency window of interest LO,HI (Hz) where the fit must be best.
    #[arg(long, value_delimiter = ',')]
    pub window_hz: Option<Vec<f64>>,
    /// Temperatures (°C) at which the window applies [default: tref].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub temps: Vec<f64>,
    /// Weight of tan δ against E' in a joint fit.
    #[arg(long, default_value_t = 3.0)]
    pub weight: f64,
    /// Bulk modulus of the rubber, MPa (does not relax) [default: max(2000, 2 × the data's
    /// largest E'), which fits glassy polymer data too; the report states the value taken].
    #[arg(long)]
    pub bulk_mpa: Option<f64>,
    /// Optimise the relaxation times too (slower; default: log-spaced over the data's span).
    #[arg(long)]
    pub free_times: bool,
    /// Material file to write [default: out/<data>_<target><terms>.ron].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `hysfric spectral`.
#[derive(Args)]
pub struct SpectralArgs {
    /// Scene file (RON); its surface, material and pressure are used.
    pub scene: PathBuf,
    /// Speed range LO..HI in mm/s, log-spaced.
    #[arg(long, default_value = "1e-4..1e2")]
    pub speeds: String,
    /// Number of speeds.
    #[arg(long, default_value_t = 50)]
    pub count: usize,
    /// Temperatures.
    #[command(flatten)]
    pub temperatures: Temperatures,
    /// Grid points over the period.
    #[arg(long, default_value_t = 4096)]
    pub points: usize,
    /// Override a scene key (as for `run`).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Output directory [default: out/<scene>_spectral].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `hysfric sweep`.
#[derive(Args)]
pub struct SweepArgs {
    /// Scene files and/or directories of scene files.
    #[arg(required_unless_present = "collect", conflicts_with = "collect")]
    pub inputs: Vec<PathBuf>,
    /// Run every scene at each of these temperatures, °C, comma separated: one task per
    /// point, named <scene>_<T>C (m for minus). A steady-state scene's points share one mesh
    /// and, in a local sweep, each starts from the previous point's solution (continuation):
    /// give them in an order where neighbours are close.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, conflicts_with = "speeds")]
    pub temperatures: Vec<f64>,
    /// As --temperatures, for sliding speeds, mm/s (tasks <scene>_v<V>mm_s).
    #[arg(long, value_delimiter = ',')]
    pub speeds: Vec<f64>,
    /// Parallel jobs, at least 1 [default: number of cores].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..), conflicts_with = "slurm")]
    pub jobs: Option<u64>,
    /// Output directory (the study directory).
    #[arg(long, default_value = "out/sweep", conflicts_with = "slurm")]
    pub out: PathBuf,
    /// Override a key in every scene (as for `run`), e.g. --set mesh.contact_size_um=0.5
    /// for a quicker, coarser study. Repeatable.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Rerun the scenes that failed in an earlier sweep into the same directory (the others
    /// that are done stay done).
    #[arg(long)]
    pub retry_failed: bool,
    /// Write the study into DIR as a SLURM job array (DIR/sweep.sbatch) instead of running it.
    #[arg(long, value_name = "DIR")]
    pub slurm: Option<PathBuf>,
    /// SLURM partition of the job array.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// SLURM time limit per task, [D-]HH:MM:SS.
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// CPUs per task (also the task's RAYON_NUM_THREADS), at least 1.
    #[arg(long, default_value_t = 1, requires = "slurm", value_parser = clap::value_parser!(u32).range(1..))]
    pub cpus_per_task: u32,
    /// Memory per task, e.g. 4G.
    #[arg(long, requires = "slurm")]
    pub mem: Option<String>,
    /// Most tasks running at once (the %K of --array), at least 1.
    #[arg(long, requires = "slurm", value_parser = clap::value_parser!(u32).range(1..))]
    pub array_limit: Option<u32>,
    /// The hysfric binary the tasks run [default: this one].
    #[arg(long, value_name = "PATH", requires = "slurm")]
    pub hysfric: Option<PathBuf>,
    /// Submit the job array with sbatch and print its job id.
    #[arg(long, requires = "slurm")]
    pub submit: bool,
    /// Collect the study in DIR (local or SLURM): its table, the failed and the missing tasks;
    /// exits 2 while any task is failed or missing.
    #[arg(long, value_name = "DIR")]
    pub collect: Option<PathBuf>,
    /// With --collect: submit only the failed and missing tasks that SLURM no longer has queued.
    #[arg(long, requires = "collect")]
    pub resubmit: bool,
}

/// `hysfric bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Scene file (RON). Omit it to time the built-in default scene (with --ladder: the
    /// three built-in cells).
    pub scene: Option<PathBuf>,
    /// Run the refinement ladder instead: per cell, the Accurate preset with one knob moved
    /// at a time (face element, slide increment, block height, Prony fold, Newton and steady
    /// tolerances), the Fast preset, the defaults and a finest rung; µ_force and penetration
    /// errors against the finest rung, wall time against Accurate. Cells: A and B at 25 °C
    /// and A at −35 °C, or the scene given. Writes OUT/ladder.md, .csv and .svg; a rung
    /// already done is skipped.
    #[arg(long)]
    pub ladder: bool,
    /// Time the parts of one sliding step instead, in one process after the indentation:
    /// the assembly pass with and without the tangent, the energy pass and the energy booking
    /// that replaces it, a numeric factorisation and a solve, interleaved --repeat times;
    /// prints their medians in ms and in factorisations.
    #[arg(long, conflicts_with = "ladder")]
    pub passes: bool,
    /// With --ladder: the output directory.
    #[arg(long, default_value = "out/ladder", requires = "ladder")]
    pub out: PathBuf,
    /// With --ladder: rungs run side by side, at least 1 [default: number of cores].
    #[arg(long, requires = "ladder", value_parser = clap::value_parser!(u64).range(1..))]
    pub jobs: Option<u64>,
    /// Number of runs, at least 1.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..))]
    pub repeat: u64,
    /// Override a scene key (as for `run`).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;

    /// Every example in the help texts parses (flags and values as the parser reads them), and
    /// every subcommand shows at least one.
    #[test]
    fn every_help_example_parses() {
        let top = Cli::command();
        let mut helps = vec![("hysfric".to_string(), top.get_after_help().map(|h| h.to_string()))];
        for sub in top.get_subcommands() {
            helps.push((sub.get_name().to_string(), sub.get_after_help().map(|h| h.to_string())));
        }
        let mut count = 0;
        for (name, help) in helps {
            let help = help.unwrap_or_else(|| panic!("`{name} --help` shows no example"));
            let mut own = 0;
            for line in help.lines().filter(|l| l.trim_start().starts_with("hysfric ")) {
                for command in line.split('#').next().unwrap_or("").split("&&") {
                    let args: Vec<&str> = command.split_whitespace().collect();
                    if let Err(e) = Cli::try_parse_from(&args) {
                        panic!("the example `{}` of {name} does not parse: {e}", args.join(" "));
                    }
                    own += 1;
                }
            }
            assert!(own > 0, "`{name} --help` shows no example");
            count += own;
        }
        assert!(count >= 20, "{count} examples");
    }
}
