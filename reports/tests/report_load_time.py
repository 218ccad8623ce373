#!/usr/bin/python3
"""How fast a report opens in headless Chromium (docs/reports.md, "Size and speed").

usage: report_load_time.py REPORT_DIR...

For each report: its index's navigation timing, then that of the case page with the largest
target image, and the time from a click on that image until the pixel inspector shows the
pixel's verdict (the tile under the pointer loaded and decoded). A measurement, not a test.
"""
import glob
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser  # noqa: E402


def timing(d, path):
    d.get("file://" + os.path.abspath(path))
    return d.execute_script("const t = performance.getEntriesByType('navigation')[0];"
                            "return [t.domContentLoadedEventEnd, t.loadEventEnd]")


def target_size(page):
    p = os.path.join(os.path.dirname(page), "target.png")
    return os.path.getsize(p) if os.path.exists(p) else -1


def main():
    why = browser.missing()
    if why:
        browser.skip(why)
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.action_chains import ActionChains
    d = browser.start()
    try:
        for rep in sys.argv[1:]:
            size = sum(os.path.getsize(os.path.join(r, f)) for r, _, fs in os.walk(rep) for f in fs)
            dom, load = timing(d, os.path.join(rep, "index.html"))
            print("%s: %.1f MB; index: DOMContentLoaded %.0f ms, load %.0f ms" % (rep, size / 1e6, dom, load))
            pages = glob.glob(os.path.join(rep, "cases", "*", "index.html"))
            if not pages:
                continue
            page = max(pages, key=target_size)
            dom, load = timing(d, page)
            print("  largest case page %s: DOMContentLoaded %.0f ms, load %.0f ms" % (os.path.relpath(page, rep), dom, load))
            views = d.find_elements(By.CSS_SELECTOR, ".mode-grid .px")
            if not views:
                continue
            d.execute_script("arguments[0].scrollIntoView({block: 'center'})", views[0])
            t0 = time.time()
            ActionChains(d).move_to_element_with_offset(views[0], 3, 3).click().perform()
            while "verdict" not in d.find_element(By.ID, "inspector").text and time.time() - t0 < 30:
                time.sleep(0.005)
            print("  inspector: %.0f ms from the click to the pixel's verdict" % ((time.time() - t0) * 1000))
    finally:
        d.quit()


if __name__ == "__main__":
    main()
