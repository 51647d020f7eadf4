//! L-BFGS (Nocedal & Wright, Numerical Optimization, 2nd ed., Alg. 7.4 and 7.5): the two-loop
//! recursion over the last `memory` pairs (s, y), initial scaling H₀ = sᵀy / yᵀy, and a
//! strong-Wolfe line search (Alg. 3.5/3.6, cubic interpolation).
//!
//! Near convergence at κ̃ ~ 1e-8 the energy decrease of a step falls below the rounding of the
//! energy itself, so sufficient decrease cannot be verified from energies. The line search then
//! accepts a step whose energy is within rounding of E(0) when its directional derivative meets
//! the curvature condition (the "approximate Wolfe" idea of Hager & Zhang, SIAM J. Optim. 16,
//! 170 (2005)).

use std::collections::VecDeque;

use super::fire::{gradient_report, stopping_test};
use super::{Criterion, Minimizer, Problem, Report, Status};

/// L-BFGS parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Lbfgs {
    /// Number of stored (s, y) pairs.
    pub memory: usize,
    /// Sufficient-decrease (c₁) and curvature (c₂) constants of the strong Wolfe conditions.
    pub c1: f64,
    pub c2: f64,
    /// Trial steps per line search before it counts as failed.
    pub max_line_evals: usize,
}

impl Default for Lbfgs {
    fn default() -> Self {
        Lbfgs {
            memory: 10,
            c1: 1e-4,
            c2: 0.9,
            max_line_evals: 40,
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// One trial point of a line search: step, energy, directional derivative.
#[derive(Clone, Copy)]
struct Trial {
    a: f64,
    f: f64,
    df: f64,
}

/// Evaluates φ(α) = E(x + α d) and φ'(α), leaving the point in `xt` and its gradient in `gt`.
struct Line<'a> {
    p: &'a dyn Problem,
    x: &'a [f64],
    d: &'a [f64],
    xt: Vec<f64>,
    gt: Vec<f64>,
    evals: usize,
}

impl Line<'_> {
    fn eval(&mut self, a: f64) -> Trial {
        for ((xt, x), d) in self.xt.iter_mut().zip(self.x).zip(self.d) {
            *xt = x + a * d;
        }
        let f = self.p.energy_gradient(&self.xt, &mut self.gt);
        self.evals += 1;
        Trial {
            a,
            f,
            df: dot(&self.gt, self.d),
        }
    }
}

/// Minimizer of the cubic through two trial points (Nocedal & Wright Eq. 3.59),
/// safeguarded to the middle 80% of the interval; bisection where the cubic is degenerate.
fn cubic_step(lo: Trial, hi: Trial) -> f64 {
    let d1 = lo.df + hi.df - 3.0 * (lo.f - hi.f) / (lo.a - hi.a);
    let disc = d1 * d1 - lo.df * hi.df;
    let (left, right) = (lo.a.min(hi.a), lo.a.max(hi.a));
    let margin = 0.1 * (right - left);
    let mid = 0.5 * (left + right);
    if disc < 0.0 || !disc.is_finite() {
        return mid;
    }
    let d2 = (hi.a - lo.a).signum() * disc.sqrt();
    let a = hi.a - (hi.a - lo.a) * (hi.df + d2 - d1) / (hi.df - lo.df + 2.0 * d2);
    if a.is_finite() {
        a.clamp(left + margin, right - margin)
    } else {
        mid
    }
}

impl Lbfgs {
    /// Strong-Wolfe line search from φ(0) = `t0` with first trial step `a1`.
    /// Returns the accepted trial (its point and gradient are left in `line`), or None.
    fn line_search(&self, line: &mut Line, t0: Trial, a1: f64) -> Option<Trial> {
        let eps_f = 1e3 * f64::EPSILON * t0.f.abs();
        let decreases = |t: Trial| {
            t.f.is_finite() && (t.f <= t0.f + self.c1 * t.a * t0.df || t.f <= t0.f + eps_f)
        };
        let curvature = |t: Trial| t.df.abs() <= -self.c2 * t0.df;
        let mut prev = t0;
        let mut a = a1;
        while line.evals < self.max_line_evals {
            let t = line.eval(a);
            if !t.f.is_finite() || !t.df.is_finite() {
                // Too far: shrink towards the last finite point.
                a = 0.5 * (prev.a + a);
                continue;
            }
            if !decreases(t) || (prev.a > 0.0 && t.f > prev.f + eps_f) {
                return self.zoom(line, t0, prev, t, eps_f);
            }
            if curvature(t) {
                return Some(t);
            }
            if t.df >= 0.0 {
                return self.zoom(line, t0, t, prev, eps_f);
            }
            prev = t;
            a *= 4.0;
        }
        None
    }

