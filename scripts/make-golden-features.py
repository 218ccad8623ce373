#!/usr/bin/env python3
"""Writes the curated feature goldens into goldens/features/: one small scene per feature or figure
of the scene model that goldens/demos does not already show (rasterization rules, clipping,
viewport and scissor state, depth, stencil, blending, shading, texturing), the PNG texture one of
them reads, and goldens/features/manifest.json (what each scene tests and the rule it rests on).
Together with goldens/demos they use every feature of scene/features.hpp, and every fault of `rasterproof faults` is judged a violation on at least one of them.
Run from the repository root; the output is committed and the script is deterministic."""
import json
import math
import os
import struct
import zlib

import golden_json

OUT = os.path.join(os.path.dirname(__file__), "..", "goldens", "features")

ABOUT = ("Curated feature goldens: one small scene per scene-model feature and seed figure not "
         "shown by goldens/demos, each clean on the reference and on lavapipe; together with the "
         "demos they use every feature and catch every injectable fault.")

os.makedirs(OUT, exist_ok=True)
MANIFEST = {}
WRITTEN = []


# ---------------------------------------------------------------- output

def fmt(v, indent=0):
    return golden_json.fmt(v, indent, ensure_ascii=False)


def write(scene, tests, rule):
    name = scene["name"]
    assert name not in MANIFEST, name
    path = os.path.join(OUT, name + ".json")
    with open(path, "w", encoding="utf-8") as f:
        f.write(fmt(scene) + "\n")
    MANIFEST[name] = {"tests": tests, "rule": rule}
    WRITTEN.append(name)


def write_png(path, width, height, rgba):
    """A minimal RGBA8 PNG (filter 0 on every row, zlib-compressed, CRC per chunk)."""
    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    raw = b""
    for y in range(height):
        raw += b"\x00" + bytes(rgba[y * width * 4:(y + 1) * width * 4])
    png = (b"\x89PNG\r\n\x1a\n" +
           chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)


# ---------------------------------------------------------------- helpers

def scene(name, w, h, depth="none", stencil=False, color="rgba8", clear=(0, 0, 0, 1),
          clear_depth=None, clear_stencil=None):
    fb = {"width": w, "height": h, "color": color, "depth": depth, "stencil": stencil,
          "clear": {"color": list(clear)}}
    if clear_depth is not None:
        fb["clear"]["depth"] = clear_depth
    if clear_stencil is not None:
        fb["clear"]["stencil"] = clear_stencil
    return {"rasterproof": 1, "name": name, "framebuffer": fb, "draws": []}


def P(s, x, y, z=0.5, w=1.0):
    """Clip-space position of window pixel coordinates (x, y) (full-framebuffer viewport),
    window depth z, clip w."""
    W, H = s["framebuffer"]["width"], s["framebuffer"]["height"]
    return [(2.0 * x / W - 1) * w, (2.0 * y / H - 1) * w, z * w, w]


def area(pts):
    """Vulkan's signed area in framebuffer space (y down): > 0 is counter-clockwise."""
    n = len(pts)
    return -0.5 * sum(pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1]
                      for i in range(n))


def ccw(a, b, c):
    """The triangle (a, b, c) of window points, ordered counter-clockwise on screen."""
    return [a, b, c] if area([a, b, c]) > 0 else [a, c, b]


def cw(a, b, c):
    return [a, b, c] if area([a, b, c]) < 0 else [a, c, b]


def rect(x0, y0, x1, y1):
    """Two counter-clockwise triangles (6 window points) covering [x0, x1] x [y0, y1]."""
    return [(x0, y0), (x0, y1), (x1, y1), (x0, y0), (x1, y1), (x1, y0)]


def rect_cw(x0, y0, x1, y1):
    return [(x0, y0), (x1, y1), (x0, y1), (x0, y0), (x1, y0), (x1, y1)]


def tri_draw(s, pts, colors=None, z=0.5, state=None, topology="triangle_list", **extra):
    d = {"topology": topology, "vertices": {"position": [P(s, x, y, z) for x, y in pts]}}
    if colors is not None:
        if colors and not isinstance(colors[0], (list, tuple)):
            colors = [colors] * len(pts)
        d["vertices"]["color"] = [list(c) for c in colors]
    if state:
        d["state"] = state
    d.update(extra)
    s["draws"].append(d)
    return d


def full(s, color, z=0.5, state=None):
    """A full-framebuffer quad (two triangles) of one colour at window depth z."""
    W, H = s["framebuffer"]["width"], s["framebuffer"]["height"]
    return tri_draw(s, rect(0, 0, W, H), color, z, state)


def sphere(stacks, slices, r=1.0):
    pos, nrm, idx = [], [], []
    for i in range(stacks + 1):
        th = math.pi * i / stacks
        for j in range(slices + 1):
            ph = 2 * math.pi * j / slices
            n = [math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)]
            pos.append([round(r * c, 6) for c in n])
            nrm.append([round(c, 6) for c in n])
    for i in range(stacks):
        for j in range(slices):
            a = i * (slices + 1) + j
            b = a + slices + 1
            idx += [a, a + 1, b, a + 1, b + 1, b]
    return pos, nrm, idx


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def translate(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def scale(x, y, z):
    return [[x, 0, 0, 0], [0, y, 0, 0], [0, 0, z, 0], [0, 0, 0, 1]]


def rot_x(deg):
    c, s_ = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return [[1, 0, 0, 0], [0, c, -s_, 0], [0, s_, c, 0], [0, 0, 0, 1]]


def rot_y(deg):
    c, s_ = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return [[c, 0, s_, 0], [0, 1, 0, 0], [-s_, 0, c, 0], [0, 0, 0, 1]]


def rounded(m):
    return [[round(x, 7) for x in row] for row in m]


def camera(eye=(0, 0, 3.5), fovy=45, aspect=1, near=0.5, far=20):
    return {"view": {"eye": list(eye), "target": [0, 0, 0], "up": [0, 1, 0]},
            "projection": {"perspective": {"fovy_deg": fovy, "aspect": aspect, "near": near,
                                           "far": far}}}


DEPTH_LESS = {"test": True, "write": True, "compare": "less"}
AMB = {"type": "ambient", "color": [0.15, 0.15, 0.15]}

# ================================================================ raster-

# The seed's line (0,0) -> (4,3): pixel centres (0.5,0.5) -> (4.5,3.5). As a line list its last
# pixel (4,3) is left to the next segment (half-open, diamond exit); the strip below draws it.
s = scene("raster-seed-line", 16, 16)
tri_draw(s, [(0.5, 0.5), (4.5, 3.5), (8.5, 6.5)], [1, 1, 1, 1], topology="line_strip")
tri_draw(s, [(0.5, 9.5), (4.5, 12.5)], [1, 0.3, 0.2, 1], topology="line_list")
write(s, "the seed's line (0,0)->(4,3): as a strip (its next segment draws pixel (4,3)) and as a lone "
      "segment, which lights (0,0) (1,1) (2,2) (3,2) and leaves its end pixel out",
      "primsrast.adoc §Basic Line Segment Rasterization; seed figure line (0,0)-(4,3); docs/pipeline.md §Numbers and rounding rules (Lines)")

s = scene("raster-wide-lines", 32, 32)
tri_draw(s, [(2.5, 4.5), (29.5, 8.5)], [[1, 0.2, 0.2, 1], [1, 0.9, 0.2, 1]], topology="line_list",
         state={"line_width": 3})
tri_draw(s, [(6.5, 12.5), (11.5, 29.5)], [[0.2, 1, 0.3, 1], [0.2, 0.4, 1, 1]], topology="line_list",
         state={"line_width": 5})
tri_draw(s, [(16.5, 14.5), (29.5, 18.5), (20.5, 29.5)],
         [[1, 1, 1, 1], [0.9, 0.3, 0.9, 1], [0.3, 0.9, 0.9, 1]], topology="line_strip",
         state={"line_width": 2})
write(s, "wide lines of widths 3 and 5 (x- and y-major) and an even-width 2 line strip",
      "primsrast.adoc §Line Segments (wideLines, lineWidthRange); primsrast.adoc §Basic Line Segment Rasterization")

s = scene("raster-large-points", 32, 32)
for size, (x, y), c in [(2, (4, 4), [1, 0.3, 0.3, 1]), (3, (11.5, 4.5), [0.3, 1, 0.3, 1]),
                        (5, (21.5, 5.5), [0.3, 0.5, 1, 1]), (8, (8, 20), [1, 1, 0.3, 1]),
                        (13, (22.5, 21.5), [1, 0.5, 1, 1])]:
    tri_draw(s, [(x, y)], c, topology="point_list", state={"point_size": size})
write(s, "points of sizes 2, 3, 5, 8 and 13 centred on pixel corners and centres: squares of the "
      "point's side around the vertex",
      "primsrast.adoc §Basic Point Rasterization (largePoints, pointSizeRange)")

# Indexed strip and fan (vertices stored out of order), culled back: every triangle of a strip
# and a fan keeps the winding of its first, so nothing is culled.
s = scene("raster-indexed-strip-fan", 32, 32)
strip = [(2, 2), (2, 12), (8, 2), (9, 13), (15, 3), (16, 12), (22, 2), (24, 13), (30, 3)]
assert area(strip[0:3]) > 0
order = list(reversed(range(len(strip))))  # stored reversed; indices restore the strip order
cols = [[(i * 37 % 10) / 10, (i * 53 % 10) / 10, (i * 71 % 10) / 10, 1] for i in range(len(strip))]
s["draws"].append({"topology": "triangle_strip",
                   "vertices": {"position": [P(s, *strip[k]) for k in order],
                                "color": [cols[k] for k in order]},
                   "indices": [order.index(k) for k in range(len(strip))],
                   "state": {"cull": "back"}})
c0 = (16, 23)
rim = [(16 + 13 * math.cos(math.radians(a)), 23 + 8 * math.sin(math.radians(a))) for a in (180, 140, 100, 60, 20, 0)]
rim = [(round(x * 4) / 4, round(y * 4) / 4) for x, y in rim]
fan = [c0] + rim
if area([fan[1], fan[2], fan[0]]) < 0:
    fan = [c0] + list(reversed(rim))
assert all(area([fan[i + 1], fan[i + 2], fan[0]]) > 0 for i in range(len(fan) - 2))
fan_store = [fan[0]] + fan[1:][::-1]  # stored: centre, then the rim reversed
s["draws"].append({"topology": "triangle_fan",
                   "vertices": {"position": [P(s, *p) for p in fan_store],
                                "color": [[1, 1, 1, 1]] + [[0.2 + 0.13 * i, 0.9 - 0.12 * i, 0.5, 1] for i in range(len(rim))]},
                   "indices": [0] + [len(fan_store) - 1 - i for i in range(len(rim))],
                   "state": {"cull": "back"}})
s["draws"].append({"topology": "line_strip",
                   "vertices": {"position": [P(s, 2.5, 30.5), P(s, 29.5, 30.5), P(s, 16.5, 27.5)],
                                "color": [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]]},
                   "indices": [0, 2, 1]})
write(s, "indexed triangle strip and fan (vertices stored out of order) with back-face culling, and "
      "an indexed line strip: the indices decide the primitives, strips and fans keep one winding",
      "drawing.adoc §Triangle Lists/Strips/Fans; primsrast.adoc §Basic Polygon Rasterization (facing)")

# Axis-aligned shared edges through pixel centres, additive: each centre exactly once.
s = scene("raster-tie-rule-axis-edges", 16, 16)
add = {"blend": {"color": {"src": "one", "dst": "one", "op": "add"},
                 "alpha": {"src": "one", "dst": "zero", "op": "add"}}}
