"""The program's state files and trajectories read by the tools users open them with.

Runs intrudermd on a small scene (frames every 0.75, series rows every 0.5, run to t = 3) and
reads its outputs with ASE (ase.io.read, extxyz) and MDAnalysis (XYZ), checks the columns against
OVITO's documented mapping (tests/data/ovito_xyz_columns.txt), and feeds frames back as --init:
a frame chosen with FILE@K, and a frame rewritten by ASE (its own column order and precision).

usage: check_extxyz.py INTRUDERMD SOURCE_DIR
Exit 0 when every check passes, 1 on a failure, 77 (skip) when ASE or MDAnalysis is missing,
unless CI=true, where a missing reader is a failure.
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
check = Checks("check_extxyz")

try:
    import numpy as np
    import ase
    import ase.io
    import MDAnalysis
except ImportError as e:
    check.missing(e, "tools/install_deps.sh installs python3-ase and python3-mdanalysis for /usr/bin/python3")

work = tempfile.mkdtemp(prefix="imd_extxyz_")
atexit.register(shutil.rmtree, work, True)
scene = ["--set", "box.lengths=[8.0,7.0,7.0]", "--set", "grains.phi=0.1", "--set", "preparation.duration=1",
         "--set", "run.duration=3", "--set", "run.steady_start=0", "--set", "output.series_interval=0.5",
         "--seeds", "1", "--threads", "1", "--quiet"]


def run(out, *extra):
    p = subprocess.run([binary, "run", *scene, "--out", os.path.join(work, out), *extra],
                       capture_output=True, text=True)
    return p.returncode, p.stderr


rc, err = run("a", "--set", "output.snapshot_interval=0.75", "--cache", os.path.join(work, "cache"))
if rc != 0:
    print(err)
    sys.exit(1)
a = os.path.join(work, "a")
traj, final = os.path.join(a, "seed_000_traj.xyz"), os.path.join(a, "seed_000_final.xyz")
N = 48  # grains at phi 0.1 in 8 x 7 x 7 with k = 3

# --- ASE ------------------------------------------------------------------------------------
frames = ase.io.read(traj, index=":", format="extxyz")
times = [f.info["Time"] for f in frames]
check(len(frames) == 5, f"ASE finds {len(frames)} frames, expected 5 (t = 0, 0.75, 1.5, 2.25, 3)")
check(np.allclose(times, [0, 0.75, 1.5, 2.25, 3.0], rtol=0, atol=1e-12), f"frame times {times}")


def columns(path, frame=0):
    """Each particle row of one frame as a dict of the raw text fields by column name."""
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    for _ in range(frame):
        i += int(lines[i]) + 2
    n = int(lines[i])
    props = [p for p in lines[i + 1].split() if p.startswith("Properties=")][0][len("Properties="):].split(":")
    names = []
    for k in range(0, len(props), 3):
        w = int(props[k + 2])
        names += [props[k]] if w == 1 else [f"{props[k]}{c}" for c in range(w)]
    return [dict(zip(names, row.split())) for row in lines[i + 2:i + 2 + n]], props


for k, f in enumerate(frames):
    rows, _ = columns(traj, k)
    check(len(f) == N + 1, f"frame {k}: {len(f)} atoms")
    sym = f.get_chemical_symbols()
    check(sym.count("I") == 1 and sym.count("Ar") == N, f"frame {k}: species {set(sym)}")
    check(bool(f.pbc.all()), f"frame {k}: pbc {f.pbc}")
    check(np.array_equal(f.cell.array, np.diag([8.0, 7.0, 7.0])), f"frame {k}: cell {f.cell.array}")
    pos = np.array([[float(r[f"pos{c}"]) for c in range(3)] for r in rows])
    velo = np.array([[float(r[f"velo{c}"]) for c in range(3)] for r in rows])
    check(np.array_equal(f.get_positions(), pos), f"frame {k}: ASE positions differ from the file's")
    check(np.allclose(f.get_velocities(), velo, rtol=1e-14, atol=1e-300),
          f"frame {k}: ASE get_velocities() differs from velo by {abs(f.get_velocities() - velo).max()}")
    check(np.abs(f.get_velocities()).max() > 0.1, f"frame {k}: get_velocities() is all zero")
    masses, radii = f.get_masses(), f.arrays["radius"]
    intr = sym.index("I")
    check(masses[intr] == 27.0 and np.all(np.delete(masses, intr) == 1.0), f"frame {k}: masses {set(masses)}")
    check(radii[intr] == 1.5 and np.all(np.delete(radii, intr) == 0.5), f"frame {k}: radii {set(radii)}")
    check(f.arrays["map_shift"].dtype.kind == "i", f"frame {k}: map_shift not integers")
    check(sorted(f.arrays["id"]) == list(range(N + 1)) and f.arrays["id"][intr] == N, f"frame {k}: ids")

last = ase.io.read(final, format="extxyz")
check(np.array_equal(last.get_positions(), frames[-1].get_positions()), "the last frame is not the final state")
check(last.info["Time"] == 3.0, f"final state Time {last.info.get('Time')}")
for entry in os.listdir(os.path.join(work, "cache")):
    prepared = ase.io.read(os.path.join(work, "cache", entry), format="extxyz")
    check(len(prepared) == N + 1 and "prep_key" in prepared.info, f"cache entry {entry}: {prepared.info}")

# --- MDAnalysis -----------------------------------------------------------------------------
u = MDAnalysis.Universe(traj, format="XYZ")
check(u.trajectory.n_frames == 5, f"MDAnalysis finds {u.trajectory.n_frames} frames")
check(u.atoms.n_atoms == N + 1, f"MDAnalysis finds {u.atoms.n_atoms} atoms")
check(list(u.atoms.names).count("I") == 1, "MDAnalysis names")
for k, ts in enumerate(u.trajectory):
    check(np.allclose(ts.positions, frames[k].get_positions(), atol=1e-5, rtol=0),
          f"MDAnalysis frame {k}: positions differ from ASE's")

# --- OVITO's documented column names --------------------------------------------------------
ovito = {}
with open(os.path.join(source, "tests", "data", "ovito_xyz_columns.txt")) as f:
    for line in f:
        if line.strip() and not line.startswith("#"):
            spec, prop = line.rstrip("\n").split("\t")
            ovito[spec.lower()] = prop
_, props = columns(final)
specs = [":".join(props[k:k + 3]).lower() for k in range(0, len(props), 3)]
wanted = {"species:s:1": "Particle Type", "pos:r:3": "Position", "velo:r:3": "Velocity",
          "omega:r:3": "Angular Velocity", "id:i:1": "Particle Identifier", "radius:r:1": "Radius",
          "mass:r:1": "Mass", "map_shift:i:3": "Periodic Image"}
for spec, prop in wanted.items():
    check(spec in specs, f"no column {spec} for OVITO's {prop}")
    check(ovito.get(spec) == prop, f"OVITO maps {spec} to {ovito.get(spec)}, not {prop}")
names = {s.split(":")[0] for s in ovito}
for spec in specs:  # the other columns become user properties: none may shadow a standard name
    check(spec in ovito or spec.split(":")[0] not in names, f"column {spec} has an OVITO name with another shape")

# --- frames back as --init ------------------------------------------------------------------
rc, err = run("b", "--init", traj + "@1", "--set", "output.snapshot_interval=3")
check(rc == 0, f"--init {traj}@1 failed: {err}")
if rc == 0:
    start, _ = columns(os.path.join(work, "b", "seed_000_traj.xyz"), 0)
    chosen, _ = columns(traj, 1)
    key = lambda r: (r["id"], [r[c] for c in r if c[:-1] in ("pos", "velo", "omega")])
    check(sorted(map(key, start)) == sorted(map(key, chosen)), "the run from frame 1 does not start at frame 1, bit for bit")
rewritten = os.path.join(work, "ase_written.xyz")
ase.io.write(rewritten, frames[2], format="extxyz")
rc, err = run("c", "--init", rewritten)
check(rc == 0, f"--init of a frame ASE wrote failed: {err}")
rc, err = run("d", "--init", traj + "@5")
check(rc == 2 and "frame 5 does not exist" in err, f"--init FILE@5 of 5 frames: exit {rc}, {err.strip()}")
check(not os.path.exists(os.path.join(work, "d")), "a refused --init left an output directory")

# --- the snapshot interval is honoured exactly, or refused with the reason ------------------
rc, err = run("e", "--set", "output.snapshot_interval=0.00075")
check(rc == 2 and "output.snapshot_interval" in err and "whole number of time steps" in err,
      f"snapshot_interval 0.00075 with dt 0.0005: exit {rc}, {err.strip()}")

# --- the series' t column: exact times ------------------------------------------------------
with open(os.path.join(a, "seed_000.csv")) as f:
    t = [float(line.split(",")[0]) for line in f if line[:1].isdigit()]
check(t == [0.5 * k for k in range(7)], f"series times {t}")
with open(os.path.join(a, "ensemble.csv")) as f:
    t = [line.split(",")[0] for line in f if line[:1].isdigit()]
check(t == ["0", "0.5", "1", "1.5", "2", "2.5", "3"], f"ensemble.csv times {t}")

check.finish(f"ok (ASE {ase.__version__}, MDAnalysis {MDAnalysis.__version__})")
