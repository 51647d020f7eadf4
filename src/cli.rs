//! Command-line interface: the pipeline (`run`, `status`, `dag`, `clean`, `run-task`,
//! `check`) and the ad hoc commands for one network (`generate`) and one sweep (`sweep`).

use std::path::{Path, PathBuf};

use std::collections::BTreeSet;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};

use crate::mechanics::defect::Defect;
use crate::pipeline::config::Config;
use crate::pipeline::cost::{Estimate, Timings, wall_seconds};
use crate::pipeline::dag::{Dag, Node};
use crate::pipeline::executor::{self, RunOptions};
use crate::pipeline::key::KEY_SALT_VAR;
use crate::pipeline::plan_progress::ProgressPlan;
use crate::pipeline::publish::Publication;
use crate::pipeline::slurm_executor::SlurmExecutor;
use crate::pipeline::stage::Registry;
use crate::pipeline::status::{Reason, State, state_of};
use crate::pipeline::store::Store;
use crate::pipeline::{lock, planner, publish, validate};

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
    /// Check that the profile has no stale task and that every published file (tidy tables,
    /// figures, CLAIMS.md, README blocks) is what the code publishes from the store; non-zero
    /// exit listing every difference.
    Verify(PlanArgs),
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
    /// Run a plan estimated above the budget (`BUDGET_CPU_HOURS`) without asking.
    #[arg(long)]
    yes: bool,
}

/// A local run estimated above this many CPU-hours asks for `--yes` (issue 28).
pub const BUDGET_CPU_HOURS: f64 = 1.0;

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
        Command::Verify(p) => verify(registry, &store, &p),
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

/// `fibernet gc`: remove the store entries that no profile of the configuration uses (profiles
/// share one store: the default's and the enlarged plan's tasks live side by side).
fn gc(registry: &Registry, store: &Store, results: &Path, a: &GcArgs) -> Result<()> {
    let (mut keys, mut names) = (BTreeSet::new(), BTreeSet::new());
    let profiles = profile_names(&a.plan.config)?;
    for profile in &profiles {
        let plan = PlanArgs {
            config: a.plan.config.clone(),
            profile: profile.clone(),
        };
        for n in load_dag(registry, &plan)?.nodes {
            keys.insert(n.key);
            names.insert(n.task.name);
        }
    }
    let _lock = lock::acquire(results, true)?;
    let c = crate::pipeline::gc::collect(store, &keys, &names, a.dry_run)?;
    let verb = if a.dry_run { "would remove" } else { "removed" };
    for p in &c.removed {
        println!("{verb} {}", p.display());
    }
    println!(
        "{verb} {} entries ({:.1} MB) that no profile of {} uses ({}); {} kept",
        c.removed.len(),
        c.bytes as f64 / 1e6,
        a.plan.config.display(),
        profiles.join(", "),
        c.kept
    );
    Ok(())
}

/// The profile names `[profile.NAME]` of a configuration file.
fn profile_names(config: &Path) -> Result<Vec<String>> {
    let text =
        std::fs::read_to_string(config).with_context(|| format!("reading {}", config.display()))?;
    let table: toml::Table = text
        .parse()
        .with_context(|| format!("parsing {}", config.display()))?;
    Ok(table
        .get("profile")
        .and_then(|p| p.as_table())
        .map(|p| p.keys().cloned().collect())
        .unwrap_or_default())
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

/// The plans of the `[progress]` profiles of the file `config` (`cfg` is one of its profiles;
/// a listed profile is not reported in its own documents).
fn progress_plans(registry: &Registry, config: &Path, cfg: &Config) -> Result<Vec<ProgressPlan>> {
    cfg.progress
        .iter()
        .filter(|p| **p != cfg.profile)
        .map(|name| {
            let other = validate::load(config, name, registry.claim_rules())?;
            let dag = Dag::new(planner::plan(&other), registry)?;
            Ok(ProgressPlan {
                profile: name.clone(),
                selected: default_selection(&dag),
                networks: other.networks.keys().cloned().collect(),
                dag,
            })
        })
        .collect()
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
        (None, None) => default_selection(dag),
    })
}

