//! The claims scorecard (issue 5 item 5): one row per quantitative claim of the paper with its
//! paper-profile tolerance, the measured value ± error, and a status; the Markdown rendering of
//! `results/CLAIMS.md`; and `check`, the CI gate against the CI-profile tolerances.
//!
//! A claim without a measurement is "not measured", never passed. The status compares the
//! measured value (not value ± error) with the paper tolerance; the error is shown beside it.

use std::collections::BTreeMap;
use std::fmt;

use crate::sweep::Mode;

/// An allowed range for a measured number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// |x − center| ≤ half_width.
    Around { center: f64, half_width: f64 },
    /// lo ≤ x ≤ hi.
    Between { lo: f64, hi: f64 },
    /// x ≤ max.
    AtMost(f64),
    /// x ≥ min.
    AtLeast(f64),
}

impl Tolerance {
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite()
            && match *self {
                Tolerance::Around { center, half_width } => (x - center).abs() <= half_width,
                Tolerance::Between { lo, hi } => lo <= x && x <= hi,
                Tolerance::AtMost(m) => x <= m,
                Tolerance::AtLeast(m) => x >= m,
            }
    }
}

impl Tolerance {
    /// How far `x` is outside the range (> 0) or inside it (≤ 0), in units of its width
    /// (docs/claims.md, "Scope of single-family rows": the worst family maximizes it).
    pub fn shortfall(&self, x: f64) -> f64 {
        match *self {
            Tolerance::Around { center, half_width } => {
                ((x - center).abs() - half_width) / (2.0 * half_width)
            }
            Tolerance::Between { lo, hi } => (lo - x).max(x - hi) / (hi - lo),
            Tolerance::AtMost(m) => (x - m) / m.abs(),
            Tolerance::AtLeast(m) => (m - x) / m.abs(),
        }
    }
}

impl fmt::Display for Tolerance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Tolerance::Around { center, half_width } => {
                write!(f, "{} ± {}", sig(center), sig(half_width))
            }
            Tolerance::Between { lo, hi } => write!(f, "{} – {}", sig(lo), sig(hi)),
            Tolerance::AtMost(m) => write!(f, "≤ {}", sig(m)),
            Tolerance::AtLeast(m) => write!(f, "≥ {}", sig(m)),
        }
    }
}

/// Whether a row counts towards "N reproduced of M" (docs/claims.md, "Counted rows").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowKind {
    /// A claim of the paper, scored.
    Scored,
    /// A check on the pipeline, not a claim of the paper (shown, not counted).
    Consistency,
    /// An earlier definition kept beside its replacement (shown, not counted).
    Superseded,
    /// A later reading of a claim (another unit, scope or rule), adopted after the first
    /// registered reading was measured: shown beside it, never counted (issue 31).
    Alternative,
    /// A tolerance, reference or threshold chosen with its data already in the tables: shown as
    /// "set after the data", not counted (issue 31).
    AfterData,
}

impl RowKind {
    pub fn as_str(self) -> &'static str {
        match self {
            RowKind::Scored => "scored",
            RowKind::Consistency => "consistency",
            RowKind::Superseded => "superseded",
            RowKind::Alternative => "alternative",
            RowKind::AfterData => "set after the data",
        }
    }
}

/// A claim of the paper: `id` keys measurements and CI tolerances; `measure` says what number
/// is compared with the tolerance. Definitions: docs/claims.md (pre-registered).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClaimSpec {
    pub id: &'static str,
    pub claim: &'static str,
    pub reference: &'static str,
    pub paper_value: &'static str,
    pub measure: &'static str,
    pub tolerance: Tolerance,
    pub kind: RowKind,
}

const fn around(center: f64, half_width: f64) -> Tolerance {
    Tolerance::Around { center, half_width }
}

const fn between(lo: f64, hi: f64) -> Tolerance {
    Tolerance::Between { lo, hi }
}

const fn c(
    id: &'static str,
    claim: &'static str,
    reference: &'static str,
    paper_value: &'static str,
    measure: &'static str,
    tolerance: Tolerance,
) -> ClaimSpec {
    ClaimSpec {
        id,
        claim,
        reference,
        paper_value,
        measure,
        tolerance,
        kind: RowKind::Scored,
    }
}

const fn kind(spec: ClaimSpec, kind: RowKind) -> ClaimSpec {
    ClaimSpec { kind, ..spec }
}

