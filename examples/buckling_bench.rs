//! Newton variants against today's Newton, in one process (issue 19).
//!
//! `sweep NET KAPPA GMIN GMAX PER_DECADE TOL VARIANT...`: the fixed-boundary, unrefined sweep
//! path of `fibernet sweep` (warm start u + du/dγ·δγ, relax, linear response) once per
//! variant; per step: iterations, E, σ, K, residual, status, response status, saddle test
//! and wall time; then totals, wall ratios and the largest differences from the first
//! variant. A variant is `base` or `+`-joined parts: `certTOL@SHIFT` (certified stop),
//! `softF` (LM restart at F × the curvature along the step), `simplicial`, `supernodal`,
//! `metis` (METIS nested-dissection ordering), `pd` (primal–dual tensions). Each step also gets
//! its accepted Newton steps by kind (convex stand-in / LM-shifted / shortened).
//!
//! `cost NET KAPPA GAMMA`: the cost of each piece of a Newton iteration at the relaxed state
//! at GAMMA (median of repeats) for each factorization structure.
//!
//! `orderings NET KAPPA GAMMA`: fill and factorization time of the convex stand-in of H (same
//! pattern, positive semi-definite) at the affine state at GAMMA for every ordering × structure.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use fibernet::linalg::{FactorOptions, Ordering, SparseCholesky, Structure, mean_abs_diag};
use fibernet::mechanics::{Deformation, FiberProblem, Material, ResponseStatus};
use fibernet::minimize::newton::{CertifiedStop, Newton, NewtonOptions};
use fibernet::minimize::{Criterion, Minimizer, Problem, Status};
use fibernet::network::graph::Network;
use fibernet::network::io::read_network;
use fibernet::sweep::relax::{Cost, Relaxer, State};
use fibernet::sweep::{StrainGrid, SweepProtocol};

fn parse_variant(v: &str) -> Result<NewtonOptions> {
    let mut o = NewtonOptions::default();
    for part in v.split('+') {
        if part == "base" {
        } else if let Some(rest) = part.strip_prefix("cert") {
            let (tol, shift) = rest.split_once('@').context("cert needs TOL@SHIFT")?;
            o.certified_stop = Some(CertifiedStop {
                tol: tol.parse()?,
                max_shift: shift.parse()?,
            });
        } else if let Some(f) = part.strip_prefix("soft") {
            o.soft_restart = Some(f.parse()?);
        } else if part == "simplicial" {
            o.factor.structure = Structure::Simplicial;
        } else if part == "supernodal" {
            o.factor.structure = Structure::Supernodal;
        } else if part == "pd" {
            o.primal_dual = true;
        } else if part == "metis" {
            o.factor.ordering = Ordering::Metis;
        } else {
            bail!("unknown variant part {part:?}");
        }
    }
    Ok(o)
}

/// One step's record.
struct Step {
    gamma: f64,
    iterations: usize,
    energy: f64,
    state: State,
    wall: f64,
    saddle: String,
    kinds: fibernet::minimize::StepKinds,
}

/// "pd(θ)" if H factorizes unshifted, θ its smallest eigenvalue relative to mean|diag H| (the
/// Rayleigh quotient after 30 inverse iterations: an upper bound), else "saddle" if the saddle
/// test finds a direction of negative curvature, else "no-descent".
fn saddle_test(p: &FiberProblem, u: &[f64]) -> String {
    let h = p.hessian(u);
    let mut c = SparseCholesky::new(h.symbolic()).expect("analysis");
    if c.factorize(h.as_ref(), 0.0).is_ok() {
        let mut v: Vec<f64> = (0..u.len())
            .map(|i| ((i * 7919) % 97) as f64 - 48.0)
            .collect();
        for _ in 0..30 {
            c.solve_in_place(&mut v);
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            v.iter_mut().for_each(|x| *x /= n);
        }
        let mut hv = vec![0.0; v.len()];
        fibernet::linalg::sym_upper_mul_sub(h.as_ref(), &v, &mut hv);
        let rayleigh = -v.iter().zip(&hv).map(|(a, b)| a * b).sum::<f64>();
        return format!("pd({:.1e})", rayleigh / mean_abs_diag(h.as_ref()));
    }
    let mut g = vec![0.0; u.len()];
    p.energy_gradient(u, &mut g);
    match Newton::new().saddle_direction(p, u, &g) {
        Some(_) => "SADDLE".into(),
        None => "no-descent".into(),
    }
}

