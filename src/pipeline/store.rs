//! The content-addressed store: `results/store/<stage>/<key>.parquet`, a sidecar
//! `<key>.toml` with the file's sha256, parameters and provenance, and a `names` index that
//! remembers what each task name last ran with (so `status` can say why a task is stale).
//!
//! Every write is a temp file + rename, and a sidecar is written only after its table, so a
//! killed writer leaves either nothing the store trusts or a complete entry. Writes of one
//! task touch only that task's files: many processes may write at once without a lock.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use polars::prelude::DataFrame;
use serde::{Deserialize, Serialize};

use super::dag::Node;
use super::key::sha256_hex;
use crate::io::parquet::{self, Metadata};

/// What the store holds for a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entry {
    /// Table and sidecar present, content hash matches.
    Valid,
    /// No table or no sidecar.
    Missing,
    /// Table present but its sha256 differs from the sidecar's (truncated, bit-flipped, …).
    Corrupt,
}

/// The sidecar of one stored table.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Sidecar {
    pub key: String,
    pub stage: String,
    pub name: String,
    pub sha256: String,
    pub version: u32,
    pub params: String,
    pub inputs: Vec<String>,
    pub crate_version: String,
    /// The source revision of the binary that computed the entry (`-dirty`: with uncommitted
    /// changes); entries before session 12 hold the HEAD of the directory they ran in.
    pub git: Option<String>,
    /// The CPU features that pick faer's dense kernels (`cpu_features`); absent before
    /// session 14. Entries from machines that differ here may differ in their last bits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu: Option<String>,
    /// sha256 of every file in the task's file directory, by relative path.
    #[serde(default)]
    pub files: BTreeMap<String, String>,
    /// Wall seconds the task took (recorded since issue 28; `fibernet run --dry-run`
    /// estimates from them). Not part of the entry's content.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
}

/// What a task name last ran with.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct NameRecord {
    pub name: String,
    pub key: String,
    pub version: u32,
    pub params: String,
    pub inputs: Vec<String>,
}

/// A store rooted at a results directory.
#[derive(Clone, Debug)]
pub struct Store {
    results: PathBuf,
    git: Option<String>,
    cpu: Option<String>,
}

impl Store {
    /// The store below `results` (usually `results/`); nothing is created until a write.
    pub fn new(results: &Path) -> Store {
        Store {
            results: results.to_path_buf(),
            git: git_revision(),
            cpu: cpu_features(),
        }
    }

    /// The results directory.
    pub fn results(&self) -> &Path {
        &self.results
    }

    /// `results/store`.
    pub fn root(&self) -> PathBuf {
        self.results.join("store")
    }

    /// Path of a task's table.
    pub fn table_path(&self, stage: &str, key: &str) -> PathBuf {
        self.root().join(stage).join(format!("{key}.parquet"))
    }

    fn sidecar_path(&self, stage: &str, key: &str) -> PathBuf {
        self.root().join(stage).join(format!("{key}.toml"))
    }

    /// The stored directory of a task's extra files (`<key>.files`).
    pub fn files_dir(&self, stage: &str, key: &str) -> PathBuf {
        self.root().join(stage).join(format!("{key}.files"))
    }

    /// A fresh, empty directory where a running task puts its extra files; private to this
    /// process and thread.
    pub fn staging_dir(&self, node: &Node) -> Result<PathBuf> {
        let dir = self.root().join(&node.task.stage).join(format!(
            ".{}.files.{}.{:?}.tmp",
            node.key,
            std::process::id(),
            std::thread::current().id()
        ));
        if dir.exists() {
            fs::remove_dir_all(&dir).with_context(|| format!("removing {}", dir.display()))?;
        }
        fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        Ok(dir)
    }

    fn name_path(&self, name: &str) -> PathBuf {
        self.root()
            .join("names")
            .join(format!("{}.toml", &sha256_hex(name.as_bytes())[..24]))
    }

    /// Check a stored entry by hashing the table's bytes.
    pub fn check(&self, stage: &str, key: &str) -> Entry {
        let (Ok(bytes), Ok(side)) = (
            fs::read(self.table_path(stage, key)),
            self.sidecar(stage, key),
        ) else {
            return Entry::Missing;
        };
        let files = self.files_dir(stage, key);
        let files_ok = side
            .files
            .iter()
            .all(|(rel, h)| fs::read(files.join(rel)).is_ok_and(|b| &sha256_hex(&b) == h));
        if sha256_hex(&bytes) == side.sha256 && side.key == key && files_ok {
            Entry::Valid
        } else {
            Entry::Corrupt
        }
    }

