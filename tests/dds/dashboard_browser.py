#!/usr/bin/env python3
"""The dashboard in a real browser (headless Debian chromium through chromium-driver and
python3-selenium), against a live system (tests/dds/test_dashboard_browser.sh).

  dashboard_browser.py URL STATUS_CMD CONTROLLER_PID SCREENSHOT
  dashboard_browser.py --replay URL CASE

STATUS_CMD: a shell command printing `aftc-supervisor status --json`. Checks: the page loads with
all three components alive, the plots advance, an inject from the page is acknowledged and shows
up in the plant's truth (the plotted fault) and in `status`, a bad value shows its error, killing
the controller turns its row dead; writes the screenshot. --replay: the report's table, the case
selector, the plots of a case and a zoom (finer buckets of the zoomed range), and an answer held
back until a newer zoom is plotted that does not replace it once handled. Exit 77 without a
browser."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select, WebDriverWait
except ImportError:
    print("SKIP: python3-selenium is not installed")
    sys.exit(77)

CHROMIUM = shutil.which("chromium")
DRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
if not CHROMIUM or not os.path.exists(DRIVER):
    print("SKIP: chromium or chromium-driver is not installed")
    sys.exit(77)


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def ok(msg):
    print(f"ok: {msg}")


def replay(driver, url, case):
    driver.get(url)
    wait(driver, 20, "the report's table lists the cases",
         lambda d: d.execute_script("return document.querySelectorAll('#report tbody tr').length;") >= 2)
    ok("replay: the report's table")
    driver.execute_script(f"const s = document.getElementById('case'); s.value = '{case}'; s.dispatchEvent(new Event('change'));")
    wait(driver, 30, f"the plots show case {case}",
         lambda d: d.execute_script(f"return shownCase === '{case}' && rows.length > 100 && charts[0].numRows() === rows.length && rows[0][0] < 0.1;"))
    ok(f"replay: case {case} plotted ({driver.execute_script('return rows.length;')} buckets)")
    driver.execute_script("zoomTo(2, 3, null);")  # what a drag over a plot calls
    wait(driver, 30, "the zoom loads finer buckets of 2..3 s",
         lambda d: d.execute_script(f"return shownCase === '{case}' && rows.length > 100 && rows[0][0] >= 1.99 && rows[rows.length - 1][0] <= 3.01;"))
    ok("replay: zoomed to 2..3 s with finer buckets")
    # An answer that comes late does not replace a newer one: the whole case is asked for with
    # its answer held back until released here, then a zoom is asked for; the zoom is plotted
    # while the held answer is still pending, and stays once the held answer has been handled.
    driver.execute_script("""
        const realFetch = window.fetch;
        window.lateAnswer = { state: 'asked', release: null };
        window.fetch = (path, options) => realFetch(path, options).then((r) => {
          if (path.includes('&t0=')) return r;
          return new Promise((done) => {
            window.lateAnswer.state = 'held';
            window.lateAnswer.release = () => {
              window.lateAnswer.state = 'released';
              const json = r.json.bind(r);
              // Once its body is read the page's handler runs in the same turn: the next task
              // sees it done.
              r.json = () => json().then((b) => { setTimeout(() => { window.lateAnswer.state = 'handled'; }, 0); return b; });
              done(r);
            };
          });
        });
        const s = document.getElementById('case'); s.dispatchEvent(new Event('change'));
        zoomTo(1, 2, null);""")
    zoomed = "rows.length > 100 && rows[0][0] >= 0.99 && rows[rows.length - 1][0] <= 2.01"
    wait(driver, 30, "the zoom to 1..2 s is plotted", lambda d: d.execute_script(f"return {zoomed};"))
    wait(driver, 30, "the server answers the whole case (held back)",
         lambda d: d.execute_script("return window.lateAnswer.state;") == "held")
    if not driver.execute_script(f"return {zoomed};"):
        fail("the zoom to 1..2 s is gone before the held answer was released")
    ok("replay: the zoom is plotted while the answer of the whole case is still held back")
    driver.execute_script("window.lateAnswer.release();")
    wait(driver, 30, "the page handles the released answer of the whole case",
         lambda d: d.execute_script("return window.lateAnswer.state;") == "handled")
    if not driver.execute_script(f"return {zoomed};"):
        fail("a late answer (the whole case) replaced the newer zoom to 1..2 s")
    ok("replay: a late answer does not replace the newer zoom")


def main(url, status_cmd, controller_pid, screenshot):
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1600,1060"):
        opts.add_argument(a)
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    try:
        if url == "--replay":
            replay(driver, status_cmd, controller_pid)
        else:
            run(driver, url, status_cmd, int(controller_pid), screenshot)
    finally:
        driver.quit()


def wait(driver, seconds, what, pred):
    try:
        return WebDriverWait(driver, seconds, poll_frequency=0.05).until(lambda d: pred(d))
    except Exception as e:
        print(f"page: mode '{text_of(driver, 'mode')}', link '{text_of(driver, 'link')}', result '{text_of(driver, 'result')}'",
              file=sys.stderr)
        fail(f"{what} (not within {seconds} s: {type(e).__name__} {e})")


# The page rebuilds the health table 4 times a second: read it in one script call, never
# through element handles that go stale between two calls.
def row_class(driver, name):
    return driver.execute_script(f"const r = document.getElementById('row-{name}'); return r ? r.className : null;")


def text_of(driver, element_id):
    return driver.execute_script(f"const e = document.getElementById('{element_id}'); return e ? e.textContent : null;")


def plotted_time(driver):
    """The time of the newest point drawn in the first plot, None before the first redraw."""
    return driver.execute_script("const g = charts[0]; const n = g ? g.numRows() : 0; return n ? g.getValue(n - 1, 0) : null;")


def run(driver, url, status_cmd, controller_pid, screenshot):
    driver.get(url)
    wait(driver, 20, "the health table shows plant, observer and controller alive",
         lambda d: all(row_class(d, n) == "alive" for n in ("plant", "observer", "controller")))
    ok("the page loads; plant, observer and controller alive")
    t1 = wait(driver, 10, "the plots show a time", plotted_time)
    start = time.monotonic()
    # Redraws come at most 10 times a second, less often when they are costly (a busy machine).
    wait(driver, 10, f"the plots advance from t = {t1:.2f} s", lambda d: (plotted_time(d) or 0) > t1 + 0.1)
    t2 = plotted_time(driver)
    ok(f"the plots advance (t = {t1:.2f} -> {t2:.2f} s in {time.monotonic() - start:.1f} s; "
       f"{driver.execute_script('return redrawStats.count;')} redraws so far, the last took "
       f"{driver.execute_script('return redrawStats.lastMs;'):.1f} ms)")
    n_points = driver.execute_script("return charts[0].numRows();")
    if n_points < 100:
        fail(f"the fault plot has {n_points} points")

    form = driver.find_element(By.ID, "inject-form")
    Select(form.find_element(By.NAME, "actuator")).select_by_visible_text("front")
    Select(form.find_element(By.NAME, "kind")).select_by_visible_text("offset")
    value = form.find_element(By.NAME, "value")
    value.clear()
    value.send_keys("250")
    driver.find_element(By.ID, "inject").click()
    wait(driver, 30, "the page shows the plant's acknowledgement",
         lambda d: "accepted by the plant" in text_of(d, "result"))
    ok(f"inject from the page: '{text_of(driver, 'result')}'")
    # The plotted truth: the newest bucket of the front fault at 250 N.
    wait(driver, 5, "the plant's truth (fault plot) shows 250 N front",
         lambda d: d.execute_script("const r = rows[rows.length - 1]; return r && Math.abs(r[4] - 250) < 1e-6;"))
    ok("the plant's truth in the fault plot: 250 N front")
    status = json.loads(subprocess.run(status_cmd, shell=True, capture_output=True, text=True, check=True).stdout)
    plant = status["components"]["plant"]
    if abs(plant["fault_n"][0] - 250) > 1e-6 or not plant["last_fault_command"]["accepted"]:
        fail(f"status does not show the page's fault: {plant['fault_n']} {plant['last_fault_command']}")
    ok(f"aftc-supervisor status: fault {plant['fault_n'][0]} N front, command '{plant['last_fault_command']['id']}'")

    for kind, text, reason in (("offset", "abc", "must be a finite number"), ("loss", "1.5", "effectiveness")):
        Select(form.find_element(By.NAME, "kind")).select_by_visible_text(kind)
        value.clear()
        value.send_keys(text)
        driver.find_element(By.ID, "inject").click()
        wait(driver, 20, f"{kind} {text} shows its error ({reason})",
             lambda d: d.execute_script("return document.getElementById('result').className;") == "error"
             and reason in text_of(d, "result"))
        ok(f"{kind} {text} refused: '{text_of(driver, 'result')}'")
    time.sleep(2)  # the estimate has converged on the plotted fault: the screenshot shows both
    driver.save_screenshot(screenshot)
    if os.path.getsize(screenshot) < 10000:
        fail("the screenshot is nearly empty")
    ok(f"screenshot {screenshot}")

    # The mechanism, not its speed on a busy machine: the row turns dead (nominal 0.6 s of
    # silence + 0.25 s push); the time it took is reported.
    os.kill(controller_pid, signal.SIGKILL)
    killed = time.monotonic()
    wait(driver, 30, "the controller's row turns dead", lambda d: row_class(d, "controller") == "dead")
    ok(f"controller killed: its row dead after {time.monotonic() - killed:.2f} s (nominal 0.85 s)")


if __name__ == "__main__":
    if sys.argv[1] == "--replay":
        main("--replay", sys.argv[2], sys.argv[3], None)
    else:
        main(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4])
