#!/usr/bin/env python3
"""Numbers that parse but mean nothing for their key are one error line naming the file,
the line, the key, the valid range and the value found, and exit status 1: never a run
that exits 0 with an empty or wrong result, nor a blow-up far from the key (issue 16).

The case: tutorials/damBreak sampled and reconstructed here; each entry below edits one
line of one file in a fresh copy and runs the application that reads it.

usage: hostileValues.py <bin dir> <source dir>
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import copy_tutorial  # noqa: E402
from checklist import Checklist  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
check = Checklist()

SAMPLE_U = r"U       \(0 0 0\);"
ISO = r"isoValue    0\.6;"
G = r"value           \(0 -9\.81 0\);"
RHO0 = r"rho0        1000;"
C = r"soundSpeed  50;"

# (what, application, file, pattern, replacement, the error's key and expected range)
CASES = [
    ("a NaN iso value", "sphSurface", "system/surfaceDict", ISO, "isoValue nan;",
     r"field/isoValue: expected scalar, finite, found word 'nan'"),
    ("a negative iso value", "sphSurface", "system/surfaceDict", ISO, "isoValue -1;",
     r"field/isoValue: expected a level in \(0, 1\) of the normalised field, found number -1"),
    ("an iso value of 1", "sphSurface", "system/surfaceDict", ISO, "isoValue 1;",
     r"field/isoValue: expected a level in \(0, 1\)"),
    ("an exposure of 1e6 stops", "sphRender", "system/renderDict", r"^exposure        0;",
     "exposure 1e6;", r"exposure: expected stops in \[-30, 30\], found number 1e6"),
    ("an infinite exposure", "sphRender", "system/renderDict", r"^exposure        0;",
     "exposure -inf;", r"exposure: expected scalar, finite, found word '-inf'"),
    ("an initial velocity of 1e30 m/s", "sphSample", "system/sampleDict", SAMPLE_U,
     "U (1e30 0 0);", r"fluid/column/U: expected a velocity of at most 1500 m/s"),
    ("a NaN initial velocity", "sphSample", "system/sampleDict", SAMPLE_U, "U (nan 0 0);",
     r"fluid/column/U: expected vector \(x y z\), finite"),
    ("an end time before the start", "sphSolve", "system/controlDict", r"^endTime .*",
     "endTime -1;", r"endTime: expected a time after the start time 0, found -1"),
    ("an end time at the start", "sphSolve", "system/controlDict", r"^endTime .*",
     "endTime 0;", r"endTime: expected a time after the start time 0, found 0 \(nothing"),
    ("a write interval of 4e7 folders", "sphSolve", "system/controlDict",
     r"^writeInterval .*", "writeInterval 1e-9;",
     r"writeInterval: expected at most 100000 time folders from 0 to endTime 0.4, found 1e-09"),
    ("a sound speed whose stiffness overflows", "sphSolve", "system/sphSolution", C,
     "soundSpeed 1e200;",
     r"pressureSolver/equationOfState/soundSpeed: expected a speed in \(0, 15000\] m/s"),
    ("a Tait exponent of 700", "sphSolve", "system/sphSolution", r"gamma       7;",
     "gamma 700;", r"pressureSolver/equationOfState/gamma: expected an exponent in \(0, 15\]"),
    ("a rest density of 1e-300", "sphSolve", "constant/fluidProperties", RHO0,
     "rho0 1e-300;", r"water/rho0: expected a density in \[0.001, 1e6\] kg/m\^3"),
    ("a rest density of 1e300", "sphSolve", "constant/fluidProperties", RHO0,
     "rho0 1e300;", r"water/rho0: expected a density in \[0.001, 1e6\] kg/m\^3"),
    ("a gravity of 1e30", "sphSolve", "constant/g", G, "value (0 -1e30 0);",
     r"value: expected an acceleration of at most 9810 m/s\^2 \(1000 g\)"),
    ("an unknown key in constant/g", "sphSolve", "constant/g", G,
     "value (0 -9.81 0); gravity 1;", r"'gravity' is not a key of the top level"),
    ("an unknown key in fluidProperties, for sphSample", "sphSample",
     "constant/fluidProperties", RHO0, "rho0 1000; density 1;",
     r"'density' is not a key of water"),
    # Sizes past the free memory are refused with the estimate before anything is allocated
    # (they used to grow until the kernel killed the process). Run with
    # SPINDRIFT_MEMORY_LIMIT=4G, so that every machine with 4 GB free gives the same answer.
    ("a spacing of 1e-6 m in the 4 m tank", "sphSample", "system/sampleDict",
     r"^particleSpacing 0\.05;", "particleSpacing 1e-6;",
     r"particleSpacing: this needs about \S+ fluid particles at spacing 1e-06 m \(\S+ bytes\), "
     r"more than the 4 GB of memory free on this machine: use a larger particleSpacing"),
    ("10^6 boundary layers", "sphSample", "system/sampleDict", r"^seed            1;",
     "seed 1; boundaryLayers 1000000;",
     r"boundaries/tank: this needs about \S+ boundary particles in 1000000 layers"),
    ("a wall kernel support of 100 m", "sphSample", "system/sampleDict", r"^kernelSupport .*",
     "kernelSupport 100;", r"boundaries/tank: this needs about \S+ boundary particles in 2000 "
     r"layers"),
    ("a kernel support of 100 m", "sphSolve", "system/sphSchemes", r"^// support  0\.1;.*",
     "support 100;", r"support: this needs about \S+ neighbour pairs \(\S+ per fluid particle "
     r"at support 100 m\) \(\S+ GB\), more than the 4 GB"),
    ("a cube size of 0.001 radii", "sphSurface", "system/surfaceDict", r"^cubeSize .*",
     "cubeSize 0.001;", r"cubeSize: this needs about \S+ grid blocks of \S+ m \(cubeSize 0.001 "
     r"particle radii\)"),
    ("an image of 16384^2 pixels", "sphRender", "system/renderDict",
     r"^resolution      \(1280 720\);", "resolution (16384 16384);",
     r"resolution: this needs about 2.7e\+08 pixels \(10.7 GB\), more than the 4 GB"),
    ("a cap of 2e9 diffuse particles", "sphFoam", "system/foamDict", r"^maxParticles .*",
     "maxParticles 2000000000;",
     r"maxParticles: this needs about 2e\+09 diffuse particles at most \(maxParticles\) "
     r"\(192 GB\)"),
]


def run(case, app):
    env = dict(os.environ, SPINDRIFT_MEMORY_LIMIT="4G")
    return subprocess.run([os.path.join(BIN, app), "-case", case, "-noBanner"],
                          capture_output=True, text=True, timeout=120, env=env)


def main():
    with tempfile.TemporaryDirectory(prefix="hostileValues.") as tmp:
        base = os.path.join(tmp, "base")
        copy_tutorial(SOURCE, "damBreak", base)
        control = os.path.join(base, "system", "controlDict")
        text = re.sub(r"^endTime .*", "endTime 0.4;", open(control).read(), flags=re.M)
        with open(control, "w") as f:
            f.write(text)
        for app in ("sphSample", "sphSurface"):
            p = run(base, app)
            if p.returncode != 0:
                sys.exit(app + " failed:\n" + p.stderr[-2000:])
        for n, (what, app, relative, pattern, replacement, expected) in enumerate(CASES):
            case = os.path.join(tmp, "case%d" % n)
            shutil.copytree(base, case)
            path = os.path.join(case, relative)
            original = open(path).read()
            edited, count = re.subn(pattern, replacement, original, count=1, flags=re.M)
            if not check(count == 1, what + ": the line to edit is in " + relative):
                continue
            open(path, "w").write(edited)
            p = run(case, app)
            lines = [l for l in p.stderr.splitlines() if l.strip()]
            check(p.returncode == 1, what + ": %s exits 1 (got %d)" % (app, p.returncode),
                  p.stderr[-1500:])
            check(len(lines) == 1, what + ": one line on stderr", "\n".join(lines[-5:]))
            check(re.search(re.escape(relative) + r":\d+: " + expected, p.stderr) is not None,
                  what + ": names %s:line, the key, the range and the value" % relative,
                  p.stderr[-1500:])

        # A start faster than the blow-up limit (U is allowed up to 1500 m/s by sphSample;
        # this tank's limit is 206 m/s) is refused before the first step, naming the file.
        case = os.path.join(tmp, "fastStart")
        shutil.copytree(base, case)
        path = os.path.join(case, "system", "sampleDict")
        text = re.sub(SAMPLE_U, "U (1000 0 0);", open(path).read())
        open(path, "w").write(text)
        run(case, "sphSample")
        p = run(case, "sphSolve")
        check(p.returncode == 1 and re.search(
            r"error: .*0/fluid: fluid particle \d+ \(id \d+\) at the start: speed 1000 m/s "
            r"exceeds the blow-up limit", p.stderr) is not None and not os.path.isdir(
                os.path.join(case, "0.04")),
            "a start past the blow-up limit is refused before the first step", p.stderr)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