    /// Nocedal & Wright Alg. 3.6: `lo` satisfies sufficient decrease, the minimizer lies
    /// between `lo` and `hi`.
    fn zoom(
        &self,
        line: &mut Line,
        t0: Trial,
        mut lo: Trial,
        mut hi: Trial,
        eps_f: f64,
    ) -> Option<Trial> {
        while line.evals < self.max_line_evals {
            let t = line.eval(cubic_step(lo, hi));
            let sufficient = t.f <= t0.f + self.c1 * t.a * t0.df || t.f <= t0.f + eps_f;
            if !t.f.is_finite() || !sufficient || t.f > lo.f + eps_f {
                hi = t;
                continue;
            }
            if t.df.abs() <= -self.c2 * t0.df {
                return Some(t);
            }
            if t.df * (hi.a - lo.a) >= 0.0 {
                hi = lo;
            }
            lo = t;
        }
        None
    }
}

/// The two-loop recursion: d = −H g with the stored pairs (s, y, ρ = 1/yᵀs).
fn two_loop(g: &[f64], pairs: &VecDeque<(Vec<f64>, Vec<f64>, f64)>, d: &mut [f64]) {
    for (di, gi) in d.iter_mut().zip(g) {
        *di = -gi;
    }
    let mut alphas = Vec::with_capacity(pairs.len());
    for (s, y, rho) in pairs.iter().rev() {
        let a = rho * dot(s, d);
        for (di, yi) in d.iter_mut().zip(y) {
            *di -= a * yi;
        }
        alphas.push(a);
    }
    if let Some((s, y, _)) = pairs.back() {
        let h0 = dot(s, y) / dot(y, y);
        d.iter_mut().for_each(|di| *di *= h0);
    }
    for ((s, y, rho), a) in pairs.iter().zip(alphas.iter().rev()) {
        let b = rho * dot(y, d);
        for (di, si) in d.iter_mut().zip(s) {
            *di += (a - b) * si;
        }
    }
}

impl Minimizer for Lbfgs {
    fn name(&self) -> &'static str {
        "lbfgs"
    }

    fn minimize(&mut self, p: &dyn Problem, x: &mut [f64], c: &Criterion) -> Report {
        let n = x.len();
        let mut g = vec![0.0; n];
        let mut d = vec![0.0; n];
        let mut energy = p.energy_gradient(x, &mut g);
        let mut grad_evals = 1;
        let mut pairs: VecDeque<(Vec<f64>, Vec<f64>, f64)> = VecDeque::with_capacity(self.memory);
        let mut it = 0;
        loop {
            let g_norm = dot(&g, &g).sqrt();
            let residual = match stopping_test(p, x, c, energy, g_norm, it, grad_evals) {
                Ok(r) => r,
                Err(done) => return done,
            };
            two_loop(&g, &pairs, &mut d);
            let mut slope = dot(&g, &d);
            if slope >= 0.0 || !slope.is_finite() {
                pairs.clear();
                two_loop(&g, &pairs, &mut d);
                slope = -g_norm * g_norm;
            }
            // Without curvature information the first step moves x by at most 1 (units of ℓ₀).
            let a1 = if pairs.is_empty() {
                (1.0 / g_norm).min(1.0)
            } else {
                1.0
            };
            let t0 = Trial {
                a: 0.0,
                f: energy,
                df: slope,
            };
            let mut line = Line {
                p,
                x,
                d: &d,
                xt: vec![0.0; n],
                gt: vec![0.0; n],
                evals: 0,
            };
            let accepted = self.line_search(&mut line, t0, a1);
            grad_evals += line.evals;
            let Some(t) = accepted else {
                if pairs.is_empty() {
                    return gradient_report(Status::Stalled, it, grad_evals, residual, energy);
                }
                // Retry from steepest descent with the memory discarded.
                pairs.clear();
                it += 1;
                continue;
            };
            let (xt, gt) = (line.xt, line.gt);
            let s: Vec<f64> = xt.iter().zip(x.iter()).map(|(a, b)| a - b).collect();
            let y: Vec<f64> = gt.iter().zip(&g).map(|(a, b)| a - b).collect();
            let sy = dot(&s, &y);
            if sy > f64::EPSILON * dot(&s, &s).sqrt() * dot(&y, &y).sqrt() {
                if pairs.len() == self.memory {
                    pairs.pop_front();
                }
                pairs.push_back((s, y, 1.0 / sy));
            }
            x.copy_from_slice(&xt);
            g = gt;
            energy = t.f;
            it += 1;
        }
    }
}

/// Generic test problems shared by the unit tests of the minimizers.
#[cfg(test)]
pub(crate) mod test_problems {
    use faer::sparse::{SparseColMat, Triplet};

    use crate::minimize::{Criterion, Minimizer, Problem, Report, Status};

