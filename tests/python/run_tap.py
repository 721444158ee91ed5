#!/usr/bin/env python3
"""Run tests/python/test_*.py and print one TAP line per test method.

Exits non-zero when a test fails.  tests/run calls it from the top of the
tree; it can also be run by hand: python3 tests/python/run_tap.py [-v]
"""

import os
import sys
import time
import unittest

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


class TapResult(unittest.TestResult):
    def __init__(self, verbose):
        super().__init__()
        self.count = 0
        self.verbose = verbose
        self.started = 0.0

    def name(self, test):
        parts = test.id().split(".")
        return parts[0] + "." + parts[-1] if len(parts) > 1 else test.id()

    def startTest(self, test):
        super().startTest(test)
        self.started = time.time()

    def report(self, test, ok, note=""):
        self.count += 1
        took = " # %.2fs" % (time.time() - self.started) if self.verbose and not note else ""
        print("%s %d - %s%s%s" % ("ok" if ok else "not ok", self.count, self.name(test),
                                  note, took), flush=True)

    def diagnose(self, test, err):
        for line in self._exc_info_to_string(err, test).rstrip().splitlines():
            print("# " + line)

    def addSuccess(self, test):
        super().addSuccess(test)
        self.report(test, True)

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self.report(test, False)
        self.diagnose(test, err)

    def addError(self, test, err):
        super().addError(test, err)
        self.report(test, False)
        self.diagnose(test, err)

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self.report(test, True, " # SKIP " + reason)

    def addExpectedFailure(self, test, err):
        super().addExpectedFailure(test, err)
        self.report(test, True, " # TODO expected failure")

    def addUnexpectedSuccess(self, test):
        super().addUnexpectedSuccess(test)
        self.report(test, False, " # unexpected success")


def main():
    verbose = "-v" in sys.argv[1:]
    suite = unittest.defaultTestLoader.discover(HERE, pattern="test_*.py", top_level_dir=HERE)
    result = TapResult(verbose)
    suite.run(result)
    print("1..%d" % result.count)
    return 0 if result.wasSuccessful() and result.count > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
