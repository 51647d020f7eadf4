//! Caching and invalidation of the engine, through the library API on synthetic stages.

mod pipeline_support;

use std::fs;
use std::path::Path;

use fibernet::pipeline::dag::Dag;
use fibernet::pipeline::executor::{self, RunOptions, RunSummary};
use fibernet::pipeline::status::Reason;
use fibernet::pipeline::store::Store;
use fibernet::pipeline::{planner, validate};
use pipeline_support::{TINY, TINY_TASKS, registry};

/// A scratch results directory `<tmp>/results`: the published tree (`figures/` beside it)
/// stays inside the temp dir.
struct Scratch {
    _dir: tempfile::TempDir,
    results: std::path::PathBuf,
}

impl Scratch {
    fn path(&self) -> &Path {
        &self.results
    }
}

fn scratch() -> Scratch {
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("results");
    fs::create_dir_all(&results).unwrap();
    Scratch { _dir: dir, results }
}

fn dag(text: &str, sweep_version: u32) -> Dag {
    let cfg = validate::parse("tiny.toml", text, "tiny", &Default::default()).unwrap();
    Dag::new(planner::plan(&cfg), &registry(sweep_version)).unwrap()
}

fn run_with(results: &Path, text: &str, sweep_version: u32, jobs: usize) -> RunSummary {
    let d = dag(text, sweep_version);
    let all = vec![true; d.nodes.len()];
    let opts = RunOptions {
        jobs,
        force: false,
        quiet: true,
        keep_going: false,
        timings: Default::default(),
        publish_if_stored: Some(all.clone()),
        progress: Vec::new(),
    };
    executor::run(
        &d,
        &registry(sweep_version),
        &Store::new(results),
        &all,
        &opts,
    )
    .unwrap()
}

fn run(results: &Path, text: &str) -> RunSummary {
    run_with(results, text, 1, 2)
}

fn reasons(results: &Path, text: &str, sweep_version: u32) -> Vec<(String, Reason)> {
    let d = dag(text, sweep_version);
    let all = vec![true; d.nodes.len()];
    executor::stale(&d, &Store::new(results), &all, false)
        .into_iter()
        .map(|(i, r)| (d.nodes[i].task.name.clone(), r))
        .collect()
}

fn sorted(mut v: Vec<String>) -> Vec<String> {
    v.sort();
    v
}

#[test]
fn first_run_does_everything_second_run_nothing() {
    let dir = scratch();
    let first = run(dir.path(), TINY);
    assert_eq!(first.executed.len(), TINY_TASKS);
    let second = run(dir.path(), TINY);
    assert_eq!(
        second,
        RunSummary {
            executed: vec![],
            cached: TINY_TASKS
        }
    );
    for t in ["sweeps", "observables", "fits", "linear", "claims"] {
        assert!(dir.path().join(format!("{t}.parquet")).exists(), "{t}");
    }
    assert!(dir.path().join("../figures/sweepfig.txt").exists());
}

#[test]
fn changing_one_kappa_reruns_only_its_sweeps_and_dependants() {
    let dir = scratch();
    run(dir.path(), TINY);
    let changed = TINY.replace("kappa_tilde = [0.001, 0.01]", "kappa_tilde = [0.001, 0.02]");
    let why = reasons(dir.path(), &changed, 1);
    // A κ̃ is part of the sweep's name: the sweeps at the new value are new tasks.
    assert!(
        why.iter()
            .filter(|(n, _)| n.starts_with("sweep/"))
            .all(|(_, r)| *r == Reason::New)
    );
    assert!(
        why.iter()
            .any(|(n, r)| n == "fit/tri/fixed" && *r == Reason::InputChanged)
    );
    let ran = sorted(run(dir.path(), &changed).executed);
    let expect = sorted(vec![
        "sweep/tri/r0/fixed/k0.02/+1".into(),
        "sweep/tri/r0/fixed/k0.02/-1".into(),
        "sweep/tri/r1/fixed/k0.02/+1".into(),
        "sweep/tri/r1/fixed/k0.02/-1".into(),
        "curves/tri/fixed/k0.02".into(),
        "extract/tri/fixed/k0.02".into(),
        "fit/tri/fixed".into(),
        "fit/global".into(),
        "claims".into(),
        "plot/sweepfig".into(),
    ]);
    assert_eq!(ran, expect);
}

