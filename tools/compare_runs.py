#!/usr/bin/python3
"""Compares the physical content of two run directories of `intrudermd run`: the final state, the
time series and the velocity field of every seed REF_DIR has, and the per-seed and ensemble
tables, each read by the column names of its header, old names mapped to new ones through the
alias tables below.
Every value must be the same text or the same double. The state files print round-trip numbers, so
their values must be the same doubles; where a table prints a column with fewer digits in one file
(a rounded format, not round-trip numbers), the more precise value must round to the other's digits
(counted in the report). Files that are
byte-identical are reported as such (cmp).

Usage: tools/compare_runs.py REF_DIR NEW_DIR      exit 0: same physics, 1: a difference, 2: usage
"""
import filecmp
import glob
import math
import os
import re
import sys

# Column names: an old name maps to the name it has now. Extend when an output renames a column.
COLUMN_ALIASES = {
    "image": "map_shift",  # extended XYZ: the periodic image counts, named as ASE and OVITO read them
}
# Values of text columns (such as the species of the extended-XYZ files), old to new likewise.
VALUE_ALIASES = {
    "G": "Ar",  # extended XYZ: the grains' species (an element name, for ASE and OVITO)
}
# Standard-error columns of one seed: earlier versions wrote 0, the unknown error is now empty.
UNKNOWN_SE = ({"0", ""}, "_se")
# Columns that are not physics (wall times, cache flags) and are skipped.
SKIPPED = {"wall_s", "prep_cached"}

# The outputs compared: a name, the file patterns it may have (first match wins), and whether a
# run must have it. Extend the patterns when an output moves.
OUTPUTS = [
    ("final state", ["seed_000_final.xyz", "final/seed_000.xyz", "seed_000/final.xyz"], True),
    ("series", ["seed_000.csv", "series/seed_000.csv", "seed_000/series.csv"], True),
    ("seeds", ["seeds.csv"], False),
    ("ensemble", ["ensemble.csv"], False),
    ("field", ["seed_000_field.csv", "field/seed_000.csv", "seed_000/field.csv"], False),
]


def canonical(name):
    return COLUMN_ALIASES.get(name, name)


def read_xyz(path):
    """Extended XYZ, last frame: {id: {column: text}}; vector columns as name_0, name_1, ..."""
    with open(path) as f:
        lines = f.read().splitlines()
    frames = []
    i = 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        n = int(lines[i].split()[0])
        frames.append((lines[i + 1], lines[i + 2:i + 2 + n]))
        i += 2 + n
    comment, rows = frames[-1]
    m = re.search(r'Properties=(\S+)', comment)
    if not m:
        raise ValueError(f"{path}: no Properties= in the comment line")
    fields = m.group(1).split(":")
    columns = []
    for k in range(0, len(fields), 3):
        name, count = canonical(fields[k]), int(fields[k + 2])
        columns += [name] if count == 1 else [f"{name}_{c}" for c in range(count)]
    header = {key: val for key, val in re.findall(r'(\w+)=("[^"]*"|\S+)', comment)}
    header.pop("Properties", None)
    table = {}
    for row in rows:
        values = dict(zip(columns, row.split()))
        key = values.get("id")
        if key is None:
            raise ValueError(f"{path}: no id column")
        table[key] = values
    return columns, table, {canonical(k): v.strip('"') for k, v in header.items()}


def read_csv(path):
    """A CSV table after its '#' lines: (columns, rows as dicts, the '#' lines)."""
    with open(path) as f:
        lines = f.read().splitlines()
    prose = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if l.strip() and not l.startswith("#")]
    if not body:
        return [], [], prose
    columns = [canonical(c.strip()) for c in body[0].split(",")]
    rows = [dict(zip(columns, (v.strip() for v in l.split(",")))) for l in body[1:]]
    return columns, rows, prose


def significant_digits(text):
    mantissa = re.split(r"[eE]", text.lstrip("+-"))[0]
    digits = mantissa.replace(".", "").lstrip("0")
    return len(digits)


def same_value(a, b, a_exact=True, b_exact=True):
    """'same' (text or double), 'rounded' (agree at the coarser precision) or None (differ). The
    coarser text may be a rounding of the finer only where its column is not printed exactly
    (round-trip numbers have 16 or 17 digits): then two doubles must be equal."""
    if a == b or VALUE_ALIASES.get(a, a) == VALUE_ALIASES.get(b, b):
        return "same"
    try:
        x, y = float(a), float(b)
    except ValueError:
        return None
    if x == y or (math.isnan(x) and math.isnan(y)):
        return "same"
    da, db = significant_digits(a), significant_digits(b)
    n = min(da, db)
    if n == 0 or da == db or (a_exact if da < db else b_exact):
        return None
    if f"{x:.{n - 1}e}" == f"{y:.{n - 1}e}":
        return "rounded"
    return None


