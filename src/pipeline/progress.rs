//! Progress reporting: one indicatif bar per stage (counts), one bar of the estimated seconds
//! of work (its ETA is the estimated time left, `pipeline::cost`), or log lines (`--quiet`).

use std::time::Duration;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

/// Reports task completions. Shared by the executor's worker threads.
pub enum Progress {
    Bars {
        bars: Vec<(String, ProgressBar)>,
        /// Estimated seconds of the finished tasks against the run's total.
        work: ProgressBar,
        _multi: MultiProgress,
    },
    Log,
}

impl Progress {
    /// Bars for `stages` (name, number of tasks to run) and for `estimated_s` seconds of
    /// estimated work, or log lines when `quiet`.
    pub fn new(stages: &[(String, u64)], estimated_s: f64, quiet: bool) -> Progress {
        if quiet {
            return Progress::Log;
        }
        let multi = MultiProgress::new();
        let style =
            ProgressStyle::with_template("{prefix:>10} [{bar:30}] {pos}/{len} eta {eta} {msg}")
                .expect("static template")
                .progress_chars("=> ");
        let bars = stages
            .iter()
            .map(|(name, n)| {
                let bar = multi.add(
                    ProgressBar::new(*n)
                        .with_style(style.clone())
                        .with_prefix(name.clone()),
                );
                (name.clone(), bar)
            })
            .collect();
        let work = multi.add(
            ProgressBar::new(estimated_s.ceil() as u64)
                .with_style(
                    ProgressStyle::with_template(
                        "{prefix:>10} [{bar:30}] {percent}% of the estimate, {eta} left",
                    )
                    .expect("static template")
                    .progress_chars("=> "),
                )
                .with_prefix("estimate"),
        );
        Progress::Bars {
            bars,
            work,
            _multi: multi,
        }
    }

    /// A task finished that was estimated at `estimated_s` seconds.
    pub fn done(&self, stage: &str, name: &str, elapsed: Duration, estimated_s: f64) {
        match self {
            Progress::Log => eprintln!("done {name} ({:.3} s)", elapsed.as_secs_f64()),
            Progress::Bars { bars, work, .. } => {
                if let Some((_, bar)) = bars.iter().find(|(s, _)| s == stage) {
                    bar.inc(1);
                    bar.set_message(name.to_string());
                }
                work.inc(estimated_s.round() as u64);
            }
        }
    }

    /// All work finished: close the bars.
    pub fn finish(&self) {
        if let Progress::Bars { bars, work, .. } = self {
            for (_, bar) in bars {
                bar.finish_with_message("");
            }
            work.finish();
        }
    }
}
