//! Generation time of the issue-2 sizes: a W = 256 triangular lattice and 10⁴ Mikado rods
//! (both must stay under 2 s single-threaded in release).

use criterion::{Criterion, criterion_group, criterion_main};
use fibernet::network::{Architecture, NetworkSpec, Target, generate};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("generate");
    g.sample_size(10);
    let tri = NetworkSpec {
        arch: Architecture::Triangular { w: 256 },
        target: Target::P(0.85),
    };
    g.bench_function("triangular_w256_p085", |b| {
        b.iter(|| generate(&tri, 1).unwrap())
    });
    // 10⁴ rods at nL² = 16 (the paper's Mikado z ≈ 3.6): W = 25.
    let mik = NetworkSpec {
        arch: Architecture::Mikado { w: 25.0 },
        target: Target::Density(16.0),
    };
    g.bench_function("mikado_10k_rods_density16", |b| {
        b.iter(|| generate(&mik, 1).unwrap())
    });
    let fcc = NetworkSpec {
        arch: Architecture::Fcc { n: 16 },
        target: Target::P(0.8),
    };
    g.bench_function("fcc_n16_p08", |b| b.iter(|| generate(&fcc, 1).unwrap()));
    g.finish();
}

// No plots: the HTML report's plotting backend needs system fonts that CI machines may lack.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
