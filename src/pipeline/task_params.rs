//! The parameters of each task shape (see `planner`), typed. A task's key is computed from
//! [`to_params`] of its struct: field names and value types are the key's, so renaming a field
//! or changing its type changes every key of that stage (and reruns it). `Option` fields that are
//! `None` are left out of the table.

use std::collections::BTreeMap;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize, de::DeserializeOwned};

use super::key::Params;
use crate::network::{Arch, Target};
pub use crate::speed::{BenchCase, BenchCommon, BenchScaling, BenchSetting};
use crate::sweep::{Mode, Ordering, Solver, StrainGrid};

/// The table a task's parameters serialise to (canonical: keys sorted at every level).
pub fn to_params<T: Serialize>(p: &T) -> Params {
    Params::try_from(p).expect("task parameters are plain tables of numbers, strings and bools")
}

/// A task's parameters read back, with an error naming the stage's missing or mistyped key.
pub fn from_params<T: DeserializeOwned>(stage: &str, p: &Params) -> Result<T> {
    p.clone()
        .try_into()
        .with_context(|| format!("the parameters of a `{stage}` task"))
}

/// `generate/{net}/r{r}`: one network realization.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerateParams {
    pub set: String,
    pub arch: Arch,
    /// Lattice cells per side, or the Mikado box width W/L.
    pub size: f64,
    #[serde(flatten)]
    pub target: Target,
    pub realization: i64,
    pub seed: u64,
}

/// `sweep/{net}/r{r}/{protocol}/k{κ̃}/{±1}`: one quasi-static sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepParams {
    pub set: String,
    pub realization: i64,
    pub protocol: String,
    #[serde(flatten)]
    pub grid: StrainGrid,
    pub kappa_tilde: f64,
    pub mode: Mode,
    pub eps0: f64,
    pub direction: i64,
    pub solver: Solver,
    pub tol: f64,
    pub max_iter: u64,
    pub refine: bool,
    /// Recorded refinement (`sweep::record`); absent from the key when off, so that the keys of
    /// sweeps without it are those from before it existed.
    #[serde(default, skip_serializing_if = "is_default")]
    pub record_refine: bool,
    /// Dense recording across the stiffening window up to the family's κ = 0 rigidity: the
    /// inputs after the network are the family's rigidity tasks (fixed mode) or κ = 0 sweeps
    /// (`sweep::record::WindowRule`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub window: bool,
    /// κ = 0 by the cone program at this version of its path (`sweep::conic_path::VERSION`;
    /// solver, tol, max_iter and refine unused, `ordering` that of its dimension,
    /// `conic::solver::ordering_for`); 0, absent from the key: the protocol's minimizer. The
    /// cone path has its own version so that changing it does not move the key of every
    /// Newton sweep.
    #[serde(default, skip_serializing_if = "is_default")]
    pub conic: u32,
    /// Fill-reducing ordering of the factorizations; absent from the key at the default (AMD),
    /// so that the keys of sweeps without it are those from before it existed.
    #[serde(default, skip_serializing_if = "is_default")]
    pub ordering: Ordering,
    /// The κ̃ → 0 limit from this multiple of γ_c on (`sweep::limit`); 0, absent from the
    /// key: the full model at every strain.
    #[serde(default, skip_serializing_if = "is_default")]
    pub kappa0_limit: f64,
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// `linear/{net}/r{r}/k{κ̃}`: G at γ = 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearParams {
    pub set: String,
    pub realization: i64,
    pub kappa_tilde: f64,
}

/// `rigidity/{net}/r{r}/{±1}`: γ_c at κ = 0 by the cone program and the onset of extensive
/// rigidity (`conic::onset`), one realization and direction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidityParams {
    pub set: String,
    pub realization: i64,
    pub direction: i64,
    /// The onset fractions searched when not all of `conic::ONSET_FRACTIONS` (a scene reading
    /// only the counted onset, `config::Onsets::Counted`); absent from the key otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fractions: Option<Vec<f64>>,
    /// The ordering of every factorization of its cone programs (`conic::solver::ordering_for`
    /// the network's dimension); absent from the key at the default (AMD, the 2D choice), so
    /// that the 2D keys are those from before it existed.
    #[serde(default, skip_serializing_if = "is_default")]
    pub ordering: Ordering,
}

/// `backbone/{net}`: realization 0's critical backbone at +γ_c, drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BackboneParams {
    pub set: String,
}

/// `curves/{net}/{protocol}/k{κ̃}`: the ensemble-mean curves of one family at one κ̃.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvesParams {
    pub set: String,
    pub protocol: String,
    pub kappa_tilde: f64,
    pub mode: Mode,
}

/// `[profile.P.extract]`: the extraction settings of every extract task.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExtractSettings {
    /// γ₀ is where K/G first exceeds this ratio (default in `analysis::curve::onset`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma_0_ratio: Option<f64>,
}

