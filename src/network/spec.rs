//! What to generate: the architecture, its size and the target that fixes p or the density.

use super::error::NetworkError;

/// The name of an architecture, without its size: as written in pipeline.toml, on the command
/// line (`--arch`) and in the tables.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Arch {
    /// 2D phantom triangular lattice (needs --W, even integer).
    Triangular,
    /// 3D phantom FCC lattice (needs --n).
    Fcc,
    /// The 3D phantom FCC lattice sheared in a {111} plane (needs --n; box ≈ the cubic n's).
    Fcc111,
    /// 2D Mikado rods of length L = 1 (needs --W).
    Mikado,
}

impl Arch {
    pub fn as_str(self) -> &'static str {
        match self {
            Arch::Triangular => "triangular",
            Arch::Fcc => "fcc",
            Arch::Fcc111 => "fcc111",
            Arch::Mikado => "mikado",
        }
    }

    /// Whether the architecture is one of the two FCC orientations.
    pub fn is_fcc(self) -> bool {
        matches!(self, Arch::Fcc | Arch::Fcc111)
    }

    /// The dimension of space: 3 for the FCC lattices, 2 otherwise.
    pub fn dim(self) -> usize {
        if self.is_fcc() { 3 } else { 2 }
    }

    /// The architecture called `name` (as in a table's `arch` column).
    pub fn from_name(name: &str) -> Option<Arch> {
        [Arch::Triangular, Arch::Fcc, Arch::Fcc111, Arch::Mikado]
            .into_iter()
            .find(|a| a.as_str() == name)
    }

    /// The architecture at `size`: lattice cells per side, or the Mikado box width W/L.
    pub fn at_size(self, size: f64) -> Architecture {
        match self {
            Arch::Triangular => Architecture::Triangular { w: size as usize },
            Arch::Fcc => Architecture::Fcc { n: size as usize },
            Arch::Fcc111 => Architecture::Fcc111 { n: size as usize },
            Arch::Mikado => Architecture::Mikado { w: size },
        }
    }

    /// κ from κ̃ (Eq. 2, docs/model.md): lattices κ = κ̃ μ ℓ₀², Mikado κ = κ̃ μ l_c² with the
    /// measured mean distance l_c between cross-links (μ = ℓ₀ = 1). The one place κ̃ becomes κ.
    pub fn kappa(self, kappa_tilde: f64, l_c: f64) -> f64 {
        match self {
            Arch::Mikado => kappa_tilde * l_c * l_c,
            Arch::Triangular | Arch::Fcc | Arch::Fcc111 => kappa_tilde,
        }
    }
}

/// The three architectures of the paper's Sec. II A.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Architecture {
    /// 2D phantom triangular lattice of W × W vertices (W even, ≥ 4), spacing ℓ₀ = 1.
    Triangular { w: usize },
    /// 3D phantom FCC lattice of n × n × n conventional cells (n ≥ 2), ℓ₀ = 1.
    Fcc { n: usize },
    /// The FCC lattice with y ∥ [111], in the orthorhombic box closest to the cubic n's
    /// (`fcc::lattice_111`), n ≥ 3.
    Fcc111 { n: usize },
    /// 2D Mikado rods of length L = 1 in a periodic W × W box (1 ≤ W ≤ 1000).
    Mikado { w: f64 },
}

impl Architecture {
    pub fn kind(&self) -> Arch {
        match self {
            Architecture::Triangular { .. } => Arch::Triangular,
            Architecture::Fcc { .. } => Arch::Fcc,
            Architecture::Fcc111 { .. } => Arch::Fcc111,
            Architecture::Mikado { .. } => Arch::Mikado,
        }
    }

    pub fn name(&self) -> &'static str {
        self.kind().as_str()
    }

    pub fn is_lattice(&self) -> bool {
        !matches!(self, Architecture::Mikado { .. })
    }

    /// The box side a fiber length is compared with (docs/claims.md, "Boxes too small"): W for
    /// the 2D lattice and Mikado (rod length 1), n√2 for FCC, the shortest {111} box side.
    pub fn box_side(&self) -> f64 {
        match *self {
            Architecture::Triangular { w } => w as f64,
            Architecture::Fcc { n } => n as f64 * std::f64::consts::SQRT_2,
            Architecture::Fcc111 { n } => super::fcc::sides_111(n)
                .into_iter()
                .fold(f64::INFINITY, f64::min),
            Architecture::Mikado { w } => w,
        }
    }
}

/// The quantity that fixes the bond probability p (lattices) or the rod density nL² (Mikado);
/// serialised as one entry `p | z | l_over_lc | density = value`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// Bond occupation probability p = 1 − q ∈ (0, 1] (lattices only).
    P(f64),
    /// Mean connectivity z of the cross-links (see docs/model.md).
    Z(f64),
    /// Cross-linking density L/l_c (see docs/model.md).
    LOverLc(f64),
    /// Rod density ρ̃_M = nL² ∈ (0, 100] (Mikado only).
    Density(f64),
}

