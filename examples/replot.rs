//! Redraw every figure from tidy tables, without running physics:
//!
//! ```text
//! cargo run --release --example replot -- OUT_DIR TABLE_DIR...
//! ```
//!
//! Every `*.parquet` directly in each TABLE_DIR is a table named by its file stem (later
//! directories win); `network_<arch>.parquet` (a figure's own data file) stands in for the
//! `view_<arch>` table, and `fits_global.parquet` is stacked onto `fits` (as the plot stage
//! stacks the fit and global-fit outputs). Each stem of `plot::STEMS` is drawn into OUT_DIR; failures (missing
//! tables) are listed, not fatal.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use fibernet::plot::{self, STEMS, TableSet};
use polars::prelude::DataFrame;

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1).map(PathBuf::from);
    let Some(out) = args.next() else {
        bail!("usage: replot OUT_DIR TABLE_DIR...");
    };
    let mut named: BTreeMap<String, DataFrame> = BTreeMap::new();
    for dir in args {
        let entries =
            std::fs::read_dir(&dir).with_context(|| format!("reading {}", dir.display()))?;
        for e in entries {
            let path = e?.path();
            let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
                continue;
            };
            if path.extension().is_some_and(|x| x == "parquet") {
                let name = match (stem, stem.strip_prefix("network_")) {
                    (_, Some(arch)) => format!("view_{arch}"),
                    ("fits_global", _) => "fits".to_string(),
                    _ => stem.to_string(),
                };
                let (df, _) = fibernet::io::parquet::read(&path)?;
                match named.get_mut(&name) {
                    Some(t) if name == "fits" => {
                        t.vstack_mut(&df)
                            .with_context(|| format!("stacking {}", path.display()))?;
                    }
                    _ => {
                        named.insert(name, df);
                    }
                }
            }
        }
    }
    let mut tables = TableSet::new();
    for (name, df) in named {
        tables.insert(&name, df);
    }
    for stem in STEMS {
        match plot::render(stem, &tables, &out) {
            Ok(_) => println!("drew    {stem}"),
            Err(e) => println!("skipped {stem}: {e:#}"),
        }
    }
    plot::figures::readme::write(&out)
}
