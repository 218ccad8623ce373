#!/usr/bin/env python3
"""Random variations of the hard cases (goldens/hard, docs/gate.md "The hard cases"): N scenes
from SEED into OUT_DIR, each one family's kind of case with random parameters (needles, fans of
up to 1000 triangles drawn additively, grid slivers, triangles reaching outside the view volume,
w near 0, lit triangles with extreme normals, shininess and lights, textures at +-1e6), vertex
coordinates on or next to the subpixel grid's ties, colours with 0, 1 and subnormal alphas, the
framebuffer's formats and viewports up to 2^14 px wide. Deterministic for a seed. Gate them on a
target to look for what the corpus does not yet hold:

    python3 scripts/hard-variations.py 11 400 /tmp/v11
    build/release/cli/rasterproof gate --suite /tmp/v11 --target vulkan

Usage: hard-variations.py SEED N OUT_DIR"""
import json, random, math, struct, sys, os
def f32(v): return struct.unpack('<f', struct.pack('<f', v))[0]
seed=int(sys.argv[1]); N=int(sys.argv[2]); out=sys.argv[3]
os.makedirs(out, exist_ok=True)
R = random.Random(seed)
def tie(v):
    k = R.choice([0, 0.5, 0.25, 1/1024, -1/1024, 0.5+1/65536])
    return (math.floor(v*256) + k)/256
