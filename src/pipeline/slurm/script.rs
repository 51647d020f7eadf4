//! The batch script every array element runs, and the task command it runs per key.

use std::path::{Path, PathBuf};

/// Placeholder in [`TaskCommand::args`] replaced by the task key.
pub const KEY_PLACEHOLDER: &str = "{key}";

/// The command one task runs on a compute node, with [`KEY_PLACEHOLDER`] among its arguments.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskCommand {
    pub program: PathBuf,
    pub args: Vec<String>,
}

impl TaskCommand {
    /// `BINARY --results RESULTS run-task --config CONFIG --profile PROFILE --key {key}`: one
    /// pipeline task against the shared store below RESULTS. The paths must be visible from the
    /// compute nodes (use absolute paths).
    pub fn fibernet_run_task(binary: &Path, results: &Path, config: &Path, profile: &str) -> Self {
        let s = |p: &Path| p.display().to_string();
        TaskCommand {
            program: binary.to_path_buf(),
            args: vec![
                "--results".into(),
                s(results),
                "run-task".into(),
                "--config".into(),
                s(config),
                "--profile".into(),
                profile.into(),
                "--key".into(),
                KEY_PLACEHOLDER.into(),
            ],
        }
    }

    /// The command as a shell word list, the key read from the shell variable `$key`.
    fn shell_words(&self) -> String {
        let mut words = vec![shell_quote(&self.program.display().to_string())];
        words.extend(self.args.iter().map(|a| {
            if a == KEY_PLACEHOLDER {
                "\"$key\"".to_string()
            } else {
                shell_quote(a)
            }
        }));
        words.join(" ")
    }
}

/// Quotes `s` as one POSIX shell word.
pub fn shell_quote(s: &str) -> String {
    let plain = !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-_./=:,+@%".contains(&b));
    if plain {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// The batch script: runs, in order, every task of element `$SLURM_ARRAY_TASK_ID` of the
/// manifest, each with its output in `LOGS/KEY.log` and its exit code then written (atomically)
/// to `LOGS/KEY.exit`. A failing task does not stop the others; the element exits 1 if any failed.
/// A task without an `.exit` file was killed (time limit, node failure) or never started.
pub fn job_script(manifest: &Path, logs: &Path, cmd: &TaskCommand) -> String {
    format!(
        r#"#!/bin/sh
# fibernet Slurm array element: runs the tasks of element $SLURM_ARRAY_TASK_ID of the manifest.
manifest={manifest}
logs={logs}
status=0
while IFS='	' read -r element key name; do
    [ "$element" = "$SLURM_ARRAY_TASK_ID" ] || continue
    rm -f "$logs/$key.exit"
    echo "fibernet task $key ($name) on $(hostname) at $(date -u +%FT%TZ)" >"$logs/$key.log"
    {cmd} >>"$logs/$key.log" 2>&1 </dev/null
    code=$?
    echo "$code" >"$logs/$key.exit.tmp" && mv "$logs/$key.exit.tmp" "$logs/$key.exit"
    [ "$code" -eq 0 ] || status=1
done <"$manifest"
exit $status
"#,
        manifest = shell_quote(&manifest.display().to_string()),
        logs = shell_quote(&logs.display().to_string()),
        cmd = cmd.shell_words(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::process::Command;

    #[test]
    fn shell_quote_survives_the_shell() {
        for s in [
            "plain",
            "with space",
            "it's",
            "",
            "$HOME",
            "a\"b",
            "semi;colon",
        ] {
            let out = Command::new("sh")
                .arg("-c")
                .arg(format!("printf %s {}", shell_quote(s)))
                .output()
                .unwrap();
            assert_eq!(String::from_utf8(out.stdout).unwrap(), s);
        }
    }

    #[test]
    fn fibernet_command_substitutes_the_key() {
        let c = TaskCommand::fibernet_run_task(
            Path::new("/opt/fibernet"),
            Path::new("/p/results"),
            Path::new("/p/pipeline.toml"),
            "paper",
        );
        assert_eq!(
            c.shell_words(),
            "/opt/fibernet --results /p/results run-task --config /p/pipeline.toml --profile paper --key \"$key\""
        );
    }

    /// Runs the script outside Slurm, as element 1, with a task command that fails for key `b`.
    #[test]
    fn script_runs_only_its_element_and_records_exit_codes() {
        let dir = tempfile::tempdir().unwrap();
        let (manifest, logs) = (dir.path().join("manifest.tsv"), dir.path().join("my logs"));
        std::fs::create_dir(&logs).unwrap();
        std::fs::write(
            &manifest,
            "# header\n0\tz\tzero\n1\ta\tfirst task\n1\tb\tsecond\n1\tc\tthird\n",
        )
        .unwrap();
        let cmd = TaskCommand {
            program: "sh".into(),
            args: vec![
                "-c".into(),
                "echo running $0; [ $0 != b ]".into(),
                KEY_PLACEHOLDER.into(),
            ],
        };
        let script = dir.path().join("job.sh");
        std::fs::write(&script, job_script(&manifest, &logs, &cmd)).unwrap();
        let status = Command::new("sh")
            .arg(&script)
            .env("SLURM_ARRAY_TASK_ID", "1")
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(1));
        let read = |f: &str| std::fs::read_to_string(logs.join(f)).unwrap();
        assert_eq!(
            (read("a.exit"), read("b.exit"), read("c.exit")),
            ("0\n".into(), "1\n".into(), "0\n".into())
        );
        assert!(read("c.log").contains("running c"));
        assert!(read("a.log").contains("(first task)"));
        assert!(
            !logs.join("z.log").exists(),
            "element 0 must not run in element 1"
        );
    }
}
