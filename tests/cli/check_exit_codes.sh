#!/usr/bin/env bash
# The exit code of each class of outcome (include/intrudermd/base/errors.hpp), one real process per
# row: the code, the one-line message, and (the rule of lib_faults.sh) that a refused or failed
# call changes nothing outside its own directory and leaves no result that looks complete.
#   0 ok, 1 internal, 2 input, 3 incomplete, 4 simulation, 5 I/O, 75 interrupted
set -u
bin=$(readlink -f "$1")
faults_name=check_exit_codes
. "$(dirname "$0")/lib_faults.sh"
faults_begin
# row CODE "pattern" command...: exit code CODE and a stderr line matching the pattern (a
# successful call, or one whose message is not an error line).
row() {
  local code=$1 pattern=$2; shift 2
  local out rc
  out=$("$@" 2>&1 > /dev/null); rc=$?
  if [ $rc -ne "$code" ] || ! grep -q -- "$pattern" <<< "$out"; then
    faults_fail "'$*': exit $rc (expected $code), message: $out"
  else faults_pass; fi
}
tiny=(--set "box.lengths=[12.0,8.0,8.0]" --set grains.phi=0.2 --set preparation.duration=0.05
      --set run.duration=0.1 --set run.steady_start=0 --cache none --quiet)
one=(--seeds 1 --threads 1)

printf '[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[preparation]\nduration = 0.05\n[run]\nduration = 0.1\nsteady_start = 0.0\n[seeds]\ncount = 1\n' > small.toml
printf 'scene = "small.toml"\n[vary]\n"drive.force" = [1.0, 2.0]\n' > sw.toml
# 0: a run that works.
row 0 "" "$bin" run "${tiny[@]}" "${one[@]}" --out ok
# 2: bad input, refused before anything is written.
expect_fault 2 "unknown key drive.forse" "" -- "$bin" run "${tiny[@]}" "${one[@]}" --set drive.forse=1 --out in1
expect_fault 2 "threads exceed the [0-9]* cores this process may use.*--oversubscribe" "" -- "$bin" run "${tiny[@]}" --seeds 1 --threads 4096 --out in2
expect_fault 2 "= [0-9]* threads exceed" "" -- "$bin" run "${tiny[@]}" --threads 1 --jobs 4096 --seeds 4096 --out in3
expect_fault 2 "the run needs about [0-9.]* [MG]B of memory.*SLURM_MEM_PER_NODE \\(1 MB\\) allows 1 MB" "" -- \
  env SLURM_MEM_PER_NODE=1 "$bin" run "${tiny[@]}" "${one[@]}" --out in4
# A tiny core makes phi give 2e11 grains: refused by the 1e8 cap at once, not after placing them.
expect_fault 2 "grains.phi = 0.3 gives N = [0-9]* grains.*above the limit of 1e8" "" -- \
  timeout 10 "$bin" run --set grains.core=0.001 --set grains.shell=0.0011 --set grains.phi=0.3 --out in5
expect_fault 2 "expected a Slurm name" "" -- "$bin" sweep sw.toml --emit-slurm --partition $'a\nb' --out in6
# Threads bound to OpenMP's places (OMP_PLACES, OMP_PROC_BIND, as cluster scripts set them) count
# the places' cores, not the one core libgomp binds the starting thread to.
expect_fault 2 "threads exceed the 1 cores this process may use" "" -- \
  env OMP_PLACES='{0}' OMP_PROC_BIND=close "$bin" run "${tiny[@]}" --seeds 1 --threads 2 --out in7
if [ "$(nproc)" -ge 2 ]; then
  row 0 "" env OMP_PLACES=cores OMP_PROC_BIND=close "$bin" run "${tiny[@]}" --seeds 1 --threads 2 --out bound
  grep -q '"threads_per_seed": 2' bound/run.json || faults_fail "OMP_PROC_BIND=close: 2 threads not run"
fi
# With --oversubscribe the thread count is run as asked (and recorded as such).
row 0 "" "$bin" run "${tiny[@]}" --seeds 1 --threads 3 --oversubscribe --out over
grep -q '"threads_per_seed": 3' over/run.json || faults_fail "--oversubscribe did not run 3 threads"
# 3: a sweep merged before its tasks ran.
state=$(faults_state "$work/cwd/sw")
row 3 "point drive.force=1.0 has 0 of 1 seeds" "$bin" sweep sw.toml --merge --out sw
faults_unchanged "$state" "$work/cwd/sw" "sweep --merge of a sweep not run"
# 4: a run that goes numerically wrong (guard 1 stops a contact too fast for dt).
expect_fault 4 "simulation failed: seed 0: .*(too fast|core overlap)" "$work/cwd/sim" -- \
  "$bin" run "${tiny[@]}" "${one[@]}" --set integration.guard=1 --set drive.force=200000 --set integration.books=0 --out sim