const SUPERSEDED: RowKind = RowKind::Superseded;
const CONSISTENCY: RowKind = RowKind::Consistency;
const ALTERNATIVE: RowKind = RowKind::Alternative;
const AFTER_DATA: RowKind = RowKind::AfterData;

/// Every row of docs/claims.md, in its order, with its paper-profile tolerance.
pub const CLAIMS: &[ClaimSpec] = &[
    c(
        "g_kappa_bend",
        "G ∼ κ̃ (bend regime)",
        "Fig. 1a inset",
        "slope 1",
        "slope of ln G vs ln κ̃, bend branch (κ̃ ≤ κ̃×/10, ≥ 3 κ̃)",
        around(1.0, 0.05),
    ),
    c(
        "g_kappa_stretch",
        "G ∼ κ̃⁰ (stretch regime)",
        "Fig. 1a inset",
        "slope 0",
        "slope of ln G vs ln κ̃, stretch branch (κ̃ ≥ 10 κ̃×, ≥ 4 κ̃)",
        around(0.0, 0.1),
    ),
    kind(
        c(
            "g_kappa_stretch_v1",
            "G ∼ κ̃⁰ (stretch regime)",
            "Fig. 1a inset",
            "slope 0",
            "slope over κ̃ with G ≥ 0.8 max G (selects by G itself)",
            around(0.0, 0.1),
        ),
        SUPERSEDED,
    ),
    c(
        "sigma_gamma",
        "σ ∼ γ at small strain",
        "Fig. 3a",
        "slope 1",
        "slope of ln σ vs ln γ, γ ≤ min(1e-2, γ₀/3), smallest κ̃ > 0",
        around(1.0, 0.03),
    ),
    kind(
        c(
            "sigma_gamma_v1",
            "σ ∼ γ at small strain",
            "Fig. 3a",
            "slope 1",
            "slope over the G plateau (plateau of σ/γ selected)",
            around(1.0, 0.03),
        ),
        SUPERSEDED,
    ),
    c(
        "tau_gamma2",
        "−τ ∼ γ² at small strain",
        "Fig. 3a",
        "slope 2",
        "slope of ln(−τ) vs ln γ, window of sigma_gamma",
        around(2.0, 0.15),
    ),
    c(
        "zeta_lattice",
        "ζ = 1 for the 2D lattice",
        "Eqs. 5–6, Fig. 2",
        "1",
        "ζ of the collapse with L → L − L_r",
        around(1.0, 0.15),
    ),
    c(
        "l_r_lc",
        "L_r ≈ 2.94",
        "Sec. III, Fig. 2",
        "2.94",
        "L_r in units of l_c (the reading fixed first, docs/model.md)",
        around(2.94, 0.5),
    ),
    kind(
        c(
            "l_r",
            "L_r ≈ 2.94",
            "Sec. III, Fig. 2",
            "2.94",
            "L_r in lattice spacings ℓ₀ (second reading)",
            around(2.94, 0.5),
        ),
        ALTERNATIVE,
    ),
    c(
        "a_gamma_g_all",
        "γ_g = A (l_c/L)², A ≈ 1",
        "Eq. 11, Fig. 6a",
        "1",
        "A, γ_g = γ₀ (crossing) at the smallest κ̃, all architectures",
        between(0.5, 2.0),
    ),
    kind(
        c(
            "a_gamma_g",
            "γ_g = A (l_c/L)², A ≈ 1",
            "Eq. 11, Fig. 6a",
            "1",
            "A, 2D lattices only (second scope)",
            between(0.5, 2.0),
        ),
        ALTERNATIVE,
    ),
    c(
        "gamma_g_exponent_all",
        "γ_g ∼ (L/l_c)^−2",
        "Eq. 11, Fig. 6a",
        "−2",
        "free exponent of γ_g vs L/l_c, all architectures",
        around(-2.0, 0.3),
    ),
    kind(
        c(
            "gamma_g_exponent",
            "γ_g ∼ (L/l_c)^−2",
            "Eq. 11, Fig. 6a",
            "−2",
            "free exponent of γ_g vs L/l_c, 2D lattices only",
            around(-2.0, 0.3),
        ),
        ALTERNATIVE,
    ),
    c(
        "b_onset_all",
        "γ₀ = γ_g + B κ̃, B ≈ 28",
        "Eq. 13, Fig. 6b",
        "28",
        "B, γ₀ (crossing) ≤ 0.5, all architectures",
        around(28.0, 10.0),
    ),
    kind(
        c(
            "b_onset",
            "γ₀ = γ_g + B κ̃, B ≈ 28",
            "Eq. 13, Fig. 6b",
            "28",
            "B, 2D lattices only",
            around(28.0, 10.0),
        ),
        ALTERNATIVE,
    ),
    c(
        "gamma0_rigid",
        "γ₀ → 1 for rigid fibers",
        "Sec. IV A, Fig. 6b",
        "1",
        "γ₀ (crossing) at κ̃ = 0.1",
        between(0.6, 1.5),
    ),
    kind(
        c(
            "gamma0_rigid_v2",
            "γ₀ → 1 for rigid fibers",
            "Sec. IV A, Fig. 6b",
            "1",
            "γ₀ at κ̃ = 1, crossing else K = 2G (session-4 version)",
            between(0.6, 1.5),
        ),
        ALTERNATIVE,
    ),
    c(
        "onset_stress_kappa",
        "σ₀ ∝ κ̃",
        "Fig. 3a inset",
        "slope 1",
        "slope of ln σ₀ vs ln κ̃, σ₀ at γ₀ (K = 2G), bend branch",
        around(1.0, 0.15),
    ),
    c(
        "onset_stress_ratio",
        "σ₀ ≈ −τ₀",
        "Fig. 3a inset",
        "1",
        "median σ/(−τ) at γ₀ by K = 2G, bend branch",
        between(0.7, 1.4),
    ),
    kind(
        c(
            "onset_stress_ratio_v1",
            "σ₀ ≈ −τ₀",
            "Fig. 3a inset",
            "1",
            "median σ/(−τ) at γ₀ by the crossing (= 1 by construction)",
            between(0.7, 1.4),
        ),
        CONSISTENCY,
    ),
    c(
        "chi_l_exponent",
        "χ = (L/l_c)²",
        "Eq. 18, Fig. 8",
        "exponent 2",
        "exponent of χ vs L/l_c, χ over the window (γ₀, γ_c), smallest κ̃",
        around(2.0, 0.4),
    ),
    c(
        "chi_gamma0",
        "χ ∼ 1/γ₀",
        "Eq. 18, Fig. 8",
        "χ·γ₀ constant",
        "max/min of χ·γ₀ (K = 2G) over families",
        Tolerance::AtMost(2.0),
    ),
    c(
        "stiffening_relation",
        "K ≈ G + χ|τ| for γ₀ ≤ γ ≤ γ_c",
        "Eq. 17, Fig. 9a",
        "0",
        "median |K − G − χ|τ||/K over the window, χ = (L/l_c)² (Eq. 18)",
        Tolerance::AtMost(0.25),
    ),
    kind(
        c(
            "stiffening_relation_split",
            "K ≈ G + χ|τ| for γ₀ ≤ γ ≤ γ_c",
            "Eq. 17, Fig. 9a",
            "0",
            "same, χ fitted on the lower half of the window strains, scored on the upper half (out of sample)",
            Tolerance::AtMost(0.25),
        ),
        ALTERNATIVE,
    ),
    kind(
        c(
            "stiffening_relation_cv",
            "K ≈ G + χ|τ| for γ₀ ≤ γ ≤ γ_c",
            "Eq. 17, Fig. 9a",
            "0",
            "same, χ fitted on the odd-indexed window strains, scored on the even ones (interleaved: in effect in sample)",
            Tolerance::AtMost(0.25),
        ),
        SUPERSEDED,
    ),
    kind(
        c(
            "stiffening_relation_v1",
            "K ≈ G + χ|τ| for γ₀ ≤ γ ≤ γ_c",
            "Eq. 17, Fig. 9a",
            "0",
            "same, χ fitted on the points it is scored on (in-sample)",
            Tolerance::AtMost(0.25),
        ),
        SUPERSEDED,
    ),
    c(
        "stiffness_sigma_half",
        "K ∼ σ^{1/2} for γ ≫ γ_c",
        "Fig. 3b",
        "0.5",
        "exponent of K vs σ for γ ≥ 3γ_c",
        around(0.5, 0.1),
    ),
    c(
        "gamma_c_2d_3d",
        "equal γ_c for 2D and 3D lattices at z = 3.2",
        "Fig. 1c",
        "equal",
        "relative difference of the γ_c at the onset of extensive rigidity",
        Tolerance::AtMost(0.2),
    ),
    kind(
        c(
            "gamma_c_2d_3d_tension",
            "equal γ_c for 2D and 3D lattices at z = 3.2",
            "Fig. 1c",
            "equal",
            "relative difference of first-tension γ_c (the SOCP), shown beside the counted onset",
            Tolerance::AtMost(0.2),
        ),
        ALTERNATIVE,
    ),
    kind(
        c(
            "gamma_c_2d_3d_bracket",
            "equal γ_c for 2D and 3D lattices at z = 3.2",
            "Fig. 1c",
            "equal",
            "relative difference of the K ≥ 1e-4 G_aff bracket of the κ = 0 sweeps (the first registered reading)",
            Tolerance::AtMost(0.2),
        ),
        ALTERNATIVE,
    ),
    c(
        "gamma_c_2d_3d_111",
        "equal γ_c for 2D and 3D lattices at z = 3.2, the FCC sheared in a {111} plane",
        "Fig. 1c; issue 20",
        "equal",
        "relative difference of the γ_c at the onset of extensive rigidity",
        Tolerance::AtMost(0.2),
    ),
    kind(
        c(
            "gamma_c_2d_3d_111_tension",
            "equal γ_c for 2D and 3D lattices at z = 3.2, the FCC sheared in a {111} plane",
            "Fig. 1c; issue 20",
            "equal",
            "relative difference of first-tension γ_c (the SOCP), shown beside the counted onset",
            Tolerance::AtMost(0.2),
        ),
        ALTERNATIVE,
    ),
    kind(
        c(
            "gamma_c_2d_3d_111_bracket",
            "equal γ_c for 2D and 3D lattices at z = 3.2, the FCC sheared in a {111} plane",
            "Fig. 1c; issue 20",
            "equal",
            "relative difference of the K ≥ 1e-4 G_aff bracket of the κ = 0 sweeps (the first registered reading)",
            Tolerance::AtMost(0.2),
        ),
        ALTERNATIVE,
    ),
    kind(
        c(
            "size_step_gamma_c",
            "the compared families' γ_c converged in box size",
            "issue 20",
            "0",
            "max over families of the relative γ_c change one size step away",
            Tolerance::AtMost(0.2),
        ),
        CONSISTENCY,
    ),
    kind(
        c(
            "size_step_g",
            "the compared families' linear G converged in box size",
            "issue 20",
            "0",
            "max over families and κ̃ of the relative change of the mean G",
            Tolerance::AtMost(0.2),
        ),
        CONSISTENCY,
    ),
    c(
        "gamma_c_mikado_2d",
        "equal γ_c for Mikado and 2D lattice at z = 3.6",
        "Fig. 1b",
        "equal",
        "relative difference of the γ_c at the onset of extensive rigidity",
        Tolerance::AtMost(0.2),
    ),
    kind(
        c(
            "gamma_c_mikado_2d_tension",
            "equal γ_c for Mikado and 2D lattice at z = 3.6",
            "Fig. 1b",
            "equal",
            "relative difference of first-tension γ_c (the SOCP), shown beside the counted onset",
            Tolerance::AtMost(0.2),
        ),
        ALTERNATIVE,
    ),
    kind(
        c(
            "gamma_c_mikado_2d_bracket",
            "equal γ_c for Mikado and 2D lattice at z = 3.6",
            "Fig. 1b",
            "equal",
            "relative difference of the K ≥ 1e-4 G_aff bracket of the κ = 0 sweeps (the first registered reading)",
            Tolerance::AtMost(0.2),
        ),
        ALTERNATIVE,
    ),
    c(
        "excess_peak_gamma_c",
        "⟨excess length⟩/γ² peaks at γ_c",
        "Sec. IV B, Fig. 5a",
        "peak at γ_c",
        "|γ_peak − γ_c|/mean",
        Tolerance::AtMost(0.1),
    ),
    kind(
        c(
            "g_collapse_2d_3d",
            "G/ρ̃ vs κ/(μl_c²) collapses for 2D and 3D lattices at z = 3.2",
            "Fig. 1c inset",
            "1",
            "ratio of bend-branch prefactors G l_c²/(ρ̃κ), 2D/3D",
            between(0.7, 1.4),
        ),
        AFTER_DATA,
    ),
    kind(
        c(
            "free_normal",
            "K stays at G below γ_c with free normal boundaries",
            "Fig. 9b",
            "K ≈ G",
            "max |ln(K/G)| for γ < γ_c (K/G in [0.5, 2])",
            Tolerance::AtMost(std::f64::consts::LN_2),
        ),
        AFTER_DATA,
    ),
    kind(
        c(
            "free_normal_v1",
            "K stays at G below γ_c with free normal boundaries",
            "Fig. 9b",
            "K ≈ G",
            "max K/G for γ < γ_c (one-sided)",
            Tolerance::AtMost(2.0),
        ),
        SUPERSEDED,
    ),
    kind(
        c(
            "softening_dip",
            "softening dip at z = 3.8",
            "Fig. 10",
            "K dips below G",
            "1 − min K/K(γ_min) before K exceeds 2K(γ_min)",
            Tolerance::AtLeast(0.01),
        ),
        AFTER_DATA,
    ),
    c(
        "softening_absent_z32",
        "no softening dip at z = 3.2",
        "Fig. 10 caption",
        "no dip",
        "1 − min K/K(γ_min) before K exceeds 2K(γ_min)",
        Tolerance::AtMost(0.005),
    ),
    kind(
        c(
            "softening_undulated",
            "no softening with undulations (z = 3.8)",
            "Fig. 10",
            "no dip",
            "1 − min K/K(γ_min) before K exceeds 2K(γ_min)",
            Tolerance::AtMost(0.005),
        ),
        AFTER_DATA,
    ),
    kind(
        c(
            "softening_undulated_v1",
            "no softening with undulations (z = 3.8)",
            "Fig. 10",
            "no dip",
            "1 − min K/G, G = median of the first three K (a rising curve reads as a dip)",
            Tolerance::AtMost(0.005),
        ),
        SUPERSEDED,
    ),
    c(
        "u_s_kappa",
        "U_s ∼ κ̃² in the linear regime (floppy networks)",
        "Eq. 14, Fig. 5c inset",
        "slope 2",
        "slope of ln U_s vs ln κ̃ at the smallest strain, bend branch",
        around(2.0, 0.3),
    ),
    kind(
        c(
            "u_b_kappa",
            "U_b ∼ κ̃ in the linear regime (floppy networks)",
            "Eq. 15, Fig. 5c inset",
            "slope 1",
            "slope of ln U_b vs ln κ̃ at the smallest strain, bend branch (follows from G ∝ κ̃ there)",
            around(1.0, 0.1),
        ),
        CONSISTENCY,
    ),
    c(
        "zeta_mikado",
        "ζ ≈ 2/5 for Mikado",
        "Sec. III",
        "0.4",
        "ζ of the Mikado collapse (L_r = 0), bend branch",
        around(0.4, 0.15),
    ),
];

