//! A synthetic `TableSet` with the schemas of docs/tables.md and plausible shapes (power laws
//! with the paper's exponents: G ∼ κ̃ then κ̃⁰, γ₀ = γ_g + Bκ̃ with γ_g = (l_c/L)², |τ| ∼ γ²),
//! so that every figure can be drawn and tested without running physics. Not physics: the
//! numbers only have to look like the paper's.

use crate::analysis::fit::onset_fit::ONSET_ARCH;
use crate::analysis::frames::CURVE_VALUE_COLUMNS;
use crate::io::schema::col;
use polars::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::tables::TableSet;
use crate::plot::figures::sets;

/// (set, arch, L/l_c, z, ρ̃, l_c); the size steps (`sets::SIZE_STEPS`) a little off their family.
const SETS: [(&str, &str, f64, f64, f64, f64); 12] = [
    (sets::TRI_Z32, "triangular", 3.0, 3.2, 0.55, 1.4),
    (sets::TRI_Z36, "triangular", 6.0, 3.6, 0.75, 1.2),
    (sets::TRI_Z38, "triangular", 9.0, 3.8, 0.85, 1.1),
    (sets::TRI_LC15, "triangular", 15.0, 3.9, 0.92, 1.05),
    (sets::MIKADO, "mikado", 11.0, 3.6, 0.40, 0.09),
    (sets::FCC, "fcc", 3.0, 3.2, 0.35, 1.0),
    (sets::FCC111, "fcc111", 3.0, 3.2, 0.33, 1.0),
    (sets::SIZE_STEPS[0].1, "triangular", 3.1, 3.2, 0.56, 1.4),
    (sets::SIZE_STEPS[1].1, "triangular", 6.1, 3.6, 0.76, 1.2),
    (sets::SIZE_STEPS[2].1, "fcc", 3.1, 3.2, 0.36, 1.0),
    (sets::SIZE_STEPS[3].1, "fcc111", 3.1, 3.2, 0.34, 1.0),
    (sets::SIZE_STEPS[4].1, "mikado", 11.1, 3.6, 0.41, 0.09),
];
/// Box size (W or n cells) per set, for the networks table.
const SIZES: [(&str, f64); 12] = [
    (sets::TRI_Z32, 32.0),
    (sets::TRI_Z36, 32.0),
    (sets::TRI_Z38, 64.0),
    (sets::TRI_LC15, 64.0),
    (sets::MIKADO, 5.0),
    (sets::FCC, 6.0),
    (sets::FCC111, 7.0),
    (sets::SIZE_STEPS[0].1, 64.0),
    (sets::SIZE_STEPS[1].1, 64.0),
    (sets::SIZE_STEPS[2].1, 7.0),
    (sets::SIZE_STEPS[3].1, 6.0),
    (sets::SIZE_STEPS[4].1, 7.0),
];
const ZETA: f64 = 0.4;
const L_R: f64 = 1.5;
const B: f64 = 30.0;
const CURVE_KAPPAS: [f64; 5] = [0.0, 1e-5, 1e-4, 1e-3, 1e-2];

fn g_aff(rho: f64) -> f64 {
    0.3 * rho
}

/// Linear modulus: G/G_aff = x^{2/ζ}/(1 + x^{2/ζ}), x = ((L − L_r)/l_c) κ̃^{ζ/2}.
fn g_linear(l: f64, rho: f64, kappa_tilde: f64) -> f64 {
    let x = (l - L_R).max(0.3) * kappa_tilde.powf(ZETA / 2.0);
    let p = x.powf(2.0 / ZETA);
    g_aff(rho) * p / (1.0 + p)
}

fn gamma_0(l: f64, kappa_tilde: f64) -> f64 {
    (1.0 / (l * l) + B * kappa_tilde).min(0.5)
}

fn gamma_c(l: f64) -> f64 {
    3.0 / (l * l)
}

struct Curve {
    gamma: Vec<f64>,
    stiffness: Vec<f64>,
    sigma: Vec<f64>,
    tau: Vec<f64>,
    energy: Vec<f64>,
    bend: Vec<f64>,
    excess: Vec<f64>,
}

