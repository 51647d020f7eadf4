//! The files of one array-job submission: manifest, batch script and log directory.
//!
//! A submission lives in `log_dir/<id>/`, where `<id>` is a sha256 prefix of the manifest and
//! the task command, so resubmitting the same stale tasks with the same command reuses the
//! directory (and can find a job of an interrupted run still in the queue, see `monitor`).

use super::manifest::manifest_text;
use super::plan::{ArrayPlan, PlannedTask};
use super::script::{TaskCommand, job_script};
use super::settings::SlurmSettings;
use anyhow::Context;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone)]
pub struct Submission {
    /// `log_dir/<id>`, absolute.
    pub dir: PathBuf,
    pub manifest: PathBuf,
    pub script: PathBuf,
    /// Per-task `KEY.log` / `KEY.exit` and per-element `element-I.out`.
    pub logs: PathBuf,
    /// Tasks with the array index of their element.
    pub tasks: Vec<(usize, PlannedTask)>,
    pub n_elements: usize,
    manifest_text: String,
    script_text: String,
}

impl Submission {
    /// Lays out the submission of `plan` (writes nothing; see [`Submission::write`]).
    pub fn new(plan: &ArrayPlan, s: &SlurmSettings, cmd: &TaskCommand) -> anyhow::Result<Self> {
        let manifest_text = manifest_text(plan);
        let mut h = Sha256::new();
        h.update(manifest_text.as_bytes());
        h.update(format!("{cmd:?}").as_bytes());
        let id: String = h.finalize()[..8]
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        let root = std::path::absolute(&s.log_dir)
            .with_context(|| format!("slurm.log_dir = {}", s.log_dir.display()))?;
        let dir = root.join(id);
        let (manifest, script, logs) = (
            dir.join("manifest.tsv"),
            dir.join("job.sh"),
            dir.join("logs"),
        );
        let script_text = job_script(&manifest, &logs, cmd);
        let tasks = plan
            .elements
            .iter()
            .enumerate()
            .flat_map(|(i, e)| e.iter().map(move |t| (i, t.clone())))
            .collect();
        Ok(Submission {
            dir,
            manifest,
            script,
            logs,
            tasks,
            n_elements: plan.elements.len(),
            manifest_text,
            script_text,
        })
    }

    /// Creates the directories and writes manifest and script (each atomically).
    pub fn write(&self) -> anyhow::Result<()> {
        std::fs::create_dir_all(&self.logs)
            .with_context(|| format!("creating {}", self.logs.display()))?;
        write_atomic(&self.manifest, &self.manifest_text)?;
        write_atomic(&self.script, &self.script_text)
    }

    /// Slurm's output file of array element `index`.
    pub fn element_log(&self, index: usize) -> PathBuf {
        self.logs.join(format!("element-{index}.out"))
    }

    /// The `--output` pattern matching [`Submission::element_log`].
    pub fn element_log_pattern(&self) -> PathBuf {
        self.logs.join("element-%a.out")
    }

    pub fn task_log(&self, key: &str) -> PathBuf {
        self.logs.join(format!("{key}.log"))
    }

    /// Written by the batch script when a task exits; holds its exit code.
    pub fn task_exit_file(&self, key: &str) -> PathBuf {
        self.logs.join(format!("{key}.exit"))
    }

    /// Holds the Slurm job id once sbatch accepted the job.
    pub fn job_id_file(&self) -> PathBuf {
        self.dir.join("job_id")
    }
}

/// Writes `text` to a temporary file beside `path`, then renames it over `path`.
pub(crate) fn write_atomic(path: &Path, text: &str) -> anyhow::Result<()> {
    let tmp = path.with_extension(format!("tmp.{}", std::process::id()));
    std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path)
        .with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(keys: &[&str]) -> ArrayPlan {
        let t = |k: &&str| PlannedTask {
            key: k.to_string(),
            name: k.to_string(),
            est_seconds: 1.0,
        };
        ArrayPlan {
            elements: keys.iter().map(|k| vec![t(k)]).collect(),
        }
    }

    #[test]
    fn the_directory_is_addressed_by_tasks_and_command() {
        let tmp = tempfile::tempdir().unwrap();
        let s = SlurmSettings {
            log_dir: tmp.path().into(),
            ..Default::default()
        };
        let cmd = TaskCommand {
            program: "true".into(),
            args: vec![],
        };
        let other = TaskCommand {
            program: "false".into(),
            args: vec![],
        };
        let a = Submission::new(&plan(&["a", "b"]), &s, &cmd).unwrap();
        assert_eq!(
            a.dir,
            Submission::new(&plan(&["a", "b"]), &s, &cmd).unwrap().dir
        );
        assert_ne!(a.dir, Submission::new(&plan(&["a"]), &s, &cmd).unwrap().dir);
        assert_ne!(
            a.dir,
            Submission::new(&plan(&["a", "b"]), &s, &other).unwrap().dir
        );
        assert_eq!(
            a.tasks
                .iter()
                .map(|(i, t)| (*i, t.key.as_str()))
                .collect::<Vec<_>>(),
            [(0, "a"), (1, "b")]
        );
        assert!(!a.dir.exists(), "new() writes nothing");
        a.write().unwrap();
        assert!(
            std::fs::read_to_string(&a.manifest)
                .unwrap()
                .contains("1\tb\tb\n")
        );
        assert!(
            std::fs::read_to_string(&a.script)
                .unwrap()
                .starts_with("#!/bin/sh")
        );
        assert!(a.logs.is_dir());
    }
}
