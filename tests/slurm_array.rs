//! Real single-node Slurm: array jobs through the Slurm executor.
//!
//! Opt-in: needs root and the Debian packages `slurm-wlm munge`, and starts daemons, so the
//! cluster tests run only with `FIBERNET_SLURM_TESTS=1`; otherwise they return at once.
//! Each test starts its own cluster (scripts/slurm/start.sh) and a guard stops it on drop, also
//! when the test fails. The tests hold a lock so two clusters never share the Slurm ports.
//!
//! Two levels: the `slurm_array_*` tests drive `submit_and_wait` with a small shell runner
//! standing in for `fibernet run-task` (it writes a deterministic result for its key with temp
//! file + rename, and fails when a `fail-KEY` marker exists); the `slurm_cli_*` tests run
//! `fibernet run --executor slurm` end to end over the synthetic stages of pipeline_support,
//! this test binary re-running itself as the CLI (as in tests/pipeline_cli.rs) both on the
//! submitting side and in the array elements (through `[slurm] binary`, a wrapper script).

mod pipeline_support;

use fibernet::pipeline::slurm::{
    ArrayOutcome, PlannedTask, SlurmClient, SlurmSettings, Submission, TaskCommand, element_keys,
    plan_array, submit_and_wait,
};
use pipeline_support::{Synth, registry, write_config};
use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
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

const SEP: char = '\u{1f}';

/// The synthetic registry plus the cross-family fit the planner adds for `linear` needs.
fn cli_registry() -> fibernet::pipeline::stage::Registry {
    fn globalfit(
        _: &fibernet::pipeline::stage::TaskCtx,
        inputs: &[DataFrame],
    ) -> anyhow::Result<DataFrame> {
        let g: f64 = inputs
            .iter()
            .map(|d| {
                d.column("g")
                    .unwrap()
                    .f64()
                    .unwrap()
                    .into_no_null_iter()
                    .sum::<f64>()
            })
            .sum();
        Ok(df!("quantity" => ["sum_g"], "value" => [g])?)
    }
    let mut r = registry(1);
    r.register(Box::new(Synth {
        name: "globalfit",
        version: 1,
        tidy: Some("global"),
        publishes: None,
        f: globalfit,
    }));
    r
}

#[test]
#[ignore = "entry point of the child processes of the slurm_cli tests"]
fn child_entry() {
    let Ok(args) = std::env::var("FIBERNET_CHILD_ARGS") else {
        return;
    };
    let argv = std::iter::once("fibernet").chain(args.split(SEP));
    let registry = if std::env::var_os("FIBERNET_CHILD_SCIENCE").is_some() {
        fibernet::stages::registry()
    } else {
        cli_registry()
    };
    let code = match fibernet::cli::main_with(&registry, argv) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e:#}");
            1
        }
    };
    std::process::exit(code);
}

/// A linear-only profile: generate 2, linear 2, fit/global, claims, plot = 7 tasks in 4 waves.
const LINEAR: &str = r#"
[profile.tiny.networks.tri]
arch = "triangular"
size = 8
p = 0.6
realizations = 2
seed = 11

[profile.tiny.figures.linfig]
needs = [{ network = "tri", linear = [0.01] }]
"#;

const TABLES: [&str; 3] = ["linear", "global", "claims"];

/// A miniature of the ci profile on the real science stages: two W = 8 lattice realizations,
/// ±γ sweeps at one κ̃, the conic γ_c of each realization and direction, the whole chain
/// sweep → curves → extract → fit → global fit → claims → figure 5b (16 tasks: 4 of them rigidity).
const SCIENCE: &str = r#"
[profile.tiny.networks.tri_z32]
arch = "triangular"
size = 8
z = 3.2
realizations = 2
seed = 21

[profile.tiny.protocols.fixed]
gamma_min = 0.01
gamma_max = 1.0
per_decade = 2
kappa_tilde = [0.01]
mode = "fixed"
directions = [1, -1]
solver = "newton"
tol = 1e-8

[profile.tiny.figures.fig5b]
needs = [{ network = "tri_z32", protocol = "fixed" }]
"#;

/// `dir/pipeline.toml` with LINEAR and a `[slurm]` table whose elements run this test binary.
fn cli_workspace(dir: &Path) {
    cli_workspace_with(dir, LINEAR, false);
}

