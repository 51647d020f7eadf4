//! `fibernet gc`: remove the store entries the current plan does not use (like `dvc gc`).
//! An entry (`<stage>/<key>.parquet`, `.toml`, `.files/`) is kept when its key is a task key of
//! the plan; a name record (`names/*.toml`) when its task name is in the plan, so that `status`
//! can still say why a stale task would rerun. Leftover staging directories of interrupted
//! runs (`.<key>.files.<pid>.<thread>.tmp`) are removed too. Tidy tables and figures are kept.
//! The CLI takes the results lock first, so a `run` is never collected under; `run-task` takes
//! no lock (Slurm elements), so a staging directory whose process is alive on this machine
//! (`/proc/<pid>`) is kept.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use super::store::{NameRecord, Store};

/// What `gc` removed (or, with `dry_run`, would remove).
#[derive(Debug, Default, PartialEq)]
pub struct Collected {
    /// Paths removed, sorted.
    pub removed: Vec<PathBuf>,
    /// Their size in bytes.
    pub bytes: u64,
    /// Entries kept.
    pub kept: usize,
}

fn size_of(path: &Path) -> u64 {
    if path.is_dir() {
        fs::read_dir(path)
            .map(|d| d.flatten().map(|e| size_of(&e.path())).sum())
            .unwrap_or(0)
    } else {
        fs::metadata(path).map(|m| m.len()).unwrap_or(0)
    }
}

/// The key of a store file name: `<key>.parquet`, `<key>.toml`, `<key>.files`; `None` for a
/// staging directory (which starts with a dot).
fn key_of(file_name: &str) -> Option<&str> {
    if file_name.starts_with('.') {
        return None;
    }
    file_name.split('.').next()
}

/// Whether a staging directory `.<key>.files.<pid>.<thread>.tmp` belongs to a live process.
fn staging_is_live(file_name: &str) -> bool {
    let pid = file_name
        .split('.')
        .nth(3)
        .and_then(|p| p.parse::<u32>().ok());
    pid.is_some_and(|p| Path::new("/proc").join(p.to_string()).exists())
}

/// Remove what the plan (its task `keys` and `names`) does not use from `store`.
pub fn collect(
    store: &Store,
    keys: &BTreeSet<String>,
    names: &BTreeSet<String>,
    dry_run: bool,
) -> Result<Collected> {
    let root = store.root();
    let mut out = Collected::default();
    let Ok(stages) = fs::read_dir(&root) else {
        return Ok(out);
    };
    let mut doomed = Vec::new();
    for stage in stages.flatten().filter(|e| e.path().is_dir()) {
        let is_names = stage.file_name() == "names";
        for entry in fs::read_dir(stage.path())?.flatten() {
            let path = entry.path();
            let keep = if is_names {
                fs::read_to_string(&path)
                    .ok()
                    .and_then(|t| toml::from_str::<NameRecord>(&t).ok())
                    .is_some_and(|r| names.contains(&r.name))
            } else {
                let file = entry.file_name().to_string_lossy().into_owned();
                key_of(&file).is_some_and(|k| keys.contains(k)) || staging_is_live(&file)
            };
            if keep {
                out.kept += 1;
            } else {
                doomed.push(path);
            }
        }
    }
    doomed.sort();
    for path in &doomed {
        out.bytes += size_of(path);
        if !dry_run {
            let removed = if path.is_dir() {
                fs::remove_dir_all(path)
            } else {
                fs::remove_file(path)
            };
            removed.with_context(|| format!("removing {}", path.display()))?;
        }
    }
    out.removed = doomed;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn touch(path: &Path, text: &str) {
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    }

    #[test]
    fn removes_exactly_what_the_plan_does_not_use() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::new(dir.path());
        let root = store.root();
        for key in ["aaa", "bbb"] {
            touch(&root.join(format!("sweep/{key}.parquet")), "t");
            touch(&root.join(format!("sweep/{key}.toml")), "s");
            touch(&root.join(format!("sweep/{key}.files/timing.parquet")), "f");
        }
        // pid 4294967295 is never alive (above pid_max)
        touch(
            &root.join("sweep/.aaa.files.4294967295.ThreadId(1).tmp/x"),
            "partial",
        );
        let live = format!("sweep/.bbb.files.{}.ThreadId(2).tmp", std::process::id());
        touch(&root.join(&live).join("x"), "running");
        let record = |name: &str, key: &str| {
            toml::to_string(&NameRecord {
                name: name.into(),
                key: key.into(),
                version: 1,
                params: String::new(),
                inputs: vec![],
            })
            .unwrap()
        };
        touch(&root.join("names/1.toml"), &record("sweep/a", "aaa"));
        touch(&root.join("names/2.toml"), &record("sweep/gone", "bbb"));
        let keys = BTreeSet::from(["aaa".to_string()]);
        let names = BTreeSet::from(["sweep/a".to_string()]);

        let dry = collect(&store, &keys, &names, true).unwrap();
        assert_eq!(dry.removed.len(), 5, "{:?}", dry.removed);
        assert!(
            root.join("sweep/bbb.parquet").exists(),
            "a dry run removes nothing"
        );

        let done = collect(&store, &keys, &names, false).unwrap();
        assert_eq!(done, dry);
        assert_eq!(done.kept, 5);
        for kept in [
            "sweep/aaa.parquet",
            "sweep/aaa.toml",
            "sweep/aaa.files",
            "names/1.toml",
        ] {
            assert!(root.join(kept).exists(), "{kept}");
        }
        assert!(
            root.join(&live).exists(),
            "a live process's staging is kept"
        );
        for gone in ["sweep/bbb.parquet", "sweep/bbb.files", "names/2.toml"] {
            assert!(!root.join(gone).exists(), "{gone}");
        }
        assert!(
            !root
                .join("sweep/.aaa.files.4294967295.ThreadId(1).tmp")
                .exists()
        );
    }

    #[test]
    fn a_missing_store_is_nothing_to_collect() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::new(&dir.path().join("none"));
        let c = collect(&store, &BTreeSet::new(), &BTreeSet::new(), false).unwrap();
        assert_eq!(c, Collected::default());
    }
}
