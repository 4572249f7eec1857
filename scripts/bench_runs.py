"""Whole runs timed side by side: each (binary, config, threads) run `--repeat` times, the
binaries alternately (before, after, before, after ...) so that a change of the machine's load
falls on both alike. Records the medians, minima and maxima of wall and CPU seconds (of the
process and its threads), the phases the newer binary's run.json records, whether trials.csv
was byte-identical between the binaries, and the machine's load before and after each set.

Usage: bench_runs.py --out DIR [--before BIN] [--after BIN] [--repeat N] RUN ...
       bench_runs.py --out DIR --reproduce [--scale F] [--only REGEX] [--before BIN] [--after BIN]
                     [--repeat N]
  RUN           CONFIG[:THREADS[:TRIALS]]: a file, threads (default 1), trials (default the file's)
  --before BIN  an older aspomdp, run alternately with --after (default build/experiments/aspomdp)
  --reproduce   every experiment of configs/paper.json, 2 threads, at --scale (default 1) of its
                trials (at least 1 a point); --only keeps the experiments whose name matches
  --repeat N    runs of each binary a set (default 5; at least 5 for the committed results/bench/)

Writes DIR/whole_runs.json and .md, or with --reproduce DIR/reproduce.json and .md
(reproduce_<F>.* at a scale F other than 1), and prints the table. A before binary that refuses
a configuration (exit 2: an older revision that does not know a newer field) is recorded as
"refused by before", and the set has no ratio.
"""
import argparse
import datetime
import hashlib
import json
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

from script_io import failing

REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COMMITTED = os.path.join(REPOSITORY, "results", "bench")
# Fewer runs than this and one slow moment of a shared machine moves the median.
MIN_REPEAT = 5
REPRODUCE_THREADS = 2
GROUPS = [
    "the paper's figures, tables and other ablations",
    "policy ablations",
    "POUCT ablations",
    "camera and correlated-look worlds",
]


fail = failing("bench_runs")


def now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def machine_load():
    """/proc/loadavg (the 1, 5 and 15 minute averages, runnable/all threads) and the other
    processes running at this moment (state R in /proc/PID/stat), by name."""
    with open("/proc/loadavg") as f:
        one, five, fifteen, runnable = f.read().split()[:4]
    running = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
        except OSError:  # the process ended while we looked
            continue
        # The name is in parentheses and may hold spaces; the state follows the last ")".
        if stat[stat.rindex(")") + 2] == "R":
            running.append(stat[stat.index("(") + 1 : stat.rindex(")")])
    return {
        "time": now(),
        "loadavg": [float(one), float(five), float(fifteen)],
        "runnable": runnable,
        "other_running": sorted(running),
    }


def machine():
    """nproc (the CPUs this process may use), and the model name /proc/cpuinfo gives."""
    model = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return {"host": platform.node(), "nproc": len(os.sched_getaffinity(0)), "model": model}


def binary_revision(binary):
    """The git revision a binary was built from, as `aspomdp --version` says it; None when it
    does not say (then the revision its run.json records stands in)."""
    try:
        done = subprocess.run([binary, "--version"], capture_output=True, text=True, timeout=30)
    except OSError as e:
        fail(f"{binary}: {e.strerror}")
    found = re.search(r"\(git ([^,)\s]+)", done.stdout)
    return found.group(1) if found else None


def config_value(path, key):
    """A top-level value of an experiment file, through its "extends" chain (a JSON merge patch
    onto the file it names, as aspomdp reads it); None when no file of the chain sets it."""
    for _ in range(8):  # aspomdp's depth limit on "extends"
        with open(path) as f:
            config = json.load(f)
        if key in config or not isinstance(config.get("extends"), str):
            return config.get(key)
        path = os.path.join(os.path.dirname(path), config["extends"])
    return None


