//! The reduced network at κ = 0: dangling trees pruned, chains of degree-2 nodes merged.
//!
//! Both are exact at κ = 0 with the tension-only energy. A dangling tree carries no tension.
//! A chain of segments between two nodes of degree ≠ 2 costs nothing while its end-to-end
//! vector D is at most its contour length L = Σ ℓ_j (the joints fold), and beyond that it is
//! straight with one tension, T = μ(|D| − L)/L, energy (μ/2L)(|D| − L)²: one cable of rest
//! length L. A chain on a closed loop of degree-2 nodes becomes a cable from one of its nodes
//! to itself (through its summed image shift).

use super::ConicError;
use crate::network::graph::{Network, Segment};

/// One original segment of a cable, and whether the cable runs through it from b to a.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Link {
    pub segment: u32,
    pub reversed: bool,
}

/// The reduced network and its map back to the original.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduced {
    /// The cables as a network without hinges: `segments[c]` is cable c, its rest length the
    /// chain's contour length, its shift the chain's summed image shift.
    pub net: Network,
    /// Cable c → the original segments it runs through, in order.
    pub chains: Vec<Vec<Link>>,
    /// Reduced node → original node.
    pub nodes: Vec<u32>,
}

impl Reduced {
    /// A per-original-segment vector from a per-cable one (0 on pruned segments).
    pub fn to_segments(&self, per_cable: &[f64], n_segments: usize) -> Vec<f64> {
        let mut out = vec![0.0; n_segments];
        for (chain, &v) in self.chains.iter().zip(per_cable) {
            chain.iter().for_each(|l| out[l.segment as usize] = v);
        }
        out
    }
}

/// Prunes `net` and merges its chains; an error if nothing is left (a network without a
/// closed loop through the box cannot carry tension).
pub fn reduce(net: &Network) -> Result<Reduced, ConicError> {
    let incidence = Incidence::pruned(net);
    let mut used = vec![false; net.segments.len()];
    let mut chains = Vec::new();
    for n in 0..net.n_nodes() as u32 {
        if incidence.degree[n as usize] > 2 {
            for &s in &incidence.segments[n as usize] {
                if !used[s as usize] {
                    chains.push(incidence.walk(net, n, s, &mut used));
                }
            }
        }
    }
    // What is left are closed loops of degree-2 nodes.
    for s in 0..net.segments.len() as u32 {
        if incidence.alive[s as usize] && !used[s as usize] {
            chains.push(incidence.walk(net, net.segments[s as usize].a, s, &mut used));
        }
    }
    if chains.is_empty() {
        return Err(ConicError::Network(
            "nothing is left after pruning the dangling trees".into(),
        ));
    }
    Ok(assemble(net, chains))
}

/// Segment incidence of every node, after removing dangling trees.
struct Incidence {
    alive: Vec<bool>,
    /// Segment ends at each node (a segment from a node to its own image counts twice).
    degree: Vec<usize>,
    /// Alive segments at each node.
    segments: Vec<Vec<u32>>,
}

impl Incidence {
    fn pruned(net: &Network) -> Self {
        let n = net.n_nodes();
        let mut segments = vec![Vec::new(); n];
        let mut degree = vec![0; n];
        for (j, s) in net.segments.iter().enumerate() {
            for end in [s.a, s.b] {
                segments[end as usize].push(j as u32);
                degree[end as usize] += 1;
            }
        }
        let mut alive = vec![true; net.segments.len()];
        let mut queue: Vec<u32> = (0..n as u32).filter(|&i| degree[i as usize] == 1).collect();
        while let Some(i) = queue.pop() {
            let Some(&j) = segments[i as usize].iter().find(|&&j| alive[j as usize]) else {
                continue;
            };
            alive[j as usize] = false;
            for end in [net.segments[j as usize].a, net.segments[j as usize].b] {
                degree[end as usize] -= 1;
                if degree[end as usize] == 1 {
                    queue.push(end);
                }
            }
        }
        for list in &mut segments {
            list.retain(|&j| alive[j as usize]);
            list.dedup();
        }
        Incidence {
            alive,
            degree,
            segments,
        }
    }

    /// The chain that leaves `start` through segment `first` and runs through degree-2 nodes
    /// until a node of another degree, or back to `start`.
    fn walk(&self, net: &Network, start: u32, first: u32, used: &mut [bool]) -> Vec<Link> {
        let (mut node, mut seg) = (start, first);
        let mut chain = Vec::new();
        loop {
            used[seg as usize] = true;
            let s = &net.segments[seg as usize];
            let reversed = s.a != node;
            chain.push(Link {
                segment: seg,
                reversed,
            });
            node = if reversed { s.a } else { s.b };
            if node == start || self.degree[node as usize] != 2 {
                return chain;
            }
            match self.segments[node as usize].iter().find(|&&j| j != seg) {
                Some(&next) => seg = next,
                None => return chain,
            }
        }
    }
}

