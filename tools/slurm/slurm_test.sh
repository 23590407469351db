#!/usr/bin/env bash
# `make slurm-test`: a small sweep (2 forces x 2 seeds, tiny boxes, ~20 s a task) through a real
# one-node Slurm (tools/slurm/local_cluster.sh): submitted as a job array, one task stopped with
# `scancel --signal=TERM` mid-run, which must checkpoint, requeue itself and resume; then the merge
# job, and its outputs compared byte for byte with the same sweep run locally. Part 2 kills a task
# with SIGKILL, resubmits the sweep and checks that it resumes from its last periodic checkpoint.
#   tools/slurm/slurm_test.sh BUILD/intrudermd [LOG]
# Needs root (the cluster's daemons) and a few minutes. Not part of `make test`.
set -uo pipefail
bin=$(readlink -f "${1:?usage: slurm_test.sh path/to/intrudermd [log]}")
here=$(cd "$(dirname "$0")" && pwd)
work=${IMD_SLURM_TEST_DIR:-/tmp/imd-slurm-test}
log=${2:-$work.log}
rm -rf "$work"
mkdir -p "$work"
exec > >(tee "$log") 2>&1
export OMP_WAIT_POLICY=passive
fails=0
check() {  # check "what" command...
  local what=$1; shift
  if "$@"; then echo "PASS: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
stamp() { echo "[$(date +%T)] $*"; }

stamp "intrudermd: $("$bin" --version)"
"$here/local_cluster.sh" start || exit 1
eval "$("$here/local_cluster.sh" env)"
sinfo

cd "$work"
cat > tiny.toml <<'TOML'
# About 620 grains at phi = 0.3 around a k = 3 intruder: ~20 s a seed on one core.
[box]
lengths = [14.0, 9.0, 9.0]
[grains]
phi = 0.3
[intruder]
k = 3.0
[drive]
n_kick = 50
[preparation]
duration = 5.0
[run]
duration = 250.0
steady_start = 50.0
[output]
series_interval = 0.5
[seeds]
count = 2
TOML
printf 'name = "slurmtest"\nscene = "tiny.toml"\n[vary]\n"drive.force" = [10.0, 40.0]\n' > sweep.toml
"$bin" sweep sweep.toml --out slurm --list-tasks

# The reference: the same sweep run here, without Slurm (same threads, no shared cache).
stamp "local run"
t0=$(date +%s)
"$bin" sweep sweep.toml --out local --cache none --threads 1 --jobs 2 || { echo "FAIL: local run"; exit 1; }
stamp "local run took $(( $(date +%s) - t0 )) s"

# The Slurm run: scripts, submission, a TERM into task 1 once it is well into its production run.
"$bin" sweep sweep.toml --out slurm --cache none --emit-slurm --cpus 1 --time 00:30:00 --checkpoint-wall 5 || exit 1
cat slurm/slurm/array.sbatch
sub=$(bash slurm/slurm/submit.sh) || { echo "FAIL: submit"; echo "$sub"; exit 1; }
echo "$sub"
array=$(sed -n 's/^array=\([0-9]*\).*/\1/p' <<< "$sub")
merge=$(sed -n 's/^merge=\([0-9]*\).*/\1/p' <<< "$sub")
stamp "array job $array, merge job $merge"
csv=slurm/drive.force=10.0/seed_001.csv
for _ in $(seq 300); do
  rows=$( [ -f "$csv" ] && grep -c '^[0-9]' "$csv" || echo 0)
  [ "$rows" -ge 100 ] && break  # t = 50 of 250
  sleep 0.5
done
squeue
# The signal goes to task 1's step (.0: its srun of intrudermd), as Slurm's own TERM at a time
# limit does. `scancel --signal=TERM ${array}_1` delivers it too, but Slurm 22.05 answers "Job can
# not be altered now" while other elements of the array are pending, and scancel then retries
# for ~45 s, signalling the requeued run again.
stamp "task 1 has $rows rows; scancel --signal=TERM ${array}_1.0"
scancel --signal=TERM "${array}_1.0"
killed_rows=$rows

# Wait for the merge job to leave the queue.
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$merge" 2> /dev/null)" ] && break
  sleep 1
done
squeue
stamp "merge job done"
echo "--- task 1 log"
cat slurm/slurm/logs/task_1.log
echo "--- merge log"
cat slurm/slurm/logs/merge.log
echo "---"
scontrol show job "${array}_1" | grep -E "JobState|Restarts"
scontrol show job "$merge" | grep -E "JobState"

t1=slurm/slurm/logs/task_1.log
check "task 1 exited 75 on the TERM" grep -q "intrudermd exited 75" "$t1"
check "task 1 requeued itself" grep -q "checkpointed and requeued" "$t1"
check "task 1 started a second time" grep -q "start 2 on" "$t1"
check "task 1 resumed from its checkpoint" grep -q "seed 1: resumed from its checkpoint" "$t1"
check "task 1 finished on its second start" grep -q "intrudermd exited 0" "$t1"
check "Slurm counts one restart of task 1" bash -c "scontrol show job ${array}_1 | grep -q 'Restarts=1'"
for t in 0 2 3; do
  check "task $t ran once and finished" bash -c "grep -q 'exited 0' slurm/slurm/logs/task_$t.log && ! grep -q 'start 2' slurm/slurm/logs/task_$t.log"
