#!/usr/bin/env python3
"""Summarise scripts/w64_minimizers.sh: per solver and κ̃, cost per strain step and its ratio
to Newton's (same command), convergence, and the largest relative difference of σ and K from
Newton's sweep on the steps both converged. Usage: scripts/w64_minimizers.py OUTDIR"""
import sys
from pathlib import Path

import polars as pl

out = Path(sys.argv[1])
rows = []
for k in ["0.0001", "0.000001"]:
    ref = None
    for s in ["newton", "lbfgs", "fire"]:
        f = out / f"k{k}_{s}.parquet"
        if not f.exists():
            continue
        d = pl.read_parquet(f)
        if s == "newton":
            ref = d
        ok = d["status"] == "converged"
        row = {
            "kappa_tilde": float(k),
            "solver": s,
            "steps": d.height,
            "converged": int(ok.sum()),
            "median_residual": d["residual"].median(),
            "iterations_per_step": d["iterations"].mean(),
            "grad_evals_per_step": d["grad_evals"].mean(),
            "linear_solves_per_step": d["linear_solves"].mean(),
            "wall_per_step_s": d["wall_time_s"].mean(),
        }
        if ref is not None:
            row["wall_vs_newton"] = row["wall_per_step_s"] / ref["wall_time_s"].mean()
            both = ok & (ref["status"] == "converged")
            for q in ["sigma", "stiffness"]:
                rel = ((d[q] - ref[q]) / ref[q]).abs().filter(both)
                row[f"max_rel_diff_{q}"] = rel.max() if rel.len() else None
        rows.append(row)
pl.Config.set_tbl_cols(20)
pl.Config.set_tbl_width_chars(200)
print(pl.DataFrame(rows))
