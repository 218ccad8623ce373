#!/usr/bin/env python3
"""Writes the hard-case goldens into goldens/hard/: the numerical corner cases of the envelope,
one scene a case, grouped in named families (needles, the fixed-point and viewport range, the
32/64-bit bounding box switch, pixel centres, subpixel rounding ties, fans, near-collinear
triangles, w near 0 and the near plane, z-fighting at every depth format, near/far 1e-4/1e6,
extreme texture coordinates, extreme lighting, alpha extremes, non-finite attributes), and
goldens/hard/manifest.json: per scene its family, what it tests, the rule it rests on and what
the oracle must conclude (`expect`, docs/gate.md "The hard cases").

The coverage counts in `expect` come from this script's own exact model of the reference
profile (`coverage_model`: window coordinates in rationals, snapped to 1/256 px with round half
to even, edge functions at pixel centres, the top-left tie rule; docs/tolerances.md, snapping
and tie rule; pipeline/raster.hpp), not from the tool: goldens/tests/hard_corpus_test.cpp checks
that the oracle agrees. Run from the repository root; the output is committed and the script is
deterministic."""
import json
import math
import os
import struct
from fractions import Fraction as F

import golden_json

OUT = os.path.join(os.path.dirname(__file__), "..", "goldens", "hard")

ABOUT = ("Hard cases of numerical stability, one scene a case in named families (each entry's "
         "`family`); each is clean on the reference, and on lavapipe unless its baseline names "
         "it; `expect` says what the oracle must conclude (goldens/tests/hard_corpus_test.cpp).")

os.makedirs(OUT, exist_ok=True)
MANIFEST = {}
SUBPX = 256  # the reference profile's subpixel grid (8 bits)


# ---------------------------------------------------------------- output

fmt = golden_json.fmt


def write(family, scene, tests, rule, expect=None):
    name = scene["name"]
    assert name not in MANIFEST, name
    with open(os.path.join(OUT, name + ".json"), "w", encoding="utf-8") as f:
        f.write(fmt(scene) + "\n")
    e = {"reference": "pass", "lavapipe": "pass"}
    e.update(expect or {})
    MANIFEST[name] = {"family": family, "tests": tests, "rule": rule, "expect": e}


def f32(v):
    """v as the binary32 float the scene loader makes of it."""
    return struct.unpack("<f", struct.pack("<f", float(v)))[0]


def exact32(v):
    """v, asserted to be a binary32 value (the exact cases rely on it)."""
    assert f32(v) == float(v), f"{v!r} is not a binary32 value"
    return float(v)


# ---------------------------------------------------------------- scenes

def scene(name, w, h, depth="none", color="rgba8", clear=(0, 0, 0, 1)):
    return {"rasterproof": 1, "name": name,
            "framebuffer": {"width": w, "height": h, "color": color, "depth": depth,
                            "clear": {"color": list(clear)}},
            "draws": []}


class View:
    """The viewport of a scene: window (x_f, y_f) <-> clip (x_c, y_c) at w = 1 (Vulkan's
    transform, docs/scene-format.md §viewport)."""

    def __init__(self, s):
        fb = s["framebuffer"]
        vp = s.get("viewport", {})
        self.x0, self.y0 = F(vp.get("x", 0)), F(vp.get("y", 0))
        self.w, self.h = F(vp.get("width", fb["width"])), F(vp.get("height", fb["height"]))

    def clip(self, x, y, z=0.5, w=1, exact=True):
        xc = (F(x) - self.x0 - self.w / 2) / (self.w / 2)
        yc = (F(y) - self.y0 - self.h / 2) / (self.h / 2)
        if exact:
            return [exact32(xc * w), exact32(yc * w), exact32(F(z) * w), exact32(w)]
        return [f32(xc * w), f32(yc * w), f32(F(z) * w), f32(w)]

    def window(self, xc, yc):
        """The window position of a binary32 clip position at w = 1, exactly (the reference
        computes it in double: exact for these values)."""
        return (F(xc) * self.w / 2 + self.x0 + self.w / 2, F(yc) * self.h / 2 + self.y0 + self.h / 2)


def tri_draw(s, pts, colors=(1, 1, 1, 1), z=0.5, topology="triangle_list", indices=None, exact=True,
             state=None, **extra):
    v = View(s)
    d = {"topology": topology,
         "vertices": {"position": [v.clip(x, y, z, exact=exact) for x, y in pts]}}
    if colors is not None:
        if not isinstance(colors[0], (list, tuple)):
            colors = [colors] * len(pts)
        d["vertices"]["color"] = [list(c) for c in colors]
    if indices is not None:
        d["indices"] = indices
    if state:
        d["state"] = state
    d.update(extra)
    s["draws"].append(d)
    return d


def clip_draw(s, pos, colors=(1, 1, 1, 1), state=None):
    d = {"topology": "triangle_list",
         "vertices": {"position": [[c if isinstance(c, str) else f32(c) for c in p] for p in pos]}}
    if colors is not None:
        d["vertices"]["color"] = [list(c) for c in (colors if isinstance(colors[0], (list, tuple)) else
                                                    [colors] * len(pos))]
    if state:
        d["state"] = state
    s["draws"].append(d)
    return d


DEPTH_LESS = {"test": True, "write": True, "compare": "less"}


# ---------------------------------------------------------------- the coverage model

def snap(v):
    """A window coordinate snapped to the 1/256 px grid, round half to even (the reference
    profile; Python's round of a Fraction rounds half to even)."""
    return round(F(v) * SUBPX)


def assembled(d):
    """The draw's triangles as vertex index triples (drawing.adoc §Triangle Lists / Fans)."""
    n = len(d["vertices"]["position"])
    refs = d.get("indices", list(range(n)))
    t = d.get("topology", "triangle_list")
    if t == "triangle_list":
        return [tuple(refs[i:i + 3]) for i in range(0, len(refs) - 2, 3)]
    if t == "triangle_fan":
        return [(refs[i + 1], refs[i + 2], refs[0]) for i in range(len(refs) - 2)]
    if t == "triangle_strip":
        return [(refs[i], refs[i + 1 + i % 2], refs[i + 2 - i % 2]) for i in range(len(refs) - 2)]
    raise ValueError(t)


