"""Figures 4-8, the ablations and the sensitivity runs from aspomdp's summary.json / trials.csv
files, and a figure a metric of any other experiment.

Each paper figure reads RESULTS/<experiment>/ and writes RESULTS/figures/<experiment>.png. Error
bars are the 95 % confidence intervals of summary.json. When RESULTS holds any of the paper's
experiments (configs/paper.json), those not run are skipped with a note, and so are the
figures drawn from trials.csv where it is missing (results/ keeps only the summaries).

Every other experiment, a folder of RESULTS with a summary.json (or RESULTS itself when it has
one), gets RESULTS/figures/<experiment>_<metric>.png for each metric with a value: the swept
parameter with the most values on x (a panel per value of the other swept parameters), a line
a strategy with its 95 % CI, and below it the paired differences from the first strategy
listed that has paired tests; without a sweep a bar a strategy, the differences beside. Titles,
units and the x axis' meaning come from `aspomdp metrics --json` and `aspomdp parameters`
($ASPOMDP_CLI, or build/experiments/aspomdp; without it the names alone). A folder that is
neither is named and skipped.

Usage: scripts/plot [RUN_DIR]   (default: the repository's results). A RUN_DIR that is not a
folder, that holds no experiment at all, or an input that is there but cannot be read (a
summary.json cut short), is refused with one line on stderr and exit 2. Each file is written
whole or not at all.
"""
import csv
import functools
import io
import json
import math
import os
import re
import subprocess
import textwrap
import typing

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.legend_handler import HandlerTuple  # noqa: E402

from results_dir import REPOSITORY, results_dir  # noqa: E402
from script_io import InputError, failing, write_replacing, write_text  # noqa: E402


fail = failing("plot")


def read_json(path):
    """A JSON file that is there; one cut short or unreadable stops the whole run, since a
    figure silently skipped for it would pass for an experiment never made."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        fail(
            f"{path}: malformed JSON at line {e.lineno}, column {e.colno}: {e.msg} (a truncated "
            "file?)"
        )
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read it ({getattr(e, 'strerror', None) or e})")


def load(results, name):
    path = os.path.join(results, name, "summary.json")
    if not os.path.exists(path):
        print(f"plot: {path} missing, skipping {name}")
        return None
    summary = read_json(path)
    if (
        not isinstance(summary, dict)
        or not isinstance(summary.get("points"), list)
        or not summary["points"]
    ):
        fail(f'{path}: not an aspomdp summary (no "points")')
    return summary


def figures_folder(results):
    out = os.path.join(results, "figures")
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        fail(f"{out}: cannot make the folder ({e.strerror})")
    return out


def error_bars(stats):
    """matplotlib's [below, above] error-bar lengths for summary.json statistics: their 95 % CIs."""
    return [[s["mean"] - s["ci95"][0] for s in stats], [s["ci95"][1] - s["mean"] for s in stats]]


def trials_text(counts):
    """'n = 5000' for the trial counts of the points drawn, or 'n = 80–100' where they differ."""
    counts = sorted({int(c) for c in counts if c})
    if not counts:
        return "n = ?"
    return f"n = {counts[0]}" if len(counts) == 1 else f"n = {counts[0]}–{counts[-1]}"


def summary_counts(summary, strategies=None, metrics=None):
    """The per-metric "n" of summary.json over every point, for the strategies and metrics drawn."""
    counts = []
    for p in summary["points"]:
        for name, metrics_of in p["strategies"].items():
            if strategies is not None and name not in strategies:
                continue
            for metric, s in metrics_of.items():
                if (metrics is None or metric in metrics) and isinstance(s, dict) and s.get("n"):
                    counts.append(s["n"])
    return counts


def ci_note(counts, what="error bars"):
    """The note that says what a figure's error bars are."""
    return f"{what}: 95 % CI of the mean, {trials_text(counts)} trials a point"


def series(summary, strategy, metric, axis, where=None):
    xs, stats = [], []
    for p in summary["points"]:
        point = p["point"]
        if where and any(point.get(k) != v for k, v in where.items()):
            continue
        s = p["strategies"][strategy][metric]
        if s["n"] == 0:
            continue
        xs.append(point[axis])
        stats.append(s)
    return xs, [s["mean"] for s in stats], error_bars(stats)


def save(fig, results, name):
    out = figures_folder(results)
    path = os.path.join(out, name + ".png")
    fig.tight_layout()
    # bbox_inches="tight": a legend placed outside the axes is kept in the picture, not cut off,
    # including those left out of tight_layout (legend_below's), named here since it skips them.
    outside = [
        legend
        for legend in [*fig.legends, *(ax.get_legend() for ax in fig.axes)]
        if legend is not None and not legend.get_in_layout()
    ]
    extra = fig.get_default_bbox_extra_artists() + outside if outside else None
    write_replacing(
        path,
        lambda temporary: fig.savefig(
            temporary, dpi=120, format="png", bbox_inches="tight", bbox_extra_artists=extra
        ),
    )
    plt.close(fig)
    print(f"plot: wrote {path}")


# A paper figure drawn again in another world ends its title with the world.
INDEPENDENT = " (independent world)"
CAMERA = " (camera world)"


def fig4(results, spec):
    s = load(results, spec.inputs[0])
    if not s:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for strategy, label, style in [
        ("asp_defaults", "with defaults", "-"),
        ("asp_no_defaults", "without defaults", "--"),
    ]:
        for metric, marker, rank in [
            ("top1_correct", "o", "top-1"),
            ("top2_correct", "s", "top-2"),
        ]:
            x, y, err = series(s, strategy, metric, "knowledge")
            ax.errorbar(
                [100 * v for v in x],
                y,
                yerr=err,
                linestyle=style,
                marker=marker,
                capsize=3,
                label=f"{rank}, {label}",
            )
    ax.set_xlabel("domain knowledge (% of objects with known room)")
    ax.set_ylabel("room-level accuracy (ASP only)")
    ax.set_ylim(0, 1.02)
    ax.set_title("Fig. 4: ASP-only target room accuracy" + spec.world)
    counts = summary_counts(
        s, {"asp_defaults", "asp_no_defaults"}, {"top1_correct", "top2_correct"}
    )
    ax.legend(fontsize=8, title=ci_note(counts), title_fontsize=7)
    ax.grid(alpha=0.3)
    save(fig, results, spec.name)


def fig5(results, spec):
    s = load(results, spec.inputs[0])
    if not s:
        return
    fig, left = plt.subplots(figsize=(6.5, 4))
    right = left.twinx()
    limits = sorted({p["point"]["time_limit"] for p in s["points"]})
    long_limit, short_limit = max(limits), min(limits)
    present = s["points"][0]["strategies"]
    for strategy, label, style in [
        ("asp_pomdp", "ASP+POMDP", "-"),
        ("pomdp_only", "POMDP only", ":"),
        ("asp_pomdp_correlated", "ASP+POMDP, correlated looks", "--"),
        ("pomdp_only_correlated", "POMDP only, correlated looks", "-."),
    ]:
        if strategy not in present:
            continue
        for axis, metric, limit, color, marker in [
            (left, "time", long_limit, "tab:blue", "^"),
            (right, "accuracy", short_limit, "tab:red", "*"),
        ]:
            x, y, err = series(s, strategy, metric, "knowledge", {"time_limit": limit})
            axis.errorbar(
                [100 * v for v in x],
                y,
                yerr=err,
                color=color,
                marker=marker,
                linestyle=style,
                capsize=3,
                label=f"{metric}, {label}",
            )
    left.set_xlabel("domain knowledge (%)")
    left.set_ylabel(f"localization time (simulation units, limit {long_limit:g})", color="tab:blue")
    right.set_ylabel(f"accuracy at {short_limit:g} time units", color="tab:red")
    right.set_ylim(0, 1.02)
    lines = left.get_legend_handles_labels()[0] + right.get_legend_handles_labels()[0]
    labels = left.get_legend_handles_labels()[1] + right.get_legend_handles_labels()[1]
    drawn = {"asp_pomdp", "pomdp_only", "asp_pomdp_correlated", "pomdp_only_correlated"} & set(
        present
    )
    note = ci_note(summary_counts(s, drawn, {"time", "accuracy"}))
    # The legend goes below the axes, clear of the data (and of the right axis' curves, drawn
    # above it).
    fig.set_size_inches(6.5, 5.6 if len(lines) > 4 else 5.0)
    left.legend(
        lines,
        labels,
        fontsize=8,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.15),
        ncol=2,
        title=note,
        title_fontsize=7,
    )
    left.set_title("Fig. 5: ASP+POMDP vs POMDP only" + spec.world)
    left.grid(alpha=0.3)
    save(fig, results, spec.name)


