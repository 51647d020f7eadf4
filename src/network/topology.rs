//! Fiber chains → nodes, segments (with a midpoint on every bond) and hinges.
//!
//! Every architecture first produces a [`Draft`]: candidate node positions in the box and
//! fibers as chains of nodes joined by straight bonds with integer image shifts. Pruning
//! (`pruning.rs`) edits the chains; [`build_network`] then numbers the surviving nodes, splits
//! every bond at its midpoint and puts a hinge between consecutive segments of each fiber.

use super::graph::{Hinge, Network, NodeKind, Segment};

/// One fiber (or a piece of one): nodes in order along the fiber.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Chain {
    /// The lattice line or Mikado rod this chain lies on (cross-links join different lines).
    pub line: u32,
    pub nodes: Vec<u32>,
    /// Image shift of each bond `nodes[k] → nodes[k+1]` (and `last → first` if closed).
    pub shifts: Vec<[i32; 3]>,
    /// A fiber that closes on itself through the periodic box (never left after cutting).
    pub closed: bool,
}

impl Chain {
    pub fn n_bonds(&self) -> usize {
        self.shifts.len()
    }

    /// The bonds as (node_a, node_b, shift).
    pub fn bonds(&self) -> impl Iterator<Item = (u32, u32, [i32; 3])> + '_ {
        let n = self.nodes.len();
        self.shifts
            .iter()
            .enumerate()
            .map(move |(k, &s)| (self.nodes[k], self.nodes[(k + 1) % n], s))
    }
}

/// Candidate nodes and fiber chains of one network before numbering.
#[derive(Clone, Debug)]
pub(crate) struct Draft {
    pub dim: usize,
    pub box_lengths: [f64; 3],
    pub positions: Vec<[f64; 3]>,
    pub chains: Vec<Chain>,
}

/// Map `x` into the reference box [0, L_k) and return it with the image it came from.
pub(crate) fn wrap(x: [f64; 3], box_lengths: [f64; 3], dim: usize) -> ([f64; 3], [i32; 3]) {
    let (mut w, mut m) = (x, [0i32; 3]);
    for k in 0..dim {
        let f = (x[k] / box_lengths[k]).floor();
        w[k] = x[k] - f * box_lengths[k];
        if w[k] >= box_lengths[k] {
            w[k] = 0.0;
        }
        m[k] = f as i32;
    }
    (w, m)
}

/// Integer image shift s with `xb − xa + s·L ≈ d` for a bond whose true vector is `d`.
pub(crate) fn image_shift(
    xa: [f64; 3],
    xb: [f64; 3],
    d: [f64; 3],
    box_lengths: [f64; 3],
    dim: usize,
) -> [i32; 3] {
    let mut s = [0i32; 3];
    for k in 0..dim {
        s[k] = ((d[k] - (xb[k] - xa[k])) / box_lengths[k]).round() as i32;
    }
    s
}

/// Split a periodic lattice line into chains of consecutive present bonds.
/// `nodes[k] → nodes[k+1 mod n]` is bond k with shift `shifts[k]`.
pub(crate) fn runs_of_line(
    line: u32,
    nodes: &[u32],
    shifts: &[[i32; 3]],
    present: &[bool],
) -> Vec<Chain> {
    let n = nodes.len();
    let Some(first_gap) = present.iter().position(|&b| !b) else {
        return vec![Chain {
            line,
            nodes: nodes.to_vec(),
            shifts: shifts.to_vec(),
            closed: true,
        }];
    };
    let mut out = Vec::new();
    let mut current: Option<Chain> = None;
    for step in 1..=n {
        let k = (first_gap + step) % n;
        if present[k] {
            let c = current.get_or_insert_with(|| Chain {
                line,
                nodes: vec![nodes[k]],
                shifts: vec![],
                closed: false,
            });
            c.nodes.push(nodes[(k + 1) % n]);
            c.shifts.push(shifts[k]);
        } else if let Some(c) = current.take() {
            out.push(c);
        }
    }
    out.extend(current);
    out
}

