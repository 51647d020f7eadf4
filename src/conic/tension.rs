//! The tension-only energy of one cable, (μ/2ℓ_c) max(|y| − ℓ_c, 0)² (docs/model.md, "κ = 0 as a
//! cone program"): its value, gradient and Hessian, for the polish (`energy`) and the linear
//! response (`stiffness`).

use super::cones::norm;
use super::polish::CableTerms;

/// The tension-only Hessian of cable c at its vector `d` and tension `t`, 3×3.
pub fn cable_hessian(mu: f64, rest: f64, d: &[f64; 3], t: f64) -> [[f64; 3]; 3] {
    let len = norm(d);
    let (axial, transverse) = (mu / rest, t / len);
    let mut h = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let tt = d[i] * d[j] / (len * len);
            h[i][j] = axial * tt + transverse * (f64::from(i == j) - tt);
        }
    }
    h
}

/// Slack cables within this stretch (relative to ℓ_c) of taut keep their axial stiffness in
/// the polish's Hessian, so that a step does not stretch them unopposed (measured on tri_z38
/// W = 64 at γ = 0.32: 1 step to force balance with it, 3 steps stuck at 1e-11 without).
pub const NEAR_TAUT: f64 = 1e-6;

/// The tension-only energy (μ/2ℓ_c) max(|y| − ℓ_c, 0)² of each cable.
pub struct TensionOnly<'a> {
    pub mu: f64,
    pub rest: &'a [f64],
}

impl CableTerms for TensionOnly<'_> {
    fn value(&self, c: usize, y: &[f64; 3]) -> f64 {
        let stretch = (norm(y) - self.rest[c]).max(0.0);
        0.5 * self.mu * stretch * stretch / self.rest[c]
    }
    fn gradient(&self, c: usize, y: &[f64; 3]) -> [f64; 3] {
        let len = norm(y);
        let t = self.mu * (len - self.rest[c]).max(0.0) / self.rest[c];
        y.map(|v| if t > 0.0 { t * v / len } else { 0.0 })
    }
    fn hessian(&self, c: usize, y: &[f64; 3]) -> Option<[[f64; 3]; 3]> {
        let (len, l) = (norm(y), self.rest[c]);
        let t = self.mu * (len - l).max(0.0) / l;
        (len > l * (1.0 - NEAR_TAUT)).then(|| cable_hessian(self.mu, l, y, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tension_only_gradient_and_hessian_match_finite_differences() {
        let rest = [1.0, 2.0];
        let t = TensionOnly {
            mu: 1.7,
            rest: &rest,
        };
        let h = 1e-6;
        // A stretched vector of cable 0, a slack one of cable 1 (zero everything).
        for (c, y) in [(0, [0.9, 0.7, -0.3]), (1, [0.9, 0.7, -0.3])] {
            let g = t.gradient(c, &y);
            for k in 0..3 {
                let (mut yp, mut ym) = (y, y);
                yp[k] += h;
                ym[k] -= h;
                let fd = (t.value(c, &yp) - t.value(c, &ym)) / (2.0 * h);
                assert!((g[k] - fd).abs() < 1e-8, "c {c}: ∂{k} {} vs {fd}", g[k]);
                let (gp, gm) = (t.gradient(c, &yp), t.gradient(c, &ym));
                for i in 0..3 {
                    let fd = (gp[i] - gm[i]) / (2.0 * h);
                    let hess = t.hessian(c, &y).map_or(0.0, |m| m[i][k]);
                    assert!(
                        (hess - fd).abs() < 1e-7,
                        "c {c}: H[{i}][{k}] {hess} vs {fd}"
                    );
                }
            }
        }
    }
}
