"""Shared by the tests of writers and readers of one case at once (issue 16):
concurrentWriters.py, killedWriters.py and diskFull.py. A small dam break (etc/sampleDict
at 0.1 m: 1000 fluid particles) that writes a time folder every few steps, and the checks
that every time folder left in a case is whole.
"""
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

failures = 0
passes = 0


def check(cond, what, detail=""):
    global failures, passes
    print(("ok: " if cond else "FAIL: ") + what + ("" if cond else "\n" + str(detail)))
    sys.stdout.flush()
    failures += 0 if cond else 1
    passes += 1 if cond else 0


def finish():
    print("%d passed, %d failed" % (passes, failures))
    sys.exit(1 if failures else 0)


def main(name, *parts):
    """A test script's body: each of `parts` called as part(BINDIR, SOURCEDIR, tmp) from
    the command line's arguments, in one temporary folder removed at the end."""
    bindir, source = sys.argv[1], sys.argv[2]
    tmp = tempfile.mkdtemp(prefix=name + "-")
    try:
        for part in parts:
            part(bindir, source, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    finish()


CONTROL = """FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application sphSolve; startFrom latestTime; startTime 0; stopAt endTime; endTime %(end)s;
deltaT 1e-3; writeControl timeStep; writeInterval %(every)d; purgeWrite %(purge)d;
writeFormat %(format)s; writePrecision 8; timeFormat general; timePrecision 6;
runTimeModifiable false;
"""
G = """FoamFile { version 2.0; format ascii; class uniformDimensionedVectorField; object g; }
dimensions [0 1 -2 0 0 0 0]; value (0 -9.81 0);
"""
SURFACE = """FoamFile { version 2.0; format ascii; class dictionary; object surfaceDict; }
particleRadius 0.05; cubeSize 1;
"""
RENDER = """FoamFile { version 2.0; format ascii; class dictionary; object renderDict; }
samples 1;
views
{
    side
    {
        camera { type orthographic; position (0 1.5 5); lookAt (0 1.5 0); up (0 1 0);
                 height 3.4; resolution (32 24); }
        draw (particles);
    }
}
"""
FLUID_FIELDS = ("positions", "U", "rho", "p", "id", "phase")
WHITEWATER_FIELDS = ("positions", "U", "type", "lifetime", "id")


def make_case(root, bindir, source, end="0.2", every=1, purge=0, fmt="binary"):
    """The dam break sampled by sphSample, with surfaceDict, foamDict and renderDict."""
    for d in ("system", "constant"):
        os.makedirs(os.path.join(root, d))
    with open(os.path.join(source, "etc", "sampleDict")) as f:
        sample = re.sub(r"^particleSpacing\s+[^;]+;", "particleSpacing 0.1;", f.read(),
                        flags=re.M)
    write(os.path.join(root, "system", "sampleDict"), sample)
    for name in ("sphSchemes", "sphSolution", "foamDict"):
        shutil.copy(os.path.join(source, "etc", name), os.path.join(root, "system", name))
    shutil.copy(os.path.join(source, "etc", "fluidProperties"),
                os.path.join(root, "constant", "fluidProperties"))
    write(os.path.join(root, "constant", "g"), G)
    write(os.path.join(root, "system", "surfaceDict"), SURFACE)
    write(os.path.join(root, "system", "renderDict"), RENDER)
    control(root, end, every, purge, fmt)
    code, out, err = run(bindir, "sphSample", "-case", root)
    if code != 0:
        sys.exit("sphSample failed:\n" + out + err)


def control(root, end="0.2", every=1, purge=0, fmt="binary"):
    write(os.path.join(root, "system", "controlDict"),
          CONTROL % {"end": end, "every": every, "purge": purge, "format": fmt})


def write(path, text):
    with open(path + ".new", "w") as f:
        f.write(text)
    os.replace(path + ".new", path)


def command(bindir, app, *args):
    return [os.path.join(bindir, app), *args, "-threads", "1", "-noBanner"]


def run(bindir, app, *args, **kw):
    p = subprocess.run(command(bindir, app, *args), capture_output=True, text=True, **kw)
    return p.returncode, p.stdout, p.stderr


def times(root):
    """The visible time folders of `root`, by value."""
    out = []
    for name in os.listdir(root):
        try:
            value = float(name)
        except ValueError:
            continue
        if os.path.isdir(os.path.join(root, name)):
            out.append((value, name))
    return [n for _, n in sorted(out)]


def staging(root, recursive=True):
    """Hidden staging names (`.x.tmp-PID-N`, `.x.old-PID-N`) in `root` and its time folders."""
    found = []
    folders = [root] + ([os.path.join(root, t) for t in times(root)] if recursive else [])
    for folder in folders:
        try:
            names = os.listdir(folder)
        except FileNotFoundError:
            continue
        found += [os.path.join(folder, n) for n in names
                  if re.match(r"^\..+\.(tmp|old)-\d+-\d+$", n)]
    return found


def field_count(path):
    """The count of a field file whose body is whole (binary or ascii), else None."""
    with open(path, "rb") as f:
        data = f.read()
    m = re.search(rb"\n(\d+)\n\(", data)
    if not m:
        return None
    n = int(m.group(1))
    body = data[m.end():]
    header = data[:m.start()]
    if b"binary" in header:
        kind = b"label" if b"labelField" in header else b"scalar"
        bits = re.search(kind + rb"=(\d+)", header)
        per = (3 if b"vectorField" in header else 1) * int(bits.group(1) if bits else 32) // 8
        return n if body[n * per:n * per + 1] == b")" else None
    return n if body.rstrip().endswith(b")") and body.count(b"\n") >= n else None


def broken(root, name):
    """What is wrong with time folder `name` ("" when it is whole): its fluid set and
    uniform/time, or a surface/ or whitewater/ without its files."""
    folder = os.path.join(root, name)
    fluid = os.path.join(folder, "fluid")
    if not os.path.isdir(fluid):
        return "no fluid/ (an orphan folder holding %s)" % sorted(os.listdir(folder))
    counts = set()
    # sphSample's 0/ holds the initial fields only; sphSolve writes all of them.
    for f in FLUID_FIELDS if name != "0" else ("positions", "U"):
        if not os.path.isfile(os.path.join(fluid, f)):
            return "fluid/%s missing" % f
    for f in os.listdir(fluid):
        counts.add(field_count(os.path.join(fluid, f)))
    if None in counts or len(counts) != 1:
        return "fluid fields cut short or of different sizes: %s" % counts
    if name != "0" and not os.path.isfile(os.path.join(folder, "uniform", "time")):
        return "uniform/time missing"
    whitewater = os.path.join(folder, "whitewater")
    if os.path.isdir(whitewater):
        files = [os.path.join(whitewater, f) for f in WHITEWATER_FIELDS]
        if not all(os.path.isfile(f) for f in files) or \
                len({field_count(f) for f in files} - {None}) != 1 or \
                None in {field_count(f) for f in files}:
            return "whitewater/ not whole: %s" % sorted(os.listdir(whitewater))
    surface = os.path.join(folder, "surface")
    if os.path.isdir(surface) and not os.path.isfile(os.path.join(surface, "surface.ply")):
        return "surface/ without surface.ply"
    if os.path.isfile(os.path.join(surface, "surface.ply")):
        with open(os.path.join(surface, "surface.ply"), "rb") as f:
            if not f.read(3) == b"ply":
                return "surface/surface.ply is not a PLY file"
    return ""


def broken_times(root):
    return {t: why for t in times(root) for why in [broken(root, t)] if why}
