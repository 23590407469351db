"""The accuracy study's tools (tools/accuracy/, docs/design/accuracy.md) on a tiny plan.

The error stage runs plan "tiny" (one (phi, F), three seeds, two dt, guards 0 and 2, and the
elastic drift) into a fresh temporary directory; then:
  - errors.csv, the runs table and drift.csv have their columns;
  - one paired difference (V_s, dt 0.001 against the reference dt 0.0005, guard 2) equals the
    hand computation from the runs table: mean over seeds of (V_i - R_i) / mean(R) and the 95%
    t half-width with t(0.975, 2) = 4.302652729749464;
  - a guard-0 variant that took no sub-step carries the guard-2 values;
  - a second run of the stage skips the finished case and rewrites nothing;
  - --jobs 2 gives the same runs table (wall times aside); the seed budget by (phi, F), else phi;
  - the table step writes choice.csv with its columns;
  - the cost stage refuses a busy machine (a load file saying 3.00): exit 75, the message names the
    load, and nothing is timed or written;
  - one group timed on its own (--groups variant) replaces that group's rows of cost.csv and its
    record in meta.json and keeps the other group's rows and record as they were;
  - the timed runs' wait policy: passive for one thread, libgomp's default for a seed's threads;
  - each item's ratio to its default in the same round, on made-up timings with known ratios;
  - the choice's note where the cheapest certified variant's cost range overlaps the next one's.

usage: check_accuracy_tools.py INTRUDERMD SOURCE_DIR
Exit 0 when every check passes, 1 on a failure, 77 (skip) when pandas or scipy is missing,
unless CI=true, where a missing library is a failure.
"""
import atexit
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

from checks import Checks

binary, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
check = Checks("check_accuracy_tools")

try:
    import pandas as pd
    import scipy  # noqa: F401  (the tools' t quantiles)
except ImportError as e:
    check.missing(e, "python3-pandas, python3-scipy for /usr/bin/python3")

tools = os.path.join(source, "tools", "accuracy")
tmp = tempfile.mkdtemp(prefix="imd_accuracy_")
atexit.register(shutil.rmtree, tmp, True)
out, work = os.path.join(tmp, "out"), os.path.join(tmp, "work")


def errors_stage():
    return subprocess.run([sys.executable, os.path.join(tools, "errors.py"), "--bin", binary, "--plan", "tiny",
                           "--out", out, "--work", work], capture_output=True, text=True)


p = errors_stage()
check(p.returncode == 0, f"errors.py --plan tiny exits 0 (got {p.returncode}: {p.stderr[-2000:]})")
if p.returncode != 0:
    sys.exit(1)

err = pd.read_csv(os.path.join(out, "errors.csv"))
want = ["phi", "force", "dt", "guard", "measure", "reference_dt", "reference_guard", "reference_value", "value",
        "seeds", "seeds_failed", "outcome", "rel_difference", "se", "ci_half_width", "ci_low", "ci_high",
        "resolved", "bound", "pair_correlation", "unpaired_half_width", "substeps_per_step", "steps_per_time",
        "is_reference"]
check(list(err.columns) == want, f"errors.csv columns {list(err.columns)}")
check(len(err) == 2 * 2 * 2, f"errors.csv: 2 dt x 2 guards x 2 measures rows (got {len(err)})")
runs = pd.read_csv(os.path.join(out, "errors", "runs_phi0.3_F20.csv"))
check({"seed", "dt", "guard", "V_s", "T_s", "substeps", "outcome", "seeds_planned"} <= set(runs.columns),
      f"runs table columns {list(runs.columns)}")
check(len(runs) == 3 * 2 * 2 and (runs["outcome"] == "ran").all(), "runs table: 3 seeds x 4 variants, all ran")

# The paired difference by hand.
ref = runs[(runs["dt"] == 0.0005) & (runs["guard"] == 2)].sort_values("seed")["V_s"].tolist()
var = runs[(runs["dt"] == 0.001) & (runs["guard"] == 2)].sort_values("seed")["V_s"].tolist()
r_mean = sum(ref) / 3
d = [(v - r) / r_mean for v, r in zip(var, ref)]
mean, hw = sum(d) / 3, 4.302652729749464 * statistics.stdev(d) / math.sqrt(3)
row = err[(err["dt"] == 0.001) & (err["guard"] == 2) & (err["measure"] == "V_s")].iloc[0]
check(math.isclose(row["rel_difference"], mean, rel_tol=1e-8, abs_tol=1e-12),
      f"V_s difference {row['rel_difference']} against the hand value {mean}")
