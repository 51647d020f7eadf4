#!/usr/bin/env bash
# Issue 29: the default (`paper`) profile with its κ = 0 sweeps by the cone program, computed into
# the committed store ahead of the switch. CONFIG (default pipeline.toml) is copied with the
# `kappa0_solver = "newton"` lines of [profile.paper.protocols.*] removed (the code's default
# is the cone program), and the sweeps of that plan are run with the results directory RUNDIR,
# whose store is a link to this checkout's (so that neither run's lock blocks the other, and
# nothing this run publishes lands in results/). The switch itself, deleting those lines from
# pipeline.toml, lands once `fibernet status` shows no stale task under the copy. The run
# rewrites the store's name index (results/store/names, what `status` explains a task's key
# against) for the paper tasks; the index is restored on exit, so that it keeps describing
# the committed plan (after a kill -9: `git checkout -- results/store/names`).
# Usage: scripts/paper_conic.sh BIN RUNDIR [JOBS] [CONFIG] (copy BIN first).
set -eu
BIN=$1 RUNDIR=$2 JOBS=${3:-1} CONFIG=${4:-pipeline.toml}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
STORE=$ROOT/results/store
trap 'git -C "$ROOT" checkout -q -- results/store/names' EXIT
trap 'exit 143' TERM INT
mkdir -p "$RUNDIR/results"
ln -sfn "$STORE" "$RUNDIR/results/store"
awk '/^\[/ { paper = ($0 ~ /^\[profile\.paper\.protocols\./) }
     !(paper && /^kappa0_solver = "newton"/)' "$CONFIG" > "$RUNDIR/pipeline.toml"
cd "$RUNDIR"
"$BIN" run --config pipeline.toml --stage sweep -j "$JOBS" -k --quiet --yes
