//! How far the store has got with a profile that is not (yet) the default (`[progress]` of
//! pipeline.toml, issue 32): per network family, the tasks of its selection that are stored
//! and their recorded seconds. The README's status block reports it.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use super::cost::seconds_by_key;
use super::dag::Dag;
use super::store::{Entry, Store};

/// Label of the tasks that belong to no one network family (fits across families, claims,
/// figures).
pub const ACROSS_FAMILIES: &str = "(across families)";

/// One family's tasks in a profile's selection.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SetProgress {
    pub stored: usize,
    pub total: usize,
    /// Recorded seconds of the stored tasks (each task runs on one core).
    pub seconds: f64,
    /// Stored tasks without a recorded time (entries from before times were recorded).
    pub untimed: usize,
}

/// A profile's progress, by family (the `networks` of the profile, then [`ACROSS_FAMILIES`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileProgress {
    pub profile: String,
    pub sets: BTreeMap<String, SetProgress>,
}

/// A `[progress]` profile's plan: its tasks (`selected`, by node, of `dag`) and its family
/// names.
#[derive(Clone, Debug)]
pub struct ProgressPlan {
    pub profile: String,
    pub dag: Dag,
    pub selected: Vec<bool>,
    pub networks: BTreeSet<String>,
}

/// The progress of every plan in `store`, read when called (at publication, after a run).
pub fn progress_of(plans: &[ProgressPlan], store: &Store) -> Vec<ProfileProgress> {
    if plans.is_empty() {
        return Vec::new();
    }
    let seconds = seconds_by_key(store);
    plans.iter().map(|p| p.progress(store, &seconds)).collect()
}

impl ProgressPlan {
    /// The progress of the selected tasks in `store`; `seconds`: recorded seconds by key.
    fn progress(&self, store: &Store, seconds: &HashMap<String, f64>) -> ProfileProgress {
        let mut sets: BTreeMap<String, SetProgress> = BTreeMap::new();
        for (n, _) in self
            .dag
            .nodes
            .iter()
            .zip(&self.selected)
            .filter(|(_, s)| **s)
        {
            let set = n
                .task
                .name
                .split('/')
                .nth(1)
                .filter(|s| self.networks.contains(*s))
                .unwrap_or(ACROSS_FAMILIES);
            let e = sets.entry(set.to_string()).or_default();
            e.total += 1;
            if store.check(&n.task.stage, &n.key) == Entry::Valid {
                e.stored += 1;
                match seconds.get(&n.key) {
                    Some(s) => e.seconds += s,
                    None => e.untimed += 1,
                }
            }
        }
        ProfileProgress {
            profile: self.profile.clone(),
            sets,
        }
    }
}
