//! `FiberProblem`: one network under one imposed deformation, as a `minimize::Problem`.
//!
//! DOFs are the non-affine displacements u of nodes 1..n (node 0 pinned, u₀ = 0), so
//! n_dof = dim·(n − 1); the segment vector is d = F·D⁰ + (u_b − u_a) (docs/model.md).
//! Everything that depends only on the network (D⁰, |D⁰|, rest lengths, hinge lengths, the
//! Hessian pattern) is precomputed once; `set_deformation` only refreshes (F − I)·D⁰.

use faer::sparse::SparseColMat;

use super::MechanicsError;
use super::convex::Curvature;
use super::defect::{self, Defect};
use super::deformation::{Deformation, Strain};
use super::energy::Material;
use super::pattern::HessianPattern;
use crate::minimize::Problem;
use crate::network::graph::Network;

pub struct FiberProblem<'a> {
    pub(crate) net: &'a Network,
    pub(crate) dim: usize,
    pub(crate) mat: Material,
    pub(crate) def: Deformation,
    pub(crate) seg_nodes: Vec<[u32; 2]>,
    /// Reference vectors D⁰, stride `dim`.
    pub(crate) d0: Vec<f64>,
    pub(crate) l0: Vec<f64>,
    pub(crate) rest: Vec<f64>,
    /// Stretch stiffness μ/ℓ_j per segment.
    pub(crate) k_stretch: Vec<f64>,
    /// Affine increments (F − I)·D⁰, stride `dim`.
    pub(crate) e_aff: Vec<f64>,
    pub(crate) hinge_segs: Vec<[u32; 2]>,
    /// 1/l per hinge, l = (ℓ_in + ℓ_out)/2.
    pub(crate) hinge_inv_l: Vec<f64>,
    /// Node lists of all terms (segments [a, b], then hinges [p, node, q]), flattened.
    pub(crate) term_nodes: Vec<u32>,
    pub(crate) pattern: HessianPattern,
}

impl<'a> FiberProblem<'a> {
    pub fn new(net: &'a Network, mat: Material, def: Deformation) -> Result<Self, MechanicsError> {
        mat.validate()?;
        def.validate()?;
        validate_network(net)?;
        let dim = net.dim;
        let nseg = net.segments.len();
        let (mut d0, mut l0, mut rest) = (Vec::with_capacity(nseg * dim), Vec::new(), Vec::new());
        let mut seg_nodes = Vec::with_capacity(nseg);
        for s in &net.segments {
            let v = net.reference_vector(s);
            d0.extend_from_slice(&v[..dim]);
            l0.push(v.iter().map(|x| x * x).sum::<f64>().sqrt());
            rest.push(s.rest_length);
            seg_nodes.push([s.a, s.b]);
        }
        let mut hinge_segs = Vec::with_capacity(net.hinges.len());
        let mut hinge_inv_l = Vec::with_capacity(net.hinges.len());
        for h in &net.hinges {
            hinge_segs.push([h.seg_in, h.seg_out]);
            hinge_inv_l.push(2.0 / (rest[h.seg_in as usize] + rest[h.seg_out as usize]));
        }
        let mut term_nodes = Vec::with_capacity(2 * nseg + 3 * hinge_segs.len());
        for s in &seg_nodes {
            term_nodes.extend_from_slice(s);
        }
        for [i, o] in &hinge_segs {
            let (si, so) = (seg_nodes[*i as usize], seg_nodes[*o as usize]);
            term_nodes.extend_from_slice(&[si[0], si[1], so[1]]);
        }
        let n_dof = dim * (net.n_nodes() - 1);
        let terms = term_slices(&term_nodes, nseg);
        let pattern = HessianPattern::new(n_dof, dim, terms);
        let mut p = FiberProblem {
            net,
            dim,
            mat,
            def,
            seg_nodes,
            d0,
            l0,
            rest,
            k_stretch: Vec::new(),
            e_aff: Vec::new(),
            hinge_segs,
            hinge_inv_l,
            term_nodes,
            pattern,
        };
        p.set_deformation(def)?;
        p.set_material(mat)?;
        Ok(p)
    }

