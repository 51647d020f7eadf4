//! The onset of extensive rigidity: the smallest |γ| ≥ γ_c at which the κ = 0 modulus K (conic
//! QP, K by linear response on the taut cables) reaches a fraction f of G_aff (docs/model.md,
//! "Two readings of γ_c").
//!
//! The first tension-bearing path at γ_c may be a single string whose K falls like L^{1−d};
//! an extensive backbone has K of order G_aff. The search: K on the ladder
//! |γ| = γ_c (1 + 0.01·2^k), k = 0, 1, …, up to `gamma_max`; for each fraction the first
//! evaluated strain with K ≥ f·G_aff and the evaluated strain before it (γ_c itself, where
//! K = 0, for the first) bracket the onset, and geometric bisection narrows it to
//! upper/lower − 1 ≤ `rel_width`. K(γ) need not be monotone: a crossing between two
//! evaluated strains that are both below f·G_aff is not seen.

use super::ConicError;
use super::energy::{SHORT_POLISH, min_energy};
use super::reduce::Reduced;
use super::stiffness::stiffness;
use crate::analysis::curve::rigidity::RIGID_FRACTION;
use crate::linalg::Ordering;

/// The onset fractions of G_aff (each a column of the rigidity table) and the search's
/// resolution (registered in docs/claims.md, "γ_c readings"); 1e-4 is the threshold of the
/// K bracket of the Newton κ = 0 sweeps (`analysis::curve::rigidity::RIGID_FRACTION`).
pub const ONSET_FRACTIONS: [f64; 4] = [RIGID_FRACTION, 1e-2, 3e-2, 1e-1];
/// The fraction whose onset is the counted extensive-rigidity γ_c.
pub const COUNTED_FRACTION: f64 = 1e-1;
pub const ONSET_GAMMA_MAX: f64 = 10.0;
pub const ONSET_REL_WIDTH: f64 = 1e-3;

/// K ≥ fraction·G_aff first holds in (lower, upper] (magnitudes of γ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Onset {
    pub fraction: f64,
    pub lower: f64,
    pub upper: f64,
}

impl Onset {
    /// The geometric centre of the bracket.
    pub fn gamma(&self) -> f64 {
        (self.lower * self.upper).sqrt()
    }
}

/// The onsets per fraction (None: not reached by `gamma_max`) and what the search cost.
#[derive(Clone, Debug)]
pub struct OnsetScan {
    pub onsets: Vec<Option<Onset>>,
    /// Conic QP solves (each with its linear response).
    pub solves: u32,
    /// Solves whose K is not resolved: it depended on the barely stretched cables
    /// (`Stiffness::ambiguous`), or the polish did not converge and the gap exceeded
    /// `energy::MAX_GAP_TO_ENERGY` of the energy (`EnergyState::resolved`).
    pub ambiguous: u32,
    /// The largest relative duality gap over the solves.
    pub max_gap_rel: f64,
}

/// The evaluated strains (magnitude, K/G_aff), kept sorted by strain.
struct Samples<'a> {
    reduced: &'a Reduced,
    direction: f64,
    ordering: Ordering,
    g_aff: f64,
    points: Vec<(f64, f64)>,
    scan: OnsetScan,
}

impl Samples<'_> {
    /// K/G_aff at |γ| = `gamma`, solved once.
    fn at(&mut self, gamma: f64) -> Result<f64, ConicError> {
        if let Some(&(_, k)) = self.points.iter().find(|p| p.0 == gamma) {
            return Ok(k);
        }
        let signed = self.direction * gamma;
        let state = min_energy(self.reduced, signed, 1.0, SHORT_POLISH, self.ordering)?;
        let s = stiffness(self.reduced, &state, self.ordering)?;
        self.scan.solves += 1;
        let resolved = !s.ambiguous && state.resolved(self.reduced.net.volume());
        self.scan.ambiguous += u32::from(!resolved);
        self.scan.max_gap_rel = self.scan.max_gap_rel.max(state.gap_rel);
        let k = s.k / self.g_aff;
        let at = self.points.partition_point(|p| p.0 < gamma);
        self.points.insert(at, (gamma, k));
        Ok(k)
    }

    /// The first evaluated strain with K/G_aff ≥ `f` and the one before it (or γ_c).
    fn bracket(&self, f: f64, gamma_c: f64) -> Option<(f64, f64)> {
        let i = self.points.iter().position(|p| p.1 >= f)?;
        let lower = if i == 0 {
            gamma_c
        } else {
            self.points[i - 1].0
        };
        Some((lower, self.points[i].0))
    }
}

