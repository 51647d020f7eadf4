#!/usr/bin/env python3
"""Progress of the γ_c size series (issue 32) read from the store before the figure exists:
per gc_* set, the rigidity tasks stored, mean ± SE over realizations (each the mean of ±γ; SE
only from ≥ 5) of the onset of extensive rigidity and of the first-tension γ_c, the string
fraction (backbone on < 10% of fibers) and the CPU seconds. The registered figure is
`gamma_c_size` (docs/claims.md, "γ_c over box size"). Usage: scripts/gamma_c_sizes_progress.py [RESULTS]"""
import glob, re, sys, tomllib
import pandas as pd

res = sys.argv[1] if len(sys.argv) > 1 else "results"
rows = []
for f in glob.glob(f"{res}/store/names/*.toml"):
    rec = tomllib.load(open(f, "rb"))
    m = re.fullmatch(r"rigidity/(gc_\w+)/r(\d+)/([+-]1)", rec["name"])
    if not m:
        continue
    base = f"{res}/store/rigidity/{rec['key']}"
    try:
        side = tomllib.load(open(base + ".toml", "rb"))
        df = pd.read_parquet(base + ".parquet")
    except FileNotFoundError:
        continue
    r = df.iloc[0]
    rows.append(dict(set=m[1], real=int(m[2]), onset=r.gamma_c_rigid, tension=r.gamma_c_tension,
                     string=r.backbone_fibers < 0.1 * r.n_fibers, seconds=side.get("seconds", float("nan"))))
d = pd.DataFrame(rows)
if d.empty:
    sys.exit("no rigidity task of a gc_* set stored")
for s, g in sorted(d.groupby("set"), key=lambda x: x[0]):
    per = g.groupby("real")[["onset", "tension"]].mean()
    n = len(per)
    def fmt(c):
        m, se = per[c].mean(), per[c].std(ddof=1) / n ** 0.5 if n > 1 else float("nan")
        return f"{m:.4f} ± {se:.4f}" if n >= 5 else f"{m:.4f}"
    print(f"{s:20s} tasks {len(g):3d} realizations {n:2d}  onset {fmt('onset')}  tension {fmt('tension')}"
          f"  strings {g.string.mean():.2f}  cpu {g.seconds.sum():8.1f} s")
