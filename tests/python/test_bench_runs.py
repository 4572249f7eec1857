"""scripts/bench_runs.py on two copies of one binary and tiny runs: the table's columns, the load
read before and after every set, medians of --repeat runs a side with their range, trials.csv
reported byte-identical, the reproduction's groups and totals; a before binary that refuses a
configuration (exit 2) recorded as refused, without a ratio; and bad input to bench_runs.py and
scripts/bench refused in one line (exit 2) before anything is built or run."""
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import unittest

REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("ASPOMDP_CLI") or os.path.join(REPOSITORY, "build", "experiments", "aspomdp")
SCRIPT = os.path.join(REPOSITORY, "scripts", "bench_runs.py")
REPEAT = 5  # the least results/bench/ takes

# A before binary of a revision that does not know a field of the configuration.
REFUSER = """#!/bin/sh
if [ "$1" = --version ]; then echo "aspomdp 0.0.1 (git 0123456789ab, clingo 5.4.1)"; exit 0; fi
echo 'aspomdp: top level: unknown key "newer"' >&2
exit 2
"""


def bench_runs(*args):
    return subprocess.run(
        [sys.executable, SCRIPT, *args], capture_output=True, text=True, cwd=REPOSITORY
    )


def revision():
    done = subprocess.run([CLI, "--version"], capture_output=True, text=True, check=True)
    return done.stdout.split("(git ")[1].split(",")[0]


