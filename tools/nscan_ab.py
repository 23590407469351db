#!/usr/bin/env python3
"""A/B of two intrudermd binaries on the N scan of bench/scaling.sh (full model at phi = 0.30,
box 70:30:30 scaled to N, one seed, one thread): the two binaries run alternately, A B A B ..., at
each N, and the table gives the median production-phase cost per particle-step of each, in total
and per phase (run.json), and the ratio A/B (> 1: B is faster).

Usage: tools/nscan_ab.py BIN_A BIN_B [--n 100000 300000 1000000] [--rounds 2] [--steps 3000]
       [--threads 1] [--json OUT]
Ratios from one invocation only: timings from separate runs on a shared machine do not compare."""
import argparse, json, math, os, statistics, subprocess, sys, tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def box_for(n):
    s = (n * math.pi / 6 / 0.30 / (70 * 30 * 30)) ** (1 / 3)
    return "[%.4f, %.4f, %.4f]" % (70 * s, 30 * s, 30 * s)


def run(binary, n, steps, threads, work):
    out = os.path.join(work, "run")
    dt = 0.0005  # the time step of data/scenes/paper_phi030_k3.toml: --steps counts these
    cmd = [binary, "run", os.path.join(REPO, "data/scenes/paper_phi030_k3.toml"), "--out", out, "--force", "--quiet",
           "--threads", str(threads), "--jobs", "1", "--seeds", "1", "--cache", os.path.join(work, "prepared"),
           "--set", "box.lengths=" + box_for(n), "--set", "grains.count=0", "--set", "grains.phi=0.30",
           "--set", "drive.force=100.0", "--set", "preparation.duration=0.5",
           "--set", "run.duration=%g" % (steps * dt), "--set", "run.steady_start=%g" % (steps * dt / 2)]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    j = json.load(open(os.path.join(out, "run.json")))
    per = n * steps / 1e9  # particle-steps in units that turn seconds into ns per particle-step
    row = {"total": j["ns_per_particle_step_per_core"]}
    for k, v in j["phase_seconds"].items():
        row[k] = v / per
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--n", type=int, nargs="+", default=[100000, 300000, 1000000])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--json", default="")
    o = ap.parse_args()
    if o.rounds < 1 or o.steps < 2 or o.threads < 1 or min(o.n) < 100:
        sys.exit("nscan_ab.py: --rounds >= 1, --steps >= 2, --threads >= 1 and every --n >= 100")
    results = {}
    with tempfile.TemporaryDirectory(prefix="imd_nscan_") as work:
        for n in o.n:
            # A short first run prepares the state and caches it, so that the timed runs of both
            # binaries start from the same grains and none of them pays for the preparation.
            run(o.a, n, 20, o.threads, work)
            samples = {"A": [], "B": []}
            for r in range(o.rounds):
                for tag, binary in (("A", o.a), ("B", o.b)):
                    samples[tag].append(run(binary, n, o.steps, o.threads, work))
                print(f"N = {n}: round {r + 1}/{o.rounds} done", file=sys.stderr)
            results[n] = samples
    keys = ["total", "force", "integrate", "neighbour"]
    print(f"| N | phase | A median (ns per particle-step) | B median | A/B |")
    print("|---|---|---|---|---|")
    for n, s in results.items():
        for k in keys:
            a = statistics.median(x.get(k, float("nan")) for x in s["A"])
            b = statistics.median(x.get(k, float("nan")) for x in s["B"])
            print(f"| {n} | {k} | {a:.2f} | {b:.2f} | {a / b:.3f} |")
    if o.json:
        with open(o.json, "w") as f:
            json.dump({"a": o.a, "b": o.b, "threads": o.threads, "steps": o.steps,
                       "samples": {str(n): s for n, s in results.items()}}, f, indent=1)


if __name__ == "__main__":
    main()
