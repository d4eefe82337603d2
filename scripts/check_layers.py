#!/usr/bin/python3
"""The layering check (a test): a layer of src/wheelset/ may include its own headers and those of lower layers only.
core < contact, profile, track < geometry < dynamics < solve < analysis < io < apps, python (the two front ends:
the command-line tool and the Python module);
layers of the same rank do not include each other. Usage: check_layers.py [ROOT]; exit 1 listing each violation."""
import os
import re
import sys

RANK = {"core": 0, "contact": 1, "profile": 1, "track": 1, "geometry": 2, "dynamics": 3, "solve": 4,
        "analysis": 5, "io": 6, "apps": 7, "python": 7}
INCLUDE = re.compile(r'^\s*#\s*include\s+"wheelset/([a-z_]+)/')


def violations(root):
    found = []
    front_ends = ("apps", "python")
    places = [(layer, os.path.join(root, "src", "wheelset", layer)) for layer in RANK if layer not in front_ends]
    places += [(layer, os.path.join(root, layer)) for layer in front_ends]
    for layer, folder in places:
        for dirpath, _, files in os.walk(folder):
            for f in sorted(files):
                if not f.endswith((".hpp", ".cpp", ".h")):
                    continue
                path = os.path.join(dirpath, f)
                for n, line in enumerate(open(path, encoding="utf-8"), 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    used = m.group(1)
                    if used not in RANK:
                        found.append(f"{os.path.relpath(path, root)}:{n}: includes an unknown layer '{used}'")
                    elif used != layer and RANK[used] >= RANK[layer]:
                        found.append(f"{os.path.relpath(path, root)}:{n}: layer '{layer}' includes '{used}', which is "
                                     f"{'beside' if RANK[used] == RANK[layer] else 'above'} it")
    return found


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    found = violations(root)
    for v in found:
        print("check_layers:", v)
    print(f"check_layers: {len(found)} violations")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
