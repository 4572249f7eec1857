"""Traces with --trace-belief, and scripts/plot-trace on them (run by ctest as plot_trace;
needs ASPOMDP_CLI and ASPOMDP_SOURCE_DIR): its pictures; its refusals of a trace cut short or
with a field it cannot draw (one line, exit 2, no picture); and a domain's "extends" read as
aspomdp reads it (a JSON merge patch, relative to the file naming it, cycles and depth refused)."""
import importlib.machinery
import importlib.util
import json
import os
import re
import shutil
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
    done = subprocess.run(
        [CLI, "trial", "--config", DOMAIN, "--trace", path, *args], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    with open(path) as f:
        return json.loads(done.stdout), [json.loads(line) for line in f], path


class Traces(unittest.TestCase):
    def test_the_belief_sums_to_one_and_the_end_matches_the_result(self):
        with tempfile.TemporaryDirectory() as out:
            # A claimed search, and a metareasoning robot giving up on an absent target.
            for args in (
                ["--strategy", "asp_pomdp", "--seed", "3", "--trace-belief"],
                [
                    "--strategy",
                    "asp_pomdp",
                    "--seed",
                    "7",
                    "--trial",
                    "6",
                    "--set",
                    "history_domains=6",
                    "--set",
                    "time_limit=200",
                    "--metareasoning",
                    "exact",
                    "--trace-belief",
                ],
            ):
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

    def test_the_start_line_records_the_thresholds_and_plot_trace_draws_them(self):
        with tempfile.TemporaryDirectory() as out:
            _, events, _ = trial(
                out,
                "set.jsonl",
                "--strategy",
                "asp_pomdp",
                "--seed",
                "3",
                "--trace-belief",
                "--set",
                "tau_minus=0.6",
                "--set",
                "tau_plus=0.9",
            )
            self.assertEqual((events[0]["tau_plus"], events[0]["tau_minus"]), (0.9, 0.6))
            _, plain, _ = trial(
                out, "defaults.jsonl", "--strategy", "asp_pomdp", "--seed", "3", "--trace-belief"
            )
            self.assertEqual(
                (plain[0]["tau_plus"], plain[0]["tau_minus"]), (0.8, 0.7)
            )  # domain's, aspomdp's
            module = plot_trace_module()
            domain = module.load_domain(DOMAIN)

            class Args:
                pair, trace, domain = None, ["set.jsonl"], DOMAIN
                tau_plus, tau_minus = None, None

            module.choose_thresholds(Args, domain, [events])
            self.assertEqual((Args.tau_plus, Args.tau_minus), (0.9, 0.6))
            Args.tau_plus, Args.tau_minus = None, 0.75  # the command line wins
            module.choose_thresholds(Args, domain, [events])
            self.assertEqual((Args.tau_plus, Args.tau_minus), (0.9, 0.75))
            Args.tau_plus, Args.tau_minus = None, None  # an older trace records neither
            module.choose_thresholds(
                Args, domain, [[{k: v for k, v in events[0].items() if not k.startswith("tau")}]]
            )
            self.assertEqual((Args.tau_plus, Args.tau_minus), (0.8, 0.7))

    def test_without_the_flag_the_trace_is_as_before(self):
        with tempfile.TemporaryDirectory() as out:
            _, events, _ = trial(out, "plain.jsonl", "--strategy", "asp_pomdp", "--seed", "3")
            self.assertNotEqual(events[0]["event"], "start")
            self.assertTrue(all("belief" not in e and "p_absent" not in e for e in events))

    def test_plot_trace_writes_the_picture_and_the_animation(self):
        with tempfile.TemporaryDirectory() as out:
            _, _, a = trial(
                out, "a.jsonl", "--strategy", "asp_pomdp", "--seed", "3", "--trace-belief"
            )
            _, _, b = trial(
                out, "b.jsonl", "--strategy", "pomdp_only", "--seed", "3", "--trace-belief"
            )
            done = subprocess.run(
                [PLOT, a, "--domain", DOMAIN, "--out", out], capture_output=True, text=True
            )
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertGreater(Image.open(os.path.join(out, "trace.png")).size[0], 500)
            with Image.open(os.path.join(out, "trace.gif")) as gif:
                self.assertGreater(gif.n_frames, 1)
            done = subprocess.run(
                [PLOT, "--pair", a, b, "--domain", DOMAIN, "--out", out],
                capture_output=True,
                text=True,
            )
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertTrue(os.path.exists(os.path.join(out, "pair.png")))
            # The start line names the trial; two traces of different trials are no pair.
            _, events, other = trial(
                out, "c.jsonl", "--strategy", "pomdp_only", "--seed", "9", "--trace-belief"
            )
            self.assertEqual(
                (events[0]["seed"], events[0]["trial"], events[0]["strategy"]), (9, 0, "pomdp_only")
            )
            done = subprocess.run(
                [PLOT, "--pair", a, other, "--domain", DOMAIN, "--out", out],
                capture_output=True,
                text=True,
            )
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertEqual(
                done.stderr.strip(),
                f"plot-trace: {a} (seed 3, trial 0) and {other} (seed 9, trial 0) are not one "
                "paired "
                "trial; draw each alone",
            )
            # A trace written without --trace-belief is refused with one line, exit 2.
            _, _, plain = trial(out, "plain.jsonl", "--strategy", "asp_pomdp", "--seed", "3")
            done = subprocess.run(
                [PLOT, plain, "--domain", DOMAIN, "--out", out], capture_output=True, text=True
            )
            self.assertEqual(done.returncode, 2)
            self.assertIn("--trace-belief", done.stderr)
            self.assertEqual(len(done.stderr.strip().splitlines()), 1)


def plot_trace_module():
    """scripts/plot-trace imported (it has no .py), for its merge patch."""
    loader = importlib.machinery.SourceFileLoader("plot_trace", PLOT)
    spec = importlib.util.spec_from_loader("plot_trace", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def run_plot(*args, cwd=None):
    return subprocess.run([PLOT, *args], capture_output=True, text=True, cwd=cwd)


def write_json(path, value):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(value, f)


class Refusals(unittest.TestCase):
    """Inputs plot-trace cannot draw from: one line on stderr, exit 2, no picture written."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_trace_")
        _, cls.events, cls.trace = trial(
            cls.tmp, "whole.jsonl", "--strategy", "asp_pomdp", "--seed", "3", "--trace-belief"
        )
        with open(cls.trace) as f:
            cls.lines = f.read().splitlines(keepends=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def write_trace(self, name, lines):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write("".join(lines))
        return path

    def assert_refused(self, args, pattern):
        out = tempfile.mkdtemp(dir=self.tmp)
        done = run_plot(*args, "--out", out)
        self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
        self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
        self.assertRegex(done.stderr.strip(), "^plot-trace: " + pattern + "$")
        self.assertEqual(os.listdir(out), [])  # nothing drawn, no temporary file left

    def test_a_trace_cut_after_whole_lines_is_refused(self):
        cut = self.write_trace("cut.jsonl", self.lines[:5])
        self.assert_refused(
            [cut, "--domain", DOMAIN],
            rf'{re.escape(cut)}: the last event \(line 5\) is "{self.events[4]["event"]}", not '
            r"the trial\'s "
            r'"end": the trace is cut short',
        )

    def test_a_trace_cut_inside_a_line_is_refused(self):
        cut = self.write_trace("mid.jsonl", self.lines[:3] + [self.lines[3][:40]])
        self.assert_refused(
            [cut, "--domain", DOMAIN],
            rf"{re.escape(cut)}: line 4, the last, is not complete JSON: "
            r"the trace is cut short",
        )

    def test_a_cell_that_is_not_the_maps_is_refused(self):
        for key, value in (("cell", 100), ("cell", -7), ("true_cell", 100)):
            with self.subTest(key=key, value=value):
                events = [dict(e) for e in self.events]
                events[-1 if key == "true_cell" else 3][key] = value
                bad = self.write_trace("bad_cell.jsonl", [json.dumps(e) + "\n" for e in events])
                line = len(events) if key == "true_cell" else 4
                self.assert_refused(
                    [bad, "--domain", DOMAIN],
                    rf'{re.escape(bad)}: line {line}: "{key}" {value} is not a cell of the '
                    r"domain\'s map "
                    r"\(0 to 99\)",
                )

    def test_a_line_without_an_event_is_refused(self):
        events = [dict(e) for e in self.events]
        del events[2]["event"]
        bad = self.write_trace("no_event.jsonl", [json.dumps(e) + "\n" for e in events])
        self.assert_refused(
            [bad, "--domain", DOMAIN],
            rf'{re.escape(bad)}: line 3: no "event" \(not a trace of aspomdp trial --trace\?\)',
        )

    def test_an_extends_cycle_is_refused_naming_the_files(self):
        a, b = os.path.join(self.tmp, "cycle", "a.json"), os.path.join(self.tmp, "cycle", "b.json")
        write_json(a, {"extends": "b.json"})
        write_json(b, {"extends": "a.json"})
        a_, b_ = re.escape(a), re.escape(b)
        self.assert_refused(
            [self.trace, "--domain", a],
            rf'{b_}: "extends": {a_}: a cycle \({a_} extends {b_} extends {a_}\)',
        )

    def test_extends_goes_8_files_deep_as_in_aspomdp(self):
        # f1 ... f8 each extend the next, f8 the paper domain: 8 files above it, as deep as
        # aspomdp goes; f0 one more.
        folder = os.path.join(self.tmp, "deep")
        write_json(os.path.join(folder, "f8.json"), {"extends": DOMAIN})
        for k in range(8):
            write_json(os.path.join(folder, f"f{k}.json"), {"extends": f"f{k + 1}.json"})
        for k, rc in ((1, 0), (0, 2)):
            path = os.path.join(folder, f"f{k}.json")
            cli = subprocess.run(
                [CLI, "trial", "--config", path, "--strategy", "pomdp_only"],
                capture_output=True,
                text=True,
            )
            self.assertEqual(cli.returncode, rc, cli.stderr)
            done = run_plot(self.trace, "--domain", path, "--out", tempfile.mkdtemp(dir=self.tmp))
            self.assertEqual(done.returncode, rc, done.stderr)
        message = f'{folder}/f0.json: "extends" goes more than 8 files deep (at {folder}/f8.json)'
        self.assertEqual(done.stderr.strip(), f"plot-trace: {message}")
        self.assertEqual(cli.stderr.strip(), f"aspomdp: {message}")


class Extends(unittest.TestCase):
    def test_the_merge_patch_of_rfc_7386(self):
        merge = plot_trace_module().merge_patch
        # RFC 7386, Appendix A: (target, patch, result).
        cases = [
            ({"a": "b"}, {"a": "c"}, {"a": "c"}),
            ({"a": "b"}, {"b": "c"}, {"a": "b", "b": "c"}),
            ({"a": "b"}, {"a": None}, {}),
            ({"a": "b", "b": "c"}, {"a": None}, {"b": "c"}),
            ({"a": ["b"]}, {"a": "c"}, {"a": "c"}),
            ({"a": "c"}, {"a": ["b"]}, {"a": ["b"]}),
            ({"a": {"b": "c"}}, {"a": {"b": "d", "c": None}}, {"a": {"b": "d"}}),
            ({"a": [{"b": "c"}]}, {"a": [1]}, {"a": [1]}),
            (["a", "b"], ["c", "d"], ["c", "d"]),
            ({"a": "b"}, ["c"], ["c"]),
            ({"a": "foo"}, None, None),
            ({"a": "foo"}, "bar", "bar"),
            ({"e": None}, {"a": 1}, {"e": None, "a": 1}),
            ([1, 2], {"a": "b", "c": None}, {"a": "b"}),
            ({}, {"a": {"bb": {"ccc": None}}}, {"a": {"bb": {}}}),
        ]
        for target, patch, result in cases:
            self.assertEqual(merge(target, patch), result, (target, patch))

    def test_a_domain_overriding_nested_keys_is_drawn_and_runs(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(DOMAIN) as f:
                paper = json.load(f)
            # Relative "extends" from the file naming it, not from the caller's folder: the
            # middle file in another folder than the child, both away from the paper domain.
            mid = os.path.join(tmp, "a", "base", "mid.json")
            child = os.path.join(tmp, "a", "sub", "child.json")
            write_json(
                mid,
                {
                    "extends": os.path.relpath(DOMAIN, os.path.dirname(mid)),
                    "search": {"time_limit": 300},
                },
            )
            write_json(
                child,
                {
                    "extends": "../base/mid.json",
                    "description": None,
                    "search": {"tau_plus": 0.9},
                    "map": {"doors": paper["map"]["doors"]},
                },
            )
            domain = plot_trace_module().load_domain(child)
            self.assertEqual(
                domain["map"]["rooms"], paper["map"]["rooms"]
            )  # kept: the patch named doors only
            self.assertEqual(
                domain["search"], {**paper["search"], "time_limit": 300, "tau_plus": 0.9}
            )
            self.assertNotIn("description", domain)
            self.assertNotIn("extends", domain)
            _, _, trace = trial(
                tmp, "t.jsonl", "--strategy", "asp_pomdp", "--seed", "3", "--trace-belief"
            )
            done = subprocess.run(
                [CLI, "trial", "--config", child, "--strategy", "asp_pomdp", "--seed", "3"],
                capture_output=True,
                text=True,
            )
            self.assertEqual(done.returncode, 0, done.stderr)  # aspomdp reads it the same
            done = run_plot(
                os.path.basename(trace),
                "--domain",
                os.path.relpath(child, tmp),
                "--out",
                "out",
                cwd=tmp,
            )
            self.assertEqual(done.returncode, 0, done.stderr)
            with Image.open(os.path.join(tmp, "out", "trace.png")) as picture:
                self.assertGreater(picture.size[0], 500)


class Pictures(unittest.TestCase):
    """What the pictures say and where they go: the verdict in the titles, the viewpoint numbers
    above the markers, the map as wide as the page, the animation's end, --pair's --out."""

    @classmethod
    def setUpClass(cls):
        cls.module = plot_trace_module()
        cls.floor = cls.module.Floor(cls.module.load_domain(DOMAIN), DOMAIN)

    def verdict(self, how, truth, reported):
        return self.module.verdict(
            self.floor, {"terminated_by": how, "true_cell": truth, "reported_cell": reported}
        )

    def test_the_verdict_says_whether_the_claim_was_right_and_by_how_much_it_missed(self):
        # Cells 0-24 the bedroom, row by row from (0, 0): 6 is (1, 1), 7 (2, 1), 9 (4, 1),
        # 13 (3, 2).
        cases = [
            (("claimed", 6, 6), "right: the claimed cell is the target's"),
            (("claimed", 6, 7), "wrong: the claim missed the target by 1 cell"),
            (
                ("claimed", 6, 13),
                "wrong: the claim missed the target by 2.2 cells",
            ),  # sqrt(5), error_cells
            (("claimed", None, 7), "wrong: it claimed a cell, but the target was absent"),
            (("stopped", None, None), "right: it gave up, and the target was absent"),
            (
                ("stopped", 6, None),
                "wrong: it gave up (declared the target absent), but the target was there",
            ),
            (
                ("time_limit", 6, 9),
                "time limit hit, no claim: not found; its best guess missed the target by "
                "3 cells",
            ),
            (("time_limit", None, 10), "time limit hit, no claim: right, the target was absent"),
            (
                ("settled", 6, 6),
                "settled, no claim: not found, though its best guess is the target's cell",
            ),
        ]
        for (how, truth, reported), text in cases:
            self.assertEqual(self.verdict(how, truth, reported), text, (how, truth, reported))

    def test_the_viewpoint_numbers_lie_above_every_marker_on_a_map_as_wide_as_the_page(self):
        with tempfile.TemporaryDirectory() as out:
            _, events, _ = trial(
                out,
                "miss.jsonl",
                "--strategy",
                "asp_pomdp",
                "--seed",
                "3",
                "--trial",
                "3",
                "--trace-belief",
            )
        self.assertNotEqual(
            events[-1]["true_cell"], events[-1]["reported_cell"]
        )  # the claim missed
        fig, (ax,), _, _, (ncol, chars) = self.module.page(self.floor, 1)
        self.module.draw_search(ax, self.floor, events, 1.0, ncol)
        fig.canvas.draw()
        numbers = [t for t in ax.texts if t.get_bbox_patch() is not None]
        self.assertEqual(
            len(numbers), len({e["cell"] for e in events if e["event"] == "scene_analysed"})
        )
        markers = [*ax.patches, *ax.lines, *ax.images]
        self.assertGreater(
            min(t.get_zorder() for t in numbers), max(m.get_zorder() for m in markers)
        )
        truth, claim = [
            p for p in ax.patches if p.get_label() in ("target (true cell)", "claimed cell")
        ]
        self.assertFalse(
            truth.get_fill() or claim.get_fill()
        )  # outlines: a number inside shows through
        # The paper's 20 x 5 map spans the page, not a strip in white space beside the curves.
        self.assertGreater(ax.get_window_extent().width, 0.8 * fig.bbox.width)
        self.module.plt.close(fig)

    def test_the_map_is_drawn_the_way_the_domain_file_numbers_it_with_its_axes_labelled(self):
        # The office floor: main_office at y 7-11, kitchen at y 0-4, the corridor between.
        office = os.path.join(SOURCE, "configs", "domain_office.json")
        floor = self.module.Floor(self.module.load_domain(office), office)
        fig, ax = self.module.plt.subplots()
        belief = [0.0] * len(floor.xy)
        belief[0] = 1.0  # main_office's first cell, its corner (0, 7)
        self.module.draw_floor(ax, floor, belief, 1.0)
        fig.canvas.draw()
        self.assertEqual(ax.get_xlabel(), "x (cells)")
        self.assertEqual(ax.get_ylabel(), "y (cells, as in the domain file)")
        self.assertEqual([t.get_text() for t in ax.get_yticklabels()], [str(y) for y in range(12)])
        self.assertEqual([t.get_text() for t in ax.get_xticklabels()], [str(x) for x in range(20)])
        on_screen = ax.transData.transform  # display y grows upwards
        row = {
            int(t.get_text()): on_screen((0, t.get_position()[1]))[1] for t in ax.get_yticklabels()
        }
        self.assertTrue(
            all(row[y] > row[y + 1] for y in range(11)), row
        )  # y 0 on top, y 11 at the bottom
        names = {t.get_text(): on_screen(t.get_position())[1] for t in ax.texts}
        self.assertGreater(names["kitchen"], names["main_office"])  # y 0-4 above y 7-11
        # The heat map under the outlines: the hot cell drawn at (0, 7), not at its mirror image
        # (0, 4).
        pixels = self.module.np.asarray(fig.canvas.buffer_rgba())

        def shade(x, y):  # the red of the picture at a cell's centre (buffer rows run downwards)
            px, py = on_screen((x + 0.5, y + 0.5))
            return int(pixels[int(pixels.shape[0] - py), int(px), 0])

        self.assertLess(shade(0, 7), 60)  # magma_r at the top of its scale: near black
        self.assertGreater(shade(0, 4), 200)  # at 0: pale
        self.module.plt.close(fig)

    def test_the_animation_ends_on_the_claim_and_pair_honours_out(self):
        with tempfile.TemporaryDirectory() as tmp:
            traces, out = os.path.join(tmp, "traces"), os.path.join(tmp, "pictures")
            os.makedirs(traces)
            _, _, a = trial(
                traces,
                "a.jsonl",
                "--strategy",
                "dynamic_kb",
                "--seed",
                "3",
                "--trial",
                "3",
                "--trace-belief",
            )
            _, _, b = trial(
                traces,
                "b.jsonl",
                "--strategy",
                "trust_factor",
                "--seed",
                "3",
                "--trial",
                "3",
                "--trace-belief",
            )
            done = run_plot(a, "--domain", DOMAIN, "--out", out)
            self.assertEqual(done.returncode, 0, done.stderr)
            with Image.open(os.path.join(out, "trace.gif")) as gif:
                frames = []
                for k in (gif.n_frames - 2, gif.n_frames - 1):
                    gif.seek(k)
                    frames.append((gif.convert("RGB").tobytes(), gif.info["duration"]))
            self.assertNotEqual(
                frames[0][0], frames[1][0]
            )  # the claim and the verdict appear at the end
            self.assertGreaterEqual(frames[1][1], 8 * 250)  # and stay 2 s (identical frames merged)
            done = run_plot("--pair", a, b, "--domain", DOMAIN, "--out", out)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertEqual(sorted(os.listdir(out)), ["pair.png", "trace.gif", "trace.png"])
            self.assertEqual(sorted(os.listdir(traces)), ["a.jsonl", "b.jsonl"])
            done = run_plot(
                "--pair", a, b, "--domain", DOMAIN
            )  # no --out: the first trace's folder
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn("pair.png", os.listdir(traces))
            done = run_plot("--pair", a, b, "--domain", DOMAIN, "--out", "")
            self.assertEqual(
                (done.returncode, done.stderr), (2, "plot-trace: --out: an empty folder name\n")
            )


if __name__ == "__main__":
    unittest.main(verbosity=2)
