//! The Slurm executor (issue 8): `fibernet run --executor slurm`. It plans the stale tasks,
//! groups them into waves (a wave's stale inputs all ran in earlier waves), and submits each
//! wave as ONE `sbatch --array` job whose elements run `fibernet run-task --key K` for the
//! tasks packed into them (see [`super::slurm`]). After a job has left the queue, a task counts
//! as done only if its run exited 0 and its store entry is valid; any other task is reported
//! with its key and log paths and the run stops with an error. A rerun plans only what is still
//! stale. When every wave is done the caller publishes, as the local executor does.

use std::collections::HashMap;
use std::fmt::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};

use super::dag::Dag;
use super::executor::{RunSummary, stale, waves};
use super::slurm::{
    DryRun, PlannedTask, SlurmClient, SlurmSettings, Submission, TaskCommand, plan_array,
    submit_and_wait,
};
use super::store::{Entry, Store};

/// Rough run time of one task of `stage`, in seconds, used only to pack short tasks several to
/// an array element (`slurm.pack_seconds`): sweeps and benchmarks are long and, with the
/// default settings, run alone; a linear solve is medium; everything else takes seconds.
pub fn estimate_seconds(stage: &str) -> f64 {
    match stage {
        "sweep" | "bench" => 3600.0,
        "linear" | "rigidity" => 60.0,
        _ => 5.0,
    }
}

/// Everything the Slurm executor needs besides the plan.
pub struct SlurmExecutor {
    pub settings: SlurmSettings,
    pub client: SlurmClient,
    /// What an array element runs per task key.
    pub command: TaskCommand,
}

impl SlurmExecutor {
    /// An executor with the default client (sbatch and squeue from `PATH`, `SLURM_CONF` from the
    /// environment) whose elements run `BINARY --results RESULTS run-task --config CONFIG
    /// --profile PROFILE --key K`, BINARY being `slurm.binary` or else this process's binary.
    /// Relative paths are made absolute here, since the compute nodes may start elsewhere.
    pub fn new(
        settings: &SlurmSettings,
        results: &Path,
        config: &Path,
        profile: &str,
    ) -> Result<Self> {
        settings.validate()?;
        let binary = match &settings.binary {
            Some(b) => b.clone(),
            None => std::env::current_exe()
                .context("locating the fibernet binary for the array elements")?,
        };
        let abs = |p: &Path| {
            std::path::absolute(p).with_context(|| format!("making {} absolute", p.display()))
        };
        let command =
            TaskCommand::fibernet_run_task(&binary, &abs(results)?, &abs(config)?, profile);
        Ok(SlurmExecutor {
            settings: settings.clone(),
            client: SlurmClient::default(),
            command,
        })
    }

    /// The array job of one wave.
    fn submission(&self, dag: &Dag, wave: &[usize]) -> Result<Submission> {
        let tasks: Vec<PlannedTask> = wave
            .iter()
            .map(|&i| {
                let t = &dag.nodes[i].task;
                PlannedTask {
                    key: dag.nodes[i].key.clone(),
                    name: t.name.clone(),
                    est_seconds: estimate_seconds(&t.stage),
                }
            })
            .collect();
        Submission::new(
            &plan_array(&tasks, &self.settings)?,
            &self.settings,
            &self.command,
        )
    }

    /// What `--dry-run` prints: per wave its stages, the sbatch command and the array size;
    /// then the totals. Writes and submits nothing.
    pub fn dry_run(
        &self,
        dag: &Dag,
        store: &Store,
        selected: &[bool],
        force: bool,
    ) -> Result<String> {
        let todo = stale(dag, store, selected, force);
        let waves = waves(dag, &todo);
        let mut out = String::new();
        for (w, wave) in waves.iter().enumerate() {
            let sub = self.submission(dag, wave)?;
            let _ = writeln!(
                out,
                "wave {}/{}: {}",
                w + 1,
                waves.len(),
                stage_counts(dag, wave)
            );
            let _ = writeln!(out, "{}", DryRun::new(&sub, &self.settings));
        }
        let total = selected.iter().filter(|&&s| s).count();
        let _ = writeln!(
            out,
            "{} tasks would run in {} array jobs, {} cached",
            todo.len(),
            waves.len(),
            total - todo.len()
        );
        Ok(out)
    }

