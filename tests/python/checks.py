"""What the scripts of tests/python share: a check that records a failure and goes on, the rule
for a library that is missing (skip, exit 77, except where CI=true, where it is a failure), and
the ending (exit 1 when any check failed)."""
import os
import sys


class Checks:
    def __init__(self, name):
        self.name, self.failures = name, []

    def __call__(self, ok, what):
        """Records `what` as a failure unless ok; returns ok, so that a check can guard the next."""
        if not ok:
            self.failures.append(what)
            print(f"{self.name}: FAIL:", what)
        return ok

    def missing(self, error, hint):
        """For `except ImportError as e`: names the module and what installs it, and skips."""
        print(f"{self.name}: {error.name} is missing ({hint})")
        sys.exit(1 if os.environ.get("CI") == "true" else 77)

    def finish(self, summary):
        """The last line: the failures' count, or the summary when every check passed."""
        if self.failures:
            print(f"{self.name}: {len(self.failures)} failure(s)")
            sys.exit(1)
        print(f"{self.name}: {summary}")
        sys.exit(0)
