//! The tidy tables' columns (docs/tables.md): one constant per column name, used by the writers
//! (stages, `sweep::row`), the readers (`analysis::frames`) and the figures (`plot`), and the
//! column list of each table in written order. A renamed column is then a compile error, not a
//! NaN in a figure; `tests` below hold these lists to docs/tables.md.

/// Column names (the stored name is the string; the Rust name is the quantity's).
pub mod col {
    pub const SET: &str = "set";
    pub const NETWORK: &str = "network";
    pub const ARCH: &str = "arch";
    pub const SIZE: &str = "size";
    pub const REALIZATION: &str = "realization";
    pub const SEED: &str = "seed";
    /// The generation target's name (p | z | l_over_lc | density) and value.
    pub const TARGET: &str = "target";
    pub const TARGET_VALUE: &str = "target_value";
    /// The dilution p (lattices) or rod number nL² (Mikado) that met the target.
    pub const P_USED: &str = "p_used";
    pub const P: &str = "p";
    pub const DENSITY: &str = "density";
    pub const N_NODES: &str = "n_nodes";
    pub const N_CROSSLINKS: &str = "n_crosslinks";
    pub const N_PHANTOMS: &str = "n_phantoms";
    pub const N_MIDPOINTS: &str = "n_midpoints";
    pub const N_SEGMENTS: &str = "n_segments";
    pub const N_HINGES: &str = "n_hinges";
    pub const N_FIBERS: &str = "n_fibers";
    pub const Z: &str = "z";
    pub const FIBER_LENGTH: &str = "fiber_length";
    /// l_c, the mean distance between cross-links along a fiber (docs/model.md).
    pub const L_C: &str = "l_c";
    /// L/l_c.
    pub const L_OVER_LC: &str = "l_over_lc";
    pub const RHO: &str = "rho";
    /// ρ̃, the dimensionless line density (docs/model.md).
    pub const RHO_TILDE: &str = "rho_tilde";
    /// G_aff, the affine modulus.
    pub const G_AFF: &str = "g_aff";
    /// κ̃ = κ/(μ ℓ₀²) on lattices, κ/(μ L²) on Mikado (Eq. 2).
    pub const KAPPA_TILDE: &str = "kappa_tilde";
    /// κ, the bending rigidity (from κ̃ by `Arch::kappa`).
    pub const KAPPA: &str = "kappa";
    /// G, the linear shear modulus.
    pub const G: &str = "g";
    pub const STATUS: &str = "status";
    pub const MODE: &str = "mode";
    pub const EPS0: &str = "eps0";
    pub const DIRECTION: &str = "direction";
    pub const STEP: &str = "step";
    /// γ, the shear strain.
    pub const GAMMA: &str = "gamma";
    pub const EPS: &str = "eps";
    pub const ENERGY_DENSITY: &str = "energy_density";
    pub const U_STRETCH: &str = "u_stretch";
    pub const U_BEND: &str = "u_bend";
    /// σ, the shear stress.
    pub const SIGMA: &str = "sigma";
    /// τ, the normal stress (< 0 pulls the boundaries together).
    pub const TAU: &str = "tau";
    /// K = dσ/dγ, the differential shear modulus (paper Sec. II; stored as `stiffness`, never `k`).
    pub const STIFFNESS: &str = "stiffness";
    /// K by finite differences of σ along the sweep.
    pub const STIFFNESS_FD: &str = "stiffness_fd";
    pub const EXCESS_LENGTH: &str = "excess_length";
    pub const RESIDUAL: &str = "residual";
    pub const ITERATIONS: &str = "iterations";
    pub const GRAD_EVALS: &str = "grad_evals";
    pub const LINEAR_SOLVES: &str = "linear_solves";
    pub const WALL_TIME_S: &str = "wall_time_s";
    pub const N: &str = "n";
    pub const RESOLVED: &str = "resolved";
    pub const INSERTED: &str = "inserted";
    pub const SIGMA_SEM: &str = "sigma_sem";
    pub const TAU_SEM: &str = "tau_sem";
    /// standard error of K over realizations.
    pub const STIFFNESS_SEM: &str = "stiffness_sem";
    pub const BEND_FRACTION: &str = "bend_fraction";
    pub const EXCESS_LENGTH_SEM: &str = "excess_length_sem";
    pub const GAMMA_0_RULE: &str = "gamma_0_rule";
    /// γ₀, the onset of stiffening (Eq. 13).
    pub const GAMMA_0: &str = "gamma_0";
    pub const SIGMA_0: &str = "sigma_0";
    pub const TAU_0: &str = "tau_0";
    /// K at γ₀.
    pub const STIFFNESS_0: &str = "stiffness_0";
    pub const GAMMA_0_CROSSING: &str = "gamma_0_crossing";
    pub const SIGMA_0_CROSSING: &str = "sigma_0_crossing";
    pub const TAU_0_CROSSING: &str = "tau_0_crossing";
    pub const GAMMA_0_K2G: &str = "gamma_0_k2g";
    pub const SIGMA_0_K2G: &str = "sigma_0_k2g";
    pub const TAU_0_K2G: &str = "tau_0_k2g";
    /// K at γ₀ by the K = 2G rule.
    pub const STIFFNESS_0_K2G: &str = "stiffness_0_k2g";
    /// γ_c, the critical strain (the registered reading, docs/model.md "Two readings of γ_c").
    pub const GAMMA_C: &str = "gamma_c";
    pub const GAMMA_C_ERR: &str = "gamma_c_err";
    pub const GAMMA_C_ALT: &str = "gamma_c_alt";
    pub const RESOLVED_TO: &str = "resolved_to";
    /// χ of Eq. 17.
    pub const CHI: &str = "chi";
    pub const ALPHA: &str = "alpha";
    /// exponent of K vs σ for γ ≥ 3 γ_c.
    pub const STIFFNESS_SIGMA_EXPONENT: &str = "stiffness_sigma_exponent";
    pub const U_B_LINEAR: &str = "u_b_linear";
    pub const U_S_LINEAR: &str = "u_s_linear";
    pub const GAMMA_C_SWEEPS: &str = "gamma_c_sweeps";
    /// γ_c readings (docs/model.md, "Two readings of γ_c"): first tension (the SOCP), the onset
    /// of extensive rigidity at the counted fraction and at 1% and 3% of G_aff, the K bracket.
    pub const GAMMA_C_TENSION: &str = "gamma_c_tension";
    pub const GAMMA_C_RIGID: &str = "gamma_c_rigid";
    pub const GAMMA_C_RIGID_LOWER: &str = "gamma_c_rigid_lower";
    pub const GAMMA_C_RIGID_UPPER: &str = "gamma_c_rigid_upper";
    pub const GAMMA_C_RIGID_F1PCT: &str = "gamma_c_rigid_f1pct";
    pub const GAMMA_C_RIGID_F3PCT: &str = "gamma_c_rigid_f3pct";
    /// The onset at the K bracket's threshold, K ≥ 1e-4 G_aff, found by the cone program.
    pub const GAMMA_C_K_THRESHOLD: &str = "gamma_c_k_threshold";
    pub const GAMMA_C_BRACKET: &str = "gamma_c_bracket";
    pub const GAMMA_C_TENSION_ERR: &str = "gamma_c_tension_err";
    pub const GAMMA_C_BRACKET_ERR: &str = "gamma_c_bracket_err";
    /// Rigidity tasks whose registered γ_c resolved.
    pub const GAMMA_C_TASKS: &str = "gamma_c_tasks";
    pub const GAP_ABS: &str = "gap_abs";
    pub const GAP_REL: &str = "gap_rel";
    pub const N_CABLES: &str = "n_cables";
    pub const N_TAUT_CABLES: &str = "n_taut_cables";
    pub const N_TAUT_SEGMENTS: &str = "n_taut_segments";
    pub const BACKBONE_FIBERS: &str = "backbone_fibers";
    pub const FORCE_RESIDUAL: &str = "force_residual";
    pub const ONSET_SOLVES: &str = "onset_solves";
    pub const ONSET_AMBIGUOUS: &str = "onset_ambiguous";
    pub const ONSET_GAP_REL: &str = "onset_gap_rel";
    pub const SEGMENT: &str = "segment";
    pub const FIBER: &str = "fiber";
    pub const TENSION: &str = "tension";
    pub const GAMMA_C_NOTE: &str = "gamma_c_note";
    pub const WINDOW_POINTS: &str = "window_points";
    pub const QUANTITY: &str = "quantity";
    pub const SCOPE: &str = "scope";
    pub const VALUE: &str = "value";
    pub const STDERR: &str = "stderr";
    pub const CI_LOW: &str = "ci_low";
    pub const CI_HIGH: &str = "ci_high";
    pub const METHOD: &str = "method";
    pub const ID: &str = "id";
    pub const ROW: &str = "row";
    pub const CLAIM: &str = "claim";
    pub const REFERENCE: &str = "reference";
    pub const PAPER_VALUE: &str = "paper_value";
    pub const MEASURED: &str = "measured";
    pub const ERROR: &str = "error";
    pub const TOLERANCE: &str = "tolerance";
    pub const CI_TOLERANCE: &str = "ci_tolerance";
    pub const PROFILE: &str = "profile";
    pub const NOTE: &str = "note";
    pub const CI_PASS: &str = "ci_pass";
    pub const WHY: &str = "why";
    /// claims: the family a row is scored on, and its rule on every family of its kind.
    pub const ACROSS_FAMILIES: &str = "across_families";
    /// speed_vs_error: `case` (a network set × κ̃) or `scaling` (a size series).
    pub const SERIES: &str = "series";
    pub const SOLVER: &str = "solver";
    pub const TOL: &str = "tol";
    pub const PER_DECADE: &str = "per_decade";
    pub const REFINE: &str = "refine";
    pub const REPEAT: &str = "repeat";
    pub const IS_REFERENCE: &str = "is_reference";
    pub const IS_DEFAULT: &str = "is_default";
    /// wall_time_s over the default setting's in the same repeat of the same task.
    pub const WALL_TIME_RATIO: &str = "wall_time_ratio";
    pub const STEPS: &str = "steps";
    pub const N_UNCONVERGED: &str = "n_unconverged";
    pub const COST_PER_STEP_S: &str = "cost_per_step_s";
    /// Relative errors against the reference setting: max and median over shared strains.
    pub const ERR_SIGMA_MAX: &str = "err_sigma_max";
    pub const ERR_SIGMA_MEDIAN: &str = "err_sigma_median";
    pub const ERR_TAU_MAX: &str = "err_tau_max";
    pub const ERR_TAU_MEDIAN: &str = "err_tau_median";
    pub const ERR_STIFFNESS_MAX: &str = "err_stiffness_max";
    pub const ERR_STIFFNESS_MEDIAN: &str = "err_stiffness_median";
    /// Relative errors of the extracted G, γ₀, γ_c, χ against the reference's.
    pub const ERR_G: &str = "err_g";
    pub const ERR_GAMMA_0: &str = "err_gamma_0";
    pub const ERR_GAMMA_C: &str = "err_gamma_c";
    pub const ERR_CHI: &str = "err_chi";
    /// Slope of ln cost_per_step_s vs ln n_nodes over a scaling series, and its standard error.
    pub const SCALING_EXPONENT: &str = "scaling_exponent";
    pub const SCALING_EXPONENT_SE: &str = "scaling_exponent_se";
}

