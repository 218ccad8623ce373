#!/usr/bin/env python3
"""`rasterproof bench --quick`: the output folder and what its figures must show.

Runs the whole quick bench once and checks: every file is written and well formed (JSON, SVG as
XML with marks in it, the HTML page naming every section); each section's figures obey what the
measured technique guarantees (fixed point is watertight; a finer grid disagrees less with the
exact coverage; the filtered oracle equals the exact one; Phong beats Gouraud beats flat;
trilinear beats nearest; d24 resolves at least as fine a separation as d16, d32f as d24,
reversed d32f as d32f); and bad usage
exits 2. The Vulkan section may be skipped only with its reason (no Vulkan device).
Usage: bench_test.py RASTERPROOF SOURCE_DIR WORK_DIR [SECTION,...]
With sections named, only those run and are checked (the sanitizer build's shorter run).
"""
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

rp, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
only = sys.argv[4].split(",") if len(sys.argv) > 4 else None
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def rows(section, table=0):
    return section["tables"][table]["rows"]


shutil.rmtree(work, ignore_errors=True)
out = os.path.join(work, "out")
run = subprocess.run([rp, "bench", "--quick", "--out", out, "--goldens", os.path.join(src, "goldens")] +
                     (["--only", ",".join(only)] if only else []), capture_output=True, text=True, timeout=900)
print(run.stderr)
check(run.returncode == 0, f"bench --quick exits 0 (got {run.returncode})")
if run.returncode != 0:
    sys.exit(1)

with open(os.path.join(out, "bench.json")) as f:
    doc = json.load(f)
sections = {s["id"]: s for s in doc["sections"]}
expected = ["raster_precision", "shading", "texturing", "oracle_modes", "depth_formats", "specialisation",
            "reference_vs_lavapipe", "judge_cost"]
if only:
    expected = [e for e in expected if e in only]
check(list(sections) == expected, f"sections {list(sections)} are {expected}")
html = open(os.path.join(out, "index.html")).read()
md = open(os.path.join(out, "bench.md")).read()
for s in doc["sections"]:
    check(s["title"] in md and s["id"] in html, f"{s['id']}: named in bench.md and index.html")
    if s.get("skipped"):
        continue
    check(s["command"].endswith(f"--only {s['id']} --out DIR"), f"{s['id']}: a reproduce command")
    for p in s["plots"]:
        path = os.path.join(out, p["file"])
        root = ET.parse(path).getroot()
        marks = [e for e in root.iter() if e.tag.endswith("circle") or e.tag.endswith("path")]
        check(len(marks) > 0, f"{p['file']}: an SVG with marks")
        check(p["file"] in html, f"{p['file']}: shown on the page")

# Rasterization precision.
if "raster_precision" in sections:
    r = {row["mode"]: row for row in rows(sections["raster_precision"])}
    fixed = [r[f"fixed {b}"] for b in (4, 8, 12, 16)]
    for row in fixed:
        for col in ("mesh: holes", "mesh: covered twice", "far mesh: holes", "far mesh: covered twice"):
            check(row[col] == 0, f"{row['mode']}: watertight ({col} = {row[col]})")
    counts = [row["samples that disagree"] for row in fixed]
    check(counts == sorted(counts, reverse=True) and counts[0] > counts[-1],
          f"a finer grid disagrees less with the exact coverage: {counts}")
    exact = [row for m, row in r.items() if m.startswith("exact")][0]
    check(exact["samples that disagree"] == 0, "the exact mode agrees with itself")

# Shading: per model, error falls with tessellation; at the finest, Phong < Gouraud < flat.
if "shading" in sections:
    sh = rows(sections["shading"])
    finest = max(row["stacks"] for row in sh)
    mean = {(row["model"], row["stacks"]): row["mean error (LSB)"] for row in sh}
    for m in ("flat", "Gouraud", "Phong"):
        series = [mean[(m, st)] for st in sorted({row["stacks"] for row in sh})]
        check(series[-1] < series[0], f"{m}: finer tessellation, smaller error {series}")
    check(mean[("Phong", finest)] < mean[("Gouraud", finest)] < mean[("flat", finest)],
          f"Phong < Gouraud < flat at {finest} stacks")

# Texturing.
if "texturing" in sections:
    tx = {row["filter"]: row["mean error (LSB)"] for row in rows(sections["texturing"])}
    check(tx["trilinear"] < tx["nearest mip"] < tx["nearest"], f"trilinear < nearest mip < nearest: {tx}")
    check(tx["bilinear"] < tx["nearest"], f"bilinear < nearest: {tx}")
    check(tx["anisotropic 16x"] <= tx["trilinear"], f"anisotropic 16x <= trilinear: {tx}")

