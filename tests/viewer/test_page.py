"""The viewer page of a lifting trace in a real browser: Debian's chromium, headless, driven
by chromium-driver through Selenium. Run by ctest (tests/viewer/CMakeLists.txt), one test a
ctest entry; the screenshots go to $LIDA_SCREENSHOT_DIR (default: the build tree's
tests/viewer/screenshots)."""

import json
import os
import struct
import subprocess
import tempfile
import time

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

LIDA = os.environ["LIDA_BINARY"]
SOURCE = os.environ["LIDA_SOURCE_DIR"]
SCREENSHOTS = os.environ.get("LIDA_SCREENSHOT_DIR") or os.environ["LIDA_SCREENSHOT_DEFAULT"]
CHROMIUM = os.environ.get("LIDA_CHROMIUM") or "/usr/bin/chromium"
CHROMEDRIVER = os.environ.get("LIDA_CHROMEDRIVER") or "/usr/bin/chromedriver"
FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--window-size=1400,1000"]


def screenshot_path(name):
    os.makedirs(SCREENSHOTS, exist_ok=True)
    return os.path.join(SCREENSHOTS, name)


@pytest.fixture(scope="module")
def trace(tmp_path_factory):
    """The lifting agent's whole run (reach, grip, lift, tone) with the world, as a page."""
    d = tmp_path_factory.mktemp("viewer")
    t = str(d / "lifting.jsonl")
    subprocess.run([LIDA, "run", os.path.join(SOURCE, "config/agents/lifting.yaml"), "--trace", t, "--trace-world"],
                   check=True, capture_output=True, cwd=SOURCE)
    page = str(d / "lifting.html")
    subprocess.run([LIDA, "view", t, "--out", page], check=True, capture_output=True)
    with open(t) as f:
        lines = [line for line in f if line.strip()]
    # The same trace as version 1 wrote it: no `trace` first line.
    v1 = str(d / "lifting-v1.jsonl")
    with open(v1, "w") as f:
        f.writelines(line for line in lines if json.loads(line)["event"] != "trace")
    page_v1 = str(d / "lifting-v1.html")
    subprocess.run([LIDA, "view", v1, "--out", page_v1], check=True, capture_output=True)
    return {"trace": t, "page": page, "page_v1": page_v1, "events": [json.loads(line) for line in lines]}


@pytest.fixture
def browser():
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    profile = tempfile.TemporaryDirectory()
    options.add_argument("--user-data-dir=" + profile.name)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    yield driver
    driver.quit()
    profile.cleanup()


def open_page(browser, page, fragment=""):
    browser.get("file://" + page + fragment)
    deadline = time.monotonic() + 10
    while browser.execute_script("return document.body.dataset.ready") != "true":
        assert time.monotonic() < deadline, "the page did not get ready in 10 s"
        time.sleep(0.05)


def broadcasts(events):
    return [e for e in events if e["event"] == "broadcast"]


def test_loads_without_console_errors(trace, browser):
    open_page(browser, trace["page"])
    browser.save_screenshot(screenshot_path("page_loaded.png"))
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == []
    assert browser.find_element(By.CSS_SELECTOR, "#scene canvas").is_displayed()
    status = browser.find_element(By.ID, "status").text
    assert status.startswith(f"{len(trace['events'])} events, {len(broadcasts(trace['events']))} cycles, ")


def test_one_cycle_per_broadcast(trace, browser):
    open_page(browser, trace["page"])
    cycles = browser.find_elements(By.CSS_SELECTOR, "#timeline .cycle")
    expected = [str(b["cycle"]) for b in broadcasts(trace["events"])]
    assert len(expected) > 5
    assert [c.get_attribute("data-cycle") for c in cycles] == expected


def test_clicking_a_cycle_shows_its_winner(trace, browser):
    open_page(browser, trace["page"])
    shown = []
    for b in broadcasts(trace["events"])[2::4]:
        browser.find_element(By.CSS_SELECTOR, f'#timeline .cycle[data-cycle="{b["cycle"]}"]').click()
        winner = browser.find_element(By.ID, "cycle-winner").text
        assert winner.startswith(f'winner: {b["data"]["codelet"]} · activation {b["data"]["activation"]:.3f}')
        selected = browser.find_element(By.CSS_SELECTOR, "#timeline .cycle.selected")
        assert selected.get_attribute("data-cycle") == str(b["cycle"])
        shown.append(b["cycle"])
    assert len(shown) >= 3
    browser.save_screenshot(screenshot_path("cycle_selected.png"))


def test_the_url_selects_a_cycle(trace, browser):
    b = broadcasts(trace["events"])[5]
    open_page(browser, trace["page"], f'#cycle={b["cycle"]}')
    selected = browser.find_element(By.CSS_SELECTOR, "#timeline .cycle.selected")
    assert selected.get_attribute("data-cycle") == str(b["cycle"])
    assert browser.find_element(By.ID, "cycle-winner").text.startswith(f'winner: {b["data"]["codelet"]} ')
    assert browser.find_element(By.ID, "scrubber").get_attribute("value") == str(b["tick"])


