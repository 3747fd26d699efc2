#!/usr/bin/env python3
"""OUT/run.pvd and OUT/vtk/*.vtp read back with VTK's own XML readers (python3-vtk9).

Runs the example scenarios with [output] vtk = true and checks, against the CSV files
of the same run: point and cell counts of the tread net, element tip positions, ground
force vectors, pressures and contact flags (elements.csv), the hub's wrench (hub.csv),
the ground geometry of a plane, a cleat scene and a heightfield, and the collection's
times and file list.

A deformable ground's surface file (a display mesh with point fields) is written by
the engine_output_test binary (VtkWriter.DisplayMeshWithPointFields) and read here.

usage: vtk_series_test.py BEAMTIRE_EXE SOURCE_DIR [ENGINE_OUTPUT_TEST_EXE]
"""
import csv
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy
import numpy as np

EXE, SRC = sys.argv[1], sys.argv[2]
WRITER_TEST = sys.argv[3] if len(sys.argv) > 3 else None
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL:", msg)


def run(example, out, *sets):
    cmd = [EXE, "run", os.path.join(SRC, "examples", example), "--out", out, "--no-progress"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        raise SystemExit(f"{example}: beamtire exited {p.returncode}")
    return p.stdout


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    check(r.GetErrorCode() == 0, f"{path}: reader error {r.GetErrorCode()}")
    return r.GetOutput()


def point_array(pd, name):
    a = pd.GetPointData().GetArray(name)
    check(a is not None, f"point data '{name}' missing")
    return vtk_to_numpy(a)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def pvd_entries(path):
    root = ET.parse(path).getroot()
    check(root.get("type") == "Collection", f"{path}: not a collection")
    return [(float(d.get("timestep")), int(d.get("part")), d.get("file"))
            for d in root.iter("DataSet")]


def close(a, b, rel=2e-6, abs_=1e-6):
    return np.all(np.abs(np.asarray(a, float) - np.asarray(b, float))
                  <= abs_ + rel * np.abs(np.asarray(b, float)))


def check_tyre_series(out, n_circ, n_lat, dt, every):
    entries = pvd_entries(os.path.join(out, "run.pvd"))
    tyres = [(t, f) for t, part, f in entries if part == 0]
    hubs = [(t, f) for t, part, f in entries if part == 1]
    grounds = [(t, f) for t, part, f in entries if part == 2]
    check(len(tyres) == len(hubs) == len(grounds) > 2, f"{out}: parts 0/1/2 per step")
    for _, _, f in entries:
        check(os.path.exists(os.path.join(out, f)), f"{out}: {f} listed but missing")
    elements = read_csv(os.path.join(out, "elements.csv"))
    by_step = {}
    for r in elements:
        by_step.setdefault(int(r["step"]), []).append(r)
    hub = {int(r["step"]): r for r in read_csv(os.path.join(out, "hub.csv"))}
    hub_rows = hub
    compared = 0
    contact_seen = 0
    for t, f in tyres:
        step = round(t / dt)
        check(step % every == 0, f"{f}: step {step} not a multiple of {every}")
        check(f.endswith("tyre_%06d.vtp" % step), f"{f}: name does not match its time {t}")
        pd = read_vtp(os.path.join(out, f))
        check(pd.GetNumberOfPoints() == n_circ * n_lat, f"{f}: {pd.GetNumberOfPoints()} points")
        check(pd.GetNumberOfPolys() == n_circ * (n_lat - 1), f"{f}: {pd.GetNumberOfPolys()} quads")
        check(pd.GetNumberOfCells() == pd.GetNumberOfPolys(), f"{f}: only quads")
        cell = pd.GetCell(0)
        check(cell.GetNumberOfPoints() == 4, f"{f}: cells are quads")
        pts = vtk_to_numpy(pd.GetPoints().GetData())
        # Quads face outward: (p1 - p0) x (p3 - p0) points away from the hub.
        quads = vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).reshape(-1, 4)
        hub_p = np.array([float(hub_rows[round(t / dt)][k]) for k in ("x_m", "y_m", "z_m")])
        p0, p1, p3 = pts[quads[:, 0]], pts[quads[:, 1]], pts[quads[:, 3]]
        outward = np.einsum("ij,ij->i", np.cross(p1 - p0, p3 - p0), p0 - hub_p)
        check(np.all(outward > 0), f"{f}: {np.sum(outward <= 0)} quads face inward")
        disp = point_array(pd, "displacement_world_m")
        force = point_array(pd, "force_world_N")
        pres = point_array(pd, "pressure_Pa")
        cont = point_array(pd, "in_contact")
        rows = by_step.get(step)
        if rows is None:
            continue
        check(len(rows) == n_circ * n_lat, f"step {step}: elements.csv has the whole net")
        for r in rows:
            e = int(r["i"]) * n_lat + int(r["j"])
            tip = [float(r["x_m"]), float(r["y_m"]), float(r["z_m"])]
            F = [float(r["Fx_world_N"]), float(r["Fy_world_N"]), float(r["Fz_world_N"])]
            u = math.sqrt(sum(float(r[k]) ** 2 for k in ("u_theta_m", "u_z_m", "u_r_m")))
            ok = (close(pts[e], tip, abs_=1e-7) and close(force[e], F, abs_=1e-5)
                  and close(pres[e], float(r["pressure_Pa"]), abs_=1e-3)
                  and int(cont[e]) == int(r["in_contact"])
                  and close(np.linalg.norm(disp[e]), u, abs_=1e-8))
            check(ok, f"{f}: element {e} differs from elements.csv step {step}")
            contact_seen += int(r["in_contact"])
        # Hub wrench against hub.csv.
        hpd = read_vtp(os.path.join(out, hubs[tyres.index((t, f))][1]))
        check(hpd.GetNumberOfPoints() == 1 and hpd.GetNumberOfVerts() == 1, "hub: one vertex")
        h = hub[step]
        check(close(point_array(hpd, "force_world_N")[0],
                    [float(h[k]) for k in ("Fx_world_N", "Fy_world_N", "Fz_world_N")],
                    rel=1e-9, abs_=1e-9),
              f"hub step {step}: force differs from hub.csv")
        check(close(point_array(hpd, "moment_world_Nm")[0],
                    [float(h[k]) for k in ("Mx_world_Nm", "My_world_Nm", "Mz_world_Nm")],
                    rel=1e-9, abs_=1e-9),
              f"hub step {step}: moment differs from hub.csv")
        check(close(vtk_to_numpy(hpd.GetPoints().GetData())[0],
                    [float(h[k]) for k in ("x_m", "y_m", "z_m")], rel=1e-9, abs_=1e-12),
              f"hub step {step}: position differs from hub.csv")
        compared += 1
    print(f"{os.path.basename(out)}: {compared} steps compared with elements.csv and hub.csv, "
          f"{contact_seen} contact element rows")
    check(compared >= 5, f"{out}: only {compared} steps compared with elements.csv")
    check(contact_seen > 0, f"{out}: no element in contact in the compared steps")
    return entries


