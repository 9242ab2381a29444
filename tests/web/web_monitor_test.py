#!/usr/bin/python3
"""The web view of `ddmr monitor --web` in a real browser (Debian's chromium, headless,
through chromedriver and python3-selenium), and the terminal view of `ddmr monitor` on a
pseudo-terminal, both against `ddmr run` on the simulated robot:

- the page lists the robot, its trace (the path plot's point count) grows, its error field
  changes;
- a second robot appears in both views when it starts, and is marked gone when it is stopped;
- the first one is marked gone (done) when its run completes;
- screenshots are saved to --out (web-monitor.png mid-run, web-monitor-done.png at the end);
- under DDS Security a web monitor with the monitor's identity (`ddmr keys`) lists a secured
  robot, and one without it lists nothing (its /api/robots, the same roster as the page's).

Every wait is on a condition with a generous deadline. Usage:
  web_monitor_test.py --ddmr BUILD/app/ddmr --source SRC --out DIR
"""
import argparse
import json

import numpy
import os
import pty
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

from selenium import webdriver
from selenium.common.exceptions import TimeoutException, WebDriverException
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

DEADLINE_S = 90

parser = argparse.ArgumentParser()
parser.add_argument("--ddmr", required=True)
parser.add_argument("--source", required=True)
parser.add_argument("--out", required=True)
args = parser.parse_args()

os.makedirs(args.out, exist_ok=True)
work = tempfile.mkdtemp(prefix="ddmr-web-")
domain = 170 + os.getpid() % 20  # this test's range: docs/testing.md, "DDS domains"
alpha, beta = f"web-alpha-{os.getpid()}", f"web-beta-{os.getpid()}"
print(f"domain {domain}, robots {alpha} and {beta}, output in {args.out}", flush=True)
processes = []
driver = None


def fail(message):
    print(f"FAIL: {message}", flush=True)
    for name in sorted(os.listdir(work)):
        if name.endswith(".log"):
            with open(os.path.join(work, name), errors="replace") as f:
                print(f"--- {name}\n" + "".join(f.readlines()[-25:]), flush=True)
    if driver is not None:
        try:
            driver.save_screenshot(os.path.join(args.out, "failure.png"))
            with open(os.path.join(args.out, "failure.html"), "w") as f:
                f.write(driver.page_source)
        except WebDriverException:
            pass
    sys.exit(1)


