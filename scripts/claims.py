"""Every quantitative and qualitative claim of the paper's §IV-A and §III-C2, measured on a
results directory with a verdict each, in four columns, and the first column's verdict over the
plausible range of every value the paper leaves unstated:
  clustered   -- the paper's simulation (learned perception: each look drawn afresh from the
                 learned models) with class-clustered placement: configs/<experiment>.json
  independent -- the same with independent placement: <experiment>_independent.json
  camera      -- the camera world (a geometric camera over positions fixed for the trial:
                 correlated looks), the paper's robot, which takes looks as independent:
                 <experiment>_camera.json, where that configuration exists
  camera, correlated -- the same runs' correlation-aware robot (strategies named *_correlated
                 stand in for their namesakes)
  over the range -- the clustered column's verdict at each point of configs/robustness.json
                 (RESULTS_DIR/robustness/<axis>/<point>/, written by scripts/robustness): the
                 values vary one at a time, the others at the reproduction's

Usage: scripts/claims [RESULTS_DIR]   (default: the repository's results; writes
       RESULTS_DIR/claims.md and prints it). A results directory none of whose claims could be
       measured, or with a summary.json that cannot be read, is refused (one line on stderr,
       exit 2, nothing written).

Every measured value is given with its 95 % interval [lo, hi]: a mean's from summary.json, a
paired difference's from its paired test, a ratio of means by the delta method over the paired
trials, a value read off curves (Fig. 7) by a bootstrap over trials (1000 resamples, seed 1).
Verdicts (defined once, applied by the code below) are taken over that interval, not its middle:
  holds   -- every part of the claim holds over the whole interval: a number the paper gives
             "≈ x" is within the tolerance (0.05 for accuracies and shares, 15 % for times and
             time factors); a direction the paper states has our sign with the interval clear of
             zero where it compares two strategies; a p-value the paper reports is matched by
             the same sign and p < 0.001 (the paper's are all below 1e-8; their size depends on
             noise levels and trial counts it does not give).
  close   -- every part has the paper's direction, and numbers lie within twice the tolerance
             over the whole interval; or a reported p lies in [0.001, 0.05).
  differs -- a part fails over the whole interval: a number beyond twice the tolerance, a
             direction reversed beyond noise, or a stated difference that our interval confines
             within the tolerance of zero (no difference the paper's size could mean).
  undecided at n = N -- the interval straddles a threshold between two of the above: more trials
             decide it (`aspomdp run --until`), not a choice of ours.
Table I's rows also give the share of disjoint blocks of 50 trials (the paper's count) in which
the claim holds at the block's own means, so the reader sees how often the paper's trial count
alone would have shown it.
"""
import functools
import json
import math
import os
import re
import subprocess
import tempfile

import numpy as np
import pandas as pd

from results_dir import REPOSITORY, results_dir

# InputError: a results directory or tool that cannot be read, or claims.md that cannot be
# written. The whole table is refused, where a missing run only leaves its claims "not run"
# (measure() does not catch it).
from script_io import InputError, failing, write_text

fail = failing("claims")

HOLDS, CLOSE, DIFFERS, UNDECIDED = "holds", "close", "differs", "undecided"
RANK = {HOLDS: 0, CLOSE: 1, UNDECIDED: 2, DIFFERS: 3}
CLI = os.environ.get("ASPOMDP_CLI") or os.path.join(REPOSITORY, "build", "experiments", "aspomdp")


def run_cli(*args):
    """aspomdp's stdout; its refusal (its own one-line message) as an InputError."""
    try:
        done = subprocess.run([CLI, *args], capture_output=True, text=True)
    except OSError as e:
        raise InputError(
            f"{CLI}: cannot run it ({e.strerror}); build it with scripts/build or set ASPOMDP_CLI"
        )
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines() or [f"exit code {done.returncode}"]
        raise InputError(f"aspomdp {args[0]} failed: {lines[-1]}")
    return done.stdout


@functools.cache  # the program's table does not change while the table is measured
def metric_table():
    """The metrics as the program defines them (`aspomdp metrics --json`): {name: its row}."""
    try:
        return {m["name"]: m for m in json.loads(run_cli("metrics", "--json"))}
    except (ValueError, TypeError, KeyError) as e:
        raise InputError(f"{CLI} metrics --json: not the metric table ({e})")


def read_summary(path):
    """summary.json as aspomdp writes it. A missing file is FileNotFoundError (its claims are
    "not run"); one that is there but unreadable, cut short or not a summary is an InputError,
    since measuring around it would report a broken run as one never made."""
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except FileNotFoundError:
        raise
    except json.JSONDecodeError as e:
        raise InputError(
            f"{path}: malformed JSON at line {e.lineno}, column {e.colno}: {e.msg} (a truncated "
            "file?)"
        )
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read it ({getattr(e, 'strerror', None) or e})")
    if not isinstance(summary, dict):
        raise InputError(
            f"{path}: not an aspomdp summary (a JSON {type(summary).__name__}, not an object)"
        )
    for key in ("points", "pairs"):
        if not isinstance(summary.get(key), list):
            raise InputError(f'{path}: not an aspomdp summary (no "{key}" list)')
    for p in summary["points"]:
        if not (
            isinstance(p, dict)
            and isinstance(p.get("point"), dict)
            and isinstance(p.get("strategies"), dict)
        ):
            raise InputError(
                f'{path}: not an aspomdp summary (a point without "point" and "strategies")'
            )
    for q in summary["pairs"]:
        if not (
            isinstance(q, dict) and isinstance(q.get("a"), str) and isinstance(q.get("b"), str)
        ):
            raise InputError(f'{path}: not an aspomdp summary (a pair without "a" and "b")')
    return summary


def read_trials(path):
    """trials.csv; one cut short (its last line without a newline) is refused rather than read
    with a half row."""
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            if f.tell() > 0:
                f.seek(-1, os.SEEK_END)
                if f.read(1) != b"\n":
                    raise InputError(
                        f"{path}: its last line is cut short (no newline at its end): a truncated "
                        "file?"
                    )
        return pd.read_csv(path)
    except FileNotFoundError:
        raise
    except (OSError, ValueError, pd.errors.ParserError) as e:
        raise InputError(
            f"{path}: cannot read it "
            f"({getattr(e, 'strerror', None) or str(e).strip().splitlines()[0]})"
        )


def check_metric(metric, paired=False):
    """A claim reads only what summary.json holds: a metric of the table, paired where it pairs."""
    table = metric_table()
    if metric not in table:
        raise KeyError(
            f"{metric!r} is not a metric of summary.json (aspomdp metrics: {', '.join(table)})"
        )
    if paired and not table[metric]["paired"]:
        raise KeyError(f"{metric!r} has no paired tests in summary.json (aspomdp metrics)")