def test_a_version_1_trace_opens(trace, browser):
    open_page(browser, trace["page_v1"])
    assert [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []
    assert "trace format version 1" in browser.find_element(By.ID, "status").text
    assert len(browser.find_elements(By.CSS_SELECTOR, "#timeline .cycle")) == len(broadcasts(trace["events"]))


def test_moving_the_scrubber_moves_the_arm(trace, browser):
    poses = [e for e in trace["events"] if e["event"] == "world_pose"]
    assert len(poses) > 100
    open_page(browser, trace["page"])
    # The caption names the tick: hidden, only the drawing of the world is compared.
    browser.execute_script("document.getElementById('scene-caption').style.visibility = 'hidden'")
    scene = browser.find_element(By.ID, "scene")
    browser.execute_script("arguments[0].scrollIntoView({block: 'center'})", scene)
    scrubber = browser.find_element(By.ID, "scrubber")

    def at(tick, name):
        browser.execute_script(
            "const s = arguments[0]; s.value = String(arguments[1]); s.dispatchEvent(new Event('input'));",
            scrubber, tick)
        assert browser.find_element(By.ID, "tick-label").text.startswith(f"tick {tick} ")
        png = scene.screenshot_as_png
        with open(screenshot_path(name), "wb") as f:
            f.write(png)
        return png

    early = at(10, "scene_tick_10.png")
    again = at(10, "scene_tick_10_again.png")
    late = at(250, "scene_tick_250.png")
    assert early == again, "the same tick drew two different pictures"
    assert early != late, "the arm did not move between ticks 10 and 250"


def test_play_advances_the_tick_and_pause_stops_it(trace, browser):
    open_page(browser, trace["page"], "#tick=0")
    Select(browser.find_element(By.ID, "speed")).select_by_value("2")
    play = browser.find_element(By.ID, "play")
    value = lambda: int(browser.find_element(By.ID, "scrubber").get_attribute("value"))
    # Pressed from a script: WebDriver's own click waits for the busy page, seconds at times.
    press = lambda: browser.execute_script("arguments[0].click()", play)
    assert value() == 0
    press()
    time.sleep(0.5)
    press()
    paused = value()
    # 2x real time (a tick is 1/60 s): about 60 ticks in 0.5 s; fewer where frames are slow.
    assert 5 < paused < 420
    assert play.text.endswith("play")
    time.sleep(0.3)
    assert value() == paused
    assert browser.find_element(By.ID, "tick-label").text.startswith(f"tick {paused} ")


def test_lida_view_screenshot_draws_the_replay(trace):
    png = screenshot_path("lida_view_screenshot_tick_270.png")
    if os.path.exists(png):
        os.remove(png)
    r = subprocess.run([LIDA, "view", trace["trace"], "--screenshot", png, "--size", "640x480", "--tick", "270"],
                       capture_output=True, text=True, env=dict(os.environ, LIDA_CHROMIUM=CHROMIUM))
    assert (r.returncode, r.stderr) == (0, "")
    assert r.stdout == f"wrote {png}: the world at tick 270, 640x480 pixels\n"
    with open(png, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
    assert struct.unpack(">II", head[16:24]) == (640, 480)
    assert os.path.getsize(png) > 10000   # a drawing, not a blank picture


def test_episodic_recall_and_learning_are_shown(tmp_path, browser):
    """The episodic demo with codelet learning switched on: a cycle whose cue recalled labels
    shows them, with the memory and the cue, and a cycle whose winning codelet was reinforced
    shows the codelet's base level before and after."""
    t = str(tmp_path / "episodic.jsonl")
    subprocess.run([LIDA, "run", os.path.join(SOURCE, "config/agents/episodic_demo.yaml"), "--trace", t,
                    "--set", "modules.attention.params.learning={reinforcement: 0.05}",
                    "--set", "modules.global_workspace.connections.listeners=[workspace, procedural_memory, tem, attention]"],
                   check=True, capture_output=True, cwd=SOURCE)
    page = str(tmp_path / "episodic.html")
    subprocess.run([LIDA, "view", t, "--out", page], check=True, capture_output=True)
    with open(t) as f:
        events = [json.loads(line) for line in f if line.strip()]
    recall = next(e for e in events if e["event"] == "local_association" and e["data"]["labels"] and e["cycle"] > 0)
    open_page(browser, page, f'#cycle={recall["cycle"]}')
    assert [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []
    heading = browser.find_element(By.ID, "episodic-recall")
    cues = [e for e in events if e["event"] == "local_association" and e["cycle"] == recall["cycle"]]
    answered = [e for e in cues if e["data"]["labels"]]
    assert heading.text == f"Episodic recall during the cycle ({len(cues)} cues, {len(answered)} recalled)"
    rows = heading.find_element(By.XPATH, "following-sibling::table[1]").find_elements(By.CSS_SELECTOR, "tbody tr")
    cells = [[td.text for td in r.find_elements(By.TAG_NAME, "td")] for r in rows]
    assert [str(recall["tick"]), recall["module"], ", ".join(recall["data"]["cue"]),
            ", ".join(recall["data"]["labels"])] in [c[:4] for c in cells]
    browser.save_screenshot(screenshot_path("episodic_recall.png"))

    learned = next(e for e in events if e["event"] == "codelet_learning" and e["cycle"] > 0)
    browser.find_element(By.CSS_SELECTOR, f'#timeline .cycle[data-cycle="{learned["cycle"]}"]').click()
    rows = browser.find_element(By.ID, "learning").find_element(By.XPATH, "following-sibling::table[1]") \
        .find_elements(By.CSS_SELECTOR, "tbody tr")
    cells = [[td.text for td in r.find_elements(By.TAG_NAME, "td")] for r in rows]
    d = learned["data"]
    assert [str(learned["tick"]), learned["module"], f'codelet {d["codelet"]}',
            f'{d["before"]:.3f} → {d["base_level"]:.3f}'] in cells
