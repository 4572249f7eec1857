#!/usr/bin/python3
"""A seeded mutation fuzzer over the shipped configurations.

Every case copies a small, self-contained set of shipped files (the paper KB, domain and a
small experiment, the flat example with its ASP program) into a fresh folder, mutates one of
them and runs the commands that read it. Each command must end with exit 0, or with exit 2
and exactly one line on stderr that names one of the case's files; no signal, no hang, no
internal error (exit 1), and nothing left in the output folder beyond a complete result.

The same --seed gives the same cases: case k draws everything from Random(f"{seed}/{k}").
Failing cases are copied to --keep (default: a folder printed at the end) to be replayed.

Usage: mutate_configs.py --cli build/experiments/aspomdp --configs configs [--seed 1]
                         [--cases 300] [--jobs N] [--timeout 60] [--keep DIR]
"""

import argparse
import concurrent.futures
import copy
import json
import os
import pathlib
import random
import shutil
import subprocess
import sys
import tempfile

# The files every case starts from: name in the case folder -> path under configs/.
SHIPPED = {
    "kb_paper.json": "kb_paper.json",
    "domain_paper.json": "domain_paper.json",
    "domain_paper_independent.json": "domain_paper_independent.json",
    "kb_flat.json": "examples/flat/kb_flat.json",
    "rules.lp": "examples/flat/rules.lp",
    "domain_flat.json": "examples/flat/domain_flat.json",
}

# A small experiment over both worlds and every kind of strategy: fast enough for hundreds of
# cases, wide enough that a mutated setting reaches every code path that reads it.
SMALL_EXPERIMENT = {
    "experiment": "fuzz",
    "description": "mutation fuzzer's experiment",
    "domain": "domain_paper.json",
    "trials": 2,
    "seed": 5,
    "strategies": [
        {"strategy": "asp_only"},
        {"strategy": "pomdp_only"},
        {"strategy": "asp_pomdp", "metareasoning": "exact"},
        {"strategy": "dynamic_kb"},
        {"strategy": "trust_factor", "w": 0.5, "r": 1},
        {"strategy": "heuristic"},
        {"name": "sampling", "strategy": "asp_pomdp", "metareasoning": "sampling"},
    ],
    "settings": {"p_target_absent": 0.25, "time_limit": 300, "revision_period": 20},
    "sweep": {"knowledge": [0.2, 0.8]},
}

EXTREME_NUMBERS = [
    0,
    -1,
    -0.0,
    1,
    2,
    0.5,
    -0.5,
    1e-320,
    1e-300,
    1e-9,
    1e9,
    1e12,
    1e18,
    1e308,
    -1e308,
    2**31,
    2**31 - 1,
    -(2**31),
    2**32 + 2,
    2**53 + 1,
    2**63,
    2**64,
    2**64 + 1,
    -(2**63),
    10**30,
    4294967300,
    0.999999999,
    1.0000001,
    3.7,
]
RAW_NUMBERS = ["NaN", "Infinity", "-Infinity", "1e999", "-1e999", "01", "0x10", "1.", ".5", "+1"]
NAMES = [
    "",
    " ",
    "a b",
    "Cap",
    "_x",
    "x,y",
    "x\ny",
    "a).\n#false.",
    "in(a,b)",
    '#include "/etc/passwd".',
    "\u00c4rger",
    "\u2603",
    "\u0000",
    'a"b',
    "a'b",
    "-a",
    "1a",
    "a" * 300,
    "x:-y.",
    "%comment",
    "bedroom",
    "object",
    "cup",
    "kitchen.",
    "\ud83d\ude00",
]
LP_INJECTIONS = [
    ":- .",
    "#false.",
    "a :- not a.",
    "holds(in(cup1,kitchen),0).",
    '#include "rules.lp".',
    "#program base.",
    "p(X) :- q.",
    "{ a; b }.",
    "#const n=1000000000.",
    "x(1..1000000).",
    "holds(in(X,R),0) :- room(R), object(X).",
    "%*",
    "\x00",
    "#script (python) x #end.",
    "#script (lua) x #end.",
    '#include "fifo.lp".',
    '#include "../outside.lp".',
    '#include "/etc/hostname".',
    "#include <incmode>.",
    '#include ".".',
    '% #include "fifo.lp".',
    'p("#script").',
]
# Command-line seeds beyond what an unsigned 64-bit number holds, or signed.
BAD_SEEDS = ["-1", "18446744073709551616", "99999999999999999999999", "1e3", "0x10", ""]


