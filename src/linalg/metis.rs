//! METIS's multilevel nested dissection (`METIS_NodeND`; Karypis & Kumar, SIAM J. Sci. Comput.
//! 20, 1998) of a symmetric pattern, for the sparse Cholesky. Runs of `b` consecutive columns
//! with the same adjacency (a node's `dim` DOFs, b = 3 or 2) are ordered as one vertex and
//! kept together (supervariables), which gives METIS a graph `b` times smaller.

use faer::sparse::SymbolicSparseColMatRef;
use metis_sys::idx_t;

/// Per column, the sorted `b`-column groups of its neighbours in the full symmetric graph of
/// the upper pattern (its own group included).
fn grouped_columns(pattern: SymbolicSparseColMatRef<'_, usize>, b: usize) -> Vec<Vec<usize>> {
    let n = pattern.nrows();
    let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
    for c in 0..n {
        for &r in &pattern.row_idx()[pattern.col_ptr()[c]..pattern.col_ptr()[c + 1]] {
            cols[c].push(r / b);
            cols[r].push(c / b);
        }
    }
    for c in &mut cols {
        c.sort_unstable();
        c.dedup();
    }
    cols
}

/// The graph of `b`-column supervariables if every run of `b` columns has one adjacency
/// pattern (so grouping adds no fill): neighbour groups of each group, without itself.
fn supervariable_graph(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    b: usize,
) -> Option<Vec<Vec<usize>>> {
    if pattern.nrows() % b != 0 {
        return None;
    }
    let cols = grouped_columns(pattern, b);
    let groups = cols.chunks_exact(b);
    if !groups.clone().all(|g| g.iter().all(|c| *c == g[0])) {
        return None;
    }
    Some(
        groups
            .enumerate()
            .map(|(id, g)| g[0].iter().copied().filter(|&v| v != id).collect())
            .collect(),
    )
}

