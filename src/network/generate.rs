//! `generate(spec, seed)`: one architecture, one seed, one network; targets z and L/l_c are
//! solved for p or the rod count deterministically on the same random stream.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::error::NetworkError;
use super::graph::Network;
use super::lattice::{self, Lattice, Quenched};
use super::spec::{Architecture, NetworkSpec, Target, MAX_DENSITY};
use super::stats::{measure, NetworkStats};
use super::{fcc, mikado, pruning, topology, triangular};

/// A generated network with its measured statistics.
#[derive(Clone, Debug)]
pub struct Generated {
    pub network: Network,
    pub stats: NetworkStats,
    /// The bond probability p used for dilution (lattices) or the deposited density nL² (Mikado).
    pub p_used: f64,
}

/// Resolution of p when solving a lattice target: p = k / 2¹⁶.
const P_STEPS: u64 = 1 << 16;

/// Build the network of `spec` from `seed` (bit-for-bit reproducible).
pub fn generate(spec: &NetworkSpec, seed: u64) -> Result<Generated, NetworkError> {
    spec.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    match spec.arch {
        Architecture::Triangular { w } => {
            let lat = triangular::lattice(w);
            let q = triangular::quench(&lat, &mut rng);
            solve_lattice(&lat, &q, spec)
        }
        Architecture::Fcc { n } => {
            let lat = fcc::lattice(n);
            let q = fcc::quench(&lat, &mut rng);
            solve_lattice(&lat, &q, spec)
        }
        Architecture::Mikado { w } => {
            if let Target::Density(d) = spec.target {
                let rods = mikado::deposit(w, ((d * w * w).round() as usize).max(1), &mut rng);
                return mikado_network(&rods, w);
            }
            let max_rods = (MAX_DENSITY * w * w).round() as usize;
            let rods = mikado::deposit(w, max_rods, &mut rng);
            let at = |n: u64| mikado_network(&rods[..n as usize], w);
            let label = |n: u64| format!("nL^2 = {}", n as f64 / (w * w));
            solve(spec.target, spec.arch.name(), 1, max_rods as u64, (w * w).ceil() as u64, at, label)
        }
    }
}

/// Network of a lattice at bond probability p: cut, dilute, prune, keep the largest component.
fn lattice_network(lat: &Lattice, q: &Quenched, p: f64) -> Result<Generated, NetworkError> {
    let mut d = lattice::draft(lat, q, p, true);
    pruning::prune_dangling(&mut d);
    pruning::keep_largest_component(&mut d);
    if d.chains.is_empty() {
        return Err(NetworkError::Empty { context: format!("p = {p}") });
    }
    let kinds = pruning::lattice_kinds(&d);
    let network = topology::build_network(&d, &kinds);
    let stats = measure(&network, Some(lat.n_bonds()), None);
    Ok(Generated { network, stats, p_used: p })
}

fn mikado_network(rods: &[mikado::Rod], w: f64) -> Result<Generated, NetworkError> {
    let density = rods.len() as f64 / (w * w);
    let mut d = mikado::draft(rods, w);
    pruning::prune_dangling(&mut d);
    pruning::keep_largest_component(&mut d);
    if d.chains.is_empty() {
        return Err(NetworkError::Empty { context: format!("nL^2 = {density}") });
    }
    let kinds = pruning::merge_single_rod_nodes(&mut d);
    let network = topology::build_network(&d, &kinds);
    let stats = measure(&network, None, Some(density));
    Ok(Generated { network, stats, p_used: density })
}

fn solve_lattice(lat: &Lattice, q: &Quenched, spec: &NetworkSpec) -> Result<Generated, NetworkError> {
    let at = |k: u64| lattice_network(lat, q, k as f64 / P_STEPS as f64);
    match spec.target {
        Target::P(p) => lattice_network(lat, q, p),
        t => solve(t, spec.arch.name(), 1, P_STEPS, P_STEPS / 2, at, |k| format!("p = {}", k as f64 / P_STEPS as f64)),
    }
}

/// The smallest k in [lo, hi] whose network reaches the target (z or L/l_c), by doubling from
/// `start` and then bisection; both grow with k (p or the rod count) on a fixed random stream.
fn solve(
    target: Target,
    arch: &'static str,
    lo: u64,
    hi: u64,
    start: u64,
    at: impl Fn(u64) -> Result<Generated, NetworkError>,
    label: impl Fn(u64) -> String,
) -> Result<Generated, NetworkError> {
    let (name, goal, value): (&'static str, f64, fn(&NetworkStats) -> f64) = match target {
        Target::Z(z) => ("z", z, |s| s.z),
        Target::LOverLc(x) => ("L/l_c", x, |s| s.l_over_lc),
        Target::P(_) | Target::Density(_) => unreachable!("p and density are not solved for"),
    };
    let reached = |k: u64| at(k).map(|g| value(&g.stats)).unwrap_or(f64::NEG_INFINITY);
    let (mut below, mut above) = (lo - 1, start.clamp(lo, hi));
    loop {
        let v = reached(above);
        if v >= goal {
            break;
        }
        if above == hi {
            let reachable = format!("up to {name} = {v:.4} at {}", label(hi));
            return Err(NetworkError::Unreachable { target: name, value: goal, arch, reachable });
        }
        below = above;
        above = (above * 2).min(hi);
    }
    while above - below > 1 {
        let mid = below + (above - below) / 2;
        if reached(mid) >= goal { above = mid } else { below = mid }
    }
    at(above)
}
