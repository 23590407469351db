#!/usr/bin/env python3
"""tools/thread_scaling.py on a benchmark JSON of known values: the medians it picks (aggregate
and per repetition), the speed-ups and efficiencies it computes, the cases it ignores, and the
error on a file without step cases."""
import json
import os
import subprocess
import sys
import tempfile

tool = os.path.join(sys.argv[1], "tools", "thread_scaling.py")


def case(name, ns, run_type="iteration", aggregate=None):
    b = {"name": name, "run_type": run_type, "ns_per_particle_step": ns}
    if aggregate:
        b["aggregate_name"] = aggregate
    return b


benchmarks = [
    # Aggregates only: the median is taken, not the mean.
    case("step/full/N:36070/omp:1/iterations:6/process_time/real_time_median", 12.0, "aggregate", "median"),
    case("step/full/N:36070/omp:1/iterations:6/process_time/real_time_mean", 99.0, "aggregate", "mean"),
    case("step/full/N:36070/omp:2/iterations:6/process_time/real_time_median", 8.0, "aggregate", "median"),
    # Repetitions: their median (3 of 5, 7, 3).
    case("step/elastic/N:12007/omp:1/iterations:17/process_time/real_time", 3.0),
    case("step/elastic/N:12007/omp:1/iterations:17/process_time/real_time", 5.0),
    case("step/elastic/N:12007/omp:1/iterations:17/process_time/real_time", 1.0),
    case("step/elastic/N:12007/omp:2/iterations:17/process_time/real_time", 4.0),
    # Not the thread-scaling cases.
    case("step_unbooked/full/N:36070/omp:2/iterations:6/process_time/real_time", 1.0),
    {"name": "forces/friction/N:36070/omp:1", "run_type": "iteration", "real_time": 1.0},
]
with tempfile.TemporaryDirectory() as d:
    src, out = os.path.join(d, "bench.json"), os.path.join(d, "scaling.md")
    with open(src, "w") as f:
        json.dump({"context": {"num_cpus": 2}, "benchmarks": benchmarks}, f)
    r = subprocess.run([sys.executable, tool, src, out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lines = [l for l in open(out).read().splitlines() if l.startswith("| ") and "model" not in l]
    expected = [
        "| full | 0.30 | 36070 | 1 | 12.00 | 1.00 | 1.00 |",
        "| full | 0.30 | 36070 | 2 | 8.00 | 1.50 | 0.75 |",
        "| elastic | 0.10 | 12007 | 1 | 3.00 | 1.00 | 1.00 |",
        "| elastic | 0.10 | 12007 | 2 | 4.00 | 0.75 | 0.38 |",
    ]
    assert lines == expected, "\n".join(lines)
    with open(src, "w") as f:
        json.dump({"benchmarks": benchmarks[-2:]}, f)
    r = subprocess.run([sys.executable, tool, src, os.path.join(d, "none.md")], capture_output=True, text=True)
    assert r.returncode != 0 and "no step/full or step/elastic case" in r.stderr, r.stderr
    assert not os.path.exists(os.path.join(d, "none.md"))
print("thread_scaling: ok")
