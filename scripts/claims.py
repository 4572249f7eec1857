"""Every quantitative and qualitative claim of the paper's §IV-A and §III-C2, measured on a
results directory with a verdict each, in four columns:
  clustered   -- the paper's simulation (learned perception: each look drawn afresh from the
                 learned models) with class-clustered placement: configs/<experiment>.json
  independent -- the same with independent placement: <experiment>_independent.json
  camera      -- the camera world (a geometric camera over positions fixed for the trial:
                 correlated looks), the paper's robot, which takes looks as independent:
                 <experiment>_camera.json, where that configuration exists
  camera, correlated -- the same runs' correlation-aware robot (strategies named *_correlated
                 stand in for their namesakes)

Usage: scripts/claims [RESULTS_DIR]   (default: the repository's results; writes RESULTS_DIR/claims.md
       and prints it). A results directory none of whose claims could be measured, or with a
       summary.json that cannot be read, is refused (one line on stderr, exit 2, nothing written).

Verdicts (defined once, applied by the code below):
  holds   -- every part of the claim holds: a number the paper gives "≈ x" is within the
             tolerance (0.05 for accuracies and shares, 15 % for times and time factors); a
             direction the paper states has our sign and is significant (paired p < 0.05) where
             it compares two strategies; a p-value the paper reports is matched by the same sign
             and p < 0.001 (the paper's are all below 1e-8; their size depends on noise levels
             and trial counts it does not give).
  close   -- every part has the paper's direction, and numbers lie within twice the tolerance,
             or a direction holds without significance.
  differs -- anything else.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import pandas as pd

from results_dir import REPOSITORY, results_dir

HOLDS, CLOSE, DIFFERS = "holds", "close", "differs"
RANK = {HOLDS: 0, CLOSE: 1, DIFFERS: 2}
CLI = os.environ.get("ASPOMDP_CLI") or os.path.join(REPOSITORY, "build", "experiments", "aspomdp")
_METRICS = None


class InputError(Exception):
    """A results directory or tool that cannot be read: the whole table is refused, where a
    missing run only leaves its claims "not run" (measure() does not catch this)."""


def run_cli(*args):
    """aspomdp's stdout; its refusal (its own one-line message) as an InputError."""
    try:
        done = subprocess.run([CLI, *args], capture_output=True, text=True)
    except OSError as e:
        raise InputError(f"{CLI}: cannot run it ({e.strerror}); build it with scripts/build or set ASPOMDP_CLI")
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines() or [f"exit code {done.returncode}"]
        raise InputError(f"aspomdp {args[0]} failed: {lines[-1]}")
    return done.stdout


def metric_table():
    """The metrics as the program defines them (`aspomdp metrics --json`): {name: its row}."""
    global _METRICS
    if _METRICS is None:
        try:
            _METRICS = {m["name"]: m for m in json.loads(run_cli("metrics", "--json"))}
        except (ValueError, TypeError, KeyError) as e:
            raise InputError(f"{CLI} metrics --json: not the metric table ({e})")
    return _METRICS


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
        raise InputError(f"{path}: malformed JSON at line {e.lineno}, column {e.colno}: {e.msg} (a truncated file?)")
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read it ({getattr(e, 'strerror', None) or e})")
    if not isinstance(summary, dict):
        raise InputError(f"{path}: not an aspomdp summary (a JSON {type(summary).__name__}, not an object)")
    for key in ("points", "pairs"):
        if not isinstance(summary.get(key), list):
            raise InputError(f"{path}: not an aspomdp summary (no \"{key}\" list)")
    for p in summary["points"]:
        if not (isinstance(p, dict) and isinstance(p.get("point"), dict) and isinstance(p.get("strategies"), dict)):
            raise InputError(f"{path}: not an aspomdp summary (a point without \"point\" and \"strategies\")")
    for q in summary["pairs"]:
        if not (isinstance(q, dict) and isinstance(q.get("a"), str) and isinstance(q.get("b"), str)):
            raise InputError(f"{path}: not an aspomdp summary (a pair without \"a\" and \"b\")")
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
                    raise InputError(f"{path}: its last line is cut short (no newline at its end): a truncated file?")
        return pd.read_csv(path)
    except FileNotFoundError:
        raise
    except (OSError, ValueError, pd.errors.ParserError) as e:
        raise InputError(f"{path}: cannot read it ({getattr(e, 'strerror', None) or str(e).strip().splitlines()[0]})")


