#!/usr/bin/env bash
# SIGTERM where a stop used to be ignored: between the seeds of a many-seed run whose phases are
# shorter than one poll of the step loop, and between the tasks of a sweep. The process must stop
# at once (at most the seeds already running finish or checkpoint), exit 75, and the resumed
# outputs must equal an uninterrupted run's byte for byte (wall times aside).
#
# Each stopped call is held to the rule of lib_faults.sh: nothing outside its run directory (and
# its log) changes, and no summary.json is written.
set -uo pipefail
bin=$(readlink -f "$1")
faults_name=check_signals
. "$(dirname "$0")/lib_faults.sh"
faults_begin
fail() { faults_fail "$*"; faults_end; exit 1; }
# 20 seeds of 40 elastic and 60 production steps each, one series row at the end: no phase is
# longer than one poll of the step loop (100 steps), nor has a row inside it.
args=(--set "box.lengths=[12.0,8.0,8.0]" --set grains.phi=0.2 --set preparation.duration=0.02
      --set run.duration=0.03 --set run.steady_start=0 --set output.series_interval=0.03 --seeds 20
      --threads 1 --jobs 1 --cache none --quiet)
"$bin" run "${args[@]}" --out ref > /dev/null 2>&1 || fail "reference run"

wait_for() { local f=$1 pid=$2; for _ in $(seq 1 600); do [ -e "$f" ] && return 0; kill -0 "$pid" 2> /dev/null || return 1; sleep 0.02; done; return 1; }
results() { ls "$1"/seed_*.result 2> /dev/null | wc -l; }

# 1. A run of many short seeds: SIGTERM once seed 2 has its result.
own="$work/cwd/b:$work/cwd/b.log"
state=$(faults_state "$own")
"$bin" run "${args[@]}" --out b > /dev/null 2> b.log &
pid=$!
wait_for b/seed_002.result $pid || fail "the run ended before seed 2 finished"
at_kill=$(results b)
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 75 ] || { cat b.log; fail "SIGTERM between short seeds gave exit $rc, expected 75"; }
after=$(results b)
# The count is taken just before the signal is sent: the seed running then may finish, and one more
# may have finished between the count and the kill (a seed takes milliseconds here).
[ "$after" -le $((at_kill + 2)) ] || fail "$((after - at_kill)) seeds finished after SIGTERM (at most the running one may)"
[ -e b/INTERRUPTED ] || fail "no INTERRUPTED marker"
faults_unchanged "$state" "$own" "run 1 stopped between seeds" || fail "run 1"
grep -q -- "--resume" b.log || fail "the message does not say how to continue"
"$bin" run "${args[@]}" --out b --resume > /dev/null 2> b2.log || { cat b2.log; fail "resume"; }
for f in ensemble.csv summary.json seed_000.csv seed_019.csv seed_003_final.xyz; do
  cmp -s "ref/$f" "b/$f" || fail "$f differs from the uninterrupted run"
done
diff <(cut -d, -f1-13 ref/seeds.csv) <(cut -d, -f1-13 b/seeds.csv) > /dev/null || fail "seeds.csv differs"

# 2. SIGTERM as a seed's short elastic phase ends (the stop lands on the phase boundary): the
#    seed checkpoints there and resumes bit-identically. Seeds prepare 40 steps, run 2000.
long=(--set "box.lengths=[12.0,8.0,8.0]" --set grains.phi=0.2 --set preparation.duration=0.02
      --set run.duration=1.0 --set run.steady_start=0 --seeds 1 --threads 1 --cache none --quiet)
"$bin" run "${long[@]}" --out ref2 > /dev/null 2>&1 || fail "reference run 2"
own="$work/cwd/c:$work/cwd/c.log"
state=$(faults_state "$own")
"$bin" run "${long[@]}" --out c > /dev/null 2> c.log &
pid=$!
wait_for c/seed_000.csv $pid
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 0 ] || faults_unchanged "$state" "$own" "run 2 stopped in a short phase" || fail "run 2"
if [ $rc -eq 0 ]; then
  echo "check_signals: warning: run 2 finished before SIGTERM arrived"
else
  [ $rc -eq 75 ] || { cat c.log; fail "SIGTERM in a short phase gave exit $rc"; }
  # The seed may finish its 2000 steps before the signal lands: then it leaves its result and no
  # checkpoint, the run stops before writing the ensemble (exit 75) and --resume completes it.
  # Either way what must hold is the bit-identical resume below.
  [ -e c/INTERRUPTED ] || fail "no INTERRUPTED marker after SIGTERM in run 2"
  "$bin" run "${long[@]}" --out c --resume > /dev/null 2> c2.log || { cat c2.log; fail "resume 2"; }