#[test]
fn changing_a_plot_setting_reruns_only_that_figure() {
    let dir = scratch();
    run(dir.path(), TINY);
    let changed = TINY.replace(
        "plot = { xscale = \"linear\" }",
        "plot = { xscale = \"log\" }",
    );
    assert_eq!(
        reasons(dir.path(), &changed, 1),
        [("plot/linfig".to_string(), Reason::ParamsChanged)]
    );
    assert_eq!(run(dir.path(), &changed).executed, ["plot/linfig"]);
}

#[test]
fn code_version_bump_reruns_stage_and_dependants_with_reason() {
    let dir = scratch();
    run(dir.path(), TINY);
    let why = reasons(dir.path(), TINY, 2);
    assert_eq!(
        why.iter()
            .filter(|(_, r)| *r == Reason::VersionChanged)
            .count(),
        8
    );
    assert!(
        why.iter()
            .filter(|(n, _)| !n.starts_with("sweep/"))
            .all(|(_, r)| *r == Reason::InputChanged)
    );
    assert_eq!(
        why.len(),
        8 + 2 + 2 + 1 + 1 + 1 + 1,
        "sweeps, curves, extracts, fit, global fit, claims, sweep figure"
    );
}

#[test]
fn deleted_result_recomputes_only_it() {
    let dir = scratch();
    run(dir.path(), TINY);
    let d = dag(TINY, 1);
    let node = d
        .nodes
        .iter()
        .find(|n| n.task.name == "sweep/tri/r1/fixed/k0.001/-1")
        .unwrap();
    let store = Store::new(dir.path());
    fs::remove_file(store.table_path("sweep", &node.key)).unwrap();
    assert_eq!(
        reasons(dir.path(), TINY, 1),
        [(node.task.name.clone(), Reason::Missing)]
    );
    assert_eq!(
        run(dir.path(), TINY).executed,
        std::slice::from_ref(&node.task.name)
    );
}

#[test]
fn truncated_and_bit_flipped_tables_are_detected_and_recomputed() {
    let dir = scratch();
    run(dir.path(), TINY);
    let before = fs::read(dir.path().join("sweeps.parquet")).unwrap();
    let d = dag(TINY, 1);
    let store = Store::new(dir.path());
    let (a, b) = (
        &d.nodes[0],
        d.nodes.iter().find(|n| n.task.stage == "sweep").unwrap(),
    );
    let pa = store.table_path(&a.task.stage, &a.key);
    let bytes = fs::read(&pa).unwrap();
    fs::write(&pa, &bytes[..bytes.len() / 2]).unwrap();
    let pb = store.table_path(&b.task.stage, &b.key);
    let mut bytes = fs::read(&pb).unwrap();
    let at = bytes.len() / 3;
    bytes[at] ^= 0x10;
    fs::write(&pb, &bytes).unwrap();
    let why = reasons(dir.path(), TINY, 1);
    assert_eq!(
        why,
        [
            (a.task.name.clone(), Reason::Corrupt),
            (b.task.name.clone(), Reason::Corrupt)
        ]
    );
    assert_eq!(run(dir.path(), TINY).executed.len(), 2);
    assert!(reasons(dir.path(), TINY, 1).is_empty());
    fs::remove_file(dir.path().join("sweeps.parquet")).unwrap();
    run(dir.path(), TINY);
    assert_eq!(
        fs::read(dir.path().join("sweeps.parquet")).unwrap(),
        before,
        "recomputed results are identical"
    );
}