for case in range(N):
    W = R.choice([16, 32, 64, 128, 256]); H = R.choice([16, 32, 64])
    s = {"rasterproof":1,"name":"r","framebuffer":{"width":W,"height":H,"color":R.choice(["rgba8","rgba32f"]),"depth":R.choice(["none","d16","d24","d32f"])},"draws":[]}
    vp = None
    if R.random() < 0.3:
        vw = R.choice([4096, 8192, 16384]); vx = R.choice([-vw + W, 0, -vw//2])
        vp = {"x": vx, "y": 0, "width": vw, "height": H}; s["viewport"] = vp
    kind = R.choice(["needle","fan","sliver","tri","wnear","lit","tex"])
    pos=[]; col=[]
    def clip(x, y, z, w):
        vx0 = vp["x"] if vp else 0; vw = vp["width"] if vp else W
        xc = (x - vx0 - vw/2)/(vw/2); yc = (y - H/2)/(H/2)
        return [f32(xc*w), f32(yc*w), f32(z*w), f32(w)]
    def rc(): return [R.random(), R.random(), R.random(), R.choice([1, R.random(), 0, 1e-40])]
    st = {}
    if s["framebuffer"]["depth"] != "none": st["depth"] = {"test": True, "write": True, "compare": R.choice(["less","less_or_equal"])}
    if R.random()<0.3: st["interpolation"]=R.choice(["flat","perspective"])
    if R.random()<0.2: st["blend"]={"color":{"src":"src_alpha","dst":"one_minus_src_alpha"}}
    d = {"vertices":{},"state":st}
    if kind == "needle":
        for _ in range(R.randint(1,4)):
            a=(tie(R.uniform(0,W)), tie(R.uniform(0,H))); b=(tie(R.uniform(0,W)), tie(R.uniform(0,H)))
            t=R.random(); dd=R.choice([1e-6,1e-4,1/512,1/256])
            L=math.hypot(b[0]-a[0],b[1]-a[1]) or 1
            c=(a[0]+t*(b[0]-a[0]) - (b[1]-a[1])/L*dd, a[1]+t*(b[1]-a[1]) + (b[0]-a[0])/L*dd)
            for p in (a,b,c): pos.append(clip(p[0],p[1],R.random(),R.choice([1,1,2,0.5,3]))); col.append(rc())
    elif kind == "fan":
        cx, cy = tie(R.uniform(0,W)), tie(R.uniform(0,H)); r = R.uniform(0.5, min(W,H)/2); m = R.choice([7, 50, 300, 1000])
        rim=[(tie(cx+r*math.cos(2*math.pi*k/m+0.1)), tie(cy+r*math.sin(2*math.pi*k/m+0.1))) for k in range(m)]
        for k in range(m):
            a,b=rim[k],rim[(k+1)%m]
            tri=[(cx,cy),a,b] if R.random()<0.5 else [(cx,cy),b,a]
            for p in tri: pos.append(clip(p[0],p[1],0.5,1)); col.append([0.25,0.25,0.25,1])
        st.pop("blend", None); st.pop("depth", None); st["blend"]={"color":{"src":"one","dst":"one"}}
    elif kind == "sliver":
        for _ in range(R.randint(2,6)):
            a=(tie(R.uniform(0,W)), tie(R.uniform(0,H))); dv=(R.randint(-2000,2000), R.randint(-2000,2000))
            b=(a[0]+dv[0]/256, a[1]+dv[1]/256); t=R.random()
            c=(tie(a[0]+t*dv[0]/256), tie(a[1]+t*dv[1]/256))
            for p in (a,b,c): pos.append(clip(p[0],p[1],R.random(),1)); col.append(rc())
    elif kind in ("tri","lit","tex"):
        for _ in range(R.randint(1,4)):
            for _ in range(3): pos.append(clip(tie(R.uniform(-W,2*W)), tie(R.uniform(-H,2*H)), R.random(), R.choice([1,2,0.25]))); col.append(rc())
    else:
        for _ in range(R.randint(1,3)):
            for _ in range(3):
                w = R.choice([1, 1e-7, -1e-7, 0, 1e-3, 1]); pos.append([f32(R.uniform(-1,1)), f32(R.uniform(-1,1)), f32(R.uniform(-0.1,1)*abs(w) if w else 0.3), f32(w)]); col.append(rc())
    d["vertices"]["position"]=pos; d["vertices"]["color"]=col
    if kind == "lit":
        n=len(pos)
        d["vertices"]["normal"]=[[R.choice([0,1e-3,1,1000])*R.uniform(-1,1) for _ in range(2)]+[R.choice([0,1,1e-3,1000])] for _ in range(n)]
        d["vertices"]["world_position"]=[[R.uniform(-1,1),R.uniform(-1,1),R.choice([0,R.uniform(-1,1)])] for _ in range(n)]
        s["materials"]={"m":{"ambient":[0.1,0.1,0.1],"diffuse":[0.7,0.7,0.7],"specular":[1,1,1],"shininess":R.choice([1,100,1e4])}}
        s["lights"]=[R.choice([{"type":"directional","direction":[R.uniform(-1,1),R.uniform(-1,1),R.choice([-1,-1e-6,1e-6])]},
                               {"type":"point","position":[R.uniform(-1,1),R.uniform(-1,1),R.choice([0,0.01,1])],"attenuation":[0,0,1]}])]
        d["shading"]={"model":R.choice(["flat","gouraud","phong"]),"reflection":R.choice(["phong","blinn_phong"]),"material":"m"}
        if d["shading"]["model"]=="gouraud": st.pop("interpolation", None)
    if kind == "tex":
        n=len(pos)
        big=R.choice([0,1e6,-1e6,1e4])
        d["vertices"]["uv"]=[[big+R.choice([0,0.25,0.5,1,2,R.uniform(-3,3)]), big+R.choice([0,0.25,0.5,1,R.uniform(-3,3)])] for _ in range(n)]
        s["textures"]={"t":{"width":R.choice([1,4,8,64]),"height":R.choice([1,4,8]),"mipmaps":R.choice(["none","generate"]),"generate":R.choice([{"texel_ids":{}},{"checker":{"size":1}}])}}
        s["samplers"]={"s":{"address":R.choice(["repeat","mirrored_repeat","clamp_to_edge","clamp_to_border","mirror_clamp_to_edge"]),"mag":R.choice(["nearest","linear"]),"min":R.choice(["nearest","linear"]),"mip":R.choice(["none","nearest","linear"])}}
        d["texture"]={"texture":"t","sampler":"s","function":R.choice(["replace","modulate"])}
    s["draws"].append(d)
    json.dump(s, open(f"{out}/s{seed}-{case:04d}.json","w"))
