#!/usr/bin/env python3
"""Histograms of the tracers' peak pressure, one per material, in GPa.

Usage: python3 peak_pressure_histograms.py RUN.h5 [--plate sample] [--bins 40] [-o OUT.png]

The tracers of one plate (default: sample; --plate all for every tracer) are
binned over the 0.5-99.5 percentiles of their peak pressures, so that a few
outliers do not set the range; the title says how many fall outside. Each
material's bars are its share of the material's final tracer volume (as in
`mesoshock analyze --plots`).
Needs h5py, numpy and matplotlib.
"""

import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from runfile import names  # noqa: E402  (beside this script)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="mesoshock run file (.h5)")
    ap.add_argument("--plate", default="sample", help="plate whose tracers to use, or 'all' (default: sample)")
    ap.add_argument("--bins", type=int, default=40)
    ap.add_argument("-o", "--output", default="peak_pressure_histograms.png")
    a = ap.parse_args()
    with h5py.File(a.run, "r") as f:
        t = f["tracers"]
        materials = names(t.attrs["material_names"])
        plates = names(t.attrs["plate_names"])
        peak = t["peak/pressure"][()] * 1e-9  # GPa
        material = t["material"][()]
        plate = t["plate"][()]
        volume = t["volume"][()]  # final tracer volume, as analyze --plots weights its histograms
    keep = np.isfinite(peak)
    if a.plate != "all":
        if a.plate not in plates:
            raise SystemExit(f"no plate {a.plate!r} in this run; plates: {', '.join(plates)}")
        keep &= plate == plates.index(a.plate)
    if not keep.any():
        raise SystemExit("no tracers with a finite peak pressure in that selection")
    lo, hi = np.percentile(peak[keep], [0.5, 99.5])
    if hi <= lo:
        lo, hi = lo - 0.5, hi + 0.5
    outside = int(np.count_nonzero(keep & ((peak < lo) | (peak > hi))))
    edges = np.linspace(lo, hi, a.bins + 1)
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    for m, name in enumerate(materials):
        sel = keep & (material == m)
        if not sel.any():
            continue
        weights = volume[sel] / volume[sel].sum()
        ax.hist(peak[sel], bins=edges, weights=weights, histtype="stepfilled", alpha=0.5, label=f"{name} ({np.count_nonzero(sel)} tracers)")
    ax.set_xlabel("peak pressure (GPa)")
    ax.set_ylabel("share of final volume")
    where = "all tracers" if a.plate == "all" else f"{a.plate} tracers"
    ax.set_title(f"Peak pressure, {where}\n{outside} of {np.count_nonzero(keep)} outside the 0.5–99.5 percentiles not shown", fontsize=11)
    ax.legend()
    fig.savefig(a.output, dpi=150)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
