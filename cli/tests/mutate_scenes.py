#!/usr/bin/env python3
"""Randomly mutated scenes through `rasterproof check` (docs/scene-format.md, "Hostile input").

usage: mutate_scenes.py RASTERPROOF SOURCE_DIR WORK_DIR [--cases N] [--seed S] [--jobs J]

Each case takes a golden scene and applies one to three mutations: at the JSON level (a number
made extreme: 1e400, a 70-digit integer, -0, 1e-30, 3e38, 16385; a value of another type; a key
dropped, repeated or added; an array emptied, cut or grown) or at the byte level (a byte flipped,
the text cut short). Every outcome must be a status, never a crash: exit 0 or 1 (judged), 2 (bad
input), 3 (a target error); never an internal error, a signal, a sanitizer's report, or a hang
(each command is killed after 60 s). Prints the outcome counts; exit 1 if any case broke the
rule (its scene is kept in WORK_DIR/broken/).
"""
import glob
import json
import os
import random
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

RP, SRC, WORK = (os.path.abspath(a) for a in sys.argv[1:4])


def opt(name, default):
    return type(default)(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


CASES, SEED, JOBS = opt("--cases", 200), opt("--seed", 1), opt("--jobs", os.cpu_count() or 1)
EXTREME = ["1e400", "9" * 70, "-0.0", "1e-30", "3e38", "-3e38", "16385", "4294967296", '"nan"', '"inf"', "null",
           "true", '"x"', "[]", "{}", "0", "-1"]


def paths(node, prefix=()):
    yield prefix, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node[:8]):
            yield from paths(v, prefix + (i,))


def get(node, path):
    for k in path:
        node = node[k]
    return node


def json_mutation(rng, doc):
    """One mutation of the document in place; a marker string for a value to be spliced in raw."""
    everything = list(paths(doc))
    path, node = rng.choice(everything)
    parent = get(doc, path[:-1]) if path else None
    kind = rng.choice(["extreme", "extreme", "drop", "add", "array", "type"])
    if kind == "extreme" and path:
        parent[path[-1]] = "@@RAW@@" + rng.choice(EXTREME)
    elif kind == "drop" and path and isinstance(parent, dict):
        del parent[path[-1]]
    elif kind == "add" and isinstance(node, dict):
        node[rng.choice(["width", "draws", "texture", "zz", "mipmaps", "position"])] = "@@RAW@@" + rng.choice(EXTREME)
    elif kind == "array" and isinstance(node, list) and node:
        choice = rng.randrange(3)
        if choice == 0:
            node.clear()
        elif choice == 1:
            del node[rng.randrange(len(node)):]
        else:
            node.extend(node[: rng.randrange(1, len(node) + 1)] * rng.randrange(1, 4))
    elif path:
        parent[path[-1]] = rng.choice([{}, [], "text", 7, None, [1, 2], {"a": 1}])


def mutate(rng, text):
    doc = json.loads(text)
    for _ in range(rng.randint(1, 3)):
        if rng.random() < 0.75:
            json_mutation(rng, doc)
    out = json.dumps(doc)
    out = re.sub(r'"@@RAW@@(.*?)"(?=[,}\]])', lambda m: m.group(1).replace('\\"', '"'), out)
    if rng.random() < 0.1:  # a repeated key
        out = out.replace('"framebuffer": {', '"framebuffer": {"width": 8, ', 1)
    if rng.random() < 0.15:
        b = bytearray(out.encode())
        for _ in range(rng.randint(1, 4)):
            b[rng.randrange(len(b))] = rng.randrange(256)
        out = b.decode("latin-1")
    if rng.random() < 0.1:
        out = out[: rng.randrange(len(out))]
    return out


def mirror(folder):
    """WORK/mirror/REL: the golden folder's files other than scenes, linked (made once)."""
    out = os.path.join(WORK, "mirror", os.path.relpath(folder, SRC))
    if not os.path.isdir(out):
        os.makedirs(out, exist_ok=True)
        for f in os.listdir(folder):
            if not f.endswith(".json") and not os.path.exists(os.path.join(out, f)):
                try:
                    os.symlink(os.path.join(folder, f), os.path.join(out, f))
                except FileExistsError:
                    pass
    return out


def run_case(k, scenes):
    rng = random.Random(SEED * 1000003 + k)
    src = rng.choice(scenes)
    with open(src) as f:
        text = f.read()
    # The case is written in a mirror of its golden's folder, where that folder's texture files
    # are linked, so that relative texture paths still resolve.
    path = os.path.join(mirror(os.path.dirname(src)), "case-%d.json" % k)
    with open(path, "w", encoding="latin-1", errors="replace") as f:
        f.write(mutate(rng, text))
    try:
        p = subprocess.run([RP, "check", path, "--timeout", "20"], cwd=WORK, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, timeout=60)
        code, err = p.returncode, p.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        code, err = "hang", ""
    broken = (code not in (0, 1, 2, 3) or "internal error" in err or "Sanitizer" in err or "runtime error:" in err)
    if broken:
        os.makedirs(os.path.join(WORK, "broken"), exist_ok=True)
        shutil.copy(path, os.path.join(WORK, "broken"))
        with open(os.path.join(WORK, "broken", "case-%d.txt" % k), "w") as f:
            f.write("source: %s\nexit: %s\n%s" % (src, code, err[-4000:]))
    os.remove(path)
    return code, broken, ("internal error" in err)


def main():
    if os.path.exists(WORK):
        shutil.rmtree(WORK)
    os.makedirs(WORK)
    scenes = sorted(p for p in glob.glob(os.path.join(SRC, "goldens", "*", "**", "*.json"), recursive=True)
                    if not p.endswith("manifest.json"))
    counts, broken = {}, 0
    with ThreadPoolExecutor(JOBS) as ex:
        for k, (code, bad, internal) in enumerate(ex.map(lambda k: run_case(k, scenes), range(CASES))):
            key = "exit %s" % code + (" (internal error)" if internal else "")
            counts[key] = counts.get(key, 0) + 1
            broken += bad
            if (k + 1) % 100 == 0:
                print("%d cases: %s" % (k + 1, counts), flush=True)
    print("%d mutated scenes (seed %d): %s" % (CASES, SEED, ", ".join("%s: %d" % kv for kv in sorted(counts.items()))))
    if broken:
        print("%d case(s) broke the rule; their scenes are in %s" % (broken, os.path.join(WORK, "broken")))
        sys.exit(1)
    print("every case ended with a status")


if __name__ == "__main__":
    main()