class Est:
    """A measured value with its 95 % interval [lo, hi] over n trials (paired trials, for a
    difference)."""

    def __init__(self, value, lo, hi, n):
        self.value, self.lo, self.hi, self.n = value, min(lo, hi), max(lo, hi), n

    @staticmethod
    def exact(value, n=0):
        return Est(value, value, value, n)

    def __neg__(self):
        return Est(-self.value, -self.hi, -self.lo, self.n)

    def __sub__(self, other):
        """Of two values measured apart (not paired): the interval adds in quadrature."""
        half = math.hypot((self.hi - self.lo) / 2, (other.hi - other.lo) / 2)
        value = self.value - other.value
        return Est(value, value - half, value + half, min(self.n, other.n))

    def missing(self):
        return self.value is None or any(
            isinstance(x, float) and math.isnan(x) for x in (self.value, self.lo, self.hi)
        )


def as_est(x):
    return x if isinstance(x, Est) else Est.exact(float("nan") if x is None else x)


def undecided(n):
    return f"{UNDECIDED} at n = {n}"


def kind(verdict):
    """holds / close / differs / undecided, without the "at n = ..." of an undecided one."""
    return verdict.split(" at n")[0] if verdict else verdict


def worst(*verdicts):
    """A claim of several parts: any part that differs, else any undecided, else any close."""
    chosen = max(verdicts, key=lambda v: RANK[kind(v)])
    if kind(chosen) == UNDECIDED:  # the part with the fewest trials is the one to extend
        return min(
            (v for v in verdicts if kind(v) == UNDECIDED), key=lambda v: int(v.rsplit(" ", 1)[1])
        )
    return chosen


def over(interval_verdicts, n):
    """One verdict where every point of the interval gives the same, else undecided."""
    verdicts = set(interval_verdicts)
    return verdicts.pop() if len(verdicts) == 1 else undecided(n)


def near(ours, paper, tolerance):
    """A number against the paper's "≈ paper", absolute tolerance, over the interval of ours."""
    ours = as_est(ours)
    if ours.missing():
        return DIFFERS

    def at(gap):
        return (
            HOLDS
            if gap <= tolerance + 1e-12
            else CLOSE
            if gap <= 2 * tolerance + 1e-12
            else DIFFERS
        )

    nearest = (
        0.0 if ours.lo <= paper <= ours.hi else min(abs(ours.lo - paper), abs(ours.hi - paper))
    )
    farthest = max(abs(ours.lo - paper), abs(ours.hi - paper))
    return over((at(nearest), at(farthest)), ours.n)


def near_relative(ours, paper, share=0.15):
    return near(ours, paper, share * abs(paper))


def direction(difference, wanted_sign=1, equivalence=None):
    """A stated direction between two strategies, over the paired difference's interval: our sign
    clear of zero; the wrong sign clear of zero differs, and so does an interval confined within
    ±equivalence (the claim's tolerance: no difference of a size the claim could mean)."""
    d = as_est(difference)
    if d.missing():
        return DIFFERS
    lo, hi = sorted((wanted_sign * d.lo, wanted_sign * d.hi))
    if lo > 0:
        return HOLDS
    if hi < 0:
        return DIFFERS
    if equivalence is not None and -equivalence <= lo and hi <= equivalence:
        return DIFFERS
    return undecided(d.n)


def reported_p(difference, p, wanted_sign=1, equivalence=None):
    """A p-value the paper reports: our sign and p < 0.001 holds, p < 0.05 is close; the wrong
    sign clear of zero, or no difference beyond ±equivalence, differs."""
    d = as_est(difference)
    if d.missing():
        return DIFFERS
    lo, hi = sorted((wanted_sign * d.lo, wanted_sign * d.hi))
    if hi < 0:
        return DIFFERS
    if d.value * wanted_sign > 0 and p < 1e-3:
        return HOLDS
    if d.value * wanted_sign > 0 and p < 0.05:
        return CLOSE
    if equivalence is not None and -equivalence <= lo and hi <= equivalence:
        return DIFFERS
    return undecided(d.n)


def above(e, threshold):
    """e beyond threshold over its whole interval: holds; below it over the whole: differs."""
    return HOLDS if e.lo > threshold else DIFFERS if e.hi <= threshold else undecided(e.n)


def mean_est(values):
    """The mean of per-trial values (a numpy array) with its normal 95 % interval."""
    values = np.asarray(values, dtype=float)
    n = len(values)
    if n == 0:
        return Est(float("nan"), float("nan"), float("nan"), 0)
    m = float(values.mean())
    half = 1.96 * float(values.std(ddof=1)) / math.sqrt(n) if n > 1 else float("inf")
    return Est(m, m - half, m + half, n)


