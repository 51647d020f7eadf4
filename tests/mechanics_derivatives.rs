//! Analytic gradient and Hessian of the fiber energy against finite differences, on the
//! three fixture architectures at γ = 0, 0.3 and 5, plus the undeformed-state and translation
//! invariances.

use faer::sparse::SparseColMat;
use fibernet::mechanics::fixtures::{cubic_3d, mikado_like, triangular};
use fibernet::mechanics::{Deformation, FiberProblem, Material};
use fibernet::minimize::Problem;
use fibernet::network::graph::Network;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn networks() -> Vec<(&'static str, Network)> {
    vec![
        ("triangular", triangular(4, 4, 0.8, 7)),
        ("cubic_3d", cubic_3d(3, 0.7, 3)),
        ("mikado_like", mikado_like()),
    ]
}

fn random_dofs(n: usize, amp: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| amp * (rng.random::<f64>() - 0.5)).collect()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// y = H x for a symmetric matrix stored as its upper triangle.
fn sym_upper_mul(h: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let (s, v) = (h.symbolic(), h.val());
    let mut y = vec![0.0; x.len()];
    for c in 0..s.ncols() {
        for k in s.col_ptr()[c]..s.col_ptr()[c + 1] {
            let r = s.row_idx()[k];
            y[r] += v[k] * x[c];
            if r != c {
                y[c] += v[k] * x[r];
            }
        }
    }
    y
}

#[test]
fn gradient_matches_central_differences() {
    let mat = Material::new(1.0, 0.01).unwrap();
    for (name, net) in networks() {
        for gamma in [0.0, 0.3, 5.0] {
            let p = FiberProblem::new(&net, mat, Deformation { gamma, eps: 0.02 }).unwrap();
            let x = random_dofs(p.n_dof(), 0.1, 11);
            let mut g = vec![0.0; p.n_dof()];
            p.energy_gradient(&x, &mut g);
            let h = 1e-6;
            let mut fd = vec![0.0; p.n_dof()];
            let mut xp = x.clone();
            for i in 0..x.len() {
                xp[i] = x[i] + h;
                let ep = p.energy(&xp);
                xp[i] = x[i] - h;
                let em = p.energy(&xp);
                xp[i] = x[i];
                fd[i] = (ep - em) / (2.0 * h);
            }
            let err: Vec<f64> = g.iter().zip(&fd).map(|(a, b)| a - b).collect();
            let rel = norm(&err) / norm(&g);
            assert!(rel <= 1e-6, "{name} γ={gamma}: gradient rel error {rel:e}");
        }
    }
}

#[test]
fn hessian_vector_products_match_gradient_differences() {
    let mat = Material::new(1.0, 0.05).unwrap();
    for (name, net) in networks() {
        for gamma in [0.0, 0.3, 5.0] {
            let p = FiberProblem::new(&net, mat, Deformation { gamma, eps: -0.01 }).unwrap();
            let x = random_dofs(p.n_dof(), 0.1, 5);
            let w = random_dofs(p.n_dof(), 1.0, 6);
            let hm = p.hessian(&x);
            let hw = sym_upper_mul(&hm, &w);
            let hw_bond = p.hessian_vector(&x, &w);
            let h = 1e-6;
            let (mut gp, mut gm) = (vec![0.0; p.n_dof()], vec![0.0; p.n_dof()]);
            let xp: Vec<f64> = x.iter().zip(&w).map(|(a, b)| a + h * b).collect();
            let xm: Vec<f64> = x.iter().zip(&w).map(|(a, b)| a - h * b).collect();
            p.energy_gradient(&xp, &mut gp);
            p.energy_gradient(&xm, &mut gm);
            let fd: Vec<f64> = gp
                .iter()
                .zip(&gm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect();
            for (what, v) in [("sparse", &hw), ("bond-space", &hw_bond)] {
                let err: Vec<f64> = v.iter().zip(&fd).map(|(a, b)| a - b).collect();
                let rel = norm(&err) / norm(&fd);
                assert!(rel <= 1e-6, "{name} γ={gamma} {what}: Hv rel error {rel:e}");
            }
        }
    }
}

#[test]
fn undeformed_network_has_zero_energy_and_force() {
    for (name, net) in networks() {
        let p = FiberProblem::new(
            &net,
            Material::new(1.0, 0.1).unwrap(),
            Deformation::default(),
        )
        .unwrap();
        let x = vec![0.0; p.n_dof()];
        let mut g = vec![1.0; p.n_dof()];
        let e = p.energy_gradient(&x, &mut g);
        assert!(e.abs() < 1e-28, "{name}: E = {e:e}");
        // Lattice fixtures are exactly straight. The crossing lines' node positions are rounded
        // to doubles, so a 1.2e-3 segment is off its line by ~1e-16 in position, ~1e-13 in
        // angle; that residual curvature is the force floor there.
        let floor = if name == "mikado_like" { 1e-12 } else { 1e-14 };
        assert!(norm(&g) < floor, "{name}: |g| = {:e}", norm(&g));
        assert!(p.force_scale(&x) < floor);
    }
}

#[test]
fn rigid_translation_changes_nothing() {
    let mat = Material::new(1.0, 0.02).unwrap();
    for (name, net) in networks() {
        let p = FiberProblem::new(
            &net,
            mat,
            Deformation {
                gamma: 0.3,
                eps: 0.01,
            },
        )
        .unwrap();
        let mut moved = net.clone();
        for x in &mut moved.positions {
            for (k, t) in [0.37, -0.21, 0.11].iter().enumerate().take(net.dim) {
                x[k] += t;
            }
        }
        let q = FiberProblem::new(
            &moved,
            mat,
            Deformation {
                gamma: 0.3,
                eps: 0.01,
            },
        )
        .unwrap();
        let x = random_dofs(p.n_dof(), 0.1, 9);
        let (mut g, mut gq) = (vec![0.0; p.n_dof()], vec![0.0; p.n_dof()]);
        let (e, eq) = (
            p.energy_gradient(&x, &mut g),
            q.energy_gradient(&x, &mut gq),
        );
        assert!((e - eq).abs() <= 1e-12 * e, "{name}: E {e} vs {eq}");
        let err: Vec<f64> = g.iter().zip(&gq).map(|(a, b)| a - b).collect();
        assert!(
            norm(&err) <= 1e-10 * norm(&g),
            "{name}: gradient changed by {:e}",
            norm(&err)
        );
    }
}