    /// Runs the stale tasks among `selected` wave by wave on Slurm (the caller publishes, as
    /// for the local executor). Stops at the first wave with a failed task, naming every failed
    /// task of it.
    pub fn run(
        &self,
        dag: &Dag,
        store: &Store,
        selected: &[bool],
        force: bool,
    ) -> Result<RunSummary> {
        let todo = stale(dag, store, selected, force);
        let waves = waves(dag, &todo);
        for (w, wave) in waves.iter().enumerate() {
            let sub = self.submission(dag, wave)?;
            let stage_of: HashMap<&str, &str> = wave
                .iter()
                .map(|&i| (dag.nodes[i].key.as_str(), dag.nodes[i].task.stage.as_str()))
                .collect();
            eprintln!(
                "wave {}/{}: {} as {} array elements ({})",
                w + 1,
                waves.len(),
                stage_counts(dag, wave),
                sub.n_elements,
                sub.dir.display()
            );
            let exited_ok = |key: &str| {
                std::fs::read_to_string(sub.task_exit_file(key)).is_ok_and(|c| c.trim() == "0")
            };
            let is_done =
                |key: &str| exited_ok(key) && store.check(stage_of[key], key) == Entry::Valid;
            let outcome = submit_and_wait(&sub, &self.settings, &self.client, &is_done)?;
            if !outcome.failed.is_empty() {
                let lines: Vec<String> = outcome.failed.iter().map(|f| format!("  {f}")).collect();
                bail!(
                    "{} of {} tasks of Slurm job {} (wave {}/{}) failed:\n{}\nrerun to resubmit only the tasks still stale",
                    outcome.failed.len(),
                    wave.len(),
                    outcome.job_id,
                    w + 1,
                    waves.len(),
                    lines.join("\n")
                );
            }
        }
        let executed = todo
            .iter()
            .map(|&(i, _)| dag.nodes[i].task.name.clone())
            .collect();
        let cached = selected.iter().filter(|&&s| s).count() - todo.len();
        Ok(RunSummary { executed, cached })
    }
}

