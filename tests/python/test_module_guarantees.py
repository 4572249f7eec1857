"""What docs/python-and-cpp.md's "From Python" guarantees beyond the CLI's results (run by ctest
as python_module_guarantees; needs build/python on PYTHONPATH): every parameter's bad values
raise TypeError or ValueError naming it; Ctrl-C stops the main thread's call alone, grounding or
not; temporary folders do not outlive their process."""
import functools
import json
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
import unittest

import pandas.testing

import aspomdp

SOURCE = os.environ["ASPOMDP_SOURCE_DIR"]
DOMAIN = "configs/domain_paper.json"
KB = "configs/example_fig2.json"
SURROGATE = "\ud800"
HUGE = 10**400
DEEP = functools.reduce(lambda inner, _: {"a": inner}, range(10**5), 1)


def run(**kw):
    return aspomdp.run(kw.pop("config", "configs/smoke.json"), **kw)


def prior(**kw):
    return aspomdp.prior(kw.pop("kb", KB), kw.pop("target", "printer"), **kw)


def answer_set(**kw):
    return aspomdp.answer_set(kw.pop("kb", KB), **kw)


def trial(**kw):
    return aspomdp.trial(
        kw.pop("domain", DOMAIN), kw.pop("strategy", "pomdp_only"), kw.pop("seed", 1), **kw
    )


def cases(call, name, type_errors, value_errors, message_name=None):
    return [(call, name, v, TypeError, message_name or name) for v in type_errors] + [
        (call, name, v, ValueError, message_name or name) for v in value_errors
    ]


PATHS = dict(
    type_errors=[None, b"configs/x.json", 3, ["a.json"]], value_errors=[SURROGATE, "a\0.json"]
)
NAMES = dict(type_errors=[None, 3, b"x", ["x"]], value_errors=[SURROGATE, "x\0y"])
FLAGS = dict(type_errors=[1, 0, None, "True"], value_errors=[])
COUNTS = dict(type_errors=["1", 1.0, True, b"1"], value_errors=[-1, 2**64, HUGE, 10**5000])
PROBABILITIES = dict(
    type_errors=["0.1", None, True, [0.1]],
    value_errors=[HUGE, float("inf"), float("-inf"), float("nan")],
)
ASSIGNMENTS = dict(
    type_errors=[
        ["time_limit=100"],
        ("time_limit=100",),
        "time_limit=100",
        {1: 2},
        {"time_limit": None},
        {"time_limit": b"100"},
        {"time_limit": [[100]]},
    ],
    value_errors=[
        {"time_limit": float("nan")},
        {"time_limit": float("inf")},
        {"time_limit": HUGE},
        {"time_limit": SURROGATE},
        {"time_limit": "1\0"},
        {SURROGATE: 1},
        {"time_limit=1": 2},
    ],
)
# A bad setting keyword of trial() is named by its own name.
SETTING = dict(
    type_errors=[None, b"100", {1}, [None]],
    value_errors=[float("nan"), float("inf"), HUGE, SURROGATE, [float("nan")]],
)

