#!/usr/bin/env python3
"""Fig. 1's aligned fraction three ways, from a sweep's field files.

Usage: /usr/bin/python3 tools/fig1_drift.py SWEEP_DIR [CONE]
  SWEEP_DIR  a sweep directory whose points hold seed_NNN_field.csv, summary.json and run.json
  CONE       half-angle of the aligned cone in units of pi (default 0.2, the paper's)

Per point (force F): the fraction of grains within the field radius whose velocity points within
CONE of +x, (1) as written, in the lab frame; (2) in the grains' frame, the lab velocities less
the drift of the grains' centre of mass; (3) expected from the drift alone, for isotropic Gaussian
velocities of variance T_s per component shifted by that drift. The drift: the total momentum is
F t (the noise adds none on average), so the grains move at v_g = (F t - m_int V_s) / (N + m_int),
with V_s the intruder's speed relative to them and m_int = k^3. Intervals: Student t over seeds.
"""
import glob
import json
import math
import os
import re
import sys

import numpy as np
import pandas as pd
from scipy import stats


def t_interval(values):
    v = np.asarray(values, dtype=float)
    n = len(v)
    if n < 2:
        return v.mean(), float("nan")
    return v.mean(), stats.t.ppf(0.975, n - 1) * v.std(ddof=1) / math.sqrt(n)


def aligned(v, cone):
    speed = np.linalg.norm(v, axis=1)
    return (np.arccos(np.clip(v[:, 0] / speed, -1.0, 1.0)) < cone * math.pi).mean()


def field_times(path, files):
    """The time of a point's field files and each file's lab-frame velocities. Files of this
    version start with their header, hold velocities in the grains' COM frame and are listed in
    run.json with their time and the lab COM velocity subtracted; files of earlier versions hold
    lab-frame velocities and name their time in a first '#' line."""
    head = open(files[0]).readline()
    if not head.startswith("#"):
        notes = json.load(open(os.path.join(path, "run.json")))["files"]["seed_NNN_field.csv"]["files"]
        lab = {}
        for f in files:
            note = notes[os.path.basename(f)]
            lab[f] = pd.read_csv(f)[["vx", "vy", "vz"]].to_numpy() + np.asarray(note["lab_com_velocity"])
        return float(notes[os.path.basename(files[0])]["t"]), lab
    m = re.search(r"at t = ([0-9.]+)", head)
    if not m or "lab frame" not in head:
        sys.exit(f"fig1_drift: {files[0]}: expected a lab-frame field file with 'at t = ...' in its first line")
    return float(m.group(1)), {f: pd.read_csv(f, skiprows=1)[["vx", "vy", "vz"]].to_numpy() for f in files}


def point(path, cone, rng):
    s = json.load(open(os.path.join(path, "summary.json")))
    files = sorted(glob.glob(os.path.join(path, "seed_*_field.csv")))
    if not files:
        return None
    t, lab_of = field_times(path, files)
    m_int = float(s["intruder_k"]) ** 3
    v_g = (s["force"] * t - m_int * s["V_s"]) / (s["grains"] + m_int)
    lab, com = [], []
    for f in files:
        v = lab_of[f]
        lab.append(aligned(v, cone))
        w = v.copy()
        w[:, 0] -= v_g
        com.append(aligned(w, cone))
    u = rng.normal(0.0, math.sqrt(s["T_s"]), (400000, 3))
    u[:, 0] += v_g
    return s["force"], t, v_g, s["T_s"], len(files), t_interval(lab), t_interval(com), aligned(u, cone)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    cone = float(sys.argv[2]) if len(sys.argv) > 2 else 0.2
    rng = np.random.default_rng(1)
    print(f"isotropic velocities: {(1 - math.cos(cone * math.pi)) / 2:.4f} aligned")
    print("F | t | v_g | T_s | seeds | lab frame [95% t] | grains' frame [95% t] | drift alone")
    rows = [point(p, cone, rng) for p in sorted(glob.glob(os.path.join(sys.argv[1], "*/")))]
    for r in sorted(x for x in rows if x):
        F, t, vg, T, n, (lm, lh), (cm, ch), d = r
        print(f"{F:g} | {t:g} | {vg:.3f} | {T:.3f} | {n} | {lm:.4f} +- {lh:.4f} | {cm:.4f} +- {ch:.4f} | {d:.4f}")


if __name__ == "__main__":
    main()
