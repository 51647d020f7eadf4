//! Network tables: nodes.parquet, segments.parquet, hinges.parquet (schema in docs/tables.md).
//! The box, dimension, architecture, parameters, seed and stats are `fibernet.*` key-value
//! metadata of nodes.parquet.

use std::path::Path;

use anyhow::{Context, Result, bail};
use polars::prelude::{Column, DataFrame};

use super::generate::Generated;
use super::graph::{Hinge, Network, NodeKind, Segment};
use super::spec::Arch;
use crate::io::parquet::{Metadata, read, write_atomic};

const AXES: [&str; 3] = ["x", "y", "z"];
const SHIFTS: [&str; 3] = ["sx", "sy", "sz"];

fn ids(n: usize) -> Vec<u32> {
    (0..n as u32).collect()
}

/// Metadata describing `g`: dim, box, stats (every field) plus the caller's `extra` entries.
pub fn metadata(g: &Generated, extra: &[(String, String)]) -> Metadata {
    let net = &g.network;
    let s = &g.stats;
    let boxl: Vec<String> = net.box_lengths[..net.dim]
        .iter()
        .map(|l| format!("{l:?}"))
        .collect();
    let mut m = Metadata::new();
    let mut put = |k: &str, v: String| m.insert(format!("fibernet.{k}"), v);
    put("dim", net.dim.to_string());
    put("box", boxl.join(","));
    put("p_used", format!("{:?}", g.p_used));
    let (int, real) = (|v: usize| v.to_string(), |v: f64| format!("{v:?}"));
    for (k, v) in [
        ("n_nodes", int(s.n_nodes)),
        ("n_crosslinks", int(s.n_crosslinks)),
        ("n_phantoms", int(s.n_phantoms)),
        ("n_midpoints", int(s.n_midpoints)),
        ("n_segments", int(s.n_segments)),
        ("n_hinges", int(s.n_hinges)),
        ("n_fibers", int(s.n_fibers)),
        ("p", real(s.p)),
        ("density", real(s.density)),
        ("z", real(s.z)),
        ("fiber_length", real(s.fiber_length)),
        ("l_c", real(s.l_c)),
        ("l_over_lc", real(s.l_over_lc)),
        ("rho", real(s.rho)),
        ("rho_tilde", real(s.rho_tilde)),
        ("g_aff", real(s.g_aff)),
    ] {
        put(&format!("stats.{k}"), v);
    }
    for (k, v) in extra {
        m.insert(k.clone(), v.clone());
    }
    m
}

/// Write the three tables of `g` into `dir` (created if missing), each atomically.
/// `extra` adds key-value metadata (e.g. `fibernet.arch`, `fibernet.seed`) to nodes.parquet.
pub fn write_network(dir: &Path, g: &Generated, extra: &[(String, String)]) -> Result<()> {
    let net = &g.network;
    let mut nodes = vec![Column::new("id".into(), ids(net.n_nodes()))];
    for (k, axis) in AXES.iter().enumerate().take(net.dim) {
        nodes.push(Column::new(
            (*axis).into(),
            net.positions.iter().map(|x| x[k]).collect::<Vec<f64>>(),
        ));
    }
    nodes.push(Column::new(
        "kind".into(),
        net.kinds.iter().map(|k| k.as_str()).collect::<Vec<&str>>(),
    ));
    let segs = &net.segments;
    let mut seg_cols = vec![
        Column::new("id".into(), ids(segs.len())),
        Column::new(
            "fiber".into(),
            segs.iter().map(|s| s.fiber).collect::<Vec<u32>>(),
        ),
        Column::new(
            "node_a".into(),
            segs.iter().map(|s| s.a).collect::<Vec<u32>>(),
        ),
        Column::new(
            "node_b".into(),
            segs.iter().map(|s| s.b).collect::<Vec<u32>>(),
        ),
    ];
    for (k, name) in SHIFTS.iter().enumerate().take(net.dim) {
        seg_cols.push(Column::new(
            (*name).into(),
            segs.iter().map(|s| s.shift[k]).collect::<Vec<i32>>(),
        ));
    }
    seg_cols.push(Column::new(
        "rest_length".into(),
        segs.iter().map(|s| s.rest_length).collect::<Vec<f64>>(),
    ));
    let h = &net.hinges;
    let hinge_cols = vec![
        Column::new(
            "node".into(),
            h.iter().map(|h| h.node).collect::<Vec<u32>>(),
        ),
        Column::new(
            "segment_in".into(),
            h.iter().map(|h| h.seg_in).collect::<Vec<u32>>(),
        ),
        Column::new(
            "segment_out".into(),
            h.iter().map(|h| h.seg_out).collect::<Vec<u32>>(),
        ),
    ];
    let meta = metadata(g, extra);
    let table = |n, cols| DataFrame::new(n, cols).context("building a network table");
    write_atomic(
        &dir.join("nodes.parquet"),
        &mut table(net.n_nodes(), nodes)?,
        &meta,
    )?;
    write_atomic(
        &dir.join("segments.parquet"),
        &mut table(segs.len(), seg_cols)?,
        &Metadata::new(),
    )?;
    write_atomic(
        &dir.join("hinges.parquet"),
        &mut table(h.len(), hinge_cols)?,
        &Metadata::new(),
    )?;
    Ok(())
}

