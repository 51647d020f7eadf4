//! The claims task's input tables (`Tables`), the family a claim is measured on, the
//! per-realization scan the bootstraps resample, and the two lookups every measure shares.

use crate::io::schema::col;
use std::collections::{BTreeMap, BTreeSet};

use anyhow::Result;
use polars::prelude::DataFrame;

use crate::analysis::ensemble::CurvePoint;
use crate::analysis::ensemble::bootstrap::bootstrap;
use crate::analysis::error::AnalysisError;
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::fit::global_fits::global_fits;
use crate::analysis::frames::{
    CurveKey, FitRow, LinearPoint, ObservableRow, curves_from_frame, fiber_box_from_frame,
    fits_from_frame, has_column, linear_from_frame, observables_from_frame,
};
use crate::analysis::scorecard::claims::Measurement;

/// The network family a single-family claim is measured on (`[profile.<p>.claims.families]`):
/// a set, and for sweep-based claims its protocol and that protocol's boundary mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    pub set: String,
    pub protocol: Option<String>,
    pub mode: Option<String>,
}

impl Family {
    /// `set` or `set/protocol`, as in fit scopes.
    pub fn scope(&self) -> String {
        match &self.protocol {
            Some(p) => format!("{}/{p}", self.set),
            None => self.set.clone(),
        }
    }
}

/// The claims task's input tables, told apart by their columns.
#[derive(Clone, Default)]
pub struct Tables {
    pub fits: Vec<FitRow>,
    pub observables: Vec<ObservableRow>,
    pub linear: Vec<LinearPoint>,
    pub curves: Vec<(CurveKey, Vec<CurvePoint>)>,
    /// Per set: mean fiber length over the box side (the generate tables).
    pub fiber_box: BTreeMap<String, f64>,
}

impl Tables {
    /// The fewest realizations of any set in the linear and observables tables (0 if none).
    pub fn min_realizations(&self) -> usize {
        let mut per: BTreeMap<&str, BTreeSet<i64>> = BTreeMap::new();
        for p in &self.linear {
            per.entry(p.set.as_str()).or_default().insert(p.realization);
        }
        for o in self.observables.iter().filter(|o| o.realization >= 0) {
            per.entry(o.set.as_str()).or_default().insert(o.realization);
        }
        per.values().map(BTreeSet::len).min().unwrap_or(0)
    }

    pub fn read(inputs: &[DataFrame]) -> Result<Self> {
        let mut t = Tables::default();
        let mut per_network = Vec::new();
        for df in inputs {
            if has_column(df, col::QUANTITY) {
                t.fits.extend(fits_from_frame(df)?);
            } else if has_column(df, col::GAMMA_0_RULE) {
                t.observables.extend(observables_from_frame(df)?);
            } else if has_column(df, col::EXCESS_LENGTH_SEM) {
                t.curves.extend(curves_from_frame(df)?);
            } else if has_column(df, col::KAPPA) && !has_column(df, col::STEP) {
                t.linear.extend(linear_from_frame(df)?);
            } else if has_column(df, col::FIBER_LENGTH) && has_column(df, col::N_HINGES) {
                per_network.extend(fiber_box_from_frame(df)?);
            }
        }
        let mut sums: BTreeMap<String, (f64, usize)> = BTreeMap::new();
        for (set, r) in per_network {
            let e = sums.entry(set).or_default();
            *e = (e.0 + r, e.1 + 1);
        }
        t.fiber_box = sums
            .into_iter()
            .map(|(set, (sum, n))| (set, sum / n as f64))
            .collect();
        Ok(t)
    }

    /// Whether `f` is a per-family fit (scope `set` or `set/protocol`), not a cross-family one.
    fn is_family_fit(&self, f: &FitRow) -> bool {
        let set = f.scope.split('/').next().unwrap_or("");
        self.fiber_box.contains_key(set)
            || self.observables.iter().any(|o| o.set == set)
            || self.linear.iter().any(|p| p.set == set)
    }

    /// The same tables with the cross-family fit rows recomputed from these observables and
    /// linear responses (`global_fits`, without size steps).
    pub fn with_global_fits(&self, s: &FitOptions) -> Tables {
        let mut t = self.clone();
        t.fits.retain(|f| self.is_family_fit(f));
        t.fits
            .extend(global_fits(&t.linear, &t.observables, s, &BTreeMap::new()));
        t
    }

    /// The same tables without any row of `sets` (per-family fits by their scope's set).
    pub fn without(&self, sets: &BTreeSet<String>) -> Tables {
        let out = |set: &str| !sets.contains(set);
        let mut t = self.clone();
        t.fits
            .retain(|f| !self.is_family_fit(f) || out(f.scope.split('/').next().unwrap_or("")));
        t.observables.retain(|o| out(&o.set));
        t.linear.retain(|p| out(&p.set));
        t.curves.retain(|(k, _)| out(&k.set));
        t.fiber_box.retain(|set, _| out(set));
        t
    }
}

