#!/usr/bin/env python3
"""A seeded sweep with chargenav's Python package, plotted with matplotlib.

    /usr/bin/python3 examples/python/sweep.py [--quick] [--seed N] [--out sweep.png]

Every planner over seeded random maps per (size, obstacle density) (docs/sweep.md); the
figure shows, per planner, the mean path length relative to the shortest 8-connected path
and the mean number of expanded nodes against the density, with 95 % confidence intervals,
for the largest map size. --quick: the seconds-long sweep CI runs.
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import chargenav as cn  # noqa: E402

COLORS = {"traditional": "goldenrod", "improved": "tab:purple", "bezier": "tab:red", "dijkstra": "tab:green",
          "reference8": "tab:blue"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="sizes 10 and 20, densities 0.1 and 0.3, 3 maps")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="sweep.png")
    a = ap.parse_args()
    if a.quick:
        r = cn.sweep(quick=True, seed=a.seed, densities=[0.1, 0.2, 0.3], maps_per_cell=4)
    else:
        r = cn.sweep(sizes=[50], densities=[0.1, 0.2, 0.3, 0.4], maps_per_cell=20, seed=a.seed)
    size = max(s["size"] for s in r.summary)
    rows = [s for s in r.summary if s["size"] == size]
    print(f"{len(r.maps)} planner runs on {len({(m['size'], m['density'], m['map_index']) for m in r.maps})} maps, "
          f"{r.threads_used} threads, {r.wall_time_s:.2f} s")
    print(f"{'planner':12s} {'density':>7s} {'found':>6s} {'length ratio':>18s} {'expanded':>16s}")
    for s in rows:  # the columns of the CLI's sweep_summary.csv (docs/sweep.md)
        print(f"{s['planner']:12s} {s['density']:7.2f} {s['found_rate']:6.2f} "
              f"{s['length_ratio_mean']:8.3f} +- {s['length_ratio_mean'] - s['length_ratio_lo']:6.3f} "
              f"{s['expanded_mean']:8.1f} +- {s['expanded_mean'] - s['expanded_lo']:5.1f}")

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), dpi=110)
    for planner in dict.fromkeys(s["planner"] for s in rows):
        pr = [s for s in rows if s["planner"] == planner]
        d = [s["density"] for s in pr]
        for ax, key in zip(axes, ("length_ratio", "expanded")):
            mean = [s[key + "_mean"] for s in pr]
            err = [s[key + "_mean"] - s[key + "_lo"] if s[key + "_n"] > 1 else 0.0 for s in pr]
            # NB: bezier is the improved search plus smoothing: the same expansions (dashed on top).
            ax.errorbar(d, mean, yerr=err, marker="o", capsize=3, color=COLORS.get(planner), label=planner,
                        ls="--" if planner == "bezier" else "-")
            ax.set_xticks(d)
    axes[0].set_ylabel("path length / shortest 8-connected path")
    axes[1].set_ylabel("expanded nodes")
    for ax in axes:
        ax.set_xlabel("obstacle density")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"chargenav sweep: {size}x{size} random maps, seed {a.seed}, means with 95 % CI")
    fig.tight_layout()
    pathlib.Path(a.out).resolve().parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
