#!/usr/bin/env python3
"""The twoFluids tutorial (issue 17), coarse, run whole by its own Allrun on a copy of
tutorials/twoFluids in a temporary directory (sphSample, sphSolve, sphRender, sphToVTK) at
1.25 times its spacing, to 1.6 s, with small frames. Checks that every step ran and every write
time has a frame and a VTK series entry; that the kick makes the oil and water slosh (the
surface at the far wall rises above its still level); that the layers stay layered and
each phase keeps its volume; and that the frames show both phases in their own colours.

usage: twoFluids.py <bin dir> <source dir>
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
# 1.25 times the tutorial's spacing: half its particles, eight across the tank's depth (at
# twice the spacing, three, and the sampled water loses half its volume to the walls' gap).
SPACING = 0.0125
END_TIME = 1.6
RHO0 = {0: 1000.0, 1: 850.0}
STILL = {0: 0.1, 1: 0.165}  # the still tops of the water and of the oil, m
check = Checklist()


def main():
    work = tempfile.mkdtemp(prefix="twoFluids.")
    case = os.path.join(work, "twoFluids")
    try:
        copy_tutorial(SOURCE, "twoFluids", case)
        set_entry(os.path.join(case, "system", "sampleDict"), "particleSpacing", "%g" % SPACING)
        set_entry(os.path.join(case, "system", "controlDict"), "endTime", "%g" % END_TIME)
        set_entry(os.path.join(case, "system", "controlDict"), "writeInterval", "0.08")
        set_entry(os.path.join(case, "system", "renderDict"), "resolution", "(240 100)")
        ok, detail = run_allrun(case, BIN, SOURCE)
        if not check(ok, "Allrun runs sphSample, sphSolve, sphRender and sphToVTK", detail):
            return check.summary()
        times = time_folders(case)
        frames = os.path.join(case, "postProcessing", "sphRender", "side")
        series = open(os.path.join(case, "VTK", "fluid.pvd")).read()
        check(len(times) == 21 and all(os.path.isfile(os.path.join(frames, "side_%s.png" % t))
                                      and 'timestep="%s"' % t in series for t in times),
              "a frame and a VTK series entry for each of the 21 write times",
              "%d times" % len(times))

        # The far wall is at x = 0.6 m plus the tank's stroke (0.08 m) once it has moved;
        # the kick piles the fluid there, then it swings back.
        highest = 0.0
        for t in times:
            x = field_values(os.path.join(case, t, "fluid", "positions"))
            wall = 0.6 + 0.08 * min(float(t) / 0.6, 1.0)
            near = [p[1] for p in x if p[0] > wall - 3 * SPACING]
            highest = max(highest, max(near))
        # Still, the top particle lies half a spacing below the oil's top; the kick (0.27
        # m/s at mid-stroke) raises the far side by several centimetres (measured: to
        # 0.216 m at 0.8 s, two spacings above the still surface being 0.19 m).
        check(highest > STILL[1] + 2 * SPACING,
              "the kick sloshes the layers: the surface at the far wall rose to %.3f m "
              "(still: %.3f m)" % (highest, STILL[1]))

        last = times[-1]
        d = os.path.join(case, last, "fluid")
        x = field_values(os.path.join(d, "positions"))
        phase = field_values(os.path.join(d, "phase"))
        rho = field_values(os.path.join(d, "rho"))
        start = field_values(os.path.join(case, "0", "fluid", "phase"))
        heights = {k: [p[1] for p, q in zip(x, phase) if q == k] for k in (0, 1)}
        mean = {k: sum(v) / len(v) for k, v in heights.items()}
        # Still, the mean heights are 0.055 and 0.136 m (measured 0.058 and 0.134 at 1.6 s):
        # the oil stays on top, its mean a good 5 cm above the water's.
        check(mean[1] > mean[0] + 0.05,
              "the oil stays on the water: mean heights %.3f and %.3f m" % (mean[1], mean[0]))
        # Each phase's volume, its particles' masses over their densities (the free
        # surface's particles, which lack neighbours, counted at their rest volume, as in
        # twoPhases.py): within 1% (SESPH here, c = 15 m/s, compresses 0.7% at the bottom).
        for k, name in ((0, "water"), (1, "oil")):
            volume = sum(RHO0[k] / max(r, RHO0[k]) for q, r in zip(phase, rho) if q == k)
            cells = sum(1 for q in start if q == k)
            check(abs(volume / cells - 1) < 0.01,
                  "%s keeps its volume (%.4f of its start at %s s)" % (name, volume / cells, last))

        # coolWarm over (0 1): water blue, oil red.
        _, _, rows = read_png(os.path.join(frames, "side_%s.png" % last))
        pixels = [p for row in rows for p in row]
        blue = sum(1 for r, g, b in pixels if b > r + 60)
        red = sum(1 for r, g, b in pixels if r > b + 60)
        # The water fills about a sixth of the frame and the oil a tenth; 3% each is more
        # than the tank's grey or the sky's gradient could give.
        check(blue > 0.03 * len(pixels) and red > 0.03 * len(pixels),
              "the last frame shows the water blue (%.0f%% of the pixels) and the oil red "
              "(%.0f%%)" % (100.0 * blue / len(pixels), 100.0 * red / len(pixels)))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