use col::*;

/// results/networks.parquet: one row per network.
pub const NETWORKS: &[&str] = &[
    SET,
    NETWORK,
    ARCH,
    SIZE,
    REALIZATION,
    SEED,
    TARGET,
    TARGET_VALUE,
    P_USED,
    P,
    DENSITY,
    N_NODES,
    N_CROSSLINKS,
    N_PHANTOMS,
    N_MIDPOINTS,
    N_SEGMENTS,
    N_HINGES,
    N_FIBERS,
    Z,
    FIBER_LENGTH,
    L_C,
    L_OVER_LC,
    RHO,
    RHO_TILDE,
    G_AFF,
];

/// results/linear.parquet: one row per network × κ̃ (G at γ = 0).
pub const LINEAR: &[&str] = &[
    SET,
    NETWORK,
    ARCH,
    REALIZATION,
    KAPPA_TILDE,
    KAPPA,
    G,
    G_AFF,
    RHO_TILDE,
    L_C,
    L_OVER_LC,
    Z,
    STATUS,
];

/// results/rigidity.parquet: one row per network × direction (κ = 0 by the cone program).
pub const RIGIDITY: &[&str] = &[
    SET,
    NETWORK,
    ARCH,
    REALIZATION,
    DIRECTION,
    Z,
    G_AFF,
    STATUS,
    GAMMA_C_TENSION,
    GAP_ABS,
    GAP_REL,
    ITERATIONS,
    N_CABLES,
    N_TAUT_CABLES,
    N_TAUT_SEGMENTS,
    BACKBONE_FIBERS,
    N_FIBERS,
    FORCE_RESIDUAL,
    GAMMA_C_RIGID,
    GAMMA_C_RIGID_LOWER,
    GAMMA_C_RIGID_UPPER,
    GAMMA_C_RIGID_F1PCT,
    GAMMA_C_RIGID_F3PCT,
    GAMMA_C_K_THRESHOLD,
    ONSET_SOLVES,
    ONSET_AMBIGUOUS,
    ONSET_GAP_REL,
    NOTE,
];

