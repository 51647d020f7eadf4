//! The energy of one term in bond space (paper Eq. 3, discrete form), with its gradient and
//! Hessian with respect to the segment vectors it depends on.
//!
//! Stretching of segment j: (μ/2) ℓ_j λ_j², λ_j = (|d_j| − ℓ_j)/ℓ_j, i.e. μ δ²/(2ℓ) with
//! δ = |d| − ℓ. δ is computed without cancellation as (2 D⁰·e + |e|²)/(|d| + |D⁰|) + (|D⁰| − ℓ)
//! with e = d − D⁰, so tiny strains (κ̃ = 1e-8, γ = 1e-3) keep their digits.
//! Bending at a hinge: κ/(2 l) |t̂₂ − t̂₁|² with l = (ℓ_in + ℓ_out)/2, t̂ = d/|d| of the incoming
//! (1) and outgoing (2) segment; with c = t̂₁·t̂₂ this is (κ/l)(1 − c).

use super::MechanicsError;

/// Stretch modulus μ and bending rigidity κ (paper Eq. 3). Units: μ = 1, ℓ₀ = 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub mu: f64,
    pub kappa: f64,
}

impl Material {
    pub fn new(mu: f64, kappa: f64) -> Result<Self, MechanicsError> {
        let m = Material { mu, kappa };
        m.validate()?;
        Ok(m)
    }

    pub fn validate(&self) -> Result<(), MechanicsError> {
        if !(self.mu.is_finite() && self.mu > 0.0) {
            return Err(MechanicsError::param("mu", self.mu, "finite and > 0"));
        }
        if !(self.kappa.is_finite() && self.kappa >= 0.0) {
            return Err(MechanicsError::param(
                "kappa",
                self.kappa,
                "finite and >= 0",
            ));
        }
        Ok(())
    }
}

/// A D×D block.
pub type Block<const D: usize> = [[f64; D]; D];

#[inline(always)]
pub fn dot<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        s += a[k] * b[k];
    }
    s
}

/// One stretched segment: energy, ∂E/∂d, unit tangent t̂ and inverse length 1/|d|.
#[derive(Clone, Copy, Debug)]
pub struct Stretch<const D: usize> {
    pub energy: f64,
    pub force: [f64; D],
    pub t: [f64; D],
    /// 1/|d|.
    pub inv_r: f64,
    /// δ = |d| − ℓ.
    pub delta: f64,
}

/// Stretching term of a segment with reference vector `d0` (|d0| = `l0`), rest length
/// `rest`, stiffness `k` = μ/ℓ, current vector d = d0 + e.
#[inline(always)]
pub fn stretch<const D: usize>(
    d0: &[f64; D],
    e: &[f64; D],
    l0: f64,
    rest: f64,
    k: f64,
) -> Stretch<D> {
    let mut d = [0.0; D];
    for k in 0..D {
        d[k] = d0[k] + e[k];
    }
    let r = dot(&d, &d).sqrt();
    let delta = (2.0 * dot(d0, e) + dot(e, e)) / (r + l0) + (l0 - rest);
    let inv_r = 1.0 / r;
    let mut t = [0.0; D];
    let mut force = [0.0; D];
    for i in 0..D {
        t[i] = d[i] * inv_r;
        force[i] = k * delta * t[i];
    }
    Stretch {
        energy: 0.5 * k * delta * delta,
        force,
        t,
        inv_r,
        delta,
    }
}

/// ∂²E/∂d² of a stretched segment with k = μ/ℓ: k[t̂t̂ᵀ + (δ/|d|)(I − t̂t̂ᵀ)].
#[inline(always)]
pub fn stretch_hessian<const D: usize>(s: &Stretch<D>, k: f64) -> Block<D> {
    tangent_block(&s.t, k, s.delta * s.inv_r)
}

