//! `fibernet sweep`: an ad hoc strain sweep of one network, written as one Parquet table.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use indicatif::ProgressBar;

use super::conic_path::conic_path;
use super::driver::run_sweep;
use super::protocol::{Mode, Ordering, Solver, StrainGrid, SweepProtocol};
use super::row::rows_to_dataframe;
use crate::io::parquet::{Metadata, write_atomic};
use crate::mechanics::Material;
use crate::network::graph::Network;
use crate::network::io::{read_arch_and_l_c, read_network};

/// Arguments of `fibernet sweep`. The defaults are the pipeline's protocol defaults (Newton,
/// fixed boundaries, no adaptive substeps) and the strain grid is the pipeline's
/// (`StrainGrid::steps`).
#[derive(Clone, Debug, clap::Args)]
pub struct SweepArgs {
    /// Network directory as written by `fibernet generate`.
    #[arg(long)]
    pub network: PathBuf,
    /// Reduced bending rigidity κ̃ (Eq. 2): κ = κ̃ μ ℓ₀² on lattices, κ̃ μ l_c² for Mikado.
    #[arg(long, required_unless_present = "kappa", conflicts_with = "kappa")]
    pub kappa_tilde: Option<f64>,
    /// Bending rigidity κ itself (units μℓ₀²), instead of --kappa-tilde.
    #[arg(long)]
    pub kappa: Option<f64>,
    #[arg(long, default_value_t = 1e-3)]
    pub gamma_min: f64,
    #[arg(long, default_value_t = 10.0)]
    pub gamma_max: f64,
    /// Recorded strains per decade of the log grid.
    #[arg(long, default_value_t = 6)]
    pub per_decade: u32,
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, value_enum, default_value_t = Mode::Fixed)]
    pub mode: Mode,
    /// Normal compression ε₀ before shearing (mode prestrain), 0 < eps0 < 0.01.
    #[arg(long, default_value_t = 0.005)]
    pub eps0: f64,
    #[arg(long, value_enum, default_value_t = Solver::Newton)]
    pub solver: Solver,
    /// Fill-reducing ordering of the factorizations (metis: less fill on 3D networks).
    #[arg(long, value_enum, default_value_t = Ordering::Amd)]
    pub ordering: Ordering,
    /// Tolerance on the scale-invariant force residual.
    #[arg(long, default_value_t = 1e-8)]
    pub tol: f64,
    #[arg(long, default_value_t = 100_000)]
    pub max_iter: usize,
    /// +1 or −1: shear by direction · γ.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub direction: f64,
    /// Insert adaptive substeps where a step fails its check (`sweep::refine`).
    #[arg(long, overrides_with = "no_refine")]
    pub refine: bool,
    /// Record the requested grid without adaptive substeps (the default).
    #[arg(long)]
    pub no_refine: bool,
    /// Seed of the buckling perturbation (mode prestrain).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// κ = 0 by the cone program (`sweep::conic_path`: each strain solved on its own; needs
    /// κ = 0 and --mode fixed; --solver, --tol, --refine unused; --ordering orders the KKT
    /// matrix and the Hessians: the pipeline uses metis in 3D, amd in 2D).
    #[arg(long)]
    pub conic: bool,
}

impl SweepArgs {
    /// The strain grid of the sweep.
    pub fn grid(&self) -> StrainGrid {
        StrainGrid {
            gamma_min: self.gamma_min,
            gamma_max: self.gamma_max,
            per_decade: self.per_decade,
        }
    }

    /// The protocol at bending rigidity `kappa`.
    pub fn protocol(&self, kappa: f64) -> Result<SweepProtocol> {
        let grid = self.grid();
        grid.validate()?;
        let p = SweepProtocol {
            material: Material::new(1.0, kappa)?,
            gammas: grid.steps(),
            direction: self.direction,
            mode: self.mode,
            eps0: self.eps0,
            solver: self.solver,
            ordering: self.ordering,
            tol: self.tol,
            max_iter: self.max_iter,
            refine: self.refine,
            record_refine: None,
            window: None,
            seed: self.seed,
            deadline: None,
        };
        p.validate()?;
        Ok(p)
    }

    /// κ: `--kappa`, or `--kappa-tilde` converted for the stored network's architecture.
    fn kappa(&self) -> Result<f64> {
        match (self.kappa_tilde, self.kappa) {
            (_, Some(kappa)) => Ok(kappa),
            (Some(kappa_tilde), None) => {
                let (arch, l_c) = read_arch_and_l_c(&self.network)
                    .with_context(|| format!("reading network {}", self.network.display()))?;
                Ok(arch.kappa(kappa_tilde, l_c))
            }
            (None, None) => bail!("give --kappa-tilde (or --kappa)"),
        }
    }
}

/// Runs the sweep of `a.network` and writes `a.out`.
pub fn run_sweep_cmd(a: &SweepArgs) -> Result<()> {
    let net = read_network(&a.network)
        .with_context(|| format!("reading network {}", a.network.display()))?;
    let protocol = a.protocol(a.kappa()?)?;
    eprintln!("{}", a.summary(&net, &protocol));
    let rows = if a.conic {
        if protocol.material.kappa != 0.0 || protocol.mode != Mode::Fixed {
            bail!(
                "--conic solves κ = 0 with --mode fixed only (got κ = {}, mode {})",
                protocol.material.kappa,
                protocol.mode.as_str()
            );
        }
        let how = (protocol.direction, protocol.material.mu);
        conic_path(&net, &protocol.gammas, how, protocol.ordering)?
    } else {
        let bar = ProgressBar::new(protocol.gammas.len() as u64);
        let rows = run_sweep(&net, &protocol, &mut |done, _| {
            bar.set_position(done as u64)
        })?;
        bar.finish_and_clear();
        rows
    };
    let mut df = rows_to_dataframe(&rows, &protocol)?;
    let meta = Metadata::from([
        (
            "fibernet.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        (
            "fibernet.network".to_string(),
            a.network.display().to_string(),
        ),
        ("fibernet.params".to_string(), format!("{protocol:?}")),
    ]);
    write_atomic(&a.out, &mut df, &meta)
}

impl SweepArgs {
    /// What the sweep is about to do: network size, rigidity, strain grid, mode and solver.
    fn summary(&self, net: &Network, p: &SweepProtocol) -> String {
        let rigidity = match self.kappa_tilde {
            Some(kappa_tilde) if self.kappa.is_none() => {
                format!(
                    "kappa_tilde = {kappa_tilde:e} (kappa = {:e})",
                    p.material.kappa
                )
            }
            _ => format!("kappa = {:e}", p.material.kappa),
        };
        let g = self.grid();
        format!(
            "sweep {}: {} nodes, {} segments, {}D; {rigidity}; {} strains gamma = {:e} .. {:e} \
             ({} per decade, refine {}); mode {}, solver {} (tol {:e}, ordering {})",
            self.network.display(),
            net.n_nodes(),
            net.segments.len(),
            net.dim,
            p.gammas.len(),
            p.gammas[0],
            p.gammas[p.gammas.len() - 1],
            g.per_decade,
            p.refine,
            p.mode,
            p.solver,
            p.tol,
            p.ordering.as_str(),
        )
    }
}
