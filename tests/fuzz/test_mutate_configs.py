#!/usr/bin/python3
"""Checks the mutation fuzzer's own verdicts and its determinism, so that its ctest cannot pass
by accepting everything (run by ctest as fuzzer_checker_catches_misbehaviour)."""
import pathlib
import random
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import mutate_configs as fuzz  # noqa: E402

FILES = ["kb_paper.json", "fuzz.json"]


def result(code, err=b""):
    return subprocess.CompletedProcess([], code, b"", err)


def main():
    out = pathlib.Path(tempfile.mkdtemp()) / "out"
    verdicts = {
        "accepted": fuzz.check(result(0), FILES, out),
        "clear error": fuzz.check(
            result(2, b"aspomdp: fuzz.json: trials: must be positive\n"), FILES, out
        ),
        "crash (signal 11)": fuzz.check(result(-11), FILES, out),
        "exit 1: aspomdp: internal error: x": fuzz.check(
            result(1, b"aspomdp: internal error: x\n"), FILES, out
        ),
        "error not one line": fuzz.check(result(2, b"aspomdp: fuzz.json: a\nb\n"), FILES, out),
        "error names no file": fuzz.check(result(2, b"aspomdp: something failed\n"), FILES, out),
    }
    failures = [
        f"expected {want!r}, got {got!r}"
        for want, got in verdicts.items()
        if not got.startswith(want)
    ]
    out.mkdir()
    (out / "fuzz").mkdir()
    (out / "fuzz" / "trials.csv").write_text("x")
    if fuzz.check(result(0), FILES, out) != "accepted":
        failures.append("a complete result was taken for a leftover")
    (out / "fuzz" / ".trials.csv.tmp").write_text("x")
    if not fuzz.check(result(0), FILES, out).startswith("left behind"):
        failures.append("a temporary file beside a result went unnoticed")
    if not fuzz.check(result(2, b"aspomdp: fuzz.json: no\n"), FILES, out).startswith("left behind"):
        failures.append("files after a refusal went unnoticed")
    # The same seed and case give the same mutation, byte for byte.
    document = {"a": [1, 2.5, "x"], "b": {"c": None}}
    first = [fuzz.mutate_tree(random.Random(f"7/{i}"), document, "f.json") for i in range(50)]
    again = [fuzz.mutate_tree(random.Random(f"7/{i}"), document, "f.json") for i in range(50)]
    if first != again:
        failures.append("mutations differ between two runs with one seed")
    if len({text for text, _ in first}) < 25:
        failures.append("fifty cases gave fewer than 25 distinct mutations")
    for line in failures:
        print(line)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
