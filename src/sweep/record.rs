//! Recorded adaptive refinement (issue 16): where the curve changes quickly between two
//! recorded strains, the interval is bisected (geometric midpoint in |γ|) and the midpoint is
//! recorded too, recursively, so that a stiffening window narrower than one grid interval still
//! holds many recorded strains while smooth stretches keep the coarse grid.
//!
//! Quasi-static path consistency: when an interval is bisected its first attempt at the end
//! point is discarded (its work is carried to the end point's row) and the end point is
//! re-reached from the recorded midpoint state.
//!
//! Probes (session 12): from a state at the K floor (a floppy κ = 0 network), an attempt that
//! could still be bisected runs with an iteration cap, and one that reaches the cap is bisected
//! like a jump without being finished: there it can only end rigid (a jump, bisected anyway)
//! or as a floppy relaxation slower than any measured one (then bisecting records one more
//! strain). Every recorded state is one the uncapped rule would reach wherever floppy
//! relaxations finish within the cap.

use std::ops::AddAssign;

use anyhow::Result;

use super::error::ProtocolError;

/// When to insert recorded strains. Default bounds (`RecordRule::default`), justified on the
/// paper profile's curves at 6 strains per decade (grid ratio 10^{1/6} = 1.468, Δln γ = 0.384):
/// - `max_dln_stiffness = 0.5`: on tri_z32 at κ̃ = 1e-6 the stiffening window γ₀ … γ_c =
///   0.106 … 0.143 lies inside one grid interval (0.100 … 0.147), where K/G rises from 2.6 to
///   ~1,200 (Δln K ≈ 6.1). At most 0.5 per recorded step needs ≥ 13 steps across it; bisection
///   reaches depth 4 (16 subintervals of Δln γ = 0.024, about 12 of them inside the window)
///   wherever K grows at that average rate, deeper where it grows faster: at least 8 recorded
///   strains strictly inside (γ₀, γ_c).
/// - `max_dln_secant = 0.5` on the secant modulus σ/γ: a straight line σ = Gγ never triggers
///   (a bound on Δln σ itself would bisect every linear interval of a grid coarser than e^0.5
///   per step); a jump of σ between minima at unchanged K does.
/// - `max_depth = 5`: 2⁵ = 32 subintervals per grid interval, so a κ = 0 rigidity jump is
///   bracketed within 10^{1/(6·32)} − 1 = 1.2% at 6 per decade (1.8% at 4 per decade), below
///   the 2% γ_c bracket of `analysis::curve::rigidity`; and depth ≥ 4 for the window above.
/// - `stiffness_floor = 1e-8`: K and σ/γ below 1e-8 G_aff count as 1e-8 G_aff, so ln K is
///   defined for K ≤ 0, NaN and rounding-level K. Measured on the paper store: floppy κ = 0
///   steps have |K| ≤ 6.6e-9 G_aff (Mikado; ≤ 1e-10 G_aff on lattices, ≤ 3e-14 FCC), while every
///   κ̃ ≥ 1e-6 curve has K ≥ 9e-6 G_aff and a κ = 0 network that turns rigid jumps to
///   K ≥ 0.047 G_aff: rounding noise never triggers a bisection, the rigidity jump always does.
///
/// - `probe_iters = 500`: floppy κ = 0 relaxations of the paper store (897 recorded rows at the
///   K floor, sessions 7–11, every family) took at most 253 Newton iterations (p99: 50); a
///   κ = 0 network's first rigid state took 2,500–5,000 from its floppy neighbour (W = 32,
///   tri_z36 r0: 4,387), and the rule used to discard up to `max_depth` such attempts per
///   rigidity jump (29,851 iterations at one recorded strain).
///
/// The rule reads the curve (and, from the floor, whether the probe finished): a relaxation
/// that did not converge is the business of the unrecorded substeps of `SweepProtocol::refine`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordRule {
    /// Largest |Δ ln K| between consecutive recorded strains.
    pub max_dln_stiffness: f64,
    /// Largest |Δ ln(σ/γ)| (secant modulus) between consecutive recorded strains.
    pub max_dln_secant: f64,
    /// At most 2^max_depth recorded subintervals per grid interval.
    pub max_depth: usize,
    /// Floor of K and σ/γ in units of the network's affine modulus G_aff.
    pub stiffness_floor: f64,
    /// Iteration cap of a probe: an attempt from a state at the K floor (module doc).
    pub probe_iters: usize,
}