/// What a single-family claim is measured on, declared per profile in
/// `[profile.<p>.claims.families]` (claim id = "set" or "set/protocol").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FamilyKind {
    /// The linear responses at γ = 0 of one network set: "set".
    Linear,
    /// One sweep protocol of a set, whose boundary mode must be `mode`: "set/protocol".
    Sweep { mode: Mode },
}

/// The family kind of a single-family claim; `None` for claims across families. A row and
/// the superseded row beside it (`*_v1`, `*_v2`) are measured on the same declared family.
pub fn family_kind(id: &str) -> Option<FamilyKind> {
    let fixed = Some(FamilyKind::Sweep { mode: Mode::Fixed });
    match id {
        "g_kappa_bend" | "g_kappa_stretch" => Some(FamilyKind::Linear),
        "sigma_gamma"
        | "tau_gamma2"
        | "gamma0_rigid"
        | "onset_stress_kappa"
        | "onset_stress_ratio"
        | "stiffness_sigma_half"
        | "softening_dip"
        | "softening_absent_z32"
        | "u_b_kappa"
        | "u_s_kappa"
        | "excess_peak_gamma_c" => fixed,
        "free_normal" => Some(FamilyKind::Sweep { mode: Mode::Free }),
        "softening_undulated" => Some(FamilyKind::Sweep {
            mode: Mode::Prestrain,
        }),
        _ => None,
    }
}

