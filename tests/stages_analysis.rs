//! The analysis stages (curves, extract, fit, globalfit, claims) run through `Stage::run` on the
//! task shapes `planner::plan` builds, on synthetic sweep and linear tables with known physics:
//! G = g_s κ̃/(κ̃ + 0.1), γ₀ = γ_g + Bκ̃/(1 + Bκ̃) with γ_g = A (l_c/L)², σ = Gγ(1 + (γ/γ₀)²),
//! τ = −(G/γ₀)γ²(1 + (γ/γ₀)²) plus an odd anisotropic part, K = G + χ|τ| with χ = (L/l_c)² up to
//! γ_c and K ∼ σ^{1/2} beyond, a κ = 0 curve rigid from γ_c on, and linear moduli on the bend
//! branch G/G_aff = C ((L/l_c − L_r) (l_b/l_c)^ζ)^{2/ζ} (Eqs. 5–6). 1% seeded noise per step.

use std::collections::HashMap;
use std::path::Path;

use fibernet::analysis::frames::{fits_from_frame, observables_from_frame};
use fibernet::io::parquet::write_atomic;
use fibernet::pipeline::dag::Task;
use fibernet::pipeline::planner::plan;
use fibernet::pipeline::stage::TaskCtx;
use fibernet::pipeline::validate::parse;
use fibernet::stages::{claims::check_claims, registry};
use fibernet::sweep::StrainGrid;
use polars::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const A: f64 = 1.0;
const B: f64 = 28.0;
const GAMMA_C: f64 = 0.3;
const ZETA: f64 = 1.0;
const L_R: f64 = 2.94;
const C: f64 = 0.3;
const L_C: f64 = 1.5;

const CONFIG: &str = r#"
[profile.t.networks.tri32]
arch = "triangular"
size = 16
z = 3.2
realizations = 3
seed = 1

[profile.t.networks.fcc32]
arch = "fcc"
size = 4
z = 3.2
realizations = 2
seed = 2

[profile.t.networks.one]
arch = "triangular"
size = 16
z = 3.6
realizations = 1
seed = 3

[profile.t.networks.lin4]
arch = "triangular"
size = 16
l_over_lc = 4.0
realizations = 2
seed = 4

[profile.t.networks.lin9]
arch = "triangular"
size = 16
l_over_lc = 9.0
realizations = 2
seed = 5

[profile.t.networks.lin15]
arch = "triangular"
size = 16
l_over_lc = 15.0
realizations = 2
seed = 6

[profile.t.protocols.fixed]
gamma_min = 1e-3
gamma_max = 3.0
per_decade = 12
kappa_tilde = [0.0, 1e-5, 1e-4, 1e-3, 0.1, 1.0, 10.0]
mode = "fixed"
directions = [1, -1]
solver = "newton"
tol = 1e-10
record_refine = true

[profile.t.protocols.flat]
gamma_min = 1e-3
gamma_max = 1.0
per_decade = 6
kappa_tilde = [1e-3, 1e-2]
mode = "fixed"
directions = [1]
solver = "newton"
tol = 1e-10

[profile.t.extract]
gamma_0_ratio = 2.0

[profile.t.fit]
bootstrap = 40
seed = 7

[profile.t.claims]
sigma_gamma = { min = 0.9, max = 1.1 }
chi_l_exponent = { min = 1.5, max = 2.5 }

[profile.t.claims.families]
g_kappa_bend = "lin4"
sigma_gamma = "tri32/fixed"
onset_stress_kappa = "tri32/fixed"
u_b_kappa = "tri32/fixed"
u_s_kappa = "tri32/fixed"

[profile.t.figures.fig]
needs = [{ network = "tri32", protocol = "fixed" }, { network = "fcc32", protocol = "fixed" },
         { network = "one", protocol = "flat" }, { network = "lin9", protocol = "fixed" },
         { network = "lin4", linear = [1e-6, 1e-5, 1e-4] }, { network = "lin9", linear = [1e-6, 1e-5, 1e-4] },
         { network = "tri32", linear = [1e-5, 1e-4, 1e-3, 0.1, 1.0, 10.0] },
         { network = "lin15", linear = [1e-6, 1e-5, 1e-4] }]
plot = { xscale = "log" }
"#;

