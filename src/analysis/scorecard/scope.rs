//! The scope of a row (docs/claims.md, "Scope of single-family rows"): which family a counted
//! single-family row is scored on, and its own rule run on every other family of the same kind,
//! shown beside it and never counted.

use std::collections::{BTreeMap, BTreeSet};

use super::claims::{FamilyKind, RowKind, family_kind, sig, spec};
use super::score::measure_family;
use super::tables::{Family, Tables};
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::regression::median;

/// Counted single-family rows whose claim names its network: not run on other families.
const NAMES_ITS_NETWORK: &[&str] = &["softening_absent_z32"];

/// The `scope` cell of row `id`: the declared family, or "across families".
pub fn scope(id: &str, fams: &BTreeMap<String, Family>) -> String {
    match (family_kind(id), fams.get(id)) {
        (Some(FamilyKind::Linear), Some(f)) => format!("one set: {}", f.set),
        (Some(FamilyKind::Sweep { .. }), Some(f)) => {
            format!("one family: {}/{}", f.set, f.mode.as_deref().unwrap_or("?"))
        }
        (Some(_), None) => "one family: none declared".to_string(),
        (None, _) => "across families".to_string(),
    }
}

/// Every family of the declared family's kind in the tables: the sets with linear responses,
/// or the sets with ensemble observables in the declared boundary mode.
fn families_like(t: &Tables, declared: &Family, kind: FamilyKind) -> Vec<Family> {
    let sets: BTreeSet<&str> = match kind {
        FamilyKind::Linear => t.linear.iter().map(|p| p.set.as_str()).collect(),
        FamilyKind::Sweep { .. } => t
            .observables
            .iter()
            .filter(|o| o.realization < 0 && Some(&o.mode) == declared.mode.as_ref())
            .map(|o| o.set.as_str())
            .collect(),
    };
    sets.into_iter()
        .map(|set| Family {
            set: set.to_string(),
            ..declared.clone()
        })
        .collect()
}

/// The `across_families` cell of row `id`: its rule on every family of its kind, the median,
/// the worst and how many are inside the paper tolerance; empty for rows not extended.
pub fn across_families(
    t: &Tables,
    id: &str,
    fams: &BTreeMap<String, Family>,
    s: &FitOptions,
) -> String {
    let (Some(c), Some(kind), Some(declared)) = (spec(id), family_kind(id), fams.get(id)) else {
        return String::new();
    };
    if c.kind != RowKind::Scored || NAMES_ITS_NETWORK.contains(&id) {
        return String::new();
    }
    let values: Vec<(String, f64)> = families_like(t, declared, kind)
        .iter()
        .map(|f| (f.set.clone(), measure_family(t, id, f, s).value))
        .collect();
    summarize(
        &values,
        |x| c.tolerance.shortfall(x),
        |x| c.tolerance.contains(x),
    )
}

/// "set value; …; median m of n measured; worst w (set); k of n inside the paper tolerance".
fn summarize(
    values: &[(String, f64)],
    shortfall: impl Fn(f64) -> f64,
    inside: impl Fn(f64) -> bool,
) -> String {
    let mut parts: Vec<String> = values
        .iter()
        .map(|(set, v)| match v.is_finite() {
            true => format!("{set} {}", sig(*v)),
            false => format!("{set} not measured"),
        })
        .collect();
    let measured: Vec<&(String, f64)> = values.iter().filter(|(_, v)| v.is_finite()).collect();
    let xs: Vec<f64> = measured.iter().map(|(_, v)| *v).collect();
    if let Some(m) = median(&xs) {
        let worst = measured
            .iter()
            .max_by(|a, b| shortfall(a.1).total_cmp(&shortfall(b.1)))
            .expect("a median implies a measured family");
        let n_in = xs.iter().filter(|&&x| inside(x)).count();
        parts.push(format!(
            "median {} of {} measured; worst {} ({}); {n_in} of {} inside the paper tolerance",
            sig(m),
            xs.len(),
            sig(worst.1),
            worst.0,
            xs.len()
        ));
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::scorecard::measures::tests::lin;

    fn settings() -> FitOptions {
        FitOptions {
            resamples: 20,
            seed: 1,
            kappa_tilde_max: f64::INFINITY,
        }
    }

    #[test]
    fn the_declared_family_passes_and_another_family_is_reported_as_the_worst() {
        let mut t = Tables::default();
        for r in 0..2 {
            for i in 0..7 {
                let kappa_tilde = 1e-6 * 10f64.powi(i);
                t.linear.push(lin(
                    "good",
                    r,
                    kappa_tilde,
                    0.4 * kappa_tilde / (kappa_tilde + 2e-3),
                ));
                // G ∝ κ̃^½: the bend-branch slope is 0.5, outside 1 ± 0.05.
                t.linear
                    .push(lin("bad", r, kappa_tilde, kappa_tilde.sqrt()));
            }
        }
        let declared = Family {
            set: "good".into(),
            protocol: None,
            mode: None,
        };
        let fams = BTreeMap::from([("g_kappa_bend".to_string(), declared)]);
        assert_eq!(scope("g_kappa_bend", &fams), "one set: good");
        let cell = across_families(&t, "g_kappa_bend", &fams, &settings());
        assert!(cell.starts_with("bad 0.500; good 0.99"), "{cell}");
        assert!(cell.contains("worst 0.500 (bad); 1 of 2 inside"), "{cell}");
        // Not extended: rows across families, and a claim that names its network.
        assert_eq!(
            across_families(&t, "chi_l_exponent", &fams, &settings()),
            ""
        );
        assert_eq!(scope("chi_l_exponent", &fams), "across families");
        assert_eq!(
            across_families(&t, "softening_absent_z32", &fams, &settings()),
            ""
        );
    }

    #[test]
    fn a_family_that_does_not_measure_is_named_and_left_out_of_the_median() {
        let values = [
            ("a".to_string(), 1.0),
            ("b".to_string(), f64::NAN),
            ("c".to_string(), 3.0),
        ];
        let cell = summarize(&values, |x| (x - 1.0).abs(), |x| x < 2.0);
        assert_eq!(
            cell,
            "a 1.00; b not measured; c 3.00; median 2.00 of 2 measured; worst 3.00 (c); 1 of 2 inside the paper tolerance"
        );
    }
}