TABLE = (
    cases(
        run,
        "config",
        [
            None,
            b"configs/smoke.json",
            3,
            ["configs/smoke.json"],
            {1: 2},
            {"a": {1, 2}},
            {"a": b"x"},
            {"a": object()},
        ],
        [
            SURROGATE,
            "configs/smoke.json\0",
            {"trials": float("nan")},
            {"trials": float("inf")},
            {"trials": HUGE},
            {"description": SURROGATE},
            {SURROGATE: 1},
            DEEP,
        ],
    )
    + cases(run, "trials", **COUNTS)
    + cases(run, "threads", **COUNTS)
    + cases(run, "threads", [None], [5000])
    + cases(run, "seed", **COUNTS)
    + cases(run, "set", **ASSIGNMENTS)
    + cases(run, "progress", **FLAGS)
    + cases(prior, "kb", **PATHS)
    + cases(prior, "target", **NAMES)
    + cases(prior, "defaults", **FLAGS)
    + cases(prior, "epsilon", **PROBABILITIES)
    + cases(prior, "epsilon", [], [2.0, -0.5])
    + cases(prior, "exclusions", **FLAGS)
    + cases(answer_set, "kb", **PATHS)
    + cases(answer_set, "defaults", **FLAGS)
    + cases(trial, "domain", **PATHS)
    + cases(trial, "strategy", **NAMES)
    + cases(trial, "seed", **COUNTS)
    + cases(trial, "seed", [None], [])
    + cases(trial, "trial", **COUNTS)
    + cases(trial, "trial", [None], [])
    + cases(trial, "trace", **FLAGS)
    + cases(trial, "knowledge", **PROBABILITIES)
    + cases(trial, "p_absent", **PROBABILITIES)
    + cases(trial, "metareasoning", **NAMES)
    + cases(trial, "prior", **NAMES)
    + cases(trial, "exclusions", **FLAGS)
    + cases(trial, "kb_view", **FLAGS)
    + cases(trial, "trace_belief", **FLAGS)
    + cases(trial, "defaults", **FLAGS)
    + cases(
        trial, "target_classes", ["book", None, 3, [1], [None], {"book"}], [[SURROGATE], ["bo\0ok"]]
    )
    + cases(
        trial,
        "start",
        [None, 3, 1.5, (1.5, 2), [1, "2"], (True, 1), b"3,2"],
        [(1,), (1, 2, 3), (), (HUGE, 1), SURROGATE],
    )
    + cases(trial, "options", **ASSIGNMENTS)
    + cases(trial, "time_limit", **SETTING)
    + cases(trial, SURROGATE, [], [1], message_name="settings")
)


def described(value):
    if isinstance(value, int) and value.bit_length() > 1000:
        return f"an int of {value.bit_length()} bits"
    try:
        return repr(value)[:60]
    except RecursionError:  # DEEP
        return f"a {type(value).__name__} nested deeper than repr goes"


class ParameterErrors(unittest.TestCase):
    def setUp(self):
        os.chdir(SOURCE)

    def test_every_bad_value_is_a_type_or_value_error_naming_its_parameter(self):
        self.assertGreater(len(TABLE), 200)
        for call, name, value, expected, named in TABLE:
            with self.subTest(call=call.__name__, parameter=name, value=described(value)):
                with self.assertRaises(Exception) as caught:
                    call(**{name: value})
                error = caught.exception
                self.assertIsInstance(error, expected)
                if expected is TypeError:  # not, say, InputError's ValueError with a type's text
                    self.assertNotIsInstance(error, ValueError)
                self.assertIn(named, str(error))
                self.assertNotIn("Unable to cast", str(error))

    def test_good_values_of_the_same_kinds_still_work(self):
        # Tuples where lists are named, PathLike paths, a list of setting values.
        import pathlib

        a = aspomdp.trial(
            pathlib.Path(DOMAIN), "heuristic", 3, target_classes=("book",), start=[3, 2]
        )
        b = aspomdp.trial(DOMAIN, "heuristic", 3, target_classes=["book"], start="3,2")
        self.assertEqual(a, b)
        self.assertEqual(
            aspomdp.prior(pathlib.Path(KB), "printer", epsilon=0),
            aspomdp.prior(KB, "printer", epsilon=0.0),
        )
        # numpy's numbers, as a DataFrame hands them out.
        import numpy as np

        c = aspomdp.trial(
            DOMAIN,
            "heuristic",
            np.int64(3),
            trial=np.uint8(0),
            knowledge=np.float64(0.5),
            target_classes=["book"],
            start=(np.int32(3), np.int64(2)),
            time_limit=np.int64(900),
        )
        self.assertEqual(
            c,
            aspomdp.trial(
                DOMAIN,
                "heuristic",
                3,
                knowledge=0.5,
                target_classes=["book"],
                start="3,2",
                time_limit=900,
            ),
        )


EXPLOSIVE_PROGRAM = "q(1).\nq(X+1) :- q(X).\n"  # grounds for ever


