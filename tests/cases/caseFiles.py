"""Reading and editing case files in the script tests: field files (ascii or binary, as
sphSample and sphSolve write them), binary PLY meshes (sphSurface), dictionary blocks, and
clean copies of the tutorials."""
import math
import os
import re
import shutil
import statistics
import struct
import subprocess
import sys
import zlib


def copy_tutorial(source, name, dest):
    """tutorials/`name` of the source tree copied to `dest` as the repository has it: what
    a run of it wrote (`make demo` runs damBreak in place before `make test`) is left out,
    so that a test never restarts from the demo's last time."""
    root = os.path.join(source, "tutorials", name)

    def written(folder, names):
        relative = os.path.relpath(folder, root)
        if relative == ".":
            return [n for n in names if re.match(r"^[0-9]", n) or n.startswith("log.") or
                    n.startswith(".") or n in ("postProcessing", "VTK")]
        if relative == "constant":
            return [n for n in names if n in ("boundary", "particleProperties")]
        return []
    shutil.copytree(root, dest, ignore=written)


def run_allrun(case, bin_dir, source):
    """A tutorial copy's own Allrun, as a user's copy runs it: the applications from
    `bin_dir`, the tree's RunFunctions through SPINDRIFT_DIR, one thread each (ctest runs
    tests side by side). Returns (ok, detail): the script's output tail, and when it failed
    every log's tail too."""
    env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ.get("PATH", ""),
               SPINDRIFT_DIR=source, OMP_NUM_THREADS="1")
    p = subprocess.run(["bash", "Allrun"], cwd=case, env=env, capture_output=True, text=True)
    detail = p.stdout[-2000:] + p.stderr[-2000:]
    if p.returncode != 0:
        for log in sorted(f for f in os.listdir(case) if f.startswith("log.")):
            with open(os.path.join(case, log)) as f:
                detail += "\n== %s ==\n%s" % (log, f.read()[-2000:])
    return p.returncode == 0, detail


def run_app(bin_dir, app, case, *args):
    """One application of `bin_dir` on `case`, one thread (ctest runs tests side by side):
    the finished process, its output captured."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([os.path.join(bin_dir, app), "-case", case] + list(args), env=env,
                          capture_output=True, text=True)


def read_rigid_bodies(time_dir):
    """<time>/uniform/rigidBodies: {body: {entry: a number or a list of numbers}} (mass,
    centreOfMass, position, orientation (w x y z), velocity, angularVelocity, fluidForce,
    fluidTorque), as core/RigidBodyRecord writes it."""
    text = open(os.path.join(time_dir, "uniform", "rigidBodies")).read()
    out = {}
    for name, block in re.findall(r"(\w+)\s*\{([^}]*)\}", text):
        if name == "FoamFile":
            continue
        entries = {}
        for key, value in re.findall(r"(\w+)\s+([^;]+);", block):
            numbers = [float(v) for v in value.strip("() ").split()]
            entries[key] = numbers if value.strip().startswith("(") else numbers[0]
        out[name] = entries
    return out


def water_level(positions, spacing, keep):
    """The water level from the top particles: the median over columns one spacing wide
    (along x) of each column's highest particle, plus half a spacing; only particles for
    which keep(p) holds (away from bodies) count."""
    columns = {}
    for p in positions:
        if keep(p):
            k = round(p[0] / spacing)
            columns[k] = max(columns.get(k, -1e30), p[1])
    return statistics.median(columns.values()) + spacing / 2


def time_folders(case):
    """The names of the case's time folders, in time order."""
    return sorted((t for t in os.listdir(case) if re.fullmatch(r"[0-9.e+-]+", t)), key=float)


def read_field(path):
    """A Spindrift (OpenFOAM) field file, ascii or binary: (class, the values as one flat
    list, components per value)."""
    with open(path, "rb") as f:
        data = f.read()
    head_end = data.index(b"}") + 1
    head = data[:head_end].decode()
    cls = re.search(r"class\s+(\w+);", head).group(1)
    fmt = re.search(r"format\s+(\w+);", head).group(1)
    m = re.compile(rb"\s*(?://[^\n]*\s*)*(\d+)\s*\(").match(data, head_end)
    n, at = int(m.group(1)), m.end()
    comp = 3 if cls == "vectorField" else 1
    if fmt == "binary":
        arch = re.search(r'arch\s+"([^"]+)"', head)
        bits = 64
        if arch:
            found = re.search(r"%s=(\d+)" % ("label" if cls == "labelField" else "scalar"),
                              arch.group(1))
            bits = int(found.group(1)) if found else 32 if cls == "labelField" else 64
        code = {("labelField", 32): "i", ("labelField", 64): "q"}.get(
            (cls, bits), "f" if bits == 32 else "d")
        values = list(struct.unpack_from("<%d%s" % (n * comp, code), data, at))
    else:
        body = data[at:data.rindex(b")")].decode().replace("(", " ").replace(")", " ").split()
        values = [int(v) if cls == "labelField" else float(v) for v in body]
    if len(values) != n * comp:
        raise ValueError("%s: expected %d values, found %d" % (path, n * comp, len(values)))
    return cls, values, comp


