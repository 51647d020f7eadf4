//! Stage `fit`: the fits within one network family (one set × protocol, over its κ̃): σ ∼ γ,
//! −τ ∼ γ², G ∼ κ̃ (bend and stretch branches), σ₀ ∝ κ̃ and σ₀/(−τ₀), γ₀ at the largest κ̃,
//! K ≈ G + χ|τ|, K ∼ σ^{1/2}, U_b ∼ κ̃ and U_s ∼ κ̃², the free-normal and softening tests, α per
//! κ̃ and γ_c (docs/tables.md "fits"; quantities named by their claim id where there is one).
//!
//! Values come from the ensemble rows (realization −1) and ensemble curves, as in the paper.
//! Errors: where the quantity is a function of observables, the bootstrap over realizations of
//! the same function of the realization-averaged observables per κ̃; curve-shape quantities
//! give the least-squares standard error or none (NaN = not estimated).

use std::collections::BTreeMap;

use anyhow::Result;
use polars::prelude::DataFrame;

use crate::analysis::bootstrap::bootstrap;
use crate::analysis::ensemble::CurvePoint;
use crate::analysis::exponents::{
    BEND_BELOW, STRETCH_ABOVE, energy_kappa_slopes, modulus_kappa_slopes,
};
use crate::analysis::fit_options::FitOptions;
use crate::analysis::frames::{
    FitRow, ObservableRow, concat, curves_from_frame, fits_frame, has_column,
    observables_from_frame,
};
use crate::analysis::linear::{max_stiffening_below, softening_dip};
use crate::analysis::observe::observe;
use crate::analysis::onset::OnsetOptions;
use crate::analysis::onset_fit::onset_stress_scaling;
use crate::analysis::regression::{LineFit, median};
use crate::analysis::susceptibility::fit_chi;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{FitParams, FitSettings, from_params};

/// Bootstrap resamples and seed when the config's `[fit]` leaves them out.
pub const DEFAULT_BOOTSTRAP: i64 = 1000;
pub const DEFAULT_SEED: i64 = 0;
/// Half-width of a 95% interval in standard errors (least-squares estimates).
const Z95: f64 = 1.96;

/// The `[fit]` settings of a task, with the defaults filled in.
pub fn fit_options(s: &FitSettings) -> FitOptions {
    FitOptions {
        resamples: s.bootstrap.unwrap_or(DEFAULT_BOOTSTRAP).max(0) as usize,
        seed: s.seed.unwrap_or(DEFAULT_SEED).max(0) as u64,
        kappa_tilde_max: s.kappa_tilde_max.unwrap_or(f64::INFINITY),
    }
}

/// A value without an error estimate.
pub fn plain(quantity: &str, scope: &str, value: f64, n: usize, method: &str) -> FitRow {
    FitRow {
        quantity: quantity.into(),
        scope: scope.into(),
        value,
        stderr: f64::NAN,
        ci_low: f64::NAN,
        ci_high: f64::NAN,
        n,
        method: method.into(),
    }
}

/// A least-squares estimate with its standard error and the ±1.96 se interval.
pub fn se_row(quantity: &str, scope: &str, value: f64, se: f64, n: usize, method: &str) -> FitRow {
    FitRow {
        quantity: quantity.into(),
        scope: scope.into(),
        value,
        stderr: se,
        ci_low: value - Z95 * se,
        ci_high: value + Z95 * se,
        n,
        method: method.into(),
    }
}

/// A least-squares slope (its error is not estimated, NaN, through two points).
pub fn slope_row(quantity: &str, scope: &str, f: &LineFit, method: &str) -> FitRow {
    se_row(
        quantity,
        scope,
        f.slope,
        if f.n > 2 { f.slope_se } else { f64::NAN },
        f.n,
        method,
    )
}

/// Observables of one family: ensemble rows and per-realization rows, each sorted by κ̃.
struct Family {
    ensemble: Vec<ObservableRow>,
    by_realization: BTreeMap<i64, Vec<ObservableRow>>,
}

fn mean_opt(v: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let xs: Vec<f64> = v.flatten().collect();
    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
}

