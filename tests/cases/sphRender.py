#!/usr/bin/env python3
"""sphRender on a small case made here: a tank, a fluid surface mesh, fluid and whitewater
particles. The PNGs are decoded with Pillow (a reader that is not ours); exits 77 (skipped)
when Pillow is not installed.

Usage: sphRender.py SPHRENDER
"""
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile

try:
    from PIL import Image
except ImportError:
    print("Pillow is not installed: skipped")
    sys.exit(77)

failures = 0


def check(cond, what, detail=""):
    global failures
    print(("ok: " if cond else "FAIL: ") + what + ("" if cond else "\n" + detail))
    failures += 0 if cond else 1


def run(*cmd):
    env = dict(os.environ, SPINDRIFT_THREADS="2")
    p = subprocess.run(list(cmd), capture_output=True, text=True, env=env)
    return p.returncode, p.stdout, p.stderr


HEADER = "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class %s;\n    object %s;\n}\n\n"


def write_text(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def write_field(path, cls, values):
    n = len(values)
    if cls == "vectorField":
        body = "\n".join("(%g %g %g)" % tuple(v) for v in values)
    else:
        body = "\n".join(str(v) for v in values)
    write_text(path, HEADER % (cls, os.path.basename(path)) + "%d\n(\n%s\n)\n" % (n, body))


def icosphere_ply(path, centre, r, levels=3):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [tuple(c / math.sqrt(sum(x * x for x in p)) for c in p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid = {}

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = [(v[a][k] + v[b][k]) / 2 for k in range(3)]
                n = math.sqrt(sum(x * x for x in p))
                v.append(tuple(x / n for x in p))
                mid[key] = len(v) - 1
            return mid[key]

        g = []
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            g += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = g
    lines = ["ply", "format ascii 1.0", "element vertex %d" % len(v), "property float x",
             "property float y", "property float z", "property float nx", "property float ny",
             "property float nz", "element face %d" % len(f),
             "property list uchar int vertex_indices", "end_header"]
    lines += ["%g %g %g %g %g %g" % (centre[0] + r * p[0], centre[1] + r * p[1],
                                     centre[2] + r * p[2], p[0], p[1], p[2]) for p in v]
    lines += ["3 %d %d %d" % tri for tri in f]
    write_text(path, "\n".join(lines) + "\n")


RENDER_DICT = """FoamFile
{
    version 2.0;
    format ascii;
    class dictionary;
    object renderDict;
}

samples 2;
resolution (96 64);
sun { direction (0.3 -0.5 1); intensity 2; }
particles { field U; radius 0.02; legend yes; }
whitewater { radius 0.008; }
screenSpace { radius 0.03; }

views
{
    front
    {
        camera { position (0 -3 1.2); lookAt (0 0 0.3); fov 35; }
        draw (surface geometry whitewater);
    }
    particles
    {
        camera { type orthographic; position (0 0 4); lookAt (0 0 0); up (0 1 0); height 2;
                 resolution (80 80); }
        draw (particles geometry);
        samples 1;
    }
    preview
    {
        camera { position (0 -3 1.2); lookAt (0 0 0.3); fov 35; }
        draw (screenSpace geometry);
    }
}
"""


def make_case(root):
    write_text(os.path.join(root, "constant", "particleProperties"),
               HEADER % ("dictionary", "particleProperties") + "particleSpacing 0.04;\n")
    # A floor and a back wall: an open tank.
    write_text(os.path.join(root, "constant", "geometry", "tank.obj"),
               "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv -1 1 1\nv 1 1 1\n"
               "f 1 2 3\nf 1 3 4\nf 4 3 6\nf 4 6 5\n")
    random.seed(3)
    for time in ["0.5", "1"]:
        icosphere_ply(os.path.join(root, time, "surface", "fluid.ply"), (0, 0, 0.35), 0.3)
        pts = []
        while len(pts) < 400:
            p = [random.uniform(-0.3, 0.3) for _ in range(3)]
            if sum(x * x for x in p) < 0.09:
                pts.append((p[0], p[1], p[2] + 0.35))
        write_field(os.path.join(root, time, "fluid", "positions"), "vectorField", pts)
        write_field(os.path.join(root, time, "fluid", "U"), "vectorField",
                    [(0, 0, 2 * p[2]) for p in pts])
        foam = [(random.uniform(-0.4, 0.4), random.uniform(-0.4, 0.4), random.uniform(0.6, 0.8))
                for _ in range(60)]
        write_field(os.path.join(root, time, "whitewater", "positions"), "vectorField", foam)
        write_field(os.path.join(root, time, "whitewater", "type"), "labelField",
                    [i % 3 for i in range(60)])
    write_text(os.path.join(root, "system", "renderDict"), RENDER_DICT)


def main():
    exe = sys.argv[1]
    root = tempfile.mkdtemp(prefix="sphRender-")
    try:
        make_case(root)
        code, out, err = run(exe, "-case", root)
        check(code == 0, "renders the case", out + err)
        out_dir = os.path.join(root, "postProcessing", "sphRender")
        for view, size in [("front", (96, 64)), ("particles", (80, 80)), ("preview", (96, 64))]:
            for time in ["0.5", "1"]:
                png = os.path.join(out_dir, view, "%s_%s.png" % (view, time))
                ok = os.path.exists(png)
                check(ok, "wrote " + os.path.relpath(png, root))
                if not ok:
                    continue
                img = Image.open(png)
                img.load()
                check(img.size == size and img.mode == "RGB",
                      "%s decodes as %dx%d RGB" % (view, size[0], size[1]), str(img.size))
                colours = len(set(img.getdata()))
                check(colours > 20, "%s_%s is not blank (%d colours)" % (view, time, colours))
            seq = os.path.join(out_dir, view, view + ".ffconcat")
            with open(seq) as f:
                text = f.read()
            check(text.index("%s_0.5.png" % view) < text.index("%s_1.png" % view),
                  view + ".ffconcat lists frames in time order", text)
        check("surface" in out and "bvh" in out and "write" in out and "rays/s" in out,
              "per-stage times in the log", out)
        check(out.count("Time = ") == 6, "one log line per frame and view", out)
        # The centre of the front view looks through the water sphere at the back wall.
        img = Image.open(os.path.join(out_dir, "front", "front_1.png")).convert("RGB")
        edge = img.getpixel((2, 2))
        centre = img.getpixel((48, 36))
        check(edge != centre, "the water sphere differs from the background")

        # -view and -latestTime select; nothing else is rewritten.
        shutil.rmtree(out_dir)
        code, out, err = run(exe, "-case", root, "-view", "particles", "-latestTime")
        check(code == 0 and os.listdir(out_dir) == ["particles"] and
              sorted(os.listdir(os.path.join(out_dir, "particles"))) ==
              ["particles.ffconcat", "particles_1.png"], "-view particles -latestTime",
              out + err + str(os.listdir(out_dir)))
        code, out, err = run(exe, "-case", root, "-view", "side")
        check(code == 1 and "-view: unknown 'side'; valid: front, particles, preview (views of renderDict)"
              in err, "unknown view", err)

        # A missing input names the file and what makes it, before any image is written.
        shutil.rmtree(out_dir)
        os.remove(os.path.join(root, "1", "surface", "fluid.ply"))
        code, out, err = run(exe, "-case", root)
        check(code == 1 and "1/surface/*.ply: no surface mesh (run sphSurface)" in err,
              "missing mesh names the file and sphSurface", err)
        check(not os.path.exists(out_dir), "no image written when an input is missing")
        shutil.rmtree(os.path.join(root, "1", "whitewater"))
        code, out, err = run(exe, "-case", root, "-time", "1", "-view", "particles")
        check(code == 0, "a view that needs neither renders", err)

        # Dictionary errors: file:line, key, expected, found.
        with open(os.path.join(root, "system", "renderDict"), "a") as f:
            f.write("smaples 3;\n")
        code, out, err = run(exe, "-case", root)
        check(code == 1 and "renderDict" in err and "'smaples'" in err and "samples" in err,
              "a misspelt key is an error with a suggestion", err)
        os.remove(os.path.join(root, "system", "renderDict"))
        code, out, err = run(exe, "-case", root)
        check(code == 1 and "system/renderDict: no such file (copy the annotated etc/renderDict"
              in err, "missing renderDict", err)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    print("%d failure(s)" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
