#!/usr/bin/env bash
# Issue 32: the γ_c size series of `paper_sizes` (sets gc_*, figure gamma_c_size; docs/claims.md
# "γ_c over box size"), set by set, cheapest first, into the committed store: rigidity tasks
# only, then the figure once every set is stored. A session that ends mid-set loses only the
# running tasks. Usage: scripts/gamma_c_sizes.sh [BIN] [JOBS] [CONFIG] (copy BIN and CONFIG first).
set -u
BIN=${1:-target/release/fibernet}
JOBS=${2:-2}
CONFIG=${3:-pipeline.toml}
SETS="gc_tri_z32_w32 gc_tri_z36_w32 gc_mikado_z36_w5 gc_fcc_z32_n4 gc_mikado_z36_w7
      gc_fcc111_z32_n5 gc_tri_z32_w64 gc_tri_z36_w64 gc_fcc_z32_n6 gc_fcc111_z32_n7
      gc_mikado_z36_w10 gc_tri_z32_w128 gc_tri_z36_w128 gc_fcc_z32_n8 gc_fcc_z32_n10 gc_fcc_z32_n12"
for set in $SETS; do
  echo "=== $(date -u +%FT%TZ) $set"
  "$BIN" run --config "$CONFIG" --profile paper_sizes --set "$set" --stage rigidity -j "$JOBS" -k --quiet --yes ||
    echo "=== $set: failed tasks above"
done
echo "=== $(date -u +%FT%TZ) the figure"
"$BIN" run --config "$CONFIG" --profile paper_sizes --only gamma_c_size -j "$JOBS" -k --quiet --yes
