//! The cone rows of the cables in Clarabel's form A x + s = b, s ∈ K.
//!
//! Cable c's vector is d_c = D⁰_c + γ D⁰_{c,y} e_x + u_b − u_a (docs/model.md, "Deformation and
//! box": F·D⁰ with F = I + γ e_x⊗e_y, D⁰ the reference vector through the integer image shift,
//! u the non-affine displacements). Its cone SOC(dim + 1) = {(s₀, s₁…): |s₁…| ≤ s₀} holds
//! s = (ℓ_c [+ t_c], d_c): the rows are b = (ℓ_c, D⁰_c [+ γ D⁰_{c,y} e_x]) and
//! A = −∂s/∂x.

use super::dofs::Dofs;
use crate::network::graph::Network;

/// How the shear enters: a given strain, or the unknown in column `col`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shear {
    Fixed(f64),
    Unknown { col: usize },
}

/// Triplets of A and the right-hand side b of the cables' cones, `dim + 1` rows per cable.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConeRows {
    pub rows: Vec<usize>,
    pub cols: Vec<usize>,
    pub vals: Vec<f64>,
    pub b: Vec<f64>,
}

impl ConeRows {
    fn push(&mut self, row: usize, col: usize, val: f64) {
        self.rows.push(row);
        self.cols.push(col);
        self.vals.push(val);
    }
}

/// The cone rows of every cable of `net`; `stretch`: the column of t_0 (cable c's stretch t_c
/// in column stretch + c widens its cone to |d_c| ≤ ℓ_c + t_c), None for |d_c| ≤ ℓ_c.
pub fn cable_rows(net: &Network, dofs: &Dofs, shear: Shear, stretch: Option<usize>) -> ConeRows {
    let dim = net.dim;
    let mut out = ConeRows::default();
    for (c, s) in net.segments.iter().enumerate() {
        let r0 = c * (dim + 1);
        let d0 = net.reference_vector(s);
        out.b.push(s.rest_length);
        if let Some(t0) = stretch {
            out.push(r0, t0 + c, -1.0);
        }
        for k in 0..dim {
            let row = r0 + 1 + k;
            out.b.push(d0[k]);
            if s.a != s.b {
                if let Some(i) = dofs.first[s.b as usize] {
                    out.push(row, i + k, -1.0);
                }
                if let Some(i) = dofs.first[s.a as usize] {
                    out.push(row, i + k, 1.0);
                }
            }
        }
        match shear {
            Shear::Fixed(gamma) => out.b[r0 + 1] += gamma * d0[1],
            Shear::Unknown { col } => out.push(r0 + 1, col, -d0[1]),
        }
    }
    out
}

/// The cable vectors d_c at displacements `u` (indexed by `dofs`) and shear γ.
pub fn cable_vectors(net: &Network, dofs: &Dofs, u: &[f64], gamma: f64) -> Vec<[f64; 3]> {
    let at = |n: u32, k: usize| dofs.first[n as usize].map_or(0.0, |i| u[i + k]);
    net.segments
        .iter()
        .map(|s| {
            let mut d = net.reference_vector(s);
            d[0] += gamma * d[1];
            for (k, dk) in d.iter_mut().enumerate().take(net.dim) {
                *dk += at(s.b, k) - at(s.a, k);
            }
            d
        })
        .collect()
}

/// |v|.
pub fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
