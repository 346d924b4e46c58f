"""One vocabulary (docs/cli.md, "Vocabulary"; issue 15): every option of every tool's --help is in
the table of docs/cli.md for that tool, no tool declares an old name, no name has two rows, the
aliases each --help lists are the table's, and an old name still works with a one-line notice.

The table is the test's data: rows between `<!-- vocabulary: begin -->` and `<!-- vocabulary: end -->`,
| option(s) | tools (or all) | meaning | old names, each `--old` with an optional (tool, ...) scope |.
FRACFSI_BIN: the tools; FRACFSI_SOURCE: the repository (for docs/cli.md); FRACFSI_TMP: scratch.
"""
import os
import re
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("FRACFSI_SOURCE", os.path.dirname(os.path.dirname(HERE)))
BIN = os.environ.get("FRACFSI_BIN", "")
TMP = os.environ.get("FRACFSI_TMP", tempfile.gettempdir())
OPTION = re.compile(r"`--([a-z0-9][a-z0-9-]*)`(?:\s*\(([^)]*)\))?")


def read_table(text):
    """-> rows [(names, tools or None for all, meaning, [(old, tools or None)])]."""
    m = re.search(r"<!-- vocabulary: begin -->(.*?)<!-- vocabulary: end -->", text, re.S)
    if not m:
        raise ValueError("docs/cli.md has no vocabulary table")
    rows = []
    for line in m.group(1).strip().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or cells[0] in ("option", "---") or set(cells[0]) <= set("-"):
            continue
        names = [n for n, _ in OPTION.findall(cells[0])]
        tools = None if cells[1] == "all" else [t.strip() for t in cells[1].split(",")]
        old = [(n, [t.strip() for t in scope.split(",")] if scope else None) for n, scope in OPTION.findall(cells[3])]
        rows.append((names, tools, cells[2], old))
    return rows


def parse_help(text):
    """--help -> (declared option names, {old: new} of its "Deprecated names" section)."""
    names, aliases, section = [], {}, ""
    for line in text.splitlines():
        if line and not line.startswith(" "):
            section = line
            continue
        if section.startswith("Options"):
            m = re.match(r"^  (?:-o, )?--([a-z0-9][a-z0-9-]*)", line)
            if m:
                names.append(m.group(1))
        elif section.startswith("Deprecated names"):
            m = re.match(r"^  --([a-z0-9-]+) -> --([a-z0-9-]+)$", line)
            if m:
                aliases[m.group(1)] = m.group(2)
    return names, aliases


def in_scope(tools, tool):
    return tools is None or tool in tools


def problems(rows, tool, names, aliases):
    """Every way `tool`'s options (and aliases) disagree with the table."""
    out = []
    for name in names:
        rows_for = [r for r in rows if name in r[0] and in_scope(r[1], tool)]
        if not rows_for:
            out.append("%s: --%s is not in the vocabulary table for %s" % (tool, name, tool))
        for r in rows:
            for old, scope in r[3]:
                if old == name and in_scope(scope if scope is not None else r[1], tool):
                    out.append("%s: --%s is an old name of --%s (one concept, two names)" % (tool, name, r[0][0]))
    for old, new in aliases.items():
        ok = any(new in r[0] and in_scope(r[1], tool) and any(o == old and in_scope(s, tool) for o, s in r[3])
                 for r in rows)
        if not ok:
            out.append("%s: alias --%s -> --%s is not in the table's old names of --%s" % (tool, old, new, new))
    return out


def table_problems(rows):
    """A name with two rows: two meanings (the table gives one meaning per name, in every tool)."""
    out, seen = [], set()
    for names, _, _, _ in rows:
        for n in names:
            if n in seen:
                out.append("--%s has two rows (two meanings)" % n)
            seen.add(n)
    return out


