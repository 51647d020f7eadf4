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
        "--kappa-tilde",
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
        "stiffness",
        "stiffness_fd",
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
        .protocol(1e-2)
        .unwrap_err();
    assert!(e.to_string().contains("eps0"), "{e}");
    let e = args(&["--direction", "2"], "x", "y")
        .protocol(1e-2)
        .unwrap_err();
    assert!(e.to_string().contains("direction"), "{e}");
    let mut a = args(&[], "x", "y");
    a.gamma_min = -1.0;
    assert!(
        a.protocol(1e-2)
            .unwrap_err()
            .to_string()
            .contains("gamma_min")
    );
    let e = run_sweep_cmd(&args(&[], "/nonexistent/network", "y")).unwrap_err();
    assert!(format!("{e:#}").contains("/nonexistent/network"));
}

/// `fibernet sweep --network x --out y` plus `extra`, every other flag at its default.
fn bare(extra: &[&str]) -> Result<Cli, clap::Error> {
    let mut v = vec!["sweep", "--network", "x", "--out", "y"];
    v.extend_from_slice(extra);
    Cli::try_parse_from(v)
}

#[test]
fn kappa_tilde_and_kappa_are_exclusive_and_the_defaults_are_the_pipelines() {
    let both = bare(&["--kappa-tilde", "1e-3", "--kappa", "1e-3"]);
    assert!(both.is_err());
    let neither = bare(&[]);
    assert!(neither.is_err());
    let a = args(&[], "x", "y");
    let p = a.protocol(1e-2).unwrap();
    assert!(
        !p.refine,
        "the pipeline's protocols default to refine = false"
    );
    assert!(args(&["--refine"], "x", "y").protocol(1e-2).unwrap().refine);
    // The pipeline's grid: log-spaced from gamma_min, stopping at or below gamma_max.
    assert_eq!(p.gammas, a.grid().steps());
    // Grid, tolerance and refinement of the paper profile's fixed protocol (pipeline.toml).
    let toml: toml::Table = std::fs::read_to_string("pipeline.toml")
        .unwrap()
        .parse()
        .unwrap();
    let fixed = &toml["profile"]["paper"]["protocols"]["fixed"];
    let a = bare(&["--kappa-tilde", "1e-2"]).unwrap().sweep;
    let p = a.protocol(1e-2).unwrap();
    assert_eq!(a.gamma_min, fixed["gamma_min"].as_float().unwrap());
    assert_eq!(a.gamma_max, fixed["gamma_max"].as_float().unwrap());
    assert_eq!(
        i64::from(a.per_decade),
        fixed["per_decade"].as_integer().unwrap()
    );
    assert_eq!(a.tol, fixed["tol"].as_float().unwrap());
    assert_eq!(a.refine, fixed["refine"].as_bool().unwrap());
    assert_eq!(p.max_iter, 100_000, "the pipeline's max_iter default");
    let mut partial = args(&[], "x", "y");
    partial.gamma_max = 0.05;
    let g = partial.protocol(1e-2).unwrap().gammas;
    assert_eq!(g.len(), 2);
    assert!(*g.last().unwrap() < 0.05);
}

#[test]
fn kappa_tilde_is_kappa_on_a_lattice_and_kappa_tilde_l_c_squared_for_mikado() {
    let dir = tempfile::tempdir().unwrap();
    for (arch, target, name) in [
        (Architecture::Triangular { w: 8 }, Target::Z(3.4), "tri"),
        (Architecture::Mikado { w: 4.0 }, Target::Density(8.0), "mik"),
    ] {
        let g = generate(&NetworkSpec { arch, target }, 1).unwrap();
        let net_dir = dir.path().join(name);
        write_network(&net_dir, &g, &[]).unwrap();
        let (kind, l_c) = fibernet::network::io::read_arch_and_l_c(&net_dir).unwrap();
        assert_eq!(kind, arch.kind());
        assert_eq!(l_c, g.stats.l_c);
        let expected = if arch.is_lattice() {
            1e-3
        } else {
            1e-3 * l_c * l_c
        };
        assert_eq!(kind.kappa(1e-3, l_c), expected);
        if !arch.is_lattice() {
            assert!(
                (expected - 1e-3).abs() > 1e-6,
                "l_c = {l_c} should differ from 1"
            );
        }
    }
}
