//! Submitting a prepared array job, waiting for it by `squeue` polling, and reporting per task.

use super::sbatch::{parse_job_id, sbatch_command};
use super::settings::SlurmSettings;
use super::submission::{Submission, write_atomic};
use anyhow::{Context, bail};
use std::fmt;
use std::path::PathBuf;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Where the Slurm client commands are, and which slurm.conf they use.
#[derive(Debug, Clone, PartialEq)]
pub struct SlurmClient {
    pub sbatch: PathBuf,
    pub squeue: PathBuf,
    /// Sets `SLURM_CONF` for the client commands; `None` keeps the environment's.
    pub slurm_conf: Option<PathBuf>,
}

impl Default for SlurmClient {
    fn default() -> Self {
        SlurmClient {
            sbatch: "sbatch".into(),
            squeue: "squeue".into(),
            slurm_conf: None,
        }
    }
}

impl SlurmClient {
    fn run(&self, program: &PathBuf, args: &[String]) -> anyhow::Result<Output> {
        let mut c = Command::new(program);
        c.args(args);
        if let Some(conf) = &self.slurm_conf {
            c.env("SLURM_CONF", conf);
        }
        c.output()
            .with_context(|| format!("could not run {}", program.display()))
    }

    /// Whether job `id` is still pending or running. A job Slurm no longer knows (purged after
    /// `MinJobAge`) has finished.
    fn job_active(&self, id: &str) -> anyhow::Result<bool> {
        let out = self.run(
            &self.squeue,
            &[
                "-h".into(),
                "-j".into(),
                id.into(),
                "-o".into(),
                "%T".into(),
            ],
        )?;
        let stderr = String::from_utf8_lossy(&out.stderr);
        if out.status.success() {
            Ok(!String::from_utf8_lossy(&out.stdout).trim().is_empty())
        } else if stderr.contains("Invalid job id") {
            Ok(false)
        } else {
            bail!("squeue -j {id} failed ({}): {}", out.status, stderr.trim())
        }
    }
}

/// A task that did not leave a trusted result in the store.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedTask {
    pub key: String,
    pub name: String,
    /// The task's own output.
    pub log: PathBuf,
    /// Slurm's output of the array element (time-limit and node-failure messages land here).
    pub element_log: PathBuf,
    /// `None`: the task was killed or never started.
    pub exit_code: Option<i32>,
}

impl fmt::Display for FailedTask {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.exit_code {
            Some(c) => write!(
                f,
                "task {} ({}) failed with exit code {c}",
                self.key, self.name
            )?,
            None => write!(
                f,
                "task {} ({}) was killed or never started",
                self.key, self.name
            )?,
        }
        write!(
            f,
            "; log: {}, element log: {}",
            self.log.display(),
            self.element_log.display()
        )
    }
}

/// The result of one array job, per task.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayOutcome {
    pub job_id: String,
    /// Keys whose results the store now trusts.
    pub done: Vec<String>,
    pub failed: Vec<FailedTask>,
}

/// Writes `sub`, submits it with sbatch (or, if the job of an earlier identical submission is
/// still queued or running, waits for that one instead), polls `squeue` every `poll_seconds`
/// until the job has left the queue, then asks `is_done(key)` — the store's "result present and
/// trusted" — for each task. A task that is not done is reported failed with its logs.
/// Errors: sbatch failing (with its stderr), squeue failing `MAX_SQUEUE_FAILURES` polls in a
/// row, or the wait exceeding `wait_limit_seconds` (the job is left running). `s` must be valid.
pub fn submit_and_wait(
    sub: &Submission,
    s: &SlurmSettings,
    client: &SlurmClient,
    is_done: &dyn Fn(&str) -> bool,
) -> anyhow::Result<ArrayOutcome> {
    let job_id = match running_job_of(sub, client)? {
        Some(id) => id,
        None => submit(sub, s, client)?,
    };
    wait_for(&job_id, s, client)?;
    let (mut done, mut failed) = (Vec::new(), Vec::new());
    for (element, t) in &sub.tasks {
        if is_done(&t.key) {
            done.push(t.key.clone());
            continue;
        }
        let exit_code = std::fs::read_to_string(sub.task_exit_file(&t.key))
            .ok()
            .and_then(|c| c.trim().parse().ok());
        failed.push(FailedTask {
            key: t.key.clone(),
            name: t.name.clone(),
            log: sub.task_log(&t.key),
            element_log: sub.element_log(*element),
            exit_code,
        });
    }
    Ok(ArrayOutcome {
        job_id,
        done,
        failed,
    })
}