for (x0, y0, x1, y1), c in [((2.5, 2.5, 8.5, 8.5), [0.4, 0, 0, 1]), ((8.5, 2.5, 14.5, 8.5), [0, 0.4, 0, 1]),
                            ((2.5, 8.5, 8.5, 14.5), [0, 0, 0.4, 1]), ((8.5, 8.5, 14.5, 14.5), [0.4, 0.4, 0, 1])]:
    tri_draw(s, rect(x0, y0, x1, y1), c, state=add)
write(s, "four quads whose vertical, horizontal and diagonal edges all run through pixel centres, "
      "blended additively: the top-left rule gives every centre to exactly one triangle",
      "primsrast.adoc §Basic Polygon Rasterization (tie rule); docs/pipeline.md §Numbers and rounding rules (Coverage)")

# Right edges 1/32 px and 0.75/256 px right of the centres of columns 10 and 26.
s = scene("raster-subpixel-snap", 32, 32)
xa = 10.5 + 1.0 / 32
xb = 6784.75 / 256
tri_draw(s, [(xa, 2), (xa, 30), (1, 16)], [1, 1, 1, 1])
tri_draw(s, [(xb, 2), (xb, 30), (17, 16)], [1, 0.8, 0.3, 1])
write(s, "vertical right edges 8 and 0.75 subpixels right of pixel centres: at 8 subpixel bits with "
      "round-to-nearest both columns are covered",
      "primsrast.adoc §Basic Polygon Rasterization (subPixelPrecisionBits); vertexpostproc.adoc §Controlling the Viewport")

s = scene("raster-polygon-modes", 32, 32)
tri_draw(s, rect(3.5, 3.5, 28.5, 14.5),
         [[1, 0.2, 0.2, 1], [0.2, 1, 0.2, 1], [0.2, 0.2, 1, 1], [1, 0.2, 0.2, 1], [0.2, 0.2, 1, 1], [1, 1, 0.2, 1]],
         state={"polygon_mode": "line"})
tri_draw(s, ccw((4.5, 18.5), (27.5, 20.5), (14.5, 28.5)), [[1, 1, 1, 1], [1, 0.5, 0, 1], [0, 0.8, 1, 1]],
         state={"polygon_mode": "point", "point_size": 3})
write(s, "polygon mode line (a quad's two triangles as edges, the shared diagonal too) and polygon "
      "mode point with 3-pixel points at a triangle's vertices",
      "primsrast.adoc §Polygon Mode (fillModeNonSolid)")

# Perspective, noperspective and flat interpolation of the same colours, w = 1, 2, 4.
s = scene("raster-interpolation-modes", 64, 32)
for k, mode in enumerate(["perspective", "noperspective", "flat"]):
    x0 = 1 + 21 * k
    pts = ccw((x0 + 0.5, 1.5), (x0 + 19.5, 10.5), (x0 + 4.5, 30.5))
    ws = [1, 2, 4]
    d = {"topology": "triangle_list",
         "vertices": {"position": [P(s, x, y, 0.5, w) for (x, y), w in zip(pts, ws)],
                      "color": [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]]},
         "state": {"interpolation": mode}}
    s["draws"].append(d)
write(s, "one triangle (w = 1, 2, 4) three times: perspective-correct, noperspective (linear in "
      "screen space) and flat (the provoking first vertex's colour)",
      "shaders.adoc §Interpolation Decorations; primsrast.adoc §Basic Polygon Rasterization; vertexpostproc.adoc §Flat Shading")

s = scene("raster-provoking-last", 32, 32)
pal = [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 0, 1], [1, 0, 1, 1], [0, 1, 1, 1]]
flat_last = {"interpolation": "flat", "provoking_vertex": "last"}
tri_draw(s, [(1, 1), (1, 9), (9, 9), (12, 1), (12, 9), (20, 5)], pal, state=flat_last)
tri_draw(s, [(1, 12), (1, 20), (8, 12), (9, 20), (16, 12), (17, 20)], pal, state=flat_last,
         topology="triangle_strip")
fan_pts = [(24, 20), (31, 13), (23, 11), (17, 16), (18, 24)]
tri_draw(s, fan_pts, pal[:5], state=flat_last, topology="triangle_fan")
tri_draw(s, [(2.5, 29.5), (12.5, 24.5), (22.5, 29.5), (30.5, 25.5)], pal[:4], state=flat_last,
         topology="line_strip")
write(s, "flat interpolation with the last vertex provoking: triangle list, strip (vertex i+2), "
      "fan (vertex i+2) and line strip take their last vertex's colour",
      "vertexpostproc.adoc §Flat Shading (VK_EXT_provoking_vertex)")

# A vertex no index references may hold NaN and infinities: it changes nothing.
s = scene("raster-nonfinite-unreferenced", 16, 16)
pos = [P(s, 2, 2), P(s, 2, 14), P(s, 14, 14), P(s, 14, 2), ["nan", "inf", 0.5, 1]]
s["draws"].append({"topology": "triangle_list",
                   "vertices": {"position": pos,
                                "color": [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 1, 1], ["inf", "-inf", "nan", 1]]},
                   "indices": [0, 1, 2, 0, 2, 3]})
write(s, "an indexed quad whose vertex array also holds a vertex of NaN and infinite position and "
      "colour that no index references: the image is the plain quad",
      "docs/scene-format.md §Numbers (nan/inf in vertex attributes); drawing.adoc §Triangle Lists/Strips/Fans")

# ================================================================ clip-

s = scene("clip-near-plane", 32, 32, depth="d24")
full(s, [0.3, 0.3, 0.35, 1], z=0.9, state={"depth": DEPTH_LESS})
pts = ccw((2, 2), (30, 6), (8, 30))
zs = {(2, 2): -0.5, (30, 6): 0.6, (8, 30): 0.4}
d = tri_draw(s, pts, [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]], state={"depth": DEPTH_LESS})
d["vertices"]["position"] = [P(s, x, y, zs[(x, y)]) for x, y in pts]
write(s, "a triangle with one vertex in front of the near plane (z = -0.5 w): the part with z < 0 is "
      "clipped away, the rest interpolates colour and depth from the clipped polygon",
      "vertexpostproc.adoc §Primitive Clipping; vertexpostproc.adoc §Clipping Shader Outputs")

s = scene("clip-far-plane", 32, 32, depth="d24")
pts = ccw((2, 3), (30, 12), (6, 29))
zs = {(2, 3): 0.3, (30, 12): 1.5, (6, 29): 0.9}
tri_draw(s, pts, [[1, 0.5, 0, 1], [0, 0.5, 1, 1], [0.5, 1, 0.5, 1]],
         state={"depth": {"test": True, "write": True, "compare": "less_or_equal"}})
s["draws"][-1]["vertices"]["position"] = [P(s, x, y, zs[(x, y)]) for x, y in pts]
write(s, "a triangle reaching beyond the far plane (z = 1.5 w): the part with z > w is clipped "
      "even though less_or_equal against the cleared depth 1 would pass it",
      "vertexpostproc.adoc §Primitive Clipping")

s = scene("clip-guard-band", 32, 32)
tri_draw(s, ccw((3.5, 28.5), (900, 4.25), (-700, -300)), [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]])
tri_draw(s, ccw((-100, 20), (100, 26.5), (-100, 31)), [[1, 1, 0, 1], [0, 1, 1, 1], [1, 0, 1, 1]])
write(s, "triangles whose vertices lie hundreds of pixels outside the view volume in x and y: the "
      "edges inside the viewport and the interpolated colours are those of the unclipped triangle",
      "vertexpostproc.adoc §Primitive Clipping (x/y clipping is invisible: guard band); docs/pipeline.md §Clipping: why a guard band for x and y")

s = scene("clip-depth-clamp", 32, 32, depth="d32f")
zof = {1: -0.6, 31: 1.6}  # window depth at the left and right edges
for y0, clamp in [(1, True), (17, False)]:
    pts = rect(1, y0, 31, y0 + 14)
    d = tri_draw(s, pts, [[0.2, 0.4, 1, 1] if x == 1 else [1, 0.4, 0.2, 1] for x, y in pts],
                 state={"depth": {"test": True, "write": True, "compare": "less_or_equal", "clamp": clamp}})
    d["vertices"]["position"] = [P(s, x, y, zof[x]) for x, y in pts]
write(s, "a quad with z from -0.6 w to 1.6 w, with depth clamp (top: not clipped, depth clamped to "
      "[0, 1]) and without (bottom: clipped at the near and far planes)",
      "fragops.adoc §Depth Clamping (depthClamp); vertexpostproc.adoc §Primitive Clipping")

# ================================================================ state-

s = scene("state-scissor", 32, 32)
s["scissor"] = {"x": 5, "y": 9, "width": 19, "height": 14}
tri_draw(s, rect(0, 0, 32, 32), [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 0, 0, 1], [0, 0, 1, 1], [1, 1, 1, 1]])
tri_draw(s, [(6, 10)], [1, 1, 0, 1], topology="point_list", state={"point_size": 6})
tri_draw(s, [(1.5, 16.5), (30.5, 20.5)], [0, 0, 0, 1], topology="line_list")
write(s, "a scissor rectangle (5, 9, 19 x 14) limits a full-screen quad, a 6-pixel point on its "
      "corner and a line crossing it",
      "fragops.adoc §Scissor Test")

s = scene("state-viewport-offset", 32, 32, clear=(0.1, 0.1, 0.15, 1))
s["viewport"] = {"x": 4, "y": 6, "width": 20, "height": 16, "min_depth": 0, "max_depth": 1}
s["draws"].append({"topology": "triangle_list",
                   "vertices": {"position": [[-1.5, -1.2, 0.5, 1], [0, 1.6, 0.5, 1], [1.4, -1.5, 0.5, 1],
                                             [-0.5, -0.5, 0.4, 1], [-0.5, 0.5, 0.4, 1], [0.5, 0, 0.4, 1]],
                                "color": [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1],
                                          [1, 1, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1]]}})
write(s, "a viewport at (4, 6) of 20 x 16 pixels: NDC maps into it and a triangle reaching beyond "
      "[-1, 1] is cut at the viewport's rectangle",
      "vertexpostproc.adoc §Controlling the Viewport; vertexpostproc.adoc §Primitive Clipping")

s = scene("state-viewport-negative-height", 32, 32)
s["viewport"] = {"x": 0, "y": 32, "width": 32, "height": -32}
# NDC y up after the flip: this triangle is at the top of the image, counter-clockwise on screen.
up = [[-0.8, 0.2, 0.5, 1], [0.8, 0.2, 0.5, 1], [0, 0.9, 0.5, 1]]
fbpts = [((p[0] + 1) * 16, 32 - (p[1] + 1) * 16) for p in up]
if area(fbpts) < 0:
    up = [up[0], up[2], up[1]]
down = [[p[0], -p[1] - 0.1, p[2], p[3]] for p in up]  # mirrored: clockwise on screen, culled
s["draws"].append({"topology": "triangle_list", "vertices": {"position": up + down,
                   "color": [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]] * 2}, "state": {"cull": "back"}})
s["draws"].append({"topology": "triangle_list",
                   "vertices": {"position": [[-0.9, -0.9, 0.5, 1], [-0.2, -0.9, 0.5, 1], [-0.9, -0.2, 0.5, 1]],
                                "color": [[1, 1, 1, 1], [1, 1, 0, 1], [0, 1, 1, 1]]}})
write(s, "a viewport of height -32 with y = 32 flips y (NDC +y is up); the flip also reverses the "
      "on-screen winding, so of two mirrored triangles culled back only one is drawn",
      "vertexpostproc.adoc §Controlling the Viewport (negative height); primsrast.adoc §Basic Polygon Rasterization (facing)")

s = scene("state-cull-front-face", 64, 64)
for row, (wind, ff) in enumerate([(ccw, "ccw"), (cw, "ccw"), (ccw, "cw"), (cw, "cw")]):
    for col, cull in enumerate(["none", "front", "back", "front_and_back"]):
        x0, y0 = 16 * col, 16 * row
        pts = wind((x0 + 2, y0 + 2), (x0 + 14, y0 + 5), (x0 + 5, y0 + 14))
        c = [[1, 0.3, 0.3, 1], [0.3, 1, 0.3, 1], [0.3, 0.5, 1, 1], [1, 1, 0.3, 1]][row]
        tri_draw(s, pts, c, state={"cull": cull, "front_face": ff})
