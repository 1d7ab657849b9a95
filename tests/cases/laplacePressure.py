#!/usr/bin/env python3
"""Laplace's pressure jump of a resting drop under the pairwise surface tension model
(issue 17) through sphSample and sphSolve: a drop of water (sigma 0.0728 N/m) of 10
spacings' radius, without gravity; from 0.15 s (once the start's ringing has died down) to
0.6 s, the pressure inside, plus the pair forces' own pressure (their virial, negative: the
cohesion every pair-force model adds to the fluid's), stays near 2 sigma / R. It drifts
down as it goes (15.3 Pa at 0.15 s, 12.6 at 0.6; 11.8 at 0.8 in a run written every
0.025 s: the particles' order inside the drop keeps changing); a drop of 6 spacings drifts
from 31 to -3 Pa in 0.6 s and is not held to Laplace here (docs/sphSolve.md).

usage: laplacePressure.py <bin dir> <source dir>
"""
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import copy_tutorial, edit_once, field_values, swap_block  # noqa: E402
from checklist import Checklist  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SPACING = 0.001
SIGMA = 0.0728
RHO0 = 1000.0
H = 2 * SPACING  # the kernel's default support, the pair force's range
END, WRITE, SETTLED = 0.6, 0.05, 0.15
check = Checklist()


def make_case(root, radius):
    """The damBreak tutorial's settings (viscosity, XSPH) with a drop of `radius` alone in
    space and SESPH stiff enough (c = 10 m/s) that the cohesive pressure compresses it by
    0.3% only."""
    copy_tutorial(SOURCE, "damBreak", root)
    sample = os.path.join(root, "system", "sampleDict")
    edit_once(sample, r"^particleSpacing 0\.05;", "particleSpacing %g;" % SPACING)
    edit_once(sample, r"^domain\s*\{.*?\}",
              "domain { min (-0.02 -0.02 -0.02); max (0.02 0.02 0.02); }")
    edit_once(sample, r"type    box;\s*min\s+\([^)]*\);\s*max\s+\([^)]*\);",
              "type sphere; centre (0 0 0); radius %g;" % radius)
    edit_once(sample, r"^boundaries\s*\{.*?^\}", "")
    edit_once(os.path.join(root, "constant", "g"), r"value\s+\([^)]*\);", "value (0 0 0);")
    control = os.path.join(root, "system", "controlDict")
    edit_once(control, r"^endTime .*?;", "endTime %g;" % END)
    edit_once(control, r"^writeInterval .*?;", "writeInterval %g;" % WRITE)
    edit_once(os.path.join(root, "system", "sphSchemes"), r"(epsilon\s+0\.05;[^}]*\})",
              r"\1\n    tension { type pairwise; sigma %g; }" % SIGMA)
    solution = os.path.join(root, "system", "sphSolution")
    text = swap_block(open(solution).read(), "pressureSolver",
                      "pressureSolver { type SESPH; equationOfState { type tait; soundSpeed 10; "
                      "gamma 7; } }")
    open(solution, "w").write(text)


def strength():
    """s (N) for SIGMA: the lattice sum of the model's documentation (PairwiseSurfaceTension),
    sigma = -(s / 2 d^3) sum_{r_z > 0} u(|r|) r_z, u(r) = -(1 + sin(k r)) / k."""
    k = 1.5 * math.pi / H
    n = int(math.ceil(H / SPACING))
    total = 0.0
    for a in range(-n, n + 1):
        for b in range(-n, n + 1):
            for c in range(1, n + 1):
                r = SPACING * math.sqrt(a * a + b * b + c * c)
                if r < H:
                    total += -(1 + math.sin(k * r)) / k * SPACING * c
    return SIGMA / (-total / (2 * SPACING ** 3))


def inner_pressures(root, time, radius, s):
    """The mean solver pressure and the mean pair-force virial (1 / 6 V_i) sum_j s phi r_ij
    of the particles within half the radius of the drop's centre."""
    d = os.path.join(root, time, "fluid")
    x = field_values(os.path.join(d, "positions"))
    p = field_values(os.path.join(d, "p"))
    rho = field_values(os.path.join(d, "rho"))
    centre = [sum(v[i] for v in x) / len(x) for i in range(3)]
    cells = {}
    for j, v in enumerate(x):
        cells.setdefault(tuple(int(math.floor(c / H)) for c in v), []).append(j)
    k = 1.5 * math.pi / H
    pressure, virial, count = 0.0, 0.0, 0
    for i, v in enumerate(x):
        if math.dist(v, centre) > 0.5 * radius:
            continue
        cell = tuple(int(math.floor(c / H)) for c in v)
        w = 0.0
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in cells.get((cell[0] + dx, cell[1] + dy, cell[2] + dz), ()):
                        r = math.dist(v, x[j])
                        if 0 < r < H:
                            w += s * math.cos(k * r) * r
        pressure += p[i]
        virial += w * rho[i] / (6 * RHO0 * SPACING ** 3)
        count += 1
    return pressure / count, virial / count


def main():
    work = tempfile.mkdtemp(prefix="laplacePressure.")
    s = strength()
    try:
        spacings = 10
        radius = spacings * SPACING
        root = os.path.join(work, "drop%d" % spacings)
        make_case(root, radius)
        ok = True
        for app in ("sphSample", "sphSolve"):
            # One thread: ctest runs tests side by side (see surfaceTension.py).
            p = subprocess.run([os.path.join(BIN, app), "-case", root, "-noBanner",
                                "-threads", "1"], capture_output=True, text=True, timeout=900)
            ok = ok and check(p.returncode == 0, "drop of %d spacings: %s runs"
                              % (spacings, app), p.stderr[-1500:])
        if ok:
            times = sorted((t for t in os.listdir(root) if re.match(r"^[0-9.]+$", t)
                            and float(t) >= SETTLED - 1e-9), key=float)
            laplace = 2 * SIGMA / radius
            jumps = []
            for t in times:
                solver, cohesive = inner_pressures(root, t, radius, s)
                jumps.append(solver + cohesive)
            # Measured 15.3 Pa at 0.15 s falling to 12.6 at 0.6 (+5% to -14% of Laplace's
            # 14.6), the cohesive pressure (-295 Pa, 20 times the jump) steady to 0.3%: 25%
            # holds that drift and tells a sigma off by a quarter, or a jump of the wrong
            # sign, from Laplace's.
            check(all(abs(j / laplace - 1) < 0.25 for j in jumps),
                  "drop of %d spacings: pressure jump %.1f Pa at %s s to %.1f Pa at %s s "
                  "against Laplace's 2 sigma / R = %.1f Pa"
                  % (spacings, jumps[0], times[0], jumps[-1], times[-1], laplace))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
