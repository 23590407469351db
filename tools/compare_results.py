#!/usr/bin/env python3
"""Two analyses side by side (analysis.json of `intrudermd analyze`, e.g. the reduced set's
data/results/analysis.json and the two-hour set's data/results/quick/analysis.json): the V_s(F)
fits of every (phi, k) group, the creep bracket, the 1/mu_m divergence and T_s(xi), as a Markdown
table, a row per (phi, k, box), since the two sets may have run a curve in different boxes.

Usage: tools/compare_results.py A.json B.json [--names A B]"""
import argparse, json, sys


def est(e, digits=3):
    """value [ci low, ci high] of an analysis estimate, or '-'."""
    if not e or e.get("value") is None:
        return "-"
    v, ci = e["value"], e.get("ci") or [None, None]
    if ci[0] is None and ci[1] is None:
        return f"{v:.{digits}g}"
    lo, hi = (f"{c:.{digits}g}" if c is not None else "inf" for c in ci)  # null: unbounded
    return f"{v:.{digits}g} [{lo}, {hi}]"


def box(b):
    return " x ".join(f"{x:g}" for x in b)


def groups(a):
    return {(round(g["phi"], 3), g["k"], g.get("xi", 1), tuple(g["box"])): g for g in a.get("groups", [])}


def describe(g):
    if g is None:
        return "-"
    c = g.get("critical", {})
    if c.get("creep"):
        top = c.get("F_moving")
        return f"creep: {c.get('F_stuck'):g} < F_c <= " + (f"{top:g}" if top is not None else "(above the data)")
    f = g.get("crossover_free", {})
    if not f.get("ok"):
        mob = g.get("mobility", {})
        return "mu_m " + est(mob.get("mu")) if mob.get("found") else "-"
    x = g.get("crossover_fixed_exponents", {})
    fixed = f"; V_cross {est(x.get('V_cross'))} (a1 = 1, a2 = 1/2)" if x.get("ok") else ""
    return f"{g['forces']} forces: a1 " + est(f["small_exponent"]) + ", a2 " + est(f["large_exponent"]) + fixed


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--names", nargs=2, default=["A", "B"])
    o = ap.parse_args()
    try:
        A, B = json.load(open(o.a)), json.load(open(o.b))
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"compare_results.py: {e}")
    na, nb = o.names
    ga, gb = groups(A), groups(B)
    print(f"| phi | k | box | {na} | {nb} |")
    print("|---|---|---|---|---|")
    for key in sorted(set(ga) | set(gb)):
        print(f"| {key[0]:g} | {key[1]:g} | {box(key[3])} | {describe(ga.get(key))} | {describe(gb.get(key))} |")
    print()
    print(f"| divergence 1/mu_m (k, box, phi_J) | {na}: phi_J, gamma | {nb}: phi_J, gamma |")
    print("|---|---|---|")
    def div(a):
        return {(d["k"], tuple(d["box"]), d["phi_J_fixed"]): d for d in a.get("divergence", [])}
    da, db = div(A), div(B)
    for key in sorted(set(da) | set(db)):
        cell = []
        for d in (da.get(key), db.get(key)):
            cell.append(f"{est(d['phi_J'])}, {est(d['gamma'])} ({d['points']} phi)" if d else "-")
        print(f"| k {key[0]:g}, {box(key[1])}, {'fixed' if key[2] else 'free'} | {cell[0]} | {cell[1]} |")
    print()
    print(f"| T_s = A xi^beta (phi, box) | {na}: beta (scatter-scaled) | {nb}: beta |")
    print("|---|---|---|")
    ta = {(round(t["phi"], 3), tuple(t["box"])): t for t in A.get("temperature", [])}
    tb = {(round(t["phi"], 3), tuple(t["box"])): t for t in B.get("temperature", [])}
    for key in sorted(set(ta) | set(tb)):
        cell = [est(t.get("beta_scaled")) if t else "-" for t in (ta.get(key), tb.get(key))]
        print(f"| {key[0]:g}, {box(key[1])} | {cell[0]} | {cell[1]} |")


if __name__ == "__main__":
    main()
