//! Small networks and protocols shared by the sweep integration tests.
#![allow(dead_code)]

use fibernet::network::graph::{NodeKind, Network, Segment};
use fibernet::network::spec::{Architecture, NetworkSpec, Target};
use fibernet::network::generate::generate;
use fibernet::sweep::{SweepProtocol, log_grid};

/// A diluted 2D phantom triangular lattice of W × W vertices at connectivity z.
pub fn lattice(w: usize, z: f64, seed: u64) -> Network {
    generate(&NetworkSpec { arch: Architecture::Triangular { w }, target: Target::Z(z) }, seed).unwrap().network
}

/// The full triangular lattice with unit bonds in its 2-node orthogonal cell (1 × √3), no hinges.
pub fn triangular_cell() -> Network {
    let h = 3f64.sqrt() / 2.0;
    let seg = |a, b, sx, sy| Segment { fiber: 0, a, b, shift: [sx, sy, 0], rest_length: 1.0 };
    Network {
        dim: 2,
        box_lengths: [1.0, 2.0 * h, 1.0],
        positions: vec![[0.0, 0.0, 0.0], [0.5, h, 0.0]],
        kinds: vec![NodeKind::Crosslink; 2],
        segments: vec![seg(0, 0, 1, 0), seg(1, 1, 1, 0), seg(0, 1, 0, 0), seg(0, 1, -1, 0), seg(1, 0, 1, 1), seg(1, 0, 0, 1)],
        hinges: vec![],
    }
}

/// A fixed-boundary protocol on the log grid.
pub fn protocol(kappa: f64, gamma_min: f64, gamma_max: f64, per_decade: usize) -> SweepProtocol {
    SweepProtocol::new(kappa, log_grid(gamma_min, gamma_max, per_decade).unwrap())
}
