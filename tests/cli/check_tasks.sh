#!/usr/bin/env bash
# Sweep tasks as a job array meets them: two processes on one task, a failed task, a corrupted
# result; the emitted Slurm scripts against injection; analyze given one directory twice.
set -uo pipefail
bin=$(readlink -f "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fails=0
fail() { echo "check_tasks: FAIL: $*"; fails=$((fails + 1)); }
printf '[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[preparation]\nduration = 0.05\n[run]\nduration = 20.0\nsteady_start = 0.0\n[output]\nseries_interval = 0.1\n[seeds]\ncount = 2\n' > small.toml
printf 'name = "tasks"\nscene = "small.toml"\n[vary]\n"drive.force" = [1.0, 2.0]\n' > sw.toml
common=(sw.toml --out sw --threads 1 --cache none)
p=sw/drive.force=1.0

# 1. Two processes on task 0: the second is refused at once (exit 5, the lock and its holder
#    named); the first finishes with a clean series (no NUL bytes, every row once, in order).
"$bin" sweep "${common[@]}" --task 0 > /dev/null 2> first.log &
pid=$!
for _ in $(seq 400); do [ -s $p/seed_000.csv ] && break; sleep 0.02; done
out=$("$bin" sweep "${common[@]}" --task 0 2>&1); rc=$?
[ $rc -eq 5 ] || fail "the second process on task 0 exited $rc, expected 5: $out"
grep -q "seed_000.lock: this task is being run by pid $pid" <<< "$out" || fail "the message does not name the lock and its holder: $out"
wait $pid || { cat first.log; fail "the first process on task 0 failed"; }
grep -qP '\x00' $p/seed_000.csv && fail "NUL bytes in the series"
rows=$(grep -c '^[0-9]' $p/seed_000.csv)
[ "$rows" -eq 201 ] || fail "the series has $rows rows, expected 201 (t = 0 to 20 every 0.1)"
sort -t, -k1,1 -n -c -u <(grep '^[0-9]' $p/seed_000.csv) 2> /dev/null || fail "series rows repeated or out of order"
"$bin" sweep "${common[@]}" --list-tasks | grep -q "^0 0 0 drive.force=1.0 done$" || fail "task 0 not listed done"

# 2. A failed task: its own marker with the reason, listed failed and pending, named in the error.
mkdir $p/seed_001.csv  # its series cannot be written
out=$("$bin" sweep "${common[@]}" --task 1 2>&1); rc=$?
[ $rc -eq 5 ] || fail "the failing task exited $rc, expected 5 (an I/O failure): $out"
grep -q "sweep tasks, point drive.force=1.0, seed 1 (task 1): .*seed_001.csv: opening failed" <<< "$out" || fail "the error does not name the task: $out"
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
"$bin" sweep "${common[@]}" --merge > /dev/null 2> merge.log; rc=$?
[ $rc -eq 3 ] || fail "--merge with a corrupted result exited $rc, expected 3"
[ -e sw/drive.force=2.0/summary.json ] && fail "a point with a corrupted result was merged"
grep -q "seed_000.result: unusable checkpoint" merge.log || fail "the merge does not say which result is unusable"

# 4. analyze: one run given three ways counts once.
"$bin" analyze sw/drive.force=1.0 sw/drive.force=1.0/ ./sw/../sw/drive.force=1.0 --out a.json > a.md 2> a.log || fail "analyze"
grep -q "analysis of 1 runs" a.log || fail "analyze counted one directory more than once: $(cat a.log)"

# 5. Slurm scripts: injection refused or inert; submit.sh passes extra sbatch arguments to both jobs.
out=$("$bin" sweep "${common[@]}" --emit-slurm --partition $'long\ntouch pwned' 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "expected a Slurm name" <<< "$out" || fail "a newline in --partition: exit $rc, $out"
out=$("$bin" sweep "${common[@]}" --emit-slurm --account 'x;touch pwned' 2>&1); rc=$?
[ $rc -eq 2 ] || fail "a ; in --account: exit $rc"
out=$("$bin" sweep "${common[@]}" --emit-slurm --time $'1:00:00\n#SBATCH --mem=1T' 2>&1); rc=$?
[ $rc -eq 2 ] || fail "a newline in --time: exit $rc"
[ -e sw/slurm ] && fail "a refused --emit-slurm wrote scripts"
mkdir -p 'bin dir/$(touch pwned)'
cp "$bin" 'bin dir/$(touch pwned)/intrudermd'
"$bin" sweep "${common[@]}" --emit-slurm --account proj-1 --partition a,b --binary "$work/bin dir/\$(touch pwned)/intrudermd" > /dev/null || fail "emit-slurm with a strange binary path"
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
printf '#!/bin/sh\necho "$*" >> %s/sbatch.args\necho 42\n' "$work" > fakes/sbatch
chmod +x fakes/*
PATH="$work/fakes:$PATH" bash sw/slurm/submit.sh --account=proj-2 --qos='a b' > submit.out 2>&1 || fail "submit.sh: $(cat submit.out)"
[ "$(grep -c -- "--account=proj-2 --qos=a b" sbatch.args)" -eq 2 ] || fail "the extra sbatch arguments do not reach both jobs: $(cat sbatch.args)"
grep -q -- "--array=2 .*array.sbatch" sbatch.args || fail "the array is not the pending task: $(cat sbatch.args)"
[ -e pwned ] || [ -e sw/pwned ] && fail "a command was injected"
echo "check_tasks: $fails failed"
[ $fails -eq 0 ]