def check_metric(metric, paired=False):
    """A claim reads only what summary.json holds: a metric of the table, paired where it pairs."""
    table = metric_table()
    if metric not in table:
        raise KeyError(f"{metric!r} is not a metric of summary.json (aspomdp metrics: {', '.join(table)})")
    if paired and not table[metric]["paired"]:
        raise KeyError(f"{metric!r} has no paired tests in summary.json (aspomdp metrics)")


def worst(*verdicts):
    return max(verdicts, key=lambda v: RANK[v])


def near(ours, paper, tolerance):
    """A number against the paper's "≈ paper", absolute tolerance."""
    if ours is None or (isinstance(ours, float) and math.isnan(ours)):
        return DIFFERS
    gap = abs(ours - paper)
    return HOLDS if gap <= tolerance else CLOSE if gap <= 2 * tolerance else DIFFERS


def near_relative(ours, paper, share=0.15):
    return near(ours, paper, share * abs(paper))


def direction(difference, p, wanted_sign=1):
    """A stated direction between two strategies: our mean difference's sign and its paired p."""
    if difference * wanted_sign <= 0:
        return DIFFERS
    return HOLDS if p < 0.05 else CLOSE


def reported_p(difference, p, wanted_sign=1):
    if difference * wanted_sign <= 0:
        return DIFFERS
    return HOLDS if p < 1e-3 else CLOSE if p < 0.05 else DIFFERS


# The robot of the column being measured: "" for each strategy as named, "_correlated" to read
# each strategy X from its correlation-aware twin X_correlated where the run has one (a
# strategy without a twin, the greedy heuristic, has no look model and stands for both).
ROBOT = ""


def _renaming(names):
    """{name in the run: name the claims read} for the column's robot; twins replaced."""
    if not ROBOT:
        return {n: n for n in names}
    out = {}
    for n in names:
        if n.endswith(ROBOT):
            out[n] = n[:-len(ROBOT)]
        elif n + ROBOT not in names:
            out[n] = n
    return out


class Run:
    """One experiment's summary.json and trials.csv, its strategies renamed for the column's robot."""

    def __init__(self, results, name):
        self.name = name
        self.dir = os.path.join(results, name)
        self.summary = read_summary(os.path.join(self.dir, "summary.json"))
        names = {k for p in self.summary["points"] for k in p["strategies"]}
        self.renaming = _renaming(names)
        for p in self.summary["points"]:
            p["strategies"] = {self.renaming[k]: v for k, v in p["strategies"].items() if k in self.renaming}
        self.summary["pairs"] = [dict(q, a=self.renaming[q["a"]], b=self.renaming[q["b"]]) for q in self.summary["pairs"]
                                 if q["a"] in self.renaming and q["b"] in self.renaming]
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
            if all(abs(p["point"].get(k, math.nan) - v) < 1e-9 for k, v in where.items()):
                return i, p
        raise KeyError(f"{self.name}: no point {where}")

    def mean(self, strategy, metric, **where):
        check_metric(metric)
        return self.point(**where)[1]["strategies"][strategy][metric]["mean"]

    def stat(self, strategy, metric, **where):
        check_metric(metric)
        return self.point(**where)[1]["strategies"][strategy][metric]

    def pair(self, a, b, metric, **where):
        check_metric(metric, paired=True)
        point = self.point(**where)[1]["point"]
        for p in self.summary["pairs"]:
            if p["point"] == point and p["metric"] == metric and {p["a"], p["b"]} == {a, b}:
                sign = 1 if p["a"] == a else -1
                return sign * p["mean_diff"], p["p_t"]
        raise KeyError(f"{self.name}: no pair {a}, {b}, {metric}")

    def values(self, axis):
        return sorted({p["point"][axis] for p in self.summary["points"]})


