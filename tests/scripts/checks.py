"""The script tests' shared checks: each check records a failure instead of stopping, so one
run reports every failed check; finish() prints them and exits non-zero when any failed."""
import sys

failures = []


def check(what, cond, detail=""):
    if not cond:
        failures.append(f"{what}: {detail}")


def finish(name):
    for f in failures:
        print("FAIL", f)
    print(f"{name}:", "all checks passed" if not failures else f"{len(failures)} failed")
    sys.exit(1 if failures else 0)
