#!/usr/bin/env python3
"""The accuracy study's answer (`make accuracy`, last step; docs/design/accuracy.md): from
errors.csv, drift.csv and, where the cost stage has run, cost.csv, under --out:
  choice.csv / choice.md   per (phi, F) and target error on V_s (1%, 0.1%): the cheapest
                           (dt, guard) whose error is certified below the target, and at
                           F = 2500 the guard at dt = 0.0005 against a fixed smaller dt;
  accuracy.png (.gp, accuracy_*.dat)   the figure: one panel per measure and phi.
A variant's error on V_s is certified below e when its bound is: the upper end of its 95%
interval, |difference| + half-width, plus the reference's own error (the reference is the
smallest dt with the guard on), estimated to first order in dt from the next guarded dt dt_2 as
u(dt_2) dt_ref / (dt_2 - dt_ref), u(dt_2) that dt's upper end.
Cost: the cost stage's core-seconds per unit of simulated time where it has run ("measured"),
otherwise the deterministic work per unit time, base steps plus guard sub-steps ("steps").
"""
import argparse
import math
import os
import shutil
import subprocess
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

TARGETS = [0.01, 0.001]
DEFAULT = (0.0005, 2)
DEFAULT_DT = DEFAULT[0]


def error_upper(row):
    return abs(row["rel_difference"]) + row["ci_half_width"]


def with_costs(err, cost):
    """errors.csv's V_s rows with each variant's cost and its source."""
    v = err[err["measure"] == "V_s"].copy()
    v["upper"] = v.apply(error_upper, axis=1)
    v["cost"], v["cost_source"] = v["steps_per_time"], "steps"
    v["cost_low"], v["cost_high"] = math.nan, math.nan
    if cost is not None:
        cols = ["phi", "force", "dt", "guard", "core_s_per_time"]
        ranged = {"ratio_min", "ratio_max"} <= set(cost.columns)
        c = cost[cost["group"] == "variant"][cols + (["ratio_min", "ratio_max"] if ranged else [])]
        v = v.merge(c, on=["phi", "force", "dt", "guard"], how="left")
        has = v["core_s_per_time"].notna()
        v.loc[has, "cost"], v.loc[has, "cost_source"] = v.loc[has, "core_s_per_time"], "measured"
        if ranged:
            # The range of the cost per unit time over the default's (dt 0.0005, guard 2) in the
            # same rounds: the per-step ratios, times the steps per unit time.
            v["cost_low"] = v["ratio_min"] * DEFAULT_DT / v["dt"]
            v["cost_high"] = v["ratio_max"] * DEFAULT_DT / v["dt"]
    # The reference's own error, first order in dt, from the next guarded dt, is added to every
    # variant's bound: |error(x)| <= |x - r| + |error(r)|.
    v["reference_error"] = math.nan
    for (phi, f), grp in v.groupby(["phi", "force"]):
        ref = grp[grp["is_reference"]]
        if not len(ref):
            continue
        nxt = grp[(grp["guard"] == ref["guard"].iloc[0]) & (grp["dt"] > ref["dt"].iloc[0])].sort_values("dt")
        if len(nxt):
            d_ref, d2 = ref["dt"].iloc[0], nxt["dt"].iloc[0]
            v.loc[grp.index, "reference_error"] = nxt["upper"].iloc[0] * d_ref / (d2 - d_ref)
    v["upper"] = v["upper"] + v["reference_error"]
    return v


def unresolved_runner_up(best, nxt):
    """A note where the cheapest certified variant's cost is not told apart from the next one's:
    their in-round cost ranges (relative to the default) overlap."""
    if nxt is None or any(math.isnan(x) for x in (best["cost_high"], nxt["cost_low"])):
        return ""
    if best["cost_high"] < nxt["cost_low"]:
        return ""
    return (f"cost not resolved against dt {nxt['dt']:g}, guard {int(nxt['guard'])} ({nxt['cost']:.3g}): "
            "their rounds' ranges overlap")


