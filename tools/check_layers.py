#!/usr/bin/env python3
"""The layer rule (docs/design/layers.md): a file in layer L includes only headers of L and of the
layers listed before it. Layers are the folders under src/ and include/intrudermd/; a file's own
folder names its layer. Exit 1 with one line per violation."""
import pathlib
import re
import sys

ORDER = ["base", "neighbour", "forces", "integrate", "noise", "observables", "engine", "io",
         "analysis", "protocol", "ensemble", "app"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"intrudermd/([^"]+)"')


def layer_of(path, root):
    rel = path.relative_to(root).parts
    if rel[0] == "src" and len(rel) > 2:
        return rel[1]
    if rel[:2] == ("include", "intrudermd") and len(rel) > 3:
        return rel[2]
    return None


def main(root):
    root = pathlib.Path(root)
    faults = []
    files = [p for d in ("src", "include") for p in (root / d).rglob("*")
             if p.suffix in (".cpp", ".hpp", ".in") and p.is_file()]
    for path in sorted(files):
        own = layer_of(path, root)
        if own not in ORDER:
            faults.append(f"{path.relative_to(root)}: not in a layer folder (layers: {', '.join(ORDER)})")
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            parts = m.group(1).split("/")
            if len(parts) != 2 or parts[0] not in ORDER:
                faults.append(f"{path.relative_to(root)}:{n}: includes intrudermd/{m.group(1)}, "
                              "which is not under a layer folder")
            elif ORDER.index(parts[0]) > ORDER.index(own):
                faults.append(f"{path.relative_to(root)}:{n}: layer {own} includes "
                              f"intrudermd/{m.group(1)} from the later layer {parts[0]}")
    for f in faults:
        print(f)
    if faults:
        print(f"check_layers: {len(faults)} include(s) break the layer rule", file=sys.stderr)
        return 1
    print(f"check_layers: {len(files)} files, every include within the layer rule")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
