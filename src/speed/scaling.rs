//! A scaling series: the default setting on one family at several sizes, and the exponent of
//! its cost per strain step in the number of nodes.

use anyhow::Result;

use super::params::BenchScaling;
use super::row::BenchRow;
use super::runner::Sweeps;
use crate::analysis::regression::power_law;
use crate::io::schema::col;
use crate::mechanics::Material;
use crate::network::{NetworkSpec, generate};

/// A scaling task: the default setting at each size, `samples` repeats, and the log–log OLS
/// exponent of cost per strain step against the number of nodes.
pub fn run_scaling(p: &BenchScaling) -> Result<Vec<BenchRow>> {
    let (set, kappa_tilde, default) = (p.set.as_str(), p.kappa_tilde, p.common.default);
    let mut out = Vec::new();
    for &size in &p.sizes {
        let spec = NetworkSpec {
            arch: p.arch.at_size(size),
            target: p.target,
        };
        let g = generate(&spec, p.seed)
            .map_err(|e| anyhow::anyhow!("scaling network `{set}` at size {size}: {e}"))?;
        let material = Material::new(1.0, p.arch.kappa(kappa_tilde, g.stats.l_c))?;
        let sweeps = Sweeps::of(&p.common, material);
        for repeat in 0..p.common.samples {
            let (rows, wall) = sweeps.run(&g.network, &default, sweeps.gammas(&default), None)?;
            let mut r = BenchRow::measured(
                "scaling",
                g.stats.n_nodes as u64,
                kappa_tilde,
                default,
                repeat,
                &rows,
                wall,
            );
            r.is_default = true;
            out.push(r);
        }
    }
    let n: Vec<f64> = out.iter().map(|r| r.n_nodes as f64).collect();
    let c: Vec<f64> = out.iter().map(BenchRow::cost_per_step_s).collect();
    let (e, se) = power_law(col::COST_PER_STEP_S, &n, &c)
        .map_or((f64::NAN, f64::NAN), |f| (f.slope, f.slope_se));
    out.iter_mut()
        .for_each(|r| (r.scaling_exponent, r.scaling_exponent_se) = (e, se));
    Ok(out)
}