fn run(net: &Network, proto: &SweepProtocol, o: NewtonOptions) -> Result<Vec<Step>> {
    let problem = FiberProblem::new(net, proto.material, Deformation::default())?;
    let mut rx = Relaxer::new(problem, proto).with_newton(o);
    let mut cost = Cost::default();
    let u0 = vec![0.0; rx.problem.n_dof()];
    let mut cur = rx.measure(0.0, 0.0, u0, Status::Converged, 0.0, &mut cost)?;
    let mut steps = Vec::new();
    for &g in &proto.gammas {
        let t: Vec<f64> = cur
            .response
            .tangent
            .iter()
            .zip(&cur.response.tangent_eps)
            .map(|(a, b)| a + b * 0.0)
            .collect();
        let finite = t.iter().all(|x| x.is_finite());
        let dg = g - cur.gamma;
        let pred: Vec<f64> = cur
            .u
            .iter()
            .zip(&t)
            .map(|(u, t)| if finite { u + t * dg } else { *u })
            .collect();
        let mut c = Cost::default();
        let clock = Instant::now();
        let s = rx.relax(g, -0.0, pred, &mut c)?;
        let wall = clock.elapsed().as_secs_f64();
        let energy = rx.problem.energy(&s.u);
        let saddle = saddle_test(&rx.problem, &s.u);
        steps.push(Step {
            gamma: g,
            iterations: c.iterations,
            energy,
            state: s.clone(),
            wall,
            saddle,
            kinds: c.kinds,
        });
        cur = s;
    }
    Ok(steps)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

fn response_str(s: ResponseStatus) -> String {
    match s {
        ResponseStatus::Exact => "exact".into(),
        ResponseStatus::Regularized { shift } => format!("regularized({shift:.1e})"),
        ResponseStatus::Failed => "FAILED".into(),
    }
}

fn sweep_cmd(a: &[String]) -> Result<()> {
    let net = read_network(Path::new(&a[0]))?;
    let kappa: f64 = a[1].parse()?;
    let mut proto = SweepProtocol::new(
        Material::new(1.0, kappa)?,
        StrainGrid {
            gamma_min: a[2].parse()?,
            gamma_max: a[3].parse()?,
            per_decade: a[4].parse()?,
        }
        .steps(),
    );
    proto.tol = a[5].parse()?;
    proto.refine = false;
    let variants = &a[6..];
    let mut all = Vec::new();
    for v in variants {
        let o = parse_variant(v)?;
        let steps = run(&net, &proto, o)?;
        println!("## {v}");
        println!(
            "gamma iters E sigma K residual status response saddle wall_s convex/shifted/shortened"
        );
        for s in &steps {
            println!(
                "{:.4} {} {:.12e} {:.8e} {:.8e} {:.2e} {} {} {} {:.3} {}/{}/{}",
                s.gamma,
                s.iterations,
                s.energy,
                s.state.obs.sigma,
                s.state.response.stiffness,
                s.state.residual,
                s.state.status.as_str(),
                response_str(s.state.response.status),
                s.saddle,
                s.wall,
                s.kinds.convex,
                s.kinds.shifted,
                s.kinds.shortened
            );
        }
        all.push((v, steps));
    }
    let base = &all[0].1;
    let base_wall: f64 = base.iter().map(|s| s.wall).sum();
    println!("## summary (differences against {})", all[0].0);
    println!(
        "variant iterations wall_s wall_ratio max_dE_rel(new-base) max_dsigma max_dK max_dE all_min"
    );
    for (v, steps) in &all {
        let wall: f64 = steps.iter().map(|s| s.wall).sum();
        let it: usize = steps.iter().map(|s| s.iterations).sum();
        let (mut de_up, mut ds, mut dk, mut de) = (f64::NEG_INFINITY, 0.0f64, 0.0f64, 0.0f64);
        for (s, b) in steps.iter().zip(base) {
            de_up = de_up.max((s.energy - b.energy) / b.energy.abs());
            ds = ds.max(rel(s.state.obs.sigma, b.state.obs.sigma));
            dk = dk.max(rel(s.state.response.stiffness, b.state.response.stiffness));
            de = de.max(rel(s.energy, b.energy));
        }
        let ok = steps.iter().all(|s| {
            s.state.status == Status::Converged
                && s.state.response.status == ResponseStatus::Exact
                && s.saddle != "SADDLE"
        });
        println!(
            "{v} {it} {wall:.3} {:.3} {de_up:.2e} {ds:.2e} {dk:.2e} {de:.2e} {ok}",
            wall / base_wall
        );
    }
    Ok(())
}

/// Median wall time of `f` over `reps` calls, in ms.
fn time_ms(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let c = Instant::now();
            f();
            c.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[reps / 2]
}

fn problem_at(net: &Network, kappa: f64, gamma: f64) -> Result<FiberProblem<'_>> {
    Ok(FiberProblem::new(
        net,
        Material::new(1.0, kappa)?,
        Deformation { gamma, eps: 0.0 },
    )?)
}

