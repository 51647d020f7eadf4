//! A row of the `speed_vs_error` table (docs/tables.md) and the table of rows.

use anyhow::Result;
use polars::prelude::{Column, DataFrame};

use super::params::BenchSetting as Setting;
use crate::io::schema::{SPEED_ERRORS, col};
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
    /// The columns `schema::SPEED_ERRORS`, in order.
    pub(super) errors: [f64; 10],
    pub(super) scaling_exponent: f64,
    pub(super) scaling_exponent_se: f64,
}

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
            col::SERIES.into(),
            rows.iter().map(|r| r.series).collect::<Vec<&str>>(),
        ),
        Column::new(col::SET.into(), vec![set; n]),
        Column::new(col::ARCH.into(), vec![arch; n]),
        u(col::N_NODES, &|r| r.n_nodes),
        f(col::KAPPA_TILDE, &|r| r.kappa_tilde),
        Column::new(
            col::SOLVER.into(),
            rows.iter()
                .map(|r| r.setting.solver.to_string())
                .collect::<Vec<String>>(),
        ),
        f(col::TOL, &|r| r.setting.tol),
        u(col::PER_DECADE, &|r| u64::from(r.setting.per_decade)),
        b(col::REFINE, &|r| r.setting.refine),
        Column::new(
            col::REPEAT.into(),
            rows.iter().map(|r| r.repeat).collect::<Vec<i64>>(),
        ),
        b(col::IS_REFERENCE, &|r| r.is_reference),
        b(col::IS_DEFAULT, &|r| r.is_default),
        Column::new(
            col::NOTE.into(),
            rows.iter().map(|r| r.note.as_str()).collect::<Vec<&str>>(),
        ),
        f(col::WALL_TIME_RATIO, &|r| r.wall_time_ratio),
        f(col::WALL_TIME_S, &|r| r.wall_time_s),
        u(col::ITERATIONS, &|r| r.iterations),
        u(col::GRAD_EVALS, &|r| r.grad_evals),
        u(col::LINEAR_SOLVES, &|r| r.linear_solves),
        u(col::STEPS, &|r| r.steps),
        u(col::N_UNCONVERGED, &|r| r.n_unconverged),
        f(col::COST_PER_STEP_S, &|r| r.cost_per_step_s()),
    ];
    for (i, name) in SPEED_ERRORS.iter().enumerate() {
        cols.push(f(name, &|r| r.errors[i]));
    }
    cols.push(f(col::SCALING_EXPONENT, &|r| r.scaling_exponent));
    cols.push(f(col::SCALING_EXPONENT_SE, &|r| r.scaling_exponent_se));
    Ok(DataFrame::new(n, cols)?)
}