/// "3 tasks: generate 2, linear 1" for the tasks of a wave, stages in plan order.
fn stage_counts(dag: &Dag, wave: &[usize]) -> String {
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for &i in wave {
        let s = dag.nodes[i].task.stage.as_str();
        match counts.iter_mut().find(|(name, _)| *name == s) {
            Some((_, n)) => *n += 1,
            None => counts.push((s, 1)),
        }
    }
    let parts: Vec<String> = counts.iter().map(|(s, n)| format!("{s} {n}")).collect();
    format!("{} tasks: {}", wave.len(), parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::dag::Task;
    use crate::pipeline::key::Params;
    use crate::pipeline::stage::Registry;
    use crate::pipeline::stage::{Stage, TaskCtx};
    use crate::pipeline::status::Reason;
    use polars::prelude::{DataFrame, df};

    /// A stage whose table is its task name.
    struct Named(&'static str);
    impl Stage for Named {
        fn name(&self) -> &str {
            self.0
        }
        fn version(&self) -> u32 {
            1
        }
        fn run(&self, ctx: &TaskCtx, _: &[DataFrame]) -> Result<DataFrame> {
            Ok(df!("name" => [ctx.name])?)
        }
    }

    /// generate ×3 → sweep ×3 → fit; plot reads generate r0 and fit.
    fn dag() -> Dag {
        let mut r = Registry::new();
        for s in ["generate", "sweep", "fit", "plot"] {
            r.register(Box::new(Named(s)));
        }
        let t = |name: &str, stage: &str, inputs: &[&str]| Task {
            name: name.into(),
            stage: stage.into(),
            params: [("name".to_string(), toml::Value::from(name))]
                .into_iter()
                .collect::<Params>(),
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
        };
        let tasks = vec![
            t("generate/r0", "generate", &[]),
            t("generate/r1", "generate", &[]),
            t("generate/r2", "generate", &[]),
            t("sweep/r0", "sweep", &["generate/r0"]),
            t("sweep/r1", "sweep", &["generate/r1"]),
            t("sweep/r2", "sweep", &["generate/r2"]),
            t("fit", "fit", &["sweep/r0", "sweep/r1", "sweep/r2"]),
            t("plot", "plot", &["generate/r0", "fit"]),
        ];
        Dag::new(tasks, &r).unwrap()
    }

    fn names(dag: &Dag, waves: &[Vec<usize>]) -> Vec<Vec<String>> {
        waves
            .iter()
            .map(|w| w.iter().map(|&i| dag.nodes[i].task.name.clone()).collect())
            .collect()
    }

    #[test]
    fn waves_follow_the_stale_inputs_only() {
        let dag = dag();
        let all: Vec<(usize, Reason)> = (0..dag.nodes.len()).map(|i| (i, Reason::New)).collect();
        assert_eq!(
            names(&dag, &waves(&dag, &all)),
            [
                vec!["generate/r0", "generate/r1", "generate/r2"],
                vec!["sweep/r0", "sweep/r1", "sweep/r2"],
                vec!["fit"],
                vec!["plot"]
            ]
        );
        // With the networks and sweep r0 stored, the stale sweeps come first, then fit, then plot.
        let rest: Vec<(usize, Reason)> = [4, 5, 6, 7].iter().map(|&i| (i, Reason::New)).collect();
        assert_eq!(
            names(&dag, &waves(&dag, &rest)),
            [vec!["sweep/r1", "sweep/r2"], vec!["fit"], vec!["plot"]]
        );
        assert!(waves(&dag, &[]).is_empty());
    }

    #[test]
    fn dry_run_prints_one_sbatch_command_per_wave_and_writes_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let dag = dag();
        let store = Store::new(&tmp.path().join("results"));
        let settings = SlurmSettings {
            throttle: Some(8),
            partition: Some("short".into()),
            log_dir: tmp.path().join("slurm"),
            binary: Some("/opt/fibernet".into()),
            ..Default::default()
        };
        let ex = SlurmExecutor::new(
            &settings,
            store.results(),
            &tmp.path().join("pipeline.toml"),
            "ci",
        )
        .unwrap();
        assert_eq!(
            ex.command.args[..3],
            [
                "--results".to_string(),
                store.results().display().to_string(),
                "run-task".into()
            ]
        );
        // Store generate/r0 so that it is cached and not part of any wave.
        let n = &dag.nodes[0];
        let staging = store.staging_dir(n).unwrap();
        store
            .save(
                n,
                &mut df!("name" => ["generate/r0"]).unwrap(),
                &staging,
                None,
            )
            .unwrap();
        let out = ex
            .dry_run(&dag, &store, &vec![true; dag.nodes.len()], false)
            .unwrap();
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 4 * 3 + 1, "{out}");
        // sweep/r0's network is stored, so it joins the first wave.
        assert_eq!(lines[0], "wave 1/4: 3 tasks: generate 2, sweep 1");
        assert!(
            lines[1].starts_with(
                "sbatch --parsable --job-name=fibernet --array=0-1%8 --time=01:00:00 --mem=2G"
            ),
            "{out}"
        );
        assert!(
            lines[1].contains("--partition=short") && lines[1].ends_with("/job.sh"),
            "{out}"
        );
        assert_eq!(
            lines[2], "array size: 2 elements running 3 tasks",
            "the short tasks share an element, the sweep runs alone"
        );
        assert_eq!(lines[3], "wave 2/4: 2 tasks: sweep 2");
        assert!(lines[4].contains("--array=0-1%8"), "{out}");
        assert_eq!(
            lines[5], "array size: 2 elements running 2 tasks",
            "long tasks run alone"
        );
        assert_eq!(lines[6], "wave 3/4: 1 tasks: fit 1");
        assert_eq!(lines[9], "wave 4/4: 1 tasks: plot 1");
        assert_eq!(lines[12], "7 tasks would run in 4 array jobs, 1 cached");
        assert!(!settings.log_dir.exists(), "a dry run writes nothing");
    }

    #[test]
    fn invalid_settings_are_refused_before_anything_runs() {
        let s = SlurmSettings {
            mem: "lots".into(),
            ..Default::default()
        };
        let e = SlurmExecutor::new(&s, Path::new("results"), Path::new("pipeline.toml"), "ci")
            .err()
            .unwrap();
        assert!(
            e.to_string().starts_with("slurm.mem = \"lots\" is invalid"),
            "{e}"
        );
    }
}
