"""The ok/FAIL lines and the tally that the script tests print, in one place."""


class Checklist:
    """check(cond, what, detail) prints `ok: what` or `FAIL: what` and the detail, counts
    both, and returns cond; summary() prints the tally and gives the exit status."""

    def __init__(self):
        self.passes = 0
        self.failures = 0

    def __call__(self, cond, what, detail=""):
        print(("ok: " if cond else "FAIL: ") + what + ("" if cond else "\n" + detail))
        if cond:
            self.passes += 1
        else:
            self.failures += 1
        return cond

    def summary(self):
        print("%d passed, %d failed" % (self.passes, self.failures))
        return 1 if self.failures else 0
