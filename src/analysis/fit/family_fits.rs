//! The fits within one network family (one set × protocol, over its κ̃): σ ∼ γ, −τ ∼ γ²,
//! G ∼ κ̃ on both branches, σ₀ ∝ κ̃ and σ₀/(−τ₀), γ₀ at the largest κ̃, K ∼ σ^{1/2},
//! U_b ∼ κ̃ and U_s ∼ κ̃², γ_c, α per κ̃, and the curve-shape tests (docs/tables.md "fits";
//! quantities named by their claim id where there is one).
//!
//! Values come from the ensemble rows (realization −1) and ensemble curves, as in the paper.
//! Errors: where the quantity is a function of observables, the bootstrap over realizations of
//! the same function of the realization-averaged observables per κ̃; curve-shape quantities
//! give the least-squares standard error or none (NaN = not estimated). The branches of G(κ̃)
//! are those of docs/claims.md (`branches::crossover_branch`).

use std::collections::BTreeMap;

use crate::analysis::curve::branches::{Side, branch_slope, crossover_branch};
use crate::analysis::curve::exponents::energy_kappa_slopes;
use crate::analysis::curve::linear::{max_stiffening_below, softening_dip};
use crate::analysis::curve::observe::observe;
use crate::analysis::curve::onset::OnsetOptions;
use crate::analysis::curve::susceptibility::fit_chi;
use crate::analysis::ensemble::CurvePoint;
use crate::analysis::ensemble::bootstrap::{MIN_REALIZATIONS_FOR_ERROR, bootstrap};
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::fit::fit_rows::{plain, slope_row};
use crate::analysis::fit::onset_fit::onset_stress_scaling;
use crate::analysis::frames::{FitRow, ObservableRow};
use crate::analysis::regression::median;

/// Every fit of one family: its observables rows (ensemble and per realization) and its
/// ensemble curves by κ̃, under `scope` (`set/protocol`) and boundary `mode`.
pub fn family_fits(
    observables: Vec<ObservableRow>,
    mut curves: Vec<(f64, Vec<CurvePoint>)>,
    mode: &str,
    scope: &str,
    s: &FitOptions,
) -> Vec<FitRow> {
    curves.sort_by(|a, b| a.0.total_cmp(&b.0));
    let fam = Family::new(observables);
    let mut rows = small_strain_rows(&curves, scope);
    rows.extend(modulus_rows(&fam, scope, s));
    rows.extend(bend_branch_rows(&fam, scope, s));
    rows.extend(large_strain_rows(&fam, scope, s));
    rows.extend(gamma_c_rows(&fam, scope, s));
    rows.extend(curve_tests(&fam.ensemble, &curves, mode, scope));
    rows
}

/// σ ∼ γ and −τ ∼ γ² on the ensemble curve of the smallest κ̃ > 0 (Fig. 2a).
fn small_strain_rows(curves: &[(f64, Vec<CurvePoint>)], scope: &str) -> Vec<FitRow> {
    let Some((kappa_tilde, c)) = curves.iter().find(|(kappa_tilde, _)| *kappa_tilde > 0.0) else {
        return Vec::new();
    };
    let Some((fs, ft)) = observe(c, None, &OnsetOptions::default())
        .ok()
        .and_then(|o| o.small_strain)
    else {
        return Vec::new();
    };
    let m = format!(
        "log-log OLS over the G plateau of the ensemble curve at kappa_tilde = {kappa_tilde}"
    );
    vec![
        slope_row("sigma_gamma", scope, &fs, &m),
        slope_row("tau_gamma2", scope, &ft, &m),
    ]
}

