//! The two cone programs of κ = 0 as data (min ½xᵀPx + qᵀx s.t. A x + s = b, s ∈ K), apart
//! from the solver call.
//!
//! - γ_c (SOCP): x = (u, γ), maximize ±γ subject to |d_c(u, γ)| ≤ ℓ_c for every cable.
//! - E_min(γ) (conic QP): x = (u, t), minimize Σ_c (μ/2ℓ_c) t_c² subject to
//!   |d_c(u, γ)| ≤ ℓ_c + t_c. t_c ≥ 0 need not be stated: where |d_c| < ℓ_c the optimum takes
//!   t_c = 0, so t_c = max(|d_c| − ℓ_c, 0) and the objective is the tension-only energy.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{SecondOrderConeT, SupportedConeT};

use super::cones::{ConeRows, Shear, cable_rows};
use super::dofs::Dofs;
use crate::network::graph::Network;

/// One cone program in Clarabel's form.
#[derive(Clone, Debug)]
pub struct ConeProgram {
    pub p: CscMatrix<f64>,
    pub q: Vec<f64>,
    pub a: CscMatrix<f64>,
    pub b: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
}

/// The unknowns of the cables of `net`: every node but one pinned per connected piece.
pub fn cable_dofs(net: &Network) -> Dofs {
    Dofs::new(
        net.n_nodes(),
        net.dim,
        net.segments.iter().map(|s| (s.a, s.b)),
    )
}

/// max direction·γ s.t. |d_c(u, γ)| ≤ ℓ_c; γ is the last unknown, column `dofs.len`.
pub fn critical_strain_program(net: &Network, dofs: &Dofs, direction: f64) -> ConeProgram {
    let n = dofs.len + 1;
    let rows = cable_rows(net, dofs, Shear::Unknown { col: dofs.len }, None);
    let mut q = vec![0.0; n];
    q[dofs.len] = -direction;
    assemble(net, n, CscMatrix::zeros((n, n)), q, rows)
}

/// min Σ_c (μ/2ℓ_c) t_c² s.t. |d_c(u, γ)| ≤ ℓ_c + t_c; t_c is column `dofs.len + c`.
pub fn energy_program(net: &Network, dofs: &Dofs, gamma: f64, mu: f64) -> ConeProgram {
    let n_cables = net.segments.len();
    let n = dofs.len + n_cables;
    let rows = cable_rows(net, dofs, Shear::Fixed(gamma), Some(dofs.len));
    let diag: Vec<usize> = (dofs.len..n).collect();
    let stiffness = net.segments.iter().map(|s| mu / s.rest_length).collect();
    let p = CscMatrix::new_from_triplets(n, n, diag.clone(), diag, stiffness);
    assemble(net, n, p, vec![0.0; n], rows)
}

fn assemble(net: &Network, n: usize, p: CscMatrix<f64>, q: Vec<f64>, r: ConeRows) -> ConeProgram {
    let m = r.b.len();
    ConeProgram {
        p,
        q,
        a: CscMatrix::new_from_triplets(m, n, r.rows, r.cols, r.vals),
        b: r.b,
        cones: vec![SecondOrderConeT(net.dim + 1); net.segments.len()],
    }
}