def first_pairs_p(run, a, b, metric, trials, **where):
    """The paired t-test on the first `trials` pairs of a point, by `aspomdp stats` (the tool's
    own tested statistics) on a filtered copy of trials.csv."""
    rows = run.rows
    for k, v in where.items():
        rows = rows[(rows[k] - v).abs() < 1e-9]
    rows = rows[rows["trial"] < trials]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "trials.csv")
        rows.to_csv(path, index=False)
        out = run_cli("stats", path, "--metric", metric, "--pair", f"{a},{b}")
    result = json.loads(out)[0]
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
    run = Run(r, "fig4" + w)
    top1 = run.mean("asp_no_defaults", "top1_correct", knowledge=1.0)
    return f"top-1 {fmt(top1)}", near(top1, 1.0, 0.05)


def fig4_falls_with_less_knowledge(r, w):
    run = Run(r, "fig4" + w)
    levels = run.values("knowledge")
    top1 = [run.mean("asp_no_defaults", "top1_correct", knowledge=k) for k in levels]
    steps_ok = all(b >= a - 0.02 for a, b in zip(top1, top1[1:]))
    verdict = HOLDS if steps_ok and top1[-1] - top1[0] > 0.1 else DIFFERS
    return f"top-1 {fmt(top1[0])} at 0 % → {fmt(top1[len(top1) // 2])} at {levels[len(levels) // 2]:.0%} → {fmt(top1[-1])} at 100 %", verdict


def fig4_forty_top1(r, w):
    top1 = Run(r, "fig4" + w).mean("asp_no_defaults", "top1_correct", knowledge=0.4)
    return f"{fmt(top1)}", near(top1, 0.7, 0.05)


def fig4_forty_top2(r, w):
    top2 = Run(r, "fig4" + w).mean("asp_no_defaults", "top2_correct", knowledge=0.4)
    return f"{fmt(top2)}", near(top2, 0.9, 0.05)


def fig4_defaults_help(r, w):
    run = Run(r, "fig4" + w)
    levels = run.values("knowledge")
    gains = [run.mean("asp_defaults", "top1_correct", knowledge=k) - run.mean("asp_no_defaults", "top1_correct", knowledge=k)
             for k in levels]
    everywhere = all(g >= -0.01 for g in gains[:-1])
    most_at_low = gains[0] == max(gains)
    hurt = [f"{k:.0%}" for k, g in zip(levels, gains) if g < -0.01]
    text = f"gain {fmt(gains[0], 2)} at 0 %, {fmt(gains[len(gains) // 2], 2)} at {levels[len(levels) // 2]:.0%}, {fmt(gains[-1], 2)} at 100 %"
    if hurt:
        text += f"; defaults cost accuracy at {', '.join(hurt)}"
    return text, HOLDS if everywhere and most_at_low else CLOSE if most_at_low else DIFFERS


def fig4_defaults_grow(r, w):
    run = Run(r, "fig4" + w)
    low, high = run.mean("asp_defaults", "top1_correct", knowledge=0.0), run.mean("asp_defaults", "top1_correct", knowledge=1.0)
    n = run.stat("asp_defaults", "top1_correct", knowledge=0.0)["n"]
    se = math.sqrt(low * (1 - low) / n + high * (1 - high) / n)
    return f"{fmt(low)} → {fmt(high)}", HOLDS if high - low > 2 * se else DIFFERS


def fig5_accuracy_up(r, w):
    run = Run(r, "fig5" + w)
    diff, p = run.pair("asp_pomdp", "pomdp_only", "accuracy", knowledge=0.4, time_limit=100)
    return (f"at 40 %, 100 units: {fmt(run.mean('asp_pomdp', 'accuracy', knowledge=0.4, time_limit=100))} vs "
            f"{fmt(run.mean('pomdp_only', 'accuracy', knowledge=0.4, time_limit=100))} (p_t {fmt_p(p)})"), direction(diff, p)


