//! `hysfric sweep --slurm` on a real one-node SLURM (scripts/slurm-single-node.sh up: Debian's
//! slurm-wlm and munge, as root). Ignored by default, because it installs and starts system
//! daemons; run it with
//!
//! ```text
//! cargo test --release -p hysfric --test slurm -- --ignored --nocapture
//! ```
//!
//! Four paper scenes at the preview mesh (1 µm) are swept locally and as a job array of at
//! most two tasks at once. One task is cancelled while it is still pending (`scancel`) and
//! one finished result is deleted: the collector must name exactly those two and exit
//! non-zero, `--resubmit` must rerun only them, and the final table must equal the local
//! sweep's, µ to the last printed digit.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant, SystemTime};

const SCENES: [&str; 4] = ["B_150C_storage40", "A_m50C_joint40", "B_25C_joint40", "B_150C_joint40"];
const PREVIEW: &str = "mesh.contact_size_um=1.0";

fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn hysfric(args: &[&str]) -> Output {
    let o = Command::new(env!("CARGO_BIN_EXE_hysfric"))
        .args(args)
        .output()
        .expect("hysfric runs");
    println!("$ hysfric {}\n{}", args.join(" "), String::from_utf8_lossy(&o.stdout));
    o
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Collects `dir` until every task is done (exit 0), at most `limit`.
fn collect_until_done(dir: &str, limit: Duration) -> Output {
    let start = Instant::now();
    loop {
        let queue = Command::new("squeue").args(["-h", "-r"]).output().expect("squeue");
        if queue.stdout.is_empty() {
            return hysfric(&["sweep", "--collect", dir]);
        }
        assert!(start.elapsed() < limit, "the job array did not finish in {limit:?}");
        std::thread::sleep(Duration::from_secs(2));
    }
}

/// Starts the one-node SLURM (idempotent).
fn slurm_up() {
    let up = Command::new(repo().join("scripts/slurm-single-node.sh"))
        .arg("up")
        .output()
        .expect("the SLURM script runs");
    assert!(up.status.success(), "SLURM did not come up:\n{}", text(&up));
}

/// The job id that `hysfric sweep … --submit` printed.
fn job_id(o: &Output) -> String {
    text(o)
        .lines()
        .find_map(|l| l.strip_prefix("submitted job "))
        .and_then(|l| l.split(&[';', ' ']).next())
        .expect("a job id")
        .to_string()
}

fn modified(path: &Path) -> SystemTime {
    std::fs::metadata(path).and_then(|m| m.modified()).expect("mtime")
}

#[test]
#[ignore = "installs and starts a one-node SLURM (root, apt-get); run with --ignored"]
fn a_study_on_slurm_equals_the_local_sweep_and_survives_lost_tasks() {
    slurm_up();
    let tmp = tempfile::tempdir().expect("tempdir");
    let files: Vec<String> = SCENES
        .iter()
        .map(|s| repo().join(format!("scenes/paper/{s}.ron")).display().to_string())
        .collect();
    let local = tmp.path().join("local");
    let cluster = tmp.path().join("slurm");
    let (local_s, cluster_s) = (local.to_str().unwrap(), cluster.to_str().unwrap());

    let start = Instant::now();
    let mut args = vec!["sweep", "--jobs", "2", "--out", local_s, "--set", PREVIEW];
    args.extend(files.iter().map(String::as_str));
    let o = hysfric(&args);
    assert!(o.status.success(), "{}", text(&o));
    let local_wall = start.elapsed();

    let start = Instant::now();
    let mut args = vec![
        "sweep",
        "--slurm",
        cluster_s,
        "--array-limit",
        "2",
        "--submit",
        "--set",
        PREVIEW,
    ];
    args.extend(files.iter().map(String::as_str));
    let o = hysfric(&args);
    assert!(o.status.success(), "{}", text(&o));
    let script = cluster.join("sweep.sbatch");
    let syntax = Command::new("bash").arg("-n").arg(&script).output().expect("bash");
    assert!(syntax.status.success(), "{}", text(&syntax));
    let test_only = Command::new("sbatch")
        .arg("--test-only")
        .arg(&script)
        .output()
        .expect("sbatch");
    assert!(test_only.status.success(), "{}", text(&test_only));
    println!("$ sbatch --test-only sweep.sbatch\n{}", text(&test_only));
    let job = job_id(&o);
    // Task 3 waits behind the %2 limit: cancel it before it starts.
    let cancel = Command::new("scancel")
        .arg(format!("{job}_3"))
        .output()
        .expect("scancel");
    assert!(cancel.status.success(), "{}", text(&cancel));
    let o = collect_until_done(cluster_s, Duration::from_secs(600));
    let first_wall = start.elapsed();
    println!("{}", text(&o));
    assert_eq!(o.status.code(), Some(2), "the cancelled task must be missing");

    // Lose a finished result as well.
    std::fs::remove_file(cluster.join(SCENES[0]).join("summary.json")).expect("a result to delete");
    let kept = [1, 2].map(|i| modified(&cluster.join(SCENES[i]).join("summary.json")));
    let o = hysfric(&["sweep", "--collect", cluster_s]);
    let said = text(&o);
    assert_eq!(o.status.code(), Some(2), "{said}");
    assert!(
        said.contains(&format!(
            "2 no longer queued (lost: killed, timed out or deleted): {}, {}",
            SCENES[0], SCENES[3]
        )),
        "{said}"
    );
    let o = hysfric(&["sweep", "--collect", cluster_s, "--resubmit"]);
    assert!(text(&o).contains("for 2 tasks"), "{}", text(&o));
    let jobs = std::fs::read_to_string(cluster.join("jobs.txt")).expect("jobs.txt");
    assert!(jobs.lines().last().is_some_and(|l| l.ends_with(" 0,3%2")), "{jobs}");
    let o = collect_until_done(cluster_s, Duration::from_secs(600));
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        kept,
        [1, 2].map(|i| modified(&cluster.join(SCENES[i]).join("summary.json")))
    );

    let table = |dir: &Path| std::fs::read_to_string(dir.join("table.md")).expect("table.md");
    assert_eq!(table(&cluster), table(&local));
    let hashes = |dir: &Path| {
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
        m["tasks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["hash"].as_str().unwrap().to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(hashes(&cluster), hashes(&local));
    // Not only the printed digits: the same numbers, bit for bit (one thread per task on
    // SLURM, two jobs here).
    for s in SCENES {
        let read = |dir: &Path| -> serde_json::Value {
            serde_json::from_str(&std::fs::read_to_string(dir.join(s).join("summary.json")).unwrap()).unwrap()
        };
        let (a, b) = (read(&local), read(&cluster));
        for key in [
            "mu_force",
            "mu_energy",
            "contact_fraction",
            "penetration_um",
            "scene_hash",
        ] {
            assert_eq!(a[key], b[key], "{s}: {key}");
        }
    }
    println!(
        "local sweep (--jobs 2): {:.1} s; SLURM job array (%2, one task cancelled): {:.1} s to the first collect; total {:.1} s",
        local_wall.as_secs_f64(),
        first_wall.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
    println!("{}", table(&cluster));
}

/// A task stopped the way SLURM stops one at its time limit (SIGTERM to the batch step)
/// writes a checkpoint; the resubmitted task resumes from it (the script passes --resume when
/// it finds one) and ends with the uninterrupted run's results, bit for bit.
#[test]
#[ignore = "installs and starts a one-node SLURM (root, apt-get); run with --ignored"]
fn a_task_stopped_at_its_time_limit_resumes_from_its_checkpoint() {
    slurm_up();
    let tmp = tempfile::tempdir().expect("tempdir");
    let scene = repo().join("scenes/default.ron").display().to_string();
    let set = ["--set", PREVIEW, "--set", "output.checkpoint_every=0"];
    let (local, cluster) = (tmp.path().join("local"), tmp.path().join("slurm"));
    let (local_s, cluster_s) = (local.to_str().unwrap(), cluster.to_str().unwrap());
    let mut args = vec!["sweep", "--out", local_s, &scene];
    args.extend(set);
    assert!(hysfric(&args).status.success());
    let mut args = vec!["sweep", "--slurm", cluster_s, "--submit", &scene];
    args.extend(set);
    let o = hysfric(&args);
    let job = job_id(&o);
    // Wait until the task is sliding (its log shows a period), then TERM it as a time limit would.
    let log = cluster.join(format!("logs/{job}_0.out"));
    let start = Instant::now();
    while !std::fs::read_to_string(&log).is_ok_and(|t| t.contains("sliding period")) {
        assert!(start.elapsed() < Duration::from_secs(120), "the task never slid");
        std::thread::sleep(Duration::from_millis(200));
    }
    let term = Command::new("scancel")
        .args(["--batch", "--signal=TERM", &format!("{job}_0")])
        .output()
        .expect("scancel");
    assert!(term.status.success(), "{}", text(&term));
    let o = collect_until_done(cluster_s, Duration::from_secs(120));
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let run = cluster.join("default");
    assert!(
        run.join("checkpoint.bin").exists(),
        "{}",
        std::fs::read_to_string(&log).unwrap()
    );
    let o = hysfric(&["sweep", "--collect", cluster_s, "--resubmit"]);
    assert!(text(&o).contains("for 1 tasks"), "{}", text(&o));
    let o = collect_until_done(cluster_s, Duration::from_secs(300));
    assert!(o.status.success(), "{}", text(&o));
    let resumed_log = std::fs::read_dir(cluster.join("logs"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| !p.ends_with(format!("{job}_0.out")))
        .map(|p| std::fs::read_to_string(p).unwrap_or_default())
        .collect::<String>();
    assert!(!run.join("checkpoint.bin").exists());
    let read = |dir: &Path| -> serde_json::Value {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("default/summary.json")).unwrap()).unwrap();
        let m = v.as_object_mut().unwrap();
        m.remove("wall_s");
        m.remove("timings");
        v
    };
    assert_eq!(read(&cluster), read(&local));
    println!("first task's log:\n{}", std::fs::read_to_string(&log).unwrap());
    println!("resumed task's log:\n{resumed_log}");
}
