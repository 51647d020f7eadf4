//! `fibernet sweep`: arguments, validation and the written table.

mod sweep_support;

use clap::Parser;
use fibernet::network::generate::generate;
use fibernet::network::io::write_network;
use fibernet::network::spec::{Architecture, NetworkSpec, Target};
use fibernet::sweep::{SweepArgs, run_sweep_cmd};

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    sweep: SweepArgs,
}

fn args(extra: &[&str], net: &str, out: &str) -> SweepArgs {
    let mut v = vec![
        "sweep",
        "--network",
        net,
        "--out",
        out,
        "--kappa",
        "1e-2",
        "--gamma-min",
        "1e-2",
        "--gamma-max",
        "0.1",
        "--per-decade",
        "2",
    ];
    v.extend_from_slice(extra);
    Cli::parse_from(v).sweep
}

#[test]
fn writes_one_row_per_strain_with_the_documented_columns() {
    let dir = tempfile::tempdir().unwrap();
    let g = generate(
        &NetworkSpec {
            arch: Architecture::Triangular { w: 8 },
            target: Target::Z(3.4),
        },
        1,
    )
    .unwrap();
    let net_dir = dir.path().join("net");
    write_network(&net_dir, &g, &[]).unwrap();
    let out = dir.path().join("sweep.parquet");
    run_sweep_cmd(&args(
        &["--direction", "-1"],
        net_dir.to_str().unwrap(),
        out.to_str().unwrap(),
    ))
    .unwrap();
    let (df, meta) = fibernet::io::parquet::read(&out).unwrap();
    assert_eq!(df.height(), 3);
    for c in [
        "step",
        "gamma",
        "eps",
        "energy_density",
        "u_stretch",
        "u_bend",
        "sigma",
        "tau",
        "k",
        "k_fd",
        "excess_length",
        "status",
        "residual",
        "iterations",
        "grad_evals",
        "linear_solves",
        "wall_time_s",
        "mode",
        "direction",
    ] {
        assert!(df.column(c).is_ok(), "missing column {c}");
    }
    let gamma = df.column("gamma").unwrap().f64().unwrap().get(0).unwrap();
    assert_eq!(gamma, -1e-2);
    assert!(meta.contains_key("fibernet.version"));
}

#[test]
fn bad_arguments_name_the_parameter() {
    let e = args(&["--mode", "prestrain", "--eps0", "0.05"], "x", "y")
        .protocol()
        .unwrap_err();
    assert!(e.to_string().contains("eps0"), "{e}");
    let e = args(&["--direction", "2"], "x", "y")
        .protocol()
        .unwrap_err();
    assert!(e.to_string().contains("direction"), "{e}");
    let mut a = args(&[], "x", "y");
    a.gamma_min = -1.0;
    assert!(a.protocol().unwrap_err().to_string().contains("gamma_min"));
    let e = run_sweep_cmd(&args(&[], "/nonexistent/network", "y")).unwrap_err();
    assert!(format!("{e:#}").contains("/nonexistent/network"));
}
