//! Stage `bench`: the speed-against-error report (issue 7, method in docs/speed.md, columns in
//! docs/tables.md "speed_vs_error"). A `case` task sweeps one network at one κ̃ with every
//! solver setting and compares σ, τ, K on the shared strain points and the extracted G, γ₀,
//! γ_c, χ with the reference (the tightest Newton solve on the densest grid). A `scaling` task
//! times the default setting on one network family at several sizes. Wall times are measured,
//! so this is the one table of the pipeline that is not deterministic.

use std::time::Instant;

use anyhow::{Context, Result};
use polars::prelude::{Column, DataFrame, DataType};

use super::network_task::load;
use crate::analysis::critical::{gamma_c_excess_peak, gamma_c_rigidity};
use crate::analysis::linear::linear_modulus;
use crate::analysis::onset::{OnsetOptions, extract_onset};
use crate::analysis::regression::{median, power_law};
use crate::analysis::susceptibility::fit_chi;
use crate::mechanics::Material;
use crate::minimize::Status;
use crate::network::graph::Network;
use crate::network::{NetworkSpec, generate};
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{
    BenchCase, BenchCommon, BenchParams, BenchScaling, BenchSetting as Setting, from_params,
};
use crate::sweep::{Mode, Solver, StrainGrid, SweepProtocol, SweepRow, run_sweep};

pub struct Bench;

/// G is the plateau of K within this relative band (docs/model.md, "G").
const G_PLATEAU_TOL: f64 = 0.05;
/// γ_c of a κ = 0 case: K reaches this fraction of its maximum (docs/model.md, "γ_c").
const GAMMA_C_FRACTION: f64 = 1e-3;

/// Every setting of a case, each once: the default first, then Newton on tols × per_decade ×
/// refine, L-BFGS and FIRE on tols at the default's grid without refinement (grid density and
/// refinement shape the strain path, not the minimizer: measured with Newton alone), and the
/// reference.
fn settings_of(
    solvers: &[Solver],
    tols: &[f64],
    per_decade: &[u32],
    refine: &[bool],
    default: Setting,
    reference: Setting,
) -> Vec<Setting> {
    let mut out = vec![default];
    for &solver in solvers {
        let (grids, refines) = if solver.is_newton() {
            (per_decade, refine)
        } else {
            (&[default.per_decade][..], &[false][..])
        };
        for &tol in tols {
            for &per_decade in grids {
                for &refine in refines {
                    out.push(Setting {
                        solver,
                        tol,
                        per_decade,
                        refine,
                    });
                }
            }
        }
    }
    out.push(reference);
    let mut unique: Vec<Setting> = Vec::new();
    out.into_iter().for_each(|s| {
        if !unique.contains(&s) {
            unique.push(s)
        }
    });
    unique
}

/// The fixed parts of every bench sweep: strain range, boundary mode, κ, iteration cap.
struct Sweeps {
    gamma_min: f64,
    gamma_max: f64,
    mode: Mode,
    eps0: f64,
    kappa: f64,
    max_iter: usize,
}

impl Sweeps {
    fn of(p: &BenchCommon, kappa: f64) -> Self {
        Sweeps {
            gamma_min: p.gamma_min,
            gamma_max: p.gamma_max,
            mode: p.mode,
            eps0: p.eps0,
            kappa,
            max_iter: p.max_iter as usize,
        }
    }

    fn gammas(&self, s: &Setting) -> Vec<f64> {
        let grid = StrainGrid {
            gamma_min: self.gamma_min,
            gamma_max: self.gamma_max,
            per_decade: s.per_decade,
        };
        grid.steps()
    }