/// k[t̂t̂ᵀ + q(I − t̂t̂ᵀ)].
#[inline(always)]
pub(super) fn tangent_block<const D: usize>(t: &[f64; D], k: f64, q: f64) -> Block<D> {
    let mut h = [[0.0; D]; D];
    for i in 0..D {
        for j in 0..D {
            let tt = t[i] * t[j];
            h[i][j] = k * (tt + q * ((i == j) as u8 as f64 - tt));
        }
    }
    h
}

/// One hinge: energy and ∂E/∂d₁, ∂E/∂d₂.
#[derive(Clone, Copy, Debug)]
pub struct Bend<const D: usize> {
    pub energy: f64,
    pub force_in: [f64; D],
    pub force_out: [f64; D],
}

/// Bending term with stiffness `kappa_per_l` = κ/l_j (l_j = (ℓ_in + ℓ_out)/2, docs/model.md) for
/// tangents t1, t2 of inverse lengths q1, q2.
#[inline(always)]
pub fn bend<const D: usize>(
    t1: &[f64; D],
    q1: f64,
    t2: &[f64; D],
    q2: f64,
    kappa_per_l: f64,
) -> Bend<D> {
    let c = dot(t1, t2);
    let mut diff2 = 0.0;
    let mut f1 = [0.0; D];
    let mut f2 = [0.0; D];
    let (k1, k2) = (-kappa_per_l * q1, -kappa_per_l * q2);
    for i in 0..D {
        let dt = t2[i] - t1[i];
        diff2 += dt * dt;
        f1[i] = k1 * (t2[i] - c * t1[i]);
        f2[i] = k2 * (t1[i] - c * t2[i]);
    }
    Bend {
        energy: 0.5 * kappa_per_l * diff2,
        force_in: f1,
        force_out: f2,
    }
}