/// The job id recorded for `sub` if that job is still in the queue.
fn running_job_of(sub: &Submission, client: &SlurmClient) -> anyhow::Result<Option<String>> {
    let Ok(id) = std::fs::read_to_string(sub.job_id_file()) else {
        return Ok(None);
    };
    let id = id.trim().to_string();
    Ok(client.job_active(&id)?.then_some(id))
}

fn submit(sub: &Submission, s: &SlurmSettings, client: &SlurmClient) -> anyhow::Result<String> {
    if sub.n_elements == 0 {
        bail!("nothing to submit: the array plan has no tasks");
    }
    sub.write()?;
    // Exit files of an earlier submission of the same tasks would pass for this job's.
    for (_, t) in &sub.tasks {
        let exit = sub.task_exit_file(&t.key);
        if exit.exists() {
            std::fs::remove_file(&exit).with_context(|| format!("removing {}", exit.display()))?;
        }
    }
    let cmd = sbatch_command(sub, s);
    let out = client.run(&client.sbatch, &cmd[1..])?;
    if !out.status.success() {
        bail!(
            "sbatch failed ({}): {}\ncommand: {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim(),
            cmd.join(" ")
        );
    }
    let id = parse_job_id(&String::from_utf8_lossy(&out.stdout))?;
    write_atomic(&sub.job_id_file(), &format!("{id}\n"))?;
    Ok(id)
}

/// Consecutive failed `squeue` polls tolerated (a busy controller may not answer every poll).
const MAX_SQUEUE_FAILURES: usize = 5;