/// The declared claim whose family a superseded or second-reading row uses, if any.
pub fn family_of(id: &str) -> &str {
    match id {
        "g_kappa_stretch_v1" => "g_kappa_stretch",
        "sigma_gamma_v1" => "sigma_gamma",
        "gamma0_rigid_v2" => "gamma0_rigid",
        "onset_stress_ratio_v1" => "onset_stress_ratio",
        "free_normal_v1" => "free_normal",
        "softening_undulated_v1" => "softening_undulated",
        other => other,
    }
}

/// The spec of claim `id`.
pub fn spec(id: &str) -> Option<&'static ClaimSpec> {
    CLAIMS.iter().find(|s| s.id == id)
}

/// A measured number for a claim.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    pub value: f64,
    /// One standard error (bootstrap over realizations where available).
    pub error: f64,
    pub note: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Reproduced,
    NotReproduced,
    NotMeasured,
    /// Reads a set whose fibers exceed half its box (docs/claims.md, "Boxes too small").
    BoxTooSmall,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::NotReproduced => "not reproduced",
            Status::NotMeasured => "not measured",
            Status::BoxTooSmall => "box too small",
        }
    }
}

/// One row of `results/claims.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimRow {
    pub id: &'static str,
    pub kind: RowKind,
    pub claim: &'static str,
    pub reference: &'static str,
    pub paper_value: &'static str,
    pub measured: Option<f64>,
    pub error: Option<f64>,
    pub tolerance: String,
    pub ci_tolerance: String,
    pub status: Status,
    pub profile: String,
    pub note: String,
    /// For a claim not reproduced: what is known to cause it (finite size, conventions…), or empty.
    pub why: String,
    /// The family a row is scored on, or "across families" (`scorecard::scope`).
    pub scope: String,
    /// The row's rule on every other family of its kind, never counted (`scorecard::scope`).
    pub across_families: String,
}

