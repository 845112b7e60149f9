#!/usr/bin/env python3
"""report.html in a real browser (headless Chromium through Selenium).

  test_report_html.py TUMBLERIG SOURCE_DIR SCREENSHOT_DIR

Runs a real screening on the simulated rig: the paper's procedure (fixtures/recipes/paper_procedure.json,
two DUTs, Z and Y sweeps of 24 stops) on the paper's rig (fixtures/rigs/paper_sim.json) with the
LSM9DS1's x bias at -1.2 m/s² (beyond its datasheet's ±90 mg), so one socket passes and one fails. The recipe is copied to a file whose
name, and the run's --operator and --lot, hold markup: none of it may become an element or run.
Then it opens the run folder's report.html from the file system and asserts:
  - every plot has data points, and every |g| point (raw, eq. 3, calibrated), every stop mean and
    every rig-check error under a plot is exactly the value report.json holds for it;
  - the fixture grid shows each socket with its report.json verdict;
  - the failed checks come first and match report.json's failed checks;
  - the browser logged no console error, and the page loaded nothing over the network;
  - the injected markup shows as text and did not run.
It saves a screenshot of the page as SCREENSHOT_DIR/report.png (the README's is docs/report.png:
TUMBLERIG_UPDATE_SCREENSHOTS=1 writes it there).
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

FAILS = []


def check(cond, what):
    if not cond:
        FAILS.append(what)
        print("FAIL:", what, file=sys.stderr)


INJECT_OPERATOR = "<script>window.__pwned = 1</script>"
INJECT_LOT = '<img src="x" onerror="window.__pwned = 2">'
INJECT_RECIPE_FILE = "paper<script>window.__pwned=3<.json"


def run_screening(tumblerig, src, tmp):
    recipe = os.path.join(tmp, INJECT_RECIPE_FILE)
    shutil.copy(os.path.join(src, "fixtures/recipes/paper_procedure.json"), recipe)
    rig = json.load(open(os.path.join(src, "fixtures/rigs/paper_sim.json")))
    rig["devices"][1]["bias_mps2"][0] = -1.2  # the LSM9DS1 beyond its ±90 mg: fails bias_x
    rig_path = os.path.join(tmp, "rig.json")
    json.dump(rig, open(rig_path, "w"))
    out = os.path.join(tmp, "run")
    r = subprocess.run([tumblerig, "run", recipe, "--rig", rig_path, "--out", out, "-q",
                        "--serial", "mpu=SN-0001", "--serial", "lsm=SN-0002", "--db", os.path.join(tmp, "line.db"),
                        "--operator", INJECT_OPERATOR, "--lot", INJECT_LOT],
                       capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=600)
    check(r.returncode == 1, f"run exits 1 (a DUT failed): {r.returncode} {r.stdout} {r.stderr}")
    return out


def browser():
    opts = Options()
    for a in ("--headless", "--no-sandbox", "--disable-gpu", "--window-size=1280,2200", "--hide-scrollbars"):
        opts.add_argument(a)
    opts.binary_location = "/usr/bin/chromium"
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)


def floats(elements, attr):
    return [float(e.get_attribute("data-" + attr)) for e in elements]


def same(a, b):
    """Equal lists of numbers, NaN equal to NaN (a figure the schedule could not determine)."""
    return len(a) == len(b) and all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


def check_page(d, out, injected):
    """The run folder `out`'s report.html against its report.json, in the browser `d`."""
    page = os.path.join(out, "report.html")
    check(os.path.isfile(page), f"{page} written beside report.json")
    report = json.load(open(os.path.join(out, "report.json")))
    html_text = open(page, encoding="utf-8").read()
    check("<script" not in html_text, "no <script> in the page (the injected one escaped)")
    check("<img" not in html_text, "no <img> in the page (the injected one escaped)")
    for bad in ("http://", "https://", "src=\"//"):
        check(bad not in html_text.replace('xmlns="http://www.w3.org/2000/svg"', ""), f"no network reference {bad}")
    d.get("file://" + page)
    plots = d.find_elements(By.CSS_SELECTOR, "svg.plot")
    check(len(plots) > 0, "the page has plots")
    for p in plots:
        n = len(p.find_elements(By.CSS_SELECTOR, "circle.pt"))
        check(n > 0, f"plot {p.get_attribute('data-plot')} {p.get_attribute('data-dut')} "
                     f"{p.get_attribute('data-segment')} has data points")

    devices = report["devices"]
    check(len(d.find_elements(By.CSS_SELECTOR, ".fixture-grid .socket")) == len(devices), "one socket per DUT")
    for dev in devices:
        sec = d.find_element(By.CSS_SELECTOR, f"section.dut[data-dut='{dev['id']}']")
        check(sec.get_attribute("data-verdict") == dev["outcome"], f"{dev['id']} verdict {dev['outcome']}")
        sock = d.find_element(By.CSS_SELECTOR, f".fixture-grid .socket[data-dut='{dev['id']}']")
        check(sock.get_attribute("data-verdict") == dev["outcome"], f"{dev['id']} socket verdict")
        check((dev.get("serial") or "no serial") in sock.text, f"{dev['id']} socket shows its serial")
        # Failed checks first, as report.json lists them.
        failed = [c["name"] + "|" + (c["segment"] or "") for c in dev["checks"] if not c["passed"]]
        shown = [r.get_attribute("data-check") + "|" + r.get_attribute("data-segment")
                 for r in sec.find_elements(By.CSS_SELECTOR, "table.failed-checks tr.check")]
        check(shown == failed, f"{dev['id']} failed checks {shown} == {failed}")
        rows = sec.find_elements(By.CSS_SELECTOR, "table.all-checks tr.check")
        check(len(rows) == len(dev["checks"]), f"{dev['id']} all {len(dev['checks'])} checks listed")
        check(same(floats(rows, "value"), [float("nan") if c["value"] is None else c["value"] for c in dev["checks"]]), f"{dev['id']} check values")
        cal = dev.get("calibration", {})
        check(cal.get("fitted") is True, f"{dev['id']} calibrated")
        for s, seg in enumerate(dev["segments"]):
            axis = seg["axis"]
            plot = sec.find_element(By.CSS_SELECTOR, f"svg.plot[data-plot='g-norm'][data-segment='{axis}']")
            angles = [st["angle_deg"] for st in seg["stops"]]
            expected = {
                "raw (eq. 1)": [st["g_norm_mps2"] for st in seg["stops"]],
                "eq. 3 offsets": [st["g_norm_corrected_mps2"] for st in seg["stops"]],
                f"calibrated ({cal['model']})": cal["segments"][s]["g_norm_calibrated_mps2"],
            }
            zoomed = sec.find_element(By.CSS_SELECTOR,
                                      f"svg.plot[data-plot='g-norm-corrected'][data-segment='{axis}']")
            for series, values in expected.items():
                for where in (plot, zoomed) if series != "raw (eq. 1)" else (plot,):
                    pts = where.find_elements(By.CSS_SELECTOR, f"circle.pt[data-series='{series}']")
                    check(floats(pts, "angle") == angles, f"{dev['id']} {axis} {series}: angles")
                    check(floats(pts, "g") == values, f"{dev['id']} {axis} {series}: |g| equals report.json's")
            check(zoomed.find_elements(By.CSS_SELECTOR, "circle.pt[data-series='raw (eq. 1)']") == [],
                  f"{dev['id']} {axis}: the zoomed plot leaves eq. 1 out")
            g_local = report["gravity"]["value_mps2"] if "gravity" in report else None
            level = plot.find_elements(By.CSS_SELECTOR, "line.level")
            check(len(level) == 1 and (g_local is None or float(level[0].get_attribute("data-y")) == g_local),
                  f"{dev['id']} {axis}: g_local reference line")
            check(len(plot.find_elements(By.CSS_SELECTOR, "rect.band")) == 1, f"{dev['id']} {axis}: tolerance band")
            means = sec.find_element(By.CSS_SELECTOR, f"svg.plot[data-plot='axis-means'][data-segment='{axis}']")
            for k, name in enumerate("xyz"):
                pts = means.find_elements(By.CSS_SELECTOR, f"circle.pt[data-series='{name}']")
                check(floats(pts, "a") == [st["mean_mps2"][k] for st in seg["stops"]],
                      f"{dev['id']} {axis} stop means {name}")
            check(len(means.find_elements(By.CSS_SELECTOR, "polyline[data-series^='model ']")) == 3,
                  f"{dev['id']} {axis}: the model's curve per axis")

    rc = report["rig_check"]
    plot = d.find_element(By.CSS_SELECTOR, "svg.plot[data-plot='rig-check']")
    for axis in ("Z", "Y"):
        pts = plot.find_elements(By.CSS_SELECTOR, f"circle.pt[data-series='sweep {axis}']")
        check(floats(pts, "error") == [s["error_deg"] for s in rc["stops"] if s["segment"] == axis],
              f"rig check errors of sweep {axis}")

    # The injected markup is text on the page, and nothing of it ran.
    body = d.find_element(By.TAG_NAME, "body").text
    if injected:
        check(INJECT_OPERATOR in body, "the operator shows as text")
        check(INJECT_LOT in body, "the lot shows as text")
        check(INJECT_RECIPE_FILE in body, "the recipe file shows as text")
    check(d.execute_script("return typeof window.__pwned") == "undefined", "no injected script ran")
    check(d.execute_script("return document.querySelectorAll('script, img, iframe').length") == 0,
          "no script, img or iframe elements")

    errors = [e for e in d.get_log("browser") if e.get("level") in ("SEVERE", "ERROR")]
    check(errors == [], f"no console errors: {errors}")
    requests = [json.loads(e["message"])["message"] for e in d.get_log("performance")]
    urls = [m["params"]["request"]["url"] for m in requests if m.get("method") == "Network.requestWillBeSent"]
    check(all(u.startswith("file://") for u in urls), f"only the file itself is loaded: {urls}")



