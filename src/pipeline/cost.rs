//! What a run will cost, said before it runs (issue 28): every stale task's seconds estimated
//! from the store's own timings, and the wall time of the plan's waves on `jobs` workers.
//!
//! A task's *class* is its stage, its name without realization and direction
//! (`sweep/tri_z32/r3/fixed/k0/+1` → `sweep/tri_z32/fixed/k0`) and the network it runs on (the
//! generate parameters without seed and realization), so that two sizes of one family never
//! stand for each other. A stale task is estimated, in this order, by
//! 1. the mean of the stored entries of its class under today's stage version;
//! 2. the entries of its class under older versions, times the class family's measured ratio of
//!    today's to older time (median over the task names stored under both; 1 when none is);
//! 3. nothing: it is counted as *unestimated*.
//!
//! A stored entry's time is its sidecar's `seconds` (recorded since issue 28), else the sum of
//! its `timing.parquet` per-step wall times (sweeps). Entries without either are not timings.

use std::collections::{BTreeMap, HashMap};
use std::fs;

use super::dag::{Dag, Node};
use super::executor::waves;
use super::status::Reason;
use super::store::{Sidecar, Store};

/// One stored entry that carries a timing.
#[derive(Clone, Debug, PartialEq)]
pub struct Timed {
    pub name: String,
    pub class: String,
    pub version: u32,
    pub seconds: f64,
}

/// Every timed entry of a store.
#[derive(Clone, Debug, Default)]
pub struct Timings {
    entries: Vec<Timed>,
}

/// The estimate of a set of stale tasks.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Seconds per stale task, in the order given; `None` when unestimated.
    pub seconds: Vec<Option<f64>>,
    /// How many were estimated from older code versions only (rule 2).
    pub from_older: usize,
}

impl Estimate {
    /// CPU-hours of the estimated tasks.
    pub fn cpu_hours(&self) -> f64 {
        // + 0.0: an empty f64 sum is −0.0.
        self.seconds.iter().flatten().sum::<f64>() / 3600.0 + 0.0
    }

    /// Tasks without an estimate.
    pub fn unestimated(&self) -> usize {
        self.seconds.iter().filter(|s| s.is_none()).count()
    }
}

/// `sweep/tri_z32/r3/fixed/k0/+1` → `sweep/tri_z32/fixed/k0`: realization and direction dropped.
pub fn name_class(name: &str) -> String {
    let is_realization = |p: &str| {
        p.strip_prefix('r')
            .is_some_and(|d| d.parse::<u32>().is_ok())
    };
    name.split('/')
        .filter(|p| !is_realization(p) && *p != "+1" && *p != "-1")
        .collect::<Vec<_>>()
        .join("/")
}

/// The network a task runs on: its generate ancestor's parameters without seed and realization.
fn network_of(params: &str) -> String {
    params
        .lines()
        .filter(|l| !l.starts_with("seed") && !l.starts_with("realization"))
        .collect::<Vec<_>>()
        .join(";")
}

/// The class of a stored or planned task: stage, name class, network.
fn class_of(stage: &str, name: &str, network: &str) -> String {
    format!("{stage}|{}|{network}", name_class(name))
}

impl Timings {
    /// From explicit entries (tests, and `read`).
    pub fn new(entries: Vec<Timed>) -> Timings {
        Timings { entries }
    }

    /// Every timed entry below `store`: sidecars, generate parameters and sweep timing files.
    pub fn read(store: &Store) -> Timings {
        let sidecars = read_sidecars(store);
        let by_key: HashMap<&str, &Sidecar> =
            sidecars.iter().map(|s| (s.key.as_str(), s)).collect();
        let network = |s| stored_network(&by_key, s);
        let entries = sidecars
            .iter()
            .filter_map(|s| {
                let seconds = seconds_of(store, s)?;
                Some(Timed {
                    name: s.name.clone(),
                    class: class_of(&s.stage, &s.name, &network(s)?),
                    version: s.version,
                    seconds,
                })
            })
            .collect();
        Timings { entries }
    }

    /// The estimate of the stale tasks `todo` of `dag`.
    pub fn estimate(&self, dag: &Dag, todo: &[(usize, Reason)]) -> Estimate {
        let mut from_older = 0;
        let seconds = todo
            .iter()
            .map(|&(i, _)| {
                let node = &dag.nodes[i];
                let class = class_of(&node.task.stage, &node.task.name, &network_key(dag, node));
                self.current(&class, node.version).or_else(|| {
                    let s = self.older(&class, node.version)?;
                    from_older += 1;
                    Some(s)
                })
            })
            .collect();
        Estimate {
            seconds,
            from_older,
        }
    }

    /// Rule 1: the mean of the class's entries at `version`.
    fn current(&self, class: &str, version: u32) -> Option<f64> {
        mean(self.of(class, |v| v == version))
    }

