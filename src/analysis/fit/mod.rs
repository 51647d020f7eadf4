//! Fits over ensembles: within one family over κ̃ (`family_fits`), across families (`global_fits`:
//! the collapse ζ and L_r, A and B of the onset, the γ_c comparisons), the size steps, and the
//! bootstrap settings and table rows they share.

pub mod collapse;
pub mod density_collapse;
pub mod family_fits;
pub mod fit_options;
pub mod fit_rows;
pub mod global_fits;
pub mod onset_fit;
pub mod size_extrapolation;
pub mod size_step;
