#!/usr/bin/python3
"""How long a viewer page takes to open: performance.now() when the page sets
document.body.dataset.ready (navigation start to the first drawing of every panel, the trace
parsed), in headless Chromium, median of --runs loads, each by a browser of its own (nothing cached).

    /usr/bin/python3 tools/viewer_load_time.py PAGE.html... [--runs 3] [--size 1400x1000]

Needs Debian's chromium, chromium-driver and python3-selenium (tools/setup.sh)."""

import argparse
import os
import statistics
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pages", nargs="+")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--size", default="1400x1000")
    args = ap.parse_args()
    for page in args.pages:
        times = [load_ms(page, args.size) for _ in range(args.runs)]
        size = os.path.getsize(page) / 1e6
        print(f"{page}: {size:.1f} MB, ready in {statistics.median(times):.0f} ms "
              f"(median of {len(times)}: {', '.join(f'{t:.0f}' for t in times)})")


def load_ms(page, size):
    options = webdriver.ChromeOptions()
    options.binary_location = os.environ.get("LIDA_CHROMIUM") or "/usr/bin/chromium"
    for flag in FLAGS + ["--window-size=" + size.replace("x", ",")]:
        options.add_argument(flag)
    with tempfile.TemporaryDirectory() as profile:
        options.add_argument("--user-data-dir=" + profile)
        driver = webdriver.Chrome(service=Service(os.environ.get("LIDA_CHROMEDRIVER") or "/usr/bin/chromedriver"),
                                  options=options)
        try:
            driver.get("file://" + os.path.abspath(page))
            deadline = time.monotonic() + 30
            while driver.execute_script("return document.body.dataset.ready") != "true":
                if time.monotonic() > deadline:
                    sys.exit(f"{page}: not ready after 30 s")
                time.sleep(0.02)
            return float(driver.execute_script("return document.body.dataset.loadMs"))
        finally:
            driver.quit()

if __name__ == "__main__":
    main()
