//! Stage `claims`: the claims scorecard (docs/tables.md "claims", `analysis::scorecard::claims`) from the
//! global and per-family fits, the linear, observables and curves tables and the networks' rows, with the CI
//! tolerances of `[profile.<p>.claims]`, and CLAIMS.md (a file of the task, published to results/). The measurements are
//! `analysis::scorecard`'s; `check_claims` is the CI gate on results/claims.parquet.

use crate::io::schema::col;
use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};
use polars::prelude::{Column, DataFrame};

use super::fit::fit_options;
use crate::analysis::frames::claims_frame;
use crate::analysis::scorecard::box_size::box_too_small;
use crate::analysis::scorecard::claims::{
    CLAIMS, FamilyKind, Status, Tolerance, family_kind, render_markdown, scorecard, spec,
};
use crate::analysis::scorecard::scope::{across_families, scope};
use crate::analysis::scorecard::score::measure_all;
use crate::analysis::scorecard::tables::{Family, Tables};
use crate::analysis::scorecard::why::why;
use crate::pipeline::key::Params;
use crate::pipeline::stage::{ClaimRules, Stage, TaskCtx};
use crate::pipeline::task_params::{ClaimFamilyParams, ClaimsParams, from_params};
use crate::pipeline::tree::PublishDir;

/// The CI tolerances of the `ci` parameter: claim id = { min, max } (either may be left out).
pub fn ci_tolerances(ci: &Params) -> Result<BTreeMap<String, Tolerance>> {
    let mut out = BTreeMap::new();
    for (id, v) in ci {
        if spec(id).is_none() {
            bail!(
                "claims.{id}: unknown claim id (known: {})",
                CLAIMS.iter().map(|c| c.id).collect::<Vec<_>>().join(", ")
            );
        }
        let bound = |k: &str| -> Result<Option<f64>> {
            match v.get(k) {
                None => Ok(None),
                Some(toml::Value::Float(x)) => Ok(Some(*x)),
                Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
                Some(other) => bail!("claims.{id}.{k} = {other}: expected a number"),
            }
        };
        let t = match (bound("min")?, bound("max")?) {
            (Some(lo), Some(hi)) if lo <= hi => Tolerance::Between { lo, hi },
            (Some(lo), Some(hi)) => {
                bail!("claims.{id}: min = {lo} > max = {hi}; allowed: min <= max")
            }
            (Some(lo), None) => Tolerance::AtLeast(lo),
            (None, Some(hi)) => Tolerance::AtMost(hi),
            (None, None) => bail!("claims.{id}: give min, max or both"),
        };
        out.insert(id.clone(), t);
    }
    Ok(out)
}

/// The `families` task parameter: claim id = { set, protocol, mode } (protocol and mode only
/// for sweep-based claims), as the planner resolves `[profile.<p>.claims.families]`.
pub fn families(v: &BTreeMap<String, ClaimFamilyParams>) -> Result<BTreeMap<String, Family>> {
    let mut out = BTreeMap::new();
    for (id, f) in v {
        if family_kind(id).is_none() {
            bail!("families.{id}: not a single-family claim id");
        }
        let family = Family {
            set: f.set.clone(),
            protocol: f.protocol.clone(),
            mode: f.mode.map(|m| m.as_str().to_string()),
        };
        out.insert(id.clone(), family);
    }
    Ok(out)
}

pub struct Claims;

/// The `[claims.families]` checks of pipeline.toml: the claim list of `analysis::scorecard::claims`.
pub const RULES: ClaimRules = ClaimRules {
    ids: || CLAIMS.iter().map(|c| c.id).collect(),
    family: |id| {
        family_kind(id).map(|k| match k {
            FamilyKind::Linear => None,
            FamilyKind::Sweep { mode } => Some(mode),
        })
    },
};

