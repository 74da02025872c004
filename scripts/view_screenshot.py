#!/usr/bin/python3
"""Screenshot of the interactive view of a results folder (docs/figures/view.png).

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/view_screenshot.py DIR OUT.png
           [--time 1.0] [--run all]

Writes DIR's view (coop.write_view) to a temporary page, opens it in headless Chromium
(Debian's chromium, chromium-driver, python3-selenium; SwiftShader WebGL, network off), moves
the slider to ``--time`` [s], selects ``--run`` (a run name, or "all" side by side) and saves a
screenshot of the viewer (canvas, controls and values).
"""

import argparse
import shutil
import tempfile
from pathlib import Path

import coop
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.support.ui import Select, WebDriverWait


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("dir")
    parser.add_argument("out")
    parser.add_argument("--time", type=float, default=1.0)
    parser.add_argument("--run", default="all")
    args = parser.parse_args()

    tmp = Path(tempfile.mkdtemp(prefix="coop-view-shot-"))
    try:
        page = coop.write_view(args.dir, tmp / "view.html")
        options = webdriver.ChromeOptions()
        options.binary_location = "/usr/bin/chromium"
        for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                    "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                    "--window-size=1300,900", "--force-device-scale-factor=1",
                    "--host-resolver-rules=MAP * ~NOTFOUND", f"--user-data-dir={tmp / 'p'}"):
            options.add_argument(arg)
        driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
        try:
            driver.get(page.resolve().as_uri())
            WebDriverWait(driver, 30).until(lambda d: d.execute_script(
                "return document.getElementById('coop-view').dataset.ready === '1';"))
            names = driver.execute_script("return coopView.runs;")
            value = "all" if args.run == "all" else str(names.index(args.run))
            Select(driver.find_element("css selector", "#coop-view [data-role=run]")
                   ).select_by_value(value)
            frame = driver.execute_script(
                "var t = coopView.times, k = 0;"
                "while (k + 1 < t.length && t[k + 1] <= arguments[0] + 1e-9) { k++; }"
                "return k;", args.time)
            driver.execute_script(
                "var s = document.querySelector('#coop-view [data-role=time]');"
                "s.value = String(arguments[0]); s.dispatchEvent(new Event('input'));", frame)
            driver.find_element("id", "coop-view").screenshot(args.out)
        finally:
            driver.quit()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