def file_hash(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def timed_run(binary, spec, out):
    """One run into a fresh folder OUT: wall and CPU seconds, the exit status, and what it left
    (trials.csv's hash, run.json); the folder is removed after, outside the timing."""
    command = [binary, "run", spec["config"], "--threads", str(spec["threads"])]
    command += ["--out", out, "--quiet"]
    command += ["--trials", str(spec["trials"])] if spec["trials"] else []
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    result = {"wall": wall, "cpu": cpu, "status": done.returncode, "stderr": done.stderr.strip()}
    folder = os.path.join(out, spec["name"])
    if done.returncode == 0:
        result["trials_sha256"] = file_hash(os.path.join(folder, "trials.csv"))
        with open(os.path.join(folder, "run.json")) as f:
            result["run"] = json.load(f)
    shutil.rmtree(out, ignore_errors=True)
    return result


def spread(values):
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def side_summary(results):
    walls, cpus = [r["wall"] for r in results], [r["cpu"] for r in results]
    wall, cpu = spread(walls), spread(cpus)
    return {
        "wall_seconds": wall["median"],
        "wall_min": wall["min"],
        "wall_max": wall["max"],
        "cpu_seconds": cpu["median"],
        "cpu_min": cpu["min"],
        "cpu_max": cpu["max"],
        "walls": walls,
        "cpus": cpus,
        "git_revision": results[0]["run"].get("git_revision"),
    }


def median_phases(results):
    """Each phase of the runs' run.json, the median over the runs."""
    phases = [r["run"].get("phases") or {} for r in results]
    keys = sorted(set().union(*phases))
    return {k: statistics.median(p[k] for p in phases if k in p) for k in keys}


def run_set(binaries, spec, repeat, tmp):
    """One set: every binary `repeat` times, alternately, the load read before and after."""
    row = dict(spec, load={"before_set": machine_load()})
    results = {label: [] for label, _ in binaries}
    active = list(binaries)
    for i in range(repeat):
        for label, binary in list(active):
            r = timed_run(binary, spec, os.path.join(tmp, f"{label}-{i}"))
            if r["status"] == 2 and label == "before" and i == 0:
                row["before"] = {"refused": r["stderr"].splitlines()[-1] if r["stderr"] else ""}
                active.remove((label, binary))
                continue
            if r["status"] != 0:
                sys.exit(f"bench_runs: {binary} run {spec['config']} failed: {r['stderr']}")
            results[label].append(r)
    row["load"]["after_set"] = machine_load()
    for label, done in results.items():
        if done:
            row[label] = side_summary(done)
    row["phases"] = median_phases(results["after"])
    # Strategy-trials the after binary simulated, and rows it took from another point's run.
    after_run = results["after"][0]["run"] if results["after"] else {}
    row["trials_simulated"] = after_run.get("trials_simulated")
    row["trials_derived"] = after_run.get("trials_derived")
    hashes = {r["trials_sha256"] for done in results.values() for r in done}
    both = all(results[label] for label, _ in binaries) and len(binaries) == 2
    row["trials_identical"] = len(hashes) == 1 if both else None
    return row


def parse_spec(text):
    config, threads, trials = (text.split(":") + ["", ""])[:3]
    if not os.path.isfile(config):
        fail(f"{config}: no such file")
    if not re.fullmatch(r"[1-9][0-9]*", threads or "1") or not re.fullmatch(
        r"([1-9][0-9]*)?", trials
    ):
        fail(f"{text}: expected CONFIG[:THREADS[:TRIALS]] with positive whole numbers")
    name = config_value(config, "experiment")
    if not isinstance(name, str):
        fail(f'{config}: no "experiment" name')
    return {
        "config": config,
        "name": name,
        "threads": int(threads or 1),
        "trials": int(trials or 0) or None,
    }


def reproduce_specs(scale, only):
    """configs/paper.json's experiments (those matching ONLY), 2 threads, trials scaled: F times
    the file's, rounded, at least 1; None (the file's own) at scale 1."""
    with open(os.path.join(REPOSITORY, "configs", "paper.json")) as f:
        names = json.load(f)["experiments"]
    names = [n for n in names if not only or re.search(only, n)]
    if not names:
        fail(f"no experiment of configs/paper.json matches '{only}'")
    specs = []
    for n in names:
        config = os.path.relpath(os.path.join(REPOSITORY, "configs", n + ".json"))
        spec = parse_spec(f"{config}:{REPRODUCE_THREADS}")
        trials = config_value(config, "trials")
        if scale != 1:
            if not isinstance(trials, int):
                fail(f'{config}: no "trials" to scale')
            spec["trials"] = max(1, round(scale * trials))
        spec["group"] = group(n)
        specs.append(spec)
    return specs


def group(name):
    """The reproduction's groups, by what dominates their cost."""
    if "_camera" in name or "_correlated" in name:
        return GROUPS[3]
    if name.startswith("ablation_pouct"):
        return GROUPS[2]
    if name.startswith("ablation_policy") or name == "table1_policy":
        return GROUPS[1]
    return GROUPS[0]


class Parser(argparse.ArgumentParser):
    def error(self, message):
        fail(f"{message} (try --help)")


def arguments(argv):
    parser = Parser(add_help=False)
    parser.add_argument("-h", "--help", action="store_true")
    parser.add_argument("--out")
    parser.add_argument("--before")
    parser.add_argument(
        "--after", default=os.path.join(REPOSITORY, "build", "experiments", "aspomdp")
    )
    parser.add_argument("--repeat", type=int, default=MIN_REPEAT)
    parser.add_argument("--reproduce", action="store_true")
    parser.add_argument("--scale", type=float)
    parser.add_argument("--only")
    parser.add_argument("runs", nargs="*")
    args = parser.parse_args(argv)
    if args.help:
        print(__doc__.strip())
        sys.exit(0)
    check(args)
    return args


def check(args):
    """Refuses what cannot give a trustworthy table, before anything runs."""
    if not args.out:
        fail("--out DIR is required")
    if args.repeat < 1:
        fail(f"--repeat {args.repeat}: must be at least 1")
    if args.repeat < MIN_REPEAT and os.path.abspath(args.out) == COMMITTED:
        fail(f"--repeat {args.repeat}: results/bench/ takes medians of at least {MIN_REPEAT} runs")
    if args.reproduce == bool(args.runs):
        fail("give either runs (CONFIG[:THREADS[:TRIALS]]) or --reproduce")
    if not args.reproduce and (args.scale is not None or args.only):
        fail("--scale and --only go with --reproduce")
    if args.scale is not None and not args.scale > 0:
        fail(f"--scale {args.scale}: must be above 0")
    if args.only:
        try:
            re.compile(args.only)
        except re.error as e:
            fail(f"--only '{args.only}': {e}")
    for binary in filter(None, [args.before, args.after]):
        if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
            fail(f"{binary}: not an executable file")


def measure(args, specs):
    """Every set, one after the other; the revisions, machine and dates around them."""
    binaries = [("before", args.before)] if args.before else []
    binaries.append(("after", args.after))
    report = {
        "repeat": args.repeat,
        "machine": machine(),
        "started": now(),
        "binaries": {label: {"path": b, "revision": binary_revision(b)} for label, b in binaries},
    }
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for spec in specs:
            print(f"bench_runs: {spec['config']}, {spec['threads']} thread(s)", file=sys.stderr)
            rows.append(run_set(binaries, spec, args.repeat, tmp))
    report["finished"] = now()
    for label, b in report["binaries"].items():
        if b["revision"] is None:  # no --version: the revision its run.json recorded
            b["revision"] = next(
                (r[label]["git_revision"] for r in rows if "wall_seconds" in r.get(label, {})), None
            )
    report["runs"] = rows
    return report


def seconds(side, key="wall"):
    if not side:
        return "–"
    if "refused" in side:
        return "refused by before"
    return f"{side[key + '_seconds']:.2f} ({side[key + '_min']:.2f}–{side[key + '_max']:.2f})"


def ratio(row):
    b, a = row.get("before", {}), row["after"]
    return f"{b['wall_seconds'] / a['wall_seconds']:.2f}×" if "wall_seconds" in b else "–"


def identical(row):
    return {True: "identical", False: "**differ**", None: "–"}[row["trials_identical"]]


def load_cell(load):
    start, end = load["before_set"], load["after_set"]
    return (
        f"{start['loadavg'][0]:.2f} → {end['loadavg'][0]:.2f}; "
        f"{len(start['other_running'])} → {len(end['other_running'])}"
    )


def table_head(*columns):
    return ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]


