#!/usr/bin/env python3
"""Parsing and the table for bench/vs_lammps.sh.

  report.py lammps LOG            -> one line: ns_per_particle_step neighs_per_atom builds cpu_pct dE_per_N
  report.py ours RUNDIR           -> one line: ns_per_particle_step - builds - dE_per_N
  report.py table RAW.tsv         -> the markdown tables on stdout

ns per particle-step is wall-clock time of the timed loop / (particles * steps):
LAMMPS: "Loop time of X on P procs for S steps with N atoms" (excludes setup);
IntruderMD: run.json's production-phase ns_per_particle_step_per_core divided by the threads.
dE_per_N: the largest |E(t) - E(0)| over the thermo / series rows, per particle.
"""
import csv
import json
import re
import statistics
import sys
from collections import defaultdict


def parse_lammps(path):
    text = open(path).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        sys.exit(f"{path}: no 'Loop time' line (LAMMPS failed?)")
    loop, steps, atoms = float(m.group(1)), int(m.group(3)), int(m.group(4))
    neighs = re.search(r"Ave neighs/atom = ([0-9.eE+-]+)", text)
    builds = re.search(r"Neighbor list builds = (\d+)", text)
    cpu = re.search(r"([0-9.]+)% CPU use", text)
    # thermo rows: step temp ke pe etotal
    head = text.find("Step Temp KinEng PotEng TotEng")
    energies = []
    for line in text[head:m.start()].splitlines()[1:]:
        w = line.split()
        if len(w) == 5 and w[0].isdigit():
            energies.append(float(w[4]))
    de = max(abs(e - energies[0]) for e in energies) / atoms if energies else float("nan")
    print(f"{loop / (atoms * steps) * 1e9:.4f} {float(neighs.group(1)) if neighs else float('nan'):.4f} "
          f"{builds.group(1) if builds else '-'} {cpu.group(1) if cpu else '-'} {de:.6g}")


def parse_ours(rundir):
    run = json.load(open(f"{rundir}/run.json"))
    summ = json.load(open(f"{rundir}/summary.json"))
    n = summ["grains"] + (1 if summ["intruder_k"] > 0 else 0)
    ns = run["ns_per_particle_step_per_core"] / run["threads_per_seed"]
    energies = []
    with open(f"{rundir}/seed_000.csv") as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        energies = [float(r["E_total"]) for r in rows]
    de = max(abs(e - energies[0]) for e in energies) / n if energies else float("nan")
    print(f"{ns:.4f} - {run['neighbour_builds']} - {de:.6g}")


QUIET = 0.3  # cores used by other processes below which a run counts as quiet


def med(xs):
    xs = [x for x in xs if x == x]
    return statistics.median(xs) if xs else float("nan")


def table(raw):
    rows = list(csv.DictReader(open(raw), delimiter="\t"))
    cases = defaultdict(lambda: defaultdict(list))
    order = []
    for r in rows:
        key = (r["model"], r["phi"], r["cores"])
        if key not in order:
            order.append(key)
        cases[key][r["code"]].append(r)
    out = []
    out.append("| model | phi | N | neighbours/particle LAMMPS | ours | cores (ours: OMP threads, LAMMPS: MPI ranks) "
               "| ns/particle-step ours | LAMMPS | LAMMPS/ours | runs | list builds ours / LAMMPS | LAMMPS %CPU "
               "| others' cores ours / LAMMPS |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for key in order:
        model, phi, cores = key
        o, l = cases[key]["ours"], cases[key]["lammps"]
        n = l[0]["N"]  # grains (ours adds the intruder in the frictional rows)
        to = med([float(r["ns"]) for r in o])
        tl = med([float(r["ns"]) for r in l])
        nl = med([float(r["neighs"]) for r in l])
        no = med([float(r["neighs"]) for r in o])
        bo = med([float(r["builds"]) for r in o])
        bl = med([float(r["builds"]) for r in l])
        cpu = med([float(r["cpu"]) for r in l if r["cpu"] != "-"])
        oth_o = med([float(r["others"]) for r in o])
        oth_l = med([float(r["others"]) for r in l])
        spread_o = f"{min(float(r['ns']) for r in o):.0f}-{max(float(r['ns']) for r in o):.0f}"
        spread_l = f"{min(float(r['ns']) for r in l):.0f}-{max(float(r['ns']) for r in l):.0f}"
        out.append(f"| {model} | {phi} | {n} | {nl:.2f} | {no:.2f} | {cores} | {to:.1f} ({spread_o}) | "
                   f"{tl:.1f} ({spread_l}) | **{tl / to:.2f}** | {len(o)}+{len(l)} | {bo:.0f} / {bl:.0f} | "
                   f"{cpu:.0f} | {oth_o:.2f} / {oth_l:.2f} |")
    out.append("")
    out.append(f"The same, from the quiet runs only (other processes used at most {QUIET} cores during the run):")
    out.append("")
    out.append("| model | phi | cores | ns/particle-step ours (runs) | LAMMPS (runs) | LAMMPS/ours |")
    out.append("|---|---|---|---|---|---|")
    for key in order:
        model, phi, cores = key
        o = [float(r["ns"]) for r in cases[key]["ours"] if float(r["others"]) <= QUIET]
        l = [float(r["ns"]) for r in cases[key]["lammps"] if float(r["others"]) <= QUIET]
        if o and l:
            out.append(f"| {model} | {phi} | {cores} | {med(o):.1f} ({len(o)}) | {med(l):.1f} ({len(l)}) | "
                       f"**{med(l) / med(o):.2f}** |")
        else:
            fo = f"{med(o):.1f} ({len(o)})" if o else "- (0)"
            fl = f"{med(l):.1f} ({len(l)})" if l else "- (0)"
            out.append(f"| {model} | {phi} | {cores} | {fo} | {fl} | - |")
    out.append("")
    out.append("Energy conservation of the elastic runs (largest |E(t) - E(0)| per particle over the run, "
               "sampled at 5 points; median over the runs; E in units of u = V0/10):")
    out.append("")
    out.append("| phi | N | cores | ours | LAMMPS (table) |")
    out.append("|---|---|---|---|---|")
    for key in order:
        model, phi, cores = key
        n = cases[key]["lammps"][0]["N"]
        if not model.startswith("elastic"):
            continue
        eo = med([float(r["dE"]) for r in cases[key]["ours"]])
        el = med([float(r["dE"]) for r in cases[key]["lammps"]])
        out.append(f"| {phi} | {n} | {cores} | {eo:.2e} | {el:.2e} |")
    print("\n".join(out))


if __name__ == "__main__":
    {"lammps": parse_lammps, "ours": parse_ours, "table": table}[sys.argv[1]](sys.argv[2])
