//! Stage `extract`: the observables of one network family at one κ̃ and protocol
//! (docs/tables.md "observables"): one row per realization (its ±γ-symmetrized curve) and one
//! for the ensemble curve (realization = −1). Inputs: own curves, `floppy_sweeps` κ = 0 sweeps,
//! own sweeps, `rigidity` rigidity tasks. With rigidity tasks (fixed-mode protocols) every γ_c
//! reading is theirs (`analysis::curve::conic_readings`): the registered onset of extensive rigidity,
//! the first tension, and the K ≥ 1e-4 G_aff threshold as the bracket; without them
//! (free-normal and prestrained protocols) γ_c is bracketed on each κ = 0 sweep
//! (`analysis::curve::rigidity`) and that bracket is the registered γ_c.

use anyhow::{Result, bail};
use polars::prelude::DataFrame;

use crate::analysis::curve::conic_readings::{ConicReadings, conic_readings};
use crate::analysis::curve::critical::gamma_c_excess_peak;
use crate::analysis::curve::observe::observe;
use crate::analysis::curve::onset::{OnsetOptions, OnsetRule};
use crate::analysis::curve::rigidity::{GammaC, brackets_from_sweeps, ensemble_gamma_c};
use crate::analysis::ensemble::{CurvePoint, Series, ensemble_curve, mean_sem};
use crate::analysis::frames::{
    CurveKey, NetworkColumns, ObservableRow, concat, curves_from_frame, network_columns,
    observables_frame, series_from_sweeps,
};
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{ExtractParams, from_params};

pub struct Extract;

impl Stage for Extract {
    fn name(&self) -> &str {
        "extract"
    }
    fn version(&self) -> u32 {
        // 3: bracketed γ_c from the κ = 0 sweeps, γ₀ by each rule alone, the stiffening window;
        // 4: γ_c from the rigidity tasks (the bracket a column beside it).
        4
    }
    fn tidy_table(&self) -> Option<&str> {
        Some("observables")
    }
    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let p: ExtractParams = from_params("extract", ctx.params)?;
        let mut opts = OnsetOptions::default();
        if let Some(ratio) = p.settings.gamma_0_ratio {
            opts.stiffness_ratio = ratio;
        }
        let (n_floppy, n_rigidity) = (p.floppy_sweeps as usize, p.rigidity as usize);
        if inputs.len() <= 1 + n_floppy + n_rigidity {
            bail!(
                "extract {}: {} inputs, expected the curves table, {n_floppy} κ = 0 sweeps, at least one sweep and {n_rigidity} rigidity tasks",
                ctx.name,
                inputs.len(),
            );
        }
        let (key, curve) = single_curve(&inputs[0], ctx.name)?;
        let (own, rigidity) =
            inputs[1 + n_floppy..].split_at(inputs.len() - 1 - n_floppy - n_rigidity);
        let sweeps = concat(own)?;
        let conic = match rigidity.is_empty() {
            true => ConicReadings::default(),
            false => conic_readings(&concat(rigidity)?)?,
        };
        // The bracket: the rigidity tasks' threshold onset, else the κ = 0 sweeps' (the κ̃ = 0
        // extraction's own).
        let brackets = match (n_floppy, p.curve.kappa_tilde == 0.0) {
            _ if !rigidity.is_empty() => conic.threshold.clone(),
            (0, false) => Vec::new(),
            (0, true) => brackets_from_sweeps(&sweeps)?,
            _ => brackets_from_sweeps(&concat(&inputs[1..1 + n_floppy])?)?,
        };
        let nets = network_columns(&sweeps)?;
        let series: Vec<Series> = series_from_sweeps(&sweeps)?
            .into_iter()
            .flat_map(|(_, s)| s)
            .collect();
        let mut rows = Vec::new();
        for (&r, net) in &nets {
            let mine: Vec<Series> = series
                .iter()
                .filter(|s| s.realization == r)
                .cloned()
                .collect();
            let c = ensemble_curve(&mine).ok();
            let only = |all: &[(i64, GammaC)]| -> Vec<(i64, GammaC)> {
                all.iter().filter(|b| b.0 == r).copied().collect()
            };
            let readings = Readings {
                brackets: only(&brackets),
                tension: only(&conic.tension),
                rigid: only(&conic.rigid),
            };
            rows.push(row(&key, r, net, c.as_deref(), &readings, &opts));
        }
        let mean =
            |f: fn(&NetworkColumns) -> f64| mean_sem(&nets.values().map(f).collect::<Vec<f64>>()).0;
        let ensemble = NetworkColumns {
            z: mean(|n| n.z),
            l_over_lc: mean(|n| n.l_over_lc),
            l_c: mean(|n| n.l_c),
            rho_tilde: mean(|n| n.rho_tilde),
            g_aff: mean(|n| n.g_aff),
        };
        let all = Readings {
            brackets,
            tension: conic.tension,
            rigid: conic.rigid,
        };
        rows.push(row(&key, -1, &ensemble, Some(&curve), &all, &opts));
        observables_frame(&rows)
    }
}

fn single_curve(df: &DataFrame, task: &str) -> Result<(CurveKey, Vec<CurvePoint>)> {
    let mut curves = curves_from_frame(df)?;
    if curves.len() != 1 {
        bail!(
            "extract {task}: a curves input holds {} curves, expected one",
            curves.len()
        );
    }
    Ok(curves.remove(0))
}