/// (arch, L/l_c, z) of each set.
fn family(set: &str) -> (&'static str, f64, f64) {
    match set {
        "tri32" => ("triangular", 6.0, 3.2),
        "fcc32" => ("fcc", 9.0, 3.2),
        "one" => ("triangular", 4.0, 3.6),
        "lin4" => ("triangular", 4.0, 3.3),
        "lin9" => ("triangular", 9.0, 3.5),
        _ => ("triangular", 15.0, 3.7),
    }
}

fn num(t: &Task, k: &str) -> f64 {
    t.params[k]
        .as_float()
        .or_else(|| t.params[k].as_integer().map(|i| i as f64))
        .unwrap()
}

/// The bend-branch G/G_aff of the collapse (ζ = 1: (ℓ − L_r)² κ̃/l_c²).
fn g_over_gaff_bend(l: f64, kappa_tilde: f64) -> f64 {
    let lb = kappa_tilde.sqrt() / L_C;
    C * ((l - L_R) * lb.powf(ZETA)).powf(2.0 / ZETA)
}

fn network_cols(set: &str, r: i64, n: usize) -> Vec<Column> {
    let (arch, l, z) = family(set);
    vec![
        Column::new("set".into(), vec![set; n]),
        Column::new("network".into(), vec![format!("{set}/r{r}"); n]),
        Column::new("arch".into(), vec![arch; n]),
        Column::new("realization".into(), vec![r; n]),
        Column::new("z".into(), vec![z; n]),
        Column::new("l_over_lc".into(), vec![l; n]),
        Column::new("l_c".into(), vec![L_C; n]),
        Column::new("rho_tilde".into(), vec![2.0; n]),
        Column::new("g_aff".into(), vec![0.5; n]),
    ]
}

