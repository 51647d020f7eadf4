//! `fibernet generate`: one network from flags, written as Parquet tables into a directory.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;

use super::error::NetworkError;
use super::generate::generate;
use super::io::write_network;
use super::spec::{Arch, Architecture, NetworkSpec, Target};

/// Generate one network and write DIR/nodes.parquet, DIR/segments.parquet, DIR/hinges.parquet.
/// Give exactly one of --p, --density, --z, --l-over-lc.
#[derive(Args, Clone, Debug)]
pub struct GenerateArgs {
    /// Network architecture.
    #[arg(long, value_enum)]
    pub arch: Arch,
    /// Box side W: triangular = vertices per side (even integer in [4, 4096], spacing ℓ₀ = 1);
    /// mikado = side in rod lengths L (real in [1, 1000]).
    #[arg(long = "W", value_name = "W", allow_negative_numbers = true)]
    pub w: Option<f64>,
    /// FCC conventional cells per side (integer in [2, 256]; box side n·√2 ℓ₀).
    #[arg(long)]
    pub n: Option<usize>,
    /// Lattices: bond probability p = 1 − q, dimensionless in (0, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub p: Option<f64>,
    /// Mikado: rod density nL² (rods per area times L²), dimensionless in (0, 100].
    #[arg(long, allow_negative_numbers = true)]
    pub density: Option<f64>,
    /// Target mean cross-link connectivity z, dimensionless in (2, 4); solves for p or nL².
    #[arg(long, allow_negative_numbers = true)]
    pub z: Option<f64>,
    /// Target cross-linking density L/l_c, dimensionless in (1, 1000]; solves for p or nL².
    #[arg(
        long = "l-over-lc",
        value_name = "L_OVER_LC",
        allow_negative_numbers = true
    )]
    pub l_over_lc: Option<f64>,
    /// Random seed (any u64); the same flags and seed give byte-identical files.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

impl GenerateArgs {
    /// The spec these flags describe, or an error naming the flag at fault.
    pub fn spec(&self) -> Result<NetworkSpec> {
        let targets: Vec<Target> = [
            self.p.map(Target::P),
            self.density.map(Target::Density),
            self.z.map(Target::Z),
            self.l_over_lc.map(Target::LOverLc),
        ]
        .into_iter()
        .flatten()
        .collect();
        let [target] = targets[..] else {
            bail!(
                "give exactly one of --p, --density, --z, --l-over-lc (got {})",
                targets.len()
            );
        };
        let arch = match self.arch {
            Arch::Triangular => {
                let Some(w) = self.w else {
                    bail!("--W is required for --arch triangular (even integer in [4, 4096])")
                };
                if w.fract() != 0.0 || w < 0.0 {
                    return Err(NetworkError::range(
                        "W",
                        w,
                        "an even integer in [4, 4096] (triangular lattice)",
                    )
                    .into());
                }
                Architecture::Triangular { w: w as usize }
            }
            Arch::Fcc => {
                let Some(n) = self.n else {
                    bail!("--n is required for --arch fcc (integer in [2, 256])")
                };
                Architecture::Fcc { n }
            }
            Arch::Fcc111 => {
                let Some(n) = self.n else {
                    bail!("--n is required for --arch fcc111 (integer in [3, 256])")
                };
                Architecture::Fcc111 { n }
            }
            Arch::Mikado => {
                let Some(w) = self.w else {
                    bail!("--W is required for --arch mikado (real in [1, 1000])")
                };
                Architecture::Mikado { w }
            }
        };
        let spec = NetworkSpec { arch, target };
        spec.validate()?;
        Ok(spec)
    }
}

/// Run `fibernet generate`: build the network and write its three tables into `--out`.
pub fn run_generate(a: &GenerateArgs) -> Result<()> {
    let spec = a.spec()?;
    let g = generate(&spec, a.seed)?;
    let params = match spec.arch {
        Architecture::Triangular { w } => format!("W={w}"),
        Architecture::Fcc { n } | Architecture::Fcc111 { n } => format!("n={n}"),
        Architecture::Mikado { w } => format!("W={w:?}"),
    };
    let target = match spec.target {
        Target::P(v) => format!("p={v:?}"),
        Target::Density(v) => format!("density={v:?}"),
        Target::Z(v) => format!("z={v:?}"),
        Target::LOverLc(v) => format!("l_over_lc={v:?}"),
    };
    let extra = [
        ("fibernet.arch".to_string(), spec.arch.name().to_string()),
        ("fibernet.params".to_string(), format!("{params},{target}")),
        ("fibernet.seed".to_string(), a.seed.to_string()),
        (
            "fibernet.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
    ];
    write_network(&a.out, &g, &extra)?;
    let s = &g.stats;
    println!(
        "{}: {} nodes ({} cross-links), {} segments, {} fibers; z = {:.4}, L/l_c = {:.4}, rho_tilde = {:.4}, G_aff = {:.5} -> {}",
        spec.arch.name(),
        s.n_nodes,
        s.n_crosslinks,
        s.n_segments,
        s.n_fibers,
        s.z,
        s.l_over_lc,
        s.rho_tilde,
        s.g_aff,
        a.out.display()
    );
    Ok(())
}
