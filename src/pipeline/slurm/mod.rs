//! Slurm executor (issue 8): runs the stale tasks of a stage as one `sbatch --array` job over a
//! shared store.
//!
//! Flow: [`plan_array`] packs [`PlannedTask`]s into array elements; [`Submission::new`] lays out
//! `log_dir/<id>/` (manifest, batch script, logs); [`DryRun`] shows the sbatch command and array
//! size; [`submit_and_wait`] submits, polls `squeue` until the job has left the queue, and
//! reports each task as done (the store trusts its result) or [`FailedTask`] (key and logs).
//! Array element `i` runs, in order, every task of element `i` of the manifest through a
//! [`TaskCommand`] — normally [`TaskCommand::fibernet_run_task`]. The store's atomic writes make
//! a killed task leave nothing trusted; the caller resubmits only tasks still stale.

mod manifest;
mod monitor;
mod plan;
mod sbatch;
mod script;
mod settings;
mod submission;

pub use manifest::{element_keys, manifest_text};
pub use monitor::{ArrayOutcome, FailedTask, SlurmClient, submit_and_wait};
pub use plan::{ArrayPlan, PlanError, PlannedTask, plan_array};
pub use sbatch::{DryRun, parse_job_id, sbatch_command};
pub use script::{KEY_PLACEHOLDER, TaskCommand, job_script, shell_quote};
pub use settings::{SettingsError, SlurmSettings};
pub use submission::Submission;
