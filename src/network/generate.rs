//! `generate(spec, seed)`: one architecture, one seed, one network; targets z and L/l_c are
//! solved for p or the rod count deterministically on the same random stream.

use std::cell::RefCell;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::error::NetworkError;
use super::graph::Network;
use super::lattice::{self, Lattice, Quenched};
use super::mikado::{self, Deposit};
use super::spec::{Architecture, MAX_DENSITY, NetworkSpec, Target};
use super::stats::{NetworkStats, measure};
use super::{fcc, pruning, topology, triangular};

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
            let q = Quenched::draw(&lat, &mut rng, triangular::phantomize);
            solve_lattice(&lat, &q, spec)
        }
        Architecture::Fcc { n } | Architecture::Fcc111 { n } => {
            let lat = match spec.arch {
                Architecture::Fcc111 { .. } => fcc::lattice_111(n),
                _ => fcc::lattice(n),
            };
            let q = Quenched::draw(&lat, &mut rng, fcc::phantomize);
            solve_lattice(&lat, &q, spec)
        }
        Architecture::Mikado { w } => {
            if let Target::Density(d) = spec.target {
                let n = ((d * w * w).round() as usize).max(1);
                return mikado_network(Deposit::new(w, rng).first(n), w);
            }
            let max_rods = (MAX_DENSITY * w * w).round() as usize;
            let deposit = RefCell::new(Deposit::new(w, rng));
            let at = |n: u64| mikado_network(deposit.borrow_mut().first(n as usize), w);
            let label = |n: u64| format!("nL^2 = {}", n as f64 / (w * w));
            let range = (1, max_rods as u64, (w * w).ceil() as u64);
            solve(Goal::of(spec.target)?, spec.arch.name(), range, at, label)
        }
    }
}

/// Network of a lattice at bond probability p: cut, dilute, prune, keep the largest component.
fn lattice_network(lat: &Lattice, q: &Quenched, p: f64) -> Result<Generated, NetworkError> {
    let mut d = lattice::draft(lat, q, p, true);
    pruning::prune_dangling(&mut d);
    pruning::keep_largest_component(&mut d);
    if d.chains.is_empty() {
        return Err(NetworkError::Empty {
            context: format!("p = {p}"),
        });
    }
    let kinds = pruning::lattice_kinds(&d);
    let network = topology::build_network(&d, &kinds);
    let stats = measure(&network, Some(lat.n_bonds()), None);
    Ok(Generated {
        network,
        stats,
        p_used: p,
    })
}

fn mikado_network(rods: &[mikado::Rod], w: f64) -> Result<Generated, NetworkError> {
    let density = rods.len() as f64 / (w * w);
    let mut d = mikado::draft(rods, w);
    pruning::prune_dangling(&mut d);
    pruning::keep_largest_component(&mut d);
    if d.chains.is_empty() {
        return Err(NetworkError::Empty {
            context: format!("nL^2 = {density}"),
        });
    }
    let kinds = pruning::merge_single_rod_nodes(&mut d);
    let network = topology::build_network(&d, &kinds);
    let stats = measure(&network, None, Some(density));
    Ok(Generated {
        network,
        stats,
        p_used: density,
    })
}

fn solve_lattice(
    lat: &Lattice,
    q: &Quenched,
    spec: &NetworkSpec,
) -> Result<Generated, NetworkError> {
    let at = |k: u64| lattice_network(lat, q, k as f64 / P_STEPS as f64);
    if let Target::P(p) = spec.target {
        return lattice_network(lat, q, p);
    }
    let label = |k: u64| format!("p = {}", k as f64 / P_STEPS as f64);
    solve(
        Goal::of(spec.target)?,
        spec.arch.name(),
        (1, P_STEPS, P_STEPS / 2),
        at,
        label,
    )
}

/// A solved-for target: its name, value, and how to read it off the stats.
struct Goal {
    name: &'static str,
    value: f64,
    of: fn(&NetworkStats) -> f64,
}

impl Goal {
    /// z and L/l_c are solved for; p and density (used directly) are not goals.
    fn of(t: Target) -> Result<Goal, NetworkError> {
        match t {
            Target::Z(z) => Ok(Goal {
                name: "z",
                value: z,
                of: |s| s.z,
            }),
            Target::LOverLc(x) => Ok(Goal {
                name: "L/l_c",
                value: x,
                of: |s| s.l_over_lc,
            }),
            Target::P(p) => Err(NetworkError::range(
                "p",
                p,
                "p is for lattices only; use density for Mikado",
            )),
            Target::Density(d) => Err(NetworkError::range(
                "density",
                d,
                "density is for Mikado only; use p for lattices",
            )),
        }
    }
}

