#!/usr/bin/env python3
"""Every application that reads particle positions refuses a non-finite or absurd one with
one error line naming the file and the particle, and exit status 1: never a signal (an inf
position used to reach Embree in sphRender and abort it with an assertion; issue 16).

The case: tutorials/damBreak sampled here, then copied to a second fluid time whose
positions file holds one bad coordinate (inf, nan, 1e30 in turn, ascii and binary).

usage: hostilePositions.py <bin dir> <source dir>
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseFiles import copy_tutorial  # noqa: E402

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []
passes = 0


def check(condition, what, detail=""):
    global passes
    if condition:
        passes += 1
    else:
        failures.append(what)
        print("FAIL:", what, detail)


def run(case, *argv):
    return subprocess.run([os.path.join(BIN, argv[0]), "-case", case, "-noBanner"] +
                          list(argv[1:]), capture_output=True, text=True, timeout=120)


def read_positions(path):
    """The sampled positions (binary, as the tutorial writes them) as tuples."""
    data = open(path, "rb").read()
    head_end = data.index(b"}") + 1
    head = data[:head_end].decode()
    bits = 64 if "scalar=64" in head else 32
    rest = data[head_end:]
    open_at = rest.index(b"(")
    n = int(rest[:open_at].split()[-1])
    code = "d" if bits == 64 else "f"
    values = struct.unpack_from("<%d%s" % (3 * n, code), rest, open_at + 1)
    return [values[3 * i:3 * i + 3] for i in range(n)]


def write_ascii_positions(path, points):
    with open(path, "w") as f:
        f.write("FoamFile\n{\n    version 2.0;\n    format ascii;\n    class vectorField;\n"
                "    object positions;\n}\n\n%d\n(\n" % len(points))
        for p in points:
            f.write("(%s %s %s)\n" % tuple(repr(float(c)) for c in p))
        f.write(")\n")


def write_binary_positions(path, points):
    with open(path, "wb") as f:
        f.write(b'FoamFile\n{\n    version 2.0;\n    format binary;\n    class vectorField;\n'
                b'    arch "LSB;label=32;scalar=64";\n    object positions;\n}\n\n')
        f.write(b"%d\n(" % len(points))
        f.write(b"".join(struct.pack("<3d", *p) for p in points))
        f.write(b")\n")


def main():
    with tempfile.TemporaryDirectory(prefix="hostilePositions.") as tmp:
        case = os.path.join(tmp, "damBreak")
        copy_tutorial(SOURCE, "damBreak", case)
        p = run(case, "sphSample")
        if p.returncode != 0:
            sys.exit("sphSample failed:\n" + p.stdout[-2000:] + p.stderr[-2000:])
        good = read_positions(os.path.join(case, "0", "fluid", "positions"))
        bad_time = os.path.join(case, "0.04")
        shutil.copytree(os.path.join(case, "0"), bad_time)
        # A surface for sphRender's surface layer is not needed: its `particles` view draws
        # the particles themselves.
        apps = [("sphSolve",), ("sphSurface", "-time", "0.04"), ("sphFoam",),
                ("sphToVTK", "-time", "0.04"), ("sphRender", "-time", "0.04", "-view", "particles")]
        for label, value in (("inf", float("inf")), ("nan", float("nan")), ("1e30", 1e30)):
            for writer in (write_ascii_positions, write_binary_positions):
                points = [list(q) for q in good]
                points[7][1] = value
                path = os.path.join(bad_time, "fluid", "positions")
                writer(path, points)
                form = "ascii" if writer is write_ascii_positions else "binary"
                for argv in apps:
                    # sphSolve starts from the latest time (the tutorial's startFrom), the bad one.
                    p = run(case, *argv)
                    what = "%s refuses a %s position (%s)" % (argv[0], label, form)
                    message = path + ": particle 7: position component y = "
                    check(p.returncode == 1 and message in p.stderr, what,
                          "status %d, stderr: %s" % (p.returncode, p.stderr[-600:]))
                    # stderr also carries progress lines ("sphSurface: 100% ..."); the
                    # refusal is one error line, the last one.
                    errors = [l for l in p.stderr.splitlines() if ": error: " in l]
                    check(len(errors) == 1 and p.stderr.rstrip().endswith(errors[0]),
                          argv[0] + " says it in one error line (" + label + ", " + form + ")",
                          p.stderr[-600:])
    print("%d passed, %d failed" % (passes, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
