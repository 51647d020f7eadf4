//! Synthetic stages and a tiny profile for the pipeline tests. The stages stand in for the
//! science (which is not on this branch) with the same graph shape and deterministic,
//! seed-driven numbers.
#![allow(dead_code)]

use std::path::Path;
use std::time::Duration;

use anyhow::Result;
use fibernet::pipeline::key::Params;
use fibernet::pipeline::plan_progress::ProfileProgress;
use fibernet::pipeline::stage::{Registry, Stage, TaskCtx};
use fibernet::pipeline::tree::{PublishDir, Tree};
use fibernet::stages::documents::splice;
use fibernet::sweep::StrainGrid;
use polars::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

type RunFn = fn(&TaskCtx, &[DataFrame]) -> Result<DataFrame>;

pub struct Synth {
    pub name: &'static str,
    pub version: u32,
    pub tidy: Option<&'static str>,
    pub publishes: Option<PublishDir>,
    pub f: RunFn,
}

impl Stage for Synth {
    fn name(&self) -> &str {
        self.name
    }
    fn version(&self) -> u32 {
        self.version
    }
    fn tidy_table(&self) -> Option<&str> {
        self.tidy
    }
    fn publishes(&self) -> Option<PublishDir> {
        self.publishes
    }
    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        (self.f)(ctx, inputs)
    }
}

fn f64_param(p: &Params, k: &str) -> f64 {
    p[k].as_float()
        .or_else(|| p[k].as_integer().map(|i| i as f64))
        .unwrap()
}

fn col_sum(df: &DataFrame, c: &str) -> f64 {
    df.column(c)
        .unwrap()
        .f64()
        .unwrap()
        .into_no_null_iter()
        .sum()
}

fn generate(ctx: &TaskCtx, _: &[DataFrame]) -> Result<DataFrame> {
    let mut rng = ChaCha8Rng::seed_from_u64(ctx.params["seed"].as_integer().unwrap() as u64);
    let x: Vec<f64> = (0..8).map(|_| rng.random::<f64>()).collect();
    std::fs::write(ctx.files.join("network.txt"), format!("{x:?}"))?;
    Ok(df!("x" => x)?)
}

/// Reads the network file its generate input stored, to exercise task file directories.
fn linear(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    let text = std::fs::read_to_string(ctx.input_files[0].join("network.txt"))?;
    anyhow::ensure!(
        text == format!(
            "{:?}",
            inputs[0]
                .column("x")?
                .f64()?
                .into_no_null_iter()
                .collect::<Vec<_>>()
        )
    );
    let g = col_sum(&inputs[0], "x") * f64_param(ctx.params, "kappa_tilde");
    Ok(df!("kappa_tilde" => [f64_param(ctx.params, "kappa_tilde")], "g" => [g])?)
}

/// Sleeps FIBERNET_TEST_SLOW_MS per task when set (for the kill and lock tests).
fn sweep(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    if let Some(ms) = std::env::var("FIBERNET_TEST_SLOW_MS")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        std::thread::sleep(Duration::from_millis(ms));
    }
    let p = ctx.params;
    let gammas = StrainGrid {
        gamma_min: f64_param(p, "gamma_min"),
        gamma_max: f64_param(p, "gamma_max"),
        per_decade: f64_param(p, "per_decade") as u32,
    }
    .steps();
    let (kappa_tilde, d, s) = (
        f64_param(p, "kappa_tilde"),
        f64_param(p, "direction"),
        col_sum(&inputs[0], "x"),
    );
    anyhow::ensure!(
        kappa_tilde != FAILING_KAPPA,
        "synthetic failure at kappa_tilde = {kappa_tilde}"
    );
    let sigma: Vec<f64> = gammas
        .iter()
        .map(|g| d * s * (kappa_tilde + g * g))
        .collect();
    let n = gammas.len();
    Ok(df!(
        "set" => vec![p["set"].as_str().unwrap(); n],
        "realization" => vec![p["realization"].as_integer().unwrap(); n],
        "kappa_tilde" => vec![kappa_tilde; n],
        "direction" => vec![d; n],
        "gamma" => gammas,
        "sigma" => sigma
    )?)
}

/// γ_c of one realization and direction: the network's x sum over the direction.
fn rigidity(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    let d = f64_param(ctx.params, "direction");
    Ok(df!("gamma_c" => [col_sum(&inputs[0], "x") * d])?)
}

/// Ensemble curve: the summed σ of its sweeps (and no `mean_abs_sigma` weight for fits).
fn curves(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    let total: f64 = inputs.iter().map(|d| col_sum(d, "sigma")).sum();
    Ok(
        df!("kappa_tilde" => [f64_param(ctx.params, "kappa_tilde")], "sigma" => [total], "mean_abs_sigma" => [0.0])?,
    )
}

fn global(_: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    Ok(df!("quantity" => ["n_inputs"], "value" => [inputs.len() as f64])?)
}

/// Mean |σ| of the curves and sweeps (the rigidity inputs carry no σ).
fn extract(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    let with_sigma: Vec<&DataFrame> = inputs
        .iter()
        .zip(ctx.input_stages)
        .filter(|(_, s)| **s != "rigidity")
        .map(|(d, _)| d)
        .collect();
    let total: f64 = with_sigma.iter().map(|d| col_sum(d, "sigma").abs()).sum();
    Ok(
        df!("kappa_tilde" => [f64_param(ctx.params, "kappa_tilde")], "mean_abs_sigma" => [total / with_sigma.len() as f64])?,
    )
}

