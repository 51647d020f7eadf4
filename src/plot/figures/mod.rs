//! One module per figure of the paper (Figs. 1–10), the network views and the speed report,
//! each a function from a `TableSet` to a drawable figure; `sets` names the network sets they
//! compare and `readme` writes figures/README.md.

pub mod fig1;
pub mod fig10;
pub mod fig2;
pub mod fig3;
pub mod fig5;
pub mod fig6;
pub mod fig8;
pub mod fig9;
pub mod gamma_c_size;
pub mod network_view;
pub mod readme;
pub mod rigidity;
pub mod sets;
pub mod size_step;
pub mod speed;
