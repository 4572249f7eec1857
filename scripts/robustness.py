"""Runs the robustness study of configs/robustness.json: for each axis and each of its points, the
axis's experiments (configs/<experiment>.json) with the point's overrides, into
RESULTS_DIR/robustness/<axis>/<point>/<experiment>/. scripts/claims then gives the clustered
world's verdict of every claim at every point.

Usage: scripts/robustness [--quick] [--out RESULTS_DIR] [--only AXIS[,AXIS...]]
  --quick   the trial counts of configs/paper.json's "quick_trials" (else each file's own)
  --out     results directory (default: results/, or results/quick/ with --quick)
  --only    run only these axes (default: all)

A point's run that is complete and unchanged is not run again (aspomdp run --resume finds it so);
one whose configuration, inputs, seed, overrides or program revision changed since is run again
in its place.
A point that overrides the domain runs a configuration written beside its results
(<point>/configs/<experiment>.json) that extends the repository's and names the other domain.
"""
import json
import os
import subprocess
import sys
import time

from script_io import failing

REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.environ.get("ASPOMDP_CLI") or os.path.join(REPOSITORY, "build", "experiments", "aspomdp")


fail = failing("robustness")


def load(name):
    path = os.path.join(REPOSITORY, "configs", name)
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def study():
    """configs/robustness.json, checked: every axis names its points and experiments."""
    axes = load("robustness.json").get("axes")
    if not isinstance(axes, list) or not axes:
        fail('configs/robustness.json: no "axes" list')
    for a in axes:
        for key in ("axis", "title", "points"):
            if key not in a:
                fail(f'configs/robustness.json: an axis without "{key}"')
        for p in a["points"]:
            if "point" not in p or "label" not in p:
                fail(
                    f"configs/robustness.json: axis {a['axis']}: a point without \"point\" and "
                    '"label"'
                )
            if ("set" in p or "domain" in p) and not a.get("experiments"):
                fail(
                    f"configs/robustness.json: axis {a['axis']}: overrides without "
                    '"experiments" to run'
                )
        if sum(bool(p.get("base")) for p in a["points"]) != 1:
            fail(
                f"configs/robustness.json: axis {a['axis']}: not one point marked \"base\" (the "
                "reproduction's value)"
            )
    return axes


def arguments(argv):
    quick, out, only = False, None, None
    i = 0
    while i < len(argv):
        arg = argv[i]
        if arg in ("-h", "--help"):
            print(__doc__)
            sys.exit(0)
        elif arg == "--quick":
            quick = True
        elif arg in ("--out", "--only"):
            if i + 1 >= len(argv):
                fail(f"{arg} needs a value")
            i += 1
            if arg == "--out":
                out = argv[i]
            else:
                only = argv[i].split(",")
        else:
            fail(f"unknown option '{arg}' (try --help)")
        i += 1
    if out is None:
        out = os.path.join(REPOSITORY, "results", "quick" if quick else "")
    return quick, os.path.abspath(out), only


def config_for(point, experiment, folder):
    """The configuration a point runs: the repository's, or one extending it with another domain."""
    source = os.path.join(REPOSITORY, "configs", f"{experiment}.json")
    if "domain" not in point:
        return source
    written = os.path.join(folder, "configs", f"{experiment}.json")
    os.makedirs(os.path.dirname(written), exist_ok=True)
    here = os.path.dirname(written)  # relative paths: the same file wherever the repository lies
    text = (
        json.dumps(
            {
                "extends": os.path.relpath(source, here),
                "domain": os.path.relpath(
                    os.path.join(REPOSITORY, "configs", point["domain"]), here
                ),
            },
            indent=2,
        )
        + "\n"
    )
    if not (os.path.exists(written) and open(written, encoding="utf-8").read() == text):
        with open(written, "w", encoding="utf-8") as f:
            f.write(text)
    return written


def main():
    quick, out, only = arguments(sys.argv[1:])
    axes = study()
    known = {a["axis"] for a in axes}
    for name in only or []:
        if name not in known:
            fail(
                f"--only: no axis '{name}' in configs/robustness.json (axes: "
                f"{', '.join(sorted(known))})"
            )
    quick_trials = load("paper.json").get("quick_trials", {}) if quick else {}
    start = time.time()
    for a in axes:
        if only and a["axis"] not in only:
            continue
        for p in a["points"]:
            if p.get("base") or ("set" not in p and "domain" not in p):
                continue  # read from the results directory's own runs: nothing to run
            folder = os.path.join(out, "robustness", a["axis"], p["point"])
            for e in a["experiments"]:
                command = [CLI, "run", config_for(p, e, folder), "--out", folder, "--quiet"]
                for s in p.get("set", []):
                    command += ["--set", s]
                if e in quick_trials:
                    command += ["--trials", str(quick_trials[e])]
                began = time.time()
                if os.path.exists(os.path.join(folder, e, "summary.json")):
                    # Finished before: kept if unchanged, run again if its configuration changed.
                    done = subprocess.run(command + ["--resume"], capture_output=True, text=True)
                    if done.returncode == 0:
                        print(
                            f"robustness: {a['title']} {p['label']}: {e} unchanged since it ran",
                            flush=True,
                        )
                        continue
                    if ": finished, but " not in done.stderr:
                        sys.stderr.write(done.stderr)
                        sys.exit(done.returncode)
                    print(
                        f"robustness: {a['title']} {p['label']}: {e} changed since it ran: "
                        "running it again",
                        flush=True,
                    )
                done = subprocess.run(command)
                if done.returncode != 0:
                    sys.exit(done.returncode)
                print(
                    f"robustness: {a['title']} {p['label']}: {e} in {time.time() - began:.1f} s",
                    flush=True,
                )
    print(
        f"robustness: done in {time.time() - start:.0f} s (results in "
        f"{os.path.join(out, 'robustness')}/)"
    )


if __name__ == "__main__":
    main()
