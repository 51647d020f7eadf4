//! The in-memory fiber network: nodes, segments and hinges in a periodic box.
//!
//! Every later stage works on this one representation, whatever the architecture
//! (2D triangular, 3D FCC, 2D Mikado). Conventions (see `docs/model.md`):
//! - the reference box is orthogonal with edge lengths `box_lengths` (the third is
//!   1.0 and unused in 2D); the deformed box vectors are `a_k = F · (L_k e_k)`;
//! - a segment's reference vector is `X_b − X_a + Σ_k shift_k L_k e_k`, exact for
//!   any strain because `shift` is an integer image count, never a minimum image;
//! - segments are oriented along their fiber, so for every hinge
//!   `segments[seg_in].b == node == segments[seg_out].a`.

use serde::{Deserialize, Serialize};

/// What a node is, after pruning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum NodeKind {
    /// A freely hinged joint shared by two (or more) fibers.
    Crosslink,
    /// A node on a single fiber at a lattice vertex (the fiber passes through as a phantom,
    /// or its cross-link partner was diluted away).
    Phantom,
    /// The midpoint node added on every bond so that every bond can bend.
    Midpoint,
}

impl NodeKind {
    pub fn as_str(self) -> &'static str {
        match self {
            NodeKind::Crosslink => "crosslink",
            NodeKind::Phantom => "phantom",
            NodeKind::Midpoint => "midpoint",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "crosslink" => Some(NodeKind::Crosslink),
            "phantom" => Some(NodeKind::Phantom),
            "midpoint" => Some(NodeKind::Midpoint),
            _ => None,
        }
    }
}

/// A straight elastic segment between two nodes of one fiber.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    pub fiber: u32,
    pub a: u32,
    pub b: u32,
    /// Integer periodic image shifts: the segment vector is `r_b − r_a + Σ_k shift_k a_k`.
    pub shift: [i32; 3],
    /// Rest length ℓ_j (the reference distance through the image shift).
    pub rest_length: f64,
}

/// Two consecutive segments of one fiber meeting at `node`; carries bending energy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Hinge {
    pub node: u32,
    pub seg_in: u32,
    pub seg_out: u32,
}

/// A generated network in its reference (undeformed, stress-free) state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Network {
    /// Spatial dimension, 2 or 3.
    pub dim: usize,
    /// Reference box edge lengths (Lx, Ly, Lz); Lz = 1.0 and unused in 2D.
    pub box_lengths: [f64; 3],
    /// Reference positions (z = 0 in 2D).
    pub positions: Vec<[f64; 3]>,
    pub kinds: Vec<NodeKind>,
    pub segments: Vec<Segment>,
    pub hinges: Vec<Hinge>,
}

impl Network {
    pub fn n_nodes(&self) -> usize {
        self.positions.len()
    }

    /// Reference volume (area in 2D).
    pub fn volume(&self) -> f64 {
        self.box_lengths[..self.dim].iter().product()
    }

    /// Reference segment vector `X_b − X_a + Σ_k shift_k L_k e_k`.
    pub fn reference_vector(&self, s: &Segment) -> [f64; 3] {
        let (xa, xb) = (self.positions[s.a as usize], self.positions[s.b as usize]);
        let mut d = [0.0; 3];
        for k in 0..self.dim {
            d[k] = xb[k] - xa[k] + s.shift[k] as f64 * self.box_lengths[k];
        }
        d
    }
}