    fn diagonal(d: &[f64]) -> SparseColMat<usize, f64> {
        let t: Vec<_> = d
            .iter()
            .enumerate()
            .map(|(i, &v)| Triplet::new(i, i, v))
            .collect();
        SparseColMat::try_new_from_triplets(d.len(), d.len(), &t).unwrap()
    }

    /// E = ½ Σ λ_i (x_i − 1)² with λ log-spaced from 1 down to 1/condition.
    pub struct Quadratic {
        pub lambda: Vec<f64>,
    }

    impl Quadratic {
        pub fn new(n: usize, condition: f64) -> Self {
            let lambda = (0..n)
                .map(|i| condition.powf(-(i as f64) / (n - 1) as f64))
                .collect();
            Quadratic { lambda }
        }
    }

    impl Problem for Quadratic {
        fn n_dof(&self) -> usize {
            self.lambda.len()
        }
        fn energy(&self, x: &[f64]) -> f64 {
            x.iter()
                .zip(&self.lambda)
                .map(|(x, l)| 0.5 * l * (x - 1.0) * (x - 1.0))
                .sum()
        }
        fn energy_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
            for ((g, x), l) in g.iter_mut().zip(x).zip(&self.lambda) {
                *g = l * (x - 1.0);
            }
            self.energy(x)
        }
        fn hessian(&self, _x: &[f64]) -> SparseColMat<usize, f64> {
            diagonal(&self.lambda)
        }
        fn force_scale(&self, _x: &[f64]) -> f64 {
            1.0
        }
    }

    /// The 2D Rosenbrock function (1 − x)² + 100 (y − x²)², minimum 0 at (1, 1).
    pub struct Rosenbrock;

    impl Problem for Rosenbrock {
        fn n_dof(&self) -> usize {
            2
        }
        fn energy(&self, x: &[f64]) -> f64 {
            (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
        }
        fn energy_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
            let w = x[1] - x[0] * x[0];
            g[0] = -2.0 * (1.0 - x[0]) - 400.0 * x[0] * w;
            g[1] = 200.0 * w;
            self.energy(x)
        }
        fn hessian(&self, x: &[f64]) -> SparseColMat<usize, f64> {
            let t = [
                Triplet::new(0, 0, 2.0 - 400.0 * (x[1] - 3.0 * x[0] * x[0])),
                Triplet::new(0, 1, -400.0 * x[0]),
                Triplet::new(1, 1, 200.0),
            ];
            SparseColMat::try_new_from_triplets(2, 2, &t).unwrap()
        }
        fn force_scale(&self, _x: &[f64]) -> f64 {
            1.0
        }
    }

    /// An open chain of springs E = ½ Σ k_i (x_{i+1} − x_i − d_i)²: a rigid translation is a
    /// zero mode, so the Hessian is singular and the minimum is a line.
    pub struct Chain {
        pub k: Vec<f64>,
        pub d: Vec<f64>,
    }

    impl Chain {
        pub fn new(n_springs: usize) -> Self {
            let k = (0..n_springs)
                .map(|i| 1.0 + 99.0 * ((i * 7) % n_springs) as f64 / n_springs as f64)
                .collect();
            let d = (0..n_springs)
                .map(|i| ((i * 3) % 5) as f64 * 0.1 - 0.2)
                .collect();
            Chain { k, d }
        }
        pub fn extension(&self, x: &[f64], i: usize) -> f64 {
            x[i + 1] - x[i] - self.d[i]
        }
    }

    impl Problem for Chain {
        fn n_dof(&self) -> usize {
            self.k.len() + 1
        }
        fn energy(&self, x: &[f64]) -> f64 {
            (0..self.k.len())
                .map(|i| 0.5 * self.k[i] * self.extension(x, i).powi(2))
                .sum()
        }
        fn energy_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
            g.fill(0.0);
            for i in 0..self.k.len() {
                let f = self.k[i] * self.extension(x, i);
                g[i + 1] += f;
                g[i] -= f;
            }
            self.energy(x)
        }
        fn hessian(&self, _x: &[f64]) -> SparseColMat<usize, f64> {
            let mut t = Vec::new();
            for (i, &k) in self.k.iter().enumerate() {
                t.extend([
                    Triplet::new(i, i, k),
                    Triplet::new(i + 1, i + 1, k),
                    Triplet::new(i, i + 1, -k),
                ]);
            }
            SparseColMat::try_new_from_triplets(self.n_dof(), self.n_dof(), &t).unwrap()
        }
        fn force_scale(&self, _x: &[f64]) -> f64 {
            1.0
        }
    }

    /// Energy NaN everywhere.
    pub struct NotFinite;

    impl Problem for NotFinite {
        fn n_dof(&self) -> usize {
            1
        }
        fn energy(&self, _x: &[f64]) -> f64 {
            f64::NAN
        }
        fn energy_gradient(&self, _x: &[f64], g: &mut [f64]) -> f64 {
            g[0] = f64::NAN;
            f64::NAN
        }
        fn hessian(&self, _x: &[f64]) -> SparseColMat<usize, f64> {
            diagonal(&[f64::NAN])
        }
        fn force_scale(&self, _x: &[f64]) -> f64 {
            1.0
        }
    }

    /// |∇E|₂ at x, recomputed independently of the solver.
    pub fn grad_norm(p: &dyn Problem, x: &[f64]) -> f64 {
        let mut g = vec![0.0; x.len()];
        p.energy_gradient(x, &mut g);
        g.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    fn crit(tol: f64, max_iter: usize) -> Criterion {
        Criterion {
            tol,
            abs_floor: 1e-14,
            max_iter,
        }
    }

    /// The quadratic with condition number 1e8 is solved to |g| ≤ 1e-10, honestly reported.
    pub fn check_ill_conditioned_quadratic(m: &mut dyn Minimizer, max_iter: usize) -> Report {
        let p = Quadratic::new(50, 1e8);
        let mut x = vec![0.0; 50];
        let r = m.minimize(&p, &mut x, &crit(1e-10, max_iter));
        assert_eq!(r.status, Status::Converged, "{r:?}");
        assert!(grad_norm(&p, &x) <= 1e-10);
        assert_eq!(r.energy, p.energy(&x));
        // The stiffest direction is resolved to |g_i|/λ_i ≤ 1e-10.
        assert!((x[0] - 1.0).abs() <= 1e-10);
        assert!(r.grad_evals > r.iterations);
        r
    }

    /// The Rosenbrock minimum (1, 1) from the classic start (−1.2, 1).
    pub fn check_rosenbrock(m: &mut dyn Minimizer, max_iter: usize) -> Report {
        let mut x = vec![-1.2, 1.0];
        let r = m.minimize(&Rosenbrock, &mut x, &crit(1e-10, max_iter));
        assert_eq!(r.status, Status::Converged, "{r:?}");
        assert!(
            (x[0] - 1.0).abs() < 1e-8 && (x[1] - 1.0).abs() < 1e-8,
            "{x:?}"
        );
        r
    }

    /// On the spring chain the zero mode (the mean of x) is untouched: the forces sum to zero,
    /// and so does every step built from them.
    pub fn check_zero_mode(m: &mut dyn Minimizer, max_iter: usize) {
        let p = Chain::new(30);
        let mut x = vec![0.0; 31];
        let r = m.minimize(&p, &mut x, &crit(1e-12, max_iter));
        assert_eq!(r.status, Status::Converged, "{r:?}");
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        assert!(mean.abs() < 1e-12, "mean drifted to {mean}");
        for i in 0..30 {
            assert!(p.extension(&x, i).abs() < 1e-12);
        }
    }

    /// Out of iterations: `MaxIterations` with the true residual.
    pub fn check_max_iterations(m: &mut dyn Minimizer, max_iter: usize) {
        let mut x = vec![-1.2, 1.0];
        let r = m.minimize(&Rosenbrock, &mut x, &crit(1e-10, max_iter));
        assert_eq!(r.status, Status::MaxIterations);
        assert_eq!(r.iterations, max_iter);
        assert!(r.residual > 1e-10);
        assert_eq!(r.residual, grad_norm(&Rosenbrock, &x));
    }

    /// A NaN energy is `NonFinite`.
    pub fn check_non_finite(m: &mut dyn Minimizer) {
        let mut x = vec![0.0];
        assert_eq!(
            m.minimize(&NotFinite, &mut x, &crit(1e-10, 10)).status,
            Status::NonFinite
        );
    }
}

#[cfg(test)]
mod tests {
    use super::test_problems::*;
    use super::*;

    #[test]
    fn converges_on_a_quadratic_with_condition_number_1e8() {
        eprintln!(
            "lbfgs quadratic 1e8: {:?}",
            check_ill_conditioned_quadratic(&mut Lbfgs::default(), 100_000)
        );
    }

    #[test]
    fn finds_the_rosenbrock_minimum() {
        eprintln!(
            "lbfgs rosenbrock: {:?}",
            check_rosenbrock(&mut Lbfgs::default(), 10_000)
        );
    }

    #[test]
    fn zero_mode_is_left_untouched() {
        check_zero_mode(&mut Lbfgs::default(), 100_000);
    }

    #[test]
    fn reports_max_iterations_honestly() {
        check_max_iterations(&mut Lbfgs::default(), 3);
    }

    #[test]
    fn reports_non_finite() {
        check_non_finite(&mut Lbfgs::default());
    }
}
