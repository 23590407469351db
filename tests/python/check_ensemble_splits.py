#!/usr/bin/env python3
"""bench/ensemble_splits.sh (`make bench-splits`) end to end on the smallest scene and a short
run: one row per split of the machine's cores and round, the header naming the wait, the
summary table on stdout, and nothing written but the CSV asked for.

Usage: check_ensemble_splits.py SOURCE_DIR BINARY"""
import csv
import os
import subprocess
import sys
import tempfile

source, binary = sys.argv[1], sys.argv[2]
cores = os.cpu_count() or 1
with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "splits.csv")
    env = dict(os.environ, PHIS="010", SEEDS="2", RUN="0.01")
    r = subprocess.run(["bash", os.path.join(source, "bench", "ensemble_splits.sh"), binary, "1", out],
                       capture_output=True, text=True, cwd=source, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert os.listdir(d) == ["splits.csv"], os.listdir(d)
    with open(out) as f:
        lines = f.read().splitlines()
    assert lines[0].startswith("# ") and "OMP_WAIT_POLICY=" in lines[0] and "2 seeds of 0.01" in lines[0], lines[0]
    rows = list(csv.DictReader(lines[1:]))
    splits = {(int(x["jobs"]), int(x["threads"])) for x in rows}
    want = {(1, 1)} | {(j, t) for j in range(1, cores + 1) for t in range(1, cores + 1) if 1 < j * t <= cores}
    assert splits == want and len(rows) == len(want), (splits, want)
    assert all(x["N"] == "12007" and float(x["seconds"]) > 0 for x in rows), rows
    assert "| paper_phi010 | 12007 | 1 x 1 |" in r.stdout and "1.00 |" in r.stdout, r.stdout
print("ensemble splits: ok")