fn wait_for(job_id: &str, s: &SlurmSettings, client: &SlurmClient) -> anyhow::Result<()> {
    let start = Instant::now();
    let mut failures = 0;
    loop {
        match client.job_active(job_id) {
            Ok(false) => return Ok(()),
            Ok(true) => failures = 0,
            Err(e) if failures + 1 >= MAX_SQUEUE_FAILURES => return Err(e),
            Err(_) => failures += 1,
        }
        if let Some(limit) = s.wait_limit_seconds
            && start.elapsed().as_secs_f64() > limit
        {
            bail!(
                "job {job_id} still in the queue after slurm.wait_limit_seconds = {limit}; it keeps \
                 running, and the next run waits for it again"
            );
        }
        std::thread::sleep(Duration::from_secs_f64(s.poll_seconds));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::slurm::plan::{PlannedTask, plan_array};
    use crate::pipeline::slurm::script::TaskCommand;

    fn setup(dir: &std::path::Path) -> (Submission, SlurmSettings) {
        let s = SlurmSettings {
            log_dir: dir.join("slurm"),
            poll_seconds: 0.01,
            ..Default::default()
        };
        let tasks = vec![PlannedTask {
            key: "k0".into(),
            name: "zero".into(),
            est_seconds: 1.0,
        }];
        let cmd = TaskCommand {
            program: "true".into(),
            args: vec![],
        };
        (
            Submission::new(&plan_array(&tasks, &s).unwrap(), &s, &cmd).unwrap(),
            s,
        )
    }

    /// A fake client program: a shell script with the given body.
    fn fake(dir: &std::path::Path, name: &str, body: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
        Command::new("chmod").arg("+x").arg(&p).status().unwrap();
        p
    }

    #[test]
    fn sbatch_failure_is_an_error_with_its_message() {
        let tmp = tempfile::tempdir().unwrap();
        let (sub, s) = setup(tmp.path());
        let client = SlurmClient {
            sbatch: fake(
                tmp.path(),
                "sbatch",
                "echo 'sbatch: error: invalid partition specified' >&2; exit 1",
            ),
            squeue: fake(tmp.path(), "squeue", "exit 0"),
            slurm_conf: None,
        };
        let e = submit_and_wait(&sub, &s, &client, &|_| true)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sbatch failed") && e.contains("invalid partition"),
            "{e}"
        );
        assert!(!sub.job_id_file().exists());
    }

    #[test]
    fn finished_job_reports_tasks_by_the_store_and_exit_files() {
        let tmp = tempfile::tempdir().unwrap();
        let (sub, s) = setup(tmp.path());
        let polls = tmp.path().join("polls");
        let client = SlurmClient {
            sbatch: fake(tmp.path(), "sbatch", "echo '42;cluster'"),
            // Two polls see the job running, then Slurm has forgotten it.
            squeue: fake(
                tmp.path(),
                "squeue",
                &format!(
                    "echo x >> {p}; [ $(wc -l < {p}) -le 2 ] && echo RUNNING && exit 0; \
                 echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1",
                    p = polls.display()
                ),
            ),
            slurm_conf: None,
        };
        let out = submit_and_wait(&sub, &s, &client, &|_| false).unwrap();
        assert_eq!(out.job_id, "42");
        assert_eq!(std::fs::read_to_string(sub.job_id_file()).unwrap(), "42\n");
        assert_eq!(std::fs::read_to_string(&polls).unwrap().lines().count(), 3);
        let f = &out.failed[0];
        assert_eq!((f.key.as_str(), f.exit_code), ("k0", None));
        assert!(f.to_string().contains("killed or never started"), "{f}");
        std::fs::write(sub.task_exit_file("k0"), "3\n").unwrap();
        std::fs::remove_file(&polls).unwrap();
        let out = submit_and_wait(&sub, &s, &client, &|_| false).unwrap();
        assert_eq!(out.failed[0].exit_code, Some(3));
        assert_eq!(out.failed[0].log, sub.logs.join("k0.log"));
        let out = submit_and_wait(&sub, &s, &client, &|k| k == "k0").unwrap();
        assert_eq!((out.done, out.failed), (vec!["k0".to_string()], vec![]));
    }

    #[test]
    fn a_queued_job_of_the_same_submission_is_awaited_not_resubmitted() {
        let tmp = tempfile::tempdir().unwrap();
        let (sub, s) = setup(tmp.path());
        sub.write().unwrap();
        std::fs::write(sub.job_id_file(), "7\n").unwrap();
        let client = SlurmClient {
            sbatch: fake(
                tmp.path(),
                "sbatch",
                "echo 'must not be called' >&2; exit 1",
            ),
            squeue: fake(
                tmp.path(),
                "squeue",
                &format!(
                    "[ -e {0} ] && exit 0; touch {0}; echo PENDING",
                    tmp.path().join("seen").display()
                ),
            ),
            slurm_conf: None,
        };
        assert_eq!(
            submit_and_wait(&sub, &s, &client, &|_| true)
                .unwrap()
                .job_id,
            "7"
        );
    }

    #[test]
    fn squeue_failing_repeatedly_is_an_error() {
        let tmp = tempfile::tempdir().unwrap();
        let (sub, s) = setup(tmp.path());
        let client = SlurmClient {
            sbatch: fake(tmp.path(), "sbatch", "echo 9"),
            squeue: fake(
                tmp.path(),
                "squeue",
                "echo 'squeue: error: Unable to contact slurm controller' >&2; exit 1",
            ),
            slurm_conf: None,
        };
        let e = submit_and_wait(&sub, &s, &client, &|_| true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("Unable to contact"), "{e}");
    }

    #[test]
    fn wait_limit_stops_waiting_with_a_clear_error() {
        let tmp = tempfile::tempdir().unwrap();
        let (sub, mut s) = setup(tmp.path());
        s.wait_limit_seconds = Some(0.05);
        let client = SlurmClient {
            sbatch: fake(tmp.path(), "sbatch", "echo 9"),
            squeue: fake(tmp.path(), "squeue", "echo PENDING"),
            slurm_conf: None,
        };
        let e = submit_and_wait(&sub, &s, &client, &|_| true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("slurm.wait_limit_seconds"), "{e}");
    }
}
