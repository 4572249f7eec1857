"""scripts/plot_figures.py on synthetic results directories: every figure it draws is written
(a PNG that Pillow opens and that is not one flat colour) with its markdown tables, and a figure
whose inputs are missing is skipped with a note while the others are still drawn (those drawn
from trials.csv, too, where only the summaries are there); scripts/plot refuses a missing
folder, one without any experiment, or a summary.json cut short with one line and exit 2, and
reads a relative RESULTS_DIR from the caller's folder."""
import csv
import itertools
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

from PIL import Image

REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPOSITORY, "scripts", "plot_figures.py")
WRAPPER = os.path.join(REPOSITORY, "scripts", "plot")

# The metrics of every strategy in a summary.json, as aspomdp writes them.
METRICS = (
    "accuracy",
    "claimed_present",
    "error_cells",
    "existence_error",
    "found",
    "scenes",
    "time",
    "top1_correct",
    "top2_correct",
)
TRIAL_COLUMNS = (
    "target_class",
    "target_present",
    "true_room",
    "true_cell",
    "reported_cell",
    "error_cells",
    "accuracy",
    "time",
    "terminated_by",
    "scenes",
    "events",
    "revisions",
    "found",
    "claimed_present",
    "top1_correct",
    "top2_correct",
    "existence_error",
)
TRIALS = 4  # trials a point a strategy in trials.csv


def statistic(rng, metric, n):
    if metric == "time":
        mean = rng.uniform(20, 200)
    elif metric in ("error_cells", "scenes"):
        mean = rng.uniform(0.5, 8)
    else:
        mean = rng.uniform(0.3, 0.95)
    half = 0.05 * mean
    return {"ci95": [mean - half, mean + half], "mean": mean, "n": n, "std": 2 * half}


