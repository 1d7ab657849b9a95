#!/usr/bin/env python3
"""A SIGKILL at any moment never leaves a broken time folder (issue 16), on the small dam
break of caseWriters.py writing a time every step with purgeWrite 3:

- sphSolve is killed again and again, each run restarted from the latest time: after a
  delay, the moment one of its staging folders (.<t>.tmp-PID-N) appears (mid-write), and
  the moment one of its purge's hidden folders (.<t>.old-PID-N) appears (mid-removal).
  After each kill every visible time folder is whole and sphToVTK reads them all; the
  restart takes over the killed run's lock with one warning and sweeps the staging
  folders the killed run left.
- sphSurface and sphFoam are killed the moment they stage surface/ or whitewater/ in a
  time: the time keeps its fluid, and its surface/ is absent or whole (sphToVTK reads it).

Polling finds the staging folders, so where each kill lands varies from run to run; what is
asserted holds wherever it lands, and at least one kill must land mid-write.

Usage: killedWriters.py BINDIR SOURCEDIR
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseWriters import (broken_times, check, command, control, main, make_case,  # noqa
                         run, staging, times)


def owned(paths, pid, tag):
    return [p for p in paths if re.search(r"\.%s-%d-\d+$" % (tag, pid), p)]


def start(bindir, app, root):
    log = open(os.path.join(root, "log." + app), "a")
    return subprocess.Popen(command(bindir, app, "-case", root), stdout=log,
                            stderr=subprocess.PIPE, text=True), log


def files_in(folder):
    count = 0
    for _, _, files in os.walk(folder):  # a folder renamed meanwhile just ends the walk
        count += len(files)
    return count


def kill_when(proc, root, tag, recursive, timeout=5.0, files=0):
    """SIGKILLs `proc` as soon as a staging name of its own with `tag` shows in the case
    holding at least `files` files (or after `timeout`; for tag None, after `timeout`
    seconds). Returns the staging names of the killed process left behind, and its
    stderr."""
    deadline = time.time() + timeout
    while tag and time.time() < deadline and proc.poll() is None:
        mine = owned(staging(root, recursive), proc.pid, tag)
        if mine and (files == 0 or files_in(mine[0]) >= files):
            break
    while not tag and time.time() < deadline and proc.poll() is None:
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    err = proc.communicate()[1]
    left = staging(root, recursive)
    return owned(left, proc.pid, "tmp") + owned(left, proc.pid, "old"), err


def readable(bindir, root, what):
    shutil.rmtree(os.path.join(root, "VTK"), ignore_errors=True)
    code, out, err = run(bindir, "sphToVTK", "-case", root, "-noBoundary")
    check(code == 0 and "warning" not in err, what + ": sphToVTK reads every time", err)


def kill_solver(bindir, source, tmp):
    root = os.path.join(tmp, "solve")
    # An end time that no run reaches before its kill, however fast the machine.
    make_case(root, bindir, source, end="10", every=1, purge=3)
    lock = os.path.join(root, ".sphSolve.lock")
    # After a delay; mid-write with 0, 2, 4 and 7 of the time's 7 files staged (fluid/'s
    # six fields and uniform/time); mid-removal.
    plan = [(None, d) for d in (0.15, 0.3, 0.45)] + [("tmp", k) for k in (0, 2, 4, 7)] + \
        [("old", 0)] * 3
    mid_write = 0
    previous = None  # the killed pid whose lock the next run must take over
    for n, (tag, arg) in enumerate(plan):
        proc, log = start(bindir, "sphSolve", root)
        if tag:
            left, err = kill_when(proc, root, tag, False, files=arg)
            what = "kill %d (%s)" % (n, "with %d files staged" % arg if tag == "tmp" else
                                     "mid-removal")
        else:
            left, err = kill_when(proc, root, None, False, timeout=arg)
            what = "kill %d (after %.2f s)" % (n, arg)
        log.close()
        if previous:
            check("taking over the stale lock of sphSolve pid %d" % previous in err,
                  what + ": the run took over the lock the killed one left", err)
        mid_write += 1 if owned(left, proc.pid, "tmp") else 0
        check(proc.returncode == -signal.SIGKILL, what + ": sphSolve was killed",
              proc.returncode)
        check(broken_times(root) == {}, what + ": every time folder is whole, left: %s" %
              [os.path.basename(p) for p in left], broken_times(root))
        readable(bindir, root, what)
        previous = proc.pid if os.path.exists(lock) else None
    check(mid_write >= 1, "at least one kill landed while sphSolve was writing a time "
          "(%d of %d)" % (mid_write, len(plan)))
    control(root, end="%.6g" % (float(times(root)[-1]) + 0.005), every=1, purge=3)
    code, out, err = run(bindir, "sphSolve", "-case", root)
    check(code == 0, "the run restarted after the kills ends normally", err)
    if previous:
        check("taking over the stale lock of sphSolve pid %d" % previous in err and
              err.count("warning") == 1, "it takes over the killed run's lock with one "
              "warning", err)
    check(staging(root, False) == [], "it swept the staging folders the killed runs left",
          staging(root, False))
    check(broken_times(root) == {} and not os.path.exists(lock),
          "all times whole, the lock gone", broken_times(root))


def kill_reader(bindir, root, app, set_name):
    for n in range(3):
        proc, log = start(bindir, app, root)
        left, err = kill_when(proc, root, "tmp", True)
        log.close()
        what = "%s kill %d" % (app, n)
        staged = [p for p in left if os.path.basename(p).startswith("." + set_name + ".")]
        check(proc.returncode == -signal.SIGKILL, what + ": killed %s" %
              ("mid-write" if staged else "(not caught writing)"), proc.returncode)
        check(broken_times(root) == {}, what + ": every time keeps its fluid and a whole or "
              "no " + set_name + "/", broken_times(root))
        readable(bindir, root, what)
    # The next run writes every time again and sweeps what the killed ones left there.
    code, out, err = run(bindir, app, "-case", root)
    check(code == 0 and staging(root) == [], app + " then runs to the end and leaves no "
          "staging folder", err + str(staging(root)))


def kill_readers(bindir, source, tmp):
    root = os.path.join(tmp, "solve")  # as kill_solver left it
    kill_reader(bindir, root, "sphSurface", "surface")
    kill_reader(bindir, root, "sphFoam", "whitewater")


if __name__ == "__main__":
    main("killedWriters", kill_solver, kill_readers)
