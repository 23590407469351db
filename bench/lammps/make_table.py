#!/usr/bin/env python3
"""Writes the core-shell pair potential of IntruderMD as a LAMMPS pair_style table file.

V(r) = V0 ((R2 - r)/(r - R1))^2 for R1 < r < R2, 0 beyond; F = -dV/dr = 2 V0 (R2-R1)(R2-r)/(r-R1)^3.
The points are spaced evenly in r^2 (keyword RSQ) from RLO to R2, the layout LAMMPS's
`pair_style table linear N` uses internally: with the same N and the same end points LAMMPS's
spline through the file reproduces the file's values exactly at its own points, so the only
approximation left is the linear interpolation between neighbouring points.
usage: make_table.py OUT N RLO [R1 R2 V0]
"""
import math
import sys


def main() -> None:
    out, n, rlo = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    r1, r2, v0 = (float(x) for x in (sys.argv[4:7] if len(sys.argv) >= 7 else (1.0, 1.1, 10.0)))
    if not r1 < rlo < r2 or n < 2:
        sys.exit("make_table.py: need R1 < RLO < R2 and N >= 2")
    lo2, hi2 = rlo * rlo, r2 * r2
    with open(out, "w") as f:
        f.write(f"# IntruderMD core-shell potential: V = V0((R2-r)/(r-R1))^2, R1={r1:g} R2={r2:g} V0={v0:g}\n")
        f.write(f"# {n} points evenly spaced in r^2 from {rlo:g} to {r2:g}; written by bench/lammps/make_table.py\n\n")
        f.write("CORESHELL\n")
        f.write(f"N {n} RSQ {rlo!r} {r2!r}\n\n")
        for i in range(n):
            r = math.sqrt(lo2 + (hi2 - lo2) * i / (n - 1)) if i < n - 1 else r2
            if i == n - 1:
                e = fr = 0.0
            else:
                e = v0 * ((r2 - r) / (r - r1)) ** 2
                fr = 2.0 * v0 * (r2 - r1) * (r2 - r) / (r - r1) ** 3
            f.write(f"{i + 1} {r:.17g} {e:.17g} {fr:.17g}\n")


if __name__ == "__main__":
    main()