/// K(γ) = G (1 + (γ/γ₀)²) + K_s(γ) with the κ̃-independent stretching part K_s; σ = ∫K dγ.
fn curve(l: f64, rho: f64, kappa_tilde: f64, mode: &str, dip: bool) -> Curve {
    let gamma: Vec<f64> = (0..41)
        .map(|i| 10f64.powf(-3.0 + 4.0 * i as f64 / 40.0))
        .collect();
    let (g, g0, gc) = (
        g_linear(l, rho, kappa_tilde),
        gamma_0(l, kappa_tilde),
        gamma_c(l),
    );
    let stiffness: Vec<f64> = gamma
        .iter()
        .map(|&x| {
            let stiffness_stretch = 0.1 * rho * (x / gc).powi(3) / (1.0 + (x / gc).powi(2));
            let bend = match mode {
                "free" => g,
                _ => g * (1.0 + (x / g0).powi(2)),
            };
            let soft = if dip {
                1.0 - 0.08 * (-((x / (0.4 * g0)).ln()).powi(2)).exp()
            } else {
                1.0
            };
            bend * soft + stiffness_stretch
        })
        .collect();
    let mut sigma = vec![stiffness[0] * gamma[0]];
    let mut energy = vec![0.5 * stiffness[0] * gamma[0] * gamma[0]];
    for i in 1..gamma.len() {
        let dg = gamma[i] - gamma[i - 1];
        sigma.push(sigma[i - 1] + 0.5 * (stiffness[i] + stiffness[i - 1]) * dg);
        energy.push(energy[i - 1] + 0.5 * (sigma[i] + sigma[i - 1]) * dg);
    }
    let tau = gamma
        .iter()
        .zip(&sigma)
        .map(|(&x, &s)| -0.8 * s * x / (x + g0))
        .collect();
    let bend = gamma
        .iter()
        .map(|&x| 1.0 / (1.0 + (x / gc).powi(2)))
        .collect();
    let excess = gamma
        .iter()
        .map(|&x| 0.05 * x * x * (1.0 + (x / g0).powi(2)) / (1.0 + (x / gc).powi(4)))
        .collect();
    Curve {
        gamma,
        stiffness,
        sigma,
        tau,
        energy,
        bend,
        excess,
    }
}

/// Column vectors being filled: the (set, arch, mode) labels and `N` value columns.
struct Rows<const N: usize> {
    labels: [Vec<&'static str>; 3],
    values: [Vec<f64>; N],
}

impl<const N: usize> Rows<N> {
    fn new() -> Self {
        Rows {
            labels: Default::default(),
            values: std::array::from_fn(|_| Vec::new()),
        }
    }

