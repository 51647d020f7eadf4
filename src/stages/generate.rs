//! Stage `generate`: one network realization (issue 2). Its table is the network's row of
//! `results/networks.parquet`; its files are the nodes/segments/hinges Parquet tables.

use crate::io::schema::col;
use anyhow::Result;
use polars::prelude::{Column, DataFrame};

use crate::network::{NetworkSpec, generate, io::write_network};
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{GenerateParams, from_params};

pub struct Generate;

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
        let p: GenerateParams = from_params("generate", ctx.params)?;
        let spec = NetworkSpec {
            arch: p.arch.at_size(p.size),
            target: p.target,
        };
        let (kind, value) = spec.target.parts();
        let (set, realization, seed) = (p.set.as_str(), p.realization, p.seed);
        let g = generate(&spec, seed).map_err(|e| anyhow::anyhow!("network `{set}`: {e}"))?;
        write_network(ctx.files, &g, &[("fibernet.set".into(), set.into())])?;
        let s = &g.stats;
        let str_col = |n: &str, v: &str| Column::new(n.into(), [v]);
        let f = |n: &str, v: f64| Column::new(n.into(), [v]);
        let u = |n: &str, v: usize| Column::new(n.into(), [v as u64]);
        let cols = vec![
            str_col(col::SET, set),
            str_col(col::NETWORK, &format!("{set}/r{realization}")),
            str_col(col::ARCH, spec.arch.name()),
            f(col::SIZE, p.size),
            Column::new(col::REALIZATION.into(), [realization]),
            Column::new(col::SEED.into(), [seed]),
            str_col(col::TARGET, kind),
            f(col::TARGET_VALUE, value),
            f(col::P_USED, g.p_used),
            f(col::P, s.p),
            f(col::DENSITY, s.density),
            u(col::N_NODES, s.n_nodes),
            u(col::N_CROSSLINKS, s.n_crosslinks),
            u(col::N_PHANTOMS, s.n_phantoms),
            u(col::N_MIDPOINTS, s.n_midpoints),
            u(col::N_SEGMENTS, s.n_segments),
            u(col::N_HINGES, s.n_hinges),
            u(col::N_FIBERS, s.n_fibers),
            f(col::Z, s.z),
            f(col::FIBER_LENGTH, s.fiber_length),
            f(col::L_C, s.l_c),
            f(col::L_OVER_LC, s.l_over_lc),
            f(col::RHO, s.rho),
            f(col::RHO_TILDE, s.rho_tilde),
            f(col::G_AFF, s.g_aff),
        ];
        Ok(DataFrame::new(1, cols)?)
    }
}