    fn sidecar(&self, stage: &str, key: &str) -> Result<Sidecar> {
        read_toml(&self.sidecar_path(stage, key))
    }

    /// The source revision that computed a stored entry, if recorded.
    pub fn revision(&self, stage: &str, key: &str) -> Option<String> {
        self.sidecar(stage, key).ok()?.git
    }

    /// Load a task's table, refusing one whose content does not match its recorded hash.
    pub fn load(&self, stage: &str, key: &str) -> Result<DataFrame> {
        let path = self.table_path(stage, key);
        match self.check(stage, key) {
            Entry::Valid => Ok(parquet::read(&path)?.0),
            Entry::Missing => bail!("{} is not in the store", path.display()),
            Entry::Corrupt => bail!(
                "{} does not match its recorded sha256 (corrupt)",
                path.display()
            ),
        }
    }

    /// Store a task's output: its extra files (moved from `staging`, removed if empty), the
    /// table (key, params and provenance as Parquet metadata), then the sidecar that makes the
    /// entry valid (with the task's wall `seconds`), then the `names` record.
    pub fn save(
        &self,
        node: &Node,
        df: &mut DataFrame,
        staging: &Path,
        seconds: Option<f64>,
    ) -> Result<()> {
        let (stage, key) = (node.task.stage.as_str(), node.key.as_str());
        let path = self.table_path(stage, key);
        let files = self.files_dir(stage, key);
        if files.exists() {
            fs::remove_dir_all(&files).with_context(|| format!("removing {}", files.display()))?;
        }
        let mut hashes = BTreeMap::new();
        hash_tree(staging, staging, &mut hashes)?;
        if hashes.is_empty() {
            fs::remove_dir_all(staging)
                .with_context(|| format!("removing {}", staging.display()))?;
        } else {
            fs::rename(staging, &files)
                .with_context(|| format!("moving files into {}", files.display()))?;
        }
        parquet::write_atomic(&path, df, &self.metadata(&node.key, &node.params_text()))?;
        let bytes = fs::read(&path).with_context(|| format!("reading back {}", path.display()))?;
        let side = Sidecar {
            key: key.into(),
            stage: stage.into(),
            name: node.task.name.clone(),
            sha256: sha256_hex(&bytes),
            version: node.version,
            params: node.params_text(),
            inputs: node.input_keys.clone(),
            crate_version: env!("CARGO_PKG_VERSION").into(),
            git: self.git.clone(),
            cpu: self.cpu.clone(),
            files: hashes,
            seconds,
        };
        write_toml(&self.sidecar_path(stage, key), &side)?;
        self.remember(node)
    }

    /// Record that `node`'s name now stands for its key.
    pub fn remember(&self, node: &Node) -> Result<()> {
        let rec = NameRecord {
            name: node.task.name.clone(),
            key: node.key.clone(),
            version: node.version,
            params: node.params_text(),
            inputs: node.input_keys.clone(),
        };
        write_toml(&self.name_path(&node.task.name), &rec)
    }

    /// What this task name last ran with, if anything.
    pub fn last_run(&self, name: &str) -> Option<NameRecord> {
        read_toml(&self.name_path(name))
            .ok()
            .filter(|r: &NameRecord| r.name == name)
    }

    /// Parquet metadata for a file the pipeline writes (see docs/tables.md).
    pub fn metadata(&self, key: &str, params: &str) -> Metadata {
        let mut m = Metadata::new();
        m.insert("fibernet.key".into(), key.into());
        m.insert("fibernet.params".into(), params.into());
        m.insert("fibernet.version".into(), env!("CARGO_PKG_VERSION").into());
        if let Some(g) = &self.git {
            m.insert("fibernet.git".into(), g.clone());
        }
        m
    }

    /// Remove the whole store (tidy tables and figures beside it are kept).
    pub fn clean(&self) -> Result<()> {
        match fs::remove_dir_all(self.root()) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(e).context("removing the store")
            }
            _ => Ok(()),
        }
    }
}

