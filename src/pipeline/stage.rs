//! The stage abstraction: what a science stage implements, and the registry of stages.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use polars::prelude::DataFrame;

use super::key::Params;
use super::plan_progress::ProfileProgress;
use super::tree::{PublishDir, Tree};
use crate::sweep::Mode;

/// What a running task knows about itself.
pub struct TaskCtx<'a> {
    /// Task name, e.g. `sweep/tri/r0/fixed/k0.001/+1` (stable across parameter changes).
    pub name: &'a str,
    /// Task key (sha256, see [`super::key::task_key`]).
    pub key: &'a str,
    /// Canonical parameters; the task must depend on nothing else but its inputs.
    pub params: &'a Params,
    /// The results directory (`results/`): human-facing files (figures) go below it.
    pub results: &'a Path,
    /// A private, empty directory for files the task makes besides its table (e.g. a
    /// network's nodes/segments/hinges). They are moved into the store and hashed with it.
    pub files: &'a Path,
    /// The stored file directories of the inputs, in input order (may not exist if an input
    /// wrote no files).
    pub input_files: &'a [PathBuf],
    /// The stage of each input, in input order.
    pub input_stages: &'a [&'a str],
}

/// One kind of task. `run` must be a pure function of `ctx.params` and `inputs` (seed any
/// randomness from the parameters), so that any process may run any task.
pub trait Stage: Send + Sync {
    /// Stage name, as used in task names, the store layout and `--stage`.
    fn name(&self) -> &str;
    /// Code version: bump it whenever the stage's results for the same inputs would change.
    fn version(&self) -> u32;
    /// Name of the tidy table (`results/<name>.parquet`) that concatenates the outputs of all
    /// tasks of this stage, in plan order; `None` for none.
    fn tidy_table(&self) -> Option<&str> {
        None
    }
    /// Where the task's files are published (a figure's PNG/SVG/data to `figures/`); `None`
    /// for none. The published copy is rendered from the store, never by the task itself.
    fn publishes(&self) -> Option<PublishDir> {
        None
    }
    /// Compute the task's table from its inputs' tables (in the order of the task's inputs).
    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame>;
}

/// The checks of pipeline.toml's `[claims.families]` section, registered by the science stages:
/// the validator names FILE:LINE and the key without knowing what a claim is.
#[derive(Clone, Copy)]
pub struct ClaimRules {
    /// Every claim id, in scorecard order.
    pub ids: fn() -> Vec<&'static str>,
    /// What a single-family claim is measured on: `Some(None)` the linear responses of a network
    /// set ("set"), `Some(Some(mode))` one of its protocols, of that boundary mode
    /// ("set/protocol"); `None` for a claim across families.
    pub family: fn(&str) -> Option<Option<Mode>>,
}

impl Default for ClaimRules {
    /// No claims (an engine without the claims stage).
    fn default() -> Self {
        ClaimRules {
            ids: Vec::new,
            family: |_| None,
        }
    }
}

/// Writes the documents made from a rendered publication (`out`: its tables and files), with
/// templates read from the committed tree `real` (e.g. README.md around a generated block) and
/// the progress of the profiles of `[progress]`.
pub type Documents = fn(out: &Tree, real: &Tree, progress: &[ProfileProgress]) -> Result<()>;

/// The stages a build knows, by name, and the section checks they register.
#[derive(Default)]
pub struct Registry {
    stages: BTreeMap<String, Box<dyn Stage>>,
    claim_rules: ClaimRules,
    documents: Option<Documents>,
}

impl Registry {
    /// An empty registry.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a stage; a second stage of the same name replaces the first.
    pub fn register(&mut self, stage: Box<dyn Stage>) -> &mut Self {
        self.stages.insert(stage.name().to_string(), stage);
        self
    }

    /// Set the checks of the `[claims.families]` section.
    pub fn set_claim_rules(&mut self, rules: ClaimRules) -> &mut Self {
        self.claim_rules = rules;
        self
    }

    pub fn claim_rules(&self) -> &ClaimRules {
        &self.claim_rules
    }

    /// Set the writer of the documents made from the publication.
    pub fn set_documents(&mut self, documents: Documents) -> &mut Self {
        self.documents = Some(documents);
        self
    }

    /// Write the documents of a rendered publication (none without a writer).
    pub fn write_documents(
        &self,
        out: &Tree,
        real: &Tree,
        progress: &[ProfileProgress],
    ) -> Result<()> {
        self.documents.map_or(Ok(()), |d| d(out, real, progress))
    }

    /// The stage called `name`, or an error saying this build lacks it.
    pub fn get(&self, name: &str) -> Result<&dyn Stage> {
        match self.stages.get(name) {
            Some(s) => Ok(s.as_ref()),
            None => bail!(
                "stage `{name}` is not available in this build (registered: {})",
                self.names().join(", ")
            ),
        }
    }

    /// Names of the registered stages, sorted.
    pub fn names(&self) -> Vec<&str> {
        self.stages.keys().map(String::as_str).collect()
    }
}
