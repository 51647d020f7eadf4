//! The `pipeline.toml` format. Raw (span-carrying) types mirror the file; [`validate`]
//! turns them into the checked types below, so every error can name FILE:LINE and the key.
//!
//! ```toml
//! [profile.ci.networks.tri]          # one network family: arch, size, one target, seeds
//! arch = "triangular"                # triangular | fcc | mikado
//! size = 16                          # lattice: cells per side (integer ≥ 4); mikado: box width W/L
//! p = 0.6                            # exactly one of p (lattices) | z | l_over_lc | density (mikado)
//! realizations = 2
//! seed = 1                           # realization r uses seed + r
//!
//! [profile.ci.protocols.fixed]       # one strain protocol
//! gamma_min = 1e-3                   # 0 < gamma_min < gamma_max
//! gamma_max = 1.0
//! per_decade = 5                     # log-spaced steps per decade (≥ 1)
//! kappa_tilde = [1e-3, 1e-4]         # κ̃ (Eq. 2), each > 0: one sweep task per value
//! mode = "fixed"                     # fixed | free | prestrain (then eps0 is required)
//! directions = [1, -1]               # shear directions, each ±1
//! solver = "newton"                  # newton | newton-pd | lbfgs | fire
//! ordering = "metis"                 # amd | metis | natural: the factorizations' ordering (default amd)
//! tol = 1e-10
//! refine = false                     # adaptive substeps (sweep::driver); default true
//! record_refine = true               # recorded strains where K changes fast (sweep::record); default false
//! realizations = 2                   # sweep only the first n realizations (default all)
//! kappa0_solver = "newton"           # κ = 0 sweeps by `solver` (default "conic": the cone program)
//! kappa0_limit = 3.0                 # κ̃ ≤ 1e-6: the κ̃ → 0 limit from 3 γ_c on (sweep::limit; default off)
//!
//! [profile.ci.figures.fig2a]         # what a figure needs decides which tasks exist
//! needs = [{ network = "tri", protocol = "fixed" },          # sweeps → extract → fit
//!          { network = "tri", linear = [1e-3, 1e-2] },       # G at γ = 0 only
//!          { network = "tri", rigidity = true }]             # γ_c by the cone program, backbone
//!                                    # (onsets = "counted": only the counted onset reading)
//! plot = { xscale = "log" }          # free-form plot settings: change one, rerun one figure
//!
//! [profile.ci.figures.speed_vs_error] # a figure of the speed report: depends on every bench task
//! needs = [{ bench = true }]         # (requires [profile.ci.bench])
//!
//! [progress]                         # top level, optional: profiles whose progress in the
//! profiles = ["paper_sizes"]         #   store the README reports (pipeline::plan_progress)
//!
//! [slurm]                            # top level, optional: the Slurm executor (docs/cluster.md)
//! partition = "short"                # every field optional; see pipeline::slurm::SlurmSettings
//!
//! [profile.ci.bench]                # the speed-against-error report (docs/speed.md)
//! networks = ["tri"]                 # cases: these networks' first realization × kappa_tilde
//! protocol = "fixed"                 # strain range and boundary mode of every bench sweep
//! kappa_tilde = [1e-4]
//! solvers = ["newton", "lbfgs", "fire"]
//! tols = [1e-4, 1e-6, 1e-8]
//! per_decade = [2, 4]                # strain-grid densities, each dividing reference_per_decade
//! refine = [false, true]             # adaptive substeps off / on (default both)
//! reference_tol = 1e-10              # the reference: Newton at reference_tol, densest grid
//! reference_per_decade = 8
//! default = { solver = "newton", tol = 1e-6, per_decade = 4, refine = false }   # one of the settings above
//! samples = 2                        # repeats (wall-time spread)
//! max_iter = 20000                   # iteration cap of one relaxation
//! step_budget_s = 2.0                # skip FIRE/L-BFGS where one step takes longer
//! max_cost_ratio = 20.0              # stop a setting's sweep at 20 × the default's wall time
//! scaling = [{ network = "tri", sizes = [16, 24, 32], kappa_tilde = 1e-4 }]
//! skip = [{ network = "tri", kappa_tilde = [1e-4] }]   # cases of the product left out (say why)
//! ```
//!
//! [`validate`]: super::validate

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use super::key::Params;
use super::slurm::SlurmSettings;
pub use super::task_params::{BenchSetting, ExtractSettings, FitSettings};
pub use crate::network::Arch;
pub use crate::sweep::{Kappa0Solver, Mode, Ordering, Solver};

