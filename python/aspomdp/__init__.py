"""aspomdp from Python: the paper's experiments, knowledge-base priors and single trials.

Each function runs the same C++ code as the `aspomdp` command of the same name, so its results
are the CLI's, value for value:

    >>> import aspomdp
    >>> aspomdp.prior("configs/example_fig2.json", "printer")["prior"]
    [0.1416..., 0.6460..., 0.2124...]
    >>> r = aspomdp.run("configs/fig5.json", trials=50)
    >>> r.trials.groupby("strategy")["time"].mean()
    >>> r.summary["pairs"][0]["p_t"]

Functions: run, prior, answer_set, trial, metrics. Bad input raises aspomdp.InputError (a
ValueError) with the message the CLI prints; a parameter of the wrong type raises TypeError, and
a value no option could take (a negative seed, NaN or infinity for a number, a path with a NUL or
a lone surrogate, a non-str key or NaN in a config dict) ValueError, each naming the parameter.
Paths are taken relative to the current directory.

Calls release the GIL. Ctrl-C stops a call on the main thread alone (never another thread's) and
raises KeyboardInterrupt within about 0.5 s, leaving a grounding clingo cannot stop running in
the background until the interpreter exits. docs/python-and-cpp.md ("From Python") says what
happens to temporary folders on SIGTERM and SIGKILL.
"""

import io
import json
import math
import numbers
import os

from ._aspomdp import InputError
from . import _aspomdp

__all__ = ["run", "prior", "answer_set", "trial", "metrics", "Run", "InputError"]

InputError.__doc__ = """Bad input: a file, a field, a value or a name the CLI would refuse with
exit status 2. A ValueError; its message is the one line the CLI prints (without the "aspomdp: "
prefix)."""


class Run:
    """The result of run(): `trials`, a pandas DataFrame of trials.csv (the same columns in the
    same order; numbers as numbers, empty cells as NaN), and `summary`, the dict of
    summary.json (per-point statistics with 95 % intervals, and the paired tests)."""

    def __init__(self, trials, summary):
        self.trials = trials
        self.summary = summary

    def __repr__(self):
        return f"<aspomdp.Run {self.summary.get('experiment')!r}: {len(self.trials)} trial rows>"


def _text(value, where):
    """A str's checks as the C++ side makes them, under the caller's name for it."""
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        raise ValueError(f"{where} is not UTF-8 text (it holds a lone surrogate)") from None
    if "\0" in value:
        raise ValueError(f"{where} contains a NUL character")
    return value


def _shown(value):
    # repr() of an int of thousands of digits raises; and would fill the screen
    if isinstance(value, int) and value.bit_length() > 128:
        return f"an int of {value.bit_length()} bits"
    return repr(value)


def _path(value, name):
    if isinstance(value, (str, os.PathLike)):
        value = os.fspath(value)
        if isinstance(value, str):
            return value
    raise TypeError(
        f"{name} must be a path (a str or os.PathLike giving one), not {type(value).__name__}"
    )