def write_run(results, name, strategies, sweep=None, bench=False):
    """RESULTS/name/summary.json and trials.csv shaped like aspomdp's: the cartesian product of
    `sweep` ({axis: values}; none: one point, {}), every strategy at every point with every
    metric, a paired test of each two strategies in time and accuracy, and TRIALS trials each."""
    rng = random.Random(name)
    sweep = sweep or {}
    axes = sorted(sweep)
    points = [dict(zip(axes, values)) for values in itertools.product(*(sweep[a] for a in axes))]
    summary = {
        "config": {
            "description": f"A synthetic {name}.",
            "domain": "domain_paper.json",
            "experiment": name,
            "seed": 1,
            "strategies": [{"name": s, "strategy": s} for s in strategies],
            "sweep": sweep,
            "trials": TRIALS,
        },
        "experiment": name,
        "git_revision": "0123456789ab",
        "pairs": [],
        "points": [],
        "seed": 1,
        "settings": {},
        "trials": TRIALS,
    }
    rows = []
    for index, point in enumerate(points):
        summary["points"].append(
            {
                "point": point,
                "strategies": {
                    s: {m: statistic(rng, m, TRIALS) for m in METRICS} for s in strategies
                },
            }
        )
        for a, b in itertools.combinations(strategies, 2):
            for metric in ("accuracy", "time"):
                diff = rng.uniform(-5, 5)
                summary["pairs"].append(
                    {
                        "a": a,
                        "b": b,
                        "ci95": [diff - 1, diff + 1],
                        "mean_diff": diff,
                        "metric": metric,
                        "n": TRIALS,
                        "p_t": rng.uniform(1e-6, 0.5),
                        "p_wilcoxon": rng.uniform(1e-6, 0.5),
                        "point": point,
                        "t": 1.0,
                        "wilcoxon_w": 3.0,
                    }
                )
        for trial, strategy in itertools.product(range(TRIALS), strategies):
            error = rng.randint(0, 8)
            rows.append(
                {
                    "experiment": name,
                    "point": index,
                    "trial": trial,
                    "strategy": strategy,
                    "seed": 1,
                    **point,
                    "target_class": "printer",
                    "target_present": 1,
                    "true_room": "study",
                    "true_cell": 31,
                    "reported_cell": 31 + error,
                    "error_cells": error,
                    "accuracy": rng.choice((0, 0.5, 1)),
                    "time": round(rng.uniform(10, 300), 2),
                    "terminated_by": rng.choice(("claimed", "time_limit", "settled")),
                    "scenes": 20,
                    "events": 40,
                    "revisions": 0,
                    "found": 1,
                    "claimed_present": 1,
                    "top1_correct": 1,
                    "top2_correct": 1,
                    "existence_error": "",
                }
            )
    os.makedirs(os.path.join(results, name), exist_ok=True)
    with open(os.path.join(results, name, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, sort_keys=True)
    with open(os.path.join(results, name, "trials.csv"), "w", newline="") as f:
        writer = csv.DictWriter(
            f, ["experiment", "point", "trial", "strategy", "seed", *axes, *TRIAL_COLUMNS]
        )
        writer.writeheader()
        writer.writerows(rows)


def write_bench(results):
    """results/bench/bench_search.json with the policies' decision costs (medians)."""
    runs = [
        "BM_PolicyDecision/0/0",
        "BM_PolicyDecision/1/0",
        "BM_PolicyDecision/2/0",
        "BM_PolicyDecision/3/0",
        "BM_PolicyDecision/-1/150",
        "BM_PolicyDecision/-1/1000",
    ]
    benchmarks = [
        {
            "name": f"{r}_{agg}",
            "run_name": r,
            "aggregate_name": agg,
            "real_time": 1500.0 + i,
            "time_unit": "ns",
        }
        for i, r in enumerate(runs)
        for agg in ("mean", "median")
    ]
    os.makedirs(os.path.join(results, "bench"), exist_ok=True)
    with open(os.path.join(results, "bench", "bench_search.json"), "w") as f:
        json.dump({"benchmarks": benchmarks}, f)


KNOWLEDGE = [0.0, 0.5, 1.0]
TARGETS = ["microwave", "humanoid"]
LIMITS7 = [25, 50, 100]
TABLE1 = ["asp_pomdp", "heuristic", "heuristic_asp", "pomdp_only"]
CORRELATED = ["asp_pomdp_correlated", "pomdp_only_correlated"]
POLICIES = [
    f"{base}_{p}"
    for base in ("pomdp", "asp")
    for p in ("one_step", "lookahead2", "lookahead3", "kernel")
]

# Every run plot_figures.py reads: name -> (strategies, sweep).
RUNS = {
    "fig4": (["asp_defaults", "asp_no_defaults"], {"knowledge": KNOWLEDGE}),
    "fig5": (["asp_pomdp", "pomdp_only"], {"knowledge": KNOWLEDGE, "time_limit": [100, 1000]}),
    "fig5_camera": (
        ["asp_pomdp", "pomdp_only", *CORRELATED],
        {"knowledge": KNOWLEDGE, "time_limit": [100, 1000]},
    ),
    "fig5_correlated": (
        ["asp_pomdp", "pomdp_only", *CORRELATED],
        {"knowledge": KNOWLEDGE, "time_limit": [100, 1000]},
    ),
    "fig6": (["dynamic_kb", "static_kb", "trust_factor", "trust_factor_recursive"], None),
    "fig7": (
        ["baseline", "exact", "expectation", "sampling", "upper_bound"],
        {"time_limit": LIMITS7},
    ),
    "fig7_office": (
        ["baseline", "exact", "expectation", "sampling", "upper_bound"],
        {"time_limit": LIMITS7},
    ),
    "fig7_misspecified": (
        ["baseline", "exact", "expectation", "sampling", "upper_bound"],
        {"time_limit": LIMITS7},
    ),
    "fig7_camera": (
        ["baseline", "baseline_correlated", "sampling", "sampling_correlated"],
        {"time_limit": LIMITS7},
    ),
    "fig7_correlated": (
        ["baseline", "baseline_correlated", "sampling", "sampling_correlated"],
        {"time_limit": LIMITS7},
    ),
    "fig8": (
        ["expectation", "sampling", "upper_bound"],
        {"beta_alpha": [3, 6], "beta_beta": [1, 2]},
    ),
    "ablation_reuse": (["discard", "reuse"], None),
    "ablation_trust": (
        ["static_kb", "trust_w0.5_r0", "trust_w0.7_r0", "trust_w0.5_r0_recursive"],
        None,
    ),
    "table1": (TABLE1, {"target_classes": TARGETS}),
    "table1_camera": (TABLE1 + CORRELATED, {"target_classes": TARGETS}),
    "table1_correlated": (TABLE1 + CORRELATED, {"target_classes": TARGETS}),
    "table1_all_targets_camera": (TABLE1 + CORRELATED, {"target_classes": ["chair", *TARGETS]}),
    "table1_all_targets_correlated": (TABLE1 + CORRELATED, {"target_classes": ["chair", *TARGETS]}),
    "sensitivity_cluster": (
        ["asp_defaults", "asp_no_defaults", "asp_pomdp"],
        {"knowledge": [0.4, 1.0], "p_cluster": [0.5, 0.95]},
    ),
    "sensitivity_history": (
        ["baseline", "sampling"],
        {"history_domains": [0, 6], "time_limit": [25, 100]},
    ),
    "sensitivity_camera": (["asp_pomdp"], {"camera_radius": [0.5, 1.0], "time_limit": [100, 1000]}),
    "sensitivity_time": (
        ["asp_pomdp"],
        {"move_time": [0.5, 1.0], "operator_time_scale": [0.5, 1.0], "scene_time": [0.2, 0.4]},
    ),
    "ablation_policy": (POLICIES, None),
    "ablation_policy_office": (POLICIES, None),
    "table1_policy": (
        ["heuristic"]
        + [
            f"{base}_{p}"
            for base in ("asp_pomdp", "pomdp_only")
            for p in ("one_step", "lookahead2", "kernel")
        ],
        {"target_classes": TARGETS},
    ),
    "ablation_pouct": (
        [
            "one_step",
            "lookahead_h2",
            "kernel",
            "pouct_150",
            "pouct_1000",
            "pouct_1000_beam8",
            "pouct_genmos",
            "greedy",
        ],
        None,
    ),
    "ablation_pouct_office": (
        ["asp_pomdp", "heuristic", "one_step", "kernel", "pouct_150"],
        {"target_classes": TARGETS},
    ),
    "ablation_kernel": (
        ["one_step", "kernel", "kernel_no_corner", "kernel_visibility", "kernel_radius0"],
        None,
    ),
}
for _name in ("fig4", "fig5", "fig6", "fig7", "fig8", "ablation_reuse", "table1"):
    RUNS[_name + "_independent"] = RUNS[_name]

# What plot_figures.py writes to RESULTS/figures/ from all of RUNS.
FIGURES = {
    "fig4",
    "fig5",
    "fig6",
    "fig7",
    "fig7_office",
    "fig7_misspecified",
    "fig8",
    "ablation_reuse",
    "ablation_trust",
    "table1",
    "fig4_independent",
    "fig5_independent",
    "fig6_independent",
    "fig7_independent",
    "fig8_independent",
    "ablation_reuse_independent",
    "table1_independent",
    "fig5_camera",
    "fig7_camera",
    "table1_camera",
    "sensitivity",
    "sensitivity_time",
    "ablation_policy",
    "ablation_pouct",
    "looks_2x2",
    "pouct_convergence",
}
TABLES = {
    "table1",
    "table1_independent",
    "table1_camera",
    "ablation_policy",
    "ablation_pouct",
    "looks_2x2",
    "ablation_kernel",
    "pouct_convergence",
}


def write_convergence(results):
    """results/pouct_convergence/decisions.csv as `aspomdp pouct-convergence` writes it."""
    rng = random.Random("convergence")
    os.makedirs(os.path.join(results, "pouct_convergence"), exist_ok=True)
    with open(os.path.join(results, "pouct_convergence", "decisions.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(
            [
                "setting",
                "problem",
                "floor",
                "simulations",
                "seed",
                "choice",
                "best",
                "regret",
                "estimate",
                "choice_value",
            ]
        )
        for setting in ("time_c100", "time_spread", "claims_c100", "claims_spread"):
            for problem, floor in enumerate(
                ("two rooms of 2 x 2; always present", "three rooms of 1 x 2")
            ):
                for simulations in (10, 100, 1000):
                    for seed in range(3):
                        regret = rng.choice((0.0, rng.uniform(0, 2)))
                        writer.writerow(
                            [
                                setting,
                                problem,
                                floor,
                                simulations,
                                seed,
                                1,
                                1 if regret == 0 else 2,
                                regret,
                                -5.0,
                                -4.0,
                            ]
                        )


def write_results(results, leave_out=(), bench=True):
    for name, (strategies, sweep) in RUNS.items():
        if name not in leave_out:
            write_run(results, name, strategies, sweep)
    if bench:
        write_bench(results)
    write_convergence(results)


def plot(results):
    done = subprocess.run(
        [sys.executable, SCRIPT, results],
        capture_output=True,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def written(results):
    out = os.path.join(results, "figures")
    return set(os.listdir(out)) if os.path.isdir(out) else set()


def expected(figures, tables):
    return {f + ".png" for f in figures} | {t + ".md" for t in tables}


class Drawing(unittest.TestCase):
    """A case that checks what plot_figures.py wrote."""

    def assert_picture(self, path):
        self.assertGreater(os.path.getsize(path), 0, path)
        with Image.open(path) as image:
            image.verify()
        with Image.open(path) as image:
            self.assertEqual(image.format, "PNG", path)
            self.assertGreater(image.width * image.height, 0, path)
            extrema = image.convert("RGB").getextrema()
            self.assertTrue(any(low < high for low, high in extrema), f"{path} is one flat colour")

    def assert_table(self, path):
        with open(path) as f:
            text = f.read()
        self.assertIn("|---|", text, path)
        for table in table_blocks(text):
            header = cells(table[0])
            for row in table[1:]:
                self.assertEqual(len(cells(row)), len(header), f"{path}: {row!r} under {header}")


def table_blocks(text):
    """The markdown tables of a text: each a list of its lines, the header first."""
    blocks, block = [], []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            block.append(line)
        elif block:
            blocks.append(block)
            block = []
    return blocks


def cells(row):
    """A markdown table row's cells ("\\|" is a bar inside a cell)."""
    return re.split(r"(?<!\\)\|", row.strip())[1:-1]


class EveryFigure(Drawing):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_figures_")
        write_results(cls.tmp)
        cls.stdout = plot(cls.tmp)
        cls.figures = os.path.join(cls.tmp, "figures")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_every_figure_and_table_is_written_and_nothing_else(self):
        self.assertEqual(written(self.tmp), expected(FIGURES, TABLES))
        self.assertNotIn("skipping", self.stdout)

    def test_every_figure_is_a_png_with_something_drawn(self):
        for name in sorted(FIGURES):
            with self.subTest(figure=name):
                self.assert_picture(os.path.join(self.figures, name + ".png"))

    def test_every_table_is_a_markdown_table(self):
        for name in sorted(TABLES):
            with self.subTest(table=name):
                self.assert_table(os.path.join(self.figures, name + ".md"))

    def test_the_tables_read_their_inputs(self):
        with open(os.path.join(self.figures, "table1.md")) as f:
            table1 = f.read()
        self.assertIn("microwave (ours) | microwave (paper)", table1)
        self.assertIn("| POMDP only |", table1)
        self.assertIn(f"{TRIALS} paired trials per target", table1)
        with open(os.path.join(self.figures, "ablation_policy.md")) as f:
            policy = f.read()
        self.assertIn("office floor", policy)
        self.assertIn("Table I rerun with each policy", policy)
        self.assertIn(
            "| 1.50 |", policy
        )  # the one-step policy's cost from bench_search.json, in µs
        with open(os.path.join(self.figures, "ablation_pouct.md")) as f:
            self.assertIn("POUCT, GenMOS's values", f.read())

    def test_the_looks_table_has_a_heading_a_column(self):
        with open(os.path.join(self.figures, "looks_2x2.md")) as f:
            table = table_blocks(f.read())[0]
        self.assertEqual(len(table), 2 + 4)  # header, rule, the four cells of the 2 x 2
        self.assertEqual([len(cells(line)) for line in table], [12] * 6)
        self.assertEqual(cells(table[0])[9].strip(), "mean over every target")
        # The committed tables (results/ has no trials.csv to redraw them from) have the same
        # heading.
        for path in ("figures/looks_2x2.md", "README.md"):
            with open(os.path.join(REPOSITORY, "results", path)) as f:
                committed = next(
                    t for t in table_blocks(f.read()) if t[0].startswith("| world / robot |")
                )
            with self.subTest(path=path):
                self.assertEqual(committed[0], table[0])
                self.assertEqual([len(cells(line)) for line in committed], [12] * 6)


class MissingInputs(Drawing):
    def test_an_empty_directory_is_refused_in_one_line(self):
        with tempfile.TemporaryDirectory() as results:
            done = subprocess.run(
                [sys.executable, SCRIPT, results],
                capture_output=True,
                text=True,
                env={**os.environ, "MPLBACKEND": "Agg"},
            )
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertEqual(done.stdout, "")
            self.assertEqual(
                done.stderr.splitlines(),
                [
                    f"plot: {results}: no experiment in it (no summary.json, in it or in a folder "
                    "of it)"
                ],
            )
            self.assertEqual(os.listdir(results), [])

    def test_one_paper_run_names_the_others_missing(self):
        with tempfile.TemporaryDirectory() as results:
            write_run(results, "fig4", *RUNS["fig4"])
            stdout = plot(results)
            self.assertEqual(written(results), {"fig4.png"})
            for name in (
                "fig5_independent",
                "fig7_camera",
                "sensitivity_time",
                "ablation_pouct_office",
                "table1_all_targets_camera",
            ):
                self.assertIn(f"missing, skipping {name}", stdout)

    def test_without_trials_csv_the_figures_of_trials_are_skipped(self):
        with tempfile.TemporaryDirectory() as results:
            write_results(results)
            for name in RUNS:
                os.unlink(os.path.join(results, name, "trials.csv"))
            stdout = plot(results)
            from_trials = {
                "fig6",
                "fig6_independent",
                "ablation_trust",
                "sensitivity_time",
                "looks_2x2",
            }
            self.assertEqual(
                written(results), expected(FIGURES - from_trials, TABLES - {"looks_2x2"})
            )
            for name in ("fig6", "ablation_trust", "sensitivity_time"):
                self.assertIn(
                    f"plot: {os.path.join(results, name, 'trials.csv')} missing "
                    "(scripts/reproduce writes it), "
                    f"skipping {name}",
                    stdout,
                )
            self.assertIn(
                f"{os.path.join(results, 'fig5_correlated', 'trials.csv')} missing "
                "(scripts/reproduce writes "
                "it), skipping looks_2x2",
                stdout,
            )

    def test_a_figure_without_its_inputs_is_skipped_and_the_others_drawn(self):
        with tempfile.TemporaryDirectory() as results:
            # fig8 and one of the three sensitivity runs: their figures are skipped; one of the
            # eight runs of the 2x2: the figure and its table are; the paper domain's policy and
            # POUCT ablations, Table I with each policy and the benchmark: those figures are
            # drawn from what remains.
            write_results(
                results,
                leave_out=(
                    "fig8",
                    "sensitivity_camera",
                    "table1_all_targets_camera",
                    "ablation_policy",
                    "table1_policy",
                    "ablation_pouct_office",
                ),
                bench=False,
            )
            stdout = plot(results)
            self.assertIn("missing, skipping fig8", stdout)
            self.assertIn("missing, skipping sensitivity_camera", stdout)
            self.assertEqual(
                written(results),
                expected(FIGURES - {"fig8", "sensitivity", "looks_2x2"}, TABLES - {"looks_2x2"}),
            )
            for name in (
                "fig8_independent",
                "sensitivity_time",
                "ablation_policy",
                "ablation_pouct",
            ):
                self.assert_picture(os.path.join(results, "figures", name + ".png"))
            with open(os.path.join(results, "figures", "ablation_policy.md")) as f:
                policy = f.read()
            self.assertIn("office floor", policy)
            self.assertNotIn("paper domain", policy)
            self.assertNotIn("Table I rerun", policy)
            self.assertNotIn("| 1.50 |", policy)  # no benchmark: no cost


def load_script():
    """scripts/plot_figures.py as a module, its save() keeping each figure (by name) instead of
    writing it."""
    import importlib.util
    import matplotlib

    matplotlib.use("Agg")
    sys.path.insert(0, os.path.dirname(SCRIPT))
    spec = importlib.util.spec_from_file_location("plot_figures_under_test", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    kept = {}

    def keep(fig, results, name):
        fig.tight_layout()
        fig.canvas.draw()
        kept[name] = fig

    module.save = keep
    return module, kept


def legend_texts(fig):
    legends = [*fig.legends, *(ax.get_legend() for ax in fig.axes)]
    return [
        t.get_text()
        for legend in legends
        if legend is not None
        for t in [legend.get_title(), *legend.get_texts()]
    ]


class FigureTable(unittest.TestCase):
    """FIGURES names each figure once, and reads only runs the reproduction makes (or files it
    writes): a figure's input misspelt would be skipped as a run not made."""

    def test_every_input_is_a_run_of_the_reproduction(self):
        module, _ = load_script()
        paper = module.paper_experiments()
        names = [spec.name for spec in module.FIGURES]
        self.assertEqual(len(names), len(set(names)))
        for spec in module.FIGURES:
            for name in spec.inputs:
                self.assertTrue(name in paper or "/" in name, f"{spec.name} reads {name}")
        read = {name for spec in module.FIGURES for name in spec.inputs}
        # Table I over every target is read by scripts/claims alone, except in looks_2x2's worlds.
        self.assertEqual(paper - read, {"table1_all_targets", "table1_all_targets_independent"})


class FiguresExplainThemselves(unittest.TestCase):
    """What a reader needs is on the figures: what the error bars are and their n, every drawn
    series in a legend, and the sensitivity figures' legends clear of their panels."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_figures_legends_")
        write_results(cls.tmp)
        cls.module, cls.kept = load_script()
        for name in (
            "fig4",
            "fig5",
            "fig6",
            "fig7",
            "fig8",
            "ablation_reuse",
            "ablation_trust",
            "sensitivity",
            "sensitivity_time",
        ):
            cls.module.draw_figure(cls.tmp, name)

    @classmethod
    def tearDownClass(cls):
        import matplotlib.pyplot as plt

        plt.close("all")
        shutil.rmtree(cls.tmp)

    def all_texts(self, name):
        import matplotlib.text

        return " ".join(t.get_text() for t in self.kept[name].findobj(matplotlib.text.Text))

    def test_error_bars_are_explained_with_their_n(self):
        for name in (
            "fig4",
            "fig5",
            "fig7",
            "fig8",
            "ablation_reuse",
            "sensitivity",
            "sensitivity_time",
        ):
            with self.subTest(figure=name):
                text = self.all_texts(name)
                self.assertIn("error bars: 95 % CI of the mean", text)
                self.assertIn(f"n = {TRIALS} trials", text)
        self.assertIn("95 % confidence band", self.all_texts("fig6"))
        self.assertIn("Wilson interval", self.all_texts("ablation_trust"))

    def test_fig6_threshold_line_is_in_the_legend(self):
        self.assertTrue(any("4 cells" in t for t in legend_texts(self.kept["fig6"])))

    def test_fig7_every_faint_dotted_curve_is_in_the_legend(self):
        fig = self.kept["fig7"]
        dotted = [line for line in fig.axes[0].get_lines() if line.get_linestyle() == ":"]
        self.assertGreater(len(dotted), 0)
        described = [t for t in legend_texts(fig) if "faint dotted" in t]
        self.assertEqual(len(described), len(dotted))

    def test_no_title_names_an_issue(self):
        for name, fig in self.kept.items():
            titles = [fig._suptitle.get_text() if fig._suptitle else ""] + [
                ax.get_title() for ax in fig.axes
            ]
            for title in titles:
                with self.subTest(figure=name, title=title):
                    self.assertNotIn("#", title)
                    self.assertNotIn("issue", title.lower())

    def test_sensitivity_time_marks_each_chosen_value_apart_from_the_paper(self):
        fig = self.kept["sensitivity_time"]
        # domain_paper.json's move_time and scene_time, operator_time_scale's default (aspomdp
        # parameters).
        chosen = {
            "move time (per cell)": 1,
            "scene time": 0.2,
            "operator times (× the domain's)": 1,
        }
        self.assertEqual(
            [ax.get_xlabel() for ax in fig.axes], [f"{k} (ours: {v:g})" for k, v in chosen.items()]
        )
        for ax, value in zip(fig.axes, chosen.values()):
            with self.subTest(panel=ax.get_title()):
                vertical = [
                    line for line in ax.get_lines() if list(line.get_xdata()) == [value, value]
                ]
                paper = [line for line in ax.get_lines() if list(line.get_ydata()) == [0.96, 0.96]]
                self.assertEqual(len(vertical), 1)
                self.assertEqual(len(paper), 1)
                self.assertNotEqual(
                    (vertical[0].get_color(), vertical[0].get_linestyle()),
                    (paper[0].get_color(), paper[0].get_linestyle()),
                )
                self.assertIn(f" ours: {value:g}", [t.get_text() for t in ax.texts])
        self.assertNotIn("our chosen value, 1", legend_texts(fig))

    def test_sensitivity_time_reads_the_chosen_values(self):
        with tempfile.TemporaryDirectory() as results:
            write_run(results, "sensitivity_time", *RUNS["sensitivity_time"])
            path = os.path.join(results, "sensitivity_time", "summary.json")
            with open(path) as f:
                summary = json.load(f)
            summary["config"].setdefault("settings", {})[
                "scene_time"
            ] = 0.4  # the experiment's own, over the domain's 0.2
            with open(path, "w") as f:
                json.dump(summary, f)
            self.module.draw_figure(results, "sensitivity_time")
            self.assertEqual(
                self.kept["sensitivity_time"].axes[1].get_xlabel(), "scene time (ours: 0.4)"
            )
            self.module.draw_figure(self.tmp, "sensitivity_time")  # the other tests' figure back

    def test_sensitivity_legends_are_outside_the_panels(self):
        for name in ("sensitivity", "sensitivity_time"):
            fig = self.kept[name]
            renderer = fig.canvas.get_renderer()
            legends = [
                legend for legend in [*fig.legends, *(ax.get_legend() for ax in fig.axes)] if legend
            ]
            self.assertGreater(len(legends), 0, name)
            for legend in legends:
                box = legend.get_window_extent(renderer)
                for ax in fig.axes:
                    with self.subTest(figure=name, legend=legend.get_title().get_text()):
                        self.assertFalse(box.overlaps(ax.get_window_extent(renderer)))


def run_wrapper(*args, cwd=None):
    return subprocess.run(
        [WRAPPER, *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )


class Refusals(Drawing):
    def assert_refused(self, done, line):
        self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
        self.assertEqual(done.stderr.strip().splitlines(), [line])

    def test_a_missing_folder_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            missing = os.path.join(tmp, "missing")
            done = run_wrapper(missing)
            self.assert_refused(done, f"plot: {missing}: no such folder")
            self.assertEqual(done.stdout, "")
            self.assertFalse(os.path.exists(missing))

    def test_a_truncated_summary_is_refused_and_leaves_no_partial_file(self):
        with tempfile.TemporaryDirectory() as results:
            write_run(results, "fig4", *RUNS["fig4"])
            write_run(results, "fig5", *RUNS["fig5"])
            path = os.path.join(results, "fig5", "summary.json")
            with open(path) as f:
                text = f.read()
            with open(path, "w") as f:
                f.write(text[: len(text) // 2])
            done = run_wrapper(results)
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
            self.assertRegex(
                done.stderr.strip(),
                rf"^plot: {path}: malformed JSON at line \d+, column \d+: .* "
                r"\(a truncated file\?\)$",
            )
            # Only the figure drawn before it, whole: no temporary file beside it.
            self.assertEqual(written(results), {"fig4.png"})
            self.assert_picture(os.path.join(results, "figures", "fig4.png"))

    def test_a_relative_folder_is_the_callers(self):
        with tempfile.TemporaryDirectory() as caller:
            name = "plot_relative_results"  # a name the repository has no folder of
            write_run(os.path.join(caller, name), "fig4", *RUNS["fig4"])
            done = run_wrapper(name, cwd=caller)
            self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
            self.assertIn(f"plot: wrote {name}/figures/fig4.png", done.stdout)
            self.assertEqual(written(os.path.join(caller, name)), {"fig4.png"})
            self.assertFalse(os.path.exists(os.path.join(REPOSITORY, name)))
            self.assert_refused(
                run_wrapper("results_nowhere", cwd=caller), "plot: results_nowhere: no such folder"
            )


if __name__ == "__main__":
    unittest.main()
