//! The cost of recorded refinement against the fixed grid, in one process (issue 16):
//!
//! ```text
//! cargo run --release --example record_cost -- W Z KAPPA_TILDE [SEED] [PER_DECADE]
//! ```
//!
//! On a 2D lattice of W × W vertices at connectivity Z, sweeps γ = 1e-3 … 10 at fixed ε with
//! κ = 0 and with κ = KAPPA_TILDE (μ = ℓ₀ = 1), each on the grid alone, with the default
//! `RecordRule`, and (κ̃ > 0) with the rule plus the stiffening-window rule up to the κ = 0
//! sweep's first rigid strain, as the pipeline runs them; prints iterations, wall time, rows,
//! the κ = 0 rigidity bracket and the recorded strains of the κ̃ curve inside (γ₀, γ_c), γ₀
//! where K first reaches 2G.

use std::time::Instant;

use anyhow::{Context, Result};
use fibernet::analysis::curve::rigidity::{GammaC, RigidityStep, gamma_c_bracket};
use fibernet::mechanics::Material;
use fibernet::minimize::Status;
use fibernet::network::generate::generate;
use fibernet::network::spec::{Architecture, NetworkSpec, Target};
use fibernet::network::stats::g_aff;
use fibernet::sweep::{RecordRule, StrainGrid, SweepProtocol, SweepRow, WindowRule, run_sweep};

fn arg<T: std::str::FromStr>(i: usize, default: Option<T>) -> Result<T> {
    match std::env::args().nth(i) {
        Some(s) => s
            .parse()
            .ok()
            .with_context(|| format!("argument {i}: {s:?}")),
        None => default.context("usage: record_cost W Z KAPPA_TILDE [SEED] [PER_DECADE]"),
    }
}

/// Rows, total iterations and wall time of one sweep.
fn sweep(
    net: &fibernet::network::graph::Network,
    p: &SweepProtocol,
) -> Result<(Vec<SweepRow>, usize, f64)> {
    let clock = Instant::now();
    let rows = run_sweep(net, p, &mut |_, _| {})?;
    let wall = clock.elapsed().as_secs_f64();
    Ok((rows.clone(), rows.iter().map(|r| r.iterations).sum(), wall))
}

fn main() -> Result<()> {
    let (w, z, kappa_tilde): (usize, f64, f64) = (arg(1, None)?, arg(2, None)?, arg(3, None)?);
    let (seed, per_decade): (u64, u32) = (arg(4, Some(1))?, arg(5, Some(6))?);
    let grid = StrainGrid {
        gamma_min: 1e-3,
        gamma_max: 10.0,
        per_decade,
    };
    let spec = NetworkSpec {
        arch: Architecture::Triangular { w },
        target: Target::Z(z),
    };
    let net = generate(&spec, seed)?.network;
    let g_aff = g_aff(&net);
    let mut bracket = None;
    for kappa in [0.0, kappa_tilde] {
        let mut p = SweepProtocol::new(Material::new(1.0, kappa)?, grid.steps());
        p.refine = false;
        p.tol = 1e-8;
        let (grid, it0, t0) = sweep(&net, &p)?;
        p.record_refine = Some(RecordRule::default());
        let (rec, it1, t1) = sweep(&net, &p)?;
        let inserted = rec.iter().filter(|r| r.inserted).count();
        println!(
            "κ = {kappa:e}: grid {} rows, {it0} iterations, {t0:.2} s; recorded {} rows \
             ({inserted} inserted), {it1} iterations, {t1:.2} s; ratio iterations {:.2}, wall {:.2}",
            grid.len(),
            rec.len(),
            it1 as f64 / it0 as f64,
            t1 / t0
        );
        if kappa == 0.0 {
            let steps: Vec<RigidityStep> = rec
                .iter()
                .map(|r| RigidityStep {
                    gamma: r.gamma,
                    stiffness: r.stiffness,
                    converged: r.status == Status::Converged,
                })
                .collect();
            let b = gamma_c_bracket(&steps, g_aff)?;
            println!("  κ = 0 rigidity: {b:?}");
            if let GammaC::Bracket(b) = b {
                bracket = Some(b);
            }
        } else if let Some(b) = bracket {
            p.window = Some(WindowRule::up_to(b.first_rigid));
            let (win, it2, t2) = sweep(&net, &p)?;
            println!(
                "  with the window rule: {} rows, {it2} iterations, {t2:.2} s; ratio to the grid: iterations {:.2}, wall {:.2}",
                win.len(),
                it2 as f64 / it0 as f64,
                t2 / t0
            );
            let (g, gc) = (rec[0].stiffness, b.centre());
            let Some(g0) = rec.iter().find(|r| r.stiffness >= 2.0 * g).map(|r| r.gamma) else {
                continue;
            };
            let inside =
                |rows: &[SweepRow]| rows.iter().filter(|r| r.gamma > g0 && r.gamma < gc).count();
            println!(
                "  γ₀ (K = 2G) {g0:.4}, γ_c {gc:.4}: {} grid strains inside, {} with the K rule, {} with the window",
                inside(&grid),
                inside(&rec),
                inside(&win)
            );
        }
    }
    Ok(())
}