def explosive_kb(folder, base=KB):
    with open(os.path.join(SOURCE, base)) as f:
        kb = json.load(f)
    kb["programs"] = kb.get("programs", []) + ["explosive.lp"]
    with open(os.path.join(folder, "explosive.lp"), "w") as f:
        f.write(EXPLOSIVE_PROGRAM)
    path = os.path.join(folder, os.path.basename(base))
    with open(path, "w") as f:
        json.dump(kb, f)
    return path


def explosive_experiment(folder):
    """An experiment whose domain's KB grounds for ever."""
    with open(os.path.join(SOURCE, "configs/domain_paper.json")) as f:
        domain = json.load(f)
    domain["kb"] = explosive_kb(folder, os.path.join("configs", domain["kb"]))
    path = os.path.join(folder, "domain.json")
    with open(path, "w") as f:
        json.dump(domain, f)
    return {
        "experiment": "explosive",
        "domain": path,
        "trials": 2,
        "strategies": [{"strategy": "asp_pomdp"}],
    }


def python(code, **env):
    """A child interpreter running `code` with the module; its result."""
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        cwd=SOURCE,
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ, **env),
    )


class Interruption(unittest.TestCase):
    def setUp(self):
        os.chdir(SOURCE)

    def test_ctrl_c_stops_the_main_threads_run_and_not_another_threads(self):
        reference = aspomdp.run("configs/smoke.json", trials=100, threads=1, seed=5)
        outcome = {}

        def other():
            outcome["start"] = time.time()
            try:
                outcome["run"] = aspomdp.run("configs/smoke.json", trials=100, threads=1, seed=5)
            except BaseException as e:  # what the bug gave: the run stopped by the other's Ctrl-C
                outcome["error"] = e
            outcome["end"] = time.time()

        thread = threading.Thread(target=other)
        thread.start()
        signalled = []
        timer = threading.Timer(
            0.5, lambda: (signalled.append(time.time()), os.kill(os.getpid(), signal.SIGINT))
        )
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            aspomdp.run("configs/fig7.json", threads=1)  # minutes
        stopped = time.time()
        thread.join()
        self.assertLess(stopped - signalled[0], 1.0)
        self.assertNotIn("error", outcome)
        self.assertLess(outcome["start"], signalled[0])  # the signal came while the other ran
        self.assertGreater(outcome["end"], stopped)
        pandas.testing.assert_frame_equal(outcome["run"].trials, reference.trials)
        self.assertEqual(outcome["run"].summary, reference.summary)

    def test_ctrl_c_ends_a_grounding_that_never_ends(self):
        # In a child process: the abandoned grounding goes on using memory until its process ends.
        with tempfile.TemporaryDirectory() as folder, tempfile.TemporaryDirectory() as tmp:
            experiment = explosive_experiment(folder)
            kb = explosive_kb(folder)
            done = python(
                f"""
                import json, os, signal, threading, time, aspomdp
                for call in (lambda: aspomdp.prior({kb!r}, "printer"),
                             lambda: aspomdp.answer_set({kb!r}),
                             lambda: aspomdp.run({experiment!r}, threads=1)):
                    signalled = []
                    threading.Timer(0.5, lambda: (signalled.append(time.time()),
                                                  os.kill(os.getpid(), signal.SIGINT))).start()
                    try:
                        call()
                        print("returned")
                    except KeyboardInterrupt:
                        print("interrupted after", round(time.time() - signalled[0], 1), "s")
                print(json.dumps(aspomdp.prior({KB!r}, "printer")))
                raise SystemExit(3)
            """,
                TMPDIR=tmp,
            )
            left = os.listdir(tmp)
        # The groundings still going do not crash the exit, nor change its status or lose output.
        self.assertEqual(done.returncode, 3, done.stderr)
        lines = done.stdout.splitlines()
        self.assertEqual(len(lines), 4, done.stdout)
        for line in lines[:3]:
            self.assertRegex(line, r"^interrupted after (0\.\d|1\.0) s$")
        self.assertEqual(
            json.loads(lines[3]), aspomdp.prior(KB, "printer")
        )  # the module still works
        self.assertEqual(left, [])  # the abandoned run's folder went at the exit

    def test_a_child_forked_during_a_call_still_dies_of_sigterm(self):
        # The call's SIGTERM handler is its process's alone; and the parent's exit, its daemon
        # thread's run still going, is clean.
        done = python(
            """
            import os, signal, sys, threading, time, aspomdp
            threading.Thread(target=lambda: aspomdp.run("configs/fig7.json", threads=1),
                             daemon=True).start()
            time.sleep(0.5)
            child = os.fork()
            if child == 0:
                aspomdp.prior("configs/example_fig2.json", "printer")
                time.sleep(60)
                os._exit(0)
            time.sleep(1.0)
            os.kill(child, signal.SIGTERM)
            _, status = os.waitpid(child, 0)
            print(os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGTERM)
        """
        )
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout, "True\n")


