//! Names of the network sets the paper's figures compare (the `set` column of curves,
//! observables, linear and the `scope` of fits). pipeline.toml must define sets of these names.

/// 2D triangular lattice, L/l_c = 3, z ≈ 3.2.
pub const TRI_L3: &str = "tri_l3";
/// 2D triangular lattice, L/l_c = 6, z ≈ 3.6.
pub const TRI_L6: &str = "tri_l6";
/// 2D triangular lattice, L/l_c = 9, z ≈ 3.8.
pub const TRI_L9: &str = "tri_l9";
/// 2D triangular lattice, L/l_c = 15.
pub const TRI_L15: &str = "tri_l15";
/// 2D Mikado, L/l_c ≈ 11, z ≈ 3.6.
pub const MIKADO: &str = "mikado_l11";
/// 3D FCC lattice, L/l_c ≈ 3, z ≈ 3.2.
pub const FCC: &str = "fcc_l3";

/// The 2D lattice sets in order of L/l_c.
pub const LATTICES: [&str; 4] = [TRI_L3, TRI_L6, TRI_L9, TRI_L15];