    /// Changes the imposed deformation (keeps every precomputed network quantity).
    pub fn set_deformation(&mut self, def: Deformation) -> Result<(), MechanicsError> {
        def.validate()?;
        self.def = def;
        let dim = self.dim;
        self.e_aff.clear();
        for d in self.d0.chunks_exact(dim) {
            let v = [d[0], d[1], if dim == 3 { d[2] } else { 0.0 }];
            self.e_aff
                .extend_from_slice(&def.affine_increment(v)[..dim]);
        }
        if defect::active() == Some(Defect::LeesEdwardsDropped) {
            let ly = self.net.box_lengths[1];
            for (s, e) in self
                .net
                .segments
                .iter()
                .zip(self.e_aff.chunks_exact_mut(dim))
            {
                if s.shift[1] == 1 {
                    e[0] -= def.gamma * ly;
                }
            }
        }
        Ok(())
    }

    /// Changes μ and κ.
    pub fn set_material(&mut self, mat: Material) -> Result<(), MechanicsError> {
        mat.validate()?;
        self.mat = mat;
        self.k_stretch = self.rest.iter().map(|l| mat.mu / l).collect();
        match defect::active() {
            Some(Defect::BendDoubled) => self.mat.kappa *= 2.0,
            Some(Defect::StretchDropped) => {
                for (k, d) in self
                    .k_stretch
                    .iter_mut()
                    .zip(self.d0.chunks_exact(self.dim))
                {
                    if d[1].abs() < 1e-9 {
                        *k = 0.0;
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }

    pub fn network(&self) -> &'a Network {
        self.net
    }
    pub fn dim(&self) -> usize {
        self.dim
    }
    pub fn material(&self) -> Material {
        self.mat
    }
    pub fn deformation(&self) -> Deformation {
        self.def
    }
    /// Current volume V = V₀(1 + ε).
    pub fn volume(&self) -> f64 {
        self.def.volume(self.net.volume())
    }
    pub fn n_segments(&self) -> usize {
        self.seg_nodes.len()
    }
    pub fn n_hinges(&self) -> usize {
        self.hinge_segs.len()
    }

    /// Checks a DOF vector's length (for callers handing in user data).
    pub fn check_dofs(&self, x: &[f64]) -> Result<(), MechanicsError> {
        if x.len() != self.n_dof() {
            return Err(MechanicsError::DofCount {
                got: x.len(),
                expected: self.n_dof(),
            });
        }
        Ok(())
    }

    /// ∂(F·D⁰)/∂strain for every segment, stride `dim` (bond space).
    pub fn strain_direction(&self, s: Strain) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.d0.len());
        for d in self.d0.chunks_exact(self.dim) {
            let w = s.direction([d[0], d[1], if self.dim == 3 { d[2] } else { 0.0 }]);
            v.extend_from_slice(&w[..self.dim]);
        }
        v
    }
}

/// The terms' node lists: segments (2 nodes) then hinges (3 nodes).
pub(crate) fn term_slices(term_nodes: &[u32], nseg: usize) -> impl Iterator<Item = &[u32]> + Clone {
    let (s, h) = term_nodes.split_at(2 * nseg);
    s.chunks_exact(2).chain(h.chunks_exact(3))
}

fn validate_network(net: &Network) -> Result<(), MechanicsError> {
    let bad = |m: String| Err(MechanicsError::Network(m));
    if net.dim != 2 && net.dim != 3 {
        return bad(format!("dim = {} must be 2 or 3", net.dim));
    }
    let n = net.n_nodes();
    if n < 2 {
        return bad(format!("n_nodes = {n} must be >= 2"));
    }
    if net.box_lengths[..net.dim]
        .iter()
        .any(|l| !(l.is_finite() && *l > 0.0))
    {
        return bad(format!(
            "box_lengths = {:?} must be finite and > 0",
            net.box_lengths
        ));
    }
    for (j, s) in net.segments.iter().enumerate() {
        if s.a as usize >= n || s.b as usize >= n {
            return bad(format!("segment {j} references a node >= n_nodes = {n}"));
        }
        if !(s.rest_length.is_finite() && s.rest_length > 0.0) {
            return bad(format!(
                "segment {j} rest_length = {} must be finite and > 0",
                s.rest_length
            ));
        }
        let v = net.reference_vector(s);
        if v.iter().all(|x| *x == 0.0) {
            return bad(format!("segment {j} has a zero reference vector"));
        }
    }
    let ns = net.segments.len();
    for (k, h) in net.hinges.iter().enumerate() {
        if h.seg_in as usize >= ns || h.seg_out as usize >= ns {
            return bad(format!(
                "hinge {k} references a segment >= n_segments = {ns}"
            ));
        }
        let (si, so) = (
            net.segments[h.seg_in as usize],
            net.segments[h.seg_out as usize],
        );
        if si.b != h.node || so.a != h.node {
            return bad(format!(
                "hinge {k}: segment_in must end and segment_out start at node {}",
                h.node
            ));
        }
    }
    Ok(())
}

impl Problem for FiberProblem<'_> {
    fn n_dof(&self) -> usize {
        self.dim * (self.net.n_nodes() - 1)
    }

