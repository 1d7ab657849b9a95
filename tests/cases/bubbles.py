#!/usr/bin/env python3
"""Two-way air bubbles (the bubbles model, issue 17) through sphSample and sphSolve, with the
tutorial's settings at 1 cm spacing: a column of bubbles (a seeded 15% of the lattice points
of a box at the bottom of a water tank, sampled with `fraction`) released at depth

- rises at the model's riseSpeed through the water around it (the velocity of each bubble
  with water all around it less its water neighbours' mean, within 20% of 0.25 m/s);
- drags the water up with it and lifts the surface above it above the rest of the tank;
- bursts at the surface: no bubble is left, and the water level (where the SPH density
  falls to half the rest density, over the tank's columns) falls back by the bubbles'
  volume, N d^3 over the tank's area.

A restart across the bursts writes the same bytes. DFSPH refuses the case in one line
naming fluidProperties' key.

usage: bubbles.py <bin dir> <source dir>
"""
import filecmp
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
SPACING = 0.01
H = 2 * SPACING  # the kernel's support
WIDTH, DEPTH, THICK = 0.2, 0.2, 0.08  # tank x, water depth y, tank z (m)
RISE = 0.25
END = 1.5
check = Checklist()


def make_case(root, solver):
    copy_tutorial(SOURCE, "damBreak", root)
    sample = os.path.join(root, "system", "sampleDict")
    edit_once(sample, r"^particleSpacing 0\.05;", "particleSpacing %g;\nlatticeOrigin (0 0 0);"
              % SPACING)
    edit_once(sample, r"^domain\s*\{.*?\}", "domain { min (-0.05 -0.05 -0.05); max (%g 0.45 %g); }"
              % (WIDTH + 0.05, THICK + 0.05))
    # The bubbles first: the water region after them fills the points they leave.
    edit_once(sample, r"^fluid\s*\{.*?^\}", """fluid
{
    bubbles { type box; min (0.07 0.005 0.005); max (0.13 0.08 %g); phase air; fraction 0.15; }
    water { type box; min (0 0 0); max (%g %g %g); phase water; }
}""" % (THICK - 0.005, WIDTH, DEPTH, THICK))
    edit_once(sample, r"^boundaries\s*\{.*?^\}", "boundaries { tank { type box; min (0 0 0); "
              "max (%g 0.4 %g); inverted true; } }" % (WIDTH, THICK))
    with open(os.path.join(root, "constant", "fluidProperties"), "w") as f:
        f.write("FoamFile { version 2.0; format ascii; class dictionary; object fluidProperties; }\n"
                "phases (water air);\nwater { rho0 1000; nu 1e-6; }\nair { rho0 1.2; nu 1.5e-5; }\n")
    control = os.path.join(root, "system", "controlDict")
    edit_once(control, r"^endTime .*?;", "endTime %g;" % END)
    edit_once(control, r"^writeInterval .*?;", "writeInterval 0.05;")
    edit_once(os.path.join(root, "system", "sphSchemes"), r"(epsilon\s+0\.05;[^}]*\})",
              r"\1\n    air { type bubbles; phase air; riseSpeed %g; }" % RISE)
    if solver != "SESPH":
        solution = os.path.join(root, "system", "sphSolution")
        text = swap_block(open(solution).read(), "pressureSolver",
                          "pressureSolver { type %s; }" % solver)
        open(solution, "w").write(text)


def run(app, root):
    # One thread: ctest runs tests side by side (see surfaceTension.py).
    return subprocess.run([os.path.join(BIN, app), "-case", root, "-noBanner", "-threads", "1"],
                          capture_output=True, text=True, timeout=900)


def kernel(r):
    """The cubic spline of support H (the solver's default kernel), 1/m^3."""
    q, s = r / H, 8 / (math.pi * H ** 3)
    if q <= 0.5:
        return s * (6 * (q ** 3 - q ** 2) + 1)
    return s * 2 * (1 - q) ** 3 if q < 1 else 0.0


class Cells:
    """The particles of a time by cell of the kernel's support, for neighbour sums."""

    def __init__(self, points):
        self.cells = {}
        for i, p in enumerate(points):
            self.cells.setdefault(self.key(p), []).append(i)
        self.points = points

    @staticmethod
    def key(p):
        return tuple(int(math.floor(c / H)) for c in p)

    def near(self, q):
        c = self.key(q)
        for a in (-1, 0, 1):
            for b in (-1, 0, 1):
                for d in (-1, 0, 1):
                    for i in self.cells.get((c[0] + a, c[1] + b, c[2] + d), ()):
                        r = math.dist(q, self.points[i])
                        if r < H:
                            yield i, r


def level(root, time):
    """The mean over the tank's inner columns of the height where the SPH colour V sum_j W
    falls to one half: the water's surface, whatever its particles' order."""
    x = field_values(os.path.join(root, time, "fluid", "positions"))
    cells = Cells(x)
    heights = []
    # Columns a support clear of the walls, whose kernel would reach behind them.
    n, m = int(round(WIDTH / SPACING)), int(round(THICK / SPACING))
    for a in range(2, n - 2):
        for b in range(2, m - 2):
            xc, zc = SPACING * (a + 0.5), SPACING * (b + 0.5)
            lo, hi = 0.5 * DEPTH, 0.4
            for _ in range(20):
                y = 0.5 * (lo + hi)
                density = sum(kernel(r) for _, r in cells.near((xc, y, zc))) * SPACING ** 3
                lo, hi = (y, hi) if density >= 0.5 else (lo, y)
            heights.append(lo)
    return sum(heights) / len(heights)


