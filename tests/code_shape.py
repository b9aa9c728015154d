#!/usr/bin/env python3
"""The shape the codebase keeps (issue 14): no function in core/, studies/ or python/ longer than
100 lines, C++ or Python (issue 33), no core source file or Python module longer than 600, a closed
loop that knows no file format, and a core in layers (issue 33): a file of core/include/tentacles/LAYER/
or core/src/LAYER/ includes only its own layer and those below it, so the agent's headers never reach
the world.

Usage: code_shape.py SOURCE_DIR. Prints each breach and exits 1 if there is one.
"""
import ast
import pathlib
import re
import sys

MAX_FUNCTION = 100
MAX_CORE_FILE = 600
# The core's layers, lowest first (docs/ARCHITECTURE.md).
LAYERS = ["base", "geometry", "perception", "planner", "agent", "peers", "sim", "formats"]
INCLUDE = re.compile(r'#include "tentacles/([a-z]+)/[a-z_0-9]+\.hpp"')


def climbing_includes(root):
    """Every include of a core file that names a higher layer than the file's own."""
    out = []
    for top in ("core/include/tentacles", "core/src"):
        for f in sorted((root / top).glob("*/*.[ch]pp")):
            rel = f.relative_to(root)
            own = f.parent.name
            if own not in LAYERS:
                out.append(f"{rel}: in no layer ({own})")
                continue
            for n, line in enumerate(f.read_text().splitlines(), 1):
                m = INCLUDE.search(line)
                if m and (m.group(1) not in LAYERS or LAYERS.index(m.group(1)) > LAYERS.index(own)):
                    out.append(f"{rel}:{n}: the {own} layer includes {m.group(1)}/")
    for f in sorted((root / "core/include/tentacles").glob("*.hpp")) + sorted(
            (root / "core/src").glob("*.[ch]pp")):
        out.append(f"{f.relative_to(root)}: in no layer's folder")
    return out


def strip(src):
    """Comments and string literals blanked, line count kept (braces inside them do not count)."""
    src = re.sub(r'R"\((.*?)\)"', lambda m: '""' + "\n" * m.group(0).count("\n"), src, flags=re.S)
    src = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), src, flags=re.S)
    src = re.sub(r"//[^\n]*", "", src)
    src = re.sub(r'"(\\.|[^"\\\n])*"', '""', src)
    return re.sub(r"'(\\.|[^'\\\n])'", "''", src)


FUNCTION_OPEN = re.compile(r"\)\s*(const|noexcept|override|final|->\s*[\w:<>&*, ]+|\s)*$")
CONTROL = re.compile(r"\b(if|for|while|switch|catch)\s*\(.*\)\s*$")


def long_functions(path):
    """(first line, length) of every outermost function body longer than MAX_FUNCTION."""
    text = strip(path.read_text())
    stack, line, out = [], 1, []
    for i, ch in enumerate(text):
        if ch == "\n":
            line += 1
        elif ch == "{":
            before = text[max(0, i - 300):i].rstrip()
            last = before.split("\n")[-1]
            stack.append((bool(FUNCTION_OPEN.search(before)) and not CONTROL.search(last), line))
        elif ch == "}" and stack:
            is_function, start = stack.pop()
            if is_function and not any(f for f, _ in stack) and line - start + 1 > MAX_FUNCTION:
                out.append((start, line - start + 1))
    return out


def long_python_functions(path):
    """(first line, length) of every function or method of a Python file longer than MAX_FUNCTION."""
    tree = ast.parse(path.read_text(), str(path))
    return [(n.lineno, n.end_lineno - n.lineno + 1) for n in ast.walk(tree)
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
            and n.end_lineno - n.lineno + 1 > MAX_FUNCTION]


def python_breaches(root):
    """The Python of python/ and studies/plots/ by the same rules as the C++."""
    out = []
    for f in sorted(root.glob("python/**/*.py")) + sorted(root.glob("studies/**/*.py")):
        rel = f.relative_to(root)
        lines = f.read_text().count("\n")
        if lines > MAX_CORE_FILE:
            out.append(f"{rel}: {lines} lines (at most {MAX_CORE_FILE})")
        for start, n in long_python_functions(f):
            out.append(f"{rel}:{start}: a function of {n} lines (at most {MAX_FUNCTION})")
    return out


def main():
    root = pathlib.Path(sys.argv[1])
    breaches = []
    sources = [f for top in ("core", "studies", "python") for f in sorted(root.glob(f"{top}/**/*.[ch]pp"))]
    for f in sources:
        rel = f.relative_to(root)
        lines = f.read_text().count("\n")
        if rel.parts[0] == "core" and f.suffix == ".cpp" and lines > MAX_CORE_FILE:
            breaches.append(f"{rel}: {lines} lines (at most {MAX_CORE_FILE})")
        for start, n in long_functions(f):
            breaches.append(f"{rel}:{start}: a function of {n} lines (at most {MAX_FUNCTION})")
    for f in ("core/include/tentacles/sim/simulation.hpp", "core/src/sim/simulation.cpp"):
        if re.search(r'#include "tentacles/formats/commonroad', (root / f).read_text()):
            breaches.append(f"{f}: the closed loop includes a CommonRoad header")
    breaches += climbing_includes(root)
    breaches += python_breaches(root)
    for b in breaches:
        print(b)
    print(f"code_shape: {len(sources)} files, {len(breaches)} breach(es)")
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
