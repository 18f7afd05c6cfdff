#!/usr/bin/env python3
"""Checks the sheets of `blankflat nest` with ezdxf, an independent DXF reader.

Usage: nest_check.py OUT/nest.json

For every placement in nest.json it reads the part's own DXF, turns each of its closed contours
(LWPOLYLINE, POLYLINE, CIRCLE) and, when the nest kept bend lines, each LINE about the origin by
rotation_deg, moves it by (x, y), and looks in the sheet's DXF for the same entity: the same
type and layer, the same points (any start, for closed ones) and bulges within 0.001 mm.

Prints JSON: {"placements", "checked", "matched", "unmatched": [descriptions],
"sheet_layers": [every layer of every sheet], "part_layers": [every layer the parts' entities
use], "sheet_texts": [every TEXT on the sheets], "sheet_outlines": [closed entities on layer
SHEET per sheet]}.
"""
import json
import math
import os
import sys

import ezdxf
from ezdxf import recover

TOL = 0.001


def turn(p, deg):
    # Quarter turns exactly, as blankflat turns them.
    k = deg / 90.0
    if k == int(k):
        x, y = p
        for _ in range(int(k) % 4):
            x, y = -y, x
        return (x, y)
    r = math.radians(deg)
    c, s = math.cos(r), math.sin(r)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def entities(path):
    """(kind, layer, data) of the closed contours and lines of a DXF."""
    doc, _ = recover.readfile(path)  # tolerant of minimal hand-written files
    out = []
    for e in doc.modelspace():
        t = e.dxftype()
        layer = e.dxf.layer
        if t == "LWPOLYLINE" and e.closed:
            pts = [(v[0], v[1], v[4]) for v in e.get_points("xyseb")]
            out.append(("poly", layer, pts))
        elif t == "POLYLINE" and e.is_closed:
            pts = [(v.dxf.location[0], v.dxf.location[1], v.dxf.bulge) for v in e.vertices]
            out.append(("poly", layer, pts))
        elif t == "CIRCLE":
            out.append(("circle", layer, (e.dxf.center[0], e.dxf.center[1], e.dxf.radius)))
        elif t == "LINE":
            out.append(("line", layer, ((e.dxf.start[0], e.dxf.start[1]),
                                        (e.dxf.end[0], e.dxf.end[1]))))
    return doc, out


def moved(entity, deg, dx, dy):
    kind, layer, data = entity
    def m(p):
        q = turn(p, deg)
        return (q[0] + dx, q[1] + dy)
    if kind == "poly":
        return kind, layer, [m((x, y)) + (b,) for x, y, b in data]
    if kind == "circle":
        c = m(data[:2])
        return kind, layer, (c[0], c[1], data[2])
    return kind, layer, (m(data[0]), m(data[1]))


def near(a, b):
    return abs(a[0] - b[0]) <= TOL and abs(a[1] - b[1]) <= TOL


def same(a, b):
    if a[0] != b[0] or a[1].upper() != b[1].upper():
        return False
    if a[0] == "circle":
        return near(a[2], b[2]) and abs(a[2][2] - b[2][2]) <= TOL
    if a[0] == "line":
        return (near(a[2][0], b[2][0]) and near(a[2][1], b[2][1])) or \
               (near(a[2][0], b[2][1]) and near(a[2][1], b[2][0]))
    p, q = a[2], b[2]
    if len(p) != len(q):
        return False
    n = len(p)
    for shift in range(n):
        if all(near(p[i], q[(i + shift) % n]) and abs(p[i][2] - q[(i + shift) % n][2]) <= 1e-6
               for i in range(n)):
            return True
    return False


def main():
    nest_json = sys.argv[1]
    outdir = os.path.dirname(os.path.abspath(nest_json))
    with open(nest_json) as f:
        nest = json.load(f)
    keep_lines = nest["settings"]["bend_lines"]
    parts, sheets = {}, {}
    result = {"placements": 0, "checked": 0, "matched": 0, "unmatched": [], "sheet_layers": [],
              "part_layers": [], "sheet_texts": [], "sheet_outlines": []}
    for group in nest["groups"]:
        for sheet in group["sheets"]:
            doc, ents = entities(os.path.join(outdir, sheet["file"]))
            sheets[sheet["file"]] = ents
            result["sheet_layers"] += [l.dxf.name for l in doc.layers]
            result["sheet_texts"] += [e.dxf.text for e in doc.modelspace().query("TEXT")]
            result["sheet_outlines"].append(
                [e[2] for e in ents if e[1] == "SHEET" and e[0] == "poly"])
        for p in group["placements"]:
            result["placements"] += 1
            if p["dxf"] not in parts:
                parts[p["dxf"]] = entities(p["dxf"])[1]
            sheet_file = group["sheets"][p["sheet"] - 1]["file"]
            for e in parts[p["dxf"]]:
                if e[0] == "line" and not keep_lines:
                    continue
                result["part_layers"].append(e[1])
                m = moved(e, p["rotation_deg"], p["x"], p["y"])
                # Only the entities of this blank: its piece's contours lie where it was placed.
                result["checked"] += 1
                if any(same(m, s) for s in sheets[sheet_file]):
                    result["matched"] += 1
                else:
                    result["unmatched"].append(f'{p["part"]} #{p["instance"]} {e[0]} on {e[1]}')
    result["sheet_layers"] = sorted(set(result["sheet_layers"]))
    result["part_layers"] = sorted(set(result["part_layers"]))
    print(json.dumps(result))


main()