def read_rows(results, name, figure=None):
    """trials.csv's rows, or None (with a note) when it is not there: results/ keeps only the
    summaries, so the figures drawn from trials are skipped there and the others still drawn."""
    path = os.path.join(results, name, "trials.csv")
    if not os.path.lexists(path):
        print(f"plot: {path} missing (scripts/reproduce writes it), skipping {figure or name}")
        return None
    try:
        with open(path, newline="", encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        fail(f"{path}: cannot read it ({e.strerror})")
    if text and not text.endswith("\n"):
        fail(f"{path}: its last line is cut short (no newline at its end): a truncated file?")
    return list(csv.DictReader(io.StringIO(text, newline="")))


def fig6(results, spec):
    run = spec.inputs[0]
    if not load(results, run):
        return
    rows = read_rows(results, run)
    if rows is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    # Both readings of ref. [2]'s merge: the paper does not say whether the fused belief is kept.
    curves = [
        ("dynamic_kb", "dynamic KB"),
        ("static_kb", "static KB"),
        ("trust_factor", "trust factor, fresh merge"),
        ("trust_factor_recursive", "trust factor, recursive merge"),
    ]
    for strategy, label in curves:
        errors = sorted(
            float(r["error_cells"]) for r in rows if r["strategy"] == strategy and r["error_cells"]
        )
        if not errors:
            continue
        n = len(errors)
        cdf = [100 * (i + 1) / n for i in range(n)]
        line = ax.step(errors, cdf, where="post", label=f"{label} (n={n})")[0]
        # 95 % confidence band of the whole curve (Dvoretzky-Kiefer-Wolfowitz).
        half = 100 * math.sqrt(math.log(2 / 0.05) / (2 * n))
        ax.fill_between(
            errors,
            [max(0, c - half) for c in cdf],
            [min(100, c + half) for c in cdf],
            step="post",
            color=line.get_color(),
            alpha=0.15,
            linewidth=0,
        )
    ax.set_xlabel("localization error (grid cells)")
    ax.set_ylabel("% of trials with error at most x (95 % band)")
    ax.set_xlim(0, 12)
    ax.set_ylim(0, 100)
    ax.axvline(
        4, color="grey", linewidth=0.8, linestyle=":", label="4 cells: the paper's error threshold"
    )
    ax.set_title("Fig. 6: error CDF, 20 % knowledge, extra noise" + spec.world)
    ax.legend(
        fontsize=8,
        loc="lower right",
        title="shaded: 95 % confidence band of the curve (DKW)",
        title_fontsize=7,
    )
    ax.grid(alpha=0.3)
    save(fig, results, spec.name)


def fig7(results, spec):
    metareasoning_curves(
        results, spec, "Fig. 7: metareasoning, tau- = 0.7" + spec.world, paper_points=True
    )


def fig7_office(results, spec):
    metareasoning_curves(
        results, spec, "Metareasoning on the office floor (ours), tau- = 0.7", paper_points=False
    )


def fig7_misspecified(results, spec):
    # The paper's readings stay: its text has the target present in half the trials, as here.
    metareasoning_curves(
        results,
        spec,
        "Fig. 7, misspecified history: present in 50 %, tau- = 0.7",
        paper_points=True,
    )


def metareasoning_curves(results, spec, title, paper_points):
    """Fig. 7's drawing: accuracy against time, the baseline's time limits against each approach."""
    s = load(results, spec.inputs[0])
    if not s:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    x, y, yerr = series(s, "baseline", "accuracy", "time_limit")
    times = [p["strategies"]["baseline"]["time"]["mean"] for p in s["points"]]
    handles = [ax.errorbar(times, y, yerr=yerr, color="black", marker="+", capsize=3)]
    labels = ["baseline, one point per time limit"]
    largest = max(p["point"]["time_limit"] for p in s["points"])
    for strategy, marker in [
        ("expectation", "o"),
        ("upper_bound", "s"),
        ("sampling", "D"),
        ("exact", "x"),
    ]:
        points = [p for p in s["points"] if strategy in p["strategies"]]
        if not points:
            continue
        # The approach at every time limit, faint: where giving up early pays off.
        curve = ax.plot(
            [p["strategies"][strategy]["time"]["mean"] for p in points],
            [p["strategies"][strategy]["accuracy"]["mean"] for p in points],
            linestyle=":",
            alpha=0.5,
            marker=marker,
            markersize=3,
        )[0]
        marked = None
        for p in points:
            if p["point"]["time_limit"] != largest:
                continue
            t, a = p["strategies"][strategy]["time"], p["strategies"][strategy]["accuracy"]
            marked = ax.errorbar(
                [t["mean"]],
                [a["mean"]],
                xerr=error_bars([t]),
                yerr=error_bars([a]),
                marker=marker,
                color=curve.get_color(),
                linestyle="none",
                capsize=3,
            )
        # One legend entry for both: the faint dotted curve with the point at the largest limit
        # on it.
        handles.append((curve, marked) if marked else curve)
        labels.append(
            f"{strategy}: faint dotted, every limit; bars, limit {largest:g}"
            if marked
            else f"{strategy}: faint dotted, every limit"
        )
    if paper_points:
        # The paper's two readings of its Fig. 7 (text of §IV-A): accuracy 0.85 at these times.
        handles.append(
            ax.plot([85], [0.85], marker="P", color="grey", linestyle="none", markersize=9)[0]
        )
        labels.append("paper: baseline, 0.85 at 85")
        handles.append(
            ax.plot([67], [0.85], marker="*", color="grey", linestyle="none", markersize=11)[0]
        )
        labels.append("paper: sampling, 0.85 at 67")
    ax.set_xlabel("mean localization time (simulation units)")
    ax.set_ylabel("accuracy (absent target: 1 unless a cell is claimed)")
    ax.set_title(title)
    ax.legend(
        handles,
        labels,
        handler_map={tuple: HandlerTuple(ndivide=1)},
        fontsize=7,
        loc="lower right",
        title=ci_note(summary_counts(s, None, {"time", "accuracy"})),
        title_fontsize=7,
    )
    ax.grid(alpha=0.3)
    save(fig, results, spec.name)


def fig8(results, spec):
    s = load(results, spec.inputs[0])
    if not s:
        return
    sets = [(p["point"]["beta_alpha"], p["point"]["beta_beta"]) for p in s["points"]]
    diagonal = [ab for ab in sets if abs(ab[0] / (ab[0] + ab[1]) - 0.75) < 1e-9]
    fig, ax = plt.subplots(figsize=(6, 4))
    strategies = ["expectation", "upper_bound", "sampling"]
    width = 0.8 / len(strategies)
    for i, strategy in enumerate(strategies):
        times = [
            next(
                p for p in s["points"] if (p["point"]["beta_alpha"], p["point"]["beta_beta"]) == ab
            )["strategies"][strategy]["time"]
            for ab in diagonal
        ]
        ax.bar(
            [j + i * width for j in range(len(diagonal))],
            [t["mean"] for t in times],
            width,
            yerr=error_bars(times),
            capsize=3,
            label=strategy,
        )
    ax.set_xticks([j + width for j in range(len(diagonal))])
    ax.set_xticklabels([f"({a:g}, {b:g})" for a, b in diagonal])
    ax.set_xlabel("beta prior (alpha', beta'), all with mean 0.75")
    ax.set_ylabel("localization time (simulation units)")
    ax.set_title("Fig. 8: time vs beta parameters, tau- = 0.85" + spec.world)
    # Headroom above the bars for a one-row legend, so it hides none of them.
    ax.set_ylim(0, ax.get_ylim()[1] * 1.15)
    ax.legend(
        fontsize=8,
        loc="upper center",
        ncol=len(strategies),
        title_fontsize=7,
        title=ci_note(summary_counts(s, set(strategies), {"time"})).replace("a point", "a bar"),
    )
    ax.grid(alpha=0.3, axis="y")
    save(fig, results, spec.name)


def ablation(results, spec):
    s = load(results, spec.inputs[0])
    if not s:
        return
    fig, axes = plt.subplots(1, 2, figsize=(6.5, 3.7))
    names = ["reuse", "discard"]
    for ax, metric, label in [
        (axes[0], "accuracy", "accuracy"),
        (axes[1], "time", "time (simulation units)"),
    ]:
        stats = [s["points"][0]["strategies"][n][metric] for n in names]
        ax.bar(
            names,
            [v["mean"] for v in stats],
            yerr=error_bars(stats),
            capsize=4,
            color=["tab:green", "tab:grey"],
        )
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle(
        "Observation reuse vs discard on KB revision"
        + spec.world
        + "\n"
        + ci_note(summary_counts(s, set(names), {"accuracy", "time"})).replace("a point", "a bar"),
        fontsize=10,
    )
    save(fig, results, spec.name)


def ablation_trust(results, spec):
    s = load(results, spec.inputs[0])
    if not s:
        return
    rows = read_rows(results, spec.inputs[0])
    if rows is None:
        return
    names = (
        [e["name"] for e in s["config"]["strategies"]]
        if "config" in s
        else sorted({r["strategy"] for r in rows})
    )
    fractions, low, high = [], [], []
    for name in names:
        errors = [
            float(r["error_cells"]) for r in rows if r["strategy"] == name and r["error_cells"]
        ]
        n, k = len(errors), sum(e <= 4 for e in errors)
        # Wilson score interval, 95 %.
        z, p = 1.96, k / n
        centre = (p + z * z / (2 * n)) / (1 + z * z / n)
        half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
        fractions.append(100 * p)
        low.append(100 * (p - (centre - half)))
        high.append(100 * ((centre + half) - p))
    fig, ax = plt.subplots(figsize=(7, 3.8))
    colours = ["tab:orange" if n == "static_kb" else "tab:green" for n in names]
    ax.bar(range(len(names)), fractions, yerr=[low, high], capsize=4, color=colours)
    ax.axhline(66, color="grey", linestyle="--", linewidth=1, label="paper: trust factor, 66 %")
    ax.axhline(80, color="grey", linestyle=":", linewidth=1, label="paper: dynamic KB, 80 %")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(
        [
            n.replace("trust_", "trust\n").replace("_recursive", "\nrecursive").replace("_", " ")
            for n in names
        ],
        fontsize=8,
    )
    ax.set_ylabel("% of trials with error ≤ 4 cells (95 % CI)")
    ax.set_ylim(0, 100)
    ax.set_title("Trust factor: the merge's weight w, power r and feedback (Fig. 6 settings)")
    counts = [sum(1 for r in rows if r["strategy"] == name and r["error_cells"]) for name in names]
    # Above the bars, which stay below 85 %.
    ax.legend(
        fontsize=8,
        loc="upper center",
        ncol=2,
        title_fontsize=7,
        title=f"error bars: 95 % Wilson interval of the share, {trials_text(counts)} trials a bar",
    )
    ax.grid(alpha=0.3, axis="y")
    save(fig, results, spec.name)


def table1(results, spec):
    summary = load(results, spec.inputs[0])
    if not summary:
        return
    paper = {
        "microwave": {"heuristic": 2.96, "pomdp_only": 1.96, "asp_pomdp": 1},
        "humanoid": {"heuristic": 1.78, "pomdp_only": 1.32, "asp_pomdp": 1},
    }
    rows = [
        ("Heuristic (uniform belief)", "heuristic"),
        ("POMDP only", "pomdp_only"),
        ("ASP + POMDP", "asp_pomdp"),
        ("Heuristic, answer-set prior (ours)", "heuristic_asp"),
    ]
    targets, factors = [], {}
    for point in summary["points"]:
        target = point["point"]["target_classes"]
        st = point["strategies"]
        base = st["asp_pomdp"]["time"]["mean"]
        targets.append(target)
        factors[target] = {name: st[name]["time"]["mean"] / base for _, name in rows if name in st}
    rows = [(label, name) for label, name in rows if all(name in factors[t] for t in targets)]

    def paper_value(target, name):
        value = paper.get(target, {}).get(name)
        return "–" if value is None else f"{value:g}"

    lines = [
        "| strategy | " + " | ".join(f"{t} (ours) | {t} (paper)" for t in targets) + " |",
        "|---|" + "---|---|" * len(targets),
    ]
    for label, name in rows:
        cells = []
        for t in targets:
            cells += [f"{factors[t][name]:.2f}", paper_value(t, name)]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    out = figures_folder(results)
    n = summary["points"][0]["strategies"]["asp_pomdp"]["time"]["n"]
    write_text(
        os.path.join(out, spec.name + ".md"),
        f"Table I{spec.world}: localization time as a factor of ASP + POMDP's (office domain, {n} "
        "paired trials per target)\n\n" + "\n".join(lines) + "\n",
    )
    print(f"plot: wrote {os.path.join(out, spec.name + '.md')}")
    fig, ax = plt.subplots(figsize=(7.5, 2.0))
    ax.axis("off")
    header = ["strategy"] + [f"{t}: ours / paper" for t in targets]
    body = [
        [label] + [f"{factors[t][name]:.2f} / {paper_value(t, name)}" for t in targets]
        for label, name in rows
    ]
    first = 0.4
    widths = [first] + [(1 - first) / len(targets)] * len(targets)
    table = ax.table(
        cellText=body, colLabels=header, loc="center", cellLoc="center", colWidths=widths
    )
    table.auto_set_font_size(False)
    table.set_fontsize(10)
    table.scale(1, 1.4)
    ax.set_title(
        f"Table I{spec.world}: time as a factor of ASP + POMDP's ({n} paired trials per target)"
    )
    save(fig, results, spec.name)


def baseline_time_at(s, accuracy, where=None):
    """The baseline's mean time on its time-limit curve at `accuracy` (linear interpolation);
    None beyond the curve's ends."""
    curve = []
    for p in s["points"]:
        if where and any(p["point"].get(k) != v for k, v in where.items()):
            continue
        st = p["strategies"]["baseline"]
        curve.append((st["accuracy"]["mean"], st["time"]["mean"]))
    curve.sort()
    for (a0, t0), (a1, t1) in zip(curve, curve[1:]):
        if a0 <= accuracy <= a1 and a1 > a0:
            return t0 + (t1 - t0) * (accuracy - a0) / (a1 - a0)
    return None


def accuracy_panel(ax, ours, xlabel, title):
    """A sensitivity panel's frame: accuracy in [0, 1], our chosen value dotted (its legend is
    the caller's)."""
    ax.axvline(ours, color="grey", linestyle=":", linewidth=1, label=f"our chosen value, {ours:g}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("accuracy")
    ax.set_ylim(0, 1.02)
    ax.set_title(title)
    ax.grid(alpha=0.3)


def legend_below(ax, handles=None, labels=None, **options):
    """A panel's legend under its x label, outside the axes: it covers none of the data. Left out
    of tight_layout, which would shrink the panel to fit it; save()'s bbox_inches="tight" keeps
    it in the picture."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    anchor = options.pop("bbox_to_anchor", (0.5, -0.16))
    legend = ax.legend(
        handles,
        labels,
        fontsize=7,
        loc="upper center",
        bbox_to_anchor=anchor,
        title_fontsize=7,
        **options,
    )
    legend.set_in_layout(False)


def sensitivity(results, spec):
    """The headline numbers of Fig. 4, 5 and 7 against the values they depend on."""
    cluster, history, camera = (load(results, n) for n in spec.inputs)
    if not (cluster and history and camera):
        return
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ax = axes[0]
    for strategy, metric, knowledge, label, style in [
        (
            "asp_no_defaults",
            "top1_correct",
            1.0,
            "Fig. 4 top-1, no defaults, all knowledge (paper ≈ 1)",
            "-o",
        ),
        (
            "asp_no_defaults",
            "top1_correct",
            0.4,
            "Fig. 4 top-1, no defaults, 40 % (paper ≈ 0.7)",
            "-s",
        ),
        ("asp_no_defaults", "top2_correct", 0.4, "Fig. 4 top-2, 40 % (paper ≈ 0.9)", "-^"),
        (
            "asp_pomdp",
            "accuracy",
            1.0,
            "Fig. 5 accuracy at 100 units, all knowledge (paper 0.96)",
            "-D",
        ),
    ]:
        x, y, err = series(cluster, strategy, metric, "p_cluster", {"knowledge": knowledge})
        ax.errorbar(x, y, yerr=err, fmt=style, capsize=3, markersize=4, label=label)
    accuracy_panel(
        ax, 0.95, "p_cluster (ours: 0.95, dotted)", "Clustered world: Fig. 4 / 5 against p_cluster"
    )
    legend_below(
        ax,
        title=ci_note(
            summary_counts(
                cluster,
                {"asp_no_defaults", "asp_pomdp"},
                {"top1_correct", "top2_correct", "accuracy"},
            )
        ),
    )

    ax = axes[1]
    largest = max(p["point"]["time_limit"] for p in history["points"])
    domains = sorted({p["point"]["history_domains"] for p in history["points"]})
    ratios, accuracies = [], []
    for n in domains:
        point = next(
            p
            for p in history["points"]
            if p["point"]["history_domains"] == n and p["point"]["time_limit"] == largest
        )
        st = point["strategies"]["sampling"]
        t = baseline_time_at(history, st["accuracy"]["mean"], {"history_domains": n})
        ratios.append(t / st["time"]["mean"] if t else float("nan"))
        accuracies.append(st["accuracy"]["mean"])
    ax.plot(
        domains,
        ratios,
        "-o",
        label=f"baseline time at sampling's accuracy ÷ sampling's time (limit {largest:g})",
    )
    ax.axhline(
        85 / 67,
        color="grey",
        linestyle="--",
        linewidth=1,
        label="paper: 85 / 67 = 1.27 (at accuracy 0.85)",
    )
    ax.axhline(1, color="black", linewidth=0.6, label="no time saved (ratio 1)")
    ax.axvline(6, color="grey", linestyle=":", linewidth=1, label="our chosen value, 6")
    twin = ax.twinx()
    twin.plot(
        domains, accuracies, "--s", color="tab:red", markersize=4, label="sampling's accuracy"
    )
    twin.set_ylabel("sampling's accuracy", color="tab:red")
    twin.set_ylim(0.5, 1.0)
    ax.set_xlabel("history_domains (ours: 6, dotted)")
    ax.set_ylabel("time saved at equal accuracy (ratio)")
    ax.set_title("Fig. 7: sampling against the baseline's curve")
    lines = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    labels = ax.get_legend_handles_labels()[1] + twin.get_legend_handles_labels()[1]
    legend_below(ax, lines, labels, title="means only, no error bars")
    ax.grid(alpha=0.3)

    ax = axes[2]
    limits = sorted({p["point"]["time_limit"] for p in camera["points"]})
    for limit, style in zip(limits, ["-D", "-o"]):
        x, y, err = series(camera, "asp_pomdp", "accuracy", "camera_radius", {"time_limit": limit})
        ax.errorbar(
            x,
            y,
            yerr=err,
            fmt=style,
            capsize=3,
            markersize=4,
            label=f"Fig. 5 accuracy, all knowledge, limit {limit:g}",
        )
    ax.axhline(0.96, color="grey", linestyle="--", linewidth=1, label="paper: 0.96 (limit 100)")
    accuracy_panel(
        ax, 1.0, "camera radius, cells (ours: 1, dotted)", "Fig. 5 against the camera's reach"
    )
    legend_below(ax, title=ci_note(summary_counts(camera, {"asp_pomdp"}, {"accuracy"})))
    save(fig, results, spec.name)


POLICIES = [
    ("one_step", "one-step (default)"),
    ("lookahead2", "lookahead H=2"),
    ("lookahead3", "lookahead H=3"),
    ("kernel", "kernel"),
]


def pair(summary, a, b, metric):
    for p in summary["pairs"]:
        if p["metric"] == metric and {p["a"], p["b"]} == {a, b}:
            sign = 1 if p["a"] == a else -1  # mean_diff is a - b
            return sign * p["mean_diff"], p["p_t"], p["p_wilcoxon"]
    return None


def policy_decision_costs(path):
    """Median µs per decision of each policy from results/bench/bench_search.json, if run."""
    if not os.path.exists(path):
        return {}
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}
    names = {
        "BM_PolicyDecision/0/0": "one_step",
        "BM_PolicyDecision/1/0": "kernel",
        "BM_PolicyDecision/2/0": "lookahead2",
        "BM_PolicyDecision/3/0": "lookahead3",
        "BM_PolicyDecision/-1/150": "pouct_150",
        "BM_PolicyDecision/-1/1000": "pouct_1000",
        "BM_PolicyDecision/-2/400": "pouct_genmos",
        "BM_PolicyDecision/-3/1000": "pouct_1000_beam8",
        "BM_PolicyDecision/-4/150": "pouct_claims_150",
        "BM_PolicyDecision/-4/1000": "pouct_claims_1000",
        "BM_PolicyDecision/-5/150": "pouct_spread_150",
        "BM_PolicyDecision/-5/1000": "pouct_spread_1000",
    }
    costs = {}
    bench = read_json(path)
    if not isinstance(bench, dict) or not isinstance(bench.get("benchmarks"), list):
        fail(f'{path}: not a Google Benchmark JSON report (no "benchmarks" list)')
    for b in bench["benchmarks"]:
        if b.get("aggregate_name") == "median" and b["run_name"] in names:
            costs[names[b["run_name"]]] = b["real_time"] * scale[b["time_unit"]]
    return costs


def policy_ablation(results, spec):
    """The search policies under POMDP only and ASP+POMDP, paper domain and office."""
    paper, office, rerun, bench = spec.inputs
    domains = [
        (name, label, load(results, name))
        for name, label in [(paper, "paper domain"), (office, "office floor")]
    ]
    domains = [d for d in domains if d[2]]
    if not domains:
        return
    costs = policy_decision_costs(os.path.join(results, bench))
    fig, axes = plt.subplots(len(domains), 2, figsize=(11, 3.6 * len(domains)), squeeze=False)
    lines = [
        "| domain | strategy | policy | time (95 % CI) | accuracy (95 % CI) | Δ time vs one-step "
        "(p t / p Wilcoxon) "
        "| Δ accuracy vs one-step (p t) | µs per decision |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row, (name, label, summary) in enumerate(domains):
        st = summary["points"][0]["strategies"]
        n = st["pomdp_one_step"]["time"]["n"]
        for col, metric in enumerate(("time", "accuracy")):
            ax = axes[row][col]
            for k, (policy, policy_label) in enumerate(POLICIES):
                stats = [st[f"{base}_{policy}"][metric] for base in ("pomdp", "asp")]
                xs = [b * (len(POLICIES) + 1) + k for b in range(2)]
                ax.bar(
                    xs,
                    [x["mean"] for x in stats],
                    yerr=error_bars(stats),
                    capsize=3,
                    label=policy_label,
                    color=f"C{k}",
                )
            ax.set_xticks([1.5, 1.5 + len(POLICIES) + 1])
            ax.set_xticklabels(["POMDP only", "ASP + POMDP"])
            ax.set_ylabel("mean time (95 % CI)" if metric == "time" else "mean accuracy (95 % CI)")
            ax.set_title(f"{label}: {metric}, {n} paired trials")
            ax.grid(alpha=0.3, axis="y")
            if metric == "accuracy":
                ax.set_ylim(0, 1.15)
                ax.legend(fontsize=8, ncol=2, loc="upper center")
        for base, base_label in (("pomdp", "POMDP only"), ("asp", "ASP + POMDP")):
            for policy, policy_label in POLICIES:
                s = st[f"{base}_{policy}"]
                t, a = s["time"], s["accuracy"]
                cells = [
                    label,
                    base_label,
                    policy_label,
                    f"{t['mean']:.1f} [{t['ci95'][0]:.1f}, {t['ci95'][1]:.1f}]",
                    f"{a['mean']:.3f} [{a['ci95'][0]:.3f}, {a['ci95'][1]:.3f}]",
                ]
                if policy == "one_step":
                    cells += ["–", "–"]
                else:
                    dt = pair(summary, f"{base}_{policy}", f"{base}_one_step", "time")
                    da = pair(summary, f"{base}_{policy}", f"{base}_one_step", "accuracy")
                    cells += [
                        f"{dt[0]:+.1f} ({dt[1]:.2g} / {dt[2]:.2g})" if dt else "?",
                        f"{da[0]:+.3f} ({da[1]:.2g})" if da else "?",
                    ]
                cells.append(f"{costs[policy]:.2f}" if policy in costs else "–")
                lines.append("| " + " | ".join(cells) + " |")
    fig.suptitle(
        "The VS-POMDP's search policy (one-step information, horizon planner, learned kernel)\n"
        "error bars: 95 % CI of the mean over the paired trials",
        fontsize=11,
    )
    save(fig, results, spec.name)
    table = load(results, rerun)
    if table:
        n = table["points"][0]["strategies"]["heuristic"]["time"]["n"]
        lines += [
            "",
            f"Table I rerun with each policy in both POMDP strategies (office floor, {n} paired "
            "trials per "
            "target; times as factors of ASP + POMDP's with the same policy; the paper: microwave "
            "2.96 / 1.96, "
            "humanoid 1.78 / 1.32):",
            "",
            "| policy | target | heuristic | POMDP only | heuristic − POMDP only, time (p t) "
            "| order heuristic > POMDP only > ASP + POMDP |",
            "|---|---|---|---|---|---|",
        ]
        for policy, policy_label in POLICIES:
            for point in table["points"]:
                st = point["strategies"]
                if f"pomdp_only_{policy}" not in st:
                    continue
                base = st[f"asp_pomdp_{policy}"]["time"]["mean"]
                heuristic = st["heuristic"]["time"]["mean"] / base
                pomdp = st[f"pomdp_only_{policy}"]["time"]["mean"] / base
                order = "yes" if heuristic > pomdp > 1 else "no"
                diff = next(
                    (
                        q
                        for q in table["pairs"]
                        if q["metric"] == "time"
                        and q["point"] == point["point"]
                        and {q["a"], q["b"]} == {"heuristic", f"pomdp_only_{policy}"}
                    ),
                    None,
                )
                sign = 1 if diff and diff["a"] == "heuristic" else -1
                gap = f"{sign * diff['mean_diff']:+.1f} ({diff['p_t']:.2g})" if diff else "?"
                lines.append(
                    f"| {policy_label} | {point['point']['target_classes']} | {heuristic:.3f} | "
                    f"{pomdp:.3f} | {gap} "
                    f"| {order} |"
                )
    path = os.path.join(results, "figures", spec.name + ".md")
    write_text(path, "\n".join(lines) + "\n")
    print(f"plot: wrote {path}")


# The planners of the POUCT ablation: (strategy name, label, decision-cost key).
PLANNERS = [
    ("one_step", "one step (ours, default)", "one_step"),
    ("lookahead_h2", "horizon H = 2", "lookahead2"),
    ("kernel", "learned kernel", "kernel"),
    ("pouct_150", "POUCT, 150 simulations", "pouct_150"),
    ("pouct_1000", "POUCT, 1000 simulations", "pouct_1000"),
    ("pouct_1000_beam8", "POUCT, 1000 simulations, 8 viewpoints", "pouct_1000_beam8"),
    ("pouct_genmos", "POUCT, GenMOS's values", "pouct_genmos"),
    ("pouct_claims_150", "POUCT, COS-POMDP's reward, 150 simulations", "pouct_claims_150"),
    ("pouct_claims_1000", "POUCT, COS-POMDP's reward, 1000 simulations", "pouct_claims_1000"),
    ("pouct_spread_150", "POUCT, c = √2 of the spread, 150 simulations", "pouct_spread_150"),
    ("pouct_spread_1000", "POUCT, c = √2 of the spread, 1000 simulations", "pouct_spread_1000"),
    ("greedy", "greedy heuristic", None),
    ("heuristic", "greedy heuristic (uniform)", None),
]


def pouct_ablation(results, spec):
    """Every planner on the same paired trials: the paper domain (ASP+POMDP) and Table I's office
    floor (POMDP only against the heuristic); a figure and a markdown table."""
    paper, office, bench = spec.inputs
    runs = [
        (name, label, load(results, name))
        for name, label in [
            (paper, "paper domain, ASP+POMDP"),
            (office, "office floor, POMDP only"),
        ]
    ]
    runs = [r for r in runs if r[2]]
    if not runs:
        return
    costs = policy_decision_costs(os.path.join(results, bench))
    panels = [(label, summary, p) for _, label, summary in runs for p in summary["points"]]
    fig, axes = plt.subplots(len(panels), 2, figsize=(15, 3.4 * len(panels)), squeeze=False)
    lines = [
        "| floor | target | planner | time (95 % CI) | accuracy (95 % CI) | Δ time vs one step (p "
        "t) "
        "| Δ accuracy vs one step (p t) | µs per decision (paper map) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row, (label, summary, point) in enumerate(panels):
        st = point["strategies"]
        target = point["point"].get("target_classes", "any")
        planners = [(k, l, c) for k, l, c in PLANNERS if k in st]
        n = st["one_step"]["time"]["n"]
        for col, metric in enumerate(("time", "accuracy")):
            ax = axes[row][col]
            stats = [st[k][metric] for k, _, _ in planners]
            ax.bar(
                range(len(planners)),
                [x["mean"] for x in stats],
                yerr=error_bars(stats),
                capsize=3,
                color=[plt.cm.tab20(i % 20) for i in range(len(planners))],
            )
            ax.set_xticks(range(len(planners)))
            short = {
                "one_step": "one\nstep",
                "lookahead_h2": "H = 2",
                "kernel": "kernel",
                "pouct_150": "POUCT\n150",
                "pouct_1000": "POUCT\n1000",
                "pouct_1000_beam8": "POUCT\n1000\nbeam 8",
                "pouct_genmos": "POUCT\nGenMOS",
                "pouct_claims_150": "COS\nreward\n150",
                "pouct_claims_1000": "COS\nreward\n1000",
                "pouct_spread_150": "spread\nc\n150",
                "pouct_spread_1000": "spread\nc\n1000",
                "greedy": "greedy",
                "heuristic": "greedy\n(uniform)",
            }
            ax.set_xticklabels([short[k] for k, _, _ in planners], fontsize=7)
            ax.set_ylabel(f"mean {metric} (95 % CI)")
            ax.set_title(f"{label}, target {target}: {metric}, {n} paired trials", fontsize=9)
            ax.grid(alpha=0.3, axis="y")
            if metric == "accuracy":
                ax.set_ylim(0, 1.05)
        for k, l, c in planners:
            t, a = st[k]["time"], st[k]["accuracy"]
            cells = [
                label,
                str(target),
                l,
                f"{t['mean']:.1f} [{t['ci95'][0]:.1f}, {t['ci95'][1]:.1f}]",
                f"{a['mean']:.3f} [{a['ci95'][0]:.3f}, {a['ci95'][1]:.3f}]",
            ]
            if k == "one_step":
                cells += ["–", "–"]
            else:
                at = [q for q in summary["pairs"] if q["point"] == point["point"]]
                dt = pair({"pairs": at}, k, "one_step", "time")
                da = pair({"pairs": at}, k, "one_step", "accuracy")
                cells += [
                    f"{dt[0]:+.1f} ({dt[1]:.2g})" if dt else "?",
                    f"{da[0]:+.3f} ({da[1]:.2g})" if da else "?",
                ]
            cells.append(f"{costs[c]:.1f}" if c in costs else "–")
            lines.append("| " + " | ".join(cells) + " |")
    fig.suptitle(
        "The field's planner (POUCT) beside ours, on the same paired trials (the paper's "
        "simulation)\n"
        "error bars: 95 % CI of the mean over the paired trials",
        fontsize=11,
    )
    save(fig, results, spec.name)
    path = os.path.join(results, "figures", spec.name + ".md")
    write_text(path, "\n".join(lines) + "\n")
    print(f"plot: wrote {path}")


KERNELS = [
    ("one_step", "one step (ours)"),
    ("kernel", "learned kernel, 1 : 0.24 : 0.18"),
    ("kernel_no_corner", "learned, corner weight 0"),
    ("kernel_visibility", "a look's visibilities, 1 : 0.46 : 0.08"),
    ("kernel_radius0", "the recipe's radius 0 (centre alone)"),
]


def kernel_ablation(results, spec):
    """The learned kernel beside kernels of the same form with other neighbour weights
    (configs/ablation_kernel.json): a markdown table, with the time a scene takes, which falls to
    the scene's own time when the robot keeps looking from where it stands."""
    summary = load(results, spec.inputs[0])
    if not summary:
        return
    st = summary["points"][0]["strategies"]
    lines = [
        "| policy (centre : edge : corner) | time (95 % CI) | scenes | time a scene | accuracy "
        "(95 % CI) "
        "| Δ time vs one step (p t) |",
        "|---|---|---|---|---|---|",
    ]
    for key, label in KERNELS:
        if key not in st:
            continue
        t, a, n = st[key]["time"], st[key]["accuracy"], st[key]["scenes"]
        delta = "–"
        if key != "one_step":
            d = pair(summary, key, "one_step", "time")
            delta = f"{d[0]:+.1f} ({d[1]:.2g})" if d else "?"
        lines.append(
            f"| {label} | {t['mean']:.1f} [{t['ci95'][0]:.1f}, {t['ci95'][1]:.1f}] | "
            f"{n['mean']:.1f} "
            f"| {t['mean'] / n['mean']:.2f} | {a['mean']:.3f} [{a['ci95'][0]:.3f}, "
            f"{a['ci95'][1]:.3f}] "
            f"| {delta} |"
        )
    path = os.path.join(results, "figures", spec.name + ".md")
    write_text(path, "\n".join(lines) + "\n")
    print(f"plot: wrote {path}")


CONVERGENCE_SETTINGS = [
    ("time_c100", "time reward, c = 100 (the ablation's POUCT)"),
    ("time_spread", "time reward, c = √2 of the mean returns' spread"),
    ("claims_c100", "COS-POMDP's reward (±100 claims), c = 100"),
    ("claims_spread", "COS-POMDP's reward, c = √2 of the spread"),
]


def budgets_of(by):
    return sorted({b for points in by.values() for b in points})


def pouct_convergence(results, spec):
    """POUCT's first looks on small floors against the exact values of its episodes
    (`aspomdp pouct-convergence`): the share of searches that choose the exact best look and
    the mean regret, by simulation budget, for each setting."""
    path = os.path.join(results, spec.inputs[0])
    if not os.path.isfile(path):
        return
    by = {}  # (problem, setting) -> simulations -> [right count, regret sum, n]
    floors = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            floors[int(r["problem"])] = r["floor"]
            cell = by.setdefault((int(r["problem"]), r["setting"]), {}).setdefault(
                int(r["simulations"]), [0, 0.0, 0]
            )
            regret = float(r["regret"])
            cell[0] += regret <= 1e-12
            cell[1] += regret
            cell[2] += 1
    problems = sorted({p for p, _ in by})
    seeds = max(n for points in by.values() for _, _, n in points.values())
    fig, axes = plt.subplots(2, len(problems), figsize=(4.2 * len(problems), 7), squeeze=False)
    for col, problem in enumerate(problems):
        for i, (setting, label) in enumerate(CONVERGENCE_SETTINGS):
            points = sorted(by.get((problem, setting), {}).items())
            if not points:
                continue
            budgets = [b for b, _ in points]
            style = dict(color=f"C{i}", marker="o", markersize=3, label=label)
            axes[0][col].plot(budgets, [c[0] / c[2] for _, c in points], **style)
            axes[1][col].plot(budgets, [c[1] / c[2] for _, c in points], **style)
        axes[0][col].set_title(
            f"floor {problem}: " + floors[problem].replace("; ", "\n"), fontsize=9
        )
        axes[0][col].set_ylim(-0.03, 1.03)
        axes[0][col].set_ylabel("share choosing the exact best look")
        axes[1][col].set_ylabel("mean regret (exact value lost)")
        axes[1][col].set_yscale("symlog", linthresh=0.01)
        for ax in (axes[0][col], axes[1][col]):
            ax.set_xscale("log")
            ax.set_xlabel("simulations a decision")
            ax.grid(alpha=0.3)
    legend_below(axes[1][len(problems) // 2], ncol=2, bbox_to_anchor=(0.5, -0.22))
    lines = [
        "| setting | " + " | ".join(f"{b:,}" for b in budgets_of(by)) + " |",
        "|---|" + "---|" * len(budgets_of(by)),
    ]
    for setting, label in CONVERGENCE_SETTINGS:
        cells = []
        for b in budgets_of(by):
            here = [by[(p, setting)][b] for p in problems if b in by.get((p, setting), {})]
            right, n = sum(c[0] for c in here), sum(c[2] for c in here)
            cells.append(f"{right / n:.2f} / {sum(c[1] for c in here) / n:.3f}" if n else "–")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    write_text(
        os.path.join(results, "figures", spec.name + ".md"),
        "Share of searches choosing the exact best first look / mean regret, over the floors, by "
        "simulations a decision\n\n" + "\n".join(lines) + "\n",
    )
    fig.suptitle(
        "POUCT against the exact values of its own episodes (expectimax, 4 scenes ahead), "
        f"{seeds} searches a point\n"
        "aspomdp pouct-convergence (experiments/pouct_convergence.cpp)",
        fontsize=10,
    )
    save(fig, results, spec.name)


# The world's perception x the robot's look model, each cell paired on the same trials:
# (label, Fig. 5 run, Fig. 7 run, Table I run, strategy suffix).
LOOKS_CELLS = [
    (
        "learned world, independent looks",
        "fig5_correlated",
        "fig7_correlated",
        "table1_correlated",
        "",
    ),
    (
        "learned world, correlated looks",
        "fig5_correlated",
        "fig7_correlated",
        "table1_correlated",
        "_correlated",
    ),
    ("camera world, independent looks", "fig5_camera", "fig7_camera", "table1_camera", ""),
    (
        "camera world, correlated looks",
        "fig5_camera",
        "fig7_camera",
        "table1_camera",
        "_correlated",
    ),
]
# Table I over every target of the office KB, per Table I run above.
ALL_TARGETS = {
    "table1_correlated": "table1_all_targets_correlated",
    "table1_camera": "table1_all_targets_camera",
}


def time_to_accuracy(s, strategy, accuracy):
    """A strategy's mean time on its time-limit curve where its accuracy reaches `accuracy`
    (linear interpolation), None where the curve never does."""
    curve = sorted(
        (p["strategies"][strategy]["accuracy"]["mean"], p["strategies"][strategy]["time"]["mean"])
        for p in s["points"]
    )
    for (a0, t0), (a1, t1) in zip(curve, curve[1:]):
        if a0 <= accuracy <= a1 and a1 > a0:
            return t0 + (t1 - t0) * (accuracy - a0) / (a1 - a0)
    return None


def fig5_cell(trials, strategy):
    """Fig. 5 at all knowledge for one robot: accuracy, exact-cell share and the share cut by the
    limit at both limits (from trials.csv), and the mean time under the long limit."""
    rows = [
        r for r in trials if r["strategy"] == strategy and abs(float(r["knowledge"]) - 1.0) < 1e-9
    ]
    out = {}
    for limit in sorted({float(r["time_limit"]) for r in rows}):
        at = [r for r in rows if float(r["time_limit"]) == limit]
        n = len(at)
        acc = [float(r["accuracy"]) for r in at]
        mean = sum(acc) / n
        sd = math.sqrt(sum((a - mean) ** 2 for a in acc) / (n - 1))
        out[limit] = {
            "n": n,
            "accuracy": mean,
            "ci": 1.96 * sd / math.sqrt(n),
            "exact": sum(float(r["error_cells"]) == 0 for r in at) / n,
            "cut": sum(r["terminated_by"] == "time_limit" for r in at) / n,
            "settled": sum(r["terminated_by"] == "settled" for r in at) / n,
            "time": sum(float(r["time"]) for r in at) / n,
        }
    return out


def table1_cell(summary, suffix):
    factors = {}
    for p in summary["points"]:
        st = p["strategies"]
        base = st["asp_pomdp" + suffix]["time"]["mean"]
        factors[p["point"]["target_classes"]] = {
            "heuristic": st["heuristic"]["time"]["mean"] / base,
            "pomdp_only": st["pomdp_only" + suffix]["time"]["mean"] / base,
        }
    return factors


def looks_2x2(results, spec):
    """The world's perception x the robot's look model: Fig. 5 at all knowledge, Table I and
    Fig. 7, each cell on the same paired trials; a figure and a markdown table."""
    runs = {name: load(results, name) for name in spec.inputs}
    if any(v is None for v in runs.values()):
        return
    trials = {
        run: read_rows(results, run, spec.name)
        for run in dict.fromkeys(cell[1] for cell in LOOKS_CELLS)
    }
    if any(v is None for v in trials.values()):
        return
    header = [
        "world / robot",
        "Fig. 5 accuracy at 100 (95 % CI)",
        "at 1000",
        "exact cell at 1000",
        "cut by the limit at 100 / 1000",
        "settled at 1000",
        "time at 1000",
        "Table I microwave: heuristic / POMDP only",
        "humanoid",
        "mean over every target",
        "order (heuristic > POMDP only > ASP+POMDP)",
        "Fig. 7 time to 0.85: baseline / sampling",
    ]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    colours = ["tab:blue", "tab:cyan", "tab:red", "tab:orange"]
    for i, (label, f5, f7, t1, suffix) in enumerate(LOOKS_CELLS):
        cell = fig5_cell(trials[f5], "asp_pomdp" + suffix)
        short, long_ = cell[min(cell)], cell[max(cell)]
        factors = table1_cell(runs[t1], suffix)
        order = all(f["heuristic"] > f["pomdp_only"] > 1 for f in factors.values())
        every = table1_cell(runs[ALL_TARGETS[t1]], suffix)
        mean_h = sum(f["heuristic"] for f in every.values()) / len(every)
        mean_p = sum(f["pomdp_only"] for f in every.values()) / len(every)
        t_base = time_to_accuracy(runs[f7], "baseline" + suffix, 0.85)
        t_samp = time_to_accuracy(runs[f7], "sampling" + suffix, 0.85)

        def t_text(t):
            return "never" if t is None else f"{t:.0f}"

        lines.append(
            f"| {label} | {short['accuracy']:.3f} ± {short['ci']:.3f} | {long_['accuracy']:.3f} ± "
            f"{long_['ci']:.3f} "
            f"| {100 * long_['exact']:.0f} % | {100 * short['cut']:.0f} % / "
            f"{100 * long_['cut']:.0f} % "
            f"| {100 * long_['settled']:.0f} % | {long_['time']:.1f} | "
            f"{factors['microwave']['heuristic']:.2f} / {factors['microwave']['pomdp_only']:.2f} "
            f"| {factors['humanoid']['heuristic']:.2f} / {factors['humanoid']['pomdp_only']:.2f} "
            f"| {mean_h:.2f} / {mean_p:.2f} "
            f"| {'yes' if order else 'no'} | {t_text(t_base)} / {t_text(t_samp)} |"
        )
        # Panel 1: Fig. 5's accuracy at both limits.
        axes[0].bar(
            [i - 0.2, i + 0.2],
            [short["accuracy"], long_["accuracy"]],
            width=0.38,
            color=colours[i],
            yerr=[short["ci"], long_["ci"]],
            capsize=3,
            hatch=None,
        )
        axes[0].text(
            i + 0.2,
            0.03,
            f"exact\n{100 * long_['exact']:.0f} %",
            ha="center",
            fontsize=7,
            color="white",
        )
        # Panel 2: Table I's factors.
        for j, target in enumerate(("microwave", "humanoid")):
            x = j * 5 + i
            axes[1].bar(
                [x - 0.2, x + 0.2],
                [factors[target]["heuristic"], factors[target]["pomdp_only"]],
                width=0.38,
                color=colours[i],
                edgecolor="black",
                hatch="",
                label=label if j == 0 else None,
            )
            axes[1].text(x - 0.2, 0.05, "H", ha="center", fontsize=7, color="white")
            axes[1].text(x + 0.2, 0.05, "P", ha="center", fontsize=7, color="white")
        # Panel 3: Fig. 7's curves.
        for strategy, style in (("baseline", "-"), ("sampling", "--")):
            pts = sorted(
                (
                    p["strategies"][strategy + suffix]["time"]["mean"],
                    p["strategies"][strategy + suffix]["accuracy"]["mean"],
                )
                for p in runs[f7]["points"]
            )
            axes[2].plot(
                [t for t, _ in pts],
                [a for _, a in pts],
                linestyle=style,
                marker=".",
                color=colours[i],
                label=f"{strategy}, {label}",
            )
    axes[0].set_xticks(range(4))
    axes[0].set_xticklabels([c[0].replace(", ", "\n") for c in LOOKS_CELLS], fontsize=7)
    axes[0].set_ylim(0, 1.02)
    axes[0].set_ylabel("ASP+POMDP accuracy, all knowledge")
    axes[0].set_title(
        "Fig. 5 at all knowledge: left bar 100 units, right 1000\n(95 % CI of the mean; "
        "exact-cell share at 1000)",
        fontsize=9,
    )
    axes[1].axhline(1, color="grey", linewidth=1)
    axes[1].set_xticks([1.5, 6.5])
    axes[1].set_xticklabels(["microwave", "humanoid"])
    axes[1].set_ylabel("time as a factor of ASP+POMDP's (same robot)")
    axes[1].set_title(
        "Table I: H = heuristic, P = POMDP only\n(paper: microwave 2.96 / 1.96, humanoid 1.78 / "
        "1.32)",
        fontsize=9,
    )
    axes[1].legend(fontsize=7, loc="upper right")
    axes[2].axhline(
        0.85, color="grey", linestyle=":", linewidth=1, label="accuracy 0.85 (paper: 85 / 67 units)"
    )
    axes[2].set_xlabel("mean time (simulation units), one point per time limit")
    axes[2].set_ylabel("accuracy")
    axes[2].set_title("Fig. 7: baseline (solid) and sampling (dashed)", fontsize=9)
    axes[2].legend(fontsize=6, loc="lower right")
    axes[2].grid(alpha=0.3)
    n5 = short["n"]
    n1 = runs[LOOKS_CELLS[0][3]]["points"][0]["strategies"]["asp_pomdp"]["time"]["n"]
    n7 = runs[LOOKS_CELLS[0][2]]["points"][0]["strategies"]["baseline"]["time"]["n"]
    fig.suptitle(
        f"World perception x robot look model (paired trials: Fig. 5 {n5}, Table I {n1} per "
        f"target, Fig. 7 {n7})",
        fontsize=10,
    )
    save(fig, results, spec.name)
    out = os.path.join(results, "figures", spec.name + ".md")
    write_text(
        out,
        "World perception x robot look model, paired on the same trials (learned: "
        "configs/*_correlated.json; "
        f"camera: configs/*_camera.json). Fig. 5: ASP+POMDP, all knowledge, {n5} trials; Table I: "
        f"{n1} trials per "
        "target (the mean over all targets: 100 per target), factors of the same robot's "
        f"ASP+POMDP time (the heuristic has no look model); Fig. 7: {n7} trials "
        "a time limit, interpolated on each strategy's time-limit curve.\n\n"
        + "\n".join(lines)
        + "\n",
    )
    print(f"plot: wrote {out}")


def domain_value(domain, key):
    """A top-level value of a domain file, through its "extends" chain (a JSON merge patch onto
    the file it names, as aspomdp reads it); None when no file of the chain sets it."""
    for _ in range(8):  # aspomdp's depth limit on "extends"
        if not os.path.isfile(domain):
            return None
        config = read_json(domain)
        if key in config or not isinstance(config.get("extends"), str):
            return config.get(key)
        domain = os.path.join(os.path.dirname(domain), config["extends"])
    return None


def chosen_value(summary, axis):
    """The reproduction's value of a swept parameter: the experiment's setting, else its domain
    file's (configs/, where the committed runs' files are), else the parameter's default as
    `aspomdp parameters` gives it ("1", "the domain's (0.2)")."""
    settings = summary.get("config", {}).get("settings", {})
    if axis in settings:
        return settings[axis]
    domain = summary.get("config", {}).get("domain")
    value = (
        domain_value(os.path.join(REPOSITORY, "configs", domain), axis)
        if isinstance(domain, str)
        else None
    )
    if isinstance(value, (int, float)):
        return value
    found = re.search(r"([0-9.]+)\)?$", parameter_defaults().get(axis, ""))
    return float(found.group(1)) if found else None


# The chosen values stand apart from the paper's readings (horizontal, grey, dotted).
CHOSEN_STYLE = dict(color="tab:green", linestyle="-.", linewidth=1.2)


def sensitivity_time(results, spec):
    """Fig. 5's all-knowledge accuracy at 100 units, and the share of trials the limit cuts,
    against each time value we chose, the other two at the reproduction's values."""
    s = load(results, spec.inputs[0])
    if not s:
        return
    rows = read_rows(results, spec.inputs[0])
    if rows is None:
        return
    chosen = {
        axis: chosen_value(s, axis) for axis in ("move_time", "scene_time", "operator_time_scale")
    }
    unknown = [a for a, v in chosen.items() if v is None]
    if unknown:  # each panel is the slice through the chosen values: without one, none is drawn
        print(
            f"plot: {spec.name}: our value of {', '.join(unknown)} is in neither its settings nor "
            "its "
            f"domain, and aspomdp parameters did not run; skipping {spec.name}"
        )
        return
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), sharey=True)
    for ax, (axis, label) in zip(
        axes,
        [
            ("move_time", "move time (per cell)"),
            ("scene_time", "scene time"),
            ("operator_time_scale", "operator times (× the domain's)"),
        ],
    ):
        others = {k: v for k, v in chosen.items() if k != axis}
        x, y, err = series(s, "asp_pomdp", "accuracy", axis, others)
        ax.errorbar(x, y, yerr=err, marker="o", capsize=3, label="accuracy at 100 units (95 % CI)")
        cut = []
        for v in x:
            at = [
                r
                for r in rows
                if abs(float(r[axis]) - v) < 1e-9
                and all(abs(float(r[k]) - w) < 1e-9 for k, w in others.items())
            ]
            cut.append(sum(r["terminated_by"] == "time_limit" for r in at) / len(at))
        ax.plot(x, cut, marker="s", linestyle="--", color="tab:red", label="share cut by the limit")
        ax.axhline(
            0.96,
            color="grey",
            linestyle=":",
            linewidth=1,
            label="paper: 0.96 (accuracy at 100 units)",
        )
        ax.axvline(
            chosen[axis],
            **CHOSEN_STYLE,
            label="our chosen value (each panel's own, in its x label)",
        )
        ax.text(
            chosen[axis],
            0.5,
            f" ours: {chosen[axis]:g}",
            color=CHOSEN_STYLE["color"],
            fontsize=8,
            rotation=90,
            va="center",
            ha="right",
        )
        ax.set_xlabel(f"{label} (ours: {chosen[axis]:g})")
        ax.set_ylim(0, 1.02)
        ax.set_title(label)
        ax.grid(alpha=0.3)
        ax.set_ylabel("accuracy, or share of trials")
    # One legend for the three panels, whose series are the same, below them: it covers no data.
    handles, labels = axes[0].get_legend_handles_labels()
    fig.tight_layout()
    fig.legend(
        handles,
        labels,
        fontsize=8,
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=len(labels),
        title=ci_note(summary_counts(s, {"asp_pomdp"}, {"accuracy"})),
        title_fontsize=8,
    )
    n = s["points"][0]["strategies"]["asp_pomdp"]["accuracy"]["n"]
    fig.suptitle(
        f"Fig. 5 at all knowledge, 100 units, against the time values (n = {n} a point)",
        fontsize=10,
    )
    save(fig, results, spec.name)


# Any other experiment: a user's own sweep, drawn from its summary.json alone.

CLI = os.environ.get("ASPOMDP_CLI") or os.path.join(REPOSITORY, "build", "experiments", "aspomdp")
# Folders of a results directory that hold no summary.json by design: this script's output and
# the benchmarks the policy ablation reads.
NOT_EXPERIMENTS = {"figures", "bench", "pouct_convergence"}


def paper_experiments():
    """The paper's experiments (configs/paper.json): the figures above draw them; every other
    experiment is drawn by plot_experiment()."""
    config = read_json(os.path.join(REPOSITORY, "configs", "paper.json"))
    return set(config["experiments"])


@functools.cache
def say_once(text):
    print(text)


def cli_text(*args):
    """aspomdp's stdout, or None (with a note) when it cannot be run: the figures then name their
    metrics and parameters without the program's descriptions."""
    try:
        done = subprocess.run([CLI, *args], capture_output=True, text=True)
    except OSError as e:
        say_once(
            f"plot: cannot run {CLI} ({e.strerror}); metrics and parameters labelled by name only "
            "(build it with scripts/build or set ASPOMDP_CLI)"
        )
        return None
    if done.returncode != 0:
        print(f"plot: {CLI} {' '.join(args)} failed; labelled by name only")
        return None
    return done.stdout


@functools.cache
def metric_table():
    """{metric: {"name", "meaning", "unit", "paired"}} as aspomdp defines them, in its order."""
    text = cli_text("metrics", "--json")
    try:
        return {m["name"]: m for m in json.loads(text)} if text else {}
    except (ValueError, TypeError, KeyError):
        print(f"plot: {CLI} metrics --json is not the metric table; metrics labelled by name only")
        return {}


@functools.cache
def parameter_rows():
    """{parameter: (default, meaning)} from `aspomdp parameters` (a markdown table)."""
    text = cli_text("parameters") or ""
    rows = (
        re.match(r"^\| `([^`]+)` \| [^|]* \| ([^|]*) \| (.*) \|$", line)
        for line in text.splitlines()
    )
    return {m.group(1): (m.group(2), m.group(3)) for m in rows if m}


def parameter_meanings():
    """{parameter: its meaning}, for the x labels."""
    return {name: meaning for name, (_, meaning) in parameter_rows().items()}


def parameter_defaults():
    """{parameter: its default as the table says it}."""
    return {name: default for name, (default, _) in parameter_rows().items()}


def strategy_names(summary):
    """The strategies in the experiment file's order, the first the reference of the paired
    differences."""
    listed = [
        s.get("name") or s.get("strategy") for s in summary.get("config", {}).get("strategies", [])
    ]
    present = list(summary["points"][0]["strategies"])
    return [n for n in listed if n in present] + [n for n in present if n not in listed]


def drawn_metrics(summary, experiment):
    """The metrics with a value somewhere, in the metric table's order; those never defined
    (existence_error without metareasoning, say) are named and left out."""
    table = metric_table()
    present = []
    for p in summary["points"]:
        for stats in p["strategies"].values():
            present += [m for m in stats if m not in present]
    ordered = [m for m in table if m in present] + [m for m in present if m not in table]
    drawn = []
    for metric in ordered:
        if any(
            (p["strategies"][s].get(metric) or {}).get("n")
            for p in summary["points"]
            for s in p["strategies"]
        ):
            drawn.append(metric)
        else:
            print(
                f"plot: {experiment}: {metric} has no values (undefined for these strategies), no "
                "figure"
            )
    return drawn


def reference_of(summary, names, metric):
    """The strategy the differences are taken from: the first listed that summary.json pairs in
    `metric` (asp_only, first in many files, has no time to pair); None without paired tests."""
    paired = {
        n for q in summary.get("pairs", []) if q["metric"] == metric for n in (q["a"], q["b"])
    }
    return next((n for n in names if n in paired), None)


def colour(index, count):
    """A strategy's colour, the same in every panel; twenty distinct ones past ten strategies."""
    return f"C{index % 10}" if count <= 10 else plt.cm.tab20(index % 20)


def paired_difference(summary, point, strategy, reference, metric):
    """(mean, [low, high]) of strategy − reference at `point`, from summary.json's paired tests."""
    for q in summary.get("pairs", []):
        if (
            q["metric"] == metric
            and q["point"] == point
            and {q["a"], q["b"]} == {strategy, reference}
        ):
            if q["a"] == strategy:
                return q["mean_diff"], q["ci95"]
            return -q["mean_diff"], [-q["ci95"][1], -q["ci95"][0]]
    return None


def metric_label(metric):
    unit = metric_table().get(metric, {}).get("unit")
    return f"mean {metric} ({unit})" if unit else f"mean {metric}"


def difference_label(metric, reference):
    unit = metric_table().get(metric, {}).get("unit")
    return f"{metric}: strategy − {reference}" + (f" ({unit})" if unit else "")


def share_limits(ax, metric):
    """A metric between 0 and 1 drawn on all of [0, 1]: its means compare on a fixed scale."""
    if metric_table().get(metric, {}).get("unit") in ("0 to 1", "0 or 1"):
        ax.set_ylim(-0.02, 1.05)


def sweep_layout(summary):
    """(x axis, other axes, their value combinations): on x the swept parameter with the most
    values, numbers before names; each combination of the others a panel of its own."""
    axes = list(summary["points"][0]["point"])
    values = {a: [] for a in axes}
    for p in summary["points"]:
        for a in axes:
            if p["point"][a] not in values[a]:
                values[a].append(p["point"][a])
    numeric = {a: all(isinstance(v, (int, float)) for v in values[a]) for a in axes}
    x = max(axes, key=lambda a: (numeric[a], len(values[a]), -axes.index(a)))
    xs = sorted(values[x]) if numeric[x] else values[x]
    others = [a for a in axes if a != x]
    combos = []
    for p in summary["points"]:
        combo = tuple(p["point"][a] for a in others)
        if combo not in combos:
            combos.append(combo)
    return x, others, combos, xs, numeric[x]


def nudged(bases, span, index, count):
    """Each strategy's x, nudged apart so that overlapping error bars stay readable."""
    return [b + (index - (count - 1) / 2) * 0.012 * span for b in bases]


def draw_sweep_panel(ax, summary, metric, x, where, xs, numeric, names, reference=None):
    """One panel: a line a strategy over x at the point `where`, the metric's mean and 95 % CI, or
    with `reference` its paired difference from the reference strategy."""
    for i, name in enumerate(names):
        if name == reference:
            continue
        got = []
        for p in summary["points"]:
            if any(p["point"][k] != v for k, v in where.items()):
                continue
            if reference is None:
                s = p["strategies"][name].get(metric) or {}
                if s.get("n"):
                    got.append((xs.index(p["point"][x]), s["mean"], s["ci95"]))
            else:
                d = paired_difference(summary, p["point"], name, reference, metric)
                if d:
                    got.append((xs.index(p["point"][x]), d[0], d[1]))
        if not got:
            continue
        got.sort()
        span = (max(xs) - min(xs) or 1.0) if numeric else len(xs) - 1 or 1.0
        at = nudged([xs[j] if numeric else j for j, _, _ in got], span, i, len(names))
        ax.errorbar(
            at,
            [m for _, m, _ in got],
            yerr=[[m - c[0] for _, m, c in got], [c[1] - m for _, m, c in got]],
            color=colour(i, len(names)),
            marker="osD^vx*P"[i % 8],
            capsize=3,
            markersize=4,
            label=name,
        )
    if not numeric:
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels([str(v) for v in xs])
    ax.grid(alpha=0.3)


def x_label(axis):
    meaning = parameter_meanings().get(axis)
    return f"{axis}: " + "\n".join(textwrap.wrap(meaning, 55)) if meaning else axis


def plot_sweep(summary, experiment, metric, out_dir):
    """A figure of one metric over a sweep: a panel per combination of the axes not on x, each
    with the paired differences from the reference strategy below it when summary.json has them."""
    x, others, combos, xs, numeric = sweep_layout(summary)
    names = strategy_names(summary)
    reference = reference_of(summary, names, metric)
    paired = reference is not None
    columns = min(len(combos), 3)
    rows = math.ceil(len(combos) / columns)
    per = 2 if paired else 1
    fig, axes = plt.subplots(
        rows * per,
        columns,
        figsize=(4.6 * columns + 0.6, (3.3 if paired else 3.6) * rows * per),
        squeeze=False,
    )
    for k, combo in enumerate(combos):
        where = dict(zip(others, combo))
        r, c = divmod(k, columns)
        heading = ", ".join(
            f"{a} = {v:g}" if isinstance(v, (int, float)) else f"{a} = {v}"
            for a, v in where.items()
        )
        ax = axes[r * per][c]
        draw_sweep_panel(ax, summary, metric, x, where, xs, numeric, names)
        ax.set_ylabel(metric_label(metric))
        share_limits(ax, metric)
        ax.set_title(heading, fontsize=9)
        if paired:
            below = axes[r * per + 1][c]
            draw_sweep_panel(below, summary, metric, x, where, xs, numeric, names, reference)
            below.axhline(0, color="black", linewidth=0.8)
            below.set_ylabel(difference_label(metric, reference), fontsize=8)
            below.set_title(
                f"paired difference from {reference}" + (f", {heading}" if heading else ""),
                fontsize=9,
            )
        for a in axes[r * per : (r + 1) * per, c]:
            a.set_xlabel(x_label(x), fontsize=8)
    for k in range(len(combos), rows * columns):
        for a in axes[(k // columns) * per : (k // columns + 1) * per, k % columns]:
            a.set_visible(False)
    finish(fig, summary, experiment, metric, out_dir, axes[0][0], paired, reference)


def plot_single_point(summary, experiment, metric, out_dir):
    """A bar a strategy for an experiment without a sweep, and the paired differences beside it."""
    names = strategy_names(summary)
    point = summary["points"][0]
    reference = reference_of(summary, names, metric)
    paired = reference is not None
    fig, axes = plt.subplots(
        1,
        2 if paired else 1,
        figsize=(max(5.0, 0.8 * len(names) + 2.5) * (2 if paired else 1), 4.2),
        squeeze=False,
    )
    ax = axes[0][0]
    for i, name in enumerate(names):
        s = point["strategies"][name].get(metric) or {}
        if s.get("n"):
            ax.bar(
                [i],
                [s["mean"]],
                yerr=error_bars([s]),
                capsize=4,
                color=colour(i, len(names)),
                label=name,
            )
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(
        names,
        rotation=30 if len(names) > 3 else 0,
        ha="right" if len(names) > 3 else "center",
        fontsize=8,
    )
    ax.set_ylabel(metric_label(metric))
    share_limits(ax, metric)
    ax.grid(alpha=0.3, axis="y")
    if paired:
        right = axes[0][1]
        others = [(i, n) for i, n in enumerate(names) if n != reference]
        for k, (i, name) in enumerate(others):
            d = paired_difference(summary, point["point"], name, reference, metric)
            if d:
                right.bar(
                    [k],
                    [d[0]],
                    yerr=[[d[0] - d[1][0]], [d[1][1] - d[0]]],
                    capsize=4,
                    color=colour(i, len(names)),
                )
        right.axhline(0, color="black", linewidth=0.8)
        right.set_xticks(range(len(others)))
        right.set_xticklabels(
            [f"{n} − {reference}" for _, n in others],
            rotation=30 if len(names) > 3 else 0,
            ha="right" if len(names) > 3 else "center",
            fontsize=8,
        )
        right.set_ylabel(difference_label(metric, reference), fontsize=9)
        right.set_title(f"paired difference from {reference} (95 % CI)", fontsize=9)
        right.grid(alpha=0.3, axis="y")
    finish(fig, summary, experiment, metric, out_dir, None, paired, reference, what="bars")


def finish(
    fig, summary, experiment, metric, out_dir, legend_axes, paired, reference, what="points"
):
    """The figure's title from the metric table, its error bars explained, and one legend of the
    strategies for all its panels (below them, over no data); written as
    OUT/<experiment>_<metric>.png."""
    meaning = metric_table().get(metric, {}).get("meaning")
    counts = summary_counts(summary, None, {metric})
    note = ci_note(counts).replace("a point", "a bar" if what == "bars" else "a point")
    if paired:
        note += (
            f"\ndifferences: strategy − {reference} on the same (paired) trials, with their 95 % CI"
        )
    title = f"{experiment}: {metric}" + (
        "\n" + "\n".join(textwrap.wrap(meaning.replace("`", ""), 90)) if meaning else ""
    )
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()  # before the legend is placed below the panels it lays out
    if legend_axes is not None:
        handles, labels = legend_axes.get_legend_handles_labels()
        legend = fig.legend(
            handles,
            labels,
            fontsize=8,
            loc="upper center",
            bbox_to_anchor=(0.5, 0.0),
            ncol=min(len(labels), 4),
            title=note,
            title_fontsize=8,
        )
    else:
        legend = fig.legend(
            [],
            [],
            loc="upper center",
            bbox_to_anchor=(0.5, 0.0),
            title=note,
            title_fontsize=8,
            frameon=False,
        )
    legend.set_in_layout(False)
    save(fig, out_dir, f"{experiment}_{metric}")


def plot_experiment(folder, out_dir):
    """Every metric of one experiment's summary.json: a figure each, in OUT_DIR/figures/."""
    path = os.path.join(folder, "summary.json")
    summary = read_json(path)
    if (
        not isinstance(summary, dict)
        or not isinstance(summary.get("points"), list)
        or not summary["points"]
    ):
        fail(f'{path}: not an aspomdp summary (no "points")')
    experiment = summary.get("experiment") or os.path.basename(os.path.normpath(folder))
    single = len(summary["points"]) == 1
    for metric in drawn_metrics(summary, experiment):
        (plot_single_point if single else plot_sweep)(summary, experiment, metric, out_dir)


class Figure(typing.NamedTuple):
    """A row of FIGURES."""

    name: str  # figures/NAME.png, and figures/NAME.md beside a table
    inputs: tuple  # what it reads in RESULTS, runs (RESULTS/RUN/) or files, in its drawing's order
    draw: typing.Callable  # draw(results, the row)
    world: str = ""  # the paper's figure again in another world: the title says which


# The runs of looks_2x2, in the order its cells name them.
LOOKS_RUNS = tuple(
    dict.fromkeys(name for cell in LOOKS_CELLS for name in (*cell[1:4], ALL_TARGETS[cell[3]]))
)
BENCH = "bench/bench_search.json"  # the policies' decision costs (scripts/bench)

# Every figure of the paper's experiments and of ours beside them, in the order they are drawn:
# the paper's simulation (classes clustered in rooms), the independent world, the camera world,
# then the sensitivity runs, the ablations and the worlds x look models.
FIGURES = [
    Figure("fig4", ("fig4",), fig4),
    Figure("fig5", ("fig5",), fig5),
    Figure("fig6", ("fig6",), fig6),
    Figure("fig7", ("fig7",), fig7),
    Figure("fig7_office", ("fig7_office",), fig7_office),
    Figure("fig7_misspecified", ("fig7_misspecified",), fig7_misspecified),
    Figure("fig8", ("fig8",), fig8),
    Figure("ablation_reuse", ("ablation_reuse",), ablation),
    Figure("ablation_trust", ("ablation_trust",), ablation_trust),
    Figure("table1", ("table1",), table1),
    Figure("fig4_independent", ("fig4_independent",), fig4, INDEPENDENT),
    Figure("fig5_independent", ("fig5_independent",), fig5, INDEPENDENT),
    Figure("fig6_independent", ("fig6_independent",), fig6, INDEPENDENT),
    Figure("fig8_independent", ("fig8_independent",), fig8, INDEPENDENT),
    Figure("ablation_reuse_independent", ("ablation_reuse_independent",), ablation, INDEPENDENT),
    Figure("table1_independent", ("table1_independent",), table1, INDEPENDENT),
    Figure("fig7_independent", ("fig7_independent",), fig7, INDEPENDENT),
    Figure("fig5_camera", ("fig5_camera",), fig5, CAMERA),
    Figure("table1_camera", ("table1_camera",), table1, CAMERA),
    Figure("fig7_camera", ("fig7_camera",), fig7, CAMERA),
    Figure(
        "sensitivity",
        ("sensitivity_cluster", "sensitivity_history", "sensitivity_camera"),
        sensitivity,
    ),
    Figure("sensitivity_time", ("sensitivity_time",), sensitivity_time),
    Figure(
        "ablation_policy",
        ("ablation_policy", "ablation_policy_office", "table1_policy", BENCH),
        policy_ablation,
    ),
    Figure("ablation_pouct", ("ablation_pouct", "ablation_pouct_office", BENCH), pouct_ablation),
    Figure("ablation_kernel", ("ablation_kernel",), kernel_ablation),
    Figure("pouct_convergence", ("pouct_convergence/decisions.csv",), pouct_convergence),
    Figure("looks_2x2", LOOKS_RUNS, looks_2x2),
]


def draw_figure(results, name):
    """One figure of FIGURES, by name."""
    spec = next(f for f in FIGURES if f.name == name)
    spec.draw(results, spec)


def draw_paper(results):
    for spec in FIGURES:
        spec.draw(results, spec)


def main():
    results = results_dir("plot", __doc__)
    if results is None:
        return
    try:
        plot_results(results)
    except InputError as e:  # an output that cannot be written
        fail(e)


def plot_results(results):
    if os.path.isfile(os.path.join(results, "summary.json")):
        plot_experiment(results, results)
        return
    paper = paper_experiments()
    folders = sorted(
        d
        for d in os.listdir(results)
        if d not in NOT_EXPERIMENTS and os.path.isdir(os.path.join(results, d))
    )
    summed = {d for d in folders if os.path.isfile(os.path.join(results, d, "summary.json"))}
    own = [d for d in folders if d in summed and d not in paper]
    paper_here = bool(summed & paper)
    if not own and not paper_here:
        fail(f"{results}: no experiment in it (no summary.json, in it or in a folder of it)")
    if paper_here:  # the paper's figures say which of their runs are missing
        draw_paper(results)
    for d in own:
        plot_experiment(os.path.join(results, d), results)
    for d in folders:
        # robustness/ holds the robustness study's runs, which scripts/claims reads.
        if d not in summed and not (paper_here and d in paper) and d != "robustness":
            print(
                f"plot: {os.path.join(results, d)}: no summary.json, not an experiment; skipping it"
            )


if __name__ == "__main__":
    main()
