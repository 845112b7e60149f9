#!/usr/bin/env python3
"""The operator panel (`tumblerig serve`) in a real browser: Debian's headless Chromium driven by
Selenium. A barcode scanner is a keyboard: each serial is typed into whatever has focus and ended
with Enter. Asserted from the page's DOM: focus moves socket to socket, the server's serial rule
answers a bad scan, Start (space bar) runs the fixture with live progress and no reload, a large
PASS/FAIL per socket with a simulated bad part FAIL on the check named after its defect, and Stop
mid-run ends ABORTED with the motor disabled (report.json's motion block).

With TUMBLERIG_UPDATE_SCREENSHOTS=1 the screenshots go to docs/ (the README shows them); else to
the test's scratch folder. Usage: test_panel.py TUMBLERIG_BINARY SOURCE_DIR
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

from selenium import webdriver
from selenium.common.exceptions import NoAlertPresentException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import WebDriverWait

BINARY, SOURCE = sys.argv[1], sys.argv[2]
LABELS = ["A1", "A2", "A3", "A4", "B1", "B2", "B3", "B4"]
BAD_SOCKET = "B2"  # its simulated part has its z axis stuck: stuck_z fails


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def write_inputs(folder, samples):
    """eol_8dut with a serial pattern, a fixture of labelled sockets and one bad part."""
    with open(os.path.join(SOURCE, "fixtures/recipes/eol_8dut.json")) as f:
        recipe = json.load(f)
    recipe.pop("$schema", None)
    recipe["name"] = "panel_demo"
    recipe["capture"]["samples"] = samples
    recipe["dut"] = {"serial_pattern": "^SN-[0-9]{6}$", "part_number": "ACC-9250/9DS1"}
    rig = {"kind": "sim", "station": "eol-panel-1", "seed": 2026, "devices": [], "sockets": []}
    for i, d in enumerate(recipe["devices"]):
        dev = {"bus": d["bus"], "address": d["address"], "model": d["model"]}
        if LABELS[i] == BAD_SOCKET:
            dev["faults"] = {"stuck": {"axis": "z", "value_mps2": 0.5}}
        rig["devices"].append(dev)
        rig["sockets"].append({"bus": d["bus"], "address": d["address"], "label": LABELS[i], "number": i + 1})
    paths = (os.path.join(folder, "recipe-%d.json" % samples), os.path.join(folder, "rig.json"))
    for p, j in zip(paths, (recipe, rig)):
        with open(p, "w") as f:
            json.dump(j, f, indent=2)
    return paths


class Panel:
    def __init__(self, folder, recipe, rig):
        self.folder, self.port = folder, free_port()
        self.url = "http://127.0.0.1:%d/" % self.port
        self.log = open(os.path.join(folder, "serve-%d.log" % self.port), "w")
        self.proc = subprocess.Popen([BINARY, "serve", "--recipe", recipe, "--rig", rig, "--listen",
                                      "127.0.0.1:%d" % self.port, "-q"], cwd=folder, stdout=self.log,
                                     stderr=subprocess.STDOUT)
        for _ in range(200):
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.2).close()
                return
            except OSError:
                time.sleep(0.05)
        raise RuntimeError("the panel did not listen")

    def close(self):
        self.proc.terminate()
        self.proc.wait(timeout=30)
        self.log.close()


def browser():
    o = webdriver.ChromeOptions()
    for a in ("--headless", "--no-sandbox", "--disable-gpu", "--window-size=1400,1050"):
        o.add_argument(a)
    o.binary_location = "/usr/bin/chromium"
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


class PanelInTheBrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="tumblerig-browser-")
        cls.shots = os.path.join(SOURCE, "docs") if os.environ.get("TUMBLERIG_UPDATE_SCREENSHOTS") == "1" else cls.folder
        cls.driver = browser()

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        shutil.rmtree(cls.folder, ignore_errors=True)

    def scan(self, serial):
        """What a scanner does: type into the focused element, then Enter."""
        self.driver.switch_to.active_element.send_keys(serial, Keys.ENTER)

    def wait(self, cond, timeout=180):
        return WebDriverWait(self.driver, timeout, poll_frequency=0.1).until(lambda d: cond())

    def js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def test_a_run_from_scans_to_verdicts(self):
        recipe, rig = write_inputs(self.folder, 200)
        panel = Panel(self.folder, recipe, rig)
        d = self.driver
        try:
            d.get(panel.url)
            self.wait(lambda: d.find_element(By.ID, "phase").text == "ready", 20)
            inputs = d.find_elements(By.CSS_SELECTOR, "input.serial")
            self.assertEqual([i.get_attribute("data-socket") for i in inputs], LABELS)
            self.js("window.__notReloaded = true;")
            inputs[0].click()
            # A misread: refused by the server with run's message, shown as text, never run as script.
            self.scan("<script>alert(1)</script>")
            hint = inputs[0].find_element(By.XPATH, "following-sibling::div[@class='hint']")
            self.wait(lambda: hint.text != "", 10)
            self.assertIn('serial "<script>alert(1)</script>" is not a serial', hint.text)
            self.assertIn("bad", inputs[0].get_attribute("class"))
            self.assertEqual(len(d.find_elements(By.TAG_NAME, "script")), 1)
            with self.assertRaises(NoAlertPresentException):
                d.switch_to.alert.text
            self.assertEqual(d.switch_to.active_element.get_attribute("data-socket"), "A2")
            inputs[0].clear()
            inputs[0].click()
            serials = {}
            for k, label in enumerate(LABELS):
                self.assertEqual(d.switch_to.active_element.get_attribute("data-socket"), label)
                serials[label] = "SN-%06d" % (202600 + k)
                self.scan(serials[label])
            self.assertEqual(d.switch_to.active_element.get_attribute("id"), "start")
            self.wait(lambda: all("ok" in i.get_attribute("class") for i in inputs), 10)
            d.save_screenshot(os.path.join(self.shots, "panel-idle.png"))

            # Every value the stop counter shows, as the events change it.
            self.js("window.__stops = []; new MutationObserver(() => window.__stops.push("
                    "document.getElementById('stopno').textContent)).observe(document.getElementById('stopno'),"
                    " {childList: true, characterData: true, subtree: true});")
            # Start by the space bar (focus not in a text field).
            self.js("document.activeElement.blur();")
            ActionChains(d).send_keys(" ").perform()
            self.wait(lambda: d.find_element(By.TAG_NAME, "body").get_attribute("data-phase") == "running", 20)
            self.wait(lambda: d.find_element(By.TAG_NAME, "body").get_attribute("data-phase") == "finished")
            seen = set(self.js("return window.__stops;"))
            self.assertGreaterEqual(len(seen), 5, "too little live progress seen: %s" % seen)
            self.assertTrue(self.js("return window.__notReloaded === true;"), "the page was reloaded")
            self.wait(lambda: len(d.find_elements(By.CSS_SELECTOR, "#results .verdict")) == 8, 20)
            self.assertEqual(d.find_element(By.ID, "dialtext").text, "345°")  # the last stop of the Y sweep
            self.assertIn("rotate(345 100 100)", d.find_element(By.ID, "needle").get_attribute("transform"))

            shown = {v.get_attribute("data-socket"): v for v in d.find_elements(By.CSS_SELECTOR, "#results .verdict")}
            self.assertEqual(sorted(shown), sorted(LABELS))
            folder = os.path.join(self.folder, "runs", sorted(os.listdir(os.path.join(self.folder, "runs")))[-1])
            with open(os.path.join(folder, "report.json")) as f:
                report = json.load(f)
            for dev in report["devices"]:
                v = shown[dev["socket"]["label"]]
                self.assertEqual(v.get_attribute("data-outcome"), dev["outcome"], dev["socket"]["label"])
                self.assertEqual(v.find_element(By.CLASS_NAME, "big").text, dev["outcome"])
                self.assertEqual(v.find_element(By.CLASS_NAME, "serial").text, serials[dev["socket"]["label"]])
                self.assertEqual(dev["serial"], serials[dev["socket"]["label"]])
            self.assertEqual(shown[BAD_SOCKET].get_attribute("data-outcome"), "FAIL")
            failed = [li.text for li in shown[BAD_SOCKET].find_elements(By.CSS_SELECTOR, "li.failed-check")]
            self.assertTrue(any(t.startswith("stuck_z ") for t in failed), failed)
            for label in LABELS:
                if label != BAD_SOCKET:
                    self.assertEqual(shown[label].get_attribute("data-outcome"), "PASS", label)
            # The same outputs as `tumblerig run`: report, capture, per-DUT records.
            self.assertTrue(os.path.isfile(os.path.join(folder, "capture.csv")))
            self.assertEqual(len(os.listdir(os.path.join(folder, "duts"))), 8)
            # The last runs, with a link into the run folder.
            link = d.find_element(By.CSS_SELECTOR, "#runs tr.run a")
            self.assertIn("/runs/" + os.path.basename(folder) + "/", link.get_attribute("href"))
            hrefs = [a.get_attribute("href") for a in d.find_elements(By.CSS_SELECTOR, "#runs tr.run a")]
            self.assertIn(panel.url + "runs/" + os.path.basename(folder) + "/report.html", hrefs)
            # This shift's yield, from the results store the run wrote (./tumblerig.db beside runs/),
            # equals `tumblerig yield` for this station since midnight UTC.
            self.wait(lambda: d.find_elements(By.ID, "yield-table"), 10)
            cell = {td.get_attribute("data-k"): td for td in d.find_elements(By.CSS_SELECTOR, "#yield-table td")}
            today = time.strftime("%Y-%m-%d", time.gmtime())
            cli = json.loads(subprocess.run([BINARY, "yield", "--json", "--db", os.path.join(self.folder, "tumblerig.db"),
                                             "--station", "eol-panel-1", "--since", today],
                                            check=True, capture_output=True, text=True).stdout)
            for k in ("tested", "tests", "passed", "failed", "error"):
                self.assertEqual(int(cell[k].text), cli[k], k)
            self.assertEqual((cli["tested"], cli["failed"]), (8, 1))
            self.assertAlmostEqual(float(cell["fpy"].get_attribute("data-v")), cli["fpy"], places=12)
            top = ", ".join("%s (%d)" % (p["check"], p["count"]) for p in cli["pareto"][:3])
            self.assertIn("Failing most: " + top, d.find_element(By.ID, "yield").text)
            d.set_window_size(1400, 1500)  # the whole page: verdicts with their failing checks
            d.execute_script("window.scrollTo(0, 0);")
            d.save_screenshot(os.path.join(self.shots, "panel-verdicts.png"))
            d.set_window_size(1400, 1050)
            errors = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
            self.assertEqual(errors, [])
        finally:
            panel.close()

    def test_stop_mid_run_is_aborted_with_the_motor_disabled(self):
        recipe, rig = write_inputs(self.folder, 20000)
        panel = Panel(self.folder, recipe, rig)
        d = self.driver
        try:
            d.get(panel.url)
            self.wait(lambda: d.find_element(By.ID, "phase").text == "ready", 20)
            d.find_elements(By.CSS_SELECTOR, "input.serial")[0].click()
            for k in range(8):
                self.scan("SN-%06d" % (300000 + k))
            d.find_element(By.ID, "start").click()
            self.wait(lambda: d.find_element(By.ID, "stopno").text not in ("", "–"), 120)
            d.find_element(By.ID, "stop").click()
            self.wait(lambda: d.find_element(By.TAG_NAME, "body").get_attribute("data-phase") == "finished", 120)
            self.wait(lambda: d.find_elements(By.ID, "run-outcome"), 20)
            self.assertEqual(d.find_element(By.ID, "run-outcome").get_attribute("data-outcome"), "ABORTED")
            runs = os.path.join(self.folder, "runs")
            newest = sorted(os.listdir(runs))[-1]
            with open(os.path.join(runs, newest, "report.json")) as f:
                report = json.load(f)
            self.assertEqual(report["outcome"], "ABORTED")
            self.assertIs(report["motion"]["table"]["enabled_at_end"], False)
            self.assertIn(newest, d.find_element(By.ID, "run-outcome").text)
        finally:
            panel.close()


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
