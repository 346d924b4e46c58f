"""Shared by the tests/fsi scripts: tool paths, a scratch folder, ok/FAIL checks, tool runs, the
recorded model decisions."""
import os
import subprocess
import sys

import h5py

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


def sh(cmd, expect=0, cwd=None):
    """Runs a command; exits the test if its exit code is not `expect` (None: any)."""
    r = subprocess.run([str(a) for a in cmd], capture_output=True, text=True, cwd=cwd, timeout=600)
    if expect is not None and r.returncode != expect:
        sys.exit("%s exited %d (expected %d)\n%s\n%s" % (" ".join(map(str, cmd)), r.returncode, expect, r.stdout,
                                                         r.stderr))
    return r


def run(tool, *args, expect=0, quiet=True):
    """Runs BIN/tool (with --quiet unless quiet=False), as sh()."""
    return sh([os.path.join(BIN, tool)] + (["--quiet"] if quiet else []) + list(args), expect=expect)


def decisions(path):
    """The file's model decisions (attribute model_decisions, "what: decision" lines) as a dict."""
    with h5py.File(path, "r") as f:
        d = [x.decode() if isinstance(x, bytes) else str(x) for x in f.attrs.get("model_decisions", [])]
    return {x.split(": ", 1)[0]: x.split(": ", 1)[1] for x in d}


def finish():
    if failures:
        sys.exit("%d failure(s): %s" % (len(failures), "; ".join(failures)))