def nodes(document, path=()):
    """Every (path, value) in a JSON tree, the root included."""
    yield path, document
    if isinstance(document, dict):
        for key, value in document.items():
            yield from nodes(value, path + (key,))
    elif isinstance(document, list):
        for index, value in enumerate(document):
            yield from nodes(value, path + (index,))


def replace_at(document, path, value):
    if not path:
        return value
    parent = document
    for key in path[:-1]:
        parent = parent[key]
    parent[path[-1]] = value
    return document


def random_value(rng):
    return rng.choice(
        [
            None,
            True,
            False,
            "",
            "text",
            [],
            {},
            [1, 2],
            {"x": 1},
            rng.choice(EXTREME_NUMBERS),
            rng.choice(NAMES),
        ]
    )


def mutate_tree(rng, document, name):
    """One structural mutation of a parsed JSON file; returns (text, what was done)."""
    document = copy.deepcopy(document)
    every = list(nodes(document))
    path, value = rng.choice(every)
    kind = rng.choice(
        [
            "type",
            "number",
            "number",
            "name",
            "nest",
            "empty",
            "remove",
            "add",
            "duplicate",
            "raw_number",
            "cycle",
            "zero_sizes",
            "on_cycle",
            "fifo_file",
        ]
    )
    where = "/".join(map(str, path))
    if kind == "number":
        numbers = [
            (p, v) for p, v in every if isinstance(v, (int, float)) and not isinstance(v, bool)
        ]
        if numbers:
            path, _ = rng.choice(numbers)
            where = "/".join(map(str, path))
        new = rng.choice(EXTREME_NUMBERS)
        return json.dumps(replace_at(document, path, new)), f"number {where}={new}"
    if kind == "raw_number":
        marker = '"@@RAW@@"'
        new = rng.choice(RAW_NUMBERS)
        return (
            json.dumps(replace_at(document, path, "@@RAW@@")).replace(marker, new),
            f"raw {where}={new}",
        )
    if kind == "name":
        strings = [(p, v) for p, v in every if isinstance(v, str)]
        new = rng.choice(NAMES)
        if strings and rng.random() < 0.6:
            path, _ = rng.choice(strings)
            return (
                json.dumps(replace_at(document, path, new)),
                f"name {'/'.join(map(str, path))}={new!r}",
            )
        objects = [(p, v) for p, v in every if isinstance(v, dict) and v]
        if objects:
            path, obj = rng.choice(objects)
            old = rng.choice(list(obj))
            obj[new] = obj.pop(old)
            return json.dumps(document), f"key {'/'.join(map(str, path))}: {old!r}->{new!r}"
    if kind == "nest":
        depth = rng.choice([10, 63, 64, 65, 200, 100000])
        text = json.dumps(replace_at(document, path, "@@NEST@@"))
        return text.replace('"@@NEST@@"', "[" * depth + "1" + "]" * depth), f"nest {where} x{depth}"
    if kind == "empty":
        new = [] if isinstance(value, list) else {} if isinstance(value, dict) else ""
        return json.dumps(replace_at(document, path, new)), f"empty {where}"
    if kind == "remove" and path:
        parent = document
        for key in path[:-1]:
            parent = parent[key]
        del parent[path[-1]]
        return json.dumps(document), f"remove {where}"
    if kind == "add":
        objects = [(p, v) for p, v in every if isinstance(v, dict)]
        path, obj = rng.choice(objects)
        obj[rng.choice(["unknown", "extends", "on", "kb", "programs", "null"])] = random_value(rng)
        return json.dumps(document), f"add to {'/'.join(map(str, path))}"
    if kind == "duplicate":
        text = json.dumps(document)
        brace = text.find("{", rng.randrange(len(text)))
        if brace >= 0:
            dup = '"experiment": "dup", ' if rng.random() < 0.5 else '"trials": 1, '
            return text[: brace + 1] + dup + text[brace + 1 :], "duplicate key"
    if kind == "cycle" and isinstance(document, dict):
        target = rng.choice([name, "cycle_b.json", "/", ".", "/dev/zero", "missing.json", ""])
        document["extends"] = target
        return json.dumps(document), f"extends {target!r}"
    if (
        kind == "on_cycle"
        and isinstance(document, dict)
        and isinstance(document.get("objects"), list)
    ):
        # Objects standing on each other in a ring of 1 to 4: no room can be derived for them.
        objects = [o for o in document["objects"] if isinstance(o, dict) and "name" in o]
        ring = rng.sample(objects, min(len(objects), rng.randint(1, 4)))
        for a, b in zip(ring, ring[1:] + ring[:1]):
            a["on"] = b["name"]
        return json.dumps(document), f"on cycle of {len(ring)}"
    if kind == "fifo_file" and isinstance(document, dict):
        # A file the document names is a FIFO (prepare_case makes fifo.json and fifo.lp).
        key = rng.choice(["kb", "domain", "extends", "programs", "kernel_file"])
        document[key] = ["fifo.lp"] if key == "programs" else "fifo.json"
        return json.dumps(document), f"{key} names a FIFO"
    if kind == "zero_sizes":
        numbers = [
            (p, v) for p, v in every if isinstance(v, (int, float)) and not isinstance(v, bool)
        ]
        for p, _ in rng.sample(numbers, min(len(numbers), rng.randint(1, 8))):
            replace_at(document, p, 0)
        return json.dumps(document), "zeros"
    new = random_value(rng)
    return json.dumps(replace_at(document, path, new)), f"type {where}={new!r}"


