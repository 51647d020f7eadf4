//! Measured properties of a generated network (docs/model.md, "Network conventions").

use super::graph::{Network, NodeKind};

/// What every generated network records (one row of results/networks.parquet).
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkStats {
    pub n_nodes: usize,
    pub n_crosslinks: usize,
    pub n_phantoms: usize,
    pub n_midpoints: usize,
    pub n_segments: usize,
    pub n_hinges: usize,
    pub n_fibers: usize,
    /// Lattices: fraction of the full lattice's bonds left in the final network (NaN for Mikado).
    pub p: f64,
    /// Mikado: deposited rod density nL² (NaN for lattices).
    pub density: f64,
    /// Mean number of strands (bonds) meeting at a cross-link; phantoms and midpoints excluded.
    pub z: f64,
    /// Mean fiber length L: lattices the mean contour length of the final fibers; Mikado the
    /// rod length L = 1.
    pub fiber_length: f64,
    /// Mean distance between cross-links along a fiber. Lattices: mean strand length (total
    /// length / number of cross-link-to-cross-link strands). Mikado: L / (cross-links per rod),
    /// which is Head et al.'s π/(2nL).
    pub l_c: f64,
    /// Cross-linking density L/l_c (lattices ≈ strands per fiber; Mikado cross-links per rod).
    pub l_over_lc: f64,
    /// Line density ρ: total fiber length per volume of the final network.
    pub rho: f64,
    /// Dimensionless line density: lattices ρ ℓ₀^{d−1} (= 6p/√3 in 2D, 12p/√2 in 3D with the
    /// final bond fraction p); Mikado nL² (deposited rods, Head et al.).
    pub rho_tilde: f64,
    /// Affine shear modulus in the xy plane, (μ/V) Σ_j ℓ_j n_x² n_y² with μ = 1.
    pub g_aff: f64,
}

/// Per-fiber totals: contour length and the number of cross-links on the fiber
/// (segments of one fiber are contiguous and in order along it).
pub fn fiber_totals(net: &Network) -> Vec<(f64, usize)> {
    net.segments
        .chunk_by(|x, y| x.fiber == y.fiber)
        .map(|segs| {
            let closed = segs[segs.len() - 1].b == segs[0].a;
            let nodes = std::iter::once(segs[0].a)
                .chain(segs.iter().map(|s| s.b))
                .skip(closed as usize);
            let crosslinks = nodes
                .filter(|&v| net.kinds[v as usize] == NodeKind::Crosslink)
                .count();
            (segs.iter().map(|s| s.rest_length).sum(), crosslinks)
        })
        .collect()
}

/// Affine shear modulus (μ/V) Σ_j ℓ_j n_x² n_y² = (1/V) Σ_j d_x² d_y² / ℓ_j³.
pub fn g_aff(net: &Network) -> f64 {
    let sum: f64 = net
        .segments
        .iter()
        .map(|s| {
            let d = net.reference_vector(s);
            d[0] * d[0] * d[1] * d[1] / s.rest_length.powi(3)
        })
        .sum();
    sum / net.volume()
}

/// Mikado rod length L (the unit of length of Mikado networks).
pub const ROD_LENGTH: f64 = 1.0;

/// Measure everything; `lattice_bonds` (lattices) or `density` (Mikado) give p and ρ̃.
pub fn measure(net: &Network, lattice_bonds: Option<usize>, density: Option<f64>) -> NetworkStats {
    let count = |k| net.kinds.iter().filter(|&&x| x == k).count();
    let mut degree = vec![0usize; net.n_nodes()];
    for s in &net.segments {
        degree[s.a as usize] += 1;
        degree[s.b as usize] += 1;
    }
    let n_crosslinks = count(NodeKind::Crosslink);
    let strands: usize = (0..net.n_nodes())
        .filter(|&v| net.kinds[v] == NodeKind::Crosslink)
        .map(|v| degree[v])
        .sum();
    let fibers = fiber_totals(net);
    let total_length: f64 = fibers.iter().map(|f| f.0).sum();
    let (fiber_length, l_c) = match density {
        None => {
            let n_strands: usize = fibers.iter().map(|f| f.1.saturating_sub(1)).sum();
            (
                total_length / fibers.len() as f64,
                total_length / n_strands as f64,
            )
        }
        Some(_) => {
            let per_rod = fibers.iter().map(|f| f.1).sum::<usize>() as f64 / fibers.len() as f64;
            (ROD_LENGTH, ROD_LENGTH / per_rod)
        }
    };
    let rho = total_length / net.volume();
    let midpoint_bonds = net.segments.len() / 2;
    NetworkStats {
        n_nodes: net.n_nodes(),
        n_crosslinks,
        n_phantoms: count(NodeKind::Phantom),
        n_midpoints: count(NodeKind::Midpoint),
        n_segments: net.segments.len(),
        n_hinges: net.hinges.len(),
        n_fibers: fibers.len(),
        p: lattice_bonds.map_or(f64::NAN, |b| midpoint_bonds as f64 / b as f64),
        density: density.unwrap_or(f64::NAN),
        z: strands as f64 / n_crosslinks as f64,
        fiber_length,
        l_c,
        l_over_lc: fiber_length / l_c,
        rho,
        rho_tilde: density.unwrap_or(rho),
        g_aff: g_aff(net),
    }
}
