//! Real single-node Slurm: array jobs through the Slurm executor.
//!
//! Opt-in: needs root and the Debian packages `slurm-wlm munge`, and starts daemons, so it runs
//! only with `FIBERNET_SLURM_TESTS=1` (as `.ci/run` does); otherwise each test returns at once.
//! Each test starts its own cluster (scripts/slurm/start.sh) and a guard stops it on drop, also
//! when the test fails. The tests hold a lock so two clusters never share the Slurm ports.
//!
//! The task runner is a small shell script standing in for `fibernet run-task`: it writes a
//! deterministic result for its key into the store with temp file + rename, and fails when a
//! `fail-KEY` marker exists. To run real pipeline tasks, build the command with
//! `TaskCommand::fibernet_run_task(binary, config, store)` instead of `runner_command`.

use fibernet::pipeline::slurm::{
    ArrayOutcome, PlannedTask, SlurmClient, SlurmSettings, Submission, TaskCommand, element_keys,
    plan_array, submit_and_wait,
};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

static CLUSTER_LOCK: Mutex<()> = Mutex::new(());

fn enabled() -> bool {
    let on = std::env::var("FIBERNET_SLURM_TESTS").is_ok_and(|v| v == "1");
    if !on {
        eprintln!("skipped: set FIBERNET_SLURM_TESTS=1 (root, apt-get install -y slurm-wlm munge)");
    }
    on
}

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scripts/slurm")
        .join(name)
}

/// A running test cluster; stopped on drop.
struct Cluster {
    dir: tempfile::TempDir,
}

