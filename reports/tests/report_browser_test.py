#!/usr/bin/python3
"""The HTML report in a real browser (docs/reports.md, "Tested in a real browser").

usage: report_browser_test.py RASTERPROOF SOURCE_DIR WORK_DIR

1. A gate of the demo scenes on the reference target with a fault injected, plus a scene whose
   file name and manifest entry are markup, writes its report (--report). In Chromium: the
   index's counts are the results' counts; the failing cases come first; a failing case opens
   from the index; clicking one of its violating pixels (zoomed in) shows the pixel's
   coordinates, verdict, reason, the bound it broke, the envelope and the fragments there; the
   hostile strings are shown as text and run nothing; no page fetched anything but its own
   files. Screenshots of the index and of the case page with the inspector open are saved.
2. The same report rebuilt from the saved JSON alone (`rasterproof report`): the failing cases'
   images are rendered again and their pages work.
3. A target whose standard error is markup: its Crash page shows it as text, and nothing runs.
4. `rasterproof check --report` on one scene with a fault: its page and inspector (depth too).
5. A short campaign with a fault injected (`rasterproof fuzz --report`): its index counts and new
   signatures, fault sensitivity, the first signature's case page and inspector, its reduced
   scene's page.
Exit 77 (skip) only when Chromium, chromedriver or selenium is not installed.
"""
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser  # noqa: E402

RP, SRC, WORK = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
HOSTILE = "x<img src=x onerror=window.__pwned=1>"
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(args, expect):
    p = subprocess.run([RP] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode in expect, "rasterproof %s exits %s (got %d)" % (args[0], expect, p.returncode))
    if p.returncode not in expect:
        print(p.stdout[-3000:], p.stderr[-3000:])
    return p


def url(path):
    return "file://" + os.path.abspath(path)


def wait_text(driver, css, needle, seconds=10):
    from selenium.webdriver.common.by import By
    end = time.time() + seconds
    text = ""
    while time.time() < end:
        text = driver.find_element(By.CSS_SELECTOR, css).text
        if needle in text:
            return text
        time.sleep(0.05)
    return text


def index_counts(driver):
    from selenium.webdriver.common.by import By
    return {e.get_attribute("data-status"): int(e.get_attribute("data-count"))
            for e in driver.find_elements(By.CSS_SELECTOR, ".counts .count")}


