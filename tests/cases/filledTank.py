#!/usr/bin/env python3
"""The first case most users write: water filled to the walls of its tank. sphSample's
default gap keeps the fluid the distance the wall particles need (wallClearance, 0.9
spacing), so every pressure solver starts it quietly, whatever the tank's shape.

For each wall shape (box, vertical cylinder, sphere, closed triangle mesh) the tank is
filled to a level with a region that touches the walls and the floor, and each of the five
pressure solvers runs it 0.3 s at the tutorials' spacing-to-support ratio and viscosity.
Water at rest in a tank is the reference (hydrostatic rest state): nothing may leak, the
run must not blow up, and the fluid must stay nearly at rest. Then a dam break whose column
touches three walls must run without a leak, and a jet through a thin wall must stop as a
blow-up once 5% of the fluid is behind it. A smaller explicit gap that leaves particles
crowding a wall must be a warning naming their count.

Usage: filledTank.py BINDIR SOURCEDIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import copy_tutorial, swap_block  # noqa: E402
from checklist import Checklist  # noqa: E402

check = Checklist()


SPACING = 0.05
SOLVERS = ["SESPH", "DFSPH", "IISPH", "PCISPH", "PBF"]

# The tank of each shape (inverted: the fluid side is inside) and the fluid region that
# fills it to y = 0.3 m, touching every wall below that level.
BOX = "type box; min (0 0 0); max (0.6 0.6 0.6);"
CYLINDER = "type cylinder; point1 (0.3 0 0.3); point2 (0.3 0.6 0.3); radius 0.3;"
SPHERE = "type sphere; centre (0.3 0.3 0.3); radius 0.3;"
MESH = 'type mesh; file "constant/geometry/tank.stl";'
LEVEL = "type box; min (-1 -1 -1); max (2 0.3 2);"

TANKS = {
    "box": BOX,
    "cylinder": CYLINDER,
    "sphere": SPHERE,
    "mesh": MESH,
}


def cube_stl(lo, hi, open_top=False):
    """An ascii STL of the outward-oriented box [lo, hi]^3, closed or without its top."""
    corners = [(x, y, z) for x in (lo, hi) for y in (lo, hi) for z in (lo, hi)]
    # Each face as two triangles, counter-clockwise seen from outside; the top (y = hi) last.
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (0, 2, 6, 4), (1, 5, 7, 3), (2, 3, 7, 6)]
    lines = ["solid tank"]
    for a, b, c, d in faces[:5] if open_top else faces:
        for tri in ((a, b, c), (a, c, d)):
            lines.append("facet normal 0 0 0\nouter loop")
            for v in tri:
                lines.append("vertex %g %g %g" % corners[v])
            lines.append("endloop\nendfacet")
    lines.append("endsolid tank")
    return "\n".join(lines) + "\n"


def sample_dict(tank, fluid, gap=None, velocity="0 0 0", layers=2):
    return """FoamFile { version 2.0; format ascii; class dictionary; object sampleDict; }
particleSpacing %g;
lattice cubic;
kernelSupport %g;
%s
domain { min (-0.1 -0.1 -0.1); max (0.7 0.7 0.7); }
fluid { water { %s phase water; U (%s); } }
boundaries { tank { %s inverted true; layers %d; } }
""" % (SPACING, 2 * SPACING, "" if gap is None else "gap %g;" % gap, fluid, velocity, tank, layers)


def filled_region(tank):
    """The tank's own shape cut at the level: the fluid touches every wall below it."""
    return "type intersection; shapes { a { %s } b { %s } }" % (tank, LEVEL)


