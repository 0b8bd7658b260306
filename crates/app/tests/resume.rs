//! Kill and resume: a sliding run stopped by SIGINT (at its next step boundary, with a
//! checkpoint) or by SIGKILL (from its last periodic checkpoint) and resumed with
//! `hysfric run --resume DIR` gives the uninterrupted run's summary and history bit for bit,
//! timings aside.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

/// The default scene at the 1 µm preview mesh: two periods, 100 sliding steps, a few seconds;
/// a field snapshot every 7 steps, between the checkpoints every 10.
const SCENE: [&str; 8] = [
    "--set",
    "mesh.contact_size_um=1.0",
    "--set",
    "loading.max_periods=2",
    "--set",
    "output.checkpoint_every=10",
    "--set",
    "output.vtk_every=7",
];

fn hysfric(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hysfric"))
        .args(args)
        .args(SCENE)
        .current_dir(dir)
        .output()
        .expect("runs")
}

/// Starts a run into `out` with `-v` and sends `signal` once stderr shows `when`; returns
/// the exit status and stderr.
fn interrupted(dir: &Path, out: &str, signal: &str, when: &str) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hysfric"))
        .args(["-v", "run", "--out", out])
        .args(SCENE)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let mut log = String::new();
    let mut sent = false;
    for line in BufReader::new(child.stderr.take().expect("stderr")).lines() {
        let line = line.expect("utf-8 log");
        if !sent && line.contains(when) {
            let kill = Command::new("kill")
                .args([signal, &child.id().to_string()])
                .status()
                .expect("kill");
            assert!(kill.success());
            sent = true;
        }
        log.push_str(&line);
        log.push('\n');
    }
    assert!(sent, "never saw {when:?}:\n{log}");
    (child.wait().expect("exits"), log)
}

/// The summary without the keys that time the run.
fn results(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let map = v.as_object_mut().expect("an object");
    for key in ["wall_s", "timings"] {
        assert!(map.remove(key).is_some(), "{key}");
    }
    v
}

fn file(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn interrupted_runs_resume_to_the_same_result() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    let o = hysfric(&["run", "--out", "whole"], dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !dir.join("whole/checkpoint.bin").exists(),
        "a complete run removes its checkpoint"
    );
    let whole = results(&dir.join("whole"));
    assert!(whole["sliding_steps"].as_u64().unwrap() > 40, "{whole}");

    // SIGINT after the first constant-speed period: the step finishes, the checkpoint is
    // written, exit code 130, no summary, and the message says how to resume.
    let (status, log) = interrupted(dir, "int", "-INT", "sliding period");
    assert_eq!(status.code(), Some(130), "{log}");
    assert!(log.contains("--resume int"), "{log}");
    assert!(dir.join("int/checkpoint.bin").exists() && !dir.join("int/summary.json").exists());

    // SIGKILL right after a periodic checkpoint: nothing runs at the kill, the last
    // checkpoint is whole.
    let (status, log) = interrupted(dir, "kill", "-KILL", "checkpoint written");
    assert_eq!(status.code(), None, "killed by a signal: {log}");
    assert!(dir.join("kill/checkpoint.bin").exists());

    for out in ["int", "kill"] {
        let o = hysfric(&["run", "--resume", out], dir);
        assert!(o.status.success(), "{out}: {}", String::from_utf8_lossy(&o.stderr));
        let run = dir.join(out);
        assert_eq!(results(&run), whole, "{out}");
        assert_eq!(
            file(&run, "history.csv"),
            file(&dir.join("whole"), "history.csv"),
            "{out}"
        );
        assert_eq!(
            file(&run, "contact_pressure.csv"),
            file(&dir.join("whole"), "contact_pressure.csv")
        );
        assert!(!run.join("checkpoint.bin").exists());
        // The ParaView series carries on: the first run's indentation snapshot is kept and
        // listed.
        assert_eq!(file(&run, "run.pvd"), file(&dir.join("whole"), "run.pvd"), "{out}");
        assert_eq!(
            file(&run, "vtk/cell_0000.vtu"),
            file(&dir.join("whole"), "vtk/cell_0000.vtu")
        );
        // Every snapshot too, dissipation field included: the checkpoint carries the
        // per-period record and the snapshot count (those after it are written again).
        let cells = |d: &Path| {
            let mut v: Vec<String> = std::fs::read_dir(d.join("vtk"))
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            v.sort();
            v
        };
        assert_eq!(cells(&run), cells(&dir.join("whole")), "{out}");
        assert!(cells(&run).len() > 10, "snapshots every 7 steps");
        for name in cells(&run) {
            assert_eq!(
                file(&run, &format!("vtk/{name}")),
                file(&dir.join("whole"), &format!("vtk/{name}")),
                "{out}: {name}"
            );
        }
    }

    // A checkpoint is refused for another scene, and without one there is nothing to resume.
    let (status, _) = interrupted(dir, "other", "-INT", "sliding period");
    assert_eq!(status.code(), Some(130));
    let o = hysfric(&["run", "--resume", "other", "--set", "loading.pressure_mpa=0.9"], dir);
    assert_eq!(o.status.code(), Some(2));
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(said.contains("checkpoint of another scene"), "{said}");
    // A task that finds another scene's checkpoint (--resume-if-found) starts afresh, runs
    // to its end and replaces it, instead of being blocked by it.
    let o = hysfric(
        &[
            "run",
            "--out",
            "other",
            "--resume-if-found",
            "--set",
            "loading.pressure_mpa=0.9",
        ],
        dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a checkpoint of this scene; starting afresh"));
    assert!(!dir.join("other/checkpoint.bin").exists());
    let o = hysfric(&["run", "--resume", "whole"], dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("checkpoint.bin"));
}