/// results/sweeps.parquet: one row per strain step (`inserted` only where recorded refinement ran;
/// the per-step `wall_time_s` goes to each sweep task's `timing.parquet`, not to the table).
pub const SWEEPS: &[&str] = &[
    SET,
    NETWORK,
    ARCH,
    REALIZATION,
    Z,
    L_OVER_LC,
    L_C,
    RHO_TILDE,
    G_AFF,
    KAPPA_TILDE,
    KAPPA,
    MODE,
    EPS0,
    DIRECTION,
    STEP,
    GAMMA,
    EPS,
    ENERGY_DENSITY,
    U_STRETCH,
    U_BEND,
    SIGMA,
    TAU,
    STIFFNESS,
    STIFFNESS_FD,
    EXCESS_LENGTH,
    STATUS,
    RESIDUAL,
    ITERATIONS,
    GRAD_EVALS,
    LINEAR_SOLVES,
];

/// results/curves.parquet: ensemble curves.
pub const CURVES: &[&str] = &[
    SET,
    ARCH,
    KAPPA_TILDE,
    MODE,
    GAMMA,
    N,
    RESOLVED,
    INSERTED,
    SIGMA,
    SIGMA_SEM,
    TAU,
    TAU_SEM,
    STIFFNESS,
    STIFFNESS_SEM,
    U_STRETCH,
    U_BEND,
    BEND_FRACTION,
    EXCESS_LENGTH,
    EXCESS_LENGTH_SEM,
];

