#!/usr/bin/env python3
"""Rerun stored tasks from their stored inputs and compare their tables with the stored ones.

    scripts/rerun_check.py FIBERNET PROFILE TASK_NAME [TASK_NAME ...]

Copies results/store to a scratch directory, deletes the named tasks there, runs the profile
(only the deleted tasks are stale: an identical output keeps every downstream key), and
compares each rerun task's table with the committed one, column by column (Parquet
provenance metadata such as the git commit may differ and is not compared). Exit 1 on any
difference. Issue 17's check that a restructuring preserved behaviour.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import pandas as pd


def key_of(store, name):
    for f in os.listdir(os.path.join(store, "names")):
        text = open(os.path.join(store, "names", f)).read()
        if re.search(r'^name = "%s"$' % re.escape(name), text, re.M):
            return re.search(r'^key = "(\w+)"$', text, re.M).group(1)
    sys.exit(f"rerun_check: no task named {name} in {store}/names")


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    fibernet, profile, names = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3:]
    store = "results/store"
    scratch = tempfile.mkdtemp(prefix="fibernet-rerun-")
    results = os.path.join(scratch, "results")
    shutil.copytree(store, os.path.join(results, "store"), symlinks=True)
    tasks = []
    for name in names:
        key = key_of(store, name)
        stage = next(d for d in os.listdir(store) if os.path.exists(f"{store}/{d}/{key}.toml"))
        base = os.path.join(results, "store", stage, key)
        for ext in (".parquet", ".toml", ".files"):
            p = base + ext
            if os.path.isdir(p):
                shutil.rmtree(p)
            elif os.path.exists(p):
                os.remove(p)
        tasks.append((name, stage, key))
    subprocess.run(
        [fibernet, "--results", results, "run", "--profile", profile, "-j", "2", "--quiet"],
        check=True,
    )
    bad = 0
    for name, stage, key in tasks:
        old = pd.read_parquet(os.path.join(store, stage, key + ".parquet"))
        new_path = os.path.join(results, "store", stage, key + ".parquet")
        if not os.path.exists(new_path):
            print(f"DIFFERENT {name}: the rerun wrote another key (its inputs changed)")
            bad += 1
            continue
        new = pd.read_parquet(new_path)
        same = list(old.columns) == list(new.columns) and old.equals(new)
        if not same:
            cols = [c for c in old.columns if c not in new or not old[c].equals(new[c])]
            print(f"DIFFERENT {name}: columns {cols}")
            bad += 1
        else:
            print(f"same      {name} ({len(old)} rows, {len(old.columns)} columns)")
    shutil.rmtree(scratch)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
