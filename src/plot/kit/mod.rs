//! The plotting toolkit the figures are drawn with: journal style, axes, the chart model
//! (series, panels, insets), figure data files, the κ̃ / L/l_c colour conventions, the result
//! tables a figure reads, and a synthetic table set for tests.

pub mod axes;
pub mod chart;
pub mod data;
pub mod families;
pub mod fixture;
pub mod style;
pub mod tables;
