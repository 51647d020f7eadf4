//! Prints the tables of docs/networks.md (measured p, z, L/l_c, ρ̃ for the paper's parameter
//! sets). Not a check: `cargo test --release --test network_table -- --ignored --nocapture`.

use fibernet::network::{Architecture, NetworkSpec, Target, generate};

const SEEDS: u64 = 4;

/// Mean and standard deviation over seeds of (p or nL² used, z, L/l_c, l_c, ρ̃).
fn row(label: &str, arch: Architecture, target: Target) {
    let mut v: Vec<[f64; 5]> = Vec::new();
    for seed in 0..SEEDS {
        let g = generate(&NetworkSpec { arch, target }, seed).unwrap();
        v.push([
            g.p_used,
            g.stats.z,
            g.stats.l_over_lc,
            g.stats.l_c,
            g.stats.rho_tilde,
        ]);
    }
    let n = v.len() as f64;
    let cells: Vec<String> = (0..5)
        .map(|k| {
            let m = v.iter().map(|r| r[k]).sum::<f64>() / n;
            let sd = (v.iter().map(|r| (r[k] - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            format!("{m:.4} ± {sd:.4}")
        })
        .collect();
    println!(
        "| {label} | {} | {target:?} | {} |",
        arch.name(),
        cells.join(" | ")
    );
}

#[test]
#[ignore]
fn network_table() {
    println!("| set | arch | target | p or nL² | z | L/l_c | l_c | ρ̃ |");
    println!("|---|---|---|---|---|---|---|---|");
    let tri = Architecture::Triangular { w: 64 };
    for z in [3.2, 3.6, 3.8] {
        row(&format!("2D z = {z}"), tri, Target::Z(z));
    }
    for x in [3.0, 6.0, 9.0, 15.0] {
        row(&format!("2D L/l_c = {x}"), tri, Target::LOverLc(x));
    }
    let fcc = Architecture::Fcc { n: 8 };
    row("3D z = 3.2", fcc, Target::Z(3.2));
    row("3D L/l_c = 3", fcc, Target::LOverLc(3.0));
    let mik = Architecture::Mikado { w: 20.0 };
    row("Mikado z = 3.6", mik, Target::Z(3.6));
    row("Mikado L/l_c = 11", mik, Target::LOverLc(11.0));
    println!();
    println!("| set | arch | target | p or nL² | z | L/l_c | l_c | ρ̃ |");
    println!("|---|---|---|---|---|---|---|---|");
    for p in [
        0.5, 0.55, 0.58, 0.62, 0.65, 0.68, 0.72, 0.76, 0.80, 0.85, 0.90, 0.94, 0.97, 0.985, 0.99,
    ] {
        row("2D collapse", tri, Target::P(p));
    }
    for d in [6.0, 10.0, 15.0, 20.0, 30.0] {
        row("Mikado density", mik, Target::Density(d));
    }
}
