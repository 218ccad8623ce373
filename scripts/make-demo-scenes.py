#!/usr/bin/env python3
"""Writes the shading and texturing demo scenes into goldens/demos/ (the figures of the seeds:
lighting terms, shading models on a sphere, address modes, magnification, minification,
mipmapping, anisotropy). Run from the repository root; the output is committed."""
import json
import math
import os

OUT = os.path.join(os.path.dirname(__file__), "..", "goldens", "demos")


def sphere(stacks=12, slices=16, r=1.0):
    pos, nrm, uv, idx = [], [], [], []
    for i in range(stacks + 1):
        th = math.pi * i / stacks
        for j in range(slices + 1):
            ph = 2 * math.pi * j / slices
            n = [math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)]
            pos.append([round(r * c, 6) for c in n])
            nrm.append([round(c, 6) for c in n])
            uv.append([round(j / slices, 6), round(i / stacks, 6)])
    for i in range(stacks):
        for j in range(slices):
            a = i * (slices + 1) + j
            b = a + slices + 1
            idx += [a, a + 1, b, a + 1, b + 1, b]
    return pos, nrm, uv, idx


def base(name, size=96):
    return {
        "rasterproof": 1,
        "name": name,
        "framebuffer": {"width": size, "height": size, "depth": "d24",
                        "clear": {"color": [0.05, 0.05, 0.1, 1]}},
        "camera": {"view": {"eye": [0, 0, 3.2], "target": [0, 0, 0], "up": [0, 1, 0]},
                   "projection": {"perspective": {"fovy_deg": 45, "aspect": 1, "near": 0.5, "far": 20}}},
        "draws": [],
    }


def sphere_draw(model="phong", reflection="phong", material="m", texture=None):
    pos, nrm, uv, idx = sphere()
    d = {"topology": "triangle_list", "space": "object",
         "vertices": {"position": pos, "normal": nrm, "uv": uv}, "indices": idx,
         "state": {"cull": "back", "front_face": "ccw", "depth": {"test": True, "compare": "less"}},
         "shading": {"model": model, "reflection": reflection, "material": material}}
    if texture:
        d["texture"] = texture
    return d


def write(scene):
    path = os.path.join(OUT, scene["name"] + ".json")
    with open(path, "w") as f:
        json.dump(scene, f, separators=(",", ":"))
        f.write("\n")


WHITE = {"ambient": [1, 1, 1], "diffuse": [0.8, 0.8, 0.8], "specular": [0, 0, 0], "shininess": 1}


def lit(name, lights, material=WHITE, model="phong", reflection="phong"):
    s = base(name)
    s["lights"] = lights
    s["materials"] = {"m": material}
    s["draws"].append(sphere_draw(model, reflection))
    write(s)


AMB = {"type": "ambient", "color": [0.15, 0.15, 0.15]}
SUN = {"type": "directional", "direction": [-0.5, -0.6, -0.6], "color": [0.9, 0.9, 0.9]}

lit("shading-ambient-only", [AMB])
lit("shading-ambient-diffuse", [AMB, SUN])
for label, att in [("none", None), ("constant", [2, 0, 0]), ("linear", [0, 0.8, 0]),
                   ("quadratic", [0, 0, 0.5])]:
    light = {"type": "point", "position": [1.5, 1.2, 1.5], "color": [1, 1, 1]}
    if att:
        light["attenuation"] = att
    lit("shading-attenuation-" + label, [AMB, light])
lit("shading-coloured-lights", [
    {"type": "point", "position": [-2, 1, 1.5], "color": [1, 0.2, 0.2]},
    {"type": "point", "position": [2, 1, 1.5], "color": [0.2, 1, 0.2]},
    {"type": "point", "position": [0, -2, 1.5], "color": [0.2, 0.2, 1]}])
for n in (1, 8, 64):
    lit("shading-phong-n%d" % n, [AMB, SUN],
        {"ambient": [1, 1, 1], "diffuse": [0.5, 0.5, 0.7], "specular": [0.8, 0.8, 0.8], "shininess": n})
lit("shading-blinn-phong-n32", [AMB, SUN],
    {"ambient": [1, 1, 1], "diffuse": [0.5, 0.5, 0.7], "specular": [0.8, 0.8, 0.8], "shininess": 32},
    reflection="blinn_phong")
lit("shading-multiple-lights", [AMB, SUN,
    {"type": "point", "position": [-2, -1, 2], "color": [0.6, 0.4, 0.2], "attenuation": [1, 0, 0.1]}],
    {"ambient": [1, 1, 1], "diffuse": [0.7, 0.7, 0.7], "specular": [0.5, 0.5, 0.5], "shininess": 16})
lit("shading-spot", [AMB, {"type": "spot", "position": [0, 0, 3], "direction": [0, 0, -1],
                           "color": [1, 1, 0.8], "exponent": 8, "cutoff_deg": 20}])