write(s, "every cull mode (columns: none, front, back, front_and_back) on counter-clockwise and "
      "clockwise triangles with front_face ccw (rows 1-2) and cw (rows 3-4)",
      "primsrast.adoc §Basic Polygon Rasterization (VkFrontFace, VkCullModeFlagBits)")

s = scene("state-write-mask", 32, 32, clear=(0.2, 0.4, 0.6, 0.8))
for k, mask in enumerate(["r", "g", "b", "a", "rg", "ba", "rgb", ""]):
    x0, y0 = 8 * (k % 4), 16 * (k // 4)
    tri_draw(s, rect(x0 + 1, y0 + 1, x0 + 7, y0 + 15), [0.9, 0.7, 0.1, 0.3], state={"write_mask": mask})
write(s, "colour write masks r, g, b, a, rg, ba, rgb and none over a clear colour: only the masked "
      "components change",
      "framebuffer.adoc §Color Write Mask")

s = scene("state-alpha-test-ops", 64, 24)
OPS = ["never", "less", "equal", "less_or_equal", "greater", "not_equal", "greater_or_equal", "always"]
for k, op in enumerate(OPS):
    pts, colsv = [], []
    for r, a in enumerate([0.25, 0.5, 0.75]):
        q = rect(8 * k + 1, 8 * r + 1, 8 * k + 7, 8 * r + 7)
        pts += q
        colsv += [[1, 0.6, 0.2, a]] * 6
    tri_draw(s, pts, colsv, state={"alpha_test": {"compare": op, "reference": 0.5}})
write(s, "the alpha test with every compare op (columns) against reference 0.5 for alphas 0.25, 0.5 "
      "and 0.75 (rows), ties included",
      "docs/scene-format.md §state (alpha_test: GL semantics)")

# ================================================================ depth-

s = scene("depth-compare-ops", 64, 24, depth="d24")
full(s, [0.3, 0.3, 0.3, 1], z=0.3, state={"depth": {"test": True, "write": True, "compare": "always"}})
for k, op in enumerate(OPS):
    pts, colsv, zs = [], [], []
    for r, (z, c) in enumerate([(0.2, [1, 0.2, 0.2, 1]), (0.3, [0.2, 1, 0.2, 1]), (0.4, [0.3, 0.4, 1, 1])]):
        pts += rect(8 * k + 1, 8 * r, 8 * k + 7, 8 * r + 8)
        colsv += [c] * 6
        zs += [z] * 6
    d = tri_draw(s, pts, colsv, state={"depth": {"test": True, "write": False, "compare": op}})
    d["vertices"]["position"] = [P(s, x, y, z) for (x, y), z in zip(pts, zs)]
write(s, "the depth test with every compare op (columns) for fragments nearer, equal to and farther "
      "than the stored 0.3 (rows), depth writes off",
      "fragops.adoc §Depth Test")

# Two nearly coplanar planes crossing at a shallow angle: where their quantised depths are equal
# the first drawn keeps the pixel (less); the band is wide at d16, narrow at d24, a line at d32f.
for fmt_ in ["d16", "d24", "d32f"]:
    s = scene("depth-zfight-" + fmt_, 32, 32, depth=fmt_)
    corners = [(0, 0), (0, 32), (32, 32), (0, 0), (32, 32), (32, 0)]
    za = lambda x, y: 0.4 + 0.02 * x / 32 + 0.01 * y / 32
    k = 4.0 / 65535
    zb = lambda x, y: za(x, y) + k * (x - 16) / 16
    for zf, c in [(za, [1, 0.2, 0.2, 1]), (zb, [0.2, 1, 0.2, 1])]:
        d = tri_draw(s, corners, c, state={"depth": DEPTH_LESS})
        d["vertices"]["position"] = [P(s, x, y, zf(x, y)) for x, y in corners]
    write(s, "z-fighting at %s: two planes 4 d16 steps apart at the edges, crossing in the middle; "
          "where the stored %s depths are equal the first plane keeps the pixel" % (fmt_, fmt_),
          "fragops.adoc §Depth Test; primsrast.adoc §Basic Polygon Rasterization (depth interpolation); docs/pipeline.md §Numbers and rounding rules (Depth)")

s = scene("depth-range-custom", 32, 32, depth="d24", clear_depth=0.6)
s["viewport"] = {"x": 0, "y": 0, "width": 32, "height": 32, "min_depth": 0.25, "max_depth": 0.75}
d = tri_draw(s, rect(1, 1, 31, 20), [1, 0.5, 0.2, 1], state={"depth": DEPTH_LESS})
d["vertices"]["position"] = [P(s, x, y, (x - 1) / 30) for x, y in rect(1, 1, 31, 20)]
tri_draw(s, rect(8, 12, 24, 31), [0.2, 0.6, 1, 1], z=0.2, state={"depth": DEPTH_LESS})
write(s, "viewport depth range [0.25, 0.75]: z_f = 0.25 + 0.5 z; against a cleared depth 0.6 the "
      "depth ramp passes for z < 0.7, the quad at z = 0.2 (0.35) covers it",
      "vertexpostproc.adoc §Controlling the Viewport (minDepth, maxDepth)")

s = scene("depth-range-inverted", 32, 32, depth="d32f", clear_depth=0.0)
s["viewport"] = {"x": 0, "y": 0, "width": 32, "height": 32, "min_depth": 1, "max_depth": 0}
G = {"depth": {"test": True, "write": True, "compare": "greater"}}
tri_draw(s, rect(2, 2, 22, 22), [1, 0.2, 0.2, 1], z=0.3, state=G)
tri_draw(s, rect(10, 10, 30, 30), [0.2, 1, 0.2, 1], z=0.6, state=G)
pts = ccw((2, 30), (30, 16), (16, 2))
d = tri_draw(s, pts, [0.3, 0.4, 1, 1], state=G)
d["vertices"]["position"] = [P(s, x, y, {2: 0.1, 30: 0.5, 16: 0.9}[x]) for x, y in pts]
write(s, "reversed depth range (min_depth 1 > max_depth 0) with compare greater and clear 0: "
      "smaller z is nearer and wins, as with the usual range and less",
      "vertexpostproc.adoc §Controlling the Viewport (minDepth may exceed maxDepth); fragops.adoc §Depth Test")

LSB24 = 1.0 / 16777215
s = scene("depth-bias-clamp", 32, 32, depth="d24")
full(s, [1, 0.2, 0.2, 1], z=0.3, state={"depth": DEPTH_LESS})
tri_draw(s, rect(16, 0, 32, 32), [0.2, 0.3, 1, 1], z=0.3 - 32 * LSB24, state={"depth": DEPTH_LESS})
full(s, [0.2, 1, 0.2, 1], z=0.3, state={"depth": {"test": True, "write": True, "compare": "less",
                                                  "bias": {"constant": -64, "slope": 0, "clamp": -8 * LSB24}}})
write(s, "a depth bias of -64 units clamped to -8 d24 steps: the biased plane comes in front of "
      "its equal (left) but stays behind a plane 32 steps nearer (right)",
      "primsrast.adoc §Depth Bias Computation (depthBiasClamp)")

s = scene("depth-bias-wireframe", 32, 32, depth="d24")
quad = rect(2, 2, 30, 30)
zq = lambda x, y: 0.2 + 0.5 * (x - 2) / 28 + 0.1 * (y - 2) / 28
d = tri_draw(s, quad, [0.3, 0.3, 0.35, 1], state={"depth": DEPTH_LESS})
d["vertices"]["position"] = [P(s, x, y, zq(x, y)) for x, y in quad]
d = tri_draw(s, quad, [1, 1, 0.6, 1], state={"polygon_mode": "line", "depth": {
    "test": True, "write": True, "compare": "less", "bias": {"constant": -2, "slope": -1.5, "clamp": 0}}})
d["vertices"]["position"] = [P(s, x, y, zq(x, y)) for x, y in quad]
write(s, "a wireframe overlay: the slanted quad again in polygon mode line with a slope-scaled and "
      "constant bias towards the viewer passes the less test against its own filled depth",
      "primsrast.adoc §Depth Bias Computation; primsrast.adoc §Polygon Mode")

# ================================================================ stencil-

def stencil_face(pass_="keep", fail="keep", depth_fail="keep", compare="always", ref=0,
                 compare_mask=255, write_mask=255):
    return {"fail": fail, "pass": pass_, "depth_fail": depth_fail, "compare": compare,
            "compare_mask": compare_mask, "write_mask": write_mask, "reference": ref}


s = scene("stencil-ops", 64, 16, stencil=True)
SOPS = ["keep", "zero", "replace", "increment_and_clamp", "decrement_and_clamp", "invert",
        "increment_and_wrap", "decrement_and_wrap"]
init_top = [200, 200, 200, 255, 0, 0x5A, 255, 0]
for k, op in enumerate(SOPS):
    for r, v in enumerate([init_top[k], 100]):
        if v:
            tri_draw(s, rect(8 * k, 8 * r, 8 * k + 8, 8 * r + 8), None,
                     state={"write_mask": "", "stencil": {"front": stencil_face("replace", ref=v)}})
for k, op in enumerate(SOPS):
    tri_draw(s, rect(8 * k + 1, 1, 8 * k + 7, 15), [0.2 + 0.1 * k, 0.9 - 0.1 * k, 0.5, 1],
             state={"stencil": {"front": stencil_face(op, ref=7)}})
write(s, "every stencil op (columns: keep, zero, replace 7, increment/decrement and clamp, invert, "
      "increment/decrement and wrap) on the values 255 or 0 (top; 200 and 0x5A for the others) "
      "and 100 (bottom)",
      "fragops.adoc §Stencil Test (VkStencilOp)")

s = scene("stencil-fail-depth-fail", 32, 32, depth="d24", stencil=True)
tri_draw(s, rect(16, 0, 32, 32), [0.25, 0.25, 0.3, 1], z=0.2, state={"depth": DEPTH_LESS})
front = stencil_face("increment_and_wrap", depth_fail="decrement_and_wrap")
back = stencil_face("invert", depth_fail="replace", ref=9)
tri_draw(s, rect_cw(0, 0, 32, 16) + rect(0, 16, 32, 32),
         [[1, 0.4, 0.2, 1]] * 6 + [[0.2, 0.6, 1, 1]] * 6, z=0.5,
         state={"front_face": "cw", "depth": {"test": True, "write": False, "compare": "less"},
                "stencil": {"front": front, "back": back}})
tri_draw(s, rect_cw(4, 4, 28, 28), [1, 1, 1, 1], z=0.5,
         state={"front_face": "cw", "write_mask": "rg",
                "stencil": {"front": stencil_face(fail="increment_and_clamp", compare="not_equal", ref=1),
                            "back": stencil_face()}})
write(s, "two-sided stencil with front_face cw: front faces (top) wrap-increment on pass and "
      "wrap-decrement on depth fail (0 -> 255), back faces (bottom) invert and replace; a last "
      "draw increments where its not_equal test fails",
      "fragops.adoc §Stencil Test (front and back state, fail / depthFail / pass ops); primsrast.adoc §Basic Polygon Rasterization (VkFrontFace)")

s = scene("stencil-bitplanes", 32, 32, stencil=True)
tri_draw(s, rect(0, 0, 16, 32), None, state={"write_mask": "", "stencil": {"front": stencil_face("replace", ref=0xFF, write_mask=0x01)}})
tri_draw(s, rect(0, 0, 32, 16), None, state={"write_mask": "", "stencil": {"front": stencil_face("replace", ref=0xFE, write_mask=0x02)}})
full(s, [1, 0.3, 0.3, 1], state={"stencil": {"front": stencil_face(compare="equal", ref=0x83, compare_mask=0x03)}})
full(s, [0.3, 1, 0.3, 1], state={"stencil": {"front": stencil_face(compare="not_equal", ref=0x01, compare_mask=0x01)}})
full(s, [0.3, 0.4, 1, 1], state={"write_mask": "b", "stencil": {"front": stencil_face(compare="greater", ref=0x02, compare_mask=0x03)}})
write(s, "stencil masking with bit planes: two masks written into bits 0 and 1 through write masks, "
      "then draws limited by compare masks (equal 3, not_equal in bit 0, reference greater)",
      "fragops.adoc §Stencil Test (compareMask, writeMask, reference)")

# ================================================================ blend-

s = scene("blend-ops", 64, 16, clear=(0.2, 0.4, 0.6, 1))
for k, op in enumerate(["add", "subtract", "reverse_subtract", "min", "max"]):
    x0 = 2 + 12 * k
    pts = rect(x0, 1, x0 + 10, 8) + rect(x0, 8, x0 + 10, 15)
    colsv = [[0.9, 0.1, 0.5, 0.6]] * 6 + [[0.1, 0.7, 0.3, 0.3]] * 6
    eq = {"src": "src_alpha", "dst": "one", "op": op}
    tri_draw(s, pts, colsv, state={"blend": {"color": eq, "alpha": {"src": "one", "dst": "one_minus_src_alpha", "op": op}}})
write(s, "each blend op (add, subtract, reverse_subtract, min, max) with factors src_alpha / one, "
      "two source colours over one destination",
      "framebuffer.adoc §Blend Operations; framebuffer.adoc §Blending")

s = scene("blend-over-rgba32f", 32, 32, color="rgba32f", clear=(0.1, 0.2, 0.3, 1))
over = {"blend": {"color": {"src": "src_alpha", "dst": "one_minus_src_alpha", "op": "add"},
                  "alpha": {"src": "one", "dst": "one_minus_src_alpha", "op": "add"}}}
tri_draw(s, ccw((1, 2), (24, 4), (6, 28)), [[2.0, 0.5, 0.25, 0.6], [1.5, 0.2, 0.1, 0.6], [3.0, 1.0, 0.0, 0.6]], state=over)
tri_draw(s, ccw((8, 8), (31, 12), (14, 31)), [[0.1, 1.5, 0.4, 0.5], [0.0, 2.5, 0.8, 0.25], [0.3, 1.0, 0.2, 0.75]], state=over)
tri_draw(s, rect(4, 18, 28, 26), [-0.5, 0.25, 4.0, 0.4], state=over)
write(s, "src_alpha / one_minus_src_alpha blending on an rgba32f target: source colours above 1 "
      "and below 0 are blended and stored unclamped",
      "framebuffer.adoc §Blending (floating-point attachments are not clamped); framebuffer.adoc §Blend Factors")

s = scene("blend-factor-table", 64, 32, clear=(0.3, 0.6, 0.9, 0.5))
COMBOS = [("zero", "src_color"), ("one", "one_minus_src_color"), ("src_color", "one"),
          ("one_minus_src_color", "zero"), ("dst_color", "zero"), ("one_minus_dst_color", "one"),
          ("src_alpha", "dst_color"), ("one_minus_src_alpha", "one_minus_dst_color"),
          ("dst_alpha", "one"), ("one_minus_dst_alpha", "src_alpha"),
          ("constant_color", "one_minus_constant_color"), ("one_minus_constant_color", "constant_color"),
          ("constant_alpha", "one_minus_constant_alpha"), ("one_minus_constant_alpha", "constant_alpha"),
          ("src_alpha_saturate", "one"), ("src_alpha_saturate", "one_minus_dst_alpha")]
for k, (src, dst) in enumerate(COMBOS):
    x0, y0 = 8 * (k % 8), 16 * (k // 8)
    pts = rect(x0 + 1, y0 + 1, x0 + 7, y0 + 15)
    colsv = [[0.9, 0.3, 0.1, 0.8] if y == y0 + 1 else [0.2, 0.7, 0.5, 0.3] for x, y in pts]
    tri_draw(s, pts, colsv, state={"blend": {"color": {"src": src, "dst": dst, "op": "add"},
                                             "alpha": {"src": src if src != "src_alpha_saturate" else "one",
                                                       "dst": "one_minus_src_alpha", "op": "add"},
                                             "constant": [0.25, 0.5, 0.75, 0.4]}})
write(s, "every blend factor, the constant colour and constant alpha ones (blend constants "
      "0.25, 0.5, 0.75, 0.4) included, in 16 src/dst pairs over a destination alpha of 0.5",
      "framebuffer.adoc §Blend Factors; framebuffer.adoc §Blending (blendConstants)")

# ================================================================ shading-

def sphere_draw(model_m=None, shading=None, texture=None, stacks=12, slices=16):
    """An indexed unit sphere in object space, culled back, depth-tested."""
    pos, nrm, idx = sphere(stacks, slices)
    d = {"topology": "triangle_list", "space": "object",
         "vertices": {"position": pos, "normal": nrm}, "indices": idx,
         "state": {"cull": "back", "depth": {"test": True, "write": True, "compare": "less"}}}
    if model_m is not None:
        d["model"] = rounded(model_m)
    if shading:
        d["shading"] = shading
    if texture:
        d["texture"] = texture
    return d


s = scene("shading-flat-gouraud-phong", 96, 32, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, 0, 5), fovy=28, aspect=3)
s["lights"] = [AMB, {"type": "directional", "direction": [-0.4, -0.5, -0.75], "color": [0.9, 0.9, 0.9]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.5, 0.55, 0.8], "specular": [0.8, 0.8, 0.8], "shininess": 24}}
for x, model in [(-2.3, "flat"), (0, "gouraud"), (2.3, "phong")]:
    s["draws"].append(sphere_draw(translate(x, 0, 0), {"model": model, "reflection": "phong", "material": "m"},
                                  stacks=8, slices=12))
