//! A case: every solver setting on one network at one κ̃, timed against the default and scored
//! against the reference.

use anyhow::Result;

use super::errors::fill_errors;
use super::params::{BenchCase, BenchSetting as Setting};
use super::row::BenchRow;
use super::runner::Sweeps;
use super::settings::settings_of;
use crate::analysis::regression::median;
use crate::mechanics::Material;
use crate::network::graph::Network;
use crate::sweep::SweepRow;

/// A case: every setting on `net` (of `n_nodes` nodes, fibers of `material`, κ from the case's
/// κ̃), `samples` repeats of the default first, then each other setting once.
pub fn run_case(
    net: &Network,
    n_nodes: u64,
    material: Material,
    p: &BenchCase,
) -> Result<Vec<BenchRow>> {
    let kappa_tilde = p.kappa_tilde;
    let sweeps = Sweeps::of(&p.common, material);
    let (default, reference) = (p.common.default, p.reference);
    let settings = settings_of(
        &p.solvers,
        &p.tols,
        &p.per_decade,
        &p.refine,
        default,
        reference,
    );
    let skipped = skipped_settings(&sweeps, net, &settings, p.common.step_budget_s)?;
    let note_of = |s: &Setting| skipped.iter().find(|(t, _)| t == s).map(|(_, n)| n.clone());
    let case_row = |s: &Setting, repeat: i64, rows: &[SweepRow], wall: f64| {
        let mut r = BenchRow::measured("case", n_nodes, kappa_tilde, *s, repeat, rows, wall);
        r.is_default = *s == default;
        r.is_reference = *s == reference;
        r
    };
    // An untimed warm-up (caches, allocator, symbolic analyses), then the default `samples`
    // times: its spread is the noise floor of every ratio; the baseline is its median.
    sweeps.run(net, &default, sweeps.gammas(&default), None)?;
    let mut out = Vec::new();
    let mut curves: Vec<(Setting, Vec<SweepRow>)> = Vec::new();
    let mut default_walls = Vec::new();
    for repeat in 0..p.common.samples {
        let (rows, wall) = sweeps.run(net, &default, sweeps.gammas(&default), None)?;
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
                let (rows, wall) = sweeps.run(net, s, gammas.clone(), limit)?;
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
    Ok(out)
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
