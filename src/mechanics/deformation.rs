//! The imposed homogeneous deformation of the periodic box.
//!
//! F(γ, ε) = I + γ e_x⊗e_y + ε e_y⊗e_y (docs/model.md, "Deformation and box"): x += γ y,
//! y → (1+ε) y, in 2D and 3D alike (y is the gradient direction). A reference segment vector
//! D⁰ maps to F·D⁰; the derivatives ∂(F·D⁰)/∂γ = D⁰_y e_x and ∂(F·D⁰)/∂ε = D⁰_y e_y do not
//! depend on (γ, ε), so the second strain derivatives of d vanish.

use super::MechanicsError;

/// Simple shear γ (paper Sec. II) and normal strain ε along the gradient direction y.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Deformation {
    pub gamma: f64,
    pub eps: f64,
}

/// Which strain a derivative is taken with respect to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strain {
    Gamma,
    Eps,
}

impl Deformation {
    pub fn new(gamma: f64, eps: f64) -> Result<Self, MechanicsError> {
        let d = Deformation { gamma, eps };
        d.validate()?;
        Ok(d)
    }

    /// Simple shear γ at ε = 0 (validated where it is used, e.g. `FiberProblem::new`).
    pub fn shear(gamma: f64) -> Self {
        Deformation { gamma, eps: 0.0 }
    }

    pub fn validate(&self) -> Result<(), MechanicsError> {
        if !self.gamma.is_finite() {
            return Err(MechanicsError::param("gamma", self.gamma, "finite"));
        }
        if !(self.eps.is_finite() && self.eps > -1.0) {
            return Err(MechanicsError::param("eps", self.eps, "finite and > -1"));
        }
        Ok(())
    }

    /// (F − I)·v, the affine part of the displacement of a segment vector v.
    #[inline]
    pub fn affine_increment(&self, v: [f64; 3]) -> [f64; 3] {
        [self.gamma * v[1], self.eps * v[1], 0.0]
    }

    /// F·v.
    #[inline]
    pub fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        let e = self.affine_increment(v);
        [v[0] + e[0], v[1] + e[1], v[2]]
    }

    /// Current volume V = V₀ (1 + ε) (det F = 1 + ε).
    pub fn volume(&self, reference_volume: f64) -> f64 {
        reference_volume * (1.0 + self.eps)
    }
}

impl Strain {
    /// ∂(F·v)/∂strain.
    #[inline]
    pub fn direction(self, v: [f64; 3]) -> [f64; 3] {
        match self {
            Strain::Gamma => [v[1], 0.0, 0.0],
            Strain::Eps => [0.0, v[1], 0.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apply_is_shear_plus_normal_strain() {
        let d = Deformation::new(0.5, 0.1).unwrap();
        assert_eq!(d.apply([1.0, 2.0, 3.0]), [2.0, 2.2, 3.0]);
        assert_eq!(d.volume(4.0), 4.0 * 1.1);
    }

    #[test]
    fn direction_is_the_strain_derivative() {
        let v = [0.3, -1.7, 0.4];
        let h = 1e-6;
        for (s, dp) in [
            (Strain::Gamma, Deformation::shear(h)),
            (Strain::Eps, Deformation { gamma: 0.0, eps: h }),
        ] {
            let fd = dp.apply(v);
            let dir = s.direction(v);
            for k in 0..3 {
                assert!(((fd[k] - v[k]) / h - dir[k]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn bad_input_names_the_parameter() {
        assert!(
            Deformation::new(f64::NAN, 0.0)
                .unwrap_err()
                .to_string()
                .contains("gamma")
        );
        assert!(
            Deformation::new(0.0, -1.0)
                .unwrap_err()
                .to_string()
                .contains("eps")
        );
    }
}
