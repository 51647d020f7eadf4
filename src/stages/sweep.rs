//! Stage `sweep`: one quasi-static shear sweep of one network under one protocol at one κ̃
//! and one shear direction (issue 3/5). The table is deterministic (same rows for any `-j`
//! and any machine); the per-step wall times, which are not, go to the task's `timing.parquet`
//! file instead.

use anyhow::{Result, bail};
use polars::prelude::{Column, DataFrame, DataType};

use super::network_task::{NetworkInfo, load};
use super::params::{bool_of, f64_of, i64_of, solver_of, str_of};
use crate::io::parquet::{Metadata, write_atomic};
use crate::pipeline::key::Params;
use crate::pipeline::planner::strain_steps;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::sweep::{BoundaryMode, SweepProtocol, rows_to_dataframe, run_sweep};

pub struct Sweep;

/// The sweep protocol of a task's parameters, with κ from κ̃ for this network.
pub fn protocol_of(p: &Params, info: &NetworkInfo, seed: u64) -> Result<SweepProtocol> {
    let gammas = strain_steps(
        f64_of(p, "gamma_min")?,
        f64_of(p, "gamma_max")?,
        i64_of(p, "per_decade")? as u32,
    );
    let mode = match str_of(p, "mode")? {
        "fixed" => BoundaryMode::Fixed,
        "free" => BoundaryMode::FreeNormal,
        "prestrain" => BoundaryMode::Prestrain {
            eps0: f64_of(p, "eps0")?,
        },
        other => bail!("task parameter `mode` = {other:?}: expected fixed | free | prestrain"),
    };
    let solver = solver_of(str_of(p, "solver")?)?;
    let mut pr = SweepProtocol::new(info.kappa(f64_of(p, "kappa_tilde")?), gammas);
    pr.direction = f64_of(p, "direction")?;
    pr.mode = mode;
    pr.solver = solver;
    pr.tol = f64_of(p, "tol")?;
    pr.max_iter = i64_of(p, "max_iter")? as usize;
    pr.refine = bool_of(p, "refine")?;
    pr.seed = seed;
    Ok(pr)
}

impl Stage for Sweep {
    fn name(&self) -> &str {
        "sweep"
    }

    fn version(&self) -> u32 {
        3
    }

    fn tidy_table(&self) -> Option<&str> {
        Some("sweeps")
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
        let seed = inputs[0]
            .column("seed")?
            .cast(&DataType::UInt64)?
            .u64()?
            .get(0)
            .unwrap_or(0);
        let kappa_tilde = f64_of(ctx.params, "kappa_tilde")?;
        let pr = protocol_of(ctx.params, &info, seed)?;
        let rows = run_sweep(&net, &pr, &mut |_, _| {})?;
        let mut df = rows_to_dataframe(&rows, &pr)?;
        let mut timing = DataFrame::new(
            rows.len(),
            vec![
                df.column("step")?.clone(),
                df.column("wall_time_s")?.clone(),
            ],
        )?;
        write_atomic(
            &ctx.files.join("timing.parquet"),
            &mut timing,
            &Metadata::new(),
        )?;
        df.drop_in_place("wall_time_s")?;
        let n = df.height();
        let s = |name: &str, v: &str| Column::new(name.into(), vec![v; n]);
        let f = |name: &str, v: f64| Column::new(name.into(), vec![v; n]);
        let descriptors = vec![
            s("set", &info.set),
            s("network", &info.network),
            s("arch", &info.arch),
            Column::new("realization".into(), vec![info.realization; n]),
            f("z", info.z),
            f("l_over_lc", info.l_over_lc),
            f("l_c", info.l_c),
            f("rho_tilde", info.rho_tilde),
            f("g_aff", info.g_aff),
            f("kappa_tilde", kappa_tilde),
        ];
        let mut cols = descriptors;
        cols.extend(df.columns().iter().cloned());
        Ok(DataFrame::new(n, cols)?)
    }
}