[ -e sim/FAILED ] || faults_fail "the failed run is not marked FAILED"
# 5: I/O: an output directory that cannot be made, a seed whose series cannot be written (its
# class kept through the ensemble), a task another process holds.
expect_fault 5 "cannot create the output directory" "" -- "$bin" run "${tiny[@]}" "${one[@]}" --out /proc/imd_out
mkdir -p io/blocked && mkdir io/blocked/seed_000.csv && cp ok/scene.toml io/blocked/
expect_fault 5 "I/O error: seed 0: .*seed_000.csv: opening failed" "$work/cwd/io/blocked" -- "$bin" run "${tiny[@]}" "${one[@]}" --out io/blocked --resume
# figures: gnuplot found but failing to render is an I/O failure (the PNGs were not written).
# The program probes gnuplot with -e alone and renders with `-e "fmt=...; out=..." NAME.gp`.
mkdir -p fake && cat > fake/gnuplot <<'FAKE'
#!/bin/sh
for a in "$@"; do case "$a" in *.gp) echo "fake gnuplot: cannot render" >&2; exit 1;; esac; done
exit 0
FAKE
chmod +x fake/gnuplot
expect_fault 5 "figures could not be rendered by gnuplot" "$work/cwd/figs" -- env PATH="$work/cwd/fake:$PATH" "$bin" figures ok --out figs
# Stand-ins for gnuplot: each writes (the start of) the PNG its script names, then fails or not.
fake_gnuplot() {  # fake_gnuplot DIR EXIT
  mkdir -p "$1"
  cat > "$1/gnuplot" <<FAKE
#!/bin/sh
script=; out=
for a in "\$@"; do
  case "\$a" in
    *.gp) script=\$a ;;
    *out=*) out=\$(printf '%s' "\$a" | sed -n "s/.*out='\\([^']*\\)'.*/\\1/p") ;;
  esac
done
[ -n "\$script" ] || exit 0
printf PNG > "\$out"
exit $2
FAKE
  chmod +x "$1/gnuplot"
}
# A gnuplot that writes half a PNG and fails: no PNG is left to look like the figure.
fake_gnuplot half 1
expect_fault 5 "figures could not be rendered by gnuplot" "$work/cwd/figs2" -- env PATH="$work/cwd/half:$PATH" "$bin" figures ok --out figs2
ls figs2/*.png > /dev/null 2>&1 && faults_fail "a failed render left a PNG: $(ls figs2/*.png)" || faults_pass
# A figure directory whose name has a quote and a $(...): one word for the shell, never a command.
fake_gnuplot good 0
row 0 "" env PATH="$work/cwd/good:$PATH" "$bin" figures ok --out "fig's \$(touch pwned) dir"
[ "$(ls "fig's \$(touch pwned) dir"/*.png 2> /dev/null | wc -l)" -ge 3 ] && faults_pass || faults_fail "figures in a directory with a quote: not rendered"
[ -e pwned ] && faults_fail "a figure directory's name ran as a command" || faults_pass
# 75: interrupted (tests/cli/check_signals.sh has the cases); the table has its row here.
state=$(faults_state "$work/cwd/stop")
"$bin" run "${tiny[@]}" "${one[@]}" --set run.duration=200 --out stop > /dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do [ -e stop/seed_000.csv ] && break; sleep 0.05; done
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 75 ] && faults_pass || faults_fail "SIGTERM gave exit $rc, expected 75"
faults_unchanged "$state" "$work/cwd/stop" "a run stopped by SIGTERM"

# --quiet: the result on stdout and nothing on stderr, for a run, its resume and a sweep; a
# warning about a damaged file still prints.
quiet() {  # quiet WHAT command...: exit 0, a result line on stdout, an empty stderr
  local what=$1; shift
  "$@" > q.out 2> q.err; local rc=$?
  if [ $rc -ne 0 ] || [ -s q.err ] || [ ! -s q.out ]; then
    faults_fail "--quiet, $what: exit $rc, stderr: $(head -3 q.err)"
  else faults_pass; fi
}
quiet "a run" "$bin" run "${tiny[@]}" "${one[@]}" --out q1
rm q1/summary.json q1/seed_000.result
quiet "a resume" "$bin" run "${tiny[@]}" "${one[@]}" --out q1 --resume
quiet "a sweep" "$bin" sweep sw.toml --out qsw --seeds 2 --threads 1 --jobs 1 --cache none --quiet
# Stopped twice (two checkpoints, the newest then damaged), resumed under --quiet: the warning
# that the previous checkpoint is used prints.
stop_once() {  # stop_once DIR [--resume]: runs, stops once the series exists
  "$bin" run "${tiny[@]}" "${one[@]}" --set run.duration=200 --out "$@" > /dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 200); do [ -s "$1/seed_000.csv" ] && break; sleep 0.05; done
  sleep 0.2
  kill -TERM $pid; wait $pid
}
stop_once q2
quiet "a resume from a checkpoint" "$bin" run "${tiny[@]}" "${one[@]}" --set run.duration=200 --out q2 --resume
stop_once q3
stop_once q3 --resume
if [ -e q3/seed_000.ckpt ] && [ -e q3/seed_000.ckpt.prev ]; then
  printf 'garbage' | dd of=q3/seed_000.ckpt bs=1 seek=100 conv=notrunc status=none
  "$bin" run "${tiny[@]}" "${one[@]}" --set run.duration=200 --out q3 --resume > /dev/null 2> q.err
  grep -q "seed_000.ckpt.*using the previous one" q.err && faults_pass ||
    faults_fail "--quiet hid the warning about a damaged checkpoint: $(cat q.err)"
else
  faults_fail "two stops did not leave two checkpoints: $(ls q3)"
fi
faults_end