/// A value that cannot be measured, with the reason.
pub fn not_measured(reason: impl std::fmt::Display) -> Measurement {
    Measurement {
        value: f64::NAN,
        error: f64::NAN,
        note: format!("not measured: {reason}"),
    }
}

/// Values per realization and κ̃ (NaN where not measured): the unit of the bootstrap.
pub struct Scan {
    realizations: Vec<i64>,
    /// (realization, κ̃, one value per field).
    rows: Vec<(i64, f64, Vec<f64>)>,
}

impl Scan {
    /// The number of realizations.
    pub fn realizations(&self) -> usize {
        self.realizations.len()
    }

    pub fn new(rows: Vec<(i64, f64, Vec<f64>)>) -> Self {
        let realizations: BTreeSet<i64> = rows.iter().map(|r| r.0).collect();
        Scan {
            realizations: realizations.into_iter().collect(),
            rows,
        }
    }

    /// κ̃ (increasing) and, per field, the mean over the realizations `idx` picks (repeats
    /// count again) of its finite values at that κ̃ (NaN if none).
    pub fn mean_by_kappa(&self, idx: &[usize]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let fields = self.rows.first().map_or(0, |r| r.2.len());
        let mut at: BTreeMap<u64, (f64, Vec<(f64, usize)>)> = BTreeMap::new();
        for &i in idx {
            let r = self.realizations[i];
            for (_, kappa_tilde, v) in self.rows.iter().filter(|row| row.0 == r) {
                let e = at
                    .entry(kappa_tilde.to_bits())
                    .or_insert_with(|| (*kappa_tilde, vec![(0.0, 0); fields]));
                for (acc, x) in e.1.iter_mut().zip(v) {
                    if x.is_finite() {
                        acc.0 += x;
                        acc.1 += 1;
                    }
                }
            }
        }
        let mut rows: Vec<(f64, Vec<f64>)> = at
            .into_values()
            .map(|(kappa_tilde, acc)| {
                let means = acc
                    .iter()
                    .map(|(s, n)| if *n > 0 { s / *n as f64 } else { f64::NAN })
                    .collect();
                (kappa_tilde, means)
            })
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let kappa_tilde = rows.iter().map(|r| r.0).collect();
        let cols = (0..fields)
            .map(|f| rows.iter().map(|r| r.1[f]).collect())
            .collect();
        (kappa_tilde, cols)
    }

    /// `stat` of the realization means, with its bootstrap error over realizations; the note
    /// is `rule` and how the error was (or was not) estimated.
    pub fn estimate(
        &self,
        s: &FitOptions,
        rule: &str,
        stat: impl Fn(&[f64], &[Vec<f64>]) -> Result<f64, AnalysisError>,
    ) -> Measurement {
        let n = self.realizations.len();
        if n == 0 {
            return not_measured(format!("{rule}: no rows"));
        }
        let all: Vec<usize> = (0..n).collect();
        let (kappa_tilde, cols) = self.mean_by_kappa(&all);
        let value = match stat(&kappa_tilde, &cols) {
            Ok(v) if v.is_finite() => v,
            Ok(v) => return not_measured(format!("{rule}: {v}")),
            Err(e) => return not_measured(format!("{rule}: {e}")),
        };
        let boot = (n >= 2 && s.resamples >= 2)
            .then(|| {
                bootstrap(n, s.resamples, s.seed, |idx| {
                    let (kappa_tilde, cols) = self.mean_by_kappa(idx);
                    stat(&kappa_tilde, &cols).ok()
                })
                .ok()
            })
            .flatten();
        match boot {
            Some(e) => Measurement {
                value,
                error: e.stderr,
                note: format!("{rule}; bootstrap over {n} realizations"),
            },
            None => Measurement {
                value,
                error: f64::NAN,
                note: format!("{rule}; error not estimated ({n} realization(s))"),
            },
        }
    }
}

/// The ensemble observables row and curve of a set × mode at κ̃.
pub fn ensemble_at<'a>(
    t: &'a Tables,
    set: &str,
    mode: &str,
    kappa_tilde: f64,
) -> Option<(&'a ObservableRow, &'a [CurvePoint])> {
    let o = t.observables.iter().find(|o| {
        o.set == set && o.mode == mode && o.realization < 0 && o.kappa_tilde == kappa_tilde
    })?;
    let c = t
        .curves
        .iter()
        .find(|(k, _)| k.set == set && k.mode == mode && k.kappa_tilde == kappa_tilde)?;
    Some((o, &c.1))
}

/// The fit row `quantity` of the family's scope (`set/protocol`).
pub fn from_fit(t: &Tables, quantity: &str, fam: &Family) -> Measurement {
    let scope = fam.scope();
    t.fits
        .iter()
        .find(|f| f.quantity == quantity && f.scope == scope && f.value.is_finite())
        .map_or_else(
            || not_measured(format!("no `{quantity}` in the fits of {scope}")),
            |f| Measurement {
                value: f.value,
                error: f.stderr,
                note: format!("{scope}: {}", f.method),
            },
        )
}
