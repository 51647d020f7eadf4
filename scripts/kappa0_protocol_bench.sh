#!/usr/bin/env bash
# Issue 29's 50× target as the two protocols run: the κ = 0 fixed sweep of tri_z38 r0 +γ at
# W = 64 (paper_sizes) by the cone program (`fibernet sweep --conic`: 25 grid strains, γ_c by its
# own cone program, no inserted strains) and by the stored protocol before the switch (the
# pipeline's Newton κ = 0 sweep task: newton-pd, METIS, tol 1e-8, recorded refinement, which
# bisects the rigidity jump), one after the other in this one command on the same stored
# network. Wall times to OUTDIR/times.txt; scripts/kappa0_w64_bench.py OUTDIR compares the rows
# on their common strains. Usage: scripts/kappa0_protocol_bench.sh BIN OUTDIR [CONFIG]
set -euo pipefail
bin=$1 out=$2 cfg=${3:-pipeline.toml}
mkdir -p "$out"
name="sweep/tri_z38/r0/fixed/k0/+1"
# The Newton task: the paper_sizes fixed protocol with κ = 0 by Newton.
awk '{ print } /^\[profile.paper_sizes.protocols.fixed\]/ { print "kappa0_solver = \"newton\"" }' \
  "$cfg" > "$out/newton.toml"
key=$("$bin" dag --config "$out/newton.toml" --profile paper_sizes | awk -v n="$name" '$1 == n { k = $NF } END { print k }')
gen=$("$bin" dag --config "$cfg" --profile paper_sizes | awk '$1 == "generate/tri_z38/r0" { k = $NF } END { print k }')
store=$(dirname "$cfg")/results/store
mkdir -p "$out/results/store/generate"
cp -r "$store"/generate/"$gen"* "$out/results/store/generate/"
net=$(ls -d "$out"/results/store/generate/"$gen"*.files)
timed() { # NAME COMMAND...
  local name=$1; shift
  local t0; t0=$(date +%s.%N)
  "$@"
  awk -v a="$t0" -v b="$(date +%s.%N)" -v n="$name" 'BEGIN { printf "%s %.1f\n", n, b - a }' >> "$out/times.txt"
}
[ -f "$out/conic.parquet" ] || timed conic "$bin" sweep --network "$net" --kappa 0 --gamma-min 0.001 \
  --gamma-max 10 --per-decade 6 --direction 1 --conic --out "$out/conic.parquet"
if [ ! -f "$out/newton.parquet" ]; then
  timed newton "$bin" run-task --config "$out/newton.toml" --profile paper_sizes \
    --results "$out/results" --key "$key"
  cp "$(ls "$out"/results/store/sweep/"$key"*.parquet)" "$out/newton.parquet"
fi
