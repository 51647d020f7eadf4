//! Dangling-end removal, largest connected component, and the node kinds that follow.

use super::graph::NodeKind;
use super::topology::{Chain, Draft};

/// Bonds incident on every draft node.
fn degrees(d: &Draft) -> Vec<u32> {
    let mut deg = vec![0u32; d.positions.len()];
    for c in &d.chains {
        for (a, b, _) in c.bonds() {
            deg[a as usize] += 1;
            deg[b as usize] += 1;
        }
    }
    deg
}

/// Remove dangling ends repeatedly: a bond whose end node has no other bond goes, until no
/// node is left with exactly one bond. Chains only shrink from their ends; empty ones are dropped.
pub(crate) fn prune_dangling(d: &mut Draft) {
    let mut deg = degrees(d);
    let mut chains_at: Vec<Vec<u32>> = vec![Vec::new(); d.positions.len()];
    for (ci, c) in d.chains.iter().enumerate() {
        for &v in &c.nodes {
            chains_at[v as usize].push(ci as u32);
        }
    }
    // Open chains as bond ranges [lo, hi) over their nodes.
    let mut range: Vec<(usize, usize)> = d.chains.iter().map(|c| (0, c.n_bonds())).collect();
    let mut work: Vec<u32> = (0..d.chains.len() as u32).rev().collect();
    while let Some(ci) = work.pop() {
        let c = &d.chains[ci as usize];
        if c.closed {
            continue;
        }
        let (mut lo, mut hi) = range[ci as usize];
        let trim = |end: usize, next: usize, deg: &mut Vec<u32>, work: &mut Vec<u32>| {
            deg[c.nodes[end] as usize] -= 1;
            let v = c.nodes[next] as usize;
            deg[v] -= 1;
            if deg[v] == 1 {
                work.extend(chains_at[v].iter().rev());
            }
        };
        while lo < hi && deg[c.nodes[lo] as usize] == 1 {
            trim(lo, lo + 1, &mut deg, &mut work);
            lo += 1;
        }
        while lo < hi && deg[c.nodes[hi] as usize] == 1 {
            trim(hi, hi - 1, &mut deg, &mut work);
            hi -= 1;
        }
        range[ci as usize] = (lo, hi);
    }
    let chains = std::mem::take(&mut d.chains);
    d.chains = chains
        .into_iter()
        .zip(range)
        .filter(|(c, (lo, hi))| c.closed || lo < hi)
        .map(|(c, (lo, hi))| {
            if c.closed {
                return c;
            }
            Chain {
                line: c.line,
                nodes: c.nodes[lo..=hi].to_vec(),
                shifts: c.shifts[lo..hi].to_vec(),
                closed: false,
            }
        })
        .collect();
}

/// Union-find root of `v` (with path halving).
pub(crate) fn find(parent: &mut [u32], mut v: u32) -> u32 {
    while parent[v as usize] != v {
        parent[v as usize] = parent[parent[v as usize] as usize];
        v = parent[v as usize];
    }
    v
}

/// Keep only the connected component with the most bonds (ties: the one holding the
/// lowest-numbered node), so that no floating island is left.
pub(crate) fn keep_largest_component(d: &mut Draft) {
    let mut parent: Vec<u32> = (0..d.positions.len() as u32).collect();
    for c in &d.chains {
        for (a, b, _) in c.bonds() {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                let (lo, hi) = (ra.min(rb), ra.max(rb));
                parent[hi as usize] = lo;
            }
        }
    }
    let mut bonds = vec![0usize; d.positions.len()];
    for c in &d.chains {
        let r = find(&mut parent, c.nodes[0]);
        bonds[r as usize] += c.n_bonds();
    }
    // max_by_key returns the last maximum; scan in reverse so the lowest root wins ties.
    let Some(best) = (0..bonds.len()).rev().max_by_key(|&r| bonds[r]) else {
        return;
    };
    d.chains
        .retain(|c| find(&mut parent, c.nodes[0]) as usize == best);
}

