#!/usr/bin/env python3
"""The fountain tutorial (issue 18): emitters and sinks, and every tool following a
particle count that changes from one time to the next.

1. The tutorial's own Allrun on a copy (sample, solve, surface, whitewater, render, VTK) to
   2 s at its own spacing and viscosity: the nozzle has emitted R t particles (R = columns
   x speed / spacing) within half a particle at every written time, each counted once as
   created or blocked; solverInfo's per-step counts add up to the particle counts; ids are
   unique and never reused; the overflow keeps the basin's level while the jet pours in;
   sphSurface, sphFoam, sphRender and sphToVTK wrote every time, and ParaView (pvpython)
   opens the fluid series with each time's own count and ids.
2. A restart from a written time across emission and removal gives the same bytes.
3. Every other pressure solver emits the same count; a budget caps it; bad input is one
   error line naming the file, line and key.

usage: fountain.py <bin dir> <source dir>
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import (copy_tutorial, set_entry, field_values, run_allrun,  # noqa: E402
                       time_folders)
from checklist import Checklist  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SPACING = 0.01          # the tutorial's
RADIUS, SPEED = 0.02, 1.5
# The disc's columns: the points of the square lattice through its centre within its radius.
COLUMNS = sum(1 for i in range(-3, 4) for j in range(-3, 4)
              if (i * SPACING) ** 2 + (j * SPACING) ** 2 <= RADIUS ** 2 * (1 + 1e-9))
RATE = COLUMNS * SPEED / SPACING  # particles per second: 13 x 1.5 / 0.01 = 1950
BASIN_AREA = 0.5 * 0.12           # m^2
check = Checklist()


def env():
    return dict(os.environ, PATH=BIN + os.pathsep + os.environ.get("PATH", ""),
                SPINDRIFT_DIR=SOURCE, OMP_NUM_THREADS="1")


def run(case, *args):
    return subprocess.run([os.path.join(BIN, args[0])] + list(args[1:]), cwd=case, env=env(),
                          capture_output=True, text=True)


def dictionary_numbers(path):
    """`key value;` entries of a dictionary as {scope/key: number}, nested blocks by name."""
    out, scope = {}, []
    text = open(path).read()
    text = text[text.index("}") + 1:]  # past the FoamFile header
    for token in re.finditer(r"(\w+)\s*\{|\}|(\w+)\s+(-?[0-9.e+]+);", text):
        if token.group(1):
            scope.append(token.group(1))
        elif token.group(0) == "}":
            scope.pop()
        else:
            out["/".join(scope + [token.group(2)])] = float(token.group(3))
    return out


def solver_info(case, start="0"):
    path = os.path.join(case, "postProcessing", "sphSolve", start, "solverInfo.dat")
    lines = open(path).read().splitlines()
    names = lines[0].lstrip("# ").split()
    return [dict(zip(names, map(float, l.split()))) for l in lines if not l.startswith("#")]


def pool_level(case, t):
    """The still water's level from its volume: the particles below 0.14 m (the basin's
    water, not the jet above it) times the particle volume over the basin's floor."""
    x = field_values(os.path.join(case, t, "fluid", "positions"))
    return sum(1 for p in x if p[1] < 0.14) * SPACING ** 3 / BASIN_AREA


