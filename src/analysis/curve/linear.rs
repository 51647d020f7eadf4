//! The linear modulus G = K(γ → 0) (paper Sec. III, Fig. 1a inset), and two small-strain
//! diagnostics built on it: the softening dip of K below G (Fig. 10) and the largest K/G below
//! a strain (the free-normal-boundary test of Fig. 9/Sec. IV).

use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::median;

/// The plateau of K at small strain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plateau {
    /// The linear modulus: the median of K over the plateau.
    pub g: f64,
    /// Number of strain steps on the plateau.
    pub n: usize,
    /// Largest strain on the plateau.
    pub gamma_max: f64,
}

/// G from a K(γ) curve (strains increasing). The plateau starts with the three smallest-strain
/// finite K and extends while each next K stays within `rel_tol` of the running plateau median;
/// G is the median of the plateau, so a single noisy step does not move it.
pub fn linear_modulus(
    gamma: &[f64],
    stiffness: &[f64],
    rel_tol: f64,
) -> Result<Plateau, AnalysisError> {
    same_len("stiffness", stiffness.len(), gamma.len())?;
    if !(rel_tol > 0.0 && rel_tol < 1.0) {
        return Err(AnalysisError::Range {
            name: "rel_tol",
            value: rel_tol,
            allowed: "0 < rel_tol < 1",
        });
    }
    let pts: Vec<(f64, f64)> = gamma
        .iter()
        .zip(stiffness)
        .filter(|(g, stiffness)| g.is_finite() && stiffness.is_finite())
        .map(|(g, stiffness)| (*g, *stiffness))
        .collect();
    if pts.is_empty() {
        return Err(AnalysisError::TooFew {
            name: "stiffness",
            have: 0,
            need: 1,
        });
    }
    let seed = pts.len().min(3);
    let mut plateau: Vec<f64> = pts[..seed].iter().map(|p| p.1).collect();
    let mut gamma_max = pts[seed - 1].0;
    for &(g, kv) in &pts[seed..] {
        let m = median(&plateau).unwrap_or(kv);
        if (kv - m).abs() > rel_tol * m.abs() {
            break;
        }
        plateau.push(kv);
        gamma_max = g;
    }
    let g = median(&plateau).unwrap_or(plateau[0]);
    Ok(Plateau {
        g,
        n: plateau.len(),
        gamma_max,
    })
}

/// Softening dip (Fig. 10): 1 − min K/G over the strains before K first exceeds 2G, clipped
/// at 0. A curve that never dips gives 0.
pub fn softening_dip(stiffness: &[f64], g: f64) -> Result<f64, AnalysisError> {
    if !(g.is_finite() && g > 0.0) {
        return Err(AnalysisError::Range {
            name: "g",
            value: g,
            allowed: "finite and > 0",
        });
    }
    let min_ratio = stiffness
        .iter()
        .filter(|v| v.is_finite())
        .take_while(|v| **v <= 2.0 * g)
        .fold(f64::INFINITY, |m, v| m.min(v / g));
    Ok(if min_ratio.is_finite() {
        (1.0 - min_ratio).max(0.0)
    } else {
        0.0
    })
}

/// The largest K/G over strains γ < `gamma_end` (free normal boundaries: the paper finds K
/// clamped near G below γ_c). Errors when no step lies below `gamma_end`.
pub fn max_stiffening_below(
    gamma: &[f64],
    stiffness: &[f64],
    g: f64,
    gamma_end: f64,
) -> Result<f64, AnalysisError> {
    same_len("stiffness", stiffness.len(), gamma.len())?;
    if !(g.is_finite() && g > 0.0) {
        return Err(AnalysisError::Range {
            name: "g",
            value: g,
            allowed: "finite and > 0",
        });
    }
    let ratios: Vec<f64> = gamma
        .iter()
        .zip(stiffness)
        .filter(|(x, v)| **x < gamma_end && v.is_finite())
        .map(|(_, v)| v / g)
        .collect();
    ratios
        .iter()
        .copied()
        .reduce(f64::max)
        .ok_or(AnalysisError::TooFew {
            name: "gamma < gamma_end",
            have: 0,
            need: 1,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Vec<f64> {
        (0..40)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / 10.0))
            .collect()
    }

    #[test]
    fn plateau_of_a_stiffening_curve_is_g() {
        let g: Vec<f64> = grid();
        let stiffness: Vec<f64> = g.iter().map(|x| 0.02 * (1.0 + (x / 0.1).powi(3))).collect();
        let p = linear_modulus(&g, &stiffness, 0.05).unwrap();
        assert!((p.g - 0.02).abs() / 0.02 < 0.01, "G = {}", p.g);
        assert!(p.gamma_max < 0.05 && p.n >= 10);
    }

    #[test]
    fn noisy_plateau_and_an_outlier() {
        let g: Vec<f64> = grid()[..15].to_vec();
        let mut stiffness: Vec<f64> = (0..15)
            .map(|i| 1.0 + 0.01 * ((i * 7 % 5) as f64 - 2.0))
            .collect();
        stiffness[1] = 5.0;
        let p = linear_modulus(&g, &stiffness, 0.1).unwrap();
        assert!((p.g - 1.0).abs() < 0.02, "G = {}", p.g);
    }

    #[test]
    fn flat_and_single_point_curves() {
        let p = linear_modulus(&[0.1, 0.2, 0.3], &[2.0, 2.0, 2.0], 0.05).unwrap();
        assert_eq!((p.g, p.n), (2.0, 3));
        assert_eq!(linear_modulus(&[0.1], &[3.0], 0.05).unwrap().g, 3.0);
        assert!(linear_modulus(&[], &[], 0.05).is_err());
        assert!(linear_modulus(&[0.1], &[3.0], 0.0).is_err());
    }

    #[test]
    fn dip_and_free_normal_ratio() {
        let stiffness = [1.0, 0.99, 0.97, 0.98, 1.5, 3.0, 0.5];
        assert!((softening_dip(&stiffness, 1.0).unwrap() - 0.03).abs() < 1e-12);
        assert_eq!(softening_dip(&[1.0, 1.1, 4.0], 1.0).unwrap(), 0.0);
        let gm = [0.01, 0.1, 0.2, 0.5];
        assert_eq!(
            max_stiffening_below(&gm, &[1.0, 1.2, 1.1, 9.0], 1.0, 0.3).unwrap(),
            1.2
        );
        assert!(max_stiffening_below(&gm, &[1.0; 4], 1.0, 0.001).is_err());
        assert!(softening_dip(&stiffness, 0.0).is_err());
    }
}
