//! The committed paper-profile tables (results/*.parquet, written by the real stages) have
//! exactly the columns of `io::schema`, in order.

use std::path::Path;

use fibernet::io::schema;

fn columns_of(table: &str) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("results/{table}.parquet"));
    let (df, _) = fibernet::io::parquet::read(&path).unwrap();
    df.get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

#[test]
fn committed_tables_have_the_schema_columns() {
    for (t, cols) in [
        ("networks", schema::NETWORKS),
        ("linear", schema::LINEAR),
        ("curves", schema::CURVES),
        ("observables", schema::OBSERVABLES),
        ("fits", schema::FITS),
        ("fits_global", schema::FITS),
        ("claims", schema::CLAIMS),
    ] {
        assert_eq!(columns_of(t), cols, "results/{t}.parquet");
    }
    // The speed report is withdrawn while its stored bench tasks are of an older bench version
    // (README, "Speed against error"); once `make speed-report` republishes it, it is checked.
    if Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results/speed_vs_error.parquet")
        .exists()
    {
        assert_eq!(
            columns_of("speed_vs_error"),
            schema::speed_vs_error(),
            "results/speed_vs_error.parquet"
        );
    }
    let sweeps = columns_of("sweeps");
    assert_eq!(
        sweeps.last().map(String::as_str),
        Some(schema::col::INSERTED)
    );
    assert_eq!(
        &sweeps[..sweeps.len() - 1],
        schema::SWEEPS,
        "results/sweeps.parquet"
    );
}
