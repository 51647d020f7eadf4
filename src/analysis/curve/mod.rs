//! Estimators of one curve (a sweep, an ensemble curve or a κ̃ scan): the onset γ₀, the
//! critical strain γ_c and its conic readings, the linear modulus G and the branches of G(κ̃),
//! the stiffening window and χ, power-law exponents, and all of them in one call (`observe`).

pub mod branches;
pub mod conic_readings;
pub mod critical;
pub mod exponents;
pub mod linear;
pub mod observe;
pub mod onset;
pub mod regime_ii;
pub mod rigidity;
pub mod susceptibility;
pub mod window;
