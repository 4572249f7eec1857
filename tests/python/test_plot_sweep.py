"""scripts/plot on a user's own experiments, run by the built aspomdp (ctest plot_own_sweep; needs
ASPOMDP_CLI): a figure a metric with a value in RUN_DIR/figures/<experiment>_<metric>.png, a
line a strategy over the swept parameter with its paired differences below, a bar a strategy
without a sweep, a panel per value of a second swept parameter; a folder that is no experiment
is named and skipped, and a RUN_DIR holding no experiment is refused with one line and exit 2."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

from PIL import Image

CLI = os.environ["ASPOMDP_CLI"]
REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLOT = os.path.join(REPOSITORY, "scripts", "plot")
SCRIPT = os.path.join(REPOSITORY, "scripts", "plot_figures.py")

# Every metric two POMDP strategies give a value: existence_error is only metareasoning's.
DRAWN = [
    "time",
    "accuracy",
    "error_cells",
    "found",
    "claimed_present",
    "top1_correct",
    "top2_correct",
    "scenes",
]


def experiment(name, sweep=None, trials=3):
    """configs/smoke.json cut to two strategies and `trials` trials, with `sweep` (none: one
    point)."""
    with open(os.path.join(REPOSITORY, "configs", "smoke.json")) as f:
        config = json.load(f)
    config.update(
        experiment=name,
        trials=trials,
        strategies=[{"strategy": "pomdp_only"}, {"strategy": "asp_pomdp"}],
    )
    config["domain"] = os.path.join(REPOSITORY, "configs", config["domain"])
    config["settings"]["p_target_absent"] = 0  # a target every trial: the room metrics have values
    config.pop("sweep")
    if sweep:
        config["sweep"] = sweep
    return config


def run(out, config):
    path = os.path.join(out, config["experiment"] + ".json")
    with open(path, "w") as f:
        json.dump(config, f)
    done = subprocess.run(
        [CLI, "run", path, "--out", os.path.join(out, "runs")], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr


def plot(run_dir):
    return subprocess.run(
        [PLOT, run_dir],
        capture_output=True,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg", "ASPOMDP_CLI": CLI},
    )


def pngs(run_dir):
    folder = os.path.join(run_dir, "figures")
    return sorted(os.listdir(folder)) if os.path.isdir(folder) else []


def load_script():
    """scripts/plot_figures.py as a module whose save() keeps each figure instead of writing it."""
    import importlib.util
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["figure.max_open_warning"] = 0  # every figure kept for the tests to read
    sys.path.insert(0, os.path.dirname(SCRIPT))
    spec = importlib.util.spec_from_file_location("plot_figures_own_sweep", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    kept = {}

    def keep(fig, results, name):
        fig.canvas.draw()
        kept[name] = fig

    module.save = keep
    module.CLI = CLI
    return module, kept


class OwnSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_own_sweep_")
        run(cls.tmp, experiment("own_sweep", {"knowledge": [0.2, 0.8]}))
        run(cls.tmp, experiment("own_point"))
        run(
            cls.tmp,
            experiment("own_grid", {"knowledge": [0.2, 0.8], "time_limit": [50, 300]}, trials=2),
        )
        cls.runs = os.path.join(cls.tmp, "runs")
        os.makedirs(os.path.join(cls.runs, "notes"))  # no summary.json: not an experiment
        cls.done = plot(cls.runs)
        cls.module, cls.kept = load_script()
        for name in ("own_sweep", "own_point", "own_grid"):
            cls.module.plot_experiment(os.path.join(cls.runs, name), cls.runs)

    @classmethod
    def tearDownClass(cls):
        import shutil

        shutil.rmtree(cls.tmp)

    def test_a_figure_a_metric_with_values_and_nothing_else(self):
        self.assertEqual(self.done.returncode, 0, self.done.stdout + self.done.stderr)
        self.assertEqual(self.done.stderr, "")
        self.assertEqual(
            pngs(self.runs),
            sorted(f"{e}_{m}.png" for e in ("own_grid", "own_point", "own_sweep") for m in DRAWN),
        )
        for name in pngs(self.runs):
            with Image.open(os.path.join(self.runs, "figures", name)) as image:
                self.assertEqual(image.format, "PNG")
                self.assertTrue(any(lo < hi for lo, hi in image.convert("RGB").getextrema()), name)

    def test_only_the_folder_that_is_no_experiment_is_skipped(self):
        lines = self.done.stdout.splitlines()
        skipped = [line for line in lines if "skipping" in line]
        self.assertEqual(
            skipped,
            [
                f"plot: {os.path.join(self.runs, 'notes')}: no summary.json, not an experiment; "
                "skipping it"
            ],
        )
        for name in ("own_grid", "own_point", "own_sweep"):
            self.assertIn(
                f"plot: {name}: existence_error has no values (undefined for these strategies), "
                "no figure",
                lines,
            )

    def test_a_sweep_has_a_line_a_strategy_and_their_paired_difference(self):
        fig = self.kept["own_sweep_time"]
        means, differences = fig.axes[:2]
        self.assertEqual(means.get_ylabel(), "mean time (time units)")
        self.assertEqual(means.get_xlabel().split(":")[0], "knowledge")
        self.assertEqual(
            [t.get_text() for t in fig.legends[0].get_texts()], ["pomdp_only", "asp_pomdp"]
        )
        self.assertIn(
            "error bars: 95 % CI of the mean, n = 3 trials a point",
            fig.legends[0].get_title().get_text(),
        )
        self.assertTrue(
            fig._suptitle.get_text().startswith("own_sweep: time\nsimulation time of the search")
        )
        # One difference line: asp_pomdp - pomdp_only, at both knowledge values, as summary.json
        # has it.
        with open(os.path.join(self.runs, "own_sweep", "summary.json")) as f:
            summary = json.load(f)
        want = {}
        for q in summary["pairs"]:
            if q["metric"] == "time":
                sign = 1 if q["a"] == "asp_pomdp" else -1
                want[q["point"]["knowledge"]] = sign * q["mean_diff"]
        self.assertEqual(len(differences.containers), 1)
        self.assertEqual(differences.get_title(), "paired difference from pomdp_only")
        self.assertEqual(
            list(differences.containers[0].lines[0].get_ydata()), [want[0.2], want[0.8]]
        )

    def test_a_share_is_drawn_on_zero_to_one(self):
        fig = self.kept["own_sweep_found"]
        self.assertEqual(fig.axes[0].get_ylabel(), "mean found (0 or 1)")
        self.assertEqual(fig.axes[0].get_ylim(), (-0.02, 1.05))

    def test_a_single_point_is_a_bar_a_strategy(self):
        fig = self.kept["own_point_accuracy"]
        bars, differences = fig.axes
        with open(os.path.join(self.runs, "own_point", "summary.json")) as f:
            point = json.load(f)["points"][0]["strategies"]
        self.assertEqual(
            [b.get_height() for b in bars.patches],
            [point[s]["accuracy"]["mean"] for s in ("pomdp_only", "asp_pomdp")],
        )
        self.assertEqual(
            [t.get_text() for t in bars.get_xticklabels()], ["pomdp_only", "asp_pomdp"]
        )
        self.assertEqual(
            [t.get_text() for t in differences.get_xticklabels()], ["asp_pomdp − pomdp_only"]
        )

    def test_a_second_swept_parameter_is_a_panel_a_value(self):
        fig = self.kept["own_grid_accuracy"]
        # knowledge on x (first of equal length), a column a time limit, differences below.
        self.assertEqual(
            [ax.get_title() for ax in fig.axes],
            [
                "time_limit = 50",
                "time_limit = 300",
                "paired difference from pomdp_only, time_limit = 50",
                "paired difference from pomdp_only, time_limit = 300",
            ],
        )

    def test_one_experiment_folder_is_drawn_into_its_own_figures(self):
        folder = os.path.join(self.runs, "own_point")
        done = plot(folder)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(pngs(folder), sorted(f"own_point_{m}.png" for m in DRAWN))


class NoExperiment(unittest.TestCase):
    def test_a_folder_without_an_experiment_is_refused(self):
        with tempfile.TemporaryDirectory() as empty:
            os.makedirs(os.path.join(empty, "notes"))
            done = plot(empty)
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertEqual(done.stdout, "")
            self.assertEqual(
                done.stderr.splitlines(),
                [
                    f"plot: {empty}: no experiment in it (no summary.json, in it or in a folder "
                    "of it)"
                ],
            )
            self.assertEqual(sorted(os.listdir(empty)), ["notes"])


if __name__ == "__main__":
    unittest.main()
