#!/usr/bin/env python3
"""A small Fig. 5 from Python, the way a researcher would start: run the paired experiment,
read the paired tests from its summary, and draw time and accuracy against knowledge.

    /usr/bin/python3 scripts/examples/fig5.py [TRIALS] [OUT.png]

after scripts/build. Without aspomdp on PYTHONPATH (an installed module), the one this tree
built (build/python) is used.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:
    import aspomdp  # noqa: E402
except ImportError:
    sys.path.insert(
        0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "python")
    )
    import aspomdp  # noqa: E402

trials = int(sys.argv[1]) if len(sys.argv) > 1 else 200
out = sys.argv[2] if len(sys.argv) > 2 else "fig5_python.png"

run = aspomdp.run("configs/fig5.json", trials=trials)
df = run.trials

# Time to tau+ (limit 1000) and accuracy at a 100-unit limit, per strategy and knowledge.
time = df[df.time_limit == 1000].groupby(["strategy", "knowledge"])["time"].mean().unstack(0)
accuracy = df[df.time_limit == 100].groupby(["strategy", "knowledge"])["accuracy"].mean().unstack(0)

# The paired test of each point, from summary.json's "pairs".
print(f"{trials} paired trials a point: ASP + POMDP against POMDP only, time to tau+")
for pair in run.summary["pairs"]:
    point = pair["point"]
    if pair["metric"] == "time" and point["time_limit"] == 1000:
        print(
            f"  knowledge {point['knowledge']:.1f}: {pair['a']} - {pair['b']} = "
            f"{pair['mean_diff']:+7.1f} "
            f"(95 % CI {pair['ci95'][0]:+.1f} to {pair['ci95'][1]:+.1f}), paired t p = "
            f"{pair['p_t']:.2g}"
        )

fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.5))
for strategy in time.columns:
    left.plot(time.index * 100, time[strategy], marker="o", label=strategy)
    right.plot(accuracy.index * 100, accuracy[strategy], marker="o", label=strategy)
left.set(xlabel="domain knowledge (%)", ylabel="mean time to τ+", title="Fig. 5: time")
right.set(
    xlabel="domain knowledge (%)",
    ylabel="mean accuracy at 100 units",
    title="Fig. 5: accuracy",
    ylim=(0, 1),
)
for ax in (left, right):
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
