"""Whole runs timed side by side: each (binary, config, threads) run `--repeat` times, the
binaries interleaved so that a change of machine load falls on both alike; the median wall and
CPU seconds (of the process and its threads), and the phases the newer binary's run.json
records. Writes DIR/whole_runs.json and DIR/whole_runs.md, and prints the table.

Usage: bench_runs.py --out DIR [--before BIN] [--after BIN] [--repeat N] CONFIG[:THREADS[:TRIALS]] ...
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def timed_run(binary, config, threads, trials, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    command = [binary, "run", config, "--threads", str(threads), "--out", out, "--quiet"]
    done = subprocess.run(command + (["--trials", str(trials)] if trials else []), capture_output=True, text=True)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        sys.exit(f"bench_runs: {binary} run {config} failed: {done.stderr.strip()}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", required=True)
    parser.add_argument("--before")
    parser.add_argument("--after", default="build/experiments/aspomdp")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("runs", nargs="+")
    args = parser.parse_args()
    binaries = [("before", args.before)] if args.before else []
    binaries.append(("after", args.after))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for spec in args.runs:
            config, threads, trials = (spec.split(":") + ["", ""])[:3]
            threads, trials = int(threads or 1), int(trials) if trials else None
            name = json.load(open(config))["experiment"]
            times = {label: [] for label, _ in binaries}
            phases = None
            for _ in range(args.repeat):
                for label, binary in binaries:
                    out = os.path.join(tmp, label)
                    times[label].append(timed_run(binary, config, threads, trials, out))
                    if label == "after":
                        with open(os.path.join(out, name, "run.json")) as f:
                            phases = json.load(f).get("phases")
            row = {"config": config, "threads": threads, "trials": trials, "phases": phases}
            for label in times:
                row[label] = {"wall_seconds": statistics.median(t[0] for t in times[label]),
                              "cpu_seconds": statistics.median(t[1] for t in times[label])}
            rows.append(row)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "whole_runs.json"), "w") as f:
        json.dump({"repeat": args.repeat, "before": args.before, "after": args.after, "runs": rows}, f, indent=1)
    lines = ["| run | threads | trials | before wall / CPU (s) | after wall / CPU (s) | wall ratio | after: start-up / trials / checkpoint wait / output (s), clingo share of trial time |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        b, a, p = r.get("before"), r["after"], r["phases"] or {}
        before = f"{b['wall_seconds']:.2f} / {b['cpu_seconds']:.2f}" if b else "–"
        ratio = f"{b['wall_seconds'] / a['wall_seconds']:.2f}×" if b else "–"
        share = p.get("clingo_thread_seconds", 0) / p["trial_thread_seconds"] if p.get("trial_thread_seconds") else float("nan")
        lines.append(f"| `{r['config']}` | {r['threads']} | {r['trials'] or 'file'} | {before} | {a['wall_seconds']:.2f} / {a['cpu_seconds']:.2f} | {ratio} | "
                     f"{p.get('start_up_seconds', 0):.2f} / {p.get('trials_seconds', 0):.2f} / "
                     f"{p.get('checkpoint_wait_seconds', 0):.3f} / {p.get('output_seconds', 0):.2f}, {share:.0%} |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "whole_runs.md"), "w") as f:
        f.write(f"Medians of {args.repeat} runs a binary, interleaved (scripts/bench_runs.py).\n\n" + text)
    print(text)


if __name__ == "__main__":
    main()
