"""The RESULTS_DIR argument that scripts/claims and scripts/plot take, read the same way: at most
one, -h / --help prints the caller's doc, the default is the repository's results/, and a
missing path or a file is refused with one line on stderr and exit 2."""
import os
import sys

from script_io import failing

REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def results_dir(name, doc):
    """The folder named on the command line (relative to where the script was called), or None
    after printing `doc` for --help."""
    fail = failing(name)
    if len(sys.argv) > 2:
        fail(f"give at most one RESULTS_DIR (usage: scripts/{name} [RESULTS_DIR])")
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(doc)
        return None
    results = sys.argv[1] if len(sys.argv) > 1 else os.path.join(REPOSITORY, "results")
    if not os.path.exists(results):
        fail(f"{results}: no such folder")
    if not os.path.isdir(results):
        fail(f"{results}: not a folder")
    return results
