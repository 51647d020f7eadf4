//! Command-line interface: the pipeline (`run`, `status`, `dag`, `clean`, `run-task`,
//! `check`) and the ad hoc commands for one network (`generate`) and one sweep (`sweep`).

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use clap::{Args, Parser, Subcommand};

use crate::mechanics::defect::Defect;
use crate::pipeline::dag::{Dag, Node};
use crate::pipeline::executor::{self, RunOptions};
use crate::pipeline::key::KEY_SALT_VAR;
use crate::pipeline::slurm_executor::SlurmExecutor;
use crate::pipeline::stage::Registry;
use crate::pipeline::status::{State, state_of};
use crate::pipeline::store::Store;
use crate::pipeline::{lock, planner, validate};

#[derive(Parser, Debug)]
#[command(
    name = "fibernet",
    version,
    long_version = concat!(env!("CARGO_PKG_VERSION"), " (source ", env!("FIBERNET_SOURCE_REVISION"), ")"),
    about = "Reproducible pipeline for sub-isostatic athermal fiber networks"
)]
struct Cli {
    /// Results directory: the store and the tidy tables live below it; figures go to the
    /// `figures` directory beside it (`results` → `figures`).
    #[arg(long, global = true, default_value = "results")]
    results: PathBuf,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run the pipeline: every stale task the selection needs.
    Run(RunArgs),
    /// Show every task of the plan: cached, or stale and why.
    Status(PlanArgs),
    /// Print the task graph as text.
    Dag(PlanArgs),
    /// Remove the store (results/store); tidy tables and figures are kept.
    Clean,
    /// Remove the store entries the plan of this profile does not use (old keys, dropped tasks,
    /// staging left by interrupted runs); tidy tables and figures are kept.
    Gc(GcArgs),
    /// Run exactly one task of the plan, by key (its inputs must be stored). Takes no lock.
    RunTask(RunTaskArgs),
    /// Check the claims scorecard (results/claims.parquet) against its CI tolerances; non-zero
    /// exit, listing each failed claim, when one fails.
    Check,
    /// Generate one network from flags and write its nodes/segments/hinges Parquet tables.
    Generate(crate::network::GenerateArgs),
    /// Run one quasi-static shear sweep of a network written by `generate`.
    Sweep(crate::sweep::SweepArgs),
    /// Export a network to another code (LAMMPS data file + input script over a strain list).
    Export(crate::export::ExportArgs),
    /// γ_c at κ = 0 of a network written by `generate`, as a second-order cone program.
    Rigidity(crate::conic::RigidityArgs),
}

#[derive(Args, Debug)]
struct PlanArgs {
    /// Pipeline configuration.
    #[arg(long, default_value = "pipeline.toml")]
    config: PathBuf,
    /// Profile of the configuration (`paper` or `ci`).
    #[arg(long, default_value = "paper")]
    profile: String,
}