/// results/observables.parquet: per set × κ̃ × mode × realization.
pub const OBSERVABLES: &[&str] = &[
    SET,
    ARCH,
    KAPPA_TILDE,
    MODE,
    REALIZATION,
    Z,
    L_OVER_LC,
    L_C,
    RHO_TILDE,
    G,
    G_AFF,
    GAMMA_0_RULE,
    GAMMA_0,
    SIGMA_0,
    TAU_0,
    STIFFNESS_0,
    GAMMA_0_CROSSING,
    SIGMA_0_CROSSING,
    TAU_0_CROSSING,
    GAMMA_0_K2G,
    SIGMA_0_K2G,
    TAU_0_K2G,
    STIFFNESS_0_K2G,
    GAMMA_C,
    GAMMA_C_ERR,
    GAMMA_C_ALT,
    GAMMA_C_TENSION,
    GAMMA_C_TENSION_ERR,
    GAMMA_C_BRACKET,
    GAMMA_C_BRACKET_ERR,
    RESOLVED_TO,
    CHI,
    ALPHA,
    STIFFNESS_SIGMA_EXPONENT,
    U_B_LINEAR,
    U_S_LINEAR,
    GAMMA_C_SWEEPS,
    GAMMA_C_TASKS,
    GAMMA_C_NOTE,
    WINDOW_POINTS,
];

