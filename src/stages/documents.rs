//! The documents made from a rendered publication (`pipeline::stage::Documents`, issue 28):
//! figures/README.md, and the generated status block of README.md and results/README.md,
//! between [`BEGIN`] and [`END`], from the published tables. Text outside the markers is the
//! committed file's own; a file without the markers is left alone.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use polars::prelude::DataFrame;

use crate::analysis::scorecard::claims::sig;
use crate::io::parquet;
use crate::io::schema::col;
use crate::pipeline::plan_progress::{ProfileProgress, SetProgress};
use crate::pipeline::tree::Tree;

pub const BEGIN: &str = "<!-- fibernet:status begin (written by `fibernet run` from the published tables; do not edit) -->";
pub const END: &str = "<!-- fibernet:status end -->";

/// The [`crate::pipeline::stage::Documents`] of the science stages.
pub fn write(out: &Tree, real: &Tree, progress: &[ProfileProgress]) -> Result<()> {
    if out.figures().is_dir() {
        crate::plot::figures::readme::write(&out.figures())?;
    }
    if !out.results().join("claims.parquet").exists() {
        return Ok(());
    }
    let mut block = status_block(&out.results())?;
    for p in progress {
        block.push_str(&progress_block(p));
    }
    for (from, to) in [
        (real.root.join("README.md"), out.root.join("README.md")),
        (
            real.results().join("README.md"),
            out.results().join("README.md"),
        ),
    ] {
        if let Ok(text) = std::fs::read_to_string(&from) {
            if text.contains(BEGIN) {
                let spliced = splice(&text, &block).with_context(|| from.display().to_string())?;
                std::fs::write(&to, spliced)
                    .with_context(|| format!("writing {}", to.display()))?;
            }
        }
    }
    Ok(())
}

/// `text` with everything between the markers replaced by `block`.
pub fn splice(text: &str, block: &str) -> Result<String> {
    let (Some(b), Some(e)) = (text.find(BEGIN), text.find(END)) else {
        bail!("needs both markers {BEGIN} and {END}");
    };
    if e < b {
        bail!("the end marker comes before the begin marker");
    }
    Ok(format!("{}{BEGIN}\n{block}{}", &text[..b], &text[e..]))
}

fn read(dir: &Path, table: &str) -> Result<(DataFrame, parquet::Metadata)> {
    let path = dir.join(format!("{table}.parquet"));
    parquet::read(&path).with_context(|| format!("reading {}", path.display()))
}

fn strings(df: &DataFrame, c: &str) -> Result<Vec<String>> {
    Ok(df
        .column(c)?
        .str()?
        .iter()
        .map(|v| v.unwrap_or("").to_string())
        .collect())
}

/// The block: the scorecard's headline and scored rows (claims.parquet), the families with
/// their sizes and swept realizations (networks, sweeps) and the code that computed them.
pub fn status_block(results: &Path) -> Result<String> {
    let (claims, _) = read(results, "claims")?;
    let (ids, rows, status) = (
        strings(&claims, "id")?,
        strings(&claims, "row")?,
        strings(&claims, "status")?,
    );
    let (claim, paper) = (strings(&claims, "claim")?, strings(&claims, "paper_value")?);
    let measured: Vec<Option<f64>> = claims.column("measured")?.f64()?.iter().collect();
    let profile = strings(&claims, "profile")?
        .first()
        .cloned()
        .unwrap_or_default();
    let scored: Vec<usize> = (0..ids.len()).filter(|&i| rows[i] == "scored").collect();
    let count = |s: &str| scored.iter().filter(|&&i| status[i] == s).count();
    let mut out = String::new();
    writeln!(
        out,
        "**Status of the reproduction** (profile `{profile}`; results/CLAIMS.md has every row and \
         its definition): of {} claims of the paper (one counted row each, its first registered \
         reading), **{} reproduced**, {} not reproduced, {} not measured, {} box too small \
         (fibers longer than half the box: docs/claims.md, \"Boxes too small\").\n",
        scored.len(),
        count("reproduced"),
        count("not reproduced"),
        count("not measured"),
        count("box too small")
    )?;
    let (scope, across) = (
        strings(&claims, col::SCOPE)?,
        strings(&claims, col::ACROSS_FAMILIES)?,
    );
    out.push_str(
        "| claim | id | paper | measured | status | scope (the same rule on its other families: results/CLAIMS.md) |\n\
         | --- | --- | --- | --- | --- | --- |\n",
    );
    for &i in &scored {
        let m = measured[i].map_or("—".into(), sig);
        let sc = match across[i]
            .rsplit("; ")
            .next()
            .filter(|s| s.ends_with("tolerance"))
        {
            Some(inside) => format!("{}; on every family of its kind, {inside}", scope[i]),
            None => scope[i].clone(),
        };
        let cells = [claim[i].as_str(), &ids[i], &paper[i], &m, &status[i], &sc];
        let cells: Vec<String> = cells.iter().map(|c| c.replace('|', "\\|")).collect();
        writeln!(out, "| {} |", cells.join(" | "))?;
    }
    out.push('\n');
    out.push_str(&families(results)?);
    Ok(out)
}

