//! Published files (issue 28): the tidy tables, the files stages publish (figures, CLAIMS.md)
//! and the documents made from them are a function of the store and the code, never edited by
//! hand. `publish` writes them beside the results directory; `verify` lists every committed
//! file that differs from what the store implies.
//!
//! Both first *render* the whole publication into a scratch tree shaped like the real one
//! (`<root>/<results>/…`, `<root>/figures/…`, `<root>/README.md`, with `<root>` the results
//! directory's parent), so that what is compared is exactly what would be written.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use super::dag::Dag;
use super::plan_progress::{ProgressPlan, progress_of};
use super::stage::Registry;
use super::store::{Entry, Store};
use super::tidy;
use super::tree::Tree;

/// Write the publication into `out`: tidy tables of complete stages, the published files of
/// every stored task, then the documents the registry makes from them (reading templates from
/// `real`) and `progress`.
fn render(pb: &Publication, out: &Tree, real: &Tree) -> Result<()> {
    let Publication {
        dag,
        registry,
        store,
        progress,
    } = *pb;
    let progress = progress_of(progress, store);
    fs::create_dir_all(out.results())?;
    tidy::write_tables(dag, registry, store, &out.results())?;
    for n in &dag.nodes {
        let Some(dir) = registry.get(&n.task.stage)?.publishes() else {
            continue;
        };
        if store.check(&n.task.stage, &n.key) == Entry::Valid {
            copy_tree(&store.files_dir(&n.task.stage, &n.key), &out.dir(dir))?;
        }
    }
    registry.write_documents(out, real, &progress)
}

/// What a publication is made of: the plan, the stages, the store, and the plans of the
/// `[progress]` profiles whose progress (read at publication) the documents report.
#[derive(Clone, Copy)]
pub struct Publication<'a> {
    pub dag: &'a Dag,
    pub registry: &'a Registry,
    pub store: &'a Store,
    pub progress: &'a [ProgressPlan],
}

/// A scratch tree beside the real one, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(real: &Tree) -> Result<Scratch> {
        let p = real
            .root
            .join(format!(".publish.{}.tmp", std::process::id()));
        if p.exists() {
            fs::remove_dir_all(&p)?;
        }
        fs::create_dir_all(&p).with_context(|| format!("creating {}", p.display()))?;
        Ok(Scratch(p))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Render the publication and write every file that differs into the real tree (temp file +
/// rename); remove the published files (figures, tidy tables) that the store no longer implies.
/// Returns the paths written or removed.
pub fn publish(pb: &Publication) -> Result<Vec<PathBuf>> {
    let (scratch, drift) = drift(pb)?;
    let root = &Tree::of(pb.store.results()).root;
    let mut changed = Vec::new();
    for rel in &drift.differ {
        copy_atomic(&scratch.0.join(rel), &root.join(rel))?;
        changed.push(root.join(rel));
    }
    for rel in &drift.extra {
        let p = root.join(rel);
        fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
        changed.push(p);
    }
    Ok(changed)
}

/// What differs between the committed tree and what the store implies.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drift {
    /// Files the store implies that differ from the committed ones, or are missing.
    pub differ: Vec<PathBuf>,
    /// Published files (figures, tidy tables) that the store does not imply.
    pub extra: Vec<PathBuf>,
}

/// Compare the committed publication with the one the store implies; writes nothing real.
pub fn verify(pb: &Publication) -> Result<Drift> {
    Ok(drift(pb)?.1)
}

/// Render the publication into a scratch tree and compare it with the real one; the scratch
/// tree lives as long as the returned guard.
fn drift(pb: &Publication) -> Result<(Scratch, Drift)> {
    let real = Tree::of(pb.store.results());
    let scratch = Scratch::new(&real)?;
    let out = real.at(&scratch.0);
    render(pb, &out, &real)?;
    let mut differ = Vec::new();
    for rel in files_below(&scratch.0)? {
        if fs::read(real.root.join(&rel)).ok() != Some(fs::read(scratch.0.join(&rel))?) {
            differ.push(rel);
        }
    }
    let extra = extra(pb.registry, &real, &out)?;
    Ok((scratch, Drift { differ, extra }))
}

/// Published files (relative to the root) that the store no longer implies: files of the real
/// `figures/` the rendered one lacks, and tidy tables of stages that are not complete.
fn extra(registry: &Registry, real: &Tree, out: &Tree) -> Result<Vec<PathBuf>> {
    let rendered: BTreeSet<PathBuf> = files_below(&out.figures())?.into_iter().collect();
    let mut found: Vec<PathBuf> = files_below(&real.figures())?
        .into_iter()
        .filter(|rel| !rendered.contains(rel))
        .map(|rel| PathBuf::from("figures").join(rel))
        .collect();
    for stage in registry.names() {
        if let Some(table) = registry.get(stage)?.tidy_table() {
            let rel = real.results_dir.join(format!("{table}.parquet"));
            if real.root.join(&rel).exists() && !out.root.join(&rel).exists() {
                found.push(rel);
            }
        }
    }
    Ok(found)
}

/// Every file below `dir`, relative to it, sorted; none if `dir` does not exist.
fn files_below(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    if dir.is_dir() {
        walk(dir, dir, &mut out)?;
    }
    out.sort();
    Ok(out)
}

fn walk(base: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for e in fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let p = e?.path();
        if p.is_dir() {
            walk(base, &p, out)?;
        } else {
            out.push(p.strip_prefix(base).expect("below base").to_path_buf());
        }
    }
    Ok(())
}

/// Copy every file below `src` to the same place below `dst`.
fn copy_tree(src: &Path, dst: &Path) -> Result<()> {
    for rel in files_below(src)? {
        let to = dst.join(&rel);
        if let Some(parent) = to.parent() {
            fs::create_dir_all(parent)?;
        }
        fs::copy(src.join(&rel), &to)
            .with_context(|| format!("copying {} to {}", src.join(&rel).display(), to.display()))?;
    }
    Ok(())
}

/// Copy `src` to `dst` through a temp file and a rename, so a reader never sees half a file.
fn copy_atomic(src: &Path, dst: &Path) -> Result<()> {
    if let Some(parent) = dst.parent() {
        fs::create_dir_all(parent).with_context(|| format!("creating {}", parent.display()))?;
    }
    let name = dst
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = dst.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    fs::copy(src, &tmp)
        .with_context(|| format!("copying {} to {}", src.display(), tmp.display()))?;
    fs::rename(&tmp, dst).with_context(|| format!("renaming into {}", dst.display()))
}