    /// Rule 2: the mean of the class's older entries, scaled by its family's ratio.
    fn older(&self, class: &str, version: u32) -> Option<f64> {
        let newest = self
            .entries
            .iter()
            .filter(|e| e.class == class && e.version < version)
            .map(|e| e.version)
            .max()?;
        let base = mean(self.of(class, |v| v == newest))?;
        Some(base * self.ratio(class, version, newest))
    }

    fn of(&self, class: &str, keep: impl Fn(u32) -> bool) -> Vec<f64> {
        self.entries
            .iter()
            .filter(|e| e.class == class && keep(e.version))
            .map(|e| e.seconds)
            .collect()
    }

    /// Median over task names of the class's family (same stage, set, protocol, κ = 0 or not) stored
    /// at both `version` and `older` of time(version) / time(older); 1 when none is.
    fn ratio(&self, class: &str, version: u32, older: u32) -> f64 {
        let family = family_of(class);
        let mut by_name: BTreeMap<&str, [Option<f64>; 2]> = BTreeMap::new();
        for e in self
            .entries
            .iter()
            .filter(|e| family_of(&e.class) == family)
        {
            let slot = if e.version == version {
                0
            } else if e.version == older {
                1
            } else {
                continue;
            };
            by_name.entry(e.name.as_str()).or_default()[slot] = Some(e.seconds);
        }
        let mut ratios: Vec<f64> = by_name
            .values()
            .filter_map(|[now, then]| Some(now.as_ref()? / then.filter(|t| *t > 0.0)?))
            .collect();
        ratios.sort_by(f64::total_cmp);
        ratios.get(ratios.len() / 2).copied().unwrap_or(1.0)
    }
}

/// A class's family: its name class without the κ̃ part (stage, set, protocol), κ = 0 or not,
/// and its network.
fn family_of(class: &str) -> String {
    let parts: Vec<&str> = class.split('|').collect();
    let name = parts.get(1).copied().unwrap_or("");
    let kappa = |p: &&str| p.starts_with('k') && p[1..].parse::<f64>().is_ok();
    let kappa_zero = name.split('/').any(|p| p == "k0");
    let rest: Vec<&str> = name.split('/').filter(|p| !kappa(p)).collect();
    format!(
        "{}|{kappa_zero}|{}",
        rest.join("/"),
        parts.get(2).unwrap_or(&"")
    )
}

/// The generate ancestor's parameters of a stored entry (through first inputs), as
/// `network_key` finds them for a planned task.
fn stored_network<'a>(by_key: &HashMap<&str, &'a Sidecar>, mut s: &'a Sidecar) -> Option<String> {
    while s.stage != "generate" {
        s = by_key.get(s.inputs.first()?.as_str())?;
    }
    Some(network_of(&s.params))
}

/// The generate ancestor's parameters of a planned task (following first inputs).
fn network_key(dag: &Dag, node: &Node) -> String {
    let mut n = node;
    while n.task.stage != "generate" {
        match n.inputs.first() {
            Some(&j) => n = &dag.nodes[j],
            None => return String::new(),
        }
    }
    network_of(&n.params_text())
}

fn mean(xs: Vec<f64>) -> Option<f64> {
    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
}

fn read_sidecars(store: &Store) -> Vec<Sidecar> {
    let Ok(stages) = fs::read_dir(store.root()) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for dir in stages.flatten().map(|d| d.path()) {
        let Ok(files) = fs::read_dir(&dir) else {
            continue;
        };
        for p in files.flatten().map(|f| f.path()) {
            if p.extension().is_some_and(|e| e == "toml") {
                if let Some(s) = fs::read_to_string(&p)
                    .ok()
                    .and_then(|t| toml::from_str::<Sidecar>(&t).ok())
                {
                    out.push(s);
                }
            }
        }
    }
    out
}

/// Recorded seconds of every stored entry, by key.
pub fn seconds_by_key(store: &Store) -> HashMap<String, f64> {
    read_sidecars(store)
        .iter()
        .filter_map(|s| Some((s.key.clone(), seconds_of(store, s)?)))
        .collect()
}

/// An entry's recorded seconds: its sidecar's, else (sweeps) the sum of its steps' wall times.
fn seconds_of(store: &Store, s: &Sidecar) -> Option<f64> {
    s.seconds.or_else(|| sweep_seconds(store, s))
}

/// The sum of a sweep entry's per-step wall times (its `timing.parquet`), if it has one.
fn sweep_seconds(store: &Store, s: &Sidecar) -> Option<f64> {
    let path = store.files_dir(&s.stage, &s.key).join("timing.parquet");
    let (df, _) = crate::io::parquet::read(&path).ok()?;
    Some(
        df.column("wall_time_s")
            .ok()?
            .f64()
            .ok()?
            .iter()
            .flatten()
            .sum(),
    )
}