/// The smallest k in [lo, hi] whose network reaches the goal, by doubling from `start` and
/// then bisection; z and L/l_c grow with k (p or the rod count) on the fixed random stream.
/// A goal above the value at `hi`, or below that of the first non-empty network, is unreachable.
fn solve(
    goal: Goal,
    arch: &'static str,
    (lo, hi, start): (u64, u64, u64),
    at: impl Fn(u64) -> Result<Generated, NetworkError>,
    label: impl Fn(u64) -> String,
) -> Result<Generated, NetworkError> {
    let name = goal.name;
    let unreachable = |reachable: String| NetworkError::Unreachable {
        target: name,
        value: goal.value,
        arch,
        reachable,
    };
    let reached = |k: u64| {
        at(k)
            .map(|g| (goal.of)(&g.stats))
            .unwrap_or(f64::NEG_INFINITY)
    };
    let (mut below, mut above) = (lo - 1, start.clamp(lo, hi));
    loop {
        let v = reached(above);
        if v >= goal.value {
            break;
        }
        if above == hi {
            return Err(unreachable(format!(
                "up to {name} = {v:.4} at {}",
                label(hi)
            )));
        }
        below = above;
        above = (above * 2).min(hi);
    }
    while above - below > 1 {
        let mid = below + (above - below) / 2;
        if reached(mid) >= goal.value {
            above = mid
        } else {
            below = mid
        }
    }
    let g = at(above)?;
    if below < lo || at(below).is_err() {
        let v = (goal.of)(&g.stats);
        return Err(unreachable(format!(
            "from {name} = {v:.4} (first non-empty network, {})",
            label(above)
        )));
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::stats::g_aff;

    /// The full lattice (no cut, no dilution) with midpoints, for exact lattice sums.
    fn full(lat: &Lattice) -> Network {
        let q = Quenched::draw(lat, &mut ChaCha8Rng::seed_from_u64(0), |_, s| s.fill(0));
        let d = lattice::draft(lat, &q, 1.0, false);
        topology::build_network(&d, &pruning::lattice_kinds(&d))
    }

    #[test]
    fn full_triangular_lattice_g_aff_is_mu_rho_over_8() {
        let net = full(&triangular::lattice(8));
        let rho = 6.0 / 3f64.sqrt();
        assert!(
            (g_aff(&net) - rho / 8.0).abs() < 1e-12,
            "{} vs {}",
            g_aff(&net),
            rho / 8.0
        );
        assert!((g_aff(&net) - 3f64.sqrt() / 4.0).abs() < 1e-12);
    }

    /// Σ_bonds (t̂·x)²(t̂·y)² over the six ⟨110⟩ directions is 1/3 in a {111} plane against 1/2
    /// in a cube face (for central springs C₁₁ = 2C₁₂ = 2C₄₄, G₁₁₁ = (C₁₁ − C₁₂ + C₄₄)/3 = ⅔C₄₄).
    #[test]
    fn full_fcc_lattice_g_aff_in_a_111_plane_is_two_thirds_of_the_cube_face() {
        for n in [3, 5] {
            let net = full(&fcc::lattice_111(n));
            let expect = 2.0 / 3.0 / 2f64.sqrt();
            assert!(
                (g_aff(&net) - expect).abs() < 1e-12,
                "{} vs {expect}",
                g_aff(&net)
            );
        }
    }

    #[test]
    fn full_fcc_lattice_g_aff_in_a_cube_face() {
        let net = full(&fcc::lattice(3));
        assert!(
            (g_aff(&net) - 1.0 / 2f64.sqrt()).abs() < 1e-12,
            "{}",
            g_aff(&net)
        );
    }

    #[test]
    fn dilution_keeps_a_fraction_p_of_bonds() {
        let lat = triangular::lattice(64);
        let q = Quenched::draw(
            &lat,
            &mut ChaCha8Rng::seed_from_u64(11),
            triangular::phantomize,
        );
        let p = 0.8;
        let kept: usize = lattice::draft(&lat, &q, p, false)
            .chains
            .iter()
            .map(|c| c.n_bonds())
            .sum();
        let n = lat.n_bonds() as f64;
        let sigma = (p * (1.0 - p) / n).sqrt();
        assert!(
            (kept as f64 / n - p).abs() < 4.0 * sigma,
            "{} vs {p} ± {sigma}",
            kept as f64 / n
        );
    }

    #[test]
    fn rho_tilde_matches_the_appendix_formulas() {
        let spec = NetworkSpec {
            arch: Architecture::Triangular { w: 32 },
            target: Target::P(0.85),
        };
        let s = generate(&spec, 1).unwrap().stats;
        assert!(
            (s.rho_tilde - 6.0 * s.p / 3f64.sqrt()).abs() < 1e-9,
            "{} vs {}",
            s.rho_tilde,
            6.0 * s.p / 3f64.sqrt()
        );
        let spec = NetworkSpec {
            arch: Architecture::Fcc { n: 4 },
            target: Target::P(0.85),
        };
        let s = generate(&spec, 1).unwrap().stats;
        assert!((s.rho_tilde - 12.0 * s.p / 2f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn phantomized_full_lattice_has_z_4_and_l_c_three_halves() {
        let lat = triangular::lattice(8);
        let q = Quenched::draw(
            &lat,
            &mut ChaCha8Rng::seed_from_u64(4),
            triangular::phantomize,
        );
        let d = lattice::draft(&lat, &q, 1.0, false);
        let net = topology::build_network(&d, &pruning::lattice_kinds(&d));
        let s = measure(&net, Some(3 * 64), None);
        assert_eq!(s.z, 4.0);
        assert_eq!(s.n_crosslinks, 64);
        assert_eq!(s.n_phantoms, 64);
        let per_fiber: f64 = crate::network::stats::fiber_totals(&net)
            .iter()
            .map(|f| f.1 as f64)
            .sum();
        assert!((s.fiber_length * s.n_fibers as f64 / per_fiber - 1.5).abs() < 1e-12);
    }

    #[test]
    fn z_and_l_over_lc_obey_the_binary_cross_link_identity() {
        // Fiber ends sit on binary cross-links: z = 4 − 2 n_f/N_c, so L/l_c = z/(4 − z) on
        // lattices (strands per fiber) and 4/(4 − z) for Mikado (cross-links per rod).
        for (arch, target) in [
            (Architecture::Triangular { w: 32 }, Target::P(0.8)),
            (Architecture::Fcc { n: 4 }, Target::P(0.75)),
        ] {
            let s = generate(&NetworkSpec { arch, target }, 5).unwrap().stats;
            assert!(
                (s.l_over_lc - s.z / (4.0 - s.z)).abs() < 1e-9,
                "{}: {} vs z = {}",
                arch.name(),
                s.l_over_lc,
                s.z
            );
        }
        let spec = NetworkSpec {
            arch: Architecture::Mikado { w: 10.0 },
            target: Target::Density(12.0),
        };
        let s = generate(&spec, 5).unwrap().stats;
        assert!(
            (s.l_over_lc - 4.0 / (4.0 - s.z)).abs() < 1e-9,
            "{} vs z = {}",
            s.l_over_lc,
            s.z
        );
    }

    #[test]
    fn isotropic_mikado_g_aff_is_rho_over_8() {
        // ⟨n_x² n_y²⟩ = 1/8 for isotropic rods; ~8000 segments give a 0.8% standard error.
        let spec = NetworkSpec {
            arch: Architecture::Mikado { w: 20.0 },
            target: Target::Density(20.0),
        };
        let s = generate(&spec, 7).unwrap().stats;
        assert!(
            (s.g_aff / (s.rho / 8.0) - 1.0).abs() < 0.03,
            "G_aff = {} vs rho/8 = {}",
            s.g_aff,
            s.rho / 8.0
        );
    }

    #[test]
    fn mikado_l_c_agrees_with_head() {
        for (d, seed) in [(10.0, 1), (20.0, 2)] {
            let spec = NetworkSpec {
                arch: Architecture::Mikado { w: 20.0 },
                target: Target::Density(d),
            };
            let s = generate(&spec, seed).unwrap().stats;
            let head = std::f64::consts::PI / (2.0 * d);
            assert!(
                (s.l_c / head - 1.0).abs() < 0.05,
                "nL^2 = {d}: l_c = {} vs Head {head}",
                s.l_c
            );
        }
    }

    #[test]
    fn targets_are_solved_and_unreachable_ones_named() {
        let spec = NetworkSpec {
            arch: Architecture::Triangular { w: 32 },
            target: Target::Z(3.3),
        };
        let g = generate(&spec, 3).unwrap();
        assert!(g.stats.z >= 3.3 && g.stats.z < 3.35, "z = {}", g.stats.z);
        let spec = NetworkSpec {
            arch: Architecture::Mikado { w: 8.0 },
            target: Target::LOverLc(8.0),
        };
        let g = generate(&spec, 3).unwrap();
        assert!(
            g.stats.l_over_lc >= 8.0 && g.stats.l_over_lc < 8.3,
            "L/l_c = {}",
            g.stats.l_over_lc
        );
        let spec = NetworkSpec {
            arch: Architecture::Triangular { w: 8 },
            target: Target::Z(3.999),
        };
        let e = generate(&spec, 3).unwrap_err().to_string();
        assert!(
            e.contains("target z = 3.999") && e.contains("up to z ="),
            "{e}"
        );
        let spec = NetworkSpec {
            arch: Architecture::Mikado { w: 3.0 },
            target: Target::LOverLc(900.0),
        };
        let e = generate(&spec, 3).unwrap_err().to_string();
        assert!(e.contains("L/l_c") && e.contains("nL^2 = 100"), "{e}");
    }

    #[test]
    fn a_target_below_the_first_non_empty_network_is_unreachable() {
        // Empty below k = 40, then the same z ≈ 3.3 network: z = 2.5 is never met from above.
        let spec = NetworkSpec {
            arch: Architecture::Triangular { w: 8 },
            target: Target::P(0.9),
        };
        let net = generate(&spec, 1).unwrap();
        let at = |k: u64| {
            if k < 40 {
                Err(NetworkError::Empty {
                    context: String::new(),
                })
            } else {
                Ok(net.clone())
            }
        };
        let e = solve(
            Goal::of(Target::Z(2.5)).unwrap(),
            "test",
            (1, 100, 50),
            at,
            |k| format!("k = {k}"),
        );
        let e = e.unwrap_err().to_string();
        assert!(
            e.contains("target z = 2.5") && e.contains("first non-empty network, k = 40"),
            "{e}"
        );
    }
}
