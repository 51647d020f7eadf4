//! `fibernet rigidity`: γ_c of one stored network by the cone program, and optionally the
//! κ = 0 energy density, σ, τ and K at one strain.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;

use super::energy::{SWEEP_POLISH, min_energy};
use super::reduce::reduce;
use super::rigidity::{TAUT_FRACTION, critical_strain_of};
use super::solver::ordering_for;
use super::stiffness::{AMBIGUOUS_STRETCH, stiffness};
use crate::linalg::Ordering;
use crate::network::io::read_network;

/// γ_c at κ = 0 of a network written by `fibernet generate` (a second-order cone program).
#[derive(Args, Clone, Debug)]
pub struct RigidityArgs {
    /// Network directory (nodes/segments/hinges Parquet tables).
    #[arg(long, value_name = "DIR")]
    pub network: PathBuf,
    /// Shear direction, +1 or -1.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub direction: f64,
    /// Also solve the κ = 0 energy minimum (conic QP) at this applied shear (signed).
    #[arg(long, allow_negative_numbers = true)]
    pub gamma: Option<f64>,
    /// Ordering of the KKT matrix and the Hessians (default: the pipeline's, metis in 3D and
    /// amd in 2D).
    #[arg(long, value_enum)]
    pub ordering: Option<Ordering>,
}

pub fn run_rigidity(a: &RigidityArgs) -> Result<()> {
    if a.direction.abs() != 1.0 {
        bail!("--direction {}: must be +1 or -1", a.direction);
    }
    let net = read_network(&a.network)?;
    let ordering = a.ordering.unwrap_or(ordering_for(net.dim));
    let reduced = reduce(&net)?;
    let r = critical_strain_of(&net, &reduced, a.direction, ordering)?;
    println!(
        "gamma_c          {:.12e}  (direction {:+})",
        r.gamma_c, r.direction
    );
    println!(
        "status           {} after {} iterations",
        r.status, r.iterations
    );
    println!(
        "duality gap      {:.3e} abs, {:.3e} rel",
        r.gap_abs, r.gap_rel
    );
    println!(
        "taut             {} cables of {}, {} segments of {} (tension > {TAUT_FRACTION:e} of max)",
        r.n_taut_cables,
        r.n_cables,
        r.n_taut_segments,
        net.segments.len()
    );
    println!("backbone fibers  {}", r.backbone_fibers);
    println!(
        "force residual   {:.3e} (dual self-stress, relative to its largest force)",
        r.force_residual
    );
    println!(
        "time             {:.3} s solver, {:.3} s in all (ordering {})",
        r.solve_time,
        r.wall_time,
        ordering.as_str()
    );
    if let Some(g) = a.gamma {
        let e = min_energy(&reduced, g, 1.0, SWEEP_POLISH, ordering)?;
        let k = stiffness(&reduced, &e, ordering)?;
        println!(
            "at gamma {g}: {} after {} iterations, {:.3} s",
            e.status, e.iterations, e.solve_time
        );
        println!("  energy density {:.12e}", e.energy_density);
        println!("  sigma          {:.12e}", e.sigma);
        println!("  tau            {:.12e}", e.tau);
        println!(
            "  polish         {} Newton steps, force residual {:.1e}{}",
            e.polish_iterations,
            e.polish_residual,
            if e.polished {
                ""
            } else {
                ": not converged, its last state kept"
            }
        );
        println!("  K              {:.12e} ({} taut cables)", k.k, k.n_taut);
        if k.ambiguous {
            println!(
                "  K is ambiguous: {:.12e} without the {} cables stretched by ≤ {AMBIGUOUS_STRETCH:e} ℓ",
                k.k_without_ambiguous, k.n_ambiguous
            );
        }
    }
    Ok(())
}