def ground(out):
    return read_vtp(os.path.join(out, "vtk", "ground.vtp"))


with tempfile.TemporaryDirectory() as tmp:
    # 1. Drop: the 60 x 4 net over a plane, whole net in elements.csv every 5 steps.
    out = os.path.join(tmp, "drop")
    summary = run("drop.toml", out, "scenario.duration_s=0.3", "output.vtk=true",
                  "output.vtk_every_n_steps=5", "output.elements_every_n_steps=5",
                  "output.elements_contact_only=false")
    check("run.pvd" in summary and "vtk/" in summary, "summary lists run.pvd and vtk/")
    entries = check_tyre_series(out, 60, 4, 0.001, 5)
    times = sorted({t for t, _, _ in entries})
    check(abs(times[-1] - 0.3) < 1e-12 and times[0] == 0.0, f"drop: times {times[0]}..{times[-1]}")
    g = ground(out)
    check(g.GetNumberOfPolys() == 2, "drop: the plane is one patch of 2 triangles")
    gp = vtk_to_numpy(g.GetPoints().GetData())
    tri = vtk_to_numpy(g.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    nz = np.cross(gp[tri[:, 1]] - gp[tri[:, 0]], gp[tri[:, 2]] - gp[tri[:, 0]])[:, 2]
    check(np.all(nz > 0), "drop: the plane's triangles face up (out of the ground)")
    b = g.GetBounds()
    check(abs(b[4]) < 1e-12 and abs(b[5]) < 1e-12, f"drop: plane at z = 0 ({b[4]}, {b[5]})")
    check(b[0] < -0.3 and b[1] > 0.3, "drop: the patch reaches beyond the tyre")

    # One layer: the net is a closed line of n_circ segments.
    out = os.path.join(tmp, "one_layer")
    run("drop.toml", out, "scenario.duration_s=0.02", "tyre.n_lat=1", "output.vtk=true",
        "output.elements=false")
    pd = read_vtp(os.path.join(out, "vtk", "tyre_000020.vtp"))
    check(pd.GetNumberOfPoints() == 60 and pd.GetNumberOfLines() == 60 and
          pd.GetNumberOfPolys() == 0, f"one layer: {pd.GetNumberOfLines()} line cells")

    # 2. Cleat: a half-space floor (object 0) and a 20 x 600 x 20 mm box (object 1).
    out = os.path.join(tmp, "cleat")
    run("cleat.toml", out, "scenario.duration_s=0.1", "output.vtk=true",
        "output.elements=false")
    g = ground(out)
    obj = vtk_to_numpy(g.GetCellData().GetArray("object"))
    check(g.GetNumberOfPolys() == 14 and (obj == 0).sum() == 2 and (obj == 1).sum() == 12,
          f"cleat: {g.GetNumberOfPolys()} triangles, objects {np.bincount(obj)}")
    pts = vtk_to_numpy(g.GetPoints().GetData())
    conn = vtk_to_numpy(g.GetPolys().GetConnectivityArray())
    box = pts[np.unique(conn.reshape(-1, 3)[obj == 1])]
    check(close(box.min(axis=0), [0.40, -0.3, 0.0], abs_=1e-12) and
          close(box.max(axis=0), [0.42, 0.3, 0.02], abs_=1e-12),
          f"cleat: box spans {box.min(axis=0)} .. {box.max(axis=0)}")
    tri = conn.reshape(-1, 3)
    nrm = np.cross(pts[tri[:, 1]] - pts[tri[:, 0]], pts[tri[:, 2]] - pts[tri[:, 0]])
    ctr = pts[tri].mean(axis=1)
    box_c = np.array([0.41, 0.0, 0.01])
    check(np.all(np.einsum("ij,ij->i", nrm[obj == 1], ctr[obj == 1] - box_c) > 0),
          "cleat: box triangles face outward")
    check(np.all(nrm[obj == 0][:, 2] > 0), "cleat: floor faces up")
    # The tyre files exist without elements.csv too.
    check(any(f.startswith("tyre_") for f in os.listdir(os.path.join(out, "vtk"))), "cleat: tyre files")

    # 3. Heightfield: the grid's surface under the run's region, heights of the .asc.
    out = os.path.join(tmp, "heightfield")
    run("heightfield.toml", out, "scenario.duration_s=0.1", "output.vtk=true",
        "output.elements=false")
    g = ground(out)
    with open(os.path.join(SRC, "examples", "rough_track.asc")) as f:
        lines = f.read().splitlines()
    head = {}
    while lines[0].split()[0][0].isalpha():
        k, v = lines.pop(0).split()
        head[k.lower()] = float(v)
    grid = np.loadtxt(lines)
    nrows, ncols, cs = int(head["nrows"]), int(head["ncols"]), head["cellsize"]
    x0 = head.get("xllcorner", head.get("xllcenter"))
    y0 = head.get("yllcorner", head.get("yllcenter"))
    pts = vtk_to_numpy(g.GetPoints().GetData())
    check(g.GetNumberOfPolys() > 100, f"heightfield: {g.GetNumberOfPolys()} triangles")
    # ESRI: rows north to south, values at the cell centres (terrain/grid_io.h).
    xc = x0 + 0.5 * cs if "xllcorner" in head else x0
    yc = y0 + 0.5 * cs if "yllcorner" in head else y0
    ii = np.rint((pts[:, 0] - xc) / cs).astype(int)
    jj = np.rint((pts[:, 1] - yc) / cs).astype(int)
    check(close(pts[:, 0], xc + ii * cs, abs_=1e-9) and close(pts[:, 1], yc + jj * cs, abs_=1e-9),
          "heightfield: vertices on the grid nodes")
    check(close(pts[:, 2], grid[nrows - 1 - jj, ii], rel=0, abs_=1e-12),
          "heightfield: vertex heights are the .asc values")
    check(pts[:, 0].min() < 0.0 and pts[:, 0].max() > 0.05, "heightfield: covers the tyre's path")
    tri = vtk_to_numpy(g.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    nz = np.cross(pts[tri[:, 1]] - pts[tri[:, 0]], pts[tri[:, 2]] - pts[tri[:, 0]])[:, 2]
    check(np.all(nz > 0), "heightfield: triangles face up")
    check(len(np.unique(np.round(pts[:, 2], 12))) > 50, "heightfield: a rough surface")

    # 4. A failed run leaves no run.pvd claiming to be complete.
    out = os.path.join(tmp, "failed")
    p = subprocess.run([EXE, "run", os.path.join(SRC, "examples", "drop.toml"), "--out", out,
                        "--no-progress", "--set", "output.vtk=true", "--set",
                        "output.vtk_every_n_steps=1", "--set", "rig.mass_kg=3000"],
                       capture_output=True, text=True)
    check(p.returncode == 1, f"failed run: exit {p.returncode} ({p.stderr.strip()})")
    check(not os.path.exists(os.path.join(out, "run.pvd")), "failed run: no run.pvd")
    check(os.path.exists(os.path.join(out, "run.pvd.partial")), "failed run: run.pvd.partial kept")

    # 5. A surface with per-vertex point fields (the soil file's path).
    if WRITER_TEST:
        out = os.path.join(tmp, "surface")
        p = subprocess.run([WRITER_TEST, "--gtest_filter=VtkWriter.DisplayMeshWithPointFields"],
                           capture_output=True, text=True, env=dict(os.environ, BT_VTK_TEST_OUT=out))
        check(p.returncode == 0, f"VtkWriter test failed: {p.stdout[-500:]}")
        pd = read_vtp(os.path.join(out, "soil_surface.vtp"))
        pts = vtk_to_numpy(pd.GetPoints().GetData())
        sink = point_array(pd, "sinkage_m")
        check(pd.GetNumberOfPoints() == 20 and pd.GetNumberOfPolys() == 24,
              f"surface: {pd.GetNumberOfPoints()} points, {pd.GetNumberOfPolys()} triangles")
        check(close(sink, -pts[:, 2], abs_=1e-8), "surface: sinkage_m = -z per vertex")
        ii = np.rint((pts[:, 0] + 0.2) / 0.1)
        jj = np.rint((pts[:, 1] + 0.1) / 0.05)
        check(close(pts[:, 2], 0.01 * ii - 0.02 * jj, abs_=1e-15), "surface: grid heights")
        print(f"surface: {pd.GetNumberOfPoints()} points with sinkage_m read back")

    # 6. Deformable soil: the soil surface per VTK step (part 3), the tyre's soil point
    # data, against soil_final.asc and elements.csv of the same run.
    out = os.path.join(tmp, "soil")
    run("soil_drop.toml", out, "scenario.duration_s=0.4", "output.vtk=true",
        "output.vtk_every_n_steps=20", "output.elements_every_n_steps=20",
        "output.elements_contact_only=false")
    entries = pvd_entries(os.path.join(out, "run.pvd"))
    soils = [(t, f) for t, part, f in entries if part == 3]
    check(len(soils) > 2 and not any(part == 2 for _, part, _ in entries),
          "soil: a soil surface per step (part 3), no rigid ground.vtp")
    t_last, f_last = soils[-1]
    pd = read_vtp(os.path.join(out, f_last))
    pts = vtk_to_numpy(pd.GetPoints().GetData())
    sink = point_array(pd, "sinkage_m")
    check(close(sink, -pts[:, 2], abs_=1e-7), "soil: surface z = -sinkage on a plane at 0")
    with open(os.path.join(out, "soil_final.asc")) as f:
        rows = [l.split() for l in f if l.strip()]
    body = np.array([[float(v) for v in r] for r in rows[6:]])
    check(abs(sink.max() + body.min()) < 1e-6,
          f"soil: deepest column {sink.max():.6f} m = soil_final.asc {-body.min():.6f} m")
    check(sink.max() > 0.02, f"soil: a dent ({sink.max():.4f} m)")
    elems = read_csv(os.path.join(out, "elements.csv"))
    last = [r for r in elems if abs(float(r["t_s"]) - t_last) < 1e-9]
    tyre = [f for t, part, f in entries if part == 0 and abs(t - t_last) < 1e-9][0]
    tp = read_vtp(os.path.join(out, tyre))
    ts = point_array(tp, "sinkage_m")
    csv_s = np.array([float(r["sinkage_m"]) for r in last])
    check(len(last) == tp.GetNumberOfPoints() and close(ts, csv_s, abs_=1e-6),
          "soil: tyre point data sinkage_m = elements.csv sinkage_m")
    print(f"soil: {len(soils)} surface files, dent {sink.max():.4f} m read back")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("VTK read-back: all checks passed")