impl Stage for Claims {
    fn name(&self) -> &str {
        "claims"
    }
    fn version(&self) -> u32 {
        // 3: A, the γ_g exponent and B from the 2D-lattice fits (scope triangular)
        // 4: explanations of K ∼ σ^{1/2} and of γ_c 2D/3D
        // 5: L_r in lattice spacings (l_r_ell0)
        // 6: the Fig. 1(c) inset collapse of G/ρ̃ vs κ/(μ l_c²), 2D/3D (g_collapse_2d_3d)
        // 7: the excess-length peak at γ_c (excess_peak_gamma_c)
        // 8: γ_c 2D/3D explanation with the FCC size check
        // 9: the undulated dip's explanation with the ε₀ scan
        // 10: χ and excess-peak explanations with the κ̃ = 1e-6 sweeps
        // 11: the pre-registered definitions of docs/claims.md (claim_rules), row kinds
        // 12: explanations from the issue-16 paper run; unresolved γ_c pairs and empty
        //     windows named in the notes
        // 13: gamma_c_2d_3d_111 (the FCC sheared in a {111} plane, issue 20)
        // 14: its explanation from the paper run
        // 15: size_step_gamma_c, size_step_g (issue 20)
        // 16: stiffness_sigma_half (was k_sigma_half)
        // 17: CLAIMS.md is a file of the task (published by the engine, issue 28)
        // 18: γ_c rows on the onset of extensive rigidity, first-tension and bracket alternatives
        // 19: free_normal_v1 reads the fixed family's ensemble γ_c (was realization 0's)
        // 20: why texts generated from the run's tables (scorecard::why)
        // 21: stiffening_relation_split (Eq. 17 on a contiguous split); _cv superseded
        // 22: scope and across_families (single-family rows on every family of their kind)
        // 23: column order: note, why, scope, across_families, ci_pass
        // 24: g_collapse_2d_3d set after the data (tolerance in the commit of its first result)
        // 25: "box too small" rows (fibers over half the box; the generate tables as inputs)
        25
    }
    fn tidy_table(&self) -> Option<&str> {
        Some("claims")
    }
    fn publishes(&self) -> Option<PublishDir> {
        Some(PublishDir::Results)
    }
    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let p: ClaimsParams = from_params("claims", ctx.params)?;
        let profile = p.profile.as_str();
        let ci = ci_tolerances(&p.ci)?;
        let fams = families(&p.families)?;
        let settings = fit_options(&p.settings);
        let tables = Tables::read(inputs)?;
        let measured = measure_all(&tables, &fams, &settings);
        let mut rows = scorecard(&measured, &ci, profile);
        let small = box_too_small(&tables, &fams, &settings, &p.size_steps);
        for r in rows.iter_mut() {
            if let Some(note) = small.get(r.id) {
                r.status = Status::BoxTooSmall;
                r.note = format!("{note}; {}", r.note);
            }
        }
        for r in rows
            .iter_mut()
            .filter(|r| r.status == Status::NotReproduced)
        {
            r.why = why(r.id, &tables, &measured);
        }
        for r in rows.iter_mut() {
            r.scope = scope(r.id, &fams);
            r.across_families = across_families(&tables, r.id, &fams, &settings);
        }
        let ci_pass: Vec<Option<bool>> = rows
            .iter()
            .map(|r| {
                ci.get(r.id)
                    .map(|t| r.measured.is_some_and(|v| t.contains(v)))
            })
            .collect();
        let mut df = claims_frame(&rows)?;
        df.with_column(Column::new(col::CI_PASS.into(), ci_pass))?;
        let path = ctx.files.join("CLAIMS.md");
        std::fs::write(&path, render_markdown(&rows))
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(df)
    }
}

/// The CI gate on `results/claims.parquet`: an error listing every claim with a CI tolerance
/// that failed it, with the measured value and the CI range.
pub fn check_claims(path: &Path) -> Result<()> {
    let (df, _) =
        crate::io::parquet::read(path).with_context(|| format!("reading {}", path.display()))?;
    let ids = df.column(col::ID)?.str()?.clone();
    let pass = df.column(col::CI_PASS)?.bool()?.clone();
    let measured = df.column(col::MEASURED)?.f64()?.clone();
    let ci = df.column(col::CI_TOLERANCE)?.str()?.clone();
    let failed: Vec<String> = (0..df.height())
        .filter(|&i| pass.get(i) == Some(false))
        .map(|i| {
            let m = measured
                .get(i)
                .map_or("not measured".to_string(), |v| format!("measured {v}"));
            format!(
                "{}: {m}, CI range {}",
                ids.get(i).unwrap_or("?"),
                ci.get(i).unwrap_or("?")
            )
        })
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        bail!(
            "{} claim(s) fail their CI tolerance:\n  {}",
            failed.len(),
            failed.join("\n  ")
        )
    }
}
