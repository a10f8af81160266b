"""Helpers shared by the figure scripts of this folder for reading mesoshock run files."""

import numpy as np


def names(attr):
    """A name list attribute: an array of strings, or (older files) one comma-joined string."""
    def text(x):
        return x.decode() if isinstance(x, (bytes, np.bytes_)) else str(x)
    if isinstance(attr, (bytes, np.bytes_, str)):
        return text(attr).split(",")
    return [text(x) for x in np.asarray(attr).ravel()]


def surface_points(f):
    """Centres (x, y) of the chondrule cells at t = 0 that border a non-chondrule cell."""
    solid = f["fields/000000/vfrac_chondrule"][()] > 0.5  # (ny, nx)
    inner = solid.copy()
    inner[:, 1:] &= solid[:, :-1]
    inner[:, :-1] &= solid[:, 1:]
    inner &= np.roll(solid, 1, axis=0) & np.roll(solid, -1, axis=0)  # periodic along y
    j, i = np.nonzero(solid & ~inner)
    return f["grid/x_cells"][()][i], f["grid/y_cells"][()][j]


def nearest_surface(x, y, sx, sy, width, radius):
    """Distance (in `radius`) of each point (x, y) from the nearest surface point
    (sx, sy), periodic along y with period `width`, and whether that point lies
    behind it (smaller x: the lee side of a chondrule for a shock along +x)."""
    dist, lee = np.empty(x.size), np.empty(x.size, dtype=bool)
    for s in range(0, x.size, 2048):  # in chunks: points × surface cells at once
        dx = sx[None, :] - x[s:s + 2048, None]
        dy = sy[None, :] - y[s:s + 2048, None]
        dy -= width * np.round(dy / width)
        d2 = dx * dx + dy * dy
        k = np.argmin(d2, axis=1)
        dist[s:s + 2048] = np.sqrt(d2[np.arange(k.size), k]) / radius
        lee[s:s + 2048] = dx[np.arange(k.size), k] < 0.0
    return dist, lee


def matrix_of_plate(t, plate):
    """Mask of the matrix tracers of `plate` in the group /tracers `t`; exits saying
    what the run has when it has no such plate or no matrix."""
    plates, materials = names(t.attrs["plate_names"]), names(t.attrs["material_names"])
    if plate not in plates or "matrix" not in materials:
        raise SystemExit(f"need a plate {plate!r} and a matrix; plates: {', '.join(plates)}; materials: {', '.join(materials)}")
    return (t["plate"][()] == plates.index(plate)) & (t["material"][()] == materials.index("matrix"))