def shown_path(path):
    """PATH relative to the repository when it lies inside, else as it is."""
    path = os.path.abspath(path)
    inside = os.path.commonpath([path, REPOSITORY]) == REPOSITORY
    return os.path.relpath(path, REPOSITORY) if inside else path


def provenance(report, loads):
    """Who measured, where and when: both binaries' revisions, the machine, the dates, and the
    load over all sets (LOADS: each set's {before_set, after_set})."""
    m = report["machine"]
    names = {
        label: f"revision {v['revision'] or 'unknown'} (`{shown_path(v['path'])}`)"
        for label, v in report["binaries"].items()
    }
    if "before" in names:
        sides = f"Before: {names['before']}; after: {names['after']}."
    else:
        sides = f"One binary, no before: {names['after']}."
    moments = [x[k] for x in loads for k in ("before_set", "after_set")]
    averages = [x["loadavg"][0] for x in moments]
    return [
        f"{sides} Taken {report['started']} to {report['finished']} on {m['host']}: "
        f"nproc {m['nproc']}, {m['model']}.",
        "",
        "Load: the 1-minute average of /proc/loadavg before → after each set, then how many other "
        "processes were running at those moments (state R); over all sets "
        f"{min(averages):.2f}–{max(averages):.2f}, at most "
        f"{max(len(x['other_running']) for x in moments)} other running.",
        "",
    ]


