"""aspomdp from Python: the paper's experiments, knowledge-base priors and single trials.

Each function runs the same C++ code as the `aspomdp` command of the same name, so its results
are the CLI's, value for value:

    >>> import aspomdp
    >>> aspomdp.prior("configs/example_fig2.json", "printer")["prior"]
    [0.1416..., 0.6460..., 0.2124...]
    >>> r = aspomdp.run("configs/fig5.json", trials=50)
    >>> r.trials.groupby("strategy")["time"].mean()
    >>> r.summary["pairs"][0]["p_t"]

Functions: run, prior, answer_set, trial, metrics. Bad input raises aspomdp.InputError (a ValueError)
with the message the CLI prints; a parameter of the wrong type raises TypeError, and a value no
option could take (a negative seed, a path with a NUL, NaN in a config dict) ValueError, each
naming the parameter. Paths are taken relative to the current directory.
"""

import io
import json
import os

from ._aspomdp import InputError
from . import _aspomdp

__all__ = ["run", "prior", "answer_set", "trial", "metrics", "Run", "InputError"]

InputError.__doc__ = """Bad input: a file, a field, a value or a name the CLI would refuse with exit status 2.
A ValueError; its message is the one line the CLI prints (without the "aspomdp: " prefix)."""


class Run:
    """The result of run(): `trials`, a pandas DataFrame of trials.csv (the same columns in the
    same order; numbers as numbers, empty cells as NaN), and `summary`, the dict of
    summary.json (per-point statistics with 95 % intervals, and the paired tests)."""

    def __init__(self, trials, summary):
        self.trials = trials
        self.summary = summary

    def __repr__(self):
        return f"<aspomdp.Run {self.summary.get('experiment')!r}: {len(self.trials)} trial rows>"


def _assignments(mapping):
    """{"time_limit": 200, "observation_reuse": False} -> ["time_limit=200", "observation_reuse=false"]."""
    out = []
    for key, value in (mapping or {}).items():
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif isinstance(value, (list, tuple)):
            value = "|".join(str(v) for v in value)
        out.append(f"{key}={value}")
    return out


def run(config, trials=None, threads=0, seed=None, set=None, progress=False):
    """Run a paired experiment, as `aspomdp run CONFIG` does, and return a Run.

    config   -- an experiment file's path, or a dict with the fields of one (a relative
                "domain" is then taken from the current directory)
    trials   -- trials per point instead of the file's
    threads  -- worker threads; 0: every core. Results do not depend on it.
    seed     -- master seed instead of the file's
    set      -- {parameter: value} overrides, as `--set key=value`
    progress -- print progress lines to stderr

    The GIL is released while trials run; Ctrl-C stops the run promptly (KeyboardInterrupt).
    """
    import pandas as pd

    if not isinstance(config, dict):
        config = os.fspath(config)
    csv_text, summary_text = _aspomdp.run(config, trials, threads, seed, _assignments(set), progress)
    frame = pd.read_csv(io.StringIO(csv_text))
    return Run(frame, json.loads(summary_text))


def metrics():
    """The metrics of trials.csv and summary.json, as `aspomdp metrics --json` lists them: one
    dict per metric with its "name" (column and summary key), "meaning", "unit" and whether
    summary.json's paired tests cover it ("paired")."""
    return json.loads(_aspomdp.metrics())


def prior(kb, target, defaults=True, epsilon=0.05, exclusions=False):
    """The multinomial prior over rooms for a target class (Eq. 2-5), as `aspomdp prior --json`:
    a dict with rooms, alpha, prior, prior_mixed, answer_set_size, target, epsilon, defaults
    and excluded (a flag per room with exclusions=True, else None)."""
    return _aspomdp.prior(os.fspath(kb), target, defaults, epsilon, exclusions)


def answer_set(kb, defaults=True):
    """The knowledge base's unique answer set, as `aspomdp answer-set --json`: a dict with
    answer_set (the holds/2 and -holds/2 literals, sorted) and size."""
    return _aspomdp.answer_set(os.fspath(kb), defaults)


_TRIAL_FIELDS = {"knowledge", "p_absent", "metareasoning", "prior", "exclusions", "kb_view", "target_classes",
                 "trace_belief"}


def trial(domain, strategy, seed, trial=0, trace=False, **settings):
    """One discrete-event trial, as `aspomdp trial`: the dict it prints.

    domain, strategy, seed, trial -- as --config, --strategy, --seed, --trial
    trace    -- also return the trace: (result, [one dict per event])
    settings -- knowledge, p_absent, metareasoning, prior, exclusions, kb_view, trace_belief
                (trace events carry the whole belief and p(not E | o)),
                target_classes (a list), start ((x, y) or "x,y"), defaults (False: --no-defaults),
                options ({name: value}, as --option); anything else is a --set key=value: an
                experiment parameter (time_limit=200) or a strategy option (w=0.7).
    """
    fields = {"config": os.fspath(domain), "strategy": strategy, "seed": seed, "trial": trial}
    sets = {}
    for key, value in settings.items():
        if key == "target_classes" and isinstance(value, str):
            # list("book") would be four one-letter classes
            raise TypeError(f"target_classes must be a list of class names, not a str (say [{value!r}])")
        if key in _TRIAL_FIELDS:
            fields[key] = list(value) if key == "target_classes" and isinstance(value, tuple) else value
        elif key == "start":
            fields["start"] = value if isinstance(value, str) else f"{value[0]},{value[1]}"
        elif key == "defaults":
            if not isinstance(value, bool):
                raise TypeError(f"defaults must be True or False, not {type(value).__name__}")
            fields["no_defaults"] = not value
        elif key == "options":
            fields["options"] = _assignments(value)
        else:
            sets[key] = value
    fields["sets"] = _assignments(sets)
    result, events = _aspomdp.trial(fields, trace)
    return (result, events) if trace else result