def make_case(root, source, tank, fluid, solver, end_time, **sampling):
    copy_tutorial(source, "damBreak", root)
    os.makedirs(os.path.join(root, "constant", "geometry"), exist_ok=True)
    with open(os.path.join(root, "constant", "geometry", "tank.stl"), "w") as f:
        f.write(cube_stl(0.0, 0.6))
    with open(os.path.join(root, "system", "sampleDict"), "w") as f:
        f.write(sample_dict(tank, fluid, **sampling))
    path = os.path.join(root, "system", "controlDict")
    with open(path) as f:
        control = f.read()
    control = re.sub(r"^endTime\s+[^;]+;", "endTime %g;" % end_time, control, flags=re.M)
    control = re.sub(r"^writeInterval\s+[^;]+;", "writeInterval 0.1;", control, flags=re.M)
    with open(path, "w") as f:
        f.write(control)
    if solver != "SESPH":
        # The tutorial's file with its SESPH block swapped for the solver's defaults.
        path = os.path.join(root, "system", "sphSolution")
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(swap_block(text, "pressureSolver", "pressureSolver { type %s; }" % solver))


def run(bindir, app, root):
    return subprocess.run([os.path.join(bindir, app), "-case", root], capture_output=True,
                          text=True, timeout=600)


STEP = re.compile(r"^Time = \S+\s.*maxU = (\S+)\s+leaked = (\d+)", re.M)