def config(robot_id, security=""):
    """config/sim.yaml on this test's domain, as robot `robot_id`."""
    with open(os.path.join(args.source, "config/sim.yaml")) as f:
        text = f.read()
    if "\nrun:\n" not in text:
        fail("config/sim.yaml changed shape: no 'run:' section to put telemetry before")
    text = text.replace("\nrun:\n", f"\ntelemetry:\n  domain_id: {domain}\n  robot_id: {robot_id}\n{security}run:\n", 1)
    path = os.path.join(work, f"{robot_id}.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def start(name, argv, **kw):
    log = open(os.path.join(work, f"{name}.log"), "w")
    p = subprocess.Popen(argv, stdout=kw.pop("stdout", log), stderr=log, stdin=subprocess.DEVNULL, **kw)
    processes.append(p)
    return p


def wait(what, condition, timeout=DEADLINE_S):
    try:
        return WebDriverWait(driver, timeout, poll_frequency=0.1).until(lambda d: condition())
    except TimeoutException:
        fail(f"after {timeout} s: {what}")


def web_monitor(name, *extra):
    """Starts `ddmr monitor --web 127.0.0.1:0` on this test's domain; returns its URL."""
    p = start(name, [args.ddmr, "monitor", "--web", "127.0.0.1:0", "--domain", str(domain), *extra],
              stdout=subprocess.PIPE, text=True)
    ready, _, _ = select.select([p.stdout], [], [], DEADLINE_S)
    line = p.stdout.readline() if ready else ""
    match = re.search(r"serving (http://127\.0\.0\.1:\d+/)", line)
    if not match:
        fail(f"{name} printed no URL: {line!r}")
    print(f"ok: {line.strip()}", flush=True)
    return match.group(1)


def api_robots(url):
    return {r["robot"]: r for r in json.load(urllib.request.urlopen(url + "api/robots", timeout=30))["robots"]}


def poll(what, condition, timeout=DEADLINE_S):
    """For the checks without a browser: polls `condition` every 0.1 s until `timeout`."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            fail(f"after {timeout} s: {what}")
        time.sleep(0.1)


def row(robot_id):
    """The robot's table row, read in one step (the page rebuilds the table twice a second)."""
    return driver.execute_script("""
        const tr = [...document.querySelectorAll('#robots tbody tr')].find(r => r.dataset.robot === arguments[0]);
        return tr ? {gone: tr.dataset.gone, state: tr.dataset.state, text: tr.textContent,
                     cls: tr.className} : null;""", robot_id)


def live(robot_id, state=None):
    r = row(robot_id)
    return r is not None and r["gone"] == "false" and (state is None or r["state"] == state)


try:
    # The web monitor, on a port the system picks; it prints the URL.
    url = web_monitor("web-monitor")
    roster = json.load(urllib.request.urlopen(url + "api/robots", timeout=30))
    if roster["type"] != "roster" or roster["domain"] != domain or roster["robots"] != []:
        fail(f"/api/robots before any robot: {roster}")

    # The terminal view, on a pseudo-terminal (it draws its live view only on a terminal).
    master, slave = pty.openpty()
    terminal = start("terminal-monitor", [args.ddmr, "monitor", "--domain", str(domain), "--timeout", "120"],
                     stdout=slave)
    os.close(slave)
    screen = {"text": ""}

    def read_terminal():
        buffer = ""
        while True:
            try:
                chunk = os.read(master, 65536).decode(errors="replace")
            except OSError:
                return
            if not chunk:
                return
            buffer += chunk
            frames = buffer.split("\033[H\033[J")
            if len(frames) > 2:
                screen["text"] = frames[-2]  # the last complete frame
                buffer = "\033[H\033[J" + frames[-1]

    threading.Thread(target=read_terminal, daemon=True).start()

    options = Options()
    options.binary_location = "/usr/bin/chromium"
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--no-first-run", f"--user-data-dir={work}/chromium", "--window-size=1100,1500"):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    driver.get(url)
    wait("the page's WebSocket is open",
         lambda: driver.find_element(By.ID, "conn").get_attribute("data-state") == "open")
    print("ok: the page is connected", flush=True)

    # 1. One robot: listed, its trace grows, its error changes.
    start("alpha", [args.ddmr, "run", "--config", config(alpha), "--quiet"])
    wait(f"{alpha} is listed as live", lambda: live(alpha))
    wait(f"{alpha} is selected and tracking",
         lambda: driver.find_element(By.ID, "selected").get_attribute("data-robot") == alpha
         and driver.find_element(By.ID, "run-state").text == "tracking")
    path = driver.find_element(By.ID, "path")
    wait("the trace has points", lambda: int(path.get_attribute("data-points")) > 0)
    first_points = int(path.get_attribute("data-points"))
    wait("the trace grows by 100 points", lambda: int(path.get_attribute("data-points")) >= first_points + 100)
    e_first = driver.find_element(By.ID, "e-mm").text
    wait("the error field changes",
         lambda: driver.find_element(By.ID, "e-mm").text not in (e_first, "-"))
    print(f"ok: {alpha} listed; trace {first_points} -> {path.get_attribute('data-points')} points; "
          f"e {e_first} -> {driver.find_element(By.ID, 'e-mm').text} mm", flush=True)

    # The estimate's 3-sigma position ellipse around the robot: the semi-axes the page drew
    # against numpy's eigen-decomposition of the covariance it drew them from, and the
    # ellipse's colour on the canvas at the end of its major axis (read in one script, between
    # two frames, so the attributes and the pixels are of one drawing).
    wait("the 3-sigma ellipse is drawn", lambda: path.get_attribute("data-ellipse") == "drawn")
    drawn = driver.execute_script("""
        const c = document.getElementById('path'), d = c.dataset;
        const a = +d.ellipseAngleRad, rx = +d.ellipseRxPx;
        // Both ends of the major axis (canvas y points down); those on the canvas.
        const ends = [1, -1].map(k => [Math.round(+d.ellipseCx + k * rx * Math.cos(a)),
                                       Math.round(+d.ellipseCy - k * rx * Math.sin(a))])
            .filter(([x, y]) => x >= 3 && y >= 3 && x < c.width - 3 && y < c.height - 3);
        const g = c.getContext('2d');
        return {d: Object.assign({}, d),
                ends: ends.map(([x, y]) => Array.from(g.getImageData(x - 2, y - 2, 5, 5).data))};""")
    d = drawn["d"]
    cov = numpy.array([[float(d["covXx"]), float(d["covXy"])], [float(d["covXy"]), float(d["covYy"])]])
    eig = numpy.linalg.eigvalsh(cov)  # ascending
    major_mm, minor_mm = 3e3 * numpy.sqrt(max(eig[1], 0.0)), 3e3 * numpy.sqrt(max(eig[0], 0.0))
    if not (0 < major_mm < 1e3) or abs(float(d["ellipseMajorMm"]) - major_mm) > 1e-6 * major_mm \
            or abs(float(d["ellipseMinorMm"]) - minor_mm) > 1e-6 * major_mm:
        fail(f"the 3-sigma ellipse: drawn {d}, numpy's semi-axes {major_mm:.6f} mm, {minor_mm:.6f} mm")
    def orange(px):
        return sum(1 for i in range(0, len(px), 4)
                   if px[i] > 200 and 60 < px[i + 1] < 170 and px[i + 2] < 90 and px[i + 3] > 100)
    if not drawn["ends"] or not all(orange(px) for px in drawn["ends"]):
        fail(f"no ellipse colour at an end of its major axis on the canvas: {drawn['ends']}, drawn {d}")
    print(f"ok: the 3-sigma ellipse {float(d['ellipseMajorMm']):.3f} x {float(d['ellipseMinorMm']):.3f} mm "
          f"(drawn x{d['ellipseScale']}) as numpy's {major_mm:.3f} x {minor_mm:.3f} mm; "
          f"its colour at {len(drawn['ends'])} end(s) of its major axis", flush=True)

    # 2. A second robot appears, then is marked gone when stopped.
    second = start("beta", [args.ddmr, "run", "--config", config(beta), "--quiet"])
    wait(f"{beta} appears", lambda: live(beta, "tracking"))
    wait(f"the terminal view lists {alpha} and {beta}",
         lambda: re.search(rf"^{alpha} +tracking ", screen["text"], re.M)
         and re.search(rf"^{beta} +tracking ", screen["text"], re.M))
    print(f"ok: {beta} appeared on the page and on the terminal", flush=True)
    second.send_signal(signal.SIGINT)
    if second.wait(timeout=DEADLINE_S) != 130:
        fail(f"{beta} exited {second.returncode} on SIGINT, not 130")
    wait(f"{beta} is marked gone", lambda: row(beta)["gone"] == "true" and "gone (stopped)" in row(beta)["text"]
         and "gone" in row(beta)["cls"].split())
    wait(f"{alpha} is still live", lambda: live(alpha, "tracking"))
    wait(f"the terminal view marks {beta} gone",
         lambda: re.search(rf"^{beta} +stopped .*gone \(stopped\)", screen["text"], re.M)
         and re.search(rf"^{alpha} +tracking ", screen["text"], re.M))
    driver.save_screenshot(os.path.join(args.out, "web-monitor.png"))
    with open(os.path.join(args.out, "terminal-monitor.txt"), "w") as f:
        f.write(screen["text"])
    print(f"ok: {beta} marked gone (stopped) on the page and on the terminal; screenshot saved", flush=True)

    # 3. The first run completes: gone (done), its whole path drawn.
    wait(f"{alpha} is marked gone (done)", lambda: "gone (done)" in row(alpha)["text"], timeout=180)
    roster = json.load(urllib.request.urlopen(url + "api/robots", timeout=30))
    states = {r["robot"]: (r["gone"], r["gone_reason"]) for r in roster["robots"]}
    if states.get(alpha) != (True, "done") or states.get(beta) != (True, "stopped"):
        fail(f"/api/robots at the end: {states}")
    driver.save_screenshot(os.path.join(args.out, "web-monitor-done.png"))
    print(f"ok: {alpha} gone (done) with {path.get_attribute('data-points')} trace points; /api/robots agrees; "
          f"web: {roster['web']}", flush=True)

    # 4. Under DDS Security: the monitor's identity reads a secured robot; no identity, nothing.
    keystore = os.path.join(work, "keys")
    secured_id = f"web-secured-{os.getpid()}"
    for argv in (["create"], ["enclave", "robot1", "--role", "robot", "--robot-id", secured_id],
                 ["enclave", "mon1", "--role", "monitor"]):
        keys = subprocess.run([args.ddmr, "keys", *argv, "--keystore", keystore], capture_output=True, text=True)
        if keys.returncode != 0:
            fail(f"ddmr keys {' '.join(argv)}: {keys.stderr}")
    start("secured", [args.ddmr, "run", "--quiet", "--config",
                      config(secured_id, f"  security:\n    keystore: {keystore}\n    enclave: robot1\n")])
    secured_url = web_monitor("secured-monitor", "--keystore", keystore, "--enclave", "mon1")
    plain_url = web_monitor("plain-monitor")
    poll(f"the secured web monitor lists {secured_id} tracking",
         lambda: (api_robots(secured_url).get(secured_id) or {}).get("run_state") == "tracking")
    seen = api_robots(secured_url)[secured_id]["samples"]
    poll("the secured web monitor reads 100 more samples",
         lambda: api_robots(secured_url)[secured_id]["samples"] >= seen + 100)
    if secured_id in api_robots(plain_url):
        fail(f"a web monitor without an identity listed {secured_id}: {api_robots(plain_url)[secured_id]}")
    print(f"ok: under DDS Security the monitor's identity lists {secured_id} "
          f"({api_robots(secured_url)[secured_id]['samples']} samples); without one, nothing", flush=True)
    print("1 passed, 0 failed")
finally:
    if driver is not None:
        driver.quit()
    for p in processes:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    for p in processes:
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
    shutil.rmtree(work, ignore_errors=True)
