#!/usr/bin/python3
"""Plots search time against the number of objects for both strategies from the JSON that
`physics_mapper_benchmark --json FILE` writes (docs/performance.md).

Usage: plot_benchmark.py BENCHMARK.json OUTPUT.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(source, target):
    with open(source) as f:
        cases = json.load(f)["cases"]
    tabletops = [c for c in cases if c["scene"].startswith("tabletop")]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for strategy, style in (("paper", "o--"), ("fast", "s-")):
        for m, colour in ((5, "tab:blue"), (10, "tab:orange")):
            rows = sorted((c for c in tabletops if c["strategy"] == strategy and c["hypotheses"] == m),
                          key=lambda c: c["objects"])
            if not rows:
                continue
            xs = [c["objects"] for c in rows]
            ys = [c["median_ms"] / 1000.0 for c in rows]
            ax.plot(xs, ys, style, color=colour, label="%s, M = %d" % (strategy, m))
            for c in rows:
                if not c["finished"]:
                    ax.annotate("budget", (c["objects"], c["median_ms"] / 1000.0), fontsize=7,
                                textcoords="offset points", xytext=(3, 3))
    ax.set_xlabel("objects N (random tabletop, T = 0: exhaustive)")
    ax.set_ylabel("search time (s), median")
    ax.set_yscale("log")
    ax.set_title("paper (Algorithm 1 as written) vs fast, one core")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(target, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
