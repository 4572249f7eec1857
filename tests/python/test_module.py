"""The Python module against the CLI (run by ctest as python_module; needs build/python on
PYTHONPATH and ASPOMDP_CLI naming the CLI binary)."""
import json
import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import pandas as pd
import pandas.testing

import aspomdp

CLI = os.environ["ASPOMDP_CLI"]
SOURCE = os.environ["ASPOMDP_SOURCE_DIR"]


def cli(*args):
    return subprocess.run([CLI, *args], cwd=SOURCE, capture_output=True, text=True)


class PythonModule(unittest.TestCase):
    def setUp(self):
        os.chdir(SOURCE)

    def test_run_equals_the_cli_files(self):
        with tempfile.TemporaryDirectory() as out:
            done = cli(
                "run",
                "configs/smoke.json",
                "--trials",
                "3",
                "--set",
                "time_limit=150",
                "--out",
                out,
                "--quiet",
            )
            self.assertEqual(done.returncode, 0, done.stderr)
            result = aspomdp.run("configs/smoke.json", trials=3, set={"time_limit": 150})
            expected = pd.read_csv(os.path.join(out, "smoke", "trials.csv"))
            with open(os.path.join(out, "smoke", "summary.json")) as f:
                summary = json.load(f)
        pandas.testing.assert_frame_equal(result.trials, expected)
        self.assertEqual(list(result.trials.columns), list(expected.columns))
        self.assertEqual(len(result.trials), 2 * 3 * 12)
        self.assertTrue(pd.api.types.is_numeric_dtype(result.trials["time"]))
        self.assertTrue(result.trials["existence_error"].isna().any())  # empty cells are NaN
        self.assertEqual(result.summary, summary)

    def test_run_takes_a_dict_and_a_seed(self):
        with open("configs/smoke.json") as f:
            config = json.load(f)
        config["domain"] = "configs/domain_paper.json"  # relative to the current directory
        a = aspomdp.run(config, trials=2, seed=9, threads=1)
        b = aspomdp.run("configs/smoke.json", trials=2, seed=9, threads=2)
        pandas.testing.assert_frame_equal(a.trials, b.trials)

    def test_metrics_are_the_clis_table_and_the_runs_columns(self):
        table = aspomdp.metrics()
        self.assertEqual(table, json.loads(cli("metrics", "--json").stdout))
        names = [m["name"] for m in table]
        self.assertEqual(len(names), len(set(names)))
        result = aspomdp.run("configs/smoke.json", trials=2)
        self.assertTrue(set(names) <= set(result.trials.columns))
        point = result.summary["points"][0]["strategies"]
        for strategy in point.values():
            self.assertEqual(set(strategy), set(names))
        paired = {m["name"] for m in table if m["paired"]}
        self.assertEqual({p["metric"] for p in result.summary["pairs"]}, paired)

    def test_prior_gives_the_papers_figure_2(self):
        p = aspomdp.prior("configs/example_fig2.json", "printer")
        self.assertEqual(p["rooms"], ["bedroom", "study", "kitchen"])
        for ours, paper in zip(p["alpha"], [0.250, 1.141, 0.375]):
            self.assertAlmostEqual(ours, paper, delta=5e-4)
        for ours, paper in zip(p["prior"], [0.142, 0.646, 0.212]):
            self.assertAlmostEqual(ours, paper, delta=5e-4)
        done = cli("prior", "--kb", "configs/example_fig2.json", "--target", "printer", "--json")
        self.assertEqual(p, json.loads(done.stdout))

    def test_answer_set_equals_the_cli(self):
        done = cli("answer-set", "--kb", "configs/example_fig2.json", "--json", "--no-defaults")
        self.assertEqual(
            aspomdp.answer_set("configs/example_fig2.json", defaults=False), json.loads(done.stdout)
        )

    def test_trial_and_its_trace_equal_the_cli(self):
        with tempfile.TemporaryDirectory() as out:
            trace = os.path.join(out, "trace.jsonl")
            done = cli(
                "trial",
                "--config",
                "configs/domain_paper.json",
                "--strategy",
                "trust_factor",
                "--seed",
                "4",
                "--trial",
                "2",
                "--knowledge",
                "0.3",
                "--option",
                "w=0.7",
                "--set",
                "time_limit=300",
                "--start",
                "3,2",
                "--trace",
                trace,
            )
            self.assertEqual(done.returncode, 0, done.stderr)
            with open(trace) as f:
                lines = [json.loads(line) for line in f]
        result, events = aspomdp.trial(
            "configs/domain_paper.json",
            "trust_factor",
            4,
            trial=2,
            trace=True,
            knowledge=0.3,
            options={"w": 0.7},
            time_limit=300,
            start=(3, 2),
        )
        self.assertEqual(result, json.loads(done.stdout))
        self.assertEqual(events, lines)
        self.assertEqual(
            aspomdp.trial(
                "configs/domain_paper.json",
                "trust_factor",
                4,
                trial=2,
                knowledge=0.3,
                options={"w": 0.7},
                time_limit=300,
                start="3,2",
            ),
            result,
        )

    def test_bad_input_raises_the_clis_message(self):
        cases = [
            (
                lambda: aspomdp.prior("configs/example_fig2.json", "printr"),
                ["prior", "--kb", "configs/example_fig2.json", "--target", "printr"],
            ),
            (
                lambda: aspomdp.prior("configs/nonexistent.json", "printer"),
                ["prior", "--kb", "configs/nonexistent.json", "--target", "printer"],
            ),
            (
                lambda: aspomdp.run("configs/smoke.json", set={"time_limt": 3}),
                [
                    "run",
                    "configs/smoke.json",
                    "--set",
                    "time_limt=3",
                    "--out",
                    "/nonexistent/never",
                ],
            ),
            (
                lambda: aspomdp.trial("configs/domain_paper.json", "asp_pomdpp", 1),
                ["trial", "--config", "configs/domain_paper.json", "--strategy", "asp_pomdpp"],
            ),
            (
                lambda: aspomdp.trial("configs/domain_paper.json", "pomdp_only", 1, horizon=7),
                [
                    "trial",
                    "--config",
                    "configs/domain_paper.json",
                    "--strategy",
                    "pomdp_only",
                    "--set",
                    "horizon=7",
                ],
            ),
        ]
        for call, args in cases:
            done = cli(*args)
            self.assertEqual(done.returncode, 2, args)
            line = done.stderr.strip()
            self.assertTrue(line.startswith("aspomdp: "), line)
            with self.assertRaises(aspomdp.InputError) as caught:
                call()
            self.assertIsInstance(caught.exception, ValueError)
            self.assertEqual(str(caught.exception), line[len("aspomdp: ") :])

    def test_wrong_types_and_values_name_the_parameter(self):
        domain = "configs/domain_paper.json"
        type_errors = [
            (lambda: aspomdp.trial(domain, None, 1), "strategy must be a str, not NoneType"),
            (lambda: aspomdp.trial(domain, "pomdp_only", "1"), "seed must be an int, not str"),
            (lambda: aspomdp.trial(domain, "pomdp_only", True), "seed must be an int, not bool"),
            (
                lambda: aspomdp.trial(domain, "pomdp_only", 1, knowledge="a"),
                "knowledge must be a number, not str",
            ),
            (
                lambda: aspomdp.trial(domain, "pomdp_only", 1, kb_view=1),
                "kb_view must be True or False, not int",
            ),
            (
                lambda: aspomdp.trial(domain, "asp_pomdp", 1, defaults="no"),
                "defaults must be True or False, not str",
            ),
            (
                lambda: aspomdp.trial(domain, "heuristic", 1, target_classes="book"),
                "target_classes must be a list of class names, not a str (say ['book'])",
            ),
            (
                lambda: aspomdp.run("configs/smoke.json", trials="5"),
                "trials must be an int, not str",
            ),
            (
                lambda: aspomdp.prior("configs/example_fig2.json", 3),
                "target must be a str, not int",
            ),
            (
                lambda: aspomdp.prior("configs/example_fig2.json", "printer", epsilon=None),
                "epsilon must be a number, not NoneType",
            ),
        ]
        for call, message in type_errors:
            with self.assertRaises(TypeError) as caught:
                call()
            self.assertEqual(str(caught.exception), message)
        value_errors = [
            (
                lambda: aspomdp.trial(domain, "pomdp_only", -1),
                "seed = -1: must be a whole number in 0 .. 2^64 - 1",
            ),
            (
                lambda: aspomdp.trial(domain, "pomdp_only", 2**64),
                "must be a whole number in 0 .. 2^64 - 1",
            ),
            (
                lambda: aspomdp.trial(domain + "\0.json", "pomdp_only", 1),
                "domain contains a NUL character",
            ),
            (lambda: aspomdp.answer_set("configs/kb_paper.json\0x"), "kb contains a NUL character"),
            (
                lambda: aspomdp.run({"experiment": "x", "trials": float("nan")}),
                "config['trials'] = nan: not JSON",
            ),
        ]
        for call, message in value_errors:
            with self.assertRaises(ValueError) as caught:
                call()
            self.assertIn(message, str(caught.exception))
        # A dict's errors name the dict, not the temporary file it was written to.
        with self.assertRaises(aspomdp.InputError) as caught:
            aspomdp.run(
                {
                    "experiment": "x",
                    "domain": "configs/nonexistent.json",
                    "trials": 1,
                    "strategies": [{"strategy": "pomdp_only"}],
                }
            )
        self.assertTrue(
            str(caught.exception).startswith("the config dict: "), str(caught.exception)
        )
        self.assertNotIn("aspomdp_python_", str(caught.exception))
        # Any 64-bit seed is a seed, as with --seed (a --set seed= override stops at 2^53).
        big = aspomdp.run("configs/smoke.json", trials=2, seed=2**64 - 1)
        done = cli(
            "run",
            "configs/smoke.json",
            "--trials",
            "2",
            "--seed",
            str(2**64 - 1),
            "--quiet",
            "--out",
            tempfile.mkdtemp(),
        )
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(big.summary["seed"], 2**64 - 1)

    def test_the_gil_is_released_and_ctrl_c_stops_a_run(self):
        ticks = []
        stop = threading.Event()

        def tick():
            while not stop.is_set():
                ticks.append(1)
                time.sleep(0.005)

        ticker = threading.Thread(target=tick)
        ticker.start()
        aspomdp.run("configs/smoke.json", trials=6, threads=1)
        stop.set()
        ticker.join()
        self.assertGreater(len(ticks), 10)  # Python ran beside the trials
        # A run of many minutes, interrupted after 1 s: KeyboardInterrupt within seconds.
        timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.time()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            aspomdp.run("configs/fig7.json", threads=1)
        self.assertLess(time.time() - start, 10)
        # And the module still works afterwards.
        self.assertEqual(len(aspomdp.run("configs/smoke.json", trials=1).trials), 2 * 12)

    def test_every_function_is_documented(self):
        for name in aspomdp.__all__:
            self.assertTrue(getattr(aspomdp, name).__doc__, name)
        self.assertIn("run", aspomdp.__doc__)


if __name__ == "__main__":
    unittest.main(verbosity=2)
