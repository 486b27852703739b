"""The one check helper of the Python tests: a failed check is reported and the test goes on; at the
end, exit_on_failures() makes the process fail if any check did.

Imported from the test's own folder (the script's folder is first on sys.path), so it needs neither
ParaView nor the leaven package.
"""

import sys

failures = []


def check(condition, message):
    """Records and prints \\p message when \\p condition is false."""
    if not condition:
        failures.append(message)
        print("FAILED:", message)


def exit_on_failures():
    """Exits with status 1, after printing their count, if any check failed."""
    if failures:
        print("%d failure(s)" % len(failures))
        sys.exit(1)
