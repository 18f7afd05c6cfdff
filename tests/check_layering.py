#!/usr/bin/env python3
"""The layering rules, checked on the sources against the links CMake was given.

  check_layering.py LINKS_FILE SOURCE_ROOT     check the project; exit 1 and list what breaks
  check_layering.py --self-test                the checker on made-up trees, one of each fault

LINKS_FILE has one line per target: NAME<TAB>FOLDER<TAB>LINK_LIBRARIES<TAB>INTERFACE_LINK_LIBRARIES,
the lists ';'-separated as CMake keeps them (tests/CMakeLists.txt writes it at configure time).

The rules:
- a file in a library's folder includes "lib/..." of a project library only if the library
  links it, directly or through a linked library's public links;
- it includes <CGAL/...> only if CGAL::CGAL is among those links;
- it includes OpenCASCADE (<*.hxx>) only inside cad/src/: no other library sees it, nor does
  cad's public interface (cad/include/).
"""

import os
import re
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
LINK_ONLY = re.compile(r"^\$<LINK_ONLY:(.*)>$")
OCCT_FOLDER = os.path.join("cad", "src")


def plain(name):
    return name[len("blankflat::"):] if name.startswith("blankflat::") else name


def split(field):
    """A CMake list as names; `$<LINK_ONLY:x>` (a static library's private link) is no
    interface, so it is dropped from interface lists by the caller."""
    return [item for item in field.split(";") if item and item != "NOTFOUND" and not item.endswith("-NOTFOUND")]


def read_links(path):
    targets = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            name, folder, links, interface = (line.split("\t") + ["", "", ""])[:4]
            public = {plain(x) for x in split(interface) if not LINK_ONLY.match(x)}
            # An interface (header-only) library has only its interface links.
            targets[name] = {"folder": folder, "links": {plain(x) for x in split(links)} | public,
                             "interface": public}
    return targets


def reachable(targets, name):
    """What `name` may include: itself, its links, and their public links, transitively."""
    allowed = {name}
    todo = list(targets[name]["links"])
    while todo:
        lib = todo.pop()
        if lib in allowed:
            continue
        allowed.add(lib)
        if lib in targets:
            todo.extend(targets[lib]["interface"])
    return allowed


def sources(folder):
    for base, _, files in os.walk(folder):
        for f in sorted(files):
            if f.endswith((".cpp", ".hpp", ".h")):
                yield os.path.join(base, f)


def faults(targets, root):
    libraries = set(targets)
    found = []
    for name, target in sorted(targets.items()):
        allowed = reachable(targets, name)
        folder = os.path.join(root, target["folder"])
        for path in sources(folder):
            rel = os.path.relpath(path, root)
            with open(path, encoding="utf-8", errors="replace") as f:
                text = f.read()
            for kind, header in INCLUDE.findall(text):
                first = header.split("/")[0]
                if kind == '"' and "/" in header and first in libraries and first not in allowed:
                    found.append(f'{rel}: includes "{header}", but {name} does not link {first}')
                elif kind == "<" and first == "CGAL" and "CGAL::CGAL" not in allowed:
                    found.append(f"{rel}: includes <{header}>, but {name} does not link CGAL::CGAL")
                elif (kind == "<" and header.endswith(".hxx")
                      and not rel.startswith(OCCT_FOLDER + os.sep)):
                    found.append(f"{rel}: includes OpenCASCADE's <{header}> outside {OCCT_FOLDER}/")
    return found


def self_test():
    """Each rule on a made-up tree: a clean one passes, and each fault is found."""
    cases = {
        "clean": ('#include "low/a.hpp"\n#include <vector>\n', "high", "low", []),
        "unlinked library": ('#include "other/a.hpp"\n', "high", "low", ["does not link other"]),
        "CGAL unlinked": ("#include <CGAL/Exact_predicates.h>\n", "high", "low",
                          ["does not link CGAL::CGAL"]),
        "OpenCASCADE outside cad": ("#include <TopoDS_Shape.hxx>\n", "high", "low", ["outside"]),
    }
    failures = 0
    for label, (text, name, link, expected) in cases.items():
        with tempfile.TemporaryDirectory() as root:
            for lib in (name, link, "other"):
                os.makedirs(os.path.join(root, lib, "src"))
            with open(os.path.join(root, name, "src", "x.cpp"), "w", encoding="utf-8") as f:
                f.write(text)
            targets = {
                name: {"folder": name, "links": {link}, "interface": set()},
                link: {"folder": link, "links": set(), "interface": set()},
                "other": {"folder": "other", "links": set(), "interface": set()},
            }
            got = faults(targets, root)
            ok = len(got) == len(expected) and all(e in g for e, g in zip(expected, got))
            print(f"{'ok  ' if ok else 'FAIL'} {label}: {got}")
            failures += not ok
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    targets = read_links(argv[1])
    found = faults(targets, argv[2])
    for line in found:
        print(line)
    print(f"{len(targets)} targets checked, {len(found)} faults")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
