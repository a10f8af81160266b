#!/usr/bin/env python3
"""How much of the matrix peak pressure is the whole slab's swing, and how much is local.

Usage: python3 slab_ringing.py RUN.h5 [--plate sample] [--window 1.5e-6 4.5e-6] [-o OUT.png]

Two measurements on a planar-impact run whose snapshots are dense in time (e.g.
`--set output.interval=1e-7`):

* the compacted slab: in each snapshot, the columns (cell pressure averaged over y)
  between the two compaction fronts (from 0.5 mm behind the flyer's front to 0.5 mm
  behind the target's; a front is where the column mean falls below 0.5 GPa); the mean
  over those columns against time, and its standard deviation over the snapshots in
  the time window, which measures how strongly the slab swings as a whole;
* the matrix tracers of one plate: each tracer's recorded peak pressure, against the
  column mean at its position (from its history) and at its time of peak (linear
  between snapshots). The column mean there is the part of the peak that the whole
  width of the sample shares; the excess over it is local.

Prints both and draws the slab mean against time. Needs h5py, numpy and matplotlib.
"""

import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from runfile import names  # noqa: E402  (beside this script)

FRONT = 0.5e9  # Pa: a column below this is outside the shocked slab
MARGIN = 0.5e-3  # m kept clear of each front


def column_means(f):
    """Snapshot times (s) and the column means of the cell pressure, (snapshots, nx)."""
    keys = sorted(f["fields"].keys())
    times = np.array([float(f["fields"][k].attrs["time"]) for k in keys])
    cols = np.array([np.nanmean(f["fields"][k]["pressure"][()], axis=0) for k in keys])
    return times, cols


def slab_mean(x, col):
    """Mean column pressure between the two fronts, or NaN without a slab."""
    hot = np.nonzero(col > FRONT)[0]
    if hot.size < 3:
        return np.nan
    inside = (x > x[hot[0]] + MARGIN) & (x < x[hot[-1]] - MARGIN)
    return col[inside].mean() if inside.sum() >= 3 else np.nan


def peak_decomposition(f, x, times, cols, plate):
    """Per matrix tracer of `plate`: peak, and the column mean where and when it peaked."""
    t = f["tracers"]
    plates, materials = names(t.attrs["plate_names"]), names(t.attrs["material_names"])
    if plate not in plates or "matrix" not in materials or "history" not in t:
        return None
    peak = t["peak/pressure"][()]
    keep = (t["plate"][()] == plates.index(plate)) & (t["material"][()] == materials.index("matrix")) & np.isfinite(peak)
    idx = np.nonzero(keep)[0]
    if idx.size == 0 or times.size < 2:
        return None
    t_peak = t["peak/time_of_peak_pressure"][()][idx]
    hist_t, hist_x = t["history/time"][()], t["history/x"][()][:, idx]
    x_peak = np.array([np.interp(tp, hist_t, hist_x[:, n]) for n, tp in enumerate(t_peak)])
    c = np.clip(np.searchsorted(x, x_peak) - 1, 0, x.size - 1)
    s = np.clip(np.searchsorted(times, t_peak) - 1, 0, times.size - 2)
    w = np.clip((t_peak - times[s]) / (times[s + 1] - times[s]), 0.0, 1.0)
    shared = (1.0 - w) * cols[s, c] + w * cols[s + 1, c]
    return peak[idx], shared, t["volume"][()][idx]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="mesoshock run file (.h5) of a planar-impact scene")
    ap.add_argument("--plate", default="sample")
    ap.add_argument("--window", type=float, nargs=2, default=[1.5e-6, 4.5e-6], metavar=("T0", "T1"),
                    help="time window (s) for the slab's statistics (default: 1.5e-6 4.5e-6, the short plates)")
    ap.add_argument("-o", "--output", default="slab_ringing.png")
    a = ap.parse_args()
    with h5py.File(a.run, "r") as f:
        x = f["grid/x_cells"][()]
        times, cols = column_means(f)
        slab = np.array([slab_mean(x, c) for c in cols])
        parts = peak_decomposition(f, x, times, cols, a.plate)
    inside = (times >= a.window[0]) & (times <= a.window[1]) & np.isfinite(slab)
    if inside.any():
        s = slab[inside] * 1e-9
        print(f"{a.run}: slab mean pressure over {a.window[0] * 1e6:.2f}-{a.window[1] * 1e6:.2f} us: "
              f"{s.mean():.2f} GPa, sd over time {s.std():.2f} GPa, least {s.min():.2f}, largest {s.max():.2f} ({s.size} snapshots)")
    else:
        print(f"{a.run}: no snapshot with a compacted slab in the window")
    if parts is not None:
        peak, shared, volume = parts
        ok = np.isfinite(shared) & np.isfinite(volume)
        mean = lambda v: np.average(v[ok], weights=volume[ok]) * 1e-9  # noqa: E731  (final tracer volume, as analyze)
        print(f"{a.plate} matrix tracers: {ok.sum()}, mean peak {mean(peak):.2f} GPa = "
              f"column mean at the peak {mean(shared):.2f} + local excess {mean(peak - shared):.2f} GPa (weighted by final tracer volume)")
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    ax.plot(times * 1e6, slab * 1e-9, "o-", ms=3)
    ax.axvspan(a.window[0] * 1e6, a.window[1] * 1e6, color="0.9", zorder=0, label="window of the statistics")
    ax.set_xlabel("t (µs)")
    ax.set_ylabel("mean pressure of the compacted slab (GPa)")
    ax.set_title("The compacted slab between the two compaction fronts", fontsize=11)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.savefig(a.output, dpi=150)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
