//! The sbatch command line of a submission, its answer, and `--dry-run`.

use super::script::shell_quote;
use super::settings::SlurmSettings;
use super::submission::Submission;
use anyhow::bail;
use std::fmt;

/// `sbatch --parsable --array=0-(N-1)[%K] … SCRIPT` for `sub` (the program name first).
pub fn sbatch_command(sub: &Submission, s: &SlurmSettings) -> Vec<String> {
    let last = sub.n_elements.saturating_sub(1);
    let array = match s.throttle {
        Some(k) => format!("--array=0-{last}%{k}"),
        None => format!("--array=0-{last}"),
    };
    let mut cmd = vec![
        "sbatch".to_string(),
        "--parsable".into(),
        "--job-name=fibernet".into(),
        array,
        format!("--time={}", s.time),
        format!("--mem={}", s.mem),
        format!("--output={}", sub.element_log_pattern().display()),
    ];
    if let Some(p) = &s.partition {
        cmd.push(format!("--partition={p}"));
    }
    cmd.extend(s.extra_flags.iter().cloned());
    cmd.push(sub.script.display().to_string());
    cmd
}

/// The job id from `sbatch --parsable` output (`ID` or `ID;CLUSTER`).
pub fn parse_job_id(stdout: &str) -> anyhow::Result<String> {
    let id = stdout.trim().split(';').next().unwrap_or("");
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        bail!("sbatch printed {:?}, expected a job id", stdout.trim());
    }
    Ok(id.to_string())
}

/// What `fibernet run --executor slurm --dry-run` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct DryRun {
    pub command: Vec<String>,
    pub elements: usize,
    pub tasks: usize,
}

impl DryRun {
    pub fn new(sub: &Submission, s: &SlurmSettings) -> Self {
        DryRun {
            command: sbatch_command(sub, s),
            elements: sub.n_elements,
            tasks: sub.tasks.len(),
        }
    }
}

impl fmt::Display for DryRun {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let words: Vec<String> = self.command.iter().map(|w| shell_quote(w)).collect();
        writeln!(f, "{}", words.join(" "))?;
        write!(
            f,
            "array size: {} elements running {} tasks",
            self.elements, self.tasks
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::slurm::plan::{PlannedTask, plan_array};
    use crate::pipeline::slurm::script::TaskCommand;

    fn submission(n: usize, s: &SlurmSettings) -> Submission {
        let tasks: Vec<_> = (0..n)
            .map(|i| PlannedTask {
                key: format!("k{i}"),
                name: String::new(),
                est_seconds: 1.0,
            })
            .collect();
        let cmd = TaskCommand {
            program: "true".into(),
            args: vec![],
        };
        Submission::new(&plan_array(&tasks, s).unwrap(), s, &cmd).unwrap()
    }

    #[test]
    fn command_carries_array_throttle_resources_and_extra_flags() {
        let s = SlurmSettings {
            partition: Some("short".into()),
            throttle: Some(4),
            tasks_per_element: 2,
            extra_flags: vec!["--account=lab".into()],
            log_dir: "/shared/slurm".into(),
            ..Default::default()
        };
        let sub = submission(5, &s);
        let cmd = sbatch_command(&sub, &s);
        assert_eq!(
            &cmd[..4],
            [
                "sbatch",
                "--parsable",
                "--job-name=fibernet",
                "--array=0-2%4"
            ]
        );
        for flag in [
            "--time=01:00:00",
            "--mem=2G",
            "--partition=short",
            "--account=lab",
        ] {
            assert!(
                cmd.contains(&flag.to_string()),
                "{flag} missing from {cmd:?}"
            );
        }
        assert!(cmd.contains(&format!(
            "--output={}/logs/element-%a.out",
            sub.dir.display()
        )));
        assert_eq!(cmd.last().unwrap(), &sub.script.display().to_string());
        let shown = DryRun::new(&sub, &s).to_string();
        assert!(
            shown.ends_with("array size: 3 elements running 5 tasks"),
            "{shown}"
        );
    }

    #[test]
    fn job_id_is_parsed_or_rejected() {
        assert_eq!(parse_job_id("1234\n").unwrap(), "1234");
        assert_eq!(parse_job_id("77;cluster\n").unwrap(), "77");
        assert!(parse_job_id("").is_err());
        assert!(parse_job_id("Submitted batch job 5").is_err());
    }
}
