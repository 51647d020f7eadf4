//! Assembly of the per-term kernels (`energy.rs`) over a whole network, in bond space.
//!
//! The bond force G_j = ∂E/∂d_j collects the stretching force of segment j and the bending
//! forces of the hinges it belongs to; the node gradient is Bᵀ G (g_b += G_j, g_a −= G_j), and
//! the virial stresses are Σ_j G_j · ∂d_j/∂strain. The bond-space Hessian H_bond (one block per
//! segment, 2×2 blocks per hinge) gives the node Hessian Bᵀ H_bond B, Hessian-vector products,
//! and the strain derivatives used by the linear response.

use super::convex::{Curvature, bend_hessian_convex, stretch_hessian_convex};
use super::energy::{Block, bend, bend_hessian, dot, stretch, stretch_hessian, tangent_block};
use super::pattern::for_each_upper;
use super::problem::{FiberProblem, term_slices};

/// Energy parts and the squared force scale of one state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sums {
    pub e_stretch: f64,
    pub e_bend: f64,
    /// Σ over segment terms |∂E/∂d|² plus Σ over hinge terms (|∂E/∂d₁|² + |∂E/∂d₂|²).
    pub force_sq: f64,
}

#[inline(always)]
fn load<const D: usize>(v: &[f64], j: usize) -> [f64; D] {
    v[j * D..j * D + D].try_into().unwrap()
}

#[inline(always)]
fn add<const D: usize>(v: &mut [f64], j: usize, x: &[f64; D]) {
    for (o, a) in v[j * D..j * D + D].iter_mut().zip(x) {
        *o += a;
    }
}

/// q = y/(k|d|) of `tangent_block` for tension y (0 for a segment without stiffness).
#[inline(always)]
fn at_tension(y: f64, k: f64, inv_r: f64) -> f64 {
    if k > 0.0 { y * inv_r / k } else { 0.0 }
}

/// Entry range of node `n` in a DOF vector of stride `d` (node 0 is pinned and has none).
#[inline(always)]
fn dofs(n: u32, d: usize) -> Option<std::ops::Range<usize>> {
    let i = (n as usize).checked_sub(1)? * d;
    Some(i..i + d)
}

/// Displacement of node `n` (u₀ = 0) from the DOF vector `x`.
///
/// # Safety
/// `n` < n_nodes and `x.len()` = D·(n_nodes − 1).
#[inline(always)]
unsafe fn node_u<const D: usize>(x: &[f64], n: u32) -> [f64; D] {
    match dofs(n, D) {
        // SAFETY: the range lies inside `x` by the caller's contract.
        Some(r) => unsafe { x.get_unchecked(r) }.try_into().unwrap(),
        None => [0.0; D],
    }
}

/// `op(g, f)` on the gradient entries g of node `n` (none for the pinned node 0).
///
/// # Safety
/// As for `node_u`, with `grad` in place of `x`.
#[inline(always)]
unsafe fn node_apply<const D: usize>(
    grad: &mut [f64],
    n: u32,
    f: &[f64; D],
    op: impl Fn(&mut f64, f64),
) {
    if let Some(r) = dofs(n, D) {
        // SAFETY: the range lies inside `grad` by the caller's contract.
        for (g, v) in unsafe { grad.get_unchecked_mut(r) }.iter_mut().zip(f) {
            op(g, *v);
        }
    }
}

#[inline(always)]
fn plus(g: &mut f64, v: f64) {
    *g += v;
}

#[inline(always)]
fn minus(g: &mut f64, v: f64) {
    *g -= v;
}

const NONE: u8 = 0;
const BOND: u8 = 1;
const NODE: u8 = 2;

/// Dispatches a const-generic method on the runtime dimension.
macro_rules! by_dim {
    ($self:ident . $f:ident ( $($a:expr),* )) => {
        match $self.dim { 2 => $self.$f::<2>($($a),*), _ => $self.$f::<3>($($a),*) }
    };
}

