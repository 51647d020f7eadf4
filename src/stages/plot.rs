//! Stage `plot`: one figure, drawn from the tables of the tasks it needs (never running
//! physics). The PNG, SVG and data Parquet are stored with the task (hashed like any output);
//! the engine publishes them to `figures/` (`pipeline::publish`), with `figures/README.md`
//! (`stages::documents`).

use anyhow::{Context, Result, bail};
use polars::prelude::DataFrame;

use crate::io::parquet;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{PlotParams, from_params};
use crate::pipeline::tree::PublishDir;
use crate::plot::{self, TableSet};

pub struct Plot;

/// The table name a figure module reads for the output of an input of stage `stage`.
fn table_name(stage: &str, df: &DataFrame) -> Result<String> {
    Ok(match stage {
        "generate" => "networks".into(),
        "linear" => "linear".into(),
        "rigidity" => "rigidity".into(),
        "backbone" => "backbone".into(),
        "curves" => "curves".into(),
        "extract" => "observables".into(),
        "fit" | "globalfit" => "fits".into(),
        "bench" => "speed_vs_error".into(),
        "view" => {
            let arch = df
                .column("arch")?
                .str()?
                .get(0)
                .context("view table without rows")?
                .to_string();
            format!("view_{arch}")
        }
        other => bail!("a figure cannot read the output of stage `{other}`"),
    })
}

/// The inputs gathered into named tables (same-named tables stacked in input order).
fn table_set(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<TableSet> {
    let mut stacked: Vec<(String, DataFrame)> = Vec::new();
    for (df, stage) in inputs.iter().zip(ctx.input_stages) {
        let name = table_name(stage, df)?;
        match stacked.iter_mut().find(|(n, _)| *n == name) {
            Some((_, t)) => {
                t.vstack_mut(df)
                    .with_context(|| format!("stacking the `{name}` tables of figure inputs"))?;
            }
            None => stacked.push((name, df.clone())),
        }
    }
    let mut set = TableSet::new();
    for (name, df) in stacked {
        set.insert(&name, df);
    }
    Ok(set)
}

impl Stage for Plot {
    fn name(&self) -> &str {
        "plot"
    }

    fn version(&self) -> u32 {
        // 7: fig1a/fig1c insets are own stems; χ of figs. 8, 9a by `fit_chi_with_ends`; no κ = 0
        // onsets in figs. 3b, 6; floppy networks out of fig. 2; fig6 markers by measured L/l_c.
        // 8: linear axes pad 12%; fig9a caption on Mikado's γ₀ > γ_c
        // 9: marker-less lines over markers; onset rings; fig6c as γ₀/γ_g; network views sized
        // 10: κ̃ colours span 1e-6 … 1; fig3b σ^{1/2} guide beside the data
        // 11: speed_vs_error's cost axis covers the reference
        // 12: speed_vs_error's caption groups the settings not plotted, in plain text
        // 13: speed_vs_error: a panel per network, colour per κ̃, K error only
        // 14: … and infinite K errors drawn on a line at the top
        // 15: figs. 8, 9a on the stiffening window (γ₀ by K = 2G, bracketed γ_c); 9a with χ = (L/l_c)²
        // 16: fig9a's legend in two short entries
        // 17: captions name the registered γ_c (onset of extensive rigidity)
        // 18: the κ = 0 rigidity figures (gamma_c_readings, backbone)
        // 19: the backbone figure one column wide
        19
    }

    fn publishes(&self) -> Option<PublishDir> {
        Some(PublishDir::Figures)
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let p: PlotParams = from_params("plot", ctx.params)?;
        let stem = p.stem.as_str();
        let tables = table_set(ctx, inputs)?;
        plot::render(stem, &tables, ctx.files)?;
        let (df, _) = parquet::read(&ctx.files.join("data").join(format!("{stem}.parquet")))?;
        Ok(df)
    }
}