def check_tutorial(work):
    case = os.path.join(work, "fountain")
    copy_tutorial(SOURCE, "fountain", case)
    set_entry(os.path.join(case, "system", "controlDict"), "endTime", "2")
    set_entry(os.path.join(case, "system", "controlDict"), "writeInterval", "0.2")
    set_entry(os.path.join(case, "system", "renderDict"), "resolution", "(160 90)")
    ok, detail = run_allrun(case, BIN, SOURCE)
    if not check(ok, "Allrun: sample, solve, surface, foam, render, VTK", detail):
        return
    written = time_folders(case)
    check(len(written) == 11, "times 0 to 2 every 0.2 s", str(written))

    # Emitted count: R t within half a particle (the k-th particle leaves at (k + 1/2) / R),
    # every one due either created or blocked (its place held by the jet falling back).
    counts, ids, nexts = {}, {}, {}
    for t in written[1:]:
        state = dictionary_numbers(os.path.join(case, t, "uniform", "particles"))
        taken, created = state["emitters/nozzle/taken"], state["emitters/nozzle/created"]
        blocked = state["emitters/nozzle/blocked"]
        check(abs(taken - RATE * float(t)) <= 0.5 and created + blocked == taken,
              "t = %s: %d particles due (R t = %.1f), %d created + %d blocked"
              % (t, taken, RATE * float(t), created, blocked))
        # A few of the jet's own particles, fanned out at its head and falling back, hold
        # a column's place (measured: 5 of 390 by 0.2 s, 63 of 3900 by 2 s).
        check(blocked <= 0.02 * taken, "t = %s: %d of %d blocked (at most 2%%)"
              % (t, blocked, taken))
        counts[t] = state
        nexts[t] = int(state["nextId"])
    for t in written:
        ids[t] = [int(v) for v in field_values(os.path.join(case, t, "fluid", "id"))]
    last = written[-1]
    final = counts[last]
    # R t = 3900 due by 2 s, at most 2% blocked (above): above 3500 created; the overflow
    # takes what the jet adds once the level reaches its sill (measured 2780 removed).
    check(final["created"] > 3500 and final["removed"] > 2500,
          "by 2 s the nozzle made %d particles and the sinks took %d"
          % (final["created"], final["removed"]))

    # solverInfo: per-step counts add up to each step's particle count and to the totals.
    rows = solver_info(case)
    n0 = len(ids["0"])
    consistent = all(int(r["particles"]) == int(prev) + int(r["created"]) - int(r["removed"])
                     for prev, r in zip([n0] + [r["particles"] for r in rows[:-1]], rows))
    check(consistent and sum(r["created"] for r in rows) == final["created"]
          and sum(r["removed"] for r in rows) == final["removed"],
          "solverInfo: particles = before + created - removed at every step (%d steps), "
          "sums %d and %d" % (len(rows), sum(r["created"] for r in rows),
                             sum(r["removed"] for r in rows)))

    # ids: unique in each time, and an id new at a time was never used before it.
    unique = all(len(set(ids[t])) == len(ids[t]) for t in written)
    fresh = all(min(set(ids[b]) - set(ids[a]), default=nexts.get(a, n0)) >= nexts.get(a, n0)
                and max(ids[b]) < nexts[b] for a, b in zip(written, written[1:]))
    check(unique and fresh, "ids unique at every time; each new id above every earlier one")
    # The count grows until the overflow balances the jet, so most times differ (measured:
    # all 11 counts distinct); five distinct ones is the least a changing count shows.
    check(len(set(len(ids[t]) for t in written)) >= 5,
          "the count changes between times: %s" % [len(ids[t]) for t in written])

    # Level: the water rises until it reaches the overflow's sill, a spacing above the
    # still top layer, then holds there while the jet pours in. Without the overflow the
    # jet's R V = 1.95 l/s would raise it by 1.95 cm in the last 0.6 s alone; with it the
    # level of 1.4 to 2 s stays within 1.5 mm (measured 0.1057 to 0.1067 m, from 0.0988 at
    # the start: the volume-equivalent level sits a spacing below the surface), and the
    # rise stays below the sill's spacing plus 3 mm of waves.
    start = pool_level(case, "0")
    levels = {t: pool_level(case, t) for t in written}
    held = [levels[t] for t in written if float(t) >= 1.4]
    check(max(held) - min(held) < 0.0015 and levels[last] - start < SPACING + 0.003,
          "the overflow keeps the level: %.4f m at the start, then %s (the jet alone: "
          "+%.4f m in 0.6 s)" % (start, " ".join("%.4f" % levels[t] for t in written[1:]),
                                 RATE * SPACING ** 3 * 0.6 / BASIN_AREA))

    # Every tool followed the count: a surface, whitewater, two frames and a VTK entry a time.
    for t in written:
        check(os.path.isfile(os.path.join(case, t, "surface", "surface.ply")) and
              os.path.isdir(os.path.join(case, t, "whitewater")),
              "t = %s: sphSurface and sphFoam wrote it (%d particles)" % (t, len(ids[t])))
    frames = os.path.join(case, "postProcessing", "sphRender")
    pngs = [f for r, _, fs in os.walk(frames) for f in fs if f.endswith(".png")]
    check(len(pngs) == 2 * len(written), "sphRender drew both views of every time (%d)" % len(pngs))
    pvd = os.path.join(case, "VTK", "fluid.pvd")
    entries = re.findall(r'timestep="([^"]+)"', open(pvd).read())
    check(len(entries) == len(written), "VTK/fluid.pvd lists every time (%d)" % len(entries))
    pvpython = shutil.which("pvpython")
    if pvpython:
        script = os.path.join(work, "readSeries.py")
        with open(script, "w") as f:
            f.write("from paraview.simple import PVDReader\n"
                    "from paraview import servermanager\n"
                    "from vtk.numpy_interface import dataset_adapter as dsa\n"
                    "r = PVDReader(FileName=%r)\n"
                    "for t in r.TimestepValues:\n"
                    "    r.UpdatePipeline(t)\n"
                    "    d = dsa.WrapDataObject(servermanager.Fetch(r))\n"
                    "    print('series', t, d.GetNumberOfPoints(),\n"
                    "          ' '.join(str(int(v)) for v in d.PointData['id']))\n" % pvd)
        p = subprocess.run([pvpython, "--force-offscreen-rendering", script],
                           capture_output=True, text=True)
        seen = {}
        for line in p.stdout.splitlines():
            if line.startswith("series "):
                parts = line.split()
                seen[float(parts[1])] = (int(parts[2]), [int(v) for v in parts[3:]])
        match = all(seen.get(float(t), (None, None)) == (len(ids[t]), ids[t]) for t in written)
        check(p.returncode == 0 and match,
              "ParaView reads the series: each time its own count and ids (%s)"
              % " ".join(str(seen[k][0]) for k in sorted(seen)), p.stderr[-1500:])
    else:
        print("pvpython not found: the ParaView read is left to paraviewRead")