impl Family {
    fn new(rows: Vec<ObservableRow>) -> Self {
        let mut ensemble = Vec::new();
        let mut by_realization: BTreeMap<i64, Vec<ObservableRow>> = BTreeMap::new();
        for r in rows {
            if r.realization < 0 {
                ensemble.push(r)
            } else {
                by_realization.entry(r.realization).or_default().push(r)
            }
        }
        ensemble.sort_by(|a, b| a.kappa_tilde.total_cmp(&b.kappa_tilde));
        Family {
            ensemble,
            by_realization,
        }
    }

    /// Per κ̃ (as in the ensemble rows), the mean observables of the realizations `idx` picks.
    fn averaged(&self, idx: &[usize]) -> Vec<ObservableRow> {
        let reals: Vec<&Vec<ObservableRow>> = self.by_realization.values().collect();
        self.ensemble
            .iter()
            .map(|e| {
                let at: Vec<&ObservableRow> = idx
                    .iter()
                    .filter_map(|&i| reals[i].iter().find(|r| r.kappa_tilde == e.kappa_tilde))
                    .collect();
                let m = |f: fn(&ObservableRow) -> Option<f64>| mean_opt(at.iter().map(|r| f(r)));
                ObservableRow {
                    g: m(|r| r.g),
                    gamma_0: m(|r| r.gamma_0),
                    sigma_0: m(|r| r.sigma_0),
                    tau_0: m(|r| r.tau_0),
                    k_0: m(|r| r.k_0),
                    gamma_c: m(|r| r.gamma_c),
                    gamma_c_alt: m(|r| r.gamma_c_alt),
                    chi: m(|r| r.chi),
                    alpha: m(|r| r.alpha),
                    k_sigma_exponent: m(|r| r.k_sigma_exponent),
                    u_b_linear: m(|r| r.u_b_linear),
                    u_s_linear: m(|r| r.u_s_linear),
                    ..e.clone()
                }
            })
            .collect()
    }

    /// `stat` on the ensemble rows, with its bootstrap error over realizations; `None` when the
    /// ensemble does not determine it (not measured).
    fn estimate(
        &self,
        s: &FitOptions,
        quantity: &str,
        scope: &str,
        method: &str,
        stat: impl Fn(&[ObservableRow]) -> Option<f64>,
    ) -> Option<FitRow> {
        let value = stat(&self.ensemble).filter(|v| v.is_finite())?;
        let n = self.by_realization.len();
        let boot = (n >= 2 && s.resamples >= 2)
            .then(|| bootstrap(n, s.resamples, s.seed, |idx| stat(&self.averaged(idx))).ok())
            .flatten();
        Some(match boot {
            Some(e) => FitRow {
                quantity: quantity.into(),
                scope: scope.into(),
                value,
                stderr: e.stderr,
                ci_low: e.ci_low,
                ci_high: e.ci_high,
                n,
                method: format!("{method}; bootstrap over {n} realizations"),
            },
            None => plain(
                quantity,
                scope,
                value,
                n,
                &format!("{method}; error not estimated ({n} realization(s))"),
            ),
        })
    }
}

fn column(
    rows: &[ObservableRow],
    keep: impl Fn(&ObservableRow) -> bool,
    f: fn(&ObservableRow) -> Option<f64>,
) -> (Vec<f64>, Vec<f64>) {
    rows.iter()
        .filter(|r| keep(r))
        .filter_map(|r| f(r).map(|v| (r.kappa_tilde, v)))
        .unzip()
}

/// κ̃, a and b of the rows in the bend-dominated regime of Eqs. 14–15 and Fig. 2a inset
/// (κ̃ ≤ `kmax` on the bend branch G ≤ 0.05 max G) where both a and b are measured.
fn bend_pairs(
    rows: &[ObservableRow],
    kmax: f64,
    a: fn(&ObservableRow) -> Option<f64>,
    b: fn(&ObservableRow) -> Option<f64>,
) -> [Vec<f64>; 3] {
    let g_max = rows.iter().filter_map(|r| r.g).fold(0.0, f64::max);
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for r in rows.iter().filter(|r| {
        r.kappa_tilde > 0.0 && r.kappa_tilde <= kmax && r.g.is_some_and(|g| g <= BEND_BELOW * g_max)
    }) {
        if let (Some(x), Some(y)) = (a(r), b(r)) {
            out[0].push(r.kappa_tilde);
            out[1].push(x);
            out[2].push(y);
        }
    }
    out
}

