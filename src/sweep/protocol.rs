//! What a quasi-static shear sweep does: the bending rigidity, the strain grid, the shear
//! direction, the boundary mode, the solver and its tolerances.

use std::fmt;

pub use super::error::ProtocolError;
use super::record::{RecordRule, WindowRule};
pub use crate::linalg::Ordering;
use crate::mechanics::Material;

/// How the normal strain ε of the box is set while shearing; the name is the one written in
/// pipeline.toml, on the command line and in the tables.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// ε = 0 at every step (the paper's default protocol).
    Fixed,
    /// ε relaxed at every step so that the normal stress τ vanishes (paper Fig. 9b).
    Free,
    /// A uniform normal compression ε = −eps0 (0 < eps0 < 0.01), applied and relaxed before
    /// shearing so the fibers undulate (paper Fig. 10), then held fixed.
    Prestrain,
}

/// Which minimizer relaxes each strain step.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Solver {
    /// Damped Newton (`minimize::newton`).
    Newton,
    /// Damped Newton with the segment tensions as multipliers of their own (primal–dual,
    /// `NewtonOptions::primal_dual`, `mechanics::tension`).
    #[serde(rename = "newton-pd")]
    #[value(name = "newton-pd")]
    NewtonPd,
    Lbfgs,
    Fire,
}

/// What solves the κ = 0 sweeps of a fixed-mode protocol (pipeline.toml `kappa0_solver`): the
/// cone program (`sweep::conic_path`, the default) or the protocol's own minimizer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kappa0Solver {
    #[default]
    Conic,
    Newton,
}

impl Mode {
    /// The name: fixed | free | prestrain.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::Fixed => "fixed",
            Mode::Free => "free",
            Mode::Prestrain => "prestrain",
        }
    }
}

impl Solver {
    /// The name: newton | newton-pd | lbfgs | fire.
    pub fn as_str(self) -> &'static str {
        match self {
            Solver::Newton => "newton",
            Solver::NewtonPd => "newton-pd",
            Solver::Lbfgs => "lbfgs",
            Solver::Fire => "fire",
        }
    }

    /// Whether the solver is a Newton iteration (exact Hessian, cheap tight tolerances).
    pub fn is_newton(self) -> bool {
        matches!(self, Solver::Newton | Solver::NewtonPd)
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Display for Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A quasi-static shear protocol.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepProtocol {
    /// The fibers' material: μ = 1 (the energy unit) and κ in units μℓ₀², from κ̃ by
    /// `network::Arch::kappa` (docs/model.md); checked by `Material::new`.
    pub material: Material,
    /// Recorded shear strains: positive and strictly increasing.
    pub gammas: Vec<f64>,
    /// +1 or −1: the applied shear is `direction · γ`.
    pub direction: f64,
    pub mode: Mode,
    /// The prestrain magnitude ε₀ of mode prestrain (ignored by the other modes).
    pub eps0: f64,
    pub solver: Solver,
    /// Fill-reducing ordering of the Newton and linear-response factorizations.
    pub ordering: Ordering,
    /// Convergence tolerance on the scale-invariant force residual (`minimize::Criterion`).
    pub tol: f64,
    /// Iteration limit of one relaxation.
    pub max_iter: usize,
    /// Insert substeps where the warm start misses (see `sweep::refine`).
    pub refine: bool,
    /// Insert *recorded* strains where K or σ/γ changes fast (`sweep::record`); None: the
    /// requested grid only.
    pub record_refine: Option<RecordRule>,
    /// Record densely across the stiffening window (`sweep::record::WindowRule`); None: no.
    pub window: Option<WindowRule>,
    /// Seed of the random perturbation that lets a prestrained network buckle.
    pub seed: u64,
    /// Wall-clock limit: no strain step starts after it, so fewer rows than `gammas` come back
    /// (the speed report's cap; a pipeline sweep has none).
    pub deadline: Option<std::time::Instant>,
}

impl SweepProtocol {
    /// A fixed-boundary Newton protocol on `gammas` with tolerance 1e-10.
    pub fn new(material: Material, gammas: Vec<f64>) -> Self {
        SweepProtocol {
            material,
            gammas,
            direction: 1.0,
            mode: Mode::Fixed,
            eps0: 0.0,
            solver: Solver::Newton,
            ordering: Ordering::default(),
            tol: 1e-10,
            max_iter: 10_000,
            refine: true,
            record_refine: None,
            window: None,
            seed: 0,
            deadline: None,
        }
    }

    /// The normal compression ε₀ applied before shearing: `eps0` in mode prestrain, else 0.
    pub fn prestrain(&self) -> f64 {
        match self.mode {
            Mode::Prestrain => self.eps0,
            _ => 0.0,
        }
    }

    /// Checks every parameter against its allowed range (the material is checked by
    /// `mechanics::Material::new`).
    pub fn validate(&self) -> Result<(), ProtocolError> {
        let bad = |parameter: &'static str, value: String, allowed: &'static str| {
            Err(ProtocolError {
                parameter,
                value,
                allowed,
            })
        };
        if self.gammas.is_empty() {
            return bad("gammas", "[]".into(), "at least one strain");
        }
        if self.gammas.iter().any(|g| !(*g > 0.0 && g.is_finite()))
            || self.gammas.windows(2).any(|w| w[1] <= w[0])
        {
            return bad(
                "gammas",
                format!("{:?}", self.gammas),
                "finite, positive and strictly increasing",
            );
        }
        if self.direction != 1.0 && self.direction != -1.0 {
            return bad("direction", self.direction.to_string(), "+1 or −1");
        }
        if self.mode == Mode::Prestrain {
            if !(self.eps0 > 0.0 && self.eps0 < 0.01) {
                return bad(
                    "eps0",
                    self.eps0.to_string(),
                    "0 < eps0 < 0.01 (a compression below 1%)",
                );
            }
        }
        if !(self.tol > 0.0 && self.tol < 1.0) {
            return bad("tol", self.tol.to_string(), "0 < tol < 1");
        }
        if self.max_iter == 0 {
            return bad("max_iter", "0".into(), "at least 1");
        }
        if let Some(w) = &self.window
            && !(w.gamma_end > 0.0
                && w.gamma_end.is_finite()
                && w.onset_ratio > 1.0
                && w.points >= 1)
        {
            return bad(
                "window",
                format!("{w:?}"),
                "gamma_end finite > 0, onset_ratio > 1, points ≥ 1",
            );
        }
        self.record_refine
            .as_ref()
            .map_or(Ok(()), RecordRule::validate)
    }
}

/// The recorded strains of a sweep: γ_k = gamma_min · 10^(k / per_decade), k = 0, 1, …, while
/// ≤ gamma_max. The one grid of the pipeline's sweeps, the speed report and `fibernet sweep`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StrainGrid {
    pub gamma_min: f64,
    pub gamma_max: f64,
    pub per_decade: u32,
}

