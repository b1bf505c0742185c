#!/usr/bin/python3
"""report.html in a real browser (headless Chromium through Selenium), opened
from file:// with no server: the page renders (its title, the E_w figure in
the DOM's text), the browser logs no console error (a blocked load or a
script error would be one), every <img> loaded, and on the pages of a case
named with markup no injected script ran and the names read literally. A
screenshot of the run's page goes into the work folder.

  report_browser.py WORK        the folders tests/report_pages.sh made
  report_browser.py --screenshot PAGE PNG   only the picture (scripts/report_screenshot.sh)
Exit 77 (skipped) when chromium, chromedriver or selenium is missing."""
import json
import os
import shutil
import sys

SKIP = 77
EVIL = "<script>alert(1)</script>'\""
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
DRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"


def browser(width=1200, height=900):
    """A headless Chromium that keeps its console log; None when missing."""
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        print("skipped: python3-selenium is missing (scripts/setup.sh installs it)")
        return None
    for path, pkg in ((CHROMIUM, "chromium"), (DRIVER, "chromium-driver")):
        if not os.access(path, os.X_OK):
            print("skipped: %s is missing (Debian package %s; scripts/setup.sh installs it)" % (path, pkg))
            return None
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=%d,%d" % (width, height), "--hide-scrollbars"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(DRIVER), options=opts)


def open_page(drv, page):
    drv.get("file://" + os.path.abspath(page))
    drv.execute_script("return document.readyState")  # waits for load in practice; get() already does


def images(drv):
    """(src, loaded) of every <img>, once all are complete."""
    return drv.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete && i.naturalWidth > 0]);")


def console_errors(drv):
    return [e for e in drv.get_log("browser") if e.get("level") == "SEVERE"]


def screenshot(drv, page, png):
    """The whole page's height, so the pictures show."""
    open_page(drv, page)
    h = drv.execute_script("return document.documentElement.scrollHeight")
    drv.set_window_size(1200, min(max(h + 160, 600), 4000))  # the outer size: room for the frame
    drv.save_screenshot(png)


def check_page(drv, page, summary=None, hostile=False):
    fails = []
    open_page(drv, page)
    title = drv.title
    body = drv.find_element("tag name", "body").text
    if not title.startswith("beadmill "):
        fails.append("title %r" % title)
    if summary:
        with open(summary) as f:
            ew = json.load(f)["E_w_J_per_kg_s"]
        if "%.5g" % ew not in body:
            fails.append("E_w %.5g not in the page's text" % ew)
    bad = [src for src, ok in images(drv) if not ok]
    if bad:
        fails.append("images not loaded: %s" % bad)
    errs = console_errors(drv)
    if errs:
        fails.append("console errors: %s" % [e["message"] for e in errs])
    if hostile:
        ran = drv.execute_script("return window.__bm_injected === true || document.scripts.length > 0;")
        if ran:
            fails.append("a script element is in the document")
        if EVIL not in body and EVIL not in title:
            fails.append("the hostile name is not shown literally")
    n = len(images(drv))
    print(("ok  " if not fails else "FAIL") + " %s (%d images)%s" % (page, n, "".join("\n     " + f for f in fails)))
    return fails


def main(argv):
    drv = browser()
    if drv is None:
        return SKIP
    try:
        if argv[1] == "--screenshot":
            screenshot(drv, argv[2], argv[3])
            print("wrote %s" % argv[3])
            return 0
        w = argv[1]
        fails = check_page(drv, os.path.join(w, "run/report.html"), os.path.join(w, "run/summary.json"))
        fails += check_page(drv, os.path.join(w, "study/report.html"), hostile=True)
        for c in ("speed_rpm-1200", "speed_rpm-2400"):
            d = os.path.join(w, "study", c)
            fails += check_page(drv, os.path.join(d, "report.html"), os.path.join(d, "summary.json"), hostile=True)
        # the condition's link from the study's page leads to its page
        open_page(drv, os.path.join(w, "study/report.html"))
        drv.find_element("link text", "speed_rpm-1200").click()
        if not drv.current_url.endswith("speed_rpm-1200/report.html"):
            fails.append("the condition's link went to %s" % drv.current_url)
        screenshot(drv, os.path.join(w, "run/report.html"), os.path.join(w, "report.png"))
        print("screenshot %s" % os.path.join(w, "report.png"))
        return 1 if fails else 0
    finally:
        drv.quit()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
