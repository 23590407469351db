#!/usr/bin/env python3
"""The accuracy study's error stage (`make accuracy-errors`, docs/design/accuracy.md).

The error of V_s and T_s against the time step dt and the step guard (integration.guard 0 or 2),
measured in paired runs: per (phi, F) and seed one steady state is made once (a burn-in at the
default dt and guard), and every variant starts from it (`--init`) with the same kicks at the
same times (n_kick x dt = 0.1, the same seeds.base). Differences are taken seed by seed against
the smallest dt with the guard on, with t intervals over the seeds; the seed count is sized from
the variance the first seeds show. Plus the energy drift of the elastic system (mu = 0, xi = 0,
F = 0) from one prepared state per seed. Every run is deterministic, so the results do not
depend on the machine's load.

Resumable: each run's small result is written as soon as it ends (--work), each finished case's
table at once (--out/errors/); a rerun skips what is there. Writes, under --out:
  errors/runs_<case>.csv   one row per (seed, dt, guard): V_s, T_s, sub-steps, outcome
  errors.csv               one row per (phi, F, dt, guard, measure): the paired difference, its
                           t interval, resolved or the bound, the work per unit time
  drift.csv, errors/drift_runs.csv   the elastic energy drift
  errors_meta.json         the plan, the command, the binary, the load (not used by any result)
"""
import argparse
import concurrent.futures
import json
import math
import os
import resource
import shutil
import subprocess
import sys
import time

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
from plans import PLANS  # noqa: E402

RUN_COLUMNS = ["phi", "force", "seed", "dt", "guard", "n_kick", "outcome", "V_s", "T_s", "substeps",
               "base_steps", "wall_s", "message"]


def case_name(phi, force):
    return f"phi{phi:g}_F{force:g}"


def scene_sets(plan, phi, force, dt, guard, duration, steady):
    return [f"box.lengths={plan['box']}", f"grains.phi={phi}", f"intruder.k={plan['k']}",
            f"drive.mu={plan['mu']}", f"drive.xi={plan['xi']}", f"drive.force={force}",
            f"drive.n_kick={common.n_kick(dt)}", f"integration.dt={dt}", f"integration.guard={guard}",
            f"preparation.duration={plan['prep']}", "preparation.initial_speed=1.5",
            f"run.duration={duration}", f"run.steady_start={steady}",
            f"output.series_interval={plan['series']}", "output.field_radius=0"]