/// `extract/{net}/{protocol}/k{κ̃}`: observables per realization and their ensemble.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExtractParams {
    #[serde(flatten)]
    pub settings: ExtractSettings,
    #[serde(flatten)]
    pub curve: CurvesParams,
    /// The inputs after the own curve begin with this many κ = 0 sweeps of the family (γ_c
    /// from them); 0 for κ̃ = 0 itself (its own sweeps) and for protocols without κ = 0.
    pub floppy_sweeps: u64,
    /// The inputs end with this many rigidity tasks of the family (the registered γ_c).
    pub rigidity: u64,
}

/// `[profile.P.fit]`: the fit settings of every fit, global fit and claims task.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FitSettings {
    /// Onset-stress and energy slopes use κ̃ ≤ this (default: every κ̃).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa_tilde_max: Option<f64>,
    /// Bootstrap resamples.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<i64>,
}

/// `fit/{net}/{protocol}`: the fits over κ̃ of one network family.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitParams {
    #[serde(flatten)]
    pub settings: FitSettings,
    pub set: String,
    pub protocol: String,
    pub mode: Mode,
}

/// `fit/global` and `fit/collapse`: fits across families.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GlobalFitParams {
    #[serde(flatten)]
    pub settings: FitSettings,
    pub profile: String,
    /// family → its size step (`claims.size_steps`); absent from the key when empty.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub size_steps: BTreeMap<String, String>,
}

/// The family a single-family claim is measured on (`[profile.P.claims.families]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClaimFamilyParams {
    pub set: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub protocol: Option<String>,
    /// The protocol's boundary mode (with `protocol`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<Mode>,
}

/// `claims`: the claims scorecard.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClaimsParams {
    #[serde(flatten)]
    pub settings: FitSettings,
    pub profile: String,
    /// CI tolerances per claim id, `{ min = …, max = … }` (checked by the claims stage).
    pub ci: Params,
    pub families: BTreeMap<String, ClaimFamilyParams>,
    /// family → its size step (`claims.size_steps`); absent from the key when empty.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub size_steps: BTreeMap<String, String>,
}

/// `view/{net}`: realization 0 undeformed and relaxed at shear `gamma`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ViewParams {
    pub set: String,
    pub gamma: f64,
    pub kappa_tilde: f64,
}

/// `plot/{figure}`: one figure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlotParams {
    pub figure: String,
    pub stem: String,
    /// Free-form plot settings of the figure.
    pub plot: Params,
}

