//! Where a step's time went (issue 30): wall and thread-CPU seconds and the solver's parts.
//! Written to each sweep task's `timing.parquet` (docs/tables.md), never to the tables: timings
//! are not reproducible.

use polars::prelude::{Column, DataFrame, PolarsResult};

use super::row::SweepRow;
use crate::io::schema::col;
use crate::minimize::{Phases, StepKinds};

/// The cost in seconds of one recorded step, summed over its attempts and relaxations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepTiming {
    pub wall_time_s: f64,
    /// CPU time of the thread that ran the step: wall ≫ CPU means the thread waited for a
    /// core (other processes' load), not that it computed more.
    pub cpu_time_s: f64,
    /// The minimizer's parts (Newton; zero for the other solvers).
    pub phases: Phases,
    /// Linear response and observables of the relaxed states.
    pub response_s: f64,
    /// The accepted Newton steps by kind (why the iterations are many).
    pub kinds: StepKinds,
}

/// CPU seconds the calling thread has used (`CLOCK_THREAD_CPUTIME_ID`).
pub fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec to write into; the clock id is a constant of libc.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// The columns of `timing.parquet`: the step, then seconds by part.
pub fn timing_to_dataframe(rows: &[SweepRow]) -> PolarsResult<DataFrame> {
    let f = |name: &str, get: fn(&StepTiming) -> f64| {
        Column::new(
            name.into(),
            rows.iter().map(|r| get(&r.timing)).collect::<Vec<_>>(),
        )
    };
    let u = |name: &str, get: fn(&StepTiming) -> usize| {
        Column::new(
            name.into(),
            rows.iter()
                .map(|r| get(&r.timing) as u64)
                .collect::<Vec<_>>(),
        )
    };
    DataFrame::new(
        rows.len(),
        vec![
            Column::new(col::STEP.into(), (0..rows.len() as u32).collect::<Vec<_>>()),
            f(col::WALL_TIME_S, |t| t.wall_time_s),
            f("cpu_time_s", |t| t.cpu_time_s),
            f("assemble_s", |t| t.phases.assemble),
            f("analyze_s", |t| t.phases.analyze),
            f("lock_wait_s", |t| t.phases.lock_wait),
            f("factorize_s", |t| t.phases.factorize),
            f("solve_s", |t| t.phases.solve),
            f("line_search_s", |t| t.phases.line_search),
            f("saddle_s", |t| t.phases.saddle),
            f("response_s", |t| t.response_s),
            u("convex_steps", |t| t.kinds.convex),
            u("shifted_steps", |t| t.kinds.shifted),
            u("shortened_steps", |t| t.kinds.shortened),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_timing_table_has_a_row_per_step_and_a_column_per_part() {
        let timing = StepTiming {
            wall_time_s: 2.0,
            cpu_time_s: 1.5,
            response_s: 0.25,
            kinds: StepKinds {
                convex: 1,
                shifted: 2,
                shortened: 3,
            },
            ..StepTiming::default()
        };
        let row = crate::sweep::conic_path::floppy_row(0.1);
        let rows = [row, SweepRow { timing, ..row }];
        let df = timing_to_dataframe(&rows).unwrap();
        assert_eq!(df.height(), 2);
        assert_eq!(df.width(), 14);
        let cpu: Vec<_> = df
            .column("cpu_time_s")
            .unwrap()
            .f64()
            .unwrap()
            .into_no_null_iter()
            .collect();
        assert_eq!(cpu, [0.0, 1.5]);
        let short = df.column("shortened_steps").unwrap().u64().unwrap().get(1);
        assert_eq!(short, Some(3));
    }

    #[test]
    fn thread_cpu_time_advances_with_work_and_not_with_sleep() {
        let t0 = thread_cpu_seconds();
        std::thread::sleep(std::time::Duration::from_millis(200));
        let slept = thread_cpu_seconds() - t0;
        assert!(slept < 0.05, "{slept} s of CPU while sleeping 0.2 s");
        let (t1, wall) = (thread_cpu_seconds(), std::time::Instant::now());
        let mut x = 1.0f64;
        while wall.elapsed().as_secs_f64() < 0.3 {
            x = (x * 1.000001).sin() + 1.0;
        }
        assert!(x.is_finite());
        let busy = thread_cpu_seconds() - t1;
        assert!(
            busy > 0.0 && busy <= 0.31,
            "{busy} s of CPU in 0.3 s of busy wall time"
        );
    }
}