fn sweep_table(t: &Task) -> DataFrame {
    let set = t.params["set"].as_str().unwrap();
    let (r, kappa_tilde, dir) = (
        num(t, "realization") as i64,
        num(t, "kappa_tilde"),
        num(t, "direction"),
    );
    let mut gammas = StrainGrid {
        gamma_min: num(t, "gamma_min"),
        gamma_max: num(t, "gamma_max"),
        per_decade: num(t, "per_decade") as u32,
    }
    .steps();
    // Recorded refinement as the sweep would insert it: strains 0.5% either side of γ_c.
    let record = t.params.get("record_refine").and_then(|v| v.as_bool()) == Some(true);
    let grid_len = gammas.len();
    if record {
        gammas.extend([0.995 * GAMMA_C, 1.005 * GAMMA_C]);
        gammas.sort_by(f64::total_cmp);
    }
    let inserted: Vec<bool> = gammas
        .iter()
        .map(|x| record && ((x / GAMMA_C).ln().abs() - 0.005f64.ln_1p()).abs() < 1e-3)
        .collect();
    assert_eq!(
        inserted.iter().filter(|i| **i).count(),
        gammas.len() - grid_len
    );
    let (_, l, _) = family(set);
    let flat = t.params["protocol"].as_str() == Some("flat");
    let g_s = 0.5 * 0.1 * g_over_gaff_bend(l, 1.0);
    let g = g_s * kappa_tilde / (kappa_tilde + 0.1);
    let g0 = A / (l * l) + B * kappa_tilde / (1.0 + B * kappa_tilde);
    let chi = l * l;
    let odd = [0.6, -0.4, 0.3][r as usize % 3];
    let mut rng = ChaCha8Rng::seed_from_u64(
        (r as u64) * 1000 + (kappa_tilde * 1e6) as u64 + if dir > 0.0 { 0 } else { 7 },
    );
    let mut noise = || 1.0 + 0.01 * (rng.random::<f64>() - 0.5);
    let n = gammas.len();
    let (mut sigma, mut tau, mut stiffness, mut ub, mut us, mut ex) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let stiffness_c = g + chi * (g / g0) * GAMMA_C * GAMMA_C * (1.0 + (GAMMA_C / g0).powi(2));
    let sc = g * GAMMA_C * (1.0 + (GAMMA_C / g0).powi(2));
    for &x in &gammas {
        let (s0, t0, stiffness_0) = if flat {
            (g * x, -1e-3 * g * x * x, g)
        } else if kappa_tilde == 0.0 {
            let s = if x > GAMMA_C {
                (x - GAMMA_C).powf(1.75)
            } else {
                0.0
            };
            (
                s,
                -s,
                if x > GAMMA_C {
                    (x - GAMMA_C).powf(0.75)
                } else {
                    0.0
                },
            )
        } else {
            let s = g * x * (1.0 + (x / g0).powi(2));
            let t = -g / g0 * x * x * (1.0 + (x / g0).powi(2));
            (
                s,
                t,
                if x <= GAMMA_C {
                    g + chi * t.abs()
                } else {
                    stiffness_c * (s / sc).sqrt()
                },
            )
        };
        sigma.push(dir * s0 * noise());
        tau.push(t0 * noise() + odd * dir * s0);
        stiffness.push(stiffness_0 * noise());
        ub.push(0.5 * g * x * x);
        us.push(kappa_tilde * kappa_tilde * x * x);
        ex.push(x * x * (1.0 + 5.0 * (-(x / GAMMA_C).ln().powi(2) / 0.1).exp()));
    }
    let mut cols = network_cols(set, r, n);
    cols.extend([
        Column::new("kappa_tilde".into(), vec![kappa_tilde; n]),
        Column::new("kappa".into(), vec![kappa_tilde; n]),
        Column::new("mode".into(), vec!["fixed"; n]),
        Column::new("eps0".into(), vec![0.0; n]),
        Column::new("direction".into(), vec![dir as i32; n]),
        Column::new("step".into(), (0..n as u32).collect::<Vec<u32>>()),
        Column::new(
            "gamma".into(),
            gammas.iter().map(|x| dir * x).collect::<Vec<f64>>(),
        ),
        Column::new("eps".into(), vec![0.0; n]),
        Column::new(
            "energy_density".into(),
            ub.iter().zip(&us).map(|(a, b)| a + b).collect::<Vec<f64>>(),
        ),
        Column::new("u_stretch".into(), us),
        Column::new("u_bend".into(), ub),
        Column::new("sigma".into(), sigma),
        Column::new("tau".into(), tau),
        Column::new("stiffness_fd".into(), stiffness.clone()),
        Column::new("stiffness".into(), stiffness),
        Column::new("excess_length".into(), ex),
        Column::new("status".into(), vec!["converged"; n]),
    ]);
    if record {
        cols.push(Column::new("inserted".into(), inserted));
    }
    DataFrame::new(n, cols).unwrap()
}

/// The rigidity row of one realization and direction: γ_c = GAMMA_C by both readings, to the
/// onset search's resolution; the flat network "one" never turns rigid.
fn rigidity_table(t: &Task) -> DataFrame {
    let set = t.params["set"].as_str().unwrap();
    let rigid = set != "one";
    let at = |f: f64| rigid.then_some(GAMMA_C * f);
    df!(
        "set" => [set],
        "realization" => [num(t, "realization") as i64],
        "direction" => [num(t, "direction") as i32],
        "status" => [if rigid { "Solved" } else { "never_rigid" }],
        "gamma_c_tension" => [at(1.0)],
        "gamma_c_rigid_lower" => [at(1.0 - 5e-4)],
        "gamma_c_rigid_upper" => [at(1.0 + 5e-4)],
        "gamma_c_k_threshold" => [at(1.0)],
        "note" => [if rigid { "" } else { "never rigid in direction +1" }],
    )
    .unwrap()
}

/// A network's row: fibers a fifth of the box (no claim reads a box too small).
fn generate_table(t: &Task) -> DataFrame {
    let set = t.params["set"].as_str().unwrap();
    let arch = t.params["arch"].as_str().unwrap();
    let size = num(t, "size");
    let side = fibernet::network::Arch::from_name(arch)
        .unwrap()
        .at_size(size)
        .box_side();
    df!(
        "set" => [set],
        "arch" => [arch],
        "size" => [size],
        "fiber_length" => [0.2 * side],
        "n_hinges" => [1u64],
    )
    .unwrap()
}

