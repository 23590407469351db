#!/usr/bin/env python3
"""The accuracy study's cost stage (`make accuracy-cost`, docs/design/accuracy.md): timings only.

A timing on a loaded machine measures the load, so this stage refuses to start when the 1-minute
load average is above --max-load (0.5) unless --force is given, and records the load at its
start and end. Every item is a timed `intrudermd run` from a prepared state (`--init`), and its
figure is run.json's production-loop cost (ns per particle-step, wall): the items of one group
run one after the other within a round (A B C ..., the order reversed every other round), for
--rounds rounds, and each item's figure is its median over the rounds.

Groups:
  paper   the paper's three scenes (data/scenes/paper_phi0{10,30,45}_k3.toml, their N), 1 and 2
          threads: integration.skin 0.15-0.5 (prune skin at its default), integration.prune_skin
          0-0.05 (skin at its default), integration.books 0 (the rest at the defaults);
  variant every (dt, guard) variant of the error stage on its own steady states (seed 0 of each
          (phi, F), the reduced box), one thread, so each variant's cost sits beside its error.
Writes cost.csv (one row per item: the medians, the spread, core-seconds per unit of simulated
time, the ratio to the default item timed in the same round with its range, the command) and
meta.json (per group: the command, the binary, the load at start and end, the wall, the wait
policy). --groups times some groups only; the others' rows and records are kept.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
from errors import Study, scene_sets  # noqa: E402
from plans import PLANS  # noqa: E402

EXIT_BUSY = 75  # the machine is busy: nothing was timed; run again when it is quiet

PAPER = {0.10: "paper_phi010_k3", 0.30: "paper_phi030_k3", 0.465: "paper_phi045_k3"}
DEFAULTS = dict(skin=0.3, prune_skin=0.025, books=1, dt=0.0005, guard=2)
SKINS = [0.15, 0.2, 0.3, 0.4, 0.5]
PRUNES = [0.0, 0.015, 0.025, 0.05]
# Simulated time per timed run: about a second of loop at one thread on a quiet machine.
PAPER_DURATION = {0.10: 2.0, 0.30: 0.5, 0.465: 0.5}
VARIANT_DURATION = 1.0
GROUPS = ["paper", "variant"]


def one_minute_load(path):
    with open(path) as fh:
        return float(fh.read().split()[0])


def refuse_if_busy(path, max_load, force):
    load = one_minute_load(path)
    if load > max_load and not force:
        print(f"accuracy-cost: the 1-minute load average is {load:.2f} ({path}), above {max_load}: "
              "timings on a busy machine measure the load, not the code. Stop the other work and "
              "run again, or pass --force to time anyway (the load is recorded in meta.json).",
              file=sys.stderr)
        sys.exit(EXIT_BUSY)
    return load


def paper_items(threads_list, phis):
    items = []
    for phi in phis:
        for th in threads_list:
            base = dict(group="paper", phi=phi, force=100.0, threads=th, **DEFAULTS)
            seen = set()
            for key, values in (("skin", SKINS), ("prune_skin", PRUNES), ("books", [0])):
                for v in values:
                    it = dict(base, **{key: v}, scanned=key)
                    tag = (it["skin"], it["prune_skin"], it["books"])
                    if tag in seen:
                        continue
                    seen.add(tag)
                    items.append(it)
    return items


def variant_items(plan):
    return [dict(group="variant", phi=phi, force=force, threads=1, skin=DEFAULTS["skin"],
                 prune_skin=DEFAULTS["prune_skin"], books=1, dt=dt, guard=g, scanned="dt_guard")
            for phi, force in plan["cases"]
            for dt in (plan["dts_large_force"] if force >= plan["large_force"] else plan["dts"])
            for g in plan["guards"]]


class Timer:
    def __init__(self, args, plan):
        self.args, self.plan = args, plan
        self.work = args.work
        self.scene_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "scenes")
        self.runners = {t: common.Runner(args.bin, threads=t) for t in (1, 2)}
        self.study = Study(argparse.Namespace(out=args.out, work=args.errors_work, bin=args.bin, nice=0, log="", jobs=1),
                           plan)

    def paper_state(self, phi):
        """A fluid state of the paper's scene: a short elastic preparation (5 units), made once."""
        d = os.path.join(self.work, f"state_{PAPER[phi]}")
        if not os.path.exists(os.path.join(d, "summary.json")):
            cmd = self.runners[1].command(d, ["preparation.duration=5", "run.duration=0.1", "run.steady_start=0",
                                              "output.field_radius=0"], cache=os.path.join(self.work, "prepared"))
            cmd.insert(cmd.index("run") + 1, os.path.join(self.scene_dir, PAPER[phi] + ".toml"))
            subprocess.run(cmd, env=self.runners[1].env, check=True, capture_output=True)
        return os.path.join(d, "seed_000_final.xyz")

    def command(self, it, out):
        r = self.runners[it["threads"]]
        sets = [f"integration.skin={it['skin']}", f"integration.prune_skin={it['prune_skin']}",
                f"integration.books={it['books']}"]
        if it["group"] == "paper":
            init = self.paper_state(it["phi"])
            sets += [f"run.duration={PAPER_DURATION[it['phi']]}", f"drive.force={it['force']}",
                     "run.steady_start=0", "output.field_radius=0"]
            cmd = r.command(out, sets, init=init)
            cmd.insert(cmd.index("run") + 1, os.path.join(self.scene_dir, PAPER[it["phi"]] + ".toml"))
            return cmd
        init = self.study.state(it["phi"], it["force"], 0)
        sets = scene_sets(self.plan, it["phi"], it["force"], it["dt"], it["guard"], VARIANT_DURATION, 0.0) + sets
        return r.command(out, sets + ["seeds.base=1000"], init=init)

    def time_once(self, it):
        out = os.path.join(self.work, "timed")
        cmd = self.command(it, out)
        p = subprocess.run(cmd, env=self.runners[it["threads"]].env, capture_output=True)
        if p.returncode == 4:  # the run stopped with its diagnosis (a fixed step too long here): no cost
            return None, 0, cmd
        if p.returncode != 0:
            raise subprocess.CalledProcessError(p.returncode, cmd, p.stdout, p.stderr)
        rec = common.read_run_json(out)
        n = int(pd.read_json(os.path.join(out, "summary.json"), typ="series")["grains"])
        # run.json's figure is core-ns (wall times threads) per particle-step; the grains and the
        # intruder (k = 3) are the particles.
        return rec["ns_per_particle_step_per_core"], n + 1, cmd


