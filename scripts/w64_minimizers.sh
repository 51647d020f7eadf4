#!/usr/bin/env bash
# Per-strain-step cost of each minimizer on the bench's W = 64 lattice (tri_z32_w64: z = 3.2,
# seed 1000) at κ̃ = 1e-4 and 1e-6, the two cases the bench stage skips (docs/speed.md,
# "Cases left out"). Same grid, tolerance and iteration cap as the bench's default setting
# (γ = 0.01 … 1, 4 per decade, unrefined, tol 1e-6, max_iter 20000), one solver after the
# other in this one command, so the wall-time ratios against Newton share the machine state.
# Usage: scripts/w64_minimizers.sh BIN OUTDIR   (then scripts/w64_minimizers.py OUTDIR)
set -euo pipefail
bin=$1 out=$2
mkdir -p "$out"
[ -d "$out/net" ] || "$bin" generate --arch triangular --W 64 --z 3.2 --seed 1000 --out "$out/net"
for k in 0.0001 0.000001; do
  for s in newton lbfgs fire; do
    f="$out/k${k}_$s.parquet"
    [ -f "$f" ] && continue
    "$bin" sweep --network "$out/net" --kappa "$k" --gamma-min 0.01 --gamma-max 1 \
      --per-decade 4 --no-refine --tol 1e-6 --max-iter 20000 --solver "$s" --out "$f.tmp"
    mv "$f.tmp" "$f"
  done
done
