//! Small networks and protocols shared by the sweep integration tests.
#![allow(dead_code)]

use fibernet::mechanics::Material;
use fibernet::network::generate::generate;
use fibernet::network::graph::Network;
use fibernet::network::spec::{Architecture, NetworkSpec, Target};
use fibernet::sweep::{StrainGrid, SweepProtocol};

/// A diluted 2D phantom triangular lattice of W × W vertices at connectivity z.
pub fn lattice(w: usize, z: f64, seed: u64) -> Network {
    generate(
        &NetworkSpec {
            arch: Architecture::Triangular { w },
            target: Target::Z(z),
        },
        seed,
    )
    .unwrap()
    .network
}

/// A fixed-boundary protocol on the pipeline's strain grid.
pub fn protocol(kappa: f64, gamma_min: f64, gamma_max: f64, per_decade: u32) -> SweepProtocol {
    let grid = StrainGrid {
        gamma_min,
        gamma_max,
        per_decade,
    };
    SweepProtocol::new(material(kappa), grid.steps())
}

/// Fibers of bending rigidity `kappa` (μ = 1, the energy unit).
pub fn material(kappa: f64) -> Material {
    Material::new(1.0, kappa).unwrap()
}