fn linear_table(t: &Task) -> DataFrame {
    let set = t.params["set"].as_str().unwrap();
    let (r, kappa_tilde) = (num(t, "realization") as i64, num(t, "kappa_tilde"));
    let (_, l, _) = family(set);
    let noise = 1.0 + 0.01 * (r as f64 - 0.5);
    let mut cols = network_cols(set, r, 1);
    cols.retain(|c| c.name().as_str() != "g_aff");
    cols.extend([
        Column::new("kappa_tilde".into(), [kappa_tilde]),
        Column::new("kappa".into(), [kappa_tilde]),
        // The sweeps' G: the bend branch with the plateau at κ̃ ≳ 0.1.
        Column::new(
            "g".into(),
            [0.5 * g_over_gaff_bend(l, kappa_tilde) / (1.0 + kappa_tilde / 0.1) * noise],
        ),
        Column::new("g_aff".into(), [0.5]),
        Column::new("status".into(), ["converged"]),
    ]);
    DataFrame::new(1, cols).unwrap()
}

/// Plan the profile, synthesize sweeps and linear tables, run the five analysis stages.
fn run_all(dir: &Path) -> (Vec<Task>, HashMap<String, DataFrame>) {
    let cfg = parse("pipeline.toml", CONFIG, "t", registry().claim_rules()).unwrap();
    let tasks = plan(&cfg);
    let reg = registry();
    let mut out: HashMap<String, DataFrame> = HashMap::new();
    for t in &tasks {
        let df = match t.stage.as_str() {
            "sweep" => sweep_table(t),
            "linear" => linear_table(t),
            "rigidity" => rigidity_table(t),
            "generate" => generate_table(t),
            "curves" | "extract" | "fit" | "globalfit" | "claims" => {
                let inputs: Vec<DataFrame> = t.inputs.iter().map(|i| out[i].clone()).collect();
                let ctx = TaskCtx {
                    name: &t.name,
                    key: "k",
                    params: &t.params,
                    results: dir,
                    files: dir,
                    input_files: &[],
                    input_stages: &[],
                };
                reg.get(&t.stage)
                    .unwrap()
                    .run(&ctx, &inputs)
                    .unwrap_or_else(|e| panic!("{}: {e:#}", t.name))
            }
            _ => continue,
        };
        out.insert(t.name.clone(), df);
    }
    (tasks, out)
}

fn fit(
    tables: &HashMap<String, DataFrame>,
    task: &str,
    quantity: &str,
    scope: &str,
) -> Option<f64> {
    fits_from_frame(&tables[task])
        .unwrap()
        .into_iter()
        .find(|f| f.quantity == quantity && f.scope == scope)
        .map(|f| {
            assert!(f.value.is_finite(), "{quantity}: a fits row is never NaN");
            f.value
        })
}

