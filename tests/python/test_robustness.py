"""scripts/robustness: a point's experiments run with its overrides into
RESULTS_DIR/robustness/<axis>/<point>/, a finished point kept while unchanged, a point that
changes the domain run through a configuration that extends the repository's, and bad options
refused in one line (exit 2, nothing written)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPOSITORY, "scripts"))
import robustness  # noqa: E402

SCRIPT = os.path.join(REPOSITORY, "scripts", "robustness")


def run(*args):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True)


class Robustness(unittest.TestCase):
    def test_an_axis_runs_each_point_with_its_overrides_once(self):
        with tempfile.TemporaryDirectory() as out:
            done = run("--quick", "--out", out, "--only", "revision")
            self.assertEqual(done.returncode, 0, done.stderr)
            for point, sets in (
                ("50_1", ["revision_period=50", "revision_count=1"]),
                ("20_2", ["revision_period=20", "revision_count=2"]),
            ):
                folder = os.path.join(out, "robustness", "revision", point, "fig6")
                with open(os.path.join(folder, "run.json")) as f:
                    argv = json.load(f)["argv"]
                for s in sets:
                    self.assertIn(s, argv)
                with open(os.path.join(folder, "summary.json")) as f:
                    self.assertEqual(
                        json.load(f)["trials"], 100
                    )  # paper.json's quick count for fig6
            # The base point, (10, 3), is the results directory's own fig6: nothing run for it.
            self.assertEqual(
                sorted(os.listdir(os.path.join(out, "robustness", "revision"))), ["20_2", "50_1"]
            )
            again = run("--quick", "--out", out, "--only", "revision")
            self.assertEqual(again.returncode, 0, again.stderr)
            self.assertEqual(again.stdout.count("unchanged since it ran"), 2, again.stdout)

    def test_a_point_of_another_domain_extends_the_repositorys_configuration(self):
        with tempfile.TemporaryDirectory() as folder:
            path = robustness.config_for({"domain": "domain_paper_fig2tree.json"}, "fig4", folder)
            with open(path) as f:
                config = json.load(f)
            here = os.path.dirname(path)
            self.assertEqual(
                os.path.normpath(os.path.join(here, config["extends"])),
                os.path.join(REPOSITORY, "configs", "fig4.json"),
            )
            self.assertEqual(
                os.path.normpath(os.path.join(here, config["domain"])),
                os.path.join(REPOSITORY, "configs", "domain_paper_fig2tree.json"),
            )
            self.assertFalse(os.path.isabs(config["extends"]) or os.path.isabs(config["domain"]))
            self.assertEqual(
                robustness.config_for({"set": ["p_cluster=1"]}, "fig4", folder),
                os.path.join(REPOSITORY, "configs", "fig4.json"),
            )

    def test_every_axis_of_the_study_is_well_formed(self):
        axes = robustness.study()
        self.assertIn("time", {a["axis"] for a in axes})
        for a in axes:
            for p in a["points"]:
                for e in a.get("experiments", []):
                    self.assertTrue(
                        os.path.exists(os.path.join(REPOSITORY, "configs", f"{e}.json")), e
                    )
                if "domain" in p:
                    self.assertTrue(
                        os.path.exists(os.path.join(REPOSITORY, "configs", p["domain"])), p
                    )

    def test_bad_options_are_refused_in_one_line(self):
        with tempfile.TemporaryDirectory() as out:
            for args, line in (
                (
                    ["--only", "nosuch"],
                    "robustness: --only: no axis 'nosuch' in configs/robustness.json",
                ),
                (["--bogus"], "robustness: unknown option '--bogus' (try --help)"),
                (["--out"], "robustness: --out needs a value"),
            ):
                done = run(*args, *([] if args == ["--out"] else ["--out", out]))
                self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
                self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
                self.assertTrue(done.stderr.startswith(line), done.stderr)
            self.assertEqual(os.listdir(out), [])


if __name__ == "__main__":
    unittest.main()