def tri_coverage(v, W, H):
    """The pixels whose centre the snapped triangle v (three (X, Y) in subpixels) covers under
    the top-left rule (pipeline/raster.hpp)."""
    def E(a, b, X, Y):
        return (b[0] - a[0]) * (Y - a[1]) - (b[1] - a[1]) * (X - a[0])
    D = E(v[1], v[2], v[0][0], v[0][1])
    if D == 0:
        return []
    if D < 0:
        v = [v[0], v[2], v[1]]
    edges = [(v[1], v[2]), (v[2], v[0]), (v[0], v[1])]
    xs = [p[0] for p in v]
    ys = [p[1] for p in v]
    out = []
    i0, i1 = max(0, min(xs) // SUBPX - 1), min(W, max(xs) // SUBPX + 2)
    j0, j1 = max(0, min(ys) // SUBPX - 1), min(H, max(ys) // SUBPX + 2)
    for j in range(j0, j1):
        Y = j * SUBPX + SUBPX // 2
        for i in range(i0, i1):
            X = i * SUBPX + SUBPX // 2
            inside = True
            for a, b in edges:
                e = E(a, b, X, Y)
                dx, dy = b[0] - a[0], b[1] - a[1]
                if e < 0 or (e == 0 and not (dy < 0 or (dy == 0 and dx > 0))):
                    inside = False
                    break
            if inside:
                out.append((i, j))
    return out


def coverage_model(s):
    """Per pixel, how many triangles of the scene's draws cover its centre (reference profile,
    every draw unclipped: in the view volume, or at w = 1 and clipped invisibly at the
    reference's guard band)."""
    fb = s["framebuffer"]
    W, H = fb["width"], fb["height"]
    view = View(s)
    count = {}
    for d in s["draws"]:
        pos = d["vertices"]["position"]
        assert all(p[3] > 0 and abs(p[0]) <= p[3] and abs(p[1]) <= p[3] for p in pos) or \
            all(p[3] == 1 for p in pos)
        win = [view.window(F(p[0]) / F(p[3]), F(p[1]) / F(p[3])) for p in pos]
        for tri in assembled(d):
            v = [(snap(win[k][0]), snap(win[k][1])) for k in tri]
            for px in tri_coverage(v, W, H):
                count[px] = count.get(px, 0) + 1
    return count


def expect_coverage(s, once=None, may_at_most=None):
    """`expect.coverage`: the model's count of (triangle, pixel) pairs it covers (the oracle's
    MUST under the reference profile, with no MAY), the most triangles any pixel gets, and, with
    `once` = [x0, y0, x1, y1], the rectangle each of whose pixels exactly one triangle covers.
    With `may_at_most`, for triangles the oracle clips at its 64 w guard band (whose new vertices
    may snap to any grid point within half a subpixel, docs/tolerances.md): the count lies
    between the oracle's MUST and MUST + MAY, with at most that many MAY."""
    c = coverage_model(s)
    n = sum(c.values())
    if may_at_most is None:
        e = {"must": n, "may": 0, "max_per_pixel": max(c.values(), default=0)}
    else:
        e = {"covered": n, "may_at_most": may_at_most, "max_per_pixel": max(c.values(), default=0)}
    if once is not None:
        x0, y0, x1, y1 = once
        assert all(c.get((i, j), 0) == 1 for i in range(x0, x1) for j in range(y0, y1)), s["name"]
        e["exactly_once"] = list(once)
    return {"coverage": e}


def catches(e, **by_profile):
    """`expect.catches`: faults of the reference target (`rasterproof faults`) that the scene
    must catch when judged under a profile, by design: {profile: [fault, ...]}."""
    e["catches"] = {k.replace("_", "+"): v for k, v in by_profile.items()}
    return e


def aspect(a, b, c):
    """The longest edge over the height on it (pixels / pixels)."""
    a, b, c = [tuple(map(F, p)) for p in (a, b, c)]
    area2 = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    L = max(math.dist(p, q) for p, q in ((a, b), (b, c), (c, a)))
    return math.inf if area2 == 0 else L * L / float(area2)


def stored_aspects(s, d):
    """The aspect of each triangle of draw d as stored (its binary32 clip positions, exactly)."""
    view = View(s)
    win = [view.window(F(p[0]) / F(p[3]), F(p[1]) / F(p[3])) for p in d["vertices"]["position"]]
    return [aspect(*(win[k] for k in t)) for t in assembled(d)]


def tri_area(a, b, c):
    a, b, c = [tuple(map(F, p)) for p in (a, b, c)]
    return abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2


def lattice_apex(A, d, t, side):
    """A point of the subpixel grid beside the line from A (a grid point) along d (subpixels, a
    pair of integers), near A + t d, on the given side (+1: cross(d, C - A) > 0): the one whose
    cross product with d is the least possible, gcd(d), so the triangle (A, A + d, C) has the
    least area of any grid triangle on that edge."""
    g = math.gcd(d[0], d[1])
    a, b = d[0] // g, d[1] // g  # a cy - b cx = side
    if b == 0:
        cy, cx = side // a, 0
    else:
        cy = side * pow(a, -1, abs(b)) % abs(b)
        cx = (a * cy - side) // b
    # shift along the line (a, b) by m so that C is near t d
    m = round(((t * d[0] - cx) * a + (t * d[1] - cy) * b) / (a * a + b * b))
    cx, cy = cx + m * a, cy + m * b
    assert a * cy - b * cx == side
    return (A[0] + F(cx, SUBPX), A[1] + F(cy, SUBPX))


POLY = "primsrast.adoc §Basic Polygon Rasterization"
SNAP = "primsrast.adoc §Basic Polygon Rasterization; limits.adoc (subPixelPrecisionBits); docs/tolerances.md (snapping, tie rule)"
Q = 1 / 256  # one subpixel, px

# ================================================================ needle (aspect >= 1e6)

# Off-grid: the apex 1e-6 px off the base line; snapped to the 1/256 grid the triangle has no
# area, so it covers nothing (reference); a device that snaps the apex the other way covers the
# row of centres the base runs through (the spec profile's MAY).
s = scene("needle-snaps-to-zero-area", 64, 16)
a, b, c = (2.5, 8.5), (61.5, 8.5), (32, 8.5 + 2 ** -20)
assert aspect(a, b, c) > 1e6
d = tri_draw(s, [a, b, c], exact=False)
assert min(stored_aspects(s, d)) > 1e6
write("needle", s, f"a needle of aspect {min(stored_aspects(s, d)):.2g} (as stored in binary32) along a row of pixel centres (apex 2^-20 px "
      "off the base): snapped it has no area and covers nothing", SNAP, expect_coverage(s))

# On-grid needles need a slanted base: a lattice triangle of area 1/2 subpixel^2 (the least) has
# height 1/|AB| subpixels on AB. A, B on pixel centres, AB = (100, 1) px: aspect 2.6e6.
s = scene("needle-lattice-pair", 128, 16)
A, B = (F(10.5), F(5.5)), (F(110.5), F(6.5))
# lattice points (subpixels) next to the line AB on either side: cross((25600, 256), (dx, dy)) = +-256
C1 = lattice_apex(A, (25600, 256), 0.5, 1)
C2 = lattice_apex(A, (25600, 256), 0.5, -1)
for C in (C1, C2):
    assert aspect(A, B, C) > 1e6, aspect(A, B, C)
tri_draw(s, [A, B, C1, B, A, C2], colors=[(1, 0, 0, 1)] * 3 + [(0, 1, 0, 1)] * 3)
write("needle", s, f"two needles of aspect >= {min(aspect(A, B, C1), aspect(A, B, C2)):.2g} sharing their long edge, "
      "whose ends are pixel centres: those samples lie on two edges of each needle, and the top-left rule "
      "leaves them to neither (no sample is covered)", POLY,
      catches(expect_coverage(s), reference=["ties-both"]))

# The same pair perspective-projected (w = 1, 4, 1/4: the window positions unchanged) with a
# colour a vertex on an rgba32f target: the barycentrics across a needle change by 1 in 3.9e-5 px.
s = scene("needle-lattice-pair-perspective", 128, 16, color="rgba32f")
ws = [1, 4, F(1, 4)]
v = View(s)
pos = [[c * w for c in v.clip(x, y)[:3]] + [w] for (x, y), w in zip([A, B, C1, B, A, C2], ws + ws)]
s["draws"].append({"topology": "triangle_list",
                   "vertices": {"position": [[exact32(c) for c in p] for p in pos],
                                "color": [[1, 0, 0, 1], [0, 1, 0, 0.5], [0, 0, 1, 0], [0, 1, 0, 0.5], [1, 0, 0, 1],
                                          [1, 1, 1, 0.25]]}})
write("needle", s, "the two needles of needle-lattice-pair with w = 1, 4, 1/4 and a colour a vertex on rgba32f: "
      "perspective-correct colour across needles 3.9e-5 px wide, where a barycentric changes by 1 within "
      "1/100 subpixel", POLY + "; docs/tolerances.md (attribute interpolation)", expect_coverage(s))

# A long edge through three pixel centres (direction (50, 1) px): the middle sample lies on it.
s = scene("needle-edge-through-centres", 128, 16)
A, B = (F(10.5), F(6.5)), (F(110.5), F(8.5))
M = ((A[0] + B[0]) / 2, (A[1] + B[1]) / 2)
Cl = lattice_apex(A, (25600, 512), 0.5, 1)  # apexes one subpixel beside the middle sample
Cr = lattice_apex(A, (25600, 512), 0.5, -1)
assert abs(Cl[0] - M[0]) <= Q and abs(Cr[0] - M[0]) <= Q
tri_draw(s, [A, B, Cl], colors=(1, 1, 0, 1))
tri_draw(s, [B, A, Cr], colors=(0, 1, 1, 1))
write("needle", s, f"needles of aspect {aspect(A, B, Cl):.2g} and {aspect(A, B, Cr):.2g} on either side of an edge "
      "through three pixel centres, in two draws: the middle centre goes to exactly one of them, the two "
      "ends (vertices of both) to neither", POLY,
      catches(expect_coverage(s), reference=["ties-both", "fill-bottom-right"]))

s = scene("needle-vertical", 16, 128)
A, B = (F(5.5), F(10.5)), (F(6.5), F(110.5))
C = lattice_apex(A, (256, 25600), 0.5, 1)
assert aspect(A, B, C) > 1e6
tri_draw(s, [A, B, C], colors=(1, 0, 1, 1))
write("needle", s, f"a vertical lattice needle of aspect {aspect(A, B, C):.2g} from one pixel centre to another: "
      "covers only what the tie rule gives its end points", POLY, expect_coverage(s))

# Off-grid float needles: vertices anywhere, aspect 1e7 before snapping.
s = scene("needle-off-grid", 64, 64)
a, b = (1.37, 2.91), (62.71, 61.13)
t = 0.43
n = (-(b[1] - a[1]), b[0] - a[0])
L = math.hypot(*n)
c = (a[0] + t * (b[0] - a[0]) + n[0] / L * 5e-6, a[1] + t * (b[1] - a[1]) + n[1] / L * 5e-6)
assert aspect(a, b, c) > 1e6
d1 = tri_draw(s, [a, b, c], exact=False, colors=(1, 1, 1, 1))
c2 = (a[0] + 0.61 * (b[0] - a[0]) - n[0] / L * 3e-6, a[1] + 0.61 * (b[1] - a[1]) - n[1] / L * 3e-6)
d2 = tri_draw(s, [b, a, c2], exact=False, colors=(1, 0, 0, 1))
asp = stored_aspects(s, d1) + stored_aspects(s, d2)
assert min(asp) > 1e6, asp
write("needle", s, f"two off-grid needles of aspect {min(asp):.2g} and {max(asp):.2g} (as stored) either side of a diagonal (binary32 clip "
      "coordinates, not on the subpixel grid): snapping decides everything", SNAP)

# ================================================================ fixed-point / viewport range

# A viewport 2^14 px wide whose right end is the framebuffer: vertices at window x near -2^14.
s = scene("range-viewport-2e14", 64, 64)
s["viewport"] = {"x": -16320, "y": 0, "width": 16384, "height": 64}
tri_draw(s, [(-16351.5, 0.5), (60.5, 20.5), (-16351.5, 63.5)], colors=(1, 0.5, 0, 1))
tri_draw(s, [(60.5, 20.5), (63.5, 63.5), (-16351.5, 63.5)], colors=(0, 0.5, 1, 1))
write("fixed-point-range", s, "a viewport 2^14 px wide (x = -16320): triangles with vertices near window x "
      "= -2^14 whose long edges cross the framebuffer through pixel centres", POLY + "; vertexpostproc.adoc "
      "§Controlling the Viewport", expect_coverage(s))

s = scene("range-viewport-flipped-2e14", 16, 64)
s["viewport"] = {"x": 0, "y": 64, "width": 16, "height": -16384}
tri_draw(s, [(0.5, -16000.25), (7.5, 63.5), (15.5, -16000.25)], colors=(0.2, 1, 0.2, 1))
write("fixed-point-range", s, "a flipped viewport 2^14 px tall (height -16384, y = 64): a triangle from "
      "window y -16000 to a pixel centre, its edges crossing the framebuffer", "vertexpostproc.adoc "
      "§Controlling the Viewport (negative height)", expect_coverage(s))

# A framebuffer 2^14 px wide: triangles at its far end, coordinates near 2^14 px (2^22 subpixels).
s = scene("range-framebuffer-16384", 16384, 8)
x = 16384 - 8
tri_draw(s, [(x + 0.5, 0.5), (x + 7.5, 0.5), (x + 0.5, 7.5)], colors=(1, 0, 0, 1))
tri_draw(s, [(x + 7.5, 0.5), (x + 7.5, 7.5), (x + 0.5, 7.5)], colors=(0, 1, 0, 1))
tri_draw(s, [(0.5, 0.5), (16383.5, 3.5), (0.5, 7.5)], colors=(0, 0, 1, 1))
write("fixed-point-range", s, "a framebuffer 16384 px wide (the format's largest side): two triangles at "
      "x = 16376..16384 split along a diagonal through pixel centres, and one 2^14 px long", POLY,
      expect_coverage(s))

# Beyond the view volume: vertices 4 w and 1000 w outside, clipped (or not) by the device.
s = scene("range-beyond-view-volume", 64, 64)
d = tri_draw(s, [(-2000.5, 31.5), (32.5, -5000.25), (5000.75, 62.5)], colors=(1, 1, 1, 1))
write("fixed-point-range", s, "a triangle whose vertices lie 30 to 80 viewports outside: the device clips "
      "where it likes, the edges inside keep their line", "vertexpostproc.adoc §Primitive Clipping",
      expect_coverage(s, may_at_most=8))

s = scene("range-on-view-volume", 32, 32)
e = f32(1 + 2 ** -23)  # one binary32 ulp outside w = 1
clip_draw(s, [[-1, -1, 0.5, 1], [-1, 1, 0.5, 1], [1, 1, 0.5, 1]], (1, 0, 0, 1))
clip_draw(s, [[-e, -e, 0.5, 1], [e, e, 0.5, 1], [e, -e, 0.5, 1]], (0, 1, 0, 1))
write("fixed-point-range", s, "two triangles filling the viewport: one with its vertices exactly on the view "
      "volume's corners (x, y = +-w), one with them one binary32 ulp outside (clipped or not, at the "
      "border): the shared diagonal through pixel centres, every sample exactly once",
      "vertexpostproc.adoc §Primitive Clipping; " + "primsrast.adoc §Basic Polygon Rasterization",
      expect_coverage(s, once=[0, 0, 32, 32]))

s = scene("range-far-beyond-guard-band", 32, 32)
clip_draw(s, [[-0.75, -0.75, 0.5, 1], [2 ** 20, -0.5, 0.5, 1], [-0.75, 0.75, 0.5, 1]], [(1, 1, 1, 1), (1, 0, 0, 1),
                                                                                       (0, 0, 1, 1)])
write("fixed-point-range", s, "a triangle with a vertex at x = 2^20 w (window x near 2^24 px, beyond any 32-bit "
      "fixed-point grid of 8 subpixel bits): clipped, its colour interpolated from a vertex 2^19 viewports away",
      "vertexpostproc.adoc §Primitive Clipping; vertexpostproc.adoc §Clipping Shader Outputs")

# A noperspective triangle (every w > 0) cut at the viewport's corner: x >= -w makes two vertices
# on NDC x = -1 (one of them a binary32 ulp inside), and y <= w then cuts the edge between them.
s = scene("range-noperspective-corner-clip", 32, 32, color="rgba32f")
clip_draw(s, [[0.9, -1.06, 0.35, 1], [-1.81, 1.49, 0.11, 2], [-3.33, 5.17, 0.63, 2]],
          [(0, 0, 0, 1), (1, 0, 0, 1), (0, 1, 0, 1)], {"interpolation": "noperspective"})
write("fixed-point-range", s, "a noperspective triangle, every w > 0, clipped at the viewport's top-left corner: "
      "the vertex the y <= w plane makes lies on an edge whose ends both lie on NDC x = -1 (to a binary32 ulp), "
      "so its colour must come from its position along that edge, not from their x", "vertexpostproc.adoc "
      "§Clipping Shader Outputs; primsrast.adoc §Basic Polygon Rasterization",
      {"lavapipe": "known failure: lavapipe-noperspective-clipped-out-of-hull"})

# The 32-/64-bit edge switch: lavapipe rasterizes a triangle whose bounding box is at most 128
# px with 32-bit edge functions and larger ones with 64-bit (docs/lavapipe-numerics.md §2).
for tag, size in (("127", F(127)), ("128-minus", F(128) - Q), ("128", F(128)),
                  ("128-plus", F(128) + Q), ("129", F(129))):
    s = scene(f"bbox-{tag}", 136, 136)
    s["viewport"] = {"x": 0, "y": 0, "width": 256, "height": 256}  # exact clip coordinates
    o = F(3.5)
    # a right triangle and its partner on the diagonal, legs of `size` px from a pixel centre:
    # the diagonal runs through pixel centres when size is an integer
    p0, p1, p2, p3 = (o, o), (o + size, o), (o, o + size), (o + size, o + size)
    tri_draw(s, [p0, p2, p1], colors=(1, 0, 0, 1))
    tri_draw(s, [p1, p2, p3], colors=(0, 0, 1, 1))
    write("bbox-32-64-switch", s, f"two triangles with bounding boxes {float(size):g} px a side, sharing a "
          "diagonal (through pixel centres for whole sizes): either side of lavapipe's 128 px switch from "
          "32- to 64-bit edge arithmetic", POLY + "; docs/lavapipe-numerics.md §2",
          expect_coverage(s, once=[4, 4, 3 + int(size), 3 + int(size)]))

# ================================================================ pixel centres

s = scene("centres-vertices-on-centres", 32, 32)
pts = [(2.5, 2.5), (29.5, 2.5), (2.5, 29.5), (29.5, 2.5), (29.5, 29.5), (2.5, 29.5)]
tri_draw(s, pts, colors=[(1, 0, 0, 1)] * 3 + [(0, 1, 0, 1)] * 3)
write("pixel-centres", s, "a square of two triangles, every vertex on a pixel centre: the border samples "
      "lie on the edges, the top-left rule takes exactly the top and left ones", POLY,
      catches(expect_coverage(s, once=[3, 3, 29, 29]), reference=["ties-both", "fill-bottom-right"]))

s = scene("centres-mesh", 32, 32)
pos, idx, N = [], [], 7
for j in range(N + 1):
    for i in range(N + 1):
        pos.append((F(1.5) + 4 * i, F(1.5) + 4 * j))
for j in range(N):
    for i in range(N):
        a = j * (N + 1) + i
        if (i + j) % 2:
            idx += [a, a + N + 1, a + 1, a + 1, a + N + 1, a + N + 2]
        else:
            idx += [a, a + N + 2, a + 1, a, a + N + 1, a + N + 2]
cols = [((i * 37) % 255 / 255, (i * 91) % 255 / 255, 0.5, 1) for i in range(len(pos))]
tri_draw(s, pos, colors=cols, indices=idx)
write("pixel-centres", s, "a mesh of 98 triangles whose vertices and edges (axis-aligned and diagonal) run "
      "through pixel centres: every inner sample covered exactly once", POLY,
      expect_coverage(s, once=[2, 2, 29, 29]))

s = scene("centres-tiny-triangles", 16, 16)
pts = []
for j in range(4):
    for i in range(4):
        cx, cy = F(2.5) + 3 * i, F(2.5) + 3 * j
        k = i + 4 * j
        if k % 4 == 0:
            pts += [(cx, cy), (cx + Q, cy), (cx, cy + Q)]          # the centre is the top-left corner
        elif k % 4 == 1:
            pts += [(cx, cy), (cx, cy + Q), (cx - Q, cy)]          # ... the top-right corner
        elif k % 4 == 2:
            pts += [(cx, cy), (cx - Q, cy), (cx, cy - Q)]          # ... the bottom-right
        else:
            pts += [(cx, cy), (cx, cy - Q), (cx + Q, cy)]          # ... the bottom-left
tri_draw(s, pts, colors=(1, 1, 1, 1))
write("pixel-centres", s, "16 triangles of one subpixel^2 / 2 with a vertex on a pixel centre, in the four "
      "orientations: the top-left rule covers the centre only from the triangle to its bottom right", POLY,
      catches(expect_coverage(s), reference=["ties-both", "fill-bottom-right"]))

# ================================================================ subpixel rounding boundaries

s = scene("subpixel-ties-left-edge", 32, 8)
# the lavapipe measurements of docs/lavapipe-numerics.md §2: left edges at 10.5 + 1/1024, + 1/512
# (a tie: round half to even keeps 10.5) and + 3/512 (a tie: rounds up to 10.5 + 2/256)
for row, off in enumerate((F(1, 1024), F(1, 512), F(3, 512), F(-1, 512), F(5, 512))):
    x0, y0 = F(10.5) + off, F(row)
    tri_draw(s, [(x0, y0), (x0, y0 + 1), (x0 + 8, y0)], colors=(1, 1, 1, 1))
    tri_draw(s, [(x0 + 8, y0), (x0, y0 + 1), (x0 + 8, y0 + 1)], colors=(1, 1, 1, 1))
write("subpixel-boundaries", s, "left edges 1/1024, 1/512, 3/512, -1/512 and 5/512 px right of a pixel "
      "centre column: ties of the 1/256 grid round half to even (reference), either way (spec)",
      SNAP, expect_coverage(s))

s = scene("subpixel-ties-vertices", 32, 32)
pts = []
for k in range(6):
    bx, by = F(1.5) + 4 * k, F(1.5) + 3 * k
    h = F(1, 512)
    pts += [(bx + h, by + h), (bx + h, by + 12 + h), (bx + 8 + h * 3, by + h * 5)]
tri_draw(s, pts, colors=(0.5, 1, 0.5, 1))
write("subpixel-boundaries", s, "six triangles every vertex coordinate of which is an odd multiple of 1/512 "
      "px (exactly between two grid points) near pixel centres: every snap is a tie", SNAP, expect_coverage(s))

s = scene("subpixel-ties-next-float", 32, 16)
for k, sgn in enumerate((1, -1)):
    x = F(10.5) + F(1, 512)
    xf = x + sgn * F(2) ** -19  # 2^-19 px: four binary32 ulps of the clip coordinate, off the tie
    y0 = F(1.5) + 7 * k
    tri_draw(s, [(xf, y0), (xf, y0 + 5), (xf + 12, y0)], colors=(1, 0.5, 0.5, 1))
write("subpixel-boundaries", s, "left edges 2^-19 px either side of a half-subpixel tie: decided, "
      "not a tie, whatever a device's rounding of ties (truncation takes the one above the tie down)", SNAP,
      catches(expect_coverage(s), reference=["snap-truncate"]))

# ================================================================ fans of 1000 triangles

def fan_points(cx, cy, r, n, phase=0.0):
    return [(cx + r * math.cos(2 * math.pi * k / n + phase), cy + r * math.sin(2 * math.pi * k / n + phase))
            for k in range(n)]


def grid(p):
    """A point rounded to the 1/256 grid (so that it is exact in binary32 and in the model)."""
    return (F(round(p[0] * SUBPX), SUBPX), F(round(p[1] * SUBPX), SUBPX))


s = scene("fan-1000-centre-on-pixel", 64, 64)
c = (F(32.5), F(32.5))
rim = [grid(p) for p in fan_points(32.5, 32.5, 28, 1000)]
tri_draw(s, [c] + rim + [rim[0]], topology="triangle_fan",
         colors=[(1, 1, 1, 1)] + [((k % 7) / 6, (k % 11) / 10, (k % 13) / 12, 1) for k in range(1001)])
write("fan", s, "a triangle fan of 1000 triangles around a pixel centre (radius 28 px, rim on the subpixel "
      "grid): every sample inside covered exactly once, the centre sample too", POLY,
      expect_coverage(s, once=[14, 14, 52, 52]))

s = scene("fan-1000-list-centre-on-tie", 64, 64)
c = (F(32.5) + F(1, 512), F(31.5) - F(1, 512))
rim = [grid(p) for p in fan_points(32.5, 31.5, 30, 1000, 0.001)]
pts, cols = [], []
for k in range(1000):
    a, b = rim[k], rim[(k + 1) % 1000]
    pts += [c, a, b] if k % 2 else [c, b, a]  # alternating winding: both facings, no culling
    cols += [((k % 5) / 4, 0.5, (k % 3) / 2, 1)] * 3
tri_draw(s, pts, colors=cols)
write("fan", s, "1000 separate triangles around a point half a subpixel off the grid on both axes (a tie), "
      "alternating winding: exactly once inside, whichever way the shared centre snaps", POLY,
      expect_coverage(s, once=[12, 11, 53, 52]))

# The same, drawn additively (one / one): a sample two triangles covered would be twice as
# bright and one none covered black, so the image itself shows every sample exactly once.
ADD = {"blend": {"color": {"src": "one", "dst": "one"}}}
s = scene("fan-1000-additive", 64, 64)
c = (F(32.5), F(32.5))
rim = [grid(p) for p in fan_points(32.5, 32.5, 28, 1000, 0.0005)]
pts = []
for k in range(1000):
    a, b = rim[k], rim[(k + 1) % 1000]
    pts += [c, a, b] if k % 2 else [c, b, a]
tri_draw(s, pts, colors=(0.25, 0.25, 0.25, 1), state=ADD)
write("fan", s, "1000 separate triangles around a pixel centre, both windings, blended additively (one, one) "
      "with colour 0.25: every sample inside is 0.25 exactly once (0.5 if covered twice, 0 if missed)",
      POLY + "; framebuffer.adoc §Blending",
      catches(expect_coverage(s, once=[14, 14, 52, 52]), spec=["ties-both"], reference=["ties-both"]))

s = scene("centres-mesh-additive", 32, 32)
pos, idx, N = [], [], 7
for j in range(N + 1):
    for i in range(N + 1):
        pos.append((F(1.5) + 4 * i, F(1.5) + 4 * j))
for j in range(N):
    for i in range(N):
        a = j * (N + 1) + i
        idx += ([a, a + N + 1, a + 1, a + 1, a + N + 1, a + N + 2] if (i + j) % 2 else
                [a, a + N + 2, a + 1, a, a + N + 1, a + N + 2])
tri_draw(s, pos, colors=(0.25, 0.25, 0.25, 1), indices=idx, state=ADD)
s["draws"][0]["topology"] = "triangle_list"
write("pixel-centres", s, "the mesh of centres-mesh blended additively (one, one) with colour 0.25: a sample on "
      "a shared edge or vertex covered twice would show 0.5, one missed 0", POLY + "; framebuffer.adoc §Blending",
      catches(expect_coverage(s, once=[2, 2, 29, 29]), spec=["ties-both"], reference=["ties-both"]))

s = scene("fan-1000-tiny", 16, 16)
c = (F(8.5), F(8.5))
rim = [grid(p) for p in fan_points(8.5, 8.5, 1.75, 1000)]
tri_draw(s, [c] + rim + [rim[0]], topology="triangle_fan", colors=(1, 1, 1, 1))
write("fan", s, "a fan of 1000 triangles of radius 1.75 px around a pixel centre (most of them a few "
      "subpixels wide at the rim, 2 to 5 subpixels apart): the centre and its neighbours exactly once", POLY,
      expect_coverage(s, once=[7, 7, 10, 10]))

# ================================================================ near-collinear (area < 2^-16 px^2)

s = scene("collinear-lattice-area", 32, 16)
pts = []
for k in range(4):
    A = (F(2.5) + 7 * k, F(3.5) + 2 * (k % 2))
    d = ((1283, 768), (768, 1283), (1283, -768), (1027, 513))[k]  # gcd 1: least area 1/2
    B = (A[0] + F(d[0], SUBPX), A[1] + F(d[1], SUBPX))
    C = lattice_apex(A, d, 0.4 + 0.1 * k, 1 if k % 2 else -1)
    pts += [A, B, C]
    assert tri_area(A, B, C) == F(1, 2 * SUBPX * SUBPX) < F(1, 2 ** 16)
tri_draw(s, pts, colors=(1, 1, 1, 1))
write("near-collinear", s, "four slivers on the subpixel grid with a vertex on a pixel centre and area "
      "2^-17 px^2 (1/2 subpixel^2, the least a grid triangle has)", POLY, expect_coverage(s))

s = scene("collinear-off-grid", 32, 32)
pts = []
for k in range(5):
    a = (1.3 + 5 * k, 2.7)
    b = (30.1 - 2 * k, 29.6)
    t = 0.2 + 0.15 * k
    c = (a[0] + t * (b[0] - a[0]) + 1e-7 * (k + 1), a[1] + t * (b[1] - a[1]))
    assert tri_area(a, b, c) < F(1, 2 ** 16)
    pts += [a, b, c]
d = tri_draw(s, pts, exact=False, colors=(1, 1, 0, 1))
view = View(s)
win = [view.window(F(p[0]), F(p[1])) for p in d["vertices"]["position"]]
areas = [tri_area(*win[k:k + 3]) for k in range(0, len(win), 3)]
assert max(areas) < F(1, 2 ** 16)
write("near-collinear", s, f"five off-grid triangles of area {float(min(areas)):.1e} to {float(max(areas)):.1e} px^2 "
      "as stored (below 2^-16 px^2; the apex 1e-7 px off the line before binary32 rounding): each snaps to no "
      "area or to a sliver of the grid", SNAP)

s = scene("collinear-exact-zero-area", 16, 16)
tri_draw(s, [(F(1.5), F(1.5)), (F(14.5), F(1.5)), (F(1.5), F(14.5)),
             (F(14.5), F(1.5)), (F(14.5), F(14.5)), (F(1.5), F(14.5)),
             (F(2.5), F(2.5)), (F(8.5), F(8.5)), (F(14.5), F(14.5))],
         colors=[(1, 0, 0, 1)] * 3 + [(0, 1, 0, 1)] * 3 + [(1, 1, 1, 1)] * 3)
write("near-collinear", s, "a triangle list of three whose last triangle has three collinear vertices through "
      "pixel centres (zero area): it covers nothing, and the other two are drawn", POLY + "; drawing.adoc "
      "§Triangle Lists", expect_coverage(s, once=[2, 2, 14, 14]))

# The same list with the last triangle's vertices on one row (y = 13.5, a row of pixel centres),
# on one column, and all at one point: lavapipe 22.3.6 then draws none of the list's triangles
# when the zero-area last triangle is horizontal or a point, and all of them when it is vertical
# or diagonal (docs/known-failures.md, lavapipe-degenerate-last-triangle).
for tag, last, lvp in (("horizontal", [(F(1.5), F(13.5)), (F(14.5), F(13.5)), (F(8.5), F(13.5))], True),
                       ("vertical", [(F(13.5), F(1.5)), (F(13.5), F(14.5)), (F(13.5), F(8.5))], False),
                       ("point", [(F(8.5), F(13.5))] * 3, True)):
    s = scene(f"collinear-{tag}-last", 16, 16)
    tri_draw(s, [(F(1.5), F(1.5)), (F(14.5), F(1.5)), (F(1.5), F(14.5)),
                 (F(14.5), F(1.5)), (F(14.5), F(14.5)), (F(1.5), F(14.5))] + last,
             colors=[(1, 0, 0, 1)] * 3 + [(0, 1, 0, 1)] * 3 + [(1, 1, 1, 1)] * 3)
    what = {"horizontal": "on one row of pixel centres", "vertical": "on one column of pixel centres",
            "point": "at one pixel centre"}[tag]
    e = expect_coverage(s, once=[2, 2, 14, 14])
    if lvp:
        e["lavapipe"] = "known failure: lavapipe-degenerate-last-triangle"
    write("near-collinear", s, f"a triangle list of three whose last triangle has its three vertices {what} "
          "(zero area): it covers nothing, and the other two are drawn", POLY + "; drawing.adoc §Triangle Lists",
          e)

s = scene("collinear-sliver-last", 16, 16)
tri_draw(s, [(F(1.5), F(1.5)), (F(14.5), F(1.5)), (F(1.5), F(14.5)),
             (F(2.5), F(2.5)), (F(8.5), F(8.5)), (F(14.5), F(14.5) + Q)],
         colors=(1, 1, 1, 1))
write("near-collinear", s, "a triangle list whose last triangle is a sliver one subpixel off collinear (area "
      "3/256 px^2, 1.4e-3 px high) along a diagonal of pixel centres: the first triangle and the sliver's "
      "samples are drawn", POLY,
      expect_coverage(s))

# ================================================================ w near 0, near plane


s = scene("w-tiny-positive", 32, 32, depth="d24")
clip_draw(s, [[-0.8, -0.8, 0.5, 1], [0.8, -0.6, 0.5, 1], [1e-7, 2e-7, 5e-8, 1e-7]],
          [(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1)], {"depth": DEPTH_LESS})
write("w-near-zero", s, "a triangle with a vertex at w = 1e-7 whose x, y, z are as small (NDC (1, 2, 0.5): "
      "on the right border, half a viewport below): its clip coordinates 10^7 times smaller than the others', "
      "cut by y <= w", "vertexpostproc.adoc "
      "§Primitive Clipping; vertexpostproc.adoc §Clipping Shader Outputs")

s = scene("w-zero", 32, 32, depth="d24")
clip_draw(s, [[-0.8, -0.8, 0.5, 1], [0.8, -0.6, 0.5, 1], [0.3, 0.9, 0.0, 0.0]],
          [(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1)], {"depth": DEPTH_LESS})
write("w-near-zero", s, "a triangle with a vertex at w = 0 exactly (a point at infinity): the part with "
      "w > 0 is drawn, no division by zero", "vertexpostproc.adoc §Primitive Clipping")

s = scene("w-tiny-negative", 32, 32, depth="d24")
clip_draw(s, [[-0.8, -0.8, 0.5, 1], [0.8, -0.6, 0.5, 1], [1e-7, 2e-7, -5e-8, -1e-7]],
          [(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1)], {"depth": DEPTH_LESS})
write("w-near-zero", s, "a triangle with a vertex at w = -1e-7, just behind the eye: clipped at w > 0 "
      "and the near plane", "vertexpostproc.adoc §Primitive Clipping")

s = scene("w-all-tiny", 32, 32)
clip_draw(s, [[-1e-3, -1e-3, 1e-11, 1e-10], [1e-3, -1e-3, 1e-11, 1e-10], [0, 1e-3, 1e-11, 1e-10]],
          [(1, 1, 1, 1)] * 3)
write("w-near-zero", s, "a triangle every vertex of which has w = 1e-10 against x, y of 1e-3 (normalized "
      "device coordinates near 10^7, around the viewport): binary32 clipping may put it anywhere, so any "
      "coverage is admitted; the oracle must not hang or crash",
      "vertexpostproc.adoc §Primitive Clipping; fundamentals.adoc §Floating-Point Computation",
      {"wild": True})

s = scene("near-plane-just-outside", 32, 32, depth="d32f")
clip_draw(s, [[-0.9, -0.9, -1e-7, 1], [0.9, -0.9, -1e-7, 1], [0, 0.9, 0.5, 1],
              [-0.9, 0.9, 0.0, 1], [0.9, 0.9, 0.0, 1], [0, -0.9, 0.5, 1]],
          [(1, 0, 0, 1)] * 3 + [(0, 1, 0, 1)] * 3, {"depth": DEPTH_LESS})
write("w-near-zero", s, "a triangle with two vertices 1e-7 w outside the near plane (z = -1e-7 w: clipped, "
      "the cut 2e-7 of the way from them) and one with two vertices on it (z = 0: kept)", "vertexpostproc.adoc "
      "§Primitive Clipping (z_m <= z_c)")

s = scene("near-plane-crossing-steep", 32, 32, depth="d24")
v = View(s)
clip_draw(s, [v.clip(F(2.5), F(20.5), F(1, 2)), v.clip(F(29.5), F(20.5), F(1, 2)), v.clip(16, 2, -1e6, exact=False)],
          [(1, 1, 0, 1), (0, 1, 1, 1), (1, 0, 1, 1)], {"depth": DEPTH_LESS})
s["draws"].append({"topology": "triangle_list",
                   "vertices": {"position": [v.clip(F(2.5), F(20.5), F(1, 2)), v.clip(16, 30, F(1, 2)),
                                             v.clip(F(29.5), F(20.5), F(1, 2))],
                                "color": [[0.5, 0.5, 0.5, 1]] * 3}, "state": {"depth": DEPTH_LESS}})
write("w-near-zero", s, "a triangle crossing the near plane with z from -1e6 w to w / 2: what is left is a "
      "sliver 5e-7 of its height along its edge through a row of pixel centres, shared with a second "
      "triangle below; clipped vertices that snap onto the kept edge's grid points", "vertexpostproc.adoc "
      "§Primitive Clipping; primsrast.adoc §Basic Polygon Rasterization")

# ================================================================ coplanar z-fighting per depth format

for fmtname in ("d16", "d24", "d32f"):
    for cmp in ("less", "less_or_equal"):
        s = scene(f"zfight-{fmtname}-{cmp.replace('_', '-')}", 32, 32, depth=fmtname)
        quad = [(F(0), F(0)), (F(32), F(0)), (F(32), F(32)), (F(0), F(32))]
        zs = [F(1, 8), F(5, 8), F(7, 8), F(3, 8)]
        v = View(s)

        def q(ids, col):
            return {"topology": "triangle_list",
                    "vertices": {"position": [v.clip(quad[i][0], quad[i][1], zs[i]) for i in ids],
                                 "color": [col] * len(ids)},
                    "state": {"depth": {"test": True, "write": True, "compare": cmp}}}
        s["draws"].append(q([0, 3, 1, 1, 3, 2], [1, 0, 0, 1]))  # split along one diagonal
        s["draws"].append(q([0, 2, 1, 0, 3, 2], [0, 1, 0, 1]))  # the other diagonal: the same plane
        write("z-fighting", s, f"two coplanar quads on a slanted plane ({fmtname}, {cmp}), triangulated along "
              "different diagonals so their depths round differently: either may win where they tie",
              "fragops.adoc §Depth Test; docs/tolerances.md (depth interpolation)")

# ================================================================ near/far 1e-4 / 1e6

for fmtname in ("d16", "d24", "d32f"):
    s = scene(f"nearfar-1e-4-1e6-{fmtname}", 32, 32, depth=fmtname)
    s["camera"] = {"view": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0]},
                   "projection": {"perspective": {"fovy_deg": 60, "aspect": 1, "near": 1e-4, "far": 1e6}}}
    for zc, col, size in ((-10.0, (1, 0, 0, 1), 8.0), (-10.01, (0, 1, 0, 1), 6.0), (-1e5, (0, 0, 1, 1), 1e5),
                          (-1e3, (1, 0, 1, 1), 2e3), (-2e-4, (1, 1, 0, 1), 5e-5)):
        s["draws"].append({"topology": "triangle_list", "space": "object",
                           "vertices": {"position": [[-size, -size, zc], [size, -size, zc], [0, size, zc]],
                                        "color": [list(col)] * 3},
                           "state": {"depth": DEPTH_LESS}})
    write("near-far-range", s, f"a perspective camera with near 1e-4 and far 1e6 ({fmtname}): triangles at "
          "distances 2e-4, 10, 10.01 (0.1% behind: z_f differs by about 1e-9, under one d24 step), 1e3 (z_f 1 - 1e-7: "
          "two binary32 steps below the clear depth 1) and 1e5 (z_f rounds to 1 in binary32: never less)",
          "fragops.adoc §Depth Test; vertexpostproc.adoc §Coordinate Transformations")

