//! The network a downstream task works on: read back from the files its generate input
//! stored (`nodes/segments/hinges.parquet`), with the generate row's descriptors.

use std::path::Path;

use anyhow::{Context, Result};
use polars::prelude::{DataFrame, DataType};

use crate::network::Arch;
use crate::network::graph::Network;
use crate::network::io::read_network;

/// The generate row's columns that every downstream table repeats.
#[derive(Clone, Debug)]
pub struct NetworkInfo {
    pub set: String,
    pub network: String,
    pub arch: Arch,
    pub realization: i64,
    pub z: f64,
    pub l_over_lc: f64,
    pub l_c: f64,
    pub rho_tilde: f64,
    pub g_aff: f64,
}

impl NetworkInfo {
    /// Read the descriptors from a generate row.
    pub fn from_row(row: &DataFrame) -> Result<Self> {
        let s = |c: &str| -> Result<String> {
            Ok(row
                .column(c)?
                .str()?
                .get(0)
                .with_context(|| format!("generate row: `{c}` is null"))?
                .to_string())
        };
        let f = |c: &str| -> Result<f64> {
            row.column(c)?
                .cast(&DataType::Float64)?
                .f64()?
                .get(0)
                .with_context(|| format!("generate row: `{c}` is null"))
        };
        Ok(NetworkInfo {
            set: s("set")?,
            network: s("network")?,
            arch: Arch::from_name(&s("arch")?).context("generate row: unknown `arch`")?,
            realization: f("realization")? as i64,
            z: f("z")?,
            l_over_lc: f("l_over_lc")?,
            l_c: f("l_c")?,
            rho_tilde: f("rho_tilde")?,
            g_aff: f("g_aff")?,
        })
    }
}

/// An unsigned integer column of a generate row (`seed`, `n_nodes`).
pub fn u64_of(row: &DataFrame, column: &str) -> Result<u64> {
    row.column(column)?
        .cast(&DataType::UInt64)?
        .u64()?
        .get(0)
        .with_context(|| format!("generate row: `{column}` is null"))
}

/// The network and its descriptors from a generate task's row and stored files.
pub fn load(row: &DataFrame, files: &Path) -> Result<(Network, NetworkInfo)> {
    let info = NetworkInfo::from_row(row)?;
    let net = read_network(files)
        .with_context(|| format!("reading the stored network {}", info.network))?;
    Ok((net, info))
}
