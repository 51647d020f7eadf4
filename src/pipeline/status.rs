//! Why a task would run: compares the plan with the store and the `names` index.

use std::fmt;

use super::dag::Node;
use super::store::{Entry, Store};

/// Why a task is stale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reason {
    /// The task name has never run.
    New,
    /// Same name, different parameters.
    ParamsChanged,
    /// Same name and parameters, an input's key changed.
    InputChanged,
    /// The stage's code version changed.
    VersionChanged,
    /// This exact key ran before but its table is gone.
    Missing,
    /// The stored table does not match its recorded sha256.
    Corrupt,
    /// `--force`.
    Forced,
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(match self {
            Reason::New => "new",
            Reason::ParamsChanged => "parameters changed",
            Reason::InputChanged => "input changed",
            Reason::VersionChanged => "code version changed",
            Reason::Missing => "missing",
            Reason::Corrupt => "corrupt",
            Reason::Forced => "forced",
        })
    }
}

/// Whether a task's result is already in the store, and if not, why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Cached,
    Stale(Reason),
}

/// State of one task. A cached task stays cached even if an input is stale: keys depend on
/// input keys, not on whether those inputs are currently stored.
pub fn state_of(store: &Store, node: &Node) -> State {
    match store.check(&node.task.stage, &node.key) {
        Entry::Valid => State::Cached,
        Entry::Corrupt => State::Stale(Reason::Corrupt),
        Entry::Missing => State::Stale(match store.last_run(&node.task.name) {
            None => Reason::New,
            Some(r) if r.key == node.key => Reason::Missing,
            Some(r) if r.version != node.version => Reason::VersionChanged,
            Some(r) if r.params != node.params_text() => Reason::ParamsChanged,
            Some(r) if r.inputs != node.input_keys => Reason::InputChanged,
            Some(_) => Reason::Missing,
        }),
    }
}