def method(report):
    repeat = report["repeat"]
    if "before" in report["binaries"]:
        runs = f"Each binary {repeat} times a set, the binaries alternately (before, after, …)."
    else:
        runs = f"The binary {repeat} times a set."
    return [
        f"{runs} Wall seconds are medians, the range (min–max) beside; CPU seconds are the "
        "process's and its threads' user + system time. trials.csv is compared byte for byte over "
        "every run of both binaries.",
        "",
    ]


def phases_cell(p):
    trial = p.get("trial_thread_seconds")
    share = p.get("clingo_thread_seconds", 0) / trial if trial else float("nan")
    return (
        f"{p.get('start_up_seconds', 0):.2f} / {p.get('trials_seconds', 0):.2f} / "
        f"{p.get('checkpoint_wait_seconds', 0):.3f} / {p.get('output_seconds', 0):.2f}, {share:.0%}"
    )


def whole_runs_table(report):
    lines = table_head(
        "run",
        "threads",
        "trials",
        "before wall (s)",
        "after wall (s)",
        "wall ratio",
        "before / after CPU (s)",
        "trials.csv",
        "after: start-up / trials / checkpoint wait / output (s), clingo share of trial time",
        "load before → after; other running",
    )
    for r in report["runs"]:
        b, a = r.get("before", {}), r["after"]
        cpu = f"{b['cpu_seconds']:.2f}" if "cpu_seconds" in b else "–"
        lines.append(
            f"| `{r['config']}` | {r['threads']} | {r['trials'] or 'file'} | {seconds(b)} | "
            f"{seconds(a)} | {ratio(r)} | {cpu} / {a['cpu_seconds']:.2f} | {identical(r)} | "
            f"{phases_cell(r['phases'])} | {load_cell(r['load'])} |"
        )
    return lines


