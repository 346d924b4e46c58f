#!/usr/bin/python3
"""The include-layer check (docs/architecture.md): reads every `#include "X/..."` line under lib/ and
tools/, derives the folder -> folder edges and holds them against lib/layers.txt, the table that
CMakeLists.txt builds and links the libraries from. It fails (exit 1, naming FILE:LINE and the edge) on
  * an upward edge: to a folder on a later line of the table (tools/ are above every folder);
  * an edge the table does not declare (the target is not reached through the `uses` lists);
  * a lib/ header outside the options layer (app, formerly cli) that includes app/ or cli/.
Edges on an `allow` line of the table are reported as known and do not fail; an allowed edge that no
longer occurs fails (delete it from the allow line).

  scripts/check_includes.py [--root DIR] [--dot FILE.dot] [--render FILE.png|FILE.svg]

--dot writes the folder graph in Graphviz dot (layers bottom-up, edge labels = #include lines, upward
edges red); --render also runs Graphviz's `dot` on it (Debian graphviz; `make layers`)."""
import argparse
import os
import re
import shutil
import subprocess
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')
TOOLS = "tools"


class Table:
    """lib/layers.txt: the layers lowest first, what each uses, old names, allowed upward edges."""

    def __init__(self, path):
        self.order, self.uses, self.alias, self.allowed = [], {}, {}, set()
        with open(path) as f:
            for n, raw in enumerate(f, 1):
                line = raw.split("#", 1)[0].strip()
                if not line:
                    continue
                m = re.fullmatch(r"allow ([a-z_ ]+): ([a-z_ ]+)", line)
                if m:
                    self.allowed |= {(a, b) for a in m.group(1).split() for b in m.group(2).split()}
                    continue
                m = re.fullmatch(r"([a-z_]+) = ([a-z_]+)", line)
                if m:
                    self.alias[m.group(1)] = m.group(2)
                    continue
                m = re.fullmatch(r"([a-z_]+):([a-z_ ]*)", line)
                if not m:
                    sys.exit(f"{path}:{n}: cannot read '{line}'")
                self.order.append(m.group(1))
                self.uses[m.group(1)] = m.group(2).split()
        self.rank = {layer: i for i, layer in enumerate(self.order)}
        self.rank[TOOLS] = len(self.order)
        self.errors = []
        for layer in self.order:  # the table itself runs downward only
            for dep in self.uses[layer]:
                if self.rank.get(dep, len(self.order)) >= self.rank[layer]:
                    self.errors.append(f"{path}: {layer} uses {dep}, which is not on an earlier line")

    def layer(self, folder):
        return self.alias.get(folder, folder)

    def reach(self, layer):
        """Every layer `layer` uses, directly or through others."""
        seen, todo = set(), list(self.uses.get(layer, []))
        while todo:
            d = todo.pop()
            if d not in seen:
                seen.add(d)
                todo += self.uses.get(d, [])
        return seen


def includes(root, folders):
    """(source folder, FILE, LINE, included folder) for every #include "X/..." with X a lib folder."""
    for top in ("lib", TOOLS):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".hpp", ".cpp", ".h")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                src = rel.split(os.sep)[1] if top == "lib" else TOOLS
                with open(path, errors="replace") as f:
                    for n, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if m and m.group(1) in folders:
                            yield src, rel, n, m.group(1)


