//! `hysfric sweep --slurm DIR`: the study as one SLURM job array. The study directory is the
//! local sweep's ([`super`]): the manifest, the resolved scenes and one output directory per
//! task; `DIR/sweep.sbatch` maps `$SLURM_ARRAY_TASK_ID` to `DIR/scenes/NNNN.ron` and runs the
//! hysfric binary that generated it on that scene with `--skip-done`. Nothing is submitted
//! unless asked; submissions are recorded in `DIR/jobs.txt`, so the collector can tell a
//! task still queued from one that was lost.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::error::AppError;
use crate::output::{write_atomic, HYSFRIC_VERSION};

use super::manifest::Manifest;

/// The script's file name in the study directory.
pub const SCRIPT: &str = "sweep.sbatch";
/// The submissions' record in the study directory: one `JOBID ARRAY` line per `sbatch`.
pub const JOBS: &str = "jobs.txt";

/// The job array's resources (`#SBATCH` lines) and the binary it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time`, `[D-]HH:MM:SS` (or SLURM's shorter forms).
    pub time: Option<String>,
    /// `--cpus-per-task`; also the task's `RAYON_NUM_THREADS`.
    pub cpus_per_task: u32,
    /// `--mem`, e.g. `4G`.
    pub mem: Option<String>,
    /// Most tasks running at once (`%K` of `--array`).
    pub array_limit: Option<u32>,
    /// The hysfric binary the tasks run (absolute).
    pub hysfric: PathBuf,
}

impl SlurmOptions {
    /// Checks the values that go into `#SBATCH` lines, naming the one that is wrong.
    pub fn validate(&self) -> Result<(), AppError> {
        let bad = |what: &str, value: &str, form: &str| {
            Err(AppError::Invalid(format!("--{what} {value:?}: expected {form}")))
        };
        if let Some(p) = &self.partition {
            if p.is_empty() || !p.chars().all(|c| c.is_ascii_alphanumeric() || "_.,-".contains(c)) {
                return bad("partition", p, "a partition name (letters, digits, _ . , -)");
            }
        }
        if let Some(t) = &self.time {
            if !is_slurm_time(t) {
                return bad("time", t, "[D-]HH:MM:SS, MM:SS or minutes, e.g. 01:30:00");
            }
        }
        if let Some(m) = &self.mem {
            let digits = m.trim_end_matches(['K', 'M', 'G', 'T']);
            if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) || m.len() - digits.len() > 1 {
                return bad("mem", m, "megabytes or a size with K, M, G or T, e.g. 4G");
            }
        }
        if self.cpus_per_task == 0 || self.array_limit == Some(0) {
            return Err(AppError::Invalid(
                "--cpus-per-task and --array-limit must be at least 1".into(),
            ));
        }
        if !self.hysfric.is_absolute() || !self.hysfric.is_file() {
            return Err(AppError::Invalid(format!(
                "--hysfric {}: not an absolute path to the hysfric binary",
                self.hysfric.display()
            )));
        }
        Ok(())
    }
}

/// `[D-]H[:M[:S]]` in digits, SLURM's `--time` forms.
fn is_slurm_time(t: &str) -> bool {
    let clock = match t.split_once('-') {
        Some((days, rest)) => {
            if days.is_empty() || !days.chars().all(|c| c.is_ascii_digit()) {
                return false;
            }
            rest
        }
        None => t,
    };
    let parts: Vec<&str> = clock.split(':').collect();
    parts.len() <= 3
        && parts
            .iter()
            .all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit()))
}