class Study:
    def __init__(self, args, plan):
        self.plan, self.out, self.work = plan, args.out, args.work
        self.runner = common.Runner(args.bin, nice=args.nice, threads=1)
        self.jobs = max(1, args.jobs)
        self.cache = os.path.join(self.work, "prepared")
        self.log = args.log
        if self.log:
            os.makedirs(os.path.dirname(os.path.abspath(self.log)), exist_ok=True)

    def say(self, text):
        print(f"[accuracy-errors] {text}", file=sys.stderr, flush=True)
        if self.log:
            with open(self.log, "a") as fh:
                fh.write(time.strftime("%H:%M:%S ") + text + "\n")

    # --- the steady state a seed's variants start from -------------------------------------------
    def state(self, phi, force, seed):
        """The burn-in's final state: dt 0.0005, guard 2, its own preparation (cached per phi)."""
        d = os.path.join(self.work, case_name(phi, force), f"state_s{seed}")
        final = os.path.join(d, "seed_000_final.xyz")
        if os.path.exists(os.path.join(d, "summary.json")):
            return final
        p = self.plan
        sets = scene_sets(p, phi, force, 0.0005, 2, p["burn"], 0.0) + [f"seeds.base={1 + seed}"]
        rc, msg, _ = self.runner.run(d, sets, cache=self.cache)
        if rc != 0:
            raise RuntimeError(f"burn-in of {case_name(phi, force)} seed {seed} failed: {msg}")
        return final

    # --- one variant of one seed ------------------------------------------------------------------
    def variant(self, phi, force, seed, dt, guard, init):
        case = case_name(phi, force)
        rec_path = os.path.join(self.work, case, f"s{seed}_dt{dt:g}_g{guard}.json")
        if os.path.exists(rec_path):
            return read_record(rec_path)
        p = self.plan
        d = os.path.join(self.work, case, f"run_s{seed}_dt{dt:g}_g{guard}")
        sets = scene_sets(p, phi, force, dt, guard, p["window"], p["discard"]) + [f"seeds.base={1000 + seed}"]
        rc, msg, wall = self.runner.run(d, sets, init=init)
        rec = dict(phi=phi, force=force, seed=seed, dt=dt, guard=guard, n_kick=common.n_kick(dt),
                   base_steps=int(round(p["window"] / dt)), wall_s=round(wall, 3), message="")
        if rc == 0:
            row = common.read_seeds_csv(d).iloc[0]
            series = common.read_series(d)
            rec.update(outcome="ran", V_s=float(row["V_s"]), T_s=float(row["T_s"]),
                       substeps=int(common.read_run_json(d)["guard_substeps"]),
                       series_t=series["t"].round(6).tolist(), series_V_x=series["V_x"].tolist(),
                       series_T=series["T_trans"].tolist())
        else:
            rec.update(outcome=common.classify_failure(msg), V_s=math.nan, T_s=math.nan, substeps=-1,
                       message=msg[:300])
        common.write_json(rec_path, rec)
        shutil.rmtree(d, ignore_errors=True)
        return rec

    def seed_rows(self, phi, force, seed):
        init = self.state(phi, force, seed)
        rows = []
        for dt in self.dts(force):
            guarded = self.variant(phi, force, seed, dt, 2, init) if 2 in self.plan["guards"] else None
            for g in self.plan["guards"]:
                if g == 2:
                    rows.append(guarded)
                elif g == 0 and guarded and guarded["outcome"] == "ran" and guarded["substeps"] == 0:
                    # No sub-step taken: guard 0 runs the same trajectory bit for bit
                    # (tests/unit/engine/test_step_guard.cpp), so it is not run again.
                    rows.append(dict(guarded, guard=0, wall_s=0.0, message="same as guard 2: no sub-step"))
                else:
                    rows.append(self.variant(phi, force, seed, dt, g, init))
        return rows

    def seeds_rows(self, phi, force, seeds):
        """seed_rows of each seed, `jobs` seeds at a time (each seed's runs are independent
        processes of one thread, deterministic: the rows do not depend on the jobs), in seed order."""
        seeds = list(seeds)
        if self.jobs == 1 or len(seeds) < 2:
            parts = [self.seed_rows(phi, force, s) for s in seeds]
        else:
            with concurrent.futures.ThreadPoolExecutor(self.jobs) as pool:
                parts = list(pool.map(lambda s: self.seed_rows(phi, force, s), seeds))
        return [r for part in parts for r in part]

    def dts(self, force):
        return self.plan["dts_large_force"] if force >= self.plan["large_force"] else self.plan["dts"]

    # --- a case: pilot seeds, then as many as the measured variance asks (within the cap) ----------
    def case(self, phi, force):
        name = case_name(phi, force)
        table = os.path.join(self.out, "errors", f"runs_{name}.csv")
        if os.path.exists(table):
            self.say(f"{name}: done before, skipped")
            return
        p = self.plan
        t0, cpu0 = time.monotonic(), child_cpu()
        rows = self.seeds_rows(phi, force, range(p["seeds_pilot"]))
        need = seeds_needed(pd.DataFrame(rows), p["target"], p["seeds_pilot"], seed_cap(p, phi, force))
        self.say(f"{name}: pilot of {p['seeds_pilot']} seeds asks for {need}")
        rows += self.seeds_rows(phi, force, range(p["seeds_pilot"], need))
        frame = pd.DataFrame(rows)[RUN_COLUMNS].sort_values(["seed", "dt", "guard"])
        frame["seeds_planned"] = need
        common.write_csv(table, frame)
        self.say(f"{name}: {need} seeds in {time.monotonic() - t0:.0f} s wall, {child_cpu() - cpu0:.0f} s cpu -> {table}")

    # --- the elastic energy drift -----------------------------------------------------------------
    def drift(self):
        table = os.path.join(self.out, "errors", "drift_runs.csv")
        if os.path.exists(table):
            self.say("drift: done before, skipped")
            return
        e = self.plan["elastic"]
        rows = []
        for phi in e["phis"]:
            for seed in range(e["seeds"]):
                init = self.elastic_state(phi, seed)
                for dt in e["dts"]:
                    guarded = self.drift_run(phi, seed, dt, 2, init)
                    for g in self.plan["guards"]:
                        if g == 2:
                            rows.append(guarded)
                        elif g == 0 and guarded["outcome"] == "ran" and guarded["substeps"] == 0:
                            rows.append(dict(guarded, guard=0, wall_s=0.0, message="same as guard 2: no sub-step"))
                        else:
                            rows.append(self.drift_run(phi, seed, dt, g, init))
        common.write_csv(table, pd.DataFrame(rows))
        self.say(f"drift: {len(rows)} runs -> {table}")

    def elastic_sets(self, phi, dt, guard, duration):
        e = self.plan["elastic"]
        plan = dict(self.plan, k=e["k"], mu=0.0, xi=0.0, series=e["series"], box=e["box"])
        return scene_sets(plan, phi, 0.0, dt, guard, duration, 0.0)

    def elastic_state(self, phi, seed):
        d = os.path.join(self.work, "elastic", f"phi{phi:g}_state_s{seed}")
        if not os.path.exists(os.path.join(d, "summary.json")):
            sets = self.elastic_sets(phi, 0.0005, 2, 0.1) + [f"seeds.base={1 + seed}"]
            rc, msg, _ = self.runner.run(d, sets, cache=self.cache)
            if rc != 0:
                raise RuntimeError(f"elastic state phi {phi} seed {seed} failed: {msg}")
        return os.path.join(d, "seed_000_final.xyz")

    def drift_run(self, phi, seed, dt, guard, init):
        rec_path = os.path.join(self.work, "elastic", f"phi{phi:g}_s{seed}_dt{dt:g}_g{guard}.json")
        if os.path.exists(rec_path):
            return read_record(rec_path)
        e = self.plan["elastic"]
        d = os.path.join(self.work, "elastic", f"run_phi{phi:g}_s{seed}_dt{dt:g}_g{guard}")
        rc, msg, wall = self.runner.run(d, self.elastic_sets(phi, dt, guard, e["duration"]) + ["seeds.base=1"],
                                        init=init)
        rec = dict(phi=phi, seed=seed, dt=dt, guard=guard, wall_s=round(wall, 3))
        if rc == 0:
            s = common.read_series(d)
            n = int(read_record(os.path.join(d, "summary.json"))["grains"]) + 1
            e_per = s["E_total"].to_numpy() / n
            rec.update(outcome="ran", particles=n, drift=float(np.polyfit(s["t"], e_per, 1)[0]),
                       max_dev=float(np.max(np.abs(e_per - e_per[0]))),
                       substeps=int(common.read_run_json(d)["guard_substeps"]), message="")
        else:
            rec.update(outcome=common.classify_failure(msg), particles=0, drift=math.nan, max_dev=math.nan,
                       substeps=-1, message=msg[:300])
        common.write_json(rec_path, rec)
        shutil.rmtree(d, ignore_errors=True)
        return rec


