//! Prints the measured (p, z, L/l_c, ρ̃) table of docs/networks.md. Not a check: run with
//! `cargo test --release --test network_table -- --ignored --nocapture` (about a minute).

use fibernet::network::stats::fiber_totals;
use fibernet::network::{generate, Architecture, NetworkSpec, Target};

fn row(arch: Architecture, target: Target, seeds: u64) {
    let mut zb = 0.0;
    let (mut z, mut lolc, mut rt, mut xpf, mut l, mut lc, mut used) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for seed in 0..seeds {
        let g = generate(&NetworkSpec { arch, target }, seed).unwrap();
        let f = fiber_totals(&g.network);
        let mut deg = vec![0usize; g.network.n_nodes()];
        for s in &g.network.segments {
            deg[s.a as usize] += 1;
            deg[s.b as usize] += 1;
        }
        let junctions: Vec<usize> = deg.iter().copied().filter(|&d| d >= 3).collect();
        zb += junctions.iter().sum::<usize>() as f64 / junctions.len() as f64;
        xpf += f.iter().map(|x| x.1 as f64).sum::<f64>() / f.len() as f64;
        z += g.stats.z;
        lolc += g.stats.l_over_lc;
        rt += g.stats.rho_tilde;
        l += g.stats.fiber_length;
        lc += g.stats.l_c;
        used += g.p_used;
    }
    let n = seeds as f64;
    println!(
        "| {} | {:?} | {:.4} | {:.3} | {:.3} | {:.2} | {:.2} | {:.3} | {:.3} | {:.3} |",
        arch.name(), target, used / n, z / n, zb / n, lolc / n, xpf / n, l / n, lc / n, rt / n
    );
}

#[test]
#[ignore]
fn network_table() {
    println!("| arch | target | p or nL² | z | L/l_c | cross-links/fiber | L | l_c | ρ̃ |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let tri = Architecture::Triangular { w: 64 };
    for p in [0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.93, 0.95] {
        row(tri, Target::P(p), 3);
    }
    let fcc = Architecture::Fcc { n: 8 };
    for p in [0.5, 0.6, 0.7, 0.8] {
        row(fcc, Target::P(p), 2);
    }
    let mik = Architecture::Mikado { w: 20.0 };
    for d in [6.0, 8.0, 10.0, 15.0, 20.0, 30.0] {
        row(mik, Target::Density(d), 2);
        println!("  Head l_c = pi/(2 n L) = {:.4}", std::f64::consts::PI / (2.0 * d));
    }
}
