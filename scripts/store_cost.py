#!/usr/bin/env python3
"""The paper profile's cost from its store (issue 20): CPU-hours of the stored sweep tasks, an
estimate for the ones not yet stored, and the wall time by dependency waves (as both executors
run them: a wave's tasks pulled in plan order by `cores` workers, the next wave after the last).

Usage: scripts/store_cost.py [FIBERNET] [PROFILE] [CORES...]   (default target/release/fibernet
paper 2 16 64). A sweep task's time is the sum of its per-step wall times (timing.parquet); other
tasks are counted as 0 s (each is seconds against the sweeps' minutes to hours). A sweep not yet
stored is estimated by the mean of the stored sweeps of the same set, protocol and κ̃; failing
that, by the store's entries of an *older* code version (or size) of the same set, protocol and
κ̃, times the set's ratio of current to older time measured on the task names stored in both
(the median, κ = 0 and κ̃ > 0 tasks apart; sizes and solvers changed, so this is a scaled
estimate, printed apart); for a κ̃ > 0 task of a set with no such ratio, by its older entries
times (N / N_older)^e, N the nodes of its network and e the bench's measured exponent of cost per
strain step in N for that architecture (results/speed_vs_error.parquet, scaling rows; Mikado
takes the triangular one; printed apart); then by the same set and protocol; with none, it is
counted as unestimated.
"""
import glob
import re
import subprocess
import sys
import tomllib
from collections import defaultdict
from functools import lru_cache

import pyarrow.parquet as pq

binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/fibernet"
profile = sys.argv[2] if len(sys.argv) > 2 else "paper"
cores = [int(c) for c in sys.argv[3:]] or [2, 16, 64]

dag = subprocess.run([binary, "dag", "--profile", profile], check=True,
                     capture_output=True, text=True).stdout
tasks, inputs = [], defaultdict(list)
for line in dag.splitlines():
    m = re.match(r"^(\S+)\s+\[(\w+) v\d+\] ([0-9a-f]+)$", line)
    if m:
        tasks.append(m.groups())
    elif line.startswith("    <- "):
        inputs[tasks[-1][0]].append(line[7:].strip())

def sweep_seconds(key_prefix):
    for t in glob.glob(f"results/store/sweep/{key_prefix}*.toml"):
        files = t[:-5] + ".files/timing.parquet"
        try:
            return sum(pq.read_table(files).column("wall_time_s").to_pylist())
        except FileNotFoundError:
            return None
    return None

@lru_cache(maxsize=None)
def nodes(generate_key):  # one read per network, however many sweeps use it
    for t in glob.glob(f"results/store/generate/{generate_key}*.parquet"):
        return pq.read_table(t).column("n_nodes").to_pylist()[0]
    return None

def bench_exponents():
    """arch → exponent of cost per step in N from the committed speed report's scaling rows."""
    try:
        t = pq.read_table("results/speed_vs_error.parquet").to_pylist()
    except FileNotFoundError:
        return {}
    out = {r["arch"]: r["scaling_exponent"] for r in t if r["series"] == "scaling"}
    if "triangular" in out:
        out.setdefault("mikado", out["triangular"])
    return out

def groups(name):  # sweep/<set>/r<r>/<protocol>/k<κ̃>/<dir>
    p = name.split("/")
    return (p[1], p[3], p[4]), (p[1], p[3])

def older_seconds(current_keys):
    """Per task name, the time and network size of its newest stored entry whose key the plan
    no longer has."""
    out = {}
    for t in sorted(glob.glob("results/store/sweep/*.toml")):
        with open(t, "rb") as f:
            meta = tomllib.load(f)
        if meta["key"][:12] in current_keys:
            continue
        try:
            s = sum(pq.read_table(t[:-5] + ".files/timing.parquet").column("wall_time_s").to_pylist())
        except FileNotFoundError:
            continue
        v = meta.get("version", 0)
        if meta["name"] not in out or out[meta["name"]][0] < v:
            out[meta["name"]] = (v, s, nodes(meta["inputs"][0][:12]))
    return {n: (s, size) for n, (_, s, size) in out.items()}

seconds, stored = {}, set()
for name, stage, key in tasks:
    if stage == "sweep":
        s = sweep_seconds(key)
        if s is not None:
            seconds[name] = s
            stored.add(name)
