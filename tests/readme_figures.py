#!/usr/bin/env python3
"""The README's figures that follow the code, checked against it (issue 33), so they cannot drift:
- the layout table names every file of every layer of core/, and only files that exist there;
- the params file's sections are the ones config_sections() reads (core/src/formats/config_json.cpp).

Usage: readme_figures.py SOURCE_DIR. Prints each mismatch and exits 1 if there is one.
"""
import pathlib
import re
import sys

LAYERS = ["base", "geometry", "perception", "planner", "agent", "peers", "sim", "formats"]


def layout_rows(readme):
    """{layer: the names its row's last column lists}, from the README's layout table."""
    rows = {}
    for line in readme.splitlines():
        m = re.match(r"\| `([a-z]+)/` \|.*\| (.*) \|$", line)
        if m and m.group(1) in LAYERS:
            rows[m.group(1)] = set(re.findall(r"`([a-z_0-9]+(?:\.cpp)?)`", m.group(2)))
    return rows


def layout_mismatches(root, readme):
    out = []
    rows = layout_rows(readme)
    for layer in LAYERS:
        if layer not in rows:
            out.append(f"README: the layout table has no row for {layer}/")
            continue
        named = rows[layer]
        headers = {f.stem for f in (root / "core/include/tentacles" / layer).glob("*.hpp")}
        sources = {f.name for f in (root / "core/src" / layer).glob("*.[ch]pp")}
        for h in sorted(headers - named):
            out.append(f"README: the {layer}/ row does not name {h}.hpp")
        for s in sorted(sources):
            if pathlib.Path(s).stem not in headers | named and s not in named:
                out.append(f"README: the {layer}/ row does not name core/src/{layer}/{s}")
        for n in sorted(named):
            if n.endswith(".cpp") and n not in sources:
                out.append(f"README: the {layer}/ row names {n}, which core/src/{layer}/ lacks")
            elif not n.endswith(".cpp") and n not in headers and f"{n}.hpp" not in sources:
                out.append(f"README: the {layer}/ row names {n}, which {layer}/ lacks")
    return out


def section_mismatches(root, readme):
    src = (root / "core/src/formats/config_json.cpp").read_text()
    body = re.search(r"config_sections\(\) \{.*?\{(.*?)\};", src, re.S).group(1)
    code = set(re.findall(r'"([a-z_]+)"', body))
    m = re.search(r"with the same override sections as a scenario \((.*?); `provenance`", readme, re.S)
    if not m:
        return ["README: the params file's sections are not listed where they were"]
    said = set(re.findall(r"`([a-z_]+)`", m.group(1)))
    return ([f"README: the params sections lack `{s}`" for s in sorted(code - said)] +
            [f"README: the params sections name `{s}`, which config_sections() lacks"
             for s in sorted(said - code)])


def main():
    root = pathlib.Path(sys.argv[1])
    readme = (root / "README.md").read_text()
    bad = layout_mismatches(root, readme) + section_mismatches(root, readme)
    for b in bad:
        print(b)
    print(f"readme_figures: {len(bad)} mismatch(es)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
