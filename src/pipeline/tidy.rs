//! Human-facing tidy tables beside the store: `results/<table>.parquet`, the concatenation of
//! the outputs of every task of one stage, in plan order (so identical for any `-j`).

use std::path::PathBuf;

use anyhow::{Context, Result};
use polars::prelude::DataFrame;

use super::dag::Dag;
use super::key::sha256_hex;
use super::stage::Registry;
use super::store::{Entry, Store};
use crate::io::parquet;

/// Write `results/<table>.parquet` for every stage that declares a tidy table and whose tasks
/// are all stored. A table whose member keys are unchanged is not rewritten. Returns the
/// paths written.
pub fn publish(dag: &Dag, registry: &Registry, store: &Store) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for stage_name in registry.names() {
        let stage = registry.get(stage_name)?;
        let Some(table) = stage.tidy_table() else {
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
        let key = sha256_hex(keys.join("\n").as_bytes());
        let path = store.results().join(format!("{table}.parquet"));
        if parquet::read_metadata(&path).is_ok_and(|m| m.get("fibernet.key") == Some(&key)) {
            continue;
        }
        let mut df: Option<DataFrame> = None;
        for n in &members {
            let part = store.load(stage_name, &n.key)?;
            match df.as_mut() {
                None => df = Some(part),
                Some(d) => {
                    d.vstack_mut(&part)
                        .with_context(|| format!("appending `{}` to {table}", n.task.name))?;
                }
            }
        }
        let mut df = df.expect("members is not empty");
        let params = format!("stage = \"{stage_name}\"\ntasks = {}\n", members.len());
        parquet::write_atomic(&path, &mut df, &store.metadata(&key, &params))?;
        written.push(path);
    }
    Ok(written)
}