/// `bench/{net}/k{κ̃}` (series `case`) and `bench/scaling/{net}` (series `scaling`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "series", rename_all = "lowercase")]
pub enum BenchParams {
    Case(BenchCase),
    Scaling(BenchScaling),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `text` (a task's parameters as the planner wrote them before the typed structs, copied
    /// from results/store) parses into `T`, and `T` serialises back to exactly that table.
    fn same_table<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(text: &str) -> T {
        let today: Params = toml::from_str(text).unwrap();
        let typed: T = from_params("test", &today).unwrap();
        assert_eq!(to_params(&typed), today, "{typed:?}");
        typed
    }

    #[test]
    fn sweep_params_serialise_to_the_stored_table() {
        let p: SweepParams = same_table(
            r#"
            direction = -1
            eps0 = 0.0
            gamma_max = 10.0
            gamma_min = 0.001
            kappa_tilde = 0.01
            max_iter = 100000
            mode = "fixed"
            per_decade = 6
            protocol = "fixed"
            realization = 0
            refine = false
            set = "fcc_z32"
            solver = "newton"
            tol = 0.00000001
            "#,
        );
        assert_eq!(p.grid.per_decade, 6);
        assert_eq!((p.mode, p.solver), (Mode::Fixed, Solver::Newton));
        assert_eq!(p.ordering, Ordering::Amd);
    }

    #[test]
    fn a_sweep_with_the_primal_dual_solver_and_metis_keys_both() {
        let p: SweepParams = same_table(
            r#"
            direction = 1
            eps0 = 0.0
            gamma_max = 10.0
            gamma_min = 0.001
            kappa_tilde = 0.000001
            max_iter = 100000
            mode = "fixed"
            ordering = "metis"
            per_decade = 6
            protocol = "fixed"
            realization = 0
            refine = false
            set = "fcc_z32"
            solver = "newton-pd"
            tol = 0.00000001
            "#,
        );
        assert_eq!((p.solver, p.ordering), (Solver::NewtonPd, Ordering::Metis));
    }

    #[test]
    fn generate_linear_view_curves_extract_fit_plot_params_serialise_to_the_stored_tables() {
        let g: GenerateParams = same_table(
            r#"
            arch = "triangular"
            p = 0.85
            realization = 1
            seed = 7301
            set = "tri_p850"
            size = 64.0
            "#,
        );
        assert_eq!((g.arch, g.target), (Arch::Triangular, Target::P(0.85)));
        same_table::<GenerateParams>(
            r#"
            arch = "mikado"
            l_over_lc = 20.0
            realization = 0
            seed = 3
            set = "mikado"
            size = 5.0
            "#,
        );
        same_table::<LinearParams>("kappa_tilde = 0.00001\nrealization = 2\nset = \"tri_p620\"");
        let r: RigidityParams = same_table("direction = -1\nrealization = 3\nset = \"fcc_z32\"");
        assert_eq!(r.fractions, None);
        let counted: RigidityParams =
            same_table("direction = 1\nfractions = [0.1]\nrealization = 0\nset = \"gc\"");
        assert_eq!(counted.fractions, Some(vec![0.1]));
        same_table::<ViewParams>("gamma = 1.0\nkappa_tilde = 0.001\nset = \"mikado_z36\"");
        same_table::<CurvesParams>(
            "kappa_tilde = 0.00001\nmode = \"fixed\"\nprotocol = \"fixed\"\nset = \"fcc_z32\"",
        );
        let e: ExtractParams = same_table(
            r#"
            floppy_sweeps = 4
            gamma_0_ratio = 2.0
            kappa_tilde = 0.000001
            mode = "fixed"
            protocol = "fixed"
            rigidity = 10
            set = "tri_z38"
            "#,
        );
        assert_eq!(e.settings.gamma_0_ratio, Some(2.0));
        let e: ExtractParams = same_table(
            "floppy_sweeps = 0\nkappa_tilde = 0.0\nmode = \"free\"\nprotocol = \"free\"\nrigidity = 0\nset = \"t\"",
        );
        assert_eq!(e.settings, ExtractSettings::default());
        same_table::<FitParams>(
            "bootstrap = 200\nmode = \"fixed\"\nprotocol = \"fixed\"\nseed = 7\nset = \"tri_z32\"",
        );
        same_table::<GlobalFitParams>("bootstrap = 200\nprofile = \"paper\"\nseed = 7");
        same_table::<GlobalFitParams>("kappa_tilde_max = 0.01\nprofile = \"ci\"");
        same_table::<PlotParams>("figure = \"fig9b\"\nstem = \"fig9b\"\n[plot]\nxscale = \"log\"");
    }

    #[test]
    fn claims_params_serialise_to_the_stored_table() {
        let c: ClaimsParams = same_table(
            r#"
            bootstrap = 200
            profile = "paper"
            seed = 7

            [ci.g_kappa_bend]
            min = 0.8
            max = 1.2

            [families.free_normal]
            mode = "free"
            protocol = "free"
            set = "tri_z32"

            [families.g_kappa_bend]
            set = "tri_z32"
            "#,
        );
        assert_eq!(c.families["free_normal"].mode, Some(Mode::Free));
        assert_eq!(c.families["g_kappa_bend"].protocol, None);
    }

    #[test]
    fn bench_params_serialise_to_the_stored_tables() {
        let case: BenchParams = same_table(
            r#"
            eps0 = 0.0
            gamma_max = 1.0
            gamma_min = 0.01
            kappa_tilde = 0.000001
            max_cost_ratio = 10.0
            max_iter = 20000
            mode = "fixed"
            per_decade = [2, 4]
            refine = [false, true]
            samples = 3
            series = "case"
            set = "fcc_z32"
            solvers = ["newton", "lbfgs", "fire"]
            step_budget_s = 2.0
            tols = [0.0001, 0.000001, 0.00000001]

            [default]
            per_decade = 4
            refine = false
            solver = "newton"
            tol = 0.000001

            [reference]
            per_decade = 8
            refine = true
            solver = "newton"
            tol = 0.0000000001
            "#,
        );
        let BenchParams::Case(case) = case else {
            panic!("a case")
        };
        assert_eq!(case.solvers, [Solver::Newton, Solver::Lbfgs, Solver::Fire]);
        let scaling: BenchParams = same_table(
            r#"
            arch = "triangular"
            eps0 = 0.0
            gamma_max = 1.0
            gamma_min = 0.01
            kappa_tilde = 0.0001
            max_cost_ratio = 10.0
            max_iter = 20000
            mode = "fixed"
            samples = 3
            seed = 1000
            series = "scaling"
            set = "tri_z32"
            sizes = [16.0, 24.0, 32.0, 48.0, 64.0, 96.0, 128.0]
            step_budget_s = 2.0
            z = 3.2

            [default]
            per_decade = 4
            refine = false
            solver = "newton"
            tol = 0.000001
            "#,
        );
        assert!(matches!(scaling, BenchParams::Scaling(s) if s.target == Target::Z(3.2)));
    }

    #[test]
    fn a_mistyped_parameter_is_an_error_naming_the_stage() {
        let p: Params =
            toml::from_str("kappa_tilde = \"x\"\nrealization = 0\nset = \"s\"").unwrap();
        let e = from_params::<LinearParams>("linear", &p).unwrap_err();
        assert!(format!("{e:#}").contains("linear"), "{e:#}");
        assert!(format!("{e:#}").contains("kappa_tilde"), "{e:#}");
    }
}
