//! Names of the network sets the paper's figures compare (the `set` column of curves,
//! observables, linear and the `scope` of fits). pipeline.toml must define sets of these names.

/// 2D triangular lattice, z = 3.2 (measured L/l_c ≈ 4, docs/networks.md).
pub const TRI_Z32: &str = "tri_z32";
/// 2D triangular lattice, z = 3.6 (measured L/l_c ≈ 9).
pub const TRI_Z36: &str = "tri_z36";
/// 2D triangular lattice, z = 3.8 (measured L/l_c ≈ 19).
pub const TRI_Z38: &str = "tri_z38";
/// 2D triangular lattice, L/l_c = 15.
pub const TRI_LC15: &str = "tri_lc15";
/// 2D Mikado, z = 3.6 (measured L/l_c ≈ 10).
pub const MIKADO: &str = "mikado_z36";
/// 3D FCC lattice, z = 3.2 (measured L/l_c ≈ 4).
pub const FCC: &str = "fcc_z32";
/// The same FCC family sheared in a {111} plane (arch fcc111, issue 20).
pub const FCC111: &str = "fcc111_z32";

/// Each compared family and its size step (pipeline.toml `claims.size_steps`, issue 20).
pub const SIZE_STEPS: [(&str, &str); 5] = [
    (TRI_Z32, "tri_z32_w64"),
    (TRI_Z36, "tri_z36_w64"),
    (FCC, "fcc_z32_n7"),
    (FCC111, "fcc111_z32_n6"),
    (MIKADO, "mikado_z36_w7"),
];

/// The γ_c pairs of the counted claims as size series (docs/claims.md, "γ_c over box size"):
/// γ_∞ of the first over γ_∞ of the second.
pub const GAMMA_C_SIZE_PAIRS: [(&str, &str); 3] = [
    ("gc_tri_z32", "gc_fcc_z32"),
    ("gc_tri_z32", "gc_fcc111_z32"),
    ("gc_mikado_z36", "gc_tri_z36"),
];

/// The 2D lattice sets in order of L/l_c (z = 3.2, 3.6, 3.8 give L/l_c ≈ 4, 9, 19).
pub const LATTICES: [&str; 4] = [TRI_Z32, TRI_Z36, TRI_Z38, TRI_LC15];