def check_restart(work):
    """Through 0.6 s, then again from 0.4 s: the jet emits and the overflow removes in
    between (its sill is a spacing above the still water, which the jet's waves pass)."""
    case = os.path.join(work, "restart")
    copy_tutorial(SOURCE, "fountain", case)
    set_entry(os.path.join(case, "system", "controlDict"), "endTime", "0.6")
    set_entry(os.path.join(case, "system", "controlDict"), "writeInterval", "0.2")
    if not check(run(case, "sphSample").returncode == 0, "restart case sampled"):
        return
    p = run(case, "sphSolve")
    if not check(p.returncode == 0, "through to 0.6 s", p.stdout[-1500:] + p.stderr[-1500:]):
        return
    rows = [r for r in solver_info(case) if r["Time"] > 0.4]
    first = {f: open(os.path.join(case, "0.6", d, f), "rb").read()
             for d in ("fluid", "uniform") for f in os.listdir(os.path.join(case, "0.6", d))
             if f != "time" or d == "uniform"}
    shutil.rmtree(os.path.join(case, "0.6"))
    p = run(case, "sphSolve")
    again = {f: open(os.path.join(case, "0.6", d, f), "rb").read()
             for d in ("fluid", "uniform") for f in os.listdir(os.path.join(case, "0.6", d))
             if f != "time" or d == "uniform"}
    check(p.returncode == 0 and first == again and sum(r["created"] for r in rows) > 0
          and sum(r["removed"] for r in rows) > 0,
          "a restart from 0.4 s gives 0.6 s to the byte (%d created, %d removed between)"
          % (sum(r["created"] for r in rows), sum(r["removed"] for r in rows)),
          "files differing: %s" % sorted(k for k in first if first[k] != again.get(k)))


