#!/usr/bin/env python3
"""What a user opens after `make demo`: the damBreak tutorial's VTK/ series in ParaView.

Issue 14: Debian's security updates of libexpat1 (2.5.0-1+deb12u2 and later) make ParaView
5.11's XML readers fail on appended data (raw or base64), so a series that opened before
the update showed 0 points after it. This test runs the tutorial's own Allrun (make demo's
script) in a temporary copy, cut to 0.16 s (four written times after 0, whitewater in the
last two): sphSample, sphSolve, sphSurface, sphFoam, sphRender (every frame a PNG) and
sphToVTK. Then it opens every .pvd that sphToVTK wrote with ParaView's PVDReader in
pvpython and checks, at every time step, every point and every array against the field
files and PLY meshes they were made from; then the walls' .vtp and every legacy .vtk
likewise. It prints the paraview and libexpat1 versions it ran against. Exits 77 (CTest's
skip code) without pvpython.

Usage: damBreakParaView.py BINDIR SOURCEDIR
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import read_field  # noqa: E402

SKIP = 77
END_TIME = "0.16"  # the first written times with whitewater
failures = 0


def check(cond, what, detail=""):
    global failures
    print(("ok: " if cond else "FAIL: ") + what + ("" if cond else "\n" + detail))
    failures += 0 if cond else 1


def ply_vertex_count(path):
    with open(path, "rb") as f:
        head = f.read(4096).split(b"end_header")[0].decode("ascii", "replace")
    return int(re.search(r"element vertex (\d+)", head).group(1))


def check_dataset(data, source, what, dsa, np):
    """`data` (wrapped by dsa) against the case files it was made from: a PLY mesh, or a
    set folder of field files. Returns the kind of set ("surface", "fluid", ...)."""
    if source.endswith(".ply"):
        n = ply_vertex_count(source)
        check(n > 0 and data.GetNumberOfPoints() == n and data.GetNumberOfCells() > 0,
              "%s: %d of the mesh's %d vertices, %d polygons"
              % (what, data.GetNumberOfPoints(), n, data.GetNumberOfCells()))
        check(not isinstance(data.PointData["Normals"], dsa.VTKNoneArray),
              what + ": the mesh's normals")
        return "surface"
    kind = os.path.basename(source)
    _, pos, _ = read_field(os.path.join(source, "positions"))
    n = len(pos) // 3
    # Whitewater starts empty (nothing is generated before the front breaks); the rest not.
    check((n > 0 or kind == "whitewater") and data.GetNumberOfPoints() == n,
          "%s: %d points of %d in %s" % (what, data.GetNumberOfPoints(), n, source))
    if data.GetNumberOfPoints() != n or n == 0:
        return kind
    # The tutorial writes float32 fields and sphToVTK copies them as Float32, so the values
    # come back exactly; 1e-6 (m, and relative for the arrays) only absorbs a double build's
    # or an ascii case's rounding, far below any misread (a wrong offset or byte order).
    check(np.allclose(np.asarray(data.Points).ravel(), pos, rtol=0, atol=1e-6),
          what + ": the points are the positions")
    for name in sorted(os.listdir(source)):
        if name == "positions" or name.startswith("."):
            continue
        try:
            _, values, _ = read_field(os.path.join(source, name))
        except (ValueError, AttributeError):
            continue  # not a field file (a motion dictionary beside wall particles)
        array = data.PointData[name]
        present = not isinstance(array, dsa.VTKNoneArray)
        got = np.asarray(array).ravel() if present else None
        check(present and got.size == len(values) and
              np.allclose(got, values, rtol=1e-6, atol=1e-6),
              "%s: array %s, %d values as in the field file" % (what, name, len(values)))
    return kind


def inside_pvpython(root):
    """Runs under pvpython: every .pvd series at every time, every .vtp and legacy .vtk
    sphToVTK wrote (the walls too), every point and array."""
    import xml.etree.ElementTree as ET
    from paraview import servermanager
    from paraview.simple import Delete, LegacyVTKReader, PVDReader, XMLPolyDataReader
    from vtk.numpy_interface import dataset_adapter as dsa
    import numpy as np

    vtk_dir = os.path.join(root, "VTK")
    series = sorted(f for f in os.listdir(vtk_dir) if f.endswith(".pvd"))
    check(series == ["fluid.pvd", "surface.pvd", "whitewater.pvd"],
          "sphToVTK wrote the fluid, surface and whitewater series", str(series))
    kinds = set()
    seen = set()
    for pvd in series:
        path = os.path.join(vtk_dir, pvd)
        entries = ET.parse(path).getroot().find("Collection").findall("DataSet")
        reader = PVDReader(FileName=path)
        check(list(reader.TimestepValues) == [float(e.get("timestep")) for e in entries],
              "%s: ParaView lists its %d times" % (pvd, len(entries)))
        for e in entries:
            t = float(e.get("timestep"))
            reader.UpdatePipeline(t)
            vtp = os.path.normpath(os.path.join(vtk_dir, e.get("file")))
            source = SOURCES.get(vtp)
            check(source is not None, "%s t = %g: sphToVTK's log names its source" % (pvd, t))
            if source is not None:
                seen.add(vtp)
                data = dsa.WrapDataObject(servermanager.Fetch(reader))
                kinds.add(check_dataset(data, source, "%s t = %g" % (pvd, t), dsa, np))
        Delete(reader)
    for vtp, source in sorted(SOURCES.items()):
        rel = os.path.relpath(vtp, vtk_dir)
        if vtp not in seen:  # the walls: a data set of their own, in no series
            reader = XMLPolyDataReader(FileName=[vtp])
            reader.UpdatePipeline()
            kinds.add(check_dataset(dsa.WrapDataObject(servermanager.Fetch(reader)), source,
                                    rel, dsa, np))
            Delete(reader)
        legacy = vtp[:-len(".vtp")] + ".vtk"
        reader = LegacyVTKReader(FileNames=[legacy])
        reader.UpdatePipeline()
        check_dataset(dsa.WrapDataObject(servermanager.Fetch(reader)), source,
                      os.path.relpath(legacy, vtk_dir), dsa, np)
        Delete(reader)
    check(kinds == {"fluid", "surface", "whitewater", "tank"},
          "the fluid, surface, whitewater and wall sets were all opened", str(sorted(kinds)))


SOURCES = {}


def version(package):
    p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", package], capture_output=True,
                       text=True)
    return p.stdout.strip() or "not installed"


def main():
    global SOURCES
    if len(sys.argv) == 4 and sys.argv[1] == "--inside-pvpython":
        with open(sys.argv[3]) as f:
            SOURCES = json.load(f)
        inside_pvpython(sys.argv[2])
        return
    bindir, source = sys.argv[1], sys.argv[2]
    pvpython = shutil.which("pvpython")
    if not pvpython:
        print("pvpython not found (Debian python3-paraview): skipped")
        sys.exit(SKIP)
    print("against paraview %s, libexpat1 %s" % (version("paraview"), version("libexpat1")))
    work = tempfile.mkdtemp(prefix="spindrift-damBreakParaView.")
    try:
        case = os.path.join(work, "damBreak")
        shutil.copytree(os.path.join(source, "tutorials", "damBreak"), case,
                        ignore=shutil.ignore_patterns("log.*", "postProcessing", "VTK", "[0-9]*"))
        # As a user runs it after `source etc/bashrc`, in a copy outside the tree: the
        # tutorial's own Allrun (make demo's script), sample to rendered frames and VTK/.
        env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""),
                   SPINDRIFT_DIR=source, SPINDRIFT_THREADS="1")
        subprocess.run([os.path.join(bindir, "sphDictionary"), "-noBanner", "-set",
                        "endTime=" + END_TIME, "system/controlDict"], cwd=case, check=True,
                       capture_output=True)
        p = subprocess.run(["bash", "Allrun"], cwd=case, env=env, capture_output=True,
                           text=True)
        check(p.returncode == 0, "the tutorial's Allrun exits 0 in a copy outside the tree",
              p.stdout + p.stderr)
        if p.returncode != 0:
            return
        for app in ["sphSample", "sphSolve", "sphSurface", "sphFoam", "sphRender", "sphToVTK"]:
            check(os.path.isfile(os.path.join(case, "log." + app)), "log." + app + " written")
        frames = os.path.join(case, "postProcessing", "sphRender")
        pngs = sorted(os.path.join(r, f) for r, _, fs in os.walk(frames) for f in fs
                      if f.endswith(".png"))
        written = [d for d in os.listdir(case) if re.fullmatch(r"[0-9.e+-]+", d)]
        good = [f for f in pngs if open(f, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
                and os.path.getsize(f) > 10000]
        check(len(written) == 5 and len(pngs) == 2 * len(written) and good == pngs,
              "sphRender drew both views of all %d times (%d PNG files)" % (len(written),
                                                                           len(pngs)))
        log = open(os.path.join(case, "log.sphToVTK")).read()
        # sphToVTK's log: "<set>: N particles, fields (...) -> VTK/<stem>.{vtp,vtk}" under
        # each "Time = t" (or "constant"), and meshes "<file>.ply: ... -> VTK/<stem>...".
        sources = {}
        time = "constant"
        for line in log.splitlines():
            m = re.match(r"\s*Time = (\S+)", line)
            if m or line.strip() == "constant/boundary":
                time = m.group(1) if m else "constant"
                continue
            m = re.match(r"\s*(\S+): .*-> (\S+?)\.(\{vtp,vtk\}|vtp)$", line)
            if m:
                name, stem = m.group(1), m.group(2)
                vtp = os.path.normpath(os.path.join(case, stem + ".vtp"))
                if name.endswith(".ply"):
                    sources[vtp] = os.path.join(case, time, name)
                elif time == "constant":
                    sources[vtp] = os.path.join(case, "constant", "boundary", name)
                else:
                    sources[vtp] = os.path.join(case, time, name)
        check(len(sources) >= 6, "sphToVTK's log names the data sets it wrote (%d)" % len(sources),
              log)
        table = os.path.join(work, "sources.json")
        with open(table, "w") as f:
            json.dump(sources, f)
        env.pop("DISPLAY", None)  # reading needs no display
        inner = subprocess.run([pvpython, os.path.abspath(__file__), "--inside-pvpython", case,
                                table], env=env, cwd=case, capture_output=True, text=True)
        print(inner.stdout + inner.stderr)
        errors = [l for l in (inner.stdout + inner.stderr).splitlines()
                  if "ERROR" in l or "Error parsing" in l]
        check(inner.returncode == 0 and "FAIL" not in inner.stdout and not errors,
              "ParaView opened every series without an error", "\n".join(errors))
    finally:
        shutil.rmtree(work, ignore_errors=True)


main()
if len(sys.argv) == 4:
    sys.exit(1 if failures else 0)
print("%d failure(s)" % failures)
sys.exit(1 if failures else 0)
