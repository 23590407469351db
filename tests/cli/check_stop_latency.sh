#!/usr/bin/env bash
# Stops inside the phases of a large scene, whose 100 steps take seconds: SIGTERM must be honoured
# within a fraction of that (the step loop looks at the stop request by wall time, not every so
# many steps), the checkpoint lands on whatever step the stop came at, and the resumed run equals
# an uninterrupted one byte for byte.
#
# One seed of 131k grains, 1 thread: the placement, 100 elastic steps, then 200 production steps
# with a series row every 100 and a checkpoint every 40. One run is stopped three times and
# resumed after each: during the placement, in the elastic phase just after its checkpoint at
# step 40, and just after the production row at step 100. A stop answered only at the next
# 100-step boundary is seen about as long after the signal as the 100 steps before it take; the
# test asks for less than half of that. What it bounds is the time to see the stop, which the
# program reports (the signal handler notes the monotonic clock): the checkpoint written after
# it costs what the disk costs (an fsync of the whole state), which scales with the grains as the
# steps do and so cannot be separated from them by a larger scene. The outside clock checks the
# report: the exit comes after the stop was seen and its checkpoint written.
set -uo pipefail
bin=$(readlink -f "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "check_stop_latency: FAIL: $*"; exit 1; }
export OMP_WAIT_POLICY=passive
args=(--set "box.lengths=[64.0,64.0,56.0]" --set grains.phi=0.3 --set preparation.duration=0.05
      --set run.duration=0.1 --set run.steady_start=0 --set output.series_interval=0.05 --seeds 1
      --threads 1 --jobs 1 --cache none --checkpoint-wall 0 --checkpoint-every 0.02)
now() { date +%s.%N; }
# Data rows of a seed's series (header and comment lines aside).
rows() { local n; n=$(grep -c '^[0-9]' "$1" 2> /dev/null); echo "${n:-0}"; }
# Waits while process $2 runs until the command $1 succeeds; prints the time it did.
wait_until() {
  local test=$1 pid=$2
  until eval "$test"; do
    kill -0 "$pid" 2> /dev/null || return 1
    sleep 0.01
  done
  now
}
# Seconds between two times.
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
# Sends SIGTERM to $1, waits for it; sets rc and late (seconds from the signal to the exit).
stop() {
  local ts
  ts=$(now)
  kill -TERM "$1"
  wait "$1"
  rc=$?
  late=$(elapsed "$ts" "$(now)")
}

# The uninterrupted run; the wall time of its first 100 production steps is the yardstick.
"$bin" run "${args[@]}" --out ref --quiet > /dev/null 2> ref.log &
pid=$!
t0=$(wait_until '[ "$(rows ref/seed_000.csv)" -ge 1 ]' $pid) || { cat ref.log; fail "reference run ended early"; }
t1=$(wait_until '[ "$(rows ref/seed_000.csv)" -ge 2 ]' $pid) || { cat ref.log; fail "reference run ended early"; }
wait $pid || { cat ref.log; fail "reference run"; }
chunk_ref=$(elapsed "$t0" "$t1")

# 1. During the placement of the grains (RUNNING is written just before the seed starts).
"$bin" run "${args[@]}" --out b > /dev/null 2> b1.log &
pid=$!
wait_until '[ -e b/RUNNING ]' $pid > /dev/null || { cat b1.log; fail "run 1 ended early"; }
sleep 0.1
stop $pid
late1=$late
ckpt1=no
[ -e b/seed_000.ckpt ] && ckpt1=yes
[ $rc -eq 75 ] || { cat b1.log; fail "SIGTERM during the placement gave exit $rc, expected 75"; }

# 2. In the elastic phase, once its checkpoint at step 40 is written.
"$bin" run "${args[@]}" --out b --resume > /dev/null 2> b2.log &
pid=$!
wait_until '[ -e b/seed_000.ckpt ]' $pid > /dev/null || { cat b2.log; fail "run 2 ended early"; }
[ -e b/seed_000.csv ] && fail "the elastic phase ended before the signal (the scene is too small for this machine)"
stop $pid
late2=$late
[ $rc -eq 75 ] || { cat b2.log; fail "SIGTERM in the elastic phase gave exit $rc, expected 75"; }

# 3. In the production run, just after its row at step 100.
"$bin" run "${args[@]}" --out b --resume > /dev/null 2> b3.log &
pid=$!
t0=$(wait_until '[ "$(rows b/seed_000.csv)" -ge 1 ]' $pid) || { cat b3.log; fail "run 3 ended early"; }
t1=$(wait_until '[ "$(rows b/seed_000.csv)" -ge 2 ]' $pid) || { cat b3.log; fail "run 3 ended early"; }
stop $pid
late3=$late
chunk=$(elapsed "$t0" "$t1")
[ $rc -eq 75 ] || { cat b3.log; fail "SIGTERM after the row at step 100 gave exit $rc, expected 75"; }
"$bin" run "${args[@]}" --out b --resume > /dev/null 2> b4.log || { cat b4.log; fail "the last resume"; }

where2=$(grep -o 'resumed the elastic phase at t = [-0-9.e]*' b3.log | grep -o '[-0-9.e]*$')
where3=$(grep -o 'resumed from its checkpoint at t = [-0-9.e]*' b4.log | grep -o '[-0-9.e]*$')
echo "check_stop_latency: 100 steps take ${chunk_ref} s (reference), ${chunk} s (run 3); stopped" \
     "${late1} s after SIGTERM in the placement, ${late2} s after SIGTERM in the elastic phase (at t = ${where2:-?})," \
     "${late3} s after SIGTERM in the run (at t = ${where3:-?})"
# The placement takes seconds here: the signal lands in it (on a machine where it does not, the
# stop lands in the elastic phase and is held to the same bound).
if grep -q 'during the random placement' b1.log; then
  [ $ckpt1 = no ] || fail "a stop in the placement wrote a checkpoint"
else
  echo "check_stop_latency: note: the placement was over before the first signal"
fi
[ -n "$where2" ] || { cat b3.log; fail "the resume does not say where in the elastic phase it starts"; }
[ -n "$where3" ] || { cat b4.log; fail "the resume does not say where in the production run it starts"; }
# The bound: the stop is seen well within the 100 steps before it (a stop answered every 100
# steps waits about all of them here), whatever the machine's load.
check_seen() {  # log, outside latency, 100-step time, where
  local seen write
  seen=$(grep -o 'seen [0-9.]* s after' "$1" | grep -o '[0-9.]*')
  [ -n "$seen" ] || { cat "$1"; fail "the stop $4 does not say when it was seen"; }
  awk -v s="$seen" -v c="$3" 'BEGIN { exit !(s < 0.5 * c) }' ||
    fail "the stop $4 was seen ${seen} s after the signal; 100 steps take $3 s (it must not wait for a 100-step chunk)"
  write=$(grep -o 'checkpoint written in [0-9.]* s' "$1" | grep -o '[0-9.]*')
  awk -v s="$seen" -v w="${write:-0}" -v l="$2" 'BEGIN { exit !(s + w <= l + 0.002) }' ||
    fail "the stop $4 reports ${seen} s to see it and ${write:-0} s for its checkpoint, yet the run exited ${2} s after the signal"
  echo "check_stop_latency: the stop $4 was seen ${seen} s after the signal${write:+, its checkpoint written in ${write} s}"
}
check_seen b1.log "$late1" "$chunk_ref" "in the placement"
check_seen b2.log "$late2" "$chunk_ref" "in the elastic phase"
check_seen b3.log "$late3" "$chunk" "after step 100"
# The stops landed inside the phases, off the checkpoint and row boundaries.
# The phase's last step boundary (t = 0) is in it too: a stop there checkpoints before the switch-on.
awk -v t="$where2" 'BEGIN { exit !(t > -0.03 && t <= 0) }' || fail "the elastic-phase stop landed at t = $where2"
awk -v t="$where3" 'BEGIN { exit !(t > 0.05 && t < 0.1) }' || fail "the production stop landed at t = $where3"
for f in seed_000_final.xyz seed_000.csv seed_000_field.csv ensemble.csv summary.json; do
  cmp -s "ref/$f" "b/$f" || fail "$f differs from the uninterrupted run"
done
diff <(cut -d, -f1-13 ref/seeds.csv) <(cut -d, -f1-13 b/seeds.csv) > /dev/null || fail "seeds.csv differs"
echo "check_stop_latency: ok"
