#!/usr/bin/python3
"""How well the camera world lets any robot tell a target's cell: for target positions on a fine
grid over one room, the set of viewpoints (cell centres of the room) whose disc of radius r
covers the position is all that looks can reveal. Positions sharing that set cannot be told
apart, so the best any robot can do from looks alone is the most common cell among them.

Usage: scripts/camera_ambiguity.py [--radius R] [--room W H] [--grid N]
Prints the share of positions whose best cell holds at most tau+ = 0.8 of their set's mass (a
claim at tau+ is then impossible) and the exact-cell share of the best guess, with a perfect
sensor and a uniform prior over the room.
"""
import argparse
import collections


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--radius", type=float, default=1.0)
    parser.add_argument("--room", type=int, nargs=2, default=[5, 5], metavar=("W", "H"))
    parser.add_argument("--grid", type=int, default=100, help="positions per cell side")
    parser.add_argument("--tau-plus", type=float, default=0.8)
    a = parser.parse_args()
    w, h, n, r2 = a.room[0], a.room[1], a.grid, a.radius**2
    cells = [(x, y) for x in range(w) for y in range(h)]
    seen_from = collections.defaultdict(collections.Counter)
    for cx, cy in cells:
        for i in range(n):
            for j in range(n):
                px, py = cx + (i + 0.5) / n, cy + (j + 0.5) / n
                key = frozenset(
                    v for v in cells if (px - v[0] - 0.5) ** 2 + (py - v[1] - 0.5) ** 2 <= r2
                )
                seen_from[key][(cx, cy)] += 1
    total = len(cells) * n * n
    unclaimable = sum(
        sum(c.values())
        for c in seen_from.values()
        if max(c.values()) <= a.tau_plus * sum(c.values())
    )
    best = sum(max(c.values()) for c in seen_from.values())
    print(
        f"radius {a.radius:g}, {w} x {h} room: {100 * unclaimable / total:.1f} % of positions can "
        "never be claimed at "
        f"tau+ {a.tau_plus:g}; the best guess is the exact cell for {100 * best / total:.1f} %"
    )


if __name__ == "__main__":
    main()