def field_values(path):
    """The values of a field file: 3-tuples for a vectorField, numbers otherwise."""
    _, values, comp = read_field(path)
    if comp == 3:
        return [tuple(values[3 * i:3 * i + 3]) for i in range(len(values) // 3)]
    return values


def edit_once(path, pattern, replacement):
    """Replaces the one match of the regular expression `pattern` (multiline, dot matches
    newlines) in the file `path`; exits naming the file when there is none."""
    text = open(path).read()
    text, count = re.subn(pattern, replacement, text, count=1, flags=re.M | re.S)
    if count != 1:
        sys.exit("%s: no match for %r" % (path, pattern))
    open(path, "w").write(text)


def set_entry(path, key, value):
    """Sets the first entry `key` of the dictionary file `path` to `value`; exits naming
    the file when it has none."""
    with open(path) as f:
        text = f.read()
    text, count = re.subn(r"^(\s*%s\s+)[^;]+;" % re.escape(key), r"\g<1>%s;" % value, text,
                          count=1, flags=re.M)
    if count != 1:
        sys.exit("%s: no entry %s" % (path, key))
    with open(path, "w") as f:
        f.write(text)


def swap_block(text, keyword, replacement):
    """`text` (a dictionary) with the entry `keyword { ... }` replaced by `replacement`."""
    start = text.index(keyword)
    depth, end = 0, text.index("{", start)
    for end in range(end, len(text)):
        depth += {"{": 1, "}": -1}.get(text[end], 0)
        if depth == 0:
            break
    return text[:start] + replacement + text[end + 1:]


PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
             "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I",
             "uint32": "I", "float": "f", "float32": "f", "double": "d", "float64": "d"}


def read_png(path):
    """(width, height, rows of (r, g, b) tuples) of an 8-bit RGB or RGBA, non-interlaced
    PNG, as sphRender writes them, decoded by the PNG specification (zlib and the five
    row filters) without our writer's code."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG" % path)
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError("%s: only 8-bit RGB(A) non-interlaced PNGs are read" % path)
    bpp = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), width * bpp
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = previous[i], previous[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, bpp)])
        previous = line
    return width, height, rows


def read_ply(path):
    """A binary little-endian PLY: (vertices as (x, y, z), faces as index tuples)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    head = data[:end].decode("ascii").splitlines()
    if "format binary_little_endian 1.0" not in head:
        raise ValueError(path + ": not a binary little-endian PLY")
    elements = []
    for line in head:
        words = line.split()
        if words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            elements[-1][2].append(words[1:])
    at, vertices, faces = end, [], []
    for name, count, props in elements:
        for _ in range(count):
            row = []
            for p in props:
                if p[0] == "list":
                    k = struct.unpack_from("<" + PLY_TYPES[p[1]], data, at)[0]
                    at += struct.calcsize(PLY_TYPES[p[1]])
                    row.append(struct.unpack_from("<%d%s" % (k, PLY_TYPES[p[2]]), data, at))
                    at += k * struct.calcsize(PLY_TYPES[p[2]])
                else:
                    row.append(struct.unpack_from("<" + PLY_TYPES[p[0]], data, at)[0])
                    at += struct.calcsize(PLY_TYPES[p[0]])
            if name == "vertex":
                vertices.append(tuple(row[:3]))
            elif name == "face":
                faces.append(row[0])
    return vertices, faces


def mesh_area_volume(vertices, faces):
    """Surface area and enclosed volume (divergence theorem) of a closed mesh."""
    area = volume = 0.0
    for face in faces:
        for k in range(1, len(face) - 1):
            a, b, c = vertices[face[0]], vertices[face[k]], vertices[face[k + 1]]
            u = [b[i] - a[i] for i in range(3)]
            w = [c[i] - a[i] for i in range(3)]
            cross = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                     u[0] * w[1] - u[1] * w[0]]
            area += 0.5 * math.sqrt(sum(x * x for x in cross))
            volume += sum(a[i] * (b[(i + 1) % 3] * c[(i + 2) % 3] - b[(i + 2) % 3] * c[(i + 1) % 3])
                          for i in range(3)) / 6.0
    return area, abs(volume)


def sphericity(path):
    """Wadell's sphericity pi^(1/3) (6 V)^(2/3) / A of a PLY mesh: 1 for a sphere, 0.806
    for a cube."""
    area, volume = mesh_area_volume(*read_ply(path))
    return math.pi ** (1.0 / 3.0) * (6.0 * volume) ** (2.0 / 3.0) / area
