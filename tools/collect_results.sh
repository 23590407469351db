#!/usr/bin/env bash
# Copies the small result files of the sweeps into data/results/ (to be committed) and regenerates
# the analysis and the figures there.
# Usage: tools/collect_results.sh [BINARY] [RUNS_ROOT] [RESULTS]
#   BINARY     intrudermd (default build/intrudermd)
#   RUNS_ROOT  where the sweeps ran (default runs/sweeps; one directory per sweep)
#   RESULTS    destination (default data/results)
# Per sweep: RESULTS/<sweep>/<point>/{summary.json,ensemble.csv,seeds.csv,run.json,scene.toml}
# for every complete point (summary.json present), and sweep.csv (with sweep.json, which names
# the sweep and its scene) when the sweep has finished.
# Not copied: the per-seed series, the extended-XYZ states and the field files (megabytes).
# Then, over every sweep together (Fig. 3 puts k = 3 and 5 side by side, Fig. 4 has its own
# sweep): RESULTS/analysis.md + analysis.json and RESULTS/figures/ (tables, scripts, PNGs). The
# analysis and the velocity-distribution figure read the final states, and Fig. 1 the field
# files, so they run on RUNS_ROOT, not on the copies.
# Last, the field files of the runs the paper's Fig. 1 panels are drawn from (phi 0.10 and 0.30,
# k = 3, the forces nearest 10 and 600, in every box: each fig1 table names its run in its first
# line) are copied, so that RESULTS can draw them again; FIELD_FIGURES overrides the figure
# names (space-separated prefixes; empty: none).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/intrudermd}
root=${2:-runs/sweeps}
dest=${3:-data/results}
[ -x "$bin" ] || { echo "collect_results: $bin not found (make build)" >&2; exit 2; }
sweeps=()
for s in "$root"/*/; do
  s=${s%/}
  name=$(basename "$s")
  [ "$name" = prepared ] && continue
  points=0
  for p in "$s"/*/; do
    p=${p%/}
    [ -f "$p/summary.json" ] || continue
    out="$dest/$name/$(basename "$p")"
    mkdir -p "$out"
    for f in summary.json ensemble.csv seeds.csv run.json scene.toml; do cp "$p/$f" "$out/"; done
    points=$((points + 1))
  done
  [ -f "$s/sweep.csv" ] && cp "$s/sweep.csv" "$dest/$name/"
  [ -f "$s/sweep.json" ] && cp "$s/sweep.json" "$dest/$name/"
  if [ $points -gt 0 ]; then
    sweeps+=("$s")
    echo "collect_results: $name: $points complete points$([ -f "$s/sweep.csv" ] || echo ' (sweep still running)')"
  fi
done
[ ${#sweeps[@]} -gt 0 ] || { echo "collect_results: no complete point under $root" >&2; exit 1; }
"$bin" analyze "${sweeps[@]}" --out "$dest/analysis.json" > "$dest/analysis.md"
rm -rf "$dest/figures"
"$bin" figures "${sweeps[@]}" --out "$dest/figures"
# The tables name the run directories they came from; the logs of a successful gnuplot are empty.
rm -f "$dest"/figures/*.log
# The committed PNGs are palette images (pngquant, when installed: tools/install_deps.sh report):
# line plots lose nothing a reader sees and take a third of the space; the SVGs stay exact.
if command -v pngquant > /dev/null; then
  pngquant --quality=80-98 --speed 1 --skip-if-larger --force --ext .png "$dest"/figures/*.png || true
fi
fields=0
for prefix in ${FIELD_FIGURES-fig1_phi0.1_k3 fig1_phi0.3_k3}; do
  for table in "$dest"/figures/"$prefix"*.dat; do
    [ -f "$table" ] || continue
    # First line: "# <run dir>/seed_NNN_field.csv: ..."; the run dir lies under RUNS_ROOT.
    run=$(head -n 1 "$table" | sed -E 's/^# //; s#/seed_[0-9]+_field\.csv.*##')
    rel=${run#"$root"/}
    [ "$rel" != "$run" ] || { echo "collect_results: $table names $run, not under $root" >&2; exit 1; }
    [ -f "$dest/$rel/summary.json" ] || continue
    cp "$run"/seed_*_field.csv "$dest/$rel/"
    fields=$((fields + 1))
  done
done
echo "collect_results: field files of $fields runs (Fig. 1: ${FIELD_FIGURES-fig1_phi0.1_k3 fig1_phi0.3_k3})"
echo "collect_results: analysis in $dest/analysis.md, figures in $dest/figures/"
