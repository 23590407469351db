#!/usr/bin/env python3
"""Where the time of a 2-thread step goes, from the thread-by-thread region times of
bench/probes/omp_region_times.cpp (`make probe-regions`).

For each model and N the step on T threads splits exactly into its serial part (outside parallel
regions) and, summed over the regions a step opens, the start delay of the threads (fork), their
work (mean over threads), their waits at barriers inside, the last thread's lateness (tail) and the
join. Against the one-thread step T_1 that gives:
  - work inflation: the threads' work summed, over T_1's part that the regions cover (T_1 minus the
    serial part, which one thread runs the same way): how much more work the split costs
    (bandwidth, caches, the partition's extra pairs);
  - the speed-up without synchronisation: T_1 over serial + the busiest thread's work, the bound
    that better barriers or none could reach with today's split;
  - the speed-up with balanced work as well: T_1 over serial + mean work.

The table may hold several rounds of the probe (a column `round`): each round is modelled on its
own and the report gives the median of every figure over the rounds, and the range of the
speed-up, since on a shared machine one round's figures are not the machine's.

Usage: tools/region_model.py TIMES_TSV OUT_MD
"""
import csv
import os
import statistics
import sys
import tempfile
from collections import defaultdict

PARTS = ("fork", "work_mean", "barrier", "tail", "join")


def read(path):
    """{(round, model, n): {threads: {"step": us, "serial": us, part: us a step, "work_max": us a
    step, "regions": [(name, calls a step, wall us a call)]}}} and the '#' header lines."""
    header, cases = [], defaultdict(dict)
    with open(path) as f:
        lines = []
        for line in f:
            (header if line.startswith("#") else lines).append(line)
    for row in csv.DictReader(lines, delimiter="\t"):
        key, t = (row.get("round", "1"), row["model"], int(row["n"])), int(row["threads"])
        c = cases[key].setdefault(t, {"regions": [], **{p: 0.0 for p in PARTS}, "work_max": 0.0})
        if row["region"] == "step":
            c["step"] = float(row["wall_us"])
        elif row["region"] == "serial":
            c["serial"] = float(row["wall_us"])
        else:
            calls = float(row["calls_per_step"])
            for p in PARTS + ("work_max",):
                c[p] += calls * float(row[p + "_us"])
            c["regions"].append((row["region"], calls, float(row["wall_us"])))
    return header, cases


def model_rows(cases):
    """One row per round, model, N and thread count above one."""
    rows = []
    for (_, model, n), by_t in sorted(cases.items()):
        if 1 not in by_t:
            continue
        t1 = by_t[1]["step"]
        for t, c in sorted(by_t.items()):
            if t == 1:
                continue
            covered = t1 - c["serial"]
            rows.append({
                "model": model, "n": n, "threads": t, "t1": t1, "tT": c["step"],
                "speedup": t1 / c["step"], "serial": c["serial"],
                **{p: c[p] for p in PARTS}, "work_max": c["work_max"],
                "inflation": t * c["work_mean"] / covered if covered > 0 else float("nan"),
                "nosync": t1 / (c["serial"] + c["work_max"]),
                "balanced": t1 / (c["serial"] + c["work_mean"]),
                "regions": sorted(c["regions"], key=lambda r: -r[1] * r[2]),
            })
    return rows


def medians(rows):
    """The rows of every round combined: the median of each figure, the speed-up's range, the
    regions' time a step as medians by name."""
    groups = {}
    for r in rows:
        groups.setdefault((r["model"], r["n"], r["threads"]), []).append(r)
    out = []
    for (model, n, threads), rs in sorted(groups.items()):
        m = {"model": model, "n": n, "threads": threads, "rounds": len(rs),
             "speedup_min": min(r["speedup"] for r in rs), "speedup_max": max(r["speedup"] for r in rs)}
        for k in ("t1", "tT", "speedup", "serial", "work_max", "inflation", "nosync", "balanced") + PARTS:
            m[k] = statistics.median(r[k] for r in rs)
        per_step = {}
        for r in rs:
            for name, calls, wall in r["regions"]:
                per_step.setdefault(name, []).append(calls * wall)
        m["regions"] = sorted(((name, statistics.median(v)) for name, v in per_step.items()), key=lambda x: -x[1])
        out.append(m)
    return out


def markdown(header, rows):
    out = ["# Where the time of a 2-thread step goes", "",
           "From `bench/results/omp_region_times.tsv` (`make probe-regions`, tools/region_model.py).",
           "Source: " + " ".join(h.strip("# \n") for h in header), "",
           "us a step, medians over the rounds. The T-thread step = serial + fork + work + barrier +",
           "tail + join, summed over the regions a step opens. Inflation: the threads' work summed, over",
           "the part of the one-thread step the regions cover. Bounds: T_1 over serial + the busiest",
           "thread's work (no synchronisation), and over serial + the mean work (balanced as well).", "",
           "| model | N | T | rounds | T_1 | T_T | speed-up (range) | serial | fork | work | barrier | tail | join | "
           "inflation | bound, no sync | bound, balanced |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append("| {model} | {n} | {threads} | {rounds} | {t1:.1f} | {tT:.1f} | {speedup:.2f} ({speedup_min:.2f}-"
                   "{speedup_max:.2f}) | {serial:.1f} | {fork:.1f} | {work_mean:.1f} | {barrier:.1f} | {tail:.1f} | "
                   "{join:.1f} | {inflation:.2f} | {nosync:.2f} | {balanced:.2f} |".format(**r))
    out += ["", "The regions of each T-thread step by their time a step (us, medians over the rounds):", ""]
    for r in rows:
        parts = ", ".join(f"{name} {t:.1f}" for name, t in r["regions"][:6])
        out.append(f"- {r['model']}, N {r['n']}, {r['threads']} threads: {parts}")
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    header, cases = read(argv[1])
    rows = model_rows(cases)
    if not rows:
        print(f"region_model: {argv[1]} has no case with 1 and more threads", file=sys.stderr)
        return 1
    target = os.path.abspath(argv[2])
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(target), prefix=".region_model.")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(markdown(header, medians(rows)))
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException:
        os.unlink(tmp)
        raise
    print(f"region_model: {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