# ================================================================ texture coordinates

TEX4 = {"width": 4, "height": 4, "generate": {"checker": {"size": 1, "a": [1, 1, 1, 1], "b": [0, 0, 0, 1]}}}
IDS = {"width": 8, "height": 8, "generate": {"texel_ids": {}}}


def textured(s, x0, y0, x1, y1, uv0, uv1, smp, tex="t"):
    v = View(s)
    pts = [(x0, y0), (x0, y1), (x1, y1), (x0, y0), (x1, y1), (x1, y0)]
    uvs = [(uv0[0], uv0[1]), (uv0[0], uv1[1]), (uv1[0], uv1[1]), (uv0[0], uv0[1]), (uv1[0], uv1[1]),
           (uv1[0], uv0[1])]
    s["draws"].append({"topology": "triangle_list",
                       "vertices": {"position": [v.clip(x, y) for x, y in pts], "uv": [list(u) for u in uvs]},
                       "texture": {"texture": tex, "sampler": smp, "function": "replace"}})


for mode in ("repeat", "mirrored_repeat", "clamp_to_edge"):
    s = scene(f"texcoord-1e6-{mode.replace('_', '-')}", 16, 16)
    s["textures"] = {"t": TEX4}
    s["samplers"] = {"n": {"address": mode, "mag": "nearest", "min": "nearest"},
                     "l": {"address": mode, "mag": "linear", "min": "linear"}}
    textured(s, 0, 0, 16, 8, (1e6, 1e6), (1e6 + 2, 1e6 + 1), "n")
    textured(s, 0, 8, 16, 16, (-1e6 - 2, -1e6), (-1e6, -1e6 + 1), "l")
    write("texcoord-range", s, f"texture coordinates at +1e6 (nearest) and -1e6 (linear), {mode}: a binary32 "
          "s there has an ulp of 1/16, a quarter texel of the 4-texel checker", "textures.adoc §Wrapping "
          "Operation; textures.adoc §Texel Selection; docs/tolerances.md (u = s * size)")