    fn push(&mut self, labels: [&'static str; 3], values: [f64; N]) {
        self.labels
            .iter_mut()
            .zip(labels)
            .for_each(|(c, l)| c.push(l));
        self.values
            .iter_mut()
            .zip(values)
            .for_each(|(c, v)| c.push(v));
    }
}

fn curves_and_observables() -> (DataFrame, DataFrame) {
    let (mut c, mut o) = (Rows::<13>::new(), Rows::<20>::new());
    let mut rule = vec![];
    for &(set, arch, l, z, rho, lc) in &SETS {
        let modes: &[&str] = match set {
            sets::TRI_Z32 => &["fixed", "free"],
            sets::TRI_Z38 => &["fixed", "prestrain"],
            _ => &["fixed"],
        };
        for &mode in modes {
            for &kappa_tilde in CURVE_KAPPAS.iter().filter(|&&x| x > 0.0 || mode == "fixed") {
                let cv = curve(
                    l,
                    rho,
                    kappa_tilde,
                    mode,
                    set == sets::TRI_Z38 && mode == "fixed",
                );
                for i in 0..cv.gamma.len() {
                    c.push([set, arch, mode], curve_values(&cv, i, kappa_tilde));
                }
                if kappa_tilde == 0.0 {
                    // κ = 0: γ_c only, the ensemble row and two realizations 5% either side
                    for (r, f) in [(-1.0, 1.0), (0.0, 0.95), (1.0, 1.05)] {
                        let mut vals = [f64::NAN; 20];
                        (vals[0], vals[1], vals[2], vals[3]) = (0.0, r, z, l);
                        vals[12] = f * gamma_c(l);
                        o.push([set, arch, mode], vals);
                        rule.push("");
                    }
                } else {
                    o.push(
                        [set, arch, mode],
                        observable_values(kappa_tilde, z, l, lc, rho),
                    );
                    rule.push("k_over_g_1.1");
                }
            }
        }
    }
    (curves_frame(c), observables_frame(o, rule))
}

/// Row `i` of a curve in the order of `CURVE_VALUE_COLUMNS` (without the excess-length error).
fn curve_values(cv: &Curve, i: usize, kappa_tilde: f64) -> [f64; 13] {
    let u = cv.energy[i];
    [
        kappa_tilde,
        cv.gamma[i],
        4.0,
        cv.sigma[i],
        0.05 * cv.sigma[i],
        cv.tau[i],
        0.05 * cv.tau[i].abs(),
        cv.stiffness[i],
        0.05 * cv.stiffness[i],
        u * (1.0 - cv.bend[i]),
        u * cv.bend[i],
        cv.bend[i],
        cv.excess[i],
    ]
}

/// The ensemble observables row of a family at κ̃ = `kappa_tilde` > 0, in the order of `OBSERVABLES`.
fn observable_values(kappa_tilde: f64, z: f64, l: f64, lc: f64, rho: f64) -> [f64; 20] {
    let (g, g0) = (g_linear(l, rho, kappa_tilde), gamma_0(l, kappa_tilde));
    let s0 = 4.0 / 3.0 * g * g0;
    let alpha = 1.0 + 0.6 / (1.0 + kappa_tilde / 1e-3);
    [
        kappa_tilde,
        -1.0,
        z,
        l,
        lc,
        rho,
        g,
        g_aff(rho),
        g0,
        s0,
        -0.4 * s0,
        2.0 * g,
        gamma_c(l),
        1.1 * gamma_c(l),
        1.0 / g0,
        alpha,
        alpha,
        0.5 * g,
        40.0 * kappa_tilde * kappa_tilde * l.powi(4),
        0.0,
    ]
}

fn curves_frame(c: Rows<13>) -> DataFrame {
    let [set, arch, mode] = c.labels;
    let rows = set.len();
    let mut cols = vec![
        Column::new("set".into(), set),
        Column::new("arch".into(), arch),
        Column::new(col::MODE.into(), mode),
    ];
    // The fixture has no standard error of the excess length: zero.
    for (name, v) in CURVE_VALUE_COLUMNS
        .iter()
        .zip(c.values.into_iter().chain([vec![0.0; rows]]))
    {
        cols.push(Column::new((*name).into(), v));
    }
    DataFrame::new_infer_height(cols).expect("curves columns have equal length")
}

/// The observables columns of `observable_values` ("unused" is left out).
const OBSERVABLES: [&str; 20] = [
    "kappa_tilde",
    "realization",
    "z",
    "l_over_lc",
    "l_c",
    "rho_tilde",
    "g",
    "g_aff",
    "gamma_0",
    "sigma_0",
    "tau_0",
    "stiffness_0",
    "gamma_c",
    "gamma_c_alt",
    "chi",
    "alpha",
    "stiffness_sigma_exponent",
    "u_b_linear",
    "u_s_linear",
    "unused",
];

fn observables_frame(o: Rows<20>, rule: Vec<&str>) -> DataFrame {
    let [set, arch, mode] = o.labels;
    let mut cols = vec![
        Column::new(col::SET.into(), set),
        Column::new(col::ARCH.into(), arch),
        Column::new(col::MODE.into(), mode),
        Column::new(col::GAMMA_0_RULE.into(), rule),
    ];
    for (name, v) in OBSERVABLES
        .iter()
        .zip(o.values)
        .filter(|(n, _)| **n != "unused")
    {
        cols.push(Column::new((*name).into(), v));
    }
    // The stiffening window: γ₀ by K = 2G taken as γ₀, and a resolved window of 12 strains.
    let gamma_0_k2g = cols[4 + OBSERVABLES
        .iter()
        .position(|n| *n == "gamma_0")
        .expect("a column")]
    .clone()
    .with_name("gamma_0_k2g".into());
    let rows = gamma_0_k2g.len();
    cols.push(gamma_0_k2g);
    cols.push(Column::new(col::WINDOW_POINTS.into(), vec![12u32; rows]));
    DataFrame::new_infer_height(cols).expect("observables columns have equal length")
}

fn linear() -> DataFrame {
    let (mut set, mut arch, mut status) = (vec![], vec![], vec![]);
    let mut v: [Vec<f64>; 9] = Default::default();
    for &(s, a, l, z, rho, lc) in &SETS {
        for i in 0..11 {
            let kappa_tilde = 10f64.powf(-6.0 + 0.5 * i as f64);
            let kappa = if a == "mikado" {
                kappa_tilde * lc * lc
            } else {
                kappa_tilde
            };
            let vals = [
                0.0,
                kappa_tilde,
                kappa,
                g_linear(l, rho, kappa_tilde),
                g_aff(rho),
                rho,
                lc,
                l,
                z,
            ];
            for (col, x) in v.iter_mut().zip(vals) {
                col.push(x);
            }
            set.push(s);
            arch.push(a);
            status.push("converged");
        }
    }
    let names = [
        col::REALIZATION,
        col::KAPPA_TILDE,
        col::KAPPA,
        col::G,
        col::G_AFF,
        col::RHO_TILDE,
        col::L_C,
        col::L_OVER_LC,
        col::Z,
    ];
    let mut cols = vec![
        Column::new(col::SET.into(), set.clone()),
        Column::new(col::NETWORK.into(), set),
        Column::new(col::ARCH.into(), arch),
    ];
    for (n, x) in names.iter().zip(v) {
        cols.push(Column::new((*n).into(), x));
    }
    cols.push(Column::new(col::STATUS.into(), status));
    DataFrame::new_infer_height(cols).expect("linear columns have equal length")
}

fn fits() -> DataFrame {
    let rows: Vec<(String, String, f64)> = vec![
        ("zeta".into(), "triangular".into(), ZETA),
        ("zeta_lr".into(), "triangular".into(), ZETA),
        ("l_r".into(), "triangular".into(), L_R),
        ("a_gamma_g".into(), ONSET_ARCH.into(), 1.0),
        ("b_onset".into(), ONSET_ARCH.into(), B),
    ];
    let n = rows.len();
    df!(
        "quantity" => rows.iter().map(|r| r.0.clone()).collect::<Vec<_>>(),
        "scope" => rows.iter().map(|r| r.1.clone()).collect::<Vec<_>>(),
        "value" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
        "stderr" => vec![0.01; n],
        "ci_low" => rows.iter().map(|r| 0.95 * r.2).collect::<Vec<_>>(),
        "ci_high" => rows.iter().map(|r| 1.05 * r.2).collect::<Vec<_>>(),
        "n" => vec![4i64; n],
        "method" => vec!["least_squares"; n],
    )
    .expect("fits columns have equal length")
}

/// Speed report (docs/tables.md, "speed_vs_error"): two cases (Newton, L-BFGS, FIRE ×
/// tol × per_decade × refine, 2 repeats, FIRE at tol 1e-8 skipped by the time budget) and two
/// scaling series. Errors fall as √tol and 1/per_decade; cost grows with both.
fn speed() -> DataFrame {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut c = SpeedColumns::default();
    speed_cases(&mut c, &mut rng);
    speed_scaling(&mut c, &mut rng);
    c.frame()
}

/// The bench's cases: every solver setting against the reference, two repeats.
fn speed_cases(c: &mut SpeedColumns, rng: &mut ChaCha8Rng) {
    for (set, kappa_tilde, n) in [("tri_z32", 1e-4, 256u64), ("tri_z32", 1e-6, 256)] {
        for repeat in 0..2i64 {
            c.row(
                set,
                "case",
                n,
                kappa_tilde,
                ("newton", 1e-6, 4, false),
                repeat,
                (false, true),
            );
            c.row(
                set,
                "case",
                n,
                kappa_tilde,
                ("newton", 1e-10, 8, true),
                repeat,
                (true, false),
            );
            for (si, solver) in ["newton", "lbfgs", "fire"].into_iter().enumerate() {
                for tol in [1e-4, 1e-6, 1e-8] {
                    for pd in [2u64, 4] {
                        for refine in [false, true] {
                            if (solver, tol, pd, refine) == ("newton", 1e-6, 4, false) {
                                continue;
                            }
                            let i = c.row(
                                set,
                                "case",
                                n,
                                kappa_tilde,
                                (solver, tol, pd, refine),
                                repeat,
                                (false, false),
                            );
                            if solver == "fire" && tol < 1e-7 {
                                c.skip(i, "skipped: the first strain step took 9.1 s > step_budget_s = 5 s");
                                continue;
                            }
                            let err = (0.5 * tol.sqrt() + 0.02 / pd as f64)
                                * if refine { 0.4 } else { 1.0 }
                                / (1.0 + kappa_tilde * 1e4);
                            let ratio = (1.0 + si as f64 * 2.5)
                                * (pd as f64 / 4.0)
                                * (1.0 - 0.1 * tol.log10())
                                / 1.6
                                * if refine { 1.5 } else { 1.0 }
                                * (1.0 + 0.1 * rng.random::<f64>());
                            c.measure(i, ratio, err);
                        }
                    }
                }
            }
        }
    }
}

/// The bench's scaling rows: cost against size with a fitted exponent.
fn speed_scaling(c: &mut SpeedColumns, rng: &mut ChaCha8Rng) {
    for (set, p, sizes) in [
        ("tri_z32", 1.15, [64u64, 256, 1024, 4096]),
        ("fcc_z32", 1.4, [108, 256, 500, 864]),
    ] {
        for repeat in 0..2i64 {
            for n in sizes {
                let i = c.row(
                    set,
                    "scaling",
                    n,
                    1e-4,
                    ("newton", 1e-6, 4, false),
                    repeat,
                    (false, true),
                );
                c.ratio[i] = f64::NAN;
                c.cost[i] = 2e-5 * (n as f64).powf(p) * (1.0 + 0.1 * rng.random::<f64>());
                c.exponent[i] = p;
                c.exponent_se[i] = 0.03;
            }
        }
    }
}

/// Columns of the synthetic speed table, filled row by row.
#[derive(Default)]
struct SpeedColumns {
    series: Vec<&'static str>,
    set: Vec<&'static str>,
    n_nodes: Vec<u64>,
    kappa_tilde: Vec<f64>,
    solver: Vec<&'static str>,
    tol: Vec<f64>,
    per_decade: Vec<u64>,
    refine: Vec<bool>,
    repeat: Vec<i64>,
    is_reference: Vec<bool>,
    is_default: Vec<bool>,
    note: Vec<&'static str>,
    ratio: Vec<f64>,
    cost: Vec<f64>,
    err: Vec<f64>,
    exponent: Vec<f64>,
    exponent_se: Vec<f64>,
}

impl SpeedColumns {
    /// A row of a reference (zero error, cost 4×) or default (cost 1) setting, or a placeholder
    /// for [`measure`](Self::measure); returns its index.
    #[allow(clippy::too_many_arguments)]
    fn row(
        &mut self,
        set: &'static str,
        series: &'static str,
        n: u64,
        kappa_tilde: f64,
        (solver, tol, pd, refine): (&'static str, f64, u64, bool),
        repeat: i64,
        (reference, default): (bool, bool),
    ) -> usize {
        self.series.push(series);
        self.set.push(set);
        self.n_nodes.push(n);
        self.kappa_tilde.push(kappa_tilde);
        self.solver.push(solver);
        self.tol.push(tol);
        self.per_decade.push(pd);
        self.refine.push(refine);
        self.repeat.push(repeat);
        self.is_reference.push(reference);
        self.is_default.push(default);
        self.note.push("");
        self.ratio.push(if reference {
            4.0 + 0.2 * repeat as f64
        } else {
            1.0
        });
        self.cost.push(0.01);
        self.err.push(if reference { 0.0 } else { 3e-3 });
        self.exponent.push(f64::NAN);
        self.exponent_se.push(f64::NAN);
        self.series.len() - 1
    }

    fn measure(&mut self, i: usize, ratio: f64, err: f64) {
        (self.ratio[i], self.err[i]) = (ratio, err);
    }

    fn skip(&mut self, i: usize, note: &'static str) {
        (self.note[i], self.ratio[i], self.cost[i], self.err[i]) =
            (note, f64::NAN, f64::NAN, f64::NAN);
    }

    fn frame(self) -> DataFrame {
        let n = self.series.len();
        let arch: Vec<&str> = self
            .set
            .iter()
            .map(|s| {
                if s.starts_with("fcc") {
                    "fcc"
                } else {
                    "triangular"
                }
            })
            .collect();
        let steps: Vec<u64> = vec![14; n];
        let wall: Vec<f64> = self.cost.iter().map(|c| c * 14.0).collect();
        let err = |f: f64| -> Vec<f64> { self.err.iter().map(|e| e * f).collect() };
        df!(
            col::SERIES => self.series, col::SET => self.set, col::ARCH => arch,
            col::N_NODES => self.n_nodes, col::KAPPA_TILDE => self.kappa_tilde,
            col::SOLVER => self.solver, col::TOL => self.tol, col::PER_DECADE => self.per_decade,
            col::REFINE => self.refine, col::REPEAT => self.repeat,
            col::IS_REFERENCE => self.is_reference, col::IS_DEFAULT => self.is_default,
            col::NOTE => self.note, col::WALL_TIME_RATIO => self.ratio, col::WALL_TIME_S => wall,
            col::ITERATIONS => vec![100u64; n], col::GRAD_EVALS => vec![120u64; n],
            col::LINEAR_SOLVES => vec![30u64; n], col::STEPS => steps,
            col::N_UNCONVERGED => vec![0u64; n], col::COST_PER_STEP_S => self.cost,
            col::ERR_SIGMA_MAX => err(1.3), col::ERR_SIGMA_MEDIAN => err(0.4),
            col::ERR_TAU_MAX => err(2.0), col::ERR_TAU_MEDIAN => err(0.6),
            col::ERR_STIFFNESS_MAX => err(1.0), col::ERR_STIFFNESS_MEDIAN => err(0.3),
            col::ERR_G => err(0.1), col::ERR_GAMMA_0 => err(0.5), col::ERR_GAMMA_C => err(0.5),
            col::ERR_CHI => err(0.8), col::SCALING_EXPONENT => self.exponent,
            col::SCALING_EXPONENT_SE => self.exponent_se,
        )
        .expect("speed columns have equal length")
    }
}

/// A network view: segments of a w×w lattice (or random sticks for Mikado) undeformed and
/// affinely sheared to γ = 0.5, with a tension that grows along the stretched diagonal.
fn view(arch: &str) -> DataFrame {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut segs: Vec<(f64, f64, f64, f64)> = Vec::new();
    let w = 12;
    if arch == "mikado" {
        for _ in 0..120 {
            let (x, y, t) = (
                rng.random::<f64>() * w as f64,
                rng.random::<f64>() * w as f64,
                rng.random::<f64>() * std::f64::consts::PI,
            );
            segs.push((x, y, x + 3.0 * t.cos(), y + 3.0 * t.sin()));
        }
    } else {
        let h = 3f64.sqrt() / 2.0;
        for j in 0..w {
            for i in 0..w {
                let (x, y) = (i as f64 + 0.5 * (j % 2) as f64, j as f64 * h);
                for (dx, dy) in [(1.0, 0.0), (0.5, h), (-0.5, h)] {
                    if rng.random::<f64>() < 0.6 {
                        segs.push((x, y, x + dx, y + dy));
                    }
                }
            }
        }
    }
    let mut cols: [Vec<f64>; 6] = Default::default();
    let mut state = vec![];
    for (name, gamma) in [("undeformed", 0.0), ("strained", 0.5)] {
        for &(x0, y0, x1, y1) in &segs {
            let (dx, dy) = (x1 - x0, y1 - y0);
            let tension = gamma * dx * dy / (dx * dx + dy * dy).sqrt()
                + gamma * 0.05 * (rng.random::<f64>() - 0.5);
            for (c, v) in
                cols.iter_mut()
                    .zip([gamma, x0 + gamma * y0, y0, x1 + gamma * y1, y1, tension])
            {
                c.push(v);
            }
            state.push(name);
        }
    }
    let [gamma, x0, y0, x1, y1, tension] = cols;
    df!("state" => state, "gamma" => gamma, "x0" => x0, "y0" => y0, "x1" => x1, "y1" => y1, "tension" => tension).expect("view columns have equal length")
}

/// Rigidity rows (5 realizations × ±γ) per set of the first seven: the first tension at the
/// fixture's γ_c, the onset above it (FCC: a string first, on 5 of 200 fibers, the onset 1.6×
/// higher).
fn rigidity() -> DataFrame {
    let (mut set, mut arch, mut real) = (vec![], vec![], vec![]);
    let (mut tension, mut onset, mut fibers) = (vec![], vec![], vec![]);
    for (i, s) in SETS[..7].iter().enumerate() {
        let fcc = s.1.starts_with("fcc");
        for r in 0..5 {
            for d in [0.97, 1.03] {
                let g = gamma_c(s.2) * d * (1.0 + 0.01 * r as f64);
                set.push(s.0);
                arch.push(s.1);
                real.push(r as f64);
                tension.push(g);
                onset.push(g * if fcc { 1.6 } else { 1.0 + 0.01 * i as f64 });
                fibers.push(if fcc { 5.0 } else { 150.0 });
            }
        }
    }
    let n_fibers = vec![200.0; set.len()];
    df!(col::SET => set, col::ARCH => arch, col::REALIZATION => real,
        col::GAMMA_C_TENSION => tension, col::GAMMA_C_RIGID => onset,
        col::BACKBONE_FIBERS => fibers, col::N_FIBERS => n_fibers)
    .expect("rigidity columns have equal length")
}

/// The backbone of one network per architecture: the undeformed view's segments, every third
/// one taut with a tension share in (0, 1].
fn backbone() -> DataFrame {
    let mut out: Option<DataFrame> = None;
    for (set, arch) in [
        (sets::TRI_Z32, "triangular"),
        (sets::FCC, "fcc"),
        (sets::MIKADO, "mikado"),
    ] {
        let v = view(arch);
        let n = v.height() / 2;
        let v = v.slice(0, n);
        let share: Vec<f64> = (0..n)
            .map(|i| {
                if i % 3 == 0 {
                    1.0 / (1 + i % 7) as f64
                } else {
                    0.0
                }
            })
            .collect();
        let mut df = df!(
            col::SET => vec![set; n],
            col::ARCH => vec![arch; n],
            col::GAMMA => vec![0.2; n],
            col::FIBER => (0..n as u32).map(|i| i / 4).collect::<Vec<u32>>(),
            "x0" => v.column("x0").expect("view x0").clone().take_materialized_series(),
            "y0" => v.column("y0").expect("view y0").clone().take_materialized_series(),
            "x1" => v.column("x1").expect("view x1").clone().take_materialized_series(),
            "y1" => v.column("y1").expect("view y1").clone().take_materialized_series(),
            col::TENSION => share.clone(),
            "taut" => share.iter().map(|s| *s > 0.0).collect::<Vec<bool>>(),
        )
        .expect("backbone columns have equal length");
        out = Some(match out {
            Some(mut all) => {
                all.vstack_mut(&mut df).expect("same backbone columns");
                all
            }
            None => df,
        });
    }
    out.expect("three architectures")
}

/// Every table the figures read, synthetic.
/// One networks row per set: set, arch, size, L/l_c.
fn networks() -> DataFrame {
    let arch: Vec<&str> = SETS.iter().map(|s| s.1).collect();
    let l: Vec<f64> = SETS.iter().map(|s| s.2).collect();
    df!(
        col::SET => SIZES.iter().map(|s| s.0).collect::<Vec<_>>(),
        col::ARCH => arch,
        col::SIZE => SIZES.iter().map(|s| s.1).collect::<Vec<_>>(),
        col::L_OVER_LC => l,
    )
    .expect("networks columns have equal length")
}

pub fn synthetic() -> TableSet {
    let mut t = TableSet::new();
    t.insert("networks", networks());
    let (curves, observables) = curves_and_observables();
    t.insert("curves", curves);
    t.insert("observables", observables);
    t.insert("linear", linear());
    t.insert("fits", fits());
    t.insert("speed_vs_error", speed());
    t.insert("rigidity", rigidity());
    t.insert("backbone", backbone());
    for arch in ["triangular", "fcc", "mikado"] {
        t.insert(&format!("view_{arch}"), view(arch));
    }
    t
}
