//! Energy+gradient throughput (segment + hinge terms per second, one core) on a W = 64
//! triangular lattice with midpoints, and the cost of one Hessian fill.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fibernet::mechanics::fixtures::triangular;
use fibernet::mechanics::{Deformation, FiberProblem, Material};
use fibernet::minimize::Problem;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn bench(c: &mut Criterion) {
    let net = triangular(64, 64, 1.0, 0);
    let p = FiberProblem::new(
        &net,
        Material::new(1.0, 1e-3).unwrap(),
        Deformation::shear(0.1),
    )
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let x: Vec<f64> = (0..p.n_dof())
        .map(|_| 0.01 * (rng.random::<f64>() - 0.5))
        .collect();
    let mut g = vec![0.0; p.n_dof()];
    let mut group = c.benchmark_group("mechanics_w64");
    group.throughput(Throughput::Elements((p.n_segments() + p.n_hinges()) as u64));
    group.bench_function("energy_gradient", |b| {
        b.iter(|| p.energy_gradient(std::hint::black_box(&x), &mut g))
    });
    group.bench_function("energy", |b| b.iter(|| p.energy(std::hint::black_box(&x))));
    group.bench_function("hessian", |b| {
        b.iter(|| p.hessian(std::hint::black_box(&x)))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
