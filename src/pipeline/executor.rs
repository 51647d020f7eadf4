//! The local executor: runs the stale tasks of a selection on `jobs` worker
//! threads, wave by wave (a wave holds tasks whose stale inputs all ran in earlier waves).
//! Results do not depend on `jobs`: each task is a pure function of its key.

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::cost::Timings;
use super::dag::{Dag, Node};
use super::plan_progress::ProgressPlan;
use super::progress::Progress;
use super::publish::{self, Publication};
use super::stage::{Registry, TaskCtx};
use super::status::{Reason, State, state_of};
use super::store::{Entry, Store};

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Worker threads (≥ 1).
    pub jobs: usize,
    /// Rerun selected tasks even if cached.
    pub force: bool,
    /// Log lines instead of progress bars.
    pub quiet: bool,
    /// After a failure, go on with every task that does not depend on a failed one (`make -k`);
    /// the run still fails, listing every failure.
    pub keep_going: bool,
    /// The store's timings (`cost::Timings::read`), for the progress bar's estimated time left.
    pub timings: Timings,
    /// Publish (tidy tables, figures, documents) only when every task marked here is stored
    /// after the run: a published tree is always a complete plan's. `None`: publish nothing.
    pub publish_if_stored: Option<Vec<bool>>,
    /// The `[progress]` profiles' plans, whose progress the published documents report.
    pub progress: Vec<ProgressPlan>,
}

/// What a run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunSummary {
    /// Names of the tasks executed, in plan order.
    pub executed: Vec<String>,
    /// Number of selected tasks found in the store.
    pub cached: usize,
}

/// The selected tasks that would run, with their reasons, in plan order.
pub fn stale(dag: &Dag, store: &Store, selected: &[bool], force: bool) -> Vec<(usize, Reason)> {
    (0..dag.nodes.len())
        .filter(|&i| selected[i])
        .filter_map(|i| match (force, state_of(store, &dag.nodes[i])) {
            (_, State::Stale(r)) => Some((i, r)),
            (true, State::Cached) => Some((i, Reason::Forced)),
            (false, State::Cached) => None,
        })
        .collect()
}

/// Run the stale tasks among `selected`, then publish the tidy tables.
pub fn run(
    dag: &Dag,
    registry: &Registry,
    store: &Store,
    selected: &[bool],
    opts: &RunOptions,
) -> Result<RunSummary> {
    let todo = stale(dag, store, selected, opts.force);
    let waves = waves(dag, &todo);
    let mut per_stage: Vec<(String, u64)> = Vec::new();
    for &(i, _) in &todo {
        let stage = &dag.nodes[i].task.stage;
        match per_stage.iter_mut().find(|(s, _)| s == stage) {
            Some((_, n)) => *n += 1,
            None => per_stage.push((stage.clone(), 1)),
        }
    }
    let estimate = opts.timings.estimate(dag, &todo);
    let estimated: HashMap<usize, f64> = todo
        .iter()
        .zip(&estimate.seconds)
        .map(|(&(i, _), s)| (i, s.unwrap_or(0.0)))
        .collect();
    let progress = Progress::new(&per_stage, estimate.cpu_hours() * 3600.0, opts.quiet);
    // Tasks without an output: failed, or skipped because an input has none.
    let mut missing = vec![false; dag.nodes.len()];
    let (mut failures, mut skipped) = (Vec::new(), 0usize);
    for wave in &waves {
        let (runnable, blocked): (Vec<usize>, Vec<usize>) = wave
            .iter()
            .partition(|&&i| !dag.nodes[i].inputs.iter().any(|&j| missing[j]));
        for &i in &blocked {
            missing[i] = true;
        }
        skipped += blocked.len();
        let results = run_wave(&runnable, opts.jobs.max(1), |i| {
            let node = &dag.nodes[i];
            let t0 = Instant::now();
            run_one(dag, registry, store, node)?;
            progress.done(
                &node.task.stage,
                &node.task.name,
                t0.elapsed(),
                estimated[&i],
            );
            Ok(())
        });
        for (&i, r) in runnable.iter().zip(results) {
            if let Err(e) = r {
                missing[i] = true;
                failures.push(e);
            }
        }
        if !failures.is_empty() && !opts.keep_going {
            progress.finish();
            return Err(failures.swap_remove(0));
        }
    }
    progress.finish();
    let pb = Publication {
        dag,
        registry,
        store,
        progress: &opts.progress,
    };
    publish_if_complete(&pb, opts.publish_if_stored.as_deref())?;
    if !failures.is_empty() {
        let list: Vec<String> = failures.iter().map(|e| format!("{e:#}")).collect();
        bail!(
            "{} task(s) failed, {skipped} skipped (they need a failed task's output):\n  {}",
            failures.len(),
            list.join("\n  ")
        );
    }
    let executed = todo
        .iter()
        .map(|&(i, _)| dag.nodes[i].task.name.clone())
        .collect();
    let cached = selected.iter().filter(|&&s| s).count() - todo.len();
    Ok(RunSummary { executed, cached })
}

