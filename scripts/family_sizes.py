#!/usr/bin/env python3
"""Per-family sizes of a profile's networks: z, L/l_c, mean fiber length over the box side.

    scripts/family_sizes.py [results/networks.parquet]

Prints a Markdown table (docs/networks.md, "The paper profile's families"). Box side: W for
the 2D lattice and Mikado, n·√2 ℓ₀ for the FCC lattice (n cells of edge √2 ℓ₀), the shortest
side for the FCC lattice sheared in a {111} plane (`network::fcc::lattice_111`); fiber_length
is the mean fiber length in ℓ₀ (Mikado: rod length L = 1, box W in units of L).
"""
import math
import sys

import pandas as pd

path = sys.argv[1] if len(sys.argv) > 1 else "results/networks.parquet"
d = pd.read_parquet(path)


def box_side(arch, n):
    if arch == "fcc":
        return n * math.sqrt(2)
    if arch == "fcc111":
        cells = [round(n * math.sqrt(2 / 3)), round(n / math.sqrt(3)), round(n * math.sqrt(2))]
        return min(max(c, 1) * a for c, a in zip(cells, [math.sqrt(3), math.sqrt(6), 1.0]))
    return n


side = pd.Series([box_side(a, n) for a, n in zip(d["arch"], d["size"])], index=d.index)
d = d.assign(box=side, ratio=d["fiber_length"] / side)
print("| set | arch | size | realizations | z | L/l_c | mean fiber length | box side | fiber/box |")
print("|---|---|---|---|---|---|---|---|---|")
for s, g in d.groupby("set", sort=True):
    print(
        f"| {s} | {g.arch.iloc[0]} | {g['size'].iloc[0]:g} | {len(g)} | {g.z.mean():.3f} | "
        f"{g.l_over_lc.mean():.2f} | {g.fiber_length.mean():.2f} | {g.box.iloc[0]:.2f} | "
        f"{g.ratio.mean():.2f} |"
    )