write(s, "the same coarse sphere (8 x 12) with a Phong highlight shaded flat, Gouraud and Phong "
      "side by side: one colour per face, colours interpolated, normals interpolated and lit per fragment",
      "docs/pipeline.md §Shading (flat, Gouraud, Phong); docs/scene-format.md §lights (the seeds' lighting equation)")

s = scene("shading-four-light-types", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, 0, 3.5), fovy=40)
s["lights"] = [{"type": "ambient", "color": [0.1, 0.1, 0.1]},
               {"type": "directional", "direction": [0.6, -0.3, -0.7], "color": [0.8, 0.2, 0.2]},
               {"type": "point", "position": [1.2, 1.4, 1.6], "color": [0.2, 0.9, 0.3], "attenuation": [0.5, 0.2, 0.15]},
               {"type": "spot", "position": [-0.2, -1.5, 2.5], "direction": [0.1, 0.55, -0.85], "color": [0.4, 0.5, 1.0],
                "exponent": 6, "cutoff_deg": 28}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.8, 0.8], "specular": [0.6, 0.6, 0.6], "shininess": 16}}
s["draws"].append(sphere_draw(None, {"model": "phong", "reflection": "blinn_phong", "material": "m"}))
write(s, "several lights on one object: ambient, a red directional, a green attenuated point and a "
      "blue spot light with exponent and cone on one Blinn-Phong sphere, summed per channel",
      "docs/scene-format.md §lights (I = k_a I_a + sum f_att I_p (k_d N.L + k_s (N.H)^n)); docs/pipeline.md §Shading")

s = scene("shading-phong-close-light", 32, 32)
s["lights"] = [{"type": "point", "position": [0.1, -0.1, 0.25], "color": [1, 0.95, 0.8], "attenuation": [0, 0, 4]}]
s["materials"] = {"m": {"ambient": [0, 0, 0], "diffuse": [1, 1, 1]}}
quad = rect(0, 0, 32, 32)
d = tri_draw(s, quad, None)
d["vertices"]["normal"] = [[0, 0, 1]] * 6
d["vertices"]["world_position"] = [[x / 16 - 1, y / 16 - 1, 0] for x, y in quad]
d["shading"] = {"model": "phong", "reflection": "lambert", "material": "m"}
write(s, "a point light 0.25 above a two-triangle plane, attenuation 1/(4 d^2) capped at 1, Phong "
      "shading: the bright spot between the vertices only per-fragment lighting shows",
      "docs/pipeline.md §Shading (Phong; attenuation f_att = min(1, 1/(c1 + c2 d + c3 d^2)))")

s = scene("shading-spot-cone", 32, 32, clear=(0, 0, 0.05, 1))
s["lights"] = [{"type": "ambient", "color": [0.08, 0.08, 0.08]},
               {"type": "spot", "position": [0.15, 0.1, 1], "direction": [-0.1, 0.05, -1], "color": [1, 0.9, 0.6],
                "exponent": 4, "cutoff_deg": 30}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [1, 1, 1]}}
d = tri_draw(s, quad, None)
d["vertices"]["normal"] = [[0, 0, 1]] * 6
d["vertices"]["world_position"] = [[x / 16 - 1, y / 16 - 1, 0] for x, y in quad]
d["shading"] = {"model": "phong", "reflection": "lambert", "material": "m"}
write(s, "a spot light (cone half-angle 30 degrees, exponent 4) on a plane: the pool of light falls "
      "off as cos^4 inside the cone and is cut at its edge",
      "docs/scene-format.md §lights (spot: exponent, cutoff_deg)")

s = scene("shading-specular-light-behind", 32, 32)
s["lights"] = [{"type": "point", "position": [0.3, -0.2, 0.8], "color": [0.7, 0.7, 0.7]},
               {"type": "directional", "direction": [-0.95, 0, 0.312], "color": [1, 1, 1]}]
s["materials"] = {"shiny": {"ambient": [0, 0, 0], "diffuse": [0.3, 0.3, 0.45], "specular": [0.5, 0.5, 0.5], "shininess": 24},
                  "rough": {"ambient": [0, 0, 0], "diffuse": [0.45, 0.3, 0.3], "specular": [0.5, 0.5, 0.5], "shininess": 2}}
for (y0, y1), mat in [((0, 16), "shiny"), ((16, 32), "rough")]:
    half = rect(0, y0, 32, y1)
    d = tri_draw(s, half, None)
    d["vertices"]["normal"] = [[0, 0, 1]] * 6
    d["vertices"]["world_position"] = [[x / 16 - 1, y / 16 - 1, 0] for x, y in half]
    d["shading"] = {"model": "phong", "reflection": "blinn_phong", "material": mat}
write(s, "Blinn-Phong with a normalised half vector, shininess 24 (top) and 2 (bottom): a point "
      "light in front gives diffuse and a highlight; a grazing directional light behind the "
      "surface (N.L < 0 though N.H = 0.59) adds nothing",
      "docs/scene-format.md §lights (specular only where N.L > 0; H = normalize(L + V))")

s = scene("shading-normal-matrix", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, 0, 4), fovy=45)
s["lights"] = [AMB, {"type": "directional", "direction": [-0.7, -0.2, -0.7], "color": [0.9, 0.9, 0.9]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.9, 0.7, 0.4]}}
s["draws"].append(sphere_draw(matmul(rot_y(20), scale(1.6, 0.8, 1)), {"model": "gouraud", "reflection": "lambert", "material": "m"}))
write(s, "a sphere scaled (1.6, 0.8, 1) into an ellipsoid: its normals go through the inverse "
      "transpose of the model's 3x3, so the lighting follows the stretched surface",
      "docs/pipeline.md §Shading (Normals: the normal matrix)")

s = scene("shading-average-normals", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = {"view": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0]},
               "projection": {"ortho": {"left": -1.3, "right": 1.3, "bottom": -1.3, "top": 1.3, "near": 0.5, "far": 10}}}
