"""scripts/bench: the micro-benchmarks (Google Benchmark, build/experiments/bench/bench_*) and
numpy references side by side, then configs/speed.json whole on 1 and 2 threads; or, with
--reproduce, every experiment of configs/paper.json whole. With a before binary, each measure
runs the two alternately (before, after, before, after ...) and reports both medians and
their ratio, with the machine's load read before and after each set.

Usage: scripts/bench [--before REV] [--repeat N] [--out DIR] [FILTER]
       scripts/bench --reproduce [--scale F] [--before REV] [--repeat N] [--out DIR] [FILTER]
  FILTER        a regular expression: only the micro-benchmarks (with --reproduce: experiments)
                it matches, written to runs/bench/; the committed results/bench/ is written by
                the whole set alone
  --before REV  a git revision to compare with, built once (Release, ccache when present) in
                build-rev/<commit>/build/ and reused later; or BEFORE=path/to/aspomdp in the
                environment, whose build's bench_* beside it (its folder's bench/) are used when
                present. A micro-benchmark binary the before build lacks runs alone
  --repeat N    runs of each binary a whole run, repetitions of each micro-benchmark a side
                (default 5; at least 5 for results/bench/)
  --reproduce   every experiment of configs/paper.json on 2 threads, the two binaries
                alternately: results/bench/reproduce.md, per experiment, per group and in all
  --scale F     with --reproduce: F of each experiment's trials, rounded, at least 1 (default 1,
                full scale: about ten minutes a binary and a run); writes reproduce_<F>.md
  --out DIR     write here instead of results/bench/ (any --repeat): to try the tool out

Writes results/bench/bench_*.json (after's medians as Google Benchmark's aggregates, before's
beside, every repetition, the load), micro.md, numpy_reference.json, whole_runs.json and .md,
and results/figures/scaling.png.
"""
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

import bench_runs
from script_io import failing

REPOSITORY = bench_runs.REPOSITORY
COMMITTED = bench_runs.COMMITTED
UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
TIMES = ("real_time", "cpu_time")
# Fields of a Google Benchmark entry that describe the run, not a measure to take the median of.
STRUCTURE = {
    "family_index",
    "per_family_instance_index",
    "repetitions",
    "repetition_index",
    "threads",
    "iterations",
}


fail = failing("bench")


def arguments(argv):
    """The options, checked before anything is built; --out made absolute."""
    args = {"before": None, "repeat": bench_runs.MIN_REPEAT, "reproduce": False, "scale": None}
    args.update(out=None, filter=None)
    values = {"--before": str, "--repeat": int, "--scale": float, "--out": str}
    argv = list(argv)
    while argv:
        option = argv.pop(0)
        if option in ("-h", "--help"):
            print(__doc__.strip())
            sys.exit(0)
        elif option == "--reproduce":
            args["reproduce"] = True
        elif option in values:
            if not argv:
                fail(f"{option} needs a value (try --help)")
            try:
                args[option[2:]] = values[option](argv.pop(0))
            except ValueError:
                fail(f"{option}: not a number (try --help)")
        elif option.startswith("-") or args["filter"] is not None:
            fail(f"unknown option or second FILTER '{option}' (try --help)")
        else:
            args["filter"] = option
    check(args)
    return args


def check(args):
    if args["filter"] is not None:
        try:
            re.compile(args["filter"])
        except re.error as e:
            fail(f"FILTER '{args['filter']}': {e}")
    if args["scale"] is not None and not args["reproduce"]:
        fail("--scale goes with --reproduce")
    if args["scale"] is not None and not args["scale"] > 0:
        fail(f"--scale {args['scale']:g}: must be above 0")
    if args["repeat"] < 1:
        fail(f"--repeat {args['repeat']}: must be at least 1")
    default = os.path.join(REPOSITORY, "runs", "bench") if args["filter"] else COMMITTED
    args["out"] = os.path.abspath(args["out"]) if args["out"] else default
    if args["repeat"] < bench_runs.MIN_REPEAT and args["out"] == COMMITTED:
        fail(
            f"--repeat {args['repeat']}: results/bench/ takes medians of at least "
            f"{bench_runs.MIN_REPEAT} (a FILTER or --out DIR takes fewer)"
        )
    binary = os.environ.get("BEFORE")
    if binary and args["before"]:
        fail("give --before REV or BEFORE=path/to/aspomdp, not both")
    if binary:
        if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
            fail(f"BEFORE={binary}: not an executable file")
        args["before_binary"] = os.path.abspath(binary)
    if args["before"]:
        args["before_commit"] = commit_of(args["before"])