impl Cluster {
    fn start() -> Cluster {
        let c = Cluster {
            dir: tempfile::tempdir().unwrap(),
        };
        let out = Command::new("sh")
            .arg(script("start.sh"))
            .arg(c.dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "start.sh failed: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        c
    }

    fn client(&self) -> SlurmClient {
        SlurmClient {
            slurm_conf: Some(self.dir.path().join("slurm.conf")),
            ..Default::default()
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let status = Command::new("sh")
            .arg(script("stop.sh"))
            .arg(self.dir.path())
            .status();
        if !matches!(status, Ok(s) if s.success()) {
            eprintln!("stop.sh {}: {status:?}", self.dir.path().display());
        }
    }
}

/// Store, control directory and runner script of one test.
struct Workspace {
    root: tempfile::TempDir,
}

impl Workspace {
    fn new() -> Workspace {
        let w = Workspace {
            root: tempfile::tempdir().unwrap(),
        };
        for d in ["store", "local-store", "control/runs"] {
            std::fs::create_dir_all(w.path(d)).unwrap();
        }
        std::fs::write(
            w.path("runner.sh"),
            r#"#!/bin/sh
# runner.sh STORE CONTROL KEY: a stand-in for `fibernet run-task`.
set -eu
store=$1 control=$2 key=$3
echo run >>"$control/runs/$key"
if [ -e "$control/fail-$key" ]; then echo "injected failure for $key" >&2; exit 3; fi
printf 'result of %s\n' "$key" | sha256sum >"$store/.$key.tmp"
mv "$store/.$key.tmp" "$store/$key"
"#,
        )
        .unwrap();
        w
    }

    fn path(&self, p: &str) -> PathBuf {
        self.root.path().join(p)
    }

    fn runner_command(&self, store: &str) -> TaskCommand {
        let s = |p: &str| self.path(p).display().to_string();
        TaskCommand {
            program: "/bin/sh".into(),
            args: vec![s("runner.sh"), s(store), s("control"), "{key}".into()],
        }
    }

    fn settings(&self) -> SlurmSettings {
        SlurmSettings {
            time: "5:00".into(),
            mem: "100M".into(),
            throttle: Some(2),
            tasks_per_element: 2,
            pack_seconds: 60.0,
            poll_seconds: 0.2,
            wait_limit_seconds: Some(60.0),
            log_dir: self.path("slurm"),
            ..Default::default()
        }
    }

    fn in_store(&self, key: &str) -> bool {
        self.path("store").join(key).exists()
    }

    fn runs(&self, key: &str) -> usize {
        std::fs::read_to_string(self.path("control/runs").join(key))
            .map_or(0, |s| s.lines().count())
    }

    fn submit(&self, tasks: &[PlannedTask], cluster: &Cluster) -> (Submission, ArrayOutcome) {
        let s = self.settings();
        s.validate().unwrap();
        let sub = Submission::new(
            &plan_array(tasks, &s).unwrap(),
            &s,
            &self.runner_command("store"),
        )
        .unwrap();
        let outcome = submit_and_wait(&sub, &s, &cluster.client(), &|k| self.in_store(k)).unwrap();
        (sub, outcome)
    }
}

fn tasks(n: usize) -> Vec<PlannedTask> {
    (0..n)
        .map(|i| PlannedTask {
            key: format!("key{i:02}"),
            name: format!("tiny task {i}"),
            est_seconds: 1.0,
        })
        .collect()
}

#[test]
fn slurm_array_job_matches_a_local_run() {
    if !enabled() {
        return;
    }
    let _lock = CLUSTER_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let cluster = Cluster::start();
    let w = Workspace::new();
    let tasks = tasks(5);

    let (sub, outcome) = w.submit(&tasks, &cluster);
    assert!(outcome.failed.is_empty(), "failures: {:?}", outcome.failed);
    assert_eq!(
        outcome.done,
        tasks.iter().map(|t| t.key.clone()).collect::<Vec<_>>()
    );
    assert_eq!(sub.n_elements, 3, "5 tasks packed 2 per element");
    assert_eq!(element_keys(&sub.manifest, 2).unwrap(), ["key04"]);
    for i in 0..3 {
        assert!(
            sub.element_log(i).exists(),
            "Slurm wrote no output for element {i}"
        );
    }

    // The same task command run locally, one task after another, gives identical bytes.
    let local = w.runner_command("local-store");
    for t in &tasks {
        let args: Vec<_> = local
            .args
            .iter()
            .map(|a| {
                if a == "{key}" {
                    t.key.clone()
                } else {
                    a.clone()
                }
            })
            .collect();
        assert!(
            Command::new(&local.program)
                .args(&args)
                .status()
                .unwrap()
                .success()
        );
        let slurm = std::fs::read(w.path("store").join(&t.key)).unwrap();
        assert_eq!(
            slurm,
            std::fs::read(w.path("local-store").join(&t.key)).unwrap(),
            "{}",
            t.key
        );
    }
}

#[test]
fn slurm_failed_task_is_reported_and_alone_resubmitted() {
    if !enabled() {
        return;
    }
    let _lock = CLUSTER_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let cluster = Cluster::start();
    let w = Workspace::new();
    let tasks = tasks(4);
    std::fs::write(w.path("control/fail-key02"), "").unwrap();

    let (sub, outcome) = w.submit(&tasks, &cluster);
    assert_eq!(outcome.done, ["key00", "key01", "key03"]);
    assert_eq!(outcome.failed.len(), 1);
    let f = &outcome.failed[0];
    assert_eq!((f.key.as_str(), f.exit_code), ("key02", Some(3)));
    assert_eq!(f.log, sub.task_log("key02"));
    let log = std::fs::read_to_string(&f.log).unwrap();
    assert!(log.contains("injected failure for key02"), "log: {log}");
    assert!(
        !w.in_store("key02"),
        "a failed task must leave nothing in the store"
    );
    eprintln!("reported: {f}");

    // Second run: only the still-stale task is planned and submitted.
    std::fs::remove_file(w.path("control/fail-key02")).unwrap();
    let stale: Vec<_> = tasks
        .iter()
        .filter(|t| !w.in_store(&t.key))
        .cloned()
        .collect();
    let (sub2, outcome2) = w.submit(&stale, &cluster);
    assert_eq!(sub2.n_elements, 1);
    assert_eq!(element_keys(&sub2.manifest, 0).unwrap(), ["key02"]);
    assert_eq!(
        (outcome2.done, outcome2.failed),
        (vec!["key02".to_string()], vec![])
    );
    assert_ne!(outcome2.job_id, outcome.job_id);
    for t in &tasks {
        assert_eq!(
            w.runs(&t.key),
            if t.key == "key02" { 2 } else { 1 },
            "{}",
            t.key
        );
        assert!(w.in_store(&t.key));
    }
}
