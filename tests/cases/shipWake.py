#!/usr/bin/env python3
"""The shipWake tutorial (issue 18), shortened: its own Allrun on a copy at its own 2 cm,
in a basin cut from 2.4 to 1.6 m (the hull's bow reaches 1.3 m by 1 s), to 1 s, with
small frames (at 2.5 cm a particle weighs twice as much and sphFoam's thresholds, set for
2 cm, fill its budget). Checks that every
step ran and every write time has a frame and a VTK entry; that the hull's wall particles
are where its motion puts them; that no fluid particle is inside the hull; that the bow
wave stands above the water beside the hull; and that the whitewater comes from the hull
(along its track), not from the light sea.

usage: shipWake.py <bin dir> <source dir>
"""
import os
import re
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import (copy_tutorial, set_entry, field_values, run_allrun,  # noqa: E402
                       time_folders)
from checklist import Checklist  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SPACING = 0.02  # the tutorial's
END_TIME = 1.0
# The hull (tutorials/shipWake/constant/geometry/hull.obj, moved by sampleDict's translate
# and motion): 0.5 m long, half-beam 0.07 (1 - (2u/L)^2) at u from its middle, keel 0.07 m
# below the still water (0.2 m), deck 0.08 m above; its middle at x = 0.45 + 0.6 t, z = 0.4.
LENGTH, HALF_BEAM, KEEL, DECK, SPEED, X0, Z0 = 0.5, 0.07, 0.13, 0.28, 0.6, 0.45, 0.4
check = Checklist()


def inside_hull(p, t, inset):
    u = p[0] - (X0 + SPEED * t)
    if abs(u) >= LENGTH / 2 - inset:
        return False
    b = HALF_BEAM * (1 - (2 * u / LENGTH) ** 2)
    return abs(p[2] - Z0) < b - inset and KEEL + inset < p[1] < DECK - inset


def main():
    work = tempfile.mkdtemp(prefix="shipWake.")
    case = os.path.join(work, "shipWake")
    try:
        copy_tutorial(SOURCE, "shipWake", case)
        for name, old, new in [("sampleDict", "(2.39 0.6 0.79)", "(1.59 0.6 0.79)"),
                               ("sampleDict", "(2.4 0.6 0.8)", "(1.6 0.6 0.8)"),
                               ("foamDict", "(2.4 1 0.8)", "(1.6 1 0.8)")]:
            path = os.path.join(case, "system", name)
            text = open(path).read()
            if not check(old in text, "%s holds %s to shorten" % (name, old)):
                return check.summary()
            with open(path, "w") as f:
                f.write(text.replace(old, new))
        set_entry(os.path.join(case, "system", "controlDict"), "endTime", "%g" % END_TIME)
        set_entry(os.path.join(case, "system", "controlDict"), "writeInterval", "0.25")
        set_entry(os.path.join(case, "system", "renderDict"), "resolution", "(240 120)")
        ok, detail = run_allrun(case, BIN, SOURCE)
        if not check(ok, "Allrun: sample, solve, surface, foam, render, VTK", detail):
            return check.summary()
        times = time_folders(case)
        check(times == ["0", "0.25", "0.5", "0.75", "1"], "times 0 to 1 every 0.25 s", str(times))
        frames = os.listdir(os.path.join(case, "postProcessing", "sphRender", "side"))
        check(all("side_%s.png" % t in frames for t in times[1:]), "a frame for every time")
        pvd = open(os.path.join(case, "VTK", "fluid.pvd")).read()
        check(len(re.findall(r"<DataSet ", pvd)) == len(times), "VTK/fluid.pvd lists every time")

        start = field_values(os.path.join(case, "constant", "boundary", "hull", "positions"))
        mean0 = sum(q[0] for q in start) / len(start)
        for t in times[1:]:
            tv = float(t)
            hull = field_values(os.path.join(case, t, "hull", "positions"))
            mean = sum(q[0] for q in hull) / len(hull)
            # The body frame's positions plus velocity t (sphSample's translate is in them).
            check(abs(mean - (mean0 + SPEED * tv)) < 1e-4,
                  "t = %s: the hull's particles where its motion puts them (mean x %.4f m)"
                  % (t, mean))
            fluid = field_values(os.path.join(case, t, "fluid", "positions"))
            # Inside the hull by more than a fifth of a spacing: none (measured none in the
            # whole tutorial's 2.5 s but one at its very end).
            inside = sum(1 for q in fluid if inside_hull(q, tv, 0.2 * SPACING))
            check(inside == 0, "t = %s: no fluid particle inside the hull (%d)" % (t, inside))
            if tv < 0.5:
                continue
            # The bow wave: the highest particle just ahead of the bow against the highest
            # in a strip beside the hull towards the side wall. Measured at 2 cm: 10 to 22 mm
            # higher from 0.5 to 1 s here (11 to 22 mm to 2 s in the whole tutorial); held
            # to at least a quarter of a spacing.
            bow = X0 + SPEED * tv + LENGTH / 2

            def top(x0, x1, z0, z1):
                return max(q[1] for q in fluid if x0 < q[0] < x1 and z0 < q[2] < z1)
            ahead = top(bow, bow + 0.08, Z0 - 0.05, Z0 + 0.05)
            beside = top(bow - 0.35, bow - 0.15, 0.05, 0.2)
            check(ahead - beside > 0.25 * SPACING,
                  "t = %s: the bow wave stands %.1f mm above the water beside the hull"
                  % (t, 1000 * (ahead - beside)))
            # Whitewater where the hull went: within 0.2 m of its track, behind its bow
            # (measured 100% here, 99-100% in the whole tutorial; the light sea breaks
            # nowhere).
            white = field_values(os.path.join(case, t, "whitewater", "positions"))
            near = sum(1 for q in white if abs(q[2] - Z0) < 0.2 and q[0] < bow + 0.1)
            # More than a handful, so that the share means something (measured 385-804).
            check(len(white) > 20 and near >= 0.9 * len(white),
                  "t = %s: %d whitewater particles, %.0f%% along the hull's track"
                  % (t, len(white), 100.0 * near / max(len(white), 1)))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
