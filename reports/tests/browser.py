"""Headless Chromium for the report tests (docs/reports.md, "Tested in a real browser").

Debian's chromium through chromium-driver and python3-selenium. Chromium runs with
--no-sandbox (root in CI) and without its own network traffic (background networking, component
updates, sync), and every request a page makes is recorded from the DevTools performance log,
so a test can say that a report fetched nothing but its own files.
"""
import json
import os
import shutil
import sys

CHROMEDRIVER = "/usr/bin/chromedriver"
CHROMIUM = "/usr/bin/chromium"


def missing():
    """Why the browser cannot run here, or None."""
    for path in (CHROMEDRIVER, CHROMIUM):
        if not os.path.exists(path):
            return path + " is not installed (apt-get install chromium chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "python3-selenium is not installed (apt-get install python3-selenium)"
    return None


def start(width=1400, height=1000):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--no-first-run", "--window-size=%d,%d" % (width, height)):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"performance": "ALL", "browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)


def requests(driver):
    """Every URL the pages requested since the last call (DevTools Network events)."""
    urls = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg.get("method") == "Network.requestWillBeSent":
            urls.append(msg["params"]["request"]["url"])
    return urls


def console_errors(driver):
    return [e["message"] for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def skip(reason):
    print("SKIP: " + reason)
    sys.exit(77)
