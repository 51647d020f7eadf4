#!/usr/bin/env python3
"""Issue 30: the runs of scripts/kappa0_limit_bench.sh, row by row: the limit's rows against
the full model's at the same strain (the registered bound: relative |dσ| <= 1e-4, |dK| <= 1e-2,
docs/claims.md), the other rows for equality, and the cost of each variant (wall and thread CPU
seconds from each task's timing.parquet; iterations from its table).
Usage: scripts/kappa0_limit_compare.py DIR"""
import glob
import sys

import pandas as pd

SIGMA_BOUND, K_BOUND = 1e-4, 1e-2
d = sys.argv[1]
runs = {}
for line in open(f"{d}/runs.txt"):
    task, variant, key, wall = line.split()
    runs.setdefault(task, {})[variant] = (key, float(wall))


def load(key):
    [table] = glob.glob(f"{d}/results/store/sweep/{key}*.parquet")
    timing = pd.read_parquet(table.replace(".parquet", ".files/timing.parquet"))
    return pd.read_parquet(table), timing


print("task | wall full | wall limit | ratio | CPU full | CPU limit | CPU ratio | iterations full / limit"
      " | limit rows | max dσ rel | max dK rel | within bound | other rows equal")
for task, v in runs.items():
    (full, tf), (lim, tl) = load(v["full"][0]), load(v["limit"][0])
    m = full.merge(lim, on="gamma", suffixes=("_f", "_l"))
    at = m[m.status_l == "kappa0_limit"]
    ds = ((at.sigma_l - at.sigma_f) / at.sigma_f).abs().max()
    dk = ((at.stiffness_l - at.stiffness_f) / at.stiffness_f).abs().max()
    rest = m[m.status_l != "kappa0_limit"]
    equal = bool(((rest.sigma_l == rest.sigma_f) & (rest.stiffness_l == rest.stiffness_f)).all())
    wf, wl = v["full"][1], v["limit"][1]
    cf, cl = tf.cpu_time_s.sum(), tl.cpu_time_s.sum()
    ok = ds <= SIGMA_BOUND and dk <= K_BOUND
    print(f"{task} | {wf:.1f} s | {wl:.1f} s | {wf / wl:.2f} | {cf:.1f} s | {cl:.1f} s | {cf / cl:.2f} | "
          f"{full.iterations.sum()} / {lim.iterations.sum()} | {len(at)} of {len(lim)} | {ds:.2e} | {dk:.2e} | "
          f"{'yes' if ok else 'NO'} | {equal} ({len(rest)} rows; {len(full) - len(m)} full-model rows without a twin)")
    for _, r in at.iterrows():
        print(f"  γ = {r.gamma:+.4f}: σ {r.sigma_f:.6e} / {r.sigma_l:.6e}, K {r.stiffness_f:.6e} / {r.stiffness_l:.6e}")