def group_totals(rows):
    """Per group and in all: the sums of the medians over the experiments both binaries ran (so
    the ratio compares like with like), and the after binary's sum over every experiment."""
    totals = []
    for name in GROUPS + ["all"]:
        members = [r for r in rows if name in ("all", r["group"])]
        if not members:
            continue
        paired = [r for r in members if "wall_seconds" in r.get("before", {})]
        before = sum(r["before"]["wall_seconds"] for r in paired)
        after = sum(r["after"]["wall_seconds"] for r in paired)
        totals.append(
            {
                "group": name,
                "experiments": len(members),
                "paired": len(paired),
                "before_seconds": before if paired else None,
                "after_seconds": after if paired else None,
                "ratio": before / after if paired else None,
                "after_all_seconds": sum(r["after"]["wall_seconds"] for r in members),
                "identical": sum(r["trials_identical"] is True for r in members),
            }
        )
    return totals


def reproduce_table(report):
    lines = table_head(
        "experiment",
        "group",
        "trials",
        "before wall (s)",
        "after wall (s)",
        "ratio",
        "trials.csv",
        "after: strategy-trials simulated / derived",
        "load before → after; other running",
    )
    for r in report["runs"]:
        shared = "–"
        if r.get("trials_simulated") is not None:
            shared = f"{r['trials_simulated']} / {r['trials_derived']}"
        lines.append(
            f"| {r['name']} | {r['group']} | {r['trials'] or 'file'} | "
            f"{seconds(r.get('before'))} | {seconds(r['after'])} | {ratio(r)} | {identical(r)} | "
            f"{shared} | {load_cell(r['load'])} |"
        )
    lines += [
        "",
        "Totals are sums of the medians. The before and after sums and their ratio leave out the "
        "experiments the before binary refused; the after binary's sum over all is beside.",
        "",
    ]
    lines += table_head(
        "group",
        "experiments (both ran)",
        "before (s)",
        "after (s)",
        "ratio",
        "after, all (s)",
        "trials.csv identical (of both ran)",
    )
    for t in report["groups"]:
        name = "**all**" if t["group"] == "all" else t["group"]
        both = "– | – | –"
        if t["paired"]:
            both = f"{t['before_seconds']:.2f} | {t['after_seconds']:.2f} | {t['ratio']:.2f}×"
        lines.append(
            f"| {name} | {t['experiments']} ({t['paired']}) | {both} | "
            f"{t['after_all_seconds']:.2f} | {t['identical']} of {t['paired']} |"
        )
    refused = [r for r in report["runs"] if "refused" in r.get("before", {})]
    if refused:
        lines += ["", "Refused by the before binary (exit 2):", ""]
        lines += [f"- {r['name']}: {r['before']['refused']}" for r in refused]
    return lines


def write(out, stem, report, lines):
    """DIR/STEM.json and DIR/STEM.md; the table printed."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, stem + ".json"), "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write(text)
    print(text)


def reproduce(args):
    scale = 1 if args.scale is None else args.scale
    report = measure(args, reproduce_specs(scale, args.only))
    report.update(mode="reproduce", scale=scale, groups=group_totals(report["runs"]))
    which = f" matching `{args.only}`" if args.only else ""
    trials = "its full trials" if scale == 1 else f"{scale:g} of its trials (at least 1)"
    lines = [
        "# The whole reproduction, side by side",
        "",
        f"Every experiment of configs/paper.json{which} at {trials}, {REPRODUCE_THREADS} threads "
        "(`scripts/bench --reproduce`, scripts/bench_runs.py).",
        "",
    ]
    lines += provenance(report, [r["load"] for r in report["runs"]]) + method(report)
    stem = "reproduce" if scale == 1 else f"reproduce_{scale:g}"
    write(args.out, stem, report, lines + reproduce_table(report))


def whole_runs(args):
    report = measure(args, [parse_spec(s) for s in args.runs])
    report["mode"] = "runs"
    lines = [
        "# Whole runs, side by side",
        "",
        "`aspomdp run` timed whole (scripts/bench_runs.py).",
        "",
    ]
    lines += provenance(report, [r["load"] for r in report["runs"]]) + method(report)
    write(args.out, "whole_runs", report, lines + whole_runs_table(report))


def main(argv):
    args = arguments(argv)
    if args.reproduce:
        reproduce(args)
    else:
        whole_runs(args)


if __name__ == "__main__":
    main(sys.argv[1:])