/// The scorecard: every claim of `CLAIMS`, in order. `measured` and `ci` are keyed by claim id;
/// a non-finite measured value counts as not measured.
pub fn scorecard(
    measured: &BTreeMap<String, Measurement>,
    ci: &BTreeMap<String, Tolerance>,
    profile: &str,
) -> Vec<ClaimRow> {
    CLAIMS
        .iter()
        .map(|s| {
            let m = measured.get(s.id).filter(|m| m.value.is_finite());
            let status = match m {
                None => Status::NotMeasured,
                Some(m) if s.tolerance.contains(m.value) => Status::Reproduced,
                Some(_) => Status::NotReproduced,
            };
            let note = match m {
                Some(m) if m.note.is_empty() => s.measure.to_string(),
                Some(m) => format!("{}; {}", s.measure, m.note),
                None => measured.get(s.id).map_or(String::new(), |m| m.note.clone()),
            };
            ClaimRow {
                id: s.id,
                kind: s.kind,
                claim: s.claim,
                reference: s.reference,
                paper_value: s.paper_value,
                measured: m.map(|m| m.value),
                error: m.map(|m| m.error).filter(|e| e.is_finite()),
                tolerance: s.tolerance.to_string(),
                ci_tolerance: ci.get(s.id).map_or("—".to_string(), |t| t.to_string()),
                status,
                profile: profile.to_string(),
                note,
                why: String::new(),
                scope: String::new(),
                across_families: String::new(),
            }
        })
        .collect()
}

