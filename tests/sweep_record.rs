//! Recorded refinement (issue 16) on generated lattices: a κ = 0 sweep with the rule brackets
//! γ_c within 2%, and the rule leaves sweeps without it unchanged.

mod sweep_support;

use fibernet::analysis::curve::rigidity::{BRACKET_WIDTH, GammaC, RigidityStep, gamma_c_bracket};
use fibernet::minimize::Status;
use fibernet::network::stats::g_aff;
use fibernet::sweep::{RecordRule, SweepRow, WindowRule, rows_to_dataframe, run_sweep};
use sweep_support::{lattice, material, protocol};

fn steps(rows: &[SweepRow]) -> Vec<RigidityStep> {
    rows.iter()
        .map(|r| RigidityStep {
            gamma: r.gamma.abs(),
            stiffness: r.stiffness,
            converged: r.status == Status::Converged,
        })
        .collect()
}

#[test]
fn a_floppy_sweep_with_recorded_refinement_brackets_gamma_c_within_two_percent() {
    let net = lattice(8, 3.4, 5);
    let mut p = protocol(0.0, 1e-2, 1.0, 6);
    p.refine = false;
    let coarse = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    p.record_refine = Some(RecordRule::default());
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    let g = g_aff(&net);
    // On the grid alone the jump is one 47% interval wide: no γ_c.
    assert!(matches!(
        gamma_c_bracket(&steps(&coarse), g).unwrap(),
        GammaC::Unresolved(_)
    ));
    let GammaC::Bracket(b) = gamma_c_bracket(&steps(&rows), g).unwrap() else {
        panic!("unresolved: {:?}", gamma_c_bracket(&steps(&rows), g));
    };
    eprintln!(
        "bracket {:.5} … {:.5} (width {:.4}); {} rows, {} inserted; iterations {} vs {} on the grid",
        b.last_floppy,
        b.first_rigid,
        b.relative_width(),
        rows.len(),
        rows.iter().filter(|r| r.inserted).count(),
        rows.iter().map(|r| r.iterations).sum::<usize>(),
        coarse.iter().map(|r| r.iterations).sum::<usize>(),
    );
    assert!(b.relative_width() <= BRACKET_WIDTH);
    // The requested grid is recorded, in order, and the inserted strains lie between.
    assert_grid_recorded(&rows, &p.gammas);
    let df = rows_to_dataframe(&rows, &p).unwrap();
    let inserted = df.column("inserted").unwrap().bool().unwrap();
    assert_eq!(
        inserted.iter().filter(|v| *v == Some(true)).count(),
        rows.iter().filter(|r| r.inserted).count()
    );
}

/// The requested grid is recorded in order, and the inserted strains lie between its strains.
fn assert_grid_recorded(rows: &[SweepRow], grid: &[f64]) {
    let recorded: Vec<f64> = rows
        .iter()
        .filter(|r| !r.inserted)
        .map(|r| r.gamma)
        .collect();
    assert_eq!(recorded, grid);
    assert!(rows.windows(2).all(|w| w[1].gamma > w[0].gamma));
}

/// Everything but the timings and the inserted flag.
fn physics(r: &SweepRow) -> SweepRow {
    SweepRow {
        timing: Default::default(),
        inserted: false,
        ..*r
    }
}

#[test]
fn sweeps_without_the_rule_are_unchanged() {
    let net = lattice(8, 3.4, 2);
    let mut p = protocol(1e-3, 1e-3, 1.0, 4);
    let plain = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    // A rule that never fires goes through the same relaxations, bit for bit.
    p.record_refine = Some(RecordRule {
        max_dln_stiffness: 1e300,
        max_dln_secant: 1e300,
        ..RecordRule::default()
    });
    let idle = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    assert_eq!(plain.len(), p.gammas.len());
    assert!(plain.iter().all(|r| !r.inserted));
    assert!(idle.iter().all(|r| !r.inserted));
    for (a, b) in plain.iter().zip(&idle) {
        assert_eq!(physics(a), physics(b));
        assert_eq!(a.gamma.to_bits(), b.gamma.to_bits());
        assert_eq!(a.stiffness.to_bits(), b.stiffness.to_bits());
        assert_eq!(a.sigma.to_bits(), b.sigma.to_bits());
    }
    // Without the rule the table has no `inserted` column (the stored tables' columns).
    p.record_refine = None;
    let df = rows_to_dataframe(&plain, &p).unwrap();
    assert!(df.column("inserted").is_err());
    assert_eq!(df.width(), 21);
}

/// K = 2G on a recorded curve: the first strain where K ≥ 2 K(γ_min), interpolated in log–log.
fn stiffness_doubling(rows: &[SweepRow]) -> Option<f64> {
    let g = rows[0].stiffness;
    let i = rows
        .windows(2)
        .position(|w| w[0].stiffness < 2.0 * g && w[1].stiffness >= 2.0 * g)?;
    let (a, b) = (&rows[i], &rows[i + 1]);
    let t = ((2.0 * g).ln() - a.stiffness.ln()) / (b.stiffness.ln() - a.stiffness.ln());
    Some((a.gamma.ln() + t * (b.gamma.ln() - a.gamma.ln())).exp())
}

#[test]
fn the_window_rule_records_at_least_eight_strains_inside_the_stiffening_window() {
    let net = lattice(8, 3.4, 5);
    let mut p = protocol(0.0, 1e-3, 1.0, 4);
    p.refine = false;
    p.record_refine = Some(RecordRule::default());
    let floppy = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    let GammaC::Bracket(b) = gamma_c_bracket(&steps(&floppy), g_aff(&net)).unwrap() else {
        panic!("the κ = 0 sweep does not bracket γ_c");
    };
    p.material = material(1e-3);
    let rule_only = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    p.window = Some(WindowRule::up_to(b.first_rigid));
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    let inside = |rows: &[SweepRow]| {
        let g0 = stiffness_doubling(rows).expect("K doubles before γ_c");
        rows.iter()
            .filter(|r| r.gamma > g0 && r.gamma < b.centre())
            .count()
    };
    eprintln!(
        "γ_c {:.4}: {} strains inside W with the K rule alone, {} with the window ({} rows, {} vs {} iterations)",
        b.centre(),
        inside(&rule_only),
        inside(&rows),
        rows.len(),
        rows.iter().map(|r| r.iterations).sum::<usize>(),
        rule_only.iter().map(|r| r.iterations).sum::<usize>(),
    );
    assert!(inside(&rows) >= 8, "{}", inside(&rows));
    // The grid is still recorded, and every strain beyond it is flagged as inserted.
    assert_grid_recorded(&rows, &p.gammas);
}