impl Target {
    /// The parameter names of the targets, as in pipeline.toml and the CLI.
    pub const KEYS: [&'static str; 4] = ["p", "z", "l_over_lc", "density"];

    /// (parameter name, value).
    pub fn parts(&self) -> (&'static str, f64) {
        match *self {
            Target::P(v) => ("p", v),
            Target::Z(v) => ("z", v),
            Target::LOverLc(v) => ("l_over_lc", v),
            Target::Density(v) => ("density", v),
        }
    }

    /// The target called `key` (one of [`Target::KEYS`]) at `value`.
    pub fn from_parts(key: &str, value: f64) -> Option<Target> {
        match key {
            "p" => Some(Target::P(value)),
            "z" => Some(Target::Z(value)),
            "l_over_lc" => Some(Target::LOverLc(value)),
            "density" => Some(Target::Density(value)),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetworkSpec {
    pub arch: Architecture,
    pub target: Target,
}

/// Largest Mikado density nL² considered, also the search bound for z and L/l_c targets.
pub const MAX_DENSITY: f64 = 100.0;

impl NetworkSpec {
    /// Check every parameter against its allowed range.
    pub fn validate(&self) -> Result<(), NetworkError> {
        match self.arch {
            Architecture::Triangular { w } => {
                if w < 4 || w % 2 != 0 || w > 4096 {
                    return Err(NetworkError::range(
                        "W",
                        w,
                        "an even integer in [4, 4096] (triangular lattice)",
                    ));
                }
            }
            Architecture::Fcc { n } => {
                if !(2..=256).contains(&n) {
                    return Err(NetworkError::range(
                        "n",
                        n,
                        "an integer in [2, 256] (FCC cells per side)",
                    ));
                }
            }
            Architecture::Fcc111 { n } => {
                if !(3..=256).contains(&n) {
                    return Err(NetworkError::range(
                        "n",
                        n,
                        "an integer in [3, 256] (FCC {111}: the cubic box's cells per side)",
                    ));
                }
            }
            Architecture::Mikado { w } => {
                if !(w.is_finite() && (1.0..=1000.0).contains(&w)) {
                    return Err(NetworkError::range(
                        "W",
                        w,
                        "a box side in [1, 1000] rod lengths (Mikado)",
                    ));
                }
            }
        }
        let lattice = self.arch.is_lattice();
        match self.target {
            Target::P(p) if !lattice => Err(NetworkError::range(
                "p",
                p,
                "p is for lattices only; use density for Mikado",
            )),
            Target::P(p) if !(p > 0.0 && p <= 1.0) => {
                Err(NetworkError::range("p", p, "a bond probability in (0, 1]"))
            }
            Target::Density(d) if lattice => Err(NetworkError::range(
                "density",
                d,
                "density is for Mikado only; use p for lattices",
            )),
            Target::Density(d) if !(d > 0.0 && d <= MAX_DENSITY) => Err(NetworkError::range(
                "density",
                d,
                "a rod density nL^2 in (0, 100]",
            )),
            Target::Z(z) if !(z > 2.0 && z < 4.0) => {
                Err(NetworkError::range("z", z, "a mean connectivity in (2, 4)"))
            }
            Target::LOverLc(x) if !(x > 1.0 && x <= 1000.0) => Err(NetworkError::range(
                "L/l_c",
                x,
                "a cross-linking density in (1, 1000]",
            )),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(arch: Architecture, target: Target) -> String {
        NetworkSpec { arch, target }
            .validate()
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn bad_input_names_parameter_and_range() {
        let tri = Architecture::Triangular { w: 16 };
        assert!(
            err(tri, Target::P(0.0)).contains("p = 0")
                && err(tri, Target::P(0.0)).contains("(0, 1]")
        );
        assert!(err(tri, Target::P(1.5)).contains("(0, 1]"));
        assert!(err(tri, Target::P(f64::NAN)).contains("p = NaN"));
        assert!(err(Architecture::Triangular { w: 15 }, Target::P(0.8)).contains("W = 15"));
        assert!(err(Architecture::Triangular { w: 0 }, Target::P(0.8)).contains("even integer"));
        assert!(err(Architecture::Fcc { n: 0 }, Target::P(0.8)).contains("n = 0"));
        assert!(err(Architecture::Mikado { w: -2.0 }, Target::Density(5.0)).contains("W = -2"));
        assert!(err(Architecture::Mikado { w: 8.0 }, Target::Density(0.0)).contains("density = 0"));
        assert!(err(Architecture::Mikado { w: 8.0 }, Target::P(0.5)).contains("lattices only"));
        assert!(err(tri, Target::Density(5.0)).contains("Mikado only"));
        assert!(err(tri, Target::Z(4.5)).contains("(2, 4)"));
        assert!(
            NetworkSpec {
                arch: tri,
                target: Target::P(1.0)
            }
            .validate()
            .is_ok()
        );
    }

    #[test]
    fn box_sides_are_those_of_the_networks_tables() {
        // docs/networks.md: fcc n = 6 8.49, fcc111 n = 7 9.80 and n = 6 7.35 (shortest sides).
        let side = |a: Arch, n: f64| a.at_size(n).box_side();
        assert_eq!(side(Arch::Triangular, 64.0), 64.0);
        assert_eq!(side(Arch::Mikado, 5.0), 5.0);
        assert!((side(Arch::Fcc, 6.0) - 6.0 * 2f64.sqrt()).abs() < 1e-12);
        assert!((side(Arch::Fcc111, 7.0) - 4.0 * 6f64.sqrt()).abs() < 1e-12);
        assert!((side(Arch::Fcc111, 6.0) - 3.0 * 6f64.sqrt()).abs() < 1e-12);
    }
}
