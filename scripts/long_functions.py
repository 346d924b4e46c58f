#!/usr/bin/env python3
"""List the functions in lib/ longer than a limit (issue 15: no function over about 120 lines).

    scripts/long_functions.py [--limit 120] [--check] [paths...]

A function is a brace block at namespace or class scope whose header ends in ')' (with optional
qualifiers: const, override, noexcept, a trailing return type or a constructor's initialiser
list); its length counts the lines from the header's first line to the closing brace. Comments and
string literals are skipped. --check exits 1 if any function is over the limit.
"""
import argparse
import pathlib
import re
import sys

SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^()]*$")
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else)\b")


def strip(text):
    """Blank out comments and string/char literals, keeping the newlines."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) + len(m.group(1)) + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:end]))
            i = end
        elif c in "\"'" and not (c == "'" and i > 0 and text[i - 1].isalnum()):  # 1'000 digit separator
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (j - i - 1) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """(name, first line, last line) of every function body at namespace/class scope."""
    text = strip(path.read_text(errors="replace"))
    stack = []  # per open brace: "scope" (namespace/class) or "body"
    start = 0   # offset where the current declaration began
    found = []
    for i, c in enumerate(text):
        in_body = any(k == "body" for k, _, _ in stack)
        if c in ";{}" and not in_body:
            header = text[start:i]
        if c == "{":
            if in_body:
                stack.append(("inner", 0, ""))
                continue
            h = " ".join(header.split())
            is_func = bool(re.search(r"\)\s*(const|override|final|noexcept|mutable|->[^{]*|:[^{]*|\s)*$", h)) \
                and not SCOPE.search(h.split("(")[0]) and not CONTROL.match(h) and "=" not in h.split("(")[0]
            if is_func:
                name = re.findall(r"([~\w:]+(?:operator\s*\S+)?)\s*\(", h)
                line = text.count("\n", 0, start + len(header) - len(header.lstrip())) + 1
                stack.append(("body", line, name[0] if name else "?"))
            else:
                stack.append(("scope", 0, ""))
            start = i + 1
        elif c == "}":
            if not stack:
                continue
            kind, line, name = stack.pop()
            if kind == "body":
                found.append((name, line, text.count("\n", 0, i) + 1))
            if not any(k == "body" for k, _, _ in stack):
                start = i + 1
        elif c == ";" and not in_body:
            start = i + 1
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=["lib"])
    ap.add_argument("--limit", type=int, default=120)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    rows = []
    for p in a.paths:
        p = pathlib.Path(p)
        for f in sorted(p.rglob("*") if p.is_dir() else [p]):
            if f.suffix in (".cpp", ".hpp", ".h", ".cc"):
                rows += [(last - first + 1, str(f), first, name) for name, first, last in functions(f)
                         if last - first + 1 > a.limit]
    for n, f, line, name in sorted(rows, reverse=True):
        print(f"{n:5d}  {f}:{line}  {name}")
    return 1 if a.check and rows else 0


if __name__ == "__main__":
    sys.exit(main())
