"""Traces with --trace-belief, and scripts/plot-trace on them (run by ctest as plot_trace;
needs ASPOMDP_CLI and ASPOMDP_SOURCE_DIR)."""
import json
import os
import subprocess
import tempfile
import unittest

from PIL import Image

CLI = os.environ["ASPOMDP_CLI"]
SOURCE = os.environ["ASPOMDP_SOURCE_DIR"]
PLOT = os.path.join(SOURCE, "scripts", "plot-trace")
DOMAIN = os.path.join(SOURCE, "configs", "domain_paper.json")


def trial(out, name, *args):
    path = os.path.join(out, name)
    done = subprocess.run([CLI, "trial", "--config", DOMAIN, "--trace", path, *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    with open(path) as f:
        return json.loads(done.stdout), [json.loads(line) for line in f], path


class Traces(unittest.TestCase):
    def test_the_belief_sums_to_one_and_the_end_matches_the_result(self):
        with tempfile.TemporaryDirectory() as out:
            # A claimed search, and a metareasoning robot giving up on an absent target.
            for args in (["--strategy", "asp_pomdp", "--seed", "3", "--trace-belief"],
                         ["--strategy", "asp_pomdp", "--seed", "7", "--trial", "6", "--set", "history_domains=6",
                          "--set", "time_limit=200", "--metareasoning", "exact", "--trace-belief"]):
                result, events, _ = trial(out, "t.jsonl", *args)
                self.assertEqual(events[0]["event"], "start")
                self.assertEqual(events[0]["cell"], result["start_cell"]["index"])
                for e in events:
                    self.assertEqual(len(e["belief"]), 100)
                    self.assertAlmostEqual(sum(e["belief"]), 1.0, delta=1e-9)
                    self.assertEqual(e["top"][0][1], max(e["belief"]))
                end = events[-1]
                self.assertEqual(end["event"], "end")
                self.assertEqual(end["t"], result["time"])
                self.assertEqual(end["terminated_by"], result["terminated_by"])
                truth = result["true_cell"]["index"] if result["true_cell"] else None
                reported = result["reported_cell"]["index"] if result["reported_cell"] else None
                self.assertEqual(end["true_cell"], truth)
                self.assertEqual(end["reported_cell"], reported)
                if result["terminated_by"] == "claimed":  # the claim is the belief's mode
                    self.assertEqual(end["belief"].index(max(end["belief"])), reported)
                if result["metareasoning"] == "exact":
                    self.assertEqual(result["terminated_by"], "stopped")
                    self.assertGreater(end["p_absent"], 0.7)  # tau-
                    self.assertTrue(all(0 <= e["p_absent"] <= 1 for e in events))
                else:
                    self.assertIsNone(end["p_absent"])

    def test_without_the_flag_the_trace_is_as_before(self):
        with tempfile.TemporaryDirectory() as out:
            _, events, _ = trial(out, "plain.jsonl", "--strategy", "asp_pomdp", "--seed", "3")
            self.assertNotEqual(events[0]["event"], "start")
            self.assertTrue(all("belief" not in e and "p_absent" not in e for e in events))

    def test_plot_trace_writes_the_picture_and_the_animation(self):
        with tempfile.TemporaryDirectory() as out:
            _, _, a = trial(out, "a.jsonl", "--strategy", "asp_pomdp", "--seed", "3", "--trace-belief")
            _, _, b = trial(out, "b.jsonl", "--strategy", "pomdp_only", "--seed", "3", "--trace-belief")
            done = subprocess.run([PLOT, a, "--domain", DOMAIN, "--out", out], capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertGreater(Image.open(os.path.join(out, "trace.png")).size[0], 500)
            with Image.open(os.path.join(out, "trace.gif")) as gif:
                self.assertGreater(gif.n_frames, 1)
            done = subprocess.run([PLOT, "--pair", a, b, "--domain", DOMAIN, "--out", out], capture_output=True,
                                  text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertTrue(os.path.exists(os.path.join(out, "pair.png")))
            # A trace written without --trace-belief is refused with one line, exit 2.
            _, _, plain = trial(out, "plain.jsonl", "--strategy", "asp_pomdp", "--seed", "3")
            done = subprocess.run([PLOT, plain, "--domain", DOMAIN, "--out", out], capture_output=True, text=True)
            self.assertEqual(done.returncode, 2)
            self.assertIn("--trace-belief", done.stderr)
            self.assertEqual(len(done.stderr.strip().splitlines()), 1)


if __name__ == "__main__":
    unittest.main(verbosity=2)
