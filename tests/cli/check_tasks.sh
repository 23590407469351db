#!/usr/bin/env bash
# Sweep tasks and run directories as a job array meets them: two processes on one task or on one
# run directory, a failed task, a corrupted result; the emitted Slurm scripts against injection;
# analyze given one directory twice. Every refused or failing call is held to the rule of
# lib_faults.sh (nothing outside its own files changes, no result that looks complete).
set -uo pipefail
bin=$(readlink -f "$1")
faults_name=check_tasks
. "$(dirname "$0")/lib_faults.sh"
faults_begin
fail() { faults_fail "$*"; }
printf '[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[preparation]\nduration = 0.05\n[run]\nduration = 20.0\nsteady_start = 0.0\n[output]\nseries_interval = 0.1\n[seeds]\ncount = 2\n' > small.toml
printf 'name = "tasks"\nscene = "small.toml"\n[vary]\n"drive.force" = [1.0, 2.0]\n' > sw.toml
common=(sw.toml --out sw --threads 1 --cache none)
p=sw/drive.force=1.0

# 1. Two processes on task 0: the second is refused at once (exit 5, the lock and its holder
#    named); the first finishes with a clean series (no NUL bytes, every row once, in order).
"$bin" sweep "${common[@]}" --task 0 > /dev/null 2> first.log &
pid=$!
for _ in $(seq 400); do [ -s $p/seed_000.csv ] && break; sleep 0.02; done
# The first holds still while the second tries (the tree is compared before and after).
kill -STOP $pid
expect_fault 5 "seed_000.lock: this task is being run by pid $pid" "" -- "$bin" sweep "${common[@]}" --task 0
kill -CONT $pid
wait $pid || { cat first.log; fail "the first process on task 0 failed"; }
grep -qP '\x00' $p/seed_000.csv && fail "NUL bytes in the series"
rows=$(grep -c '^[0-9]' $p/seed_000.csv)
[ "$rows" -eq 201 ] || fail "the series has $rows rows, expected 201 (t = 0 to 20 every 0.1)"
sort -t, -k1,1 -n -c -u <(grep '^[0-9]' $p/seed_000.csv) 2> /dev/null || fail "series rows repeated or out of order"
"$bin" sweep "${common[@]}" --list-tasks | grep -q "^0 0 0 drive.force=1.0 done$" || fail "task 0 not listed done"

# 2. A failed task: its own marker with the reason, listed failed and pending, named in the error.
mkdir $p/seed_001.csv  # its series cannot be written
expect_fault 5 "sweep tasks, point drive.force=1.0, seed 1 \(task 1\): .*seed_001.csv: opening failed" "$work/cwd/$p/seed_001*" -- \
  "$bin" sweep "${common[@]}" --task 1
grep -q "seed 1 (task 1)" $p/seed_001.failed 2> /dev/null || fail "no seed_001.failed with the reason"
"$bin" sweep "${common[@]}" --list-tasks | grep -q "^1 0 1 drive.force=1.0 failed$" || fail "task 1 not listed failed"
[ "$("$bin" sweep "${common[@]}" --pending)" = "1-3" ] || fail "--pending does not list the failed task"
rmdir $p/seed_001.csv
"$bin" sweep "${common[@]}" --task 1 --quiet || fail "the rerun of task 1"
[ -e $p/seed_001.failed ] && fail "the marker outlived the successful rerun"

# 3. A corrupted result is not done for --list-tasks, --pending and --merge.
for t in 2 3; do "$bin" sweep "${common[@]}" --task $t --quiet || fail "task $t"; done
"$bin" sweep "${common[@]}" --merge > /dev/null 2>&1 || fail "merge of a complete sweep"
rm sw/drive.force=2.0/summary.json
printf 'garbage' | dd of=sw/drive.force=2.0/seed_000.result bs=1 seek=200 conv=notrunc status=none
"$bin" sweep "${common[@]}" --list-tasks | grep -q "^2 1 0 drive.force=2.0 corrupt$" || fail "the corrupted result is not listed corrupt"
[ "$("$bin" sweep "${common[@]}" --pending)" = "2" ] || fail "--pending does not list the corrupted task"
own="$work/cwd/sw/sweep.csv:$work/cwd/sw/sweep.json:$work/cwd/sw/analysis.*:$work/cwd/merge.log"
state=$(faults_state "$own")
"$bin" sweep "${common[@]}" --merge > /dev/null 2> merge.log; rc=$?
[ $rc -eq 3 ] || fail "--merge with a corrupted result exited $rc, expected 3"
faults_unchanged "$state" "$own" "--merge with a corrupted result"
[ -e sw/drive.force=2.0/summary.json ] && fail "a point with a corrupted result was merged"
grep -q "seed_000.result: unusable checkpoint" merge.log || fail "the merge does not say which result is unusable"

# 4. analyze: one run given three ways counts once.
"$bin" analyze sw/drive.force=1.0 sw/drive.force=1.0/ ./sw/../sw/drive.force=1.0 --out a.json > a.md 2> a.log || fail "analyze"
grep -q "analysis of 1 runs" a.log || fail "analyze counted one directory more than once: $(cat a.log)"