class TemporaryFolders(unittest.TestCase):
    CHILD_RUN = """
        import aspomdp
        print("started", flush=True)
        aspomdp.run("configs/fig7.json", threads=1)
    """

    def setUp(self):
        os.chdir(SOURCE)
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        subprocess.run(["rm", "-rf", self.tmp])

    def kill_mid_run(self, sig, code=CHILD_RUN):
        child = subprocess.Popen(
            [sys.executable, "-c", textwrap.dedent(code)],
            cwd=SOURCE,
            stdout=subprocess.PIPE,
            text=True,
            env=dict(os.environ, TMPDIR=self.tmp),
        )
        try:
            self.assertEqual(child.stdout.readline(), "started\n")
            # The call's folder appears once its run has begun: waited for, not slept for, as a
            # loaded machine can take seconds to get there; then a moment into the run.
            deadline = time.time() + 60
            while not os.listdir(self.tmp) and time.time() < deadline:
                time.sleep(0.05)
            time.sleep(0.5)
            during = os.listdir(self.tmp)
            self.assertEqual(len(during), 1)
            self.assertRegex(during[0], rf"^aspomdp_python_{child.pid}_\w+$")
            signalled = time.time()
            child.send_signal(sig)
            self.assertEqual(child.wait(timeout=30), -sig)  # killed by the signal, as by default
            self.stopped_in = time.time() - signalled
        finally:
            if child.poll() is None:  # a failed check leaves no child running into the next test
                child.kill()
                child.wait()
            child.stdout.close()
        return during[0]

    def test_sigterm_mid_run_leaves_no_folder(self):
        self.kill_mid_run(signal.SIGTERM)
        self.assertEqual(os.listdir(self.tmp), [])

    def test_sigterm_during_a_grounding_that_never_ends_leaves_no_folder(self):
        with tempfile.TemporaryDirectory() as folder:
            experiment = explosive_experiment(folder)
            self.kill_mid_run(
                signal.SIGTERM,
                f"""
                import aspomdp
                print("started", flush=True)
                aspomdp.run({experiment!r}, threads=1)
            """,
            )
        self.assertLess(self.stopped_in, 2.0 + 2.0)  # 2 s for the calls to stop, 2 s of slack
        self.assertEqual(os.listdir(self.tmp), [])

    def test_the_next_run_removes_what_sigkill_left(self):
        left = self.kill_mid_run(signal.SIGKILL)
        self.assertEqual(os.listdir(self.tmp), [left])
        # Kept: a live process's folder, a name not of the pattern, a file of the pattern.
        sleeper = subprocess.Popen(["sleep", "60"])
        kept = [
            f"aspomdp_python_{sleeper.pid}_live",
            "aspomdp_python_x_1",
            "aspomdp_python_999999999_file",
        ]
        os.mkdir(os.path.join(self.tmp, kept[0]))
        os.mkdir(os.path.join(self.tmp, kept[1]))
        open(os.path.join(self.tmp, kept[2]), "w").close()
        done = python(
            """
            import os, aspomdp
            aspomdp.run("configs/smoke.json", trials=1)
            print(sorted(os.listdir(os.environ["TMPDIR"])))
        """,
            TMPDIR=self.tmp,
        )
        sleeper.kill()
        sleeper.wait()
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout.strip(), repr(sorted(kept)))


if __name__ == "__main__":
    unittest.main(verbosity=2)