impl FiberProblem<'_> {
    /// Checks the lengths the unchecked node accesses rely on: node indices are < n_nodes
    /// (`FiberProblem::new`), so every node's DOF range lies inside a vector of length n_dof.
    pub(super) fn check_len(&self, v: &[f64]) {
        assert_eq!(v.len(), self.dim * (self.net.n_nodes() - 1));
    }

    /// e = (F − I)D⁰ + u_b − u_a of segment j (`x` checked by `check_len`).
    #[inline(always)]
    pub(super) fn increment<const D: usize>(&self, x: &[f64], j: usize) -> [f64; D] {
        let [a, b] = self.seg_nodes[j];
        // SAFETY: a, b < n_nodes and the caller checked `x` with `check_len`.
        let (ua, ub): ([f64; D], [f64; D]) = unsafe { (node_u(x, a), node_u(x, b)) };
        let mut e: [f64; D] = load(&self.e_aff, j);
        for k in 0..D {
            e[k] += ub[k] - ua[k];
        }
        e
    }

    /// Energy pass. `OUT` selects what else is written into `out` (which it overwrites):
    /// `NONE`, `BOND` (∂E/∂d_j, stride D) or `NODE` (∂E/∂x, the DOF gradient).
    fn pass<const D: usize, const OUT: u8>(&self, x: &[f64], out: &mut [f64]) -> Sums {
        self.check_len(x);
        let nseg = self.seg_nodes.len();
        match OUT {
            BOND => assert_eq!(out.len(), nseg * D),
            NODE => self.check_len(out),
            _ => {}
        }
        out.fill(0.0);
        let mut s = Sums::default();
        let tangents = self.stretch_pass::<D, OUT>(x, out, &mut s);
        if self.mat.kappa > 0.0 {
            self.bend_pass::<D, OUT>(&tangents, out, &mut s);
        }
        s
    }

    /// The stretching terms of `pass`, adding into `out` and `s`; returns each segment's unit
    /// tangent and 1/|d| (stride D + 1), which the bending terms read.
    #[inline(always)]
    fn stretch_pass<const D: usize, const OUT: u8>(
        &self,
        x: &[f64],
        out: &mut [f64],
        s: &mut Sums,
    ) -> Vec<f64> {
        let mut tr = vec![0.0; self.seg_nodes.len() * (D + 1)];
        let segs = self
            .seg_nodes
            .iter()
            .zip(self.d0.chunks_exact(D))
            .zip(self.e_aff.chunks_exact(D));
        let lens = self.l0.iter().zip(&self.rest).zip(&self.k_stretch);
        for (j, ((((&[a, b], d0), ea), ((&l0, &rest), &ks)), o)) in
            segs.zip(lens).zip(tr.chunks_exact_mut(D + 1)).enumerate()
        {
            // SAFETY: a, b < n_nodes and `x` passed `check_len`.
            let (ua, ub): ([f64; D], [f64; D]) = unsafe { (node_u(x, a), node_u(x, b)) };
            let mut e = [0.0; D];
            for k in 0..D {
                e[k] = ea[k] + ub[k] - ua[k];
            }
            let st = stretch::<D>(d0.try_into().unwrap(), &e, l0, rest, ks);
            s.e_stretch += st.energy;
            s.force_sq += dot(&st.force, &st.force);
            o[..D].copy_from_slice(&st.t);
            o[D] = st.inv_r;
            match OUT {
                BOND => out[j * D..j * D + D].copy_from_slice(&st.force),
                // SAFETY: a, b < n_nodes and `out` passed `check_len`.
                NODE => unsafe {
                    node_apply(out, b, &st.force, plus);
                    node_apply(out, a, &st.force, minus);
                },
                _ => {}
            }
        }
        tr
    }

    /// The bending terms of `pass` from the segments' tangents `tr`, adding into `out`, `s`.
    #[inline(always)]
    fn bend_pass<const D: usize, const OUT: u8>(&self, tr: &[f64], out: &mut [f64], s: &mut Sums) {
        let kappa = self.mat.kappa;
        let hinge_nodes = self.term_nodes[2 * self.seg_nodes.len()..].chunks_exact(3);
        for ((&[i, o], &inv_l), nodes) in self
            .hinge_segs
            .iter()
            .zip(&self.hinge_inv_l)
            .zip(hinge_nodes)
        {
            let (i, o) = (i as usize, o as usize);
            // SAFETY: hinge segments are < nseg (`FiberProblem::new`) and `tr` holds
            // D + 1 entries per segment.
            let (ta, tb) = unsafe {
                (
                    tr.get_unchecked(i * (D + 1)..(i + 1) * (D + 1)),
                    tr.get_unchecked(o * (D + 1)..(o + 1) * (D + 1)),
                )
            };
            let bd = bend::<D>(
                ta[..D].try_into().unwrap(),
                ta[D],
                tb[..D].try_into().unwrap(),
                tb[D],
                kappa * inv_l,
            );
            s.e_bend += bd.energy;
            s.force_sq += dot(&bd.force_in, &bd.force_in) + dot(&bd.force_out, &bd.force_out);
            match OUT {
                BOND => {
                    add(out, i, &bd.force_in);
                    add(out, o, &bd.force_out);
                }
                // d₁ = u_n − u_p, d₂ = u_q − u_n.
                NODE => {
                    let f_n: [f64; D] = std::array::from_fn(|k| bd.force_in[k] - bd.force_out[k]);
                    // SAFETY: hinge nodes are segment nodes (< n_nodes); `out` passed
                    // `check_len`.
                    unsafe {
                        node_apply(out, nodes[0], &bd.force_in, minus);
                        node_apply(out, nodes[1], &f_n, plus);
                        node_apply(out, nodes[2], &bd.force_out, plus);
                    }
                }
                _ => {}
            }
        }
    }

    pub fn sums(&self, x: &[f64]) -> Sums {
        by_dim!(self.pass_energy(x))
    }

    fn pass_energy<const D: usize>(&self, x: &[f64]) -> Sums {
        self.pass::<D, NONE>(x, &mut [])
    }

    fn pass_bond<const D: usize>(&self, x: &[f64], bond: &mut [f64]) -> Sums {
        self.pass::<D, BOND>(x, bond)
    }

    fn pass_node<const D: usize>(&self, x: &[f64], grad: &mut [f64]) -> Sums {
        self.pass::<D, NODE>(x, grad)
    }

    /// Energy parts and force scale; writes ∂E/∂u (the gradient, length n_dof) into `grad`.
    pub fn sums_with_gradient(&self, x: &[f64], grad: &mut [f64]) -> Sums {
        by_dim!(self.pass_node(x, grad))
    }

    /// Energy parts and force scale; writes the bond forces ∂E/∂d_j (stride dim) into `bond`.
    pub fn sums_with_bond_forces(&self, x: &[f64], bond: &mut [f64]) -> Sums {
        by_dim!(self.pass_bond(x, bond))
    }

    /// Node gradient Bᵀ y of a bond-space vector y, into `out` (length n_dof).
    pub fn scatter(&self, y: &[f64], out: &mut [f64]) {
        let d = self.dim;
        out.fill(0.0);
        for (y_j, [a, b]) in y.chunks_exact(d).zip(&self.seg_nodes) {
            if let Some(r) = dofs(*b, d) {
                out[r].iter_mut().zip(y_j).for_each(|(o, v)| *o += v);
            }
            if let Some(r) = dofs(*a, d) {
                out[r].iter_mut().zip(y_j).for_each(|(o, v)| *o -= v);
            }
        }
    }

    /// Bond-space image B w of node displacements w: (B w)_j = w_b − w_a.
    pub fn gather(&self, w: &[f64]) -> Vec<f64> {
        let d = self.dim;
        let node = |n: u32, k: usize| dofs(n, d).map_or(0.0, |r| w[r.start + k]);
        let mut v = Vec::with_capacity(self.d0.len());
        for &[a, b] in &self.seg_nodes {
            v.extend((0..d).map(|k| node(b, k) - node(a, k)));
        }
        v
    }

    /// The bond-space Hessian blocks at `x`: per segment the stretching block, per hinge
    /// (H₁₁, H₁₂, H₂₂), handed to `f` as they are computed.
    fn bond_blocks<const D: usize>(
        &self,
        x: &[f64],
        curvature: Curvature<'_>,
        mut seg: impl FnMut(usize, &Block<D>),
        mut hinge: impl FnMut(usize, usize, &[Block<D>; 3]),
    ) {
        self.check_len(x);
        let nseg = self.seg_nodes.len();
        let mut tr = vec![0.0; nseg * (D + 1)];
        for j in 0..nseg {
            let ks = self.k_stretch[j];
            let st = stretch::<D>(
                &load(&self.d0, j),
                &self.increment::<D>(x, j),
                self.l0[j],
                self.rest[j],
                ks,
            );
            tr[j * (D + 1)..j * (D + 1) + D].copy_from_slice(&st.t);
            tr[j * (D + 1) + D] = st.inv_r;
            seg(
                j,
                &match curvature {
                    Curvature::Exact => stretch_hessian(&st, ks),
                    Curvature::Convex => stretch_hessian_convex(&st, ks),
                    // k[t̂t̂ᵀ + (y/k|d|)(I − t̂t̂ᵀ)]: the geometric stiffness y/|d| at tension y.
                    Curvature::AtTensions(y) => {
                        tangent_block(&st.t, ks, at_tension(y[j], ks, st.inv_r))
                    }
                    Curvature::ConvexAtTensions(y) => {
                        tangent_block(&st.t, ks, at_tension(y[j].max(0.0), ks, st.inv_r))
                    }
                },
            );
        }
        let kappa = self.mat.kappa;
        if kappa > 0.0 {
            for (h, &[i, o]) in self.hinge_segs.iter().enumerate() {
                let (i, o) = (i as usize, o as usize);
                let a = &tr[i * (D + 1)..(i + 1) * (D + 1)];
                let b = &tr[o * (D + 1)..(o + 1) * (D + 1)];
                let t1: [f64; D] = a[..D].try_into().unwrap();
                let t2: [f64; D] = b[..D].try_into().unwrap();
                let kappa_per_l = kappa * self.hinge_inv_l[h];
                hinge(
                    i,
                    o,
                    &match curvature {
                        Curvature::Exact | Curvature::AtTensions(_) => {
                            bend_hessian(&t1, a[D], &t2, b[D], kappa_per_l)
                        }
                        Curvature::Convex | Curvature::ConvexAtTensions(_) => {
                            bend_hessian_convex(&t1, a[D], &t2, b[D], kappa_per_l)
                        }
                    },
                );
            }
        }
    }

    fn apply_bond_hessian<const D: usize>(&self, x: &[f64], v: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; v.len()];
        let mv = |h: &Block<D>, x: &[f64; D], t: bool| -> [f64; D] {
            let mut r = [0.0; D];
            for i in 0..D {
                for j in 0..D {
                    r[i] += if t { h[j][i] } else { h[i][j] } * x[j];
                }
            }
            r
        };
        let mut yh = vec![0.0; v.len()];
        self.bond_blocks::<D>(
            x,
            Curvature::Exact,
            |j, h| {
                let r = mv(h, &load(v, j), false);
                y[j * D..j * D + D].copy_from_slice(&r);
            },
            |i, o, [h11, h12, h22]| {
                let (vi, vo): ([f64; D], [f64; D]) = (load(v, i), load(v, o));
                let (a, b) = (mv(h11, &vi, false), mv(h12, &vo, false));
                let (c, d) = (mv(h12, &vi, true), mv(h22, &vo, false));
                for k in 0..D {
                    yh[i * D + k] += a[k] + b[k];
                    yh[o * D + k] += c[k] + d[k];
                }
            },
        );
        for (a, b) in y.iter_mut().zip(&yh) {
            *a += b;
        }
        y
    }

    /// H_bond · v for a bond-space vector v (stride dim) at state `x`.
    pub fn bond_hessian_apply(&self, x: &[f64], v: &[f64]) -> Vec<f64> {
        by_dim!(self.apply_bond_hessian(x, v))
    }

    /// Node-space Hessian-vector product H w = Bᵀ H_bond B w.
    pub fn hessian_vector(&self, x: &[f64], w: &[f64]) -> Vec<f64> {
        let y = self.bond_hessian_apply(x, &self.gather(w));
        let mut out = vec![0.0; w.len()];
        self.scatter(&y, &mut out);
        out
    }

    fn fill_hessian<const D: usize>(&self, x: &[f64], curvature: Curvature<'_>) -> Vec<f64> {
        let nseg = self.seg_nodes.len();
        // Per-term local node-space matrices are accumulated through the slot map, in the
        // order `HessianPattern::new` used.
        let mut seg_blocks: Vec<Block<D>> = vec![[[0.0; D]; D]; nseg];
        let mut hinge_blocks: Vec<[Block<D>; 3]> = Vec::with_capacity(self.hinge_segs.len());
        self.bond_blocks::<D>(
            x,
            curvature,
            |j, h| seg_blocks[j] = *h,
            |_, _, hb| hinge_blocks.push(*hb),
        );
        let mut vals = vec![0.0; self.pattern.nnz()];
        let slots = &self.pattern.slots;
        let mut k = 0;
        for (t, nodes) in term_slices(&self.term_nodes, nseg).enumerate() {
            // Node-to-bond incidence: segment d = u_b − u_a; hinge d₁ = u_n − u_p, d₂ = u_q − u_n.
            const SEG: [[f64; 2]; 3] = [[-1.0, 0.0], [1.0, 0.0], [0.0, 0.0]];
            const HIN: [[f64; 2]; 3] = [[-1.0, 0.0], [1.0, -1.0], [0.0, 1.0]];
            let entry = |li: usize, lj: usize| -> f64 {
                let (ni, al, nj, be) = (li / D, li % D, lj / D, lj % D);
                if t < nseg {
                    SEG[ni][0] * SEG[nj][0] * seg_blocks[t][al][be]
                } else {
                    let [h11, h12, h22] = &hinge_blocks[t - nseg];
                    let (ci, cj) = (HIN[ni], HIN[nj]);
                    ci[0] * cj[0] * h11[al][be]
                        + ci[0] * cj[1] * h12[al][be]
                        + ci[1] * cj[0] * h12[be][al]
                        + ci[1] * cj[1] * h22[al][be]
                }
            };
            if t >= nseg && hinge_blocks.is_empty() {
                break;
            }
            for_each_upper(nodes, D, |_, _, li, lj| {
                vals[slots[k]] += entry(li, lj);
                k += 1;
            });
        }
        vals
    }

    /// Values of the upper-triangular Hessian in the order of the cached pattern.
    pub fn hessian_values(&self, x: &[f64], curvature: Curvature<'_>) -> Vec<f64> {
        by_dim!(self.fill_hessian(x, curvature))
    }
}
