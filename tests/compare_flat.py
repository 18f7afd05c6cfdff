#!/usr/bin/env python3
"""Compares two flat patterns read with ezdxf: a blank blankflat wrote and a vendor's DXF.

Usage: compare_flat.py OURS.dxf THEIRS.dxf

Each file's cut contours are its closed LWPOLYLINEs and CIRCLEs and the loops its LINEs and
ARCs chain into; its bend lines are the LINEs whose linetype or layer names CENTER or BEND.
The second pattern is moved onto the first by the rigid motion (a mirror allowed, as a blank
may be drawn from either side) that lays their outlines' centroids and principal axes on each
other: of the four such motions, the one that lays the outlines closest, and of equally close
ones (a symmetric outline) the one that lays the circles closest. Prints JSON: "outline_area" and "outline_perimeter" of each, "outline_deviation" (the
largest distance from a point of either outline to the other, mm), "circles" of each (their
diameters, sorted), "circle_deviation" (per circle of the second pattern, the distance of its
centre to the nearest circle of the first plus the difference of their diameters; null where
the first has none within 1 mm), and "bend_lines" of each (their lengths, sorted).
"""
import json
import math
import sys

import ezdxf
from ezdxf import path as dxfpath

from dxf_roundtrip import measure

FLAT = 0.001  # mm: chordal distance of the points curves are flattened into
JOIN = 0.01  # mm: ends of LINEs and ARCs closer than this are one point


def is_bend(e):
    names = (e.dxf.get("linetype", "") + " " + e.dxf.layer).upper()
    return e.dxftype() == "LINE" and ("CENTER" in names or "BEND" in names)


def points_of(e):
    return [(v.x, v.y) for v in dxfpath.make_path(e).flattening(FLAT)]


def read(filename):
    doc = ezdxf.readfile(filename)
    loops, circles, bends, pieces = [], [], [], []
    for e in doc.modelspace():
        kind = e.dxftype()
        if is_bend(e):
            bends.append(math.dist((e.dxf.start.x, e.dxf.start.y), (e.dxf.end.x, e.dxf.end.y)))
        elif kind == "CIRCLE":
            circles.append(((e.dxf.center.x, e.dxf.center.y), 2.0 * e.dxf.radius))
        elif kind == "LWPOLYLINE" and e.closed:
            loops.append(points_of(e))
        elif kind in ("LINE", "ARC") and "NOTE" not in e.dxf.layer.upper():
            pieces.append(points_of(e))
    # Chains the LINEs and ARCs end to end into closed loops.
    while pieces:
        loop = pieces.pop()
        while math.dist(loop[0], loop[-1]) > JOIN:
            for i, piece in enumerate(pieces):
                if math.dist(piece[0], loop[-1]) <= JOIN:
                    loop += piece[1:]
                elif math.dist(piece[-1], loop[-1]) <= JOIN:
                    loop += piece[::-1][1:]
                else:
                    continue
                pieces.pop(i)
                break
            else:
                break  # an open chain: not a contour
        if math.dist(loop[0], loop[-1]) <= JOIN:
            loops.append(loop)
    return loops, circles, sorted(bends)


def area(loop):
    return measure(loop, True)[0]


def perimeter(loop):
    return measure(loop, True)[1]


def frame(loop):
    """The centroid and principal axis angle of the region a loop bounds."""
    a = area(loop)
    cx = cy = 0.0
    for p, q in zip(loop, loop[1:] + loop[:1]):
        c = p[0] * q[1] - q[0] * p[1]
        cx += (p[0] + q[0]) * c
        cy += (p[1] + q[1]) * c
    cx, cy = cx / (6 * a), cy / (6 * a)
    sxx = syy = sxy = 0.0
    for p, q in zip(loop, loop[1:] + loop[:1]):
        x0, y0, x1, y1 = p[0] - cx, p[1] - cy, q[0] - cx, q[1] - cy
        c = x0 * y1 - x1 * y0
        sxx += (y0 * y0 + y0 * y1 + y1 * y1) * c
        syy += (x0 * x0 + x0 * x1 + x1 * x1) * c
        sxy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * c
    # The loop's direction signs every integral; dividing by its signed area removes it.
    return (cx, cy), 0.5 * math.atan2(-2 * sxy / a, (syy - sxx) / a)


class Segments:
    """Nearest distance from a point to a polyline, through a grid of its segments."""

    def __init__(self, loop, cell=2.0):
        self.cell, self.grid = cell, {}
        for a, b in zip(loop, loop[1:] + loop[:1]):
            for i in range(int(math.floor(min(a[0], b[0]) / cell)), int(math.floor(max(a[0], b[0]) / cell)) + 1):
                for j in range(int(math.floor(min(a[1], b[1]) / cell)), int(math.floor(max(a[1], b[1]) / cell)) + 1):
                    self.grid.setdefault((i, j), []).append((a, b))

    def distance(self, p):
        i0, j0 = int(math.floor(p[0] / self.cell)), int(math.floor(p[1] / self.cell))
        for ring in range(0, 50):
            best = math.inf
            for i in range(i0 - ring, i0 + ring + 1):
                for j in range(j0 - ring, j0 + ring + 1):
                    for a, b in self.grid.get((i, j), ()):
                        dx, dy = b[0] - a[0], b[1] - a[1]
                        length2 = dx * dx + dy * dy
                        t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
                        best = min(best, math.dist(p, (a[0] + t * dx, a[1] + t * dy)))
            if best <= ring * self.cell:
                return best
        return math.inf


def main():
    ours, theirs = read(sys.argv[1]), read(sys.argv[2])
    outer = [max(loops, key=lambda l: abs(area(l))) for loops, _, _ in (ours, theirs)]
    (c0, a0), (c1, a1) = frame(outer[0]), frame(outer[1])
    best = None
    for mirror in (1, -1):
        for turn in (0.0, math.pi):
            angle = a0 - mirror * a1 + turn
            cos, sin = math.cos(angle), math.sin(angle)

            def move(p, mirror=mirror, cos=cos, sin=sin):
                x, y = p[0] - c1[0], mirror * (p[1] - c1[1])
                return (c0[0] + cos * x - sin * y, c0[1] + sin * x + cos * y)

            moved = [move(p) for p in outer[1]]
            step = max(1, len(moved) // 400)
            near = Segments(outer[0])
            # A symmetric outline fits several motions equally; the circles tell them apart.
            circles = sum(min((math.dist(move(c), o) for o, _ in ours[1]), default=0.0) for c, _ in theirs[1])
            score = (round(max(near.distance(p) for p in moved[::step]), 3), circles)
            if best is None or score < best[0]:
                best = (score, move)
    move = best[1]
    moved = [move(p) for p in outer[1]]
    to_ours, to_theirs = Segments(outer[0]), Segments(moved)
    deviation = max(max(to_ours.distance(p) for p in moved), max(to_theirs.distance(p) for p in outer[0]))
    circle_deviation = []
    for centre, diameter in theirs[1]:
        c = move(centre)
        near = [(math.dist(c, o) + abs(diameter - d), d) for o, d in ours[1] if math.dist(c, o) < 1.0]
        circle_deviation.append([diameter, min(near)[0] if near else None])
    print(json.dumps({
        "outline_area": [abs(area(l)) for l in outer],
        "outline_perimeter": [perimeter(l) for l in outer],
        "outline_deviation": deviation,
        "circles": [sorted(d for _, d in c) for _, c, _ in (ours, theirs)],
        "circle_deviation": circle_deviation,
        "bend_lines": [b for _, _, b in (ours, theirs)],
    }))


if __name__ == "__main__":
    main()
