#!/usr/bin/env python3
"""Accuracy against cost (issue 5): the dt x skin grid in data/accuracy/grid_issue5/, replaced by
`make accuracy` (tools/accuracy/, docs/design/accuracy.md); kept to reproduce that grid.

Runs `intrudermd run` over a grid of time steps and Verlet skins and measures, per grid point,
the cost (wall seconds per unit simulated time, ns per particle-step) against four errors:
  1. energy drift per unit time of an elastic scene (mu = 0, xi = 0, F = 0), phi = 0.30, 0.45;
  2. the heated steady-state grain temperature T_s (no intruder) against its dt -> 0 limit;
  3. V_s at a Stokes and an F^(1/2) force against a small-dt reference with common noise
     (same start, same seeds, kicks at the same times: n_kick = 0.1/dt), the systematic error
     (mean paired difference) kept apart from its statistical error (s.e. of the differences);
  4. the statistical error of V_s against seeds x averaging time, phi = 0.10, 0.30, 0.45.
Writes grid.csv/.md, stat_error.csv/.md, meta.json and accuracy.png (gnuplot) to --out.
Pure standard library (no numpy), so it runs wherever the code builds.
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

DTS = [0.00025, 0.0005, 0.001, 0.002]
REF_DT = 0.000125
SKINS = [0.15, 0.3, 0.5]
KICK_INTERVAL = 0.1  # dt_k: the kicks sit at the same times at every dt


def n_kick(dt):
    return int(round(KICK_INTERVAL / dt))


# Reduced boxes (issue 5: "where the error does not depend on size"). Energy drift and T_s are
# intensive (per particle, bulk): any box a few cut-offs wide gives them. V_s itself depends on
# the box (the wake wraps round), but its dt error at a fixed box is what is measured here.
FAMILIES = {
    "elastic": dict(box="[16,10,10]", k=3, mu=0.0, xi=0.0, force=0.0, phis=[0.30, 0.45], seeds=2,
                    duration=10.0, steady=0.0, series=0.1, prep=10.0),
    "heated": dict(box="[12,12,12]", k=0, mu=0.1, xi=1.0, force=0.0, phis=[0.30, 0.45], seeds=2,
                   duration=30.0, steady=10.0, series=0.5, prep=10.0),
    "drag": dict(box="[24,12,12]", k=3, mu=0.1, xi=1.0, forces=[10.0, 1000.0], phis=[0.30],
                 seeds=6, duration=30.0, steady=10.0, series=0.5, prep=10.0),
}
# (4): the protocol's own start, one dt; F chosen where each phi has a clear drift (0.45 creeps
# below F ~ 50).
STAT = dict(box="[24,12,12]", k=3, mu=0.1, xi=1.0, dt=0.0005, skin=0.3, seeds=6, duration=80.0,
            steady=20.0, series=0.1, prep=20.0, points=[(0.10, 20.0), (0.30, 20.0), (0.45, 100.0)])
PAPER_N = {0.10: 12007, 0.30: 36070, 0.45: 55960}  # the paper's k = 3 counts (box 70 x 30 x 30)


class Runner:
    def __init__(self, binary, work, jobs, nice):
        self.binary, self.work, self.jobs, self.nice = binary, work, jobs, nice
        self.env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS="1")

    def run(self, name, sets, seeds=1, init=None, cache="none"):
        out = os.path.join(self.work, name)
        cmd = (["nice", "-n", str(self.nice)] if self.nice else []) + [
            self.binary, "run", "--quiet", "--threads", "1", "--jobs", "1", "--seeds", str(seeds),
            "--out", out, "--force", "--cache", cache]
        for s in sets:
            cmd += ["--set", s]
        if init:
            cmd += ["--init", init]
        load0 = os.getloadavg()[0]
        t0 = time.time()
        p = subprocess.run(cmd, env=self.env, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}\nfailed ({p.returncode}):\n{p.stderr}")
        return dict(dir=out, wall=time.time() - t0, load=0.5 * (load0 + os.getloadavg()[0]))


def scene_sets(fam, phi, dt, skin, force=None):
    f = FAMILIES[fam] if isinstance(fam, str) else fam
    return [f"box.lengths={f['box']}", f"grains.phi={phi}", f"intruder.k={f['k']}",
            f"drive.mu={f['mu']}", f"drive.xi={f['xi']}",
            f"drive.force={f.get('force', 0.0) if force is None else force}",
            f"drive.n_kick={n_kick(dt)}", f"integration.dt={dt}", f"integration.skin={skin}",
            f"preparation.duration={f['prep']}", "preparation.initial_speed=1.5",
            f"run.duration={f['duration']}", f"run.steady_start={f['steady']}",
            f"output.series_interval={f['series']}", "output.field_radius=0", "seeds.base=1"]


def read_csv(path):
    with open(path) as fh:
        rows = [l for l in fh if not l.startswith("#")]
    return list(csv.DictReader(rows))


def prepare_states(runner, fam, phi):
    """One t = 0 state per seed, made once (dt = 0.0005, skin 0.3) and used at every grid point,
    so the grid points differ only in dt and skin."""
    f = FAMILIES[fam]
    cache = os.path.join(runner.work, f"cache_{fam}_{phi}")
    shutil.rmtree(cache, ignore_errors=True)
    sets = scene_sets(fam, phi, 0.0005, 0.3) + ["run.duration=0.1", "run.steady_start=0"]
    r = runner.run(f"prep_{fam}_{phi}", sets, seeds=f["seeds"], cache=cache)
    by_seed = {}
    for name in os.listdir(cache):
        with open(os.path.join(cache, name)) as fh:
            fh.readline()
            m = re.search(r" seed=(\d+) ", fh.readline())
        by_seed[m.group(1)] = os.path.join(cache, name)
    return [by_seed[row["seed"]] for row in read_csv(os.path.join(r["dir"], "seeds.csv"))]


def linfit(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    b = sum((a - mx) * (c - my) for a, c in zip(x, y)) / sxx
    return my - b * mx, b


def quadfit(x, y):
    """Least squares y = a + b x + c x^2 (normal equations, 3 x 3)."""
    s = [sum(v ** k for v in x) for k in range(5)]
    t = [sum(w * v ** k for v, w in zip(x, y)) for k in range(3)]
    A = [[s[i + j] for j in range(3)] + [t[i]] for i in range(3)]
    for i in range(3):
        for r in range(i + 1, 3):
            q = A[r][i] / A[i][i]
            A[r] = [a - q * b for a, b in zip(A[r], A[i])]
    c = [0.0] * 3
    for i in (2, 1, 0):
        c[i] = (A[i][3] - sum(A[i][j] * c[j] for j in range(i + 1, 3))) / A[i][i]
    return c


def mean_se(v):
    n = len(v)
    m = sum(v) / n
    se = math.sqrt(sum((a - m) ** 2 for a in v) / (n - 1) / n) if n > 1 else float("nan")
    return m, se


def seed_files(d):
    return sorted(os.path.join(d, f) for f in os.listdir(d) if re.fullmatch(r"seed_\d{3}\.csv", f))


def cost_of(d, particles):
    """Wall per seed per unit time and ns per particle-step from the run's seeds.csv."""
    scene = open(os.path.join(d, "scene.toml")).read()
    duration = float(re.search(r"^duration = ([0-9.e+-]+)", scene.split("[run]")[1], re.M).group(1))
    dt = float(re.search(r"^dt = ([0-9.e+-]+)", scene.split("[integration]")[1], re.M).group(1))
    walls = [float(r["wall_s"]) for r in read_csv(os.path.join(d, "seeds.csv"))]
    w = sum(walls) / len(walls)
    return w / duration, 1e9 * w / (duration / dt * particles)