by_group = defaultdict(list)
for name in stored:
    for g in groups(name):
        by_group[g].append(seconds[name])
older = older_seconds({k for _, _, k in tasks})
old_group = defaultdict(list)
for name, (s, size) in older.items():
    old_group[groups(name)[0]].append((s, size))
key_of = {name: key for name, _, key in tasks}
exponent = bench_exponents()
def arch(name):
    return "fcc" if name.split("/")[1].startswith("fcc") else (
        "mikado" if name.split("/")[1].startswith("mikado") else "triangular")
def scale_group(name):  # κ = 0 tasks scale apart: their cost is the marginally rigid states
    p = name.split("/")
    return p[1], p[4] == "k0"

ratios = defaultdict(list)
for name in stored:
    if name in older and older[name][0] > 0:
        ratios[scale_group(name)].append(seconds[name] / older[name][0])
ratio = {k: sorted(v)[len(v) // 2] for k, v in ratios.items()}
unestimated, scaled, by_size = 0, defaultdict(float), defaultdict(float)
for name, stage, _ in tasks:
    if name in seconds:
        continue
    if stage != "sweep":
        seconds[name] = 0.0
        continue
    same, near = (by_group[g] for g in groups(name))
    old = old_group.get(groups(name)[0])
    family = scale_group(name)
    n_now = nodes(key_of[inputs[name][0]]) if inputs[name] else None
    if same:
        seconds[name] = sum(same) / len(same)
    elif old and family in ratio:
        seconds[name] = sum(t for t, _ in old) / len(old) * ratio[family]
        scaled[family] += seconds[name]
    elif old and not family[1] and arch(name) in exponent and n_now and all(n for _, n in old):
        e = exponent[arch(name)]
        seconds[name] = sum(t * (n_now / n) ** e for t, n in old) / len(old)
        by_size[family[0]] += seconds[name]
    elif near:
        seconds[name] = sum(near) / len(near)
    else:
        unestimated += 1
        seconds[name] = 0.0

wave = {}
for name, _, _ in tasks:
    wave[name] = max((wave[i] + 1 for i in inputs[name]), default=0)
waves = defaultdict(list)
for name, _, _ in tasks:
    waves[wave[name]].append(name)

def makespan(names, c):
    free = [0.0] * c
    for n in names:
        i = free.index(min(free))
        free[i] += seconds[n]
    return max(free)

sweeps = [n for n, s, _ in tasks if s == "sweep"]
done_h = sum(seconds[n] for n in stored) / 3600
left_h = sum(seconds[n] for n in sweeps if n not in stored) / 3600
print(f"profile {profile}: {len(tasks)} tasks, {len(sweeps)} sweeps, {len(stored)} stored")
print(f"CPU-h stored sweeps: {done_h:.2f}; estimated for the {len(sweeps) - len(stored)} others: "
      f"{left_h:.2f} ({unestimated} without an estimate, counted 0); total {done_h + left_h:.2f}")
for family in sorted(scaled):
    which = "κ = 0" if family[1] else "κ̃ > 0"
    print(f"  of which {family[0]} {which}: {scaled[family] / 3600:.2f} CPU-h scaled from older "
          f"entries by {ratio[family]:.2f} (median of {len(ratios[family])} task names)")
for family in sorted(by_size):
    print(f"  of which {family} κ̃ > 0: {by_size[family] / 3600:.2f} CPU-h from older entries "
          f"scaled by (N/N_older)^{exponent[arch('sweep/' + family)]:.2f} (bench exponent)")
per_set = defaultdict(float)
for n in sweeps:
    per_set[n.split("/")[1]] += seconds[n]
print("per set, CPU-h (stored + estimated; 0 where nothing estimates it): " + ", ".join(
    f"{k} {v / 3600:.1f}" for k, v in sorted(per_set.items())))
print(f"longest sweep task: {max(seconds[n] for n in sweeps) / 3600:.2f} h; "
      f"{len(waves)} dependency waves")
for c in cores:
    wall = sum(makespan(waves[w], c) for w in sorted(waves))
    print(f"wall on {c} cores by waves (from scratch): {wall / 3600:.1f} h")
