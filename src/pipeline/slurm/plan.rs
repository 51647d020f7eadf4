//! Packing stale tasks into the elements of one array job.

use super::settings::SlurmSettings;
use std::collections::HashSet;
use thiserror::Error;

/// One stale task as the planner hands it over.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedTask {
    /// The task's store key (sha256 hex). It names files and appears in shell scripts, so only
    /// ASCII letters, digits, `-` and `_` are allowed.
    pub key: String,
    /// Human-readable task name for logs and reports (no tabs or newlines).
    pub name: String,
    /// Estimated run time in seconds, used only for packing.
    pub est_seconds: f64,
}

/// The elements of one array job: element `i` runs `elements[i]` in order.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayPlan {
    pub elements: Vec<Vec<PlannedTask>>,
}

impl ArrayPlan {
    /// Number of tasks over all elements.
    pub fn n_tasks(&self) -> usize {
        self.elements.iter().map(Vec::len).sum()
    }

    /// All tasks, element by element.
    pub fn tasks(&self) -> impl Iterator<Item = &PlannedTask> {
        self.elements.iter().flatten()
    }
}

/// A task list that cannot be submitted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    #[error("task key {0:?} is invalid: a non-empty string of ASCII letters, digits, '-' or '_'")]
    BadKey(String),
    #[error("task key {0} appears twice in one submission")]
    DuplicateKey(String),
    #[error("task {key}: name {name:?} may not contain tabs or newlines")]
    BadName { key: String, name: String },
    #[error("task {key}: est_seconds = {est} is invalid: a finite number >= 0")]
    BadEstimate { key: String, est: f64 },
    #[error(
        "{elements} array elements exceed slurm.max_array_size = {max}; raise slurm.tasks_per_element \
         or slurm.pack_seconds to pack more tasks per element"
    )]
    TooManyElements { elements: usize, max: usize },
}

/// Packs `tasks` in their given order (so the plan is deterministic): an element takes the next
/// task while it holds fewer than `tasks_per_element` tasks and its summed estimate stays within
/// `pack_seconds`; an empty element always takes the next task. `s` must be validated.
pub fn plan_array(tasks: &[PlannedTask], s: &SlurmSettings) -> Result<ArrayPlan, PlanError> {
    let mut seen = HashSet::new();
    for t in tasks {
        if t.key.is_empty()
            || !t
                .key
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
        {
            return Err(PlanError::BadKey(t.key.clone()));
        }
        if !seen.insert(t.key.as_str()) {
            return Err(PlanError::DuplicateKey(t.key.clone()));
        }
        if t.name.contains(['\t', '\n', '\r']) {
            return Err(PlanError::BadName {
                key: t.key.clone(),
                name: t.name.clone(),
            });
        }
        if !(t.est_seconds.is_finite() && t.est_seconds >= 0.0) {
            return Err(PlanError::BadEstimate {
                key: t.key.clone(),
                est: t.est_seconds,
            });
        }
    }
    let mut elements: Vec<Vec<PlannedTask>> = Vec::new();
    let mut load = 0.0;
    for t in tasks {
        let fits = elements.last().is_some_and(|e| {
            e.len() < s.tasks_per_element && load + t.est_seconds <= s.pack_seconds
        });
        if fits {
            load += t.est_seconds;
            elements.last_mut().unwrap().push(t.clone());
        } else {
            load = t.est_seconds;
            elements.push(vec![t.clone()]);
        }
    }
    if elements.len() > s.max_array_size {
        return Err(PlanError::TooManyElements {
            elements: elements.len(),
            max: s.max_array_size,
        });
    }
    Ok(ArrayPlan { elements })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task(i: usize, est: f64) -> PlannedTask {
        PlannedTask {
            key: format!("k{i}"),
            name: format!("task {i}"),
            est_seconds: est,
        }
    }

    fn settings(per: usize, pack: f64) -> SlurmSettings {
        SlurmSettings {
            tasks_per_element: per,
            pack_seconds: pack,
            ..Default::default()
        }
    }

    fn keys(p: &ArrayPlan) -> Vec<Vec<&str>> {
        p.elements
            .iter()
            .map(|e| e.iter().map(|t| t.key.as_str()).collect())
            .collect()
    }

    #[test]
    fn short_tasks_are_packed_up_to_the_count_limit() {
        let tasks: Vec<_> = (0..5).map(|i| task(i, 1.0)).collect();
        let p = plan_array(&tasks, &settings(2, 100.0)).unwrap();
        assert_eq!(keys(&p), [vec!["k0", "k1"], vec!["k2", "k3"], vec!["k4"]]);
        assert_eq!(p.n_tasks(), 5);
    }

    #[test]
    fn packing_respects_the_time_budget_and_long_tasks_run_alone() {
        let tasks = vec![
            task(0, 40.0),
            task(1, 50.0),
            task(2, 20.0),
            task(3, 500.0),
            task(4, 1.0),
        ];
        let p = plan_array(&tasks, &settings(10, 100.0)).unwrap();
        assert_eq!(
            keys(&p),
            [vec!["k0", "k1"], vec!["k2"], vec!["k3"], vec!["k4"]]
        );
    }

    #[test]
    fn every_task_is_planned_exactly_once_in_order() {
        let tasks: Vec<_> = (0..37).map(|i| task(i, (i % 7) as f64 * 13.0)).collect();
        let p = plan_array(&tasks, &settings(4, 60.0)).unwrap();
        let flat: Vec<_> = p.tasks().cloned().collect();
        assert_eq!(flat, tasks);
        for e in &p.elements {
            assert!(!e.is_empty() && e.len() <= 4);
            let load: f64 = e.iter().map(|t| t.est_seconds).sum();
            assert!(e.len() == 1 || load <= 60.0, "element over budget: {load}");
        }
        assert!(
            plan_array(&[], &settings(4, 60.0))
                .unwrap()
                .elements
                .is_empty()
        );
    }

    #[test]
    fn bad_tasks_and_oversized_arrays_are_rejected() {
        let s = settings(1, 10.0);
        let mut bad_key = task(0, 1.0);
        bad_key.key = "a b".into();
        assert_eq!(
            plan_array(&[bad_key], &s),
            Err(PlanError::BadKey("a b".into()))
        );
        assert!(matches!(
            plan_array(&[task(0, 1.0), task(0, 2.0)], &s),
            Err(PlanError::DuplicateKey(_))
        ));
        let mut bad_name = task(0, 1.0);
        bad_name.name = "a\tb".into();
        assert!(matches!(
            plan_array(&[bad_name], &s),
            Err(PlanError::BadName { .. })
        ));
        assert!(matches!(
            plan_array(&[task(0, f64::INFINITY)], &s),
            Err(PlanError::BadEstimate { .. })
        ));
        let many: Vec<_> = (0..3).map(|i| task(i, 1.0)).collect();
        let s = SlurmSettings {
            max_array_size: 2,
            ..s
        };
        let e = plan_array(&many, &s).unwrap_err();
        assert_eq!(
            e,
            PlanError::TooManyElements {
                elements: 3,
                max: 2
            }
        );
        assert!(e.to_string().contains("slurm.max_array_size"));
    }
}