/// G ∼ κ̃ on the bend branch and ∼ κ̃⁰ on the stretch branch (Fig. 1a inset), the branches a
/// decade either side of the crossover κ̃× (docs/claims.md).
fn modulus_rows(fam: &Family, scope: &str, s: &FitOptions) -> Vec<FitRow> {
    let slope = |side: Side| {
        move |rows: &[ObservableRow]| {
            let (kappa_tilde, g) = column(rows, |r| r.kappa_tilde > 0.0, |r| r.g);
            // two κ̃ (a slope), not the claims' 3 or 4: these rows are not scored
            branch_slope(&kappa_tilde, &g, side, 2)
                .ok()
                .map(|f| f.slope)
        }
    };
    let mut rows = Vec::new();
    rows.extend(fam.estimate(
        s,
        "g_kappa_bend",
        scope,
        "slope of ln G vs ln kappa_tilde, kappa_tilde <= kappa_x/10",
        slope(Side::Bend),
    ));
    rows.extend(fam.estimate(
        s,
        "g_kappa_stretch",
        scope,
        "slope of ln G vs ln kappa_tilde, kappa_tilde >= 10 kappa_x",
        slope(Side::Stretch),
    ));
    rows
}

/// On the bend branch (κ̃ ≤ `kappa_tilde_max`): σ₀ ∝ κ̃ and σ₀/(−τ₀) (Fig. 2a inset), U_b ∼ κ̃
/// and U_s ∼ κ̃² at the smallest strain (Eqs. 14–15).
fn bend_branch_rows(fam: &Family, scope: &str, s: &FitOptions) -> Vec<FitRow> {
    let kappa_tilde_max = s.kappa_tilde_max;
    let onset = |rows: &[ObservableRow]| {
        let [kappa_tilde, s0, t0] = bend_pairs(rows, kappa_tilde_max, |r| r.sigma_0, |r| r.tau_0);
        onset_stress_scaling(&kappa_tilde, &s0, &t0).ok()
    };
    let energy = |rows: &[ObservableRow]| {
        let [kappa_tilde, ub, us] =
            bend_pairs(rows, kappa_tilde_max, |r| r.u_b_linear, |r| r.u_s_linear);
        energy_kappa_slopes(&kappa_tilde, &ub, &us).ok()
    };
    type Stat<'a> = &'a dyn Fn(&[ObservableRow]) -> Option<f64>;
    let stats: [(&str, &str, Stat); 4] = [
        (
            "onset_stress_kappa",
            "slope of ln sigma_0 vs ln kappa_tilde",
            &|r| onset(r).map(|o| o.0.slope),
        ),
        (
            "onset_stress_ratio",
            "median sigma_0/(-tau_0) over kappa_tilde",
            &|r| onset(r).map(|o| o.1),
        ),
        (
            "u_b_kappa",
            "slope of ln U_b vs ln kappa_tilde at the smallest strain",
            &|r| energy(r).map(|e| e.0.slope),
        ),
        (
            "u_s_kappa",
            "slope of ln U_s vs ln kappa_tilde at the smallest strain",
            &|r| energy(r).map(|e| e.1.slope),
        ),
    ];
    stats
        .iter()
        .filter_map(|(q, method, stat)| fam.estimate(s, q, scope, method, stat))
        .collect()
}

/// γ₀ at the largest κ̃ (rigid fibers), K ∼ σ^{1/2} beyond 3 γ_c, and α per κ̃.
fn large_strain_rows(fam: &Family, scope: &str, s: &FitOptions) -> Vec<FitRow> {
    let mut rows = Vec::new();
    rows.extend(fam.estimate(
        s,
        "gamma0_rigid",
        scope,
        "gamma_0 at the largest kappa_tilde",
        |r| r.last().and_then(|r| r.gamma_0),
    ));
    rows.extend(fam.estimate(
        s,
        "stiffness_sigma_half",
        scope,
        "median over kappa_tilde of the K vs sigma exponent, gamma >= 3 gamma_c",
        |r| {
            median(
                &r.iter()
                    .filter_map(|r| r.stiffness_sigma_exponent)
                    .collect::<Vec<f64>>(),
            )
        },
    ));
    for e in fam.ensemble.iter().filter(|r| r.alpha.is_some()) {
        let kappa_tilde = e.kappa_tilde;
        rows.extend(fam.estimate(
            s,
            "alpha",
            &format!("{scope}/k{kappa_tilde}"),
            "exponent of K vs sigma, gamma_0 <= gamma <= gamma_c",
            |r| {
                r.iter()
                    .find(|r| r.kappa_tilde == kappa_tilde)
                    .and_then(|r| r.alpha)
            },
        ));
    }
    rows
}

