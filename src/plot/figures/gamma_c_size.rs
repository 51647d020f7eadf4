//! γ_c over box size (issue 32; docs/claims.md, "γ_c over box size"), from the rigidity tasks of
//! the size series. Top: per family, the onset of extensive rigidity (filled) and the
//! first-tension γ_c (open) against the box size, the mean over realizations (each the mean of
//! ±γ) with one standard error (≥ 5 realizations), and the fit γ_∞ + a/s of the onset (dashed,
//! γ_∞ in the legend). Bottom: the fraction of realizations × directions whose first-tension
//! backbone is a string (taut cables on < 10% of the fibers).

use std::collections::BTreeMap;

use anyhow::Result;

use super::sets::GAMMA_C_SIZE_PAIRS;
use crate::analysis::ensemble::bootstrap::MIN_REALIZATIONS_FOR_ERROR;
use crate::analysis::ensemble::mean_sem;
use crate::analysis::fit::size_extrapolation::{Extrapolation, extrapolate};
use crate::io::schema::col;
use crate::plot::kit::chart::{Figure, Panel, Series, Stacked};
use crate::plot::kit::families::set_marker;
use crate::plot::kit::style::{self, Dash};
use crate::plot::kit::tables::{Table, TableSet};

/// A first-tension backbone on fewer than this fraction of the fibers is a string.
pub const STRING_FIBER_FRACTION: f64 = 0.1;

/// One set of a size series: its box size and, per reading, the mean and standard error over
/// realizations (NaN below `MIN_REALIZATIONS_FOR_ERROR`); the string fraction of its tasks.
struct SizePoint {
    size: f64,
    onset: (f64, f64),
    tension: (f64, f64),
    strings: f64,
    /// Realizations, and tasks (realizations × directions) behind the point.
    realizations: usize,
    tasks: usize,
}

/// The family of a size-series set: its name without the size suffix (`gc_tri_z32_w64` →
/// `gc_tri_z32`).
fn family_of(set: &str) -> &str {
    set.rsplit_once('_').map_or(set, |(f, _)| f)
}

/// Mean ± SE over realizations of `column`, each realization the mean of its directions.
fn over_realizations(r: &Table, column: &str) -> Result<(f64, f64)> {
    let (real, v) = (r.f64(col::REALIZATION)?, r.f64(column)?);
    let mut per: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
    for (k, x) in real.iter().zip(&v).filter(|(_, x)| x.is_finite()) {
        per.entry(*k as i64).or_default().push(*x);
    }
    let means: Vec<f64> = per
        .values()
        .map(|xs| xs.iter().sum::<f64>() / xs.len() as f64)
        .collect();
    if means.is_empty() {
        return Ok((f64::NAN, f64::NAN));
    }
    let (m, se) = mean_sem(&means);
    let se = if means.len() >= MIN_REALIZATIONS_FOR_ERROR {
        se
    } else {
        f64::NAN
    };
    Ok((m, se))
}

fn size_point(t: &TableSet, rig: &Table, set: &str) -> Result<SizePoint> {
    let r = rig.eq(col::SET, set)?.nonempty()?;
    let size = t
        .table("networks")?
        .eq(col::SET, set)?
        .nonempty()?
        .f64(col::SIZE)?[0];
    let (fibers, all) = (r.f64(col::BACKBONE_FIBERS)?, r.f64(col::N_FIBERS)?);
    let strings = fibers
        .iter()
        .zip(&all)
        .filter(|(b, n)| **b < STRING_FIBER_FRACTION * **n)
        .count();
    let realizations = r
        .f64(col::REALIZATION)?
        .iter()
        .map(|x| x.to_bits())
        .collect::<std::collections::BTreeSet<_>>();
    Ok(SizePoint {
        size,
        onset: over_realizations(&r, col::GAMMA_C_RIGID)?,
        tension: over_realizations(&r, col::GAMMA_C_TENSION)?,
        strings: strings as f64 / fibers.len().max(1) as f64,
        realizations: realizations.len(),
        tasks: fibers.len(),
    })
}