class BenchRuns(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.before, self.after = (os.path.join(self.tmp, n) for n in ("before", "after"))
        for copy in (self.before, self.after):
            shutil.copy(CLI, copy)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def read(self, stem):
        with open(os.path.join(self.tmp, "out", stem + ".json")) as f:
            report = json.load(f)
        with open(os.path.join(self.tmp, "out", stem + ".md")) as f:
            return report, f.read()

    def assert_side(self, side):
        self.assertEqual(len(side["walls"]), REPEAT)
        self.assertEqual(len(side["cpus"]), REPEAT)
        self.assertEqual(side["wall_seconds"], statistics.median(side["walls"]))
        self.assertEqual(
            (side["wall_min"], side["wall_max"]), (min(side["walls"]), max(side["walls"]))
        )

    def assert_load(self, row):
        for moment in ("before_set", "after_set"):
            load = row["load"][moment]
            self.assertEqual(len(load["loadavg"]), 3)
            self.assertRegex(load["runnable"], r"^\d+/\d+$")
            self.assertIsInstance(load["other_running"], list)

    def assert_provenance(self, report, text):
        self.assertEqual(report["binaries"]["after"]["revision"], revision())
        self.assertIn(f"Before: revision {report['binaries']['before']['revision']}", text)
        self.assertIn(f"after: revision {revision()}", text)
        self.assertIn(f"nproc {len(os.sched_getaffinity(0))}", text)
        self.assertIn(report["machine"]["model"], text)
        self.assertIn(report["started"], text)
        self.assertIn(f"Each binary {REPEAT} times a set", text)

    def test_two_copies_side_by_side(self):
        out = os.path.join(self.tmp, "out")
        args = ["--out", out, "--before", self.before, "--after", self.after]
        done = bench_runs(*args, "--repeat", str(REPEAT), "configs/speed.json:2:20")
        self.assertEqual(done.returncode, 0, done.stderr)
        report, text = self.read("whole_runs")
        (row,) = report["runs"]
        self.assertEqual((row["threads"], row["trials"], row["trials_identical"]), (2, 20, True))
        for side in (row["before"], row["after"]):
            self.assert_side(side)
        self.assert_load(row)
        self.assert_provenance(report, text)
        self.assertIn("trial_thread_seconds", row["phases"])
        head = next(line for line in text.splitlines() if line.startswith("| run |"))
        for column in (
            "before wall (s)",
            "after wall (s)",
            "wall ratio",
            "trials.csv",
            "load before",
        ):
            self.assertIn(column, head)
        line = next(line for line in text.splitlines() if line.startswith("| `configs/speed.json`"))
        self.assertIn("| identical |", line)
        self.assertRegex(line, r"\| \d+\.\d\d \(\d+\.\d\d–\d+\.\d\d\) \|")
        self.assertRegex(line, r"\| \d+\.\d\d× \|")

    def test_the_reproduction_by_group_with_its_totals(self):
        out = os.path.join(self.tmp, "out")
        args = ["--out", out, "--before", self.before, "--after", self.after, "--reproduce"]
        args += ["--scale", "0.001", "--only", "^table1_policy$", "--repeat", str(REPEAT)]
        done = bench_runs(*args)
        self.assertEqual(done.returncode, 0, done.stderr)
        report, text = self.read("reproduce_0.001")
        (row,) = report["runs"]
        self.assertEqual(
            (row["name"], row["trials"]), ("table1_policy", 1)
        )  # 0.001 × 50, at least 1
        self.assertTrue(row["trials_identical"])
        # Its sweep is over the target class: 2 points x 7 strategies, none shared.
        self.assertEqual((row["trials_simulated"], row["trials_derived"]), (14, 0))
        self.assertIn("| 14 / 0 |", text)
        self.assert_side(row["before"])
        self.assert_load(row)
        self.assert_provenance(report, text)
        totals = {t["group"]: t for t in report["groups"]}
        self.assertEqual(sorted(totals), ["all", "policy ablations"])
        self.assertEqual(totals["all"]["paired"], 1)
        self.assertIn("| policy ablations | 1 (1) |", text)
        self.assertIn("| **all** | 1 (1) |", text)
        self.assertIn("1 of 1 |", text)

    def test_a_refused_configuration_has_no_ratio(self):
        with open(self.before, "w") as f:
            f.write(REFUSER)
        out = os.path.join(self.tmp, "out")
        args = ["--out", out, "--before", self.before, "--after", self.after]
        done = bench_runs(*args, "--repeat", str(REPEAT), "configs/speed.json:1:5")
        self.assertEqual(done.returncode, 0, done.stderr)
        report, text = self.read("whole_runs")
        (row,) = report["runs"]
        self.assertEqual(row["before"], {"refused": 'aspomdp: top level: unknown key "newer"'})
        self.assertIsNone(row["trials_identical"])
        self.assert_side(row["after"])
        self.assertEqual(report["binaries"]["before"]["revision"], "0123456789ab")
        line = next(line for line in text.splitlines() if line.startswith("| `configs/speed.json`"))
        self.assertIn("| refused by before |", line)
        self.assertNotIn("×", line)

    def test_bad_input_is_refused_in_one_line(self):
        committed = os.path.join(REPOSITORY, "results", "bench")
        untouched = {n: os.stat(os.path.join(committed, n)).st_mtime for n in os.listdir(committed)}
        for args in (
            ["--out", committed, "--repeat", "3", "configs/speed.json"],
            ["--out", self.tmp, "configs/no_such.json"],
            ["--out", self.tmp, "configs/speed.json:0"],
            ["--out", self.tmp, "--scale", "0.5", "configs/speed.json"],
            ["--out", self.tmp, "--reproduce", "--only", "^no_such_experiment$"],
            ["--out", self.tmp, "--before", os.path.join(self.tmp, "none"), "configs/speed.json"],
            ["--out", self.tmp, "--repeat", "x", "configs/speed.json"],
        ):
            done = bench_runs(*args)
            self.assertEqual(done.returncode, 2, args)
            self.assertEqual(len(done.stderr.splitlines()), 1, done.stderr)
            self.assertTrue(done.stderr.startswith("bench_runs: "), done.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["after", "before"])  # nothing written
        self.assertEqual(
            {n: os.stat(os.path.join(committed, n)).st_mtime for n in os.listdir(committed)},
            untouched,
        )
        bench = os.path.join(REPOSITORY, "scripts", "bench")
        for args in (
            ["--repeat", "3"],
            ["--scale", "0.5"],
            ["--bogus"],
            ["--before", "no/such/rev"],
        ):
            done = subprocess.run([bench, *args], capture_output=True, text=True)
            self.assertEqual(done.returncode, 2, args)
            self.assertEqual(len(done.stderr.splitlines()), 1, done.stderr)
            self.assertTrue(done.stderr.startswith("bench: "), done.stderr)
        self.assertIn(
            "--reproduce", subprocess.run([bench, "--help"], capture_output=True, text=True).stdout
        )


if __name__ == "__main__":
    unittest.main()