SOLVERS = ["SESPH", "IISPH", "PCISPH", "LPSPH", "PBF", "ISPH"]  # and the tutorial's DFSPH


def check_solvers_and_errors(work):
    case = os.path.join(work, "solvers")
    copy_tutorial(SOURCE, "fountain", case)
    control = os.path.join(case, "system", "controlDict")
    solution = os.path.join(case, "system", "sphSolution")
    set_entry(control, "endTime", "0.1")
    set_entry(control, "writeInterval", "0.1")
    if not check(run(case, "sphSample").returncode == 0, "solver case sampled"):
        return
    text = open(solution).read()
    for solver in SOLVERS:
        block = "pressureSolver { type %s; %s}" % (
            solver, "equationOfState { type tait; soundSpeed 20; gamma 7; } "
            if solver == "SESPH" else "")
        with open(solution, "w") as f:
            f.write(re.sub(r"pressureSolver\s*\{[^}]*\}", block, text, count=1))
        shutil.rmtree(os.path.join(case, "0.1"), ignore_errors=True)
        p = run(case, "sphSolve")
        ok = p.returncode == 0 and os.path.isfile(os.path.join(case, "0.1", "uniform", "particles"))
        state = dictionary_numbers(os.path.join(case, "0.1", "uniform", "particles")) if ok else {}
        n = len(field_values(os.path.join(case, "0.1", "fluid", "id"))) if ok else 0
        check(ok and state["created"] == round(RATE * 0.1) and n == len(
              field_values(os.path.join(case, "0", "fluid", "id"))) + state["created"]
              - state["removed"],
              "%s emits R t = %d particles in 0.1 s (%s)" % (solver, round(RATE * 0.1),
                                                              state.get("created")),
              p.stdout[-1500:] + p.stderr[-1500:])

    # A budget caps the count.
    with open(solution, "w") as f:
        f.write(text.replace("// maxParticles 2000;", "maxParticles 50;"))
    shutil.rmtree(os.path.join(case, "0.1"), ignore_errors=True)
    p = run(case, "sphSolve")
    state = dictionary_numbers(os.path.join(case, "0.1", "uniform", "particles")) \
        if p.returncode == 0 else {}
    check(state.get("created") == 50, "maxParticles 50 stops the nozzle at 50 (%s)"
          % state.get("created"), p.stdout[-800:] + p.stderr[-800:])

    # Bad input: one line naming the file, line and key; nothing written.
    def line_of(needle):
        return text[:text.index(needle)].count("\n") + 1
    for edit, expected in [
            (("speed       1.5;", "speed 1.5; rate 0.001;"),
             r"system/sphSolution:%d: emitters/nozzle: expected one of speed \(m/s\) or rate "
             r"\(m\^3/s\), found both" % (line_of("    nozzle\n    {") + 1)),
            (("phase       water;", "phase       oil;"),
             r"system/sphSolution:%d: emitters/nozzle/phase: expected a phase of "
             r"constant/fluidProperties \(water\), found 'oil'" % line_of("phase       water;")),
            (("type        box;        // box (min, max) | sphere (centre, radius)",
              "type        cube;"),
             r"sinks/overflow/type: unknown 'cube'; valid: box, sphere")]:
        with open(solution, "w") as f:
            f.write(text.replace(*edit))
        shutil.rmtree(os.path.join(case, "0.1"), ignore_errors=True)
        p = run(case, "sphSolve")
        check(p.returncode != 0 and re.search(expected, p.stderr) is not None
              and not os.path.exists(os.path.join(case, "0.1")),
              "refused: %s" % p.stderr.strip().splitlines()[-1] if p.stderr.strip() else edit[1],
              p.stdout[-600:] + p.stderr[-600:])
    with open(solution, "w") as f:
        f.write(text)


def main():
    check(COLUMNS == 13, "the 2 cm disc holds 13 columns at 1 cm (R = %g particles/s)" % RATE)
    work = tempfile.mkdtemp(prefix="fountain.")
    try:
        check_tutorial(work)
        check_restart(work)
        check_solvers_and_errors(work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