/// Number of distinct lines (fibers of the original lattice or rods) through every node.
fn lines_through(d: &Draft) -> Vec<u8> {
    let mut last = vec![u32::MAX; d.positions.len()];
    let mut count = vec![0u8; d.positions.len()];
    let mut order: Vec<&Chain> = d.chains.iter().collect();
    order.sort_by_key(|c| c.line);
    for c in order {
        for &v in &c.nodes {
            if last[v as usize] != c.line {
                last[v as usize] = c.line;
                count[v as usize] += 1;
            }
        }
    }
    count
}

/// Lattices: a node that no longer joins two lines is a phantom node of its fiber.
pub(crate) fn lattice_kinds(d: &Draft) -> Vec<NodeKind> {
    lines_through(d)
        .into_iter()
        .map(|n| {
            if n >= 2 {
                NodeKind::Crosslink
            } else {
                NodeKind::Phantom
            }
        })
        .collect()
}

/// Mikado: a crossing whose partner rod was removed stops being a cross-link; its two bonds
/// merge back into one straight bond. Every node left is a cross-link.
pub(crate) fn merge_single_rod_nodes(d: &mut Draft) -> Vec<NodeKind> {
    let count = lines_through(d);
    for c in &mut d.chains {
        let n = c.nodes.len();
        let keep: Vec<bool> = (0..n)
            .map(|k| k == 0 || k == n - 1 || count[c.nodes[k] as usize] >= 2)
            .collect();
        let (mut nodes, mut shifts) = (vec![c.nodes[0]], Vec::new());
        let mut acc = [0i32; 3];
        for k in 1..n {
            for (a, s) in acc.iter_mut().zip(c.shifts[k - 1]) {
                *a += s;
            }
            if keep[k] {
                nodes.push(c.nodes[k]);
                shifts.push(std::mem::take(&mut acc));
            }
        }
        c.nodes = nodes;
        c.shifts = shifts;
    }
    vec![NodeKind::Crosslink; d.positions.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(line: u32, nodes: &[u32]) -> Chain {
        Chain {
            line,
            nodes: nodes.to_vec(),
            shifts: vec![[0; 3]; nodes.len() - 1],
            closed: false,
        }
    }

    fn draft(n: usize, chains: Vec<Chain>) -> Draft {
        Draft {
            dim: 2,
            box_lengths: [10.0, 10.0, 1.0],
            positions: vec![[0.0; 3]; n],
            chains,
        }
    }

    #[test]
    fn pruning_cascades_across_fibers() {
        // A triangle 0-1-2 (three fibers) with a tail 2-3-4 and a side branch 3-5.
        let mut d = draft(
            6,
            vec![
                open(0, &[0, 1]),
                open(1, &[1, 2]),
                open(2, &[2, 0]),
                open(3, &[2, 3, 4]),
                open(4, &[3, 5]),
            ],
        );
        prune_dangling(&mut d);
        assert_eq!(d.chains.len(), 3);
        assert!(degrees(&d).iter().all(|&k| k != 1));
    }

    #[test]
    fn a_lone_chain_vanishes_and_the_largest_component_stays() {
        let mut d = draft(
            9,
            vec![
                open(0, &[0, 1, 2]),
                open(1, &[3, 4]),
                open(2, &[4, 5]),
                open(3, &[5, 3]),
                open(4, &[6, 7]),
                open(5, &[7, 8]),
                open(6, &[8, 6]),
                open(7, &[6, 8]),
            ],
        );
        prune_dangling(&mut d);
        keep_largest_component(&mut d);
        let lines: Vec<u32> = d.chains.iter().map(|c| c.line).collect();
        assert_eq!(lines, vec![4, 5, 6, 7]);
    }

    #[test]
    fn merging_a_lost_crossing_sums_the_shifts() {
        let mut d = draft(
            4,
            vec![
                Chain {
                    line: 0,
                    nodes: vec![0, 1, 2, 3],
                    shifts: vec![[1, 0, 0], [0, 1, 0], [0, 0, 0]],
                    closed: false,
                },
                open(1, &[3, 0]),
            ],
        );
        let kinds = merge_single_rod_nodes(&mut d);
        assert_eq!(d.chains[0].nodes, vec![0, 3]);
        assert_eq!(d.chains[0].shifts, vec![[1, 1, 0]]);
        assert_eq!(kinds[0], NodeKind::Crosslink);
    }
}