s["lights"] = [AMB, {"type": "directional", "direction": [-0.5, -0.7, -0.5], "color": [0.9, 0.9, 0.9]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.4, 0.8, 0.6]}}
octa = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
faces = []
for a in (0, 1):
    for b in (2, 3):
        for c in (4, 5):
            tri = [a, b, c]
            n = [1 if a == 0 else -1, 1 if b == 2 else -1, 1 if c == 4 else -1]
            pa, pb, pc = (octa[i] for i in tri)
            cr = [(pb[1] - pa[1]) * (pc[2] - pa[2]) - (pb[2] - pa[2]) * (pc[1] - pa[1]),
                  (pb[2] - pa[2]) * (pc[0] - pa[0]) - (pb[0] - pa[0]) * (pc[2] - pa[2]),
                  (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])]
            if sum(x * y for x, y in zip(cr, n)) < 0:
                tri = [a, c, b]
            faces += tri
s["draws"].append({"topology": "triangle_list", "space": "object",
                   "model": rounded(matmul(rot_x(25), rot_y(35))),
                   "vertices": {"position": octa}, "indices": faces,
                   "state": {"cull": "back", "depth": {"test": True, "write": True, "compare": "less"}},
                   "shading": {"model": "gouraud", "reflection": "lambert", "material": "m", "normals": "average"}})
write(s, "an indexed octahedron without normals, Gouraud-shaded with averaged normals (each vertex "
      "the normalised sum of its four faces' normals), under an orthographic camera",
      "docs/pipeline.md §Shading (Averaged normals); docs/scene-format.md §shading (normals: average)")

s = scene("shading-flat-face-normals", 32, 32, depth="d24", clear=(0.05, 0.05, 0.1, 1))
view = [[1, 0, 0, 0], [0, 0.8944272, -0.4472136, 0], [0, 0.4472136, 0.8944272, -3.3541019], [0, 0, 0, 1]]
s["camera"] = {"view": {"matrix": view},
               "projection": {"perspective": {"fovy_deg": 45, "aspect": 1, "near": 0.5, "far": 20}}}
s["lights"] = [AMB, {"type": "directional", "direction": [-0.3, -0.8, -0.5], "color": [0.45, 0.45, 0.45]},
               {"type": "point", "position": [1.5, 0.5, 1.5], "color": [0.4, 0.3, 0.15]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.8, 0.8]}}
pyr = [[0, 0.9, 0], [-0.8, -0.5, 0.8], [0.8, -0.5, 0.8], [0.8, -0.5, -0.8], [-0.8, -0.5, -0.8]]
s["draws"].append({"topology": "triangle_list", "space": "object",
                   "model": rounded(rot_y(30)),
                   "vertices": {"position": pyr,
                                "color": [[1, 1, 1, 1], [1, 0.6, 0.6, 1], [0.6, 1, 0.6, 1], [0.6, 0.6, 1, 1], [1, 1, 0.6, 1]]},
                   "indices": [1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 0, 1, 4, 3, 1, 3, 2],
                   "state": {"cull": "back", "depth": {"test": True, "write": True, "compare": "less"}},
                   "shading": {"model": "flat", "reflection": "lambert", "material": "m"}})
write(s, "flat shading without a normal attribute: each face of a pyramid is lit once with its "
      "face normal at its provoking vertex, whose colour replaces the material's (view given as a matrix)",
      "docs/pipeline.md §Shading (Flat: the primitive's face normal); vertexpostproc.adoc §Flat Shading")

# ================================================================ texture-

def textured_quad(s, x0, y0, x1, y1, uv0, uv1, tex, smp, function="replace", colors=None, state=None):
    pts = rect(x0, y0, x1, y1)
    uvs = [[uv0[0] + (uv1[0] - uv0[0]) * (x - x0) / (x1 - x0),
            uv0[1] + (uv1[1] - uv0[1]) * (y - y0) / (y1 - y0)] for x, y in pts]
    d = tri_draw(s, pts, colors, state=state)
    d["vertices"]["uv"] = uvs
    d["texture"] = {"texture": tex, "sampler": smp, "function": function, "projector": "uv"}
    return d


# The fence: an 8 x 8 PNG, posts and rails opaque, the holes alpha 0.
FENCE_W = FENCE_H = 8
px = []
for y in range(FENCE_H):
    for x in range(FENCE_W):
        post = x in (0, 1, 4, 5)
        rail = y in (1, 5)
        if post or rail:
            shade = 200 if post else 160
            px += [shade, int(shade * 0.7), int(shade * 0.4), 255]
        else:
            px += [0, 0, 0, 0]
write_png(os.path.join(OUT, "texture-file-fence.png"), FENCE_W, FENCE_H, px)

