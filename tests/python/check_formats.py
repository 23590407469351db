"""Every CSV and JSON file the program writes, read by the tools users read them with.

Runs intrudermd on a small scene (two seeds, and one seed to see an unknown standard error) and a
tiny sweep of one seed per force, which the sweep analyses, plus `analyze` on the sweep. Then
opens every CSV file found with plain `pandas.read_csv(f)` (no comment or skiprows options) and
checks its columns, its row count and that every column is numeric, and every JSON file with a
strict parser: Python's json with NaN and Infinity refused and a key given twice in one object
refused. A CSV or JSON file this script does not know is a failure: a new output needs its check.

usage: check_formats.py INTRUDERMD
Exit 0 when every check passes, 1 on a failure, 77 (skip) when pandas is missing, unless
CI=true, where a missing reader is a failure.
"""
import atexit
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from checks import Checks

binary = os.path.abspath(sys.argv[1])
check = Checks("check_formats")

try:
    import pandas as pd
except ImportError as e:
    check.missing(e, "tools/install_deps.sh installs python3-pandas for /usr/bin/python3")

work = tempfile.mkdtemp(prefix="imd_formats_")
atexit.register(shutil.rmtree, work, True)
os.chdir(work)
# 1.0 time units, a row every 0.1: 11 rows from t = 0; the field file within 7.5 of the intruder.
with open("small.toml", "w") as f:
    f.write("[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[preparation]\nduration = 0.1\n"
            "[run]\nduration = 1.0\nsteady_start = 0.5\n[output]\nseries_interval = 0.1\n[seeds]\ncount = 2\n")
with open("sweep.toml", "w") as f:
    f.write('name = "formats"\nscene = "small.toml"\n[vary]\n"drive.force" = [1.0, 10.0, 100.0]\n')
ROWS = 11
FORCES = [1.0, 10.0, 100.0]