/// Bond-space Hessian blocks (H₁₁, H₁₂, H₂₂) of a hinge (arguments as in `bend`); H₂₁ = H₁₂ᵀ.
#[inline(always)]
pub fn bend_hessian<const D: usize>(
    t1: &[f64; D],
    q1: f64,
    t2: &[f64; D],
    q2: f64,
    kappa_per_l: f64,
) -> [Block<D>; 3] {
    let c = dot(t1, t2);
    let mut h11 = [[0.0; D]; D];
    let mut h12 = [[0.0; D]; D];
    let mut h22 = [[0.0; D]; D];
    let (s11, s22, s12) = (
        -kappa_per_l * q1 * q1,
        -kappa_per_l * q2 * q2,
        -kappa_per_l * q1 * q2,
    );
    for i in 0..D {
        for j in 0..D {
            let id = (i == j) as u8 as f64;
            let sym = -t2[i] * t1[j] - t1[i] * t2[j];
            h11[i][j] = s11 * (sym + 3.0 * c * t1[i] * t1[j] - c * id);
            h22[i][j] = s22 * (sym + 3.0 * c * t2[i] * t2[j] - c * id);
            // P₁P₂ = I − t̂₁t̂₁ᵀ − t̂₂t̂₂ᵀ + c t̂₁t̂₂ᵀ.
            h12[i][j] = s12 * (id - t1[i] * t1[j] - t2[i] * t2[j] + c * t1[i] * t2[j]);
        }
    }
    [h11, h12, h22]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_material_names_the_parameter() {
        let message = |mu, kappa| Material::new(mu, kappa).unwrap_err().to_string();
        assert!(message(0.0, 1.0).contains("mu"));
        assert!(message(1.0, -1e-3).contains("kappa"));
        assert!(message(1.0, f64::NAN).contains("kappa"));
        assert!(Material::new(1.0, 0.0).is_ok());
    }

    fn unit(d: &[f64; 3]) -> ([f64; 3], f64) {
        let r = dot(d, d).sqrt();
        ([d[0] / r, d[1] / r, d[2] / r], 1.0 / r)
    }

    fn bend_of(d1: &[f64; 3], d2: &[f64; 3], k: f64) -> Bend<3> {
        let (t1, r1) = unit(d1);
        let (t2, r2) = unit(d2);
        bend(&t1, r1, &t2, r2, k)
    }

    #[test]
    fn stretch_delta_is_exact_without_cancellation() {
        let d0 = [0.6, 0.8, 0.0];
        let e = [1e-12, -3e-13, 0.0];
        let s = stretch(&d0, &e, 1.0, 1.0, 1.0);
        // First order: δ ≈ t̂·e.
        let expect = 0.6 * 1e-12 - 0.8 * 3e-13;
        assert!(
            (s.delta - expect).abs() < 1e-12 * 1e-12,
            "{} vs {}",
            s.delta,
            expect
        );
    }

    #[test]
    fn stretch_gradient_and_hessian_match_fd() {
        let d0 = [0.3, -0.9, 0.2];
        let l0 = dot(&d0, &d0).sqrt();
        let e = [0.11, 0.05, -0.07];
        let (mu, rest) = (1.7, 0.8 * l0);
        let s = stretch(&d0, &e, l0, rest, mu / rest);
        let h = stretch_hessian(&s, mu / rest);
        let step = 1e-6;
        for k in 0..3 {
            let (mut ep, mut em) = (e, e);
            ep[k] += step;
            em[k] -= step;
            let (sp, sm) = (
                stretch(&d0, &ep, l0, rest, mu / rest),
                stretch(&d0, &em, l0, rest, mu / rest),
            );
            let fd = (sp.energy - sm.energy) / (2.0 * step);
            assert!((fd - s.force[k]).abs() < 1e-8 * s.force[k].abs().max(1.0));
            for i in 0..3 {
                let fdh = (sp.force[i] - sm.force[i]) / (2.0 * step);
                assert!(
                    (fdh - h[i][k]).abs() < 1e-7,
                    "H[{i}][{k}] {fdh} vs {}",
                    h[i][k]
                );
            }
        }
    }

    #[test]
    fn bend_gradient_and_hessian_match_fd() {
        let d1 = [0.9, 0.2, -0.1];
        let d2 = [0.4, 0.7, 0.3];
        let k = 0.37;
        let b = bend_of(&d1, &d2, k);
        let (t1, r1) = unit(&d1);
        let (t2, r2) = unit(&d2);
        let [h11, h12, h22] = bend_hessian(&t1, r1, &t2, r2, k);
        let step = 1e-6;
        for c in 0..3 {
            for which in 0..2 {
                let (mut p1, mut m1, mut p2, mut m2) = (d1, d1, d2, d2);
                if which == 0 {
                    p1[c] += step;
                    m1[c] -= step;
                } else {
                    p2[c] += step;
                    m2[c] -= step;
                }
                let (bp, bm) = (bend_of(&p1, &p2, k), bend_of(&m1, &m2, k));
                let fd = (bp.energy - bm.energy) / (2.0 * step);
                let g = if which == 0 {
                    b.force_in[c]
                } else {
                    b.force_out[c]
                };
                assert!((fd - g).abs() < 1e-8, "grad {which} {c}: {fd} vs {g}");
                for i in 0..3 {
                    let fd1 = (bp.force_in[i] - bm.force_in[i]) / (2.0 * step);
                    let fd2 = (bp.force_out[i] - bm.force_out[i]) / (2.0 * step);
                    let (a1, a2) = if which == 0 {
                        (h11[i][c], h12[c][i])
                    } else {
                        (h12[i][c], h22[i][c])
                    };
                    assert!(
                        (fd1 - a1).abs() < 1e-7,
                        "H1{which} [{i}][{c}] {fd1} vs {a1}"
                    );
                    assert!(
                        (fd2 - a2).abs() < 1e-7,
                        "H2{which} [{i}][{c}] {fd2} vs {a2}"
                    );
                }
            }
        }
    }

    #[test]
    fn straight_hinge_has_no_energy_or_force() {
        let b = bend_of(&[1.0, 0.0, 0.0], &[2.5, 0.0, 0.0], 1.0);
        assert_eq!(b.energy, 0.0);
        assert!(b.force_in.iter().chain(&b.force_out).all(|f| *f == 0.0));
    }
}
