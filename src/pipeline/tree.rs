//! The layout of what a run publishes: the results directory and `figures/` beside it, below
//! one root (the repository for `results`, `ci` for `ci/results`), and where a stage's task
//! files go in it.

use std::path::{Path, PathBuf};

/// Where a stage's task files are published.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PublishDir {
    /// The results directory (e.g. `results/CLAIMS.md`).
    Results,
    /// `figures/` beside it.
    Figures,
}

/// Where the published tree lives: `root` holds the results directory (`results_dir`, usually
/// `results`) and `figures/`.
#[derive(Clone, Debug)]
pub struct Tree {
    pub root: PathBuf,
    pub results_dir: PathBuf,
}

impl Tree {
    /// The tree of a results directory (`results` → root `.`, `ci/results` → root `ci`).
    pub fn of(results: &Path) -> Tree {
        let root = match results.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let results_dir = results.file_name().map_or("results".into(), PathBuf::from);
        Tree { root, results_dir }
    }

    /// The same shape below another root (the scratch tree).
    pub fn at(&self, root: &Path) -> Tree {
        Tree {
            root: root.to_path_buf(),
            results_dir: self.results_dir.clone(),
        }
    }

    pub fn results(&self) -> PathBuf {
        self.root.join(&self.results_dir)
    }

    pub fn figures(&self) -> PathBuf {
        self.root.join("figures")
    }

    pub fn dir(&self, d: PublishDir) -> PathBuf {
        match d {
            PublishDir::Results => self.results(),
            PublishDir::Figures => self.figures(),
        }
    }
}
