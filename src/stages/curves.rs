//! Stage `curves`: the ensemble-mean curves of one network family at one κ̃ and protocol
//! (docs/tables.md "curves"), each realization ±γ-symmetrized first (`analysis::ensemble`).

use anyhow::{Result, bail};
use polars::prelude::DataFrame;

use crate::analysis::ensemble::ensemble_curve;
use crate::analysis::frames::{concat, curves_frame, series_from_sweeps};
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{CurvesParams, from_params};

pub struct Curves;

impl Stage for Curves {
    fn name(&self) -> &str {
        "curves"
    }
    fn version(&self) -> u32 {
        // 2: the union of the sweeps' strains, stalled steps kept as unresolved points.
        // 3: standard errors only from >= 5 realizations (NaN below)
        3
    }
    fn tidy_table(&self) -> Option<&str> {
        Some("curves")
    }
    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let p: CurvesParams = from_params("curves", ctx.params)?;
        let (set, kappa_tilde) = (p.set.as_str(), p.kappa_tilde);
        let keyed = series_from_sweeps(&concat(inputs)?)?;
        let [(key, series)] = keyed.as_slice() else {
            bail!(
                "curves {}: the sweep inputs hold {} curve keys (set, arch, κ̃, mode), expected one",
                ctx.name,
                keyed.len()
            );
        };
        if key.set != set || key.kappa_tilde != kappa_tilde {
            bail!(
                "curves {}: sweeps are of set {} at kappa_tilde {}, the task is of {set} at {kappa_tilde}",
                ctx.name,
                key.set,
                key.kappa_tilde
            );
        }
        let curve = ensemble_curve(series)?;
        curves_frame(&[(key.clone(), curve)])
    }
}