/// `dir/pipeline.toml` with `profile` and a `[slurm]` table whose elements run this test binary
/// (over the real science stages when `science`).
fn cli_workspace_with(dir: &Path, profile: &str, science: bool) {
    let wrapper = dir.join("fibernet.sh");
    std::fs::write(
        &wrapper,
        format!(
            "#!/bin/sh\n# fibernet ARGS... as this test binary's child_entry\nIFS=$(printf '\\037')\n{}\
             FIBERNET_CHILD_ARGS=\"$*\" exec {} --ignored --exact child_entry --nocapture --test-threads=1\n",
            if science { "export FIBERNET_CHILD_SCIENCE=1\n" } else { "" },
            std::env::current_exe().unwrap().display()
        ),
    )
    .unwrap();
    Command::new("chmod")
        .arg("+x")
        .arg(&wrapper)
        .status()
        .unwrap();
    let slurm = format!(
        "[slurm]\ntime = \"5:00\"\nmem = \"100M\"\npoll_seconds = 0.2\nwait_limit_seconds = 120\npack_seconds = 120\n\
         log_dir = {:?}\nbinary = {:?}\n",
        dir.join("slurm").display().to_string(),
        wrapper.display().to_string()
    );
    write_config(dir, &format!("{profile}\n{slurm}"));
}

