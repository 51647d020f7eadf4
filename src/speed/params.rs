//! The speed report's task parameters: one setting, what every task shares, a case and a
//! scaling series (serialised into the bench tasks' keys by `pipeline::task_params`).

use serde::{Deserialize, Serialize};

use crate::network::{Arch, Target};
use crate::sweep::{Mode, Solver};

/// One solver setting of the speed report: minimizer, tolerance, strain points per decade and
/// adaptive substeps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchSetting {
    pub solver: Solver,
    pub tol: f64,
    pub per_decade: u32,
    pub refine: bool,
}

/// What every bench task shares: the strain range and mode of `[bench] protocol`, the default
/// setting and the timing limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchCommon {
    pub gamma_min: f64,
    pub gamma_max: f64,
    pub mode: Mode,
    pub eps0: f64,
    pub default: BenchSetting,
    pub samples: i64,
    pub max_iter: u64,
    pub step_budget_s: f64,
    pub max_cost_ratio: f64,
}

/// Every setting on one network's first realization at one κ̃.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchCase {
    #[serde(flatten)]
    pub common: BenchCommon,
    pub set: String,
    pub kappa_tilde: f64,
    pub solvers: Vec<Solver>,
    pub tols: Vec<f64>,
    pub per_decade: Vec<u32>,
    pub refine: Vec<bool>,
    pub reference: BenchSetting,
}

/// The default setting on one family generated at several sizes (the first realization's seed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchScaling {
    #[serde(flatten)]
    pub common: BenchCommon,
    pub set: String,
    pub arch: Arch,
    #[serde(flatten)]
    pub target: Target,
    pub seed: u64,
    pub sizes: Vec<f64>,
    pub kappa_tilde: f64,
}
