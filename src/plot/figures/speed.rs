//! The speed report (stage `bench`, docs/speed.md), from the table `speed_vs_error`
//! (docs/tables.md):
//! - `speed_vs_error`: one panel per network, max relative error of K against the reference vs
//!   cost (wall time / the default setting's, same task and repeat); colour per κ̃ (the κ̃ map of
//!   every figure), marker per solver, filled without and open with adaptive refinement, bars
//!   min–max of the cost over repeats, the default ringed, the reference's cost a dotted line,
//!   the Pareto front of each κ̃ dashed, an infinite error (a step unconverged) on a grey line
//!   above the finite ones. σ's and τ's errors are in the table, not drawn.
//! - `speed_scaling`: wall time per strain step vs number of nodes per network set, with the
//!   fitted power law (exponent ± standard error) in the legend.
//!
//! Rows with a `note` (settings the time budget skipped) are not plotted; they are listed in the
//! caption (figures/README.md) and counted under the figure.

use anyhow::{Result, bail};

use crate::io::schema::col;
use crate::plot::kit::chart::{Figure, Panel, Series, Stacked};
use crate::plot::kit::families::{kappa_color, kappa_label, number};
use crate::plot::kit::style::{self, Dash, Marker};
use crate::plot::kit::tables::{Table, TableSet};

/// Columns the case figure reads.
const CASE_COLUMNS: &[&str] = &[
    col::SERIES,
    col::SET,
    col::KAPPA_TILDE,
    col::SOLVER,
    col::TOL,
    col::PER_DECADE,
    col::REFINE,
    col::REPEAT,
    col::IS_REFERENCE,
    col::IS_DEFAULT,
    col::NOTE,
    col::WALL_TIME_RATIO,
    col::ERR_STIFFNESS_MAX,
];

/// Columns the scaling figure reads.
const SCALING_COLUMNS: &[&str] = &[
    col::SERIES,
    col::SET,
    col::N_NODES,
    col::NOTE,
    col::COST_PER_STEP_S,
    col::SCALING_EXPONENT,
    col::SCALING_EXPONENT_SE,
];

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

/// One bench setting of one case, its repeats merged.
#[derive(Clone, Debug)]
struct Setting {
    set: String,
    kappa_tilde: f64,
    solver: String,
    tol: f64,
    per_decade: f64,
    refine: bool,
    reference: bool,
    default: bool,
    note: String,
    /// wall_time_ratio of each repeat.
    ratios: Vec<f64>,
    /// err_stiffness_max (the same in every repeat: sweeps are deterministic).
    err_stiffness: f64,
}

impl Setting {
    fn same(&self, o: &Setting) -> bool {
        (&self.set, &self.solver, self.refine, self.reference)
            == (&o.set, &o.solver, o.refine, o.reference)
            && self.kappa_tilde == o.kappa_tilde
            && self.tol == o.tol
            && self.per_decade == o.per_decade
    }

    /// Median, min and max cost over the repeats (finite ones).
    fn cost(&self) -> Option<(f64, f64, f64)> {
        let mut r: Vec<f64> = self
            .ratios
            .iter()
            .copied()
            .filter(|v| v.is_finite() && *v > 0.0)
            .collect();
        r.sort_by(f64::total_cmp);
        let n = r.len();
        (n > 0).then(|| (0.5 * (r[(n - 1) / 2] + r[n / 2]), r[0], r[n - 1]))
    }
}

/// The case rows of the table, merged over repeats.
fn settings(table: &Table) -> Result<Vec<Setting>> {
    let (set, kappa_tilde) = (table.str(col::SET)?, table.f64(col::KAPPA_TILDE)?);
    let (solver, tol, pd) = (
        table.str(col::SOLVER)?,
        table.f64(col::TOL)?,
        table.f64(col::PER_DECADE)?,
    );
    let flag =
        |c: &str| -> Result<Vec<bool>> { Ok(table.f64(c)?.into_iter().map(|v| v > 0.5).collect()) };
    let (refine, reference, default) = (
        flag(col::REFINE)?,
        flag(col::IS_REFERENCE)?,
        flag(col::IS_DEFAULT)?,
    );
    let note = table.str(col::NOTE)?;
    let (ratio, err) = (
        table.f64(col::WALL_TIME_RATIO)?,
        table.f64(col::ERR_STIFFNESS_MAX)?,
    );
    let mut out: Vec<Setting> = Vec::new();
    for i in 0..table.len() {
        let s = Setting {
            set: set[i].clone(),
            kappa_tilde: kappa_tilde[i],
            solver: solver[i].clone(),
            tol: tol[i],
            per_decade: pd[i],
            refine: refine[i],
            reference: reference[i],
            default: default[i],
            note: note[i].clone(),
            ratios: vec![ratio[i]],
            err_stiffness: err[i],
        };
        match out.iter_mut().find(|o| o.same(&s)) {
            Some(o) => {
                o.ratios.push(ratio[i]);
                if o.note.is_empty() {
                    o.note = s.note;
                }
            }
            None => out.push(s),
        }
    }
    Ok(out)
}