def analyze(tumblerig, src, tmp, run):
    """`tumblerig analyze` of the run's capture: its own report.html beside its report.json."""
    out = os.path.join(tmp, "analyze")
    r = subprocess.run([tumblerig, "analyze", os.path.join(run, "capture.csv"), "--recipe",
                        os.path.join(tmp, INJECT_RECIPE_FILE), "--out", out, "-q"],
                       capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=600)
    check(r.returncode == 1, f"analyze exits 1 (a DUT failed): {r.returncode} {r.stdout} {r.stderr}")
    return out


def main():
    tumblerig, src, shots = sys.argv[1:4]
    with tempfile.TemporaryDirectory() as tmp:
        out = run_screening(tumblerig, src, tmp)
        analysed = analyze(tumblerig, src, tmp, out)
        d = browser()
        try:
            check_page(d, analysed, False)
            check_page(d, out, True)  # last: the screenshot is of the run's page
            os.makedirs(shots, exist_ok=True)
            if os.environ.get("TUMBLERIG_UPDATE_SCREENSHOTS") == "1":
                shots = os.path.join(src, "docs")
                os.makedirs(shots, exist_ok=True)
            d.set_window_size(1280, 2200)
            check(d.save_screenshot(os.path.join(shots, "report.png")), "screenshot saved")
            print("screenshot:", os.path.join(shots, "report.png"))
        finally:
            d.quit()
    if FAILS:
        print(f"{len(FAILS)} failed", file=sys.stderr)
        return 1
    print("report.html: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
