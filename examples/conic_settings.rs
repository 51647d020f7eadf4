//! Clarabel settings on the γ_c program of one stored network (issue 29), or on its κ = 0
//! energy QP at strain GAMMA: the project's settings (src/conic/solver.rs) against single
//! changes of them. Prints one line per variant (γ_c, or the optimum E·V at GAMMA).
//!
//! cargo run --release --example conic_settings -- NETWORK_DIR [DIRECTION [GAMMA [VARIANT…]]]
//! (GAMMA `-`: the γ_c program; VARIANTs: name prefixes of the variants to run, all if none)

use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver};
use fibernet::conic::program::{cable_dofs, critical_strain_program, energy_program};
use fibernet::conic::reduce;
use fibernet::conic::solver::{ordering_for, settings};
use fibernet::linalg::Ordering;
use fibernet::network::io::read_network;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let net = read_network(std::path::Path::new(&args[1]))?;
    let direction: f64 = args.get(2).map_or(Ok(1.0), |s| s.parse())?;
    let reduced = reduce(&net)?;
    let dofs = cable_dofs(&reduced.net);
    let gamma: Option<f64> = args
        .get(3)
        .filter(|s| *s != "-")
        .map(|s| s.parse())
        .transpose()?;
    let p = match gamma {
        Some(g) => energy_program(&reduced.net, &dofs, direction * g, 1.0),
        None => critical_strain_program(&reduced.net, &dofs, direction),
    };
    println!(
        "{} cables, {} unknowns",
        reduced.net.segments.len(),
        dofs.len + 1
    );
    let base = settings(ordering_for(net.dim));
    let variants: Vec<(&str, DefaultSettings<f64>)> = vec![
        ("project", base.clone()),
        ("KKT by AMD", settings(Ordering::Amd)),
        ("KKT by METIS", settings(Ordering::Metis)),
        (
            "no equilibration",
            DefaultSettings {
                equilibrate_enable: false,
                ..base.clone()
            },
        ),
        (
            "regularization 1e-8",
            DefaultSettings {
                static_regularization_constant: 1e-8,
                ..base.clone()
            },
        ),
        (
            "tolerances 1e-8",
            DefaultSettings {
                tol_feas: 1e-8,
                tol_gap_rel: 1e-8,
                tol_gap_abs: 1e-8,
                ..base.clone()
            },
        ),
        (
            "refinement 50 steps",
            DefaultSettings {
                iterative_refinement_max_iter: 50,
                iterative_refinement_reltol: 1e-14,
                iterative_refinement_abstol: 1e-14,
                ..base.clone()
            },
        ),
        (
            "qdldl",
            DefaultSettings {
                direct_solve_method: "qdldl".into(),
                ..base.clone()
            },
        ),
        #[cfg(feature = "conic-faer")]
        (
            "faer",
            DefaultSettings {
                direct_solve_method: "faer".into(),
                ..base.clone()
            },
        ),
    ];
    let chosen = &args[args.len().min(4)..];
    let wanted = |name: &str| chosen.is_empty() || chosen.iter().any(|c| name.starts_with(c));
    for (name, s) in variants.into_iter().filter(|(name, _)| wanted(name)) {
        let mut solver = DefaultSolver::new(&p.p, &p.q, &p.a, &p.b, &p.cones, s)?;
        solver.solve();
        let (x, i) = (&solver.solution, &solver.info);
        let value = match gamma {
            Some(_) => x.obj_val,
            None => direction * x.x[dofs.len],
        };
        println!(
            "{name:22} {:>14} it {:3}  {} {value:.12e}  gap {:.2e} rel  res_p {:.2e} res_d {:.2e}  {:.3} s",
            x.status.to_string(),
            x.iterations,
            if gamma.is_some() { "E·V" } else { "γ_c" },
            i.gap_rel,
            i.res_primal,
            i.res_dual,
            x.solve_time
        );
    }
    Ok(())
}
