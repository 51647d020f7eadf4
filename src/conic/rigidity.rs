//! γ_c as a second-order cone program, and its certificate.
//!
//! γ_c(±) = max ±γ over (u, γ) subject to |d_c(u, γ)| ≤ ℓ_c for every cable of the reduced
//! network: the largest shear at which the tension-only energy can still vanish. The dual
//! multiplier of cable c's cone is (z₀, z_c) = T_c (|d_c|/ℓ_c, −t̂_c) at the optimum, T_c ≥ 0
//! its tension in a state of self-stress (force balance at every node) whose shear virial
//! Σ_c T_c t̂_{c,x} D⁰_{c,y} is ±1 (the stationarity in γ): the critical backbone.
//! An unbounded problem (Clarabel's dual infeasibility certificate) is a network that never
//! becomes rigid in that direction.

use std::time::Instant;

use clarabel::solver::SolverStatus;

use super::ConicError;
use super::cones::{cable_vectors, norm};
use super::dofs::Dofs;
use super::program::{cable_dofs, critical_strain_program};
use super::reduce::{Reduced, reduce};
use super::solver::{ConeSolution, Outcome, ordering_for, solve};
use crate::linalg::Ordering;
use crate::network::graph::Network;

/// A cable (segment) is taut when its tension exceeds this fraction of the largest.
pub const TAUT_FRACTION: f64 = 1e-6;

/// γ_c in one direction, the solver's account of it, and the backbone at γ_c.
#[derive(Clone, Debug)]
pub struct Rigidity {
    /// ±1: the applied shear at rigidity is `direction · gamma_c`.
    pub direction: f64,
    /// max direction·γ (a magnitude, ≥ 0 for a network stress-free at γ = 0).
    pub gamma_c: f64,
    pub status: String,
    pub iterations: u32,
    /// Seconds inside Clarabel; `wall_time` adds the reduction and the assembly.
    pub solve_time: f64,
    pub wall_time: f64,
    pub gap_abs: f64,
    pub gap_rel: f64,
    /// Size of the reduced network.
    pub n_cables: usize,
    pub n_nodes: usize,
    /// Dual tension per cable, in the normalisation of the module doc.
    pub cable_tension: Vec<f64>,
    /// The same per original segment (0 on pruned segments).
    pub segment_tension: Vec<f64>,
    pub n_taut_cables: usize,
    pub n_taut_segments: usize,
    /// Distinct fibers with a taut segment.
    pub backbone_fibers: usize,
    /// Force balance of the dual self-stress: max over nodes of |Σ_c ±f_c| / max_c |f_c|.
    pub force_residual: f64,
}

/// γ_c of `net` in `direction` (±1), or `ConicError::NeverRigid`; the ordering of its
/// dimension (`solver::ordering_for`).
pub fn critical_strain(net: &Network, direction: f64) -> Result<Rigidity, ConicError> {
    critical_strain_of(net, &reduce(net)?, direction, ordering_for(net.dim))
}

/// γ_c of `net`, given its reduced network `reduced`, in `direction` (±1), the KKT matrix
/// factorized in `ordering`.
pub fn critical_strain_of(
    net: &Network,
    reduced: &Reduced,
    direction: f64,
    ordering: Ordering,
) -> Result<Rigidity, ConicError> {
    if direction.abs() != 1.0 {
        return Err(ConicError::Param {
            name: "direction",
            value: direction,
            allowed: "+1 or -1",
        });
    }
    let clock = Instant::now();
    let dofs = cable_dofs(&reduced.net);
    let program = critical_strain_program(&reduced.net, &dofs, direction);
    let solution = match solve(&program, ordering)? {
        Outcome::Solved(s) => s,
        Outcome::Infeasible { status, .. }
            if matches!(
                status,
                SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible
            ) =>
        {
            return Err(ConicError::NeverRigid {
                direction,
                status: status.to_string(),
            });
        }
        Outcome::Infeasible { status, iterations } => {
            return Err(ConicError::NotSolved {
                status: status.to_string(),
                iterations,
            });
        }
    };
    let mut r = certificate(net, reduced, &dofs, &solution, direction);
    r.wall_time = clock.elapsed().as_secs_f64();
    Ok(r)
}