def ratio_est(a, b):
    """mean(a) / mean(b) over paired trials, its interval by the delta method (the covariance of
    the pairs included): var(R) = (var a - 2 R cov(a, b) + R² var b) / (n mean(b)²)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n = len(a)
    r = float(a.mean() / b.mean())
    cov = np.cov(a, b, ddof=1)
    var = (cov[0, 0] - 2 * r * cov[0, 1] + r * r * cov[1, 1]) / (n * b.mean() ** 2)
    half = 1.96 * math.sqrt(max(var, 0.0))
    return Est(r, r - half, r + half, n), var


def fmt_est(e, digits=3, scale=1.0, unit=""):
    """ "0.931 [0.924, 0.938]": the value and its 95 % interval."""
    e = as_est(e)
    if e.missing():
        return "–"
    if e.lo == e.hi:
        return f"{scale * e.value:.{digits}f}{unit}"
    return (
        f"{scale * e.value:.{digits}f}{unit} [{scale * e.lo:.{digits}f}, {scale * e.hi:.{digits}f}]"
    )


class Reading:
    """What one measurement of a claim reads, and what it has read.

    robot: the column's robot: "" for each strategy as named, "_correlated" to read each
      strategy X from its correlation-aware twin X_correlated where the run has one (a strategy
      without a twin, the greedy heuristic, has no look model and stands for both).
    point: the robustness point being measured (None: the results directory itself): which
      experiments it ran (the others read the results directory's own runs, which its value does
      not touch), which of the results' own runs stand in for an experiment, and which
      strategies for their namesakes.
    runs: every run read so far by (folder, renaming), shared by the readings of one table: the
      table reads each run's files once, however many rows and points read it.
    opened, opened_strategies: the experiments and strategies the claim has read."""

    def __init__(self, results, robot="", point=None, runs=None):
        self.results = results
        self.robot = robot
        self.point = point
        self.runs = {} if runs is None else runs
        self.opened, self.opened_strategies = set(), set()


def _renaming(names, robot, point):
    """{name in the run: name the claims read} for the column's robot and the point's stand-ins."""
    names = set(names)
    out = {}
    for n in names:
        if robot and n.endswith(robot):
            out[n] = n[: -len(robot)]
        elif not (robot and n + robot in names):
            out[n] = n
    if point:
        for claimed, standing_in in point["strategies"].items():
            if standing_in in out:
                out = {k: v for k, v in out.items() if v != claimed}
                out[standing_in] = claimed
    return out


def run_folder(reading, name):
    point = reading.point
    if point and name in point["experiments"]:
        return os.path.join(point["folder"], name)
    if point and name in point["read"]:
        return os.path.join(
            reading.results, point["read"][name]
        )  # another of the results' own runs
    return os.path.join(reading.results, name)


def same(value, wanted):
    if isinstance(wanted, str) or isinstance(value, str):
        return value == wanted
    return value is not None and abs(value - wanted) < 1e-9


def read_run(reading, name):
    reading.opened.add(name)
    folder = run_folder(reading, name)
    stamps = tuple(
        os.stat(os.path.join(folder, f)).st_mtime_ns
        if os.path.exists(os.path.join(folder, f))
        else None
        for f in ("summary.json", "trials.csv")
    )
    point = reading.point
    key = (
        folder,
        stamps,
        reading.robot,
        tuple(sorted(point["strategies"].items())) if point else (),
    )
    if key not in reading.runs:
        reading.runs[key] = Run(folder, name, reading.robot, point)
    run = reading.runs[key]
    reading.opened_strategies.update(run.renaming.values())
    return run


class Run:
    """One experiment's summary.json and trials.csv, its strategies renamed for the column's
    robot."""

    def __init__(self, folder, name, robot, point):
        self.name = name
        self.dir = folder
        self.summary = read_summary(os.path.join(self.dir, "summary.json"))
        names = {k for p in self.summary["points"] for k in p["strategies"]}
        self.renaming = _renaming(names, robot, point)
        for p in self.summary["points"]:
            p["strategies"] = {
                self.renaming[k]: v for k, v in p["strategies"].items() if k in self.renaming
            }
        self.summary["pairs"] = [
            dict(q, a=self.renaming[q["a"]], b=self.renaming[q["b"]])
            for q in self.summary["pairs"]
            if q["a"] in self.renaming and q["b"] in self.renaming
        ]
        self._rows = None

    @property
    def rows(self):
        if self._rows is None:
            rows = read_trials(os.path.join(self.dir, "trials.csv"))
            rows = rows[rows.strategy.isin(list(self.renaming))].copy()
            rows["strategy"] = rows.strategy.map(self.renaming)
            self._rows = rows
        return self._rows

    def point(self, **where):
        for i, p in enumerate(self.summary["points"]):
            if all(same(p["point"].get(k), v) for k, v in where.items()):
                return i, p
        raise KeyError(f"{self.name}: no point {where}")

    def mean(self, strategy, metric, **where):
        check_metric(metric)
        return self.point(**where)[1]["strategies"][strategy][metric]["mean"]

    def stat(self, strategy, metric, **where):
        check_metric(metric)
        return self.point(**where)[1]["strategies"][strategy][metric]

    def est(self, strategy, metric, **where):
        """A strategy's mean at a point with the 95 % interval summary.json gives it."""
        s = self.stat(strategy, metric, **where)
        lo, hi = s["ci95"] if s.get("ci95") else (s["mean"], s["mean"])
        return Est(s["mean"], lo, hi, s["n"])

    def pair(self, a, b, metric, **where):
        d, p = self.pair_est(a, b, metric, **where)
        return d.value, p

    def pair_est(self, a, b, metric, **where):
        """mean(a - b) over the point's paired trials, with its interval and its paired t-test p."""
        check_metric(metric, paired=True)
        point = self.point(**where)[1]["point"]
        for p in self.summary["pairs"]:
            if p["point"] == point and p["metric"] == metric and {p["a"], p["b"]} == {a, b}:
                sign = 1 if p["a"] == a else -1
                lo, hi = p["ci95"] if p.get("ci95") else (p["mean_diff"], p["mean_diff"])
                return Est(sign * p["mean_diff"], sign * lo, sign * hi, p.get("n", 0)), p["p_t"]
        raise KeyError(f"{self.name}: no pair {a}, {b}, {metric}")

    def values(self, axis):
        return sorted({p["point"][axis] for p in self.summary["points"]})

    def paired(self, metric, **where):
        """{strategy: its per-trial values of metric at the point, ordered by trial}: one table
        whose rows are the point's paired trials."""
        rows = self.rows
        for k, v in where.items():
            rows = rows[rows[k] == v] if isinstance(v, str) else rows[(rows[k] - v).abs() < 1e-9]
        if rows.empty:
            raise KeyError(f"{self.name}: no trials at {where}")
        return rows.pivot(index="trial", columns="strategy", values=metric).sort_index()


