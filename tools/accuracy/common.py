"""What the accuracy study's stages share: running `intrudermd run`, reading its outputs, atomic
writes, and the paired statistics (docs/design/accuracy.md)."""
import json
import math
import os
import subprocess
import tempfile
import time

import pandas as pd
from scipy import stats

KICK_INTERVAL = 0.1  # n_kick x dt: every dt gets the same kicks at the same times


def n_kick(dt):
    return int(round(KICK_INTERVAL / dt))


def write_atomically(path, text):
    """Write beside the target and rename, so a file that exists is complete."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix="." + os.path.basename(path) + ".")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def write_csv(path, frame):
    write_atomically(path, frame.to_csv(index=False, float_format="%.10g"))


def write_json(path, obj):
    write_atomically(path, json.dumps(obj, indent=1, sort_keys=True) + "\n")


def loadavg():
    with open("/proc/loadavg") as fh:
        return fh.read().strip()


class Runner:
    """One `intrudermd run` per call, one seed, `threads` threads; its stderr kept for failures."""

    def __init__(self, binary, nice=0, threads=1):
        self.binary, self.nice, self.threads = os.path.abspath(binary), nice, threads
        self.env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        if threads == 1:
            # One-thread runs go side by side (--jobs): a waiting thread should not spin.
            self.env["OMP_WAIT_POLICY"] = "passive"
        else:
            # The threads of one seed meet barriers every step, and what a user gets is libgomp's
            # default wait; sleeping at once makes two threads slower than one below about 40000
            # particles on a virtual machine (docs/performance.md), which is not the cost to time.
            for key in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT"):
                self.env.pop(key, None)

    def command(self, out, sets, init=None, cache="none", seeds=1):
        cmd = ["nice", "-n", str(self.nice)] if self.nice else []
        cmd += [self.binary, "run", "--quiet", "--threads", str(self.threads), "--jobs", "1", "--seeds",
                str(seeds), "--out", out, "--force", "--cache", cache]
        for s in sets:
            cmd += ["--set", s]
        if init:
            cmd += ["--init", init]
        return cmd

    def run(self, out, sets, init=None, cache="none", seeds=1):
        """(returncode, last stderr line, wall seconds)."""
        cmd = self.command(out, sets, init, cache, seeds)
        t0 = time.monotonic()
        p = subprocess.run(cmd, env=self.env, capture_output=True, text=True)
        lines = p.stderr.strip().splitlines()
        return p.returncode, (lines[-1] if lines else ""), time.monotonic() - t0


def read_seeds_csv(run_dir):
    return pd.read_csv(os.path.join(run_dir, "seeds.csv"), comment="#")


def read_series(run_dir, index=0):
    return pd.read_csv(os.path.join(run_dir, f"seed_{index:03d}.csv"), comment="#")


def read_run_json(run_dir):
    with open(os.path.join(run_dir, "run.json")) as fh:
        return json.load(fh)


def classify_failure(message):
    """A failed run's outcome in a word (the message is kept beside it)."""
    for key, word in (("core", "core_crossing"), ("energy books", "books_error"), ("not finite", "nan"),
                      ("too fast or too stiff", "guard_stop"), ("sub-steps", "guard_limit")):
        if key in message:
            return word
    return "error"


def t_interval(values, level=0.95):
    """Mean, standard error, half-width of the two-sided t interval over the values (seeds)."""
    v = pd.Series(values, dtype=float).dropna()
    n = len(v)
    if n < 2:
        return float(v.mean()) if n else math.nan, math.nan, math.nan, n
    se = float(v.std(ddof=1)) / math.sqrt(n)
    return float(v.mean()), se, float(stats.t.ppf(0.5 + level / 2, n - 1)) * se, n


def paired_difference(variant, reference):
    """Seed-by-seed relative difference (x_i - r_i) / mean(r) and its t interval over the seeds
    both have; (mean, se, half-width, n, reference mean)."""
    both = pd.concat([pd.Series(variant, dtype=float), pd.Series(reference, dtype=float)], axis=1,
                     keys=["x", "r"]).dropna()
    if both.empty:
        return math.nan, math.nan, math.nan, 0, math.nan
    ref_mean = float(both["r"].mean())
    m, se, hw, n = t_interval((both["x"] - both["r"]) / ref_mean)
    return m, se, hw, n, ref_mean


def pairing_gain(variant, reference):
    """What the pairing buys: the correlation of the two over the seeds, and the 95% half-width the
    same seeds would give as independent runs, t sqrt((s_x^2 + s_r^2) / n) / mean(r)."""
    both = pd.concat([pd.Series(variant, dtype=float), pd.Series(reference, dtype=float)], axis=1,
                     keys=["x", "r"]).dropna()
    n = len(both)
    if n < 3 or both["x"].std() == 0 or both["r"].std() == 0:
        return math.nan, math.nan
    t = float(stats.t.ppf(0.975, 2 * n - 2))
    spread = math.sqrt((both["x"].var(ddof=1) + both["r"].var(ddof=1)) / n)
    return float(both["x"].corr(both["r"])), t * spread / float(both["r"].mean())


def resolved_or_bound(mean, half_width):
    """A difference is resolved when its interval excludes zero; otherwise only a bound on its size
    is reported: |error| < |mean| + half-width."""
    if math.isnan(half_width):
        return False, math.nan
    if abs(mean) > half_width:
        return True, math.nan
    return False, abs(mean) + half_width
