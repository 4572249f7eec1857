"""scripts/claims.py on synthetic results directories: the verdict rules at their thresholds,
a Table I row whose verdict flips as its factor crosses the tolerance, the column that reads
the correlation-aware robot's strategies in place of their namesakes, and scripts/claims's
refusals (one line, exit 2, nothing written) and its reading of a relative RESULTS_DIR."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPOSITORY, "scripts"))
import claims  # noqa: E402

SCRIPT = os.path.join(REPOSITORY, "scripts", "claims")


def write_table1(results, name, times, trials=100, spread=0.0):
    """A table1-shaped run: `times` = {strategy: mean time} for the microwave point, with a
    paired test of every strategy against every ASP+POMDP robot in it, and its trials.csv. Trial
    i's times are each strategy's mean time times (1 + spread * z_i), z_i alternating +1 / -1, so
    a ratio of two strategies is the same in every trial (an interval of zero width), except for
    the strategies in NOISY, whose times add spread * mean * w_i (w_i = +1, +1, -1, -1, ...)."""
    point = {"target_classes": "microwave"}
    strategies = {s: {"time": {"mean": t, "n": trials}} for s, t in times.items()}
    pairs = [
        {
            "point": point,
            "metric": "time",
            "a": s,
            "b": base,
            "p_t": 1e-5,
            "mean_diff": t - times[base],
        }
        for base in times
        if base.startswith("asp_pomdp")
        for s, t in times.items()
        if s != base
    ]
    os.makedirs(os.path.join(results, name), exist_ok=True)
    with open(os.path.join(results, name, "summary.json"), "w") as f:
        json.dump({"points": [{"point": point, "strategies": strategies}], "pairs": pairs}, f)
    with open(os.path.join(results, name, "trials.csv"), "w") as f:
        f.write("experiment,point,trial,strategy,target_classes,time\n")
        for i in range(trials):
            z = 1 if i % 2 == 0 else -1
            w = 1 if i % 4 < 2 else -1
            for s, t in times.items():
                value = t * (1 + spread * z) + (spread * t * w if s in NOISY else 0.0)
                f.write(f"{name},0,{i},{s},microwave,{value!r}\n")


NOISY = set()


class VerdictRules(unittest.TestCase):
    def test_near_at_its_tolerances(self):
        self.assertEqual(claims.near(0.96, 0.96, 0.05), claims.HOLDS)
        self.assertEqual(claims.near(0.91, 0.96, 0.05), claims.HOLDS)  # exactly the tolerance
        self.assertEqual(claims.near(0.90, 0.96, 0.05), claims.CLOSE)  # within twice it
        self.assertEqual(claims.near(0.85, 0.96, 0.05), claims.DIFFERS)
        self.assertEqual(claims.near(float("nan"), 0.96, 0.05), claims.DIFFERS)

    def test_near_over_an_interval(self):
        # [0.90, 0.96] against 0.96 ± 0.05: its nearest point holds, its farthest (0.06 off) is
        # close.
        self.assertEqual(
            claims.near(claims.Est(0.93, 0.90, 0.96, 100), 0.96, 0.05), "undecided at n = 100"
        )
        self.assertEqual(claims.near(claims.Est(0.93, 0.92, 0.94, 100), 0.96, 0.05), claims.HOLDS)
        self.assertEqual(claims.near(claims.Est(0.80, 0.78, 0.82, 100), 0.96, 0.05), claims.DIFFERS)

    def test_direction_and_reported_p(self):
        Est = claims.Est
        self.assertEqual(claims.direction(Est(1.0, 0.5, 1.5, 50)), claims.HOLDS)
        self.assertEqual(claims.direction(Est(1.0, -0.5, 2.5, 50)), "undecided at n = 50")
        self.assertEqual(claims.direction(Est(-1.0, -2.0, -0.5, 50)), claims.DIFFERS)
        self.assertEqual(claims.direction(Est(-1.0, -2.0, -0.5, 50), wanted_sign=-1), claims.HOLDS)
        # Confined within the tolerance of zero: no difference of the claim's size.
        self.assertEqual(
            claims.direction(Est(0.01, -0.02, 0.03, 5000), equivalence=0.05), claims.DIFFERS
        )
        self.assertEqual(
            claims.direction(Est(0.01, -0.02, 0.06, 5000), equivalence=0.05),
            "undecided at n = 5000",
        )
        self.assertEqual(claims.reported_p(Est(1.0, 0.5, 1.5, 50), 1e-4), claims.HOLDS)
        self.assertEqual(claims.reported_p(Est(1.0, 0.1, 1.9, 50), 0.01), claims.CLOSE)
        self.assertEqual(claims.reported_p(Est(1.0, -1.0, 3.0, 50), 0.2), "undecided at n = 50")
        self.assertEqual(
            claims.reported_p(Est(1.0, -1.0, 3.0, 50), 0.2, equivalence=5), claims.DIFFERS
        )
        self.assertEqual(claims.reported_p(Est(-1.0, -2.0, -0.5, 50), 1e-9), claims.DIFFERS)

    def test_worst_of_the_parts(self):
        self.assertEqual(claims.worst(claims.HOLDS, claims.CLOSE), claims.CLOSE)
        self.assertEqual(
            claims.worst(claims.HOLDS, claims.undecided(50), claims.CLOSE), "undecided at n = 50"
        )
        self.assertEqual(claims.worst(claims.undecided(50), claims.DIFFERS), claims.DIFFERS)
        # Of two undecided parts, the one with fewer trials is the one more trials must settle.
        self.assertEqual(
            claims.worst(claims.undecided(50), claims.undecided(20)), "undecided at n = 20"
        )

    def test_intervals_by_hand(self):
        # mean(a) / mean(b) for a = [2, 4], b = [1, 3]: R = 1.5; var a = var b = cov = 2, so
        # var R = (2 - 2 * 1.5 * 2 + 1.5² * 2) / (2 * 2²) = 0.0625 and the half-width 1.96 * 0.25.
        est, var = claims.ratio_est([2, 4], [1, 3])
        self.assertAlmostEqual(est.value, 1.5)
        self.assertAlmostEqual(var, 0.0625)
        self.assertAlmostEqual(est.hi - est.value, 0.49)
        # Wilson's interval of 8 in 10: (0.4902, 0.9433), as the textbooks give it.
        share = claims.share_est([True] * 8 + [False] * 2)
        self.assertAlmostEqual(share.lo, 0.4902, places=4)
        self.assertAlmostEqual(share.hi, 0.9433, places=4)
        # The mean of [1, 2, 3]: 2 ± 1.96 * 1 / sqrt(3).
        m = claims.mean_est([1, 2, 3])
        self.assertAlmostEqual(m.hi - m.value, 1.96 / 3**0.5)

    def test_interpolate(self):
        self.assertAlmostEqual(claims.interpolate([(0, 0), (10, 1)], 2.5), 0.25)
        self.assertIsNone(claims.interpolate([(0, 0), (10, 1)], 11))


class MetricTable(unittest.TestCase):
    def test_claims_read_only_the_programs_metrics(self):
        table = claims.metric_table()
        self.assertIn("time", table)
        self.assertTrue(table["time"]["paired"])
        with tempfile.TemporaryDirectory() as results:
            write_table1(results, "table1", {"asp_pomdp": 10.0, "pomdp_only": 20.0})
            run = claims.read_run(claims.Reading(results), "table1")
            self.assertEqual(run.mean("pomdp_only", "time"), 20.0)
            self.assertEqual(run.pair("pomdp_only", "asp_pomdp", "time")[0], 10.0)
            with self.assertRaises(KeyError):
                run.mean("pomdp_only", "tme")
            with self.assertRaises(KeyError):
                run.pair("pomdp_only", "asp_pomdp", "found")  # in the table, but not paired


class Table1Flips(unittest.TestCase):
    def test_the_verdict_flips_as_the_factor_crosses_15_percent(self):
        claim = claims.table1_factor("microwave", "pomdp_only", 1.96)
        # 1.96 * 1.15 = 2.254 and 1.96 * 1.30 = 2.548: holds below the first, close below the
        # second.
        for factor, verdict in (
            (2.25, claims.HOLDS),
            (2.26, claims.CLOSE),
            (2.54, claims.CLOSE),
            (2.56, claims.DIFFERS),
        ):
            with tempfile.TemporaryDirectory() as results:
                write_table1(
                    results,
                    "table1",
                    {
                        "asp_pomdp": 100.0,
                        "pomdp_only": 100.0 * factor,
                        "heuristic": 250.0,
                        "heuristic_asp": 110.0,
                    },
                    spread=0.5,
                )
                text, got = claims.measure(claim, results, "", "")
                self.assertEqual(got, verdict, f"factor {factor}: {text}")
                self.assertIn(
                    "holds in 2 of 2 blocks of 50"
                    if verdict == claims.HOLDS
                    else "holds in 0 of 2",
                    text,
                )

    def test_a_factor_whose_interval_straddles_the_tolerance_is_undecided(self):
        claim = claims.table1_factor("microwave", "pomdp_only", 1.96)
        NOISY.add("pomdp_only")
        try:
            with tempfile.TemporaryDirectory() as results:
                write_table1(
                    results,
                    "table1",
                    {
                        "asp_pomdp": 100.0,
                        "pomdp_only": 225.0,
                        "heuristic": 250.0,
                        "heuristic_asp": 110.0,
                    },
                    spread=0.5,
                )
                text, got = claims.measure(claim, results, "", "")
                self.assertEqual(got, "undecided at n = 100", text)
                self.assertTrue(text.startswith("2.25 ["), text)
        finally:
            NOISY.clear()


class OverTheRange(unittest.TestCase):
    def test_a_verdict_that_a_value_moves_is_shown_along_its_range(self):
        claim = claims.table1_factor("microwave", "pomdp_only", 1.96)
        axes = [
            {
                "axis": "time",
                "title": "times",
                "experiments": ["table1"],
                "points": [
                    {"point": "x0.5", "label": "×0.5", "set": ["move_time=0.5"]},
                    {"point": "x1", "label": "×1", "base": True},
                    {"point": "x2", "label": "×2", "set": ["move_time=2"]},
                ],
            },
            {
                "axis": "start",
                "title": "the start",
                "points": [
                    {"point": "uniform", "label": "uniform", "base": True},
                    {
                        "point": "answer_set",
                        "label": "answer-set",
                        "strategies": {"pomdp_only": "heuristic_asp"},
                    },
                ],
            },
        ]
        with tempfile.TemporaryDirectory() as results:
            times = {
                "asp_pomdp": 100.0,
                "pomdp_only": 196.0,
                "heuristic": 250.0,
                "heuristic_asp": 110.0,
            }
            write_table1(results, "table1", times)
            write_table1(os.path.join(results, "robustness", "time", "x0.5"), "table1", times)
            write_table1(
                os.path.join(results, "robustness", "time", "x2"),
                "table1",
                dict(times, pomdp_only=300.0),
            )
            text, summary = claims.over_the_range(claim, results, axes)
            self.assertEqual(summary, "depends")
            # heuristic_asp stands in for POMDP only: 1.10 against 1.96 differs.
            self.assertEqual(
                text,
                "times: holds at ×0.5–×1, differs at ×2; the start: holds at uniform, differs at "
                "answer-set",
            )
            # The points measured leave nothing behind: the results' own run reads as before.
            self.assertEqual(claims.measure(claim, results, "", "")[1], claims.HOLDS)
            write_table1(os.path.join(results, "robustness", "time", "x2"), "table1", times)
            axes.pop()
            self.assertEqual(
                claims.over_the_range(claim, results, axes), ("holds throughout", claims.HOLDS)
            )
            # A point that reads another of the results' own runs in the claim's experiment's place.
            write_table1(results, "table1_elsewhere", dict(times, pomdp_only=300.0))
            other = {
                "axis": "world",
                "title": "the world",
                "points": [
                    {"point": "ours", "label": "ours", "base": True},
                    {
                        "point": "elsewhere",
                        "label": "elsewhere",
                        "read": {"table1": "table1_elsewhere"},
                    },
                ],
            }
            self.assertEqual(
                claims.over_the_range(claim, results, [other]),
                ("the world: holds at ours, differs at elsewhere", "depends"),
            )
            os.remove(os.path.join(results, "robustness", "time", "x2", "table1", "summary.json"))
            self.assertEqual(
                claims.over_the_range(claim, results, axes),
                ("holds throughout (not run: times ×2)", claims.HOLDS),
            )

    def test_two_axes_each_deciding_what_ours_leaves_open(self):
        claim = claims.table1_factor("microwave", "pomdp_only", 1.96)
        axes = [
            {
                "axis": a,
                "title": a,
                "experiments": ["table1"],
                "points": [
                    {"point": "ours", "label": "ours", "base": True},
                    {"point": "p", "label": "p", "set": []},
                ],
            }
            for a in ("a", "b")
        ]
        times = {
            "asp_pomdp": 100.0,
            "pomdp_only": 225.0,
            "heuristic": 250.0,
            "heuristic_asp": 110.0,
        }
        NOISY.add("pomdp_only")
        try:
            with tempfile.TemporaryDirectory() as results:
                write_table1(
                    results, "table1", times, spread=0.5
                )  # 2.25, its interval across 2.254
                NOISY.clear()
                write_table1(
                    os.path.join(results, "robustness", "a", "p"),
                    "table1",
                    dict(times, pomdp_only=196.0),
                )
                write_table1(
                    os.path.join(results, "robustness", "b", "p"),
                    "table1",
                    dict(times, pomdp_only=260.0),
                )
                self.assertEqual(
                    claims.over_the_range(claim, results, axes),
                    (
                        "a: undecided at ours, holds at p; b: undecided at ours, differs at p",
                        "depends",
                    ),
                )
        finally:
            NOISY.clear()


class CorrelatedColumn(unittest.TestCase):
    def test_twins_stand_in_for_their_namesakes_and_the_heuristic_for_both(self):
        claim = claims.table1_factor("microwave", "pomdp_only", 1.96)
        with tempfile.TemporaryDirectory() as results:
            write_table1(
                results,
                "table1_camera",
                {
                    "asp_pomdp": 100.0,
                    "pomdp_only": 300.0,
                    "heuristic": 250.0,
                    "heuristic_asp": 110.0,
                    "asp_pomdp_correlated": 100.0,
                    "pomdp_only_correlated": 196.0,
                },
            )
            independent = claims.measure(claim, results, "_camera", "")
            correlated = claims.measure(claim, results, "_camera", "_correlated")
            self.assertTrue(independent[0].startswith("3.00"), independent[0])
            self.assertEqual(independent[1], claims.DIFFERS)
            self.assertTrue(correlated[0].startswith("1.96"), correlated[0])
            self.assertEqual(correlated[1], claims.HOLDS)
            # The heuristic has no twin: the correlated column reads it against its own ASP+POMDP.
            heuristic = claims.measure(
                claims.table1_factor("microwave", "heuristic", 2.96),
                results,
                "_camera",
                "_correlated",
            )
            self.assertTrue(heuristic[0].startswith("2.50"), heuristic[0])
            # One column's robot does not reach the next: the namesakes read as before.
            self.assertEqual(claims.measure(claim, results, "_camera", ""), independent)

    def test_a_run_that_is_missing_is_not_run(self):
        with tempfile.TemporaryDirectory() as results:
            text, verdict = claims.measure(claims.table1_order, results, "_camera", "")
            self.assertIsNone(verdict)
            self.assertTrue(text.startswith("not run"), text)


def run_claims(*args, cwd=None):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, cwd=cwd)


class Refusals(unittest.TestCase):
    """A results directory the table cannot be made from: one line on stderr, exit 2, no
    claims.md."""

    def assert_refused(self, done, line):
        self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
        self.assertEqual(done.stderr.strip().splitlines(), [line])
        self.assertEqual(done.stdout, "")

    def test_an_empty_folder_measures_nothing(self):
        with tempfile.TemporaryDirectory() as results:
            done = run_claims(results)
            self.assert_refused(
                done,
                f"claims: {results}: nothing measured: none of the 32 claims found its run "
                f"(the first: {results}/fig4/summary.json: no such file); nothing written",
            )
            self.assertEqual(os.listdir(results), [])

    def test_a_missing_folder(self):
        with tempfile.TemporaryDirectory() as tmp:
            missing = os.path.join(tmp, "missing")
            self.assert_refused(run_claims(missing), f"claims: {missing}: no such folder")
            self.assertFalse(os.path.exists(missing))
            with open(os.path.join(tmp, "file"), "w") as f:
                f.write("x")
            self.assert_refused(
                run_claims(os.path.join(tmp, "file")), f"claims: {tmp}/file: not a folder"
            )

    def test_a_truncated_or_invalid_summary(self):
        for text, what in (
            (
                '{"points": [{"point": {}',
                "malformed JSON at line 1, column 25: Expecting ',' delimiter "
                "(a truncated file?)",
            ),
            ("", "malformed JSON at line 1, column 1: Expecting value (a truncated file?)"),
            ("[]", "not an aspomdp summary (a JSON list, not an object)"),
            ('{"points": []}', 'not an aspomdp summary (no "pairs" list)'),
        ):
            with self.subTest(text=text), tempfile.TemporaryDirectory() as results:
                # A good run beside it: the broken one is not measured around.
                write_table1(
                    results,
                    "table1",
                    {
                        "asp_pomdp": 100.0,
                        "pomdp_only": 196.0,
                        "heuristic": 296.0,
                        "heuristic_asp": 110.0,
                    },
                )
                os.makedirs(os.path.join(results, "table1_independent"))
                path = os.path.join(results, "table1_independent", "summary.json")
                with open(path, "w") as f:
                    f.write(text)
                self.assert_refused(run_claims(results), f"claims: {path}: {what}")
                self.assertEqual(sorted(os.listdir(results)), ["table1", "table1_independent"])

    def test_a_broken_summary_is_not_taken_for_a_missing_run(self):
        with tempfile.TemporaryDirectory() as results:
            os.makedirs(os.path.join(results, "table1"))
            with open(os.path.join(results, "table1", "summary.json"), "w") as f:
                f.write('{"points": [')
            with self.assertRaises(claims.InputError):
                claims.measure(claims.table1_order, results, "", "")

    def test_a_relative_folder_is_the_callers(self):
        with tempfile.TemporaryDirectory() as caller:
            name = "claims_relative_results"  # a name the repository has no folder of
            write_table1(
                os.path.join(caller, name),
                "table1",
                {
                    "asp_pomdp": 100.0,
                    "pomdp_only": 196.0,
                    "heuristic": 296.0,
                    "heuristic_asp": 110.0,
                },
            )
            done = run_claims(name, cwd=caller)
            self.assertEqual(done.returncode, 0, done.stderr)
            with open(os.path.join(caller, name, "claims.md")) as f:
                self.assertIn(
                    "| 27 | Table I | microwave: POMDP only | 1.96 | 1.96 (p_t 1.0e-05); holds in "
                    "2 of 2 blocks "
                    "of 50 |",
                    f.read(),
                )
            self.assertEqual(
                sorted(os.listdir(os.path.join(caller, name))), ["claims.md", "table1"]
            )
            self.assertFalse(os.path.exists(os.path.join(REPOSITORY, name)))
            # And a missing one is reported as the caller gave it, not looked for in the repository.
            done = run_claims("results_nowhere", cwd=caller)
            self.assertEqual(done.stderr.strip(), "claims: results_nowhere: no such folder")


if __name__ == "__main__":
    unittest.main()