    /// Sweep `net` with setting `s` over `gammas`, starting no step after `limit_s` seconds; the
    /// rows and the wall time of the whole sweep.
    fn run(
        &self,
        net: &Network,
        s: &Setting,
        gammas: Vec<f64>,
        limit_s: Option<f64>,
    ) -> Result<(Vec<SweepRow>, f64)> {
        let mut pr = SweepProtocol::new(Material::new(1.0, self.kappa)?, gammas);
        pr.mode = self.mode;
        pr.eps0 = self.eps0;
        pr.solver = s.solver;
        pr.tol = s.tol;
        pr.max_iter = self.max_iter;
        pr.refine = s.refine;
        let clock = Instant::now();
        pr.deadline = limit_s.map(|t| clock + std::time::Duration::from_secs_f64(t));
        let rows = run_sweep(net, &pr, &mut |_, _| {})?;
        Ok((rows, clock.elapsed().as_secs_f64()))
    }
}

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
    let (gamma, sigma, tau, k) = (
        col(|r| r.gamma.abs()),
        col(|r| r.sigma),
        col(|r| r.tau),
        col(|r| r.stiffness),
    );
    if kappa_tilde == 0.0 {
        let gamma_c = gamma_c_rigidity(&gamma, &k, GAMMA_C_FRACTION).unwrap_or(f64::NAN);
        return Extracted {
            g: f64::NAN,
            gamma_0: f64::NAN,
            gamma_c,
            chi: f64::NAN,
        };
    }
    let g = linear_modulus(&gamma, &k, G_PLATEAU_TOL).map_or(f64::NAN, |p| p.g);
    let gamma_0 = extract_onset(&gamma, &sigma, &tau, &k, g, &OnsetOptions::default())
        .ok()
        .and_then(|o| o.at)
        .map_or(f64::NAN, |a| a.gamma_0);
    let gamma_c = gamma_c_excess_peak(&gamma, &col(|r| r.excess_length)).unwrap_or(f64::NAN);
    let chi = fit_chi(&gamma, &tau, &k, g, gamma_0, gamma_c).map_or(f64::NAN, |s| s.chi);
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

/// One row of `speed_vs_error` (docs/tables.md).
#[derive(Clone, Debug)]
struct BenchRow {
    series: &'static str,
    n_nodes: u64,
    kappa_tilde: f64,
    setting: Setting,
    repeat: i64,
    is_reference: bool,
    is_default: bool,
    note: String,
    wall_time_ratio: f64,
    wall_time_s: f64,
    iterations: u64,
    grad_evals: u64,
    linear_solves: u64,
    steps: u64,
    n_unconverged: u64,
    /// err_sigma_max, err_sigma_median, err_tau_max, err_tau_median, err_k_max, err_k_median,
    /// err_g, err_gamma_0, err_gamma_c, err_chi.
    errors: [f64; 10],
    scaling_exponent: f64,
    scaling_exponent_se: f64,
}

const ERROR_COLUMNS: [&str; 10] = [
    "err_sigma_max",
    "err_sigma_median",
    "err_tau_max",
    "err_tau_median",
    "err_k_max",
    "err_k_median",
    "err_g",
    "err_gamma_0",
    "err_gamma_c",
    "err_chi",
];

impl BenchRow {
    /// A row of costs for a finished sweep; errors NaN until compared.
    fn measured(
        series: &'static str,
        n_nodes: u64,
        kappa_tilde: f64,
        setting: Setting,
        repeat: i64,
        rows: &[SweepRow],
        wall: f64,
    ) -> Self {
        let sum = |f: fn(&SweepRow) -> usize| rows.iter().map(f).sum::<usize>() as u64;
        BenchRow {
            series,
            n_nodes,
            kappa_tilde,
            setting,
            repeat,
            is_reference: false,
            is_default: false,
            note: String::new(),
            wall_time_ratio: f64::NAN,
            wall_time_s: wall,
            iterations: sum(|r| r.iterations),
            grad_evals: sum(|r| r.grad_evals),
            linear_solves: sum(|r| r.linear_solves),
            steps: rows.len() as u64,
            n_unconverged: rows
                .iter()
                .filter(|r| r.status != Status::Converged)
                .count() as u64,
            errors: [f64::NAN; 10],
            scaling_exponent: f64::NAN,
            scaling_exponent_se: f64::NAN,
        }
    }

    fn cost_per_step_s(&self) -> f64 {
        if self.steps > 0 {
            self.wall_time_s / self.steps as f64
        } else {
            f64::NAN
        }
    }
}

