//! Stage `fit`: the fits within one network family (`analysis::fit::family_fits`), from the
//! family's extract (observables) and curves tables, into the `fits` table.

use anyhow::Result;
use polars::prelude::DataFrame;

use crate::analysis::ensemble::CurvePoint;
use crate::analysis::fit::family_fits::family_fits;
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::frames::{
    concat, curves_from_frame, fits_frame, has_column, observables_from_frame,
};
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{FitParams, FitSettings, from_params};

/// Bootstrap resamples and seed when the config's `[fit]` leaves them out.
pub const DEFAULT_BOOTSTRAP: i64 = 1000;
pub const DEFAULT_SEED: i64 = 0;

/// The `[fit]` settings of a task, with the defaults filled in.
pub fn fit_options(s: &FitSettings) -> FitOptions {
    FitOptions {
        resamples: s.bootstrap.unwrap_or(DEFAULT_BOOTSTRAP).max(0) as usize,
        seed: s.seed.unwrap_or(DEFAULT_SEED).max(0) as u64,
        kappa_tilde_max: s.kappa_tilde_max.unwrap_or(f64::INFINITY),
    }
}

pub struct Fit;

impl Stage for Fit {
    fn name(&self) -> &str {
        "fit"
    }
    fn version(&self) -> u32 {
        // 2: G(κ̃) branches, σ₀ and energy slopes on the crossover branches of docs/claims.md
        // 3: bootstrap errors only from >= 5 realizations
        // 4: the K vs σ exponent row is stiffness_sigma_half (was k_sigma_half)
        // 5: the γ_c row's method names the registered reading
        5
    }
    fn tidy_table(&self) -> Option<&str> {
        Some("fits")
    }
    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let p: FitParams = from_params("fit", ctx.params)?;
        let s = fit_options(&p.settings);
        let (set, protocol, mode) = (p.set.as_str(), p.protocol.as_str(), p.mode.as_str());
        let scope = format!("{set}/{protocol}");
        let (extracts, curve_tables): (Vec<DataFrame>, Vec<DataFrame>) = inputs
            .iter()
            .cloned()
            .partition(|df| has_column(df, "gamma_0_rule"));
        let mut curves: Vec<(f64, Vec<CurvePoint>)> = Vec::new();
        for t in &curve_tables {
            curves.extend(
                curves_from_frame(t)?
                    .into_iter()
                    .map(|(key, c)| (key.kappa_tilde, c)),
            );
        }
        let rows = family_fits(
            observables_from_frame(&concat(&extracts)?)?,
            curves,
            mode,
            &scope,
            &s,
        );
        fits_frame(&rows)
    }
}
