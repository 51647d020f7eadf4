//! A run's errors against the reference: σ, τ, K on the shared strains and the extracted
//! G, γ₀, γ_c, χ.

use anyhow::{Context, Result};

use super::params::BenchSetting as Setting;
use super::row::BenchRow;
use crate::analysis::curve::critical::{gamma_c_excess_peak, gamma_c_rigidity};
use crate::analysis::curve::linear::linear_modulus;
use crate::analysis::curve::onset::{OnsetOptions, extract_onset};
use crate::analysis::curve::susceptibility::fit_chi;
use crate::analysis::regression::median;
use crate::sweep::SweepRow;

/// G is the plateau of K within this relative band (docs/model.md, "G").
const G_PLATEAU_TOL: f64 = 0.05;
/// γ_c of a κ = 0 case: K reaches this fraction of its maximum (docs/model.md, "γ_c").
const GAMMA_C_FRACTION: f64 = 1e-3;

/// G, γ₀, γ_c and χ of one sweep (NaN where not measurable).
#[derive(Clone, Copy, Debug)]
struct Extracted {
    g: f64,
    gamma_0: f64,
    gamma_c: f64,
    chi: f64,
}

/// The extraction of docs/model.md on one curve: G from the K plateau, γ₀ by the onset
/// rules, γ_c by the K-rigidity estimator when κ̃ = 0 and by the excess-length peak otherwise
/// (a bench case has no κ = 0 companion sweep), χ over γ₀ ≤ γ ≤ γ_c.
fn extract(rows: &[SweepRow], kappa_tilde: f64) -> Extracted {
    let col = |f: fn(&SweepRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let (gamma, sigma, tau, stiffness) = (
        col(|r| r.gamma.abs()),
        col(|r| r.sigma),
        col(|r| r.tau),
        col(|r| r.stiffness),
    );
    if kappa_tilde == 0.0 {
        let gamma_c = gamma_c_rigidity(&gamma, &stiffness, GAMMA_C_FRACTION).unwrap_or(f64::NAN);
        return Extracted {
            g: f64::NAN,
            gamma_0: f64::NAN,
            gamma_c,
            chi: f64::NAN,
        };
    }
    let g = linear_modulus(&gamma, &stiffness, G_PLATEAU_TOL).map_or(f64::NAN, |p| p.g);
    let gamma_0 = extract_onset(
        &gamma,
        &sigma,
        &tau,
        &stiffness,
        g,
        &OnsetOptions::default(),
    )
    .ok()
    .and_then(|o| o.at)
    .map_or(f64::NAN, |a| a.gamma_0);
    let gamma_c = gamma_c_excess_peak(&gamma, &col(|r| r.excess_length)).unwrap_or(f64::NAN);
    let chi = fit_chi(&gamma, &tau, &stiffness, g, gamma_0, gamma_c).map_or(f64::NAN, |s| s.chi);
    Extracted {
        g,
        gamma_0,
        gamma_c,
        chi,
    }
}

/// |x − ref| / |ref|: infinite when x is not finite but ref is, NaN when ref is 0 or not finite.
fn rel_err(x: f64, reference: f64) -> f64 {
    if !(reference.is_finite() && reference != 0.0) {
        f64::NAN
    } else if !x.is_finite() {
        f64::INFINITY
    } else {
        (x - reference).abs() / reference.abs()
    }
}

/// (max, median) of the relative errors of `f` over the strain points the run shares with
/// the reference (the run's grid nests in the reference grid).
fn curve_err(run: &[SweepRow], reference: &[SweepRow], f: fn(&SweepRow) -> f64) -> (f64, f64) {
    let errs: Vec<f64> = run
        .iter()
        .filter_map(|r| {
            reference
                .iter()
                .find(|q| (q.gamma - r.gamma).abs() <= 1e-12 * r.gamma.abs())
                .map(|q| rel_err(f(r), f(q)))
        })
        .filter(|e| !e.is_nan())
        .collect();
    (
        errs.iter().copied().fold(f64::NAN, f64::max),
        median(&errs).unwrap_or(f64::NAN),
    )
}

/// Each row's errors against the reference setting's curve and extracted values.
pub(super) fn fill_errors(
    out: &mut [BenchRow],
    curves: &[(Setting, Vec<SweepRow>)],
    reference: Setting,
    kappa_tilde: f64,
) -> Result<()> {
    let ref_rows = &curves
        .iter()
        .find(|(s, _)| *s == reference)
        .context("the reference sweep did not run")?
        .1;
    let ref_x = extract(ref_rows, kappa_tilde);
    for (s, rows) in curves {
        let (sm, sd) = curve_err(rows, ref_rows, |r| r.sigma);
        let (tm, td) = curve_err(rows, ref_rows, |r| r.tau);
        let (km, kd) = curve_err(rows, ref_rows, |r| r.stiffness);
        let x = extract(rows, kappa_tilde);
        let errors = [
            sm,
            sd,
            tm,
            td,
            km,
            kd,
            rel_err(x.g, ref_x.g),
            rel_err(x.gamma_0, ref_x.gamma_0),
            rel_err(x.gamma_c, ref_x.gamma_c),
            rel_err(x.chi, ref_x.chi),
        ];
        // Sweeps are deterministic, so the errors of repeat 0 hold for every repeat of the default.
        out.iter_mut()
            .filter(|r| r.setting == *s)
            .for_each(|r| r.errors = errors);
    }
    Ok(())
}