def child_cpu():
    """CPU seconds of the finished runs (user + system): the budget's measure on a shared machine."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def read_record(path):
    with open(path) as fh:
        return json.load(fh)


def jsonable(value):
    """The plan for errors_meta.json, whose keys are sorted: every key a string, a number as
    "%g", a (phi, F) key as "phi,F"."""
    def key_text(key):
        if isinstance(key, tuple):
            return ",".join(f"{k:g}" for k in key)
        return f"{key:g}" if isinstance(key, (int, float)) else key

    if isinstance(value, dict):
        return {key_text(key): jsonable(v) for key, v in value.items()}
    return value


def seed_cap(plan, phi, force):
    """The case's seed budget: seeds_max keyed by (phi, F), else by phi, else one number."""
    cap = plan["seeds_max"]
    if not isinstance(cap, dict):
        return cap
    return cap.get((phi, force), cap.get(phi))


def seeds_needed(runs, target, pilot, cap):
    """Seeds for a 95% half-width of `target` (relative) on every paired difference the pilot
    resolves as finite: n = pilot x (half-width / target)^2, within [pilot, cap]."""
    need = pilot
    ref = reference_variant(runs)
    for (dt, g), grp in runs.groupby(["dt", "guard"]):
        if (dt, g) == ref or (grp["outcome"] != "ran").any():
            continue
        for m in ("V_s", "T_s"):
            _, _, hw, n, _ = common.paired_difference(*paired_columns(runs, ref, (dt, g), m))
            if n >= 2 and not math.isnan(hw):
                need = max(need, math.ceil(pilot * (hw / target) ** 2))
    return min(need, cap)


def reference_variant(runs):
    """The smallest dt with the guard on."""
    return (float(runs["dt"].min()), 2 if (runs["guard"] == 2).any() else int(runs["guard"].max()))


def paired_columns(runs, ref, var, measure):
    """The measure per seed for the variant and the reference, aligned on the seed."""
    def by_seed(v):
        r = runs[(runs["dt"] == v[0]) & (runs["guard"] == v[1])]
        return r.set_index("seed")[measure].where(r.set_index("seed")["outcome"] == "ran")

    return by_seed(var), by_seed(ref)


