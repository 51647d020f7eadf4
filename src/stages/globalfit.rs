//! Stage `globalfit` (task fit/global): the cross-family fits of `analysis::fit::global_fits` from
//! the fit, extract and linear tables (told apart by their columns), into `fits_global`.

use anyhow::Result;
use polars::prelude::DataFrame;

use super::fit::fit_options;
use crate::analysis::fit::global_fits::global_fits;
use crate::analysis::frames::{
    concat, fits_frame, has_column, linear_from_frame, observables_from_frame,
};
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{GlobalFitParams, from_params};

pub struct GlobalFit;

impl Stage for GlobalFit {
    fn name(&self) -> &str {
        "globalfit"
    }
    fn version(&self) -> u32 {
        // 3: the γ_c pairs take the family closest in z (tri_z36, not tri_lc15, at z = 3.6)
        // 4: Eqs. 11 and 13 on the 2D lattices (scope triangular), all architectures beside
        // 5: L_r also in lattice spacings (l_r_ell0)
        // 6: a γ_c pair with an unresolved γ_c is a NaN row giving the reason
        // 7: collapse bootstrap errors only from >= 5 realizations
        // 8: the γ_c pair of the 2D lattice and the FCC sheared in a {111} plane
        // 9: size-step rows (claims.size_steps); the steps' sets out of every other row
        // 10: γ_c pairs on the registered reading, with the first-tension and bracket readings
        // 11: a family's γ_c is its ensemble row's (was the first row's: realization 0's)
        // 12: A, the γ_g exponent and B on the |τ| = |σ| crossing alone, as registered (were
        //     the chained γ₀)
        // 13: no χ rows (the scorecard's window χ is their one estimator)
        13
    }
    fn tidy_table(&self) -> Option<&str> {
        Some("fits_global")
    }
    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let p: GlobalFitParams = from_params("globalfit", ctx.params)?;
        let s = fit_options(&p.settings);
        let pick = |col: &str, not: &str| -> Vec<DataFrame> {
            inputs
                .iter()
                .filter(|d| has_column(d, col) && !has_column(d, not))
                .cloned()
                .collect()
        };
        let (extracts, linears) = (
            pick("gamma_0_rule", "quantity"),
            pick("kappa", "gamma_0_rule"),
        );
        let obs = if extracts.is_empty() {
            Vec::new()
        } else {
            observables_from_frame(&concat(&extracts)?)?
        };
        let lin = if linears.is_empty() {
            Vec::new()
        } else {
            linear_from_frame(&concat(&linears)?)?
        };
        fits_frame(&global_fits(&lin, &obs, &s, &p.size_steps))
    }
}