impl Default for RecordRule {
    fn default() -> Self {
        RecordRule {
            max_dln_stiffness: 0.5,
            max_dln_secant: 0.5,
            max_depth: 5,
            stiffness_floor: 1e-8,
            probe_iters: 500,
        }
    }
}

/// Deeper than this a grid interval would hold over 4096 recorded strains.
pub const MAX_RECORD_DEPTH: usize = 12;

/// What the rule reads of a relaxed state: signed γ, σ and the path modulus K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub gamma: f64,
    pub sigma: f64,
    pub stiffness: f64,
}

impl RecordRule {
    /// Checks every bound against its allowed range.
    pub fn validate(&self) -> Result<(), ProtocolError> {
        let bad = |parameter, value: String, allowed| {
            Err(ProtocolError {
                parameter,
                value,
                allowed,
            })
        };
        let positive = |v: f64| v > 0.0 && v.is_finite();
        if !positive(self.max_dln_stiffness) {
            return bad(
                "max_dln_stiffness",
                self.max_dln_stiffness.to_string(),
                "a finite number > 0",
            );
        }
        if !positive(self.max_dln_secant) {
            let v = self.max_dln_secant.to_string();
            return bad("max_dln_secant", v, "a finite number > 0");
        }
        if self.max_depth > MAX_RECORD_DEPTH {
            let v = self.max_depth.to_string();
            return bad("max_depth", v, "0 ≤ max_depth ≤ 12");
        }
        if !(self.stiffness_floor > 0.0 && self.stiffness_floor < 1.0) {
            return bad(
                "stiffness_floor",
                self.stiffness_floor.to_string(),
                "0 < stiffness_floor < 1",
            );
        }
        if self.probe_iters == 0 {
            return bad("probe_iters", "0".into(), "an integer ≥ 1");
        }
        Ok(())
    }

    /// Whether an attempt from `a` is a probe: K at the floor (`g_aff` its scale).
    pub fn probes_from(&self, a: Point, g_aff: f64) -> bool {
        a.stiffness <= self.stiffness_floor * g_aff
    }

    /// Whether the step a → b changes ln K or ln(σ/γ) by more than the bounds; `g_aff` is the
    /// network's affine modulus (the scale of `stiffness_floor`).
    pub fn exceeded(&self, a: Point, b: Point, g_aff: f64) -> bool {
        let floor = self.stiffness_floor * g_aff;
        let ln = |x: f64| x.max(floor).ln();
        let secant = |p: Point| {
            if p.gamma == 0.0 {
                p.stiffness
            } else {
                p.sigma / p.gamma
            }
        };
        (ln(b.stiffness) - ln(a.stiffness)).abs() > self.max_dln_stiffness
            || (ln(secant(b)) - ln(secant(a))).abs() > self.max_dln_secant
    }
}

/// Dense recording across the stiffening window (issue 16): a claim on W = (γ₀, γ_c) needs
/// ≥ 8 recorded strains inside it, and a bound on Δ ln K alone gives 1–2 where K rises only by
/// a factor of a few across W (ci tri_z38, κ̃ = 1e-4: W = 0.029 … 0.036). The window opens at
/// the first recorded strain where K ≥ `onset_ratio` · K(γ_min) (below K = 2G, so before γ₀)
/// and closes at |γ| = `gamma_end`, the largest first-rigid strain of the family's κ = 0
/// sweeps (≥ their median γ_c); from the opening strain γ_open on, steps are at most
/// Δ ln γ = ln(gamma_end/γ_open)/`points`, recorded as inserted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowRule {
    pub onset_ratio: f64,
    pub gamma_end: f64,
    pub points: usize,
}

