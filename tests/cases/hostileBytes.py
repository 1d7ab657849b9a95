#!/usr/bin/env python3
"""Bytes from a file never reach the terminal raw: each application given a dictionary
whose key holds an ESC sequence, the 8-bit CSI, a C1 control in UTF-8 and bytes that are
not UTF-8 answers with one error line that spells them as \\xNN escapes (an ESC once reached
the terminal; issue 16), and valid UTF-8 in a key passes unchanged.

The case: tutorials/damBreak sampled here and given a fluid time copied from 0, so that
every application gets as far as reading its own dictionary.

usage: hostileBytes.py <bin dir> <source dir>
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

# What each application reads before any particle: its own dictionary.
DICTIONARIES = {
    "sphSample": "system/sampleDict",
    "sphSolve": "system/sphSolution",
    "sphSurface": "system/surfaceDict",
    "sphFoam": "system/foamDict",
    "sphRender": "system/renderDict",
}
HOSTILE_KEY = b"bad\x1bc\x9b31m\xc2\x9bkey\xff\xfe"
ESCAPED_KEY = r"bad\x1bc\x9b31m\xc2\x9bkey\xff\xfe"
UTF8_KEY = "Wasserst\u00e4nde"


def run(case, app):
    return subprocess.run([os.path.join(BIN, app), "-case", case, "-noBanner"],
                          capture_output=True, timeout=120)


def raw_controls(data):
    """The bytes a terminal would act on: C0 controls but tab and newline, DEL, and any
    byte from 0x80 to 0x9f that is not inside a valid UTF-8 sequence."""
    found = [b for b in data if (b < 0x20 and b not in (9, 10)) or b == 0x7f]
    text = data.decode("utf-8", errors="replace")
    found += [c for c in text if "\x80" <= c <= "\x9f" or c == "\ufffd"]
    return found


def main():
    with tempfile.TemporaryDirectory(prefix="hostileBytes.") as tmp:
        case = os.path.join(tmp, "damBreak")
        copy_tutorial(SOURCE, "damBreak", case)
        p = run(case, "sphSample")
        if p.returncode != 0:
            sys.exit("sphSample failed:\n" + p.stderr.decode(errors="replace")[-2000:])
        shutil.copytree(os.path.join(case, "0"), os.path.join(case, "0.04"))
        for app, relative in DICTIONARIES.items():
            path = os.path.join(case, relative)
            original = open(path, "rb").read()
            for key, shown in ((HOSTILE_KEY, ESCAPED_KEY), (UTF8_KEY.encode(), UTF8_KEY)):
                with open(path, "wb") as f:
                    f.write(original + b"\n" + key + b" 1;\n")
                p = run(case, app)
                lines = [l for l in p.stderr.decode("utf-8", errors="replace").splitlines()
                         if l.strip()]
                what = "%s, key %s in %s" % (app, "with control bytes" if key is HOSTILE_KEY
                                             else "in UTF-8", relative)
                check(p.returncode == 1, what + ": exit status 1 (got %d)" % p.returncode)
                check(len(lines) == 1 and lines[0].startswith(app + ": error: "),
                      what + ": one error line", "\n".join(lines))
                check(not raw_controls(p.stderr) and not raw_controls(p.stdout),
                      what + ": no raw control byte on the terminal",
                      repr(p.stderr[-500:]))
                check(shown in p.stderr.decode("utf-8", errors="replace"),
                      what + ": the key is shown as %s" % shown, repr(p.stderr[-500:]))
                check(re.search(re.escape(relative) + r":\d+: ", p.stderr.decode(
                    "utf-8", errors="replace")) is not None, what + ": file:line named")
            with open(path, "wb") as f:
                f.write(original)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
