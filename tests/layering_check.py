"""The libraries' layering: each folder includes only the folders below it, so that no library
depends on the front ends (apps/quadtune, python) and sweep and session stay independent.
Usage: layering_check.py SOURCE_DIR; exits 1 naming every include that breaks it."""
import os
import re
import sys

# Each folder and the folders its files may include (besides its own).
ALLOWED = {
    "core": set(),
    "sim": {"core"},
    "tuner": {"core", "sim"},
    "pareto": {"core", "sim", "tuner"},
    "io": {"core", "sim", "tuner"},
    "sweep": {"core", "sim", "tuner", "io"},
    "session": {"core", "sim", "tuner", "io"},
    "bench": {"core", "sim", "tuner"},
    "cluster": {"core", "sim", "tuner"},
}
INCLUDE = re.compile(r'^#include "([a-z_]+)/', re.MULTILINE)


def main():
    root = sys.argv[1]
    broken = []
    for folder, allowed in ALLOWED.items():
        for directory, _, files in os.walk(os.path.join(root, folder)):
            for name in sorted(files):
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.join(directory, name)
                with open(path) as f:
                    for included in INCLUDE.findall(f.read()):
                        if included != folder and included not in allowed:
                            broken.append(f"{os.path.relpath(path, root)} includes {included}/")
    for line in broken:
        print(line)
    print(f"{len(broken)} includes break the layering" if broken else "layering holds")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
