#!/usr/bin/env python3
"""Includes point down (docs/architecture.md): every public header and source of a layer includes only the
public headers of the layers below it, and no private header of another layer. Prints each violation; exits 1 if
there is one. Usage: check_includes.py SOURCE_DIR"""
import os
import re
import sys

# What each layer may include besides itself ("top" is include/deconflict/*.hpp: types.hpp, recorded.hpp).
BELOW = {
    "top": set(),
    "core": {"top"},
    "model": {"top", "core"},
    "sim": {"top", "core", "model"},
    "robust": {"top", "core", "model"},
    "encounters": {"top", "core", "model", "sim"},
    "strategies": {"top", "core", "model", "sim", "robust"},
    "eval": {"top", "core", "model", "sim", "robust", "encounters", "strategies"},
    "io": {"top", "core", "model", "sim", "robust", "encounters", "strategies", "eval"},
    "report": {"top", "core", "model", "sim", "robust", "encounters", "strategies", "eval", "io"},
}
# For users only: the library itself never includes them.
UMBRELLAS = {"deconflict/deconflict.hpp", "deconflict/embed.hpp"}


def layer_of(header):
    parts = header.split("/")
    return "top" if len(parts) == 2 else parts[1]


def main():
    source = sys.argv[1]
    violations = []
    for base in ("include/deconflict", "src"):
        for directory, _, files in os.walk(os.path.join(source, base)):
            for name in files:
                if not name.endswith((".hpp", ".cpp")):
                    continue
                path = os.path.join(directory, name)
                rel = os.path.relpath(path, os.path.join(source, base)).split(os.sep)
                if base == "include/deconflict" and len(rel) == 1:
                    if name in ("deconflict.hpp", "embed.hpp"):
                        continue
                    me = "top"
                else:
                    me = rel[0]
                if me not in BELOW:
                    continue
                with open(path, encoding="utf-8") as f:
                    text = f.read()
                for header in re.findall(r"#include <(deconflict/[^>]+)>", text):
                    if header in UMBRELLAS or (layer_of(header) != me and layer_of(header) not in BELOW[me]):
                        violations.append(f"{os.path.relpath(path, source)}: includes <{header}>")
                for header in re.findall(r'#include "([^"]+)"', text):
                    # A quoted include names a private header of the same folder, never a path into another.
                    if "/" in header:
                        violations.append(f"{os.path.relpath(path, source)}: includes \"{header}\"")
    for v in violations:
        print(v)
    print(f"{len(violations)} include(s) pointing up or into another layer's private headers")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