/// Number the nodes that carry bonds, add a midpoint on every bond and a hinge between
/// consecutive segments of every fiber. `kinds[i]` is the kind of draft node i.
pub(crate) fn build_network(d: &Draft, kinds: &[NodeKind]) -> Network {
    let mut new_id = vec![u32::MAX; d.positions.len()];
    let mut positions = Vec::new();
    let mut out_kinds = Vec::new();
    for c in &d.chains {
        for &v in &c.nodes {
            new_id[v as usize] = 0;
        }
    }
    for (v, id) in new_id.iter_mut().enumerate() {
        if *id == 0 {
            *id = positions.len() as u32;
            positions.push(d.positions[v]);
            out_kinds.push(kinds[v]);
        }
    }
    let mut net = Network {
        dim: d.dim,
        box_lengths: d.box_lengths,
        positions,
        kinds: out_kinds,
        segments: Vec::new(),
        hinges: Vec::new(),
    };
    for (fiber, c) in d.chains.iter().enumerate() {
        let first_seg = net.segments.len() as u32;
        for (a, b, shift) in c.bonds() {
            let (a, b) = (new_id[a as usize], new_id[b as usize]);
            let m = add_midpoint(&mut net, fiber as u32, a, b, shift);
            let s = net.segments.len() as u32;
            net.hinges.push(Hinge {
                node: m,
                seg_in: s - 2,
                seg_out: s - 1,
            });
            if s - 2 > first_seg {
                net.hinges.push(Hinge {
                    node: a,
                    seg_in: s - 3,
                    seg_out: s - 2,
                });
            }
        }
        if c.closed {
            let last = net.segments.len() as u32 - 1;
            net.hinges.push(Hinge {
                node: net.segments[first_seg as usize].a,
                seg_in: last,
                seg_out: first_seg,
            });
        }
    }
    net
}

/// Split bond a → b (image shift `shift`) at its midpoint; pushes the two segments.
fn add_midpoint(net: &mut Network, fiber: u32, a: u32, b: u32, shift: [i32; 3]) -> u32 {
    let d = net.reference_vector(&Segment {
        fiber,
        a,
        b,
        shift,
        rest_length: 0.0,
    });
    let xa = net.positions[a as usize];
    let half = [xa[0] + 0.5 * d[0], xa[1] + 0.5 * d[1], xa[2] + 0.5 * d[2]];
    let (xm, s1) = wrap(half, net.box_lengths, net.dim);
    let m = net.positions.len() as u32;
    net.positions.push(xm);
    net.kinds.push(NodeKind::Midpoint);
    let s2 = [shift[0] - s1[0], shift[1] - s1[1], shift[2] - s1[2]];
    for (p, q, s) in [(a, m, s1), (m, b, s2)] {
        let mut seg = Segment {
            fiber,
            a: p,
            b: q,
            shift: s,
            rest_length: 0.0,
        };
        let v = net.reference_vector(&seg);
        seg.rest_length = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        net.segments.push(seg);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_split_at_missing_bonds_and_wrap_around() {
        let nodes = [0, 1, 2, 3, 4];
        let shifts = [[0; 3]; 5];
        let r = runs_of_line(7, &nodes, &shifts, &[true, false, true, true, true]);
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].nodes, vec![2, 3, 4, 0, 1]);
        assert!(!r[0].closed && r[0].line == 7);
        let r = runs_of_line(0, &nodes, &shifts, &[true, false, true, false, false]);
        assert_eq!(
            r.iter().map(|c| c.nodes.clone()).collect::<Vec<_>>(),
            vec![vec![2, 3], vec![0, 1]]
        );
        assert!(runs_of_line(0, &nodes, &shifts, &[true; 5])[0].closed);
    }

    #[test]
    fn wrap_and_shift_reconstruct_the_bond_vector() {
        let l = [4.0, 3.0, 1.0];
        let (x, m) = wrap([-0.5, 7.25, 0.0], l, 2);
        assert_eq!((x, m), ([3.5, 1.25, 0.0], [-1, 2, 0]));
        let s = image_shift([3.9, 0.1, 0.0], [0.1, 2.9, 0.0], [0.2, -0.2, 0.0], l, 2);
        assert_eq!(s, [1, -1, 0]);
    }

    #[test]
    fn midpoints_and_hinges_follow_the_fiber() {
        let d = Draft {
            dim: 2,
            box_lengths: [3.0, 3.0, 1.0],
            positions: vec![[0.5, 0.5, 0.0], [1.5, 0.5, 0.0], [2.5, 0.5, 0.0]],
            chains: vec![Chain {
                line: 0,
                nodes: vec![0, 1, 2],
                shifts: vec![[0; 3], [0; 3], [1, 0, 0]],
                closed: true,
            }],
        };
        let net = build_network(&d, &[NodeKind::Phantom; 3]);
        assert_eq!(net.segments.len(), 6);
        assert_eq!(net.hinges.len(), 6);
        for h in &net.hinges {
            assert_eq!(net.segments[h.seg_in as usize].b, h.node);
            assert_eq!(net.segments[h.seg_out as usize].a, h.node);
        }
        for s in &net.segments {
            assert!((s.rest_length - 0.5).abs() < 1e-12);
        }
    }
}