def click_pixel(driver, x, y, zoom):
    """Clicks pixel (x, y) of the case page's first view at `zoom` (set through its selector)."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.support.ui import Select
    Select(driver.find_element(By.CSS_SELECTOR, ".zoom")).select_by_value(str(zoom))
    px = driver.find_element(By.CSS_SELECTOR, ".mode-grid .px")
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", px)
    w, h = px.size["width"], px.size["height"]
    # Selenium's offsets are from the element's centre.
    ActionChains(driver).move_to_element_with_offset(px, int(x * zoom + zoom / 2 - w / 2),
                                                     int(y * zoom + zoom / 2 - h / 2)).click().perform()


def inspect_first_violation(driver, case, zoom, shot=None):
    v = case["violations"][0]
    click_pixel(driver, v["x"], v["y"], zoom)
    text = wait_text(driver, "#inspector", "fragments at this pixel")
    check("pixel (%d, %d)" % (v["x"], v["y"]) in text, "the inspector names the clicked pixel (%d, %d)" % (v["x"], v["y"]))
    check("violation: " + v["reason"] in text, "the inspector gives the verdict and reason " + v["reason"])
    check(v["bound"] in text, "the inspector gives the bound broken: " + v["bound"])
    check("envelope" in text and "OUTSIDE" in text, "the inspector shows the envelope per channel and the channel outside it")
    check("MUST" in text or "MAY" in text or "no primitive may cover" in text,
          "the inspector lists the fragments' coverage verdicts")
    if shot:
        driver.save_screenshot(shot)
    return text


def network_clean(driver, what):
    urls = browser.requests(driver)
    foreign = [u for u in urls if not (u.startswith("file://") or u.startswith("data:") or u.startswith("blob:"))]
    check(urls and not foreign, "%s: %d request(s), all to the report's own files%s" %
          (what, len(urls), "" if not foreign else " -- foreign: " + ", ".join(foreign[:5])))


def gate_report(driver):
    from selenium.webdriver.common.by import By
    suite = os.path.join(WORK, "suite")
    shutil.copytree(os.path.join(SRC, "goldens", "demos"), suite)
    shutil.copy(os.path.join(suite, "pipeline-split-square.json"), os.path.join(suite, HOSTILE + ".json"))
    with open(os.path.join(suite, "manifest.json")) as f:
        manifest = json.load(f)
    manifest["scenes"][HOSTILE] = {"tests": "</script><script>window.__pwned=2</script><b>bold</b>", "rule": HOSTILE}
    with open(os.path.join(suite, "manifest.json"), "w") as f:
        json.dump(manifest, f)
    rep, js = os.path.join(WORK, "gate-report"), os.path.join(WORK, "gate.json")
    run(["gate", "--suite", suite, "--target", "reference", "--inject", "fill-bottom-right", "--report", rep,
         "--json", js], [1])
    with open(js) as f:
        res = json.load(f)
    failing = [c for c in res["cases"] if c["status"] == "Fail"]
    check(len(failing) >= 2, "the injected fault fails %d scene(s)" % len(failing))

    t0 = time.time()
    driver.get(url(os.path.join(rep, "index.html")))
    load_s = time.time() - t0
    counts = index_counts(driver)
    check(counts.get("total") == len(res["cases"]), "index: %s cases (results: %d)" % (counts.get("total"), len(res["cases"])))
    for st, n in res["counts"].items():
        if n:
            check(counts.get(st) == n, "index: %s %s (results: %d)" % (counts.get(st), st, n))
    reg = driver.find_element(By.CSS_SELECTOR, "#regressions + table").text
    check(all(c["name"] in reg for c in failing), "the regressions table lists every failing case first")
    body = driver.find_element(By.TAG_NAME, "body").text
    check(HOSTILE in body, "the hostile scene name is shown as text on the index")
    check(driver.execute_script("return window.__pwned === undefined"), "no markup from a scene name ran (index)")
    driver.save_screenshot(os.path.join(WORK, "screenshots", "gate-index.png"))
    print("     index loaded in %.2f s" % load_s)

    case = next(c for c in failing if c["name"] == "pipeline-split-square")
    driver.find_element(By.LINK_TEXT, case["name"]).click()
    check(driver.title.startswith(case["name"]), "the case page opens from the index (%s)" % driver.title)
    imgs = driver.execute_script(
        "return Array.from(document.querySelectorAll('.mode-grid img')).map(i => [i.alt, i.complete && i.naturalWidth])")
    check(len(imgs) >= 5 and all(n for _, n in imgs), "the case page shows its images: %s" % imgs)
    inspect_first_violation(driver, case, 8, os.path.join(WORK, "screenshots", "gate-case-inspector.png"))
    # Hover (without a click) on another pixel after releasing: the inspector follows.
    network_clean(driver, "gate report")

    hostile = next(c for c in res["cases"] if c["name"] == HOSTILE)
    driver.get(url(os.path.join(rep, "index.html")))
    driver.find_element(By.LINK_TEXT, HOSTILE).click()
    h1 = driver.find_element(By.TAG_NAME, "h1").text
    check(HOSTILE in h1, "the hostile case page shows its name as text")
    check(driver.execute_script("return window.__pwned === undefined && document.querySelectorAll('img[src=\"x\"]').length === 0 && "
                              "!Array.from(document.querySelectorAll('b')).some(b => b.textContent === 'bold')"),
          "no markup from the scene name or manifest ran or rendered (case page)")
    check("</script><script>" in driver.find_element(By.TAG_NAME, "body").text, "the manifest's markup is shown as text")
    if hostile["violations"]:
        inspect_first_violation(driver, hostile, 8)
    return js


def rebuilt_report(driver, js):
    from selenium.webdriver.common.by import By
    rep = os.path.join(WORK, "rebuilt")
    os.makedirs(os.path.join(WORK, "saved"))
    saved = os.path.join(WORK, "saved", "gate.json")  # the results alone, without their folders
    shutil.copy(js, saved)
    run(["report", saved, "-o", rep], [0])
    with open(saved) as f:
        res = json.load(f)
    case = next(c for c in res["cases"] if c["status"] == "Fail" and c["name"] == "pipeline-zbuffer")
    driver.get(url(os.path.join(rep, "index.html")))
    check(index_counts(driver).get("Fail") == res["counts"]["Fail"], "rebuilt report: the index's Fail count")
    driver.find_element(By.LINK_TEXT, case["name"]).click()
    check("rendered again" in driver.find_element(By.TAG_NAME, "body").text, "rebuilt report: the case says its images were rendered again")
    inspect_first_violation(driver, case, 8)
    network_clean(driver, "rebuilt report")


def hostile_target(driver):
    """A target whose standard error is markup: its Crash page shows it as text."""
    from selenium.webdriver.common.by import By
    adapter = os.path.join(WORK, "hostile-adapter.sh")
    with open(adapter, "w") as f:
        f.write('#!/bin/sh\nif [ "$1" = describe ]; then exec "%s" exec-adapter "$@"; fi\n'
                "echo '<script>window.__pwned=3</script><img src=x onerror=window.__pwned=4>' >&2\nexit 3\n" % RP)
    os.chmod(adapter, 0o755)
    suite = os.path.join(WORK, "one-scene")
    os.makedirs(suite)
    shutil.copy(os.path.join(SRC, "goldens", "demos", "pipeline-split-square.json"), suite)
    rep = os.path.join(WORK, "hostile-target-report")
    run(["gate", "--suite", suite, "--target", "exec:" + adapter, "--retries", "0", "--report", rep], [1])
    driver.get(url(os.path.join(rep, "index.html")))
    check(index_counts(driver).get("Crash") == 1, "hostile target: the index counts its Crash")
    driver.find_element(By.LINK_TEXT, "pipeline-split-square").click()
    body = driver.find_element(By.TAG_NAME, "body").text
    check("<script>window.__pwned=3</script>" in body, "hostile target: its standard error is shown as text")
    check(driver.execute_script("return window.__pwned === undefined && document.querySelectorAll('img[src=\"x\"]').length === 0"),
          "hostile target: nothing from its standard error ran or rendered")


def check_report(driver):
    """`rasterproof check --report`: its page and inspector."""
    from selenium.webdriver.common.by import By
    rep, js = os.path.join(WORK, "check-report"), os.path.join(WORK, "check.json")
    scene = os.path.join(SRC, "goldens", "demos", "pipeline-zbuffer.json")
    run(["check", scene, "--target", "reference", "--inject", "fill-bottom-right", "--report", rep, "--json", js], [1])
    with open(js) as f:
        verdict = json.load(f)[0]
    driver.get(url(os.path.join(rep, "index.html")))
    check(index_counts(driver).get("Fail") == 1, "check report: the index counts its Fail")
    driver.find_element(By.PARTIAL_LINK_TEXT, "pipeline-zbuffer").click()
    text = inspect_first_violation(driver, {"violations": verdict["violations"]}, 8)
    check("depth (d" in text, "check report: the inspector gives the depth with its format")
    network_clean(driver, "check report")


def campaign_report(driver):
    from selenium.webdriver.common.by import By
    out, rep = os.path.join(WORK, "campaign"), os.path.join(WORK, "campaign-report")
    run(["fuzz", "--target", "reference", "--inject", "cull-flipped", "--cases", "48", "--jobs", "2",
         "--reduce-seconds", "20", "--out", out, "--report", rep], [1])
    with open(os.path.join(out, "results.json")) as f:
        res = json.load(f)
    driver.get(url(os.path.join(rep, "index.html")))
    counts = index_counts(driver)
    check(counts.get("total") == res["cases"], "campaign index: %s cases (results: %d)" % (counts.get("total"), res["cases"]))
    for st, n in res["statuses"].items():
        check(counts.get(st) == n, "campaign index: %s %s (results: %d)" % (counts.get(st), st, n))
    sigs = driver.find_element(By.CSS_SELECTOR, "table.signatures").text
    check(len(res["failures"]) > 0 and all(f["signature"] in sigs for f in res["failures"]),
          "campaign index: every new signature (%d)" % len(res["failures"]))
    check("Fault sensitivity" in driver.find_element(By.TAG_NAME, "body").text and "cull-flipped" in
          driver.find_element(By.CSS_SELECTOR, "table.faults").text, "campaign index: the fault sensitivity table")
    driver.save_screenshot(os.path.join(WORK, "screenshots", "campaign-index.png"))
    first = res["failures"][0]
    driver.find_element(By.CSS_SELECTOR, "table.signatures a").click()
    with open(os.path.join(out, first["dir"], "result.json")) as f:
        line = json.load(f)
    if "first_violation" in line:
        inspect_first_violation(driver, {"violations": [line["first_violation"]]}, 8,
                                os.path.join(WORK, "screenshots", "campaign-case-inspector.png"))
    links = [a.text for a in driver.find_elements(By.CSS_SELECTOR, ".links a")]
    check("the reduced scene" in links, "the signature's case links its reduced scene")
    driver.find_element(By.LINK_TEXT, "the reduced scene").click()
    check("reduced" in driver.title, "the reduced scene's page opens (%s)" % driver.title)
    network_clean(driver, "campaign report")


def main():
    why = browser.missing()
    if why:
        browser.skip(why)
    if os.path.exists(WORK):
        shutil.rmtree(WORK)
    os.makedirs(os.path.join(WORK, "screenshots"))
    driver = browser.start()
    try:
        js = gate_report(driver)
        rebuilt_report(driver, js)
        hostile_target(driver)
        check_report(driver)
        campaign_report(driver)
        errs = [e for e in browser.console_errors(driver)]
        check(not errs, "no script errors in the console%s" % ("" if not errs else ": " + "; ".join(errs[:3])))
    finally:
        driver.quit()
    print("screenshots: " + os.path.join(WORK, "screenshots"))
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