fn distinct(v: impl Iterator<Item = String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for s in v {
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

/// One panel: K's error of each plotted setting of one network against its cost.
fn error_panel(plotted: &[&Setting], solvers: &[String], y_label: &str) -> Panel {
    let mut p = Panel::new("wall time / default's", y_label, true, true);
    let mut kappas: Vec<f64> = Vec::new();
    for s in plotted {
        if !kappas.contains(&s.kappa_tilde) {
            kappas.push(s.kappa_tilde);
        }
    }
    kappas.sort_by(f64::total_cmp);
    // An infinite error (a step left unconverged, its response failed) is drawn on a line
    // above every finite one, so that it stays in sight.
    let finite_max = plotted
        .iter()
        .map(|s| s.err_stiffness)
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold(f64::MIN_POSITIVE, f64::max);
    let top = 5.0 * finite_max;
    for (ki, &kappa_tilde) in kappas.iter().enumerate() {
        add_kappa(&mut p, plotted, solvers, kappa_tilde, ki == 0, top);
    }
    add_cost_guides(&mut p, plotted, top);
    add_legend(&mut p, plotted, solvers, &kappas, top);
    p
}

/// An error as drawn: ∞ on the line at `top`.
fn shown(v: f64, top: f64) -> f64 {
    if v == f64::INFINITY { top } else { v }
}

/// The settings at κ̃ = `kappa_tilde`, one series per solver and refinement, and their Pareto front.
fn add_kappa(
    p: &mut Panel,
    plotted: &[&Setting],
    solvers: &[String],
    kappa_tilde: f64,
    first: bool,
    top: f64,
) {
    let colour = kappa_color(kappa_tilde);
    let mut front = Vec::new();
    for (si, solver) in solvers.iter().enumerate() {
        for refine in [false, true] {
            let pts: Vec<(f64, (f64, f64), f64)> = plotted
                .iter()
                .filter(|s| {
                    s.kappa_tilde == kappa_tilde
                        && &s.solver == solver
                        && s.refine == refine
                        && !s.reference
                })
                .filter_map(|s| {
                    s.cost()
                        .map(|(m, lo, hi)| (m, (lo, hi), shown(s.err_stiffness, top)))
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            front.extend(pts.iter().filter(|q| q.2 < top).map(|q| (q.0, q.2)));
            let series = Series::scatter(
                "",
                pts.iter().map(|q| q.0).collect(),
                pts.iter().map(|q| q.2).collect(),
                colour,
                style::marker(si),
                !refine,
            );
            p.series
                .push(series.with_x_err(pts.iter().map(|q| q.1).collect()));
        }
    }
    let (x, y) = pareto(&front).into_iter().unzip();
    let label = if first { "Pareto front" } else { "" };
    p.guides
        .push(Series::line(label, x, y, colour, Dash::Dashed));
}

/// The cost axis (covering the references), the references' lines and the line of ∞ errors.
fn add_cost_guides(p: &mut Panel, plotted: &[&Setting], top: f64) {
    let ys = p.series.iter().flat_map(|s| s.y.iter().copied());
    let (lo, hi) = crate::plot::kit::families::extent(ys).unwrap_or((1e-12, 1.0));
    // the cost axis covers the reference too (its zero error is not a drawable point)
    let drawn = p.series.iter().flat_map(|s| {
        s.x.iter()
            .zip(&s.y)
            .filter(|(_, y)| y.is_finite() && **y > 0.0)
            .map(|(x, _)| *x)
    });
    let references = plotted
        .iter()
        .filter(|s| s.reference)
        .filter_map(|s| s.cost().map(|c| c.0));
    p.x_range = crate::plot::kit::axes::Scale::covering(drawn.chain(references), true)
        .map(|s| (s.lo, s.hi));
    for s in plotted.iter().filter(|s| s.reference) {
        if let Some((m, _, _)) = s.cost() {
            let label = "reference".to_string();
            let first = !p.guides.iter().any(|g| g.label == label);
            p.guides.push(Series::line(
                if first { label } else { String::new() },
                vec![m, m],
                vec![lo / 10.0, hi * 10.0],
                style::GREY,
                Dash::Dotted,
            ));
        }
    }
    if plotted
        .iter()
        .any(|s| s.err_stiffness == f64::INFINITY && !s.reference)
    {
        let xs = p.series.iter().flat_map(|s| s.x.iter().copied());
        if let Some((x0, x1)) = crate::plot::kit::families::extent(xs) {
            p.guides.push(Series::line(
                "error ∞ (steps unconverged)",
                vec![x0, x1],
                vec![top, top],
                style::GREY,
                Dash::Dashed,
            ));
        }
    }
}

/// The default settings ringed, and legend entries for solvers, refinement and κ̃.
fn add_legend(p: &mut Panel, plotted: &[&Setting], solvers: &[String], kappas: &[f64], top: f64) {
    let defaults: Vec<(f64, f64)> = plotted
        .iter()
        .filter(|s| s.default)
        .filter_map(|s| s.cost().map(|c| (c.0, shown(s.err_stiffness, top))))
        .collect();
    let (dx, dy) = defaults.into_iter().unzip();
    p.series
        .push(Series::scatter("default", dx, dy, style::BLACK, Marker::Ring, false).sized(1.9));
    for (si, solver) in solvers.iter().enumerate() {
        p.series.push(Series::scatter(
            solver.as_str(),
            vec![],
            vec![],
            style::GREY,
            style::marker(si),
            true,
        ));
    }
    if plotted.iter().any(|s| s.refine) {
        p.series.push(Series::scatter(
            "refine on",
            vec![],
            vec![],
            style::GREY,
            Marker::Circle,
            false,
        ));
    }
    for &kappa_tilde in kappas {
        p.series.push(Series::line(
            kappa_label(kappa_tilde),
            vec![],
            vec![],
            kappa_color(kappa_tilde),
            Dash::Solid,
        ));
    }
}

/// Footnote and caption text for left-out settings.
fn left_out(skipped: &[&Setting], what: &str) -> (Vec<String>, String) {
    if skipped.is_empty() {
        return (vec![], String::new());
    }
    let foot = vec![format!(
        "{} {what}{} not plotted (time budget; listed in the caption)",
        skipped.len(),
        if skipped.len() == 1 { "" } else { "s" }
    )];
    // Grouped by the note's reason (its text up to the first ':'), then by setting; each
    // group names its cases in plain text (κ̃ = 1e-4, not chart markup).
    let mut groups: Vec<(String, Vec<(String, Vec<String>)>)> = Vec::new();
    for s in skipped {
        let reason = s
            .note
            .split(':')
            .next()
            .unwrap_or(&s.note)
            .trim()
            .to_string();
        let setting = format!(
            "{} tol {:e}, {}/decade{}",
            s.solver,
            s.tol,
            s.per_decade,
            if s.refine { ", refined" } else { "" }
        );
        let case = format!(
            "{}, κ̃ = {}",
            s.set,
            number(s.kappa_tilde)
                .replace("10^{", "1e")
                .replace('}', "")
                .replace('−', "-")
        );
        let g = match groups.iter_mut().find(|g| g.0 == reason) {
            Some(g) => g,
            None => {
                groups.push((reason, Vec::new()));
                groups.last_mut().expect("just pushed")
            }
        };
        match g.1.iter_mut().find(|(st, _)| *st == setting) {
            Some((_, cases)) => cases.push(case),
            None => g.1.push((setting, vec![case])),
        }
    }
    let text: Vec<String> = groups
        .iter()
        .map(|(reason, settings)| {
            let list: Vec<String> = settings
                .iter()
                .map(|(st, cases)| format!("{st} on {}", cases.join("; ")))
                .collect();
            format!("{reason} — {}", list.join(" | "))
        })
        .collect();
    (
        foot,
        format!(
            "Not plotted ({} {what}s; each row and its full note are in results/speed_vs_error.parquet): {}.",
            skipped.len(),
            text.join(". ")
        ),
    )
}

pub fn speed_vs_error(t: &TableSet) -> Result<Stacked> {
    let table = t
        .table("speed_vs_error")?
        .nonempty()?
        .require(CASE_COLUMNS)?
        .eq(col::SERIES, "case")?
        .nonempty()?;
    let all = settings(&table)?;
    let (skipped, plotted): (Vec<&Setting>, Vec<&Setting>) =
        all.iter().partition(|s| !s.note.is_empty());
    if plotted.is_empty() {
        bail!("table `{}`: every setting was skipped", table.what);
    }
    let solvers = distinct(plotted.iter().map(|s| s.solver.clone()));
    let panels = distinct(plotted.iter().map(|s| s.set.clone()))
        .into_iter()
        .map(|set| {
            let of_set: Vec<&Setting> = plotted.iter().copied().filter(|s| s.set == set).collect();
            let label = format!("max relative error of K, {set}");
            Figure {
                main: error_panel(&of_set, &solvers, &label),
                insets: vec![],
            }
        })
        .collect();
    let (footnote, caption_note) = left_out(&skipped, "setting");
    Ok(Stacked {
        panels,
        footnote,
        caption_note,
    })
}

/// Prefactor a of y = a x^p through the points (least squares in log–log at fixed p).
fn prefactor(x: &[f64], y: &[f64], p: f64) -> f64 {
    let logs: Vec<f64> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0)
        .map(|(a, b)| b.ln() - p * a.ln())
        .collect();
    (logs.iter().sum::<f64>() / logs.len() as f64).exp()
}

pub fn speed_scaling(t: &TableSet) -> Result<Stacked> {
    let table = t
        .table("speed_vs_error")?
        .nonempty()?
        .require(SCALING_COLUMNS)?
        .eq(col::SERIES, "scaling")?
        .nonempty()?;
    let mut p = Panel::new(
        "number of nodes N",
        "wall time per strain step (s)",
        true,
        true,
    );
    let mut skipped = 0;
    for (i, set) in table.distinct_str(col::SET)?.iter().enumerate() {
        let rows = table.eq(col::SET, set)?;
        let all = rows.len();
        let rows = rows.eq(col::NOTE, "")?;
        skipped += all - rows.len();
        if rows.is_empty() {
            continue;
        }
        let (n, c) = rows.xy(col::N_NODES, col::COST_PER_STEP_S)?;
        let (e, se) = (
            rows.scalar(col::SCALING_EXPONENT)?,
            rows.scalar(col::SCALING_EXPONENT_SE)?,
        );
        let colour = style::categorical(i + 1);
        p.series.push(Series::scatter(
            "",
            n.clone(),
            c.clone(),
            colour,
            style::marker(i),
            true,
        ));
        if let Some((lo, hi)) = crate::plot::kit::families::extent(n.iter().copied())
            && e.is_finite()
        {
            let a = prefactor(&n, &c, e);
            let fit =
                crate::plot::kit::families::power_guide("", a, e, lo, hi, style::dash(i), colour);
            p.guides.push(fit);
            // legend entry: marker and fit line together
            p.series.push(Series::points(
                format!("{set}: ∝ N^{{{e:.2} ± {se:.2}}}"),
                vec![],
                vec![],
                colour,
                style::marker(i),
                style::dash(i),
            ));
        }
    }
    if p.series.is_empty() {
        bail!("table `{}`: every row was skipped", table.what);
    }
    let footnote = if skipped > 0 {
        vec![format!("{skipped} rows with a note not plotted")]
    } else {
        vec![]
    };
    Ok(Stacked {
        panels: vec![Figure {
            main: p,
            insets: vec![],
        }],
        caption_note: footnote
            .first()
            .cloned()
            .map(|f| f + ".")
            .unwrap_or_default(),
        footnote,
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
    fn prefactor_of_an_exact_power_law() {
        let x = [10.0, 100.0, 1000.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| 3.0 * v.powf(1.37)).collect();
        assert!((prefactor(&x, &y, 1.37) - 3.0).abs() < 1e-9);
    }
}
