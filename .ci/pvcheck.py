"""Open a mesoshock run's XDMF descriptors in ParaView and print what it reads.

Manual check, not part of .ci/run (ParaView is a large install):

    apt-get install -y paraview
    pvpython --force-offscreen-rendering .ci/pvcheck.py OUT.xmf

The path is made absolute first: ParaView 5.11's XDMF 3 reader resolves the HDF5
file against a bare relative .xmf name wrongly (`run.xmfrun.h5`). Prints, for OUT.xmf (read with the
XDMF 3 reader ParaView picks for .xmf in pvpython) and for OUT_tracers.xmf2 beside it
(the XDMF 2 reader), the default representation, and per time step the number of
points and cells and every array with its range; exits 1 if the mesh is not shown as
a surface, has no 3-component `velocity`, or a tracer step has no points.
"""

import os
import sys

from paraview.simple import GetActiveViewOrCreate, OpenDataFile, Show


def steps(reader):
    t = reader.TimestepValues
    return list(t) if hasattr(t, "__len__") else [t]


def describe(reader, label):
    """Prints each time step; returns (points, {array: components}) per step."""
    out = []
    print(f"{label}: reader {reader.GetXMLName()}, {len(steps(reader))} time steps")
    for t in steps(reader):
        reader.UpdatePipeline(t)
        info = reader.GetDataInformation()
        arrays, desc = {}, []
        for a in list(reader.PointData) + list(reader.CellData):
            n = a.GetNumberOfComponents()
            arrays[a.Name] = n
            ranges = ", ".join("%.3g..%.3g" % a.GetRange(c) for c in range(n))
            desc.append(f"{a.Name}[{n}]({ranges})")
        print(f"  t={t:.4g} s: {info.GetDataSetTypeAsString()} {info.GetNumberOfPoints()} points "
              f"{info.GetNumberOfCells()} cells; " + " ".join(desc))
        out.append((info.GetNumberOfPoints(), arrays))
    return out


def main(xmf):
    problems = []
    view = GetActiveViewOrCreate("RenderView")
    mesh = OpenDataFile(xmf)
    rep = Show(mesh, view).Representation
    print(f"mesh default representation: {rep}")
    if rep != "Surface":
        problems.append(f"the mesh opens as {rep}, not Surface")
    for _, arrays in describe(mesh, "mesh"):
        if arrays.get("velocity") != 3:
            problems.append("a mesh step has no 3-component velocity")
    stem, _ = os.path.splitext(xmf)
    tracers = f"{stem}_tracers.xmf2"
    if os.path.exists(tracers):
        t = OpenDataFile(tracers)
        t.PointArrayStatus = t.GetProperty("PointArrayInfo")[::2]
        for points, arrays in describe(t, "tracers"):
            if points == 0 or not {"pressure", "temperature", "porosity", "id", "material", "plate", "peak_pressure"} <= set(arrays):
                problems.append("a tracer step has no points or misses an attribute")
    for p in problems:
        print(f"PROBLEM: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(1)
    sys.exit(main(os.path.abspath(sys.argv[1])))
