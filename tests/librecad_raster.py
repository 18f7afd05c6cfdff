#!/usr/bin/env python3
"""Compares LibreCAD's drawing of a DXF with the same DXF read by ezdxf, pixel by pixel.

Usage: librecad_raster.py PART.dxf WORKDIR

LibreCAD (whose reader, libdxfrw, several free CAD and CAM tools share) prints the DXF to a PDF
fitted to an A4 page inside 5 mm margins (`dxf2pdf -a -f 5,5,5,5`), and pdftoppm rasterises it
at 100 dpi. The reference draws every entity ezdxf reads, but text, on the same frame. Prints
JSON: "recall", the share of the reference's continuous lines that LibreCAD inked (a missing arc
lowers it), "precision", the share of LibreCAD's ink that lies on the reference (a stray arc
lowers it), both within 2 pixels, and "ok" when both reach 0.99. Text is not compared: LibreCAD's
ink inside a TEXT's box (a character as wide as the text is high, from a third of the height
below the baseline to a fifth above the letters) is not judged, nor are the lines there. WORKDIR gets the PDF, the PNG
and <stem>-diff.png (red: missing, blue: stray).

Without margins LibreCAD's arc clipping drops or completes arcs that touch the page's edge (an
arc ending on the view's border gets a crossing at its own end), so the comparison keeps them.
"""
import json
import math
import os
import subprocess
import sys

import ezdxf
import numpy as np
from ezdxf import path as dxfpath
from PIL import Image, ImageDraw

DPI = 100
MARGIN = 5.0  # mm on every side of the page
NEAR = 2  # pixels


def dilate(mask, radius):
    padded = np.pad(mask, radius)
    out = np.zeros_like(mask)
    h, w = mask.shape
    for dy in range(2 * radius + 1):
        for dx in range(2 * radius + 1):
            out |= padded[dy:dy + h, dx:dx + w]
    return out


def librecad_ink(dxf, workdir):
    stem = os.path.splitext(os.path.basename(dxf))[0]
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    margins = ",".join([str(MARGIN)] * 4)
    subprocess.run(["librecad", "dxf2pdf", "-a", "-f", margins, "-t", workdir, dxf], env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=300, check=True)
    png = os.path.join(workdir, stem + "-librecad")
    subprocess.run(["pdftoppm", "-png", "-r", str(DPI), "-singlefile",
                    os.path.join(workdir, stem + ".pdf"), png], check=True)
    return np.asarray(Image.open(png + ".png").convert("L")) < 200


def text_box(e):
    """The corners of the box a TEXT's letters stay in, in drawing units."""
    height = e.dxf.height
    width = max(len(e.dxf.text), 1) * height
    centred = e.dxf.get("halign", 0) == 1
    at = e.dxf.align_point if centred and e.dxf.hasattr("align_point") else e.dxf.insert
    x0 = -width / 2 if centred else 0.0
    r = math.radians(e.dxf.get("rotation", 0.0))
    c, s = math.cos(r), math.sin(r)
    corners = [(x0, -height / 3), (x0 + width, -height / 3), (x0 + width, 1.2 * height),
               (x0, 1.2 * height)]
    return [(at[0] + c * x - s * y, at[1] + s * x + c * y) for x, y in corners]


def reference(dxf, shape):
    """The entities ezdxf reads, drawn as LibreCAD fits them to the page: all of them, and the
    continuous ones alone (a dashed line's gaps are no missing ink)."""
    doc = ezdxf.readfile(dxf)
    lines, boxes = [], []
    for e in doc.modelspace():
        if e.dxftype() == "TEXT":
            boxes.append(text_box(e))
            continue
        if e.dxftype() == "MTEXT":
            continue
        try:
            path = dxfpath.make_path(e)
        except TypeError:
            continue
        linetype = (e.dxf.get("linetype") or "BYLAYER").upper()
        if linetype == "BYLAYER" and doc.layers.has_entry(e.dxf.layer):
            linetype = doc.layers.get(e.dxf.layer).dxf.linetype.upper()
        points = [(v.x, v.y) for v in path.flattening(0.001)]
        if points:
            lines.append((points, linetype == "CONTINUOUS"))
    h, w = shape
    every = np.array([p for points, _ in lines for p in points])
    lo, hi = every.min(0), every.max(0)
    size = np.maximum(hi - lo, 1e-9)
    page = np.array([w, h]) / DPI * 25.4  # mm
    scale = min((page - 2 * MARGIN) / size)
    centre = (lo + hi) / 2
    to_pixel = DPI / 25.4

    def pixel(p):
        return ((page[0] / 2 + (p[0] - centre[0]) * scale) * to_pixel,
                (page[1] / 2 - (p[1] - centre[1]) * scale) * to_pixel)

    drawn_all, drawn_solid = Image.new("1", (w, h), 0), Image.new("1", (w, h), 0)
    texts = Image.new("1", (w, h), 0)
    for box in boxes:
        ImageDraw.Draw(texts).polygon([pixel(p) for p in box], fill=1)
    for points, solid in lines:
        xy = [pixel(p) for p in points]
        for image in (drawn_all, drawn_solid) if solid else (drawn_all,):
            ImageDraw.Draw(image).line(xy, fill=1, width=1)
    return np.asarray(drawn_all, bool), np.asarray(drawn_solid, bool), np.asarray(texts, bool)


def main():
    dxf, workdir = sys.argv[1], sys.argv[2]
    os.makedirs(workdir, exist_ok=True)
    ink = librecad_ink(dxf, workdir)
    every, solid, texts = reference(dxf, ink.shape)
    near_ink, near_reference = dilate(ink, NEAR), dilate(every, NEAR)
    judged_ink, judged_solid = ink & ~texts, solid & ~texts
    recall = float((judged_solid & near_ink).sum() / max(judged_solid.sum(), 1))
    precision = float((judged_ink & near_reference).sum() / max(judged_ink.sum(), 1))
    diff = np.full(ink.shape + (3,), 255, np.uint8)
    diff[every] = (200, 200, 200)
    diff[ink & near_reference] = (0, 0, 0)
    diff[solid & ~near_ink] = (255, 0, 0)
    diff[ink & ~near_reference] = (0, 0, 255)
    stem = os.path.splitext(os.path.basename(dxf))[0]
    Image.fromarray(diff).save(os.path.join(workdir, stem + "-diff.png"))
    print(json.dumps({"recall": recall, "precision": precision,
                      "ok": recall >= 0.99 and precision >= 0.99}))


if __name__ == "__main__":
    main()
