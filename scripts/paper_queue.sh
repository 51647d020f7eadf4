#!/usr/bin/env bash
# Issue 20: the `paper_sizes` profile's sweeps family by family, in priority order, then everything else.
# Each `fibernet run --set` skips what the store holds and publishes nothing (a profile publishes
# only when complete: the published files stay the default profile's); a session
# that ends mid-task loses only the running tasks. Usage: scripts/paper_queue.sh [BIN] [JOBS] [CONFIG]
# Copy the binary and the configuration first (a rebuild or an edit of pipeline.toml must not
# change them under a running queue; a binary rejects a configuration it does not know).
# The environment may set STAGE (default sweep), SETS (the order) and ONLY (a figure: the last
# run computes only what it needs; default the whole profile); scripts/gamma_c_sizes.sh does.
set -u
BIN=${1:-target/release/fibernet}
JOBS=${2:-2}
CONFIG=${3:-pipeline.toml}
STAGE=${STAGE:-sweep}
SETS=${SETS:-"tri_z32 tri_z36 mikado_z36 tri_z32_w64 tri_z36_w64 mikado_z36_w7 fcc_z32 fcc_z32_n7
      fcc111_z32 fcc111_z32_n6 tri_z38 tri_lc15"}
for set in $SETS; do
  echo "=== $(date -u +%FT%TZ) $set"
  "$BIN" run --config "$CONFIG" --profile paper_sizes --set "$set" --stage "$STAGE" -j "$JOBS" -k --quiet --yes ||
    echo "=== $set: failed tasks above"
done
echo "=== $(date -u +%FT%TZ) the rest: ${ONLY:-the whole profile}"
"$BIN" run --config "$CONFIG" --profile paper_sizes ${ONLY:+--only "$ONLY"} -j "$JOBS" -k --quiet --yes
