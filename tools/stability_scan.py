#!/usr/bin/env python3
"""Where the fixed step dt = 0.0005 breaks (issue 5): `make stability`.

Stress scenes in reduced boxes, one factor at a time from a base (phi = 0.45, k = 3, xi = 1,
F = 2500): F up to 10000, phi up to 0.5, k up to 10, xi up to 5. Each runs with guard 0 (none:
only a core crossing, a NaN or the energy books stop it) and guard 1 (check: stops when a contact
is too fast or stiff for dt), and, for the intruder's speed and the guard's work, with guard 2.
Then the adaptive guard's cost at the paper's largest force (F = 2500, phi = 0.465) against the
unguarded step, interleaved in this one invocation. Writes scan.csv, scan.md, meta.json.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import time

BASE = dict(phi=0.45, k=3.0, xi=1.0, force=2500.0)
AXES = [("force", [500.0, 1000.0, 2500.0, 5000.0, 10000.0]),
        ("phi", [0.30, 0.50]),
        ("k", [5.0, 10.0]),
        ("xi", [3.0, 5.0])]


def box_for(k):
    # A few intruder ranges wide: the intruder-grain range is 1.1 (1 + k)/2 plus the skin.
    return "[24,14,14]" if k > 5 else "[20,10,10]"


def run(binary, out, sets, env):
    cmd = ["nice", "-n", "10", binary, "run", "--quiet", "--threads", "1", "--jobs", "1", "--seeds", "1",
           "--out", out, "--force", "--cache", os.path.join(os.path.dirname(out), "prepared")]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.time() - t0
    msg = (p.stderr.strip().splitlines() or [""])[-1]
    return p.returncode, msg, wall


def classify(rc, msg):
    if rc == 0:
        return "ran"
    if "core overlap" in msg:
        return "core crossing"
    if "too fast or too stiff" in msg:
        return "guard stop"
    if "energy books" in msg:
        return "books error"
    if "not finite" in msg or "nan" in msg.lower():
        return "NaN"
    if "placement" in msg.lower() or "place" in msg.lower():
        return "cannot place"
    return "error"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="build/intrudermd")
    ap.add_argument("--out", default="data/stability")
    ap.add_argument("--work", default="runs/stability")
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--cost-repeats", type=int, default=2)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.work, exist_ok=True)
    binary = os.path.abspath(a.bin)
    env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS="1")
    load0 = open("/proc/loadavg").read().strip()
    t_start = time.time()

    points = [dict(BASE)]
    for key, values in AXES:
        for v in values:
            p = dict(BASE)
            p[key] = v
            if p not in points:
                points.append(p)
    # Strong noise alone (hot grains, T_s ~ 8 at xi = 5): grain-grain impacts, small F.
    for phi in (0.30, 0.45):
        points.append(dict(phi=phi, k=3.0, xi=5.0, force=20.0))
    rows = []
    for p in points:
        for guard in (0, 1, 2):
            name = f"phi{p['phi']}_k{p['k']:g}_xi{p['xi']:g}_F{p['force']:g}_g{guard}"
            out = os.path.join(a.work, name)
            sets = [f"box.lengths={box_for(p['k'])}", f"grains.phi={p['phi']}", f"intruder.k={p['k']}",
                    f"drive.xi={p['xi']}", f"drive.force={p['force']}", "drive.mu=0.1", "integration.dt=0.0005",
                    "drive.n_kick=200", f"integration.guard={guard}", "preparation.duration=5",
                    "preparation.initial_speed=1.5", f"run.duration={a.duration}",
                    f"run.steady_start={a.duration / 2}", "output.series_interval=0.1", "output.field_radius=0"]
            rc, msg, wall = run(binary, out, sets, env)
            row = dict(p, guard=guard, outcome=classify(rc, msg), wall_s=round(wall, 2), V_s="", V_max="",
                       fail_t="", rate_dt_max="", substeps="", books_ratio="", message=msg if rc else "")
            series = os.path.join(out, "seed_000.csv")
            if os.path.exists(series):
                with open(series) as fh:
                    data = list(csv.DictReader(l for l in fh if not l.startswith("#")))
                if data:
                    vx = [float(d["V_x"]) for d in data]
                    row["V_max"] = f"{max(vx):.4g}"
                    late = [float(d["V_x"]) for d in data if float(d["t"]) >= a.duration / 2]
                    if rc == 0 and late:
                        row["V_s"] = f"{sum(late) / len(late):.4g}"
                    if rc:
                        row["fail_t"] = data[-1]["t"]
            if rc == 0:
                rj = json.load(open(os.path.join(out, "run.json")))
                row["rate_dt_max"] = rj["guard_max_rate_dt"]
                row["substeps"] = rj["guard_substeps"]
                row["books_ratio"] = rj.get("energy_residual_ratio_max", "")
            m = re.search(r"at step (\d+) \(t = ([0-9.e+-]+)\)", msg)
            if m:
                row["fail_t"] = m.group(2)
            m = re.search(r"needs dt <= ([0-9.e+-]+)", msg)
            if m:
                row["message"] = f"needs dt <= {m.group(1)}; " + row["message"][:160]
            rows.append(row)
            print(f"[stability] {name}: {row['outcome']} ({wall:.1f} s) {row['message'][:120]}", file=sys.stderr, flush=True)

    keys = ["phi", "k", "xi", "force", "guard", "outcome", "fail_t", "V_s", "V_max", "rate_dt_max", "substeps",
            "books_ratio", "wall_s", "message"]
    with open(os.path.join(a.out, "scan.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in keys})

    # The guard's cost at the paper's largest force, interleaved so both see the same load.
    cost = []
    for rep in range(a.cost_repeats):
        for guard in (2, 0):
            out = os.path.join(a.work, f"cost_g{guard}_{rep}")
            sets = ["box.lengths=[24,12,12]", "grains.phi=0.465", "intruder.k=3", "drive.force=2500",
                    f"integration.guard={guard}", "preparation.duration=10", "preparation.initial_speed=1.5",
                    "run.duration=5", "run.steady_start=2", "output.field_radius=0"]
            rc, msg, wall = run(binary, out, sets, env)
            rj = json.load(open(os.path.join(out, "run.json"))) if rc == 0 else {}
            seeds = list(csv.DictReader(l for l in open(os.path.join(out, "seeds.csv")) if not l.startswith("#"))) if rc == 0 else []
            cost.append(dict(guard=guard, rep=rep, outcome=classify(rc, msg), seed_wall=float(seeds[0]["wall_s"]) if seeds else None,
                             ns=rj.get("ns_per_particle_step_per_core"), substeps=rj.get("guard_substeps"),
                             load=os.getloadavg()[0]))
            print(f"[stability] cost guard {guard} rep {rep}: {cost[-1]}", file=sys.stderr, flush=True)
    g2 = [c["seed_wall"] for c in cost if c["guard"] == 2 and c["seed_wall"]]
    g0 = [c["seed_wall"] for c in cost if c["guard"] == 0 and c["seed_wall"]]
    ratio = (sum(g2) / len(g2)) / (sum(g0) / len(g0)) if g2 and g0 else None

    with open(os.path.join(a.out, "scan.md"), "w") as fh:
        fh.write("# Fixed step dt = 0.0005 under stress (generated by tools/stability_scan.py; see meta.json)\n\n")
        fh.write(f"Reduced boxes (20 x 10 x 10; 24 x 14 x 14 for k = 10), one seed, preparation 5, run {a.duration} "
                 "time units, mu = 0.1. guard 0: none (only a core crossing, NaN or the energy books stop a run); "
                 "1: check (stops when a contact is too fast or stiff for dt); 2: adaptive sub-steps (default). "
                 "V_s: mean intruder V_x (grains' COM frame) over the second half; V_max: largest V_x row.\n\n")
        fh.write("| phi | k | xi | F | guard | outcome | at t | V_s | V_max | max rate x dt | sub-steps | books ratio | wall s | message |\n")
        fh.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            fh.write("| " + " | ".join(str(r[k]).replace("|", "/") for k in keys) + " |\n")
        fh.write("\n## Guard cost at F = 2500, phi = 0.465 (box 24 x 12 x 12, k = 3, 5 time units, interleaved)\n\n")
        fh.write("| guard | repeat | outcome | seed wall s | ns / particle-step | sub-steps | load |\n|---|---|---|---|---|---|---|\n")
        for c in cost:
            fh.write(f"| {c['guard']} | {c['rep']} | {c['outcome']} | {c['seed_wall']} | {c['ns']} | {c['substeps']} | {c['load']:.2f} |\n")
        fh.write(f"\nAdaptive guard / no guard, mean seed wall: **{ratio:.3g}**\n" if ratio else "\nratio: unavailable\n")
    json.dump(dict(command=" ".join(sys.argv), loadavg_start=load0, loadavg_end=open("/proc/loadavg").read().strip(),
                   wall_s=round(time.time() - t_start, 1), guard_cost_ratio=ratio,
                   version=subprocess.run([binary, "--version"], capture_output=True, text=True).stdout.strip()),
              open(os.path.join(a.out, "meta.json"), "w"), indent=1)
    print(f"[stability] done; guard cost ratio {ratio}", file=sys.stderr)


if __name__ == "__main__":
    main()
