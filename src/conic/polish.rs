//! Newton's method on a sum of convex C¹ cable terms, f(u) = Σ_c φ_c(y_c) with
//! y_c = y⁰_c + u_b − u_a (c's ends a, b in the reduced network; u per node): the polish of a
//! conic minimizer to force balance (`energy`, φ_c the tension-only energy), after argmin's
//! split of problem (`CableTerms`) and solver (`minimize_terms`).
//!
//! Each step solves (H + λ mean|diag H| I) Δ = −g with the generalized Hessian H of the terms
//! active at u (φ_c not flat around y_c), one node pinned per connected piece of them (f is
//! invariant under a piece's rigid translation), and takes the full step for the smallest
//! λ ∈ {λ_prev/10, ×100, …} that meets Armijo's decrease (Levenberg–Marquardt). f is convex,
//! so a point whose node forces vanish is its global minimum; the residual reported is
//! max_node |g| / max_c |∇φ_c|.

use faer::sparse::{SparseColMat, Triplet};

use super::dofs::Dofs;
use crate::linalg::{FactorOptions, Ordering, SparseCholesky, mean_abs_diag};
use crate::network::graph::Network;

/// One convex C¹ term per cable.
pub trait CableTerms {
    /// φ_c(y).
    fn value(&self, c: usize, y: &[f64; 3]) -> f64;
    /// ∇φ_c(y).
    fn gradient(&self, c: usize, y: &[f64; 3]) -> [f64; 3];
    /// The generalized Hessian of φ_c at y; None where φ_c is flat (zero) around y.
    fn hessian(&self, c: usize, y: &[f64; 3]) -> Option<[[f64; 3]; 3]>;
}

/// Where the Newton iteration ended.
#[derive(Clone, Debug)]
pub struct Minimum {
    /// Per node of the reduced network: its displacement (zero beyond `dim`).
    pub u: Vec<[f64; 3]>,
    /// y_c at u.
    pub y: Vec<[f64; 3]>,
    pub value: f64,
    pub iterations: u32,
    /// max_node |g| / max_c |∇φ_c| (0 where every term is flat).
    pub residual: f64,
    pub converged: bool,
}

/// The iteration's limits: stop at residual ≤ `tol`, or after `max_iter` Newton steps.
#[derive(Clone, Copy, Debug)]
pub struct NewtonLimits {
    pub tol: f64,
    pub max_iter: u32,
}

/// Minimizes Σ_c φ_c(y⁰_c + u_b − u_a) over u from `u` (per node of `net`), the Hessians
/// factorized in `ordering`; it ends unconverged where no damped step decreases f.
pub fn minimize_terms(
    net: &Network,
    base: &[[f64; 3]],
    terms: &impl CableTerms,
    mut u: Vec<[f64; 3]>,
    limits: NewtonLimits,
    ordering: Ordering,
) -> Minimum {
    let mut iterations = 0;
    let mut damping = MIN_DAMPING;
    loop {
        let y = cable_vectors(net, base, &u);
        let (g, scale) = node_forces(net, terms, &y);
        let residual = match scale {
            0.0 => 0.0,
            s => g.iter().flatten().fold(0.0, |m: f64, v| m.max(v.abs())) / s,
        };
        let converged = residual <= limits.tol;
        let next = match converged || iterations == limits.max_iter {
            true => None,
            false => damped_step(net, base, terms, (&u, &y, &g), damping, ordering),
        };
        let Some((next, used)) = next else {
            let value = total(terms, &y);
            return Minimum {
                u,
                y,
                value,
                iterations,
                residual,
                converged,
            };
        };
        (u, damping) = (next, (used / 10.0).max(MIN_DAMPING));
        iterations += 1;
    }
}

/// The smallest and largest damping of a Newton step, relative to the mean |diagonal| of H.
const MIN_DAMPING: f64 = 1e-14;
const MAX_DAMPING: f64 = 1e2;
/// The relative rounding allowed in f's decrease: near force balance the decrease Armijo asks
/// for is below f's last digits.
const ROUNDING: f64 = 1e-14;

