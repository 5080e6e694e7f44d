#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The functions longer than a limit, longest first: C++ (cpp/, bench/) and Python (python/,
bench/, studies/, tools/), with their line counts (definition line to closing line).

Usage:
    python tools/long_functions.py [--limit 80] [--top N] [--root CHECKOUT]

C++ functions are found by their braces: a ``{`` opened outside any function whose
preceding text has a parameter list and is no class, namespace, enum or control
statement; lambdas and local classes count toward the function they are in.
"""

from __future__ import annotations

import argparse
import ast
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
NOT_A_FUNCTION = re.compile(r"^\s*(namespace|class|struct|union|enum|extern)\b|"
                            r"\b(if|for|while|switch|catch|do|else)\s*(\(|$)|=\s*$")


def _strip(text: str) -> str:
    """The C++ text with comments, strings, characters and preprocessor directives (with
    their continuation lines: a macro's body is no function) blanked (newlines kept)."""
    pat = re.compile(r'//[^\n]*|/\*.*?\*/|R"\((?:.|\n)*?\)"|"(?:\\.|[^"\\\n])*"|'
                     r"'(?:\\.|[^'\\\n])*'", re.S)
    text = pat.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    directive = re.compile(r"^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", re.M)
    return directive.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def cpp_functions(path: pathlib.Path):
    text = _strip(path.read_text())
    depth, start, head, in_fn = 0, 0, [], None
    line = 1
    for ch in text:
        if ch == "\n":
            line += 1
        if in_fn is None and ch in ";{}":
            before = "".join(head).strip()
            head = []
            if ch == "{" and ")" in before and not NOT_A_FUNCTION.search(before):
                name = re.findall(r"([~\w:]+(?:operator\S*)?)\s*\(", before)
                in_fn, fdepth = (name[0] if name else "?"), depth
                start = line - before.count("\n")  # the definition's first line
        elif in_fn is None:
            head.append(ch)
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
            if in_fn is not None and depth == fdepth:
                yield in_fn, start, line
                in_fn = None
                head = []


def py_functions(path: pathlib.Path):
    tree = ast.parse(path.read_text())

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                first = min([child.lineno] + [d.lineno for d in child.decorator_list])
                yield prefix + child.name, first, child.end_lineno
            elif isinstance(child, ast.ClassDef):
                yield from visit(child, prefix + child.name + ".")

    yield from visit(tree, "")


def functions(root: pathlib.Path = ROOT):
    for path in sorted([*(root / "cpp").rglob("*.[ch]pp"), *(root / "bench").glob("*.cpp")]):
        for name, a, b in cpp_functions(path):
            yield path.relative_to(root), name, a, b - a + 1
    for folder in ("python", "bench", "studies", "tools"):
        for path in sorted((root / folder).rglob("*.py")):
            for name, a, b in py_functions(path):
                yield path.relative_to(root), name, a, b - a + 1


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=int, default=80, help="lines (default 80)")
    ap.add_argument("--top", type=int, default=0, help="list only the N longest")
    ap.add_argument("--root", default=str(ROOT), help="the checkout to read (default: this)")
    args = ap.parse_args()
    root = pathlib.Path(args.root)
    long = sorted((f for f in functions(root) if f[3] > args.limit), key=lambda f: -f[3])
    for path, name, line, n in long[:args.top or None]:
        print(f"{n:5d}  {path}:{line}  {name}")
    print(f"{len(long)} functions over {args.limit} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
