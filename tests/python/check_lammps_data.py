"""The LAMMPS comparison's converter (bench/lammps/xyz2data.py) on a state the program writes.

Runs intrudermd on a small scene with an intruder, converts its final state to LAMMPS data files
(atom_style atomic and sphere) and reads them back with ASE's LAMMPS-data reader and, where
Debian's `lmp` is installed (`make bench-lammps` installs it), with LAMMPS itself (read_data, then
a dump of ids, unwrapped positions, velocities and spins). Each grain must come back with its id
+ 1, its position (wrapped into the box, the image flags carrying the rest), its velocity and, in
the sphere file, its spin; the intruder must be left out. The `--pairs` count is checked against
a brute-force count over all pairs.

usage: check_lammps_data.py INTRUDERMD SOURCE_DIR
Exit 0 when every check passes, 1 on a failure, 77 (skip) when ASE or numpy is missing, unless
CI=true, where a missing reader is a failure.
"""
import atexit
import os
import shutil
import subprocess
import sys
import tempfile
import warnings

from checks import Checks

warnings.simplefilter("ignore")

binary, source = sys.argv[1], sys.argv[2]
convert = os.path.join(source, "bench", "lammps", "xyz2data.py")
check = Checks("check_lammps_data")

try:
    import numpy as np
    import ase.io
    import ase.units
except ImportError as e:
    check.missing(e, "tools/install_deps.sh installs python3-ase")

work = tempfile.mkdtemp(prefix="imd_lammps_data_")
atexit.register(shutil.rmtree, work, True)
# Long enough that grains cross the box's faces (image flags other than 0).
p = subprocess.run([binary, "run", "--set", "box.lengths=[8.0,7.0,7.0]", "--set", "grains.phi=0.1",
                    "--set", "preparation.duration=1", "--set", "run.duration=4", "--set", "run.steady_start=0",
                    "--seeds", "1", "--threads", "1", "--quiet", "--out", os.path.join(work, "run")],
                   capture_output=True, text=True)
if p.returncode != 0:
    print(p.stderr)
    sys.exit(1)
state = os.path.join(work, "run", "seed_000_final.xyz")

# The reference: the state as ASE reads it (extxyz), grains only, by id.
frame = ase.io.read(state, format="extxyz")
L = np.diag(frame.get_cell().array)
grain = frame.get_chemical_symbols() != np.array("I")
check((~grain).sum() == 1, "the scene's state has one intruder")
ids = frame.arrays["id"][grain]
order = np.argsort(ids)
ids = ids[order]
x = frame.get_positions()[grain][order]
v = frame.arrays["velo"][grain][order]
w = frame.arrays["omega"][grain][order]
shift = frame.arrays["map_shift"][grain][order]
unwrapped = x + shift * L
check((shift != 0).any(), "some grain has crossed a face of the box (the image flags are exercised)")


def convert_to(style, *extra):
    out = os.path.join(work, f"{style}.data")
    r = subprocess.run([sys.executable, convert, state, out, style, *extra], capture_output=True, text=True)
    check(r.returncode == 0, f"xyz2data.py {style}: {r.stderr.strip()}")
    return out


atomic = convert_to("atomic")
sphere = convert_to("sphere", "1.1")

# ASE's LAMMPS-data reader (atom_style atomic; metal units: lengths as written, velocities in
# A/ps, which ASE converts to its own unit).
data = ase.io.read(atomic, format="lammps-data", style="atomic", units="metal", sort_by_id=True)
check(len(data) == len(ids), f"atomic: {len(data)} atoms, the state has {len(ids)} grains")
if len(data) == len(ids):
    check(np.array_equal(data.arrays["id"], ids + 1), "atomic: LAMMPS ids are the grains' ids + 1")
    pos = data.get_positions()
    check(((pos >= 0) & (pos < L)).all(), "atomic: positions wrapped into [0, L)")
    travel = data.arrays.get("travel")
    check(travel is not None, "atomic: ASE finds the image flags")
    if travel is not None:
        check(np.allclose(pos + travel * L, unwrapped, rtol=0, atol=1e-9),
              "atomic: position + image x L is the state's unwrapped position")
    vel = data.get_velocities() * 1000.0 * ase.units.fs  # back to A/ps, the file's numbers
    check(np.allclose(vel, v, rtol=1e-12, atol=1e-14), "atomic: velocities as in the state")

# LAMMPS itself, where it is installed.
lmp = shutil.which("lmp")
if lmp is None:
    print("check_lammps_data: lmp not installed: the LAMMPS read-back is skipped (make bench-lammps installs it)")
else:
    for style, path, spins in (("atomic", atomic, False), ("sphere", sphere, True)):
        dump = os.path.join(work, f"{style}.dump")
        cols = "id xu yu zu vx vy vz" + (" omegax omegay omegaz radius mass" if spins else "")
        script = os.path.join(work, f"{style}.in")
        with open(script, "w") as f:
            f.write(f"units lj\natom_style {style}\nboundary p p p\nread_data {path}\n"
                    f"write_dump all custom {dump} {cols} modify sort id format float %.17g\n")
        r = subprocess.run([lmp, "-nocite", "-log", "none", "-screen", "none", "-in", script],
                           capture_output=True, text=True, cwd=work)
        check(r.returncode == 0, f"LAMMPS read_data of the {style} file: {r.stdout[-400:]}{r.stderr[-400:]}")
        if r.returncode != 0:
            continue
        table = np.loadtxt(dump, skiprows=9)
        check(len(table) == len(ids), f"LAMMPS {style}: {len(table)} atoms, the state has {len(ids)} grains")
        if len(table) != len(ids):
            continue
        check(np.array_equal(table[:, 0].astype(int), ids + 1), f"LAMMPS {style}: ids + 1")
        check(np.allclose(table[:, 1:4], unwrapped, rtol=0, atol=1e-9), f"LAMMPS {style}: unwrapped positions")
        check(np.allclose(table[:, 4:7], v, rtol=1e-12, atol=1e-14), f"LAMMPS {style}: velocities")
        if spins:
            check(np.allclose(table[:, 7:10], w, rtol=1e-12, atol=1e-14), "LAMMPS sphere: spins")
            check(np.allclose(table[:, 10], 0.55), "LAMMPS sphere: radius 0.55 (diameter 1.1)")
            check(np.allclose(table[:, 11], 1.0), "LAMMPS sphere: mass 1")

# --pairs against all pairs, minimum image.
r = subprocess.run([sys.executable, convert, "--pairs", state, "1.4"], capture_output=True, text=True)
check(r.returncode == 0, f"xyz2data.py --pairs: {r.stderr.strip()}")
if r.returncode == 0:
    per_grain, closest = (float(s) for s in r.stdout.split())
    d = x[:, None, :] - x[None, :, :]
    d -= L * np.round(d / L)
    dist = np.sqrt((d * d).sum(axis=2))
    upper = dist[np.triu_indices(len(x), 1)]
    check(abs(per_grain - (upper < 1.4).sum() / len(x)) < 1e-4, f"--pairs: {per_grain} per grain, "
          f"brute force {(upper < 1.4).sum() / len(x):.4f}")
    check(abs(closest - upper.min()) < 1e-5, f"--pairs: closest {closest}, brute force {upper.min():.5f}")

check.finish(f"{len(ids)} grains converted and read back" + ("" if lmp is None else " by ASE and LAMMPS"))