def summarize(out):
    """errors.csv from every finished case's runs table; drift.csv from the drift runs."""
    d = os.path.join(out, "errors")
    frames = [pd.read_csv(os.path.join(d, f)) for f in sorted(os.listdir(d)) if f.startswith("runs_phi")]
    rows = []
    for runs in frames:
        ref = reference_variant(runs)
        for (dt, g), grp in runs.groupby(["dt", "guard"]):
            ran = grp[grp["outcome"] == "ran"]
            failed = grp[grp["outcome"] != "ran"]["outcome"]
            work = (grp["base_steps"] + grp["substeps"].clip(lower=0)).mean() / (grp["base_steps"].mean() * dt)
            for m in ("V_s", "T_s"):
                x, r = paired_columns(runs, ref, (dt, g), m)
                mean, se, hw, n, ref_mean = common.paired_difference(x, r)
                resolved, bound = common.resolved_or_bound(mean, hw)
                corr, unpaired = common.pairing_gain(x, r)
                rows.append(dict(
                    phi=grp["phi"].iloc[0], force=grp["force"].iloc[0], dt=dt, guard=g, measure=m,
                    reference_dt=ref[0], reference_guard=ref[1], reference_value=ref_mean,
                    value=float(ran[m].mean()) if len(ran) else math.nan, seeds=n,
                    seeds_failed=int(len(failed)), outcome=failed.iloc[0] if len(failed) else "ran",
                    rel_difference=mean, se=se, ci_half_width=hw, ci_low=mean - hw, ci_high=mean + hw,
                    resolved=bool(resolved), bound=bound, pair_correlation=corr, unpaired_half_width=unpaired,
                    substeps_per_step=float((ran["substeps"] / ran["base_steps"]).mean()) if len(ran) else math.nan,
                    steps_per_time=work, is_reference=(dt, g) == ref))
    if rows:
        common.write_csv(os.path.join(out, "errors.csv"), pd.DataFrame(rows))
    drift_runs = os.path.join(d, "drift_runs.csv")
    if os.path.exists(drift_runs):
        dr = pd.read_csv(drift_runs)
        out_rows = []
        for (phi, dt, g), grp in dr.groupby(["phi", "dt", "guard"]):
            ran = grp[grp["outcome"] == "ran"]
            m, se, hw, n = common.t_interval(ran["drift"].abs())
            out_rows.append(dict(phi=phi, dt=dt, guard=g, seeds=n, abs_drift=m, se=se, ci_half_width=hw,
                                 max_dev=float(ran["max_dev"].max()) if n else math.nan,
                                 outcome="ran" if len(ran) == len(grp) else grp[grp["outcome"] != "ran"]["outcome"].iloc[0],
                                 substeps=int(ran["substeps"].sum()) if n else -1))
        common.write_csv(os.path.join(out, "drift.csv"), pd.DataFrame(out_rows))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="build/intrudermd")
    ap.add_argument("--out", default="data/accuracy")
    ap.add_argument("--work", default="runs/accuracy/errors")
    ap.add_argument("--plan", default="full", choices=sorted(PLANS))
    ap.add_argument("--nice", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=1, help="seeds run at once, one thread each (the results do not change)")
    ap.add_argument("--log", default="", help="append progress lines to this file")
    ap.add_argument("--summarize", action="store_true", help="only rewrite errors.csv and drift.csv")
    a = ap.parse_args()
    plan = PLANS[a.plan]
    os.makedirs(os.path.join(a.out, "errors"), exist_ok=True)
    if not a.summarize:
        study = Study(a, plan)
        meta = dict(command=" ".join(sys.argv), plan_name=a.plan, plan=jsonable(plan), binary=a.bin,
                    version=subprocess.run([a.bin, "--version"], capture_output=True, text=True).stdout.strip(),
                    loadavg_start=common.loadavg(), nice=a.nice, threads=1, jobs=a.jobs)
        common.write_json(os.path.join(a.out, "errors_meta.json"), meta)
        t0 = time.monotonic()
        study.drift()
        summarize(a.out)
        for phi, force in plan["cases"]:
            study.case(phi, force)
            summarize(a.out)
        meta.update(loadavg_end=common.loadavg(), wall_s=round(time.monotonic() - t0, 1),
                    cpu_s=round(child_cpu(), 1))
        common.write_json(os.path.join(a.out, "errors_meta.json"), meta)
    summarize(a.out)


if __name__ == "__main__":
    main()