#[derive(Args, Debug)]
struct RunArgs {
    #[command(flatten)]
    plan: PlanArgs,
    /// Run only up to this stage (its tasks and what they need).
    #[arg(long)]
    stage: Option<String>,
    /// Run only what this figure needs.
    #[arg(long)]
    only: Option<String>,
    /// Run only the tasks of this network set (with --stage: its tasks of that stage) and what
    /// they need: a profile computed family by family, tables published once all is stored.
    #[arg(long)]
    set: Option<String>,
    /// Rerun the selected tasks even if they are cached.
    #[arg(long)]
    force: bool,
    /// After a failed task, go on with every task that does not need its output (as `make -k`);
    /// the run still exits non-zero, listing every failure. Local executor only.
    #[arg(short = 'k', long)]
    keep_going: bool,
    /// Worker threads (≥ 1); results are identical for any value.
    #[arg(short = 'j', long = "jobs", default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=1024))]
    jobs: u16,
    /// Print every task that would run and why; run nothing.
    #[arg(long)]
    dry_run: bool,
    /// Log lines instead of progress bars.
    #[arg(long)]
    quiet: bool,
    /// Fail instead of waiting when another run holds results/.lock.
    #[arg(long)]
    no_wait: bool,
    /// Where tasks run: `local` (this machine, -j threads) or `slurm` (one `sbatch --array` job
    /// per wave, settings from `[slurm]` of the config; with --dry-run, print each sbatch command).
    #[arg(long, value_enum, default_value_t = ExecutorKind::Local)]
    executor: ExecutorKind,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum ExecutorKind {
    Local,
    Slurm,
}

#[derive(Args, Debug)]
struct GcArgs {
    #[command(flatten)]
    plan: PlanArgs,
    /// List what would be removed; remove nothing.
    #[arg(long)]
    dry_run: bool,
}

#[derive(Args, Debug)]
struct RunTaskArgs {
    #[command(flatten)]
    plan: PlanArgs,
    /// Task key (sha256, as printed by `fibernet dag` or in a Slurm manifest; a unique prefix works).
    #[arg(long)]
    key: String,
}

/// Entry point of the `fibernet` binary.
pub fn main() -> Result<()> {
    main_with(&crate::stages::registry(), std::env::args_os())
}

/// Run the CLI with `args` (argv, program name first) over the stages of `registry`.
pub fn main_with<I, T>(registry: &Registry, args: I) -> Result<()>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::try_parse_from(args).unwrap_or_else(|e| e.exit());
    if let Some(salt) = std::env::var(KEY_SALT_VAR).ok().filter(|v| !v.is_empty()) {
        if Defect::from_name(&salt).is_none() {
            bail!(
                "{KEY_SALT_VAR} = {salt}: allowed bend_doubled, stretch_dropped, lees_edwards_dropped (or unset)"
            );
        }
        if cli.results == Path::new("results") {
            bail!(
                "{KEY_SALT_VAR} = {salt} injects a defect: give --results a scratch directory (the committed results/ must not hold defective tables)"
            );
        }
    }
    let store = Store::new(&cli.results);
    match cli.command {
        Command::Run(a) => run(registry, &store, &a),
        Command::Status(p) => status(registry, &store, &p),
        Command::Dag(p) => {
            print!("{}", load_dag(registry, &p)?.render());
            Ok(())
        }
        Command::Clean => {
            let _lock = lock::acquire(&cli.results, true)?;
            store.clean()?;
            println!("removed {}", store.root().display());
            Ok(())
        }
        Command::Gc(a) => gc(registry, &store, &cli.results, &a),
        Command::Check => {
            let path = cli.results.join("claims.parquet");
            crate::stages::claims::check_claims(&path)?;
            println!(
                "every claim with a CI tolerance is within it ({})",
                path.display()
            );
            Ok(())
        }
        Command::Generate(a) => crate::network::run_generate(&a),
        Command::Sweep(a) => crate::sweep::run_sweep_cmd(&a),
        Command::Export(a) => crate::export::run_export(&a),
        Command::Rigidity(a) => crate::conic::run_rigidity(&a),
        Command::RunTask(a) => run_task(registry, &store, &a),
    }
}

/// `fibernet status`: every task of the plan, cached or stale and why.
fn status(registry: &Registry, store: &Store, p: &PlanArgs) -> Result<()> {
    let dag = load_dag(registry, p)?;
    for n in &dag.nodes {
        match state_of(store, n) {
            State::Cached => println!("cached  {}", n.task.name),
            State::Stale(r) => println!("stale   {}  ({r})", n.task.name),
        }
    }
    Ok(())
}

/// `fibernet gc`: remove the store entries the plan does not use.
fn gc(registry: &Registry, store: &Store, results: &Path, a: &GcArgs) -> Result<()> {
    let dag = load_dag(registry, &a.plan)?;
    let _lock = lock::acquire(results, true)?;
    let keys = dag.nodes.iter().map(|n| n.key.clone()).collect();
    let names = dag.nodes.iter().map(|n| n.task.name.clone()).collect();
    let c = crate::pipeline::gc::collect(store, &keys, &names, a.dry_run)?;
    let verb = if a.dry_run { "would remove" } else { "removed" };
    for p in &c.removed {
        println!("{verb} {}", p.display());
    }
    println!(
        "{verb} {} entries ({:.1} MB) not in the plan of profile `{}`; {} kept",
        c.removed.len(),
        c.bytes as f64 / 1e6,
        a.plan.profile,
        c.kept
    );
    Ok(())
}

/// `fibernet run-task --key K`: exactly one task of the plan, by a unique key prefix.
fn run_task(registry: &Registry, store: &Store, a: &RunTaskArgs) -> Result<()> {
    let dag = load_dag(registry, &a.plan)?;
    let matches: Vec<usize> = (0..dag.nodes.len())
        .filter(|&i| dag.nodes[i].key.starts_with(&a.key))
        .collect();
    let &[i] = &matches[..] else {
        bail!(
            "--key {}: {} tasks of the plan match; give a unique key prefix (see `fibernet dag`)",
            a.key,
            matches.len()
        );
    };
    executor::run_one(&dag, registry, store, &dag.nodes[i])?;
    println!("ran {}", dag.nodes[i].task.name);
    Ok(())
}