def fig5_time_down(r, w):
    run = Run(r, "fig5" + w)
    long_limit = max(run.values("time_limit"))
    diff, p = first_pairs_p(run, "asp_pomdp", "pomdp_only", "time", 1000, knowledge=0.4, time_limit=long_limit)
    verdict = HOLDS if diff < 0 and p < 1e-24 else CLOSE if diff < 0 and p < 0.05 else DIFFERS
    return (f"{fmt(run.mean('asp_pomdp', 'time', knowledge=0.4, time_limit=long_limit), 1)} vs "
            f"{fmt(run.mean('pomdp_only', 'time', knowledge=0.4, time_limit=long_limit), 1)} units; first 1000 pairs p_t {fmt_p(p)}"), verdict


def fig5_steadily(r, w):
    run = Run(r, "fig5" + w)
    levels = run.values("knowledge")
    acc = [run.mean("asp_pomdp", "accuracy", knowledge=k, time_limit=100) for k in levels]
    ok = all(b >= a - 0.02 for a, b in zip(acc, acc[1:])) and acc[-1] - acc[0] > 0.05
    return " → ".join(fmt(a, 2) for a in acc), HOLDS if ok else DIFFERS


def fig5_all_knowledge(r, w):
    run = Run(r, "fig5" + w)
    acc = run.mean("asp_pomdp", "accuracy", knowledge=1.0, time_limit=100)
    rows = run.rows
    rows = rows[(rows.strategy == "asp_pomdp") & ((rows.knowledge - 1.0).abs() < 1e-9) & (rows.time_limit == 100)]
    wrong = rows[rows.error_cells > 1e-9]
    neighbour = (wrong.error_cells <= 1.5).mean() if len(wrong) else float("nan")
    timed_out = (rows.terminated_by == "time_limit").mean()
    # Both parts: the accuracy, and that the errors are a neighbouring cell's ("close to the
    # edge of two or more cells"): at least 90 % of the wrong answers one cell off.
    verdict = worst(near(acc, 0.96, 0.05), HOLDS if neighbour >= 0.9 else CLOSE if neighbour >= 0.75 else DIFFERS)
    return (f"{fmt(acc)}; {100 * len(wrong) / len(rows):.0f} % of trials wrong, {100 * neighbour:.0f} % of those a "
            f"neighbour cell; {100 * timed_out:.0f} % at the limit"), verdict


def fig6_share(strategy, paper):
    def claim(r, w):
        run = Run(r, "fig6" + w)
        rows = run.rows
        errors = rows[rows.strategy == strategy].error_cells
        share = (errors <= 4).mean()
        return f"{100 * share:.1f} % (n = {len(errors)})", near(share, paper, 0.05)
    return claim


def fig6_static_beats_trust(r, w):
    run = Run(r, "fig6" + w)
    rows = run.rows
    share = {s: (rows[rows.strategy == s].error_cells <= 4).mean() for s in ("static_kb", "trust_factor")}
    diff, p = run.pair("static_kb", "trust_factor", "error_cells")
    return (f"≤ 4 cells {100 * share['static_kb']:.1f} % vs {100 * share['trust_factor']:.1f} %; error {fmt(diff, 2)} cells, "
            f"p_t {fmt_p(p)}"), worst(direction(-diff, p), HOLDS if share["static_kb"] > share["trust_factor"] else DIFFERS)


def fig6_p(a, b):
    def claim(r, w):
        diff, p = Run(r, "fig6" + w).pair(a, b, "error_cells")
        return f"p_t {fmt_p(p)} (error {fmt(diff, 2)} cells)", reported_p(-diff, p)
    return claim


def reuse(r, w):
    run = Run(r, "ablation_reuse" + w)
    da, pa = run.pair("reuse", "discard", "accuracy")
    dt, pt = run.pair("reuse", "discard", "time")
    return (f"accuracy {fmt(run.mean('reuse', 'accuracy'))} vs {fmt(run.mean('discard', 'accuracy'))} (p {fmt_p(pa)}), time "
            f"{fmt(run.mean('reuse', 'time'), 1)} vs {fmt(run.mean('discard', 'time'), 1)} (p {fmt_p(pt)})"), worst(direction(da, pa), direction(-dt, pt))


