//! The one call of the interior-point solver Clarabel: settings, status, what comes back.
//!
//! Settings (issue 29; they solved every case of the prototype): tol_feas =
//! tol_gap_rel = 1e-12, tol_gap_abs = 1e-14 (the default 1e-8 put K 5–30% off at the first
//! rigid strain), static regularization 1e-10 (the default with tight tolerances ended in
//! "insufficient progress" on FCC n = 6), one thread, silent. The LDL backend: see
//! `ldl_method`; the ordering of its KKT matrix: see `ordering_for`.

use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
};

use super::ConicError;
use super::program::ConeProgram;
use crate::linalg::{Ordering, metis_kkt_ordering};

/// What the solver returned; only built for Solved and AlmostSolved (`solve`) or for an
/// infeasibility certificate (`Outcome::Infeasible`).
#[derive(Clone, Debug)]
pub struct ConeSolution {
    /// Primal unknowns.
    pub x: Vec<f64>,
    /// Dual variables, one block per cone (z ∈ K*, for SOC (z₀, z₁…) with |z₁…| ≤ z₀).
    pub z: Vec<f64>,
    pub status: SolverStatus,
    pub iterations: u32,
    /// Seconds inside the solver (setup and factorizations included).
    pub solve_time: f64,
    /// |primal − dual objective| and that relative to the objectives.
    pub gap_abs: f64,
    pub gap_rel: f64,
    pub objective: f64,
    /// The KKT ordering of the solve that returned it (`solve`: the other one after a stall).
    pub ordering: Ordering,
}

/// A solution, or a certificate that the primal (`PrimalInfeasible`) or the dual
/// (`DualInfeasible`: the primal is unbounded) has no feasible point.
#[derive(Clone, Debug)]
pub enum Outcome {
    Solved(ConeSolution),
    Infeasible {
        status: SolverStatus,
        iterations: u32,
    },
}

/// Solves `p`, its KKT matrix factorized in `ordering`; a status other than solved, almost
/// solved or an infeasibility certificate is an error naming it (never a number).
///
/// Two cases are solved once more with the KKT matrix in another ordering (`second_try`),
/// the iterations and seconds of both solves counted:
/// - a stop for insufficient progress, with the other of AMD and METIS: the stall is a matter
///   of rounding. On an FCC n = 3 network the energy QP stalls at 2 γ_c with AMD, at 1.5 γ_c
///   with METIS, and each is solved by the other ordering to the optimum of the natural order
///   (test below); its best iterate there was 0.7% above the optimum, too far for the polish.
/// - a METIS solve that ends AlmostSolved with a relative gap above `RETRY_GAP`, with AMD, the
///   solution of smaller gap kept. METIS's elimination order is the less accurate one here:
///   on fcc111 n = 5 r0 the γ_c program stopped at iteration 20, AlmostSolved at 6.0e-6, where
///   AMD reached Solved at 2.9e-13 in 29 (docs/speed.md, session 22).
///
/// A retry that returns no solution never replaces one (`keep_better`).
pub fn solve(p: &ConeProgram, ordering: Ordering) -> Result<Outcome, ConicError> {
    let clock = std::time::Instant::now();
    let first = solve_once(p, ordering);
    let Some(other) = second_try(&first, ordering) else {
        return first;
    };
    let second = solve_once(p, other);
    let spent = iterations_of(&first) + iterations_of(&second);
    let mut best = keep_better(first, second)?;
    if let Outcome::Solved(s) = &mut best {
        (s.iterations, s.solve_time) = (spent, clock.elapsed().as_secs_f64());
    }
    Ok(best)
}

/// The interior-point iterations a solve spent, whatever it returned.
fn iterations_of(r: &Result<Outcome, ConicError>) -> u32 {
    match r {
        Ok(Outcome::Solved(s)) => s.iterations,
        Ok(Outcome::Infeasible { iterations, .. }) => *iterations,
        Err(ConicError::NotSolved { iterations, .. }) => *iterations,
        Err(_) => 0,
    }
}

/// What `solve` keeps of a first solve and its retry: of two solutions the one of smaller
/// gap; a first solution over a retry that returned none (a certificate or an error);
/// otherwise the retry.
fn keep_better(
    first: Result<Outcome, ConicError>,
    second: Result<Outcome, ConicError>,
) -> Result<Outcome, ConicError> {
    match (first, second) {
        (Ok(Outcome::Solved(a)), Ok(Outcome::Solved(b))) if b.gap_rel < a.gap_rel => {
            Ok(Outcome::Solved(b))
        }
        (Ok(Outcome::Solved(a)), _) => Ok(Outcome::Solved(a)),
        (_, again) => again,
    }
}

/// A METIS solve ending AlmostSolved above this relative gap is solved again with AMD.
pub const RETRY_GAP: f64 = 1e-9;