/// γ_c, the registered reading of the extraction (its error only from ≥ 5 realizations), and
/// the excess-length peak at the smallest κ̃.
fn gamma_c_rows(fam: &Family, scope: &str, s: &FitOptions) -> Vec<FitRow> {
    let mut rows = Vec::new();
    if let Some(e) = fam.ensemble.iter().find(|r| r.gamma_c.is_some()) {
        let gc = e.gamma_c.expect("found with gamma_c");
        let method = format!(
            "median of the onsets of extensive rigidity over the rigidity tasks ({} resolved; the K bracket of the kappa = 0 sweeps where the protocol has no rigidity tasks, {} resolved){}",
            e.gamma_c_tasks,
            e.gamma_c_sweeps,
            if e.gamma_c_note.is_empty() {
                String::new()
            } else {
                format!("; {}", e.gamma_c_note)
            }
        );
        rows.push(FitRow {
            stderr: e.gamma_c_err.unwrap_or(f64::NAN),
            ..plain("gamma_c", scope, gc, fam.by_realization.len(), &method)
        });
    }
    rows.extend(fam.estimate(
        s,
        "gamma_c_alt",
        scope,
        "peak of excess length / gamma^2 at the smallest kappa_tilde",
        |r| r.first().and_then(|r| r.gamma_c_alt),
    ));
    rows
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
                    stiffness_0: m(|r| r.stiffness_0),
                    gamma_c: m(|r| r.gamma_c),
                    gamma_c_alt: m(|r| r.gamma_c_alt),
                    chi: m(|r| r.chi),
                    alpha: m(|r| r.alpha),
                    stiffness_sigma_exponent: m(|r| r.stiffness_sigma_exponent),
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
        let boot = (n >= MIN_REALIZATIONS_FOR_ERROR && s.resamples >= 2)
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
                &format!(
                    "{method}; error not estimated ({n} < {MIN_REALIZATIONS_FOR_ERROR} realizations)"
                ),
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
/// (κ̃ ≤ `kappa_tilde_max` on the bend branch κ̃ ≤ κ̃×/10 of G) where both a and b are measured.
fn bend_pairs(
    rows: &[ObservableRow],
    kappa_tilde_max: f64,
    a: fn(&ObservableRow) -> Option<f64>,
    b: fn(&ObservableRow) -> Option<f64>,
) -> [Vec<f64>; 3] {
    let kappa_tilde: Vec<f64> = rows.iter().map(|r| r.kappa_tilde).collect();
    let g: Vec<f64> = rows.iter().map(|r| r.g.unwrap_or(f64::NAN)).collect();
    let (_, bend) = crossover_branch(&kappa_tilde, &g, Side::Bend);
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for r in bend
        .iter()
        .map(|&i| &rows[i])
        .filter(|r| r.kappa_tilde <= kappa_tilde_max)
    {
        if let (Some(x), Some(y)) = (a(r), b(r)) {
            out[0].push(r.kappa_tilde);
            out[1].push(x);
            out[2].push(y);
        }
    }
    out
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
    for (kappa_tilde, c) in curves.iter().filter(|(kappa_tilde, _)| *kappa_tilde > 0.0) {
        let Some(o) = ensemble.iter().find(|r| r.kappa_tilde == *kappa_tilde) else {
            continue;
        };
        let Some(g) = o.g.filter(|g| *g > 0.0) else {
            continue;
        };
        let col = |f: fn(&CurvePoint) -> f64| c.iter().map(f).collect::<Vec<f64>>();
        let (gamma, tau, stiffness) = (col(|p| p.gamma), col(|p| p.tau), col(|p| p.stiffness));
        if let (Some(g0), Some(gc)) = (o.gamma_0, o.gamma_c)
            && let Ok(x) = fit_chi(&gamma, &tau, &stiffness, g, g0, gc)
        {
            dev.push(x.median_rel_dev);
        }
        if let Some(gc) = o.gamma_c
            && let Ok(x) = max_stiffening_below(&gamma, &stiffness, g, gc)
        {
            free.push(x);
        }
        dip.extend(softening_dip(&stiffness, g).ok());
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

#[cfg(test)]
mod tests {
    use super::*;

    fn options() -> FitOptions {
        FitOptions {
            resamples: 50,
            seed: 1,
            kappa_tilde_max: f64::INFINITY,
        }
    }

    /// A family with G(κ̃) given per κ̃ (ensemble and two identical realizations).
    fn family(g: impl Fn(f64) -> f64) -> Vec<ObservableRow> {
        family_of(g, 2)
    }

    /// The fits of a fixed-boundary family whose G(κ̃) is `g`.
    fn fits_of(g: impl Fn(f64) -> f64) -> Vec<FitRow> {
        family_fits(family(g), Vec::new(), "fixed", "a/f", &options())
    }

    /// The same with `n` realizations, realization r's G scaled by 1 + r/100.
    fn family_of(g: impl Fn(f64) -> f64, n: i64) -> Vec<ObservableRow> {
        let kappa_tilde: Vec<f64> = (0..13).map(|i| 1e-6 * 10f64.powf(i as f64 / 2.0)).collect();
        (-1..n)
            .flat_map(|r| {
                kappa_tilde
                    .iter()
                    .map(move |&kappa_tilde| (r, kappa_tilde))
                    .collect::<Vec<_>>()
            })
            .map(|(r, kappa_tilde)| ObservableRow {
                set: "a".into(),
                arch: "triangular".into(),
                mode: "fixed".into(),
                realization: r,
                kappa_tilde,
                g: Some(g(kappa_tilde) * (1.0 + r.max(0) as f64 / 100.0)),
                // Eqs. 14–15 on the bend branch (κ̃ ≤ 1e-4 here), flat beyond it.
                u_b_linear: Some(3.0 * kappa_tilde.min(1e-4)),
                u_s_linear: Some(50.0 * kappa_tilde.min(1e-4).powi(2)),
                ..ObservableRow::default()
            })
            .collect()
    }

    fn value(rows: &[FitRow], q: &str) -> f64 {
        rows.iter()
            .find(|r| r.quantity == q)
            .map_or(f64::NAN, |r| r.value)
    }

    #[test]
    fn modulus_branches_of_a_crossover_and_of_a_power_law() {
        let cross = fits_of(|kappa_tilde| kappa_tilde / (kappa_tilde + 1e-3));
        assert!((value(&cross, "g_kappa_bend") - 1.0).abs() < 0.02);
        assert!(value(&cross, "g_kappa_stretch").abs() < 0.05);
        // G ∼ κ̃^0.5 everywhere: the bend-branch slope is 0.5, not a pass for G ∼ κ̃.
        let half = fits_of(|kappa_tilde| kappa_tilde.sqrt());
        assert!((value(&half, "g_kappa_bend") - 0.5).abs() < 1e-9);
    }

    #[test]
    fn energy_slopes_use_the_bend_branch_only() {
        let rows = fits_of(|kappa_tilde| kappa_tilde / (kappa_tilde + 1e-3));
        // κ̃× = 1e-3: U_b = 3κ̃ and U_s = 50κ̃² hold on κ̃ ≤ 1e-4 only, so any κ̃ beyond the
        // bend branch would pull the slopes below 1 and 2.
        assert!((value(&rows, "u_b_kappa") - 1.0).abs() < 1e-9);
        assert!((value(&rows, "u_s_kappa") - 2.0).abs() < 1e-9);
        let n = rows.iter().find(|r| r.quantity == "u_b_kappa").map(|r| r.n);
        assert_eq!(n, Some(2), "two realizations");
    }

    #[test]
    fn errors_only_from_five_realizations() {
        let s = options();
        let g = |kappa_tilde: f64| kappa_tilde / (kappa_tilde + 1e-3);
        let stderr = |rows: &[FitRow]| {
            rows.iter()
                .find(|r| r.quantity == "g_kappa_bend")
                .map(|r| r.stderr)
                .unwrap()
        };
        let four = family_fits(family_of(g, 4), Vec::new(), "fixed", "a/f", &s);
        assert!(stderr(&four).is_nan(), "4 realizations: no error");
        let five = family_fits(family_of(g, 5), Vec::new(), "fixed", "a/f", &s);
        assert!(
            stderr(&five).is_finite(),
            "5 realizations: a bootstrap error"
        );
    }
}