/// u + Δ with (H + λI) Δ = −g over the nodes of the active terms, for the first
/// λ = `damping`, 100·`damping`, … (relative to H's mean |diagonal|) whose full step meets
/// Armijo's decrease; the new u and its λ, None if no λ up to `MAX_DAMPING` does. Small λ
/// is Newton's step; larger λ shortens it along the soft directions where f is far from its
/// quadratic model (the transverse stiffness T/|d| of a taut cable is tiny just above γ_c).
/// The point is (u, y, g): its displacements, cable vectors and node forces.
fn damped_step(
    net: &Network,
    base: &[[f64; 3]],
    terms: &impl CableTerms,
    (u, y, g): (&[[f64; 3]], &[[f64; 3]], &[[f64; 3]]),
    damping: f64,
    ordering: Ordering,
) -> Option<(Vec<[f64; 3]>, f64)> {
    let (dofs, h) = hessian(net, terms, y)?;
    let options = FactorOptions::ordered(ordering);
    let mut chol = SparseCholesky::with_options(h.symbolic(), options).ok()?;
    let (mean, f0) = (mean_abs_diag(h.as_ref()), total(terms, y));
    let mut lambda = damping;
    while lambda <= MAX_DAMPING {
        if chol.factorize(h.as_ref(), lambda * mean).is_ok() {
            let mut delta: Vec<f64> = gather(&dofs, g, net.dim).iter().map(|v| -v).collect();
            chol.solve_in_place(&mut delta);
            let slope: f64 = gather(&dofs, g, net.dim)
                .iter()
                .zip(&delta)
                .map(|(a, b)| a * b)
                .sum();
            let trial = scatter_add(&dofs, u, &delta, net.dim);
            // Armijo's decrease, up to the rounding of f (a sum over the cables).
            let noise = ROUNDING * f0.abs();
            if total(terms, &cable_vectors(net, base, &trial)) <= f0 + 1e-4 * slope + noise {
                return Some((trial, lambda));
            }
        }
        lambda *= 100.0;
    }
    None
}
/// y_c = y⁰_c + u_b − u_a.
fn cable_vectors(net: &Network, base: &[[f64; 3]], u: &[[f64; 3]]) -> Vec<[f64; 3]> {
    net.segments
        .iter()
        .zip(base)
        .map(|(s, y0)| std::array::from_fn(|k| y0[k] + u[s.b as usize][k] - u[s.a as usize][k]))
        .collect()
}

fn total(terms: &impl CableTerms, y: &[[f64; 3]]) -> f64 {
    y.iter().enumerate().map(|(c, yc)| terms.value(c, yc)).sum()
}

/// g = ∂f/∂u per node and the largest |∇φ_c|.
fn node_forces(net: &Network, terms: &impl CableTerms, y: &[[f64; 3]]) -> (Vec<[f64; 3]>, f64) {
    let mut g = vec![[0.0; 3]; net.n_nodes()];
    let mut scale: f64 = 0.0;
    for (c, s) in net.segments.iter().enumerate() {
        let gc = terms.gradient(c, &y[c]);
        scale = scale.max(gc.iter().map(|v| v * v).sum::<f64>().sqrt());
        if s.a != s.b {
            (0..3).for_each(|k| {
                g[s.b as usize][k] += gc[k];
                g[s.a as usize][k] -= gc[k];
            });
        }
    }
    (g, scale)
}

/// The unknowns (one node pinned per connected piece of the active terms) and the upper
/// triangle of the generalized Hessian over them; None if no term is active.
fn hessian(
    net: &Network,
    terms: &impl CableTerms,
    y: &[[f64; 3]],
) -> Option<(Dofs, SparseColMat<usize, f64>)> {
    let dim = net.dim;
    let hessians: Vec<Option<[[f64; 3]; 3]>> =
        (0..y.len()).map(|c| terms.hessian(c, &y[c])).collect();
    let active = net
        .segments
        .iter()
        .zip(&hessians)
        .filter(|(s, h)| h.is_some() && s.a != s.b);
    let dofs = Dofs::new(net.n_nodes(), dim, active.map(|(s, _)| (s.a, s.b)));
    if dofs.len == 0 {
        return None;
    }
    let mut triplets: Vec<Triplet<usize, usize, f64>> =
        (0..dofs.len).map(|i| Triplet::new(i, i, 0.0)).collect();
    for (s, h) in net.segments.iter().zip(&hessians) {
        let Some(h) = h.filter(|_| s.a != s.b) else {
            continue;
        };
        let ends = [(s.b, 1.0), (s.a, -1.0)];
        let unknowns = || {
            ends.iter()
                .filter_map(|&(n, sg)| Some((dofs.first[n as usize]?, sg)))
        };
        for (i, si) in unknowns() {
            for (j, sj) in unknowns() {
                for (k, l) in (0..dim).flat_map(|k| (0..dim).map(move |l| (k, l))) {
                    if i + k <= j + l {
                        triplets.push(Triplet::new(i + k, j + l, si * sj * h[k][l]));
                    }
                }
            }
        }
    }
    let h = SparseColMat::try_new_from_triplets(dofs.len, dofs.len, &triplets).ok()?;
    Some((dofs, h))
}

