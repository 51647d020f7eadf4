//! Which nodes carry unknowns: each connected piece of a set of edges pins its lowest node
//! (its rigid translation costs nothing), every other node of an edge has `dim` unknowns.

/// The unknowns of the nodes: `first[i]` is the index of node i's first coordinate, None for
/// a pinned node or one on no edge.
#[derive(Clone, Debug, PartialEq)]
pub struct Dofs {
    pub first: Vec<Option<usize>>,
    pub len: usize,
}

impl Dofs {
    /// The unknowns of `n_nodes` nodes of dimension `dim` joined by `edges`.
    pub fn new(n_nodes: usize, dim: usize, edges: impl Iterator<Item = (u32, u32)>) -> Self {
        let mut parent: Vec<usize> = (0..n_nodes).collect();
        let mut on_edge = vec![false; n_nodes];
        for (a, b) in edges {
            let (ra, rb) = (root(&mut parent, a as usize), root(&mut parent, b as usize));
            // The lower root survives, so each piece is pinned at its lowest node.
            parent[ra.max(rb)] = ra.min(rb);
            on_edge[a as usize] = true;
            on_edge[b as usize] = true;
        }
        let mut len = 0;
        let first = (0..n_nodes)
            .map(|i| {
                if !on_edge[i] || root(&mut parent, i) == i {
                    return None;
                }
                len += dim;
                Some(len - dim)
            })
            .collect();
        Dofs { first, len }
    }
}

fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_piece_pins_its_lowest_node() {
        // Pieces {0, 1, 2} and {3, 4}; node 5 on no edge.
        let d = Dofs::new(6, 2, [(2, 1), (1, 0), (4, 3)].into_iter());
        assert_eq!(d.first, vec![None, Some(0), Some(2), None, Some(4), None]);
        assert_eq!(d.len, 6);
    }
}
