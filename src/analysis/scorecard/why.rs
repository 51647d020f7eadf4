//! What is known to keep a claim from being reproduced in fibernet: shown beside every
//! "not reproduced" row of the scorecard (results/CLAIMS.md), with the numbers behind it.

/// What is known to keep a claim from being reproduced in fibernet (shown when it is not).
pub fn why(id: &str) -> &'static str {
    match id {
        "zeta_lattice" | "l_r" | "zeta_mikado" => {
            "finite size: the collapse needs several L/l_c decades on the bend branch"
        }
        "l_r_lc" => {
            "unit of L_r: the lattice collapse gives L_r = 1.98 l_c = 2.91 l_0 (mean l_c = 1.47 l_0); the paper's 2.94 matches lattice spacings (row l_r), not l_c, the reading fixed first"
        }
        "a_gamma_g_all" | "gamma_g_exponent_all" | "b_onset_all" => {
            "the 3D and Mikado families: the 2D lattices give A = gamma_g (L/l_c)^2 = 1.4-2.2 (tri_z36, tri_lc15, tri_z32, tri_z38), but fcc_z32 crosses |tau| = sigma only at gamma_0 = 0.47 (A = 7.5; K = 2G at 0.18) and mikado_z36 at 0.047 (A = 4.7); both are at the smallest sizes of the profile (FCC n = 4, Mikado W = 5)"
        }
        "gamma0_rigid" => {
            "no crossing: on tri_z32 at kappa_tilde = 0.1 |tau| stays below sigma up to gamma = 3.09, where the ensemble curve stops being resolved; the session-4 rule with the K = 2G fallback gives 0.90 (row gamma0_rigid_v2)"
        }
        "tau_gamma2" => {
            "finite networks: the odd part of tau is removed only to leading order by the ±gamma average"
        }
        "stiffness_sigma_half" => {
            "K saturates at the largest strains (aligned fibers, linear springs): on tri_z32 the K vs sigma exponent is 0.44-0.47 over 3-10 gamma_c for kappa_tilde <= 0.01 and 0.08-0.11 beyond 10 gamma_c (to gamma = 10); the claim's window gamma >= 3 gamma_c spans both"
        }
        "chi_l_exponent" | "chi_gamma0" => {
            "the short-fiber family: with >= 20 window strains at kappa_tilde = 1e-6, chi over W is close to (L/l_c)^2 on tri_lc15 (201 vs 226) and tri_z38 (408 vs 361), below it on tri_z36 (56 vs 82), but 3.5x above it on tri_z32 (56 vs 16); chi gamma_0 is 5.1 on tri_z32 against 0.9-3.1 for the others; not understood"
        }
        "stiffening_relation" => {
            "with the paper's chi = (L/l_c)^2 the median deviation over W is 0.46 (0.23-1.2 per curve, largest on tri_z32 and fcc_z32 whose chi is 3.5x (L/l_c)^2 or above); with chi fitted out of sample (odd/even window strains) it is 0.13: K - G is proportional to |tau| in W, with a family-dependent chi"
        }
        "softening_absent_z32" => {
            "tri_z32 dips 4.8% below K(gamma_min) at kappa_tilde <= 1e-4 (3.4% at 1e-3, < 0.4% at >= 1e-2) before stiffening; the paper reports no dip at z = 3.2; not understood"
        }
        "softening_undulated_v1" => {
            "superseded: its G is the median of the first three K, so a curve rising monotonically (1, 1.014, 1.048 K(0.001)) reads as a dip; the scored rule (softening_undulated) compares with K(gamma_min)"
        }
        "excess_peak_gamma_c" => {
            "the excess-length peak is found only on the smallest kappa_tilde swept; at larger kappa_tilde the maximum is at an end of the sweep"
        }
        "g_collapse_2d_3d" => {
            "not understood: on the bend branch the 2D lattice's G/rho_tilde is 6.4x the 3D lattice's at equal kappa/(mu l_c^2); at equal kappa_tilde it is 3.2x, so the l_c rescaling (1.47 vs 1.03 l_0) widens the gap instead of closing it as in the paper; the FCC box is small (n = 4), but G at kappa_tilde = 1e-4 rises only 25% from n = 4 to n = 6"
        }
        "gamma_c_2d_3d_bracket" => {
            "bracketed gamma_c, median over sweeps: tri_z32 0.163 (3 of 4 sweeps resolved; realizations 0.178, 0.131), fcc_z32 0.314 (n = 4; realizations 0.239, 0.422): the FCC scatter is as large as the difference, so 2 realizations cannot settle it (issue 20: >= 5); not the FCC box size alone (kappa = 0 FCC sweeps at n = 4 and n = 6 both become rigid between 0.211 and 0.281); cube-face shear stretches only 2 of the 6 FCC fiber directions at first order, but the {111} shear (3 of 6) leaves gamma_c where it was (gamma_c_2d_3d_111)"
        }
        "gamma_c_2d_3d_111_bracket" => {
            "bracketed gamma_c, median over sweeps: fcc111_z32 0.305 (n = 4; realizations 0.253, 0.338) against fcc_z32 0.314 (0.239, 0.422) and tri_z32 0.163: shearing in a {111} plane, where 3 of the 6 fiber directions stretch at first order instead of 2, does not move the FCC gamma_c towards the 2D lattice's at this box size (2 realizations each, no error bars); it does move the onset: gamma_0 (K = 2G) at kappa_tilde <= 1e-4 is 0.18 against 0.47 in the cube face (2D: 0.11)"
        }
        "gamma_c_mikado_2d_bracket" => {
            "Mikado gamma_c unresolved: on both mikado_z36 kappa = 0 sweeps (W = 5) the Newton steps next to rigidity (gamma = 0.106-0.158) end as 'stalled' (residuals 5e-12 to 3e-6 against tol 1e-8; K not computed), so no floppy/rigid bracket is certain; the raw sweeps put rigidity at 0.11-0.16 against tri_z36's 0.042"
        }
        _ => "",
    }
}