def commit_of(rev):
    done = git("rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}")
    if done.returncode != 0:
        fail(f"--before {rev}: not a revision of this repository")
    return done.stdout.strip()


def git(*args, cwd=REPOSITORY):
    return subprocess.run(["git", "-C", cwd, *args], capture_output=True, text=True)


def jobs():
    """ASPOMDP_JOBS, as scripts/build reads it, else every core."""
    value = os.environ.get("ASPOMDP_JOBS") or str(os.cpu_count())
    if not re.fullmatch(r"[1-9][0-9]*", value):
        fail(f"ASPOMDP_JOBS must be a positive whole number, got '{value}'")
    return value


def bench_targets(source):
    """The benchmark executables a revision's experiments/bench/CMakeLists.txt declares."""
    path = os.path.join(source, "experiments", "bench", "CMakeLists.txt")
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        return re.findall(r"add_executable\((bench_\w+)", f.read())


def checkout(commit, source):
    """COMMIT's files in SOURCE, from a clone sharing this repository's objects: a clone of its
    own, so that its build stamps COMMIT as its revision (a folder inside this work tree would
    be stamped with this tree's) and no work tree is added to the repository's list."""
    if os.path.isfile(os.path.join(source, "CMakeLists.txt")):
        return
    partial = source + ".partial"
    shutil.rmtree(partial, ignore_errors=True)
    for step in (
        ["clone", "--quiet", "--shared", "--no-checkout", REPOSITORY, partial],
        ["-C", partial, "checkout", "--quiet", "--detach", commit],
    ):
        done = subprocess.run(["git", *step], capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"bench: git {step[0]} of {commit[:12]} failed: {done.stderr.strip()}")
    os.rename(partial, source)


def build_revision(commit, micro):
    """build-rev/<commit>/: COMMIT's files, and in its build/ aspomdp and (for MICRO) its
    benchmarks, built once, Release, through ccache when installed; reused by later runs. The
    build lies inside its source as build/ does here, so ccache (base_dir) finds the objects of
    every file the two revisions share."""
    source = os.path.join(REPOSITORY, "build-rev", commit)
    build = os.path.join(source, "build")
    os.makedirs(os.path.dirname(source), exist_ok=True)
    checkout(commit, source)
    targets = ["aspomdp"] + (bench_targets(source) if micro else [])
    paths = [os.path.join(build, "experiments", "aspomdp")]
    paths += [os.path.join(build, "experiments", "bench", t) for t in targets[1:]]
    where = os.path.relpath(source, REPOSITORY)
    if all(os.path.isfile(p) for p in paths):
        print(f"bench: before = {commit[:12]}, built in {where}/")
        return build
    print(f"bench: building {commit[:12]} into {where}/build/", flush=True)
    configure = ["cmake", "-S", source, "-B", build, "-DCMAKE_BUILD_TYPE=Release"]
    if shutil.which("ccache"):
        configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    compile_ = ["cmake", "--build", build, "-j", jobs(), "--target", *targets]
    for command in (configure, compile_):
        if subprocess.run(command, stdout=subprocess.DEVNULL).returncode != 0:
            sys.exit(f"bench: building {commit[:12]} failed ({' '.join(command[:2])})")
    return build


