#!/usr/bin/python3
"""results/figures/scaling.png from scripts/bench's JSON: per-scene time and memory against
the map's size (BM_ScenePerMapSize), grounding and query time against the KB's size
(BM_KbGround, BM_KbQuery), each with the exponent of a least-squares power law through its
points. Usage: scripts/plot_scaling.py [RESULTS_DIR] (default results)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def medians(path, prefix):
    rows = {}
    for b in json.load(open(path))["benchmarks"]:
        name = b["run_name"]
        if b.get("aggregate_name", "median") != "median" or not name.startswith(prefix + "/"):
            continue
        rows[int(name.split("/")[1])] = b
    return [rows[k] for k in sorted(rows)]


def fit(ax, x, y, label, style):
    x, y = np.asarray(x, float), np.asarray(y, float)
    slope, intercept = np.polyfit(np.log(x), np.log(y), 1)
    ax.loglog(x, y, style, label=f"{label}: exponent {slope:.2f}")
    ax.loglog(x, np.exp(intercept) * x**slope, ":", color=ax.lines[-1].get_color())
    return slope


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "results"
    bench = os.path.join(out, "bench")
    scene = medians(os.path.join(bench, "bench_search.json"), "BM_ScenePerMapSize")
    ground = medians(os.path.join(bench, "bench_kb.json"), "BM_KbGround")
    query = medians(os.path.join(bench, "bench_kb.json"), "BM_KbQuery")
    if not (scene and ground and query):
        print("plot: no scaling benchmarks in", bench, "(run scripts/bench without a filter)")
        return
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    cells = [b["cells"] for b in scene]
    ax = axes[0]
    fit(ax, cells, [b["real_time"] * UNIT[b["time_unit"]] * 1e6 for b in scene], "one scene", "o-")
    ax.loglog(
        cells,
        [
            scene[0]["real_time"] * UNIT[scene[0]["time_unit"]] * 1e6 * (c / cells[0]) ** 0.5
            for c in cells
        ],
        "--",
        color="grey",
        label="∝ √N (the target's bound)",
    )
    ax.set(
        xlabel="map cells N (5 x 5 rooms in a square block)",
        ylabel="µs per scene",
        title="search: decide, observe, check τ+",
    )
    ax.legend(fontsize=8)
    ax = axes[1]
    fit(ax, cells, [b["map_and_belief_bytes"] / 1e6 for b in scene], "map + belief", "s-")
    ax.set(xlabel="map cells N", ylabel="MB", title="memory (glibc allocated bytes)")
    ax.legend(fontsize=8)
    ax = axes[2]
    objects = [b["objects"] for b in ground]
    fit(
        ax,
        objects,
        [b["real_time"] * UNIT[b["time_unit"]] * 1e3 for b in ground],
        "grounding",
        "o-",
    )
    fit(
        ax, objects, [b["real_time"] * UNIT[b["time_unit"]] * 1e3 for b in query], "one query", "s-"
    )
    ax.set(
        xlabel="KB objects (4 rooms, 10 classes)", ylabel="ms", title="clingo, multi-shot, one step"
    )
    ax.legend(fontsize=8)
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    fig.suptitle("Scaling (scripts/bench medians; exponents of least-squares power laws)")
    fig.tight_layout()
    path = os.path.join(out, "figures", "scaling.png")
    fig.savefig(path, dpi=110)
    print("plot: wrote", path)


if __name__ == "__main__":
    main()
