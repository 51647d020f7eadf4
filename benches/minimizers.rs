//! Per-strain-step cost of Newton, L-BFGS and FIRE on fiber networks.
//!
//! One step is the relaxation from γ = 0.1 to the next point of a 10-per-decade grid
//! (γ = 0.1·10^0.1), warm-started as in a sweep: the relaxed u(0.1) plus the linear-response
//! tangent × δγ. Every solver runs to the same scale-invariant residual 1e-10. Before timing,
//! each case prints iterations, gradient evaluations, linear solves, status, residual and one
//! wall time per solver, with ratios to Newton measured in the same run; criterion then
//! samples the solvers that take less than `SAMPLED_BELOW_S` per step.
//! Cases: 2D triangular W = 32 and 64 and 3D FCC n = 4 (all at z = 3.4), κ̃ = 1e-2, 1e-4, 1e-6.
//! Select with a filter, e.g. `cargo bench --bench minimizers -- w32/k1e-2`.

use std::time::Instant;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use fibernet::mechanics::{Deformation, FiberProblem, Material, linear_response};
use fibernet::minimize::fire::Fire;
use fibernet::minimize::lbfgs::Lbfgs;
use fibernet::minimize::newton::Newton;
use fibernet::minimize::{Criterion as Tol, Minimizer, Problem, Report};
use fibernet::network::generate::generate;
use fibernet::network::graph::Network;
use fibernet::network::spec::{Architecture, NetworkSpec, Target};
use fibernet::sweep::relax::gershgorin_bound;

const GAMMA_FROM: f64 = 0.1;
/// Solvers whose single step took longer are not sampled by criterion (ten samples would
/// take minutes); their one measured wall time is in the printed table.
const SAMPLED_BELOW_S: f64 = 2.0;
/// Iteration cap per step; a solver that hits it reports `max_iterations`.
const MAX_ITER: usize = 200_000;

fn network(arch: Architecture) -> Network {
    generate(
        &NetworkSpec {
            arch,
            target: Target::Z(3.4),
        },
        1,
    )
    .unwrap()
    .network
}

fn solver(name: &str, p: &dyn Problem, u: &[f64]) -> Box<dyn Minimizer> {
    match name {
        "newton" => Box::new(Newton::default()),
        "lbfgs" => Box::new(Lbfgs::default()),
        _ => Box::new(Fire::for_max_curvature(gershgorin_bound(p, u))),
    }
}

fn bench_case(c: &mut Criterion, label: &str, net: &Network, kappa: f64) {
    let tol = Tol {
        tol: 1e-10,
        max_iter: MAX_ITER,
        ..Tol::default()
    };
    let gamma_to = GAMMA_FROM * 10f64.powf(0.1);
    let mat = Material { mu: 1.0, kappa };
    let mut p = FiberProblem::new(
        net,
        mat,
        Deformation {
            gamma: GAMMA_FROM,
            eps: 0.0,
        },
    )
    .unwrap();
    let mut u = vec![0.0; p.n_dof()];
    let prep = Newton::default().minimize(&p, &mut u, &tol);
    let tangent = linear_response(&p, &u).tangent;
    let start: Vec<f64> = u
        .iter()
        .zip(&tangent)
        .map(|(u, t)| u + t * (gamma_to - GAMMA_FROM))
        .collect();
    p.set_deformation(Deformation {
        gamma: gamma_to,
        eps: 0.0,
    })
    .unwrap();
    eprintln!(
        "{label}: {} nodes, {} segments, {} hinges; preparation {:?}",
        net.n_nodes(),
        net.segments.len(),
        net.hinges.len(),
        prep.status
    );
    let mut reference: Option<(Report, f64)> = None;
    let mut timed = Vec::new();
    for name in ["newton", "lbfgs", "fire"] {
        let mut x = start.clone();
        let clock = Instant::now();
        let r = solver(name, &p, &x).minimize(&p, &mut x, &tol);
        let t = clock.elapsed().as_secs_f64();
        let (rr, rt) = *reference.get_or_insert((r, t));
        eprintln!(
            "  {name:>6}: {:?} residual {:.1e} iterations {} ({:.1}×) grad_evals {} ({:.1}×) linear_solves {} wall {:.3e} s ({:.1}×)",
            r.status,
            r.residual,
            r.iterations,
            r.iterations as f64 / rr.iterations.max(1) as f64,
            r.grad_evals,
            r.grad_evals as f64 / rr.grad_evals.max(1) as f64,
            r.linear_solves,
            t,
            t / rt
        );
        if t < SAMPLED_BELOW_S {
            timed.push(name);
        }
    }
    let mut group = c.benchmark_group(label);
    group
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(100))
        .measurement_time(std::time::Duration::from_secs(1));
    for name in timed {
        group.bench_function(name, |b| {
            b.iter_batched(
                || start.clone(),
                |mut x| solver(name, &p, &x).minimize(&p, &mut x, &tol),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

fn minimizers(c: &mut Criterion) {
    // Skip the (long) one-off runs of cases a command-line filter excludes.
    let filter = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let cases = [
        ("w32", Architecture::Triangular { w: 32 }),
        ("w64", Architecture::Triangular { w: 64 }),
        ("fcc4", Architecture::Fcc { n: 4 }),
    ];
    for (name, arch) in cases {
        let net = network(arch);
        for kappa in [1e-2, 1e-4, 1e-6] {
            let label = format!("{name}/k{kappa:e}");
            if filter.as_ref().is_none_or(|f| label.contains(f.as_str())) {
                bench_case(c, &label, &net, kappa);
            }
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = minimizers
}
criterion_main!(benches);