# Oracle modes: the judge's filter never differs from the exact verdict; the constructed near
if "oracle_modes" in sections:
    # edges show the double-only oracle wrong and make the filter fall back.
    om = {row["group"]: row for row in rows(sections["oracle_modes"])}
    for g, row in om.items():
        check(row["filtered != exact"] == 0, f"{g}: filtered == exact")
    near = [row for g, row in om.items() if g.startswith("constructed")][0]
    check(near["double-only stricter"] + near["double-only looser"] > 0, "the double-only oracle errs on near edges")
    check(near["exact fallback share"] > 0, "the filter falls back to exact arithmetic on near edges")

# Depth formats: d24 resolves at least as fine as d16 (bisection to 1 %), d32f as fine as d24.
if "depth_formats" in sections:
    for row in rows(sections["depth_formats"]):
        for at in ("d = sqrt(f)", "d = f/2"):
            d16, d24, d32 = row[f"d16, {at}"], row[f"d24, {at}"], row[f"d32f, {at}"]
            rev = row[f"d32f reversed, {at}"]
            check(0 < d24 <= d16 * 1.02 and 0 < d32 <= d24 * 1.02 and 0 < rev <= d32 * 1.02,
                  f"far/near {row['far / near']}, {at}: d32f reversed {rev} <= d32f {d32} <= d24 {d24} <= d16 {d16}")

# Specialisation: the specialised and the general judge agree on every scene, per family.
if "specialisation" in sections:
    sp = rows(sections["specialisation"])
    check({row["family"] for row in sp} == {"unlit", "lit", "textured"}, f"families {[row['family'] for row in sp]}")
    for row in sp:
        check(row["verdicts that differ"] == 0, f"{row['family']}: specialised and general verdicts agree")

# The reference against lavapipe: measured (or skipped for a missing device), every render ok.
if "reference_vs_lavapipe" in sections:
    lv = sections["reference_vs_lavapipe"]
    if lv.get("skipped"):
        print("reference_vs_lavapipe not measured:", lv["skipped"])
        check("Vulkan" in lv["skipped"], "a skip names the missing Vulkan device")
    else:
        for row in rows(lv):
            check("failed" not in row["scenes"], f"{row['scenes']}: every render ok")
            check(row["reference 1 thread / lavapipe 1 thread (speed)"] > 0, f"{row['scenes']}: a ratio")
            goal = row["reference default / lavapipe 1 thread (speed: the goal)"]
            check(abs(goal - row["lavapipe, 1 thread (ms)"] / row["reference, default (ms)"]) <= 1e-9 * goal,
                  f"{row['scenes']}: the goal's ratio is lavapipe's one-thread time over the reference's default")

# The judge's cost: the typical groups are there, every ratio measured.
if "judge_cost" in sections:
    jc = {row["group"]: row for row in rows(sections["judge_cost"])}
    check("demos" in jc and "features" in jc, f"judge cost groups {list(jc)}")
    for g, row in jc.items():
        check(row["judge / render, median (reference)"] > 0 and row["median (spec)"] > 0, f"{g}: ratios")

# Bad usage.
bad = subprocess.run([rp, "bench", "--quick", "--only", "no_such_section", "--goldens", os.path.join(src, "goldens"),
                      "--out", os.path.join(work, "bad")], capture_output=True, text=True)
check(bad.returncode == 2 and "unknown bench section" in bad.stderr, "an unknown section is refused with exit 2")
missing = subprocess.run([rp, "bench", "--quick", "--goldens", os.path.join(work, "nowhere"), "--out",
                          os.path.join(work, "bad")], capture_output=True, text=True)
check(missing.returncode == 2, "a missing goldens folder is refused with exit 2")

# SIGINT during the first section: it finishes, the run stops there, what was measured is written.
if not only:
    import signal
    stopped_out = os.path.join(work, "stopped")
    proc = subprocess.Popen([rp, "bench", "--quick", "--out", stopped_out, "--goldens", os.path.join(src, "goldens")],
                            stderr=subprocess.PIPE, text=True)
    first = proc.stderr.read(len("bench: raster_precision"))
    proc.send_signal(signal.SIGINT)
    proc.stderr.read()
    proc.wait(timeout=600)
    check(proc.returncode == 130, f"a stopped bench exits 130 (got {proc.returncode}; saw {first!r})")
    with open(os.path.join(stopped_out, "bench.json")) as f:
        partial = json.load(f)
    check(partial["interrupted"] and 1 <= len(partial["sections"]) < len(expected),
          f"a stopped bench keeps the sections measured ({len(partial['sections'])})")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
