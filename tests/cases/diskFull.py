#!/usr/bin/env python3
"""A write that fails for lack of space ends in one clear error line naming the file, and
leaves no half-written folder (issue 16), on the small dam break of caseWriters.py.

- Always (unprivileged, any file system): RLIMIT_FSIZE (`ulimit -f`) with SIGXFSZ ignored,
  so that write(2) fails with EFBIG past the limit, as it fails with ENOSPC on a full disk.
  sphSolve's first time and sphSurface's surface/ fail: exit 1, one error line (the last
  line of stderr) naming the field or mesh file under its time folder, no time folder or
  surface/ made, no staging folder left, the case lock released, the earlier times whole.
- Where this machine lets root mount (a private mount namespace, `unshare -m`): a tmpfs
  that fills up after a few times. sphSolve stops at the write that finds the disk full
  with one error line saying so, and every time written before it is whole. Where the
  mount is refused the script says so and the unprivileged part above stands alone.

Usage: diskFull.py BINDIR SOURCEDIR
"""
import os
import re
import resource
import shutil
import signal
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseWriters import (broken_times, check, command, control, main, make_case,  # noqa
                         run, staging, times)


def file_size_limit(limit):
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # inherited by exec: EFBIG, not a kill
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def one_error(app, err, root, folder, reason):
    """The error line when it is stderr's only error and last line, names a file under
    `root`/<time>/`folder`/ and gives `reason`; else None."""
    lines = err.strip().splitlines()
    errors = [l for l in lines if ": error: " in l]
    pattern = r"%s: error: %s/([^/ ]+)/%s/[^/ ]+: .*(%s)" % (app, re.escape(root), folder,
                                                            reason)
    if len(errors) != 1 or lines[-1] != errors[0]:
        return None
    return re.match(pattern, errors[0])


def under_ulimit(bindir, source, tmp):
    root = os.path.join(tmp, "ulimit")
    make_case(root, bindir, source, end="0.05", every=5, fmt="ascii")
    # 1000 positions in ascii take ~30 kB; solverInfo.dat's first 5 rows, ~1 kB.
    p = subprocess.run(command(bindir, "sphSolve", "-case", root), capture_output=True,
                       text=True, preexec_fn=file_size_limit(16384))
    m = one_error("sphSolve", p.stderr, root, "fluid", "File too large")
    check(p.returncode == 1 and m, "sphSolve: one error line naming the field file and the "
          "reason", p.stderr)
    check(times(root) == ["0"] and staging(root) == [] and broken_times(root) == {},
          "sphSolve: no time folder made, no staging left, 0/ whole",
          "%s %s" % (os.listdir(root), staging(root)))
    check(not os.path.exists(os.path.join(root, ".sphSolve.lock")), "sphSolve: lock released")

    control(root, end="0.02", every=10)
    code, out, err = run(bindir, "sphSolve", "-case", root)
    written = times(root)
    check(code == 0 and len(written) >= 3, "sphSolve without the limit writes times", err)
    # A surface.ply of 1000 particles takes ~100 kB.
    p = subprocess.run(command(bindir, "sphSurface", "-case", root), capture_output=True,
                       text=True, preexec_fn=file_size_limit(4096))
    m = one_error("sphSurface", p.stderr, root, "surface", "File too large")
    check(p.returncode == 1 and m, "sphSurface: one error line naming the mesh file and the "
          "reason", p.stderr)
    made = [t for t in times(root) if os.path.exists(os.path.join(root, t, "surface"))]
    check(times(root) == written and made == [] and staging(root) == [] and
          broken_times(root) == {}, "sphSurface: no surface/ made, no staging left, the "
          "times whole", "%s %s" % (made, staging(root)))


def inner_tmpfs(source_case, bindir, mount, out):
    """Run inside `unshare -m`: a tmpfs with room for a few times, sphSolve on a copy of
    the case in it, then the case copied back out to `out`."""
    used = sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(source_case)
               for f in fs)
    size_kb = (used + 300 * 1024) // 1024
    os.makedirs(mount, exist_ok=True)
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%dk" % size_kb, "spindrift", mount],
                   check=True, capture_output=True)
    root = os.path.join(mount, "case")
    shutil.copytree(source_case, root)
    p = subprocess.run(command(bindir, "sphSolve", "-case", root), capture_output=True,
                       text=True)
    shutil.copytree(root, out, symlinks=True)
    with open(os.path.join(out, "result"), "w") as f:
        f.write("%d\n%s\n%s" % (p.returncode, root, p.stderr))


def on_tmpfs(bindir, source, tmp):
    case = os.path.join(tmp, "tmpfs-source")
    make_case(case, bindir, source, end="1", every=2)
    out = os.path.join(tmp, "tmpfs-result")
    unshare = shutil.which("unshare")
    p = unshare and subprocess.run(
        [unshare, "-m", "--propagation", "private", sys.executable, os.path.abspath(__file__),
         "--inner", case, bindir, os.path.join(tmp, "mnt"), out], capture_output=True,
        text=True)
    if not p or p.returncode != 0 or not os.path.exists(os.path.join(out, "result")):
        print("note: tmpfs part not run: no private mount here (%s); the RLIMIT_FSIZE part "
              "above stands for it" % (p.stderr.strip().splitlines()[-1:] if p else
                                       "no unshare"))
        return
    code, root, err = open(os.path.join(out, "result")).read().split("\n", 2)
    m = one_error("sphSolve", err, root, "(fluid|uniform)",
                  "No space left on device|disk full")
    check(code == "1" and m, "tmpfs: sphSolve stops with one error line naming the file and "
          "the full disk", err)
    left = times(out)
    check(len(left) >= 3, "tmpfs: the times before the full disk were written: %s" % left)
    check(m and m.group(1) not in left, "tmpfs: the time that found the disk full is absent")
    check(broken_times(out) == {} and staging(out) == [], "tmpfs: every time written is "
          "whole, no staging left", "%s %s" % (broken_times(out), staging(out)))
    code, _, err = run(bindir, "sphToVTK", "-case", out, "-noBoundary")
    check(code == 0, "tmpfs: sphToVTK reads every time", err)


if __name__ == "__main__":
    if sys.argv[1] == "--inner":
        inner_tmpfs(*sys.argv[2:6])
    else:
        main("diskFull", under_ulimit, on_tmpfs)