check(math.isclose(row["ci_half_width"], hw, rel_tol=1e-8), f"V_s half-width {row['ci_half_width']} against {hw}")
check(math.isclose(row["reference_value"], r_mean, rel_tol=1e-9), "the reference's mean V_s")
check(bool(row["resolved"]) == (abs(mean) > hw), "resolved: the interval excludes zero")
check(math.isnan(row["bound"]) if row["resolved"] else math.isclose(row["bound"], abs(mean) + hw, rel_tol=1e-8),
      "the bound of an unresolved difference is |mean| + half-width")
r_sd, v_sd = statistics.stdev(ref), statistics.stdev(var)
check(math.isclose(row["unpaired_half_width"], 2.7764451051977987 * math.sqrt((r_sd ** 2 + v_sd ** 2) / 3) / r_mean,
                   rel_tol=1e-8), "the unpaired half-width: t(0.975, 4) sqrt((s_x^2 + s_r^2) / n) / mean(r)")
ref_row = err[(err["dt"] == 0.0005) & (err["guard"] == 2) & (err["measure"] == "V_s")].iloc[0]
check(bool(ref_row["is_reference"]) and ref_row["rel_difference"] == 0.0, "the reference's own difference is 0")

# Guard 0 without a sub-step in the guard-2 run: the same values.
g0 = runs[runs["guard"] == 0].set_index(["seed", "dt"])
g2 = runs[runs["guard"] == 2].set_index(["seed", "dt"])
same = g2["substeps"] == 0
check(same.any(), "the tiny case has guard-2 runs without a sub-step")
check((g0.loc[same[same].index, "V_s"] == g2.loc[same[same].index, "V_s"]).all(), "guard 0 = guard 2 without sub-steps")

drift = pd.read_csv(os.path.join(out, "drift.csv"))
check(list(drift.columns) == ["phi", "dt", "guard", "seeds", "abs_drift", "se", "ci_half_width", "max_dev",
                              "outcome", "substeps"], f"drift.csv columns {list(drift.columns)}")
check(len(drift) == 2 * 2 and (drift["abs_drift"] >= 0).all(), "drift.csv: 2 dt x 2 guards, |drift| >= 0")

# A second run skips the finished case.
table = os.path.join(out, "errors", "runs_phi0.3_F20.csv")
before = os.stat(table).st_mtime_ns
p = errors_stage()
check(p.returncode == 0 and "skipped" in p.stderr, f"the rerun skips the finished case ({p.stderr[-500:]})")
check(os.stat(table).st_mtime_ns == before, "the rerun leaves the case's table as it was")

# Two seeds at once (--jobs 2) into fresh directories: the same runs table, wall times aside.
out2, work2 = os.path.join(tmp, "out_jobs2"), os.path.join(tmp, "work_jobs2")
p = subprocess.run([sys.executable, os.path.join(tools, "errors.py"), "--bin", binary, "--plan", "tiny",
                    "--out", out2, "--work", work2, "--jobs", "2"], capture_output=True, text=True)
check(p.returncode == 0, f"errors.py --jobs 2 exits 0 ({p.stderr[-1000:]})")
if p.returncode == 0:
    runs2 = pd.read_csv(os.path.join(out2, "errors", "runs_phi0.3_F20.csv"))
    check(runs.drop(columns="wall_s").equals(runs2.drop(columns="wall_s")),
          "--jobs 2 gives the runs table of --jobs 1")
    check('"jobs": 2' in open(os.path.join(out2, "errors_meta.json")).read(), "errors_meta.json records the jobs")

# The seed budget: by (phi, F), else by phi.
sys.path.insert(0, tools)
import errors  # noqa: E402

plan = dict(seeds_max={0.1: 32, (0.1, 2500.0): 200})
check(errors.seed_cap(plan, 0.1, 2500.0) == 200 and errors.seed_cap(plan, 0.1, 20.0) == 32,
      "seed_cap: the (phi, F) cap, else phi's")
