//! Every generated network satisfies the graph invariants of src/network/graph.rs.

use fibernet::network::graph::{Network, NodeKind};
use fibernet::network::{Architecture, Generated, NetworkSpec, Target, generate};

fn build(arch: Architecture, target: Target, seed: u64) -> Generated {
    generate(&NetworkSpec { arch, target }, seed).unwrap()
}

/// Rest lengths, degrees, connectivity, hinges and kinds; panics with the first violation.
fn check(net: &Network) {
    let n = net.n_nodes();
    let mut deg = vec![0usize; n];
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut v: usize) -> usize {
        while p[v] != v {
            v = p[v];
        }
        v
    }
    for s in &net.segments {
        let d = net.reference_vector(s);
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        assert!(
            (len - s.rest_length).abs() <= 1e-12 * len.max(1.0),
            "rest length {} vs {len}",
            s.rest_length
        );
        assert!(s.rest_length > 1e-9, "zero-length segment");
        deg[s.a as usize] += 1;
        deg[s.b as usize] += 1;
        let (ra, rb) = (
            find(&mut parent, s.a as usize),
            find(&mut parent, s.b as usize),
        );
        parent[ra] = rb;
    }
    assert!(deg.iter().all(|&k| k >= 2), "a node of degree < 2");
    let root = find(&mut parent, 0);
    assert!(
        (0..n).all(|v| find(&mut parent, v) == root),
        "more than one component"
    );
    let mut fibers_at: Vec<Vec<u32>> = vec![Vec::new(); n];
    for s in &net.segments {
        fibers_at[s.a as usize].push(s.fiber);
        fibers_at[s.b as usize].push(s.fiber);
    }
    for h in &net.hinges {
        let (i, o) = (
            net.segments[h.seg_in as usize],
            net.segments[h.seg_out as usize],
        );
        assert_eq!(
            (i.b, o.a),
            (h.node, h.node),
            "hinge not at the joint of its segments"
        );
        assert_eq!(i.fiber, o.fiber, "hinge across two fibers");
        let (ti, to) = (net.reference_vector(&i), net.reference_vector(&o));
        let cos = (ti[0] * to[0] + ti[1] * to[1] + ti[2] * to[2]) / (i.rest_length * o.rest_length);
        assert!(
            cos > 1.0 - 1e-9,
            "hinge between non-collinear segments (cos = {cos})"
        );
    }
    for (v, fibers) in fibers_at.iter_mut().enumerate() {
        fibers.sort();
        fibers.dedup();
        match net.kinds[v] {
            NodeKind::Crosslink => assert!(fibers.len() >= 2, "cross-link on one fiber"),
            _ => assert_eq!(fibers.len(), 1, "phantom or midpoint joining fibers"),
        }
    }
    // Every interior node of a fiber carries exactly one hinge, so bending acts everywhere.
    let interior = net
        .segments
        .windows(2)
        .filter(|w| w[0].fiber == w[1].fiber)
        .count();
    let closed = net
        .segments
        .chunk_by(|a, b| a.fiber == b.fiber)
        .filter(|f| f[f.len() - 1].b == f[0].a)
        .count();
    assert_eq!(net.hinges.len(), interior + closed);
}

#[test]
fn triangular_networks_are_valid() {
    for (w, p, seed) in [(16, 0.8, 1), (4, 0.9, 2), (4, 1.0, 3), (32, 0.95, 4)] {
        let g = build(Architecture::Triangular { w }, Target::P(p), seed);
        check(&g.network);
        assert_eq!(g.stats.n_midpoints * 2, g.stats.n_segments);
    }
}

#[test]
fn near_rigidity_percolation_the_small_largest_component_is_valid() {
    // Far below the rigidity threshold (p ≈ 0.6 here) only a small cluster survives pruning.
    for seed in 0..5 {
        match generate(
            &NetworkSpec {
                arch: Architecture::Triangular { w: 32 },
                target: Target::P(0.45),
            },
            seed,
        ) {
            Ok(g) => {
                check(&g.network);
                assert!(
                    g.stats.p < 0.2,
                    "largest component should be small, p_final = {}",
                    g.stats.p
                );
            }
            Err(e) => assert!(e.to_string().contains("empty"), "{e}"),
        }
    }
}

#[test]
fn fcc_networks_are_valid() {
    for (n, p, seed) in [(2, 0.9, 1), (3, 0.8, 2)] {
        check(&build(Architecture::Fcc { n }, Target::P(p), seed).network);
    }
}

#[test]
fn mikado_networks_are_valid() {
    for (w, d, seed) in [
        (6.0, 8.0, 1),
        (1.5, 12.0, 2),
        (1.0, 20.0, 3),
        (10.0, 12.0, 4),
    ] {
        let g = build(Architecture::Mikado { w }, Target::Density(d), seed);
        check(&g.network);
        assert!(g.network.kinds.iter().all(|&k| k != NodeKind::Phantom));
    }
}

#[test]
fn same_seed_same_network_other_seed_other_network() {
    let spec = NetworkSpec {
        arch: Architecture::Mikado { w: 5.0 },
        target: Target::Density(10.0),
    };
    let (a, b, c) = (
        generate(&spec, 9).unwrap(),
        generate(&spec, 9).unwrap(),
        generate(&spec, 10).unwrap(),
    );
    assert_eq!(a.network, b.network);
    assert_ne!(a.network, c.network);
}
