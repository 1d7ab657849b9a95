#!/usr/bin/env python3
"""The waveTank tutorial, very coarse, run whole by its own Allrun on a copy of
tutorials/waveTank in a temporary directory (sphSample, sphSolve, sphSurface, sphFoam,
sphRender, sphToVTK), at 1.6 times the spacing, a short end time and small frames. Checks
that every step ran, that every write time has a rendered frame and a VTK series entry, that
spray, foam and bubbles all appear, and that
postProcessing/sphFoam/foamInfo.dat agrees with the fields written in every
<t>/whitewater: counts per type, totals, the balance total(t) = total(t - 1) + generated -
removed, ids unique, handed out in order and never reused, lifetimes positive, positions inside the domain.

usage: waveTank.py <bin dir> <source dir>
"""
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import copy_tutorial, set_entry, field_values  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []
passes = 0

# 1.6 times the tutorial's spacing (0.05 m): a quarter of its particles.
SPACING = 0.08
MASS_RATIO = (SPACING / 0.05) ** 3
END_TIME = 1.2


def check(condition, what, detail=""):
    global passes
    if condition:
        passes += 1
        print("ok:", what)
    else:
        failures.append(what)
        print("FAIL:", what, detail)


def run_allrun(case):
    """The tutorial's own script, the applications from BIN, as a user's copy runs it."""
    env = dict(os.environ, PATH=BIN + os.pathsep + os.environ.get("PATH", ""),
               SPINDRIFT_DIR=SOURCE)
    p = subprocess.run(["bash", "Allrun"], cwd=case, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout[-3000:], p.stderr[-3000:])
        for log in sorted(f for f in os.listdir(case) if f.startswith("log.")):
            with open(os.path.join(case, log)) as f:
                print("==", log, "==\n", f.read()[-2000:])
        sys.exit("Allrun failed with status %d" % p.returncode)


def make_case(case):
    copy_tutorial(SOURCE, "waveTank", case)
    system = os.path.join(case, "system")
    set_entry(os.path.join(system, "sampleDict"), "particleSpacing", str(SPACING))
    set_entry(os.path.join(system, "controlDict"), "endTime", str(END_TIME))
    set_entry(os.path.join(system, "surfaceDict"), "particleRadius", str(SPACING / 2))
    # Small frames, one ray per pixel: the render step is exercised, not judged.
    set_entry(os.path.join(system, "renderDict"), "resolution", "(192 96)")
    set_entry(os.path.join(system, "renderDict"), "samples", "1")
    # The particles weigh MASS_RATIO times the tutorial's: so do the kinetic-energy limits.
    foam = os.path.join(system, "foamDict")
    with open(foam) as f:
        text = f.read()
    text = re.sub(r"(kineticEnergy[^{]*\{[^}]*?min\s+)([^;]+);",
                  lambda m: m.group(1) + repr(MASS_RATIO * float(m.group(2))) + ";", text)
    text = re.sub(r"(kineticEnergy[^{]*\{[^}]*?max\s+)([^;]+);",
                  lambda m: m.group(1) + repr(MASS_RATIO * float(m.group(2))) + ";", text)
    with open(foam, "w") as f:
        f.write(text)


def domain_of(case):
    with open(os.path.join(case, "system", "foamDict")) as f:
        text = f.read()
    d = re.search(r"domain\s*\{([^}]*)\}", text).group(1)

    def vec(key):
        return [float(v) for v in re.search(key + r"\s*\(([^)]*)\)", d).group(1).split()]

    return vec("min"), vec("max")