fi
for f in ensemble.csv summary.json seed_000.csv seed_000_final.xyz; do
  cmp -s "ref2/$f" "c/$f" || fail "run 2: $f differs from the uninterrupted run"
done

# 3. A sweep of 2 points x 6 short seeds: SIGTERM between tasks, then the rerun resumes.
#    Each seed takes about 0.1 s (2000 grains, 2000 steps): long against the 10 ms the test
#    needs to send the signal once seed 2 is done, so the first point cannot finish meanwhile.
printf '[box]\nlengths = [24.0, 12.0, 12.0]\n[grains]\nphi = 0.3\n[preparation]\nduration = 0.02\n[run]\nduration = 1.0\nsteady_start = 0.0\n[output]\nseries_interval = 0.5\n[seeds]\ncount = 6\n' > short.toml
printf 'scene = "short.toml"\n[vary]\n"drive.force" = [1.0, 2.0]\n' > sw.toml
"$bin" sweep sw.toml --out swref --threads 1 --jobs 1 --cache none --quiet > /dev/null 2>&1 || fail "reference sweep"
own="$work/cwd/swb:$work/cwd/sw.log"
state=$(faults_state "$own")
"$bin" sweep sw.toml --out swb --threads 1 --jobs 1 --cache none --quiet > /dev/null 2> sw.log &
pid=$!
wait_for swb/drive.force=1.0/seed_002.result $pid || fail "the sweep ended before task 2 finished"
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 75 ] || { cat sw.log; fail "SIGTERM between sweep tasks gave exit $rc, expected 75"; }
faults_unchanged "$state" "$own" "the sweep stopped between tasks" || fail "sweep"
[ "$(results swb/drive.force=2.0)" -eq 0 ] || fail "the sweep went on to the second point after SIGTERM"
"$bin" sweep sw.toml --out swb --threads 1 --jobs 1 --cache none --quiet > /dev/null 2> sw2.log || { cat sw2.log; fail "sweep resume"; }
for p in drive.force=1.0 drive.force=2.0; do
  for f in ensemble.csv summary.json seed_000.csv seed_005.csv; do
    cmp -s "swref/$p/$f" "swb/$p/$f" || fail "sweep: $p/$f differs from the uninterrupted sweep"
  done
done

# 4. A stop after the last seed finished (here while it writes its 47 MB final state): the
#    ensemble files take milliseconds, so they are written and the run exits 0.
big=(--set "box.lengths=[64.0,64.0,56.0]" --set grains.phi=0.3 --set preparation.duration=0.0005
     --set run.duration=0.001 --set run.steady_start=0 --set output.series_interval=0.001 --seeds 1
     --threads 1 --cache none --quiet)
"$bin" run "${big[@]}" --out d > /dev/null 2> d.log &
pid=$!
until ls d/seed_000_final.xyz.tmp.* > /dev/null 2>&1; do kill -0 $pid 2> /dev/null || break; sleep 0.005; done
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 0 ] || { cat d.log; fail "a stop after the last seed's steps gave exit $rc, expected 0 (the ensemble written)"; }
for f in summary.json run.json seeds.csv ensemble.csv; do [ -s d/$f ] || fail "a stop after the last seed: no $f"; done
[ -e d/INTERRUPTED ] && fail "a run that completed is marked INTERRUPTED"

# 5. A run whose seeds all finished but that was stopped before its ensemble files (as a build
#    without the rule above leaves it): --resume writes them, equal to an uninterrupted run's.
cp -r ref e
rm e/summary.json e/run.json e/seeds.csv e/ensemble.csv
echo "stopped by signal 15 between seeds" > e/INTERRUPTED
"$bin" run "${args[@]}" --out e --resume > /dev/null 2> e.log || { cat e.log; fail "--resume of a run with every seed done"; }
for f in summary.json ensemble.csv; do cmp -s ref/$f e/$f || fail "run 5: $f differs from the uninterrupted run"; done
diff <(cut -d, -f1-13 ref/seeds.csv) <(cut -d, -f1-13 e/seeds.csv) > /dev/null || fail "run 5: seeds.csv differs"
[ -e e/INTERRUPTED ] && fail "run 5: the INTERRUPTED marker outlived the completed resume"
faults_end || exit 1
echo "check_signals: ok (run 1 stopped with $after of 20 seeds done, $((after - at_kill)) after the signal)"