# 5. Slurm scripts: injection refused or inert; submit.sh passes extra sbatch arguments to both jobs.
# The values are shown escaped: the message stays one line.
expect_fault 2 "--partition 'long\\\\ntouch pwned': expected a Slurm name" "" -- \
  "$bin" sweep "${common[@]}" --emit-slurm --partition $'long\ntouch pwned'
expect_fault 2 "--account 'x;touch pwned': expected a Slurm name" "" -- "$bin" sweep "${common[@]}" --emit-slurm --account 'x;touch pwned'
expect_fault 2 "--time '1:00:00\\\\n#SBATCH --mem=1T': expected a Slurm time limit" "" -- \
  "$bin" sweep "${common[@]}" --emit-slurm --time $'1:00:00\n#SBATCH --mem=1T'
[ -e sw/slurm ] && fail "a refused --emit-slurm wrote scripts"
mkdir -p 'bin dir/$(touch pwned)'
cp "$bin" 'bin dir/$(touch pwned)/intrudermd'
"$bin" sweep "${common[@]}" --emit-slurm --account proj-1 --partition a,b --binary "$work/cwd/bin dir/\$(touch pwned)/intrudermd" > /dev/null || fail "emit-slurm with a strange binary path"
for f in array.sbatch merge.sbatch submit.sh; do bash -n sw/slurm/$f || fail "$f is not valid bash"; done
for f in array.sbatch merge.sbatch; do
  # The #SBATCH block: every line from the shebang to the first blank line is a comment, and
  # every directive sbatch reads is one of ours.
  awk 'NR > 1 && /^$/ {exit} NR > 1 && !/^#/ {bad = 1} END {exit bad}' sw/slurm/$f || fail "$f: a command inside the #SBATCH block"
  grep '^#SBATCH' sw/slurm/$f | grep -vqE '^#SBATCH --(job-name|array|ntasks|cpus-per-task|time|partition|account|requeue|signal|open-mode|output|chdir)(=|$)' &&
    fail "$f: a directive that is not ours"
done
grep -q '^#SBATCH --account=proj-1$' sw/slurm/array.sbatch && grep -q '^#SBATCH --account=proj-1$' sw/slurm/merge.sbatch || fail "--account is not in both scripts"
# submit.sh with stand-ins for squeue and sbatch that record their arguments.
mkdir fakes
printf '#!/bin/sh\nexit 0\n' > fakes/squeue
printf '#!/bin/sh\necho "$*" >> %s/sbatch.args\necho 42\n' "$work/cwd" > fakes/sbatch
chmod +x fakes/*
PATH="$work/cwd/fakes:$PATH" bash sw/slurm/submit.sh --account=proj-2 --qos='a b' > submit.out 2>&1 || fail "submit.sh: $(cat submit.out)"
[ "$(grep -c -- "--account=proj-2 --qos=a b" sbatch.args)" -eq 2 ] || fail "the extra sbatch arguments do not reach both jobs: $(cat sbatch.args)"
grep -q -- "--array=2 .*array.sbatch" sbatch.args || fail "the array is not the pending task: $(cat sbatch.args)"
[ -e pwned ] || [ -e sw/pwned ] && fail "a command was injected"

# 6. Two processes on one run directory: a second `run --resume` is refused while the first
#    resumes (exit 5, the lock and its holder named), and so is `run --force`; neither touches it.
#    The first then finishes as if alone, equal to an uninterrupted run.
long=(small.toml --set run.duration=400 --set output.series_interval=1 --seeds 1 --threads 1 --cache none --quiet)
"$bin" run "${long[@]}" --set run.duration=40 --out ref > /dev/null 2>&1 || fail "reference run"
"$bin" run "${long[@]}" --set run.duration=40 --out r > /dev/null 2>&1 &
pid=$!
for _ in $(seq 400); do [ "$(cat r/seed_000.csv 2> /dev/null | grep -c '^[0-9]')" -ge 3 ] && break; sleep 0.02; done
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 75 ] || fail "the run to resume exited $rc, expected 75"
"$bin" run "${long[@]}" --set run.duration=40 --out r --resume > /dev/null 2> first.log &
pid=$!
for _ in $(seq 400); do grep -q "pid $pid" r/.intrudermd-lock 2> /dev/null && break; sleep 0.01; done
kill -STOP $pid
expect_fault 5 "r/.intrudermd-lock: this run directory is being run by pid $pid on .*; one process at a time" "" -- \
  "$bin" run "${long[@]}" --set run.duration=40 --out r --resume
expect_fault 5 "r/.intrudermd-lock: this run directory is being run by pid $pid" "" -- \
  "$bin" run "${long[@]}" --set run.duration=40 --out r --force
kill -CONT $pid
wait $pid || { cat first.log; fail "the first run --resume failed"; }
for f in summary.json ensemble.csv seed_000.csv seed_000_final.xyz; do
  cmp -s ref/$f r/$f || fail "run 6: $f differs from the uninterrupted run"
done
# A lock file left by a run that ended locks nothing: --force and --resume go on.
"$bin" run "${long[@]}" --set run.duration=40 --out r --resume > /dev/null 2>&1 || fail "--resume of a finished run"
"$bin" run "${long[@]}" --set run.duration=40 --out r --force > /dev/null 2>&1 || fail "--force on a finished run"
faults_end