def default_of(it):
    """The item an item is compared with, round by round: the defaults in the same scene and
    threads (paper), the default (dt, guard) in the same case (variant)."""
    if it["group"] == "paper":
        return dict(it, **{k: DEFAULTS[k] for k in ("skin", "prune_skin", "books")})
    return dict(it, dt=DEFAULTS["dt"], guard=DEFAULTS["guard"])


def round_ratios(items, per_round):
    """Each item's time over its default's in the same round: (median, min, max) over the rounds
    where both ran, or None. A round's items run back to back, so a slow spell of the host that
    lasts a round scales both, and the ratio keeps what the medians of each lose to it."""
    key = lambda it: tuple(sorted((k, v) for k, v in it.items() if k != "scanned"))  # noqa: E731
    index = {key(it): i for i, it in enumerate(items)}
    out = []
    for it, rounds in zip(items, per_round):
        ref = index.get(key(default_of(it)))
        ratios = [] if ref is None else [x / y for x, y in zip(rounds, per_round[ref]) if x is not None and y is not None]
        out.append((statistics.median(ratios), min(ratios), max(ratios)) if ratios else None)
    return out


def keep_other_groups(out, groups, new_rows, timed):
    """cost.csv and meta.json with the groups just timed replaced and the others kept as they were.

    A group can be timed again on its own (the paper scan needs no error-stage states; the variants
    do), and a table whose rows came from different runs says so: meta.json holds one record per
    group, each with the command, binary and load of the run that timed it.
    """
    table_path, meta_path = os.path.join(out, "cost.csv"), os.path.join(out, "meta.json")
    kept = pd.DataFrame()
    if os.path.exists(table_path):
        old = pd.read_csv(table_path)
        kept = old[~old["group"].isin(groups)]
    meta = {}
    if os.path.exists(meta_path):
        with open(meta_path) as fh:
            meta = json.load(fh)
        # A meta.json of one run of every group (its command without --groups) is that run's record
        # for each of them.
        meta = meta["groups"] if "groups" in meta else {g: meta for g in GROUPS}
    for g in groups:
        meta[g] = timed
    table = pd.concat([kept, new_rows], ignore_index=True) if not kept.empty else new_rows
    order = {g: i for i, g in enumerate(GROUPS)}
    table = table.sort_values("group", key=lambda c: c.map(order), kind="stable").reset_index(drop=True)
    present = set(table["group"])
    return table, dict(groups={g: m for g, m in sorted(meta.items()) if g in present})


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="build/intrudermd")
    ap.add_argument("--out", default="data/accuracy")
    ap.add_argument("--work", default="runs/accuracy/cost")
    ap.add_argument("--errors-work", default="runs/accuracy/errors", help="the error stage's --work (its states)")
    ap.add_argument("--plan", default="full", choices=sorted(PLANS))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--max-load", type=float, default=0.5)
    ap.add_argument("--loadavg-file", default="/proc/loadavg")
    ap.add_argument("--force", action="store_true", help="time even on a busy machine")
    ap.add_argument("--groups", default=",".join(GROUPS),
                    help="the groups to time; cost.csv keeps the rows of the others from an earlier run")
    ap.add_argument("--phis", default="0.10,0.30,0.465", help="the paper scenes to time (of 0.10, 0.30, 0.465)")
    a = ap.parse_args()
    load0 = refuse_if_busy(a.loadavg_file, a.max_load, a.force)
    plan = PLANS[a.plan]
    os.makedirs(a.work, exist_ok=True)
    timer = Timer(a, plan)
    groups = a.groups.split(",")
    if not groups or any(g not in GROUPS for g in groups):
        ap.error(f"--groups {a.groups}: a comma-separated list of {', '.join(GROUPS)}")
    threads = [int(t) for t in a.threads.split(",")]
    phis = [p for p in PAPER if any(abs(p - float(x)) < 1e-9 for x in a.phis.split(","))]
    items = (paper_items(threads, phis) if "paper" in groups else []) + (variant_items(plan) if "variant" in groups else [])
    t0 = time.monotonic()
    start = common.loadavg()
    per_round = [[None] * a.rounds for _ in items]  # core-ns of each item in each round
    commands, particles = [""] * len(items), [0] * len(items)
    stopped = [False] * len(items)  # the variant's run stops (exit 4): it has no cost to time
    for r in range(a.rounds):
        order = list(range(len(items)))
        if r % 2:
            order.reverse()
        for i in order:
            if stopped[i]:
                continue
            ns, n, cmd = timer.time_once(items[i])
            commands[i] = " ".join(cmd)
            if ns is None:
                stopped[i] = True
                continue
            per_round[i][r] = ns
            particles[i] = n
        print(f"[accuracy-cost] round {r + 1}/{a.rounds} done ({time.monotonic() - t0:.0f} s, load "
              f"{common.loadavg().split()[0]})", file=sys.stderr, flush=True)
    rows = []
    nan = float("nan")
    for it, rounds, ratio, cmd, n, halted in zip(items, per_round, round_ratios(items, per_round), commands,
                                                  particles, stopped):
        if halted:
            rows.append(dict(it, particles=n, rounds=0, stopped=True, ns_per_particle_step=nan, ns_min=nan,
                             ns_max=nan, core_ns_per_particle_step=nan, core_s_per_time=nan, ratio_to_default=nan,
                             ratio_min=nan, ratio_max=nan, command=cmd))
            continue
        s = [x for x in rounds if x is not None]
        med = statistics.median(s)
        # Samples are core-ns; the wall figures divide by the threads.
        t = it["threads"]
        rows.append(dict(it, particles=n, rounds=len(s), stopped=False, ns_per_particle_step=med / t,
                         ns_min=min(s) / t, ns_max=max(s) / t, core_ns_per_particle_step=med,
                         core_s_per_time=med * 1e-9 * n / it["dt"],
                         ratio_to_default=ratio[0] if ratio else nan, ratio_min=ratio[1] if ratio else nan,
                         ratio_max=ratio[2] if ratio else nan, command=cmd))
    timed = dict(command=" ".join(sys.argv), binary=a.bin, rounds=a.rounds, max_load=a.max_load, forced=a.force,
                 version=subprocess.run([a.bin, "--version"], capture_output=True, text=True).stdout.strip(),
                 loadavg_start=start, loadavg_end=common.loadavg(), one_minute_load_checked=load0,
                 wall_s=round(time.monotonic() - t0, 1), nproc=os.cpu_count(),
                 wait_policy={t: r.env.get("OMP_WAIT_POLICY", "libgomp default") for t, r in timer.runners.items()})
    table, meta = keep_other_groups(a.out, groups, pd.DataFrame(rows), timed)
    common.write_csv(os.path.join(a.out, "cost.csv"), table)
    common.write_json(os.path.join(a.out, "meta.json"), meta)
    print(f"[accuracy-cost] {len(items)} items x {a.rounds} rounds in {timed['wall_s']} s -> {a.out}/cost.csv",
          file=sys.stderr)


if __name__ == "__main__":
    main()