def choose(v):
    rows = []
    for (phi, f), grp in v.groupby(["phi", "force"]):
        usable = grp[(grp["outcome"] == "ran") & grp["upper"].notna()]
        for e in TARGETS:
            # Equal costs (a guard that never sub-steps): the guarded variant, the safe one.
            ok = usable[usable["upper"] <= e].sort_values(["cost", "guard"], ascending=[True, False])
            if len(ok):
                b = ok.iloc[0]
                rows.append(dict(phi=phi, force=f, target=e, dt=b["dt"], guard=int(b["guard"]), upper=b["upper"],
                                 cost=b["cost"], cost_source=b["cost_source"], seeds=int(b["seeds"]),
                                 note=unresolved_runner_up(b, ok.iloc[1] if len(ok) > 1 else None)))
            else:
                best = usable.sort_values("upper").iloc[0] if len(usable) else None
                rows.append(dict(phi=phi, force=f, target=e, dt=math.nan, guard=-1,
                                 upper=best["upper"] if best is not None else math.nan, cost=math.nan,
                                 cost_source="", seeds=int(best["seeds"]) if best is not None else 0,
                                 note="no variant certified at this seed count (upper = the smallest bound)"))
    return pd.DataFrame(rows)


def large_force_answer(v):
    """At F = 2500: the guard at dt 0.0005 against each fixed smaller dt without the guard."""
    rows = []
    for phi, grp in v[v["force"] == v["force"].max()].groupby("phi"):
        g = grp.set_index(["dt", "guard"])
        if DEFAULT not in g.index:
            continue
        d = g.loc[DEFAULT]
        for (dt, guard), r in g.iterrows():
            if guard != 0 or dt >= DEFAULT[0]:
                continue
            rows.append(dict(phi=phi, force=grp["force"].iloc[0], guarded_dt=DEFAULT[0], guarded_upper=d["upper"],
                             guarded_cost=d["cost"], fixed_dt=dt, fixed_outcome=r["outcome"], fixed_upper=r["upper"],
                             fixed_cost=r["cost"] if r["outcome"] == "ran" else math.nan,
                             cost_ratio_fixed_over_guarded=r["cost"] / d["cost"] if r["outcome"] == "ran" else math.nan,
                             cost_source=d["cost_source"]))
    return pd.DataFrame(rows)


def fmt(x, pct=False):
    if isinstance(x, float) and math.isnan(x):
        return "-"
    return f"{100 * x:.2g}%" if pct else f"{x:.3g}"