def prepare(args):
    """Builds this tree (scripts/build) and the before revision; returns (after, before) as
    (aspomdp, folder of bench_*) pairs, before None without one."""
    subprocess.run(["scripts/setup"], stdout=subprocess.DEVNULL, check=True)
    build = ["scripts/build"] + (["--target", "aspomdp"] if args["reproduce"] else [])
    if subprocess.run(build).returncode != 0:
        sys.exit("bench: scripts/build failed")
    after = ("build/experiments/aspomdp", "build/experiments/bench")
    if args.get("before_binary"):
        binary = args["before_binary"]
        return after, (binary, os.path.join(os.path.dirname(binary), "bench"))
    if args["before"]:
        build = build_revision(args["before_commit"], micro=not args["reproduce"])
        return after, tuple(os.path.join(build, "experiments", p) for p in ("aspomdp", "bench"))
    return after, None


def lists(binary, pattern):
    """Whether BINARY exists and has a benchmark matching PATTERN."""
    if not os.path.isfile(binary):
        return False
    command = [binary, "--benchmark_list_tests", f"--benchmark_filter={pattern}"]
    done = subprocess.run(command, capture_output=True, text=True)
    return done.returncode == 0 and bool(done.stdout.strip())


def rounds(repeat, paired):
    """Repetitions per invocation: alone, all at once; beside a before binary, three rounds
    (fewer when REPEAT is smaller) of equal size, each side at least REPEAT in all."""
    if not paired:
        return [repeat]
    n = min(repeat, 3)
    return [math.ceil(repeat / n)] * n


def run_benchmarks(binary, pattern, repetitions, tmp):
    """One invocation: its context and its repetitions' entries (errors left out)."""
    path = os.path.join(tmp, "out.json")
    command = [binary, f"--benchmark_filter={pattern}", f"--benchmark_repetitions={repetitions}"]
    command += ["--benchmark_out_format=json", f"--benchmark_out={path}"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"bench: {binary} failed: {done.stderr.strip()}")
    with open(path) as f:
        data = json.load(f)
    entries = [b for b in data["benchmarks"] if b.get("run_type") == "iteration"]
    return data["context"], [b for b in entries if not b.get("error_occurred")]


def medians(entries):
    """Per benchmark, the median of every measure over its repetitions, written as Google
    Benchmark writes its median aggregate (what plot_scaling.py and the numpy table read)."""
    runs = {}
    for e in entries:
        runs.setdefault(e["run_name"], []).append(e)
    out = []
    for name, reps in runs.items():
        m = {k: v for k, v in reps[0].items() if k != "repetition_index"}
        m.update(name=name + "_median", run_type="aggregate", aggregate_name="median")
        m.update(repetitions=len(reps), iterations=len(reps))
        for k, v in reps[0].items():
            if isinstance(v, (int, float)) and not isinstance(v, bool) and k not in STRUCTURE:
                m[k] = statistics.median(r[k] for r in reps)
        out.append(m)
    return out


def samples(entries):
    out = {}
    for e in entries:
        s = out.setdefault(e["run_name"], {"real_time": [], "cpu_time": [], "unit": e["time_unit"]})
        s["real_time"].append(e["real_time"])
        s["cpu_time"].append(e["cpu_time"])
    return out


def interleave(sides, pattern, repeat):
    """One benchmark binary's set: the sides' invocations alternately, the load around them."""
    load = {"before_set": bench_runs.machine_load()}
    entries = {label: [] for label, _ in sides}
    contexts = {}
    sizes = rounds(repeat, len(sides) == 2)
    with tempfile.TemporaryDirectory() as tmp:
        for i, size in enumerate(sizes):
            for label, binary in sides:
                print(f"bench: {os.path.basename(binary)} {label}, round {i + 1} of {len(sizes)}")
                context, found = run_benchmarks(binary, pattern, size, tmp)
                contexts.setdefault(label, context)
                entries[label] += found
    load["after_set"] = bench_runs.machine_load()
    return {"rounds": sizes, "load": load, "contexts": contexts, "entries": entries}