def foam_info(case):
    rows = []
    with open(os.path.join(case, "postProcessing", "sphFoam", "foamInfo.dat")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.split()
            rows.append((v[0], [int(x) for x in v[1:10]]))
    return rows


def main():
    with tempfile.TemporaryDirectory(prefix="waveTank.") as tmp:
        case = os.path.join(tmp, "waveTank")
        make_case(case)
        run_allrun(case)
        for app in ("sphSample", "sphSolve", "sphSurface", "sphFoam", "sphRender", "sphToVTK"):
            log = os.path.join(case, "log." + app)
            check(os.path.isfile(log) and "End" in open(log).read(),
                  "Allrun ran %s to its end (log.%s)" % (app, app))

        rows = foam_info(case)
        times = sorted((float(n), n) for n in os.listdir(case)
                       if re.fullmatch(r"[0-9.eE+-]+", n) and
                       os.path.isdir(os.path.join(case, n, "fluid")))
        frames = os.path.join(case, "postProcessing", "sphRender", "side")
        pngs = [f for f in os.listdir(frames) if f.endswith(".png")] if os.path.isdir(
            frames) else []
        good = [f for f in pngs
                if open(os.path.join(frames, f), "rb").read(8) == b"\x89PNG\r\n\x1a\n"]
        check(len(pngs) == len(times) and good == pngs,
              "sphRender drew a frame for each of the %d times" % len(times),
              "%d PNG files, %d valid" % (len(pngs), len(good)))
        vtk = os.path.join(case, "VTK")
        series = sorted(f for f in os.listdir(vtk) if f.endswith(".pvd")) if os.path.isdir(
            vtk) else []
        fluid = [f for f in series if "fluid" in f]
        entries = len(re.findall(r"<DataSet ", open(os.path.join(vtk, fluid[0])).read())) \
            if fluid else 0
        check(entries == len(times), "sphToVTK wrote a fluid series with every time",
              "series %s, %d entries" % (series, entries))
        check([r[0] for r in rows] == [n for _, n in times],
              "foamInfo.dat has one row per fluid time, in time order",
              "%s vs %s" % ([r[0] for r in rows][:5], [n for _, n in times][:5]))
        check(len(rows) == round(END_TIME / 0.05) + 1, "every write time of the run has a row",
              str(len(rows)))
        lo, hi = domain_of(case)

        before = len(failures)
        seen = [0, 0, 0]
        alive = set()
        handed = 0
        previous_total = 0
        for name, (spray, foam, bubbles, total, made, removed, expired, outside,
                   budget) in rows:
            d = os.path.join(case, name, "whitewater")
            x = field_values(os.path.join(d, "positions"))
            u = field_values(os.path.join(d, "U"))
            kind = field_values(os.path.join(d, "type"))
            life = field_values(os.path.join(d, "lifetime"))
            ident = field_values(os.path.join(d, "id"))
            where = "at t = " + name
            if not (len(x) == len(u) == len(kind) == len(life) == len(ident) == total):
                check(False, "field sizes equal foamInfo's total " + where,
                      str([len(x), len(u), len(kind), len(life), len(ident), total]))
            counts = [kind.count(k) for k in range(3)]
            if counts != [spray, foam, bubbles] or sum(counts) != len(kind):
                check(False, "type counts equal foamInfo's spray foam bubbles " + where,
                      "%s vs %s" % (counts, [spray, foam, bubbles]))
            if total != previous_total + made - removed or removed != expired + outside + budget:
                check(False, "total = previous + generated - removed " + where)
            if len(set(ident)) != len(ident):
                check(False, "ids are unique " + where)
            # ids are handed out consecutively from 0: this interval's are [handed, handed +
            # made); some may be gone already (removed in the step that made them).
            new_ids = [i for i in ident if i >= handed]
            old_ids = [i for i in ident if i < handed]
            if (len(new_ids) > made or any(i >= handed + made for i in new_ids) or
                    not alive.issuperset(old_ids)):
                check(False, "ids: the %d made here are new, the rest were alive before %s"
                      % (made, where))
            alive = set(ident)
            handed += made
            if any(not (v > 0) for v in life):
                check(False, "lifetimes are positive " + where)
            if any(not all(lo[c] <= p[c] <= hi[c] for c in range(3)) for p in x):
                check(False, "whitewater is inside the foamDict domain " + where)
            if any(not all(math.isfinite(c) for c in p) for p in u):
                check(False, "velocities are finite " + where)
            for k in range(3):
                seen[k] = max(seen[k], counts[k])
            previous_total = total
        check(len(failures) == before, "every time's fields agree with foamInfo.dat (%d times)" % len(rows))
        check(rows[0][1][3] == 0, "the first time has no whitewater")
        for k, what in enumerate(("spray", "foam", "bubbles")):
            check(seen[k] > 0, "%s appears (at most %d at once)" % (what, seen[k]))
        check(all(os.path.exists(os.path.join(case, n, "surface", "surface.ply"))
                  for _, n in times), "sphSurface wrote a surface at every time")

    print("%d passed, %d failed" % (passes, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