/// The γ_c inputs of one row: its brackets (the rigidity tasks' 1e-4 G_aff onsets, else its
/// κ = 0 sweeps'), and its rigidity tasks' first tensions and onsets of extensive rigidity.
struct Readings {
    brackets: Vec<(i64, GammaC)>,
    tension: Vec<(i64, GammaC)>,
    rigid: Vec<(i64, GammaC)>,
}

/// The γ_c columns of one row: each reading's median and error, the registered one as
/// `gamma_c`, how many sweeps and tasks resolved, and why the others did not ("r1: …").
fn set_gamma_c(out: &mut ObservableRow, g: &Readings) {
    let ensemble = |all: &[(i64, GammaC)]| ensemble_gamma_c(all).map(|e| (e.gamma_c, e.error));
    let bracket = ensemble(&g.brackets);
    let tension = ensemble(&g.tension);
    let registered = match g.rigid.is_empty() {
        true => bracket,
        false => ensemble(&g.rigid),
    };
    (out.gamma_c, out.gamma_c_err) = (registered.map(|e| e.0), registered.and_then(|e| e.1));
    (out.gamma_c_tension, out.gamma_c_tension_err) =
        (tension.map(|e| e.0), tension.and_then(|e| e.1));
    (out.gamma_c_bracket, out.gamma_c_bracket_err) =
        (bracket.map(|e| e.0), bracket.and_then(|e| e.1));
    let resolved = |all: &[(i64, GammaC)]| {
        all.iter()
            .filter(|b| matches!(b.1, GammaC::Bracket(_)))
            .count() as u32
    };
    out.gamma_c_sweeps = resolved(&g.brackets);
    out.gamma_c_tasks = resolved(&g.rigid);
    let why = |all: &[(i64, GammaC)], what: &str| -> Vec<String> {
        all.iter()
            .filter_map(|(r, g)| match g {
                GammaC::Bracket(_) => None,
                GammaC::Unresolved(u) => Some(format!("r{r}{what}: {u}")),
            })
            .collect()
    };
    let mut notes = why(&g.brackets, "");
    notes.extend(why(&g.rigid, " rigidity"));
    out.gamma_c_note = notes.join("; ");
}

/// One observables row; a missing or degenerate curve gives a row of nulls (`none` rule).
fn row(
    key: &CurveKey,
    realization: i64,
    net: &NetworkColumns,
    curve: Option<&[CurvePoint]>,
    readings: &Readings,
    opts: &OnsetOptions,
) -> ObservableRow {
    let mut out = ObservableRow {
        set: key.set.clone(),
        arch: key.arch.clone(),
        kappa_tilde: key.kappa_tilde,
        mode: key.mode.clone(),
        realization,
        z: net.z,
        l_over_lc: net.l_over_lc,
        l_c: net.l_c,
        rho_tilde: net.rho_tilde,
        g_aff: net.g_aff,
        gamma_0_rule: OnsetRule::None.as_str().to_string(),
        ..ObservableRow::default()
    };
    set_gamma_c(&mut out, readings);
    let gamma_c = out.gamma_c;
    let Some(curve) = curve.filter(|c| !c.is_empty()) else {
        return out;
    };
    let resolved: Vec<&CurvePoint> = curve.iter().filter(|p| p.resolved).collect();
    let gamma: Vec<f64> = resolved.iter().map(|p| p.gamma).collect();
    let excess: Vec<f64> = resolved.iter().map(|p| p.excess_length).collect();
    out.gamma_c_alt = gamma_c_excess_peak(&gamma, &excess).ok();
    // The linear-regime energies at the smallest strain (the same strain for every κ̃ of a protocol).
    out.u_b_linear = Some(curve[0].u_bend).filter(|u| u.is_finite());
    out.u_s_linear = Some(curve[0].u_stretch).filter(|u| u.is_finite());
    let Ok(o) = observe(curve, gamma_c, opts) else {
        return out;
    };
    let finite = |x: f64| Some(x).filter(|v| v.is_finite());
    out.g = finite(o.plateau.g);
    out.gamma_0_rule = o.onset.rule.as_str().to_string();
    if let Some(at) = o.onset.at {
        out.gamma_0 = finite(at.gamma_0);
        out.sigma_0 = finite(at.sigma_0);
        out.tau_0 = finite(at.tau_0);
        out.stiffness_0 = finite(at.stiffness_0);
    }
    if let Some(at) = o.crossing {
        out.gamma_0_crossing = finite(at.gamma_0);
        out.sigma_0_crossing = finite(at.sigma_0);
        out.tau_0_crossing = finite(at.tau_0);
    }
    if let Some(at) = o.stiffness_doubling {
        out.gamma_0_k2g = finite(at.gamma_0);
        out.sigma_0_k2g = finite(at.sigma_0);
        out.tau_0_k2g = finite(at.tau_0);
        out.stiffness_0_k2g = finite(at.stiffness_0);
    }
    out.resolved_to = o.resolved_to;
    out.window_points = o.window_points.map(|n| n as u32);
    out.chi = o.chi.map(|c| c.chi).filter(|v| v.is_finite());
    out.alpha = o.alpha.map(|f| f.slope).filter(|v| v.is_finite());
    out.stiffness_sigma_exponent = o
        .stiffness_sigma_exponent
        .map(|f| f.slope)
        .filter(|v| v.is_finite());
    out
}