impl WindowRule {
    /// The window rule of the pipeline for a family whose κ = 0 sweeps first turn rigid at
    /// `gamma_end` (at most): opens at 1.5 K(γ_min), 16 steps from there to `gamma_end`.
    pub fn up_to(gamma_end: f64) -> Self {
        WindowRule {
            onset_ratio: 1.5,
            gamma_end,
            points: 16,
        }
    }
}

/// A sweep's progress through its window: K(γ_min) once seen, the step bound once open.
#[derive(Clone, Copy, Debug)]
pub struct WindowState {
    rule: WindowRule,
    stiffness_ref: Option<f64>,
    max_dln_gamma: Option<f64>,
}

impl WindowState {
    pub fn new(rule: WindowRule) -> Self {
        WindowState {
            rule,
            stiffness_ref: None,
            max_dln_gamma: None,
        }
    }

    /// Reads one recorded point: the first sets K(γ_min); the window opens at the first with
    /// K ≥ onset_ratio · K(γ_min) below gamma_end.
    pub fn observe(&mut self, p: Point) {
        let g = p.gamma.abs();
        match self.stiffness_ref {
            None => self.stiffness_ref = Some(p.stiffness),
            Some(stiffness_ref) if self.max_dln_gamma.is_none() && stiffness_ref > 0.0 => {
                if p.stiffness >= self.rule.onset_ratio * stiffness_ref
                    && g > 0.0
                    && g < self.rule.gamma_end
                {
                    let n = self.rule.points.max(1) as f64;
                    self.max_dln_gamma = Some((self.rule.gamma_end / g).ln() / n);
                }
            }
            _ => {}
        }
    }

    /// The strains strictly between `from` and `to` (one sign) to record first: equal steps in
    /// ln |γ| of at most the window's bound, while the window is open and |from| < gamma_end.
    pub fn substeps(&self, from: f64, to: f64) -> Vec<f64> {
        let Some(d) = self.max_dln_gamma else {
            return Vec::new();
        };
        if !(from != 0.0 && from.abs() < self.rule.gamma_end && to.abs() > from.abs()) {
            return Vec::new();
        }
        let span = (to / from).ln();
        let n = (span / d).ceil() as usize;
        (1..n)
            .map(|i| from * (span * i as f64 / n as f64).exp())
            .collect()
    }
}

/// The geometric midpoint of two strains of one sign in |γ| (the arithmetic one from γ = 0).
pub fn log_midpoint(from: f64, to: f64) -> f64 {
    if from == 0.0 {
        0.5 * to
    } else {
        to.signum() * (from * to).abs().sqrt()
    }
}

/// A quasi-static path the rule refines: the sweep, or a synthetic curve in tests.
pub trait Path {
    type State;
    /// Work of one attempt (iterations, wall time), summed into the recorded row.
    type Work: Default + AddAssign;
    /// The state at applied shear `target`, reached from `from` within at most `cap`
    /// iterations per relaxation when given.
    fn step(
        &mut self,
        from: &Self::State,
        target: f64,
        cap: Option<usize>,
    ) -> Result<(Self::State, Self::Work)>;
    /// Whether `s` ended at its iteration cap unconverged.
    fn capped(&self, s: &Self::State) -> bool;
    fn point(&self, s: &Self::State) -> Point;
    /// Records a state with the work that produced it and whether it was inserted.
    fn record(&mut self, s: &Self::State, work: Self::Work, inserted: bool);
}

/// Reaches grid strain `target` from the recorded state `from`, records it and returns it;
/// with a rule, bisects the interval first where the rule is exceeded (see the module doc).
pub fn reach<P: Path>(
    path: &mut P,
    rule: Option<&RecordRule>,
    g_aff: f64,
    from: &P::State,
    target: f64,
) -> Result<P::State> {
    reach_at(
        path,
        rule,
        g_aff,
        from,
        target,
        0,
        P::Work::default(),
        false,
    )
}

/// As [`reach`], recording `target` as an inserted strain (a window substep).
pub fn reach_inserted<P: Path>(
    path: &mut P,
    rule: Option<&RecordRule>,
    g_aff: f64,
    from: &P::State,
    target: f64,
) -> Result<P::State> {
    reach_at(path, rule, g_aff, from, target, 0, P::Work::default(), true)
}

