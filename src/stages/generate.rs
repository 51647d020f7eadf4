//! Stage `generate`: one network realization (issue 2). Its table is the network's row of
//! `results/networks.parquet`; its files are the nodes/segments/hinges Parquet tables.

use anyhow::{Context, Result, bail};
use polars::prelude::{Column, DataFrame};

use super::params::{f64_of, i64_of, str_of};
use crate::network::{Architecture, NetworkSpec, Target, generate, io::write_network};
use crate::pipeline::key::Params;
use crate::pipeline::stage::{Stage, TaskCtx};

pub struct Generate;

/// The spec and seed of a generate task: `arch`, `size`, one of `p | z | l_over_lc | density`,
/// `seed`; `size` overrides the parameter's when given (the bench's scaling series).
pub fn spec_of(p: &Params, size: Option<f64>) -> Result<(NetworkSpec, u64)> {
    let size = match size {
        Some(s) => s,
        None => f64_of(p, "size")?,
    };
    let arch = match str_of(p, "arch")? {
        "triangular" => Architecture::Triangular { w: size as usize },
        "fcc" => Architecture::Fcc { n: size as usize },
        "mikado" => Architecture::Mikado { w: size },
        other => bail!("task parameter `arch` = {other:?}: expected triangular | fcc | mikado"),
    };
    let target = Target::KEYS
        .iter()
        .find_map(|k| f64_of(p, k).ok().and_then(|v| Target::from_parts(k, v)))
        .context("task parameter: one of `p`, `z`, `l_over_lc`, `density` is required")?;
    Ok((
        NetworkSpec { arch, target },
        i64_of(p, "seed").unwrap_or(0) as u64,
    ))
}

impl Stage for Generate {
    fn name(&self) -> &str {
        "generate"
    }

    fn version(&self) -> u32 {
        1
    }

    fn tidy_table(&self) -> Option<&str> {
        Some("networks")
    }

    fn run(&self, ctx: &TaskCtx, _inputs: &[DataFrame]) -> Result<DataFrame> {
        let p = ctx.params;
        let (spec, seed) = spec_of(p, None)?;
        let (kind, value) = spec.target.parts();
        let set = str_of(p, "set")?;
        let realization = i64_of(p, "realization")?;
        let g = generate(&spec, seed).map_err(|e| anyhow::anyhow!("network `{set}`: {e}"))?;
        write_network(ctx.files, &g, &[("fibernet.set".into(), set.into())])?;
        let s = &g.stats;
        let str_col = |n: &str, v: &str| Column::new(n.into(), [v]);
        let f = |n: &str, v: f64| Column::new(n.into(), [v]);
        let u = |n: &str, v: usize| Column::new(n.into(), [v as u64]);
        let cols = vec![
            str_col("set", set),
            str_col("network", &format!("{set}/r{realization}")),
            str_col("arch", spec.arch.name()),
            f("size", f64_of(p, "size")?),
            Column::new("realization".into(), [realization]),
            Column::new("seed".into(), [seed]),
            str_col("target", kind),
            f("target_value", value),
            f("p_used", g.p_used),
            f("p", s.p),
            f("density", s.density),
            u("n_nodes", s.n_nodes),
            u("n_crosslinks", s.n_crosslinks),
            u("n_phantoms", s.n_phantoms),
            u("n_midpoints", s.n_midpoints),
            u("n_segments", s.n_segments),
            u("n_hinges", s.n_hinges),
            u("n_fibers", s.n_fibers),
            f("z", s.z),
            f("fiber_length", s.fiber_length),
            f("l_c", s.l_c),
            f("l_over_lc", s.l_over_lc),
            f("rho", s.rho),
            f("rho_tilde", s.rho_tilde),
            f("g_aff", s.g_aff),
        ];
        Ok(DataFrame::new(1, cols)?)
    }
}
