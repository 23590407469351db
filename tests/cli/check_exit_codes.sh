#!/usr/bin/env bash
# The exit code of each class of outcome (include/intrudermd/errors.hpp), one real process per
# row: the code, the one-line message, and that a refused run leaves nothing behind.
#   0 ok, 1 internal, 2 input, 3 incomplete, 4 simulation, 5 I/O, 75 interrupted
set -u
bin=$(readlink -f "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fails=0; passes=0
# row CODE "pattern" command...: exit code CODE and a stderr line matching the pattern.
row() {
  local code=$1 pattern=$2; shift 2
  local out rc
  out=$("$@" 2>&1 > /dev/null); rc=$?
  if [ $rc -ne "$code" ] || ! grep -q -- "$pattern" <<< "$out"; then
    echo "FAIL: '$*': exit $rc (expected $code), message: $out"; fails=$((fails + 1))
  else passes=$((passes + 1)); fi
}
absent() { for p in "$@"; do [ -e "$p" ] && { echo "FAIL: $p was left behind"; fails=$((fails + 1)); }; done; return 0; }
tiny=(--set "box.lengths=[12.0,8.0,8.0]" --set grains.phi=0.2 --set preparation.duration=0.05
      --set run.duration=0.1 --set run.steady_start=0 --cache none --quiet)
one=(--seeds 1 --threads 1)

printf '[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[preparation]\nduration = 0.05\n[run]\nduration = 0.1\nsteady_start = 0.0\n[seeds]\ncount = 1\n' > small.toml
printf 'scene = "small.toml"\n[vary]\n"drive.force" = [1.0, 2.0]\n' > sw.toml
# 0: a run that works.
row 0 "" "$bin" run "${tiny[@]}" "${one[@]}" --out ok
# 2: bad input, refused before anything is written.
row 2 "unknown key drive.forse" "$bin" run "${tiny[@]}" "${one[@]}" --set drive.forse=1 --out in1
row 2 "threads exceed the [0-9]* cores this process may use.*--oversubscribe" "$bin" run "${tiny[@]}" --seeds 1 --threads 4096 --out in2
row 2 "= [0-9]* threads exceed" "$bin" run "${tiny[@]}" --threads 1 --jobs 4096 --seeds 4096 --out in3
row 2 "the run needs about [0-9.]* [MG]B of memory.*SLURM_MEM_PER_NODE (1 MB) allows 1 MB" \
  env SLURM_MEM_PER_NODE=1 "$bin" run "${tiny[@]}" "${one[@]}" --out in4
# A tiny core makes phi give 2e11 grains: refused by the 1e8 cap at once, not after placing them.
row 2 "grains.phi = 0.3 gives N = [0-9]* grains.*above the limit of 1e8" \
  timeout 10 "$bin" run --set grains.core=0.001 --set grains.shell=0.0011 --set grains.phi=0.3 --out in5
row 2 "expected a Slurm name" "$bin" sweep sw.toml --emit-slurm --partition $'a\nb' --out in6
absent in1 in2 in3 in4 in5 in6
# With --oversubscribe the thread count is run as asked (and recorded as such).
row 0 "" "$bin" run "${tiny[@]}" --seeds 1 --threads 3 --oversubscribe --out over
grep -q '"threads_per_seed": 3' over/run.json || { echo "FAIL: --oversubscribe did not run 3 threads"; fails=$((fails + 1)); }
# 3: a sweep merged before its tasks ran.
row 3 "point drive.force=1.0 has 0 of 1 seeds" "$bin" sweep sw.toml --merge --out sw
# 4: a run that goes numerically wrong (guard 1 stops a contact too fast for dt).
row 4 "simulation failed: seed 0: .*too fast\|simulation failed: seed 0: .*core overlap" \
  "$bin" run "${tiny[@]}" "${one[@]}" --set integration.guard=1 --set drive.force=200000 --set integration.books=0 --out sim
[ -e sim/FAILED ] || { echo "FAIL: the failed run is not marked FAILED"; fails=$((fails + 1)); }
# 5: I/O: an output directory that cannot be made, a seed whose series cannot be written (its
# class kept through the ensemble), a task another process holds.
row 5 "cannot create the output directory" "$bin" run "${tiny[@]}" "${one[@]}" --out /proc/imd_out
mkdir -p io/blocked && mkdir io/blocked/seed_000.csv && cp ok/scene.toml io/blocked/
row 5 "I/O error: seed 0: .*seed_000.csv: opening failed" "$bin" run "${tiny[@]}" "${one[@]}" --out io/blocked --resume
# figures: gnuplot found but failing to render is an I/O failure (the PNGs were not written).
mkdir -p fake && printf '#!/bin/sh\ncase "$*" in *-e*) exit 0;; esac\necho "fake gnuplot: cannot render" >&2\nexit 1\n' > fake/gnuplot
chmod +x fake/gnuplot
row 5 "figures could not be rendered by gnuplot" env PATH="$work/fake:$PATH" "$bin" figures ok --out figs
# 75: interrupted (tests/cli/check_signals.sh has the cases); the table has its row here.
"$bin" run "${tiny[@]}" "${one[@]}" --set run.duration=200 --out stop > /dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do [ -e stop/seed_000.csv ] && break; sleep 0.05; done
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 75 ] && passes=$((passes + 1)) || { echo "FAIL: SIGTERM gave exit $rc, expected 75"; fails=$((fails + 1)); }
echo "exit codes: $passes passed, $fails failed"
[ $fails -eq 0 ]
