#!/usr/bin/env python3
"""Converts an IntruderMD extended-XYZ state into a LAMMPS data file, and measures it.

usage: xyz2data.py STATE.xyz OUT.data atomic|sphere [DIAMETER]
  atomic: `atom_style atomic` (type 1, mass 1) with a Velocities section (vx vy vz).
  sphere: `atom_style sphere` (type 1, DIAMETER, density so that the mass is 1) with
          Velocities (vx vy vz wx wy wz).
The intruder (species I), if present, is left out: the LAMMPS systems are grains only.
LAMMPS ids are IntruderMD ids + 1 (LAMMPS ids start at 1). Positions are wrapped into
[0, L) with the image flags carried.

usage: xyz2data.py --pairs STATE.xyz RANGE
  prints "<pairs within RANGE per grain> <closest grain-grain distance>" (half counting, each
  pair once, as LAMMPS's "Ave neighs/atom" for a half list with newton on).
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from compare_runs import read_xyz  # noqa: E402


def read_state(path):
    """The grains of a state file: (box lengths, [(id, x, v, w, image)], intruders left out).

    The extended-XYZ reader is tools/compare_runs.py's (its Properties= columns, by name, as text,
    so that velocities and spins are carried digit for digit)."""
    try:
        _, rows, header = read_xyz(path)
    except ValueError as e:
        sys.exit(str(e))
    lat = header.get("Lattice", "").split()
    if len(lat) != 9:
        sys.exit(f"{path}: no Lattice of 9 numbers on the comment line")
    L = [float(lat[0]), float(lat[4]), float(lat[8])]
    if any(float(lat[i]) != 0.0 for i in (1, 2, 3, 5, 6, 7)):
        sys.exit(f"{path}: only orthogonal boxes are supported")
    names = [f"{c}_{a}" for c in ("pos", "velo", "omega", "map_shift") for a in range(3)] + ["species"]
    grains, intruders = [], 0
    for key, row in rows.items():
        missing = [c for c in names if c not in row]
        if missing:
            sys.exit(f"{path}: no {', '.join(missing)} column in its Properties")
        if row["species"] == "I":
            intruders += 1
            continue
        grains.append((int(key), [float(row[f"pos_{a}"]) for a in range(3)], [row[f"velo_{a}"] for a in range(3)],
                       [row[f"omega_{a}"] for a in range(3)], [int(row[f"map_shift_{a}"]) for a in range(3)]))
    if not grains:
        sys.exit(f"{path}: no grains")
    grains.sort()
    return L, grains, intruders


def wrap(x, img, L):
    x, img = list(x), list(img)
    for a in range(3):
        while x[a] < 0.0:
            x[a] += L[a]
            img[a] -= 1
        while x[a] >= L[a]:
            x[a] -= L[a]
            img[a] += 1
    return x, img


def write_data(src, out, style, diameter):
    L, grains, intruders = read_state(src)
    with open(out, "w") as f:
        f.write(f"LAMMPS data file from {src} (IntruderMD state; {intruders} intruder(s) left out)\n\n")
        f.write(f"{len(grains)} atoms\n1 atom types\n\n")
        for a, name in enumerate("xyz"):
            f.write(f"0 {L[a]:.17g} {name}lo {name}hi\n")
        if style == "atomic":
            f.write("\nMasses\n\n1 1.0\n\nAtoms # atomic\n\n")
            for i, x, v, w, img in grains:
                x, img = wrap(x, img, L)
                f.write(f"{i + 1} 1 {x[0]:.17g} {x[1]:.17g} {x[2]:.17g} {img[0]} {img[1]} {img[2]}\n")
            f.write("\nVelocities\n\n")
            for i, x, v, w, img in grains:
                f.write(f"{i + 1} {v[0]} {v[1]} {v[2]}\n")
        else:
            density = 6.0 / (math.pi * diameter ** 3)  # mass 1
            f.write("\nAtoms # sphere\n\n")
            for i, x, v, w, img in grains:
                x, img = wrap(x, img, L)
                f.write(f"{i + 1} 1 {diameter:.17g} {density:.17g} {x[0]:.17g} {x[1]:.17g} {x[2]:.17g} "
                        f"{img[0]} {img[1]} {img[2]}\n")
            f.write("\nVelocities\n\n")
            for i, x, v, w, img in grains:
                f.write(f"{i + 1} {v[0]} {v[1]} {v[2]} {w[0]} {w[1]} {w[2]}\n")


def pairs(src, rc):
    """Grain pairs closer than rc (minimum image), by link cells; and the closest distance."""
    L, grains, _ = read_state(src)
    nc = [max(3, int(L[a] // rc)) for a in range(3)]
    cs = [L[a] / nc[a] for a in range(3)]
    cells = {}
    pos = []
    for k, (_, x, _, _, img) in enumerate(grains):
        x, _ = wrap(x, img, L)
        pos.append(x)
        key = tuple(min(int(x[a] / cs[a]), nc[a] - 1) for a in range(3))
        cells.setdefault(key, []).append(k)
    rc2, count, dmin2 = rc * rc, 0, float("inf")
    offsets = [(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)]
    for (cx, cy, cz), members in cells.items():
        for dx, dy, dz in offsets:
            other = cells.get(((cx + dx) % nc[0], (cy + dy) % nc[1], (cz + dz) % nc[2]))
            if not other:
                continue
            for p in members:
                xp = pos[p]
                for q in other:
                    if q <= p:
                        continue
                    d2 = 0.0
                    for a in range(3):
                        d = xp[a] - pos[q][a]
                        d -= L[a] * round(d / L[a])
                        d2 += d * d
                    if d2 < rc2:
                        count += 1
                        dmin2 = min(dmin2, d2)
    print(f"{count / len(grains):.4f} {math.sqrt(dmin2):.5f}")


if __name__ == "__main__":
    if sys.argv[1] == "--pairs":
        pairs(sys.argv[2], float(sys.argv[3]))
    else:
        write_data(sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]) if len(sys.argv) > 4 else 1.1)
