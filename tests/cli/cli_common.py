"""The tests/cli helpers on top of tests/fracfsi_test.py (not a test itself: CTest only runs test_*.py).

Environment (set by CTest, see CMakeLists.txt):
  FRACFSI_BIN     the tools directory (build/bin)
  FRACFSI_SOURCE  the repository
  FRACFSI_TMP     a scratch directory (created if missing)
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from fracfsi_test import SRC as SOURCE, TMP_ROOT  # noqa: E402,F401  (the one harness, tests/fracfsi_test.py)

BIN = os.environ.get("FRACFSI_BIN", "")  # no default: require_bin() names the missing variable

TIMEOUT_S = 120

# "TOOL: WHAT (1.23 s, 45.6 MiB peak)" (lib/cli/tool.cpp, docs/cli.md)
SUMMARY_RE = re.compile(r"^(?P<tool>[\w.-]+): (?P<what>.+) \((?P<time>[0-9.eE+-]+) s, "
                        r"(?P<mem>[0-9.]+) (?P<unit>B|KiB|MiB|GiB|TiB) peak\)$")


def require_bin():
    if not BIN or not os.path.isdir(BIN):
        sys.stderr.write("FRACFSI_BIN must name the tools directory (run through ctest -L cli)\n")
        sys.exit(2)


def tool_path(name):
    return os.path.join(BIN, name)


def tools():
    """Every executable in FRACFSI_BIN, sorted."""
    require_bin()
    out = []
    for name in sorted(os.listdir(BIN)):
        p = os.path.join(BIN, name)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            out.append(name)
    return out


def project_version():
    with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
        m = re.search(r"project\(\s*fracfsi\s+VERSION\s+([0-9][0-9A-Za-z.+-]*)", f.read())
    assert m, "no project(fracfsi VERSION ...) in CMakeLists.txt"
    return m.group(1)


class Result:
    def __init__(self, argv, proc):
        self.argv = argv
        self.rc = proc.returncode
        self.out = proc.stdout
        self.err = proc.stderr

    def describe(self):
        return "command: %s\nexit code: %s\n--- stdout ---\n%s--- stderr ---\n%s" % (
            " ".join(self.argv), self.rc, self.out, self.err)


def run(tool, *args, cwd=None):
    argv = [tool_path(tool)] + [str(a) for a in args]
    proc = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd,
                          timeout=TIMEOUT_S)
    return Result(argv, proc)


def run_many(calls, workers=4):
    """[(tool, args, cwd)] -> [Result], run concurrently (each tool start costs a shared-library load)."""
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max(1, min(workers, len(calls)))) as pool:
        return list(pool.map(lambda c: run(c[0], *c[1], cwd=c[2]), calls))


def make_workdir(prefix):
    os.makedirs(TMP_ROOT, exist_ok=True)
    return tempfile.mkdtemp(prefix=prefix + "-", dir=TMP_ROOT)


class ToolTestCase(unittest.TestCase):
    """Base class: a per-class scratch dir (removed when every test passed) and assertions."""

    maxDiff = None
    PREFIX = "cli"

    @classmethod
    def setUpClass(cls):
        require_bin()
        cls.work = make_workdir(cls.PREFIX + "-" + cls.__name__)
        cls._failed = False

    @classmethod
    def tearDownClass(cls):
        if not cls._failed and not os.environ.get("FRACFSI_KEEP_TMP"):
            shutil.rmtree(cls.work, ignore_errors=True)

    def run(self, result=None):  # noqa: A003 -- unittest's hook; remembers failures to keep the scratch dir
        result = result if result is not None else self.defaultTestResult()
        n = len(result.failures) + len(result.errors)
        super().run(result)
        if len(result.failures) + len(result.errors) > n:
            type(self)._failed = True
        return result

    def subdir(self, name):
        d = os.path.join(self.work, name)
        os.makedirs(d, exist_ok=True)
        return d

    # -- assertions -----------------------------------------------------------------------------
    def assert_exit(self, r, code):
        self.assertEqual(r.rc, code, "expected exit code %d\n%s" % (code, r.describe()))

    def assert_one_error_line(self, r, tool, *must_name):
        """Exit 2, exactly one line on stderr, prefixed 'TOOL: error: ', containing every string in must_name."""
        self.assert_exit(r, 2)
        lines = r.err.splitlines()
        self.assertEqual(len(lines), 1, "stderr must be exactly one line\n" + r.describe())
        self.assertTrue(r.err.endswith("\n"), "stderr line must end with a newline\n" + r.describe())
        line = lines[0]
        self.assertTrue(line.startswith(tool + ": error: "),
                        "error line must start with '%s: error: '\n%s" % (tool, r.describe()))
        for s in must_name:
            self.assertIn(s, line, "error line must name %r\n%s" % (s, r.describe()))
        self.assertEqual(SUMMARY_RE.search(r.out.strip().splitlines()[-1]) if r.out.strip() else None, None,
                         "a failed run must not print a summary line\n" + r.describe())
        return line

    def assert_summary(self, r, tool, only_line=True):
        """Exit 0 and the last stdout line is 'TOOL: WHAT (T s, M peak)' (the only line when only_line)."""
        self.assert_exit(r, 0)
        lines = r.out.splitlines()
        self.assertTrue(lines, "no summary line on stdout\n" + r.describe())
        if only_line:
            self.assertEqual(len(lines), 1, "stdout must be exactly the summary line\n" + r.describe())
        m = SUMMARY_RE.match(lines[-1])
        self.assertIsNotNone(m, "last stdout line is not a summary 'TOOL: WHAT (T s, M peak)'\n" + r.describe())
        self.assertEqual(m.group("tool"), tool, r.describe())
        self.assertEqual(sum(1 for l in lines if SUMMARY_RE.match(l)), 1,
                         "exactly one summary line expected\n" + r.describe())
        t = float(m.group("time"))
        self.assertTrue(0 <= t < TIMEOUT_S, "implausible wall time %r\n%s" % (t, r.describe()))
        self.assertGreater(float(m.group("mem")), 0, r.describe())
        return m

    def assert_dir_empty(self, d, r=None):
        left = sorted(os.listdir(d))
        self.assertEqual(left, [], "files left behind in %s: %s\n%s" % (d, left, r.describe() if r else ""))
