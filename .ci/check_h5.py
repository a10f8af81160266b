#!/usr/bin/env python3
"""Check a finished mesoshock run file with h5py, an independent HDF5 reader
(the reference C library), so CI proves the files are standard HDF5.

Usage: python3 .ci/check_h5.py FILE.h5

Exits 0 and prints "h5py check passed: FILE (N snapshots, nx x ny)" when the
file is a complete run with a consistent layout; otherwise prints every problem
found and exits 1.
"""

import sys

try:
    import h5py
    import numpy as np
except ImportError as exc:  # pragma: no cover - environment problem
    print(f"check_h5.py needs h5py and numpy: {exc}", file=sys.stderr)
    sys.exit(1)


def text(value):
    """Attribute value as str (fixed-length strings arrive as bytes)."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def scalar(value):
    """Attribute value as a Python number (accepts 0-d or 1-element arrays)."""
    arr = np.asarray(value)
    if arr.size != 1:
        raise ValueError(f"expected a scalar, got shape {arr.shape}")
    return arr.reshape(()).item()


def names_list(value):
    """A name-list attribute as a list of str, or None if it is not an array of str."""
    if not isinstance(value, np.ndarray) or value.ndim != 1:
        return None
    names = list(value)
    return names if all(isinstance(v, str) and v for v in names) else None


# Root attributes of a planar-impact run, all numbers (SI) unless listed below.
IMPACT_NUMBERS = ("impact_velocity", "cppr", "cell_size", "sample_width",
                  "matrix_abundance_requested", "matrix_abundance_achieved", "matrix_porosity",
                  "bulk_porosity", "chondrule_count", "shock_speed", "release_speed", "end_time",
                  "end_time_auto", "seed")


def check_impact(f, x_nodes, fail):
    """The derived scene facts of a planar-impact run file (see run::impact_attrs)."""
    root = f.attrs
    missing = [a for a in IMPACT_NUMBERS + ("matrix_material", "chondrule_material", "plates")
               if a not in root]
    for a in missing:
        fail(f"planar-impact run: root attr {a!r} missing")
    if missing:
        return
    v = {a: scalar(root[a]) for a in IMPACT_NUMBERS}
    for a in ("impact_velocity", "cppr", "cell_size", "sample_width", "shock_speed",
              "release_speed", "end_time"):
        if not v[a] > 0:
            fail(f"root attr {a} = {v[a]}, expected > 0")
    for a in ("matrix_abundance_requested", "matrix_abundance_achieved", "matrix_porosity",
              "bulk_porosity"):
        if not 0 <= v[a] <= 1:
            fail(f"root attr {a} = {v[a]}, expected a fraction")
    if abs(v["matrix_abundance_achieved"] - v["matrix_abundance_requested"]) > 0.05:
        fail(f"achieved A_mi {v['matrix_abundance_achieved']} far from the requested "
             f"{v['matrix_abundance_requested']}")
    if not np.isclose(v["bulk_porosity"], v["matrix_abundance_achieved"] * v["matrix_porosity"]):
        fail(f"bulk_porosity {v['bulk_porosity']} is not A_mi * phi_mi")
    if not np.isclose(v["cell_size"], x_nodes[1] - x_nodes[0], rtol=1e-9):
        fail(f"root attr cell_size {v['cell_size']} differs from the grid's {x_nodes[1] - x_nodes[0]}")
    for a in ("matrix_material", "chondrule_material"):
        if not isinstance(root[a], str) or not root[a]:
            fail(f"root attr {a} = {root[a]!r}, expected a non-empty str")
    plates = names_list(root["plates"])
    if plates is None:
        fail(f"root attr plates = {root['plates']!r}, expected an array of str")
        return
    edges = []
    for p in plates:
        key = f"plate_x_{p}"
        if key not in root:
            fail(f"root attr {key!r} missing")
            continue
        x = np.asarray(root[key], dtype=float)
        if x.shape != (2,) or not x[0] < x[1]:
            fail(f"root attr {key} = {x}, expected [x_lo, x_hi] with x_lo < x_hi")
        edges.append(x)
    for a, b in zip(edges, edges[1:]):
        if a[1] != b[0]:
            fail(f"plates do not abut: {a} then {b}")


def check(path):
    problems = []

    def fail(msg):
        problems.append(msg)

    with h5py.File(path, "r") as f:
        root = f.attrs

        # Root attributes.
        if "complete" not in root:
            fail("root attr 'complete' missing")
        elif scalar(root["complete"]) != 1:
            reason = text(root["incomplete_reason"]) if "incomplete_reason" in root else "none given"
            fail(f"root attr complete = {scalar(root['complete'])} (incomplete_reason: {reason})")
        if "cycles" not in root:
            fail("root attr 'cycles' missing")
        elif not scalar(root["cycles"]) > 0:
            fail(f"root attr cycles = {scalar(root['cycles'])}, expected > 0")
        for name in ("wall_seconds", "cell_updates_per_second", "config", "units",
                     "mesoshock_version"):
            if name not in root:
                fail(f"root attr '{name}' missing")
        if "config" in root and not text(root["config"]).strip():
            fail("root attr 'config' is empty")
        planar_impact = "config" in root and any(
            line.strip() == "[impact]" for line in text(root["config"]).splitlines())

        # Grid.
        missing = [n for n in ("grid/x_nodes", "grid/y_nodes", "grid/x_cells", "grid/y_cells")
                   if n not in f]
        for name in missing:
            fail(f"dataset /{name} missing")
        if missing:
            return problems, 0, 0, 0
        x_nodes = f["grid/x_nodes"][()]
        y_nodes = f["grid/y_nodes"][()]
        if x_nodes.ndim != 1 or y_nodes.ndim != 1:
            fail("grid node arrays are not 1-D")
            return problems, 0, 0, 0
        for name, nodes in (("x_nodes", x_nodes), ("y_nodes", y_nodes)):
            if nodes.size < 2 or not np.all(np.diff(nodes) > 0):
                fail(f"/grid/{name} is not strictly increasing with >= 2 entries")

        # Fields: nx, ny are derived from the first cell-centred dataset, then
        # every field is checked against them by its centring attribute.
        if "fields" not in f:
            fail("group /fields missing")
            return problems, 0, 0, 0
        snaps = sorted(f["fields"].keys())
        if not snaps:
            fail("no snapshots in /fields")
        groups = []
        for snap in snaps:
            g = f["fields"][snap]
            if isinstance(g, h5py.Group):
                groups.append((f"/fields/{snap}", g))
            else:
                fail(f"/fields/{snap} is not a group")
        nx = ny = None
        for _, g in groups:
            for ds in g.values():
                if (isinstance(ds, h5py.Dataset) and ds.ndim == 2
                        and text(ds.attrs.get("centring", "")) == "cell"):
                    ny, nx = ds.shape
                    break
            if nx is not None:
                break
        if nx is None:
            fail("no cell-centred 2-D field found to derive nx, ny from")
            return problems, len(snaps), 0, 0
        if x_nodes.size != nx + 1:
            fail(f"/grid/x_nodes has {x_nodes.size} entries, expected nx+1 = {nx + 1}")
        if y_nodes.size != ny + 1:
            fail(f"/grid/y_nodes has {y_nodes.size} entries, expected ny+1 = {ny + 1}")
        expected = {"cell": (ny, nx), "node": (ny + 1, nx + 1)}
        for where, g in groups:
            if len(where.rsplit("/", 1)[-1]) < 6 or not where.rsplit("/", 1)[-1].isdigit():
                fail(f"{where}: group name is not a zero-padded snapshot number")
            for name in ("time", "cycle"):
                if name not in g.attrs:
                    fail(f"{where}: attr '{name}' missing")
            for name in ("density", "velocity"):
                if name not in g:
                    fail(f"{where}: dataset '{name}' missing")
            if "velocity" in g and "vx" in g and "vy" in g:
                v = g["velocity"][()]
                if not (np.array_equal(v[..., 0], g["vx"][()]) and np.array_equal(v[..., 1], g["vy"][()])
                        and not v[..., 2].any()):
                    fail(f"{where}/velocity is not (vx, vy, 0)")
            for name, ds in g.items():
                if not isinstance(ds, h5py.Dataset):
                    fail(f"{where}/{name} is not a dataset")
                    continue
                centring = text(ds.attrs["centring"]) if "centring" in ds.attrs else None
                # A node vector (`velocity`) has its 3 components last.
                want = expected.get(centring)
                if centring == "node" and ds.ndim == 3:
                    want = (ny + 1, nx + 1, 3)
                if centring not in expected:
                    fail(f"{where}/{name}: attr 'centring' is {centring!r}, expected 'cell' or 'node'")
                elif ds.shape != want:
                    fail(f"{where}/{name}: {centring} field shape {ds.shape}, "
                         f"expected {want}")
                if ds.dtype != np.float64:
                    fail(f"{where}/{name}: dtype {ds.dtype}, expected float64")
                    continue
                values = ds[()]
                if "fill" in ds.attrs and text(ds.attrs["fill"]).startswith("NaN where the matter fills less than "):
                    # The bulk porosity: NaN exactly where all materials together fill
                    # less than X of the cell ("NaN where the matter fills less than X
                    # of the cell").
                    limit = float(text(ds.attrs["fill"]).split()[7])
                    matter = sum(g[k][()] for k in g if k.startswith("vfrac_"))
                    absent = matter < limit
                    if not np.array_equal(np.isnan(values), absent):
                        fail(f"{where}/{name}: NaN in {np.isnan(values).sum()} cells, matter < {limit} in {absent.sum()}")
                    elif not np.all(np.isfinite(values[~absent])):
                        fail(f"{where}/{name}: non-finite values where there is matter")
                elif "fill" in ds.attrs:
                    # A per-material field: NaN exactly where its material is absent,
                    # as the attribute says ("NaN where vfrac_M < 1e-6").
                    fill = text(ds.attrs["fill"])
                    words = fill.split()
                    if len(words) != 5 or words[:2] != ["NaN", "where"] or words[3] != "<":
                        fail(f"{where}/{name}: attr fill = {fill!r}, expected 'NaN where vfrac_M < X'")
                        continue
                    if words[2] not in g:
                        fail(f"{where}/{name}: fill names {words[2]}, which the snapshot lacks")
                        continue
                    absent = g[words[2]][()] < float(words[4])
                    if not np.array_equal(np.isnan(values), absent):
                        fail(f"{where}/{name}: NaN in {np.isnan(values).sum()} cells, "
                             f"{words[2]} < {words[4]} in {absent.sum()}")
                    elif not np.all(np.isfinite(values[~absent])):
                        fail(f"{where}/{name}: non-finite values where the material is present")
                elif not np.all(np.isfinite(values)):
                    fail(f"{where}/{name}: contains non-finite values")

        # Diagnostics.
        if "diagnostics" not in f:
            fail("group /diagnostics missing")
        else:
            diag = f["diagnostics"]
            lengths = {}
            for name, ds in diag.items():
                if not isinstance(ds, h5py.Dataset) or ds.ndim != 1:
                    fail(f"/diagnostics/{name} is not a 1-D dataset")
                    continue
                lengths[name] = ds.shape[0]
            if "time" not in diag:
                fail("/diagnostics/time missing")
            else:
                t = diag["time"][()]
                if t.size == 0:
                    fail("/diagnostics/time is empty")
                elif not np.all(np.diff(t) > 0):
                    fail("/diagnostics/time is not strictly increasing")
            if len(set(lengths.values())) > 1:
                fail(f"/diagnostics series differ in length: {lengths}")

        # The scene's derived facts of a planar-impact run (root attributes).
        if planar_impact:
            check_impact(f, x_nodes, fail)

        # Tracers, when present: a table of n, histories (nt, n) with nt sample
        # times, peaks no lower than any sample, name lists as lists of str.
        if "tracers" in f:
            tr = f["tracers"]
            n = int(scalar(tr.attrs["count"]))
            for name, index in (("material_names", "material"), ("plate_names", "plate")):
                names = names_list(tr.attrs.get(name))
                if names is None:
                    fail(f"/tracers attr {name!r} is not an array of str: {tr.attrs.get(name)!r}")
                elif n and tr[index].size and int(tr[index][()].max()) >= len(names):
                    fail(f"/tracers/{index} indexes past {name} {names}")
            for name in ("id", "material", "plate", "x0", "y0", "volume0", "mass", "volume"):
                if tr[name].shape != (n,):
                    fail(f"/tracers/{name}: shape {tr[name].shape}, expected ({n},)")
            nt = tr["history/time"].shape[0]
            for q in ("x", "y", "pressure", "temperature", "porosity"):
                if tr[f"history/{q}"].shape != (nt, n):
                    fail(f"/tracers/history/{q}: shape {tr[f'history/{q}'].shape}, expected ({nt}, {n})")
            p = tr["history/pressure"][()]
            peak = tr["peak/pressure"][()]
            if np.any(np.nanmax(np.where(np.isnan(p), -np.inf, p), axis=0) > peak):
                fail("/tracers/peak/pressure is below a sampled pressure")

        # Every dataset carries units, except the dimensionless cycle count; every
        # text attribute is a variable-length string (h5py gives str, not bytes).
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name.split("/")[-1] != "cycle":
                if "units" not in obj.attrs:
                    fail(f"/{name}: attr 'units' missing")
            for key, value in obj.attrs.items():
                if isinstance(value, (bytes, np.bytes_)) or (
                        isinstance(value, np.ndarray) and value.dtype.kind == "S"):
                    fail(f"/{name} attr {key!r}: fixed-length string {value!r}, expected str")
        visit("", f)
        f.visititems(visit)

    return problems, len(snaps), nx, ny


def main(argv):
    if len(argv) != 2:
        print("usage: python3 .ci/check_h5.py FILE.h5", file=sys.stderr)
        return 1
    path = argv[1]
    try:
        problems, nsnap, nx, ny = check(path)
    except (OSError, KeyError, ValueError) as exc:
        print(f"h5py check FAILED: {path}: {exc}")
        return 1
    if problems:
        print(f"h5py check FAILED: {path}:")
        for p in problems:
            print(f"  - {p}")
        return 1
    print(f"h5py check passed: {path} ({nsnap} snapshots, {nx} x {ny})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