/// A profile's progress in the store, by family, with the recorded task time of what is stored.
pub fn progress_block(p: &ProfileProgress) -> String {
    let mut out = format!(
        "\n**Progress of profile `{}`** in the committed store (the tasks of its default \
         selection; task time as recorded, each task on one core; it becomes the default when \
         complete):\n\n| family | tasks stored | task-hours stored | stored without a recorded time |\n\
         | --- | --- | --- | --- |\n",
        p.profile
    );
    let row = |name: &str, s: &SetProgress| {
        format!(
            "| {name} | {} of {} | {:.2} | {} |\n",
            s.stored,
            s.total,
            s.seconds / 3600.0,
            s.untimed
        )
    };
    let mut total = SetProgress::default();
    for (set, s) in &p.sets {
        out.push_str(&row(set, s));
        total.stored += s.stored;
        total.total += s.total;
        total.seconds += s.seconds;
        total.untimed += s.untimed;
    }
    out.push_str(&row("**total**", &total));
    out
}

/// Families: arch, size, realizations generated and swept; the revisions of the sweeps.
fn families(results: &Path) -> Result<String> {
    let (nets, _) = read(results, "networks")?;
    let (set, arch) = (strings(&nets, "set")?, strings(&nets, "arch")?);
    let size: Vec<Option<f64>> = nets.column("size")?.f64()?.iter().collect();
    let mut fams: BTreeMap<&str, (&str, f64, usize)> = BTreeMap::new();
    for i in 0..set.len() {
        let e = fams
            .entry(&set[i])
            .or_insert((&arch[i], size[i].unwrap_or(f64::NAN), 0));
        e.2 += 1;
    }
    let swept = swept_realizations(results)?;
    let mut out = String::from(
        "| family | arch | size (W, FCC n, Mikado W) | realizations | swept (±γ) |\n| --- | --- | --- | --- | --- |\n",
    );
    for (s, (a, w, n)) in &fams {
        let k = swept
            .0
            .get(*s)
            .map_or("—".to_string(), |r| r.len().to_string());
        writeln!(out, "| {s} | {a} | {w} | {n} | {k} |")?;
    }
    writeln!(
        out,
        "\nSweeps computed by code revision(s) {} (each task's sidecar in results/store names its own).",
        swept.1
    )?;
    Ok(out)
}

/// Per family the realizations of its sweeps, and the sweeps table's code revisions.
fn swept_realizations(results: &Path) -> Result<(BTreeMap<String, BTreeSet<i64>>, String)> {
    let Ok((sweeps, meta)) = read(results, "sweeps") else {
        return Ok((BTreeMap::new(), "— (no sweeps table)".into()));
    };
    let set = strings(&sweeps, "set")?;
    let real = sweeps
        .column("realization")?
        .cast(&polars::prelude::DataType::Int64)?;
    let mut out: BTreeMap<String, BTreeSet<i64>> = BTreeMap::new();
    for (s, r) in set.into_iter().zip(real.i64()?.iter()) {
        out.entry(s).or_default().insert(r.unwrap_or(-1));
    }
    let git = meta.get("fibernet.git").cloned().unwrap_or_default();
    let short: Vec<&str> = git.split(',').map(|g| &g[..g.len().min(12)]).collect();
    Ok((out, short.join(", ")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splice_replaces_only_between_the_markers() {
        let text = format!("head\n{BEGIN}\nold 19 of 32\n{END}\ntail\n");
        let s = splice(&text, "new 15 of 26\n").unwrap();
        assert_eq!(s, format!("head\n{BEGIN}\nnew 15 of 26\n{END}\ntail\n"));
        assert!(splice("no markers", "x").is_err());
        assert!(splice(&format!("{END}\n{BEGIN}"), "x").is_err());
    }
}
