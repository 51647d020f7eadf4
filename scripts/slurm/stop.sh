#!/bin/sh
# Stop the test cluster started by start.sh DIR: signal slurmd, slurmctld and munged (by their pid
# files), wait up to 10 s for them to exit, then SIGKILL what is left. Leaves DIR (logs) in place.
# Usage: stop.sh DIR
set -u

dir=${1:?usage: stop.sh DIR}
pids=""
for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null && pids="$pids $pid"
    rm -f "$pidfile"
done

status=0
i=0
for pid in $pids; do
    while kill -0 "$pid" 2>/dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
    if kill -0 "$pid" 2>/dev/null; then
        kill -9 "$pid" 2>/dev/null
        echo "stop.sh: process $pid did not exit on SIGTERM; sent SIGKILL" >&2
        status=1
    fi
done
exit $status