def solve_and_measure(bindir, root):
    """(sphSolve's result, the largest maxU of any step, the last step's leak count)."""
    p = run(bindir, "sphSolve", root)
    steps = STEP.findall(p.stdout)
    peak = max((float(u) for u, _ in steps), default=float("inf"))
    leaked = int(steps[-1][1]) if steps else -1
    return p, peak, leaked


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    bindir, source = sys.argv[1], sys.argv[2]
    work = tempfile.mkdtemp(prefix="filledTank-")
    try:
        # Water at rest, 0.3 m deep: a free fall from the level to the floor would reach
        # sqrt(2 g h) = 2.4 m/s; a start-up blast from walls crowded by a lattice filled to
        # them reaches 40 m/s in the first step (measured at gap s/2). In the box the lattice
        # starts one spacing from the flat walls, at the rest density, and only relaxes
        # against the free surface: 0.2-0.45 m/s measured for the five solvers, bound 0.6.
        # Curved and Poisson-sampled walls cannot all stand a spacing from a lattice: their
        # layer starts 0.9-1.9 spacings away and settles onto them, splashing at up to
        # 3.2 m/s (SESPH in the mesh box; 0.7-2.1 for the iterative solvers). The bound there
        # is the free fall through the whole depth plus half for the splash, 3.6 m/s: an
        # order of magnitude under a blast.
        rest_bound = {"box": 0.6, "cylinder": 3.6, "sphere": 3.6, "mesh": 3.6}
        # Poisson-disk walls are irregular: at the mesh box's edges one particle of 607 slips
        # behind a wall in 0.3 s under four of the five solvers (known, see the mesh sampler).
        # The analytic walls hold every particle.
        leak_bound = {"box": 0, "cylinder": 0, "sphere": 0, "mesh": 3}
        for shape, tank in TANKS.items():
            for solver in SOLVERS:
                root = os.path.join(work, "%s-%s" % (shape, solver))
                make_case(root, source, tank, filled_region(tank), solver, 0.3)
                s = run(bindir, "sphSample", root)
                if not check(s.returncode == 0, "%s tank: sphSample" % shape, s.stderr):
                    continue
                check("closer than" not in s.stderr, "%s tank: no crowding warning" % shape,
                      s.stderr)
                p, peak, leaked = solve_and_measure(bindir, root)
                what = "%s tank, %s" % (shape, solver)
                check(p.returncode == 0, what + ": runs to the end", p.stderr[-2000:])
                check(leaked <= leak_bound[shape],
                      what + ": %d leaked, at most %d" % (leaked, leak_bound[shape]))
                check(peak < rest_bound[shape],
                      what + ": a quiet start (peak speed %.3g m/s < %g)" % (peak, rest_bound[shape]),
                      p.stdout[-1500:])

        # A dam break whose column fills the tank's corner: it touches the floor and three
        # walls. The column is H = 0.4 m high; the front of a dam break on a dry bed runs at
        # Ritter's 2 sqrt(g H) = 4.0 m/s, and single particles of the jet and of the splash
        # at the far wall outrun it by a half at most (2.5-4.3 m/s measured); a blast from
        # crowded walls is an order of magnitude faster.
        column = "type box; min (0 0 0); max (0.3 0.4 0.6);"
        for solver in SOLVERS:
            root = os.path.join(work, "damBreak-" + solver)
            make_case(root, source, BOX, column, solver, 0.4)
            s = run(bindir, "sphSample", root)
            if not check(s.returncode == 0, "corner dam break: sphSample", s.stderr):
                continue
            p, peak, leaked = solve_and_measure(bindir, root)
            what = "corner dam break, " + solver
            check(p.returncode == 0, what + ": runs to the end", p.stderr[-2000:])
            check(leaked == 0, what + ": nothing leaks (%d leaked)" % leaked)
            check(peak < 6.0, what + ": peak speed %.3g m/s < 6" % peak, p.stdout[-1500:])

        # Water fired at 60 m/s into a wall one particle thick goes through it: past
        # maxLeakedFraction (5% of the fluid behind the walls) that is a blow-up, one error
        # line, and the step is not written.
        root = os.path.join(work, "leak")
        make_case(root, source, BOX, column, "SESPH", 0.1, velocity="-60 0 0", layers=1)
        s = run(bindir, "sphSample", root)
        p = run(bindir, "sphSolve", root)
        errors = [line for line in p.stderr.splitlines() if "error" in line]
        m = re.search(r"error: step \d+ \(t = [^)]*\): (\d+) of (\d+) fluid particles are "
                      r"behind a wall, more than sphSolution maxLeakedFraction 0.05", p.stderr)
        check(p.returncode == 1 and len(errors) == 1 and m is not None
              and int(m.group(1)) > 0.05 * int(m.group(2)),
              "a jet through a thin wall: the leak is a blow-up, one error line", p.stderr[-2000:])

        # An open mesh: as a wall (a tank without its lid) one warning names the hole, before
        # anything else (here the lidless tank has no inside, and sampling then fails); as a
        # fluid region it is an error naming the file, since its inside is undefined.
        root = os.path.join(work, "openMesh")
        make_case(root, source, MESH, filled_region(BOX), "DFSPH", 0.1)
        with open(os.path.join(root, "constant", "geometry", "tank.stl"), "w") as f:
            f.write(cube_stl(0.0, 0.6, open_top=True))
        s = run(bindir, "sphSample", root)
        warned = [l for l in s.stderr.splitlines() if "warning" in l]
        check(len(warned) == 1 and re.search(
            r"boundaries/tank/file: .*tank.stl: the mesh is not closed: 1 hole \(4 boundary "
            r"edges\), the largest 0.6 m across around \(0.3 0.6 0.3\)", warned[0]) is not None,
            "an open mesh as a wall: one warning naming its hole", s.stderr)
        path = os.path.join(root, "system", "sampleDict")
        text = re.sub(r"fluid \{ water \{ .* phase water;",
                      'fluid { water { type mesh; file "constant/geometry/tank.stl"; phase water;',
                      open(path).read())
        with open(path, "w") as f:
            f.write(text)
        s = run(bindir, "sphSample", root)
        check(s.returncode == 1 and re.search(
            r"sampleDict:\d+: fluid/water/file: .*tank.stl: the mesh is not closed: 1 hole.*a "
            r"fluid region must be a closed surface", s.stderr) is not None,
            "an open mesh as a fluid region: an error naming the file", s.stderr)

        # An explicit gap of half a spacing keeps the crowded layer: sphSample says so.
        root = os.path.join(work, "crowded")
        make_case(root, source, BOX, filled_region(BOX), "DFSPH", 0.1, gap=0.5 * SPACING)
        s = run(bindir, "sphSample", root)
        m = re.search(r"warning: fluid: (\d+) particles start closer than", s.stderr)
        check(s.returncode == 0 and m is not None and int(m.group(1)) > 0,
              "gap s/2: a warning counts the particles crowding the walls", s.stderr)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