def help_of(tool):
    return subprocess.run([os.path.join(BIN, tool), "--help"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, timeout=60)


def run(tool, *args, timeout=120):
    return subprocess.run([os.path.join(BIN, tool)] + [str(a) for a in args], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=timeout)


def scratch_box(test, prefix, size, cells):
    """A box-mesh in a fresh scratch directory: (directory, mesh path)."""
    if not BIN or not os.path.isdir(BIN):
        test.skipTest("FRACFSI_BIN is not set")
    d = tempfile.mkdtemp(prefix=prefix, dir=TMP if os.path.isdir(TMP) else None)
    box = os.path.join(d, "box.h5")
    r = run("box-mesh", "--size", size, "--cells", cells, "-o", box, "--quiet")
    test.assertEqual(r.returncode, 0, r.stderr)
    return d, box


def tools():
    return sorted(t for t in os.listdir(BIN) if os.access(os.path.join(BIN, t), os.X_OK)
                  and not os.path.isdir(os.path.join(BIN, t)))


# The help of refine-by-indicator and fsi-step before issue 15 (option lines only): the test must fail on them.
OLD_REFINE_HELP = """Usage: refine-by-indicator FLUID SOLID -o REFINED.h5 --levels N --indicator-threshold T [options]

Options:
  -o, --output OUT.h5
  --help
  --version
  --quiet
  --levels N
  --indicator-threshold T
  --solid-region NAME
  --indicator coverage|dual
"""
OLD_FSI_STEP_OPTIONS = ["linear-solver", "contact-linear-solver", "penalty", "indicator-threshold", "picard"]


class Vocabulary(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(os.path.join(SOURCE, "docs", "cli.md")) as f:
            cls.rows = read_table(f.read())

    def test_table_has_one_meaning_per_name(self):
        self.assertGreater(len(self.rows), 30)
        self.assertEqual(table_problems(self.rows), [])

    def test_every_tool_speaks_the_vocabulary(self):
        if not BIN or not os.path.isdir(BIN):
            self.skipTest("FRACFSI_BIN is not set")
        found = []
        declared = {}
        for tool in tools():
            r = help_of(tool)
            self.assertEqual(r.returncode, 0, tool + " --help: " + r.stderr)
            names, aliases = parse_help(r.stdout)
            self.assertIn("help", names, tool + ": no option lines parsed from --help")
            declared[tool] = set(names)
            found += problems(self.rows, tool, names, aliases)
        self.assertEqual(found, [], "\n".join(found))
        # and the table lists nothing a tool does not declare (the doc cannot drift from the tools)
        stale = ["--%s for %s" % (n, t) for names, ts, _, _ in self.rows for n in names
                 for t in (ts if ts is not None else declared) if t in declared and n not in declared[t]]
        self.assertEqual(stale, [], "table rows no tool declares: " + ", ".join(stale))

    def test_the_old_names_fail(self):
        """Before the renames: --indicator-threshold in refine-by-indicator, unprefixed fluid knobs in fsi-step."""
        names, aliases = parse_help(OLD_REFINE_HELP)
        self.assertIn("indicator-threshold", names)
        found = problems(self.rows, "refine-by-indicator", names, aliases)
        self.assertTrue(any("--indicator-threshold is an old name of --refine-threshold" in p for p in found), found)
        found = problems(self.rows, "fsi-step", OLD_FSI_STEP_OPTIONS, {})
        for old in ("linear-solver", "penalty", "indicator-threshold", "picard"):
            self.assertTrue(any("--%s is an old name" % old in p for p in found), (old, found))
        self.assertFalse(any("contact-linear-solver" in p for p in found), found)
        # a second meaning of one name is caught too
        rows = self.rows + [(["density"], ["solve-contact"], "solid density", [])]
        self.assertEqual(table_problems(rows), ["--density has two rows (two meanings)"])

    def test_an_old_name_works_with_a_notice(self):
        d, box = scratch_box(self, "vocabulary_", "1,1", "4,4")
        runs = {}
        for label, opt in (("old", "--penalty"), ("new", "--relative-penalty")):
            out = os.path.join(d, label + ".h5")
            runs[label] = subprocess.run(
                [os.path.join(BIN, "solve-fluid"), box, "-o", out, "--density", "1", "--viscosity", "1", "--stokes",
                 "--no-slip", "bottom,top", "--pressure", "left=1", "--pressure", "right=0", opt, "1e-3", "--quiet"],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
            self.assertEqual(runs[label].returncode, 0, runs[label].stderr)
        self.assertEqual(runs["old"].stderr, "solve-fluid: --penalty is deprecated, use --relative-penalty\n")
        self.assertEqual(runs["new"].stderr, "")
        # the old name counts as the new one: given with it, it is "given twice"
        r = subprocess.run([os.path.join(BIN, "refine-by-indicator"), box, box, "-o", os.path.join(d, "x.h5"),
                            "--levels", "1", "--indicator-threshold", "0.5", "--refine-threshold", "0.5"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("refine-by-indicator: --indicator-threshold is deprecated, use --refine-threshold", r.stderr)
        self.assertIn("'--refine-threshold' given twice", r.stderr)

    def test_axis_side_names(self):
        """xmin..ymax name box-mesh's left/right/bottom/top sides: the same flow, the same flow rates."""
        d, box = scratch_box(self, "sides_", "2,1", "8,4")
        q = {}
        for label, names in (("old", ("bottom,top", "left", "right")), ("axis", ("ymin,ymax", "xmin", "xmax"))):
            r = subprocess.run([os.path.join(BIN, "solve-fluid"), box, "-o", os.path.join(d, label + ".h5"),
                                "--density", "1", "--viscosity", "1", "--stokes", "--no-slip", names[0],
                                "--pressure", names[1] + "=1", "--pressure", names[2] + "=0", "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
            self.assertEqual(r.returncode, 0, r.stderr)
            q[label] = dict(re.findall(r"Q\[(\w+)\] = ([-0-9.e+]+)", r.stdout))
        self.assertEqual(q["axis"]["xmin"], q["old"]["left"])
        self.assertEqual(q["axis"]["xmax"], q["old"]["right"])
        self.assertNotEqual(float(q["old"]["right"]), 0.0)


if __name__ == "__main__":
    unittest.main()