check(errors.jsonable(plan) == {"seeds_max": {"0.1": 32, "0.1,2500": 200}}, "the plan's (phi, F) keys in the meta")
check(json.dumps(errors.jsonable(errors.PLANS["full"]), sort_keys=True).count('"0.1,2500": 200') == 1,
      "the full plan writes as errors_meta.json does (sorted keys)")

# The table step.
p = subprocess.run([sys.executable, os.path.join(tools, "table.py"), "--out", out, "--no-plot"],
                   capture_output=True, text=True)
check(p.returncode == 0, f"table.py exits 0 ({p.stderr[-1000:]})")
if p.returncode == 0:
    choice = pd.read_csv(os.path.join(out, "choice.csv"))
    check(list(choice.columns) == ["phi", "force", "target", "dt", "guard", "upper", "cost", "cost_source", "seeds",
                                   "note"], f"choice.csv columns {list(choice.columns)}")
    check(sorted(choice["target"]) == [0.001, 0.01], "choice.csv: the targets 0.1% and 1%")

# The cost stage on a busy machine.
busy = os.path.join(tmp, "loadavg")
with open(busy, "w") as fh:
    fh.write("3.00 2.50 2.00 3/200 4242\n")
cost_out = os.path.join(tmp, "cost_out")
p = subprocess.run([sys.executable, os.path.join(tools, "cost.py"), "--bin", binary, "--plan", "tiny", "--out", cost_out,
                    "--work", os.path.join(tmp, "cost_work"), "--errors-work", work, "--loadavg-file", busy],
                   capture_output=True, text=True)
check(p.returncode == 75, f"cost.py on a busy machine exits 75 (got {p.returncode}: {p.stderr[-500:]})")
check("3.00" in p.stderr and "load average" in p.stderr, f"the refusal names the load ({p.stderr[-500:]})")
check(not os.path.exists(os.path.join(cost_out, "cost.csv")) and not os.path.exists(os.path.join(tmp, "cost_work")),
      "the refused cost stage writes nothing")

# The timed runs' wait policy: one-thread runs sleep at once, a seed's threads wait as a user's do.
sys.path.insert(0, tools)
import common  # noqa: E402
os.environ["OMP_WAIT_POLICY"] = "passive"
check(common.Runner(binary, threads=1).env["OMP_WAIT_POLICY"] == "passive", "one thread: OMP_WAIT_POLICY=passive")
check("OMP_WAIT_POLICY" not in common.Runner(binary, threads=2).env,
      "two threads: libgomp's default wait, even where the caller's environment says passive")
del os.environ["OMP_WAIT_POLICY"]

# Ratios to the default timed in the same round: a host that runs a whole round 1.5x slower
# leaves them alone, and a round where one of the two did not run is left out.
import cost  # noqa: E402
base = dict(group="paper", phi=0.3, force=100.0, threads=1, skin=0.3, prune_skin=0.025, books=1, dt=0.0005, guard=2)
items = [dict(base, scanned="skin"), dict(base, skin=0.5, scanned="skin"), dict(base, books=0, scanned="books"),
         dict(base, group="variant", dt=0.001, scanned="dt_guard")]
per_round = [[10.0, 15.0, 10.0, 10.0], [9.0, 13.5, None, 8.0], [12.0, 18.0, 11.0, 13.0], [5.0, 5.0, 5.0, 5.0]]
ratios = cost.round_ratios(items, per_round)
check(ratios[0] == (1.0, 1.0, 1.0), f"the default against itself: {ratios[0]}")
check(ratios[1] == (0.9, 0.8, 0.9), f"skin 0.5: per-round ratios 0.9, 0.9, 0.8 (round 3 missing): {ratios[1]}")
check(ratios[2] == (1.2, 1.1, 1.3), f"books off: per-round ratios 1.2, 1.2, 1.1, 1.3: {ratios[2]}")
check(ratios[3] is None, "a variant whose default (dt 0.0005, guard 2) was not timed has no ratio")