/// Wall seconds of the stale tasks on `jobs` workers: wave by wave (as both executors run them),
/// each wave's tasks pulled in plan order by the next free worker. Unestimated tasks count 0.
pub fn wall_seconds(dag: &Dag, todo: &[(usize, Reason)], est: &Estimate, jobs: usize) -> f64 {
    let secs: HashMap<usize, f64> = todo
        .iter()
        .zip(&est.seconds)
        .map(|(&(i, _), s)| (i, s.unwrap_or(0.0)))
        .collect();
    waves(dag, todo)
        .iter()
        .map(|wave| {
            let mut free = vec![0.0f64; jobs.max(1)];
            for i in wave {
                let w = free
                    .iter_mut()
                    .min_by(|a, b| a.total_cmp(b))
                    .expect("at least one worker");
                *w += secs[i];
            }
            free.into_iter().fold(0.0, f64::max)
        })
        .sum::<f64>()
        + 0.0 // an empty f64 sum is −0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn timed(name: &str, version: u32, seconds: f64) -> Timed {
        Timed {
            name: name.into(),
            class: class_of("sweep", name, "size = 32.0"),
            version,
            seconds,
        }
    }

    #[test]
    fn name_class_drops_realization_and_direction_only() {
        assert_eq!(
            name_class("sweep/tri_z32/r3/fixed/k0/+1"),
            "sweep/tri_z32/fixed/k0"
        );
        assert_eq!(name_class("generate/rods/r12"), "generate/rods");
        assert_eq!(name_class("plot/fig1a"), "plot/fig1a");
    }

    #[test]
    fn current_entries_of_the_class_give_their_mean() {
        let t = Timings::new(vec![
            timed("sweep/a/r0/fixed/k0/+1", 7, 10.0),
            timed("sweep/a/r1/fixed/k0/-1", 7, 30.0),
            timed("sweep/a/r1/fixed/k0.1/-1", 7, 1000.0),
        ]);
        let class = class_of("sweep", "sweep/a/r4/fixed/k0/+1", "size = 32.0");
        assert_eq!(t.current(&class, 7), Some(20.0));
        let other_size = class_of("sweep", "sweep/a/r4/fixed/k0/+1", "size = 64.0");
        assert_eq!(
            t.current(&other_size, 7),
            None,
            "another size never stands in"
        );
    }

    #[test]
    fn older_entries_scale_by_the_family_ratio() {
        // Names stored under both versions: today's take 3× (median of 2×, 3×, 4×).
        let mut e = vec![];
        for (r, k) in [(0, 2.0), (1, 3.0), (2, 4.0)] {
            e.push(timed(&format!("sweep/a/r{r}/fixed/k0.1/+1"), 3, 10.0));
            e.push(timed(&format!("sweep/a/r{r}/fixed/k0.1/+1"), 7, 10.0 * k));
        }
        e.push(timed("sweep/a/r0/fixed/k0.01/+1", 3, 50.0));
        let t = Timings::new(e);
        let class = class_of("sweep", "sweep/a/r3/fixed/k0.01/-1", "size = 32.0");
        assert_eq!(t.older(&class, 7), Some(150.0));
        assert_eq!(t.current(&class, 7), None);
    }

    /// The estimate against stored timings it was not built from (issue 28): the committed
    /// store's sweeps of realizations 3 and 4 under today's version, estimated from those of
    /// realizations 0–2 alone, summed per family (κ = 0 and κ̃ > 0 apart): within a factor 2.
    #[test]
    fn held_out_realizations_of_the_committed_store_are_estimated_within_a_factor_2() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("results");
        let all = Timings::read(&Store::new(&root));
        let sweeps = || all.entries.iter().filter(|e| e.class.starts_with("sweep|"));
        let v = sweeps()
            .map(|e| e.version)
            .max()
            .expect("timed sweeps are committed");
        let held_out = |e: &Timed| e.name.contains("/r3/") || e.name.contains("/r4/");
        let train = Timings::new(sweeps().filter(|e| !held_out(e)).cloned().collect());
        let mut per_family: BTreeMap<String, (f64, f64)> = BTreeMap::new();
        for e in sweeps().filter(|e| e.version == v && held_out(e)) {
            if let Some(est) = train.current(&e.class, v) {
                let f = per_family.entry(family_of(&e.class)).or_default();
                f.0 += est;
                f.1 += e.seconds;
            }
        }
        assert!(!per_family.is_empty(), "no held-out family");
        for (family, (est, stored)) in &per_family {
            let r = est / stored;
            assert!(
                (0.5..=2.0).contains(&r),
                "{family}: estimate {est:.0} s, stored {stored:.0} s"
            );
        }
    }

    #[test]
    fn kappa_zero_tasks_keep_their_own_ratio() {
        let t = Timings::new(vec![
            timed("sweep/a/r0/fixed/k0/+1", 3, 10.0),
            timed("sweep/a/r0/fixed/k0/+1", 7, 100.0),
            timed("sweep/a/r0/fixed/k0.1/+1", 3, 10.0),
        ]);
        let class = class_of("sweep", "sweep/a/r1/fixed/k0.1/+1", "size = 32.0");
        assert_eq!(t.older(&class, 7), Some(10.0), "no κ̃ > 0 ratio: 1");
    }
}