def micro(after, before, pattern, repeat, out, report):
    """Every benchmark binary of AFTER matching PATTERN, beside BEFORE's of the same name where
    it has a match; writes OUT/<binary>.json and returns each binary's set."""
    sets = {}
    for binary in sorted(os.listdir(after)):
        path = os.path.join(after, binary)
        if not binary.startswith("bench_") or not lists(path, pattern):
            continue
        sides = [("after", path)]
        if before and lists(os.path.join(before, binary), pattern):
            sides.insert(0, ("before", os.path.join(before, binary)))
        s = interleave(sides, pattern, repeat)
        data = {"context": s["contexts"]["after"], "rounds": s["rounds"], "load": s["load"]}
        data.update({k: report[k] for k in ("machine", "binaries")})
        data["benchmarks"] = medians(s["entries"]["after"])
        if "before" in s["entries"]:
            data["before_context"] = s["contexts"]["before"]
            data["before_benchmarks"] = medians(s["entries"]["before"])
        data["samples"] = {label: samples(e) for label, e in s["entries"].items()}
        with open(os.path.join(out, binary + ".json.tmp"), "w") as f:
            json.dump(data, f, indent=1)
        os.replace(os.path.join(out, binary + ".json.tmp"), os.path.join(out, binary + ".json"))
        sets[binary] = data
    if not sets:
        fail(f"no benchmark matches '{pattern}'")
    return sets


def unit_of(seconds):
    """The unit that reads best for SECONDS: its name and size."""
    for unit, size in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if seconds >= size:
            return unit, size
    return "ns", 1e-9


def cell(sample):
    """Median (min–max) of a benchmark's real times, in the median's unit."""
    if not sample:
        return "–"
    times = [t * UNIT[sample["unit"]] for t in sample["real_time"]]
    unit, size = unit_of(statistics.median(times))
    low, middle, high = (
        figure(x / size) for x in (min(times), statistics.median(times), max(times))
    )
    return f"{middle} {unit} ({low}–{high})"


def figure(x):
    """Three significant figures, never in exponent form."""
    return f"{x:.0f}" if x >= 100 else f"{x:.3g}"


def micro_table(sets):
    lines = []
    for binary, data in sets.items():
        s = data["samples"]
        before, after = s.get("before", {}), s["after"]
        lines += [f"## {binary}", "", f"Load: {bench_runs.load_cell(data['load'])} other running."]
        lines += [""] + bench_runs.table_head(
            "benchmark", "before", "after", "before / after", "CPU time: before / after"
        )
        for name in list(dict.fromkeys([*before, *after])):
            b, a = before.get(name), after.get(name)
            ratios = ["–", "–"]
            if b and a:
                ratios = [f"{median_seconds(b, k) / median_seconds(a, k):.2f}×" for k in TIMES]
            lines.append(f"| {name} | {cell(b)} | {cell(a)} | {' | '.join(ratios)} |")
        lines.append("")
    return lines


def median_seconds(sample, key):
    return statistics.median(sample[key]) * UNIT[sample["unit"]]


def write_micro(sets, report, out):
    report["finished"] = bench_runs.now()
    paired = any("before" in d["samples"] for d in sets.values())
    sizes = next(iter(sets.values()))["rounds"]
    how = f"{sum(sizes)} repetitions a side"
    if paired:
        how += f", in {len(sizes)} rounds of {sizes[0]} (before, after, before, after …)"
    lines = ["# Micro-benchmarks, side by side", ""]
    lines += [
        f"Google Benchmark (`scripts/bench`): real time, medians of {how}, the range (min–max) "
        "beside, and the ratio of the medians of real and of CPU time (on a busy machine the "
        "real time waits for a core, the CPU time much less). Every repetition is in the JSON "
        "beside this file. A binary the before build lacks runs alone.",
        "",
    ]
    lines += bench_runs.provenance(report, [d["load"] for d in sets.values()])
    text = "\n".join(lines + micro_table(sets))
    with open(os.path.join(out, "micro.md"), "w") as f:
        f.write(text)
    print(text)