/// γ_∞(a)/γ_∞(b) with its propagated error, and whether the difference survives the
/// extrapolation in box size (the ratio more than two standard errors from 1).
fn ratio(a: &Extrapolation, b: &Extrapolation) -> (f64, f64, bool) {
    let r = a.gamma_inf / b.gamma_inf;
    let e = r.abs()
        * ((a.gamma_inf_se / a.gamma_inf).powi(2) + (b.gamma_inf_se / b.gamma_inf).powi(2)).sqrt();
    (r, e, (r - 1.0).abs() > 2.0 * e)
}

/// The caption's sentence on the registered pairs.
fn pairs_note(fits: &BTreeMap<String, Extrapolation>) -> String {
    let parts: Vec<String> = GAMMA_C_SIZE_PAIRS
        .iter()
        .map(|(a, b)| match (fits.get(*a), fits.get(*b)) {
            (Some(fa), Some(fb)) => {
                let (r, e, survives) = ratio(fa, fb);
                let verdict = if survives {
                    "differs from 1 by more than 2 SE"
                } else {
                    "within 2 SE of 1"
                };
                format!("γ_∞({a})/γ_∞({b}) = {r:.3} ± {e:.3}, {verdict}")
            }
            _ => {
                format!("γ_∞({a})/γ_∞({b}): not measured (a family without two sizes with errors)")
            }
        })
        .collect();
    format!(
        "Extrapolated ratios of the counted pairs: {}.",
        parts.join("; ")
    )
}

/// The caption's table line of one family: per size, both readings (mean ± SE, no SE below
/// `MIN_REALIZATIONS_FOR_ERROR`) with the realization count, and the string fraction's count.
fn table_line(family: &str, pts: &[SizePoint]) -> String {
    let m = |(v, se): (f64, f64)| {
        if se.is_finite() {
            format!("{v:.4} ± {se:.4}")
        } else {
            format!("{v:.4}")
        }
    };
    let sizes: Vec<String> = pts
        .iter()
        .map(|p| {
            format!(
                "{} ({} realizations): onset {}, first tension {}, strings {:.0} of {}",
                p.size,
                p.realizations,
                m(p.onset),
                m(p.tension),
                p.strings * p.tasks as f64,
                p.tasks
            )
        })
        .collect();
    format!("{family}: {}.", sizes.join("; "))
}

fn bars(v: &[(f64, f64)]) -> Vec<(f64, f64)> {
    v.iter().map(|(m, se)| (m - se, m + se)).collect()
}