/// Publish when every task of `required` is stored (nothing when `required` is `None`).
pub fn publish_if_complete(pb: &Publication, required: Option<&[bool]>) -> Result<()> {
    let Some(required) = required else {
        return Ok(());
    };
    let complete = pb
        .dag
        .nodes
        .iter()
        .zip(required)
        .all(|(n, &r)| !r || pb.store.check(&n.task.stage, &n.key) == Entry::Valid);
    if complete {
        publish::publish(pb)?;
    }
    Ok(())
}

/// The stale tasks `todo` (in plan order) grouped into waves: a task's wave is one after the
/// latest wave of its stale inputs, so every wave's inputs are stored before it starts.
pub fn waves(dag: &Dag, todo: &[(usize, Reason)]) -> Vec<Vec<usize>> {
    let mut wave_of = vec![None::<usize>; dag.nodes.len()];
    let mut out: Vec<Vec<usize>> = Vec::new();
    for &(i, _) in todo {
        let w = dag.nodes[i]
            .inputs
            .iter()
            .filter_map(|&j| wave_of[j].map(|w| w + 1))
            .max()
            .unwrap_or(0);
        wave_of[i] = Some(w);
        if out.len() <= w {
            out.resize(w + 1, Vec::new());
        }
        out[w].push(i);
    }
    out
}

/// Run `f` on every task of a wave with `jobs` worker threads pulling the next task from a
/// shared counter; the results come back in wave order. Plain scoped threads, not a rayon pool:
/// polars runs its own rayon pool inside a task, and a rayon worker waiting on another pool
/// steals and nests further tasks of ours, which hides their run times and their order.
fn run_wave<F>(wave: &[usize], jobs: usize, f: F) -> Vec<Result<()>>
where
    F: Fn(usize) -> Result<()> + Sync,
{
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Result<()>>>> = wave.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|s| {
        for _ in 0..jobs.min(wave.len()) {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&i) = wave.get(k) else { break };
                    *slots[k].lock().expect("a task panicked") = Some(f(i));
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|m| {
            m.into_inner()
                .expect("a task panicked")
                .expect("every task ran")
        })
        .collect()
}

/// Run one task whose inputs are in the store, and store its output.
pub fn run_one(dag: &Dag, registry: &Registry, store: &Store, node: &Node) -> Result<()> {
    let name = &node.task.name;
    let inputs = node
        .inputs
        .iter()
        .map(|&j| {
            let n = &dag.nodes[j];
            store
                .load(&n.task.stage, &n.key)
                .with_context(|| format!("input `{}` of `{name}`", n.task.name))
        })
        .collect::<Result<Vec<_>>>()?;
    let input_files: Vec<PathBuf> = node
        .inputs
        .iter()
        .map(|&j| store.files_dir(&dag.nodes[j].task.stage, &dag.nodes[j].key))
        .collect();
    let input_stages: Vec<&str> = node
        .inputs
        .iter()
        .map(|&j| dag.nodes[j].task.stage.as_str())
        .collect();
    let staging = store.staging_dir(node)?;
    let ctx = TaskCtx {
        name,
        key: &node.key,
        params: &node.task.params,
        results: store.results(),
        files: &staging,
        input_files: &input_files,
        input_stages: &input_stages,
    };
    let t0 = Instant::now();
    let mut df = registry
        .get(&node.task.stage)?
        .run(&ctx, &inputs)
        .map_err(|e| anyhow!("task `{name}` failed: {e:#}"))?;
    let seconds = t0.elapsed().as_secs_f64();
    store
        .save(node, &mut df, &staging, Some(seconds))
        .with_context(|| format!("storing `{name}`"))
}