pub struct Fit;

impl Stage for Fit {
    fn name(&self) -> &str {
        "fit"
    }
    fn version(&self) -> u32 {
        1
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
        let fam = Family::new(observables_from_frame(&concat(&extracts)?)?);
        let mut curves: Vec<(f64, Vec<CurvePoint>)> = Vec::new();
        for t in &curve_tables {
            curves.extend(
                curves_from_frame(t)?
                    .into_iter()
                    .map(|(k, c)| (k.kappa_tilde, c)),
            );
        }
        curves.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut rows: Vec<FitRow> = Vec::new();
        let kmax = s.kappa_tilde_max;
        let finite_k = |r: &ObservableRow| r.kappa_tilde > 0.0;
        // σ ∼ γ and −τ ∼ γ² on the ensemble curve of the smallest κ̃ > 0 (Fig. 2a).
        if let Some((k, c)) = curves.iter().find(|(k, _)| *k > 0.0)
            && let Some((fs, ft)) = observe(c, None, &OnsetOptions::default())
                .ok()
                .and_then(|o| o.small_strain)
        {
            let m = format!(
                "log-log OLS over the G plateau of the ensemble curve at kappa_tilde = {k}"
            );
            rows.push(slope_row("sigma_gamma", &scope, &fs, &m));
            rows.push(slope_row("tau_gamma2", &scope, &ft, &m));
        }
        let g_slopes = |rows: &[ObservableRow]| {
            let (kt, g) = column(rows, finite_k, |r| r.g);
            modulus_kappa_slopes(&kt, &g, BEND_BELOW, STRETCH_ABOVE)
        };
        let bend = |rows: &[ObservableRow]| g_slopes(rows).ok().map(|f| f.0.slope);
        let stretch = |rows: &[ObservableRow]| g_slopes(rows).ok().map(|f| f.1.slope);
        rows.extend(fam.estimate(
            &s,
            "g_kappa_bend",
            &scope,
            "slope of ln G vs ln kappa_tilde, G <= 0.05 max G",
            bend,
        ));
        rows.extend(fam.estimate(
            &s,
            "g_kappa_stretch",
            &scope,
            "slope of ln G vs ln kappa_tilde, G >= 0.8 max G",
            stretch,
        ));
        let onset = |rows: &[ObservableRow]| {
            let [kt, s0, t0] = bend_pairs(rows, kmax, |r| r.sigma_0, |r| r.tau_0);
            onset_stress_scaling(&kt, &s0, &t0).ok()
        };
        rows.extend(fam.estimate(
            &s,
            "onset_stress_kappa",
            &scope,
            "slope of ln sigma_0 vs ln kappa_tilde",
            |r| onset(r).map(|o| o.0.slope),
        ));
        rows.extend(fam.estimate(
            &s,
            "onset_stress_ratio",
            &scope,
            "median sigma_0/(-tau_0) over kappa_tilde",
            |r| onset(r).map(|o| o.1),
        ));
        rows.extend(fam.estimate(
            &s,
            "gamma0_rigid",
            &scope,
            "gamma_0 at the largest kappa_tilde",
            |r| r.last().and_then(|r| r.gamma_0),
        ));
        rows.extend(fam.estimate(
            &s,
            "k_sigma_half",
            &scope,
            "median over kappa_tilde of the K vs sigma exponent, gamma >= 3 gamma_c",
            |r| {
                median(
                    &r.iter()
                        .filter_map(|r| r.k_sigma_exponent)
                        .collect::<Vec<f64>>(),
                )
            },
        ));
        let energy = |rows: &[ObservableRow]| {
            let [kt, ub, us] = bend_pairs(rows, kmax, |r| r.u_b_linear, |r| r.u_s_linear);
            energy_kappa_slopes(&kt, &ub, &us).ok()
        };
        rows.extend(fam.estimate(
            &s,
            "u_b_kappa",
            &scope,
            "slope of ln U_b vs ln kappa_tilde at the smallest strain",
            |r| energy(r).map(|e| e.0.slope),
        ));
        rows.extend(fam.estimate(
            &s,
            "u_s_kappa",
            &scope,
            "slope of ln U_s vs ln kappa_tilde at the smallest strain",
            |r| energy(r).map(|e| e.1.slope),
        ));
        // γ_c: the median of the κ = 0 sweeps' brackets, its error only from ≥ 5 realizations.
        if let Some(e) = fam.ensemble.iter().find(|r| r.gamma_c.is_some()) {
            let gc = e.gamma_c.expect("found with gamma_c");
            let method = format!(
                "median over the kappa = 0 sweeps of their rigidity brackets (analysis::rigidity), {} resolved{}",
                e.gamma_c_sweeps,
                if e.gamma_c_note.is_empty() {
                    String::new()
                } else {
                    format!("; {}", e.gamma_c_note)
                }
            );
            rows.push(FitRow {
                stderr: e.gamma_c_err.unwrap_or(f64::NAN),
                ..plain("gamma_c", &scope, gc, fam.by_realization.len(), &method)
            });
        }
        rows.extend(fam.estimate(
            &s,
            "gamma_c_alt",
            &scope,
            "peak of excess length / gamma^2 at the smallest kappa_tilde",
            |r| r.first().and_then(|r| r.gamma_c_alt),
        ));
        for e in fam.ensemble.iter().filter(|r| r.alpha.is_some()) {
            let k = e.kappa_tilde;
            rows.extend(fam.estimate(
                &s,
                "alpha",
                &format!("{scope}/k{k}"),
                "exponent of K vs sigma, gamma_0 <= gamma <= gamma_c",
                |r| r.iter().find(|r| r.kappa_tilde == k).and_then(|r| r.alpha),
            ));
        }
        rows.extend(curve_tests(&fam.ensemble, &curves, mode, &scope));
        fits_frame(&rows)
    }
}