s = scene("texcoord-1e6-mipmapped", 16, 16)
s["textures"] = {"t": {"width": 64, "height": 64, "mipmaps": "generate",
                       "generate": {"checker": {"size": 2, "a": [1, 0.5, 0, 1], "b": [0, 0.25, 1, 1]}}}}
s["samplers"] = {"tri": {"address": "repeat", "mag": "linear", "min": "linear", "mip": "linear"}}
textured(s, 0, 0, 16, 16, (1e6, -1e6), (1e6 + 4, -1e6 + 4), "tri")
write("texcoord-range", s, "trilinear filtering of a mipmapped 64-texel checker at s, t near +-1e6 (a binary32 "
      "ulp of 1/16 there, 4 texels; the derivatives 16 texels a pixel, lambda about 4): the level of detail "
      "from differences of large coordinates", "textures.adoc §Scale Factor Operation; textures.adoc §LOD Operation; shaders.adoc "
      "§Derivative Operations")

s = scene("texcoord-on-texel-boundaries", 16, 16)
s["textures"] = {"t": IDS}
s["samplers"] = {"n": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
# 16 pixels over 2 repeats of 8 texels, shifted half a pixel: pixel k's centre at s = k / 8
textured(s, 0, 0, 16, 16, (-1 / 16, -1 / 16), (2 - 1 / 16, 2 - 1 / 16), "n")
write("texcoord-boundaries", s, "nearest sampling of texel-id texels where every pixel centre falls "
      "exactly on a texel boundary (u an integer): either neighbour may be fetched", "textures.adoc §Texel "
      "Selection (floor); docs/tolerances.md (nearest texel)")

for mode in ("mirrored_repeat", "mirror_clamp_to_edge"):
    s = scene(f"texcoord-mirror-boundaries-{mode.replace('_', '-')}", 16, 16)
    s["textures"] = {"t": IDS}
    s["samplers"] = {"n": {"address": mode, "mag": "nearest", "min": "nearest"},
                     "l": {"address": mode, "mag": "linear", "min": "linear"}}
    # s = -1 .. 3 across 16 pixels: centres at s = -1 + (k + 1/2) / 4; with the half-pixel shift
    # below the centres of pixels 0, 4, 8, 12 land on s = -1, 0, 1, 2 (the mirror planes)
    textured(s, 0, 0, 16, 8, (-1 - 1 / 8, 0.25), (3 - 1 / 8, 0.75), "n")
    textured(s, 0, 8, 16, 16, (-1 - 1 / 8, 0.25), (3 - 1 / 8, 0.75), "l")
    write("texcoord-boundaries", s, f"{mode} with pixel centres exactly on the mirror planes s = -1, 0, 1, 2 "
          "(nearest and linear)", "textures.adoc §Wrapping Operation (mirrored repeat, mirror clamp to edge)")

# ================================================================ lighting extremes

def lit_quad(s, shading, normals, material, world=None, lights=None):
    v = View(s)
    W, H = s["framebuffer"]["width"], s["framebuffer"]["height"]
    pts = [(0, 0), (0, H), (W, H), (0, 0), (W, H), (W, 0)]
    wp = world or [(-1, 1, 0), (-1, -1, 0), (1, -1, 0), (-1, 1, 0), (1, -1, 0), (1, 1, 0)]
    d = {"topology": "triangle_list",
         "vertices": {"position": [v.clip(x, y) for x, y in pts], "normal": [list(n) for n in normals],
                      "world_position": [list(p) for p in wp]},
         "shading": {"model": shading, "reflection": "phong", "material": "m"}}
    s["draws"].append(d)
    s.setdefault("materials", {})["m"] = material
    if lights is not None:
        s["lights"] = lights


N6 = [(0, 0, 1)] * 6
for model in ("gouraud", "phong"):
    s = scene(f"light-shininess-1e4-{model}", 32, 32)
    lit_quad(s, model, [(0.02, 0.01, 1), (-0.01, 0.02, 1), (0.01, -0.02, 1), (0.02, 0.01, 1), (0.01, -0.02, 1),
                        (-0.02, -0.01, 1)],
             {"ambient": [0, 0, 0], "diffuse": [0.2, 0.2, 0.2], "specular": [1, 1, 1], "shininess": 10000},
             lights=[{"type": "directional", "direction": [0, 0, -1]}])
    write("lighting-extremes", s, f"Phong specular with shininess 10^4 ({model}): (R.V)^n falls from 1 to 0 "
          "within a few 10^-4 of R.V = 1", "spirvenv.adoc §Precision and Operation of SPIR-V Instructions "
          "(pow); docs/scene-format.md §lights")

s = scene("light-grazing", 32, 32)
lit_quad(s, "phong", N6, {"ambient": [0, 0, 0], "diffuse": [1, 1, 1], "specular": [1, 1, 1], "shininess": 8},
         lights=[{"type": "directional", "direction": [1, 0, -1e-6]},
                 {"type": "directional", "direction": [0, -1, 1e-6], "color": [0, 1, 0]}])
write("lighting-extremes", s, "directional lights at grazing incidence: N.L = +1e-6 (lit, barely) and "
      "-1e-6 (unlit, no specular)", "docs/scene-format.md §lights (specular only where N.L > 0)")

s = scene("light-zero-normals", 32, 32)
lit_quad(s, "gouraud", [(0, 0, 0), (0, 0, 1), (0, 0, 0), (0, 0, 0), (0, 0, 0), (0, 1, 0)],
         {"ambient": [0.2, 0.2, 0.2], "diffuse": [1, 1, 1]},
         lights=[{"type": "ambient", "color": [1, 1, 1]}, {"type": "directional", "direction": [0, 0, -1]}])
write("lighting-extremes", s, "Gouraud shading with zero normals at most vertices: normalize(0) has no "
      "value, so those vertices' lit colours are undefined; a defined verdict, no crash", "spirvenv.adoc "
      "§Precision and Operation of SPIR-V Instructions (normalize inherited: NaN possible)")

for model in ("gouraud", "phong"):
    s = scene(f"light-unnormalised-normals-{model}", 32, 32)
    lit_quad(s, model, [(0, 0, 1000), (0, 0, 1e-3), (0, 700, 700), (0, 0, 1000), (0, 700, 700), (1e-3, 0, 1e-3)],
             {"ambient": [0, 0, 0], "diffuse": [1, 1, 1], "specular": [0.5, 0.5, 0.5], "shininess": 4},
             lights=[{"type": "directional", "direction": [0, -0.5, -1]}])
    write("lighting-extremes", s, f"normals of length 1e-3 to 1000 ({model}): lit as normalised",
          "docs/scene-format.md §lights; spirvenv.adoc §Precision and Operation of SPIR-V Instructions")

s = scene("light-point-on-surface", 32, 32)
lit_quad(s, "phong", [(0.3, -0.2, 1), (-0.3, -0.3, 1), (0.2, 0.4, 1), (0.3, -0.2, 1), (0.2, 0.4, 1), (-0.4, 0.1, 1)], {"ambient": [0, 0, 0], "diffuse": [1, 1, 1], "specular": [1, 1, 1], "shininess": 16},
         lights=[{"type": "point", "position": [0.03125, 0.03125, 0], "attenuation": [0, 0, 1]},
                 {"type": "point", "position": [-0.5, 0.5, 0], "color": [0, 1, 0]}])
write("lighting-extremes", s, "point lights lying in the lit plane itself, one exactly at pixel (16, 15)'s "
      "world position (L = normalize(0) there), normals tilted so that N.L is not 0 elsewhere; 1/d^2 capped "
      "at 1", "docs/scene-format.md §lights (f_att = min(1, ...))")

# ================================================================ alpha 0, 1, denormal

DENORMAL = 1e-40  # binary32 subnormal (2^-126 = 1.18e-38 is the least normal)
assert 0 < f32(DENORMAL) < 2 ** -126
for color_fmt in ("rgba8", "rgba32f"):
    s = scene(f"alpha-0-1-denormal-{color_fmt}", 32, 16, color=color_fmt, clear=(0.25, 0.5, 0.75, 1))
    for k, a in enumerate((0.0, 1.0, DENORMAL)):
        tri_draw(s, [(8 * k, 0), (8 * k, 8), (8 * k + 8, 8), (8 * k, 0), (8 * k + 8, 8), (8 * k + 8, 0)],
                 colors=(1, 0, 0, a),
                 state={"blend": {"color": {"src": "src_alpha", "dst": "one_minus_src_alpha"}}})
        tri_draw(s, [(8 * k, 8), (8 * k, 16), (8 * k + 8, 16), (8 * k, 8), (8 * k + 8, 16), (8 * k + 8, 8)],
                 colors=(0, 1, 0, a), state={"alpha_test": {"compare": "greater", "reference": 0}})
    write("alpha-extremes", s, f"alpha 0, 1 and a binary32 subnormal (1e-40) blended over a colour and "
          f"alpha-tested against 0 ({color_fmt}): a device may flush the subnormal to 0",
          "fundamentals.adoc §Floating-Point Computation (denormals may be flushed); framebuffer.adoc §Blending")

s = scene("alpha-denormal-flat-rgba32f", 16, 16, color="rgba32f")
tri_draw(s, [(0, 0), (0, 8), (16, 8), (0, 0), (16, 8), (16, 0)],
         colors=[(DENORMAL, 1, 0, DENORMAL)] * 6, state={"interpolation": "flat"})
lit = tri_draw(s, [(0, 8), (0, 16), (16, 16), (0, 8), (16, 16), (16, 8)],
               colors=[(DENORMAL, 1, 0, DENORMAL)] * 6, state={"interpolation": "flat"})
lit["vertices"]["normal"] = [[0, 0, 1]] * 6
lit["shading"] = {"model": "flat", "material": "m"}
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [1, 1, 1], "alpha": 1}}
s["lights"] = [{"type": "ambient", "color": [1, 1, 1]}, {"type": "directional", "direction": [0, 0, -1]}]
write("alpha-extremes", s, "flat colours whose red and alpha are binary32 subnormals (1e-40) on an rgba32f "
      "target, no blending: passed through unlit (top) and flat-lit, the alpha the material's 1 times the "
      "vertex's (bottom). A shader may flush a subnormal input or result to 0 (lavapipe keeps the unlit "
      "ones and flushes the lit products), so 0 and 1e-40 both pass",
      "spirvenv.adoc §Precision and Operation of SPIR-V Instructions (denormals may be flushed to 0); "
      "docs/spec-rules.md §9")

