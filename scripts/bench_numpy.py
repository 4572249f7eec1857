#!/usr/bin/python3
"""numpy references for scripts/bench, on the benchmarks' own maps and beliefs.

  eq6_update/N   the dense Eq. (6) update a vectorised implementation would do: multiply the
                 belief by the scene's likelihood for every cell, then normalise (O(N));
                 ours touches only the field of view (BM_BeliefUpdate/N), so the two do
                 different work: this is what vectorising the textbook update costs.
  eq6_local/N    the like-for-like pair of BM_BeliefUpdate/N: the same local update in numpy,
                 unnormalised weights with a running total, only the 9 cells of the field of
                 view rescaled (Eq. 6's normalisation is the total, as in ours).
  gain_scan/N    the information gain of every viewpoint at once, vectorised: ring masses by
                 shifted slices of each 5 x 5 room (the field of view clipped to the room), the
                 mutual-information form of the gain, value = gain / (walk + scene time), argmax
                 (BM_ActionSelection/N; the walking distances are given, not timed).

Maps: rooms of 5 x 5 cells in a row, N = 100, 10^4 (and 10^6 as one 1000 x 1000 room for
the update), beliefs as in experiments/bench/bench_search.cpp. Prints and writes JSON with the
median seconds per call over repetitions.
"""
import json
import sys
import timeit

import numpy as np

SENSOR = dict(tp=0.9, fp=0.05, edge=0.6, diagonal=0.35)


def median_seconds(fn, repeat=9):
    number, elapsed = 1, 0.0
    while True:  # enough calls per repetition for ~20 ms
        elapsed = timeit.timeit(fn, number=number)
        if elapsed > 0.02:
            break
        number *= 2
    runs = timeit.repeat(fn, number=number, repeat=repeat)
    return float(np.median(runs)) / number


def eq6_update(n):
    belief = np.full(n, 1.0 / n)
    side = 1000 if n >= 10**6 else 5
    fov = np.array([0, 1, 2, side, side + 1, side + 2, 2 * side, 2 * side + 1, 2 * side + 2])
    vis = np.array([0.35, 0.6, 0.35, 0.6, 1.0, 0.6, 0.35, 0.6, 0.35])
    outside = 1 - SENSOR["fp"]
    likelihood = np.full(n, outside)

    def update():
        nonlocal belief
        likelihood[fov] = 1 - (SENSOR["fp"] + (SENSOR["tp"] - SENSOR["fp"]) * vis)
        belief = belief * likelihood
        belief /= belief.sum()
        likelihood[fov] = outside

    return median_seconds(update)


def eq6_local(n):
    weights = np.ones(n)
    total = float(n)
    side = 1000 if n >= 10**6 else 5
    fov = np.array([0, 1, 2, side, side + 1, side + 2, 2 * side, 2 * side + 1, 2 * side + 2])
    vis = np.array([0.35, 0.6, 0.35, 0.6, 1.0, 0.6, 0.35, 0.6, 0.35])
    # A "not seen" outcome: each cell of the view scales by its likelihood over the outside's,
    # the rest of the map (the common factor) is left alone.
    ratio = (1 - (SENSOR["fp"] + (SENSOR["tp"] - SENSOR["fp"]) * vis)) / (1 - SENSOR["fp"])

    def update():
        nonlocal total
        before = weights[fov]
        after = before * ratio
        weights[fov] = after
        total += float(after.sum() - before.sum())

    return median_seconds(update)


def h(p):
    p = np.clip(p, 0.0, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return -np.nan_to_num(p * np.log(p)) - np.nan_to_num((1 - p) * np.log1p(-p))


def gain_scan(n):
    rooms = n // 25
    cells = np.arange(n)
    belief = (1.0 + cells % 7).reshape(rooms, 5, 5)  # rooms numbered row by row, as GridMap
    belief = belief / belief.sum()
    # Walking distances from cell 0 along the row (given: BFS done once, not timed).
    y, x = np.divmod(np.arange(25), 5)
    room = np.arange(rooms)[:, None]
    gx, gy = (x[None, :] + 5 * room), np.broadcast_to(y, (rooms, 25))
    # In room 0 the Manhattan distance; beyond, 6 cells to its door at (4, 2), then east along
    # y = 2 through the doors, then to the row: gx + 2 + |gy - 2|.
    walk = np.where(room == 0, gx + gy, gx + 2 + np.abs(gy - 2)).reshape(rooms, 5, 5)
    tp, fp = SENSOR["tp"], SENSOR["fp"]
    present = [fp + (tp - fp) * v for v in (1.0, SENSOR["edge"], SENSOR["diagonal"])]
    entropy = [float(h(np.array(p))) for p in present]
    empty = float(h(np.array(fp)))

    def scan():
        p = np.pad(belief, ((0, 0), (1, 1), (1, 1)))
        centre = p[:, 1:-1, 1:-1]
        edge = p[:, :-2, 1:-1] + p[:, 2:, 1:-1] + p[:, 1:-1, :-2] + p[:, 1:-1, 2:]
        corner = p[:, :-2, :-2] + p[:, :-2, 2:] + p[:, 2:, :-2] + p[:, 2:, 2:]
        rest = np.maximum(0.0, 1.0 - (centre + edge + corner))
        p_present = centre * present[0] + edge * present[1] + corner * present[2] + rest * fp
        given = centre * entropy[0] + edge * entropy[1] + corner * entropy[2] + rest * empty
        value = (h(p_present) - given) / (walk + 1.0)
        return int(np.argmax(value))

    return median_seconds(scan)


def main():
    out = {"numpy": np.__version__, "python": sys.version.split()[0], "seconds": {}}
    for n in (100, 10**4, 10**6):
        out["seconds"][f"eq6_update/{n}"] = eq6_update(n)
        out["seconds"][f"eq6_local/{n}"] = eq6_local(n)
    for n in (100, 10**4):
        out["seconds"][f"gain_scan/{n}"] = gain_scan(n)
    for name, s in out["seconds"].items():
        print(f"numpy {name:18s} {s * 1e6:12.3f} us")
    if len(sys.argv) > 1:
        with open(sys.argv[1], "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
