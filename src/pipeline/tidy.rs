//! Human-facing tidy tables: `<dir>/<table>.parquet`, the concatenation of the outputs of every
//! task of one stage, in plan order (so identical for any `-j`). A table is a function of the
//! store alone: its metadata names its members' keys and the code revisions that computed them,
//! never the binary that concatenated them (`publish` renders and compares these bytes).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use polars::prelude::{Column, DataFrame, DataType, PlSmallStr};

use super::dag::Dag;
use super::key::sha256_hex;
use super::stage::Registry;
use super::store::{Entry, Store};
use crate::io::parquet;

/// Write `dir/<table>.parquet` for every stage that declares a tidy table and whose tasks are
/// all stored. Returns the paths written.
pub fn write_tables(
    dag: &Dag,
    registry: &Registry,
    store: &Store,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for stage_name in registry.names() {
        let Some(table) = registry.get(stage_name)?.tidy_table() else {
            continue;
        };
        let members: Vec<_> = dag
            .nodes
            .iter()
            .filter(|n| n.task.stage == stage_name)
            .collect();
        if members.is_empty()
            || members
                .iter()
                .any(|n| store.check(stage_name, &n.key) != Entry::Valid)
        {
            continue;
        }
        let keys: Vec<&str> = members.iter().map(|n| n.key.as_str()).collect();
        let parts = members
            .iter()
            .map(|n| store.load(stage_name, &n.key))
            .collect::<Result<Vec<_>>>()?;
        let mut df = concat_diagonal(parts).with_context(|| format!("concatenating {table}"))?;
        let revisions: BTreeSet<String> = members
            .iter()
            .filter_map(|n| store.revision(stage_name, &n.key))
            .collect();
        let mut meta = parquet::Metadata::new();
        meta.insert(
            "fibernet.key".into(),
            sha256_hex(keys.join("\n").as_bytes()),
        );
        meta.insert(
            "fibernet.params".into(),
            format!("stage = \"{stage_name}\"\ntasks = {}\n", members.len()),
        );
        meta.insert("fibernet.version".into(), env!("CARGO_PKG_VERSION").into());
        meta.insert(
            "fibernet.git".into(),
            revisions.into_iter().collect::<Vec<_>>().join(","),
        );
        let path = dir.join(format!("{table}.parquet"));
        parquet::write_atomic(&path, &mut df, &meta)?;
        written.push(path);
    }
    Ok(written)
}

/// The rows of every part under the union of their columns (in order of first appearance);
/// a part without a column gets nulls there (e.g. `inserted` of sweeps without recorded
/// refinement beside sweeps with it).
fn concat_diagonal(parts: Vec<DataFrame>) -> Result<DataFrame> {
    let mut names: Vec<(PlSmallStr, DataType)> = Vec::new();
    for p in &parts {
        for c in p.columns() {
            if !names.iter().any(|(n, _)| n == c.name()) {
                names.push((c.name().clone(), c.dtype().clone()));
            }
        }
    }
    let mut out: Option<DataFrame> = None;
    for p in parts {
        let cols = names
            .iter()
            .map(|(n, t)| match p.column(n) {
                Ok(c) => c.clone(),
                Err(_) => Column::full_null(n.clone(), p.height(), t),
            })
            .collect();
        let part = DataFrame::new(p.height(), cols)?;
        match out.as_mut() {
            None => out = Some(part),
            Some(d) => {
                d.vstack_mut(&part)?;
            }
        }
    }
    out.context("no parts to concatenate")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_with_different_columns_concatenate_with_nulls() {
        let a = DataFrame::new(2, vec![Column::new("x".into(), [1.0, 2.0])]).unwrap();
        let b = DataFrame::new(
            1,
            vec![
                Column::new("x".into(), [3.0]),
                Column::new("inserted".into(), [true]),
            ],
        )
        .unwrap();
        let df = concat_diagonal(vec![a, b]).unwrap();
        assert_eq!(df.height(), 3);
        let ins: Vec<Option<bool>> = df
            .column("inserted")
            .unwrap()
            .bool()
            .unwrap()
            .iter()
            .collect();
        assert_eq!(ins, [None, None, Some(true)]);
    }
}
