//! The κ = 0 strain path by conic QPs (issue 29; docs/model.md, "κ = 0 as a cone program"):
//! E_min(γ) is convex in γ, so there is no hysteresis and each recorded strain is solved on its
//! own, from cold (Clarabel has no warm start). K by linear response on the taut cables
//! (`conic::stiffness`). The γ_c program is solved first: the set of (u, γ) with every cable
//! slack is convex and holds (0, 0) and (u_c, γ_c), so every |γ| below γ_c has E = σ = τ =
//! K = 0 exactly and needs no QP (those rows: `converged`, 0 iterations; the margin
//! `FLOPPY_MARGIN` covers γ_c's own accuracy). The rows are those of the Newton path (docs/tables.md, sweeps) with
//! u_bend = 0; excess_length NaN (slack chains fold freely: the κ = 0 minimizer is not
//! unique); residual = the relative duality gap; iterations = interior-point iterations,
//! grad_evals = 0, linear_solves = iterations + 1 (one KKT factorization each, one Cholesky for
//! K). Status: `converged`; `ambiguous` where K depends on the cables stretched by at most
//! `conic::stiffness::AMBIGUOUS_STRETCH`, or where the polish did not converge and the duality
//! gap exceeds `conic::energy::MAX_GAP_TO_ENERGY` of the energy; `stalled`, with NaN values, where
//! the solver ends with any status but solved or almost solved.

use super::row::{SweepRow, set_stiffness_fd};
use super::timing::{StepTiming, thread_cpu_seconds};
use std::time::Instant;

/// The version of this path, part of a conic sweep task's key (`SweepParams::conic`): bump it
/// whenever its rows for the same network and strains would change.
/// 1: QDLDL in 2D; 2: faer's LDLᵀ in 2D too (`conic::solver::ldl_method`); 3: the strains
/// below γ_c as exact floppy rows; 4: the polished minimizer (`conic::polish`), K over every
/// stretched cable (`conic::stiffness`); 5: the longer polish, its last state kept
/// (`conic::energy::SWEEP_POLISH`); 6: the factorizations in the task's `ordering`, set by the
/// planner to `conic::solver::ordering_for` the network's dimension (METIS in 3D).
pub const VERSION: u32 = 6;
/// A strain is floppy without a QP when |γ| < |γ_c| − FLOPPY_MARGIN·max(|γ_c|·1e-9, gap):
/// the γ_c program's objective is γ, so its absolute gap bounds its error.
pub const FLOPPY_MARGIN: f64 = 10.0;
use crate::conic::energy::SWEEP_POLISH;
use crate::conic::{ConicError, Reduced, critical_strain_of, reduce};
use crate::conic::{min_energy, stiffness};
use crate::linalg::Ordering;
use crate::minimize::Status;
use crate::network::graph::Network;

/// The κ = 0 rows of `net` at the applied strains `direction · gammas` (magnitudes,
/// increasing), fibers of stretch modulus `mu`, every factorization in `ordering`.
pub fn conic_path(
    net: &Network,
    gammas: &[f64],
    (direction, mu): (f64, f64),
    ordering: Ordering,
) -> Result<Vec<SweepRow>, ConicError> {
    let reduced = reduce(net)?;
    let floppy_below = floppy_bound(net, &reduced, direction, ordering)?;
    let mut rows = conic_rows(
        net,
        &reduced,
        gammas,
        floppy_below,
        (direction, mu),
        ordering,
    )?;
    set_stiffness_fd(&mut rows, (0.0, 0.0));
    Ok(rows)
}

