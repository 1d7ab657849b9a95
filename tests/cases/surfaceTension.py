#!/usr/bin/env python3
"""Surface tension and adhesion (akinci2013, issue 17) through sphSample, sphSolve and
sphSurface, with every pressure solver:

- a cube of water without gravity pulls itself into a sphere: the sphericity of the surface
  sphSurface makes from it rises from the cube's 0.85 (its edges rounded by the kernel; a
  sharp cube is 0.806) to above 0.98 (a marching-cubes sphere of 6 spacings' radius is
  0.995), while without the model the cube stays a cube (below 0.9);
- the cube's centre of mass stays put (the pair forces are antisymmetric);
- a drop on a plate spreads the wider the stronger the adhesion beta: its footprint grows
  and the contact angle of the spherical cap falls; the angles are printed.

usage: surfaceTension.py <bin dir> <source dir>
"""
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import copy_tutorial, edit_once, read_field, sphericity, swap_block  # noqa: E402
from checklist import Checklist  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SPACING = 0.01
SOLVERS = ["SESPH", "DFSPH", "IISPH", "PCISPH", "PBF", "ISPH"]
check = Checklist()


def make_case(root, fluid, walls, gravity, tension, solver, end_time):
    """The damBreak tutorial with `fluid` (a shape) in an open domain, `walls` (a
    boundaries block or ""), `gravity`, the tension model (or None) and `solver`."""
    copy_tutorial(SOURCE, "damBreak", root)
    sample = os.path.join(root, "system", "sampleDict")
    edit_once(sample, r"^particleSpacing 0\.05;", "particleSpacing %g;" % SPACING)
    edit_once(sample, r"^domain\s*\{.*?\}",
              "domain { min (-0.2 -0.05 -0.2); max (0.2 0.3 0.2); }")
    edit_once(sample, r"type    box;\s*min\s+\([^)]*\);\s*max\s+\([^)]*\);", fluid)
    edit_once(sample, r"^boundaries\s*\{.*?^\}", walls)
    edit_once(os.path.join(root, "constant", "g"), r"value\s+\([^)]*\);",
              "value %s;" % gravity)
    control = os.path.join(root, "system", "controlDict")
    edit_once(control, r"^endTime .*?;", "endTime %g;" % end_time)
    edit_once(control, r"^writeInterval .*?;", "writeInterval %g;" % end_time)
    edit_once(os.path.join(root, "system", "surfaceDict"), r"^particleRadius .*?;",
              "particleRadius %g;" % (0.5 * SPACING))
    if tension:
        edit_once(os.path.join(root, "system", "sphSchemes"), r"(epsilon\s+0\.05;[^}]*\})",
                  r"\1\n    tension { %s }" % tension)
    solution = os.path.join(root, "system", "sphSolution")
    block = "pressureSolver { type %s; }" % solver
    if solver == "SESPH":
        block = ("pressureSolver { type SESPH; equationOfState { type tait; soundSpeed 10; "
                 "gamma 7; } }")
    text = swap_block(open(solution).read(), "pressureSolver", block)
    if solver == "PCISPH":
        # At the tutorial's 5 ms PCISPH's iterations stall at the pulled-in surface (100
        # iterations, 9-15% density error) and fling a surface particle off; 2 ms holds.
        text = re.sub(r"maxDeltaT\s+[^;]+;", "maxDeltaT 0.002;", text)
    open(solution, "w").write(text)


def run(app, root, *args):
    # One thread: ctest runs tests side by side, and OpenMP threads that wait on a
    # descheduled partner make a loaded machine many times slower.
    p = subprocess.run([os.path.join(BIN, app), "-case", root, "-noBanner", "-threads", "1"]
                       + list(args), capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        print(p.stdout[-1500:] + p.stderr[-1500:])
    return p


def positions(root, time):
    _, v, _ = read_field(os.path.join(root, time, "fluid", "positions"))
    return [v[3 * i:3 * i + 3] for i in range(len(v) // 3)]


def centre(points):
    return [sum(p[i] for p in points) / len(points) for i in range(3)]


def cap(points):
    """Footprint radius, height and contact angle 2 atan(h / a) of a drop resting on y = 0
    as a spherical cap (particle centres padded by half a spacing)."""
    low = min(p[1] for p in points)
    top = max(p[1] for p in points)
    c = centre(points)
    a = max(math.hypot(p[0] - c[0], p[2] - c[2]) for p in points
            if p[1] < low + 0.5 * SPACING) + 0.5 * SPACING
    h = top - low + SPACING
    return a, h, math.degrees(2 * math.atan(h / a))


CUBE = "type box; min (-0.05 0.05 -0.05); max (0.05 0.15 0.05);"
TENSION = "type akinci2013; gamma 1;"


def main():
    work = tempfile.mkdtemp(prefix="surfaceTension.")
    try:
        # A cube without gravity: 1000 particles, half a second (it is round after 0.3 s).
        for solver, tension in [(s, TENSION) for s in SOLVERS] + [("DFSPH", None)]:
            name = solver + ("" if tension else "-none")
            root = os.path.join(work, "cube-" + name)
            make_case(root, CUBE, "", "(0 0 0)", tension, solver, 0.5)
            ok = all(run(app, root).returncode == 0 for app in ("sphSample", "sphSolve"))
            ok = ok and run("sphSurface", root, "-time", "0,0.5").returncode == 0
            if not check(ok, name + ": sample, solve and surface run"):
                continue
            before = sphericity(os.path.join(root, "0", "surface", "surface.ply"))
            after = sphericity(os.path.join(root, "0.5", "surface", "surface.ply"))
            if tension:
                check(before < 0.9 and after > 0.98,
                      "%s: the cube pulls itself into a sphere (sphericity %.3f -> %.3f)"
                      % (name, before, after))
                # The pair forces cancel but for float rounding (measured below 1e-6 m); a
                # tenth of a spacing would be a net force on the drop.
                drift = math.dist(centre(positions(root, "0")), centre(positions(root, "0.5")))
                check(drift < 0.1 * SPACING, "%s: its centre of mass stays (moved %.2g m)"
                      % (name, drift))
            else:
                check(after < 0.9, "without surface tension the cube stays a cube "
                      "(sphericity %.3f -> %.3f)" % (before, after))

        # A drop of radius 5 spacings resting on a plate, adhesion off, weak and strong.
        plate = ("boundaries { plate { type box; min (-0.15 -0.03 -0.15); max (0.15 0 0.15); }"
                 " }")
        drop = "type sphere; centre (0 0.055 0); radius 0.05;"
        caps = []
        for beta in (0, 4, 16):
            root = os.path.join(work, "plate-%g" % beta)
            make_case(root, drop, plate, "(0 -9.81 0)", TENSION + " beta %g;" % beta, "DFSPH", 1)
            ok = all(run(app, root).returncode == 0 for app in ("sphSample", "sphSolve"))
            if check(ok, "drop on a plate, beta %g: sample and solve run" % beta):
                caps.append(cap(positions(root, "1")))
                print("beta %g: footprint radius %.4f m, height %.4f m, contact angle %.0f deg"
                      % ((beta,) + caps[-1]))
        if len(caps) == 3:
            # Measured 50, 44 and 33 degrees: a spacing more or less of footprint moves the
            # cap estimate by about 5 degrees, so the strongest adhesion must take 15 off.
            check(caps[0][0] < caps[1][0] < caps[2][0] and caps[0][2] > caps[2][2] + 15,
                  "stronger adhesion spreads the drop wider, with a smaller contact angle")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