/// The ordering of a second solve after `first` in `ordering` (`solve`), if any.
fn second_try(first: &Result<Outcome, ConicError>, ordering: Ordering) -> Option<Ordering> {
    match first {
        Err(ConicError::NotSolved { status, .. }) if status == STALLED => Some(ordering.other()),
        Ok(Outcome::Solved(s))
            if ordering == Ordering::Metis
                && s.status == SolverStatus::AlmostSolved
                && s.gap_rel > RETRY_GAP =>
        {
            Some(Ordering::Amd)
        }
        _ => None,
    }
}

/// Clarabel's name of a stop for insufficient progress.
const STALLED: &str = "InsufficientProgress";

/// One Clarabel solve of `p` (`solve`).
fn solve_once(p: &ConeProgram, ordering: Ordering) -> Result<Outcome, ConicError> {
    let mut solver = DefaultSolver::new(&p.p, &p.q, &p.a, &p.b, &p.cones, settings(ordering))
        .map_err(|e| ConicError::Network(format!("cone program rejected by Clarabel: {e}")))?;
    solver.solve();
    let s = &solver.solution;
    let solution = || ConeSolution {
        x: s.x.clone(),
        z: s.z.clone(),
        status: s.status,
        iterations: s.iterations,
        solve_time: s.solve_time,
        gap_abs: solver.info.gap_abs,
        gap_rel: solver.info.gap_rel,
        objective: s.obj_val,
        ordering,
    };
    match s.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Outcome::Solved(solution())),
        SolverStatus::PrimalInfeasible
        | SolverStatus::DualInfeasible
        | SolverStatus::AlmostPrimalInfeasible
        | SolverStatus::AlmostDualInfeasible => Ok(Outcome::Infeasible {
            status: s.status,
            iterations: s.iterations,
        }),
        status => Err(ConicError::NotSolved {
            status: status.to_string(),
            iterations: s.iterations,
        }),
    }
}

/// Solves `p`, which has a solution: an infeasibility certificate is an error too.
pub fn solve_feasible(p: &ConeProgram, ordering: Ordering) -> Result<ConeSolution, ConicError> {
    match solve(p, ordering)? {
        Outcome::Solved(s) => Ok(s),
        Outcome::Infeasible { status, iterations } => Err(ConicError::NotSolved {
            status: status.to_string(),
            iterations,
        }),
    }
}

/// The settings of the module doc, the KKT matrix in `ordering` (public for the settings
/// comparison of `examples/conic_settings.rs`).
pub fn settings(ordering: Ordering) -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .tol_feas(1e-12)
        .tol_gap_rel(1e-12)
        .tol_gap_abs(1e-14)
        .static_regularization_constant(1e-10)
        .max_threads(1)
        .verbose(false)
        .direct_solve_method(ldl_method().to_owned())
        .kkt_ordering(kkt_ordering(ordering))
        .build()
        .expect("the fixed solver settings are valid")
}

/// The fill-reducing ordering of every factorization of a cone program of a `dim`-dimensional
/// network: Clarabel's KKT matrix, the polish's and the linear response's Hessians. METIS in
/// 3D, AMD in 2D. Measured in one command (examples/conic_settings; docs/speed.md, session 22):
/// FCC n = 8 γ_c program 9.0 s against AMD's 74.1 s; tri_z38 W = 64 2.2 s against 1.2 s.
pub fn ordering_for(dim: usize) -> Ordering {
    if dim == 3 {
        Ordering::Metis
    } else {
        Ordering::Amd
    }
}

/// Clarabel's `kkt_ordering` setting (vendor/clarabel/FIBERNET_PATCH.md) for `ordering`; None
/// is Clarabel's own AMD.
fn kkt_ordering(ordering: Ordering) -> Option<clarabel::solver::KktOrdering> {
    match ordering {
        Ordering::Amd => None,
        Ordering::Metis => Some(metis_kkt_ordering),
        Ordering::Natural => Some(|n, _, _| (0..n).collect()),
    }
}