    fn energy(&self, x: &[f64]) -> f64 {
        let s = self.sums(x);
        s.e_stretch + s.e_bend
    }

    fn energy_gradient(&self, x: &[f64], grad: &mut [f64]) -> f64 {
        let s = self.sums_with_gradient(x, grad);
        s.e_stretch + s.e_bend
    }

    fn hessian(&self, x: &[f64]) -> SparseColMat<usize, f64> {
        SparseColMat::new(
            self.pattern.symbolic.clone(),
            self.hessian_values(x, Curvature::Exact),
        )
    }

    fn convex_hessian(&self, x: &[f64]) -> Option<SparseColMat<usize, f64>> {
        Some(SparseColMat::new(
            self.pattern.symbolic.clone(),
            self.hessian_values(x, Curvature::Convex),
        ))
    }

    fn multipliers(&self, x: &[f64]) -> Option<Vec<f64>> {
        Some(self.tensions(x))
    }

    fn linearized_multipliers(&self, x: &[f64], dx: &[f64]) -> Vec<f64> {
        self.linearized_tensions(x, dx)
    }

    fn hessian_at_multipliers(&self, x: &[f64], y: &[f64]) -> SparseColMat<usize, f64> {
        SparseColMat::new(
            self.pattern.symbolic.clone(),
            self.hessian_values(x, Curvature::AtTensions(y)),
        )
    }

    fn convex_hessian_at_multipliers(
        &self,
        x: &[f64],
        y: &[f64],
    ) -> Option<SparseColMat<usize, f64>> {
        Some(SparseColMat::new(
            self.pattern.symbolic.clone(),
            self.hessian_values(x, Curvature::ConvexAtTensions(y)),
        ))
    }

    fn force_scale(&self, x: &[f64]) -> f64 {
        self.sums(x).force_sq.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::fixtures::triangular;

    fn err(net: &Network) -> String {
        FiberProblem::new(
            net,
            Material::new(1.0, 0.1).unwrap(),
            Deformation::default(),
        )
        .err()
        .expect("must fail")
        .to_string()
    }

    #[test]
    fn bad_networks_are_rejected_with_a_reason() {
        let good = triangular(2, 2, 1.0, 0);
        let mut n = good.clone();
        n.dim = 4;
        assert!(err(&n).contains("dim = 4 must be 2 or 3"));
        let mut n = good.clone();
        n.segments[3].rest_length = 0.0;
        assert!(err(&n).contains("segment 3 rest_length = 0 must be finite and > 0"));
        let mut n = good.clone();
        n.segments[0].b = 999;
        assert!(err(&n).contains("segment 0 references a node"));
        let mut n = good.clone();
        n.hinges[0].node = n.segments[n.hinges[0].seg_in as usize].a;
        assert!(err(&n).contains("hinge 0"));
        let mut n = good;
        n.box_lengths[1] = f64::NAN;
        assert!(err(&n).contains("box_lengths"));
    }

    #[test]
    fn bad_material_deformation_and_dofs_name_the_parameter() {
        let net = triangular(2, 2, 1.0, 0);
        let e = FiberProblem::new(
            &net,
            Material {
                mu: 1.0,
                kappa: f64::INFINITY,
            },
            Deformation::default(),
        )
        .err()
        .unwrap();
        assert!(e.to_string().contains("kappa"));
        let mut p = FiberProblem::new(
            &net,
            Material::new(1.0, 0.0).unwrap(),
            Deformation::default(),
        )
        .unwrap();
        assert!(
            p.set_deformation(Deformation {
                gamma: 0.0,
                eps: -2.0
            })
            .unwrap_err()
            .to_string()
            .contains("eps")
        );
        assert!(
            p.check_dofs(&[0.0; 3])
                .unwrap_err()
                .to_string()
                .contains("n_dof")
        );
    }
}
