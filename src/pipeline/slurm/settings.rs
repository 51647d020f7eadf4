//! `[slurm]` settings of pipeline.toml and their validation.

use serde::Deserialize;
use std::path::PathBuf;
use thiserror::Error;

/// How the Slurm executor submits array jobs. Every field has a default, so `[slurm]` may name
/// only what a site needs (usually `partition`, `time`, `mem`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlurmSettings {
    /// `--partition`; `None` uses the cluster's default partition.
    pub partition: Option<String>,
    /// `--time` of one array element (all tasks packed into it), in a Slurm time format:
    /// `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`.
    pub time: String,
    /// `--mem` of one array element: an integer with optional unit K, M, G or T.
    pub mem: String,
    /// Array throttle `%K`: at most K elements run at once; `None` for no limit.
    pub throttle: Option<usize>,
    /// Further sbatch flags, passed as given (e.g. `["--account=abc", "--qos=short"]`).
    pub extra_flags: Vec<String>,
    /// At most this many tasks are packed into one array element.
    pub tasks_per_element: usize,
    /// Tasks are packed into one element while their summed estimate stays within this many
    /// seconds; a task estimated longer runs alone.
    pub pack_seconds: f64,
    /// Seconds between two `squeue` polls.
    pub poll_seconds: f64,
    /// Give up waiting after this many seconds (the job keeps running; the next run resumes
    /// waiting for it); `None` waits as long as the job lasts.
    pub wait_limit_seconds: Option<f64>,
    /// Most elements one array job may have (the cluster's `MaxArraySize` minus one).
    pub max_array_size: usize,
    /// Directory for manifests, job scripts and logs. Must be on a file system shared with the
    /// compute nodes. A relative path is taken from the working directory of `fibernet run`.
    pub log_dir: PathBuf,
    /// The fibernet binary the array elements run (absolute, visible from the compute nodes);
    /// `None` runs the binary of the submitting `fibernet run`.
    pub binary: Option<PathBuf>,
}

impl Default for SlurmSettings {
    fn default() -> Self {
        SlurmSettings {
            partition: None,
            time: "01:00:00".into(),
            mem: "2G".into(),
            throttle: None,
            extra_flags: Vec::new(),
            tasks_per_element: 16,
            pack_seconds: 300.0,
            poll_seconds: 5.0,
            wait_limit_seconds: None,
            max_array_size: 1000,
            log_dir: PathBuf::from("results/slurm"),
            binary: None,
        }
    }
}

/// A `[slurm]` setting outside its allowed range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("slurm.{name} = {value} is invalid: {allowed}")]
pub struct SettingsError {
    pub name: &'static str,
    pub value: String,
    pub allowed: &'static str,
}

/// sbatch flags the executor sets itself; `extra_flags` may not override them.
const RESERVED_FLAGS: &[&str] = &[
    "--array",
    "-a",
    "--output",
    "-o",
    "--error",
    "-e",
    "--parsable",
    "--wait",
    "-W",
    "--wrap",
];

impl SlurmSettings {
    /// Checks every field; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        match self.checks().into_iter().find(|c| !c.0) {
            Some((_, name, value, allowed)) => Err(SettingsError {
                name,
                value,
                allowed,
            }),
            None => Ok(()),
        }
    }

    /// (holds, setting, its value, what is allowed), in the order they are reported.
    fn checks(&self) -> Vec<Check> {
        let mut c = self.job_checks();
        c.extend(self.executor_checks());
        c
    }

    /// The checks of what each job asks of Slurm.
    fn job_checks(&self) -> Vec<Check> {
        let partition_ok = self
            .partition
            .as_ref()
            .is_none_or(|p| !(p.is_empty() || p.chars().any(|c| c.is_whitespace() || c == ',')));
        let bad_flag = self.extra_flags.iter().find(|f| {
            let name = f.split('=').next().unwrap_or(f);
            !f.starts_with('-') || RESERVED_FLAGS.contains(&name)
        });
        vec![
            (
                partition_ok,
                "partition",
                format!("{:?}", self.partition.clone().unwrap_or_default()),
                "a single partition name without spaces or commas",
            ),
            (
                parse_time_seconds(&self.time).is_some(),
                "time",
                format!("{:?}", self.time),
                "a positive Slurm time: M, M:S, H:M:S, D-H, D-H:M or D-H:M:S",
            ),
            (
                is_memory(&self.mem),
                "mem",
                format!("{:?}", self.mem),
                "a positive integer with optional unit K, M, G or T (e.g. \"2G\")",
            ),
            (
                self.throttle != Some(0),
                "throttle",
                "0".into(),
                "an integer >= 1, or absent for no limit",
            ),
            (
                bad_flag.is_none(),
                "extra_flags",
                format!("{:?}", bad_flag.cloned().unwrap_or_default()),
                "sbatch flags starting with '-', other than --array, --output, --error, --parsable, --wait, --wrap",
            ),
        ]
    }

    /// The checks of how the executor packs, submits and waits.
    fn executor_checks(&self) -> Vec<Check> {
        let pack_ok = parse_time_seconds(&self.time).is_some_and(|t| {
            self.pack_seconds.is_finite()
                && self.pack_seconds >= 0.0
                && self.pack_seconds <= t as f64
        });
        let poll_ok =
            self.poll_seconds.is_finite() && self.poll_seconds > 0.0 && self.poll_seconds <= 3600.0;
        let wait_ok = self
            .wait_limit_seconds
            .is_none_or(|w| w.is_finite() && w > 0.0);
        let binary = self.binary.as_ref().map(|b| b.display().to_string());
        vec![
            (
                self.tasks_per_element != 0,
                "tasks_per_element",
                "0".into(),
                "an integer >= 1",
            ),
            (
                pack_ok,
                "pack_seconds",
                self.pack_seconds.to_string(),
                "a number of seconds in [0, slurm.time]",
            ),
            (
                poll_ok,
                "poll_seconds",
                self.poll_seconds.to_string(),
                "a number of seconds in (0, 3600]",
            ),
            (
                wait_ok,
                "wait_limit_seconds",
                self.wait_limit_seconds.unwrap_or_default().to_string(),
                "a positive number of seconds, or absent to wait without limit",
            ),
            (
                self.max_array_size != 0,
                "max_array_size",
                "0".into(),
                "an integer >= 1 (the cluster's MaxArraySize - 1)",
            ),
            (
                !self.log_dir.as_os_str().is_empty(),
                "log_dir",
                "\"\"".into(),
                "a directory path shared with the compute nodes",
            ),
            (
                self.binary.as_ref().is_none_or(|b| b.is_absolute()),
                "binary",
                format!("{:?}", binary.unwrap_or_default()),
                "an absolute path to the fibernet binary, visible from the compute nodes",
            ),
        ]
    }
}