class Tally:
    def __init__(self):
        self.compared = 0
        self.rounded = 0
        self.differences = []
        self.largest = {}  # (output, column): largest absolute difference

    def check(self, where, a, b, output="", column="", exact=(True, True)):
        self.compared += 1
        verdict = same_value(a, b, *exact)
        if verdict is None and column.endswith(UNKNOWN_SE[1]) and {a, b} == UNKNOWN_SE[0]:
            verdict = "same"
        if verdict == "rounded":
            self.rounded += 1
        elif verdict is None:
            self.differences.append(f"{where}: {a} (ref) vs {b} (new)")
            try:
                d = abs(float(a) - float(b))
            except ValueError:
                return
            key = (output, column)
            self.largest[key] = max(self.largest.get(key, 0.0), d)


def compare_columns(label, cols_a, cols_b):
    common = [c for c in cols_a if c in cols_b and c not in SKIPPED]
    only = sorted(set(cols_a) ^ set(cols_b))
    if only:
        print(f"  {label}: columns in one file only (not compared): {', '.join(only)}")
    return common


def compare_xyz(a, b, tally):
    cols_a, table_a, head_a = read_xyz(a)
    cols_b, table_b, head_b = read_xyz(b)
    common = compare_columns("final state", cols_a, cols_b)
    if set(table_a) != set(table_b):
        tally.differences.append(f"final state: particle ids differ ({len(table_a)} vs {len(table_b)} rows)")
        return common
    for key in sorted(table_a, key=int):
        for c in common:
            tally.check(f"final state id {key} {c}", table_a[key][c], table_b[key][c], "final state", c)
    for k in sorted(set(head_a) & set(head_b)):
        tally.check(f"final state header {k}", head_a[k], head_b[k])
    return common


def exact_columns(rows):
    """The columns printed as round-trip numbers (some value has 16 or more digits)."""
    return {c for r in rows for c, v in r.items() if significant_digits(v) >= 16}


def compare_table(label, a, b, tally, key=None):
    cols_a, rows_a, _ = read_csv(a)
    cols_b, rows_b, _ = read_csv(b)
    common = compare_columns(label, cols_a, cols_b)
    if len(rows_a) != len(rows_b):
        tally.differences.append(f"{label}: {len(rows_a)} rows (ref) vs {len(rows_b)} (new)")
        return common
    if key and key in common:
        rows_a = sorted(rows_a, key=lambda r: r[key])
        rows_b = sorted(rows_b, key=lambda r: r[key])
    exact_a, exact_b = exact_columns(rows_a), exact_columns(rows_b)
    for i, (ra, rb) in enumerate(zip(rows_a, rows_b)):
        for c in common:
            tally.check(f"{label} row {i + 1} {c}", ra.get(c, ""), rb.get(c, ""), label, c,
                        (c in exact_a, c in exact_b))
    return common


def find(directory, patterns):
    for p in patterns:
        hits = sorted(glob.glob(os.path.join(directory, p)))
        if hits:
            return hits[0]
    return None


def seed_indices(directory):
    """The seeds whose final state REF holds (seed_NNN in any of the final state's patterns)."""
    found = set()
    for p in OUTPUTS[0][1]:
        for hit in glob.glob(os.path.join(directory, p.replace("000", "[0-9][0-9][0-9]"))):
            m = re.search(r"seed_(\d{3})", os.path.relpath(hit, directory))
            if m:
                found.add(int(m.group(1)))
    return sorted(found) or [0]


def outputs(directory):
    """(label, name, patterns, required): OUTPUTS with the per-seed ones (their patterns name
    seed_000) for every seed of the run, labelled by seed beyond the first."""
    for name, patterns, required in OUTPUTS:
        if not any("seed_000" in p for p in patterns):
            yield name, name, patterns, required
            continue
        for k in seed_indices(directory):
            label = name if k == 0 else f"{name} (seed {k})"
            yield label, name, [p.replace("000", f"{k:03d}") for p in patterns], required


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    ref, new = argv[1], argv[2]
    tally = Tally()
    essential_columns = {"final state": {"id", "pos_0", "pos_1", "pos_2"}, "series": {"t"}}
    for label, kind, patterns, required in outputs(ref):
        a, b = find(ref, patterns), find(new, patterns)
        if a is None or b is None:
            if required:
                tally.differences.append(f"{label}: missing ({a or 'none in ' + ref}, {b or 'none in ' + new})")
            continue
        identical = filecmp.cmp(a, b, shallow=False)
        before = tally.compared
        if kind == "final state":
            common = compare_xyz(a, b, tally)
        else:
            common = compare_table(label, a, b, tally, key="id" if kind == "field" else None)
        missing = essential_columns.get(kind, set()) - set(common)
        if missing:
            tally.differences.append(f"{label}: essential columns not in both files: {', '.join(sorted(missing))}")
        print(f"  {label}: {os.path.relpath(a, ref)} vs {os.path.relpath(b, new)}: "
              f"{tally.compared - before} values in {len(common)} columns"
              f"{', byte-identical (cmp)' if identical else ''}")
    if tally.rounded:
        print(f"  {tally.rounded} values agree at the coarser of two printed precisions")
    if tally.differences:
        print(f"  {len(tally.differences)} of {tally.compared} values differ; the first:")
        for d in tally.differences[:10]:
            print(f"    {d}")
        if tally.largest:
            print("  largest absolute differences by column:")
            for (output, column), d in sorted(tally.largest.items()):
                print(f"    {output} {column}: {d:.3g}")
        return 1
    print(f"  same physics: {tally.compared} values")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
