//! The table adapters: sweeps rows → realizations → ensemble curve → curves table and back,
//! and the column names of the observables, fits and claims tables (docs/tables.md).

use std::collections::BTreeMap;

use fibernet::analysis::ensemble::ensemble_curve;
use fibernet::analysis::frames::{
    FitRow, ObservableRow, claims_frame, curves_frame, curves_from_frame, fits_frame,
    observables_frame, observables_from_frame, series_from_sweeps,
};
use fibernet::analysis::scorecard::claims::scorecard;
use fibernet::io::schema;
use polars::prelude::{Column, DataFrame};

fn names(df: &DataFrame) -> Vec<String> {
    df.get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn sweeps() -> DataFrame {
    let mut cols: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    let mut strs: BTreeMap<&str, Vec<String>> = BTreeMap::new();
    for real in 0..2 {
        for dir in [1.0, -1.0] {
            for step in 0..4 {
                let g = 0.01 * (step + 1) as f64;
                let odd = if real == 0 { 0.5 } else { -0.5 };
                for (c, v) in [
                    ("kappa_tilde", 1e-4),
                    ("realization", real as f64),
                    ("direction", dir),
                    ("step", step as f64),
                    ("gamma", dir * g),
                    ("sigma", dir * g),
                    ("tau", -g * g + odd * dir * g),
                    ("stiffness", 1.0),
                    ("u_stretch", 0.0),
                    ("u_bend", g * g),
                    ("excess_length", 0.1 * g * g),
                ] {
                    cols.entry(c).or_default().push(v);
                }
                let status = if real == 1 && step == 3 && dir < 0.0 {
                    "max_iterations"
                } else {
                    "converged"
                };
                for (c, v) in [
                    ("set", "lat"),
                    ("arch", "triangular"),
                    ("mode", "fixed"),
                    ("status", status),
                ] {
                    strs.entry(c).or_default().push(v.to_string());
                }
            }
        }
    }
    let mut all: Vec<Column> = strs
        .into_iter()
        .map(|(k, v)| Column::new(k.into(), v))
        .collect();
    all.extend(cols.into_iter().map(|(k, v)| Column::new(k.into(), v)));
    DataFrame::new(16, all).unwrap()
}

#[test]
fn sweeps_to_curves_and_back() {
    let grouped = series_from_sweeps(&sweeps()).unwrap();
    assert_eq!(grouped.len(), 1);
    assert_eq!(grouped[0].1.len(), 4, "two realizations × two directions");
    let curve = ensemble_curve(&grouped[0].1).unwrap();
    assert_eq!(curve.len(), 4, "no strain is dropped");
    assert!(
        !curve[3].resolved && curve[3].n == 1 && curve[3].stiffness.is_nan(),
        "the strain with an unconverged step is kept as unresolved"
    );
    assert!(
        curve[..3]
            .iter()
            .all(|p| p.resolved && (p.tau + p.gamma * p.gamma).abs() < 1e-15),
        "±γ removes the odd part of τ"
    );
    let table = vec![(grouped[0].0.clone(), curve)];
    let df = curves_frame(&table).unwrap();
    assert_eq!(names(&df), schema::CURVES);
    // NaN ≠ NaN: compare the printed rows (NaN prints as NaN on both sides).
    assert_eq!(
        format!("{:?}", curves_from_frame(&df).unwrap()),
        format!("{table:?}")
    );
}

#[test]
fn result_tables_have_the_documented_columns() {
    let row = ObservableRow {
        gamma_0_rule: "none".into(),
        gamma_0_k2g: Some(0.1),
        gamma_c: Some(0.2),
        gamma_c_sweeps: 3,
        gamma_c_note: "r1: no rigid step".into(),
        window_points: Some(9),
        ..Default::default()
    };
    let obs = observables_frame(std::slice::from_ref(&row)).unwrap();
    assert_eq!(names(&obs), schema::OBSERVABLES);
    assert_eq!(observables_from_frame(&obs).unwrap(), [row], "round trip");
    assert_eq!(
        obs.column("gamma_0").unwrap().null_count(),
        1,
        "not measured is null, not NaN"
    );
    let fits = fits_frame(&[FitRow {
        quantity: "zeta".into(),
        scope: "lat".into(),
        value: 1.0,
        stderr: 0.1,
        ci_low: 0.8,
        ci_high: 1.2,
        n: 5,
        method: "collapse".into(),
    }])
    .unwrap();
    assert_eq!(names(&fits), schema::FITS);
    let claims = claims_frame(&scorecard(&BTreeMap::new(), &BTreeMap::new(), "ci")).unwrap();
    // the claims stage adds ci_pass to the scorecard frame
    let mut claim_columns = names(&claims);
    claim_columns.push("ci_pass".to_string());
    assert_eq!(claim_columns, schema::CLAIMS);
    assert_eq!(
        claims.column("measured").unwrap().null_count(),
        claims.height()
    );
}