/// The per-node vector `v` at the unknowns of `dofs`.
fn gather(dofs: &Dofs, v: &[[f64; 3]], dim: usize) -> Vec<f64> {
    let mut out = vec![0.0; dofs.len];
    for (n, first) in dofs.first.iter().enumerate() {
        if let Some(i) = first {
            (0..dim).for_each(|k| out[i + k] = v[n][k]);
        }
    }
    out
}

/// u + Δ, Δ given at the unknowns of `dofs` (zero elsewhere).
fn scatter_add(dofs: &Dofs, u: &[[f64; 3]], delta: &[f64], dim: usize) -> Vec<[f64; 3]> {
    let mut out = u.to_vec();
    for (n, first) in dofs.first.iter().enumerate() {
        if let Some(i) = first {
            (0..dim).for_each(|k| out[n][k] += delta[i + k]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::fixtures::strand;

    /// Quadratic springs ½|y − r_c|²: the minimum puts every node where its springs balance.
    struct Springs(Vec<[f64; 3]>);

    impl CableTerms for Springs {
        fn value(&self, c: usize, y: &[f64; 3]) -> f64 {
            (0..3).map(|k| 0.5 * (y[k] - self.0[c][k]).powi(2)).sum()
        }
        fn gradient(&self, c: usize, y: &[f64; 3]) -> [f64; 3] {
            std::array::from_fn(|k| y[k] - self.0[c][k])
        }
        fn hessian(&self, _: usize, _: &[f64; 3]) -> Option<[[f64; 3]; 3]> {
            Some(std::array::from_fn(|i| {
                std::array::from_fn(|j| f64::from(i == j))
            }))
        }
    }

    /// A closed strand of 3 segments, springs wanting the vectors `rest`, and its reference
    /// cable vectors (the base of y).
    fn closed_strand_springs() -> (Network, Vec<[f64; 3]>, Vec<[f64; 3]>) {
        let net = strand(3, 3.0, 4.0, 5.0, [0, 1]);
        let rest = vec![[0.3, -0.2, 0.0], [1.1, 0.4, 0.0], [-0.5, 1.0, 0.0]];
        let base = net
            .segments
            .iter()
            .map(|s| net.reference_vector(s))
            .collect();
        (net, rest, base)
    }

    #[test]
    fn a_quadratic_is_minimized_by_one_newton_step_to_force_balance() {
        // A closed strand of 3 segments: Σ_c y_c is the box's y period (0, 4) whatever u, so
        // springs that want y_c = r_c settle at y_c = r_c + λ, λ = ((0, 4) − Σ r_c)/3, each
        // pulling with force λ.
        let (net, rest, base) = closed_strand_springs();
        let lambda = [(0.0 - 0.9) / 3.0, (4.0 - 1.2) / 3.0];
        let limits = NewtonLimits {
            tol: 1e-13,
            max_iter: 5,
        };
        let m = minimize_terms(
            &net,
            &base,
            &Springs(rest.clone()),
            vec![[0.0; 3]; 3],
            limits,
            Ordering::Amd,
        );
        assert!(m.converged && m.iterations == 1, "{m:?}");
        for (y, r) in m.y.iter().zip(&rest) {
            assert!(
                (0..2).all(|k| (y[k] - r[k] - lambda[k]).abs() < 1e-13),
                "{y:?}"
            );
        }
        let want = 1.5 * (lambda[0].powi(2) + lambda[1].powi(2));
        assert!(
            (m.value - want).abs() < 1e-13 * want,
            "{} vs {want}",
            m.value
        );
    }

    #[test]
    fn an_unconverged_iteration_says_so_and_keeps_its_starting_point() {
        let (net, rest, base) = closed_strand_springs();
        let none = NewtonLimits {
            tol: 1e-13,
            max_iter: 0,
        };
        let start = vec![[0.0; 3]; 3];
        let m = minimize_terms(&net, &base, &Springs(rest), start, none, Ordering::Amd);
        assert!(!m.converged && m.iterations == 0);
        assert!(m.residual > 0.1, "{}", m.residual);
        assert_eq!(m.u, vec![[0.0; 3]; 3]);
    }
}