/// The sparse LDLᵀ backend: faer's when fibernet's feature `conic-faer` (default; it builds
/// Clarabel's `faer-sparse`) is on, else Clarabel's QDLDL (measured: docs/speed.md, sessions 15
/// and 16: faer 3–10× faster in 3D, 2.5–2.8× on the 2D W = 64 QPs, as fast at W = 32).
pub fn ldl_method() -> &'static str {
    if cfg!(feature = "conic-faer") {
        "faer"
    } else {
        "qdldl"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::dofs::Dofs;
    use crate::conic::program::{cable_dofs, critical_strain_program, energy_program};
    use crate::conic::reduce::reduce;
    use crate::network::generate::generate;
    use crate::network::graph::Network;
    use crate::network::spec::{Architecture, NetworkSpec, Target};

    /// The reduced z = 3.2 network of `arch` and `seed`, its unknowns and its γ_c program.
    fn reduced_with_gamma_c_program(arch: Architecture, seed: u64) -> (Network, Dofs, ConeProgram) {
        let spec = NetworkSpec {
            arch,
            target: Target::Z(3.2),
        };
        let net = reduce(&generate(&spec, seed).unwrap().network).unwrap().net;
        let dofs = cable_dofs(&net);
        let rigid = critical_strain_program(&net, &dofs, 1.0);
        (net, dofs, rigid)
    }

    fn solved(gap_rel: f64, ordering: Ordering) -> Result<Outcome, ConicError> {
        Ok(Outcome::Solved(ConeSolution {
            x: vec![gap_rel],
            z: Vec::new(),
            status: SolverStatus::AlmostSolved,
            iterations: 20,
            solve_time: 0.0,
            gap_abs: gap_rel,
            gap_rel,
            objective: 1.0,
            ordering,
        }))
    }

    fn ordering_kept(r: Result<Outcome, ConicError>) -> Option<Ordering> {
        match r {
            Ok(Outcome::Solved(s)) => Some(s.ordering),
            _ => None,
        }
    }

    /// A retry replaces a solution only by one of smaller gap: never by a certificate or an
    /// error, which replace only a first solve that did not solve.
    #[test]
    fn a_retry_keeps_the_better_solution() {
        let (metis, amd) = (Ordering::Metis, Ordering::Amd);
        let kept = |a, b| ordering_kept(keep_better(a, b));
        assert_eq!(kept(solved(6e-6, metis), solved(3e-13, amd)), Some(amd));
        assert_eq!(kept(solved(3e-13, metis), solved(6e-6, amd)), Some(metis));
        let certificate = || {
            Ok(Outcome::Infeasible {
                status: SolverStatus::PrimalInfeasible,
                iterations: 9,
            })
        };
        let stalled = || {
            Err(ConicError::NotSolved {
                status: STALLED.into(),
                iterations: 30,
            })
        };
        assert_eq!(kept(solved(6e-6, metis), certificate()), Some(metis));
        assert_eq!(kept(solved(6e-6, metis), stalled()), Some(metis));
        assert_eq!(kept(stalled(), solved(6e-6, amd)), Some(amd));
        assert!(matches!(
            keep_better(stalled(), certificate()),
            Ok(Outcome::Infeasible { .. })
        ));
        assert_eq!(
            iterations_of(&stalled()) + iterations_of(&certificate()),
            39
        );
    }

    /// The KKT ordering changes the rounding, not the optimum: γ_c and E_min at 3 γ_c of an
    /// FCC network agree under METIS, AMD and the natural order; at 1.5 and 2 γ_c, where one
    /// ordering stalls, `solve` reaches the natural order's optimum by the other.
    #[test]
    fn every_kkt_ordering_reaches_the_same_optimum() {
        let (net, dofs, rigid) = reduced_with_gamma_c_program(Architecture::Fcc { n: 3 }, 1);
        let gamma_c = |o| solve_feasible(&rigid, o).unwrap().x[dofs.len];
        let want = gamma_c(Ordering::Amd);
        assert!(want > 0.0, "{want}");
        let stretched = energy_program(&net, &dofs, 3.0 * want, 1.0);
        let energy = |o| solve_feasible(&stretched, o).unwrap().objective;
        let e_want = energy(Ordering::Amd);
        for o in [Ordering::Metis, Ordering::Natural] {
            let (g, e) = (gamma_c(o), energy(o));
            assert!((g - want).abs() <= 1e-9 * want, "{o:?}: γ_c {g} vs {want}");
            assert!(
                (e - e_want).abs() <= 1e-9 * e_want,
                "{o:?}: E {e} vs {e_want}"
            );
        }
        for m in [1.5, 2.0] {
            let qp = energy_program(&net, &dofs, m * want, 1.0);
            let natural = solve_feasible(&qp, Ordering::Natural).unwrap().objective;
            let by = |o| solve_feasible(&qp, o).unwrap();
            let (amd, metis) = (by(Ordering::Amd), by(Ordering::Metis));
            for s in [&amd, &metis] {
                let d = (s.objective - natural).abs();
                assert!(d <= 1e-9 * natural, "{m} γ_c: {} vs {natural}", s.objective);
            }
            // Here one of the two stalls and is solved by the other ordering (or METIS's gap
            // is loose and AMD's kept).
            assert!(amd.ordering == Ordering::Metis || metis.ordering == Ordering::Amd);
        }
    }

    /// fcc111 n = 5, seed 5500 (gc_fcc111_z32_n5 r0): METIS alone ends the γ_c program
    /// AlmostSolved at a 6e-6 gap; `solve` then keeps AMD's Solved optimum.
    #[test]
    fn a_loose_metis_solve_is_replaced_by_a_tighter_amd_one() {
        let (_, dofs, rigid) = reduced_with_gamma_c_program(Architecture::Fcc111 { n: 5 }, 5500);
        let amd = solve_feasible(&rigid, Ordering::Amd).unwrap();
        let metis = solve_feasible(&rigid, Ordering::Metis).unwrap();
        assert!(
            metis.gap_rel <= RETRY_GAP.max(amd.gap_rel),
            "{}",
            metis.gap_rel
        );
        let (a, m) = (amd.x[dofs.len], metis.x[dofs.len]);
        assert!((a - m).abs() <= 1e-9 * a, "γ_c {m} vs {a}");
    }
}