def _setting(value, where):
    """One --set/--option value as the CLI's text."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):  # numpy's integers too
        value = int(value)
        if not -(2**63) <= value < 2**64:
            raise ValueError(f"{where} = {_shown(value)}: beyond 64 bits")
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{where} = {value!r}: not a finite number")
        return str(value)
    if isinstance(value, str):
        return _text(value, where)
    raise TypeError(
        f"{where} must be a bool, int, float, str or a list of them, not {type(value).__name__}"
    )


def _assignments(mapping, name, where=None):
    """{"time_limit": 200, "observation_reuse": False}
    -> ["time_limit=200", "observation_reuse=false"].
    `name` is the parameter, `where(key)` what a value is called in a message."""
    if mapping is None:
        return []
    if not isinstance(mapping, dict):
        raise TypeError(f"{name} must be a dict of {{name: value}}, not {type(mapping).__name__}")
    where = where or (lambda key: f"{name}[{key!r}]")
    out = []
    for key, value in mapping.items():
        if not isinstance(key, str):
            raise TypeError(f"{name} keys must be str, not {type(key).__name__} ({_shown(key)})")
        _text(key, f"{name} key {key!r}")
        if "=" in key:
            raise ValueError(f"{name} key {key!r} contains '='")
        if isinstance(value, (list, tuple)):
            value = "|".join(_setting(v, f"{where(key)}[{i}]") for i, v in enumerate(value))
        else:
            value = _setting(value, where(key))
        out.append(f"{key}={value}")
    return out


_MAX_DEPTH = 64  # experiment files nest a few levels; this is far beyond any


def _check_json(value, where, depth=0):
    """A config dict as JSON the CLI could read from a file, or the error naming the bad entry."""
    if depth > _MAX_DEPTH:
        raise ValueError(f"config: nested more than {_MAX_DEPTH} levels deep (at {where[:200]}...)")
    if isinstance(value, dict):
        for key, item in value.items():
            if not isinstance(key, str):
                raise TypeError(
                    f"{where}: keys must be str, not {type(key).__name__} ({_shown(key)})"
                )
            _text(key, f"{where} key {key!r}")
            _check_json(item, f"{where}[{key!r}]", depth + 1)
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            _check_json(item, f"{where}[{i}]", depth + 1)
    elif isinstance(value, str):
        _text(value, where)
    elif isinstance(value, bool) or value is None:
        pass
    elif isinstance(value, int):
        if not -(2**63) <= value < 2**64:
            raise ValueError(f"{where} = {_shown(value)}: beyond JSON's 64-bit integers")
    elif isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(
                f"{where} = {value!r}: not JSON (NaN and infinity are not JSON numbers)"
            )
    else:
        raise TypeError(
            f"{where} must be JSON (a dict, list, str, int, float, bool or None), "
            f"not {type(value).__name__}"
        )


def _start(value):
    if isinstance(value, str):
        return value
    if not isinstance(value, (tuple, list)):
        raise TypeError(f'start must be (x, y) or "x,y", not {type(value).__name__}')
    if len(value) != 2:
        raise ValueError(f"start must be (x, y), two ints, not {len(value)} items")
    for v in value:
        if not isinstance(v, numbers.Integral) or isinstance(v, bool):
            raise TypeError(f"start must be (x, y), two ints, not {type(v).__name__} items")
        if not -(2**63) <= int(v) < 2**64:
            raise ValueError(
                f"start = ({_shown(int(value[0]))}, {_shown(int(value[1]))}): beyond 64 bits"
            )
    return f"{int(value[0])},{int(value[1])}"


def run(config, trials=None, threads=0, seed=None, set=None, progress=False):
    """Run a paired experiment, as `aspomdp run CONFIG` does, and return a Run.

    config   -- an experiment file's path, or a dict with the fields of one (a relative
                "domain" is then taken from the current directory)
    trials   -- trials per point instead of the file's
    threads  -- worker threads; 0: every core. Results do not depend on it.
    seed     -- master seed instead of the file's
    set      -- {parameter: value} overrides, as `--set key=value`
    progress -- print progress lines to stderr

    The GIL is released while trials run; on the main thread Ctrl-C stops this run alone
    (KeyboardInterrupt).
    """
    import pandas as pd

    if isinstance(config, dict):
        _check_json(config, "config")
    elif isinstance(config, (str, os.PathLike)):
        config = _path(config, "config")
    else:
        raise TypeError(
            f"config must be a path (a str or os.PathLike) or a dict, not {type(config).__name__}"
        )
    csv_text, summary_text = _aspomdp.run(
        config, trials, threads, seed, _assignments(set, "set"), progress
    )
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
    return _aspomdp.prior(_path(kb, "kb"), target, defaults, epsilon, exclusions)


def answer_set(kb, defaults=True):
    """The knowledge base's unique answer set, as `aspomdp answer-set --json`: a dict with
    answer_set (the holds/2 and -holds/2 literals, sorted) and size."""
    return _aspomdp.answer_set(_path(kb, "kb"), defaults)


_TRIAL_FIELDS = {
    "knowledge",
    "p_absent",
    "metareasoning",
    "prior",
    "exclusions",
    "kb_view",
    "target_classes",
    "trace_belief",
}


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
    fields = {"config": _path(domain, "domain"), "strategy": strategy, "seed": seed, "trial": trial}
    sets = {}
    for key, value in settings.items():
        if key == "target_classes" and isinstance(value, str):
            # list("book") would be four one-letter classes
            raise TypeError(
                f"target_classes must be a list of class names, not a str (say [{value!r}])"
            )
        if key in _TRIAL_FIELDS:
            fields[key] = (
                list(value) if key == "target_classes" and isinstance(value, tuple) else value
            )
        elif key == "start":
            fields["start"] = _start(value)
        elif key == "defaults":
            if not isinstance(value, bool):
                raise TypeError(f"defaults must be True or False, not {type(value).__name__}")
            fields["no_defaults"] = not value
        elif key == "options":
            fields["options"] = _assignments(value, "options")
        else:
            sets[key] = value
    fields["sets"] = _assignments(sets, "settings", where=lambda key: key)
    result, events = _aspomdp.trial(fields, trace)
    return (result, events) if trace else result
