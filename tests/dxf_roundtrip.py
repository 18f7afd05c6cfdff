#!/usr/bin/env python3
"""Reads a DXF with ezdxf (an independent reader) and prints what it found as JSON.

Usage: dxf_roundtrip.py FILE.dxf

Prints {"version", "audit_errors", "audit_fixes", "recover_errors", "insunits", "measurement",
"layers", "layer_linetypes", "layer_colours", "linetypes" (name: dash and gap lengths), "entities": [{"type", "layer",
"linetype", "colour" (256: the layer's), "closed", "area", "length", "radius", "centre"; LINEs "start", "end"; TEXTs "text",
"at", "height", "rotation"}]}. Areas and
lengths come from points sampled 0.0005 mm apart along the arcs that ezdxf's bulge_to_arc makes
of the bulges (and along the circles), so they test how ezdxf reads the file, not how the writer
computed its figures.
"""
import json
import math
import sys

import ezdxf
from ezdxf import recover
from ezdxf.math import bulge_to_arc

STEP = 0.0005  # mm between samples along arcs


def measure(points, closed):
    if closed and points and points[0] != points[-1]:
        points = points + [points[0]]
    length = sum(math.dist(a, b) for a, b in zip(points, points[1:]))
    area = 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(points, points[1:])) if closed else 0.0
    return area, length


def arc_points(center, radius, start, end, ccw):
    """Points on the arc from angle start to end (radians), excluding the first."""
    sweep = (end - start) % (2 * math.pi) if ccw else -((start - end) % (2 * math.pi))
    n = max(1, math.ceil(abs(sweep) * radius / STEP))
    return [(center[0] + radius * math.cos(start + sweep * k / n),
             center[1] + radius * math.sin(start + sweep * k / n)) for k in range(1, n + 1)]


def polyline_points(vertices, closed):
    """vertices: (x, y, bulge); returns the points along the polyline, arcs sampled."""
    points = [vertices[0][:2]]
    count = len(vertices) if closed else len(vertices) - 1
    for i in range(count):
        a, b = vertices[i], vertices[(i + 1) % len(vertices)]
        if a[2] == 0:
            points.append(b[:2])
            continue
        center, start, end, radius = bulge_to_arc(a[:2], b[:2], a[2])
        # ezdxf gives the arc counter-clockwise; a negative bulge runs it backwards
        ccw = a[2] > 0
        points.extend(arc_points(center, radius, start if ccw else end, end if ccw else start, ccw))
        points[-1] = b[:2]
    return points


def main():
    doc, recovered = recover.readfile(sys.argv[1])
    auditor = doc.audit()
    entities = []
    for e in doc.modelspace():
        kind = e.dxftype()
        item = {"type": kind, "layer": e.dxf.layer, "linetype": e.dxf.get("linetype", "BYLAYER"),
                "colour": e.dxf.get("color", 256)}  # 256: the layer's
        if kind == "LINE":
            item["start"] = [e.dxf.start.x, e.dxf.start.y]
            item["end"] = [e.dxf.end.x, e.dxf.end.y]
        if kind == "TEXT":
            # the alignment point when the text is centred, else the insertion point
            at = e.dxf.align_point if e.dxf.get("halign", 0) else e.dxf.insert
            item.update(text=e.dxf.text, at=[at.x, at.y], height=e.dxf.height, rotation=e.dxf.get("rotation", 0.0))
        if kind in ("LWPOLYLINE", "POLYLINE", "CIRCLE"):
            closed = kind == "CIRCLE" or (e.is_closed if kind == "POLYLINE" else e.closed)
            if kind == "CIRCLE":
                c, r = e.dxf.center, e.dxf.radius
                points = [(c.x + r, c.y)] + arc_points((c.x, c.y), r, 0.0, 2 * math.pi - 1e-12, True)
                item["radius"] = r
                item["centre"] = [c.x, c.y]
            else:
                if kind == "LWPOLYLINE":
                    vertices = [(x, y, b) for x, y, b in e.get_points("xyb")]
                else:
                    vertices = [(v.dxf.location.x, v.dxf.location.y, v.dxf.bulge) for v in e.vertices]
                points = polyline_points(vertices, closed)
                item["vertices"] = len(vertices)
            item["closed"] = closed
            item["area"], item["length"] = measure(points, closed)
        entities.append(item)
    print(json.dumps({
        "version": doc.dxfversion,
        "recover_errors": len(recovered.errors),
        "audit_errors": len(auditor.errors),
        "audit_fixes": len(auditor.fixes),
        "messages": [str(m.message) for m in list(recovered.errors) + list(auditor.errors) + list(auditor.fixes)],
        "insunits": doc.header.get("$INSUNITS"),
        "measurement": doc.header.get("$MEASUREMENT"),
        "extmin": list(doc.header.get("$EXTMIN", (0, 0, 0)))[:2],
        "extmax": list(doc.header.get("$EXTMAX", (0, 0, 0)))[:2],
        "layers": sorted(layer.dxf.name for layer in doc.layers),
        "layer_linetypes": {layer.dxf.name: layer.dxf.linetype for layer in doc.layers},
        "layer_colours": {layer.dxf.name: layer.dxf.color for layer in doc.layers},
        "linetypes": {lt.dxf.name: lt.simplified_line_pattern() for lt in doc.linetypes},
        "entities": entities,
    }))


if __name__ == "__main__":
    main()