/// The onsets of `ONSET_FRACTIONS` above `gamma_c` (a magnitude, from `critical_strain`) in
/// `direction`, for a network of affine modulus `g_aff` at μ = 1, every factorization in
/// `ordering`.
pub fn rigidity_onset(
    reduced: &Reduced,
    direction: f64,
    gamma_c: f64,
    g_aff: f64,
    fractions: &[f64],
    ordering: Ordering,
) -> Result<OnsetScan, ConicError> {
    if !(g_aff.is_finite() && g_aff > 0.0) {
        return Err(ConicError::Param {
            name: "g_aff",
            value: g_aff,
            allowed: "finite and > 0",
        });
    }
    let mut s = Samples {
        reduced,
        direction,
        ordering,
        g_aff,
        points: Vec::new(),
        scan: OnsetScan {
            onsets: Vec::new(),
            solves: 0,
            ambiguous: 0,
            max_gap_rel: 0.0,
        },
    };
    let top = fractions.iter().cloned().fold(0.0, f64::max);
    let mut k = 0;
    loop {
        let gamma = gamma_c * (1.0 + 0.01 * 2f64.powi(k));
        if gamma > ONSET_GAMMA_MAX || s.at(gamma)? >= top {
            break;
        }
        k += 1;
    }
    for &f in fractions {
        let onset = loop {
            let Some((lower, upper)) = s.bracket(f, gamma_c) else {
                break None;
            };
            if upper / lower - 1.0 <= ONSET_REL_WIDTH {
                break Some(Onset {
                    fraction: f,
                    lower,
                    upper,
                });
            }
            s.at((lower * upper).sqrt())?;
        };
        s.scan.onsets.push(onset);
    }
    Ok(s.scan)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::fixtures::strand;
    use crate::conic::reduce::reduce;

    const AMD: Ordering = Ordering::Amd;

    /// K(γ)·V of the strand of `fixtures::strand` (shift (0, 1)), μ = 1: the second derivative
    /// of (1/2ℓ)(|d| − ℓ)² with |d| = L_y √(1 + γ²).
    fn strand_k(gamma: f64, l_y: f64, contour: f64) -> f64 {
        let q = 1.0 + gamma * gamma;
        let d = l_y * q.sqrt();
        (l_y * gamma / q.sqrt()).powi(2) / contour + (d - contour) / contour * l_y / q.powf(1.5)
    }

    /// The strand of `strand_k`, its γ_c and its K/V at `ONSET_GAMMA_MAX` (as G_aff, so that
    /// every fraction below 1 is reached within the search).
    fn strand_to_gamma_max() -> (Reduced, f64, f64) {
        let (l_x, l_y, contour) = (3.0, 4.0, 5.5);
        let reduced = reduce(&strand(6, l_x, l_y, contour, [0, 1])).unwrap();
        let gamma_c = ((contour / l_y).powi(2) - 1.0).sqrt();
        let k_max = strand_k(ONSET_GAMMA_MAX, l_y, contour) / (l_x * l_y);
        (reduced, gamma_c, k_max)
    }

    #[test]
    fn the_onset_brackets_the_analytic_strain_where_k_reaches_the_fraction() {
        let (l_x, l_y, contour) = (3.0, 4.0, 5.5);
        let reduced = reduce(&strand(6, l_x, l_y, contour, [0, 1])).unwrap();
        let gamma_c = ((contour / l_y).powi(2) - 1.0).sqrt();
        let v = l_x * l_y;
        // A fraction above the jump K(γ_c+): the onset lies strictly above γ_c.
        let target_gamma = 1.3 * gamma_c;
        let g_aff = strand_k(target_gamma, l_y, contour) / v / 0.5;
        assert!(strand_k(gamma_c * 1.0001, l_y, contour) / v < 0.5 * g_aff);
        for direction in [1.0, -1.0] {
            let scan = rigidity_onset(&reduced, direction, gamma_c, g_aff, &[0.5], AMD).unwrap();
            let o = scan.onsets[0].unwrap();
            assert!(o.lower < target_gamma && target_gamma <= o.upper, "{o:?}");
            assert!(o.upper / o.lower - 1.0 <= ONSET_REL_WIDTH);
            assert!(scan.solves < 30, "{} solves", scan.solves);
        }
    }

    #[test]
    fn a_fraction_never_reached_gives_no_onset_and_the_others_are_ordered() {
        let (reduced, gamma_c, k_max) = strand_to_gamma_max();
        let scan = rigidity_onset(&reduced, 1.0, gamma_c, k_max, &[0.2, 0.6, 2.0], AMD).unwrap();
        let (a, b) = (scan.onsets[0].unwrap(), scan.onsets[1].unwrap());
        assert!(
            gamma_c <= a.lower && a.upper <= b.upper && a.gamma() < b.gamma(),
            "{a:?} {b:?}"
        );
        assert_eq!(scan.onsets[2], None);
    }

    #[test]
    fn searching_one_fraction_alone_costs_fewer_solves_and_finds_the_same_bracket() {
        let (reduced, gamma_c, k_max) = strand_to_gamma_max();
        let both = rigidity_onset(&reduced, 1.0, gamma_c, k_max, &[0.2, 0.6], AMD).unwrap();
        let alone = rigidity_onset(&reduced, 1.0, gamma_c, k_max, &[0.6], AMD).unwrap();
        let (b, a) = (both.onsets[1].unwrap(), alone.onsets[0].unwrap());
        assert!(a.lower < b.upper && b.lower < a.upper, "{a:?} {b:?}");
        assert!(
            alone.solves < both.solves,
            "{} {}",
            alone.solves,
            both.solves
        );
    }

    #[test]
    fn a_nonpositive_affine_modulus_is_refused() {
        let reduced = reduce(&strand(6, 3.0, 4.0, 5.5, [0, 1])).unwrap();
        let e = rigidity_onset(&reduced, 1.0, 0.9, 0.0, &[0.1], AMD).unwrap_err();
        assert!(e.to_string().contains("g_aff"), "{e}");
    }
}
