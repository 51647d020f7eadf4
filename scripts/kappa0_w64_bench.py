#!/usr/bin/env python3
"""Compare the two sweeps of scripts/kappa0_w64_bench.sh: wall times (times.txt), and at each
strain where both rows are `converged` the relative differences of E/V, σ and K (the issue-29
tolerances: at the first rigid strain E ≤ 1e-7, σ ≤ 1e-6; beyond it E ≤ 1e-9, σ ≤ 1e-7,
K ≤ 1e-5). Usage: scripts/kappa0_w64_bench.py OUTDIR"""
import sys
import pandas as pd

out = sys.argv[1]
times = dict(line.split() for line in open(f"{out}/times.txt"))
c, n = (pd.read_parquet(f"{out}/{k}.parquet") for k in ("conic", "newton"))
print(f"wall: conic {times['conic']} s, newton {times['newton']} s, "
      f"ratio {float(times['newton']) / float(times['conic']):.1f}")
print("statuses: conic", dict(c.status.value_counts()), "newton", dict(n.status.value_counts()))
both = c.merge(n, on="gamma", suffixes=("_c", "_n"))
both = both[(both.status_c == "converged") & (both.status_n == "converged")]
rigid = both[both.energy_density_c > 0]
first = rigid.gamma.min()
for label, rows in (("first rigid strain", rigid[rigid.gamma == first]),
                    ("beyond it", rigid[rigid.gamma > first])):
    rel = {q: ((rows[f"{q}_c"] - rows[f"{q}_n"]).abs() / rows[f"{q}_n"].abs()).max()
           for q in ("energy_density", "sigma", "stiffness")}
    print(f"{label}: " + ", ".join(f"{q} {v:.1e}" for q, v in rel.items()))
print("conic strains ambiguous:", list(c.gamma[c.status == "ambiguous"].round(4)))
print("newton strains stalled:", list(n.gamma[n.status == "stalled"].round(4)))