#[allow(clippy::too_many_arguments)]
fn reach_at<P: Path>(
    path: &mut P,
    rule: Option<&RecordRule>,
    g_aff: f64,
    from: &P::State,
    target: f64,
    depth: usize,
    carried: P::Work,
    inserted: bool,
) -> Result<P::State> {
    let open = rule.filter(|r| depth < r.max_depth);
    let probe = open.filter(|r| r.probes_from(path.point(from), g_aff));
    let (s, mut work) = path.step(from, target, probe.map(|r| r.probe_iters))?;
    work += carried;
    let bisect = (probe.is_some() && path.capped(&s))
        || open.is_some_and(|r| r.exceeded(path.point(from), path.point(&s), g_aff));
    if !bisect {
        path.record(&s, work, inserted);
        return Ok(s);
    }
    // The attempt at `target` is discarded; its work goes to the row recorded there.
    let mid = log_midpoint(path.point(from).gamma, target);
    let fresh = P::Work::default();
    let m = reach_at(path, rule, g_aff, from, mid, depth + 1, fresh, true)?;
    reach_at(path, rule, g_aff, &m, target, depth + 1, work, inserted)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic curve σ(γ), K(γ) standing in for the sweep; work = attempts, or with
    /// `cost = Some((n, level))`, iterations: n per attempt at a strain with K > level (at most
    /// the cap), 1 per other attempt.
    struct Curve<F: Fn(f64) -> (f64, f64)> {
        f: F,
        recorded: Vec<(f64, usize, bool)>,
        cost: Option<(usize, f64)>,
    }

    impl<F: Fn(f64) -> (f64, f64)> Path for Curve<F> {
        type State = (f64, bool);
        type Work = usize;
        fn step(
            &mut self,
            _: &(f64, bool),
            t: f64,
            cap: Option<usize>,
        ) -> Result<((f64, bool), usize)> {
            let Some((cost, _)) = self.cost.filter(|c| (self.f)(t).1 > c.1) else {
                return Ok(((t, false), 1));
            };
            let cap = cap.unwrap_or(usize::MAX);
            Ok(((t, cost > cap), cost.min(cap)))
        }
        fn capped(&self, s: &(f64, bool)) -> bool {
            s.1
        }
        fn point(&self, s: &(f64, bool)) -> Point {
            let (sigma, stiffness) = (self.f)(s.0);
            Point {
                gamma: s.0,
                sigma,
                stiffness,
            }
        }
        fn record(&mut self, s: &(f64, bool), work: usize, inserted: bool) {
            self.recorded.push((s.0, work, inserted));
        }
    }

    fn run_costed<F: Fn(f64) -> (f64, f64)>(
        f: F,
        grid: &[f64],
        rule: &RecordRule,
        cost: Option<(usize, f64)>,
    ) -> Curve<F> {
        let mut c = Curve {
            f,
            recorded: Vec::new(),
            cost,
        };
        let mut at = (0.0, false);
        for &g in grid {
            at = reach(&mut c, Some(rule), 1.0, &at, g).unwrap();
        }
        c
    }

    fn run<F: Fn(f64) -> (f64, f64)>(f: F, grid: &[f64], rule: &RecordRule) -> Curve<F> {
        run_costed(f, grid, rule, None)
    }

    fn grid() -> Vec<f64> {
        super::super::protocol::StrainGrid {
            gamma_min: 1e-3,
            gamma_max: 1.0,
            per_decade: 6,
        }
        .steps()
    }

    #[test]
    fn a_straight_line_keeps_the_grid() {
        let c = run(|g| (0.3 * g, 0.3), &grid(), &RecordRule::default());
        let gammas: Vec<f64> = c.recorded.iter().map(|r| r.0).collect();
        assert_eq!(gammas, grid());
        assert!(c.recorded.iter().all(|r| !r.2 && r.1 == 1));
    }

    #[test]
    fn a_steep_rise_gets_recorded_strains_and_keeps_the_rest_of_the_grid() {
        // K/G from 1 to ~1,200 between γ₀ = 0.106 and γ_c = 0.143 (as tri_z32 at κ̃ = 1e-6),
        // exponential in γ there, linear elsewhere.
        let (g0, gc) = (0.106f64, 0.143f64);
        let rate = 1200f64.ln() / (gc - g0);
        let stiffness = move |g: f64| (rate * (g.clamp(g0, gc) - g0)).exp();
        let sigma = move |g: f64| {
            let s = |x: f64| x.min(g0) + ((rate * (x.clamp(g0, gc) - g0)).exp() - 1.0) / rate;
            s(g) + stiffness(gc) * (g - gc).max(0.0)
        };
        let rule = RecordRule::default();
        let c = run(move |g| (sigma(g), stiffness(g)), &grid(), &rule);
        let inside = c.recorded.iter().filter(|r| r.0 > g0 && r.0 < gc).count();
        assert!(inside >= 8, "{inside} recorded strains inside (γ₀, γ_c)");
        assert!(
            c.recorded
                .iter()
                .filter(|r| r.0 > g0 && r.0 < gc)
                .all(|r| r.2)
        );
        // Every grid strain is recorded once, not inserted; nothing is inserted far from the rise.
        let grid_rows: Vec<f64> = c.recorded.iter().filter(|r| !r.2).map(|r| r.0).collect();
        assert_eq!(grid_rows, grid());
        assert!(
            c.recorded
                .iter()
                .filter(|r| r.2)
                .all(|r| r.0 > 0.09 && r.0 < 0.2)
        );
        assert!(c.recorded.windows(2).all(|w| w[1].0 > w[0].0));
        // Between consecutive recorded strains the bounds hold (depth was not exhausted).
        for w in c.recorded.windows(2) {
            let p = |g| c.point(&(g, false));
            assert!(!rule.exceeded(p(w[0].0), p(w[1].0), 1.0), "{:?}", w);
        }
        // Discarded attempts are counted: total work = recorded rows + discarded end points.
        let work: usize = c.recorded.iter().map(|r| r.1).sum();
        let inserted = c.recorded.iter().filter(|r| r.2).count();
        assert_eq!(work, c.recorded.len() + inserted);
    }

    const JUMP_AT: f64 = 0.1234;

    /// (σ, K) of a rigidity jump at γ = `JUMP_AT` from rounding-level K to 0.1.
    fn jump(g: f64) -> (f64, f64) {
        if g < JUMP_AT {
            (1e-14 * g, -1e-15)
        } else {
            (0.1 * (g - JUMP_AT), 0.1)
        }
    }

    #[test]
    fn depth_bounds_the_insertions_at_a_jump() {
        // A rigidity jump from rounding-level K to 0.1: bisected to max_depth, one jump
        // interval per level, each level inserting one midpoint (plus its neighbour's).
        let (gc, f) = (JUMP_AT, jump);
        let rule = RecordRule::default();
        let c = run(f, &grid(), &rule);
        let inserted: Vec<f64> = c.recorded.iter().filter(|r| r.2).map(|r| r.0).collect();
        assert!(inserted.len() >= rule.max_depth && inserted.len() < 2usize.pow(5));
        let below = c.recorded.iter().filter(|r| r.0 < gc).last().unwrap().0;
        let above = c.recorded.iter().find(|r| r.0 >= gc).unwrap().0;
        assert!(above / below - 1.0 <= 10f64.powf(1.0 / (6.0 * 32.0)) - 1.0 + 1e-12);
    }

    #[test]
    fn probes_from_the_floor_record_the_same_strains_for_less_work() {
        // The jump above, each rigid attempt costing 4,000 iterations: the unprobed rule
        // discards max_depth of them at the first rigid strain; probes stop each at the cap.
        let f = jump;
        let probed = RecordRule::default();
        let unprobed = RecordRule {
            probe_iters: usize::MAX,
            ..probed
        };
        let a = run_costed(f, &grid(), &probed, Some((4000, 1e-8)));
        let b = run_costed(f, &grid(), &unprobed, Some((4000, 1e-8)));
        let strains = |c: &Curve<_>| c.recorded.iter().map(|r| (r.0, r.2)).collect::<Vec<_>>();
        assert_eq!(strains(&a), strains(&b));
        let work = |c: &Curve<_>| c.recorded.iter().map(|r| r.1).sum::<usize>();
        let saved = probed.max_depth * (4000 - probed.probe_iters);
        assert_eq!(work(&b) - work(&a), saved, "{} vs {}", work(&a), work(&b));
    }

    #[test]
    fn slow_floppy_relaxations_cost_at_most_a_full_bisection_tree() {
        // The hard case of the probes: a floppy curve (K at the floor) whose every attempt
        // takes 4,000 iterations. Each probe reaches the cap, so each grid interval is bisected
        // to max_depth on both sides: 2^max_depth − 1 inserted strains, each a valid state of
        // the path, every leaf one full relaxation.
        let rule = RecordRule::default();
        let c = run_costed(|g| (1e-9 * g, 1e-9), &grid()[..2], &rule, Some((4000, 0.0)));
        let per_interval = 2usize.pow(rule.max_depth as u32) - 1;
        assert_eq!(c.recorded.iter().filter(|r| r.2).count(), 2 * per_interval);
        assert!(c.recorded.iter().all(|r| r.1 >= 4000));
    }

    #[test]
    fn bad_bounds_are_named() {
        let r = RecordRule {
            max_depth: 13,
            ..RecordRule::default()
        };
        assert_eq!(r.validate().unwrap_err().parameter, "max_depth");
        let r = RecordRule {
            stiffness_floor: 0.0,
            ..RecordRule::default()
        };
        assert_eq!(r.validate().unwrap_err().parameter, "stiffness_floor");
        let r = RecordRule {
            max_dln_stiffness: f64::NAN,
            ..RecordRule::default()
        };
        assert_eq!(r.validate().unwrap_err().parameter, "max_dln_stiffness");
        let r = RecordRule {
            probe_iters: 0,
            ..RecordRule::default()
        };
        assert_eq!(r.validate().unwrap_err().parameter, "probe_iters");
        assert!(RecordRule::default().validate().is_ok());
    }

    /// A recorded point with secant modulus K.
    fn pt(gamma: f64, stiffness: f64) -> Point {
        Point {
            gamma,
            sigma: stiffness * gamma,
            stiffness,
        }
    }

    #[test]
    fn the_window_opens_before_the_onset_and_records_its_points() {
        let mut w = WindowState::new(WindowRule::up_to(0.2));
        w.observe(pt(1e-3, 1.0));
        assert!(w.substeps(0.01, 0.02).is_empty(), "closed before K rises");
        w.observe(pt(0.02, 1.2));
        assert!(w.substeps(0.02, 0.04).is_empty());
        w.observe(pt(0.05, 1.6));
        // Open at 0.05: steps ≤ ln(0.2/0.05)/16 = 0.0866, so 0.05 → 0.09 (ln 1.8 = 0.588)
        // takes 7 steps, 6 strains between.
        let s = w.substeps(0.05, 0.09);
        assert_eq!(s.len(), 6, "{s:?}");
        assert!(s.windows(2).all(|p| (p[1] / p[0]).ln() <= 0.0867));
        // Negative shear: the same strains with their sign; beyond gamma_end, none.
        assert_eq!(w.substeps(-0.05, -0.09).len(), 6);
        assert!(w.substeps(-0.05, -0.09)[0] < 0.0);
        assert!(w.substeps(0.2, 0.3).is_empty());
        // Nearly the whole window (ln 3.8 = 15.4 bounds): 16 steps, 15 strains between.
        assert_eq!(w.substeps(0.05, 0.19).len(), 15);
    }

    #[test]
    fn a_window_that_would_open_beyond_gamma_end_stays_closed() {
        let mut w = WindowState::new(WindowRule::up_to(0.1));
        w.observe(pt(1e-3, 1.0));
        w.observe(pt(0.5, 3.0));
        assert!(w.substeps(0.5, 1.0).is_empty() && w.substeps(0.05, 0.08).is_empty());
    }
}
