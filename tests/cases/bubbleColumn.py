#!/usr/bin/env python3
"""The bubbleColumn tutorial (issue 17) run whole by its own Allrun on a copy of
tutorials/bubbleColumn in a temporary directory (sphSample, sphSolve, sphRender, sphToVTK),
to 1 s with small frames. Checks that every step ran and every write time has a frame and a
VTK series entry; that the plume lifts the surface over the column above the tank's ends;
that every bubble bursts, the particle count of solverInfo.dat falling by the bubbles'
number and no more (no water leaves); and that the frames show bubbles while they rise and
none once they are gone.

usage: bubbleColumn.py <bin dir> <source dir>
"""
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import (copy_tutorial, set_entry, field_values, read_png, run_allrun,  # noqa: E402
                       time_folders)
from checklist import Checklist  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
END_TIME = 1.0
SPACING = 0.01
check = Checklist()


def red_share(path):
    """The share of a frame's pixels that are the bubbles' red (coolWarm's warm end)."""
    _, _, rows = read_png(path)
    pixels = [p for row in rows for p in row]
    return sum(1 for r, g, b in pixels if r > 80 and r > b + 50 and g < 40) / float(len(pixels))


def main():
    work = tempfile.mkdtemp(prefix="bubbleColumn.")
    case = os.path.join(work, "bubbleColumn")
    try:
        copy_tutorial(SOURCE, "bubbleColumn", case)
        set_entry(os.path.join(case, "system", "controlDict"), "endTime", "%g" % END_TIME)
        set_entry(os.path.join(case, "system", "controlDict"), "writeInterval", "0.08")
        set_entry(os.path.join(case, "system", "renderDict"), "resolution", "(360 360)")
        ok, detail = run_allrun(case, BIN, SOURCE)
        if not check(ok, "Allrun runs sphSample, sphSolve, sphRender, sphToVTK", detail):
            return check.summary()
        times = time_folders(case)
        frames = os.path.join(case, "postProcessing", "sphRender", "side")
        series = open(os.path.join(case, "VTK", "fluid.pvd")).read()
        check(len(times) == 14 and all(os.path.isfile(os.path.join(frames, "side_%s.png" % t))
                                      and 'timestep="%s"' % t in series for t in times),
              "a frame and a VTK series entry for each of the 14 write times",
              "%d times" % len(times))

        start = field_values(os.path.join(case, "0", "fluid", "phase"))
        bubbles = sum(1 for q in start if q == 1)
        # The surface over the column (x 0.12-0.18 m) against the ends (x < 0.04, > 0.26),
        # at the highest it reaches: measured 9.1 cm; three spacings stand clear of the
        # surface's own ripple (a spacing or so).
        lift = 0.0
        for t in times:
            x = field_values(os.path.join(case, t, "fluid", "positions"))
            phase = field_values(os.path.join(case, t, "fluid", "phase"))
            water = [p for p, q in zip(x, phase) if q == 0]
            over = max(p[1] for p in water if 0.12 < p[0] < 0.18)
            ends = max(p[1] for p in water if p[0] < 0.04 or p[0] > 0.26)
            lift = max(lift, over - ends)
        check(lift > 3 * SPACING, "the plume lifts the surface over the column %.1f cm above "
              "the tank's ends" % (100 * lift))

        last = field_values(os.path.join(case, times[-1], "fluid", "phase"))
        rows = [l.split() for l in open(os.path.join(case, "postProcessing", "sphSolve", "0",
                                                     "solverInfo.dat")) if l[0] != "#"]
        counts = [int(r[2]) for r in rows]
        check(sum(1 for q in last if q == 1) == 0 and counts[0] == len(start)
              and counts[-1] == len(start) - bubbles and len(last) == counts[-1],
              "every bubble burst: solverInfo's particles fall from %d to %d, by the %d "
              "bubbles" % (counts[0], counts[-1], bubbles))

        # While they rise (0.16 s) the bubbles' red (about (100-120, 2, 15-35) lit) shows
        # between the water's particles: measured 0.31% of these frames' pixels (0.4% of the
        # tutorial's), so 0.2% is two thirds of it; at the end there is none (the tank's
        # grey, the water's blue and the sky hold no such red).
        early, late = red_share(os.path.join(frames, "side_0.16.png")), \
            red_share(os.path.join(frames, "side_%s.png" % times[-1]))
        check(early > 0.002 and late == 0,
              "the frames show the bubbles while they rise (%.2f%% of the pixels at 0.16 s) "
              "and none at %s s" % (100 * early, times[-1]))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
