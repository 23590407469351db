#!/usr/bin/env bash
# Kill -TERM and kill -9 against a real intrudermd process: a run stopped by SIGTERM exits 75 with
# its checkpoints written, a run killed with -9 loses at most the work since its last checkpoint,
# and the resumed run's outputs equal an uninterrupted run's byte for byte (wall times aside).
set -uo pipefail
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(--set "box.lengths=[12.0,8.0,8.0]" --set preparation.duration=10 --set run.duration=40
      --set run.steady_start=5 --set output.snapshot_interval=1.5 --seeds 2 --threads 1 --jobs 2 --cache none --quiet)
fail() { echo "check_restart: FAIL: $*"; exit 1; }

"$bin" run "${args[@]}" --out "$work/ref" > /dev/null 2>&1 || fail "reference run"

# Waits until a file exists or the process ends.
wait_for() { local f=$1 pid=$2; for _ in $(seq 1 600); do [ -e "$f" ] && return 0; kill -0 "$pid" 2> /dev/null || return 1; sleep 0.05; done; return 1; }

# 1. SIGTERM in the production run (a series file has appeared): exit code 75, checkpoints left.
"$bin" run "${args[@]}" --out "$work/b" > /dev/null 2> "$work/b.log" &
pid=$!
wait_for "$work/b/seed_000.csv" $pid
sleep 0.3
kill -TERM $pid 2> /dev/null; wait $pid; rc=$?
if [ $rc -eq 0 ]; then
  echo "check_restart: warning: the run finished before SIGTERM arrived (machine too fast for this test)"
else
  [ $rc -eq 75 ] || { cat "$work/b.log"; fail "SIGTERM gave exit code $rc, expected 75"; }
  ls "$work/b"/seed_00?.ckpt > /dev/null 2>&1 || fail "no checkpoint after SIGTERM"
  [ -e "$work/b/INTERRUPTED" ] || fail "no INTERRUPTED marker"
  grep -q -- "--resume" "$work/b.log" || fail "the message does not say how to continue"
fi

# 2. Resume with checkpoints every 2 time units, then kill -9 once a checkpoint was rewritten.
"$bin" run "${args[@]}" --out "$work/b" --resume --checkpoint-every 2 > /dev/null 2> "$work/c.log" &
pid=$!
sleep 0.2
wait_for "$work/b/seed_000.ckpt.prev" $pid
kill -9 $pid 2> /dev/null; wait $pid 2> /dev/null
# 3. Resume to the end: it says where it resumed and what is redone.
"$bin" run "${args[@]}" --out "$work/b" --resume > /dev/null 2> "$work/d.log" || { cat "$work/d.log"; fail "final resume"; }
grep -q "resumed" "$work/d.log" || echo "check_restart: warning: nothing to resume after kill -9 (the run had finished)"
for f in ensemble.csv summary.json seed_000.csv seed_001.csv seed_000_final.xyz seed_001_final.xyz \
         seed_000_traj.xyz seed_001_traj.xyz; do
  cmp -s "$work/ref/$f" "$work/b/$f" || fail "$f differs from the uninterrupted run"
done
# One frame every 1.5 from t = 0 to 40: 27 frames, none lost or doubled by the restarts.
[ "$(grep -c '^Lattice=' "$work/b/seed_000_traj.xyz")" -eq 27 ] || fail "seed_000_traj.xyz does not hold 27 frames"
diff <(cut -d, -f1-13 "$work/ref/seeds.csv") <(cut -d, -f1-13 "$work/b/seeds.csv") > /dev/null || fail "seeds.csv differs"
ls "$work/b"/*.ckpt* > /dev/null 2>&1 && fail "checkpoints left after the run finished"
echo "check_restart: ok ($(grep -c resumed "$work/d.log") seeds resumed after kill -9)"; sed 's/^/  /' "$work/d.log"
