//! Progress reporting: one indicatif bar per stage (counts, ETA), or log lines (`--quiet`).

use std::time::Duration;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

/// Reports task completions. Shared by the executor's worker threads.
pub enum Progress {
    Bars {
        bars: Vec<(String, ProgressBar)>,
        _multi: MultiProgress,
    },
    Log,
}

impl Progress {
    /// Bars for `stages` (name, number of tasks to run), or log lines when `quiet`.
    pub fn new(stages: &[(String, u64)], quiet: bool) -> Progress {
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
        Progress::Bars {
            bars,
            _multi: multi,
        }
    }

    /// A task finished.
    pub fn done(&self, stage: &str, name: &str, elapsed: Duration) {
        match self {
            Progress::Log => eprintln!("done {name} ({:.3} s)", elapsed.as_secs_f64()),
            Progress::Bars { bars, .. } => {
                if let Some((_, bar)) = bars.iter().find(|(s, _)| s == stage) {
                    bar.inc(1);
                    bar.set_message(name.to_string());
                }
            }
        }
    }

    /// All work finished: close the bars.
    pub fn finish(&self) {
        if let Progress::Bars { bars, .. } = self {
            for (_, bar) in bars {
                bar.finish_with_message("");
            }
        }
    }
}