fn to_dataframe(rows: &[BenchRow], set: &str, arch: &str) -> Result<DataFrame> {
    let n = rows.len();
    let f = |name: &str, g: &dyn Fn(&BenchRow) -> f64| {
        Column::new(name.into(), rows.iter().map(g).collect::<Vec<f64>>())
    };
    let u = |name: &str, g: &dyn Fn(&BenchRow) -> u64| {
        Column::new(name.into(), rows.iter().map(g).collect::<Vec<u64>>())
    };
    let b = |name: &str, g: &dyn Fn(&BenchRow) -> bool| {
        Column::new(name.into(), rows.iter().map(g).collect::<Vec<bool>>())
    };
    let mut cols = vec![
        Column::new(
            "series".into(),
            rows.iter().map(|r| r.series).collect::<Vec<&str>>(),
        ),
        Column::new("set".into(), vec![set; n]),
        Column::new("arch".into(), vec![arch; n]),
        u("n_nodes", &|r| r.n_nodes),
        f("kappa_tilde", &|r| r.kappa_tilde),
        Column::new(
            "solver".into(),
            rows.iter()
                .map(|r| r.setting.solver.to_string())
                .collect::<Vec<String>>(),
        ),
        f("tol", &|r| r.setting.tol),
        u("per_decade", &|r| u64::from(r.setting.per_decade)),
        b("refine", &|r| r.setting.refine),
        Column::new(
            "repeat".into(),
            rows.iter().map(|r| r.repeat).collect::<Vec<i64>>(),
        ),
        b("is_reference", &|r| r.is_reference),
        b("is_default", &|r| r.is_default),
        Column::new(
            "note".into(),
            rows.iter().map(|r| r.note.as_str()).collect::<Vec<&str>>(),
        ),
        f("wall_time_ratio", &|r| r.wall_time_ratio),
        f("wall_time_s", &|r| r.wall_time_s),
        u("iterations", &|r| r.iterations),
        u("grad_evals", &|r| r.grad_evals),
        u("linear_solves", &|r| r.linear_solves),
        u("steps", &|r| r.steps),
        u("n_unconverged", &|r| r.n_unconverged),
        f("cost_per_step_s", &|r| r.cost_per_step_s()),
    ];
    for (i, name) in ERROR_COLUMNS.iter().enumerate() {
        cols.push(f(name, &|r| r.errors[i]));
    }
    cols.push(f("scaling_exponent", &|r| r.scaling_exponent));
    cols.push(f("scaling_exponent_se", &|r| r.scaling_exponent_se));
    Ok(DataFrame::new(n, cols)?)
}

/// A case task: every setting on one network at one κ̃, `samples` repeats, default first.
fn run_case(ctx: &TaskCtx, inputs: &[DataFrame], p: &BenchCase) -> Result<DataFrame> {
    let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
    let n_nodes = inputs[0]
        .column("n_nodes")?
        .cast(&DataType::UInt64)?
        .u64()?
        .get(0)
        .unwrap_or(0);
    let kappa_tilde = p.kappa_tilde;
    let sweeps = Sweeps::of(&p.common, info.arch.kappa(kappa_tilde, info.l_c));
    let (default, reference) = (p.common.default, p.reference);
    let settings = settings_of(
        &p.solvers,
        &p.tols,
        &p.per_decade,
        &p.refine,
        default,
        reference,
    );
    let skipped = skipped_settings(&sweeps, &net, &settings, p.common.step_budget_s)?;
    let note_of = |s: &Setting| skipped.iter().find(|(t, _)| t == s).map(|(_, n)| n.clone());
    let case_row = |s: &Setting, repeat: i64, rows: &[SweepRow], wall: f64| {
        let mut r = BenchRow::measured("case", n_nodes, kappa_tilde, *s, repeat, rows, wall);
        r.is_default = *s == default;
        r.is_reference = *s == reference;
        r
    };
    // An untimed warm-up (caches, allocator, symbolic analyses), then the default `samples`
    // times: its spread is the noise floor of every ratio; the baseline is its median.
    sweeps.run(&net, &default, sweeps.gammas(&default), None)?;
    let mut out = Vec::new();
    let mut curves: Vec<(Setting, Vec<SweepRow>)> = Vec::new();
    let mut default_walls = Vec::new();
    for repeat in 0..p.common.samples {
        let (rows, wall) = sweeps.run(&net, &default, sweeps.gammas(&default), None)?;
        default_walls.push(wall);
        out.push(case_row(&default, repeat, &rows, wall));
        if repeat == 0 {
            curves.push((default, rows));
        }
    }
    let default_wall = median(&default_walls).unwrap_or(f64::NAN);
    let cap = p.common.max_cost_ratio;
    for s in settings.iter().filter(|s| **s != default) {
        let row = match note_of(s) {
            Some(note) => BenchRow {
                note,
                ..case_row(s, 0, &[], f64::NAN)
            },
            None => {
                // Every setting but the reference stops starting steps at cap × the default.
                let limit = (*s != reference).then_some(cap * default_wall);
                let gammas = sweeps.gammas(s);
                let (rows, wall) = sweeps.run(&net, s, gammas.clone(), limit)?;
                let mut r = case_row(s, 0, &rows, wall);
                if rows.len() < gammas.len() {
                    r.note = format!(
                        "aborted after {} of {} strain steps: wall time > max_cost_ratio = {cap} × the default's",
                        rows.len(),
                        gammas.len()
                    );
                } else {
                    curves.push((*s, rows));
                }
                r
            }
        };
        out.push(row);
    }
    out.iter_mut()
        .for_each(|r| r.wall_time_ratio = r.wall_time_s / default_wall);
    fill_errors(&mut out, &curves, reference, kappa_tilde)?;
    to_dataframe(&out, &info.set, info.arch.as_str())
}