/// results/fits.parquet and fits_global.parquet.
pub const FITS: &[&str] = &[QUANTITY, SCOPE, VALUE, STDERR, CI_LOW, CI_HIGH, N, METHOD];

/// results/claims.parquet.
pub const CLAIMS: &[&str] = &[
    ID,
    ROW,
    CLAIM,
    REFERENCE,
    PAPER_VALUE,
    MEASURED,
    ERROR,
    TOLERANCE,
    CI_TOLERANCE,
    STATUS,
    PROFILE,
    NOTE,
    WHY,
    SCOPE,
    ACROSS_FAMILIES,
    CI_PASS,
];

/// The error columns of speed_vs_error, in written order.
pub const SPEED_ERRORS: [&str; 10] = [
    ERR_SIGMA_MAX,
    ERR_SIGMA_MEDIAN,
    ERR_TAU_MAX,
    ERR_TAU_MEDIAN,
    ERR_STIFFNESS_MAX,
    ERR_STIFFNESS_MEDIAN,
    ERR_G,
    ERR_GAMMA_0,
    ERR_GAMMA_C,
    ERR_CHI,
];

/// speed_vs_error's first columns: a bench row's setting and costs.
pub const SPEED_COSTS: &[&str] = &[
    SERIES,
    SET,
    ARCH,
    N_NODES,
    KAPPA_TILDE,
    SOLVER,
    TOL,
    PER_DECADE,
    REFINE,
    REPEAT,
    IS_REFERENCE,
    IS_DEFAULT,
    NOTE,
    WALL_TIME_RATIO,
    WALL_TIME_S,
    ITERATIONS,
    GRAD_EVALS,
    LINEAR_SOLVES,
    STEPS,
    N_UNCONVERGED,
    COST_PER_STEP_S,
];

/// results/speed_vs_error.parquet: every column in written order.
pub fn speed_vs_error() -> Vec<&'static str> {
    let scaling = [SCALING_EXPONENT, SCALING_EXPONENT_SE];
    [SPEED_COSTS, &SPEED_ERRORS, &scaling].concat()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The column list of `## results/<table>.parquet` in docs/tables.md (optional `[, c]` kept).
    fn documented(table: &str) -> Vec<String> {
        let doc = include_str!("../../docs/tables.md");
        let head = format!("## results/{table}.parquet");
        let at = doc
            .find(&head)
            .unwrap_or_else(|| panic!("{head} not in docs/tables.md"));
        let body = &doc[at..];
        let start = body.find('\n').unwrap() + 1;
        let end = body[start..].find("\n\n").unwrap() + start;
        let mut text = body[start..end].replace('\n', " ");
        while let (Some(a), Some(b)) = (text.find('('), text.find(')')) {
            text.replace_range(a..=b, "");
        }
        text.replace(['[', ']'], "")
            .split(',')
            .map(|c| c.trim().to_string())
            .filter(|c| !c.is_empty())
            .collect()
    }

    #[test]
    fn every_table_lists_the_documented_columns_in_order() {
        let sweeps: Vec<&str> = SWEEPS.iter().copied().chain([col::INSERTED]).collect();
        let speed = speed_vs_error();
        for (name, cols) in [
            ("networks", NETWORKS),
            ("linear", LINEAR),
            ("rigidity", RIGIDITY),
            ("sweeps", &sweeps[..]),
            ("curves", CURVES),
            ("observables", OBSERVABLES),
            ("fits", FITS),
            ("claims", CLAIMS),
            ("speed_vs_error", &speed[..]),
        ] {
            assert_eq!(documented(name), cols, "results/{name}.parquet");
        }
    }
}