for model in ("flat", "gouraud", "phong"):
    lit("shading-sphere-" + model, [AMB, SUN],
        {"ambient": [1, 1, 1], "diffuse": [0.6, 0.6, 0.8], "specular": [0.7, 0.7, 0.7], "shininess": 24},
        model=model)

# ---- texturing ----
CHECKER = {"width": 8, "height": 8, "generate": {"checker": {"size": 1, "a": [1, 1, 1, 1], "b": [0.1, 0.2, 0.6, 1]}}}


def quad_scene(name, texture, sampler, uv_max=1.0, uv_min=0.0, size=64):
    s = {"rasterproof": 1, "name": name,
         "framebuffer": {"width": size, "height": size},
         "textures": {"t": texture}, "samplers": {"s": sampler},
         "draws": [{"topology": "triangle_list", "space": "clip",
                    "vertices": {"position": [[-1, -1, 0.5, 1], [1, -1, 0.5, 1], [1, 1, 0.5, 1], [-1, 1, 0.5, 1]],
                                 "uv": [[uv_min, uv_min], [uv_max, uv_min], [uv_max, uv_max], [uv_min, uv_max]]},
                    "indices": [0, 1, 2, 0, 2, 3],
                    "texture": {"texture": "t", "sampler": "s", "function": "replace", "projector": "uv"}}]}
    write(s)


GRADIENT = {"width": 4, "height": 4, "generate": {"checker": {"size": 2, "a": [0.9, 0.5, 0.1, 1], "b": [0.1, 0.4, 0.9, 1]}}}
for mode in ("repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border", "mirror_clamp_to_edge"):
    tex = {"width": 4, "height": 4, "data": [[x / 3, y / 3, 0.5, 1] for y in range(4) for x in range(4)]}
    quad_scene("texture-address-" + mode, tex,
               {"address": mode, "border": [1, 0, 1, 1], "mag": "nearest", "min": "nearest"},
               uv_min=-1.0, uv_max=2.0)
quad_scene("texture-magnify-nearest", CHECKER, {"mag": "nearest", "min": "nearest"})
quad_scene("texture-magnify-linear", CHECKER, {"mag": "linear", "min": "linear"})


def ground(name, sampler, tex):
    s = {"rasterproof": 1, "name": name,
         "framebuffer": {"width": 128, "height": 96, "clear": {"color": [0.6, 0.7, 0.9, 1]}},
         "camera": {"view": {"eye": [0, 1, 0], "target": [0, 0.6, -4], "up": [0, 1, 0]},
                    "projection": {"perspective": {"fovy_deg": 60, "aspect": 1.3333334, "near": 0.1, "far": 100}}},
         "textures": {"t": tex}, "samplers": {"s": sampler},
         "draws": [{"topology": "triangle_list", "space": "object",
                    "vertices": {"position": [[-8, 0, 0], [8, 0, 0], [8, 0, -40], [-8, 0, -40]],
                                 "uv": [[0, 0], [8, 0], [8, 20], [0, 20]]},
                    "indices": [0, 2, 1, 0, 3, 2],
                    "texture": {"texture": "t", "sampler": "s", "function": "replace", "projector": "uv"}}]}
    write(s)


BIG = {"width": 64, "height": 64, "generate": {"checker": {"size": 8, "a": [1, 1, 1, 1], "b": [0.1, 0.1, 0.1, 1]}},
       "mipmaps": "generate"}
ground("texture-minify-no-mipmaps", {"address": "repeat", "mag": "linear", "min": "linear", "mip": "none"}, BIG)
ground("texture-minify-mipmaps-nearest", {"address": "repeat", "mag": "linear", "min": "linear", "mip": "nearest"}, BIG)
ground("texture-trilinear", {"address": "repeat", "mag": "linear", "min": "linear", "mip": "linear"}, BIG)
ground("texture-anisotropic", {"address": "repeat", "mag": "linear", "min": "linear", "mip": "linear", "anisotropy": 8}, BIG)

s = base("texture-spherical-projector")
s["lights"] = [AMB, SUN]
s["materials"] = {"m": {"ambient": [1, 1, 1], "diffuse": [1, 1, 1]}}
s["textures"] = {"t": {"width": 16, "height": 8, "generate": {"checker": {"size": 2, "a": [1, 1, 1, 1], "b": [0.8, 0.2, 0.1, 1]}}}}
s["samplers"] = {"s": {"address": "repeat", "mag": "nearest", "min": "nearest"}}
s["draws"].append(sphere_draw("gouraud", "lambert", texture={
    "texture": "t", "sampler": "s", "function": "modulate",
    "projector": {"type": "spherical", "input": "position", "axis": "y"}}))
write(s)