APPROACHES = ("expectation", "upper_bound", "sampling")


def fig7_run(r, w):
    run = Run(r, "fig7" + w)
    largest = max(run.values("time_limit"))
    baseline = [(run.mean("baseline", "time", time_limit=t), run.mean("baseline", "accuracy", time_limit=t))
                for t in run.values("time_limit")]
    return run, largest, baseline


def fig7_faster(r, w):
    run, largest, _ = fig7_run(r, w)
    parts, verdicts = [], []
    for a in APPROACHES:
        diff, p = run.pair(a, "baseline", "time", time_limit=largest)
        parts.append(f"{a} {fmt(-diff, 1)}")
        verdicts.append(direction(-diff, p))
    return f"time saved at the {largest:g} limit: " + ", ".join(parts) + " units", worst(*verdicts)


def fig7_more_accurate(r, w):
    run, largest, baseline = fig7_run(r, w)
    parts, verdicts = [], []
    for a in APPROACHES:
        t, acc = run.mean(a, "time", time_limit=largest), run.mean(a, "accuracy", time_limit=largest)
        on_curve = interpolate(baseline, t)
        gain = acc - on_curve if on_curve is not None else float("nan")
        parts.append(f"{a} {gain:+.3f}")
        verdicts.append(HOLDS if gain > 0.01 else CLOSE if gain > 0 else DIFFERS)
    return "accuracy over the baseline's curve at equal time: " + ", ".join(parts), worst(*verdicts)


def fig7_headline(r, w):
    run, _, baseline = fig7_run(r, w)
    sampling = [(run.mean("sampling", "accuracy", time_limit=t), run.mean("sampling", "time", time_limit=t))
                for t in run.values("time_limit")]
    t_base = interpolate([(a, t) for t, a in baseline], 0.85)
    t_samp = interpolate(sampling, 0.85)
    best = max(a for a, _ in sampling)
    text = f"baseline {fmt(t_base, 0)}, sampling {fmt(t_samp, 0)} units"
    if t_samp is None:
        text += f" (sampling never reaches 0.85: at most {fmt(best)})"
    return text, worst(near_relative(t_base, 85), near_relative(t_samp, 67))


def fig7_order(r, w):
    run, largest, _ = fig7_run(r, w)
    t = {a: run.mean(a, "time", time_limit=largest) for a in APPROACHES}
    acc = {a: run.mean(a, "accuracy", time_limit=largest) for a in APPROACHES}
    ok = t["expectation"] < t["sampling"] < t["upper_bound"] and acc["expectation"] < acc["sampling"] < acc["upper_bound"]
    return ("time " + " < ".join(f"{fmt(t[a], 1)}" for a in APPROACHES[::2] + APPROACHES[1:2]) +
            ", accuracy " + " < ".join(f"{fmt(acc[a])}" for a in APPROACHES[::2] + APPROACHES[1:2]) +
            " (expectation, sampling, upper bound)"), HOLDS if ok else DIFFERS


def fig7_variance_pays(r, w):
    run, largest, baseline = fig7_run(r, w)

    def gain(a):
        on_curve = interpolate(baseline, run.mean(a, "time", time_limit=largest))
        return run.mean(a, "accuracy", time_limit=largest) - on_curve if on_curve is not None else float("nan")

    g = {a: gain(a) for a in APPROACHES}
    # "Better" beyond noise: an accuracy mean's standard error at 5000 trials is ~0.005.
    margin = min(g["sampling"], g["upper_bound"]) - g["expectation"]
    verdict = HOLDS if margin > 0.005 else CLOSE if margin > 0 else DIFFERS
    return ", ".join(f"{a} {g[a]:+.3f}" for a in APPROACHES) + " over the baseline's curve", verdict


SETS = [(3, 1), (6, 2), (30, 10)]