/// FIRE/L-BFGS probe: the first strain step alone; slower than `budget` ⇒ skipped, with why.
fn skipped_settings(
    sweeps: &Sweeps,
    net: &Network,
    settings: &[Setting],
    budget: f64,
) -> Result<Vec<(Setting, String)>> {
    let mut skipped = Vec::new();
    for s in settings.iter().filter(|s| !s.solver.is_newton()) {
        let (_, wall) = sweeps.run(net, s, vec![sweeps.gamma_min], None)?;
        if wall > budget {
            skipped.push((
                *s,
                format!(
                    "skipped: the first strain step took {wall:.3} s > step_budget_s = {budget} s"
                ),
            ));
        }
    }
    Ok(skipped)
}

/// Each row's errors against the reference setting's curve and extracted values.
fn fill_errors(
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

/// A scaling task: the default setting at each size, `samples` repeats, and the log–log OLS
/// exponent of cost per strain step against the number of nodes.
fn run_scaling(p: &BenchScaling) -> Result<DataFrame> {
    let (set, kappa_tilde, default) = (p.set.as_str(), p.kappa_tilde, p.common.default);
    let mut out = Vec::new();
    for &size in &p.sizes {
        let spec = NetworkSpec {
            arch: p.arch.at_size(size),
            target: p.target,
        };
        let g = generate(&spec, p.seed)
            .map_err(|e| anyhow::anyhow!("scaling network `{set}` at size {size}: {e}"))?;
        let sweeps = Sweeps::of(&p.common, p.arch.kappa(kappa_tilde, g.stats.l_c));
        for repeat in 0..p.common.samples {
            let (rows, wall) = sweeps.run(&g.network, &default, sweeps.gammas(&default), None)?;
            let mut r = BenchRow::measured(
                "scaling",
                g.stats.n_nodes as u64,
                kappa_tilde,
                default,
                repeat,
                &rows,
                wall,
            );
            r.is_default = true;
            out.push(r);
        }
    }
    let n: Vec<f64> = out.iter().map(|r| r.n_nodes as f64).collect();
    let c: Vec<f64> = out.iter().map(BenchRow::cost_per_step_s).collect();
    let (e, se) = power_law("cost_per_step_s", &n, &c)
        .map_or((f64::NAN, f64::NAN), |f| (f.slope, f.slope_se));
    out.iter_mut()
        .for_each(|r| (r.scaling_exponent, r.scaling_exponent_se) = (e, se));
    to_dataframe(&out, set, p.arch.as_str())
}

impl Stage for Bench {
    fn name(&self) -> &str {
        "bench"
    }

    fn version(&self) -> u32 {
        3
    }

    fn tidy_table(&self) -> Option<&str> {
        Some("speed_vs_error")
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        match from_params("bench", ctx.params)? {
            BenchParams::Case(p) => run_case(ctx, inputs, &p),
            BenchParams::Scaling(p) => run_scaling(&p),
        }
    }
}