fn u32s(df: &DataFrame, name: &str) -> Result<Vec<u32>> {
    Ok(df.column(name)?.u32()?.into_no_null_iter().collect())
}

/// The architecture and l_c of a network written by [`write_network`], from its metadata:
/// Mikado where the rod density was measured (`stats.density` is NaN for lattices), else
/// triangular (2D) or FCC (3D).
pub fn read_arch_and_l_c(dir: &Path) -> Result<(Arch, f64)> {
    let (_, meta) = read(&dir.join("nodes.parquet"))?;
    let get = |k: &str| -> Result<f64> {
        meta.get(&format!("fibernet.{k}"))
            .with_context(|| format!("metadata fibernet.{k} missing"))?
            .parse()
            .with_context(|| format!("metadata fibernet.{k}: expected a number"))
    };
    let arch = if get("stats.density")?.is_finite() {
        Arch::Mikado
    } else if get("dim")? == 3.0 {
        Arch::Fcc
    } else {
        Arch::Triangular
    };
    Ok((arch, get("stats.l_c")?))
}

/// Read a network written by [`write_network`].
pub fn read_network(dir: &Path) -> Result<Network> {
    let (nodes, meta) = read(&dir.join("nodes.parquet"))?;
    let (segs, _) = read(&dir.join("segments.parquet"))?;
    let (hinges, _) = read(&dir.join("hinges.parquet"))?;
    let get = |k: &str| {
        meta.get(&format!("fibernet.{k}"))
            .with_context(|| format!("metadata fibernet.{k} missing"))
    };
    let dim: usize = get("dim")?.parse().context("fibernet.dim")?;
    if !(2..=3).contains(&dim) {
        bail!("fibernet.dim = {dim}: must be 2 or 3");
    }
    let mut box_lengths = [1.0; 3];
    for (k, v) in get("box")?.split(',').enumerate().take(dim) {
        box_lengths[k] = v.parse().context("fibernet.box")?;
    }
    let (positions, kinds) = nodes_of(&nodes, dim)?;
    let net = Network {
        dim,
        box_lengths,
        positions,
        kinds,
        segments: segments_of(&segs, dim)?,
        hinges: hinges_of(&hinges)?,
    };
    check_indices(&net).with_context(|| format!("reading network {}", dir.display()))?;
    Ok(net)
}

/// Node positions (`dim` coordinates) and kinds of the nodes table.
fn nodes_of(nodes: &DataFrame, dim: usize) -> Result<(Vec<[f64; 3]>, Vec<NodeKind>)> {
    let mut positions = vec![[0.0; 3]; nodes.height()];
    for (k, axis) in AXES.iter().enumerate().take(dim) {
        for (p, x) in positions
            .iter_mut()
            .zip(nodes.column(axis)?.f64()?.into_no_null_iter())
        {
            p[k] = x;
        }
    }
    let kinds = nodes
        .column("kind")?
        .str()?
        .iter()
        .map(|s| {
            s.and_then(NodeKind::parse)
                .with_context(|| format!("unknown node kind {s:?}"))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((positions, kinds))
}

/// The segments of the segments table (`dim` image shifts each).
fn segments_of(segs: &DataFrame, dim: usize) -> Result<Vec<Segment>> {
    let mut shifts = vec![[0i32; 3]; segs.height()];
    for (k, name) in SHIFTS.iter().enumerate().take(dim) {
        for (s, v) in shifts
            .iter_mut()
            .zip(segs.column(name)?.i32()?.into_no_null_iter())
        {
            s[k] = v;
        }
    }
    let rest: Vec<f64> = segs
        .column("rest_length")?
        .f64()?
        .into_no_null_iter()
        .collect();
    let (fiber, a, b) = (
        u32s(segs, "fiber")?,
        u32s(segs, "node_a")?,
        u32s(segs, "node_b")?,
    );
    Ok((0..segs.height())
        .map(|i| Segment {
            fiber: fiber[i],
            a: a[i],
            b: b[i],
            shift: shifts[i],
            rest_length: rest[i],
        })
        .collect())
}

/// The hinges of the hinges table.
fn hinges_of(hinges: &DataFrame) -> Result<Vec<Hinge>> {
    let (hn, hi, ho) = (
        u32s(hinges, "node")?,
        u32s(hinges, "segment_in")?,
        u32s(hinges, "segment_out")?,
    );
    Ok((0..hn.len())
        .map(|i| Hinge {
            node: hn[i],
            seg_in: hi[i],
            seg_out: ho[i],
        })
        .collect())
}

/// Every node and segment index in range and every hinge at the joint of its two segments,
/// so that later stages can index without checks.
fn check_indices(net: &Network) -> Result<()> {
    let n = net.n_nodes() as u32;
    if let Some(s) = net.segments.iter().position(|s| s.a >= n || s.b >= n) {
        bail!("segment {s} refers to a node beyond the {n} nodes");
    }
    let m = net.segments.len() as u32;
    for (k, h) in net.hinges.iter().enumerate() {
        if h.seg_in >= m || h.seg_out >= m {
            bail!("hinge {k} refers to a segment beyond the {m} segments");
        }
        let (i, o) = (
            net.segments[h.seg_in as usize],
            net.segments[h.seg_out as usize],
        );
        if i.b != h.node || o.a != h.node || i.fiber != o.fiber {
            bail!(
                "hinge {k} does not join two consecutive segments of one fiber at node {}",
                h.node
            );
        }
    }
    Ok(())
}