/// Serializes the calls into METIS (see `metis_nested_dissection`).
static METIS_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The forward and inverse permutation (fwd[new] = old) of METIS's nested dissection; the
/// seconds spent waiting for `METIS_LOCK` are added to `lock_wait`.
pub fn metis_nested_dissection(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    lock_wait: &mut f64,
) -> (Vec<usize>, Vec<usize>) {
    let n = pattern.nrows();
    let (b, adj) = [3, 2, 1]
        .into_iter()
        .find_map(|b| supervariable_graph(pattern, b).map(|g| (b, g)))
        .expect("single columns always form a supervariable graph");
    let groups = adj.len();
    let perm: Vec<usize> = if groups < 2 {
        (0..groups).collect()
    } else {
        let mut xadj: Vec<idx_t> = Vec::with_capacity(groups + 1);
        let mut adjncy: Vec<idx_t> = Vec::new();
        xadj.push(0);
        for a in &adj {
            adjncy.extend(a.iter().map(|&v| v as idx_t));
            xadj.push(adjncy.len() as idx_t);
        }
        let mut nv = groups as idx_t;
        let (mut perm, mut iperm) = (vec![0 as idx_t; groups], vec![0 as idx_t; groups]);
        // One METIS call at a time: its random generator (GKlib `random.c`) is process-global
        // and reseeded by each call, so concurrent tasks' orderings would depend on timing.
        let waiting = std::time::Instant::now();
        let _one_at_a_time = METIS_LOCK.lock().unwrap_or_else(|e| e.into_inner());
        *lock_wait += waiting.elapsed().as_secs_f64();
        // SAFETY: xadj/adjncy are a valid CSR graph of `nv` vertices without self-loops;
        // perm and iperm hold `nv` entries; null vwgt/options select METIS's defaults.
        let status = unsafe {
            metis_sys::METIS_NodeND(
                &mut nv,
                xadj.as_mut_ptr(),
                adjncy.as_mut_ptr(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                perm.as_mut_ptr(),
                iperm.as_mut_ptr(),
            )
        };
        assert_eq!(
            status,
            metis_sys::rstatus_et_METIS_OK,
            "METIS_NodeND failed"
        );
        perm.into_iter().map(|v| v as usize).collect()
    };
    let fwd: Vec<usize> = perm.iter().flat_map(|&g| g * b..(g + 1) * b).collect();
    let mut inv = vec![0; n];
    for (new, &old) in fwd.iter().enumerate() {
        inv[old] = new;
    }
    (fwd, inv)
}

/// METIS's ordering (`perm[new] = old`) of the symmetric matrix whose upper-triangle CSC
/// pattern is `colptr`, `rowval` (n columns): the KKT ordering handed to Clarabel's faer
/// backend (`clarabel::solver::KktOrdering`, vendor/clarabel/FIBERNET_PATCH.md).
pub fn metis_kkt_ordering(n: usize, colptr: &[usize], rowval: &[usize]) -> Vec<usize> {
    let pattern = SymbolicSparseColMatRef::new_unsorted_checked(n, n, colptr, None, rowval);
    metis_nested_dissection(pattern, &mut 0.0).0
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// Upper pattern of an m × m grid Laplacian with 2 DOFs per vertex (full 2×2 blocks).
    fn blocked_grid(m: usize) -> SparseColMat<usize, f64> {
        let id = |i: usize, j: usize| i * m + j;
        let mut t = Vec::new();
        let mut couple = |a: usize, b: usize| {
            for (p, q) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                let (r, c) = (2 * a + p, 2 * b + q);
                if r <= c {
                    t.push(Triplet::new(r, c, 1.0));
                }
            }
        };
        for i in 0..m {
            for j in 0..m {
                couple(id(i, j), id(i, j));
                if i + 1 < m {
                    couple(id(i, j), id(i + 1, j));
                }
                if j + 1 < m {
                    couple(id(i, j), id(i, j + 1));
                }
            }
        }
        SparseColMat::try_new_from_triplets(2 * m * m, 2 * m * m, &t).unwrap()
    }

    #[test]
    fn is_a_permutation_that_keeps_each_node_together() {
        let h = blocked_grid(30);
        let s = h.symbolic();
        assert!(supervariable_graph(s, 2).is_some() && supervariable_graph(s, 3).is_none());
        let (fwd, inv) = metis_nested_dissection(h.symbolic(), &mut 0.0);
        let n = h.nrows();
        let mut seen = vec![false; n];
        for (new, &old) in fwd.iter().enumerate() {
            assert!(!seen[old] && inv[old] == new);
            seen[old] = true;
        }
        assert!(
            fwd.chunks_exact(2)
                .all(|p| p[0] % 2 == 0 && p[1] == p[0] + 1)
        );
    }

    /// An ordering depends only on the pattern, not on the orderings computed before it.
    #[test]
    fn repeated_orderings_are_equal() {
        let h = blocked_grid(60);
        let first = metis_nested_dissection(h.symbolic(), &mut 0.0).0;
        let differing = (0..8)
            .filter(|_| metis_nested_dissection(h.symbolic(), &mut 0.0).0 != first)
            .count();
        assert_eq!(differing, 0, "{differing} of 8 repeated orderings differ");
    }

    /// METIS's random generator is process-global (GKlib `random.c`): orderings computed by
    /// concurrent tasks (`run -j 2`) must still be the one a task computes alone.
    #[test]
    fn concurrent_orderings_equal_the_sequential_one() {
        let h = blocked_grid(60);
        let alone = metis_nested_dissection(h.symbolic(), &mut 0.0).0;
        let differing: usize = std::thread::scope(|s| {
            let workers: Vec<_> = (0..4)
                .map(|_| {
                    s.spawn(|| {
                        (0..8)
                            .filter(|_| metis_nested_dissection(h.symbolic(), &mut 0.0).0 != alone)
                            .count()
                    })
                })
                .collect();
            workers.into_iter().map(|w| w.join().unwrap()).sum()
        });
        assert_eq!(
            differing, 0,
            "{differing} of 32 concurrent orderings differ"
        );
    }

    #[test]
    fn the_kkt_ordering_is_a_permutation_of_every_column() {
        let h = blocked_grid(6);
        let p = h.symbolic();
        let perm = metis_kkt_ordering(p.nrows(), p.col_ptr(), p.row_idx());
        let mut seen = perm.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..p.nrows()).collect::<Vec<_>>());
    }
}
