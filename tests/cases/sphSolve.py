#!/usr/bin/env python3
"""sphSolve as a user runs it: on the dam break of etc/sampleDict at a coarse spacing,
sampled by sphSample. Checks the per-step log and solverInfo.dat, that SIGINT and SIGTERM
finish the step, write that time and exit 0, that a controlDict edit takes effect while
running (runTimeModifiable), that a restart continues from the time written, and that bad
input is one error line and writes nothing.

Usage: sphSolve.py BINDIR SOURCEDIR
"""
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

failures = 0
passes = 0


def check(cond, what, detail=""):
    global failures, passes
    print(("ok: " if cond else "FAIL: ") + what + ("" if cond else "\n" + detail))
    failures += 0 if cond else 1
    passes += 1 if cond else 0


CONTROL = """FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application sphSolve; startFrom latestTime; startTime 0; stopAt endTime; endTime %s;
deltaT 1e-3; writeControl adjustableRunTime; writeInterval 0.05; writeFormat binary;
writePrecision 8; timeFormat general; timePrecision 6; runTimeModifiable true;
"""
G = """FoamFile { version 2.0; format ascii; class uniformDimensionedVectorField; object g; }
dimensions [0 1 -2 0 0 0 0]; value (0 -9.81 0);
"""


def make_case(root, bindir, source, end_time):
    os.makedirs(os.path.join(root, "system"))
    os.makedirs(os.path.join(root, "constant"))
    with open(os.path.join(source, "etc", "sampleDict")) as f:
        sample = re.sub(r"^particleSpacing\s+[^;]+;", "particleSpacing 0.1;", f.read(),
                        flags=re.M)
    with open(os.path.join(root, "system", "sampleDict"), "w") as f:
        f.write(sample)
    for name in ("sphSchemes", "sphSolution"):
        shutil.copy(os.path.join(source, "etc", name), os.path.join(root, "system", name))
    shutil.copy(os.path.join(source, "etc", "fluidProperties"),
                os.path.join(root, "constant", "fluidProperties"))
    write_control(root, end_time)
    with open(os.path.join(root, "constant", "g"), "w") as f:
        f.write(G)
    p = subprocess.run([os.path.join(bindir, "sphSample"), "-case", root],
                       capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        sys.exit("sphSample failed")


def write_control(root, end_time, extra=""):
    path = os.path.join(root, "system", "controlDict")
    with open(path + ".tmp", "w") as f:
        f.write(CONTROL % end_time + extra)
    os.replace(path + ".tmp", path)


def times(root):
    out = []
    for name in os.listdir(root):
        try:
            out.append((float(name), name))
        except ValueError:
            pass
    return [n for _, n in sorted(out)]


def complete(root, name):
    fluid = os.path.join(root, name, "fluid")
    return all(os.path.isfile(os.path.join(fluid, f))
               for f in ("positions", "U", "rho", "p", "id", "phase")) and \
        os.path.isfile(os.path.join(root, name, "uniform", "time"))


def start(bindir, root):
    log = open(os.path.join(root, "log.sphSolve"), "w")
    return subprocess.Popen([os.path.join(bindir, "sphSolve"), "-case", root, "-threads", "1"],
                            stdout=log, stderr=subprocess.STDOUT), log


def wait_for_time(root, name, proc, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline and proc.poll() is None:
        if name in times(root):
            return True
        time.sleep(0.05)
    return name in times(root)


def main():
    bindir, source = sys.argv[1], sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="sphSolve-case-")
    try:
        # A short complete run: log lines, solverInfo, the written times.
        case = os.path.join(tmp, "run")
        make_case(case, bindir, source, "0.1")
        p = subprocess.run([os.path.join(bindir, "sphSolve"), "-case", case, "-threads", "2"],
                           capture_output=True, text=True)
        check(p.returncode == 0, "sphSolve runs the dam break to 0.1 s", p.stdout + p.stderr)
        steps = [l for l in p.stdout.splitlines() if l.startswith("Time = ")]
        check(len(steps) > 10, "one log line per step (%d)" % len(steps))
        check(times(case) == ["0", "0.05", "0.1"], "writes 0.05 and 0.1", str(times(case)))
        check(all(complete(case, t) for t in ("0.05", "0.1")), "time folders are complete")
        info = os.path.join(case, "postProcessing", "sphSolve", "0", "solverInfo.dat")
        rows = [l.split() for l in open(info) if not l.startswith("#")]
        check(len(rows) == len(steps) and all(len(r) == 14 for r in rows),
              "solverInfo.dat: a row of 14 columns per step")
        check(all(r[9] == "0" for r in rows), "no fluid particle behind a wall")
        check("Threads" in p.stdout and "Solver   : SESPH" in p.stdout, "banner and set-up")

        # SIGINT and SIGTERM: finish the step, write that time, exit 0; restart continues.
        for sig in (signal.SIGINT, signal.SIGTERM):
            case = os.path.join(tmp, "signal%d" % sig)
            make_case(case, bindir, source, "10")
            proc, log = start(bindir, case)
            ok = wait_for_time(case, "0.05", proc)
            proc.send_signal(sig)
            rc = proc.wait(timeout=60)
            log.close()
            text = open(os.path.join(case, "log.sphSolve")).read()
            last = times(case)[-1]
            check(ok and rc == 0, "signal %d: exit status 0 (got %s)" % (sig, rc), text[-2000:])
            check(float(last) > 0.05 and complete(case, last),
                  "signal %d: the time of the stop (%s) is written, complete" % (sig, last))
            check("Stop requested by a signal" in text, "signal %d: logged" % sig)
        # Restart from the stopped time: startFrom latestTime goes on from it.
        write_control(case, float(last) + 0.05)
        p = subprocess.run([os.path.join(bindir, "sphSolve"), "-case", case, "-threads", "1"],
                           capture_output=True, text=True)
        check(p.returncode == 0 and ("Start    : time " + last) in p.stdout,
              "restart from the stopped time " + last, p.stdout[-1500:] + p.stderr)
        check(complete(case, times(case)[-1]) and float(times(case)[-1]) > float(last),
              "the restarted run writes later times")

        # runTimeModifiable: stopAt writeNow while running ends the run at the next step.
        case = os.path.join(tmp, "modify")
        make_case(case, bindir, source, "10")
        proc, log = start(bindir, case)
        ok = wait_for_time(case, "0.05", proc)
        write_control(case, "10", "stopAt writeNow;\n")
        st = os.stat(os.path.join(case, "system", "controlDict"))
        os.utime(os.path.join(case, "system", "controlDict"), (st.st_atime, st.st_mtime + 2))
        try:
            rc = proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            rc = None
        log.close()
        text = open(os.path.join(case, "log.sphSolve")).read()
        check(ok and rc == 0 and "controlDict re-read" in text,
              "a controlDict edit (stopAt writeNow) stops the running solver", text[-1500:])
        check(complete(case, times(case)[-1]), "and the time it stopped at is written")

        # Two write times that timePrecision spells alike (1 decimal, fixed: 0.05 and 0.10
        # would both follow '0.0'/'0.1' and 0.15 replace '0.1'): the precision is raised
        # once, with one warning, as OpenFOAM does, and every time gets its own folder.
        case = os.path.join(tmp, "precision")
        make_case(case, bindir, source, "0.15")
        path = os.path.join(case, "system", "controlDict")
        text = open(path).read().replace("timeFormat general; timePrecision 6;",
                                         "timeFormat fixed; timePrecision 1;")
        with open(path, "w") as f:
            f.write(text)
        p = subprocess.run([os.path.join(bindir, "sphSolve"), "-case", case],
                           capture_output=True, text=True)
        warnings = [l for l in p.stderr.splitlines() if "warning" in l]
        written = [t for t in times(case) if t != "0"]
        check(p.returncode == 0 and written == ["0.05", "0.10", "0.15"]
              and all(complete(case, t) for t in written),
              "timePrecision too small: each write time gets its own folder (%s)" % written,
              p.stderr[-1500:])
        check(len(warnings) == 1 and "timePrecision raised from 1 to 2" in warnings[0],
              "and one warning says the precision was raised", "\n".join(warnings))

        # Bad input: one error line naming file:line and key; nothing written.
        case = os.path.join(tmp, "bad")
        make_case(case, bindir, source, "0.1")
        path = os.path.join(case, "system", "sphSolution")
        text = open(path).read().replace("maxDeltaT", "maxDeltaTT")
        open(path, "w").write(text)
        p = subprocess.run([os.path.join(bindir, "sphSolve"), "-case", case],
                           capture_output=True, text=True)
        err = [l for l in p.stderr.splitlines() if "error" in l]
        check(p.returncode == 1 and len(err) == 1 and
              re.search(r"sphSolve: error: .*sphSolution:\d+: .*maxDeltaTT", err[0]) is not None,
              "a misspelt key is one error line with file:line", p.stderr)
        check(times(case) == ["0"] and not os.path.exists(os.path.join(case, "postProcessing")),
              "nothing is written after bad input")
        # -dict FILE stands for system/sphSolution: the good copy runs where the case's own
        # (with the misspelt key) would not.
        good = os.path.join(tmp, "goodSolution")
        open(good, "w").write(text.replace("maxDeltaTT", "maxDeltaT"))
        write_control(case, "0.02")
        p = subprocess.run([os.path.join(bindir, "sphSolve"), "-case", case, "-dict", good],
                           capture_output=True, text=True)
        check(p.returncode == 0 and "0.02" in times(case),
              "-dict FILE is read instead of system/sphSolution", p.stdout[-800:] + p.stderr)

        # Two phases of different viscosity in one run: each particle has its phase's (the
        # log lists both; sphSolve ran every particle with the larger nu once, and then
        # refused the case until phases had their own viscosity, issue 17).
        case = os.path.join(tmp, "phases")
        make_case(case, bindir, source, "0.1")
        props = os.path.join(case, "constant", "fluidProperties")
        text = re.sub(r"^phases\s+\(water\);", "phases (water oil);", open(props).read(),
                      flags=re.M)
        open(props, "w").write(text + "\noil\n{\n    rho0 1000;\n    nu 1e-4;\n}\n")
        phase = os.path.join(case, "0", "fluid", "phase")
        body = open(phase, "rb").read()
        # The sampled case is one phase; mark its first particle oil (binary label 1).
        head, _, rest = body.partition(b"(")
        count = int(head.split()[-1])
        if b"format      binary" in head or b"format binary" in head:
            rest = struct.pack("<i", 1) + rest[4:]
        else:
            values = rest.split(None, 1)
            rest = b"1\n" + values[1]
        open(phase, "wb").write(head + b"(" + rest)
        p = subprocess.run([os.path.join(bindir, "sphSolve"), "-case", case],
                           capture_output=True, text=True)
        check(p.returncode == 0 and re.search(r"Phase +: oil rho0 1000 kg/m\^3, nu 0.0001 "
                                              r"m\^2/s", p.stdout) is not None
              and count > 1, "phases of different nu run, each with its own", p.stdout[-1500:]
              + p.stderr)
        p = subprocess.run([os.path.join(bindir, "sphSolve"), "-help"], capture_output=True,
                           text=True)
        check(p.returncode == 0 and "-case" in p.stdout, "-help")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d passed, %d failed" % (passes, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
