#!/usr/bin/env python3
"""The floatingBox tutorial (issue 18), shortened: its own Allrun on a copy at its own
6.25 mm, to 1 s, with small frames. Checks that every tool ran and every write time has a
frame and a VTK entry for the water and each body; that each body's particles are where
its written pose puts its start particles; that no water is inside any body; that the
three crates float in the order of their densities, each with part of it above the water
and clear of the floor; that the ball of 1500 kg/m^3 lies on the floor.

usage: floatingBox.py <bin dir> <source dir>
"""
import math
import os
import re
import shutil
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import (copy_tutorial, field_values, read_rigid_bodies,  # noqa: E402
                       run_allrun, set_entry, time_folders, water_level)
from checklist import Checklist  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SPACING = 0.00625
# The tutorial's bodies at the start (system/sampleDict): crates 0.15 x 0.075 x 0.04 m,
# a ball of 2 cm radius.
CRATES = {"crate250": (0.05, 0.2), "crate500": (0.3, 0.45), "crate750": (0.55, 0.7)}
CRATE_Y, CRATE_Z, BALL_CENTRE, RADIUS = (0.18, 0.255), (0.005, 0.045), (0.75, 0.2, 0.025), 0.02
check = Checklist()


def rotate(q, v):
    """The quaternion (w x y z) applied to v."""
    w, x, y, z = q
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + y * tz - z * ty, v[1] + w * ty + z * tx - x * tz,
            v[2] + w * tz + x * ty - y * tx)


def to_start_frame(r, p):
    """World point p in the body's start frame: x0 = R^-1 (p - position)."""
    w, x, y, z = r["orientation"]
    d = [p[k] - r["position"][k] for k in range(3)]
    return rotate((w, -x, -y, -z), d)


def bucketed(points, size=0.5 * SPACING):
    out = {}
    for p in points:
        out.setdefault(tuple(math.floor(v / size) for v in p), []).append(p)
    return out


def nearest(buckets, p, size=0.5 * SPACING):
    """The distance from p to the nearest point of `buckets` within a bucket of it."""
    k = tuple(math.floor(v / size) for v in p)
    near = [q for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
            for q in buckets.get((k[0] + dx, k[1] + dy, k[2] + dz), [])]
    return min((math.dist(p, q) for q in near), default=math.inf)


def main():
    work = tempfile.mkdtemp(prefix="floatingBox.")
    case = os.path.join(work, "floatingBox")
    try:
        copy_tutorial(SOURCE, "floatingBox", case)
        set_entry(os.path.join(case, "system", "controlDict"), "endTime", "1")
        set_entry(os.path.join(case, "system", "controlDict"), "writeInterval", "0.1")
        set_entry(os.path.join(case, "system", "renderDict"), "resolution", "(320 180)")
        ok, detail = run_allrun(case, BIN, SOURCE)
        if not check(ok, "Allrun: sample, solve, surface, render, VTK", detail):
            return check.summary()
        times = time_folders(case)[1:]
        check(len(times) == 10, "times 0.1 to 1 every 0.1 s", str(times))
        frames = os.listdir(os.path.join(case, "postProcessing", "sphRender", "front"))
        check(all("front_%s.png" % t in frames for t in times), "a frame for every time")
        # The water from 0 on (sphSample's), the bodies from the first write of sphSolve;
        # the static flume stays in constant/boundary.
        for name, count in [(n, len(times)) for n in list(CRATES) + ["ball"]] + [
                ("fluid", len(times) + 1)]:
            pvd = open(os.path.join(case, "VTK", name + ".pvd")).read()
            check(len(re.findall(r"<DataSet ", pvd)) == count, "VTK/%s.pvd lists every time"
                  % name)
        check(not os.path.exists(os.path.join(case, times[0], "flume")),
              "the static flume is not written per time")
        start = {name: field_values(os.path.join(case, "constant", "boundary", name, "positions"))
                 for name in list(CRATES) + ["ball"]}
        buckets = {name: bucketed(start[name]) for name in start}
        bottoms = {name: [] for name in CRATES}
        for t in times:
            r = read_rigid_bodies(os.path.join(case, t))
            check(sorted(r) == sorted(list(CRATES) + ["ball"]),
                  "t = %s: uniform/rigidBodies holds every body" % t, str(sorted(r)))
            # The particles as the solver reorders them: each, taken back to the start frame,
            # lies on one of the start particles (measured within 3.3e-8 m: float rounding).
            worst = 0.0
            for name in start:
                for p in field_values(os.path.join(case, t, name, "positions")):
                    worst = max(worst, nearest(buckets[name], to_start_frame(r[name], p)))
            check(worst < 1e-6, "t = %s: the bodies' particles follow their written poses "
                  "(within %.1e m)" % (t, worst))
            water = field_values(os.path.join(case, t, "fluid", "positions"))
            # Inside a body: past the shell of its particles, which sphSample put half a
            # spacing in from its faces. Water resting on a crate's top sits up to 0.25 of a
            # spacing inside the face (measured over the whole tutorial), never past them.
            deepest, inside = 0.0, 0
            for p in water:
                for name, (x0, x1) in CRATES.items():
                    b = to_start_frame(r[name], p)
                    depth = min(b[0] - x0, x1 - b[0], b[1] - CRATE_Y[0], CRATE_Y[1] - b[1],
                                b[2] - CRATE_Z[0], CRATE_Z[1] - b[2])
                    deepest = max(deepest, depth)
                    inside += depth > 0.5 * SPACING
                depth = RADIUS - math.dist(to_start_frame(r["ball"], p), BALL_CENTRE)
                deepest = max(deepest, depth)
                inside += depth > 0.5 * SPACING
            check(inside == 0, "t = %s: no water inside a body's particles (%d; deepest %.2f "
                  "spacings in from a face)" % (t, inside, deepest / SPACING))
            if float(t) >= 0.5:
                for name in CRATES:
                    corners = [rotate(r[name]["orientation"], (x, y, 0.025))
                               for x in CRATES[name] for y in CRATE_Y]
                    bottoms[name].append(min(r[name]["position"][1] + c[1] for c in corners))
            last = (r, water)
        r, water = last
        # The water's level away from the bodies.
        level = water_level(water, SPACING,
                            lambda p: all(abs(p[0] - r[n]["centreOfMass"][0]) > 0.1 for n in r))
        mean = {name: statistics.mean(bottoms[name]) for name in CRATES}
        check(mean["crate250"] > mean["crate500"] > mean["crate750"] > 0.01,
              "the crates float in the order of their densities, clear of the floor (bottoms "
              "from 0.5 s: %s cm)" % ", ".join("%.1f" % (100 * mean[n]) for n in CRATES))
        tops = {name: r[name]["centreOfMass"][1] + 0.0375 for name in CRATES}
        check(all(tops[n] > level for n in CRATES),
              "every crate stands out of the water at 1 s (tops %s cm, water %.1f cm)"
              % (", ".join("%.1f" % (100 * tops[n]) for n in CRATES), 100 * level))
        # On the floor: its hull's facets sit up to 0.6 mm inside the sphere (measured
        # centre 1.87-1.96 cm from 1 s in the whole tutorial, 1.91-1.92 with the merged
        # contact mesh).
        ball = r["ball"]["centreOfMass"][1]
        check(abs(ball - RADIUS) < 0.25 * SPACING,
              "the ball of 1500 kg/m^3 lies on the floor (centre %.2f cm up)" % (100 * ball))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