def fig8_times(run, strategy):
    return [run.stat(strategy, "time", beta_alpha=a, beta_beta=b) for a, b in SETS]


def fig8_expectation_flat(r, w):
    run = Run(r, "fig8" + w)
    times = fig8_times(run, "expectation")
    overlap = max(t["ci95"][0] for t in times) <= min(t["ci95"][1] for t in times)
    return " / ".join(fmt(t["mean"], 1) for t in times), HOLDS if overlap else DIFFERS


def fig8_variance_shortens(r, w):
    run = Run(r, "fig8" + w)
    parts, verdicts = [], []
    for s in ("upper_bound", "sampling"):
        times = fig8_times(run, s)
        falling = all(b["mean"] < a["mean"] for a, b in zip(times, times[1:]))
        beyond = times[-1]["ci95"][1] < times[0]["ci95"][0]
        verdicts.append(HOLDS if falling and beyond else CLOSE if beyond else DIFFERS)
        parts.append(f"{s} " + " → ".join(fmt(t["mean"], 1) for t in times))
    return "; ".join(parts), worst(*verdicts)


def fig8_towards_expectation(r, w):
    run = Run(r, "fig8" + w)
    e = fig8_times(run, "expectation")
    gaps = {s: [t["mean"] - x["mean"] for t, x in zip(fig8_times(run, s), e)] for s in ("upper_bound", "sampling")}
    ok = all(g[-1] < g[0] for g in gaps.values())
    return "; ".join(f"{s} − expectation {fmt(g[0], 1)} → {fmt(g[-1], 1)}" for s, g in gaps.items()), HOLDS if ok else DIFFERS


def table1_factor(target, strategy, paper):
    def claim(r, w):
        run = Run(r, "table1" + w)
        point = next(p for p in run.summary["points"] if p["point"]["target_classes"] == target)
        st = point["strategies"]
        factor = st[strategy]["time"]["mean"] / st["asp_pomdp"]["time"]["mean"]
        p = next(q["p_t"] for q in run.summary["pairs"]
                 if q["point"] == point["point"] and q["metric"] == "time" and {q["a"], q["b"]} == {strategy, "asp_pomdp"})
        text = f"{fmt(factor, 2)} (p_t {fmt_p(p)})"
        if strategy == "heuristic":
            asp = st["heuristic_asp"]["time"]["mean"] / st["asp_pomdp"]["time"]["mean"]
            text += f"; with the answer-set prior {fmt(asp, 2)}"
        return text, near_relative(factor, paper)
    return claim


def table1_order(r, w):
    parts, verdicts = [], []
    for target in ("microwave", "humanoid"):
        run = Run(r, "table1" + w)
        st = next(p for p in run.summary["points"] if p["point"]["target_classes"] == target)["strategies"]
        t = {s: st[s]["time"]["mean"] for s in ("heuristic", "pomdp_only", "asp_pomdp")}
        ok = t["heuristic"] > t["pomdp_only"] > t["asp_pomdp"]
        reversed_ = " (heuristic faster than POMDP only: reversed)" if t["heuristic"] < t["pomdp_only"] else ""
        parts.append(f"{target}: {'yes' if ok else 'no'}{reversed_}")
        verdicts.append(HOLDS if ok else DIFFERS)
    return "; ".join(parts), worst(*verdicts)


def table1_means(r, w):
    run = Run(r, "table1_all_targets" + w)
    factors = {"heuristic": [], "pomdp_only": []}
    for p in run.summary["points"]:
        st = p["strategies"]
        for s in factors:
            factors[s].append(st[s]["time"]["mean"] / st["asp_pomdp"]["time"]["mean"])
    mean = {s: sum(v) / len(v) for s, v in factors.items()}
    return (f"{fmt(mean['heuristic'], 2)} / {fmt(mean['pomdp_only'], 2)} over {len(factors['heuristic'])} targets"), \
        worst(near_relative(mean["heuristic"], 2.4), near_relative(mean["pomdp_only"], 1.6))


