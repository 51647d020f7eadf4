//! A row of the `speed_vs_error` table (docs/tables.md) and the table of rows.

use anyhow::Result;
use polars::prelude::{Column, DataFrame};

use super::params::BenchSetting as Setting;
use crate::minimize::Status;
use crate::sweep::SweepRow;

/// One row of `speed_vs_error` (docs/tables.md).
#[derive(Clone, Debug)]
pub struct BenchRow {
    pub(super) series: &'static str,
    pub(super) n_nodes: u64,
    pub(super) kappa_tilde: f64,
    pub(super) setting: Setting,
    pub(super) repeat: i64,
    pub(super) is_reference: bool,
    pub(super) is_default: bool,
    pub(super) note: String,
    pub(super) wall_time_ratio: f64,
    pub(super) wall_time_s: f64,
    pub(super) iterations: u64,
    pub(super) grad_evals: u64,
    pub(super) linear_solves: u64,
    pub(super) steps: u64,
    pub(super) n_unconverged: u64,
    /// err_sigma_max, err_sigma_median, err_tau_max, err_tau_median, err_k_max, err_k_median,
    /// err_g, err_gamma_0, err_gamma_c, err_chi.
    pub(super) errors: [f64; 10],
    pub(super) scaling_exponent: f64,
    pub(super) scaling_exponent_se: f64,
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
    pub(super) fn measured(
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

    pub(super) fn cost_per_step_s(&self) -> f64 {
        if self.steps > 0 {
            self.wall_time_s / self.steps as f64
        } else {
            f64::NAN
        }
    }
}

/// The `speed_vs_error` table of `rows`, all of network set `set` and architecture `arch`.
pub fn rows_to_dataframe(rows: &[BenchRow], set: &str, arch: &str) -> Result<DataFrame> {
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