/// Quantities of the curve shapes (ensemble curves at κ̃ > 0): Eq. 17's median deviation, and
/// by mode the free-normal test (free), the softening dip (fixed) or its absence (prestrain).
fn curve_tests(
    ensemble: &[ObservableRow],
    curves: &[(f64, Vec<CurvePoint>)],
    mode: &str,
    scope: &str,
) -> Vec<FitRow> {
    let mut dev = Vec::new();
    let mut free = Vec::new();
    let mut dip = Vec::new();
    for (k, c) in curves.iter().filter(|(k, _)| *k > 0.0) {
        let Some(o) = ensemble.iter().find(|r| r.kappa_tilde == *k) else {
            continue;
        };
        let Some(g) = o.g.filter(|g| *g > 0.0) else {
            continue;
        };
        let col = |f: fn(&CurvePoint) -> f64| c.iter().map(f).collect::<Vec<f64>>();
        let (gamma, tau, kk) = (col(|p| p.gamma), col(|p| p.tau), col(|p| p.k));
        if let (Some(g0), Some(gc)) = (o.gamma_0, o.gamma_c)
            && let Ok(x) = fit_chi(&gamma, &tau, &kk, g, g0, gc)
        {
            dev.push(x.median_rel_dev);
        }
        if let Some(gc) = o.gamma_c
            && let Ok(x) = max_stiffening_below(&gamma, &kk, g, gc)
        {
            free.push(x);
        }
        dip.extend(softening_dip(&kk, g).ok());
    }
    let mut out = Vec::new();
    if let Some(m) = median(&dev) {
        out.push(plain(
            "stiffening_relation",
            scope,
            m,
            dev.len(),
            "median over kappa_tilde of median |K - G - chi|tau||/K, gamma_0..gamma_c",
        ));
    }
    let max = |v: &[f64]| v.iter().copied().reduce(f64::max);
    match mode {
        "free" => out.extend(max(&free).map(|m| {
            plain(
                "free_normal",
                scope,
                m,
                free.len(),
                "max over kappa_tilde of max K/G for gamma < gamma_c",
            )
        })),
        "fixed" => out.extend(max(&dip).map(|m| {
            plain(
                "softening_dip",
                scope,
                m,
                dip.len(),
                "max over kappa_tilde of 1 - min K/G before K > 2G",
            )
        })),
        "prestrain" => out.extend(max(&dip).map(|m| {
            plain(
                "softening_undulated",
                scope,
                m,
                dip.len(),
                "max over kappa_tilde of 1 - min K/G before K > 2G",
            )
        })),
        _ => {}
    }
    out
}