def run(*args):
    p = subprocess.run([binary, *args], capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        sys.exit(f"check_formats: intrudermd {' '.join(args)} exited {p.returncode}")
    return p.stdout


common = ["--threads", "1", "--cache", "none", "--quiet"]
# "two" at a force of its own: beside the sweep's F = 10 it would be the same point with the same
# seed 0, which analyze refuses (the same trajectory counted twice).
said_two = run("run", "small.toml", "--out", "two", "--set", "drive.force=30.0", *common)
said_one = run("run", "small.toml", "--out", "one", "--seeds", "1", *common)
run("sweep", "sweep.toml", "--out", "sweep", "--seeds", "1", *common)
report = run("analyze", "sweep", "two", "--out", "analysis.json")

# The terminal: an unknown standard error is "n/a", never 0 or nan.
check("+- n/a" in said_one and "nan" not in said_one, f"one seed's summary line: {said_one.strip()}")
check("+- n/a" not in said_two and "standard error over 2 seeds" in said_two, f"two seeds' line: {said_two.strip()}")
check("have no standard error (one seed)" in report and " +- n/a |" in report, "analyze does not say which runs have no error")


# --- JSON: strict ------------------------------------------------------------------------------
def no_constants(name):
    raise ValueError(f"{name} is not JSON")


def unique_keys(pairs):
    keys = [k for k, _ in pairs]
    repeated = sorted({k for k in keys if keys.count(k) > 1})
    if repeated:
        raise ValueError(f"key(s) {repeated} twice in one object")
    return dict(pairs)


def strict_json(path):
    with open(path, encoding="utf-8") as f:
        return json.loads(f.read(), parse_constant=no_constants, object_pairs_hook=unique_keys)


documents = {}
for root, _, files in os.walk(work):
    for name in files:
        if name.endswith(".json"):
            path = os.path.join(root, name)
            try:
                documents[os.path.relpath(path, work)] = strict_json(path)
            except ValueError as e:  # json.JSONDecodeError is one
                check(False, f"{path}: not strict JSON: {e}")

# The strict reader itself refuses what it must.
for bad in ['{"a": NaN}', '{"a": Infinity}', '{"a": 1, "a": 2}', '{"a": {"b": 1, "b": 1}}']:
    try:
        json.loads(bad, parse_constant=no_constants, object_pairs_hook=unique_keys)
        check(False, f"the strict parser accepted {bad}")
    except ValueError:
        pass

points = [f"sweep/drive.force={F}" for F in FORCES]
expected_json = {"two/run.json", "two/summary.json", "one/run.json", "one/summary.json", "analysis.json",
                 "sweep/analysis.json", "sweep/sweep.json"}
expected_json |= {f"{p}/{n}" for p in points for n in ("run.json", "summary.json")}
check(set(documents) == expected_json,
      f"JSON files: unexpected {sorted(set(documents) - expected_json)}, missing {sorted(expected_json - set(documents))}")


def doc(name):
    return documents.get(name, {})


check(doc("two/summary.json").get("seeds") == 2 and isinstance(doc("two/summary.json").get("V_s_se"), float),
      "two seeds: V_s_se is a number")
for name in ["one/summary.json"] + [f"{p}/summary.json" for p in points]:
    s = doc(name)
    check("V_s_se" in s and s["V_s_se"] is None and s.get("T_s_se", 0) is None, f"{name}: one seed, V_s_se and T_s_se not null")
    check(isinstance(s.get("V_s"), float) and math.isfinite(s["V_s"]), f"{name}: V_s not a number")
for name in ("two/run.json", "one/run.json"):
    r = doc(name)
    check(set(r.get("files", {})) == {"seed_NNN.csv", "ensemble.csv", "seeds.csv", "seed_NNN_field.csv"},
          f"{name}: files {sorted(r.get('files', {}))}")
    check(set(r.get("units", {})) == {"length", "mass", "energy", "time"}, f"{name}: units")
sw = doc("sweep/sweep.json")
check(sw.get("sweep") == "formats" and sw.get("points") == 3 and sw.get("complete") == 3, f"sweep.json: {sw}")
check(sw.get("files", {}).get("sweep.csv", {}).get("varied") == ["drive.force"], "sweep.json: the varied keys")
a = doc("analysis.json")
check(len(a.get("runs", [])) == 4, "analysis.json: 4 runs")
check(sorted(a.get("without_standard_error", [])) == sorted(points), f"analysis.json: without_standard_error {a.get('without_standard_error')}")
check(all(r["V_s_se"] is None for r in a.get("runs", []) if r["dir"] in points), "analysis.json: null V_s_se carried")
check(any(g.get("left_out_of_weighted_fits") == points for g in a.get("groups", [])),
      "analysis.json: the one-seed forces left out of the group's fits")

# --- CSV: plain pandas.read_csv ----------------------------------------------------------------
SERIES = ["t", "V_x", "V_y", "V_z", "dy", "dz", "T_trans", "T_rot", "E_total", "E_residual"]
ENSEMBLE = ["t", "V_mean", "V_se", "d_rms", "d_rms_se", "T_mean", "T_se", "seeds"]
SEEDS = ["index", "seed", "V_s", "T_s", "a2", "prep_T", "prep_a2", "prep_ks", "prep_msd", "prep_fluid", "prep_q6",
         "prep_solid", "prep_cached", "wall_s", "builds", "dangerous", "books_residual", "books_residual_max",
         "books_scale", "books_ratio_max"]
FIELD = ["id", "rx", "ry", "rz", "vx", "vy", "vz", "aligned"]


def expected_csv(rel):
    """(columns, rows or None when counted elsewhere) of a CSV file, or None when unknown."""
    directory, name = os.path.split(rel)
    seeds = 2 if directory == "two" else 1
    if rel == "sweep/sweep.csv":
        return ["point", "drive.force", "complete"], 3
    if name == "ensemble.csv":
        return ENSEMBLE, ROWS
    if name == "seeds.csv":
        return SEEDS, seeds
    if name.startswith("seed_") and name.endswith("_field.csv"):
        return FIELD, None
    if name.startswith("seed_") and name[5:-4].isdigit():
        return SERIES, ROWS
    return None


tables = {}
for root, _, files in os.walk(work):
    for name in files:
        if not name.endswith(".csv"):
            continue
        path = os.path.join(root, name)
        rel = os.path.relpath(path, work)
        want = expected_csv(rel)
        if want is None:
            check(False, f"{rel}: a CSV file this check does not know")
            continue
        t = pd.read_csv(path)
        tables[rel] = t
        columns, rows = want
        check(list(t.columns) == columns, f"{rel}: columns {list(t.columns)}, expected {columns}")
        if rows is not None:
            check(len(t) == rows, f"{rel}: {len(t)} rows, expected {rows}")
        text = [c for c in t.columns if c != "point" and t[c].dtype == object]
        check(not text, f"{rel}: columns read as text, not numbers: {text}")

expected_csv_files = {"sweep/sweep.csv"}
for d, n in [("two", 2), ("one", 1)] + [(p, 1) for p in points]:
    expected_csv_files |= {f"{d}/ensemble.csv", f"{d}/seeds.csv"}
    expected_csv_files |= {f"{d}/seed_{i:03d}.csv" for i in range(n)} | {f"{d}/seed_{i:03d}_field.csv" for i in range(n)}
check(set(tables) == expected_csv_files,
      f"CSV files: unexpected {sorted(set(tables) - expected_csv_files)}, missing {sorted(expected_csv_files - set(tables))}")

# What the values say: one seed leaves every standard error empty (NaN), two seeds fill them.
for rel, t in tables.items():
    if rel.endswith("ensemble.csv"):
        one = not rel.startswith("two/")
        for c in ("V_se", "d_rms_se", "T_se"):
            missing = t[c].isna()
            check(missing.all() if one else not missing.any(), f"{rel}: {c} {'should be empty' if one else 'has gaps'}")
        check((t["seeds"] == (1 if one else 2)).all(), f"{rel}: seeds column")
    if rel.endswith("_field.csv"):
        d, name = os.path.split(rel)
        note = doc(f"{d}/run.json").get("files", {}).get("seed_NNN_field.csv", {})
        radius = note.get("radius", 0.0)
        check(len(t) > 0 and t["id"].is_unique, f"{rel}: no grains or an id twice")
        r = (t["rx"] ** 2 + t["ry"] ** 2 + t["rz"] ** 2) ** 0.5
        check((r <= radius * (1 + 1e-6)).all(), f"{rel}: a grain beyond the radius {radius}")
        entry = note.get("files", {}).get(name, {})
        check(entry.get("t") == 1.0 and len(entry.get("lab_com_velocity", [])) == 3, f"{rel}: run.json entry {entry}")
    if rel == "sweep/sweep.csv":
        check(sorted(t["drive.force"]) == FORCES and (t["complete"] == 1).all(), f"{rel}: {t.to_dict('list')}")
    if rel.endswith("seeds.csv"):
        check(t["seed"].is_unique, f"{rel}: a seed twice")

check.finish(f"ok: {len(tables)} CSV files read by pandas {pd.__version__}, {len(documents)} JSON files strict")