/// `s` as one single-quoted shell word.
pub(crate) fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The job-array script of `manifest`, whose study directory is the absolute `dir`.
pub fn script(manifest: &Manifest, dir: &Path, options: &SlurmOptions) -> Result<String, AppError> {
    let dir_text = dir
        .to_str()
        .filter(|d| !d.contains(char::is_whitespace) && !d.contains('%'));
    let Some(dir_text) = dir_text else {
        return Err(AppError::Invalid(format!(
            "--slurm {}: #SBATCH lines cannot hold a path with spaces, '%' or non-UTF-8 characters; choose another directory",
            dir.display()
        )));
    };
    let n = manifest.tasks.len();
    let limit = options.array_limit.map_or(String::new(), |k| format!("%{k}"));
    let mut s = String::from("#!/bin/bash\n");
    let _ = writeln!(
        s,
        "# hysfric {HYSFRIC_VERSION}: a study of {n} scenes as one SLURM job array, task i running\n\
         # {dir_text}/scenes/<i, 4 digits>.ron (see manifest.json) into its own directory.\n\
         # Submit: sbatch {dir_text}/{SCRIPT}   (or hysfric sweep ... --slurm DIR --submit)\n\
         # Collect: hysfric sweep --collect {dir_text}   (--resubmit reruns the failed and lost tasks)"
    );
    let _ = writeln!(s, "#SBATCH --job-name=hysfric-sweep");
    let _ = writeln!(s, "#SBATCH --array=0-{}{limit}", n.saturating_sub(1));
    let _ = writeln!(s, "#SBATCH --cpus-per-task={}", options.cpus_per_task);
    let _ = writeln!(s, "#SBATCH --output={dir_text}/logs/%A_%a.out");
    // SIGTERM to the task 120 s before its time limit: time to finish the step and write the
    // checkpoint that a resubmission continues from.
    let _ = writeln!(s, "#SBATCH --signal=B:TERM@120");
    for (key, value) in [
        ("partition", &options.partition),
        ("time", &options.time),
        ("mem", &options.mem),
    ] {
        if let Some(v) = value {
            let _ = writeln!(s, "#SBATCH --{key}={v}");
        }
    }
    let names: Vec<String> = manifest.tasks.iter().map(|t| sh_quote(&t.name)).collect();
    let hysfric = options.hysfric.to_string_lossy();
    let _ = write!(
        s,
        "set -euo pipefail\n\
         # Threads as allotted, so a result does not depend on the node.\n\
         export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n\
         dir={}\n\
         hysfric={}\n\
         names=({})\n\
         index=\"${{SLURM_ARRAY_TASK_ID:?this script runs as a SLURM array task (sbatch)}}\"\n\
         scene=\"$dir/scenes/$(printf '%04d' \"$index\").ron\"\n\
         # -v: the log shows the progress (periods, µ, checkpoints). A task stopped by its time\n\
         # limit (SIGTERM, 120 s ahead) left a checkpoint of its scene: --resume-if-found continues it.\n\
         exec \"$hysfric\" -v run \"$scene\" --out \"$dir/${{names[$index]}}\" --skip-done --resume-if-found\n",
        sh_quote(dir_text),
        sh_quote(&hysfric),
        names.join(" ")
    );
    Ok(s)
}

/// Writes the study (manifest, resolved scenes) and its script into `dir` (made absolute),
/// with an empty `logs/`; refuses a study with scenes that do not resolve. Returns the
/// manifest and the script's path.
pub fn generate(
    files: &[PathBuf],
    overrides: &[String],
    dir: &Path,
    options: &SlurmOptions,
) -> Result<(Manifest, PathBuf), AppError> {
    generate_points(files, overrides, None, dir, options)
}

/// [`generate`] with every scene at each of `points` ([`super::points`]). The tasks of a
/// steady-state chain share its mesh but run as independent array tasks, each from its own
/// indentation (continuation is a local sweep's).
pub fn generate_points(
    files: &[PathBuf],
    overrides: &[String],
    points: Option<(crate::steady_curve::Axis, &[f64])>,
    dir: &Path,
    options: &SlurmOptions,
) -> Result<(Manifest, PathBuf), AppError> {
    options.validate()?;
    let dir = std::path::absolute(dir).map_err(|source| AppError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let specs = super::points::tasks(files, overrides, points)?;
    let manifest = Manifest::build_tasks(&specs, overrides, &dir)?;
    let broken: Vec<String> = manifest
        .tasks
        .iter()
        .filter_map(|t| {
            t.error
                .as_ref()
                .map(|e| format!("  {}: {}", t.name, e.lines().next().unwrap_or("")))
        })
        .collect();
    if !broken.is_empty() {
        return Err(AppError::Invalid(format!(
            "{} of {} scenes do not resolve; fix or leave them out before generating the job array:\n{}",
            broken.len(),
            manifest.tasks.len(),
            broken.join("\n")
        )));
    }
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs).map_err(|source| AppError::Io { path: logs, source })?;
    let path = dir.join(SCRIPT);
    write_atomic(&path, &script(&manifest, &dir, options)?)?;
    // Jobs of an earlier study in DIR are not this one's: forget them.
    let jobs = dir.join(JOBS);
    if jobs.exists() {
        std::fs::remove_file(&jobs).map_err(|source| AppError::Io { path: jobs, source })?;
    }
    Ok((manifest, path))
}

