//! `speed_vs_error`: error of K against a reference vs cost, one curve per minimizer, with the
//! Pareto front of all runs; inset: cost vs number of nodes at the tightest tolerance per
//! minimizer with its fitted exponent (least squares in log–log).
//! Table `speed_vs_error`: solver (str), n_nodes, tol, error, cost_s.

use anyhow::Result;

use super::chart::{Figure, Panel, Series};
use super::style::{self, Dash};
use super::tables::TableSet;

/// Points not dominated by any other (lower cost and lower error), by increasing cost.
pub fn pareto(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(c, e)| c.is_finite() && e.is_finite())
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for q in p {
        if front.last().is_none_or(|l| q.1 < l.1) {
            front.push(q);
        }
    }
    front
}

/// Slope of log y against log x (least squares).
pub fn loglog_slope(x: &[f64], y: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0)
        .map(|(a, b)| (a.ln(), b.ln()))
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0 / n, s.1 + p.1 / n));
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |s, p| {
        (s.0 + (p.0 - mx) * (p.1 - my), s.1 + (p.0 - mx).powi(2))
    });
    sxy / sxx
}

pub fn speed_vs_error(t: &TableSet) -> Result<Figure> {
    let table = t.table("speed_vs_error")?.nonempty()?;
    let mut main = Panel::new("cost (s)", "relative error of K", true, true);
    let mut inset = Panel::new("nodes", "cost (s)", true, true);
    let mut all = Vec::new();
    for (i, solver) in table.distinct_str("solver")?.iter().enumerate() {
        let r = table.eq("solver", solver)?;
        let (cost, err) = r.xy("cost_s", "error")?;
        all.extend(cost.iter().copied().zip(err.iter().copied()));
        main.series.push(Series::scatter(
            solver.as_str(),
            cost,
            err,
            style::categorical(i + 1),
            style::marker(i),
            true,
        ));
        let tight = r.f64("tol")?.into_iter().fold(f64::INFINITY, f64::min);
        let (n, c) = r.near("tol", tight)?.xy("n_nodes", "cost_s")?;
        let p = loglog_slope(&n, &c);
        inset.series.push(Series::points(
            format!("∝ N^{{{p:.2}}}"),
            n,
            c,
            style::categorical(i + 1),
            style::marker(i),
            style::dash(i),
        ));
    }
    let (x, y) = pareto(&all).into_iter().unzip();
    main.guides.push(Series::line(
        "Pareto front",
        x,
        y,
        style::BLACK,
        Dash::Dashed,
    ));
    Ok(Figure {
        main,
        insets: vec![inset],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_keeps_only_undominated_points() {
        let f = pareto(&[(1.0, 5.0), (2.0, 1.0), (3.0, 2.0), (0.5, 9.0), (4.0, 0.5)]);
        assert_eq!(f, vec![(0.5, 9.0), (1.0, 5.0), (2.0, 1.0), (4.0, 0.5)]);
    }

    #[test]
    fn slope_of_an_exact_power_law() {
        let x = [10.0, 100.0, 1000.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| 3.0 * v.powf(1.37)).collect();
        assert!((loglog_slope(&x, &y) - 1.37).abs() < 1e-12);
    }
}
