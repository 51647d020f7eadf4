//! The settings every bootstrap estimate of the fits and the scorecard shares.

/// Bootstrap resamples and seed, and the κ̃ range of the κ̃-scaling fits.
pub struct FitOptions {
    pub resamples: usize,
    pub seed: u64,
    /// Onset-stress and energy slopes use κ̃ ≤ this (and the bend branch of G).
    pub kappa_tilde_max: f64,
}
