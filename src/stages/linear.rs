//! Stage `linear`: the linear modulus G of one network at one κ̃ from a single linear-response
//! solve at γ = 0 — no strain sweep ("model only what a scene needs").

use crate::io::schema::col;
use anyhow::Result;
use polars::prelude::{Column, DataFrame};

use super::network_task::load;
use crate::mechanics::Material;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{LinearParams, from_params};
use crate::sweep::linear_modulus;

pub struct Linear;

impl Stage for Linear {
    fn name(&self) -> &str {
        "linear"
    }

    fn version(&self) -> u32 {
        2
    }

    fn tidy_table(&self) -> Option<&str> {
        Some("linear")
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let LinearParams { kappa_tilde, .. } = from_params("linear", ctx.params)?;
        let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
        let material = Material::new(1.0, info.arch.kappa(kappa_tilde, info.l_c))?;
        let row = linear_modulus(&net, material)?;
        let s = |n: &str, v: &str| Column::new(n.into(), [v]);
        let f = |n: &str, v: f64| Column::new(n.into(), [v]);
        let cols = vec![
            s(col::SET, &info.set),
            s(col::NETWORK, &info.network),
            s(col::ARCH, info.arch.as_str()),
            Column::new(col::REALIZATION.into(), [info.realization]),
            f(col::KAPPA_TILDE, kappa_tilde),
            f(col::KAPPA, material.kappa),
            f(col::G, row.g),
            f(col::G_AFF, row.g_aff),
            f(col::RHO_TILDE, info.rho_tilde),
            f(col::L_C, info.l_c),
            f(col::L_OVER_LC, info.l_over_lc),
            f(col::Z, info.z),
            s(col::STATUS, row.status.as_str()),
        ];
        Ok(DataFrame::new(1, cols)?)
    }
}