def paired_tests(rows, a, b, metric):
    """`aspomdp stats` (the tool's own tested statistics) on `rows` written as a trials.csv: its
    paired tests of a against b, one a point."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "trials.csv")
        rows.to_csv(path, index=False)
        return json.loads(run_cli("stats", path, "--metric", metric, "--pair", f"{a},{b}"))


def first_pairs_p(run, a, b, metric, trials, **where):
    """The paired t-test on the first `trials` pairs of a point."""
    rows = run.rows
    for k, v in where.items():
        rows = rows[(rows[k] - v).abs() < 1e-9]
    result = paired_tests(rows[rows["trial"] < trials], a, b, metric)[0]
    return result["mean_diff"], result["p_t"]


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return f"{x:.{digits}f}"


def fmt_p(p):
    return "0" if p == 0 else f"{p:.1e}"


def interpolate(curve, x):
    """y at x on a curve of (x, y) points, linearly; None outside it."""
    curve = sorted(curve)
    for (x0, y0), (x1, y1) in zip(curve, curve[1:]):
        if x0 <= x <= x1 and x1 > x0:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return None


# ---- the claims --------------------------------------------------------------------------------
# Each takes a results directory and a world suffix ("", "_independent" or "_camera") and
# returns (what we measured, verdict).


def fig4_all_knowledge(r, w):
    top1 = read_run(r, "fig4" + w).est("asp_no_defaults", "top1_correct", knowledge=1.0)
    return f"top-1 {fmt_est(top1)}", near(top1, 1.0, 0.05)


def fig4_falls_with_less_knowledge(r, w):
    run = read_run(r, "fig4" + w)
    levels = run.values("knowledge")
    top1 = [run.est("asp_no_defaults", "top1_correct", knowledge=k) for k in levels]
    # Each step down within 0.02 (a mean's noise at these counts), and the whole fall decided.
    steps_ok = all(b.value >= a.value - 0.02 for a, b in zip(top1, top1[1:]))
    verdict = worst(HOLDS if steps_ok else DIFFERS, above(top1[-1] - top1[0], 0.1))
    mid = len(top1) // 2
    return (
        f"top-1 {fmt_est(top1[0])} at 0 % → {fmt(top1[mid].value)} at {levels[mid]:.0%} → "
        f"{fmt_est(top1[-1])} "
        f"at 100 %"
    ), verdict


def fig4_forty_top1(r, w):
    top1 = read_run(r, "fig4" + w).est("asp_no_defaults", "top1_correct", knowledge=0.4)
    return fmt_est(top1), near(top1, 0.7, 0.05)


def fig4_forty_top2(r, w):
    top2 = read_run(r, "fig4" + w).est("asp_no_defaults", "top2_correct", knowledge=0.4)
    return fmt_est(top2), near(top2, 0.9, 0.05)


def fig4_defaults_help(r, w):
    run = read_run(r, "fig4" + w)
    levels = run.values("knowledge")
    gains = []
    for k in levels:
        t = run.paired("top1_correct", knowledge=k)
        gains.append(mean_est(t["asp_defaults"] - t["asp_no_defaults"]))
    # "Improve" everywhere but at all knowledge (where nothing is left to infer): no gain below
    # -0.01 beyond noise; "most at small knowledge": the largest gain at 0 %, beyond noise.
    hurt = [f"{k:.0%}" for k, g in zip(levels, gains) if g.hi < -0.01]
    unsure = [g for g in gains[:-1] if g.lo < -0.01 <= g.hi]
    rest = max(gains[1:], key=lambda g: g.value)
    lead = gains[0] - rest
    most_at_low = HOLDS if lead.lo > 0 else DIFFERS if lead.hi < 0 else undecided(lead.n)
    everywhere = DIFFERS if hurt else undecided(unsure[0].n) if unsure else HOLDS
    verdict = worst(most_at_low, everywhere)
    if kind(verdict) == DIFFERS and most_at_low == HOLDS:
        verdict = CLOSE  # the larger part holds: defaults help most where knowledge is scarce
    mid = len(gains) // 2
    text = (
        f"gain {fmt_est(gains[0], 2)} at 0 %, {fmt(gains[mid].value, 2)} at {levels[mid]:.0%}, "
        f"{fmt(gains[-1].value, 2)} at 100 %"
    )
    if hurt:
        text += f"; defaults cost accuracy at {', '.join(hurt)}"
    return text, verdict


def fig4_defaults_grow(r, w):
    run = read_run(r, "fig4" + w)
    low, high = run.est("asp_defaults", "top1_correct", knowledge=0.0), run.est(
        "asp_defaults", "top1_correct", knowledge=1.0
    )
    return f"{fmt_est(low)} → {fmt_est(high)}", direction(high - low)


def fig5_accuracy_up(r, w):
    run = read_run(r, "fig5" + w)
    diff, p = run.pair_est("asp_pomdp", "pomdp_only", "accuracy", knowledge=0.4, time_limit=100)
    return (
        "at 40 %, 100 units: "
        f"{fmt(run.mean('asp_pomdp', 'accuracy', knowledge=0.4, time_limit=100))} vs "
        f"{fmt(run.mean('pomdp_only', 'accuracy', knowledge=0.4, time_limit=100))}, difference "
        f"{fmt_est(diff)} "
        f"(p_t {fmt_p(p)})"
    ), direction(diff, equivalence=0.05)


def fig5_time_down(r, w):
    run = read_run(r, "fig5" + w)
    long_limit = max(run.values("time_limit"))
    diff, p = first_pairs_p(
        run, "asp_pomdp", "pomdp_only", "time", 1000, knowledge=0.4, time_limit=long_limit
    )
    # The paper's p at its own 1000 trials: read at ours, the first 1000 pairs.
    verdict = HOLDS if diff < 0 and p < 1e-24 else CLOSE if diff < 0 and p < 0.05 else DIFFERS
    whole = run.pair_est("asp_pomdp", "pomdp_only", "time", knowledge=0.4, time_limit=long_limit)[0]
    return (
        f"{fmt(run.mean('asp_pomdp', 'time', knowledge=0.4, time_limit=long_limit), 1)} vs "
        f"{fmt(run.mean('pomdp_only', 'time', knowledge=0.4, time_limit=long_limit), 1)} units "
        f"(difference {fmt_est(whole, 1)}); first 1000 pairs p_t {fmt_p(p)}"
    ), verdict


def fig5_steadily(r, w):
    run = read_run(r, "fig5" + w)
    levels = run.values("knowledge")
    acc = [run.est("asp_pomdp", "accuracy", knowledge=k, time_limit=100) for k in levels]
    steps_ok = all(b.value >= a.value - 0.02 for a, b in zip(acc, acc[1:]))
    rise = acc[-1] - acc[0]
    verdict = worst(HOLDS if steps_ok else DIFFERS, direction(rise))
    widest = max((a.hi - a.lo) / 2 for a in acc)
    return " → ".join(fmt(a.value, 2) for a in acc) + f" (each ± {widest:.2f} or less)", verdict


def share_est(hits):
    """A share of trials with its Wilson 95 % interval."""
    hits = np.asarray(hits, dtype=bool)
    n = len(hits)
    if n == 0:
        return Est(float("nan"), float("nan"), float("nan"), 0)
    p, z = float(hits.mean()), 1.96
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return Est(p, centre - half, centre + half, n)


def fig5_all_knowledge(r, w):
    run = read_run(r, "fig5" + w)
    acc = run.est("asp_pomdp", "accuracy", knowledge=1.0, time_limit=100)
    rows = run.rows
    rows = rows[
        (rows.strategy == "asp_pomdp")
        & ((rows.knowledge - 1.0).abs() < 1e-9)
        & (rows.time_limit == 100)
    ]
    wrong = rows[rows.error_cells > 1e-9]
    neighbour = share_est(wrong.error_cells <= 1.5)
    timed_out = (rows.terminated_by == "time_limit").mean()
    # Both parts: the accuracy, and that the errors are a neighbouring cell's ("close to the
    # edge of two or more cells"): at least 90 % of the wrong answers one cell off.
    edges = over(
        tuple(
            HOLDS if x >= 0.9 else CLOSE if x >= 0.75 else DIFFERS
            for x in (neighbour.lo, neighbour.hi)
        ),
        neighbour.n,
    )
    verdict = worst(near(acc, 0.96, 0.05), edges)
    return (
        f"{fmt_est(acc)}; {100 * len(wrong) / len(rows):.0f} % of trials wrong, "
        f"{fmt_est(neighbour, 0, 100, ' %')} of those "
        f"a neighbour cell; {100 * timed_out:.0f} % at the limit"
    ), verdict


def fig6_within_four(run, strategy):
    errors = run.paired("error_cells")
    return errors[strategy] <= 4


def fig6_share(strategy, paper):
    def claim(r, w):
        share = share_est(fig6_within_four(read_run(r, "fig6" + w), strategy))
        return fmt_est(share, 1, 100, " %") + f" (n = {share.n})", near(share, paper, 0.05)

    return claim


def fig6_beats(a, b):
    """Fig. 6's "better": more trials within 4 cells, and a smaller error, beyond noise (paired);
    a difference within 0.05 of the share (the tolerance) is none the figure could show."""

    def claim(r, w):
        run = read_run(r, "fig6" + w)
        errors = run.paired("error_cells")
        within = (errors <= 4).astype(float)
        share = mean_est(within[a] - within[b])
        diff, p = run.pair_est(a, b, "error_cells")
        verdict = worst(
            direction(share, equivalence=0.05),
            direction(-diff, equivalence=0.15 * run.mean(b, "error_cells")),
        )
        return (
            f"≤ 4 cells {100 * within[a].mean():.1f} % vs {100 * within[b].mean():.1f} % "
            "(difference "
            f"{fmt_est(share, 1, 100, ' points')}); error {fmt_est(diff, 2)} cells, p_t {fmt_p(p)}"
        ), verdict

    return claim


def fig6_p(a, b):
    def claim(r, w):
        run = read_run(r, "fig6" + w)
        diff, p = run.pair_est(a, b, "error_cells")
        return (
            f"p_t {fmt_p(p)} (error {fmt_est(diff, 2)} cells)",
            reported_p(-diff, p, equivalence=0.15 * run.mean(b, "error_cells")),
        )

    return claim


def reuse(r, w):
    run = read_run(r, "ablation_reuse" + w)
    da, pa = run.pair_est("reuse", "discard", "accuracy")
    dt, pt = run.pair_est("reuse", "discard", "time")
    return (
        f"accuracy {fmt(run.mean('reuse', 'accuracy'))} vs {fmt(run.mean('discard', 'accuracy'))} "
        "(difference "
        f"{fmt_est(da)}, p {fmt_p(pa)}), time {fmt(run.mean('reuse', 'time'), 1)} vs "
        f"{fmt(run.mean('discard', 'time'), 1)} (difference {fmt_est(dt, 1)}, p {fmt_p(pt)})"
    ), worst(
        direction(da, equivalence=0.05),
        direction(-dt, equivalence=0.15 * run.mean("discard", "time")),
    )


APPROACHES = ("expectation", "upper_bound", "sampling")
BOOTSTRAP = 1000


class Curves:
    """Fig. 7's means per (strategy, time limit), and the same over bootstrap resamples of the
    trials (one resample of trial ids for every point and strategy, as the trials are paired)."""

    def __init__(self, run):
        self.limits = run.values("time_limit")
        self.largest = max(self.limits)
        rows = run.rows
        self.arrays = []
        for t in self.limits:
            at = rows[(rows.time_limit - t).abs() < 1e-9]
            time_ = at.pivot(index="trial", columns="strategy", values="time").sort_index()
            accuracy = at.pivot(index="trial", columns="strategy", values="accuracy").sort_index()[
                time_.columns
            ]
            self.arrays.append((t, list(time_.columns), time_.to_numpy(), accuracy.to_numpy()))
        self.n = len(self.arrays[-1][2])
        self._resampled = None

    def means(self, sample=None):
        """{(strategy, limit): (time, accuracy)} on the trials `sample` (all, if None)."""
        out = {}
        for t, names, tt, aa in self.arrays:
            if sample is not None:
                tt, aa = tt[sample], aa[sample]
            mt, ma = tt.mean(axis=0), aa.mean(axis=0)
            for j, s in enumerate(names):
                out[(s, t)] = (float(mt[j]), float(ma[j]))
        return out

    def est(self, statistic):
        """statistic(means) with its bootstrap 95 % interval (percentiles; None counts as
        missing)."""
        value = statistic(self.means())
        if self._resampled is None:
            rng = np.random.default_rng(1)
            self._resampled = [
                self.means(rng.integers(0, self.n, self.n)) for _ in range(BOOTSTRAP)
            ]
        draws = np.asarray(
            [float("nan") if x is None else x for x in map(statistic, self._resampled)]
        )
        if value is None or np.isnan(draws).mean() > 0.025:
            return Est(float("nan") if value is None else value, float("nan"), float("nan"), self.n)
        lo, hi = np.nanpercentile(draws, [2.5, 97.5])
        return Est(value, float(lo), float(hi), self.n)


_CURVES = {}


def curves_of(run):
    if id(run) not in _CURVES:
        _CURVES[id(run)] = (run, Curves(run))  # the run kept alive with its curves: ids stay unique
    return _CURVES[id(run)][1]


def baseline_curve(m, limits):
    return [m[("baseline", t)] for t in limits]


def curve_gain(m, limits, strategy, largest):
    """Accuracy over the baseline's time–accuracy curve at the strategy's own time."""
    t, acc = m[(strategy, largest)]
    on_curve = interpolate(baseline_curve(m, limits), t)
    return None if on_curve is None else acc - on_curve


def fig7_faster(r, w):
    run = read_run(r, "fig7" + w)
    largest = max(run.values("time_limit"))
    parts, verdicts = [], []
    for a in APPROACHES:
        diff, p = run.pair_est(a, "baseline", "time", time_limit=largest)
        parts.append(f"{a} {fmt_est(-diff, 1)}")
        verdicts.append(direction(-diff))
    return f"time saved at the {largest:g} limit: " + ", ".join(parts) + " units", worst(*verdicts)


def fig7_more_accurate(r, w):
    curves = curves_of(read_run(r, "fig7" + w))
    parts, verdicts = [], []
    for a in APPROACHES:
        gain = curves.est(lambda m, a=a: curve_gain(m, curves.limits, a, curves.largest))
        parts.append(f"{a} {fmt_est(gain)}")
        verdicts.append(direction(gain, equivalence=0.05))
    return "accuracy over the baseline's curve at equal time: " + ", ".join(parts), worst(*verdicts)


def time_at(curve, accuracy):
    """The time at which a (time, accuracy) curve reaches `accuracy`, linearly; None if never."""
    return interpolate([(a, t) for t, a in curve], accuracy)


def fig7_headline(r, w):
    curves = curves_of(read_run(r, "fig7" + w))
    limits = curves.limits
    t_base = curves.est(lambda m: time_at(baseline_curve(m, limits), 0.85))
    t_samp = curves.est(lambda m: time_at([m[("sampling", t)] for t in limits], 0.85))
    best = max(curves.means()[("sampling", t)][1] for t in limits)
    text = f"baseline {fmt_est(t_base, 0)}, sampling {fmt_est(t_samp, 0)} units"
    if t_samp.missing() and math.isnan(t_samp.value):
        text += f" (sampling never reaches 0.85: at most {fmt(best)})"
    return text, worst(near_relative(t_base, 85), near_relative(t_samp, 67))


def fig7_order(r, w):
    run = read_run(r, "fig7" + w)
    largest = max(run.values("time_limit"))
    order = ("expectation", "sampling", "upper_bound")
    verdicts = []
    for low, high in zip(order, order[1:]):
        verdicts.append(direction(run.pair_est(high, low, "time", time_limit=largest)[0]))
        verdicts.append(direction(run.pair_est(high, low, "accuracy", time_limit=largest)[0]))
    t = {a: run.mean(a, "time", time_limit=largest) for a in order}
    acc = {a: run.mean(a, "accuracy", time_limit=largest) for a in order}
    return (
        "time "
        + " < ".join(fmt(t[a], 1) for a in order)
        + ", accuracy "
        + " < ".join(fmt(acc[a]) for a in order)
        + " (expectation, sampling, upper bound; each step a paired difference)"
    ), worst(*verdicts)


def fig7_variance_pays(r, w):
    curves = curves_of(read_run(r, "fig7" + w))
    limits, largest = curves.limits, curves.largest

    def margin(m):
        g = {a: curve_gain(m, limits, a, largest) for a in APPROACHES}
        if any(v is None for v in g.values()):
            return None
        return min(g["sampling"], g["upper_bound"]) - g["expectation"]

    m = curves.means()
    gains = {a: curve_gain(m, limits, a, largest) for a in APPROACHES}
    est = curves.est(margin)
    return (
        ", ".join(f"{a} {gains[a]:+.3f}" for a in APPROACHES)
        + f" over the baseline's curve; the worse of "
        f"sampling and upper bound over expectation {fmt_est(est)}"
    ), direction(est, equivalence=0.05)


SETS = [(3, 1), (6, 2), (30, 10)]


def fig8_times(run, strategy):
    return [run.stat(strategy, "time", beta_alpha=a, beta_beta=b) for a, b in SETS]


def fig8_expectation_flat(r, w):
    run = read_run(r, "fig8" + w)
    times = fig8_times(run, "expectation")
    overlap = max(t["ci95"][0] for t in times) <= min(t["ci95"][1] for t in times)
    return (
        " / ".join(fmt(t["mean"], 1) for t in times)
        + f" (each ± {max(t['ci95'][1] - t['mean'] for t in times):.1f})",
        HOLDS if overlap else DIFFERS,
    )


def fig8_step(run, strategy, before, after):
    """time at set `after` − at set `before`, paired by trial (each trial's world is the same at
    every set; only the robot's beta prior differs)."""
    t = {}
    for a, b in (before, after):
        rows = run.rows
        rows = rows[
            (rows.strategy == strategy)
            & ((rows.beta_alpha - a).abs() < 1e-9)
            & ((rows.beta_beta - b).abs() < 1e-9)
        ]
        t[(a, b)] = rows.set_index("trial").time.sort_index()
    return mean_est(t[after] - t[before])


def fig8_variance_shortens(r, w):
    run = read_run(r, "fig8" + w)
    parts, verdicts = [], []
    for s in ("upper_bound", "sampling"):
        times = fig8_times(run, s)
        steps = [fig8_step(run, s, a, b) for a, b in zip(SETS, SETS[1:])]
        verdicts += [direction(-d) for d in steps]
        parts.append(
            f"{s} {fmt(times[0]['mean'], 1)} → {fmt(times[1]['mean'], 1)} → "
            f"{fmt(times[2]['mean'], 1)} (steps " + ", ".join(fmt_est(d, 1) for d in steps) + ")"
        )
    return "; ".join(parts), worst(*verdicts)


def fig8_towards_expectation(r, w):
    run = read_run(r, "fig8" + w)
    parts, verdicts = [], []
    for s in ("upper_bound", "sampling"):
        gaps = [
            run.pair_est(s, "expectation", "time", beta_alpha=a, beta_beta=b)[0] for a, b in SETS
        ]
        verdicts.append(direction(gaps[0] - gaps[-1]))
        parts.append(f"{s} − expectation {fmt_est(gaps[0], 1)} → {fmt_est(gaps[-1], 1)}")
    return "; ".join(parts), worst(*verdicts)


# Table I's rows from its paired trials: each target's per-trial times as one table.
TABLE1_TARGETS = ("microwave", "humanoid")
BLOCK = 50


def table1_times(run, target):
    return run.paired("time", target_classes=target)


def block_share(times, holds):
    """In how many disjoint blocks of BLOCK paired trials `holds(block's times)` is true."""
    blocks = [times.iloc[i : i + BLOCK] for i in range(0, len(times) - BLOCK + 1, BLOCK)]
    return sum(bool(holds(b)) for b in blocks), len(blocks)


def fmt_blocks(k, n):
    return (
        f"holds in {k} of {n} blocks of {BLOCK}" if n else f"fewer than {BLOCK} trials: no blocks"
    )


def factor(times, strategy):
    return times[strategy].mean() / times["asp_pomdp"].mean()


def table1_factor(target, strategy, paper):
    def claim(r, w):
        run = read_run(r, "table1" + w)
        times = table1_times(run, target)
        est, _ = ratio_est(times[strategy], times["asp_pomdp"])
        p = run.pair(strategy, "asp_pomdp", "time", target_classes=target)[1]
        k, n = block_share(times, lambda b: near_relative(factor(b, strategy), paper) == HOLDS)
        text = f"{fmt_est(est, 2)} (p_t {fmt_p(p)})"
        if strategy == "heuristic" and "heuristic_asp" in times:
            prior = ratio_est(times["heuristic_asp"], times["asp_pomdp"])[0]
            text += f"; with the answer-set prior {fmt_est(prior, 2)}"
        return text + f"; {fmt_blocks(k, n)}", near_relative(est, paper)

    return claim


def in_order(times):
    t = times.mean()
    return t["heuristic"] > t["pomdp_only"] > t["asp_pomdp"]


def table1_order(r, w):
    parts, verdicts = [], []
    run = read_run(r, "table1" + w)
    for target in TABLE1_TARGETS:
        times = table1_times(run, target)
        steps = [
            mean_est(times["heuristic"] - times["pomdp_only"]),
            mean_est(times["pomdp_only"] - times["asp_pomdp"]),
        ]
        verdict = worst(*(direction(d) for d in steps))
        verdicts.append(verdict)
        if kind(verdict) == HOLDS:
            parts.append(f"{target}: yes")
        else:
            parts.append(
                f"{target}: heuristic − POMDP only {fmt_est(steps[0], 1)}, POMDP only − ASP+POMDP "
                f"{fmt_est(steps[1], 1)} units"
            )
    k, n = block_share(
        pd.concat([table1_times(run, t) for t in TABLE1_TARGETS], axis=1, keys=TABLE1_TARGETS),
        lambda b: all(in_order(b[t]) for t in TABLE1_TARGETS),
    )
    return "; ".join(parts) + f"; both targets in order: {fmt_blocks(k, n)}", worst(*verdicts)


def table1_means(r, w):
    run = read_run(r, "table1_all_targets" + w)
    targets = [p["point"]["target_classes"] for p in run.summary["points"]]
    tables = {t: table1_times(run, t) for t in targets}
    parts, verdicts, means = [], [], {}
    for s, paper in (("heuristic", 2.4), ("pomdp_only", 1.6)):
        ratios = [ratio_est(tables[t][s], tables[t]["asp_pomdp"]) for t in targets]
        m = sum(e.value for e, _ in ratios) / len(ratios)
        half = (
            1.96 * math.sqrt(sum(v for _, v in ratios)) / len(ratios)
        )  # targets taken as independent
        means[s] = Est(m, m - half, m + half, min(e.n for e, _ in ratios))
        verdicts.append(near_relative(means[s], paper))
        parts.append(fmt_est(means[s], 2))

    def block_holds(block):
        return all(
            near_relative(np.mean([factor(block[t], s) for t in targets]), paper) == HOLDS
            for s, paper in (("heuristic", 2.4), ("pomdp_only", 1.6))
        )

    k, n = block_share(pd.concat([tables[t] for t in targets], axis=1, keys=targets), block_holds)
    return f"{' / '.join(parts)} over {len(targets)} targets; {fmt_blocks(k, n)}", worst(*verdicts)


def block_p(run, target, a, b):
    """The paired t-test's p in each block of BLOCK trials, by `aspomdp stats` (its blocks as
    points)."""
    rows = run.rows
    rows = rows[rows.target_classes == target].copy()
    rows = rows[rows.trial < (rows.trial.max() + 1) // BLOCK * BLOCK]
    if rows.empty:
        return []
    rows["point"] = rows.trial // BLOCK
    return [(q["mean_diff"], q["p_t"]) for q in paired_tests(rows, a, b, "time")]


def table1_significance(r, w):
    run = read_run(r, "table1" + w)
    parts, verdicts = [], []
    for target in TABLE1_TARGETS:
        diff, p = run.pair_est("pomdp_only", "asp_pomdp", "time", target_classes=target)
        verdicts.append(direction(diff))
        blocks = block_p(run, target, "pomdp_only", "asp_pomdp")
        k = sum(d > 0 and q < 0.05 for d, q in blocks)
        parts.append(f"{target} {fmt_p(p)} (p < 0.05 in {k} of {len(blocks)} blocks of {BLOCK})")
    return "; ".join(parts), worst(*verdicts)


CLAIMS = [
    (
        "Fig. 4",
        'no defaults, all knowledge: "it can correctly infer the room location of the target"',
        "≈ 1",
        fig4_all_knowledge,
    ),
    (
        "Fig. 4",
        "no defaults: accuracy decreases as knowledge decreases",
        "yes",
        fig4_falls_with_less_knowledge,
    ),
    ("Fig. 4", "no defaults, 40 % knowledge: top-1", "≈ 0.7", fig4_forty_top1),
    ("Fig. 4", "40 % knowledge: the true room in the top two", "≈ 0.9", fig4_forty_top2),
    ("Fig. 4", "defaults improve accuracy, most at small knowledge", "yes", fig4_defaults_help),
    (
        "Fig. 4",
        "with defaults, accuracy grows with knowledge (the figure)",
        "yes",
        fig4_defaults_grow,
    ),
    ("Fig. 5", "ASP+POMDP more accurate than POMDP only (100-unit limit)", "yes", fig5_accuracy_up),
    ("Fig. 5", "ASP+POMDP faster; paired test at 40 %, 1000 trials", "p < 1e-24", fig5_time_down),
    (
        "Fig. 5",
        "accuracy steadily improves with knowledge (100 units; 0 % … 100 %)",
        "yes",
        fig5_steadily,
    ),
    (
        "Fig. 5",
        "all knowledge: accuracy at 100 units, errors at cell edges",
        "0.96, edges",
        fig5_all_knowledge,
    ),
    ("Fig. 6", "dynamic KB: error ≤ 4 cells", "≈ 80 %", fig6_share("dynamic_kb", 0.80)),
    ("Fig. 6", "trust factor: error ≤ 4 cells", "66 %", fig6_share("trust_factor", 0.66)),
    (
        "Fig. 6",
        "even the static KB beats the trust factor",
        "yes",
        fig6_beats("static_kb", "trust_factor"),
    ),
    (
        "Fig. 6",
        "paired p, dynamic KB vs trust factor",
        "3.9e-69",
        fig6_p("dynamic_kb", "trust_factor"),
    ),
    ("Fig. 6", "paired p, dynamic vs static KB", "1.3e-9", fig6_p("dynamic_kb", "static_kb")),
    (
        "Fig. 6",
        "paired p, static KB vs trust factor",
        "2.4e-30",
        fig6_p("static_kb", "trust_factor"),
    ),
    ("§III-C2", "observation reuse vs discard: higher accuracy, lower time", "yes", reuse),
    (
        "Fig. 7",
        "all three approaches: significantly lower time than the baseline",
        "yes",
        fig7_faster,
    ),
    ("Fig. 7", "… and (indirectly) higher accuracy", "yes", fig7_more_accurate),
    ("Fig. 7", "accuracy 0.85: baseline / sampling", "≈ 85 / ≈ 67 units", fig7_headline),
    (
        "Fig. 7",
        "expectation fastest and least accurate, upper bound slowest and most accurate, sampling "
        "between",
        "yes",
        fig7_order,
    ),
    (
        "Fig. 7",
        "sampling and upper bound perform better (they use the beta's variance)",
        "yes",
        fig7_variance_pays,
    ),
    ("Fig. 8", "expectation does not change with the variance", "yes", fig8_expectation_flat),
    (
        "Fig. 8",
        "lower variance, shorter time: upper bound and sampling",
        "yes",
        fig8_variance_shortens,
    ),
    (
        "Fig. 8",
        "upper bound and sampling approach expectation with more historical data",
        "yes",
        fig8_towards_expectation,
    ),
    (
        "Table I",
        "microwave: heuristic, time factor",
        "2.96",
        table1_factor("microwave", "heuristic", 2.96),
    ),
    ("Table I", "microwave: POMDP only", "1.96", table1_factor("microwave", "pomdp_only", 1.96)),
    ("Table I", "humanoid: heuristic", "1.78", table1_factor("humanoid", "heuristic", 1.78)),
    ("Table I", "humanoid: POMDP only", "1.32", table1_factor("humanoid", "pomdp_only", 1.32)),
    (
        "Table I",
        "order: heuristic slower than POMDP only, slower than ASP+POMDP",
        "yes",
        table1_order,
    ),
    (
        "Table I",
        "mean factors over all targets: heuristic / POMDP only",
        "≈ 2.4 / ≈ 1.6",
        table1_means,
    ),
    ("Table I", "POMDP only vs ASP+POMDP significant", "p ∈ [0.008, 0.03]", table1_significance),
]


# (column title, configuration suffix, robot): see the module's docstring.
COLUMNS = [
    ("clustered world (the paper's simulation)", "", ""),
    ("independent world", "_independent", ""),
    ("camera world, independent-look robot", "_camera", ""),
    ("camera world, correlation-aware robot", "_camera", "_correlated"),
]


def measure(claim, results, world, robot, runs=None):
    """The claim in one column: (text, verdict), or ("not run (...)", None) when its run is
    missing."""
    return measure_reading(claim, Reading(results, robot, runs=runs), world)


def measure_reading(claim, reading, world):
    try:
        return claim(reading, world)
    except (FileNotFoundError, KeyError, StopIteration) as e:
        return f"not run ({type(e).__name__}: {e})", None


def not_run_reason(text):
    """measure()'s "not run (...)" as a clause: a missing file by its path."""
    reason = text[len("not run (") : -1] if text.startswith("not run (") else text
    missing = re.fullmatch(r"FileNotFoundError: \[Errno \d+\] [^:]*: '(.*)'", reason)
    return f"{missing.group(1)}: no such file" if missing else reason


def main():
    results = results_dir("claims", __doc__)
    if results is None:
        return
    try:
        table(results)
    except InputError as e:
        fail(e)


def robustness_axes():
    """configs/robustness.json's axes (none if the file is absent)."""
    path = os.path.join(REPOSITORY, "configs", "robustness.json")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)["axes"]
    except FileNotFoundError:
        return []
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise InputError(f"{path}: cannot read its axes ({e})")


def measure_at(claim, results, axis, point, runs):
    """The clustered world's verdict at one robustness point other than ours."""
    runs_here = "set" in point or "domain" in point
    at = {
        "folder": os.path.join(results, "robustness", axis["axis"], point["point"]),
        "experiments": set(axis.get("experiments", [])) if runs_here else set(),
        "read": point.get("read", {}),
        "strategies": point.get("strategies", {}),
    }
    return measure_reading(claim, Reading(results, "", at, runs), "")[1]


def grouped(points):
    """[(label, verdict)] in the range's order as "differs at ×0.5–×1, holds at ×1.5–×2"."""
    runs = []
    for label, verdict in points:
        if runs and runs[-1][0] == verdict:
            runs[-1][2] = label
        else:
            runs.append([verdict, label, label])
    return ", ".join(f"{v} at {a}" + (f"–{b}" if b != a else "") for v, a, b in runs)


def over_the_range(claim, results, axes, runs=None):
    """The row's verdict over every axis: (cell text, summary verdict). The summary holds (or
    differs, or is close) only where every measured point of every axis agrees; "depends" where
    a value's range moves it."""
    runs = {} if runs is None else runs
    reading = Reading(results, "", runs=runs)
    base = measure_reading(claim, reading, "")[1]
    if base is None:
        return "–", None
    reads, strategies = reading.opened, reading.opened_strategies
    changed, settled, unmeasured, open_points, kinds = [], [], [], [], {kind(base)}
    for axis in axes:
        points = []
        for point in axis["points"]:
            touched = reads & (set(axis.get("experiments", [])) | set(point.get("read", {})))
            untouched = not touched and not (set(point.get("strategies", {})) & strategies)
            v = (
                base
                if untouched or point.get("base")
                else measure_at(claim, results, axis, point, runs)
            )
            if v is None:
                unmeasured.append(f"{axis['title']} {point['label']}")
            else:
                points.append((point["label"], kind(v)))
                if kind(v) == UNDECIDED and not untouched and not point.get("base"):
                    open_points.append(f"{axis['title']} {point['label']}")
        decided = {v for _, v in points} - {UNDECIDED}
        if len(decided) > 1:
            changed.append(f"{axis['title']}: {grouped(points)}")
        elif decided:
            settled.append(f"{axis['title']}: {grouped(points)}")
        kinds |= {v for _, v in points}
    if kind(base) == UNDECIDED:
        open_points.insert(0, "our values")
    decided = kinds - {UNDECIDED}
    if len(decided) > 1:
        # Two decided verdicts on two axes, ours undecided: each axis's points say which.
        text, summary = "; ".join(changed or settled), "depends"
    elif not open_points and kind(base) != UNDECIDED:
        text, summary = f"{kind(base)} throughout", kind(base)
    elif decided:
        text, summary = (
            f"{decided.pop()} wherever decided; undecided at {', '.join(open_points)}",
            UNDECIDED,
        )
    else:
        text, summary = "undecided throughout", UNDECIDED
    if unmeasured:
        text += f" (not run: {', '.join(unmeasured)})"
    return text, summary


def table(results):
    axes = robustness_axes()
    ranged = axes and os.path.isdir(os.path.join(results, "robustness"))
    lines = [
        "| # | figure | claim | paper | "
        + " | ".join(f"ours, {title}" for title, _, _ in COLUMNS)
        + " | verdict ("
        + " / ".join(
            title.split(",")[0].split(" (")[0] + ("" if not robot else ", correlated")
            for title, _, robot in COLUMNS
        )
        + ") | clustered world over the range |",
        "|---|---|---|---|" + "---|" * len(COLUMNS) + "---|---|",
    ]
    counts = [{} for _ in COLUMNS]
    range_counts = {}
    first_missing = None
    runs = {}  # every run read, shared by every row, column and point
    for i, (figure, claim, paper, measure_claim) in enumerate(CLAIMS, 1):
        cells, verdicts = [], []
        for c, (_, world, robot) in enumerate(COLUMNS):
            text, verdict = measure(measure_claim, results, world, robot, runs)
            if verdict is None and first_missing is None:
                first_missing = not_run_reason(text)
            if verdict is None and world == "_camera":
                text = "–"  # the camera world runs Fig. 5, Fig. 7 and Table I only
            cells.append(text)
            verdicts.append(verdict or "–")
            if verdict:
                counts[c][kind(verdict)] = counts[c].get(kind(verdict), 0) + 1
        verdict_text = " / ".join(f"**{v}**" if kind(v) == DIFFERS else v for v in verdicts)
        if ranged:
            range_text, range_verdict = over_the_range(measure_claim, results, axes, runs)
            if range_verdict:
                range_counts[range_verdict] = range_counts.get(range_verdict, 0) + 1
        else:
            range_text = "not run (scripts/robustness)"
        lines.append(
            f"| {i} | {figure} | {claim} | {paper} | "
            + " | ".join(cells)
            + f" | {verdict_text} | {range_text} |"
        )

    def tally(c):
        return ", ".join(f"{counts[c].get(v, 0)} {v}" for v in (HOLDS, CLOSE, DIFFERS, UNDECIDED))

    # A table of nothing but "not run" is almost always the wrong folder: refused, not written.
    if not any(counts):
        raise InputError(
            f"{results}: nothing measured: none of the {len(CLAIMS)} claims found its run "
            f"(the first: {first_missing}); nothing written"
        )
    lines += [""] + [
        f"{title[0].upper() + title[1:]}: {tally(c)}." for c, (title, _, _) in enumerate(COLUMNS)
    ]
    if ranged:
        lines.append(
            "Clustered world over the range: "
            + ", ".join(
                f"{range_counts.get(v, 0)} {v}"
                for v in (HOLDS, CLOSE, DIFFERS, UNDECIDED, "depends")
            )
            + " (holds, close, differs: the same at every point of every range; undecided: the "
            "same "
            "wherever decided, undecided at some point; depends: two verdicts, each decided, at "
            "two "
            "points of a range)."
        )
    text = "\n".join(lines) + "\n"
    write_text(os.path.join(results, "claims.md"), text)
    print(text)


if __name__ == "__main__":
    main()
