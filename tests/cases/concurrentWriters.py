#!/usr/bin/env python3
"""Writers and readers of one case at once (issue 16), on the small dam break of
caseWriters.py:

- purgeWrite against readers: sphSolve writes a time every step and keeps the newest 2
  while sphSurface, sphFoam, sphRender and sphToVTK run over the case in loops, so that
  the times they listed vanish under them. Over several runs: no reader fails (a vanished
  time is skipped with a warning), no folder is left without its fluid (sphSurface once
  left folders holding surface/ alone), no staging folder is left, and the solver keeps
  exactly its newest 2 times.
- two sphSolve on one case: the second refuses with one error line naming the holder's
  pid and host and the lock file, and writes nothing; the first runs on undisturbed and
  removes its lock at the end; sphSample, which rewrites the solver's inputs, refuses too.

Usage: concurrentWriters.py BINDIR SOURCEDIR
"""
import os
import re
import shutil
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from caseWriters import (broken_times, check, command, main, make_case, run,  # noqa
                         staging, times)

READERS = {
    "sphSurface": [],
    "sphToVTK": ["-noBoundary"],
    "sphRender": [],
    "sphFoam": [],
}
RUNS = 3


def wait_until(cond, proc, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline and proc.poll() is None and not cond():
        time.sleep(0.01)
    return cond()


def reader_loop(bindir, app, root, solver, results):
    """Runs `app` over the case again and again until the solver has ended."""
    while True:
        last = solver.poll() is not None
        code, out, err = run(bindir, app, "-case", root, *READERS[app])
        results.append((app, code, err))
        if last:
            return


def purge_race(bindir, source, tmp):
    root = os.path.join(tmp, "purge")
    make_case(root, bindir, source, end="0.08", every=1, purge=2)
    skipped = reads = 0
    for n in range(RUNS):
        for t in times(root)[1:]:
            shutil.rmtree(os.path.join(root, t))
        log = open(os.path.join(root, "log.sphSolve"), "w")
        solver = subprocess.Popen(command(bindir, "sphSolve", "-case", root), stdout=log,
                                  stderr=subprocess.PIPE, text=True)
        # sphFoam needs two fluid times: 0 and a first written one.
        wait_until(lambda: len(times(root)) >= 3, solver)
        results = []
        threads = [threading.Thread(target=reader_loop, args=(bindir, app, root, solver, results))
                   for app in READERS]
        for t in threads:
            t.start()
        solver_err = solver.communicate()[1]
        for t in threads:
            t.join()
        log.close()
        check(solver.returncode == 0, "run %d: sphSolve ends normally" % n, solver_err)
        failed = [(app, code, err) for app, code, err in results if code != 0]
        check(not failed, "run %d: all %d reader runs succeed while times vanish" %
              (n, len(results)), "\n".join("%s (exit %d): %s" % f for f in failed[:4]))
        check(all(" error" not in err for _, _, err in results),
              "run %d: no reader reports an error" % n)
        check(broken_times(root) == {}, "run %d: every time folder holds its whole fluid "
              "(no orphan surface/ or whitewater/)" % n, broken_times(root))
        check(len(times(root)) == 3, "run %d: 0 and the newest 2 times remain (purgeWrite 2)"
              % n, times(root))
        check(staging(root) == [], "run %d: no staging folder is left" % n, staging(root))
        reads += len(results)
        skipped += sum(err.count("the time folder was removed while in use")
                       for _, _, err in results)
    # How often the race was met: not asserted, it depends on the machine's speed.
    print("note: %d reader runs, %d times skipped because sphSolve removed them meanwhile" %
          (reads, skipped))


def two_solvers(bindir, source, tmp):
    root = os.path.join(tmp, "two")
    make_case(root, bindir, source, end="0.3", every=20)
    lock = os.path.join(root, ".sphSolve.lock")
    log = open(os.path.join(root, "log.first"), "w")
    first = subprocess.Popen(command(bindir, "sphSolve", "-case", root), stdout=log,
                             stderr=subprocess.STDOUT)
    check(wait_until(lambda: len(times(root)) >= 2, first), "the first sphSolve writes a time")
    code, out, err = run(bindir, "sphSolve", "-case", root)
    running = first.poll() is None
    pattern = (r"sphSolve: error: %s: locked by sphSolve pid %d on host %s since \S+ "
               r"\(remove %s if that process is gone\)$" %
               (re.escape(root), first.pid, re.escape(socket.gethostname()), re.escape(lock)))
    lines = err.strip().splitlines()
    check(running and code == 1 and len(lines) == 1 and re.match(pattern, lines[0]),
          "a second sphSolve refuses in one line naming the holder's pid, host and lock file",
          "exit %d, first running %s:\n%s\nexpected: %s" % (code, running, err, pattern))
    check("Written time" not in out, "the second sphSolve writes nothing", out)
    # sphSample rewrites the solver's inputs: it refuses too, naming the running sphSolve.
    code, out, err = run(bindir, "sphSample", "-case", root)
    check(first.poll() is None and code == 1 and re.search(
        r"sphSample: error: %s: locked by sphSolve pid %d on host " % (re.escape(root), first.pid),
        err) is not None, "sphSample on a running case refuses, naming the sphSolve", err)
    first.wait()
    log.close()
    written = re.findall(r"^Written time (\S+)$", open(log.name).read(), flags=re.M)
    check(first.returncode == 0 and times(root) == ["0"] + written,
          "the first runs on undisturbed: its times are all there are",
          "%s vs %s" % (times(root), written))
    check(not os.path.exists(lock), "the lock file goes with the first sphSolve")
    code, out, err = run(bindir, "sphSolve", "-case", root)
    check(code == 0 and "lock" not in err, "then a new sphSolve runs", err)


if __name__ == "__main__":
    main("concurrentWriters", purge_race, two_solvers)
