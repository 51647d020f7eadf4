#!/usr/bin/env bash
# Issue 29's speed target: the κ = 0 fixed sweep of tri_z38 r0 +γ at W = 64 (paper_sizes:
# z = 3.8, seed 3000) by the cone program (`--conic`) and by Newton (newton-pd, METIS, tol 1e-8),
# on the same 25 grid strains (γ = 0.001 … 10, 6 per decade, unrefined), one after the other in
# this one command so that the wall-time ratio shares the machine state. Each sweep's wall time
# goes to OUTDIR/times.txt. Usage: scripts/kappa0_w64_bench.sh BIN OUTDIR
# (then scripts/kappa0_w64_bench.py OUTDIR compares the rows).
set -euo pipefail
bin=$1 out=$2
mkdir -p "$out"
[ -d "$out/net" ] || "$bin" generate --arch triangular --W 64 --z 3.8 --seed 3000 --out "$out/net"
run() { # NAME ARGS...
  local name=$1; shift
  [ -f "$out/$name.parquet" ] && return
  local t0; t0=$(date +%s.%N)
  "$bin" sweep --network "$out/net" --kappa 0 --gamma-min 0.001 --gamma-max 10 --per-decade 6 \
    --no-refine --tol 1e-8 --direction 1 --out "$out/$name.tmp.parquet" "$@"
  mv "$out/$name.tmp.parquet" "$out/$name.parquet"
  awk -v a="$t0" -v b="$(date +%s.%N)" -v n="$name" 'BEGIN { printf "%s %.1f\n", n, b - a }' >> "$out/times.txt"
}
run conic --conic
run newton --solver newton-pd --ordering metis