fn fit(_: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    let v: f64 = inputs.iter().map(|d| col_sum(d, "mean_abs_sigma")).sum();
    Ok(df!("quantity" => ["sum"], "value" => [v])?)
}

/// Fails when FIBERNET_TEST_FAIL_CLAIMS is set, standing in for a failed exponent check.
fn claims(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    anyhow::ensure!(
        std::env::var_os("FIBERNET_TEST_FAIL_CLAIMS").is_none(),
        "check `zeta` failed: measured 0.9, allowed 0.75 ± 0.05"
    );
    let df = df!("profile" => [ctx.params["profile"].as_str().unwrap()], "n_inputs" => [inputs.len() as i64])?;
    std::fs::write(
        ctx.files.join("CLAIMS.md"),
        format!("| zeta | 1.00 | {} inputs |\n", inputs.len()),
    )?;
    Ok(df)
}

/// "Plots" as text: the task's file <stem>.txt, published to figures/.
fn plot(ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
    let stem = ctx.params["stem"].as_str().unwrap();
    let text: String = inputs.iter().map(|d| format!("{d}\n")).collect();
    std::fs::write(
        ctx.files.join(format!("{stem}.txt")),
        format!("{}\n{text}", ctx.params),
    )?;
    Ok(df!("file" => [format!("figures/{stem}.txt")])?)
}

/// The synthetic documents: README.md's generated block holds the claims table's row count and
/// the stored and total tasks of each `[progress]` profile.
fn documents(out: &Tree, real: &Tree, progress: &[ProfileProgress]) -> Result<()> {
    let Ok(text) = std::fs::read_to_string(real.root.join("README.md")) else {
        return Ok(());
    };
    let path = out.results().join("claims.parquet");
    let Ok((claims, _)) = fibernet::io::parquet::read(&path) else {
        return Ok(());
    };
    let mut block = format!("claims rows: {}\n", claims.height());
    for p in progress {
        let (stored, total) = p
            .sets
            .values()
            .fold((0, 0), |(s, t), e| (s + e.stored, t + e.total));
        block.push_str(&format!("progress {}: {stored} of {total}\n", p.profile));
    }
    std::fs::write(out.root.join("README.md"), splice(&text, &block)?)?;
    Ok(())
}

/// The κ̃ at which the synthetic sweep fails (for the keep-going tests).
pub const FAILING_KAPPA: f64 = 0.5;

/// The synthetic registry; `sweep_version` lets a test bump a stage's code version.
pub fn registry(sweep_version: u32) -> Registry {
    let mut r = Registry::new();
    for s in [
        Synth {
            name: "generate",
            version: 1,
            tidy: None,
            publishes: None,
            f: generate,
        },
        Synth {
            name: "linear",
            version: 1,
            tidy: Some("linear"),
            publishes: None,
            f: linear,
        },
        Synth {
            name: "sweep",
            version: sweep_version,
            tidy: Some("sweeps"),
            publishes: None,
            f: sweep,
        },
        Synth {
            name: "rigidity",
            version: 1,
            tidy: Some("rigidity"),
            publishes: None,
            f: rigidity,
        },
        Synth {
            name: "curves",
            version: 1,
            tidy: Some("curves"),
            publishes: None,
            f: curves,
        },
        Synth {
            name: "extract",
            version: 1,
            tidy: Some("observables"),
            publishes: None,
            f: extract,
        },
        Synth {
            name: "globalfit",
            version: 1,
            tidy: Some("fits_global"),
            publishes: None,
            f: global,
        },
        Synth {
            name: "fit",
            version: 1,
            tidy: Some("fits"),
            publishes: None,
            f: fit,
        },
        Synth {
            name: "claims",
            version: 1,
            tidy: Some("claims"),
            publishes: Some(PublishDir::Results),
            f: claims,
        },
        Synth {
            name: "plot",
            version: 1,
            tidy: None,
            publishes: Some(PublishDir::Figures),
            f: plot,
        },
    ] {
        r.register(Box::new(s));
    }
    r.set_documents(documents);
    r
}

/// A tiny profile: 2 realizations, 2 κ̃ × 2 directions of sweeps, one linear figure.
/// 21 tasks: generate 2, sweep 8, curves 2, extract 2, fit 1, linear 2, fit/global 1, claims 1, plot 2.
pub const TINY: &str = r#"
[profile.tiny.networks.tri]
arch = "triangular"
size = 8
p = 0.6
realizations = 2
seed = 11

[profile.tiny.protocols.fixed]
gamma_min = 0.01
gamma_max = 1.0
per_decade = 2
kappa_tilde = [0.001, 0.01]
mode = "fixed"
directions = [1, -1]
solver = "newton"
tol = 1e-8

[profile.tiny.figures.sweepfig]
needs = [{ network = "tri", protocol = "fixed" }]
plot = { xscale = "log" }

[profile.tiny.figures.linfig]
needs = [{ network = "tri", linear = [0.01] }]
plot = { xscale = "linear" }
"#;

pub const TINY_TASKS: usize = 25;

pub fn write_config(dir: &Path, text: &str) -> std::path::PathBuf {
    let p = dir.join("pipeline.toml");
    std::fs::write(&p, text).unwrap();
    p
}
