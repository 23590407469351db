#!/usr/bin/env python3
"""A/B timing of two builds of the benchmark binary on a shared machine: the two binaries run
alternately (A B A B ...) on the same filter, so load drifts hit both alike, and the table gives
each case's median time for A and B and the ratio A/B (> 1: B is faster).

Usage: tools/bench_ab.py BENCH_A BENCH_B --filter REGEX [--rounds 5] [--counter ns_per_particle]
       [--json OUT] [--min-time 0.3]
Ratios from one invocation only: timings from separate runs on a shared machine do not compare."""
import argparse, json, re, statistics, subprocess, sys


def run(binary, flt, min_time):
    cmd = [binary, f"--benchmark_filter={flt}", "--benchmark_format=json"]
    if min_time:
        cmd.append(f"--benchmark_min_time={min_time}")
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return {case(b["name"]): b for b in json.loads(out)["benchmarks"] if b.get("run_type", "iteration") == "iteration"}


def case(name):
    """A case's name without how long it ran (/min_time:0.500 or /iterations:17), so that builds
    from before and after a change of that setting (bench_step.cpp, session 7) still pair up."""
    return re.sub(r"/(min_time:[0-9.]+|iterations:[0-9]+)", "", name)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--filter", required=True)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--counter", default="", help="counter to compare instead of real_time")
    ap.add_argument("--min-time", default="")
    ap.add_argument("--json", default="")
    o = ap.parse_args()
    if o.rounds < 1:
        sys.exit("bench_ab.py: --rounds must be >= 1")
    samples = {}
    for r in range(o.rounds):
        for tag, binary in (("A", o.a), ("B", o.b)):
            for name, b in run(binary, o.filter, o.min_time).items():
                value = b[o.counter] if o.counter else b["real_time"]
                samples.setdefault(name, {"A": [], "B": []})[tag].append(value)
        print(f"round {r + 1}/{o.rounds} done", file=sys.stderr)
    unit = o.counter or "real_time"
    print(f"| case | A median ({unit}) | B median | A/B |")
    print("|---|---|---|---|")
    table = []
    for name, s in samples.items():
        if not s["A"] or not s["B"]:
            continue
        a, b = statistics.median(s["A"]), statistics.median(s["B"])
        table.append({"case": name, "a": s["A"], "b": s["B"], "median_a": a, "median_b": b, "ratio": a / b})
        print(f"| {name} | {a:.4g} | {b:.4g} | {a / b:.3f} |")
    if o.json:
        with open(o.json, "w") as f:
            json.dump({"a": o.a, "b": o.b, "filter": o.filter, "rounds": o.rounds, "unit": unit, "cases": table}, f, indent=1)


if __name__ == "__main__":
    main()