done
check "merge job completed" bash -c "scontrol show job $merge | grep -q 'JobState=COMPLETED'"
check "merge merged both points" grep -q "2 of 2 points complete and merged" slurm/slurm/logs/merge.log
check "no checkpoint left behind" bash -c "! ls slurm/*/*.ckpt > /dev/null 2>&1"

# Byte for byte against the local run (seeds.csv without its wall-time column).
nowall() { awk -F, 'BEGIN{OFS=","} /^#/ {print; next} {for (i = 1; i <= NF; i++) if ($i == "wall_s") w = i; $w = ""; print}' "$1"; }
compare() {  # compare DIR: every merged output of DIR against local/
  local d=$1 p f
  for p in drive.force=10.0 drive.force=40.0; do
    for f in ensemble.csv summary.json scene.toml seed_000.csv seed_001.csv seed_000_final.xyz seed_001_final.xyz \
             seed_000_field.csv seed_001_field.csv; do
      check "$d: $p/$f identical" cmp "local/$p/$f" "$d/$p/$f"
    done
    check "$d: $p/seeds.csv identical but for wall_s" cmp <(nowall "local/$p/seeds.csv") <(nowall "$d/$p/seeds.csv")
  done
  check "$d: analysis.md identical but for the directory names" cmp <(sed 's|local/||g' local/analysis.md) <(sed "s|$work/$d/||g" "$d/analysis.md")
}
compare slurm

wait_for() {  # wait_for JOB: until it has left the queue (at most 10 min)
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$1" 2> /dev/null)" ] && return 0
    sleep 1
  done
  return 1
}

# Part 2, a failure and its recovery: task 2 of a second submission is killed with SIGKILL (as a
# node failure or the OOM killer would): no checkpoint at the kill, the task fails, the merge job
# is cancelled. Running submit.sh again resubmits task 2 alone, which resumes from its last
# periodic checkpoint (every 5 s of wall time here), redoes the rows written after it, and the
# merge then gives the same bytes again.
stamp "part 2: SIGKILL and resubmission"
"$bin" sweep sweep.toml --out slurm2 --cache none --emit-slurm --cpus 1 --time 00:30:00 --checkpoint-wall 5 > /dev/null || exit 1
sub=$(bash slurm2/slurm/submit.sh) || { echo "FAIL: submit"; echo "$sub"; exit 1; }
echo "$sub"
array2=$(sed -n 's/^array=\([0-9]*\).*/\1/p' <<< "$sub")
merge2=$(sed -n 's/^merge=\([0-9]*\).*/\1/p' <<< "$sub")
check "submit.sh refuses while tasks of the sweep are queued or running" bash -c "! bash slurm2/slurm/submit.sh"
csv=slurm2/drive.force=40.0/seed_000.csv
for _ in $(seq 300); do
  rows=$( [ -f "$csv" ] && grep -c '^[0-9]' "$csv" || echo 0)
  [ "$rows" -ge 200 ] && [ -f slurm2/drive.force=40.0/seed_000.ckpt ] && break
  sleep 0.5
done
stamp "task 2 has $rows rows and a checkpoint; scancel --signal=KILL ${array2}_2.0"
scancel --signal=KILL "${array2}_2.0"
wait_for "$merge2"
wait_for "$array2"
"$bin" sweep sweep.toml --out slurm2 --list-tasks
check "task 2 failed on the SIGKILL" grep -q "intrudermd exited 137" slurm2/slurm/logs/task_2.log
check "task 2 is partial (a checkpoint, no result)" bash -c "'$bin' sweep sweep.toml --out slurm2 --list-tasks | grep -q '^2 1 0 drive.force=40.0 partial$'"
check "the merge job was cancelled, not run" bash -c "[ ! -s slurm2/slurm/logs/merge.log ] && [ ! -f slurm2/drive.force=40.0/summary.json ]"
check "--pending lists task 2 alone" bash -c "[ \"\$('$bin' sweep sweep.toml --out slurm2 --pending)\" = 2 ]"
sub=$(bash slurm2/slurm/submit.sh) || { echo "FAIL: resubmit"; echo "$sub"; exit 1; }
echo "$sub"
check "submit.sh resubmitted task 2 alone" grep -q "tasks=2$" <<< "$sub"
merge3=$(sed -n 's/^merge=\([0-9]*\).*/\1/p' <<< "$sub")
wait_for "$merge3"
echo "--- task 2 log"
cat slurm2/slurm/logs/task_2.log
echo "--- merge log"
cat slurm2/slurm/logs/merge.log
echo "---"
check "task 2 resumed from its periodic checkpoint" grep -q "seed 0: resumed from its checkpoint" slurm2/slurm/logs/task_2.log
check "task 2 finished on its second submission" bash -c "grep -c 'intrudermd exited 0' slurm2/slurm/logs/task_2.log | grep -q '^1$'"
check "merge merged both points" grep -q "2 of 2 points complete and merged" slurm2/slurm/logs/merge.log
compare slurm2

stamp "task 1 was stopped after $killed_rows of 501 rows, task 2 (part 2) killed after $rows; $fails checks failed"
echo "log: $log"
[ $fails -eq 0 ]