def write_markdown(out, choice, large, err, drift):
    lines = ["# Cheapest (dt, guard) for a target error on V_s (tools/accuracy/table.py)", "",
             "Reduced box 30 x 15 x 15, k = 3; errors from errors.csv (paired seeds against the smallest dt "
             "with the guard on), cost per unit of simulated time (`measured`: core-seconds, cost.csv; "
             "`steps`: base steps plus guard sub-steps, the load-free proxy). upper: the bound on |error|: "
             "the 95% upper end of the paired difference plus the reference's own first-order error.", "",
             "| phi | F | target | dt | guard | upper | cost | source | seeds | note |", "|---|---|---|---|---|---|---|---|---|---|"]
    for _, r in choice.iterrows():
        lines.append(f"| {r['phi']:g} | {r['force']:g} | {fmt(r['target'], True)} | {fmt(r['dt'])} | "
                     f"{r['guard'] if r['guard'] >= 0 else '-'} | {fmt(r['upper'], True)} | {fmt(r['cost'])} | "
                     f"{r['cost_source']} | {r['seeds']} | {r['note']} |")
    lines += ["", "## F = 2500: the guard at dt = 0.0005 against a fixed smaller dt (guard 0)", "",
              "| phi | guarded upper | guarded cost | fixed dt | outcome | fixed upper | fixed cost | fixed / guarded cost |",
              "|---|---|---|---|---|---|---|---|"]
    for _, r in large.iterrows():
        lines.append(f"| {r['phi']:g} | {fmt(r['guarded_upper'], True)} | {fmt(r['guarded_cost'])} | {r['fixed_dt']:g} | "
                     f"{r['fixed_outcome']} | {fmt(r['fixed_upper'], True)} | {fmt(r['fixed_cost'])} | "
                     f"{fmt(r['cost_ratio_fixed_over_guarded'])} |")
    lines += ["", "## Every paired difference (errors.csv)", "",
              "pairing: the correlation of variant and reference over the seeds, and the half-width the same "
              "seeds would give unpaired.", "",
              "| phi | F | dt | guard | measure | seeds | difference | 95% half-width | resolved | bound | "
              "correlation | unpaired half-width | sub-steps/step | outcome |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for _, r in err.iterrows():
        lines.append(f"| {r['phi']:g} | {r['force']:g} | {r['dt']:g} | {r['guard']} | {r['measure']} | {r['seeds']} | "
                     f"{fmt(r['rel_difference'], True)} | {fmt(r['ci_half_width'], True)} | "
                     f"{'yes' if r['resolved'] else 'no'} | {fmt(r['bound'], True)} | {fmt(r['pair_correlation'])} | "
                     f"{fmt(r['unpaired_half_width'], True)} | {fmt(r['substeps_per_step'])} | "
                     f"{r['outcome']} |")
    if drift is not None:
        lines += ["", "## Elastic energy drift (drift.csv): |dE/dt| per particle", "",
                  "| phi | dt | guard | seeds | drift | 95% half-width | max abs(E - E0)/N | outcome |",
                  "|---|---|---|---|---|---|---|---|"]
        for _, r in drift.iterrows():
            lines.append(f"| {r['phi']:g} | {r['dt']:g} | {r['guard']} | {r['seeds']} | {fmt(r['abs_drift'])} | "
                         f"{fmt(r['ci_half_width'])} | {fmt(r['max_dev'])} | {r['outcome']} |")
    common.write_atomically(os.path.join(out, "choice.md"), "\n".join(lines) + "\n")


def write_blocks(path, blocks):
    """One gnuplot data block per line of a panel: dt (shifted a little per line, so the bars do not
    overlap), y, y's half-width, the default's flag, resolved (1) or only a bound (0)."""
    with open(path + ".tmp", "w") as fh:
        for j, (_, rows) in enumerate(blocks):
            for dt, y, hw, default, resolved in rows:
                fh.write(f"{dt * (1 + 0.05 * (j - len(blocks) / 2)):.6g} {y:.6g} {hw:.6g} {int(default)} "
                         f"{int(resolved)}\n")
            fh.write("\n\n")
    os.replace(path + ".tmp", path)


def panel_blocks(frame, ycol, hwcol, scale):
    blocks = []
    for (f, g), grp in frame.sort_values("dt").groupby(["force", "guard"]):
        ran = grp[grp["outcome"] == "ran"]
        if not len(ran):
            continue
        rows = [(r["dt"], scale * r[ycol], scale * (r[hwcol] if hwcol else 0.0), (r["dt"], r["guard"]) == DEFAULT,
                 bool(r["resolved"]) if "resolved" in r else True) for _, r in ran.iterrows()]
        blocks.append((f"F = {f:g}, guard {g}", rows))
    return blocks


def plot(out, err, v, drift):
    if not shutil.which("gnuplot"):
        print("[accuracy] gnuplot not found: no figure (apt-get install gnuplot-nox)", file=sys.stderr)
        return
    phis = sorted(err["phi"].unique())
    gp = [f"set terminal pngcairo size {460 * len(phis)},{330 * 4} font ',9'",
          f"set output '{os.path.join(out, 'accuracy.png')}'",
          f"set multiplot layout 4,{len(phis)} title \"IntruderMD accuracy study: paired seeds, 95% intervals\\n"
          "filled point: resolved; bar alone: a bound; open square: the default dt = 0.0005, guard 2\"",
          "set logscale x", "set xrange [0.0001:0.0013]",
          "set xtics ('1.25' 0.000125, '2.5' 0.00025, '5' 0.0005, '10' 0.001)",
          "set xlabel 'dt (10^{-4})'", "set key top left font ',8' spacing 0.9", "set grid ytics"]
    c = None
    cost_label = "cost relative to the default ({})"
    panels = []
    for m, label in (("V_s", "V_s error (%)"), ("T_s", "T_s error (%)")):
        for phi in phis:
            panels.append((f"{m}_phi{phi:g}", f"{m} against the smallest dt, phi = {phi:g}", label,
                           panel_blocks(err[(err["measure"] == m) & (err["phi"] == phi)], "rel_difference",
                                        "ci_half_width", 100.0), "yerrorlines"))
    for phi in phis:
        cv = v[v["phi"] == phi].copy()
        src = ", ".join(sorted(cv["cost_source"].unique()))
        for f, grp in cv.groupby("force"):
            d = grp[(grp["dt"] == DEFAULT[0]) & (grp["guard"] == DEFAULT[1])]["cost"]
            cv.loc[grp.index, "rel_cost"] = grp["cost"] / (d.iloc[0] if len(d) else math.nan)
        panels.append((f"cost_phi{phi:g}", f"cost per unit time, phi = {phi:g}", cost_label.format(src),
                       panel_blocks(cv, "rel_cost", None, 1.0), "linespoints"))
    for name, title, ylabel, blocks, style in panels:
        path = os.path.join(out, f"accuracy_{name}.dat")
        write_blocks(path, blocks)
        gp += [f"set title '{title}'", f"set ylabel '{ylabel}'", "unset logscale y"]
        if name.startswith("cost"):
            gp.append("set logscale y")
        if not blocks:
            gp += ["set label 1 'no data yet' at graph 0.4, 0.5", "plot 2 notitle lc rgb 'white'", "unset label 1"]
            continue
        parts = []
        for j, (t, _) in enumerate(blocks):
            if style == "yerrorlines":
                # The interval always; a filled point only where the difference is resolved (else
                # the bar is the bound).
                parts += [f"'{path}' index {j} u 1:2:3 w yerrorbars ps 0 lc {j + 1} notitle",
                          f"'{path}' index {j} u 1:2 w lines lc {j + 1} title '{t}'",
                          f"'{path}' index {j} u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc {j + 1} notitle"]
            else:
                parts.append(f"'{path}' index {j} u 1:2 w {style} pt {j % 7 + 1} lc {j + 1} title '{t}'")
        parts.append(f"'{path}' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle")
        gp.append("plot " + ", \\\n     ".join(parts))
    if drift is not None and len(drift):
        path = os.path.join(out, "accuracy_drift.dat")
        blocks = []
        for (phi, g), grp in drift.sort_values("dt").groupby(["phi", "guard"]):
            ran = grp[grp["outcome"] == "ran"]
            blocks.append((f"phi {phi:g}, guard {g}", [(r["dt"], r["abs_drift"], r["ci_half_width"]
                                                         if not math.isnan(r["ci_half_width"]) else 0.0,
                                                         (r["dt"], r["guard"]) == DEFAULT, True)
                                                        for _, r in ran.iterrows()]))
        write_blocks(path, blocks)
        gp += ["set title 'elastic energy drift (mu = 0, xi = 0, F = 0)'", "set ylabel '|dE/dt| per particle'",
               "set logscale y", "set format y '%.0e'",
               "plot " + ", \\\n     ".join(
                   [f"'{path}' index {j} u 1:2 w linespoints pt {j % 7 + 1} lc {j + 1} title '{t}'"
                    for j, (t, _) in enumerate(blocks)]
                   + [f"'{path}' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle"])]
    gp.append("unset multiplot")
    script = os.path.join(out, "accuracy.gp")
    common.write_atomically(script, "\n".join(gp) + "\n")
    subprocess.run(["gnuplot", script], check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="data/accuracy")
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args()
    err = pd.read_csv(os.path.join(a.out, "errors.csv"))
    cost_path = os.path.join(a.out, "cost.csv")
    cost = pd.read_csv(cost_path) if os.path.exists(cost_path) else None
    drift_path = os.path.join(a.out, "drift.csv")
    drift = pd.read_csv(drift_path) if os.path.exists(drift_path) else None
    v = with_costs(err, cost)
    choice = choose(v)
    large = large_force_answer(v)
    common.write_csv(os.path.join(a.out, "choice.csv"), choice)
    common.write_csv(os.path.join(a.out, "large_force.csv"), large)
    write_markdown(a.out, choice, large, err, drift)
    if not a.no_plot:
        plot(a.out, err, v, drift)


if __name__ == "__main__":
    main()
