"""Every C++ and Python snippet of README.md and of every docs/*.md page, extracted and compiled
or run, so a recipe a newcomer copies can never call a function that does not exist. A failure
names the page and the line its block opens on.

  C++     a block that opens a namespace is a file of its own; any other block is statements,
          wrapped in main() below its #include lines. Each compiles (-fsyntax-only) with the
          flags the build uses for experiments/strategies/heuristic.cpp, warnings as errors
          except an unused variable (a fragment computes what the reader would go on to use).
          A block whose first line is a header's path, "// core/search/x.hpp", is that new
          header: written under a folder of its own on the include path, so that the blocks
          after it include it as the tree would, and compiled through a file that includes it.
  Python  each block runs with PYTHONPATH=BUILD/python from the repository's root (skipped with
          --no-python, for builds without the module).

Usage: readme_snippets.py SOURCE_DIR BUILD_DIR [--no-python]
"""
import glob
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

BLOCK = re.compile(r"^```(\w+)\n(.*?)^```$", re.M | re.S)
HEADER = re.compile(r"// ([\w/]+\.hpp)\n")


def pages(source):
    """README.md, then docs/*.md in name order, as paths relative to the repository's root."""
    docs = sorted(glob.glob(os.path.join(source, "docs", "*.md")))
    return ["README.md"] + [os.path.relpath(d, source) for d in docs]


def snippets(source):
    """(page, language, code, line) of every fenced block of every page."""
    for page in pages(source):
        with open(os.path.join(source, page)) as f:
            text = f.read()
        for match in BLOCK.finditer(text):
            line = text.count("\n", 0, match.start()) + 1
            yield page, match.group(1), match.group(2), line


def as_translation_unit(code):
    if re.search(r"^namespace \w+", code, re.M):
        return code
    includes = [line for line in code.splitlines() if line.startswith("#include")]
    body = [line for line in code.splitlines() if not line.startswith("#include")]
    return "\n".join(includes) + "\nint main() {\n" + "\n".join(body) + "\n}\n"


def translation_unit(code, headers):
    """What compiles a C++ block; a header block is first written at its path under `headers`."""
    header = HEADER.match(code)
    if not header:
        return as_translation_unit(code)
    target = os.path.join(headers, header.group(1))
    os.makedirs(os.path.dirname(target), exist_ok=True)
    with open(target, "w") as f:
        f.write(code)
    return f'#include "{header.group(1)}"\n'


def compile_flags(build):
    with open(os.path.join(build, "compile_commands.json")) as f:
        for entry in json.load(f):
            if entry["file"].endswith("experiments/strategies/heuristic.cpp"):
                words = shlex.split(entry["command"])
                out, skip = [], False
                for w in words[1:]:
                    if skip:
                        skip = False
                    elif w in ("-o", "-c"):
                        skip = True
                    else:
                        out.append(w)
                return words[0], out
    raise SystemExit("readme_snippets: no compile command for heuristic.cpp in " + build)


def main():
    source, build = sys.argv[1], sys.argv[2]
    python = "--no-python" not in sys.argv
    compiler, flags = compile_flags(build)
    failures, counts = [], {"cpp": 0, "python": 0}
    with tempfile.TemporaryDirectory() as tmp:
        headers = os.path.join(tmp, "headers")
        for page, language, code, line in snippets(source):
            if language == "cpp":
                stem = page.replace("/", "_").replace(".", "_")
                path = os.path.join(tmp, f"{stem}_line_{line}.cpp")
                with open(path, "w") as f:
                    f.write(translation_unit(code, headers))
                done = subprocess.run(
                    [
                        compiler,
                        *flags,
                        "-I",
                        headers,
                        "-Werror",
                        "-Wno-unused-variable",
                        "-fsyntax-only",
                        path,
                    ],
                    capture_output=True,
                    text=True,
                )
            elif language == "python" and python:
                env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"))
                done = subprocess.run(
                    ["/usr/bin/python3", "-c", code],
                    cwd=source,
                    env=env,
                    capture_output=True,
                    text=True,
                )
            else:
                continue
            counts[language] += 1
            if done.returncode != 0:
                failures.append(f"{page}:{line} ({language}):\n{done.stderr[-3000:]}")
    print(
        f"readme_snippets: {counts['cpp']} C++ compiled, {counts['python']} Python run, "
        f"over {len(pages(source))} pages"
    )
    if failures:
        print("\n".join(failures), file=sys.stderr)
        sys.exit(1)
    if counts["cpp"] < 4 or (python and counts["python"] < 1):
        sys.exit(
            "readme_snippets: fewer snippets than the recipes of README.md and docs/; "
            "did the block syntax change?"
        )


if __name__ == "__main__":
    main()