# The pick's note where its cost is not told apart from the runner-up's: the in-round ranges of
# cost per unit time relative to the default, per-step ratios times 0.0005 / dt.
import table  # noqa: E402
v = pd.DataFrame([dict(measure="V_s", phi=0.3, force=500.0, dt=dt, guard=g, rel_difference=0.0, ci_half_width=0.004,
                       steps_per_time=1.0 / dt, is_reference=dt == 0.00025, outcome="ran", seeds=8)
                  for dt, g in ((0.00025, 2), (0.0005, 0), (0.0005, 2))])
c = pd.DataFrame([dict(group="variant", phi=0.3, force=500.0, dt=0.00025, guard=2, core_s_per_time=2.0, ratio_min=1.5,
                       ratio_max=1.7),
                  dict(group="variant", phi=0.3, force=500.0, dt=0.0005, guard=0, core_s_per_time=0.9, ratio_min=0.85,
                       ratio_max=1.02),
                  dict(group="variant", phi=0.3, force=500.0, dt=0.0005, guard=2, core_s_per_time=1.0, ratio_min=1.0,
                       ratio_max=1.0)])
picks = table.choose(table.with_costs(v, c))
one = picks[picks["target"] == 0.01].iloc[0]
check(one["dt"] == 0.0005 and one["guard"] == 0 and "not resolved against dt 0.0005, guard 2" in one["note"],
      f"guard 0 at 0.9 [0.85-1.02] against guard 2 at 1.0: overlapping, so noted ({one.to_dict()})")
c.loc[1, "ratio_max"] = 0.95
one = table.choose(table.with_costs(v, c)).iloc[0]
check(one["note"] == "", f"0.85-0.95 against 1.0: resolved, no note ({one['note']})")
check(table.with_costs(v, c)["cost_low"].iloc[0] == 3.0, "dt 0.00025: the per-step ratio 1.5 is 3.0 per unit time")

# One group timed again on its own: the variants here, beside paper rows (and a meta.json of one
# run of both groups) from an earlier run, which are kept as they were.
regroup = os.path.join(tmp, "regroup")
os.makedirs(regroup)
paper_rows = pd.DataFrame([dict(group="paper", phi=0.3, force=100.0, threads=t, skin=0.3, prune_skin=0.025, books=1,
                                dt=0.0005, guard=2, scanned="skin", particles=36071, rounds=5, stopped=False,
                                ns_per_particle_step=14.0 / t, command="earlier") for t in (1, 2)])
paper_rows.to_csv(os.path.join(regroup, "cost.csv"), index=False)
with open(os.path.join(regroup, "meta.json"), "w") as fh:
    json.dump(dict(command="cost.py earlier", loadavg_start="0.10"), fh)
p = subprocess.run([sys.executable, os.path.join(tools, "cost.py"), "--bin", binary, "--plan", "tiny", "--out", regroup,
                    "--work", os.path.join(tmp, "regroup_work"), "--errors-work", work, "--groups", "variant",
                    "--rounds", "1", "--force"], capture_output=True, text=True)
check(p.returncode == 0, f"cost.py --groups variant runs (exit {p.returncode}: {p.stderr[-500:]})")
if p.returncode == 0:
    table = pd.read_csv(os.path.join(regroup, "cost.csv"))
    kept = table[table["group"] == "paper"]
    check(len(kept) == 2 and list(kept["command"]) == ["earlier", "earlier"]
          and list(kept["ns_per_particle_step"]) == [14.0, 7.0], "the paper rows not timed are kept as they were")
    variants = table[table["group"] == "variant"]
    check(len(variants) > 0 and (variants["rounds"] == 1).all(), "the variant rows are the new run's")
    check(list(table["group"]) == sorted(table["group"]), "cost.csv lists the paper rows before the variants")
    with open(os.path.join(regroup, "meta.json")) as fh:
        meta = json.load(fh)["groups"]
    check(meta["paper"]["command"] == "cost.py earlier", "meta.json keeps the paper rows' earlier record")
    check("--groups variant" in meta["variant"]["command"] and meta["variant"]["forced"],
          "meta.json records the run that timed the variants")
p = subprocess.run([sys.executable, os.path.join(tools, "cost.py"), "--bin", binary, "--plan", "tiny", "--out", regroup,
                    "--groups", "paper,varient", "--force"], capture_output=True, text=True)
check(p.returncode == 2 and "varient" in p.stderr, f"an unknown group is refused by name ({p.stderr[-300:]})")

check.finish("all checks passed")