/// The whole file, as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFile {
    pub profile: BTreeMap<String, Spanned<RawProfile>>,
    /// `[slurm]`: how `fibernet run --executor slurm` submits, shared by every profile.
    pub slurm: Option<Spanned<SlurmSettings>>,
    /// `[progress]`: the profiles whose progress the README reports.
    pub progress: Option<Spanned<RawProgress>>,
}

/// `[progress] profiles = [...]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProgress {
    pub profiles: Vec<Spanned<String>>,
}

/// One `[profile.NAME]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProfile {
    #[serde(default)]
    pub networks: BTreeMap<String, Spanned<RawNetwork>>,
    #[serde(default)]
    pub protocols: BTreeMap<String, Spanned<RawProtocol>>,
    pub extract: Option<RawExtract>,
    pub fit: Option<RawFit>,
    #[serde(default)]
    pub figures: BTreeMap<String, Spanned<RawFigure>>,
    pub bench: Option<Spanned<RawBench>>,
    /// CI tolerances of the claims scorecard: claim id = { min = …, max = … } (see analysis::scorecard::claims),
    /// the sub-table `families`: claim id = "set" | "set/protocol", `size_steps`: family =
    /// "its size step", and `needs`: linear needs.
    pub claims: Option<Params>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNetwork {
    pub arch: Spanned<Arch>,
    pub size: Spanned<f64>,
    pub p: Option<Spanned<f64>>,
    pub z: Option<Spanned<f64>>,
    pub l_over_lc: Option<Spanned<f64>>,
    pub density: Option<Spanned<f64>>,
    pub realizations: Spanned<i64>,
    pub seed: Spanned<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProtocol {
    pub gamma_min: Spanned<f64>,
    pub gamma_max: Spanned<f64>,
    pub per_decade: Spanned<i64>,
    pub kappa_tilde: Spanned<Vec<Spanned<f64>>>,
    pub mode: Spanned<Mode>,
    pub eps0: Option<Spanned<f64>>,
    pub directions: Option<Spanned<Vec<Spanned<i64>>>>,
    pub solver: Spanned<Solver>,
    pub ordering: Option<Spanned<Ordering>>,
    pub tol: Spanned<f64>,
    pub max_iter: Option<Spanned<i64>>,
    pub refine: Option<Spanned<bool>>,
    pub record_refine: Option<Spanned<bool>>,
    pub realizations: Option<Spanned<i64>>,
    pub kappa0_solver: Option<Spanned<Kappa0Solver>>,
    pub kappa0_limit: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawExtract {
    pub gamma_0_ratio: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFit {
    pub kappa_tilde_max: Option<Spanned<f64>>,
    pub bootstrap: Option<Spanned<i64>>,
    pub seed: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFigure {
    pub stem: Option<Spanned<String>>,
    pub needs: Spanned<Vec<Spanned<RawNeed>>>,
    pub plot: Option<Params>,
    /// The figure also needs the global fits (ζ, L_r, A, B, χ across networks).
    pub global: Option<Spanned<bool>>,
    /// The figure needs only the collapse fit (ζ, L_r) of the linear-response tasks.
    pub collapse: Option<Spanned<bool>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNeed {
    pub network: Option<Spanned<String>>,
    pub protocol: Option<Spanned<String>>,
    pub linear: Option<Spanned<Vec<Spanned<f64>>>>,
    /// Draw the network undeformed and relaxed at this shear strain (network figures).
    pub view: Option<Spanned<f64>>,
    /// The figure reads the speed report: it depends on every bench task (needs `[bench]`).
    pub bench: Option<Spanned<bool>>,
    /// The κ = 0 rigidity tasks of every realization × direction, and realization 0's backbone.
    pub rigidity: Option<Spanned<bool>>,
    /// With `rigidity`: the onset readings the scene reads, "all" (default) or "counted".
    pub onsets: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBench {
    pub networks: Spanned<Vec<Spanned<String>>>,
    pub protocol: Spanned<String>,
    pub kappa_tilde: Spanned<Vec<Spanned<f64>>>,
    pub solvers: Spanned<Vec<Spanned<Solver>>>,
    pub tols: Spanned<Vec<Spanned<f64>>>,
    pub per_decade: Spanned<Vec<Spanned<i64>>>,
    pub refine: Option<Spanned<Vec<Spanned<bool>>>>,
    pub reference_tol: Spanned<f64>,
    pub reference_per_decade: Spanned<i64>,
    pub default: Spanned<RawBenchSetting>,
    pub samples: Spanned<i64>,
    pub max_iter: Spanned<i64>,
    pub step_budget_s: Spanned<f64>,
    pub max_cost_ratio: Spanned<f64>,
    #[serde(default)]
    pub scaling: Vec<Spanned<RawScaling>>,
    #[serde(default)]
    pub skip: Vec<Spanned<RawSkip>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSkip {
    pub network: Spanned<String>,
    pub kappa_tilde: Spanned<Vec<Spanned<f64>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBenchSetting {
    pub solver: Spanned<Solver>,
    pub tol: Spanned<f64>,
    pub per_decade: Spanned<i64>,
    pub refine: Option<Spanned<bool>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScaling {
    pub network: Spanned<String>,
    pub sizes: Spanned<Vec<Spanned<f64>>>,
    pub kappa_tilde: Spanned<f64>,
}

pub use crate::network::Target;

/// A checked network family.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    pub arch: Arch,
    pub size: f64,
    pub target: Target,
    pub realizations: u32,
    pub seed: u64,
}

/// A checked strain protocol.
#[derive(Clone, Debug, PartialEq)]
pub struct Protocol {
    pub gamma_min: f64,
    pub gamma_max: f64,
    pub per_decade: u32,
    pub kappa_tilde: Vec<f64>,
    pub mode: Mode,
    pub eps0: f64,
    pub directions: Vec<i64>,
    pub solver: Solver,
    /// Fill-reducing ordering of the factorizations (default AMD; METIS halves the fill of
    /// FCC n = 8, docs/speed.md).
    pub ordering: Ordering,
    pub tol: f64,
    pub max_iter: u64,
    /// Adaptive substeps where a step fails its check (`sweep::driver::needs_refinement`).
    pub refine: bool,
    /// Recorded strains inserted where K or σ/γ changes fast (`sweep::record`, default rule).
    pub record_refine: bool,
    /// Sweep at most this many realizations of each network (None: all of them).
    pub realizations: Option<u32>,
    /// The κ = 0 sweeps of a fixed-mode protocol by the cone program (default) or by `solver`.
    pub kappa0_solver: Kappa0Solver,
    /// The κ̃ → 0 limit from this multiple of γ_c on, for κ̃ ≤ `sweep::limit::MAX_KAPPA_TILDE`
    /// (`sweep::limit`); 0: off.
    pub kappa0_limit: f64,
}

/// The family a single-family claim is measured on: a network set, and for sweep-based claims
/// one of its protocols (see `analysis::scorecard::claims::FamilyKind`).
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimFamily {
    pub network: String,
    pub protocol: Option<String>,
}

/// What a figure needs.
#[derive(Clone, Debug, PartialEq)]
pub enum Need {
    /// Strain sweeps of `network` under `protocol` (at all its κ̃), extraction and fit.
    Sweep { network: String, protocol: String },
    /// Linear modulus G of `network` at these κ̃ only (no sweep).
    Linear {
        network: String,
        kappa_tilde: Vec<f64>,
    },
    /// Realization 0 of `network` drawn undeformed and relaxed at shear `gamma` (κ̃ = 1e-3).
    View { network: String, gamma: f64 },
    /// γ_c of every realization × direction of `network` by the cone program, and the
    /// critical backbone of realization 0 at +γ_c.
    Rigidity { network: String, onsets: Onsets },
    /// Every task of the speed report (`[bench]`): its cases and scaling series.
    Bench,
}

/// The onsets of extensive rigidity a rigidity need reads (`conic::onset`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Onsets {
    /// Every fraction of `conic::ONSET_FRACTIONS` (the readings the claims compare).
    All,
    /// Only `conic::COUNTED_FRACTION`'s, the counted reading: the search skips the others.
    Counted,
}

/// A checked figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub stem: String,
    pub needs: Vec<Need>,
    pub plot: Params,
    /// Needs the `fit/global` task too.
    pub global: bool,
    /// Needs the `fit/collapse` task (ζ, L_r from the linear tasks only).
    pub collapse: bool,
}

/// A scaling series: one network family generated at several sizes (first realization's seed).
#[derive(Clone, Debug, PartialEq)]
pub struct Scaling {
    pub network: String,
    pub sizes: Vec<f64>,
    pub kappa_tilde: f64,
}

/// The speed-against-error report (issue 7, docs/speed.md). Cases are `networks` (first
/// realization) × `kappa_tilde`, swept over `protocol`'s strain range and boundary mode; every
/// case runs `solvers` × `tols` × `per_decade` × `refine` plus the reference (Newton at
/// `reference_tol` on `reference_per_decade`, a multiple of every `per_decade` so that the
/// grids nest, refining),
/// `samples` times with `default` first in each repeat.
#[derive(Clone, Debug, PartialEq)]
pub struct Bench {
    pub networks: Vec<String>,
    pub protocol: String,
    pub kappa_tilde: Vec<f64>,
    pub solvers: Vec<Solver>,
    pub tols: Vec<f64>,
    pub per_decade: Vec<u32>,
    pub refine: Vec<bool>,
    pub reference: BenchSetting,
    pub default: BenchSetting,
    pub samples: u32,
    pub max_iter: u64,
    /// FIRE/L-BFGS are skipped on a case where their first strain step takes longer (seconds).
    pub step_budget_s: f64,
    /// A setting's sweep starts no step after this multiple of the default's wall time.
    pub max_cost_ratio: f64,
    pub scaling: Vec<Scaling>,
    /// Cases (network, κ̃) of the product left out, each with its reason in pipeline.toml.
    pub skip: Vec<(String, f64)>,
}

impl Bench {
    /// The cases run: `networks` × `kappa_tilde` without `skip`.
    pub fn cases(&self) -> impl Iterator<Item = (&str, f64)> {
        self.networks.iter().flat_map(move |n| {
            self.kappa_tilde
                .iter()
                .filter(move |&&kappa_tilde| {
                    !self
                        .skip
                        .iter()
                        .any(|(sn, skipped)| sn == n && *skipped == kappa_tilde)
                })
                .map(move |&kappa_tilde| (n.as_str(), kappa_tilde))
        })
    }
}

/// One checked profile of pipeline.toml.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub profile: String,
    pub networks: BTreeMap<String, Network>,
    pub protocols: BTreeMap<String, Protocol>,
    /// Extraction settings, passed to every extract task.
    pub extract: ExtractSettings,
    /// Fit settings, passed to every fit, global fit and claims task.
    pub fit: FitSettings,
    pub figures: BTreeMap<String, Figure>,
    pub bench: Option<Bench>,
    /// CI tolerances per claim id, passed to the claims task (checked there against the claim list).
    pub claims: Params,
    /// The network family of each single-family claim (`[profile.<p>.claims.families]`).
    pub claim_families: BTreeMap<String, ClaimFamily>,
    /// Linear-response tasks only the claims task reads (`[profile.<p>.claims] needs`: the Mikado
    /// collapse of ζ ≈ 2/5); every entry is a `Need::Linear`.
    pub claim_needs: Vec<Need>,
    /// Each compared family's size step (`[profile.<p>.claims.size_steps]`, issue 20): the
    /// same network one size up, whose γ_c and G the size_step claims compare with the family's.
    pub size_steps: BTreeMap<String, String>,
    /// The file's `[slurm]` table (defaults when absent); never part of a task key.
    pub slurm: SlurmSettings,
    /// The file's `[progress] profiles`: profiles (each defined in the file) whose progress in
    /// the store the README's status block reports; never part of a task key.
    pub progress: Vec<String>,
}
