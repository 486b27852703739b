#!/usr/bin/env python3
"""Checks the core's layering from its #include lines: each folder of Core/
includes only its own headers and those of the folders before it, and no file
includes VTK. Usage: CheckCoreLayers.py CORE_DIR. Prints every violation."""
import pathlib
import re
import sys

# The order of Core/CMakeLists.txt and docs/ARCHITECTURE.md.
LAYERS = ["support", "mesh", "distance", "sdf", "domain", "sph", "sampling", "quality"]
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.MULTILINE)


def violations(core):
    folders = sorted(p.name for p in core.iterdir() if p.is_dir())
    if folders != sorted(LAYERS):
        yield f"Core's folders are {folders}, the layers {LAYERS}"
    for path in sorted(core.glob("*/*")):
        if path.suffix not in (".h", ".cxx"):
            continue
        layer = LAYERS.index(path.parent.name) if path.parent.name in LAYERS else -1
        for name in INCLUDE.findall(path.read_text()):
            where = f"{path.relative_to(core)} includes {name}"
            if name.startswith("vtk"):
                yield f"{where}: the core knows no VTK"
            head = name.split("/")[0]
            if "/" in name and head in LAYERS and LAYERS.index(head) > layer:
                yield f"{where}: {head} comes after {path.parent.name}"
            elif "/" not in name and (core / path.parent.name / name).exists():
                yield f"{where}: name the folder (\"{path.parent.name}/{name}\")"
    for path in core.glob("*.*"):
        if path.name != "CMakeLists.txt":
            yield f"{path.name} lies outside the layer folders"


def main():
    found = list(violations(pathlib.Path(sys.argv[1])))
    for line in found:
        print(line)
    print(f"{len(found)} layering violations")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