def relative_rise(root, time):
    """The mean vertical velocity, less their water neighbours' (W-weighted), of the bubbles
    with water all around them (their water neighbours weigh at least 90% of a full
    neighbourhood, sum_j W_ij = 1 / d^3 - W(0)): those the drag holds at riseSpeed; one with
    less water is dragged less and rises faster (DispersedBubbles)."""
    d = os.path.join(root, time, "fluid")
    x, u = field_values(os.path.join(d, "positions")), field_values(os.path.join(d, "U"))
    phase = field_values(os.path.join(d, "phase"))
    cells = Cells(x)
    rises = []
    for i, p in enumerate(x):
        if phase[i] != 1:
            continue
        w = [(kernel(r), u[j][1]) for j, r in cells.near(p) if phase[j] == 0]
        total = sum(k for k, _ in w)
        if total >= 0.9 * (SPACING ** -3 - kernel(0)):
            rises.append(u[i][1] - sum(k * v for k, v in w) / total)
    return (sum(rises) / len(rises) if rises else 0.0), len(rises)


def main():
    work = tempfile.mkdtemp(prefix="bubbles.")
    try:
        root = os.path.join(work, "column")
        make_case(root, "SESPH")
        ok = True
        for app in ("sphSample", "sphSolve"):
            p = run(app, root)
            ok = ok and check(p.returncode == 0, "%s runs" % app, p.stderr[-2000:])
        if ok:
            start = field_values(os.path.join(root, "0", "fluid", "phase"))
            bubbles = sum(1 for q in start if q == 1)
            # 15% of the box's 315 cm^3, about 300 lattice points: binomial 45 +- 6 (measured
            # 36, seeded); four deviations either side.
            check(20 < bubbles < 70, "sphSample scatters %d bubbles through the water" % bubbles)
            # While they rise (0.1-0.3 s, before the first reach the surface).
            rise = [relative_rise(root, t) for t in ("0.1", "0.2", "0.3")]
            mean = sum(r * n for r, n in rise) / max(1, sum(n for _, n in rise))
            # The drag balances buoyancy at riseSpeed for a bubble with water all around it
            # (measured 0.242-0.279 m/s over the three times, 0.265 in all); 20% allows for
            # the bubbles counted that have a tenth of their neighbours' weight in air.
            check(abs(mean / RISE - 1) < 0.2,
                  "the bubbles rise %.3f m/s faster than the water around them (riseSpeed %g)"
                  % (mean, RISE))
            # The surface over the column against the tank's ends while the column rises.
            x = field_values(os.path.join(root, "0.4", "fluid", "positions"))
            phase = field_values(os.path.join(root, "0.4", "fluid", "phase"))
            top = {}
            for p, q in zip(x, phase):
                if q == 0:
                    c = int(p[0] // SPACING)
                    top[c] = max(top.get(c, 0.0), p[1])
            over = max(top[c] for c in top if 7 <= c <= 12)
            ends = max(max(top[c] for c in top if c <= 2), max(top[c] for c in top if c >= 17))
            # Measured 4.5 cm over the column against the ends (0.229 and 0.184 m).
            check(over > ends + 2 * SPACING,
                  "the column lifts the surface above it: %.3f m against %.3f m at the ends"
                  % (over, ends))
            left = [q for q in field_values(os.path.join(root, "%g" % END, "fluid", "phase"))
                    if q == 1]
            check(not left, "every bubble burst at the surface (%d left)" % len(left))
            # The level at 0.05 s (the bubbles still deep) and over the last 0.5 s: the water
            # falls back by the bubbles' volume. Measured 22% short of it here, 6% over on a
            # tank of 0.3 x 0.1 m: the plume leaves a circulation that holds the middle of
            # the surface 3-4 mm above the ends at the end, and the inner columns, which the
            # measure takes (the kernel reaches behind the walls at the others), see more of
            # the middle. 40% still tells a bubble that displaced nothing (no fall) or
            # twice its volume.
            expected = bubbles * SPACING ** 3 / (WIDTH * THICK)
            late = [level(root, "%g" % t) for t in (END - 0.5, END - 0.25, END)]
            fall = level(root, "0.05") - sum(late) / len(late)
            check(abs(fall / expected - 1) < 0.4,
                  "the level falls back by the bubbles' volume: %.2f mm (%d bubbles over the "
                  "tank: %.2f mm)" % (1000 * fall, bubbles, 1000 * expected))

            # A restart across bursts: from 0.3 s (before the first) to 0.6 s (after most)
            # writes the bytes the run that went on wrote; the leaving particles are gone
            # from the written times, which are all a restart reads.
            again = os.path.join(work, "restart")
            shutil.copytree(root, again, ignore=lambda d, names: [
                n for n in names if d == root and re.match(r"^[0-9.]+$", n) and float(n) > 0.3])
            edit_once(os.path.join(again, "system", "controlDict"), r"^endTime .*?;",
                      "endTime 0.6;")
            p = run("sphSolve", again)
            fluid = os.path.join(root, "0.6", "fluid")
            same = p.returncode == 0 and all(
                filecmp.cmp(os.path.join(fluid, f), os.path.join(again, "0.6", "fluid", f),
                            shallow=False) for f in os.listdir(fluid))
            check(same, "a restart from 0.3 s across the bursts writes 0.6 s bit for bit",
                  p.stderr[-1500:])

        root = os.path.join(work, "dfsph")
        make_case(root, "DFSPH")
        run("sphSample", root)
        p = run("sphSolve", root)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        check(p.returncode == 1 and len(lines) == 1 and "constant/fluidProperties:" in lines[0]
              and "air/rho0" in lines[0] and "DFSPH cannot carry" in lines[0],
              "DFSPH refuses bubbles in one line naming fluidProperties' key", p.stderr[-1500:])
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