def mutate_bytes(rng, text):
    data = bytearray(text.encode())
    kind = rng.choice(["truncate", "flip", "insert", "delete_span"])
    if kind == "truncate":
        return bytes(data[: rng.randrange(len(data) + 1)]), "truncate"
    if kind == "flip":
        for _ in range(rng.randint(1, 6)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        return bytes(data), "byte flips"
    if kind == "insert":
        at = rng.randrange(len(data) + 1)
        return (
            bytes(data[:at])
            + rng.choice([b"\x00", b"\xff\xfe", b"{", b"]", b'"', b",", b"\\u0000"])
            + bytes(data[at:]),
            "insert",
        )
    start = rng.randrange(len(data))
    return bytes(data[:start] + data[start + rng.randint(1, 40) :]), "delete span"


def mutate_program(rng, text):
    lines = text.splitlines()
    kind = rng.choice(["inject", "inject", "drop_line", "bytes"])
    if kind == "inject":
        at = rng.randrange(len(lines) + 1)
        injection = rng.choice(LP_INJECTIONS)
        return "\n".join(lines[:at] + [injection] + lines[at:]).encode(), f"lp inject {injection!r}"
    if kind == "drop_line" and lines:
        at = rng.randrange(len(lines))
        return "\n".join(lines[:at] + lines[at + 1 :]).encode(), f"lp drop line {at}"
    return mutate_bytes(rng, text)


# Which commands read a mutated file (argv after the CLI; OUT is the case's output folder).
def commands_for(target, rng):
    seed = str(rng.randrange(1000)) if rng.random() < 0.9 else rng.choice(BAD_SEEDS)

    def trial(domain):
        strategy = rng.choice(["asp_pomdp", "dynamic_kb", "heuristic", "pomdp_only"])
        return ["trial", "--config", domain, "--seed", seed, "--strategy", strategy]

    def run(config):
        return ["run", config, "--trials", "1", "--threads", "1", "--out", "OUT", "--quiet"]

    if target == "kb_paper.json":
        return [
            ["prior", "--kb", target, "--target", rng.choice(["cup", "book", "pillow", "object"])],
            ["answer-set", "--kb", target],
            trial("domain_paper.json"),
        ]
    if target in ("kb_flat.json", "rules.lp"):
        return [["answer-set", "--kb", "kb_flat.json"], trial("domain_flat.json")]
    if target in ("domain_paper.json", "domain_paper_independent.json", "domain_flat.json"):
        return (
            [trial(target), run("fuzz.json")] if target == "domain_paper.json" else [trial(target)]
        )
    return [run("fuzz.json")]


def prepare_case(configs, folder):
    for name, source in SHIPPED.items():
        shutil.copyfile(configs / source, folder / name)
    flat = json.loads((folder / "domain_flat.json").read_text())
    flat["extends"] = "domain_paper.json"  # the shipped file reaches ../../ from its own folder
    (folder / "domain_flat.json").write_text(json.dumps(flat))
    (folder / "fuzz.json").write_text(json.dumps(SMALL_EXPERIMENT))
    # What a mutation may point at: FIFOs (read for ever if opened) and a file outside the case.
    for fifo in ("fifo.json", "fifo.lp"):
        os.mkfifo(folder / fifo)
    (folder.parent / "outside.lp").write_text("outside.\n")


def mutate_case(rng, folder):
    target = rng.choice(list(SHIPPED) + ["fuzz.json"] * 3)
    text = (folder / target).read_text()
    if rng.random() < 0.03:  # the file itself replaced by a FIFO
        (folder / target).unlink()
        os.mkfifo(folder / target)
        return target, "the file is a FIFO"
    if target.endswith(".lp"):
        data, what = mutate_program(rng, text)
    elif rng.random() < 0.3:
        data, what = mutate_bytes(rng, text)
    else:
        text, what = mutate_tree(rng, json.loads(text), target)
        data = text.encode()
    (folder / target).write_bytes(data)
    return target, what


def leftovers(out_folder, exit_code):
    """Files a command left in its output folder that a complete result does not explain."""
    if not out_folder.exists():
        return []
    found = sorted(str(p.relative_to(out_folder)) for p in out_folder.rglob("*"))
    if exit_code != 0:
        return found
    allowed = {"fuzz", "fuzz/trials.csv", "fuzz/summary.json", "fuzz/run.json"}
    return [f for f in found if f not in allowed]


def check(result, files, out_folder):
    """The verdict for one command: 'accepted', 'clear error' or a failure's description."""
    code, err = result.returncode, result.stderr.decode(errors="replace")
    left = leftovers(out_folder, code)
    if code < 0:
        return f"crash (signal {-code})"
    if code not in (0, 2):
        return f"exit {code}: {err.strip()[:300]}"
    if left:
        return f"left behind: {left[:5]}"
    if code == 0:
        return "accepted"
    text = err.rstrip("\n")
    if not text or "\n" in text:
        return f"error not one line: {err[:300]!r}"
    if "internal error" in text:
        return f"internal error: {text[:300]}"
    if not any(name in text for name in files) and not text.startswith("aspomdp: --seed"):
        return f"error names no file: {text[:300]}"
    return "clear error"


def run_case(cli, configs, seed, index, timeout):
    rng = random.Random(f"{seed}/{index}")
    folder = pathlib.Path(tempfile.mkdtemp(prefix=f"fuzz{index}-"))
    prepare_case(configs, folder)
    target, what = mutate_case(rng, folder)
    files = sorted(SHIPPED) + ["fuzz.json", "fifo.json", "fifo.lp"]
    outcomes = []
    for number, argv in enumerate(commands_for(target, rng)):
        out_folder = folder / f"out{number}"
        argv = [str(out_folder) if a == "OUT" else a for a in argv]
        try:
            result = subprocess.run([cli] + argv, cwd=folder, capture_output=True, timeout=timeout)
            verdict = check(result, files, out_folder)
            message = result.stderr.decode(errors="replace").strip()
        except subprocess.TimeoutExpired:
            verdict, message = f"hang (over {timeout} s)", ""
        outcomes.append((argv, verdict, message))
    return index, target, what, folder, outcomes


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", required=True)
    parser.add_argument("--configs", required=True)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cases", type=int, default=300)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--timeout", type=float, default=60)
    parser.add_argument("--keep", help="folder for failing cases (default: a new temporary one)")
    parser.add_argument(
        "--log", help="write every command, its verdict and its message to this file"
    )
    args = parser.parse_args()
    cli, configs = os.path.abspath(args.cli), pathlib.Path(args.configs).resolve()
    counts = {
        "cases": args.cases,
        "commands": 0,
        "clear errors": 0,
        "accepted": 0,
        "crashes": 0,
        "hangs": 0,
        "other failures": 0,
    }
    failures, log = [], []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [
            pool.submit(run_case, cli, configs, args.seed, i, args.timeout)
            for i in range(args.cases)
        ]
        for future in concurrent.futures.as_completed(futures):
            index, target, what, folder, outcomes = future.result()
            failed = False
            for argv, verdict, message in outcomes:
                counts["commands"] += 1
                log.append(
                    f"{index}\t{target}: {what}\t{' '.join(argv[:3])}\t{verdict}\t{message[:400]!r}"
                )
                if verdict in ("accepted", "clear error"):
                    counts["clear errors" if verdict == "clear error" else "accepted"] += 1
                    continue
                failed = True
                bucket = (
                    "crashes"
                    if verdict.startswith("crash")
                    else "hangs"
                    if verdict.startswith("hang")
                    else "other failures"
                )
                counts[bucket] += 1
                failures.append(f"case {index} ({target}: {what}): {' '.join(argv)} -> {verdict}")
            if failed:
                keep = (
                    pathlib.Path(args.keep or tempfile.gettempdir()) / f"fuzz-failures-{args.seed}"
                )
                keep.mkdir(parents=True, exist_ok=True)
                shutil.copytree(folder, keep / f"case{index}", dirs_exist_ok=True)
            shutil.rmtree(folder, ignore_errors=True)
    if args.log:
        pathlib.Path(args.log).write_text(
            "\n".join(sorted(log, key=lambda line: int(line.split("\t")[0]))) + "\n"
        )
    for line in sorted(failures):
        print(line)
    print(json.dumps(counts))
    if failures:
        print(
            "failing cases kept under "
            f"{pathlib.Path(args.keep or tempfile.gettempdir()) / f'fuzz-failures-{args.seed}'}"
        )
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