/// Submits the study's script with `sbatch --parsable` (all its tasks, or only `indices`
/// with the script's own `%K` limit), records the job in `DIR/jobs.txt` and returns its id.
pub fn submit(dir: &Path, indices: Option<&[usize]>) -> Result<String, AppError> {
    let script = dir.join(SCRIPT);
    let text = std::fs::read_to_string(&script).map_err(|source| AppError::Io {
        path: script.clone(),
        source,
    })?;
    let mut cmd = Command::new("sbatch");
    cmd.arg("--parsable");
    let array = match indices {
        Some(list) => {
            let limit = text
                .lines()
                .find_map(|l| l.strip_prefix("#SBATCH --array="))
                .and_then(|a| a.split_once('%').map(|(_, k)| format!("%{k}")))
                .unwrap_or_default();
            let list: Vec<String> = list.iter().map(usize::to_string).collect();
            let array = format!("{}{limit}", list.join(","));
            cmd.arg(format!("--array={array}"));
            array
        }
        None => "all".into(),
    };
    let out = cmd.arg(&script).output().map_err(|e| {
        AppError::Failed(format!(
            "cannot run sbatch ({e}): is SLURM installed here? (scripts/slurm-single-node.sh up starts a one-node SLURM)"
        ))
    })?;
    if !out.status.success() {
        return Err(AppError::Failed(format!(
            "sbatch refused {}: {}",
            script.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(AppError::Failed(format!("sbatch printed no job id: {stdout:?}")));
    }
    let jobs = dir.join(JOBS);
    let mut record = std::fs::read_to_string(&jobs).unwrap_or_default();
    let _ = writeln!(record, "{id} {array}");
    write_atomic(&jobs, &record)?;
    Ok(id)
}

/// The task indices of this study's submitted jobs that SLURM still has queued or running,
/// `None` when that cannot be known (no submissions, or no `squeue` answering).
pub fn queued(dir: &Path) -> Option<Vec<usize>> {
    let jobs = std::fs::read_to_string(dir.join(JOBS)).ok()?;
    let ids: Vec<&str> = jobs.lines().filter_map(|l| l.split_whitespace().next()).collect();
    if ids.is_empty() {
        return None;
    }
    let out = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i", "-j", &ids.join(",")])
        .output()
        .ok()?;
    if !out.status.success() {
        // squeue fails for job ids it no longer knows: then none of them is queued.
        return String::from_utf8_lossy(&out.stderr)
            .contains("Invalid job id")
            .then(Vec::new);
    }
    let mut tasks: Vec<usize> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.trim().rsplit_once('_').and_then(|(_, i)| i.parse().ok()))
        .collect();
    tasks.sort_unstable();
    tasks.dedup();
    Some(tasks)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::manifest::Task;

    fn options() -> SlurmOptions {
        SlurmOptions {
            partition: Some("debug".into()),
            time: Some("00:10:00".into()),
            cpus_per_task: 2,
            mem: Some("2G".into()),
            array_limit: Some(2),
            hysfric: std::env::current_exe().unwrap(),
        }
    }

    /// The script asks for what was given, maps each index to its scene and output
    /// directory, and passes `bash -n`.
    #[test]
    fn script_maps_indices_to_scenes() {
        let task = |index: usize, name: &str| Task {
            index,
            name: name.into(),
            source: format!("{name}.ron").into(),
            scene: Some(format!("scenes/{index:04}.ron").into()),
            hash: Some("h".into()),
            error: None,
            chain: None,
        };
        let m = Manifest {
            format: 1,
            hysfric_version: "t".into(),
            overrides: vec![],
            tasks: vec![task(0, "A_25C"), task(1, "it's")],
        };
        let s = script(&m, Path::new("/data/study"), &options()).unwrap();
        for line in [
            "#SBATCH --array=0-1%2",
            "#SBATCH --cpus-per-task=2",
            "#SBATCH --partition=debug",
            "#SBATCH --time=00:10:00",
            "#SBATCH --mem=2G",
            "#SBATCH --output=/data/study/logs/%A_%a.out",
            "names=('A_25C' 'it'\\''s')",
        ] {
            assert!(s.lines().any(|l| l == line), "{line} not in\n{s}");
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.sbatch");
        std::fs::write(&path, &s).unwrap();
        let check = Command::new("bash").arg("-n").arg(&path).output().unwrap();
        assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
        assert!(script(&m, Path::new("/my study"), &options()).is_err());
    }

    /// Each option that goes into an `#SBATCH` line is checked.
    #[test]
    fn options_are_checked() {
        assert!(options().validate().is_ok());
        for t in ["90", "10:00", "1-00:00:00", "2-12"] {
            assert!(is_slurm_time(t), "{t}");
        }
        for t in ["", "1h", "1:2:3:4", "-1", "10:00\n#SBATCH"] {
            assert!(!is_slurm_time(t), "{t}");
        }
        let with = |f: &dyn Fn(&mut SlurmOptions)| {
            let mut o = options();
            f(&mut o);
            o.validate().unwrap_err().to_string()
        };
        assert!(with(&|o| o.mem = Some("4GB".into())).contains("--mem"));
        assert!(with(&|o| o.partition = Some("a b".into())).contains("--partition"));
        assert!(with(&|o| o.array_limit = Some(0)).contains("--array-limit"));
        assert!(with(&|o| o.hysfric = "hysfric".into()).contains("--hysfric"));
    }
}