#[test]
fn one_and_two_threads_give_identical_tables_and_store() {
    let (d1, d2) = (scratch(), scratch());
    run_with(d1.path(), TINY, 1, 1);
    run_with(d2.path(), TINY, 1, 2);
    for t in ["sweeps", "observables", "fits", "linear", "claims"] {
        let f = format!("{t}.parquet");
        assert_eq!(
            fs::read(d1.path().join(&f)).unwrap(),
            fs::read(d2.path().join(&f)).unwrap(),
            "{t}"
        );
    }
    let d = dag(TINY, 1);
    let store = Store::new(d1.path());
    for n in &d.nodes {
        let p = store.table_path(&n.task.stage, &n.key);
        let q = Store::new(d2.path()).table_path(&n.task.stage, &n.key);
        assert_eq!(
            fs::read(p).unwrap(),
            fs::read(q).unwrap(),
            "{}",
            n.task.name
        );
    }
}

#[test]
fn figures_decide_which_tasks_exist() {
    let only_linear = TINY.replace("[profile.tiny.figures.sweepfig]\nneeds = [{ network = \"tri\", protocol = \"fixed\" }]\nplot = { xscale = \"log\" }\n", "");
    let d = dag(&only_linear, 1);
    let stages: Vec<&str> = d.nodes.iter().map(|n| n.task.stage.as_str()).collect();
    assert_eq!(
        stages,
        [
            "generate",
            "linear",
            "generate",
            "linear",
            "globalfit",
            "claims",
            "plot"
        ]
    );
}

#[test]
fn changed_extra_file_of_a_task_is_corrupt_and_recomputed() {
    let dir = scratch();
    run(dir.path(), TINY);
    let d = dag(TINY, 1);
    let g = &d.nodes[0];
    let file = Store::new(dir.path())
        .files_dir("generate", &g.key)
        .join("network.txt");
    let good = fs::read(&file).unwrap();
    fs::write(&file, b"[0.5]").unwrap();
    assert_eq!(
        reasons(dir.path(), TINY, 1),
        [(g.task.name.clone(), Reason::Corrupt)]
    );
    assert_eq!(
        run(dir.path(), TINY).executed,
        std::slice::from_ref(&g.task.name)
    );
    assert_eq!(fs::read(&file).unwrap(), good);
}

#[test]
fn keep_going_runs_what_does_not_need_a_failed_task_and_still_fails() {
    let text = TINY.replace("kappa_tilde = [0.001, 0.01]", "kappa_tilde = [0.001, 0.5]");
    let d = dag(&text, 1);
    let all = vec![true; d.nodes.len()];
    let exec = |results: &Path, keep_going| {
        let opts = RunOptions {
            jobs: 2,
            force: false,
            quiet: true,
            keep_going,
            timings: Default::default(),
            publish_if_stored: Some(all.clone()),
            progress: Vec::new(),
        };
        executor::run(&d, &registry(1), &Store::new(results), &all, &opts)
    };
    let stored = |results: &Path| -> Vec<String> {
        let store = Store::new(results);
        let still = executor::stale(&d, &store, &all, false);
        d.nodes
            .iter()
            .enumerate()
            .filter(|(i, _)| !still.iter().any(|(j, _)| j == i))
            .map(|(_, n)| n.task.name.clone())
            .collect()
    };
    let (stop, go) = (scratch(), scratch());
    let err = exec(stop.path(), false).unwrap_err().to_string();
    assert!(
        err.contains("synthetic failure at kappa_tilde = 0.5"),
        "{err}"
    );
    let err = exec(go.path(), true).unwrap_err().to_string();
    // Four sweeps at κ̃ = 0.5 fail (2 realizations × ±γ); their curves, and everything
    // downstream of those, are skipped.
    assert!(err.starts_with("4 task(s) failed, "), "{err}");
    assert_eq!(err.matches("synthetic failure").count(), 4, "{err}");
    let (few, more) = (stored(stop.path()), stored(go.path()));
    assert!(more.len() > few.len(), "{few:?} vs {more:?}");
    for name in &more {
        assert!(
            !name.contains("k0.5"),
            "{name} needs a failed sweep but is stored"
        );
    }
    assert!(more.iter().any(|n| n.starts_with("linear/")), "{more:?}");
    assert!(
        more.iter().filter(|n| n.starts_with("sweep/")).count() == 4,
        "{more:?}"
    );
    // A run with a failed task publishes nothing: a published tree is a complete plan's.
    assert!(!go.path().join("sweeps.parquet").exists());
    assert!(!go.path().join("linear.parquet").exists());
}