fn load_dag(registry: &Registry, p: &PlanArgs) -> Result<Dag> {
    let cfg = validate::load(&p.config, &p.profile, registry.claim_rules())?;
    Dag::new(planner::plan(&cfg), registry)
}

/// The tasks `run` selects: a stage and what it needs, a figure and what it needs, or (by
/// default) everything but the speed report and the figures drawn from it.
fn selection(dag: &Dag, a: &RunArgs) -> Result<Vec<bool>> {
    let set_of = |n: &Node| n.task.name.split('/').nth(1).map(str::to_string);
    if let Some(s) = &a.set {
        if a.only.is_some() {
            bail!("give at most one of --set and --only");
        }
        if !dag.nodes.iter().any(|n| set_of(n).as_ref() == Some(s)) {
            bail!(
                "--set {s}: no task of that network set in profile `{}`",
                a.plan.profile
            );
        }
    }
    let in_set = |n: &Node| a.set.is_none() || set_of(n) == a.set;
    Ok(match (&a.stage, &a.only) {
        (Some(_), Some(_)) => bail!("give at most one of --stage and --only"),
        (None, None) if a.set.is_some() => dag.closure(in_set),
        (Some(s), None) => {
            if !dag.nodes.iter().any(|n| &n.task.stage == s) {
                let mut stages: Vec<&str> =
                    dag.nodes.iter().map(|n| n.task.stage.as_str()).collect();
                stages.dedup();
                bail!(
                    "--stage {s}: the plan has no task of that stage; stages: {}",
                    stages.join(", ")
                );
            }
            dag.closure(|n| &n.task.stage == s && in_set(n))
        }
        (None, Some(f)) => {
            let name = format!("plot/{f}");
            if !dag.nodes.iter().any(|n| n.task.name == name) {
                bail!("--only {f}: no such figure in profile `{}`", a.plan.profile);
            }
            dag.closure(|n| n.task.name == name)
        }
        (None, None) => {
            let mut on_bench = vec![false; dag.nodes.len()];
            for (i, n) in dag.nodes.iter().enumerate() {
                on_bench[i] = n.task.stage == "bench" || n.inputs.iter().any(|&j| on_bench[j]);
            }
            let skip: std::collections::HashSet<&str> = dag
                .nodes
                .iter()
                .zip(&on_bench)
                .filter(|(_, b)| **b)
                .map(|(n, _)| n.task.name.as_str())
                .collect();
            dag.closure(|n| !skip.contains(n.task.name.as_str()))
        }
    })
}

fn run(registry: &Registry, store: &Store, a: &RunArgs) -> Result<()> {
    let cfg = validate::load(&a.plan.config, &a.plan.profile, registry.claim_rules())?;
    let dag = Dag::new(planner::plan(&cfg), registry)?;
    let selected = selection(&dag, a)?;
    if a.executor == ExecutorKind::Slurm {
        if a.keep_going {
            bail!("--keep-going works with --executor local only");
        }
        let slurm =
            SlurmExecutor::new(&cfg.slurm, store.results(), &a.plan.config, &a.plan.profile)?;
        if a.dry_run {
            print!("{}", slurm.dry_run(&dag, store, &selected, a.force)?);
            return Ok(());
        }
        let _lock = lock::acquire(store.results(), !a.no_wait)?;
        let summary = slurm.run(&dag, registry, store, &selected, a.force)?;
        println!(
            "ran {} tasks, {} cached",
            summary.executed.len(),
            summary.cached
        );
        return Ok(());
    }
    if a.dry_run {
        let todo = executor::stale(&dag, store, &selected, a.force);
        for &(i, reason) in &todo {
            println!("would run  {}  ({reason})", dag.nodes[i].task.name);
        }
        let total = selected.iter().filter(|&&s| s).count();
        println!(
            "{} tasks would run, {} cached",
            todo.len(),
            total - todo.len()
        );
        return Ok(());
    }
    let _lock = lock::acquire(store.results(), !a.no_wait)?;
    let opts = RunOptions {
        jobs: usize::from(a.jobs),
        force: a.force,
        quiet: a.quiet,
        keep_going: a.keep_going,
    };
    let summary = executor::run(&dag, registry, store, &selected, &opts)?;
    println!(
        "ran {} tasks, {} cached",
        summary.executed.len(),
        summary.cached
    );
    Ok(())
}