def check(root, table):
    """(errors, known, edges): edges maps (from layer, to layer) to its FILE:LINE list."""
    folders = {d for d in os.listdir(os.path.join(root, "lib")) if os.path.isdir(os.path.join(root, "lib", d))}
    errors, known, edges, used = list(table.errors), [], {}, set()
    options = {"app", "cli"}
    for src_folder, rel, n, dst_folder in includes(root, folders):
        src, dst = table.layer(src_folder), table.layer(dst_folder)
        if src == dst:
            continue
        edges.setdefault((src, dst), []).append(f"{rel}:{n}")
        where = f"{rel}:{n}: {src_folder} -> {dst_folder}"
        if dst not in table.rank:
            errors.append(f"{where}: lib/{dst_folder} is not in lib/layers.txt")
            continue
        if src == TOOLS:
            continue
        if src not in table.rank:
            errors.append(f"{where}: lib/{src_folder} is not in lib/layers.txt")
            continue
        allow = next((a for a in ((src, dst_folder), (src, dst)) if a in table.allowed), None)
        allowed = allow is not None
        problems = []
        if table.rank[dst] > table.rank[src]:
            problems.append(f"upward (lib/layers.txt puts {dst} above {src})")
        elif dst not in table.reach(src):
            problems.append(f"not declared ({src} does not use {dst} in lib/layers.txt)")
        if rel.endswith((".hpp", ".h")) and dst_folder in options and src not in options:
            problems.append("a lib header includes the options layer")
        for p in problems:
            (known if allowed else errors).append(f"{where}: {p}")
        if allowed and problems:
            used.add(allow)
    for a, b in sorted(table.allowed - used):  # a line kept after its edge is gone would hide a new one
        errors.append(f"lib/layers.txt: allow {a}: {b}: no such #include any more; delete it from the allow line")
    return errors, known, edges


def dot(table, edges):
    """The folder graph in Graphviz dot: tools on top, base at the bottom, one rank per layer."""
    out = ["// scripts/check_includes.py --dot: the #include graph of lib/ and tools/ (docs/architecture.md)",
           "digraph layers {", '  rankdir=BT; node [shape=box, style="rounded,filled", fillcolor="#eef3fa", '
           'fontname="Helvetica"]; edge [color="#5577aa", fontname="Helvetica", fontsize=9];']
    nodes = [x for x in table.order if any(x in e for e in edges)] + [TOOLS]
    for x in nodes:
        label = "tools/" if x == TOOLS else f"{x}/"
        fill = ', fillcolor="#fdf1dc"' if x == TOOLS else ""
        out.append(f'  "{x}" [label="{label}"{fill}];')
    # layers bottom-up: an invisible chain keeps the table's order
    for a, b in zip(nodes, nodes[1:]):
        out.append(f'  "{a}" -> "{b}" [style=invis, weight=10];')
    for (a, b), where in sorted(edges.items(), key=lambda kv: (table.rank.get(kv[0][0], 99), kv[0][1])):
        up = table.rank.get(b, 99) > table.rank.get(a, 99)
        style = ', color="#cc2222", fontcolor="#cc2222", constraint=false' if up else ""
        out.append(f'  "{b}" -> "{a}" [dir=back, label="{len(where)}"{style}];')
    out.append("}")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--dot", help="write the folder graph in Graphviz dot to this file")
    ap.add_argument("--render", help="with --dot: render it with Graphviz's dot to this .png or .svg")
    a = ap.parse_args()
    root = os.path.abspath(a.root)
    table = Table(os.path.join(root, "lib", "layers.txt"))
    errors, known, edges = check(root, table)
    n = sum(len(w) for w in edges.values())
    print(f"check_includes: {n} cross-folder #include lines, {len(edges)} folder edges, layers "
          + " < ".join(table.order) + " < tools")
    for k in known:
        print(f"known (allowed in lib/layers.txt): {k}")
    for e in errors:
        print(f"error: {e}")
    if a.dot:
        with open(a.dot, "w") as f:
            f.write(dot(table, edges))
        if a.render:
            exe = shutil.which("dot")
            if not exe:
                sys.exit("--render: Graphviz's dot is not installed (apt-get install graphviz)")
            fmt = os.path.splitext(a.render)[1].lstrip(".")
            subprocess.run([exe, f"-T{fmt}", a.dot, "-o", a.render], check=True)
    print(f"check_includes: {len(errors)} error(s), {len(known)} known edge(s) allowed")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