/// The cables of `chains` on the nodes they end at, renumbered.
fn assemble(net: &Network, chains: Vec<Vec<Link>>) -> Reduced {
    let mut index = vec![u32::MAX; net.n_nodes()];
    let mut nodes = Vec::new();
    let mut renumber = |n: u32| {
        if index[n as usize] == u32::MAX {
            index[n as usize] = nodes.len() as u32;
            nodes.push(n);
        }
        index[n as usize]
    };
    let mut cables = Vec::with_capacity(chains.len());
    for chain in &chains {
        let ends = chain_ends(net, chain);
        let mut cable = cable_of(net, chain);
        cable.a = renumber(ends.0);
        cable.b = renumber(ends.1);
        cables.push(cable);
    }
    let reduced = Network {
        dim: net.dim,
        box_lengths: net.box_lengths,
        positions: nodes.iter().map(|&n| net.positions[n as usize]).collect(),
        kinds: nodes.iter().map(|&n| net.kinds[n as usize]).collect(),
        segments: cables,
        hinges: Vec::new(),
    };
    Reduced {
        net: reduced,
        chains,
        nodes,
    }
}

/// The original end nodes of a chain: where its first link starts and its last link ends.
fn chain_ends(net: &Network, chain: &[Link]) -> (u32, u32) {
    let end = |l: &Link, last: bool| {
        let s = &net.segments[l.segment as usize];
        if l.reversed == last { s.a } else { s.b }
    };
    (end(&chain[0], false), end(&chain[chain.len() - 1], true))
}

/// The cable of a chain (ends still to be renumbered): summed signed shift, contour length.
fn cable_of(net: &Network, chain: &[Link]) -> Segment {
    let mut shift = [0i32; 3];
    for l in chain {
        let s = &net.segments[l.segment as usize];
        let sign = if l.reversed { -1 } else { 1 };
        (0..3).for_each(|k| shift[k] += sign * s.shift[k]);
    }
    let first = &net.segments[chain[0].segment as usize];
    Segment {
        fiber: first.fiber,
        a: 0,
        b: 0,
        shift,
        rest_length: chain
            .iter()
            .map(|l| net.segments[l.segment as usize].rest_length)
            .sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::fixtures::{strand, with_dangling_chain};
    use crate::mechanics::fixtures::triangular;

    #[test]
    fn a_closed_strand_becomes_one_cable_through_its_image() {
        let net = with_dangling_chain(&strand(6, 3.0, 4.0, 5.0, [0, 1]), 2, 3);
        let r = reduce(&net).unwrap();
        assert_eq!(r.net.segments.len(), 1);
        let c = r.net.segments[0];
        assert_eq!((c.a, c.b, c.shift), (0, 0, [0, 1, 0]));
        assert!((c.rest_length - 5.0).abs() < 1e-14);
        // The dangling chain (segments 6, 7, 8) is in no cable.
        let mut segs: Vec<u32> = r.chains[0].iter().map(|l| l.segment).collect();
        segs.sort_unstable();
        assert_eq!(segs, (0..6).collect::<Vec<_>>());
    }

    #[test]
    fn cables_are_the_sums_of_their_chains_and_end_at_branch_nodes() {
        let net = triangular(6, 6, 0.75, 3);
        let r = reduce(&net).unwrap();
        let mut degree = vec![0; r.net.n_nodes()];
        for (cable, chain) in r.net.segments.iter().zip(&r.chains) {
            let mut sum = [0.0; 3];
            for l in chain {
                let d = net.reference_vector(&net.segments[l.segment as usize]);
                let sign = if l.reversed { -1.0 } else { 1.0 };
                (0..3).for_each(|k| sum[k] += sign * d[k]);
            }
            let d = r.net.reference_vector(cable);
            assert!(
                (0..3).all(|k| (d[k] - sum[k]).abs() < 1e-12),
                "{d:?} vs {sum:?}"
            );
            let contour: f64 = chain
                .iter()
                .map(|l| net.segments[l.segment as usize].rest_length)
                .sum();
            assert!((cable.rest_length - contour).abs() < 1e-12);
            degree[cable.a as usize] += 1;
            degree[cable.b as usize] += 1;
        }
        assert!(
            degree.iter().all(|&d| d >= 3),
            "a reduced node of degree < 3"
        );
        // Each original segment is in at most one cable.
        let mut seen = vec![0; net.segments.len()];
        r.chains
            .iter()
            .flatten()
            .for_each(|l| seen[l.segment as usize] += 1);
        assert!(seen.iter().all(|&n| n <= 1));
    }
}