impl StrainGrid {
    /// The strains, with a relative slack of 1e-9 so that gamma_max itself is reached when it
    /// lies on the grid.
    pub fn steps(&self) -> Vec<f64> {
        (0..)
            .map(|k| self.gamma_min * 10f64.powf(k as f64 / self.per_decade as f64))
            .take_while(|g| *g <= self.gamma_max * (1.0 + 1e-9))
            .collect()
    }

    /// Checks the bounds: 0 < gamma_min < gamma_max, both finite, per_decade ≥ 1.
    pub fn validate(&self) -> Result<(), ProtocolError> {
        let bad = |parameter, value: f64, allowed| {
            Err(ProtocolError {
                parameter,
                value: value.to_string(),
                allowed,
            })
        };
        if !(self.gamma_min > 0.0 && self.gamma_min.is_finite()) {
            return bad("gamma_min", self.gamma_min, "a finite number > 0");
        }
        if !(self.gamma_max > self.gamma_min && self.gamma_max.is_finite()) {
            return bad("gamma_max", self.gamma_max, "a finite number > gamma_min");
        }
        if self.per_decade == 0 {
            return bad("per_decade", 0.0, "at least 1");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(gamma_min: f64, gamma_max: f64, per_decade: u32) -> StrainGrid {
        StrainGrid {
            gamma_min,
            gamma_max,
            per_decade,
        }
    }

    #[test]
    fn strain_steps_are_log_spaced_and_reach_gamma_max() {
        let g = grid(1e-3, 1.0, 2).steps();
        assert_eq!(g.len(), 7);
        assert!((g[6] - 1.0).abs() < 1e-12);
        for w in g.windows(2) {
            assert!((w[1] / w[0] - 10f64.sqrt()).abs() < 1e-12);
        }
    }

    #[test]
    fn strain_steps_stop_at_or_below_gamma_max_for_partial_decades() {
        let g = grid(1e-2, 0.5, 4).steps();
        assert_eq!(g.len(), 7);
        assert!(*g.last().unwrap() <= 0.5);
        assert!(g.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn bad_parameters_are_named() {
        assert_eq!(
            grid(0.0, 1.0, 3).validate().unwrap_err().parameter,
            "gamma_min"
        );
        assert_eq!(
            grid(1.0, 0.5, 3).validate().unwrap_err().parameter,
            "gamma_max"
        );
        assert_eq!(
            grid(1e-3, 1.0, 0).validate().unwrap_err().parameter,
            "per_decade"
        );
        let mut p = SweepProtocol::new(Material::new(1.0, 1e-3).unwrap(), vec![0.1, 0.05]);
        assert_eq!(p.validate().unwrap_err().parameter, "gammas");
        p.gammas = vec![0.1];
        p.mode = Mode::Prestrain;
        p.eps0 = 0.02;
        let e = p.validate().unwrap_err();
        assert_eq!(e.parameter, "eps0");
        assert!(e.to_string().contains("0.01"));
        p.mode = Mode::Fixed;
        p.direction = 0.5;
        assert_eq!(p.validate().unwrap_err().parameter, "direction");
    }
}
