#!/usr/bin/python3
"""The live page in a real browser (headless Chromium through Selenium) against
`lida run AGENT --view`: pressing #btn-cycle advances the run by exactly one cognitive cycle
(#live-state's data-cycle), reloading the page leaves the run waiting, and closing the page
lets the run end normally (exit 0).

Usage: test_live_page.py LIDA AGENT.yaml. Exits 77 (skipped) when Selenium, Chromium or
chromedriver is not installed. Screenshots go to $LIDA_SCREENSHOT_DIR when it is set.
"""
import os
import select
import subprocess
import sys
import tempfile
import time

SKIP = 77
CHROMIUM = os.environ.get("LIDA_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = "/usr/bin/chromedriver"

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait
except ImportError:
    print("skipped: python3-selenium is not installed")
    sys.exit(SKIP)
for tool in (CHROMIUM, CHROMEDRIVER):
    if not os.access(tool, os.X_OK):
        print(f"skipped: {tool} is not installed")
        sys.exit(SKIP)


def fail(message):
    print(f"FAILED: {message}")
    sys.exit(1)


def read_url(proc, timeout=15.0):
    """The address lida prints on standard error: view: http://127.0.0.1:PORT/"""
    deadline = time.monotonic() + timeout
    text = ""
    while time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stderr], [], [], 0.2)
        if ready:
            line = proc.stderr.readline()
            if not line:
                break
            text += line
            if line.startswith("view: http://127.0.0.1:"):
                return line[len("view: "):].strip()
    fail(f"no address on standard error: {text!r}")


def screenshot(driver, name):
    folder = os.environ.get("LIDA_SCREENSHOT_DIR")
    if folder:
        os.makedirs(folder, exist_ok=True)
        driver.save_screenshot(os.path.join(folder, name))


def live_state(driver):
    el = driver.find_element(By.ID, "live-state")
    return {k: el.get_attribute("data-" + k) for k in ("tick", "cycle", "waiting", "ended")}


def main():
    lida, agent = sys.argv[1], sys.argv[2]
    proc = subprocess.Popen([lida, "run", agent, "--view", "--port", "0", "--ticks", "100"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    driver = None
    try:
        url = read_url(proc)
        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update", "--disable-sync",
                     "--window-size=1280,900", "--user-data-dir=" + tempfile.mkdtemp()):
            options.add_argument(flag)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
        driver.get(url)
        wait = WebDriverWait(driver, 20)
        wait.until(lambda d: d.execute_script("return document.body.dataset.ready") == "true")
        wait.until(lambda d: live_state(d)["waiting"] == "true")
        state = live_state(driver)
        if state != {"tick": "0", "cycle": "0", "waiting": "true", "ended": "false"}:
            fail(f"the run does not wait at its start: {state}")
        screenshot(driver, "live_waiting.png")

        # Each press: exactly one cycle (the demo's broadcasts are at ticks 2 and 32).
        for cycle, tick in ((1, 2), (2, 32)):
            driver.find_element(By.ID, "btn-cycle").click()
            wait.until(lambda d: live_state(d)["cycle"] == str(cycle) and live_state(d)["waiting"] == "true")
            time.sleep(0.5)  # nothing more happens without another press
            state = live_state(driver)
            if state != {"tick": str(tick), "cycle": str(cycle), "waiting": "true", "ended": "false"}:
                fail(f"after {cycle} presses of #btn-cycle: {state}")
            if cycle == 1:
                # Reloading the page is not closing it: the run still waits, at the same tick.
                driver.refresh()
                wait.until(lambda d: d.execute_script("return document.body.dataset.ready") == "true")
                wait.until(lambda d: live_state(d)["waiting"] == "true")
                time.sleep(1.5)
                state = live_state(driver)
                if state != {"tick": "2", "cycle": "1", "waiting": "true", "ended": "false"}:
                    fail(f"after a reload: {state}")
        wait.until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#timeline .cycle")) == 2)
        screenshot(driver, "live_after_two_cycles.png")
        errors = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
        if errors:
            fail(f"console errors: {errors}")

        # Closing the page: the run continues to its end and exits normally.
        driver.quit()
        driver = None
        try:
            out, err = proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            fail("the run did not end after the page closed")
        if proc.returncode != 0 or out != "ran 100 ticks, 4 cognitive cycles\n":
            fail(f"exit {proc.returncode}, stdout {out!r}, stderr {err!r}")
        print("passed: one cycle per press of #btn-cycle; the run ended (exit 0) after the page closed")
    finally:
        if driver is not None:
            driver.quit()
        if proc.poll() is None:
            proc.kill()
            proc.wait()


if __name__ == "__main__":
    main()