pub fn gamma_c_size(t: &TableSet) -> Result<Stacked> {
    let rig = t.table("rigidity")?.nonempty()?;
    let mut families: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for set in rig.distinct_str(col::SET)? {
        families
            .entry(family_of(&set).to_string())
            .or_default()
            .push(set);
    }
    let mut top = Panel::new(
        "box size (W, n cells, or W in rod lengths)",
        "γ_{c}",
        true,
        true,
    );
    let mut bottom = Panel::new("box size", "string fraction (first tension)", true, false);
    let mut fits = BTreeMap::new();
    let mut table = Vec::new();
    for (i, (family, sets)) in families.iter().enumerate() {
        let mut pts: Vec<SizePoint> = sets
            .iter()
            .map(|s| size_point(t, &rig, s))
            .collect::<Result<_>>()?;
        pts.sort_by(|a, b| a.size.total_cmp(&b.size));
        let n = t.table("networks")?.eq(col::SET, &sets[0])?.nonempty()?;
        let marker = set_marker(&n.str(col::ARCH)?[0], n.f64(col::L_OVER_LC)?[0]);
        let color = style::categorical(i);
        let size: Vec<f64> = pts.iter().map(|p| p.size).collect();
        let onset: Vec<(f64, f64)> = pts.iter().map(|p| p.onset).collect();
        let tension: Vec<(f64, f64)> = pts.iter().map(|p| p.tension).collect();
        let (m, se): (Vec<f64>, Vec<f64>) = onset.iter().copied().unzip();
        let name = family.trim_start_matches("gc_");
        table.push(table_line(name, &pts));
        let label = match extrapolate(&size, &m, &se) {
            Ok(e) => {
                fits.insert(family.clone(), e);
                let s_max = size.iter().copied().fold(0.0, f64::max);
                let xs: Vec<f64> = (0..=20)
                    .map(|k| size[0] * (2.0 * s_max / size[0]).powf(k as f64 / 20.0))
                    .collect();
                let ys = xs.iter().map(|s| e.gamma_inf + e.a / s).collect();
                top.guides
                    .push(Series::line("", xs, ys, color, Dash::Dashed));
                format!("{name}, γ_{{∞}} {:.3} ± {:.3}", e.gamma_inf, e.gamma_inf_se)
            }
            Err(_) => name.to_string(),
        };
        top.series.push(
            Series::points(label, size.clone(), m, color, marker, Dash::Solid)
                .with_y_err(bars(&onset)),
        );
        let (tm, _): (Vec<f64>, Vec<f64>) = tension.iter().copied().unzip();
        top.series.push(
            Series::scatter("", size.clone(), tm, color, marker, false).with_y_err(bars(&tension)),
        );
        let strings = pts.iter().map(|p| p.strings).collect();
        bottom.series.push(Series::points(
            name,
            size,
            strings,
            color,
            marker,
            Dash::Solid,
        ));
    }
    let panel = |main| Figure {
        main,
        insets: vec![],
    };
    Ok(Stacked {
        panels: vec![panel(top), panel(bottom)],
        footnote: vec![],
        caption_note: format!("{} Per size: {}", pairs_note(&fits), table.join(" ")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(gamma_inf: f64, gamma_inf_se: f64) -> Extrapolation {
        Extrapolation {
            gamma_inf,
            gamma_inf_se,
            a: 0.0,
            sizes: 3,
        }
    }

    #[test]
    fn a_ratio_two_errors_from_one_survives_and_one_within_does_not() {
        let (r, e, survives) = ratio(&fit(0.15, 0.003), &fit(0.30, 0.006));
        assert!((r - 0.5).abs() < 1e-12 && (e - 0.5 * 2f64.sqrt() * 0.02).abs() < 1e-12);
        assert!(survives);
        assert!(!ratio(&fit(0.15, 0.01), &fit(0.16, 0.01)).2);
        let note = pairs_note(&BTreeMap::from([(
            "gc_tri_z32".to_string(),
            fit(0.15, 0.003),
        )]));
        assert!(
            note.contains("gc_tri_z32)/γ_∞(gc_fcc_z32): not measured"),
            "{note}"
        );
    }

    #[test]
    fn a_set_belongs_to_the_family_before_its_size_suffix() {
        assert_eq!(family_of("gc_tri_z32_w64"), "gc_tri_z32");
        assert_eq!(family_of("gc_fcc111_z32_n7"), "gc_fcc111_z32");
    }

    #[test]
    fn each_number_of_the_table_carries_its_realization_count() {
        let pt = |size, realizations, se| SizePoint {
            size,
            onset: (0.158, se),
            tension: (0.153, se),
            strings: 0.25,
            realizations,
            tasks: 2 * realizations,
        };
        let line = table_line("tri_z32", &[pt(32.0, 10, 0.004), pt(128.0, 2, f64::NAN)]);
        assert_eq!(
            line,
            "tri_z32: 32 (10 realizations): onset 0.1580 ± 0.0040, first tension 0.1530 ± 0.0040, \
             strings 5 of 20; 128 (2 realizations): onset 0.1580, first tension 0.1530, strings 1 \
             of 4."
        );
    }
}
