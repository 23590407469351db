#!/usr/bin/env python3
"""The thread-scaling table of the whole step from a Google Benchmark JSON (`make bench`).

Reads the step/full and step/elastic cases (bench/bench_step.cpp, one per N and thread count),
takes each case's median ns per particle-step (the aggregate `median` if the run kept only
aggregates, else the median of its repetitions) and writes a Markdown table: model, phi, N,
threads, ns per particle-step, the speed-up over one thread (t_1 / t_T) and the parallel
efficiency (speed-up / T). Only figures of one run compare (docs/performance.md).

Usage: tools/thread_scaling.py BENCH_JSON OUT_MD
"""
import json
import os
import re
import statistics
import sys
import tempfile

CASE = re.compile(r"^step/(full|elastic)/N:(\d+)/omp:(\d+)/")
PHI = {12007: "0.10", 36070: "0.30", 55960: "0.465"}  # the paper's k = 3 grain counts


def medians(benchmarks):
    """{(model, n, threads): median ns per particle-step} over the step cases."""
    values, aggregated = {}, {}
    for b in benchmarks:
        m = CASE.match(b.get("name", ""))
        if not m or "ns_per_particle_step" not in b:
            continue
        key = (m.group(1), int(m.group(2)), int(m.group(3)))
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                aggregated[key] = b["ns_per_particle_step"]
        else:
            values.setdefault(key, []).append(b["ns_per_particle_step"])
    table = {k: statistics.median(v) for k, v in values.items()}
    table.update(aggregated)
    return table


def rows(table):
    """Table rows in order (model, N, threads) with speed-up and efficiency against 1 thread."""
    out = []
    for model, n, threads in sorted(table, key=lambda k: (k[0] != "full", k[1], k[2])):
        ns = table[(model, n, threads)]
        one = table.get((model, n, 1))
        speedup = one / ns if one else None
        out.append((model, PHI.get(n, "?"), n, threads, ns, speedup,
                    speedup / threads if speedup else None))
    return out


def markdown(rows_, context):
    fmt = lambda v, spec: "-" if v is None else format(v, spec)
    lines = ["# Thread scaling of the whole step", "",
             f"`make bench` (bench/bench_step.cpp, step/full and step/elastic), {context}.",
             "Median ns per particle-step; speed-up = t(1 thread) / t(T threads).", "",
             "| model | phi | N | threads | ns per particle-step | speed-up | efficiency |",
             "|---|---|---|---|---|---|---|"]
    for model, phi, n, threads, ns, speedup, eff in rows_:
        lines.append(f"| {model} | {phi} | {n} | {threads} | {ns:.2f} | {fmt(speedup, '.2f')} | "
                     f"{fmt(eff, '.2f')} |")
    return "\n".join(lines) + "\n"


def write_atomically(path, text):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".thread_scaling.")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1])
    try:
        with open(argv[1]) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"thread_scaling: cannot read {argv[1]}: {e}")
    table = medians(data.get("benchmarks", []))
    if not table:
        sys.exit(f"thread_scaling: {argv[1]} holds no step/full or step/elastic case with ns_per_particle_step")
    ctx = data.get("context", {})
    load = ctx.get("load_avg")
    load = ", ".join(f"{v:.2f}" for v in load) if isinstance(load, list) else "?"
    wait = ", ".join(f"{v}={ctx.get(v, '?')}" for v in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT"))
    context = f"{ctx.get('num_cpus', '?')} cpus, {ctx.get('date', 'date unknown')}, load {load}, {wait}"
    text = markdown(rows(table), context)
    write_atomically(argv[2], text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main(sys.argv)