/// sha256 of every file below `dir`, keyed by its path relative to `base` ('/'-separated).
fn hash_tree(base: &Path, dir: &Path, out: &mut BTreeMap<String, String>) -> Result<()> {
    for entry in fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            hash_tree(base, &path, out)?;
        } else {
            let rel = path
                .strip_prefix(base)
                .expect("below base")
                .to_string_lossy()
                .replace('\\', "/");
            out.insert(
                rel,
                sha256_hex(
                    &fs::read(&path).with_context(|| format!("reading {}", path.display()))?,
                ),
            );
        }
    }
    Ok(())
}

/// The source revision of this binary (`build.rs`: `git describe --dirty`), if it was built
/// from a git checkout.
fn git_revision() -> Option<String> {
    Some(env!("FIBERNET_SOURCE_REVISION"))
        .filter(|r| !r.is_empty())
        .map(String::from)
}

/// The x86-64 features by which faer chooses its matrix-multiply micro-kernels (AVX-512, or
/// AVX2 with FMA, else generic; `faer::linalg::matmul`): the supernodal Cholesky's sums, and so a
/// sweep's last bits, may follow them (README, "A reproducibility defect found and fixed").
fn cpu_features() -> Option<String> {
    #[cfg(target_arch = "x86_64")]
    {
        let on = |b: bool| u8::from(b);
        Some(format!(
            "x86_64 avx512f={} avx2={} fma={}",
            on(std::arch::is_x86_feature_detected!("avx512f")),
            on(std::arch::is_x86_feature_detected!("avx2")),
            on(std::arch::is_x86_feature_detected!("fma")),
        ))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        Some(std::env::consts::ARCH.to_string())
    }
}

fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

/// Write a small TOML file atomically (temp file in the same directory + rename).
pub fn write_toml<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let dir = path.parent().expect("store paths have a parent");
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let tmp = dir.join(format!(
        ".{}.{}.{:?}.tmp",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("file"),
        std::process::id(),
        std::thread::current().id()
    ));
    fs::write(&tmp, toml::to_string(value)?)
        .with_context(|| format!("writing {}", tmp.display()))?;
    fs::File::open(&tmp)?.sync_all()?;
    fs::rename(&tmp, path).with_context(|| format!("renaming into {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::dag::Task;
    use crate::pipeline::key::Params;
    use polars::df;

    fn node() -> Node {
        let task = Task {
            name: "make/a".into(),
            stage: "make".into(),
            params: Params::new(),
            inputs: vec![],
        };
        Node {
            task,
            version: 1,
            key: "k".repeat(64),
            inputs: vec![],
            input_keys: vec![],
        }
    }

    #[test]
    fn saved_entry_is_valid_and_flipped_byte_is_corrupt() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::new(dir.path());
        let n = node();
        assert_eq!(store.check("make", &n.key), Entry::Missing);
        let staging = store.staging_dir(&n).unwrap();
        fs::write(staging.join("extra.txt"), "network").unwrap();
        store
            .save(&n, &mut df!("x" => [1.0f64, 2.0]).unwrap(), &staging, None)
            .unwrap();
        assert_eq!(store.check("make", &n.key), Entry::Valid);
        assert_eq!(store.last_run("make/a").unwrap().key, n.key);
        let side: Sidecar = read_toml(&store.sidecar_path("make", &n.key)).unwrap();
        assert_eq!(
            side.cpu,
            cpu_features(),
            "the sidecar records the CPU features"
        );
        let extra = store.files_dir("make", &n.key).join("extra.txt");
        fs::write(&extra, "netwark").unwrap();
        assert_eq!(
            store.check("make", &n.key),
            Entry::Corrupt,
            "extra files are verified too"
        );
        fs::write(&extra, "network").unwrap();
        assert_eq!(store.check("make", &n.key), Entry::Valid);
        let path = store.table_path("make", &n.key);
        let mut bytes = fs::read(&path).unwrap();
        let mid = bytes.len() / 2;
        bytes[mid] ^= 1;
        fs::write(&path, &bytes).unwrap();
        assert_eq!(store.check("make", &n.key), Entry::Corrupt);
        assert!(
            store
                .load("make", &n.key)
                .unwrap_err()
                .to_string()
                .contains("corrupt")
        );
    }
}