/// A claim that fails the CI gate, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct CiFailure {
    pub id: String,
    pub reason: String,
}

/// The CI gate: every claim with a CI tolerance must be measured and inside it. A CI tolerance
/// for an unknown claim id is itself a failure (a typo must not switch a check off).
pub fn check(
    measured: &BTreeMap<String, Measurement>,
    ci: &BTreeMap<String, Tolerance>,
) -> Vec<CiFailure> {
    ci.iter()
        .filter_map(|(id, tol)| {
            let fail = |reason: String| {
                Some(CiFailure {
                    id: id.clone(),
                    reason,
                })
            };
            if spec(id).is_none() {
                return fail("unknown claim id".to_string());
            }
            match measured.get(id).filter(|m| m.value.is_finite()) {
                None => fail("not measured".to_string()),
                Some(m) if !tol.contains(m.value) => fail(format!(
                    "measured {} outside the CI tolerance {}",
                    sig(m.value),
                    tol
                )),
                Some(_) => None,
            }
        })
        .collect()
}

/// `results/CLAIMS.md`: a summary line (scored rows only) and one table row per claim.
pub fn render_markdown(rows: &[ClaimRow]) -> String {
    let scored: Vec<&ClaimRow> = rows.iter().filter(|r| r.kind == RowKind::Scored).collect();
    let count = |s: Status| scored.iter().filter(|r| r.status == s).count();
    let profile = rows.first().map_or("", |r| r.profile.as_str());
    let mut out = format!(
        "# Claims scorecard ({profile} profile)\n\nLicup, Sharma & MacKintosh, PRE 93, 012407 (2016). \
         {} reproduced, {} not reproduced, {} not measured, {} box too small, of {} claims of \
         the paper (one \
         counted row each, its first registered reading). Definitions: docs/claims.md \
         (pre-registered); alternative readings, rows set after the data, superseded and \
         consistency rows are shown but not counted. Errors: one standard error over ≥ 5 \
         realizations, else none.\n\n\
         | id | row | claim | reference | paper | measured | tolerance (paper) | CI tolerance | status | scope | note | why not reproduced (its numbers computed from this run's tables) | the same rule on every family of its kind (not counted) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        count(Status::Reproduced),
        count(Status::NotReproduced),
        count(Status::NotMeasured),
        count(Status::BoxTooSmall),
        scored.len()
    );
    for r in rows {
        let measured = match (r.measured, r.error) {
            (Some(v), Some(e)) => format!("{} ± {}", sig(v), sig(e)),
            (Some(v), None) => sig(v),
            (None, _) => "—".to_string(),
        };
        let cells = [
            r.id,
            r.kind.as_str(),
            r.claim,
            r.reference,
            r.paper_value,
            &measured,
            &r.tolerance,
            &r.ci_tolerance,
            r.status.as_str(),
            &r.scope,
            &r.note,
            &r.why,
            &r.across_families,
        ];
        let escaped: Vec<String> = cells
            .iter()
            .map(|c| c.replace('|', "\\|").replace('\n', " "))
            .collect();
        out.push_str(&format!("| {} |\n", escaped.join(" | ")));
    }
    out
}