fn names(df: &DataFrame) -> Vec<String> {
    df.get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_five_stages_recover_the_built_in_physics() {
    let dir = tempfile::tempdir().unwrap();
    let (_, t) = run_all(dir.path());

    let curves = &t["curves/tri32/fixed/k0.001"];
    assert_eq!(
        names(curves),
        [
            "set",
            "arch",
            "kappa_tilde",
            "mode",
            "gamma",
            "n",
            "resolved",
            "inserted",
            "sigma",
            "sigma_sem",
            "tau",
            "tau_sem",
            "stiffness",
            "stiffness_sem",
            "u_stretch",
            "u_bend",
            "bend_fraction",
            "excess_length",
            "excess_length_sem"
        ]
    );
    assert!(
        curves
            .column("n")
            .unwrap()
            .u32()
            .unwrap()
            .into_no_null_iter()
            .all(|n| n == 3)
    );

    let obs = observables_from_frame(&t["extract/tri32/fixed/k0.0001"]).unwrap();
    assert_eq!(obs.len(), 4, "three realizations and the ensemble");
    let e = obs.iter().find(|o| o.realization == -1).unwrap();
    let (l, g0) = (6.0, A / 36.0 + B * 1e-4 / (1.0 + B * 1e-4));
    let g = 0.5 * 0.1 * g_over_gaff_bend(l, 1.0) * 1e-4 / (1e-4 + 0.1);
    assert!(rel(e.g.unwrap(), g) < 0.01, "G = {:?} vs {g}", e.g);
    assert_eq!(e.gamma_0_rule, "crossing");
    assert!(
        rel(e.gamma_0.unwrap(), g0) < 0.03,
        "γ0 = {:?} vs {g0}",
        e.gamma_0
    );
    // The bracket (0.995, 1.005) γ_c of every κ = 0 sweep; 6 sweeps, 3 realizations: no error.
    assert!(
        rel(e.gamma_c.unwrap(), GAMMA_C) < 1e-4 && rel(e.gamma_c_alt.unwrap(), GAMMA_C) < 0.03,
        "γc {:?} {:?}",
        e.gamma_c,
        e.gamma_c_alt
    );
    assert!(e.gamma_c_err.is_none() && e.gamma_c_sweeps == 6, "{e:?}");
    assert!(e.window_points.unwrap() >= 8, "{e:?}");
    assert!(rel(e.chi.unwrap(), l * l) < 0.03, "χ = {:?}", e.chi);
    assert!(
        rel(e.stiffness_sigma_exponent.unwrap(), 0.5) < 0.05,
        "K∼σ^e: {:?}",
        e.stiffness_sigma_exponent
    );
    assert!(
        rel(e.z, 3.2) < 1e-12 && rel(e.l_over_lc, 6.0) < 1e-12 && rel(e.l_c, L_C) < 1e-12,
        "ensemble network columns are realization means"
    );
    for o in obs.iter().filter(|o| o.realization >= 0) {
        assert!(
            rel(o.gamma_0.unwrap(), g0) < 0.05,
            "realization {}: γ0 = {:?}",
            o.realization,
            o.gamma_0
        );
    }

    for task in ["fit/tri32/fixed", "fit/global"] {
        for f in fits_from_frame(&t[task]).unwrap() {
            println!(
                "{task}: {} [{}] = {} ± {} (n = {})",
                f.quantity, f.scope, f.value, f.stderr, f.n
            );
        }
    }
    let fam = "fit/tri32/fixed";
    let scope = "tri32/fixed";
    let q = |name: &str| fit(&t, fam, name, scope).unwrap_or_else(|| panic!("{name} not measured"));
    assert!(
        (q("sigma_gamma") - 1.0).abs() < 0.05 && (q("tau_gamma2") - 2.0).abs() < 0.1,
        "{} {}",
        q("sigma_gamma"),
        q("tau_gamma2")
    );
    assert!(
        (q("g_kappa_bend") - 1.0).abs() < 0.02 && q("g_kappa_stretch").abs() < 0.1,
        "{} {}",
        q("g_kappa_bend"),
        q("g_kappa_stretch")
    );
    assert!((q("u_b_kappa") - 1.0).abs() < 0.02 && (q("u_s_kappa") - 2.0).abs() < 0.05);
    assert!(
        q("gamma0_rigid") > 0.9 && q("gamma0_rigid") < 1.1,
        "rigid γ0 = {}",
        q("gamma0_rigid")
    );
    assert!(
        q("stiffening_relation") < 0.02,
        "Eq. 17 deviation {}",
        q("stiffening_relation")
    );
    assert!(rel(q("gamma_c"), GAMMA_C) < 1e-4, "γc {}", q("gamma_c"));
    let fits = fits_from_frame(&t[fam]).unwrap();
    let gb = fits.iter().find(|f| f.quantity == "g_kappa_bend").unwrap();
    assert!(
        gb.stderr.is_nan() && gb.n == 3 && gb.method.contains("3 < 5 realizations"),
        "3 realizations give no error bar: {gb:?}"
    );
    assert_eq!(
        names(&t[fam]),
        [
            "quantity", "scope", "value", "stderr", "ci_low", "ci_high", "n", "method"
        ]
    );

    let global = "fit/global";
    let gq = |name: &str, scope: &str| {
        fit(&t, global, name, scope).unwrap_or_else(|| panic!("{name} ({scope}) not measured"))
    };
    assert!(
        (gq("zeta_lr", "triangular") - ZETA).abs() < 0.05,
        "ζ = {}",
        gq("zeta_lr", "triangular")
    );
    assert!(
        (gq("l_r", "triangular") - L_R).abs() < 0.2,
        "L_r = {}",
        gq("l_r", "triangular")
    );
    // L_r in lattice spacings: the fit's L_r (units l_c) times l_c (= L_C on every network here)
    assert!(
        rel(gq("l_r_ell0", "triangular"), gq("l_r", "triangular") * L_C) < 1e-12,
        "L_r = {} l_0",
        gq("l_r_ell0", "triangular")
    );
    // Without L_r the local slope of ln(ℓ − L_r) vs ln ℓ, ℓ/(ℓ − L_r) > 1, makes 2/ζ larger.
    assert!(
        gq("zeta", "triangular") < 0.8 * ZETA,
        "without L_r: ζ = {}",
        gq("zeta", "triangular")
    );
    // Eqs. 11 and 13 on the 2D lattices; the same law holds for the FCC family here, so the
    // every-architecture fits (scope `all`) agree, over one more family.
    for scope in ["triangular", "all"] {
        assert!(
            rel(gq("a_gamma_g", scope), A) < 0.05
                && (gq("gamma_g_exponent", scope) + 2.0).abs() < 0.1,
            "{scope}"
        );
        assert!(
            rel(gq("b_onset", scope), B) < 0.1,
            "B ({scope}) = {}",
            gq("b_onset", scope)
        );
    }
    let n_of = |scope: &str| {
        fits_from_frame(&t[global])
            .unwrap()
            .into_iter()
            .find(|f| f.quantity == "a_gamma_g" && f.scope == scope)
            .map(|f| f.n)
            .unwrap()
    };
    assert_eq!(
        n_of("all"),
        n_of("triangular") + 1,
        "the FCC family only in `all`"
    );
    assert!(
        fit(&t, global, "chi_l_exponent", "global").is_none(),
        "χ has one estimator, the scorecard's"
    );
    assert!(gq("gamma_c_2d_3d", "global") < 0.02);
    assert!(
        fit(&t, global, "gamma_c_mikado_2d", "global").is_none(),
        "no Mikado family: not measured"
    );
    assert!(fit(&t, global, "zeta", "mikado").is_none());

    let claims = &t["claims"];
    for c in [
        "id",
        "claim",
        "measured",
        "ci_tolerance",
        "status",
        "ci_pass",
        "why",
    ] {
        assert!(names(claims).iter().any(|n| n == c), "claims column {c}");
    }
    // Claims measured by the claims stage itself from the linear, observables and curves tables.
    let ids = claims.column("id").unwrap().str().unwrap().clone();
    let measured = claims.column("measured").unwrap().f64().unwrap().clone();
    let claim = |id: &str| {
        (0..claims.height())
            .find(|&i| ids.get(i) == Some(id))
            .and_then(|i| measured.get(i))
            .unwrap_or_else(|| panic!("{id} not measured"))
    };
    // lin4's scan (κ̃ ≤ 1e-4) never leaves the bend branch: κ̃× = κ̃_max, and only κ̃ ≤ 1e-5
    // lie a decade below it (just 1e-6 here, as the plateau factor puts κ̃× a hair below 1e-4).
    let i = (0..claims.height())
        .find(|&i| ids.get(i) == Some("g_kappa_bend"))
        .unwrap();
    let note = claims
        .column("note")
        .unwrap()
        .str()
        .unwrap()
        .get(i)
        .unwrap()
        .to_string();
    assert!(
        measured.get(i).is_none() && note.contains("on the branch: 1 usable points"),
        "{note}"
    );
    assert!((claim("u_b_kappa") - 1.0).abs() < 0.02 && (claim("u_s_kappa") - 2.0).abs() < 0.02);
    assert!((claim("chi_l_exponent") - 2.0).abs() < 0.1 && claim("stiffening_relation") < 0.05);
    assert!(claim("onset_stress_kappa").is_finite());
    let md = std::fs::read_to_string(dir.path().join("CLAIMS.md")).unwrap();
    assert!(md.contains("| claim |") && md.contains("ζ ≈ 2/5 for Mikado"));
    let mut c = claims.clone();
    let path = dir.path().join("claims.parquet");
    write_atomic(&path, &mut c, &Default::default()).unwrap();
    check_claims(&path).unwrap();
}

#[test]
fn a_degenerate_family_is_not_measured() {
    let dir = tempfile::tempdir().unwrap();
    let (_, t) = run_all(dir.path());
    let obs = observables_from_frame(&t["extract/one/flat/k0.001"]).unwrap();
    assert_eq!(obs.len(), 2);
    for o in &obs {
        assert_eq!(o.gamma_0_rule, "none");
        assert_eq!(
            (o.gamma_0, o.gamma_c, o.chi, o.alpha),
            (None, None, None, None)
        );
        assert!(o.g.is_some_and(|g| g.is_finite()));
    }
    let df = &t["extract/one/flat/k0.001"];
    assert_eq!(
        df.column("gamma_0").unwrap().null_count(),
        2,
        "not measured is null, never NaN"
    );
    for q in [
        "gamma0_rigid",
        "gamma_c",
        "stiffening_relation",
        "onset_stress_ratio",
    ] {
        assert!(
            fit(&t, "fit/one/flat", q, "one/flat").is_none(),
            "{q} must be not measured"
        );
    }
}

#[test]
fn check_claims_fails_outside_the_ci_range_and_unknown_ids_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let (tasks, t) = run_all(dir.path());
    let task = tasks.iter().find(|t| t.stage == "claims").unwrap();
    let inputs: Vec<DataFrame> = task.inputs.iter().map(|i| t[i].clone()).collect();
    let reg = registry();
    let run = |ci: &str| {
        let mut params = task.params.clone();
        params.insert("ci".into(), toml::Value::Table(toml::from_str(ci).unwrap()));
        let ctx = TaskCtx {
            name: &task.name,
            key: "k",
            params: &params,
            results: dir.path(),
            files: dir.path(),
            input_files: &[],
            input_stages: &[],
        };
        reg.get("claims").unwrap().run(&ctx, &inputs)
    };
    let mut bad = run("sigma_gamma = { min = 5.0, max = 6.0 }\nl_r = { max = 100.0 }").unwrap();
    let path = dir.path().join("claims.parquet");
    write_atomic(&path, &mut bad, &Default::default()).unwrap();
    let err = format!("{:#}", check_claims(&path).unwrap_err());
    assert!(
        err.contains("sigma_gamma") && err.contains("5") && !err.contains("l_r:"),
        "{err}"
    );
    let unknown = format!("{:#}", run("no_such_claim = { max = 1.0 }").unwrap_err());
    assert!(unknown.contains("no_such_claim"), "{unknown}");
}

