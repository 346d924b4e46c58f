"""The table-driven bad-input suite of tests/cli (issue 16): one row per case.

    Case(name, tool, args, exit=2, words=(...), absent=(...), fixture=None)

* args may hold placeholders: "{work}" (the case's empty scratch directory, also its cwd) and
  "{fx:NAME}" (a file a fixture made once per class, see below).
* The run must exit with `exit`; for exit 2 stderr must be exactly one line 'TOOL: error: ...'
  containing every string of `words` (for other exits, stderr must contain them).
* Nothing may be left behind: the case's directory holds afterwards only what it held before,
  and no path of `absent` (relative to {work}, globs allowed) exists; nor any '*.tmp.*'.
* `before(work, fx)`, if given, prepares the case's directory (e.g. copies an existing result that
  a failed run must leave unchanged); `after(test, work, result)` adds checks.

A test module lists its fixtures and rows and calls make_suite():

    FIXTURES = {"box": lambda d: run("box-mesh", ..., "-o", d + "/box.h5")}
    CASES = [Case("box-mesh cells too large", "box-mesh", [...], words=("memory",)), ...]
    BadOutputs = make_suite("BadOutputs", FIXTURES, CASES)
"""

import glob
import os
import re
from typing import Callable, NamedTuple, Optional, Sequence

import cli_common as cc


class Case(NamedTuple):
    name: str
    tool: str
    args: Sequence[str]
    exit: int = 2
    words: Sequence[str] = ()
    absent: Sequence[str] = ()
    before: Optional[Callable] = None
    after: Optional[Callable] = None


def _slug(name):
    return re.sub(r"[^0-9a-zA-Z]+", "_", name).strip("_").lower()


def make_suite(class_name, fixtures, cases):
    """A ToolTestCase subclass with one test_<case> per row (fixtures built once in setUpClass)."""

    class Suite(cc.ToolTestCase):
        PREFIX = "bad_input_" + _slug(class_name)

        @classmethod
        def setUpClass(cls):
            super().setUpClass()
            cls.fx = {}
            fdir = os.path.join(cls.work, "fixtures")
            os.makedirs(fdir)
            for key, make in fixtures.items():
                path = make(fdir)
                if not path or not os.path.exists(path):
                    cls._failed = True
                    raise RuntimeError("fixture %s was not made" % key)
                cls.fx[key] = path

        def run_case(self, case):
            work = self.subdir(_slug(case.name))
            if case.before:
                case.before(work, self.fx)
            held = set(os.listdir(work))
            args = []
            for a in case.args:
                a = str(a).replace("{work}", work)
                for key, path in self.fx.items():
                    a = a.replace("{fx:%s}" % key, path)
                args.append(a)
            r = cc.run(case.tool, *args, cwd=work)
            if case.exit == 2:
                self.assert_one_error_line(r, case.tool, *case.words)
            else:
                self.assert_exit(r, case.exit)
                for w in case.words:
                    self.assertIn(w, r.err, "stderr must name %r\n%s" % (w, r.describe()))
            new = sorted(set(os.listdir(work)) - held)
            self.assertEqual(new, [], "a failed run left files behind: %s\n%s" % (new, r.describe()))
            for pattern in list(case.absent) + ["*.tmp.*", "**/*.tmp.*"]:
                hits = glob.glob(os.path.join(work, pattern), recursive=True)
                self.assertEqual(hits, [], "must not exist: %s\n%s" % (hits, r.describe()))
            if case.after:
                case.after(self, work, r)
            return r

    seen = set()
    for case in cases:
        slug = _slug(case.name)
        assert slug not in seen, "two cases named %r" % case.name
        seen.add(slug)

        def test(self, case=case):
            self.run_case(case)

        test.__doc__ = case.name
        setattr(Suite, "test_" + slug, test)
    Suite.__name__ = Suite.__qualname__ = class_name
    Suite.CASES = list(cases)
    return Suite