/// `fibernet ARGS` in `dir` as a child process of this test binary.
fn cli(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(std::env::current_exe().unwrap());
    c.args([
        "--ignored",
        "--exact",
        "child_entry",
        "--nocapture",
        "--test-threads=1",
    ])
    .current_dir(dir)
    .env("FIBERNET_CHILD_ARGS", args.join(&SEP.to_string()))
    .env_remove("FIBERNET_TEST_FAIL_CLAIMS");
    c.envs(env.iter().copied());
    c.output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

const SLURM_RUN: &[&str] = &["run", "--profile", "tiny", "--quiet", "--executor", "slurm"];

#[test]
fn slurm_cli_dry_run_prints_each_wave_and_submits_nothing() {
    let dir = tempfile::tempdir().unwrap();
    cli_workspace(dir.path());
    let out = cli(
        dir.path(),
        &[SLURM_RUN, &["--dry-run"]].concat(),
        &[("PATH", "/nonexistent")],
    );
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", text(&out.stderr));
    for wave in [
        "wave 1/4: 2 tasks: generate 2",
        "wave 2/4: 2 tasks: linear 2",
        "wave 4/4: 1 tasks: claims 1",
    ] {
        assert!(stdout.contains(wave), "{wave} missing from {stdout}");
    }
    assert!(
        stdout.contains("wave 3/4: 2 tasks: globalfit 1, plot 1"),
        "{stdout}"
    );
    assert_eq!(
        stdout
            .matches("\nsbatch --parsable --job-name=fibernet --array=0-0 --time=5:00 --mem=100M")
            .count(),
        4,
        "{stdout}"
    );
    assert!(
        stdout.contains("7 tasks would run in 4 array jobs, 0 cached"),
        "{stdout}"
    );
    assert!(!dir.path().join("slurm").exists() && !dir.path().join("results/store").exists());
}

#[test]
fn slurm_cli_run_gives_the_tidy_tables_of_a_local_run() {
    if !enabled() {
        return;
    }
    let _lock = CLUSTER_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let cluster = Cluster::start();
    let conf = cluster.dir.path().join("slurm.conf").display().to_string();
    let (local, slurm) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    cli_workspace(local.path());
    cli_workspace(slurm.path());
    let l = cli(local.path(), &["run", "--profile", "tiny", "--quiet"], &[]);
    assert!(l.status.success(), "{}", text(&l.stderr));
    let t0 = std::time::Instant::now();
    let s = cli(slurm.path(), SLURM_RUN, &[("SLURM_CONF", &conf)]);
    eprintln!(
        "slurm run: {:.1} s\n{}",
        t0.elapsed().as_secs_f64(),
        text(&s.stderr)
    );
    assert!(s.status.success(), "{}{}", text(&s.stdout), text(&s.stderr));
    assert!(
        text(&s.stdout).contains("ran 7 tasks, 0 cached"),
        "{}",
        text(&s.stdout)
    );
    for t in TABLES {
        let read = |d: &Path| std::fs::read(d.join(format!("results/{t}.parquet"))).unwrap();
        assert_eq!(
            read(local.path()),
            read(slurm.path()),
            "results/{t}.parquet differs"
        );
    }
    let again = cli(slurm.path(), SLURM_RUN, &[("SLURM_CONF", &conf)]);
    assert!(
        text(&again.stdout).contains("ran 0 tasks, 7 cached"),
        "{}",
        text(&again.stderr)
    );
}

#[test]
fn slurm_cli_failed_task_is_reported_and_alone_resubmitted() {
    if !enabled() {
        return;
    }
    let _lock = CLUSTER_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let cluster = Cluster::start();
    let conf = cluster.dir.path().join("slurm.conf").display().to_string();
    let dir = tempfile::tempdir().unwrap();
    cli_workspace(dir.path());
    // sbatch exports the submitting environment, so the claims task fails on the node.
    let first = cli(
        dir.path(),
        SLURM_RUN,
        &[("SLURM_CONF", &conf), ("FIBERNET_TEST_FAIL_CLAIMS", "1")],
    );
    let err = text(&first.stderr);
    assert!(!first.status.success(), "{err}");
    assert!(
        err.contains("error: 1 of 1 tasks of Slurm job") && err.contains("(wave 4/4) failed"),
        "{err}"
    );
    let line = err
        .lines()
        .find(|l| l.contains("(claims) failed with exit code 1"))
        .unwrap_or_else(|| panic!("{err}"));
    let log = line
        .split("; log: ")
        .nth(1)
        .unwrap()
        .split(", element log: ")
        .next()
        .unwrap();
    let log_text = std::fs::read_to_string(log).unwrap();
    assert!(log_text.contains("check `zeta` failed"), "{log_text}");
    let status = text(&cli(dir.path(), &["status", "--profile", "tiny"], &[]).stdout);
    assert_eq!(
        status.lines().filter(|l| l.contains("cached  ")).count(),
        6,
        "{status}"
    );
    assert!(
        status.contains("stale   claims  (new)"),
        "a failed task leaves nothing trusted: {status}"
    );

    let second = cli(dir.path(), SLURM_RUN, &[("SLURM_CONF", &conf)]);
    let err = text(&second.stderr);
    assert!(second.status.success(), "{err}");
    assert!(
        text(&second.stdout).contains("ran 1 tasks, 6 cached"),
        "{}",
        text(&second.stdout)
    );
    let waves: Vec<&str> = err.lines().filter(|l| l.starts_with("wave ")).collect();
    assert_eq!(waves.len(), 1, "{err}");
    assert!(
        waves[0].starts_with("wave 1/1: 1 tasks: claims 1 as 1 array elements"),
        "{err}"
    );
    assert!(dir.path().join("results/claims.parquet").exists());
}

#[test]
fn slurm_run_of_the_science_stages_equals_a_local_run() {
    if !enabled() {
        return;
    }
    let _lock = CLUSTER_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let cluster = Cluster::start();
    let conf = cluster.dir.path().join("slurm.conf").display().to_string();
    let (local, slurm) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    cli_workspace_with(local.path(), SCIENCE, true);
    cli_workspace_with(slurm.path(), SCIENCE, true);
    let science = [("FIBERNET_CHILD_SCIENCE", "1")];
    let l = cli(
        local.path(),
        &["run", "--profile", "tiny", "--quiet", "-j", "2"],
        &science,
    );
    assert!(l.status.success(), "{}", text(&l.stderr));
    assert!(
        text(&l.stdout).contains("ran 16 tasks, 0 cached"),
        "{}",
        text(&l.stdout)
    );
    let s = cli(
        slurm.path(),
        SLURM_RUN,
        &[("SLURM_CONF", &conf), science[0]],
    );
    assert!(s.status.success(), "{}{}", text(&s.stdout), text(&s.stderr));
    assert!(
        text(&s.stdout).contains("ran 16 tasks, 0 cached"),
        "{}",
        text(&s.stdout)
    );
    for t in [
        "networks",
        "rigidity",
        "sweeps",
        "curves",
        "observables",
        "fits",
        "fits_global",
        "claims",
    ] {
        let read = |d: &Path| std::fs::read(d.join(format!("results/{t}.parquet"))).unwrap();
        assert_eq!(
            read(local.path()),
            read(slurm.path()),
            "results/{t}.parquet differs"
        );
    }
    for f in ["fig5b.png", "fig5b.svg"] {
        assert!(
            slurm.path().join("figures").join(f).exists(),
            "figures/{f} missing"
        );
    }
}