/// Issue 32: a family whose fibers exceed half its box cannot feed a counted claim; its rows
/// say "box too small", and the rows on other families keep their status.
#[test]
fn a_family_with_fibers_over_half_its_box_makes_its_rows_box_too_small() {
    let dir = tempfile::tempdir().unwrap();
    let (tasks, t) = run_all(dir.path());
    let task = tasks.iter().find(|t| t.stage == "claims").unwrap();
    let status = |inputs: &[DataFrame]| {
        let ctx = TaskCtx {
            name: &task.name,
            key: "k",
            params: &task.params,
            results: dir.path(),
            files: dir.path(),
            input_files: &[],
            input_stages: &[],
        };
        let df = registry().get("claims").unwrap().run(&ctx, inputs).unwrap();
        let ids = df.column("id").unwrap().str().unwrap().clone();
        let st = df.column("status").unwrap().str().unwrap().clone();
        move |id: &str| {
            let i = ids.iter().position(|x| x == Some(id)).unwrap();
            st.get(i).unwrap().to_string()
        }
    };
    let inputs: Vec<DataFrame> = task.inputs.iter().map(|i| t[i].clone()).collect();
    let fine = status(&inputs);
    assert_ne!(fine("sigma_gamma"), "box too small");
    let long_tri32: Vec<DataFrame> = task
        .inputs
        .iter()
        .map(|i| {
            let mut df = t[i].clone();
            if i.starts_with("generate/tri32/") {
                let side = df
                    .column("fiber_length")
                    .unwrap()
                    .f64()
                    .unwrap()
                    .get(0)
                    .unwrap()
                    / 0.2;
                df.with_column(Column::new("fiber_length".into(), [0.8 * side]))
                    .unwrap();
            }
            df
        })
        .collect();
    let small = status(&long_tri32);
    assert_eq!(small("sigma_gamma"), "box too small");
    assert_eq!(small("g_kappa_bend"), fine("g_kappa_bend"));
}