def particles_of(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    return s["grains"] + (1 if s["intruder_k"] > 0 else 0), s["grains"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="build/intrudermd")
    ap.add_argument("--out", default="data/accuracy/grid_issue5")
    ap.add_argument("--work", default="runs/accuracy_grid")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--nice", type=int, default=10)
    ap.add_argument("--replot", action="store_true",
                    help="only rewrite grid.md, stat_error.md and the plot from the CSVs in --out")
    ap.add_argument("--scale", type=float, default=1.0,
                    help="multiply every duration (a smoke test of the script: --scale 0.05)")
    a = ap.parse_args()
    if a.replot:
        def typed(r):
            out = {}
            for k, v in r.items():
                try:
                    out[k] = int(v) if k in ("pareto", "particles", "seeds", "particles_reduced") else float(v)
                except ValueError:
                    out[k] = v
            return out
        grid = [typed(r) for r in read_csv(os.path.join(a.out, "grid.csv"))]
        stat = [typed(r) for r in read_csv(os.path.join(a.out, "stat_error.csv"))]
        write_markdown(a.out, grid, stat)
        plot(a.out)
        return
    if a.scale != 1.0:
        for f in list(FAMILIES.values()) + [STAT]:
            for key in ("duration", "steady", "prep"):
                f[key] *= a.scale
            f["seeds"] = min(f["seeds"], 3)
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.work, exist_ok=True)
    runner = Runner(os.path.abspath(a.bin), a.work, a.jobs, a.nice)
    t_start = time.time()
    uptime0 = open("/proc/loadavg").read().strip()

    # Prepared states, in parallel.
    prep_keys = [(fam, phi) for fam in FAMILIES for phi in FAMILIES[fam]["phis"]]
    with ThreadPoolExecutor(a.jobs) as ex:
        states = dict(zip(prep_keys, ex.map(lambda k: prepare_states(runner, *k), prep_keys)))

    # The grid: every (family, phi, force, dt, skin, seed) one invocation; longest first.
    tasks = []
    for fam, f in FAMILIES.items():
        for phi in f["phis"]:
            for force in f.get("forces", [f.get("force", 0.0)]):
                for dt in ([REF_DT] if fam == "drag" else []) + DTS:
                    for skin in ([0.3] if dt == REF_DT else SKINS):
                        for i, init in enumerate(states[(fam, phi)]):
                            name = f"{fam}_phi{phi}_F{force:g}_dt{dt:g}_skin{skin}_s{i}"
                            sets = scene_sets(fam, phi, dt, skin, force)
                            sets[-1] = f"seeds.base={101 + i}"  # seed i's noise: the same at every dt
                            cost = f["duration"] / dt * f["seeds"]
                            tasks.append((cost, name, sets, init, (fam, phi, force, dt, skin, i)))
    for phi, force in STAT["points"]:
        sets = scene_sets(STAT, phi, STAT["dt"], STAT["skin"], force)
        tasks.append((1e12, f"stat_phi{phi}", sets, None, ("stat", phi, force)))
    tasks.sort(key=lambda t: -t[0])

    def go(t):
        _, name, sets, init, key = t
        seeds = STAT["seeds"] if key[0] == "stat" else 1
        cache = os.path.join(a.work, "cache_stat") if key[0] == "stat" else "none"
        r = runner.run(name, sets, seeds=seeds, init=init, cache=cache)
        print(f"[accuracy] {name}: {r['wall']:.1f} s (load {r['load']:.2f})", file=sys.stderr, flush=True)
        return key, r

    with ThreadPoolExecutor(a.jobs) as ex:
        results = dict(ex.map(go, tasks))

    grid = []
    # 1. Elastic energy drift: slope of E(t) per particle, |.| averaged over seeds.
    for phi in FAMILIES["elastic"]["phis"]:
        for dt in DTS:
            for skin in SKINS:
                drifts, costs, loads, maxdev = [], [], [], []
                for i in range(FAMILIES["elastic"]["seeds"]):
                    r = results[("elastic", phi, 0.0, dt, skin, i)]
                    n, _ = particles_of(r["dir"])
                    rows = read_csv(seed_files(r["dir"])[0])
                    t = [float(x["t"]) for x in rows]
                    e = [float(x["E_total"]) / n for x in rows]
                    drifts.append(abs(linfit(t, e)[1]))
                    maxdev.append(max(abs(v - e[0]) for v in e))
                    costs.append(cost_of(r["dir"], n))
                    loads.append(r["load"])
                m, se = mean_se(drifts)
                grid.append(dict(measure=f"energy_drift_phi{phi}", dt=dt, skin=skin, error=m, error_se=se,
                                 systematic=m, extra=f"max abs(E-E0)/N = {max(maxdev):.3g}", wall_per_time=mean_se([c[0] for c in costs])[0],
                                 ns_per_particle_step=mean_se([c[1] for c in costs])[0], load=max(loads), particles=n))
    # 2. T_s against its dt -> 0 extrapolation (a + b dt + c dt^2 over the four dts, per seed).
    for phi in FAMILIES["heated"]["phis"]:
        for skin in SKINS:
            per_seed = []
            for i in range(FAMILIES["heated"]["seeds"]):
                ts = [float(read_csv(os.path.join(results[("heated", phi, 0.0, dt, skin, i)]["dir"], "seeds.csv"))[0]["T_s"]) for dt in DTS]
                per_seed.append((ts, quadfit(DTS, ts)[0], linfit(DTS[:3], ts[:3])[0]))
            T0 = sum(p[1] for p in per_seed) / len(per_seed)
            T0_lin = sum(p[2] for p in per_seed) / len(per_seed)
            for k, dt in enumerate(DTS):
                rel = [(p[0][k] - p[1]) / p[1] for p in per_seed]
                m, se = mean_se(rel)
                r = results[("heated", phi, 0.0, dt, skin, 0)]
                n, _ = particles_of(r["dir"])
                c = [cost_of(results[("heated", phi, 0.0, dt, skin, i)]["dir"], n) for i in range(FAMILIES["heated"]["seeds"])]
                grid.append(dict(measure=f"T_s_phi{phi}", dt=dt, skin=skin, error=abs(m), error_se=se, systematic=m,
                                 extra=f"T0={T0:.5f} (linear, 3 smallest dt: {T0_lin:.5f})",
                                 wall_per_time=sum(x[0] for x in c) / len(c), ns_per_particle_step=sum(x[1] for x in c) / len(c),
                                 load=r["load"], particles=n))
    # 3. V_s against the reference dt, paired by seed (common noise).
    fd = FAMILIES["drag"]
    for phi in fd["phis"]:
        for force in fd["forces"]:
            ref = [float(read_csv(os.path.join(results[("drag", phi, force, REF_DT, 0.3, i)]["dir"], "seeds.csv"))[0]["V_s"]) for i in range(fd["seeds"])]
            vref, vref_se = mean_se(ref)
            for dt in DTS:
                for skin in SKINS:
                    rs = [results[("drag", phi, force, dt, skin, i)] for i in range(fd["seeds"])]
                    v = [float(read_csv(os.path.join(r["dir"], "seeds.csv"))[0]["V_s"]) for r in rs]
                    m, se = mean_se([(x - y) / vref for x, y in zip(v, ref)])
                    n, _ = particles_of(rs[0]["dir"])
                    c = [cost_of(r["dir"], n) for r in rs]
                    sub = [json.load(open(os.path.join(r["dir"], "run.json")))["guard_substeps"] for r in rs]
                    grid.append(dict(measure=f"V_s_F{force:g}_phi{phi}", dt=dt, skin=skin, error=abs(m), error_se=se,
                                     systematic=m, extra=f"V_ref={vref:.4f}+-{vref_se:.4f}; V={mean_se(v)[0]:.4f}; guard substeps/seed={sum(sub)/len(sub):.0f}",
                                     wall_per_time=sum(x[0] for x in c) / len(c), ns_per_particle_step=sum(x[1] for x in c) / len(c),
                                     load=max(r["load"] for r in rs), particles=n))
    # Pareto front per measure: no other point both cheaper (per unit time) and more accurate.
    for g in grid:
        same = [h for h in grid if h["measure"] == g["measure"]]
        g["pareto"] = int(not any(h is not g and h["wall_per_time"] <= g["wall_per_time"] and h["error"] <= g["error"]
                                  and (h["wall_per_time"] < g["wall_per_time"] or h["error"] < g["error"]) for h in same))
    keys = ["measure", "dt", "skin", "error", "error_se", "systematic", "wall_per_time", "ns_per_particle_step",
            "particles", "load", "pareto", "extra"]
    with open(os.path.join(a.out, "grid.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        for g in grid:
            w.writerow({k: (f"{g[k]:.6g}" if isinstance(g[k], float) else g[k]) for k in keys})

    # 4. Statistical error of V_s: K = T x var(mean over a window of length T) per seed, from
    # block means (plateau over block lengths), and the seed-to-seed scatter as a check.
    stat = []
    for phi, force in STAT["points"]:
        r = results[("stat", phi, force)]
        n, ngrains = particles_of(r["dir"])
        series = []
        for f in seed_files(r["dir"]):
            rows = read_csv(f)
            series.append([float(x["V_x"]) for x in rows if float(x["t"]) >= STAT["steady"] - 1e-9])
        vs = [sum(s) / len(s) for s in series]
        vmean, vse = mean_se(vs)
        window = STAT["duration"] - STAT["steady"]
        Ks = {}
        for b in (1.0, 2.0, 5.0, 10.0, 20.0):
            nb = int(round(b / STAT["series"]))
            means = [sum(s[j:j + nb]) / nb for s in series for j in range(0, len(s) - nb + 1, nb)]
            if len(means) < 3 * len(series):  # too few blocks per seed for a variance
                continue
            mm = sum(means) / len(means)
            Ks[b] = b * sum((x - mm) ** 2 for x in means) / (len(means) - 1)
        K_seeds = window * (vse ** 2 * len(vs))  # T x (seed-to-seed variance of V_s)
        # The plateau (block length >> correlation time); a short smoke run may have no block.
        K = max((v for b, v in Ks.items() if b >= 5.0 or b == max(Ks)), default=K_seeds)
        wall_per_time, nsps = cost_of(r["dir"], n)
        for target in (0.05, 0.02):
            need = max(K, K_seeds) / (target * vmean) ** 2  # seeds x averaging time
            paper_core_h = need * (nsps * 1e-9 / STAT["dt"]) * (PAPER_N[phi] + 1) / 3600
            stat.append(dict(phi=phi, force=force, V_s=vmean, V_s_se=vse, seeds=len(vs), window=window,
                             K_blocks=K, K_seeds=K_seeds, target=target, seed_time=need,
                             core_s_reduced=need * wall_per_time, particles_reduced=n,
                             core_h_paper_box=paper_core_h, ns_per_particle_step=nsps, load=r["load"],
                             blocks=";".join(f"{b:g}:{Ks[b]:.4g}" for b in Ks)))
    skeys = list(stat[0].keys())
    with open(os.path.join(a.out, "stat_error.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, skeys)
        w.writeheader()
        for s in stat:
            w.writerow({k: (f"{s[k]:.5g}" if isinstance(s[k], float) else s[k]) for k in skeys})

    write_markdown(a.out, grid, stat)
    meta = dict(command=" ".join(sys.argv), binary=a.bin,
                version=subprocess.run([a.bin, "--version"], capture_output=True, text=True).stdout.strip(),
                loadavg_start=uptime0, loadavg_end=open("/proc/loadavg").read().strip(),
                wall_s=round(time.time() - t_start, 1), jobs=a.jobs, nice=a.nice, dts=DTS, ref_dt=REF_DT, skins=SKINS,
                families=FAMILIES, stat=STAT, nproc=os.cpu_count())
    json.dump(meta, open(os.path.join(a.out, "meta.json"), "w"), indent=1, default=str)
    plot(a.out)
    print(f"[accuracy] done in {meta['wall_s']} s; outputs in {a.out}/", file=sys.stderr)


def write_markdown(out, grid, stat):
    with open(os.path.join(out, "grid.md"), "w") as fh:
        fh.write("# Accuracy against cost (generated by tools/accuracy_grid.py; see meta.json)\n\n")
        fh.write("error: |energy drift| per particle per unit time (elastic); |T_s - T_s(dt->0)| / T_s(dt->0); "
                 "|<V_s(dt) - V_s(ref)>| / V_s(ref) over paired seeds (ref dt = %g). error_se: its standard error "
                 "over seeds (statistical part). cost: wall s per seed per unit time (one core), ns per particle-step. "
                 "P: on the Pareto front of its measure. R: the error is resolved (error > 2 s.e.); where it is not, "
                 "the error is below the statistical resolution of this grid and the front among such points is noise.\n\n" % REF_DT)
        fh.write("| measure | dt | skin | error | error s.e. | signed | s / time | ns / particle-step | N | load | P | R | notes |\n")
        fh.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for g in grid:
            fh.write(f"| {g['measure']} | {g['dt']:g} | {g['skin']:g} | {g['error']:.3g} | {g['error_se']:.2g} | "
                     f"{g['systematic']:.3g} | {g['wall_per_time']:.3g} | {g['ns_per_particle_step']:.3g} | "
                     f"{g['particles']} | {g['load']:.2f} | {'*' if g['pareto'] else ''} | "
                     f"{'yes' if g['error'] > 2 * g['error_se'] else 'no'} | {g['extra']} |\n")
    with open(os.path.join(out, "stat_error.md"), "w") as fh:
        fh.write("# Statistical error of V_s against seeds x averaging time (dt = %g, skin %g)\n\n" % (STAT["dt"], STAT["skin"]))
        fh.write("K = T var(V over a window T), from block means of each seed's V(t) (plateau over blocks of 5-20) and "
                 "from the seed-to-seed scatter; the larger is used. seeds x T for a relative error e: K / (e V_s)^2. "
                 "Core-hours in the paper's box: that x the measured ns per particle-step x the paper's N / dt.\n\n")
        fh.write("| phi | F | V_s | s.e. | K blocks | K seeds | target | seeds x time | core-s (reduced box, N) | core-h (paper box) |\n")
        fh.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for s in stat:
            fh.write(f"| {s['phi']} | {s['force']:g} | {s['V_s']:.4g} | {s['V_s_se']:.2g} | {s['K_blocks']:.3g} | "
                     f"{s['K_seeds']:.3g} | {100 * s['target']:g}% | {s['seed_time']:.3g} | "
                     f"{s['core_s_reduced']:.3g} ({s['particles_reduced']}) | {s['core_h_paper_box']:.3g} |\n")


def plot(out):
    if not shutil.which("gnuplot"):
        print("[accuracy] gnuplot not found: no PNG (apt-get install gnuplot-nox)", file=sys.stderr)
        return
    grid = read_csv(os.path.join(out, "grid.csv"))
    measures = list(dict.fromkeys(g["measure"] for g in grid))
    for m in measures:
        with open(os.path.join(out, f"plot_{m}.dat"), "w") as fh:
            for g in sorted((g for g in grid if g["measure"] == m), key=lambda g: float(g["wall_per_time"])):
                fh.write(f"{g['wall_per_time']} {max(float(g['error']), 1e-12)} {g['dt']} {g['skin']} {g['pareto']} "
                         f"{g['error_se']}\n")
    cols = 3
    rows = (len(measures) + cols - 1) // cols
    gp = [f"set terminal pngcairo size {420 * cols},{340 * rows} font ',9'",
          f"set output '{os.path.join(out, 'accuracy.png')}'",
          f"set multiplot layout {rows},{cols} title 'IntruderMD: error against cost (dt x skin grid; red = Pareto front; bars = statistical error; label dt/skin)'",
          "set logscale xy", "set xlabel 'wall s per seed per unit time (1 core)'", "set ylabel 'error'",
          "set key off", "set format y '%.0e'"]
    for m in measures:
        d = os.path.join(out, f"plot_{m}.dat")
        gp += [f"set title '{m.replace('_', ' ')}'",
               f"plot '{d}' u 1:2:(($2-$6)>$2/50?($2-$6):$2/50):($2+$6) w yerrorbars pt 6 ps 1 lc rgb 'gray50', "
               f"'< awk \"\\$5==1\" {d}' u 1:2 w lp pt 7 ps 1.2 lc rgb 'red', "
               f"'{d}' u 1:2:(sprintf('%g/%g',$3,$4)) w labels font ',6' offset 0,0.7"]
    gp.append("unset multiplot")
    open(os.path.join(out, "plot.gp"), "w").write("\n".join(gp) + "\n")
    subprocess.run(["gnuplot", os.path.join(out, "plot.gp")], check=True)


if __name__ == "__main__":
    main()
