"""Open a run folder of `sph run` with real readers: VTK's own XML reader, meshio and pyvista.

Every .vtu must open in VTK and meshio with the right point count, array names and component counts, and
both readers must agree value for value; pyvista must read particles.pvd and see every time step with the
time that the file itself carries. Exits non-zero on the first mismatch.
"""
import json
import re
import sys
from pathlib import Path

import meshio
import numpy as np
import pyvista as pv
import vtk
from vtk.util.numpy_support import vtk_to_numpy

EXPECTED = {
    "id": 1, "part": 1, "mass": 1, "density": 1, "pressure": 1, "velocity": 3, "smoothing_length": 1,
    "internal_energy": 1, "stress": 6, "neighbours": 1, "active": 1,
}

failures = 0
checks = 0


def check(cond, what):
    global failures, checks
    checks += 1
    if not cond:
        failures += 1
        print(f"FAIL: {what}")


def main(run):
    run = Path(run)
    summary = json.loads((run / "summary.json").read_text())
    n = summary["particles"]
    pvd = (run / "particles.pvd").read_text()
    entries = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd)
    check(len(entries) >= 2, "the .pvd lists the output times")
    for t, name in entries:
        path = run / name
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(str(path))
        reader.Update()
        grid = reader.GetOutput()
        check(grid.GetNumberOfPoints() == n, f"{name}: VTK reads {grid.GetNumberOfPoints()} points, expected {n}")
        check(grid.GetNumberOfCells() == n, f"{name}: VTK reads {grid.GetNumberOfCells()} vertex cells")
        pd = grid.GetPointData()
        names = [pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays())]
        for field, comps in EXPECTED.items():
            check(field in names, f"{name}: VTK finds no `{field}` array (has {names})")
            if field in names:
                check(pd.GetArray(field).GetNumberOfComponents() == comps, f"{name}: `{field}` components")
        fd = grid.GetFieldData().GetArray("TimeValue")
        check(fd is not None and abs(fd.GetValue(0) - float(t)) <= 1e-12 * max(1.0, abs(float(t))),
              f"{name}: TimeValue field data matches the .pvd time {t}")
        mesh = meshio.read(path)
        check(len(mesh.points) == n, f"{name}: meshio reads {len(mesh.points)} points")
        pts = vtk_to_numpy(grid.GetPoints().GetData())
        check(np.array_equal(pts, mesh.points), f"{name}: VTK and meshio positions agree")
        for field in EXPECTED:
            if field in mesh.point_data and field in names:
                a = vtk_to_numpy(pd.GetArray(field))
                b = np.asarray(mesh.point_data[field]).reshape(a.shape)
                check(np.array_equal(a, b), f"{name}: VTK and meshio agree on `{field}`")
        if "mass" in mesh.point_data:
            total = float(np.sum(mesh.point_data["mass"]))
            check(total > 0, f"{name}: positive total mass")
    reader = pv.get_reader(str(run / "particles.pvd"))
    check(len(reader.time_values) == len(entries), f"pyvista sees {len(reader.time_values)} time steps")
    for k, t in enumerate(reader.time_values):
        check(abs(t - float(entries[k][0])) <= 1e-12 * max(1.0, abs(t)), f"pyvista time {k}")
    reader.set_active_time_value(reader.time_values[-1])
    last = reader.read()
    block = last[0] if isinstance(last, pv.MultiBlock) else last
    check(block.n_points == n, f"pyvista reads {block.n_points} points at the last time")
    check("velocity" in block.point_data, "pyvista finds `velocity`")
    h5 = run / "particles.h5"
    if h5.exists():
        import h5py
        with h5py.File(h5, "r") as f:
            steps = sorted((k for k in f if k.startswith("Step#")), key=lambda k: int(k[5:]))
            check(len(steps) == len(entries), f"h5py sees {len(steps)} steps, the .pvd {len(entries)}")
            for k, name in enumerate(steps):
                g = f[name]
                check(abs(g.attrs["TimeValue"] - float(entries[k][0])) <= 1e-12 * max(1.0, float(entries[k][0])),
                      f"{name}: TimeValue")
                for ds in ["x", "y", "z", "id", "density", "velocity", "stress"]:
                    check(ds in g and g[ds].shape[0] == n, f"{name}: dataset `{ds}` with {n} rows")
                mesh = meshio.read(run / entries[k][1])
                check(np.array_equal(g["x"][...], mesh.points[:, 0]), f"{name}: x agrees with the .vtu")
                check(np.array_equal(g["velocity"][...], mesh.point_data["velocity"]), f"{name}: velocity agrees")
                check("restart" in g and set(g["restart"]["id"][...]) == set(g["id"][...]),
                      f"{name}: a restart state with the same particles")
            case = json.loads(f.attrs["sph_case"])
            check(case.get("schema_version") == 1, "the root attribute sph_case holds the resolved case")
    print(f"{checks - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