/// (holds, setting, its value, what is allowed) of one setting.
type Check = (bool, &'static str, String, &'static str);

/// Seconds of a Slurm time string, `None` if malformed or zero.
fn parse_time_seconds(t: &str) -> Option<u64> {
    let num = |s: &str| -> Option<u64> {
        (!s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
            .then(|| s.parse().ok())
            .flatten()
    };
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(num(d)?), r),
        None => (None, t),
    };
    let parts: Vec<u64> = rest.split(':').map(num).collect::<Option<_>>()?;
    let secs = match (days, parts.as_slice()) {
        (None, [m]) => m * 60,
        (None, [m, s]) => m * 60 + s,
        (None, [h, m, s]) | (Some(_), [h, m, s]) => h * 3600 + m * 60 + s,
        (Some(_), [h]) => h * 3600,
        (Some(_), [h, m]) => h * 3600 + m * 60,
        _ => return None,
    } + days.unwrap_or(0) * 86400;
    (secs > 0).then_some(secs)
}

fn is_memory(m: &str) -> bool {
    let digits = m.strip_suffix(['K', 'M', 'G', 'T']).unwrap_or(m);
    !digits.is_empty()
        && digits.bytes().all(|b| b.is_ascii_digit())
        && digits.bytes().any(|b| b != b'0')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_time_formats_parse_to_seconds() {
        assert_eq!(parse_time_seconds("30"), Some(1800));
        assert_eq!(parse_time_seconds("5:30"), Some(330));
        assert_eq!(parse_time_seconds("01:00:00"), Some(3600));
        assert_eq!(parse_time_seconds("2-0"), Some(172800));
        assert_eq!(parse_time_seconds("1-02:03"), Some(86400 + 7200 + 180));
        assert_eq!(parse_time_seconds("1-00:00:10"), Some(86410));
        for bad in [
            "",
            "0",
            "1:2:3:4",
            "a",
            "1-",
            "-1",
            "1h",
            "1-2:3:4:5",
            "1:-2",
        ] {
            assert_eq!(parse_time_seconds(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn defaults_are_valid_and_toml_overrides_fields() {
        SlurmSettings::default().validate().unwrap();
        let s: SlurmSettings = toml::from_str(
            "partition = \"short\"\ntime = \"0:10:00\"\nthrottle = 8\nextra_flags = [\"--qos=x\"]",
        )
        .unwrap();
        s.validate().unwrap();
        assert_eq!(s.partition.as_deref(), Some("short"));
        assert_eq!(s.throttle, Some(8));
        assert_eq!(s.mem, "2G");
        assert!(
            toml::from_str::<SlurmSettings>("partiton = \"x\"").is_err(),
            "unknown keys are rejected"
        );
    }

    #[test]
    fn invalid_settings_name_the_field() {
        type Edit = Box<dyn Fn(&mut SlurmSettings)>;
        let cases: Vec<(&str, Edit)> = vec![
            ("partition", Box::new(|s| s.partition = Some("a b".into()))),
            ("time", Box::new(|s| s.time = "1 hour".into())),
            ("mem", Box::new(|s| s.mem = "2GB".into())),
            ("mem", Box::new(|s| s.mem = "0".into())),
            ("throttle", Box::new(|s| s.throttle = Some(0))),
            (
                "extra_flags",
                Box::new(|s| s.extra_flags = vec!["--array=0-3".into()]),
            ),
            (
                "extra_flags",
                Box::new(|s| s.extra_flags = vec!["account=x".into()]),
            ),
            ("tasks_per_element", Box::new(|s| s.tasks_per_element = 0)),
            ("pack_seconds", Box::new(|s| s.pack_seconds = 7200.0)),
            ("pack_seconds", Box::new(|s| s.pack_seconds = f64::NAN)),
            ("poll_seconds", Box::new(|s| s.poll_seconds = 0.0)),
            (
                "wait_limit_seconds",
                Box::new(|s| s.wait_limit_seconds = Some(-1.0)),
            ),
            ("max_array_size", Box::new(|s| s.max_array_size = 0)),
            (
                "binary",
                Box::new(|s| s.binary = Some("target/release/fibernet".into())),
            ),
        ];
        for (name, edit) in cases {
            let mut s = SlurmSettings::default();
            edit(&mut s);
            let e = s.validate().unwrap_err();
            assert_eq!(e.name, name);
            assert!(
                e.to_string().starts_with(&format!("slurm.{name} = ")),
                "{e}"
            );
        }
    }
}