def table1_significance(r, w):
    run = Run(r, "table1" + w)
    ps = []
    for p in run.summary["points"]:
        q = next(q for q in run.summary["pairs"]
                 if q["point"] == p["point"] and q["metric"] == "time" and {q["a"], q["b"]} == {"pomdp_only", "asp_pomdp"})
        sign = 1 if q["a"] == "pomdp_only" else -1
        ps.append((p["point"]["target_classes"], sign * q["mean_diff"], q["p_t"]))
    return "; ".join(f"{t} {fmt_p(p)}" for t, _, p in ps), worst(*(direction(d, p) for _, d, p in ps))


CLAIMS = [
    ("Fig. 4", "no defaults, all knowledge: \"it can correctly infer the room location of the target\"", "≈ 1", fig4_all_knowledge),
    ("Fig. 4", "no defaults: accuracy decreases as knowledge decreases", "yes", fig4_falls_with_less_knowledge),
    ("Fig. 4", "no defaults, 40 % knowledge: top-1", "≈ 0.7", fig4_forty_top1),
    ("Fig. 4", "40 % knowledge: the true room in the top two", "≈ 0.9", fig4_forty_top2),
    ("Fig. 4", "defaults improve accuracy, most at small knowledge", "yes", fig4_defaults_help),
    ("Fig. 4", "with defaults, accuracy grows with knowledge (the figure)", "yes", fig4_defaults_grow),
    ("Fig. 5", "ASP+POMDP more accurate than POMDP only (100-unit limit)", "yes", fig5_accuracy_up),
    ("Fig. 5", "ASP+POMDP faster; paired test at 40 %, 1000 trials", "p < 1e-24", fig5_time_down),
    ("Fig. 5", "accuracy steadily improves with knowledge (100 units; 0 % … 100 %)", "yes", fig5_steadily),
    ("Fig. 5", "all knowledge: accuracy at 100 units, errors at cell edges", "0.96, edges", fig5_all_knowledge),
    ("Fig. 6", "dynamic KB: error ≤ 4 cells", "≈ 80 %", fig6_share("dynamic_kb", 0.80)),
    ("Fig. 6", "trust factor: error ≤ 4 cells", "66 %", fig6_share("trust_factor", 0.66)),
    ("Fig. 6", "even the static KB beats the trust factor", "yes", fig6_static_beats_trust),
    ("Fig. 6", "paired p, dynamic KB vs trust factor", "3.9e-69", fig6_p("dynamic_kb", "trust_factor")),
    ("Fig. 6", "paired p, dynamic vs static KB", "1.3e-9", fig6_p("dynamic_kb", "static_kb")),
    ("Fig. 6", "paired p, static KB vs trust factor", "2.4e-30", fig6_p("static_kb", "trust_factor")),
    ("§III-C2", "observation reuse vs discard: higher accuracy, lower time", "yes", reuse),
    ("Fig. 7", "all three approaches: significantly lower time than the baseline", "yes", fig7_faster),
    ("Fig. 7", "… and (indirectly) higher accuracy", "yes", fig7_more_accurate),
    ("Fig. 7", "accuracy 0.85: baseline / sampling", "≈ 85 / ≈ 67 units", fig7_headline),
    ("Fig. 7", "expectation fastest and least accurate, upper bound slowest and most accurate, sampling between", "yes", fig7_order),
    ("Fig. 7", "sampling and upper bound perform better (they use the beta's variance)", "yes", fig7_variance_pays),
    ("Fig. 8", "expectation does not change with the variance", "yes", fig8_expectation_flat),
    ("Fig. 8", "lower variance, shorter time: upper bound and sampling", "yes", fig8_variance_shortens),
    ("Fig. 8", "upper bound and sampling approach expectation with more historical data", "yes", fig8_towards_expectation),
    ("Table I", "microwave: heuristic, time factor", "2.96", table1_factor("microwave", "heuristic", 2.96)),
    ("Table I", "microwave: POMDP only", "1.96", table1_factor("microwave", "pomdp_only", 1.96)),
    ("Table I", "humanoid: heuristic", "1.78", table1_factor("humanoid", "heuristic", 1.78)),
    ("Table I", "humanoid: POMDP only", "1.32", table1_factor("humanoid", "pomdp_only", 1.32)),
    ("Table I", "order: heuristic slower than POMDP only, slower than ASP+POMDP", "yes", table1_order),
    ("Table I", "mean factors over all targets: heuristic / POMDP only", "≈ 2.4 / ≈ 1.6", table1_means),
    ("Table I", "POMDP only vs ASP+POMDP significant", "p ∈ [0.008, 0.03]", table1_significance),
]


