#!/usr/bin/env python3
"""bench/probe_regions.sh (`make probe-regions`) end to end on a few steps: both tables written
into the directory given and nothing left beside them, a round column, every region named (no
unresolved local@ address, no "unknown"), and the model's table with a row per model and N.

Usage: check_probe_regions.py SOURCE_DIR BUILD_DIR"""
import csv
import os
import subprocess
import sys
import tempfile

source, build = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as d:
    r = subprocess.run(["bash", os.path.join(source, "bench", "probe_regions.sh"), build, "20", d, "1"],
                       capture_output=True, text=True, cwd=source)
    assert r.returncode == 0, r.stdout + r.stderr
    assert sorted(os.listdir(d)) == ["omp_region_model.md", "omp_region_times.tsv"], os.listdir(d)
    with open(os.path.join(d, "omp_region_times.tsv")) as f:
        lines = f.read().splitlines()
    assert lines[0].startswith("# commit ") and "OMP_WAIT_POLICY=" in lines[0], lines[0]
    rows = list(csv.DictReader(lines[1:], delimiter="\t"))
    assert rows and all(x["round"] == "1" for x in rows), lines[:3]
    for x in rows:
        assert not x["region"].startswith(("local@", "unknown")), x
    assert {x["n"] for x in rows} == {"12007", "36070", "55960"}, {x["n"] for x in rows}
    with open(os.path.join(d, "omp_region_model.md")) as f:
        md = f.read()
    for model in ("full", "elastic"):
        for n in ("12007", "36070", "55960"):
            assert f"| {model} | {n} | 2 | 1 |" in md, (model, n, md)
print("probe regions: ok")