def against_numpy(out):
    """Ours against numpy's from this run. Each pair says what both sides do: the like-for-like
    pair first, then ours against the dense update a vectorised implementation would write
    (different work: what that costs)."""
    with open(os.path.join(out, "bench_search.json")) as f:
        ours = {
            b["run_name"]: b["real_time"] * UNIT[b["time_unit"]]
            for b in json.load(f)["benchmarks"]
            if b.get("aggregate_name") == "median"
        }
    with open(os.path.join(out, "numpy_reference.json")) as f:
        numpy = json.load(f)["seconds"]
    sizes = (100, 10**4, 10**6)
    pairs = [
        (
            "Eq. (6), both local (9 cells, running total)",
            "BM_BeliefUpdate/%d",
            "eq6_local/%d",
            sizes,
        ),
        (
            "Eq. (6), ours local, numpy dense (all cells)",
            "BM_BeliefUpdate/%d",
            "eq6_update/%d",
            sizes,
        ),
        (
            "gain of every viewpoint + choice (ours pruned)",
            "BM_ActionSelection/%d",
            "gain_scan/%d",
            sizes[:2],
        ),
    ]
    print("\n%-48s %9s %12s %12s %9s" % ("same run", "N", "ours", "numpy", "ratio"))
    for label, our_key, np_key, ns in pairs:
        for n in ns:
            if our_key % n in ours:
                a, b = ours[our_key % n], numpy[np_key % n]
                print("%-48s %9d %10.3f us %10.3f us %8.0fx" % (label, n, a * 1e6, b * 1e6, b / a))


def whole(args, after, before):
    """bench_runs.py's whole runs: speed.json on 1 and 2 threads, or the reproduction."""
    argv = ["--out", args["out"], "--repeat", str(args["repeat"]), "--after", after[0]]
    argv += ["--before", before[0]] if before else []
    if args["reproduce"]:
        argv += ["--reproduce"] + (["--scale", repr(args["scale"])] if args["scale"] else [])
        argv += ["--only", args["filter"]] if args["filter"] is not None else []
    else:
        print("== whole runs (configs/speed.json)")
        argv += ["configs/speed.json:1", "configs/speed.json:2"]
    bench_runs.main(argv)


def main(argv):
    args = arguments(argv)
    os.chdir(REPOSITORY)
    after, before = prepare(args)
    os.makedirs(args["out"], exist_ok=True)
    if args["reproduce"]:
        whole(args, after, before)
        return
    binaries = [("before", before[0])] if before else []
    binaries.append(("after", after[0]))
    report = {"machine": bench_runs.machine(), "started": bench_runs.now()}
    report["binaries"] = {
        label: {"path": b, "revision": bench_runs.binary_revision(b)} for label, b in binaries
    }
    sets = micro(
        after[1], before and before[1], args["filter"] or ".", args["repeat"], args["out"], report
    )
    write_micro(sets, report, args["out"])
    if args["filter"] is not None:
        where = bench_runs.shown_path(args["out"])
        print(f"bench: filtered run written to {where}/ (results/bench/ untouched)")
        return
    references(args["out"])
    whole(args, after, before)


def references(out):
    """numpy's references beside ours, and the scaling figure (into the folder above OUT when
    OUT is a bench/ folder, as results/bench/ is)."""
    print("== numpy references (/usr/bin/python3)")
    path = os.path.join(out, "numpy_reference.json")
    subprocess.run(["/usr/bin/python3", "scripts/bench_numpy.py", path], check=True)
    if os.path.basename(out) == "bench":
        os.makedirs(os.path.join(os.path.dirname(out), "figures"), exist_ok=True)
        plot = ["/usr/bin/python3", "scripts/plot_scaling.py", os.path.dirname(out)]
        subprocess.run(plot, check=True)
    against_numpy(out)


if __name__ == "__main__":
    main(sys.argv[1:])