/// What a plain `fibernet run` selects: every task but the speed report and the figures drawn
/// from it. A published tree is this selection's, complete.
fn default_selection(dag: &Dag) -> Vec<bool> {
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

/// "estimated 2.31 CPU-h for 140 of 255 tasks (12 from older code versions; 115 without a
/// stored timing of their kind), 1.20 h wall on 2 workers".
fn cost_line(dag: &Dag, todo: &[(usize, Reason)], e: &Estimate, jobs: usize) -> String {
    let known = e.seconds.len() - e.unestimated();
    format!(
        "estimated {:.2} CPU-h for {known} of {} tasks ({} from older code versions; {} without a \
         stored timing of their kind), {:.2} h wall on {jobs} worker{}",
        e.cpu_hours(),
        todo.len(),
        e.from_older,
        e.unestimated(),
        wall_seconds(dag, todo, e, jobs) / 3600.0,
        if jobs == 1 { "" } else { "s" }
    )
}

/// Ask on a terminal whether to run above the budget; without one (or under make), no.
fn confirmed(cost: &str) -> Result<bool> {
    use std::io::{BufRead, IsTerminal, Write};
    if !std::io::stdin().is_terminal() || std::env::var_os("MAKELEVEL").is_some() {
        return Ok(false);
    }
    eprint!("{cost}. Run it here? [y/N] ");
    std::io::stderr().flush()?;
    let mut answer = String::new();
    std::io::stdin().lock().read_line(&mut answer)?;
    Ok(matches!(answer.trim(), "y" | "Y" | "yes"))
}

/// `fibernet verify`: no stale task in the default selection, and no published file that
/// differs from what the store implies.
fn verify(registry: &Registry, store: &Store, p: &PlanArgs) -> Result<()> {
    let cfg = validate::load(&p.config, &p.profile, registry.claim_rules())?;
    let dag = Dag::new(planner::plan(&cfg), registry)?;
    let stale = executor::stale(&dag, store, &default_selection(&dag), false);
    let progress = progress_plans(registry, &p.config, &cfg)?;
    let drift = publish::verify(&Publication {
        dag: &dag,
        registry,
        store,
        progress: &progress,
    })?;
    let mut problems: Vec<String> = stale
        .iter()
        .map(|&(i, r)| format!("stale task {} ({r})", dag.nodes[i].task.name))
        .collect();
    problems.extend(
        drift
            .differ
            .iter()
            .map(|f| format!("{} differs from what the store publishes", f.display())),
    );
    problems.extend(
        drift
            .extra
            .iter()
            .map(|f| format!("{} is published but no stored task makes it", f.display())),
    );
    if !problems.is_empty() {
        bail!(
            "profile `{}`: {} problem(s); `fibernet run --profile {}` recomputes and republishes:\n  {}",
            p.profile,
            problems.len(),
            p.profile,
            problems.join("\n  ")
        );
    }
    let selected = default_selection(&dag).iter().filter(|&&s| s).count();
    println!(
        "profile `{}`: all {selected} tasks of its default selection stored, every published file is what the store implies",
        p.profile
    );
    Ok(())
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
        let summary = slurm.run(&dag, store, &selected, a.force)?;
        let progress = progress_plans(registry, &a.plan.config, &cfg)?;
        let pb = Publication {
            dag: &dag,
            registry,
            store,
            progress: &progress,
        };
        executor::publish_if_complete(&pb, Some(&default_selection(&dag)))?;
        println!(
            "ran {} tasks, {} cached",
            summary.executed.len(),
            summary.cached
        );
        return Ok(());
    }
    let todo = executor::stale(&dag, store, &selected, a.force);
    let timings = Timings::read(store);
    let estimate = timings.estimate(&dag, &todo);
    let cost = cost_line(&dag, &todo, &estimate, usize::from(a.jobs));
    if a.dry_run {
        for &(i, reason) in &todo {
            println!("would run  {}  ({reason})", dag.nodes[i].task.name);
        }
        let total = selected.iter().filter(|&&s| s).count();
        println!(
            "{} tasks would run, {} cached",
            todo.len(),
            total - todo.len()
        );
        if !todo.is_empty() {
            println!("{cost}");
        }
        return Ok(());
    }
    if estimate.cpu_hours() > BUDGET_CPU_HOURS && !a.yes && !confirmed(&cost)? {
        bail!(
            "not run: {cost}. Above {BUDGET_CPU_HOURS} CPU-hour a run needs --yes; on a cluster, \
             `fibernet run --executor slurm` runs the same plan as array jobs (docs/cluster.md)"
        );
    }
    let _lock = lock::acquire(store.results(), !a.no_wait)?;
    let opts = RunOptions {
        jobs: usize::from(a.jobs),
        force: a.force,
        quiet: a.quiet,
        keep_going: a.keep_going,
        timings,
        publish_if_stored: Some(default_selection(&dag)),
        progress: progress_plans(registry, &a.plan.config, &cfg)?,
    };
    let summary = executor::run(&dag, registry, store, &selected, &opts)?;
    println!(
        "ran {} tasks, {} cached",
        summary.executed.len(),
        summary.cached
    );
    Ok(())
}
