"""Shared by the tests/fsi scripts: tool paths, a scratch folder, ok/FAIL checks, tool runs."""
import os
import subprocess
import sys

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
SRC = os.environ.get("FRACFSI_SOURCE", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
failures = []


def scratch(name):
    """FRACFSI_TMP/name, created; returns a function mapping a file name into it."""
    d = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), name)
    os.makedirs(d, exist_ok=True)
    return lambda f: os.path.join(d, f)


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(tool, *args, expect=0, quiet=True):
    """Runs BIN/tool (with --quiet unless quiet=False); exits the test if the exit code is not `expect`
    (None: any)."""
    cmd = [os.path.join(BIN, tool)] + (["--quiet"] if quiet else []) + [str(a) for a in args]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if expect is not None and r.returncode != expect:
        sys.exit("%s exited %d (expected %d)\n%s\n%s" % (" ".join(cmd), r.returncode, expect, r.stdout, r.stderr))
    return r


def finish():
    if failures:
        sys.exit("%d failure(s): %s" % (len(failures), "; ".join(failures)))
