#!/usr/bin/env bash
# Issue 30: the κ̃ → 0 limit (docs/model.md, sweep::limit) against the full model, in one command:
# each named sweep task of the paper profile is run as stored (full model) and with
# `kappa0_limit = 3.0` on its protocol, one after the other, into a scratch store whose
# generate/ and rigidity/ are the committed store's (the tasks' inputs). Then
# scripts/kappa0_limit_compare.py compares them row by row against the registered bound.
# Usage: scripts/kappa0_limit_bench.sh BIN DIR TASK...   (TASK: e.g. sweep/tri_z32/r0/fixed/k0.000001/+1)
set -euo pipefail
BIN=$(realpath "$1"); DIR=$2; shift 2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$DIR/results/store"
for d in generate rigidity; do ln -sfn "$ROOT/results/store/$d" "$DIR/results/store/$d"; done
cp "$ROOT/pipeline.toml" "$DIR/full.toml"
python3 - "$DIR/full.toml" "$DIR/limit.toml" <<'PY'
import sys
s = open(sys.argv[1]).read()
i = s.index('[profile.paper.protocols.fixed]')
k = s.index('\n', s.index('record_refine = true', i))
open(sys.argv[2], 'w').write(s[:k + 1] + 'kappa0_limit = 3.0\n' + s[k + 1:])
PY
key() { "$BIN" dag --profile paper --config "$1" | awk -v t="$2" '$1 == t && !seen { print $NF; seen = 1 }'; }
for task in "$@"; do
  for variant in full limit; do
    k=$(key "$DIR/$variant.toml" "$task")
    start=$(date +%s.%N)
    "$BIN" run-task --key "$k" --config "$DIR/$variant.toml" --profile paper --results "$DIR/results" >/dev/null
    echo "$task $variant $k $(echo "$(date +%s.%N) - $start" | bc)"
  done
done | tee "$DIR/runs.txt"
