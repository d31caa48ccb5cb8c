#!/usr/bin/env python3
"""Checks that every #include "floorscan/<stage>/..." under src/floorscan/<folder>/ names the
folder itself or one of the stages its CMakeLists.txt depends on (transitively). The DEPS lists
are the layer table of ARCHITECTURE.md made executable."""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
src = root / "src" / "floorscan"
deps = {}
for cmake in src.glob("*/CMakeLists.txt"):
    text = cmake.read_text()
    m = re.search(r"DEPS([^)]*?)(LIBS|TEST_LIBS|\))", text)
    deps[cmake.parent.name] = m.group(1).split() if m else []

def closure(stage, seen=None):
    seen = set() if seen is None else seen
    for d in deps.get(stage, []):
        if d not in seen:
            seen.add(d)
            closure(d, seen)
    return seen

include = re.compile(r'#include\s+"floorscan/([a-z_]+)/')
bad = []
for folder in deps:
    allowed = closure(folder) | {folder}
    for path in sorted((src / folder).glob("*.[ch]*")):
        if path.name.endswith("_test.cpp"):
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            m = include.search(line)
            if m and m.group(1) not in allowed:
                bad.append(f"{path.relative_to(root)}:{n}: {folder}/ may not include {m.group(1)}/")
for line in bad:
    print(line)
print(f"layers: {len(deps)} stages checked, {len(bad)} violations")
sys.exit(1 if bad else 0)
