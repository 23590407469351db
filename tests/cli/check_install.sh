#!/usr/bin/env bash
# The installed program: `cmake --install BUILD --prefix P` into a fresh prefix, then, from a
# directory that has nothing to do with the repository or the prefix, the installed program's
# --version, a tiny run of an installed scene, a shortened installed sweep to completion, and a
# sweep file copied out alone that still finds its scene in the installed data directory.
#   check_install.sh CMAKE BUILD_DIR
set -uo pipefail
cmake=$1
build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "check_install: FAIL: $*"; exit 1; }

prefix=$tmp/prefix
"$cmake" --install "$build" --prefix "$prefix" > "$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "cmake --install"; }
bin=$prefix/bin/intrudermd
share=$prefix/share/intrudermd
[ -x "$bin" ] || fail "no $bin"
for f in scenes/default.toml scenes/paper_phi010_k5.toml sweeps/fig3_phi010_k5_reduced.toml; do
  [ -f "$share/$f" ] || fail "no $share/$f"
done
for f in README.md docs/cluster.md docs/model.md; do
  [ -f "$prefix/share/doc/intrudermd/$f" ] || fail "no $prefix/share/doc/intrudermd/$f"
done

mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere" || fail "cd"
"$bin" --version > version.txt 2>&1 || { cat version.txt; fail "--version"; }
grep -Eq '^intrudermd [0-9]+\.[0-9]+\.[0-9]+ \(git ' version.txt || { cat version.txt; fail "--version printed no version"; }

# Long enough for noise kicks (every 0.1), so that two seeds differ and the fits have errors.
small=(--set "box.lengths=[16.0,10.0,10.0]" --set grains.count=0 --set grains.phi=0.1
       --set preparation.duration=0.2 --set run.duration=0.5 --set run.steady_start=0
       --threads 1 --jobs 1 --cache none --quiet)
"$bin" run "$share/scenes/default.toml" "${small[@]}" --seeds 1 --out run > run.log 2>&1 || { cat run.log; fail "a tiny run of the installed default scene"; }
[ -f run/summary.json ] || fail "the run wrote no summary.json"

# Two seeds a point: the analysis that follows the merge fits V_s(F) with the seeds' standard errors.
"$bin" sweep "$share/sweeps/fig3_phi010_k5_reduced.toml" "${small[@]}" --seeds 2 --out sweep > sweep.log 2>&1 \
  || { tail -20 sweep.log; fail "the shortened installed sweep"; }
points=$(find sweep -name summary.json | wc -l)
[ "$points" -eq 5 ] || { ls -R sweep | head -30; fail "the sweep merged $points points, expected 5"; }
[ -f sweep/analysis.json ] || fail "the sweep wrote no analysis.json"

# A sweep file on its own, away from any scenes/: its scene comes from the installed data.
cp "$share/sweeps/fig3_phi010_k5_reduced.toml" mine.toml
"$bin" sweep mine.toml --list-tasks --seeds 1 > tasks.txt 2> tasks.err || { cat tasks.err; fail "mine.toml did not find its scene"; }
[ "$(wc -l < tasks.txt)" -ge 5 ] || { cat tasks.txt; fail "mine.toml listed too few tasks"; }
echo "check_install: ok (prefix $prefix)"
