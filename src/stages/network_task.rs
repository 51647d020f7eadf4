//! The network a task works on. A network is a pure function of its generation parameters
//! and seed, so downstream tasks rebuild it in memory from the generate task's row (the row
//! records those parameters) and check it against the recorded statistics.

use anyhow::{Context, Result, bail};
use polars::prelude::DataFrame;

use crate::network::{Architecture, Generated, NetworkSpec, Target, generate};

use super::params::{f64_of, i64_of, str_of};
use crate::pipeline::key::Params;

/// Columns of the generate row that identify the network.
pub struct NetworkId {
    pub set: String,
    pub arch: String,
    pub realization: i64,
}

/// The spec of a generate task from its parameters (`arch`, `size`, one target, `seed`).
pub fn spec_of(p: &Params) -> Result<(NetworkSpec, u64)> {
    let size = f64_of(p, "size")?;
    let arch = match str_of(p, "arch")? {
        "triangular" => Architecture::Triangular { w: size as usize },
        "fcc" => Architecture::Fcc { n: size as usize },
        "mikado" => Architecture::Mikado { w: size },
        other => bail!("task parameter `arch` = {other:?}: expected triangular | fcc | mikado"),
    };
    let target = if let Ok(v) = f64_of(p, "p") {
        Target::P(v)
    } else if let Ok(v) = f64_of(p, "z") {
        Target::Z(v)
    } else if let Ok(v) = f64_of(p, "l_over_lc") {
        Target::LOverLc(v)
    } else {
        Target::Density(f64_of(p, "density").context("a network needs one of p, z, l_over_lc, density")?)
    };
    Ok((NetworkSpec { arch, target }, i64_of(p, "seed")? as u64))
}

/// Rebuild the network recorded in a generate row and check its node and segment counts.
pub fn from_row(row: &DataFrame) -> Result<(Generated, NetworkId)> {
    let s = |c: &str| -> Result<String> {
        Ok(row.column(c)?.str()?.get(0).with_context(|| format!("generate row: `{c}` is null"))?.to_string())
    };
    let f = |c: &str| -> Result<f64> {
        row.column(c)?.cast(&polars::prelude::DataType::Float64)?.f64()?.get(0).with_context(|| format!("generate row: `{c}` is null"))
    };
    let mut p = Params::new();
    p.insert("arch".into(), s("arch")?.into());
    p.insert("size".into(), f("size")?.into());
    p.insert(s("target")?, f("target_value")?.into());
    p.insert("seed".into(), (f("seed")? as i64).into());
    let (spec, seed) = spec_of(&p)?;
    let g = generate(&spec, seed).map_err(|e| anyhow::anyhow!("{e}"))?;
    let (n_nodes, n_segments) = (f("n_nodes")? as usize, f("n_segments")? as usize);
    if g.stats.n_nodes != n_nodes || g.stats.n_segments != n_segments {
        bail!(
            "network {} r{} rebuilt with {} nodes / {} segments, but its generate row records {n_nodes} / {n_segments}",
            s("set")?,
            f("realization")?,
            g.stats.n_nodes,
            g.stats.n_segments
        );
    }
    let id = NetworkId { set: s("set")?, arch: s("arch")?, realization: f("realization")? as i64 };
    Ok((g, id))
}