# (column title, configuration suffix, robot): see the module's docstring.
COLUMNS = [
    ("clustered world (the paper's simulation)", "", ""),
    ("independent world", "_independent", ""),
    ("camera world, independent-look robot", "_camera", ""),
    ("camera world, correlation-aware robot", "_camera", "_correlated"),
]


def measure(claim, results, world, robot):
    global ROBOT
    ROBOT = robot
    try:
        return claim(results, world)
    except (FileNotFoundError, KeyError, StopIteration) as e:
        return f"not run ({type(e).__name__}: {e})", None
    finally:
        ROBOT = ""


def fail(message):
    print(f"claims: {message}", file=sys.stderr)
    sys.exit(2)


def write_replacing(path, text):
    """`text` into `path` through a temporary file beside it, so a failed write leaves the old
    file whole; like aspomdp's outputs, a `path` that is not a regular file is not replaced."""
    if os.path.lexists(path) and (os.path.islink(path) or not os.path.isfile(path)):
        raise InputError(f"{path}: exists and is not a regular file; not replacing it")
    fd, temporary = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix="." + os.path.basename(path) + ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp's 0600 would hide the table from the group
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def not_run_reason(text):
    """measure()'s "not run (...)" as a clause: a missing file by its path."""
    reason = text[len("not run ("):-1] if text.startswith("not run (") else text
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


def table(results):
    lines = ["| # | figure | claim | paper | " + " | ".join(f"ours, {title}" for title, _, _ in COLUMNS) +
             " | verdict (" + " / ".join(title.split(",")[0].split(" (")[0] + ("" if not robot else ", correlated")
                                           for title, _, robot in COLUMNS) + ") |",
             "|---|---|---|---|" + "---|" * len(COLUMNS) + "---|"]
    counts = [{} for _ in COLUMNS]
    first_missing = None
    for i, (figure, claim, paper, measure_claim) in enumerate(CLAIMS, 1):
        cells, verdicts = [], []
        for c, (_, world, robot) in enumerate(COLUMNS):
            text, verdict = measure(measure_claim, results, world, robot)
            if verdict is None and first_missing is None:
                first_missing = not_run_reason(text)
            if verdict is None and world == "_camera":
                text = "–"  # the camera world runs Fig. 5, Fig. 7 and Table I only
            cells.append(text)
            verdicts.append(verdict or "–")
            if verdict:
                counts[c][verdict] = counts[c].get(verdict, 0) + 1
        verdict_text = " / ".join(f"**{v}**" if v == DIFFERS else v for v in verdicts)
        lines.append(f"| {i} | {figure} | {claim} | {paper} | " + " | ".join(cells) + f" | {verdict_text} |")

    def tally(c):
        return ", ".join(f"{counts[c].get(v, 0)} {v}" for v in (HOLDS, CLOSE, DIFFERS))

    # A table of nothing but "not run" is almost always the wrong folder: refused, not written.
    if not any(counts):
        raise InputError(f"{results}: nothing measured: none of the {len(CLAIMS)} claims found its run "
                         f"(the first: {first_missing}); nothing written")
    lines += [""] + [f"{title[0].upper() + title[1:]}: {tally(c)}." for c, (title, _, _) in enumerate(COLUMNS)]
    text = "\n".join(lines) + "\n"
    write_replacing(os.path.join(results, "claims.md"), text)
    print(text)


if __name__ == "__main__":
    main()
