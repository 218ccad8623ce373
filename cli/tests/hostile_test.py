#!/usr/bin/env python3
"""Hostile input (cli/tests/hostile/cases.json): every bad scene, misbehaving exec adapter and
resource hog gives its expected exit code and message, without a hang (each command is killed
after HANG_S and then fails the test); and a check interrupted by SIGINT keeps what it judged, a second SIGINT ending it at once.

usage: hostile_test.py RASTERPROOF SOURCE_DIR WORK_DIR [--table FILE] [--hang SECONDS]

--table writes a Markdown table of every case: exit code, seconds, peak memory (the child's
maximum resident set) and the first line of its message.
"""
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import time
import zlib

RP, SRC, WORK = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
TABLE = sys.argv[sys.argv.index("--table") + 1] if "--table" in sys.argv else None
HERE = os.path.join(SRC, "cli", "tests", "hostile")
HANG_S = int(sys.argv[sys.argv.index("--hang") + 1]) if "--hang" in sys.argv else 120
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def png(path, w, h, rows=None):
    """An RGBA8 PNG of w x h zero pixels; with `rows`, only that many rows of image data (the
    header still says w x h)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    z = zlib.compressobj()
    row = b"\0" * (1 + 4 * w)
    data = b"".join(z.compress(row) for _ in range(h if rows is None else rows)) + z.flush()
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
                chunk(b"IDAT", data) + chunk(b"IEND", b""))


def adapter(name, body):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write('#!/bin/sh\nif [ "$1" = describe ]; then exec "%s" exec-adapter "$@"; fi\n%s\n' % (RP, body))
    os.chmod(path, 0o755)


def fixtures():
    shutil.copytree(HERE, WORK)
    os.mkfifo(os.path.join(WORK, "fixture-fifo.png"))
    os.symlink("/dev/zero", os.path.join(WORK, "fixture-dev-zero.png"))
    png(os.path.join(WORK, "fixture-good.png"), 64, 64)
    with open(os.path.join(WORK, "fixture-good.png"), "rb") as f:
        good = f.read()
    with open(os.path.join(WORK, "fixture-truncated.png"), "wb") as f:
        f.write(good[:len(good) // 2])
    png(os.path.join(WORK, "fixture-huge.png"), 16384, 16384, rows=4)
    adapter("adapter-fifo.sh", 'mkfifo "$3/color.png"; exit 0')
    adapter("adapter-dev-zero.sh", 'ln -s /dev/zero "$3/color.png"; exit 0')
    adapter("adapter-huge-png.sh", 'cp "%s" "$3/color.png"; exit 0' % os.path.join(WORK, "fixture-huge.png"))
    adapter("adapter-bad-utf8.sh", "printf 'bad \\377\\376 bytes, a cut \\342\\202' >&2; exit 3")
    # The hanging adapter describes itself from a file (the reference's own description, taken
    # once here): its describe answers at once however slow the binary starts (ASan, a loaded
    # machine), so the case's short --timeout meets the render that hangs.
    with open(os.path.join(WORK, "describe.json"), "wb") as f:
        f.write(subprocess.run([RP, "exec-adapter", "describe"], check=True, capture_output=True).stdout)
    with open(os.path.join(WORK, "adapter-hang.sh"), "w") as f:
        f.write('#!/bin/sh\nif [ "$1" = describe ]; then exec cat "%s"; fi\nsleep 1000\n' %
                os.path.join(WORK, "describe.json"))
    os.chmod(os.path.join(WORK, "adapter-hang.sh"), 0o755)
    with open(os.path.join(WORK, "adapter-no-describe.sh"), "w") as f:
        f.write("#!/bin/sh\necho 'no describe here <b>' >&2\nexit 1\n")
    os.chmod(os.path.join(WORK, "adapter-no-describe.sh"), 0o755)


def run(args, env=None, timeout=HANG_S):
    """(exit code or None on a hang, seconds, peak KiB, stdout + stderr)."""
    e = dict(os.environ)
    e.update(env or {})
    t0 = time.time()
    p = subprocess.Popen([RP] + args, cwd=WORK, env=e, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    out = b""
    os.set_blocking(p.stdout.fileno(), False)
    while True:
        try:
            chunk = p.stdout.read()
            if chunk:
                out += chunk
        except BlockingIOError:
            pass
        pid, status, usage = os.wait4(p.pid, os.WNOHANG)
        if pid:
            rest = p.stdout.read()
            out += rest or b""
            code = os.waitstatus_to_exitcode(status)
            return code, time.time() - t0, usage.ru_maxrss, out.decode("utf-8", "replace")
        if time.time() - t0 > timeout:
            p.kill()
            _, _, usage = os.wait4(p.pid, 0)
            return None, time.time() - t0, usage.ru_maxrss, out.decode("utf-8", "replace")
        time.sleep(0.01)


def lavapipe():
    import glob
    return bool(glob.glob("/usr/share/vulkan/icd.d/lvp_icd.*.json"))


def expand(a):
    return a.replace("{src}", SRC).replace("{work}", WORK)


def table_cell(s):
    return s.replace("|", "\\|").replace("\n", " ")[:140]


def interrupted_check():
    """SIGINT while check judges its second scene: exit 130, the first scene's verdict written."""
    big = os.path.join(WORK, "big-phong.json")
    with open(os.path.join(SRC, "goldens", "demos", "shading-phong-n8.json")) as f:
        d = json.load(f)
    d["framebuffer"]["width"] = d["framebuffer"]["height"] = 4096
    with open(big, "w") as f:
        json.dump(d, f)
    first = os.path.join(SRC, "goldens", "demos", "pipeline-split-square.json")
    out_json = os.path.join(WORK, "interrupted.json")
    p = subprocess.Popen([RP, "check", first, big, first, "--json", out_json], cwd=WORK,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()  # the first scene's verdict: the second is being rendered or judged
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    try:
        p.wait(timeout=HANG_S)
    except subprocess.TimeoutExpired:
        p.kill()
        check(False, "check stops within %d s of SIGINT" % HANG_S)
        return
    check("PASS" in line, "interrupted check: the first scene was judged before the signal")
    check(p.returncode == 130, "interrupted check exits 130 (got %s)" % p.returncode)
    with open(out_json) as f:
        res = json.load(f)
    check(len(res) >= 1 and res[0]["status"] == "pass" and len(res) < 3,
          "interrupted check: --json holds what was judged (%d scene(s))" % len(res))


def twice_interrupted_check():
    """A render that does not return (an exec target that never answers): the first SIGINT waits
    for it, a second one ends check at once with exit 130."""
    first = os.path.join(SRC, "goldens", "demos", "pipeline-split-square.json")
    hang = "exec:" + os.path.join(WORK, "adapter-hang.sh")  # answers describe, then sleeps
    p = subprocess.Popen([RP, "check", first, "--target", hang, "--timeout", "90"], cwd=WORK,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    time.sleep(0.5)
    still = p.poll() is None
    p.send_signal(signal.SIGINT)
    t0 = time.time()
    try:
        p.wait(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        check(False, "twice-interrupted check exits within 10 s of the second SIGINT")
        return
    time.sleep(0.5)
    left = subprocess.run(["pgrep", "-f", os.path.join(WORK, "adapter-hang.sh")], capture_output=True, text=True).stdout
    check(not left.strip(), "twice-interrupted check leaves no adapter running (%s)" % left.strip())
    check(still, "interrupted check waits for the render in progress after one SIGINT")
    check(p.returncode == 130, "twice-interrupted check exits 130 (got %s)" % p.returncode)
    check(time.time() - t0 < 5, "twice-interrupted check exits at once (%.1f s)" % (time.time() - t0))


def main():
    if os.path.exists(WORK):
        shutil.rmtree(WORK)
    fixtures()
    with open(os.path.join(HERE, "cases.json")) as f:
        cases = json.load(f)["cases"]
    rows = []
    for c in cases:
        if c.get("needs") == "lavapipe" and not lavapipe():
            print("skip " + c["name"] + ": no lavapipe ICD (apt-get install mesa-vulkan-drivers)")
            continue
        env = dict(c.get("env", {}))
        if "no_leak_check" in c:  # the reason is in cases.json
            asan = os.environ.get("ASAN_OPTIONS", "")
            env["ASAN_OPTIONS"] = (asan + ":" if asan else "") + "detect_leaks=0"
        code, secs, kib, out = run([expand(a) for a in c["args"]], env)
        first = next((l for l in out.splitlines() if l.strip() and not l.startswith(("libpng", "PNG "))), "")
        rows.append((c["name"], code, secs, kib, first))
        if code is None:
            check(False, "%s: hung (killed after %d s)" % (c["name"], HANG_S))
            continue
        check(code == c["exit"], "%s: exit %d (expected %d)" % (c["name"], code, c["exit"]))
        missing = [m for m in c["message"] if m not in out]
        check(not missing, "%s: message holds %s%s" % (c["name"], c["message"], "" if not missing else " -- got: " + out[-600:]))
        check("internal error" not in out and "AddressSanitizer" not in out and "runtime error" not in out,
              "%s: no internal error or sanitizer report" % c["name"])
        if "json" in c:
            try:
                with open(os.path.join(WORK, c["json"])) as f:
                    j = json.load(f)
                ok = True
                if "json_statuses" in c:
                    ok = [x["status"] for x in j] == c["json_statuses"]
                check(ok, "%s: --json is written and readable%s" % (c["name"], "" if ok else ": %s" % j))
            except (OSError, ValueError) as e:
                check(False, "%s: --json is written and readable (%s)" % (c["name"], e))
    interrupted_check()
    twice_interrupted_check()
    if TABLE:
        with open(TABLE, "w") as f:
            f.write("| case | exit | seconds | peak MiB | message |\n| --- | --- | --- | --- | --- |\n")
            for name, code, secs, kib, first in rows:
                f.write("| %s | %s | %.2f | %d | %s |\n" % (name, code, secs, kib // 1024, table_cell(first)))
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
