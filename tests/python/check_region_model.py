#!/usr/bin/env python3
"""tools/region_model.py on a region-times table of known values (the split of the 2-thread step,
the work inflation and the two bounds against a hand computation, the error on a table without a
one-thread case), then, given the probe, probe_omp_region_times itself on a small system: every
row's wall is the sum of its parts, every region is named, the regions fit inside the step.

Usage: check_region_model.py SOURCE_DIR [PROBE]"""
import csv
import os
import subprocess
import sys
import tempfile

tool = os.path.join(sys.argv[1], "tools", "region_model.py")
HEADER = ("round\tmodel\tn\tthreads\tsteps\tregion\tcalls_per_step\twall_us\tfork_us\twork_mean_us\twork_max_us\t"
          "barrier_us\ttail_us\tjoin_us\n")


def rounds_table(scale_2, t1):
    """One round: one thread a serial step of t1 us; two threads region A once a step (40 = 2 + 30 +
    5 + 2 + 1, busiest thread 33), region B every other step (20 = 1 + 15 + 0 + 3 + 1, busiest
    18), serial 10, a step of 10 + 40 + 0.5 x 20 = 60; every two-thread time times scale_2."""
    def times(*v):
        return tuple(x * scale_2 for x in v)
    return [
        ("full", 1000, 1, 50, "serial", 1, t1, 0, t1, t1, 0, 0, 0),
        ("full", 1000, 1, 50, "step", 1, t1, "", "", "", "", "", ""),
        ("full", 1000, 2, 50, "A+0x10", 1) + times(40, 2, 30, 33, 5, 2, 1),
        ("full", 1000, 2, 50, "B+0x20", 0.5) + times(20, 1, 15, 18, 0, 3, 1),
        ("full", 1000, 2, 50, "serial", 1) + times(10, 0, 10, 10) + (0, 0, 0),
        ("full", 1000, 2, 50, "step", 1) + times(60) + ("", "", "", "", "", ""),
    ]


# Round 2: every time twice round 1's (the same speed-up); round 3: a slower one-thread step.
# Medians: T_1 130, T_2 60, speed-up 1.67 (range 1.67-2.17), the parts as round 1's, inflation
# 2 x 37.5 / 90, bounds 100 / 52 and 100 / 47.5 (rounds 1 and 2 agree, round 3 is above them).
table = HEADER + "".join(
    "\t".join(map(str, (k,) + r)) + "\n"
    for k, rows in ((1, rounds_table(1, 100)), (2, rounds_table(2, 200)), (3, rounds_table(1, 130)))
    for r in rows)


def row_of(md):
    for line in md.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[:3] == ["full", "1000", "2"]:
            return cells
    raise AssertionError("no row for full, N 1000, 2 threads:\n" + md)


with tempfile.TemporaryDirectory() as d:
    src, out = os.path.join(d, "times.tsv"), os.path.join(d, "model.md")
    with open(src, "w") as f:
        f.write("# commit test, 2 cores\n" + table)
    r = subprocess.run([sys.executable, tool, src, out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(out) as f:
        md = f.read()
    cells = row_of(md)
    # rounds, T_1, T_T, speed-up, serial, fork, work, barrier, tail, join, inflation, the bounds.
    want = ["3", "130.0", "60.0", "1.67 (1.67-2.17)", "10.0", "2.5", "37.5", "5.0", "3.5", "1.5",
            f"{2 * 37.5 / 90:.2f}", f"{100 / (10 + 33 + 9):.2f}", f"{100 / 47.5:.2f}"]
    assert cells[3:] == want, (cells[3:], want)
    assert "A+0x10 40.0, B+0x20 10.0" in md, md
    # Without a one-thread case there is nothing to compare with: an error, no file.
    with open(src, "w") as f:
        f.write(HEADER + "1\tfull\t1000\t2\t50\tstep\t1\t60\t\t\t\t\t\t\n")
    os.unlink(out)
    r = subprocess.run([sys.executable, tool, src, out], capture_output=True, text=True)
    assert r.returncode == 1 and "no case with 1 and more threads" in r.stderr, r
    assert not os.path.exists(out)

if len(sys.argv) > 2:
    r = subprocess.run([sys.argv[2], "--n", "1500", "--steps", "40"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(r.stdout.splitlines(), delimiter="\t"))
    steps = {(x["model"], x["threads"]): float(x["wall_us"]) for x in rows if x["region"] == "step"}
    assert set(steps) == {(m, t) for m in ("full", "elastic") for t in ("1", "2")}, steps
    inside = {}
    for x in rows:
        if x["region"] == "step":
            continue
        assert not x["region"].startswith("unknown"), x
        parts = sum(float(x[p]) for p in ("fork_us", "work_mean_us", "barrier_us", "tail_us", "join_us"))
        wall = float(x["wall_us"])
        assert abs(parts - wall) <= 1e-3 * wall + 2e-3, x  # printed to 3 decimals
        assert float(x["work_max_us"]) >= float(x["work_mean_us"]) - 1e-3, x
        key = (x["model"], x["threads"])
        inside[key] = inside.get(key, 0.0) + float(x["calls_per_step"]) * wall
    for key, step in steps.items():
        assert abs(inside[key] - step) <= 1e-2 * step, (key, inside[key], step)  # serial closes the sum
    two = [x for x in rows if x["threads"] == "2" and x["region"] not in ("step", "serial")]
    assert any(x["region"].startswith("compute_forces") for x in two), two
print("region model: ok")
