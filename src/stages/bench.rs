//! Stage `bench`: the speed-against-error report (`speed`: a case per network and κ̃, a scaling
//! series per family); the one table of the pipeline that is not deterministic.

use anyhow::Result;
use polars::prelude::DataFrame;

use super::network_task::{load, u64_of};
use crate::io::schema::col;
use crate::mechanics::Material;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{BenchParams, from_params};
use crate::speed::{rows_to_dataframe, run_case, run_scaling};

pub struct Bench;

impl Stage for Bench {
    fn name(&self) -> &str {
        "bench"
    }

    fn version(&self) -> u32 {
        // 4: K's errors are err_stiffness_max, err_stiffness_median (were err_k_*)
        4
    }

    fn tidy_table(&self) -> Option<&str> {
        Some("speed_vs_error")
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        match from_params("bench", ctx.params)? {
            BenchParams::Case(p) => {
                let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
                let n_nodes = u64_of(&inputs[0], col::N_NODES)?;
                let material = Material::new(1.0, info.arch.kappa(p.kappa_tilde, info.l_c))?;
                let rows = run_case(&net, n_nodes, material, &p)?;
                rows_to_dataframe(&rows, &info.set, info.arch.as_str())
            }
            BenchParams::Scaling(p) => {
                rows_to_dataframe(&run_scaling(&p)?, &p.set, p.arch.as_str())
            }
        }
    }
}
