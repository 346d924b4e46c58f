"""Command-line conventions of every tool in FRACFSI_BIN (docs/cli.md, lib/cli/tool.hpp).

For every executable: --help (exit 0, Usage), --version (exit 0, 'TOOL (fracfsi) VERSION'), unknown
options (exit 2, one stderr line naming the option), no arguments (exit 2, one line).
For the tools with a recipe below: missing required inputs (exit 2, one line naming what is missing),
a successful run (exit 0, one summary line with time and peak memory), and the provenance
attributes of the output (fracfsi_version, tool, command, created, inputs, inputs_sha256,
wall_time_s, peak_rss_bytes, history), including `history` accumulating along a pipeline.

Test methods are generated per tool (test_help__box_mesh, ...), so a failure names the tool. A tool
without a recipe gets the generic checks and a skipped test_recipe__TOOL saying so.
"""

import datetime as dt
import glob
import hashlib
import os
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common as cc  # noqa: E402

PROVENANCE = ["fracfsi_version", "tool", "command", "created", "inputs", "inputs_sha256", "wall_time_s",
              "peak_rss_bytes", "history"]
MSH_INPUT = os.path.join(cc.SOURCE, "data", "meshes", "channel2d_tri_v41.msh")


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def as_str(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def as_str_list(v):
    if isinstance(v, (str, bytes)):
        return [as_str(v)]
    return [as_str(x) for x in np.asarray(v).ravel().tolist()]


def parse_iso8601(s):
    t = dt.datetime.fromisoformat(s.replace("Z", "+00:00"))
    if t.tzinfo is None:
        raise ValueError("no time zone in %r" % s)
    return t


# ---- recipes: how to run each tool successfully -------------------------------------------------
# recipe(test, workdir) -> (args, output or None, inputs)

def _box_mesh(test, d):
    out = os.path.join(d, "box.h5")
    return ["--size", "0.01,0.005", "--cells", "4,2", "-o", out], out, []


def _mesh_convert(test, d):
    src = test.make_box(d, "src.h5")
    out = os.path.join(d, "converted.h5")
    return [src, "-o", out], out, [src]


def _fracfsi_info(test, d):
    src = test.make_box(d, "src.h5")
    return [src], None, [src]


def _assemble_transfer(test, d):
    src = test.make_box(d, "src.h5")
    dst = test.make_box(d, "dst.h5", "--simplex")
    out = os.path.join(d, "T.h5")
    return [src, dst, "-o", out], out, [src, dst]


RECIPES = {"box-mesh": _box_mesh, "mesh-convert": _mesh_convert, "fracfsi-info": _fracfsi_info,
           "assemble-transfer": _assemble_transfer}

# Command lines missing a required input (or giving too many): (args, strings the error line must contain).
MISSING = {
    "box-mesh": [(["--cells", "2,2", "-o", "{d}/x.h5"], ["--size"]),
                 (["--size", "1,1", "-o", "{d}/x.h5"], ["--cells"]),
                 (["--size", "1,1", "--cells", "2,2"], ["-o"])],
    "mesh-convert": [(["-o", "{d}/x.h5"], ["MESH"]),
                     (["{src}"], ["-o"]),
                     (["{src}", "{src}", "-o", "{d}/x.h5"], ["too many inputs"])],
    "fracfsi-info": [([], ["FILE"])],
    "assemble-transfer": [(["{src}", "-o", "{d}/x.h5"], ["SRC DST"]),
                          (["{src}", "{src}"], ["-o"])],
}


class Conventions(cc.ToolTestCase):
    PREFIX = "conventions"

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.version = cc.project_version()

    def make_box(self, d, name, *extra):
        path = os.path.join(d, name)
        r = cc.run("box-mesh", "--size", "1,1", "--cells", "3,2", *extra, "-o", path, cwd=d)
        self.assert_summary(r, "box-mesh")
        return path

    # -- generic checks, every tool ---------------------------------------------------------------
    def check_help(self, tool):
        r = cc.run(tool, "--help")
        self.assert_exit(r, 0)
        self.assertTrue(r.out.startswith("Usage: " + tool), "--help must start with 'Usage: %s'\n%s" % (tool, r.describe()))
        self.assertIn("--version", r.out, r.describe())
        self.assertIn("Exit status", r.out, r.describe())
        self.assertEqual(r.err, "", r.describe())

    def check_version(self, tool):
        r = cc.run(tool, "--version")
        self.assert_exit(r, 0)
        self.assertEqual(r.out, "%s (fracfsi) %s\n" % (tool, self.version), r.describe())
        self.assertEqual(r.err, "", r.describe())

    def check_unknown_option(self, tool):
        cases = ((["--no-such-option"], "--no-such-option"),
                 (["--no-such-option=3"], "--no-such-option"),
                 (["-Z"], "-Z"),
                 (["--help-me"], "--help-me"))
        for (args, name), r in zip(cases, cc.run_many([(tool, a, None) for a, _ in cases])):
            with self.subTest(args=args):
                self.assert_one_error_line(r, tool, name)

    def check_no_arguments(self, tool):
        self.assert_one_error_line(cc.run(tool), tool)

    def check_output_needs_value(self, tool):
        r = cc.run(tool, "--help")
        if "--output" not in r.out:
            self.skipTest("%s takes no -o" % tool)
        for flag in ("-o", "--output"):
            with self.subTest(flag=flag):
                self.assert_one_error_line(cc.run(tool, flag), tool, "--output")

    # -- per-tool recipes -------------------------------------------------------------------------
    def check_missing_inputs(self, tool):
        d = self.subdir("missing_" + tool)
        src = self.make_box(d, "src.h5")
        cases = [([a.format(d=d, src=src) for a in args], names) for args, names in MISSING[tool]]
        for (args, names), r in zip(cases, cc.run_many([(tool, a, d) for a, _ in cases])):
            with self.subTest(args=args):
                self.assert_one_error_line(r, tool, *names)
        left = sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, "*")))
        self.assertEqual(left, ["src.h5", "src.xdmf", "src_boundaries.xdmf"])

    def check_success(self, tool):
        d = self.subdir("success_" + tool)
        args, out, inputs = RECIPES[tool](self, d)
        r = cc.run(tool, *args, cwd=d)
        self.assert_summary(r, tool, only_line=out is not None)
        if out is None:
            return
        self.assertTrue(os.path.isfile(out), r.describe())
        self.check_outputs_in_place(out, r)
        self.check_provenance(out, tool, r, inputs)

    def check_outputs_in_place(self, out, r):
        stem = out[: -len(".h5")]
        self.assertTrue(os.path.isfile(stem + ".xdmf"), "no XDMF sidecar\n" + r.describe())
        left = glob.glob(glob.escape(out) + ".tmp*") + glob.glob(glob.escape(stem) + "*.xdmf.tmp*")
        self.assertEqual(left, [], "temporary files left behind\n" + r.describe())

    def check_provenance(self, out, tool, r, inputs):
        before = dt.datetime.now(dt.timezone.utc)
        with h5py.File(out, "r") as f:
            attrs = {k: f.attrs[k] for k in f.attrs.keys()}
        missing = [a for a in PROVENANCE if a not in attrs]
        self.assertEqual(missing, [], "provenance attributes missing on /")
        self.assertEqual(as_str(attrs["fracfsi_version"]), self.version)
        self.assertEqual(as_str(attrs["tool"]), tool)
        self.assertEqual(as_str(attrs["command"]), " ".join(r.argv), "command must be the whole command line")
        created = as_str(attrs["created"])
        try:
            t = parse_iso8601(created)
        except ValueError as e:
            self.fail("created %r is not ISO 8601 with a time zone: %s" % (created, e))
        self.assertLess(abs((before - t).total_seconds()), 600, "created %r is not now" % created)
        self.assertEqual(as_str_list(attrs["inputs"]), inputs)
        sums = as_str_list(attrs["inputs_sha256"])
        self.assertEqual(sums, [sha256(p) for p in inputs], "inputs_sha256 must be the SHA-256 of the inputs")
        for s in sums:
            self.assertRegex(s, r"^[0-9a-f]{64}$")
        wall = attrs["wall_time_s"]
        self.assertTrue(np.issubdtype(np.asarray(wall).dtype, np.floating), "wall_time_s must be a float")
        self.assertTrue(0 <= float(wall) < cc.TIMEOUT_S, "wall_time_s %r" % wall)
        rss = attrs["peak_rss_bytes"]
        self.assertTrue(np.issubdtype(np.asarray(rss).dtype, np.integer), "peak_rss_bytes must be an integer")
        self.assertGreater(int(rss), 1 << 20, "peak_rss_bytes %r: implausibly small" % rss)
        history = as_str(attrs["history"]).split("\n")
        self.assertEqual(history[0], "%s: %s" % (created, as_str(attrs["command"])),
                         "history must start with 'CREATED: COMMAND' of this run")
        return attrs

    # -- pipelines --------------------------------------------------------------------------------
    def test_history_accumulates_along_a_pipeline(self):
        d = self.subdir("pipeline")
        a = self.make_box(d, "a.h5")
        b, c = os.path.join(d, "b.h5"), os.path.join(d, "c.h5")
        r1 = cc.run("mesh-convert", a, "-o", b, cwd=d)
        self.assert_summary(r1, "mesh-convert")
        self.check_provenance(b, "mesh-convert", r1, [a])
        r2 = cc.run("mesh-convert", b, "-o", c, cwd=d)
        self.assert_summary(r2, "mesh-convert")
        self.check_provenance(c, "mesh-convert", r2, [b])

        def hist(p):
            with h5py.File(p, "r") as f:
                return as_str(f.attrs["history"]).split("\n")
        ha, hb, hc = hist(a), hist(b), hist(c)
        self.assertEqual(len(ha), 1, ha)
        self.assertTrue(ha[0].endswith(": " + " ".join([cc.tool_path("box-mesh"), "--size", "1,1", "--cells", "3,2",
                                                         "-o", a])), ha)
        self.assertEqual(hb[1:], ha, "mesh-convert's history must continue with box-mesh's")
        self.assertTrue(hb[0].endswith(": " + " ".join(r1.argv)), hb)
        self.assertEqual(hc[1:], hb, "history must accumulate over three steps")
        self.assertEqual(len(hc), 3, hc)

    def test_provenance_of_a_msh_input(self):
        if not os.path.isfile(MSH_INPUT):
            self.skipTest("no %s" % MSH_INPUT)
        d = self.subdir("msh")
        out = os.path.join(d, "channel.h5")
        r = cc.run("mesh-convert", MSH_INPUT, "-o", out, cwd=d)
        self.assert_summary(r, "mesh-convert")
        attrs = self.check_provenance(out, "mesh-convert", r, [MSH_INPUT])
        self.assertEqual(len(as_str(attrs["history"]).split("\n")), 1, "a .msh input has no history")

    def test_command_reruns_in_a_shell(self):
        """`command` is the whole command line, quoted so that a POSIX shell gives back the same argv
        (file names with spaces, quotes, $, backslashes, backticks, globs, ...)."""
        d = self.subdir("quoting")
        marker = os.path.join(d, "SUBSTITUTED")
        names = ["a b.h5", "it's.h5", "x$HOME.h5", "back\\slash.h5", "tick`touch SUBSTITUTED`.h5", "star*.h5",
                 "semi;colon.h5", "amp&pipe|.h5", "br[ack]{e,t}.h5", "dq\"uote.h5", "tab\there.h5", "~tilde.h5"]
        calls = [("box-mesh", ["--size", "1,1", "--cells", "1,1", "-o", os.path.join(d, n)], d) for n in names]
        for name, r in zip(names, cc.run_many(calls)):
            with self.subTest(name=name):
                out = os.path.join(d, name)
                self.assert_summary(r, "box-mesh")
                with h5py.File(out, "r") as f:
                    command = as_str(f.attrs["command"])
                    history = as_str(f.attrs["history"])
                self.assertTrue(history.endswith(": " + command), history)
                # let bash parse it: every word back, NUL-separated, without running anything
                p = subprocess.run(["bash", "-c", "set -- %s; printf '%%s\\0' \"$@\"" % command], cwd=d,
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30)
                self.assertEqual(p.returncode, 0, "bash cannot parse command %r: %s" % (command, p.stderr))
                words = p.stdout.decode().split("\0")[:-1]
                self.assertEqual(words, r.argv, "command %r does not re-run as the same argv" % command)
        self.assertFalse(os.path.exists(marker), "a backtick in a file name was executed when re-running `command`")

    def test_quiet_keeps_the_summary(self):
        d = self.subdir("quiet")
        r = cc.run("box-mesh", "--quiet", "--size", "1,1", "--cells", "1,1", "-o", os.path.join(d, "q.h5"), cwd=d)
        self.assert_summary(r, "box-mesh")
        self.assertEqual(r.err, "", r.describe())

    def test_malformed_values_name_the_option(self):
        d = self.subdir("malformed")
        cases = ((["--size", "1,abc", "--cells", "2,2"], "--size"),
                 (["--size", "1,1", "--cells", "2"], "--cells"),
                 (["--size", "1,1", "--cells", "2,0"], "--cells"),
                 (["--size", "1,1", "--cells", "2,1.5"], "--cells"),
                 (["--size", "1,-1", "--cells", "2,2"], "--size"),
                 (["--size", "1,1", "--cells", "2,2", "--origin", "0,nan"], "--origin"),
                 (["--size", "1,1", "--cells", "2,2", "--simplex=yes"], "--simplex"),
                 (["--size", "1,1", "--size", "2,2", "--cells", "2,2"], "--size"))
        calls = [("box-mesh", a + ["-o", os.path.join(d, "m%d.h5" % k)], d) for k, (a, _) in enumerate(cases)]
        for (args, name), r in zip(cases, cc.run_many(calls)):
            with self.subTest(args=args):
                self.assert_one_error_line(r, "box-mesh", name)
        self.assert_dir_empty(d)


def _add(name, fn):
    setattr(Conventions, name, fn)


def _generate():
    for tool in cc.tools():
        key = tool.replace("-", "_")
        for check in ("help", "version", "unknown_option", "no_arguments", "output_needs_value"):
            _add("test_%s__%s" % (check, key), lambda self, t=tool, c=check: getattr(self, "check_" + c)(t))
        if tool in RECIPES:
            _add("test_success_summary_and_provenance__" + key, lambda self, t=tool: self.check_success(t))
        else:
            _add("test_recipe__" + key,
                 unittest.skip("no success recipe for %s in tests/cli/test_conventions.py RECIPES" % tool)(
                     lambda self: None))
        if tool in MISSING:
            _add("test_missing_inputs__" + key, lambda self, t=tool: self.check_missing_inputs(t))


_generate()

if __name__ == "__main__":
    unittest.main(verbosity=2)