# ================================================================ NaN / Inf attributes

s = scene("nonfinite-colour", 16, 16, color="rgba32f")
tri_draw(s, [(1, 1), (1, 15), (15, 15)], colors=[("nan", 0, 0, 1), (0, "inf", 0, 1), (0, 0, 1, "-inf")])
tri_draw(s, [(1, 1), (15, 15), (15, 1)], colors=(0, 1, 0, 1))
write("nonfinite", s, "NaN, +Inf and -Inf vertex colours on an rgba32f target beside a finite triangle: "
      "any value where they reach, the finite triangle bounded as any other", "fundamentals.adoc §General Requirements "
      "(unspecified, not a crash); docs/spec-rules.md §0")

s = scene("nonfinite-position", 16, 16)
clip_draw(s, [[-0.9, -0.9, 0.5, 1], [0.9, -0.9, 0.5, 1], ["nan", 0.9, 0.5, 1],
              [-0.9, 0.9, 0.5, 1], [0.9, 0.9, 0.5, 1], ["inf", "-inf", 0.5, 1],
              [-0.5, -0.5, 0.5, "inf"], [0.5, 0.5, 0.5, 1], [0.5, -0.5, 0.5, 1]],
          [(1, 0, 0, 1)] * 3 + [(0, 1, 0, 1)] * 3 + [(0, 0, 1, 1)] * 3)