/// The κ = 0 rows of the reduced `net` at `direction · gammas`, those with |γ| below
/// `floppy_below` exact floppy rows without a QP; `stiffness_fd` left NaN.
pub fn conic_rows(
    net: &Network,
    reduced: &Reduced,
    gammas: &[f64],
    floppy_below: f64,
    (direction, mu): (f64, f64),
    ordering: Ordering,
) -> Result<Vec<SweepRow>, ConicError> {
    let mut rows = Vec::with_capacity(gammas.len());
    for &g in gammas {
        let gamma = direction * g;
        if g < floppy_below {
            rows.push(floppy_row(gamma));
            continue;
        }
        let (clock, cpu) = (Instant::now(), thread_cpu_seconds());
        let mut row = match min_energy(reduced, gamma, mu, SWEEP_POLISH, ordering) {
            Ok(state) => {
                let k = stiffness(reduced, &state, ordering)?;
                let resolved = !k.ambiguous && state.resolved(net.volume());
                SweepRow {
                    gamma,
                    eps: 0.0,
                    energy_density: state.energy_density,
                    u_stretch: state.energy_density,
                    u_bend: 0.0,
                    sigma: state.sigma,
                    tau: state.tau,
                    stiffness: k.k,
                    stiffness_fd: f64::NAN,
                    excess_length: f64::NAN,
                    status: if resolved {
                        Status::Converged
                    } else {
                        Status::Ambiguous
                    },
                    residual: state.gap_rel,
                    iterations: state.iterations as usize,
                    grad_evals: 0,
                    linear_solves: state.iterations as usize + 1,
                    timing: StepTiming::default(),
                    inserted: false,
                }
            }
            Err(ConicError::NotSolved { iterations, .. }) => SweepRow {
                gamma,
                eps: 0.0,
                energy_density: f64::NAN,
                u_stretch: f64::NAN,
                u_bend: f64::NAN,
                sigma: f64::NAN,
                tau: f64::NAN,
                stiffness: f64::NAN,
                stiffness_fd: f64::NAN,
                excess_length: f64::NAN,
                status: Status::Stalled,
                residual: f64::NAN,
                iterations: iterations as usize,
                grad_evals: 0,
                linear_solves: iterations as usize,
                timing: StepTiming::default(),
                inserted: false,
            },
            Err(e) => return Err(e),
        };
        row.timing = StepTiming {
            wall_time_s: clock.elapsed().as_secs_f64(),
            cpu_time_s: thread_cpu_seconds() - cpu,
            ..StepTiming::default()
        };
        rows.push(row);
    }
    Ok(rows)
}

/// The exact row of a strain below γ_c: no cable taut.
pub(crate) fn floppy_row(gamma: f64) -> SweepRow {
    SweepRow {
        gamma,
        eps: 0.0,
        energy_density: 0.0,
        u_stretch: 0.0,
        u_bend: 0.0,
        sigma: 0.0,
        tau: 0.0,
        stiffness: 0.0,
        stiffness_fd: f64::NAN,
        excess_length: f64::NAN,
        status: Status::Converged,
        residual: 0.0,
        iterations: 0,
        grad_evals: 0,
        linear_solves: 0,
        timing: StepTiming::default(),
        inserted: false,
    }
}

/// The magnitude of strain below which `net` is floppy in `direction`: γ_c less its margin,
/// infinite if it is never rigid, 0 (no strain skipped) if the γ_c program is not solved.
fn floppy_bound(
    net: &Network,
    reduced: &Reduced,
    direction: f64,
    ordering: Ordering,
) -> Result<f64, ConicError> {
    match critical_strain_of(net, reduced, direction, ordering) {
        Ok(r) => {
            let gamma_c = r.gamma_c.abs();
            Ok(gamma_c - FLOPPY_MARGIN * (1e-9 * gamma_c).max(r.gap_abs))
        }
        Err(ConicError::NeverRigid { .. }) => Ok(f64::INFINITY),
        Err(ConicError::NotSolved { .. }) => Ok(0.0),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::fixtures::strand;

    #[test]
    fn a_strand_is_floppy_below_its_analytic_gamma_c_and_stretched_above() {
        let (l_x, l_y, contour) = (3.0, 4.0, 5.5);
        let net = strand(6, l_x, l_y, contour, [0, 1]);
        let gamma_c = ((contour / l_y).powi(2) - 1.0).sqrt();
        let gammas = [0.5 * gamma_c, 1.5 * gamma_c, 2.0 * gamma_c];
        for direction in [1.0, -1.0] {
            let rows = conic_path(&net, &gammas, (direction, 1.0), Ordering::Amd).unwrap();
            // Below γ_c: the exact floppy row, no QP solved.
            assert_eq!(
                (rows[0].energy_density, rows[0].sigma, rows[0].iterations),
                (0.0, 0.0, 0),
                "{:?}",
                rows[0]
            );
            for r in &rows[1..] {
                let d = l_y * (1.0 + r.gamma * r.gamma).sqrt();
                let e = 0.5 * (d - contour).powi(2) / contour / (l_x * l_y);
                assert!(
                    (r.energy_density - e).abs() < 1e-8 * e,
                    "{} vs {e}",
                    r.energy_density
                );
                // σ = dE/dγ = (T/V) dd/dγ with T = (d − ℓ)/ℓ, dd/dγ = L_y² γ / d.
                let sigma = (d - contour) / contour * l_y * l_y * r.gamma / d / (l_x * l_y);
                assert!(
                    (r.sigma - sigma).abs() < 1e-7 * sigma.abs(),
                    "{} vs {sigma}",
                    r.sigma
                );
                assert_eq!((r.status, r.u_bend, r.eps), (Status::Converged, 0.0, 0.0));
                assert!(r.excess_length.is_nan());
            }
            assert!(rows[2].gamma * direction > 0.0);
        }
    }
}
