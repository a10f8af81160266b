#!/usr/bin/env python3
"""Matrix peak pressure against the distance to the nearest chondrule, lee and stoss side.

Usage: python3 gap_peaks.py RUN.h5 [--plate sample] [-o OUT.png]

For every matrix tracer of one plate (default: sample): the distance of its start
point from the nearest chondrule surface (the boundary cells of the t = 0 chondrule
fraction, periodic along y), in mean chondrule radii, and the side: "lee" when that
surface point lies behind the tracer (smaller x: the shock met the chondrule
first), "stoss" when it lies ahead (the matrix is driven against that face). Prints
the mean peak pressure per distance band and side, weighted by final tracer volume
(the weighting of `mesoshock analyze`'s P_mp), and draws it.
Needs h5py, numpy and matplotlib.
"""

import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from runfile import matrix_of_plate, nearest_surface, surface_points  # noqa: E402  (beside this script)

BANDS = [0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="mesoshock run file (.h5) of a planar-impact scene")
    ap.add_argument("--plate", default="sample")
    ap.add_argument("-o", "--output", default="gap_peaks.png")
    a = ap.parse_args()
    with h5py.File(a.run, "r") as f:
        t = f["tracers"]
        keep = matrix_of_plate(t, a.plate)
        peak = t["peak/pressure"][()][keep] * 1e-9
        volume = t["volume"][()][keep]  # final tracer volume, as analyze weights its means
        x, y = t["x0"][()][keep], t["y0"][()][keep]
        radius = f.attrs["cell_size"] * f.attrs["cppr"]
        width = f.attrs["sample_width"]
        sx, sy = surface_points(f)
    if sx.size == 0:
        raise SystemExit("no chondrule in this run")
    dist, lee = nearest_surface(x, y, sx, sy, width, radius)
    finite = np.isfinite(peak)
    print(f"{a.run}: {keep.sum()} {a.plate} matrix tracers, mean peak {np.average(peak[finite], weights=volume[finite]):.2f} GPa")
    print("band (mean radii)   lee: n, mean peak (GPa)   stoss: n, mean peak (GPa)")
    rows = []
    for lo, hi in zip(BANDS[:-1], BANDS[1:]):
        row = [lo, hi]
        for side in (lee, ~lee):
            m = finite & side & (dist >= lo) & (dist < hi)
            row += [int(m.sum()), np.average(peak[m], weights=volume[m]) if m.any() else np.nan]
        rows.append(row)
        print(f"[{lo:4.2f}, {hi:4.2f})        {row[2]:6d} {row[3]:6.2f}             {row[4]:6d} {row[5]:6.2f}")
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    mid = [0.5 * (r[0] + r[1]) for r in rows]
    ax.plot(mid, [r[3] for r in rows], "o-", label="lee side (chondrule behind)")
    ax.plot(mid, [r[5] for r in rows], "s-", label="stoss side (chondrule ahead)")
    ax.set_xlabel("distance from the nearest chondrule surface (mean radii)")
    ax.set_ylabel("mean peak pressure (GPa)")
    ax.set_title(f"Matrix peak pressure across the gaps, {a.plate} tracers", fontsize=11)
    ax.legend()
    fig.savefig(a.output, dpi=150)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
