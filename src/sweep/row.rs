//! One recorded strain step, the finite-difference modulus between steps, and the rows as a
//! polars DataFrame (columns of `results/sweeps.parquet`, docs/tables.md).

use crate::io::schema::col;
use polars::prelude::{Column, DataFrame, PolarsResult};

use super::protocol::SweepProtocol;
use super::timing::StepTiming;
use crate::minimize::Status;

/// The relaxed state at one recorded strain (units of docs/model.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepRow {
    /// Applied shear strain, signed: `direction · γ`.
    pub gamma: f64,
    /// Normal strain ε of the box.
    pub eps: f64,
    /// U = E/V and its stretching and bending parts.
    pub energy_density: f64,
    pub u_stretch: f64,
    pub u_bend: f64,
    /// σ = (1/V) ∂E/∂γ and τ = −(1/V) ∂E/∂ε.
    pub sigma: f64,
    pub tau: f64,
    /// Exact K = dσ/dγ by linear response.
    pub stiffness: f64,
    /// K from the three-point derivative of σ over the neighbouring recorded steps.
    pub stiffness_fd: f64,
    /// Mean excess length of the strands between adjacent cross-links (Eq. 14).
    pub excess_length: f64,
    pub status: Status,
    pub residual: f64,
    /// Costs summed over the relaxations of this step (substeps and ε iterations included).
    pub iterations: usize,
    pub grad_evals: usize,
    pub linear_solves: usize,
    /// Seconds (not reproducible: `timing.parquet`, never the tables).
    pub timing: StepTiming,
    /// Inserted by the protocol's `record_refine` rule (not a strain of the requested grid).
    pub inserted: bool,
}

/// The γ → 0 linear modulus of a network.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearRow {
    pub g: f64,
    pub g_aff: f64,
    pub status: Status,
}

/// dσ/dγ at every point from the three-point formula on a non-uniform grid (one-sided at the
/// ends). `start` is the relaxed state before the first step (γ = 0), used as the left
/// neighbour of the first point.
pub fn finite_difference_stiffness(start: (f64, f64), points: &[(f64, f64)]) -> Vec<f64> {
    let mut all = Vec::with_capacity(points.len() + 1);
    all.push(start);
    all.extend_from_slice(points);
    (1..all.len())
        .map(|i| {
            let (x1, f1) = all[i];
            let (x0, f0) = all[i - 1];
            let Some(&(x2, f2)) = all.get(i + 1) else {
                return (f1 - f0) / (x1 - x0);
            };
            let (h1, h2) = (x1 - x0, x2 - x1);
            -h2 / (h1 * (h1 + h2)) * f0 + (h2 - h1) / (h1 * h2) * f1 + h1 / (h2 * (h1 + h2)) * f2
        })
        .collect()
}

/// Sets every row's `stiffness_fd` from σ over its recorded neighbours, `start` (γ, σ) the
/// relaxed state before the first row.
pub fn set_stiffness_fd(rows: &mut [SweepRow], start: (f64, f64)) {
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r.gamma, r.sigma)).collect();
    for (r, k) in rows
        .iter_mut()
        .zip(finite_difference_stiffness(start, &points))
    {
        r.stiffness_fd = k;
    }
}

/// The rows with the protocol columns kappa, mode, eps0, direction and step. The column
/// `inserted` is added only when the protocol has a `record_refine` or `window` rule, so that
/// the tables of sweeps without them are those of before the rules existed.
pub fn rows_to_dataframe(rows: &[SweepRow], p: &SweepProtocol) -> PolarsResult<DataFrame> {
    let mut df = grid_dataframe(rows, p)?;
    if p.record_refine.is_some() || p.window.is_some() {
        let inserted: Vec<bool> = rows.iter().map(|r| r.inserted).collect();
        df.with_column(Column::new(col::INSERTED.into(), inserted))?;
    }
    Ok(df)
}

fn grid_dataframe(rows: &[SweepRow], p: &SweepProtocol) -> PolarsResult<DataFrame> {
    let n = rows.len();
    let f = |name: &str, get: fn(&SweepRow) -> f64| {
        Column::new(name.into(), rows.iter().map(get).collect::<Vec<_>>())
    };
    let u = |name: &str, get: fn(&SweepRow) -> usize| {
        Column::new(
            name.into(),
            rows.iter().map(|r| get(r) as u64).collect::<Vec<_>>(),
        )
    };
    DataFrame::new(
        n,
        vec![
            Column::new(col::KAPPA.into(), vec![p.material.kappa; n]),
            Column::new(col::MODE.into(), vec![p.mode.as_str(); n]),
            Column::new(col::EPS0.into(), vec![p.prestrain(); n]),
            Column::new(col::DIRECTION.into(), vec![p.direction as i32; n]),
            Column::new(col::STEP.into(), (0..n as u32).collect::<Vec<_>>()),
            f(col::GAMMA, |r| r.gamma),
            f(col::EPS, |r| r.eps),
            f(col::ENERGY_DENSITY, |r| r.energy_density),
            f(col::U_STRETCH, |r| r.u_stretch),
            f(col::U_BEND, |r| r.u_bend),
            f(col::SIGMA, |r| r.sigma),
            f(col::TAU, |r| r.tau),
            f(col::STIFFNESS, |r| r.stiffness),
            f(col::STIFFNESS_FD, |r| r.stiffness_fd),
            f(col::EXCESS_LENGTH, |r| r.excess_length),
            Column::new(
                "status".into(),
                rows.iter().map(|r| r.status.as_str()).collect::<Vec<_>>(),
            ),
            f(col::RESIDUAL, |r| r.residual),
            u(col::ITERATIONS, |r| r.iterations),
            u(col::GRAD_EVALS, |r| r.grad_evals),
            u(col::LINEAR_SOLVES, |r| r.linear_solves),
            f(col::WALL_TIME_S, |r| r.timing.wall_time_s),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_point_derivative_is_exact_for_a_parabola_on_a_log_grid() {
        let f = |x: f64| 3.0 * x * x - 2.0 * x;
        let xs = [0.01, 0.0215, 0.0464, 0.1];
        let pts: Vec<_> = xs.iter().map(|&x| (x, f(x))).collect();
        let stiffness_fd = finite_difference_stiffness((0.0, 0.0), &pts);
        for (i, &x) in xs[..3].iter().enumerate() {
            assert!(
                (stiffness_fd[i] - (6.0 * x - 2.0)).abs() < 1e-12,
                "{} vs {}",
                stiffness_fd[i],
                6.0 * x - 2.0
            );
        }
        // One-sided at the end: the secant slope.
        assert!((stiffness_fd[3] - (f(0.1) - f(0.0464)) / (0.1 - 0.0464)).abs() < 1e-12);
    }
}