write("nonfinite", s, "triangles with a NaN x, an infinite x and y, and an infinite w: undefined primitives "
      "(any coverage), no crash, no hang, a verdict", "docs/spec-rules.md §0 (NaN/Inf positions: undefined)",
      {"wild": True})

s = scene("nonfinite-uv-normal", 16, 16)
s["textures"] = {"t": TEX4}
s["samplers"] = {"n": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
v = View(s)
s["draws"].append({"topology": "triangle_list",
                   "vertices": {"position": [v.clip(0, 0), v.clip(0, 8), v.clip(16, 8)],
                                "uv": [["nan", 0], [0, "inf"], [1, 1]]},
                   "texture": {"texture": "t", "sampler": "n", "function": "replace"}})
s["materials"] = {"m": {"diffuse": [1, 1, 1]}}
s["lights"] = [{"type": "directional", "direction": [0, 0, -1]}]
s["draws"].append({"topology": "triangle_list",
                   "vertices": {"position": [v.clip(0, 8), v.clip(0, 16), v.clip(16, 16)],
                                "normal": [["nan", 0, 1], [0, "inf", 1], [0, 0, 1]]},
                   "shading": {"model": "phong", "material": "m"}})
write("nonfinite", s, "NaN and Inf texture coordinates and normals: the texel and the lit colour are "
      "undefined where they reach; a defined verdict", "docs/spec-rules.md §0; fundamentals.adoc §General "
      "Requirements")

# ---------------------------------------------------------------- manifest

with open(os.path.join(OUT, "manifest.json"), "w", encoding="utf-8") as f:
    json.dump({"about": ABOUT, "scenes": dict(sorted(MANIFEST.items()))}, f, indent=1)
    f.write("\n")
fams = {}
for e in MANIFEST.values():
    fams[e["family"]] = fams.get(e["family"], 0) + 1
print(f"{len(MANIFEST)} scenes in {OUT}: " + ", ".join(f"{k} {v}" for k, v in fams.items()))
