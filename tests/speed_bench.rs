//! The bench stage end to end on a tiny network: `fibernet run --stage bench` writes
//! `speed_vs_error.parquet` with the documented columns, the reference has zero error, and
//! the error of a sweep shrinks as its tolerance tightens.

use std::path::Path;
use std::process::Command;

use fibernet::io::parquet::read;
use polars::prelude::*;

const CONFIG: &str = r#"
[profile.t.networks.tri]
arch = "triangular"
size = 8
z = 3.4
realizations = 1
seed = 11

[profile.t.protocols.short]
gamma_min = 0.01
gamma_max = 1.0
per_decade = 2
kappa_tilde = [0.001]
mode = "fixed"
solver = "newton"
tol = 1e-8

[profile.t.bench]
networks = ["tri"]
kappa_tilde = [0.001]
protocol = "short"
solvers = ["newton"]
tols = [0.001, 1e-05, 1e-07]
per_decade = [2]
refine = [false, true]
reference_tol = 1e-10
reference_per_decade = 4
default = { solver = "newton", tol = 1e-05, per_decade = 2 }
samples = 1
max_iter = 20000
step_budget_s = 10.0
max_cost_ratio = 50.0
scaling = [{ network = "tri", sizes = [8, 10], kappa_tilde = 0.001 }]
"#;

const COLUMNS: [&str; 27] = [
    "set",
    "arch",
    "n_nodes",
    "kappa_tilde",
    "solver",
    "tol",
    "per_decade",
    "refine",
    "repeat",
    "is_reference",
    "is_default",
    "wall_time_ratio",
    "wall_time_s",
    "iterations",
    "grad_evals",
    "linear_solves",
    "steps",
    "cost_per_step_s",
    "err_sigma_max",
    "err_sigma_median",
    "err_tau_max",
    "err_tau_median",
    "err_stiffness_max",
    "err_stiffness_median",
    "err_g",
    "err_gamma_0",
    "err_gamma_c",
];

fn run_bench(dir: &Path) -> DataFrame {
    let config = dir.join("pipeline.toml");
    std::fs::write(&config, CONFIG).unwrap();
    let results = dir.join("results");
    let out = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args([
            "--results",
            results.to_str().unwrap(),
            "run",
            "--config",
            config.to_str().unwrap(),
        ])
        .args(["--profile", "t", "--stage", "bench", "--quiet"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    read(&results.join("speed_vs_error.parquet")).unwrap().0
}

fn f64s(df: &DataFrame, c: &str) -> Vec<f64> {
    let c = df.column(c).unwrap().cast(&DataType::Float64).unwrap();
    (0..c.len())
        .map(|i| c.f64().unwrap().get(i).unwrap_or(f64::NAN))
        .collect()
}

fn strs(df: &DataFrame, c: &str) -> Vec<String> {
    let c = df.column(c).unwrap().str().unwrap();
    (0..c.len())
        .map(|i| c.get(i).unwrap_or("").to_string())
        .collect()
}

fn bools(df: &DataFrame, c: &str) -> Vec<bool> {
    let c = df.column(c).unwrap().bool().unwrap();
    (0..c.len()).map(|i| c.get(i).unwrap_or(false)).collect()
}

#[test]
fn bench_table_has_zero_reference_error_and_errors_shrink_with_tol() {
    let dir = tempfile::tempdir().unwrap();
    let df = run_bench(dir.path());
    for c in COLUMNS.iter().chain(&[
        "err_chi",
        "series",
        "note",
        "n_unconverged",
        "scaling_exponent",
    ]) {
        assert!(df.column(c).is_ok(), "missing column {c}");
    }
    let (series, solver, tol) = (strs(&df, "series"), strs(&df, "solver"), f64s(&df, "tol"));
    let (is_ref, is_def) = (bools(&df, "is_reference"), bools(&df, "is_default"));
    let (err_stiffness, err_s, ratio) = (
        f64s(&df, "err_stiffness_max"),
        f64s(&df, "err_sigma_max"),
        f64s(&df, "wall_time_ratio"),
    );
    let cases: Vec<usize> = (0..df.height()).filter(|&i| series[i] == "case").collect();
    // 1 solver × 3 tols × 1 grid × refine off/on (the default among them) + the reference.
    assert_eq!(cases.len(), 7);
    let refine = bools(&df, "refine");
    assert_eq!(cases.iter().filter(|&&i| is_ref[i]).count(), 1);
    assert_eq!(cases.iter().filter(|&&i| is_def[i]).count(), 1);
    let r = *cases.iter().find(|&&i| is_ref[i]).unwrap();
    assert_eq!(
        (
            err_stiffness[r],
            err_s[r],
            f64s(&df, "err_tau_max")[r],
            f64s(&df, "err_g")[r]
        ),
        (0.0, 0.0, 0.0, 0.0)
    );
    let d = *cases.iter().find(|&&i| is_def[i]).unwrap();
    assert_eq!(ratio[d], 1.0);
    // Newton on the coarse grid: the error of K against the reference falls as tol tightens.
    let newton = |t: f64| {
        *cases
            .iter()
            .find(|&&i| solver[i] == "newton" && tol[i] == t && !refine[i] && !is_ref[i])
            .unwrap()
    };
    let (loose, tight) = (newton(1e-3), newton(1e-7));
    assert!(
        err_stiffness[tight] < err_stiffness[loose],
        "err_stiffness_max: tol 1e-7 gives {}, tol 1e-3 gives {}",
        err_stiffness[tight],
        err_stiffness[loose]
    );
    assert!(
        err_s[tight] < err_s[loose],
        "err_sigma_max: tol 1e-7 gives {}, tol 1e-3 gives {}",
        err_s[tight],
        err_s[loose]
    );
    // The scaling series: two sizes, one repeat each, a finite exponent on every row.
    let scaling: Vec<usize> = (0..df.height())
        .filter(|&i| series[i] == "scaling")
        .collect();
    assert_eq!(scaling.len(), 2);
    assert!(
        scaling
            .iter()
            .all(|&i| f64s(&df, "scaling_exponent")[i].is_finite())
    );
}

#[test]
fn bench_config_rejects_grids_that_do_not_nest() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("pipeline.toml");
    std::fs::write(
        &config,
        CONFIG.replace("reference_per_decade = 4", "reference_per_decade = 3"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args([
            "--results",
            dir.path().join("r").to_str().unwrap(),
            "run",
            "--config",
            config.to_str().unwrap(),
        ])
        .args(["--profile", "t", "--stage", "bench", "--dry-run"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("profile.t.bench.reference_per_decade")
            && err.contains("multiple of every per_decade"),
        "{err}"
    );
}
