#!/usr/bin/env python3
"""Where matrix porosity survives: against time after the front and distance to the nearest chondrule.

Usage: python3 gap_porosity.py RUN.h5 [--plate sample] [-o OUT.png]

For every matrix tracer of one plate (default: sample), from its porosity history
(`tracers/history/porosity`): the time the front reached it (the first sample whose
porosity is 0.01 below the initial one), its porosity 0.5, 1 and 2 µs after that and
at the end, and the share of the plate's matrix volume that loses more than 0.01 of
porosity later than 1 µs after the front (in the reverberations). Then the final
porosity by the distance of the tracer's start from the nearest chondrule surface, in
mean chondrule radii, on the lee side (that surface point lies behind it: the shock met
the chondrule first) and the stoss side. All means are weighted by final tracer
volume, as `mesoshock analyze` weights its means. Prints both tables; draws the second beside the last snapshot's matrix
porosity field where the plate's matrix tracers are at its time (cells at least half
matrix; chondrules outlined at half fraction). Needs h5py, numpy and matplotlib.
"""

import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from runfile import matrix_of_plate, nearest_surface, surface_points  # noqa: E402  (beside this script)

BANDS = [0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0]
AFTER = [0.5e-6, 1.0e-6, 2.0e-6]


def wmean(v, w, m):
    m = m & np.isfinite(v)
    return np.average(v[m], weights=w[m]) if m.any() else np.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="mesoshock run file (.h5) of a planar-impact scene")
    ap.add_argument("--plate", default="sample")
    ap.add_argument("-o", "--output", default="gap_porosity.png")
    a = ap.parse_args()
    with h5py.File(a.run, "r") as f:
        t = f["tracers"]
        keep = matrix_of_plate(t, a.plate)
        history = t["history/porosity"][()][:, keep]  # (samples, tracers)
        times = t["history/time"][()]
        volume = t["volume"][()][keep]  # final tracer volume, as analyze weights its means
        x, y = t["x0"][()][keep], t["y0"][()][keep]
        radius = f.attrs["cell_size"] * f.attrs["cppr"]
        width = f.attrs["sample_width"]
        sx, sy = surface_points(f)
        last = f["fields"][sorted(f["fields"].keys())[-1]]
        field = np.where(last["vfrac_matrix"][()] >= 0.5, last["porosity_matrix"][()], np.nan)
        grain = last["vfrac_chondrule"][()]
        xc, yc = f["grid/x_cells"][()], f["grid/y_cells"][()]
        x_now = t["history/x"][()][-1][keep]
        span = (np.nanmin(x_now), np.nanmax(x_now))  # where the plate's matrix is now
        snap_time = last.attrs.get("time", np.nan)
    if sx.size == 0:
        raise SystemExit("no chondrule in this run")
    final = history[-1]
    start = history[0]
    hit = history < (start - 0.01)[None, :]
    reached = hit.any(axis=0)
    front = np.where(reached, times[np.argmax(hit, axis=0)], np.nan)
    everyone = np.ones(final.size, dtype=bool)
    print(f"{a.run}: {keep.sum()} {a.plate} matrix tracers, {reached.sum()} reached by the front; final porosity {wmean(final, volume, everyone):.4f}")
    print("porosity after the front:  " + "  ".join(f"{dt * 1e6:.1f} us" for dt in AFTER) + "   final")
    row = []
    for dt in AFTER:
        k = np.searchsorted(times, front + dt)
        ok = reached & (k < times.size)
        at = np.full(final.size, np.nan)
        at[ok] = history[k[ok], np.nonzero(ok)[0]]
        row.append(wmean(at, volume, ok))
    print("                           " + "  ".join(f"{v:6.4f}" for v in row) + f"   {wmean(final, volume, reached):6.4f}")
    k1 = np.searchsorted(times, front + 1e-6)
    ok = reached & (k1 < times.size)
    late = np.zeros(final.size, dtype=bool)
    late[ok] = history[k1[ok], np.nonzero(ok)[0]] - final[ok] > 0.01
    print(f"matrix volume losing more than 0.01 of porosity later than 1 us after the front: {np.sum(volume[late]) / np.sum(volume):.1%}")
    dist, lee = nearest_surface(x, y, sx, sy, width, radius)
    print("band (mean radii)   lee: n, final porosity   stoss: n, final porosity")
    rows = []
    for lo, hi in zip(BANDS[:-1], BANDS[1:]):
        r = [lo, hi]
        for side in (lee, ~lee):
            m = side & (dist >= lo) & (dist < hi)
            r += [int(m.sum()), wmean(final, volume, m)]
        rows.append(r)
        print(f"[{lo:4.2f}, {hi:4.2f})        {r[2]:6d} {r[3]:7.4f}             {r[4]:6d} {r[5]:7.4f}")
    fig, (ax_map, ax) = plt.subplots(1, 2, figsize=(12, 4.5), layout="constrained", width_ratios=[1.2, 1])
    cols = (xc >= span[0]) & (xc <= span[1])
    extent = [xc[cols][0] * 1e3, xc[cols][-1] * 1e3, yc[0] * 1e3, yc[-1] * 1e3]
    top = max(0.1, float(np.nanpercentile(field[:, cols], 99))) if np.isfinite(field[:, cols]).any() else 0.1
    im = ax_map.imshow(field[:, cols], origin="lower", extent=extent, vmin=0.0, vmax=top, cmap="viridis", aspect="equal", interpolation="nearest")
    ax_map.contour(xc[cols] * 1e3, yc * 1e3, grain[:, cols], levels=[0.5], colors="white", linewidths=0.6)
    ax_map.set_xlabel("x (mm)")
    ax_map.set_ylabel("y (mm)")
    ax_map.set_title(f"matrix porosity, {a.plate}, t = {snap_time * 1e6:.2f} µs", fontsize=11)
    fig.colorbar(im, ax=ax_map, label="porosity", shrink=0.8)
    mid = [0.5 * (r[0] + r[1]) for r in rows]
    ax.plot(mid, [r[3] for r in rows], "o-", label="lee side (chondrule behind)")
    ax.plot(mid, [r[5] for r in rows], "s-", label="stoss side (chondrule ahead)")
    ax.set_xlabel("distance from the nearest chondrule surface (mean radii)")
    ax.set_ylabel("final matrix porosity")
    ax.set_ylim(bottom=0.0)
    ax.set_title(f"Final matrix porosity across the gaps, {a.plate} tracers", fontsize=11)
    ax.legend()
    fig.savefig(a.output, dpi=150)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
