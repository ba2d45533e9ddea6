#!/usr/bin/env python3
"""Plan on a ROS map with chargenav's Python package and draw the path over the map.

    /usr/bin/python3 examples/python/plan_ros_map.py [MAP.yaml] [--start X,Y] [--goal X,Y]
        [--robot-radius-m R] [--out plan_ros_map.png]

The improved A* (SPEC Eq. 3-8) for a disc robot of radius R on the map's configuration
space, then the segmented Bezier smoother; the figure shows the map in metres (row 0 at
the bottom, as the map's world frame), the cells the robot's centre may not enter
(closer than R to an obstacle: from the distance field, without a copy), the grid path,
the smoothed path, start and goal. Default map: the repository's
data/third_party/ros/depot.yaml (Nav2's depot, data/third_party/README.md).
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import chargenav as cn  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def xy(text):
    x, y = (float(v) for v in text.split(","))
    return x, y


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map", nargs="?", default=str(ROOT / "data" / "third_party" / "ros" / "depot.yaml"))
    ap.add_argument("--start", type=xy, default=(2.0, 2.0), help="start X,Y (m)")
    ap.add_argument("--goal", type=xy, default=(28.0, 13.0), help="goal X,Y (m)")
    ap.add_argument("--robot-radius-m", type=float, default=0.35, help="robot disc radius (m), as chargenav plan's flag")
    ap.add_argument("--out", default="plan_ros_map.png", help="PNG to write")
    a = ap.parse_args()

    m = cn.load_map(a.map)
    try:
        r = cn.plan(m, a.start, a.goal, robot_radius_m=a.robot_radius_m, smooth="bezier")
    except cn.NoPathError as e:
        print(f"{a.map}: {e}", file=sys.stderr)
        return 3
    print(m)
    print(f"grid path: {len(r.grid_path)} cells, {r.smoothing['input_length_m']:.2f} m, {r.expanded} expanded")
    print(f"smoothed:  {r.smoothing['status']}, {r.length_m:.2f} m, max curvature "
          f"{r.smoothing['max_curvature']:.3f} 1/m, min clearance {r.min_clearance_m:.3f} m beyond R")

    occ = m.to_numpy()  # (rows, cols), row 0 at the bottom
    clearance = cn.distance_field(m).values  # a view of the library's field (no copy)
    no_go = (clearance < a.robot_radius_m) & ~occ
    fig, ax = plt.subplots(figsize=(11, 5.2), dpi=110)
    # NB: origin='lower' puts array row 0 at the bottom, extent gives the axes in metres.
    ax.imshow(np.where(occ, 0.0, 1.0), cmap="gray", vmin=0, vmax=1, origin="lower", extent=m.extent,
              interpolation="nearest")
    ax.imshow(np.ma.masked_where(~no_go, no_go), cmap="Oranges", vmin=0, vmax=2, alpha=0.45, origin="lower",
              extent=m.extent, interpolation="nearest")
    ax.plot(r.grid_path[:, 0], r.grid_path[:, 1], color="tab:purple", lw=1.2, ls="--", label="improved A* (grid path)")
    ax.plot(r.path[:, 0], r.path[:, 1], color="tab:red", lw=2.0, label="Bezier smoothed")
    ax.plot(*a.start, marker="^", ms=11, color="tab:green", mec="black", ls="none", label="start")
    ax.plot(*a.goal, marker="o", ms=11, color="tab:blue", mec="black", ls="none", label="goal")
    ax.plot([], [], color="tab:orange", alpha=0.6, lw=8, label=f"closer than R = {a.robot_radius_m} m")
    # The mapped area (the map's unknown margin is cut off), with a margin.
    free = np.argwhere(~occ)
    lo, hi = free.min(axis=0), free.max(axis=0)
    res, (ox, oy) = m.resolution, m.origin
    pad = 1.0
    ax.set_xlim(ox + lo[1] * res - pad, ox + (hi[1] + 1) * res + pad)
    ax.set_ylim(oy + lo[0] * res - pad, oy + (hi[0] + 1) * res + pad)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{pathlib.Path(a.map).name}: improved A* + Bezier, {r.length_m:.1f} m, R {a.robot_radius_m} m")
    ax.set_aspect("equal")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
    fig.tight_layout()
    out = pathlib.Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