/// A number with three significant digits, without trailing noise.
pub fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if (-3..4).contains(&mag) {
        let decimals = (2 - mag).max(0) as usize;
        format!("{:.*}", decimals, x)
    } else {
        format!("{:.2e}", x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(v: f64) -> Measurement {
        Measurement {
            value: v,
            error: 0.01,
            note: String::new(),
        }
    }

    #[test]
    fn shortfall_is_positive_outside_and_scaled_by_the_width() {
        let a = around(1.0, 0.1);
        assert!((a.shortfall(1.3) - 1.0).abs() < 1e-12);
        assert!(a.shortfall(1.05) < 0.0 && a.shortfall(1.05) > a.shortfall(1.0));
        let b = between(0.5, 2.0);
        assert!((b.shortfall(0.2) - 0.2).abs() < 1e-12);
        assert!((b.shortfall(2.3) - 0.2).abs() < 1e-12);
        assert!(b.shortfall(1.0) < 0.0);
        assert!((Tolerance::AtMost(0.2).shortfall(0.3) - 0.5).abs() < 1e-12);
        assert!((Tolerance::AtLeast(0.01).shortfall(0.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn statuses_follow_the_paper_tolerances() {
        let measured = BTreeMap::from([
            ("sigma_gamma".to_string(), m(1.01)),
            ("b_onset".to_string(), m(45.0)),
            ("tau_gamma2".to_string(), m(f64::NAN)),
        ]);
        let rows = scorecard(&measured, &BTreeMap::new(), "ci");
        assert_eq!(rows.len(), CLAIMS.len());
        let st = |id: &str| rows.iter().find(|r| r.id == id).unwrap().status;
        assert_eq!(st("sigma_gamma"), Status::Reproduced);
        assert_eq!(st("b_onset"), Status::NotReproduced);
        assert_eq!(
            st("tau_gamma2"),
            Status::NotMeasured,
            "NaN is not a measurement"
        );
        assert_eq!(st("zeta_mikado"), Status::NotMeasured);
    }

    #[test]
    fn ci_gate_fails_on_out_of_range_missing_and_unknown() {
        let measured = BTreeMap::from([
            ("sigma_gamma".to_string(), m(1.01)),
            ("zeta_lattice".to_string(), m(1.6)),
        ]);
        let ci = BTreeMap::from([
            ("sigma_gamma".to_string(), around(1.0, 0.05)),
            ("zeta_lattice".to_string(), around(1.0, 0.4)),
            ("l_r".to_string(), around(2.94, 1.0)),
            ("no_such_claim".to_string(), Tolerance::AtMost(1.0)),
        ]);
        let fails: Vec<String> = check(&measured, &ci).into_iter().map(|f| f.id).collect();
        assert_eq!(fails, ["l_r", "no_such_claim", "zeta_lattice"]);
        assert!(
            check(
                &measured,
                &BTreeMap::from([("sigma_gamma".to_string(), around(1.0, 0.05))])
            )
            .is_empty()
        );
    }

    #[test]
    fn markdown_has_a_row_per_claim_and_counts() {
        let rows = scorecard(
            &BTreeMap::from([("sigma_gamma".to_string(), m(1.0))]),
            &BTreeMap::new(),
            "paper",
        );
        let md = render_markdown(&rows);
        let scored = CLAIMS.iter().filter(|c| c.kind == RowKind::Scored).count();
        assert!(md.contains(&format!(
            "1 reproduced, 0 not reproduced, {} not measured, 0 box too small, of {scored} claims \
             of the paper",
            scored - 1
        )));
        assert_eq!(
            md.lines().filter(|l| l.starts_with("| ")).count(),
            CLAIMS.len() + 1
        );
        assert!(md.contains(
            "| sigma_gamma | scored | σ ∼ γ at small strain | Fig. 3a | slope 1 | 1.00 ± 0.0100 | 1.00 ± 0.0300 |"
        ));
    }

    /// One counted row per claim of the paper (issue 31): the second readings adopted after the
    /// first failed, and the rows whose tolerance was set with the data in view, are not counted.
    #[test]
    fn every_paper_claim_is_counted_once_on_its_first_reading() {
        let mut counted: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
        for c in CLAIMS.iter().filter(|c| c.kind == RowKind::Scored) {
            counted.entry(c.claim).or_default().push(c.id);
        }
        for (claim, ids) in &counted {
            assert_eq!(ids.len(), 1, "{claim} is counted by {ids:?}");
        }
        for id in [
            "l_r",
            "a_gamma_g",
            "gamma_g_exponent",
            "b_onset",
            "gamma0_rigid_v2",
            "stiffening_relation_split",
        ] {
            assert_eq!(spec(id).unwrap().kind, RowKind::Alternative, "{id}");
        }
        assert_eq!(
            spec("stiffening_relation_cv").unwrap().kind,
            RowKind::Superseded
        );
        for id in [
            "free_normal",
            "softening_dip",
            "softening_undulated",
            "g_collapse_2d_3d",
        ] {
            assert_eq!(spec(id).unwrap().kind, RowKind::AfterData, "{id}");
        }
    }

    /// The old headline counted a reproduced second reading beside its failed first one; the
    /// new one counts the claim once, on the first.
    #[test]
    fn a_reproduced_alternative_does_not_raise_the_count() {
        let measured = BTreeMap::from([
            ("l_r_lc".to_string(), m(1.98)),
            ("l_r".to_string(), m(2.91)),
        ]);
        let rows = scorecard(&measured, &BTreeMap::new(), "paper");
        let md = render_markdown(&rows);
        assert!(md.starts_with("# Claims scorecard (paper profile)"));
        assert!(
            md.contains("0 reproduced, 1 not reproduced,"),
            "{}",
            &md[..400]
        );
        let alt = rows.iter().find(|r| r.id == "l_r").unwrap();
        assert_eq!(alt.status, Status::Reproduced);
        assert_eq!(alt.kind, RowKind::Alternative);
    }

    #[test]
    fn tolerances_and_ids() {
        assert!(
            Tolerance::Between { lo: 0.5, hi: 2.0 }.contains(2.0)
                && !Tolerance::AtLeast(0.01).contains(f64::NAN)
        );
        let mut ids: Vec<&str> = CLAIMS.iter().map(|s| s.id).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), CLAIMS.len(), "claim ids are unique");
        assert_eq!(
            family_kind("free_normal"),
            Some(FamilyKind::Sweep { mode: Mode::Free })
        );
        assert_eq!(family_kind("chi_gamma0"), None);
        assert_eq!(sig(28.04), "28.0");
        assert_eq!(sig(1.234e-5), "1.23e-5");
    }
}
