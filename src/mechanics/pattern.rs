//! The fixed sparsity pattern of the Hessian (upper triangle, node 0 pinned) and the map from
//! every term's local entries to value slots, built once per network so that filling the
//! Hessian at a new state is one pass over the terms with no searching or sorting.

use faer::sparse::{Pair, SymbolicSparseColMat};

/// Calls `f(row, col, local_row, local_col)` for each entry of a term on `nodes` that lands in
/// the upper triangle (row ≤ col) of the reduced Hessian. Node 0 is pinned and has no DOFs;
/// node i ≥ 1 owns DOFs (i−1)·dim .. i·dim. Coincident nodes are handled: each local pair
/// maps to exactly one global entry, so duplicates simply add.
#[inline]
pub fn for_each_upper(nodes: &[u32], dim: usize, mut f: impl FnMut(usize, usize, usize, usize)) {
    for (ni, &a) in nodes.iter().enumerate() {
        if a == 0 {
            continue;
        }
        for (nj, &b) in nodes.iter().enumerate() {
            if b == 0 {
                continue;
            }
            for al in 0..dim {
                let r = (a as usize - 1) * dim + al;
                for be in 0..dim {
                    let c = (b as usize - 1) * dim + be;
                    if r <= c {
                        f(r, c, ni * dim + al, nj * dim + be);
                    }
                }
            }
        }
    }
}

/// Pattern plus slot map; `slots` follows the order of `for_each_upper` over the terms.
#[derive(Clone, Debug)]
pub struct HessianPattern {
    pub symbolic: SymbolicSparseColMat<usize>,
    pub slots: Vec<usize>,
}

impl HessianPattern {
    /// `terms` yields the node list of every term, in the order the fill will use. Every
    /// diagonal entry is included so that a diagonal shift is always possible.
    pub fn new<'t>(
        n_dof: usize,
        dim: usize,
        terms: impl Iterator<Item = &'t [u32]> + Clone,
    ) -> Self {
        let mut pairs: Vec<Pair<usize, usize>> = (0..n_dof).map(|i| Pair::new(i, i)).collect();
        for nodes in terms.clone() {
            for_each_upper(nodes, dim, |r, c, _, _| pairs.push(Pair::new(r, c)));
        }
        let (symbolic, _) = SymbolicSparseColMat::try_new_from_indices(n_dof, n_dof, &pairs)
            .expect("indices are in range by construction");
        let (cp, ri) = (symbolic.col_ptr(), symbolic.row_idx());
        let mut slots = Vec::with_capacity(pairs.len() - n_dof);
        for nodes in terms {
            for_each_upper(nodes, dim, |r, c, _, _| {
                let col = &ri[cp[c]..cp[c + 1]];
                slots.push(cp[c] + col.binary_search(&r).expect("entry is in the pattern"));
            });
        }
        HessianPattern { symbolic, slots }
    }

    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pinned_node_and_coincident_nodes() {
        // Term on nodes (0, 2, 2) in 2D: only node 2's DOFs (2, 3) appear; the repeated node
        // gives its 3 upper entries four times each.
        let mut hits = Vec::new();
        for_each_upper(&[0, 2, 2], 2, |r, c, _, _| hits.push((r, c)));
        assert_eq!(hits.len(), 12);
        assert!(
            hits.iter()
                .all(|&(r, c)| r <= c && (2..4).contains(&r) && (2..4).contains(&c))
        );
        let terms: Vec<Vec<u32>> = vec![vec![0, 1], vec![1, 2, 0]];
        let p = HessianPattern::new(4, 2, terms.iter().map(|t| t.as_slice()));
        // Full upper triangle of 4 DOFs: 10 entries.
        assert_eq!(p.nnz(), 10);
        assert_eq!(p.slots.len(), 3 + 10);
    }
}