fn cost_cmd(a: &[String]) -> Result<()> {
    let net = read_network(Path::new(&a[0]))?;
    let (kappa, gamma): (f64, f64) = (a[1].parse()?, a[2].parse()?);
    let p = problem_at(&net, kappa, gamma)?;
    let mut u = vec![0.0; p.n_dof()];
    let crit = Criterion {
        tol: 1e-8,
        ..Criterion::default()
    };
    let r = Newton::new().minimize(&p, &mut u, &crit);
    println!("n_dof {} relaxed: {:?}", p.n_dof(), r.status);
    let reps = 50;
    let mut g = vec![0.0; u.len()];
    println!(
        "energy            {:.4} ms",
        time_ms(reps, || {
            p.energy(&u);
        })
    );
    println!(
        "energy_gradient   {:.4} ms",
        time_ms(reps, || {
            p.energy_gradient(&u, &mut g);
        })
    );
    println!(
        "hessian           {:.4} ms",
        time_ms(reps, || {
            p.hessian(&u);
        })
    );
    println!(
        "convex_hessian    {:.4} ms",
        time_ms(reps, || {
            p.convex_hessian(&u);
        })
    );
    let h = p.hessian(&u);
    println!(
        "mean_abs_diag     {:.4} ms",
        time_ms(reps, || {
            mean_abs_diag(h.as_ref());
        })
    );
    let shift = 1e-8 * mean_abs_diag(h.as_ref());
    for structure in [
        Structure::Auto,
        Structure::Simplicial,
        Structure::Supernodal,
    ] {
        let o = FactorOptions {
            ordering: Ordering::Amd,
            structure,
        };
        let sym = time_ms(5, || {
            SparseCholesky::with_options(h.symbolic(), o).unwrap();
        });
        let mut c = SparseCholesky::with_options(h.symbolic(), o)?;
        let num = time_ms(reps, || c.factorize(h.as_ref(), shift).unwrap());
        let mut b = g.clone();
        let solve = time_ms(reps, || c.solve_in_place(&mut b));
        println!(
            "{structure:?}: supernodal {} nnz(L) {} symbolic {sym:.4} ms numeric {num:.4} ms solve {solve:.4} ms",
            c.is_supernodal(),
            c.factor_nnz()
        );
    }
    Ok(())
}

fn orderings_cmd(a: &[String]) -> Result<()> {
    let net = read_network(Path::new(&a[0]))?;
    let (kappa, gamma): (f64, f64) = (a[1].parse()?, a[2].parse()?);
    let p = problem_at(&net, kappa, gamma)?;
    let u = vec![0.0; p.n_dof()];
    let h = p.convex_hessian(&u).context("no convex stand-in")?;
    let shift = 1e-6 * mean_abs_diag(h.as_ref());
    println!(
        "n_nodes {} n_dof {} nnz(H upper) {}",
        net.n_nodes(),
        p.n_dof(),
        h.val().len()
    );
    // The natural order (17.8 M nonzeros at FCC n = 4) is left out (docs/speed.md, session 7),
    // and the simplicial structure above 40,000 DOF (9.3 s at FCC n = 6).
    for ordering in [Ordering::Amd, Ordering::Metis] {
        for structure in [
            Structure::Auto,
            Structure::Simplicial,
            Structure::Supernodal,
        ] {
            if p.n_dof() > 40_000 && structure == Structure::Simplicial {
                continue;
            }
            let o = FactorOptions {
                ordering,
                structure,
            };
            let clock = Instant::now();
            let mut c = SparseCholesky::with_options(h.symbolic(), o)?;
            let sym = clock.elapsed().as_secs_f64() * 1e3;
            let reps = if c.factor_nnz() > 20_000_000 { 1 } else { 3 };
            let num = time_ms(reps, || c.factorize(h.as_ref(), shift).unwrap());
            let mut b = vec![1.0; p.n_dof()];
            let solve = time_ms(reps, || c.solve_in_place(&mut b));
            println!(
                "{ordering:?} {structure:?}: supernodal {} nnz(L) {} symbolic {sym:.1} ms numeric {num:.2} ms solve {solve:.3} ms",
                c.is_supernodal(),
                c.factor_nnz()
            );
        }
    }
    Ok(())
}

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    match a.first().map(String::as_str) {
        Some("sweep") if a.len() >= 8 => sweep_cmd(&a[1..]),
        Some("cost") if a.len() == 4 => cost_cmd(&a[1..]),
        Some("orderings") if a.len() == 4 => orderings_cmd(&a[1..]),
        _ => bail!("usage: see the doc comment of examples/buckling_bench.rs"),
    }
}