s = scene("texture-file-fence", 32, 32)
tri_draw(s, rect(0, 0, 32, 32), [[0.4, 0.6, 1, 1], [0.9, 0.9, 0.7, 1], [0.9, 0.9, 0.7, 1], [0.4, 0.6, 1, 1], [0.9, 0.9, 0.7, 1], [0.4, 0.6, 1, 1]])
s["textures"] = {"fence": {"file": "texture-file-fence.png"}}
s["samplers"] = {"s": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
textured_quad(s, 0, 0, 32, 32, (0, 0), (1, 1), "fence", "s", "replace",
              state={"alpha_test": {"compare": "greater", "reference": 0.5}})
write(s, "an alpha-tested fence: an 8 x 8 RGBA PNG texture (texture-file-fence.png, read relative "
      "to the scene) with alpha-0 holes, replace, alpha test greater 0.5 over a sky gradient",
      "docs/scene-format.md §textures (file: relative to the scene file's folder) and §state (alpha_test); textures.adoc §Texel Filtering")

s = scene("texture-functions", 32, 32, clear=(0.1, 0.1, 0.1, 1))
s["textures"] = {"t": {"width": 4, "height": 4, "data": [[[1, 0.2, 0.1], [0.2, 0.9, 0.2], [0.1, 0.3, 1], [1, 1, 1]][(x + y) % 4] + [[0, 1 / 3, 2 / 3, 1][x]]
                                                       for y in range(4) for x in range(4)]}}
s["samplers"] = {"s": {"address": "clamp_to_edge", "mag": "nearest", "min": "nearest"}}
for k, fn in enumerate(["replace", "modulate", "decal", "add"]):
    x0, y0 = 16 * (k % 2), 16 * (k // 2)
    pts = rect(x0, y0, x0 + 16, y0 + 16)
    colsv = [[0.8, 0.5, 0.3, 0.9] if x == x0 else [0.3, 0.4, 0.9, 0.6] for x, y in pts]
    textured_quad(s, x0, y0, x0 + 16, y0 + 16, (0, 0), (1, 1), "t", "s", fn, colors=colsv)
write(s, "the four texture functions on one RGBA texture (alpha 0 to 1 across) and a vertex "
      "colour gradient: replace, modulate, decal (blend by texel alpha) and add",
      "docs/pipeline.md §Texturing (Texture functions: replace, modulate, decal, add)")

CHK = {"width": 8, "height": 8, "generate": {"checker": {"size": 2, "a": [1, 0.9, 0.3, 1], "b": [0.2, 0.3, 0.8, 1]}}}

s = scene("texture-projector-planar", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, 0, 3.5), fovy=40)
s["textures"] = {"t": CHK}
s["samplers"] = {"s": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
s["draws"].append(sphere_draw(matmul(rot_x(35), rot_y(20)), None,
                              {"texture": "t", "sampler": "s", "function": "replace",
                               "projector": {"type": "planar", "input": "position", "axis": "z"}}))
write(s, "planar projection (axis z: s = x, t = y of the object position) of a repeating checker "
      "onto a rotated sphere: the pattern stays flat in object space",
      "docs/pipeline.md §Texturing (Projectors: planar); docs/scene-format.md §texture (projector)")

s = scene("texture-projector-cylindrical", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, 0.6, 3.5), fovy=45)
s["textures"] = {"t": {"width": 16, "height": 4, "generate": {"checker": {"size": 2, "a": [0.9, 0.2, 0.2, 1], "b": [0.9, 0.9, 0.9, 1]}}}}
s["samplers"] = {"s": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
cpos, cidx, SL = [], [], 16
for i in range(3):
    for j in range(SL + 1):
        a = 2 * math.pi * j / SL
        cpos.append([round(0.8 * math.sin(a), 6), round(-0.8 + 0.8 * i, 6), round(0.8 * math.cos(a), 6)])
for i in range(2):
    for j in range(SL):
        a = i * (SL + 1) + j
        b = a + SL + 1
        cidx += [a, a + 1, b, a + 1, b + 1, b]
s["draws"].append({"topology": "triangle_list", "space": "object",
                   "model": rounded(matmul(rot_x(15), rot_y(180))),
                   "vertices": {"position": cpos}, "indices": cidx,
                   "state": {"depth": {"test": True, "write": True, "compare": "less"}},
                   "texture": {"texture": "t", "sampler": "s", "function": "replace",
                               "projector": {"type": "cylindrical", "input": "position", "axis": "y"}}})
write(s, "cylindrical projection about y (s = atan2(x, z) / 2 pi, t = y) of a checker onto an "
      "open cylinder, turned so that the s = 0/1 seam is at the back",
      "docs/pipeline.md §Texturing (Projectors: cylindrical); docs/scene-format.md §texture (projector)")

CUBE = []
face_cols = [[1, 0.3, 0.3], [0.4, 0.1, 0.1], [0.3, 1, 0.3], [0.1, 0.4, 0.1], [0.3, 0.5, 1], [0.1, 0.1, 0.4]]
for y in range(4):
    for x in range(24):
        c = face_cols[x // 4]
        k = 1.0 if ((x % 4) // 2 + y // 2) % 2 == 0 else 0.7
        CUBE.append([round(c[0] * k, 4), round(c[1] * k, 4), round(c[2] * k, 4), 1])


def cube_sphere(name, projector_input):
    """The rotated coarse sphere textured by the six-face strip CUBE through the cube projector."""
    s = scene(name, 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
    s["camera"] = camera(eye=(0, 0, 3.5), fovy=40)
    s["textures"] = {"t": {"width": 24, "height": 4, "data": CUBE}}
    s["samplers"] = {"s": {"address": "clamp_to_edge", "mag": "nearest", "min": "nearest"}}
    s["draws"].append(sphere_draw(matmul(rot_x(25), rot_y(-30)), None,
                                  {"texture": "t", "sampler": "s", "function": "replace",
                                   "projector": {"type": "cube", "input": projector_input}}, stacks=10, slices=12))
    return s


s = cube_sphere("texture-projector-cube", "normal")
write(s, "cube projection from the object normal of a rotated sphere: six faces side by side "
      "(+X, -X, +Y, -Y, +Z, -Z, each its own colour), the face of the major axis, +Z in front",
      "textures.adoc §Cube Map Face Selection; docs/pipeline.md §Texturing (Projectors: cube)")

# Environment maps: the texture looked up by the reflection vector R = 2 (N.V) N - V of the view
# direction about the interpolated, renormalised world normal (docs/scene-format.md §texture).
s = cube_sphere("texture-environment-cube", "reflection")
write(s, "a cube environment map on a coarse sphere: each fragment looks the six-face strip up by "
      "the reflection of the view direction about its interpolated normal, so the faces behind "
      "the eye (+Z) fill the centre and the others ring the rim (reflect about the face normal "
      "instead and the lookup jumps at every triangle)",
      "textures.adoc §Cube Map Face Selection; docs/scene-format.md §texture (projector input "
      "reflection); docs/pipeline.md §Texturing (Environment maps)")

ENV = []
for y in range(16):
    for x in range(32):
        band = [0.9, 0.6, 0.3][y * 3 // 16]
        k = 1.0 if (x // 4) % 2 == 0 else 0.55
        ENV.append([round(band * k, 4), round(0.4 * k, 4), round((1 - band) * k, 4), 1])
s = scene("texture-environment-sphere", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0.4, 0.6, 3.4), fovy=40)
s["textures"] = {"t": {"width": 32, "height": 16, "data": ENV}}
s["samplers"] = {"s": {"address": ["repeat", "clamp_to_edge"], "mag": "linear", "min": "linear"}}
s["draws"].append(sphere_draw(rot_y(20), None,
                              {"texture": "t", "sampler": "s", "function": "replace",
                               "projector": {"type": "spherical", "input": "reflection", "axis": "y"}},
                              stacks=12, slices=16))
write(s, "a spherical (latitude / longitude) environment map about y on a sphere seen from above "
      "the equator, linear filtering: the reflection vector's longitude and latitude pick the texel, "
      "the longitude seam behind the eye",
      "docs/scene-format.md §texture (projector input reflection); docs/pipeline.md §Texturing "
      "(Projectors: spherical; Environment maps)")

SPH = []
for y in range(32):
    for x in range(32):
        dx, dy = (x + 0.5) / 16 - 1, (y + 0.5) / 16 - 1
        r = math.sqrt(dx * dx + dy * dy)
        ring = int(r * 6) % 2
        quad = (dx >= 0) + 2 * (dy >= 0)
        c = [[0.9, 0.4, 0.2], [0.2, 0.8, 0.3], [0.3, 0.4, 0.9], [0.9, 0.8, 0.2]][quad]
        k = 1.0 if ring == 0 else 0.45
        SPH.append([round(c[0] * k, 4), round(c[1] * k, 4), round(c[2] * k, 4), 1])
s = scene("texture-environment-sphere-map", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["textures"] = {"t": {"width": 32, "height": 32, "data": SPH}}
s["samplers"] = {"s": {"address": "clamp_to_edge", "mag": "nearest", "min": "nearest"}}
s["camera"] = camera(eye=(0, 0, 3.5), fovy=40)
s["draws"].append(sphere_draw(matmul(rot_x(20), rot_y(35)), None,
                              {"texture": "t", "sampler": "s", "function": "replace",
                               "projector": {"type": "sphere_map", "input": "reflection"}},
                              stacks=12, slices=16))
write(s, "a sphere map (the mirror-ball image of fixed-function OpenGL: s = R_x / m + 1/2, t = R_y / m + 1/2, "
      "m = 2 |(R_x, R_y, R_z + 1)|) looked up by the reflection vector: rings and quadrants of the "
      "map follow the sphere's normals, the map's rim (R towards -z) at the silhouette",
      "docs/scene-format.md §texture (projector sphere_map, input reflection); docs/pipeline.md "
      "§Texturing (Environment maps)")


# Displacement maps: each vertex moves along its unit object normal by scale * h, h the red
# channel of the displacement texture at the vertex's uv, level 0 (docs/scene-format.md
# §displacement); a vertex-stage fetch on the Vulkan and OpenGL targets.
def grid(n, size=1.0, uv_offset=0.0):
    """An indexed n x n quad grid over [-size, size]^2 at z = 0, normal +z, uv over [0, 1]^2 (plus
    uv_offset: vertices off the texel edges of a texture of n / 2 texels a side)."""
    pos, nrm, uv, idx = [], [], [], []
    for i in range(n + 1):
        for j in range(n + 1):
            u, v = j / n, i / n
            pos.append([round(size * (2 * u - 1), 6), round(size * (2 * v - 1), 6), 0])
            nrm.append([0, 0, 1])
            uv.append([round(u + uv_offset, 6), round(v + uv_offset, 6)])
    for i in range(n):
        for j in range(n):
            a = i * (n + 1) + j
            b = a + n + 1
            idx += [a, a + 1, b, a + 1, b + 1, b]
    return pos, nrm, uv, idx


def grid_draw(n, displacement, texture=None, shading=None, model_m=None, uv_offset=0.0):
    pos, nrm, uv, idx = grid(n, uv_offset=uv_offset)
    d = {"topology": "triangle_list", "space": "object",
         "vertices": {"position": pos, "normal": nrm, "uv": uv}, "indices": idx,
         "state": {"depth": {"test": True, "write": True, "compare": "less"}},
         "displacement": displacement}
    if model_m is not None:
        d["model"] = rounded(model_m)
    if texture:
        d["texture"] = texture
    if shading:
        d["shading"] = shading
    return d


TERRAIN = []
for y in range(8):
    for x in range(8):
        h = [0.0, 0.25, 0.5, 1.0][((x // 2) + 2 * (y // 2) + (x * y) % 3) % 4]
        TERRAIN.append([h, round(0.35 + 0.5 * h, 4), round(1 - h, 4), 1])
s = scene("displacement-terrain-nearest", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, -2.6, 2.2), fovy=45)
s["textures"] = {"h": {"width": 8, "height": 8, "data": TERRAIN}}
s["samplers"] = {"n": {"address": "clamp_to_edge", "mag": "nearest", "min": "nearest"}}
s["draws"].append(grid_draw(16, {"texture": "h", "sampler": "n", "scale": 0.4},
                            {"texture": "h", "sampler": "n", "function": "replace"}, uv_offset=1 / 32))
write(s, "a 16 x 16 grid lifted along its normal by an 8 x 8 height texture sampled nearest at each "
      "vertex (terraces, steep where a texel edge falls between two vertices) and coloured by the "
      "same texture per fragment: the vertex-stage fetch and the fragment-stage one agree",
      "docs/scene-format.md §displacement; docs/pipeline.md §Displacement maps; textures.adoc §Texel "
      "Filtering (lambda 0: the magnification filter)")

RIDGES = []
for x in range(20):
    RIDGES.append([round(0.5 + 0.5 * math.cos(2 * math.pi * x / 4), 4), 0, 0, 1])
s = scene("displacement-sphere-linear-lit", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, 0, 3.6), fovy=40)
s["lights"] = [AMB, {"type": "directional", "direction": [-0.4, -0.5, -0.75], "color": [0.9, 0.9, 0.9]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.6, 0.4], "specular": [0.6, 0.6, 0.6],
                        "shininess": 16}}
s["textures"] = {"r": {"width": 20, "height": 1, "data": RIDGES}}
s["samplers"] = {"l": {"address": ["repeat", "clamp_to_edge"], "mag": "linear", "min": "linear"}}
pos, nrm, idx = sphere(12, 40)
uv = []
for i in range(13):
    for j in range(41):
        uv.append([round(j / 40, 6), round(i / 12, 6)])
s["draws"].append({"topology": "triangle_list", "space": "object", "model": rounded(matmul(rot_x(70), rot_y(15))),
                   "vertices": {"position": pos, "normal": nrm, "uv": uv}, "indices": idx,
                   "state": {"cull": "back", "depth": {"test": True, "write": True, "compare": "less"}},
                   "shading": {"model": "phong", "reflection": "phong", "material": "m"},
                   "displacement": {"texture": "r", "sampler": "l", "scale": 0.18}})
write(s, "a Phong-lit sphere whose vertices move out along their normals by a linearly filtered "
      "ridge profile repeating five times in longitude, seen from near its pole: a scalloped silhouette, the shading of the undisplaced "
      "normals (displacement does not recompute them)",
      "docs/scene-format.md §displacement; textures.adoc §Texel Linear Filtering (at each vertex's uv)")

BANDS = []
for y in range(8):
    c = [[0.1, 0.3, 0.8], [0.2, 0.7, 0.9], [0.3, 0.8, 0.3], [0.8, 0.8, 0.3],
         [0.8, 0.5, 0.2], [0.7, 0.3, 0.2], [0.9, 0.9, 0.9], [1, 1, 1]][y]
    BANDS.append(c + [1])
HILL = []
for y in range(8):
    for x in range(8):
        dx, dy = (x - 3.5) / 3.5, (y - 3.5) / 3.5
        HILL.append([round(max(0.0, 1 - (dx * dx + dy * dy)), 4), 0, 0, 1])
s = scene("displacement-contours-planar", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0.3, -2.4, 2.4), fovy=45)
s["textures"] = {"hill": {"width": 8, "height": 8, "data": HILL}, "bands": {"width": 1, "height": 8, "data": BANDS}}
s["samplers"] = {"l": {"address": "clamp_to_edge", "mag": "linear", "min": "linear"},
                 "n": {"address": "clamp_to_edge", "mag": "nearest", "min": "nearest"}}
s["draws"].append(grid_draw(16, {"texture": "hill", "sampler": "l", "scale": 0.8},
                            {"texture": "bands", "sampler": "n", "function": "replace",
                             "projector": {"type": "planar", "input": "position", "axis": "x"}}))
write(s, "a hill lifted from a flat grid by a bilinear height texture, coloured by a planar projector "
      "of the moved object position (axis x: the height picks the band), so the colour bands are "
      "contour lines of the displaced surface",
      "docs/scene-format.md §displacement (later steps see the moved position), §texture (planar projector)")


# Bump maps: a Phong fragment's unit normal N tilts to normalize(N - scale (hs T + ht B)), hs and
# ht half the height's differences one texel either side of its uv, T the tangent, B = N x T
# (docs/scene-format.md §bump; docs/pipeline.md §Bump maps).
def bump_grid(bump, texture=None):
    """A 4 x 4 grid facing +z (tangent +x), Phong-lit with material m, depth-tested, bump-mapped."""
    pos, nrm, uv, idx = grid(4)
    d = {"topology": "triangle_list", "space": "object",
         "vertices": {"position": pos, "normal": nrm, "uv": uv, "tangent": [[1, 0, 0]] * len(pos)},
         "indices": idx, "state": {"depth": {"test": True, "write": True, "compare": "less"}},
         "shading": {"model": "phong", "material": "m"}}
    if texture:
        d["texture"] = texture
    d["bump"] = bump
    return d


BUMPS = []
for y in range(8):
    for x in range(8):
        dx, dy = (x % 4) - 1.5, (y % 4) - 1.5
        BUMPS.append([round(max(0.0, 1 - (dx * dx + dy * dy) / 4.5), 4), 0, 0, 1])
s = scene("bump-dimples-nearest", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, -2.2, 2.6), fovy=45)
s["lights"] = [AMB, {"type": "directional", "direction": [0.5, 0.6, -0.6], "color": [0.9, 0.9, 0.9]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.75, 0.7, 0.6]}}
s["textures"] = {"h": {"width": 8, "height": 8, "data": BUMPS}}
s["samplers"] = {"n": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
s["draws"].append(bump_grid({"texture": "h", "sampler": "n", "scale": 2.0}))
write(s, "a flat Lambert-lit grid bump-mapped by four round domes of a nearest-sampled 8 x 8 height "
      "texture: each dome's side facing the light is brighter, its far side darker, the tops and "
      "the flat floor the unbumped colour (the differences one texel either side are 0 there)",
      "docs/scene-format.md §bump; docs/pipeline.md §Bump maps; textures.adoc §Texel Filtering (lambda 0)")

s = scene("bump-sphere-ridges-linear", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0, 0, 3.6), fovy=40)
s["lights"] = [AMB, {"type": "directional", "direction": [-0.4, -0.5, -0.75], "color": [0.9, 0.9, 0.9]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.6, 0.4], "specular": [0.6, 0.6, 0.6],
                        "shininess": 16}}
s["textures"] = {"r": {"width": 20, "height": 1, "data": RIDGES}}
s["samplers"] = {"l": {"address": ["repeat", "clamp_to_edge"], "mag": "linear", "min": "linear"}}
pos, nrm, idx = sphere(12, 40)
uv, tan = [], []
for i in range(13):
    for j in range(41):
        uv.append([round(j / 40, 6), round(i / 12, 6)])
        ph = 2 * math.pi * j / 40
        tan.append([round(-math.sin(ph), 6), 0, round(math.cos(ph), 6)])
s["draws"].append({"topology": "triangle_list", "space": "object", "model": rounded(matmul(rot_x(20), rot_y(15))),
                   "vertices": {"position": pos, "normal": nrm, "uv": uv, "tangent": tan}, "indices": idx,
                   "state": {"cull": "back", "depth": {"test": True, "write": True, "compare": "less"}},
                   "shading": {"model": "phong", "reflection": "phong", "material": "m"},
                   "bump": {"texture": "r", "sampler": "l", "scale": 4.0}})
write(s, "a Phong-lit sphere bump-mapped by a linearly filtered ridge profile repeating five times "
      "in longitude (the tangent along increasing longitude): fluted shading and broken specular "
      "highlight on a round silhouette (a bump map does not move the geometry)",
      "docs/scene-format.md §bump; textures.adoc §Texel Linear Filtering (at the four offsets)")

BRICK, MORTAR = [], []
for y in range(16):
    for x in range(16):
        off = 4 if (y // 4) % 2 else 0
        joint = y % 4 == 0 or (x + off) % 8 == 0
        BRICK.append([0.85, 0.85, 0.8, 1] if joint else [0.7, 0.3 + 0.05 * ((x + off) // 8 % 2), 0.2, 1])
        MORTAR.append([0.0 if joint else 1.0, 0, 0, 1])
s = scene("bump-bricks-textured", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["camera"] = camera(eye=(0.4, -1.6, 2.8), fovy=45)
s["lights"] = [AMB, {"type": "point", "position": [-1.2, 1.0, 1.0], "color": [1, 1, 1]}]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [1, 1, 1]}}
s["textures"] = {"bricks": {"width": 16, "height": 16, "data": BRICK},
                 "relief": {"width": 16, "height": 16, "data": MORTAR}}
s["samplers"] = {"n": {"address": "repeat", "mag": "nearest", "min": "nearest"},
                 "l": {"address": "repeat", "mag": "linear", "min": "linear"}}
s["draws"].append(bump_grid({"texture": "relief", "sampler": "l", "scale": 1.5},
                            {"texture": "bricks", "sampler": "n", "function": "modulate"}))
write(s, "a brick texture modulating a wall lit by a point light, bump-mapped by its mortar relief "
      "(bricks high, joints low, bilinear): the two textures share the uv, the joints' edges shade "
      "towards and away from the light",
      "docs/scene-format.md §bump (with a texture: the uv projector); docs/pipeline.md §Bump maps")

# Multi-pass rendering: each pass renders its draws into a framebuffer of its own, in order; a
# texture whose source is a pass is that pass's colour (docs/scene-format.md §passes).
def pass_of(name, ps):
    """A pass from a scene dict made with scene(): its framebuffer, camera and draws."""
    out = {"name": name, "framebuffer": ps["framebuffer"], "draws": ps["draws"]}
    if "camera" in ps:
        out["camera"] = ps["camera"]
    return out


ps = scene("pinwheel", 16, 16, clear=(0.1, 0.1, 0.3, 1))
tri_draw(ps, [(8, 8), (16, 0), (16, 8)], [1, 0.2, 0.2, 1])
tri_draw(ps, [(8, 8), (16, 16), (8, 16)], [0.2, 1, 0.2, 1])
tri_draw(ps, [(8, 8), (0, 16), (0, 8)], [1, 1, 0.2, 1])
tri_draw(ps, [(8, 8), (0, 0), (8, 0)], [0.2, 0.6, 1, 1])
ps_pinwheel = ps


def pinwheel_floor(name):
    """A floor in perspective textured (bilinear, repeated twice) by the pinwheel pass's output."""
    s = scene(name, 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
    s["passes"] = [pass_of("pinwheel", ps_pinwheel)]
    s["camera"] = camera(eye=(0, -2.2, 2.6), fovy=45)
    s["textures"] = {"p": {"pass": "pinwheel"}}
    s["samplers"] = {"l": {"address": "repeat", "mag": "linear", "min": "linear"}}
    pos, nrm, uv, idx = grid(2)
    s["draws"].append({"topology": "triangle_list", "space": "object",
                       "vertices": {"position": pos, "uv": [[2 * u, 2 * v] for u, v in uv]}, "indices": idx,
                       "state": {"depth": {"test": True, "write": True, "compare": "less"}},
                       "texture": {"texture": "p", "sampler": "l", "function": "replace"}})
    return s


s = pinwheel_floor("pass-render-to-texture")
write(s, "a pass renders a four-colour pinwheel into a 16 x 16 texture; the scene's floor in "
      "perspective samples it, repeated twice each way with bilinear filtering: the pass's output "
      "as a texture",
      "docs/scene-format.md §passes (a texture's `pass` source); textures.adoc §Texel Filtering")

spots = scene("spots", 16, 16, clear=(0.15, 0.15, 0.15, 1))
spots["lights"] = [AMB, {"type": "point", "position": [-0.4, -0.4, 0.35], "color": [1, 0.9, 0.7]},
                   {"type": "point", "position": [0.5, 0.45, 0.3], "color": [0.5, 0.7, 1]}]
spots["materials"] = {"w": {"ambient": [1, 1, 1], "diffuse": [1, 1, 1]}}
d = tri_draw(spots, rect(0, 0, 16, 16))
d["vertices"]["world_position"] = [[(2 * x / 16 - 1), (2 * y / 16 - 1), 0] for x, y in rect(0, 0, 16, 16)]
d["vertices"]["normal"] = [[0, 0, 1]] * 6
d["shading"] = {"model": "phong", "material": "w"}
s = scene("pass-light-map", 32, 32)
s["passes"] = [pass_of("lightmap", spots)]
s["lights"] = spots["lights"]
s["materials"] = spots["materials"]
s["textures"] = {"base": {"width": 8, "height": 8, "generate": {"checker": {"size": 2, "a": [0.9, 0.8, 0.6, 1],
                                                                             "b": [0.6, 0.45, 0.3, 1]}}},
                 "light": {"pass": "lightmap"}}
s["samplers"] = {"n": {"address": "repeat", "mag": "nearest", "min": "nearest"},
                 "l": {"address": "clamp_to_edge", "mag": "linear", "min": "linear"}}
textured_quad(s, 0, 0, 32, 32, (0, 0), (1, 1), "base", "n", "replace")
textured_quad(s, 0, 0, 32, 32, (0, 0), (1, 1), "light", "l", "replace",
              state={"blend": {"color": {"src": "dst_color", "dst": "zero", "op": "add"},
                               "alpha": {"src": "zero", "dst": "one", "op": "add"}}})
write(s, "a light map: a pass lights a plane with two point lights (Phong) into a 16 x 16 texture; "
      "the scene draws a checker, then the light map magnified bilinearly and blended over it "
      "(dst * src): the seed's light-map example, lighting computed once into a texture",
      "docs/scene-format.md §passes; framebuffer.adoc §Blend Factors (DST_COLOR, ZERO)")

a = scene("checks", 16, 16)
a["textures"] = {"c": {"width": 4, "height": 4, "generate": {"checker": {"size": 1, "a": [1, 1, 1, 1],
                                                                          "b": [0.1, 0.2, 0.8, 1]}}}}
a["samplers"] = {"n": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
textured_quad(a, 0, 0, 16, 16, (0, 0), (1, 1), "c", "n")
b = scene("half", 8, 8)
textured_quad(b, 0, 0, 8, 8, (0.0625, 0.0625), (1.0625, 1.0625), "a", "l")
s = scene("pass-chain-downsample", 32, 32)
s["passes"] = [pass_of("a", a), pass_of("b", b)]
s["textures"] = {"c": a["textures"]["c"], "a": {"pass": "a"}, "b": {"pass": "b"}}
s["samplers"] = {"n": {"address": "repeat", "mag": "nearest", "min": "nearest"},
                 "l": {"address": "clamp_to_edge", "mag": "linear", "min": "linear"}}
textured_quad(s, 0, 0, 32, 32, (0, 0), (1, 1), "b", "n")
write(s, "two passes in a chain: the first draws a 4 x 4 checker at 16 x 16, the second samples the "
      "first's output at 8 x 8 with bilinear filtering one source pixel off (each of its pixels the "
      "mean of two source pixels: mixed where they straddle a cell edge), the scene shows the "
      "second's output magnified (nearest): a later pass samples an earlier one",
      "docs/scene-format.md §passes (a pass samples only earlier passes); textures.adoc §Texel "
      "Linear Filtering")

ck = scene("tiles", 32, 32)
for j in range(4):
    for i in range(4):
        c = [[0.95, 0.9, 0.8, 1], [0.2, 0.3, 0.6, 1], [0.8, 0.3, 0.2, 1], [0.2, 0.6, 0.3, 1]][(i + 2 * j) % 4]
        tri_draw(ck, rect(8 * i, 8 * j, 8 * i + 8, 8 * j + 8), c)
s = scene("pass-mipmapped-minify", 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
s["passes"] = [pass_of("tiles", ck)]
s["camera"] = camera(eye=(0, -3.2, 1.2), fovy=45)
s["textures"] = {"p": {"pass": "tiles", "mipmaps": "generate"}}
s["samplers"] = {"t": {"address": "repeat", "mag": "linear", "min": "linear", "mip": "linear"}}
pos, nrm, uv, idx = grid(2, size=2.0)
s["draws"].append({"topology": "triangle_list", "space": "object",
                   "vertices": {"position": pos, "uv": [[4 * u, 4 * v] for u, v in uv]}, "indices": idx,
                   "state": {"depth": {"test": True, "write": True, "compare": "less"}},
                   "texture": {"texture": "p", "sampler": "t", "function": "replace"}})
write(s, "a pass renders 4 x 4 coloured tiles into a 32 x 32 texture whose mip chain is generated from "
      "it; a long floor seen at a grazing angle samples it trilinearly, repeated four times: far "
      "away the levels blend the tiles towards their mean",
      "docs/scene-format.md §passes (mipmaps generate from a pass), §textures; textures.adoc §Texel "
      "Mipmap Filtering")

# Shadow maps: a pass renders the scene's depth from the light; the scene's draws compare each
# fragment's light-space depth, biased, with it (docs/scene-format.md §shadow).
def lit_mesh(pos, nrm, idx, material, model_m=None, shadow=None):
    d = {"topology": "triangle_list", "space": "object", "vertices": {"position": pos, "normal": nrm},
         "indices": idx, "state": {"depth": DEPTH_LESS}}
    if model_m is not None:
        d["model"] = rounded(model_m)
    if material:
        d["shading"] = {"model": "phong", "material": material}
    if shadow:
        d["shadow"] = shadow
    return d


def shadow_scene(name, light, light_camera, shadow_fb, occluders, sampler, bias):
    """A floor and floating squares (model matrices `occluders`), Phong-lit by `light`, shadowed by
    the depth of pass "light" (camera `light_camera`, framebuffer `shadow_fb`)."""
    fpos, fnrm, _, fidx = grid(4)
    opos, onrm, _, oidx = grid(1, size=0.3)
    depth_pass = {"name": "light", "framebuffer": shadow_fb, "camera": light_camera,
                  "draws": [lit_mesh(fpos, fnrm, fidx, None)] + [lit_mesh(opos, onrm, oidx, None, m)
                                                                 for m in occluders]}
    s = scene(name, 48, 48, depth="d24", clear=(0.05, 0.05, 0.1, 1))
    s["passes"] = [depth_pass]
    s["camera"] = camera(eye=(0, -2.2, 2.6), fovy=45)
    s["lights"] = [AMB, light]
    s["materials"] = {"floor": {"ambient": [1, 1, 1], "diffuse": [0.9, 0.85, 0.7]},
                      "box": {"ambient": [0.4, 0.6, 1], "diffuse": [0.4, 0.6, 1]}}
    s["textures"] = {"sm": {"pass": "light", "aspect": "depth", "format": "rgba32f"}}
    s["samplers"] = {"sm": sampler}
    sh = {"texture": "sm", "sampler": "sm", "light": 1, "bias": bias}
    s["draws"].append(lit_mesh(fpos, fnrm, fidx, "floor", shadow=sh))
    for m in occluders:
        s["draws"].append(lit_mesh(opos, onrm, oidx, "box", m, shadow=sh))
    return s


def translate(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


s = shadow_scene("shadow-directional-ortho",
                 {"type": "directional", "direction": [0.35, 0.25, -1], "color": [1, 1, 1]},
                 {"view": {"eye": [-1.05, -0.75, 3.0], "target": [0, 0, 0], "up": [0, 1, 0]},
                  "projection": {"ortho": {"left": -1.6, "right": 1.6, "bottom": -1.6, "top": 1.6,
                                           "near": 0.5, "far": 6}}},
                 {"width": 32, "height": 32, "depth": "d32f"}, [translate(-0.35, -0.1, 0.6)],
                 {"address": "clamp_to_border", "border": [1, 1, 1, 1], "mag": "nearest", "min": "nearest"},
                 0.01)
write(s, "a directional light's shadow map: a pass renders the floor and a floating square from the "
      "light (ortho, d32f) and the scene compares each fragment's light depth less the bias with it "
      "(nearest, border depth 1 outside the map): the square's shadow falls on the floor beyond it, "
      "lit by ambient light only",
      "docs/scene-format.md §shadow (a pass's depth as a texture, the shadow matrix); "
      "vertex.adoc §Coordinate Transformations (the viewport transform the matrix holds)")

s = shadow_scene("shadow-point-perspective-linear",
                 {"type": "point", "position": [0.4, 0.5, 2.6], "color": [1, 0.95, 0.85]},
                 {"view": {"eye": [0.4, 0.5, 2.6], "target": [0, 0, 0], "up": [0, 1, 0]},
                  "projection": {"perspective": {"fovy_deg": 80, "aspect": 1, "near": 0.8, "far": 6}}},
                 {"width": 24, "height": 24, "depth": "d24"},
                 [translate(-0.3, -0.35, 0.5), translate(0.55, 0.25, 0.8)],
                 {"address": "clamp_to_edge", "mag": "linear", "min": "linear"}, 0.004)
write(s, "a point light's shadow map through a perspective light camera (d24 depth, its pass's codes "
      "as floats), sampled bilinearly (the compare of one filtered depth): two squares at different "
      "heights cast shadows that spread with distance from the light; undecided compares near the "
      "shadow edges may go either way",
      "docs/scene-format.md §shadow; textures.adoc §Texel Linear Filtering (of the depth texels); "
      "docs/oracles.md §Shadow maps (ties MAY)")

# Multisampling: 4 samples at the standard locations, each with its own coverage, depth and
# stencil; the image is their resolve (colour the mean, depth and stencil sample 0's).
s = scene("msaa-4x-edges-depth", 24, 24, depth="d24", clear=(0.1, 0.1, 0.2, 1))
s["framebuffer"]["samples"] = 4
tri_draw(s, [(2, 3), (21, 7), (6, 22)], [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]], state={"depth": DEPTH_LESS})
d = tri_draw(s, [(10, 1), (23, 15), (12, 20)], [1, 1, 0, 1], state={"depth": DEPTH_LESS})
d["vertices"]["position"][1][2] = 0.7  # tilted through the first: the depth test decides per sample
d["vertices"]["position"][0][2] = d["vertices"]["position"][2][2] = 0.3
write(s, "4x multisampling: a vertex-coloured triangle and a yellow one tilted through it in depth; "
      "edges and the intersection line resolve to the share of the four standard locations each "
      "side covers, depth is sample 0's",
      "primsrast.adoc §Multisampling (standard sample locations); VK_RESOLVE_MODE_AVERAGE_BIT, "
      "VK_RESOLVE_MODE_SAMPLE_ZERO_BIT; docs/scene-format.md §framebuffer (samples)")

s = pinwheel_floor("msaa-4x-pass-floor")
s["framebuffer"]["samples"] = 4
write(s, "4x multisampling of a textured floor in perspective (the pinwheel pass, single-sampled, "
      "as its texture): the floor's edges resolve, and each pixel's texture coordinates may be "
      "taken anywhere within the pixel (no sample shading)",
      "primsrast.adoc §Multisampling; shaders.adoc §Interpolation Decorations (interpolated "
      "anywhere within the fragment); docs/scene-format.md §framebuffer (samples)")

def solid(n, c):
    return [list(c) + [1]] * (n * n)


MIPTEX = {"width": 16, "height": 16,
          "generate": {"checker": {"size": 2, "a": [1, 1, 1, 1], "b": [0.45, 0.45, 0.45, 1]}},
          "mipmaps": [solid(8, [0.9, 0.2, 0.2]), solid(4, [0.2, 0.8, 0.2]), solid(2, [0.2, 0.3, 0.9]),
                      solid(1, [0.9, 0.9, 0.2])]}


def lod_band(s, y0, lam, smp, width=32, height=8):
    """A full-width band whose texture coordinates give lambda = lam (rho_x = 2^lam texels per
    pixel on the 16-texel base; rho_y a quarter of it)."""
    S = 2 ** lam * width / 16
    T = S * height / width / 4
    return textured_quad(s, 0, y0, width, y0 + height, (0.1, 0.05), (0.1 + S, 0.05 + T), "t", smp)


s = scene("texture-mip-nearest-explicit", 32, 32)
s["textures"] = {"t": MIPTEX}
s["samplers"] = {"s": {"address": "repeat", "mag": "nearest", "min": "nearest", "mip": "nearest"}}
for k, lam in enumerate([-0.5, 0.75, 1.75, 3.3]):
    lod_band(s, 8 * k, lam, "s")
write(s, "nearest mip selection on an explicit mip chain (level 0 checker, levels 1-4 red, green, "
      "blue, yellow): bands at lambda -0.5, 0.75, 1.75, 3.3 show levels 0, 1, 2, 3 (d = ceil(lambda + 1/2) - 1)",
      "textures.adoc §LOD Operation; textures.adoc §Texel Mipmap Filtering (VK_SAMPLER_MIPMAP_MODE_NEAREST); docs/scene-format.md §textures (mipmaps: array of levels)")

s = scene("texture-lod-bias", 32, 32)
s["textures"] = {"t": MIPTEX}
s["samplers"] = {"b2": {"address": "repeat", "mag": "nearest", "min": "nearest", "mip": "linear", "lod_bias": 2},
                 "bm1": {"address": "repeat", "mag": "nearest", "min": "nearest", "mip": "linear", "lod_bias": -1},
                 "max": {"address": "repeat", "mag": "nearest", "min": "nearest", "mip": "linear", "lod_bias": 0.5, "max_lod": 1.25},
                 "min": {"address": "repeat", "mag": "nearest", "min": "nearest", "mip": "linear", "min_lod": 2}}
lod_band(s, 0, 0.0, "b2")
lod_band(s, 8, 2.5, "bm1")
lod_band(s, 16, 3.0, "max")
lod_band(s, 24, -1.0, "min")
write(s, "LOD bias and clamps with linear mip blending on an explicit chain: lambda 0 + bias 2 -> "
      "level 2; 2.5 - 1 -> half levels 1 and 2; 3 + 0.5 clamped to max_lod 1.25; -1 raised to min_lod 2",
      "textures.adoc §LOD Operation (mipLodBias, minLod, maxLod); textures.adoc §Texel Mipmap Filtering (VK_SAMPLER_MIPMAP_MODE_LINEAR)")

GRAD4 = {"width": 4, "height": 4, "data": [[x / 3, y / 3, 0.5, 1] for y in range(4) for x in range(4)]}

s = scene("texture-border-colors", 32, 32, clear=(0.3, 0.3, 0.3, 1))
s["textures"] = {"t": GRAD4}
borders = [("transparent_black", [0, 0, 0, 0], "clamp_to_border"), ("opaque_black", [0, 0, 0, 1], "clamp_to_border"),
           ("opaque_white", [1, 1, 1, 1], "clamp_to_border"), ("custom", [1, 0.5, 0, 1], ["clamp_to_border", "clamp_to_edge"])]
s["samplers"] = {n: {"address": a, "border": b, "mag": "nearest", "min": "nearest"} for n, b, a in borders}
for k, (n, b, a) in enumerate(borders):
    x0, y0 = 16 * (k % 2), 16 * (k // 2)
    textured_quad(s, x0, y0, x0 + 16, y0 + 16, (-0.5, -0.5), (1.5, 1.5), "t", n)
write(s, "clamp_to_border with the border colours transparent black, opaque black, opaque white "
      "and a custom orange; the last clamps v to the edge instead (address per axis)",
      "textures.adoc §Wrapping Operation; textures.adoc §Texel Replacement (border texels)")

s = scene("texture-address-per-axis", 32, 32)
s["textures"] = {"t": GRAD4}
s["samplers"] = {"a": {"address": ["mirrored_repeat", "clamp_to_edge"], "mag": "nearest", "min": "nearest"},
                 "b": {"address": ["repeat", "mirror_clamp_to_edge"], "mag": "nearest", "min": "nearest"}}
textured_quad(s, 0, 0, 16, 32, (-2, -2), (2, 2), "t", "a")
textured_quad(s, 16, 0, 32, 32, (-2, -2), (2, 2), "t", "b")
write(s, "different address modes per axis on coordinates -2..2: mirrored_repeat x clamp_to_edge "
      "(left) and repeat x mirror_clamp_to_edge (right)",
      "textures.adoc §Wrapping Operation")

s = scene("texture-rgba32f-bilinear", 32, 16, color="rgba32f")
s["textures"] = {"t": {"width": 4, "height": 2, "format": "rgba32f",
                       "data": [[0, 0, 0, 1], [1, 0.5, 2, 1], [4, -1, 0.25, 1], [-0.5, 3, 1, 1],
                                [2, 2, 2, 1], [0, 1, 0, 0.5], [0.5, 0.5, -2, 1], [8, 0, 0, 0.25]]}}
s["samplers"] = {"s": {"address": "clamp_to_edge", "mag": "linear", "min": "linear"}}
textured_quad(s, 0, 0, 32, 16, (0.05, 0.05), (0.95, 0.9), "t", "s")
write(s, "bilinear magnification of an rgba32f texture holding values outside [0, 1] onto an "
      "rgba32f target: weights from u - 1/2 at 8 subtexel bits, nothing clamped",
      "textures.adoc §Texel Linear Filtering; textures.adoc §Unnormalized Texel Coordinate Operations")

s = scene("texture-repeat-large-coordinates", 16, 16)
s["textures"] = {"t": {"width": 100, "height": 1, "generate": {"gradient": {"from": [0, 0, 0, 1], "to": [1, 1, 1, 1], "axis": "x"}}}}
s["samplers"] = {"s": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
textured_quad(s, 0, 0, 16, 16, (300000.0, 0.5), (300001.0, 0.5), "t", "s")
write(s, "repeat wrapping at s = 300000 .. 300001 on a 100-texel gradient: u = s * size keeps its "
      "texel (frac(s) * 100) though u is far beyond float's integer precision",
      "textures.adoc §Unnormalized Texel Coordinate Operations; textures.adoc §Wrapping Operation (repeat)")

# ---------------------------------------------------------------- manifest

# Stale scenes of earlier runs would be orphans of the manifest.
for f in os.listdir(OUT):
    if f.endswith(".json") and f != "manifest.json" and f[:-5] not in MANIFEST:
        os.remove(os.path.join(OUT, f))
with open(os.path.join(OUT, "manifest.json"), "w", encoding="utf-8") as f:
    f.write(fmt({"about": ABOUT, "scenes": {k: MANIFEST[k] for k in sorted(MANIFEST)}}) + "\n")
print("wrote %d scenes to %s" % (len(WRITTEN), os.path.normpath(OUT)))