/// The backbone of a solved γ_c program.
fn certificate(
    net: &Network,
    reduced: &Reduced,
    dofs: &Dofs,
    s: &ConeSolution,
    direction: f64,
) -> Rigidity {
    let rnet = &reduced.net;
    let gamma = s.x[dofs.len];
    let d = cable_vectors(rnet, dofs, &s.x, gamma);
    let forces = dual_forces(&s.z, rnet.segments.len(), rnet.dim);
    let tension = tensions(&forces, &d);
    let segment_tension = reduced.to_segments(&tension, net.segments.len());
    let taut = taut_indices(&tension).len();
    let taut_segments = taut_indices(&segment_tension);
    let mut fibers: Vec<u32> = taut_segments
        .iter()
        .map(|&j| net.segments[j].fiber)
        .collect();
    fibers.sort_unstable();
    fibers.dedup();
    Rigidity {
        direction,
        gamma_c: direction * gamma,
        status: s.status.to_string(),
        iterations: s.iterations,
        solve_time: s.solve_time,
        wall_time: 0.0,
        gap_abs: s.gap_abs,
        gap_rel: s.gap_rel,
        n_cables: rnet.segments.len(),
        n_nodes: rnet.n_nodes(),
        force_residual: force_residual(rnet, &forces),
        cable_tension: tension,
        n_taut_cables: taut,
        n_taut_segments: taut_segments.len(),
        backbone_fibers: fibers.len(),
        segment_tension,
    }
}

/// T_c = f_c·t̂_c, the dual force along the primal direction t̂_c = d_c/|d_c|: a signed
/// tension (negative would be a compression the tension-only model cannot carry).
fn tensions(f: &[[f64; 3]], d: &[[f64; 3]]) -> Vec<f64> {
    f.iter()
        .zip(d)
        .map(|(fc, dc)| match norm(dc) {
            0.0 => norm(fc),
            len => (0..3).map(|k| fc[k] * dc[k]).sum::<f64>() / len,
        })
        .collect()
}

/// Indices of the entries above `TAUT_FRACTION` of the largest.
pub fn taut_indices(tension: &[f64]) -> Vec<usize> {
    let max = tension.iter().cloned().fold(0.0, f64::max);
    (0..tension.len())
        .filter(|&c| tension[c] > TAUT_FRACTION * max)
        .collect()
}

/// The force f_c each cable exerts on its end a (−f_c on b) from its dual block: −z_c.
pub fn dual_forces(z: &[f64], n_cables: usize, dim: usize) -> Vec<[f64; 3]> {
    (0..n_cables)
        .map(|c| {
            let mut f = [0.0; 3];
            (0..dim).for_each(|k| f[k] = -z[c * (dim + 1) + 1 + k]);
            f
        })
        .collect()
}

/// max over nodes of the net force |Σ_c ±f_c|, relative to the largest |f_c|.
pub fn force_residual(net: &Network, f: &[[f64; 3]]) -> f64 {
    let mut net_force = vec![[0.0; 3]; net.n_nodes()];
    for (s, fc) in net.segments.iter().zip(f) {
        for k in 0..3 {
            net_force[s.a as usize][k] += fc[k];
            net_force[s.b as usize][k] -= fc[k];
        }
    }
    let max_f = f.iter().map(norm).fold(0.0, f64::max);
    net_force.iter().map(norm).fold(0.0, f64::max) / max_f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::fixtures::{strand, with_dangling_chain};

    #[test]
    fn a_strand_closing_on_its_y_image_turns_taut_at_the_analytic_strain() {
        let (l_y, contour) = (4.0, 5.5);
        let net = with_dangling_chain(&strand(8, 3.0, l_y, contour, [0, 1]), 3, 2);
        let exact = ((contour / l_y).powi(2) - 1.0).sqrt();
        for direction in [1.0, -1.0] {
            let r = critical_strain(&net, direction).unwrap();
            assert!((r.gamma_c - exact).abs() < 1e-8, "{} vs {exact}", r.gamma_c);
            // Self-stress normalised to a shear virial ±1: T (γ/√(1+γ²)) L_y = 1. This
            // one-unknown problem ends AlmostSolved, its dual good to 1e-7.
            let t = 1.0 / (exact / (1.0 + exact * exact).sqrt() * l_y);
            assert!(
                (r.cable_tension[0] - t).abs() < 1e-6 * t,
                "{} vs {t}",
                r.cable_tension[0]
            );
            assert_eq!((r.n_taut_segments, r.backbone_fibers), (8, 1));
            assert_eq!(r.segment_tension[8..], [0.0, 0.0]);
        }
    }

    #[test]
    fn a_strand_that_spans_only_x_is_never_rigid() {
        let net = strand(5, 3.0, 4.0, 3.5, [1, 0]);
        let clock = Instant::now();
        let e = critical_strain(&net, 1.0).unwrap_err();
        assert!(matches!(e, ConicError::NeverRigid { .. }), "{e}");
        assert!(e.to_string().contains("never rigid"));
        assert!(clock.elapsed().as_secs_f64() < 5.0);
    }

    #[test]
    fn a_tree_is_reported_as_empty_after_pruning() {
        let mut tree = with_dangling_chain(&strand(3, 3.0, 4.0, 3.5, [0, 1]), 0, 3);
        tree.segments.drain(0..3);
        let e = critical_strain(&tree, 1.0).unwrap_err();
        assert!(
            e.to_string().contains("nothing is left after pruning"),
            "{e}"
        );
    }
}
