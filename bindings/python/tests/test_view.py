"""coop.view: the interactive 3D view in report.html and `coop view`, in headless Chromium.

The results are the paper's scenario over its whole horizon (4 s recorded every 1 ms), so that
the report's size bound is checked where it matters. The browser tests use Debian's chromium,
chromium-driver and python3-selenium (scripts/setup), software WebGL (SwiftShader) and the
network switched off (DevTools offline emulation, every host resolved to nothing, a dead proxy).
"""

import io
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
BUILD = pathlib.Path(os.environ.get("COOP_BUILD_DIR", ROOT / "build"))
PYDIR = BUILD / "python"
if (PYDIR / "coop").is_dir() and str(PYDIR) not in sys.path:
    sys.path.insert(0, str(PYDIR))

import coop  # noqa: E402
from coop import figures, view  # noqa: E402
from PIL import Image, ImageChops  # noqa: E402

from support import read_csv  # noqa: E402

PAPER = ROOT / "scenarios" / "paper.yaml"
COOP = BUILD / "bin" / "coop"
RUNS = ["object_space", "joint_space", "object_space_task_spec"]
REPORT_LIMIT = 10e6
"""report.html of the paper's three 4 s runs recorded every 1 ms must stay below 10 MB."""
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


def _env(**extra):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(PYDIR)] + ([env["PYTHONPATH"]]
                                                        if env.get("PYTHONPATH") else []))
    env["MPLBACKEND"] = "Agg"
    env.update(extra)
    return env


def _cli(*args, **env):
    return subprocess.run([str(COOP), *map(str, args)], capture_output=True, text=True,
                          timeout=300, env=_env(**env))


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    """The paper's results folder (4 s, 1 ms) after `coop plot`, and `coop view --out`."""
    assert COOP.is_file(), f"{COOP} not built (set COOP_BUILD_DIR)"
    out = tmp_path_factory.mktemp("view") / "paper"
    proc = _cli("run", PAPER, "--out", out)
    assert proc.returncode == 0, proc.stderr
    proc = _cli("plot", out)
    assert proc.returncode == 0, proc.stderr
    proc = _cli("view", out, "--out", out / "alone.html")
    assert proc.returncode == 0, proc.stderr
    return out


def planar_fk(base, lengths, q):
    """Test-only planar forward kinematics: ndarray (nq+1, 2) of base, joints and tip [m]."""
    pts = [np.array(base[:2], dtype=float)]
    theta = float(base[2])
    for length, qk in zip(lengths, q):
        theta += qk
        pts.append(pts[-1] + length * np.array([math.cos(theta), math.sin(theta)]))
    return np.array(pts)


# ---- the page's data --------------------------------------------------------------------------

def test_view_data_holds_decimated_csv_rows_and_their_kinematics(paper):
    sc = coop.load_scenario(str(paper / "scenario.yaml"))
    runs = figures.load_runs(paper)
    data = view.view_data(runs, sc.arms, sc)
    assert [r["name"] for r in data["runs"]] == RUNS
    assert data["planar"] and data["up"] == [0.0, 1.0, 0.0] and data["object"]["kind"] == "bar"
    for entry in data["runs"]:
        csv = read_csv(paper / f"{entry['name']}.csv")
        assert entry["rows"] == 4001 and entry["stride"] == 10
        rows = np.arange(0, 4001, 10)
        assert len(entry["t"]) == len(rows) == view.MAX_FRAMES + 1
        np.testing.assert_allclose(entry["t"], csv["t"][rows], rtol=1e-6, atol=1e-12)
        h_r = np.column_stack([csv[c] for c in ("h_r_fx", "h_r_fy", "h_r_m")])[rows]
        np.testing.assert_allclose(np.reshape(entry["wrench"], (-1, 3)), h_r, rtol=1e-5,
                                   atol=1e-9)
        err = np.hypot(csv["p_a_ref_x"] - csv["p_a_x"], csv["p_a_ref_y"] - csv["p_a_y"])[rows]
        np.testing.assert_allclose(entry["err"], err, rtol=1e-5, atol=1e-12)
        # Per contact the force on the object: h_1s = ½h_a − h_r, h_2s = ½h_a + h_r (§8).
        f_r = np.column_stack([csv["h_r_fx"], csv["h_r_fy"], 0 * csv["t"]])[rows]
        f_a = np.column_stack([csv["h_a_fx"], csv["h_a_fy"], 0 * csv["t"]])[rows]
        np.testing.assert_allclose(np.reshape(entry["forces"][0], (-1, 3)), 0.5 * f_a - f_r,
                                   rtol=1e-5, atol=1e-9)
        np.testing.assert_allclose(np.reshape(entry["forces"][1], (-1, 3)), 0.5 * f_a + f_r,
                                   rtol=1e-5, atol=1e-9)
        for k, arm in enumerate(sc.arms):
            q = np.column_stack([csv[f"q_{arm.name}_{j + 1}"] for j in range(arm.nq)])[rows]
            points = np.reshape(entry["points"][k], (len(rows), arm.nq + 1, 3))
            assert not points[:, :, 2].any()
            lengths = [link.length for link in arm.links]
            for i in (0, 100, 200, 400):
                np.testing.assert_allclose(points[i, :, :2], planar_fk(arm.base, lengths, q[i]),
                                           atol=2e-6)
            # The tip frame turns about z by base angle + Σq.
            angle = arm.base[2] + q.sum(axis=1)
            quat = np.reshape(entry["tip_quat"][k], (-1, 4))
            np.testing.assert_allclose(quat, np.column_stack(
                [np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)]), atol=2e-6)
        # The object's ends are the tips: their midpoint is the recorded p_a.
        tips = [np.reshape(entry["points"][k], (len(rows), -1, 3))[:, -1] for k in (0, 1)]
        p_a = np.reshape(entry["p"], (-1, 3))
        np.testing.assert_allclose(0.5 * (tips[0] + tips[1]), p_a, atol=2e-6)


def test_decimation_keeps_the_last_row():
    np.testing.assert_array_equal(view.decimation(4001), np.arange(0, 4001, 10))
    idx = view.decimation(4004)
    assert idx[-1] == 4003 and idx[1] == 11 and len(idx) <= view.MAX_FRAMES + 2
    np.testing.assert_array_equal(view.decimation(5), np.arange(5))


def test_report_holds_the_viewer_and_stays_under_its_size_bound(paper):
    report = paper / "report.html"
    size = report.stat().st_size
    print(f"report.html: {size / 1e6:.2f} MB (limit {REPORT_LIMIT / 1e6:g} MB)")
    assert size <= REPORT_LIMIT, f"report.html is {size / 1e6:.2f} MB"
    text = report.read_text(encoding="utf-8")
    assert text.count('id="coop-view-data"') == 1
    assert "REVISION" in text and "OrbitControls" in text
    alone = (paper / "alone.html").read_text(encoding="utf-8")
    assert alone.count('id="coop-view-data"') == 1 and "<canvas" in alone


def test_view_cli_exit_codes_name_the_file(paper, tmp_path):
    missing = tmp_path / "nope"
    proc = _cli("view", missing)
    assert proc.returncode == 2 and str(missing) in proc.stderr
    bad = tmp_path / "bad"
    shutil.copytree(paper, bad, ignore=shutil.ignore_patterns("figures", "*.html"))
    (bad / "summary.json").unlink()
    proc = _cli("view", bad)
    assert proc.returncode == 2 and str(bad / "summary.json") in proc.stderr
    ok = tmp_path / "ok"
    shutil.copytree(paper, ok, ignore=shutil.ignore_patterns("figures", "*.html"))
    proc = _cli("view", ok, COOP_THREE_DIR=str(tmp_path / "no-three"))
    assert proc.returncode == 1 and str(tmp_path / "no-three" / "three.min.js") in proc.stderr
    assert not (ok / "view.html").exists()
    proc = _cli("view", ok, "--runs", "joint_space")
    assert proc.returncode == 0, proc.stderr
    assert (ok / "view.html").is_file()
    page = coop.write_view(ok, tmp_path / "api.html", ["joint_space", "object_space"])
    assert page == tmp_path / "api.html" and page.stat().st_size > 100_000


# ---- in the browser ---------------------------------------------------------------------------

def _browser_missing():
    for path in (CHROMIUM, CHROMEDRIVER):
        if not os.path.exists(path):
            return f"{path} not installed (scripts/setup installs chromium and chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium not importable (scripts/setup installs python3-selenium)"
    return None


@pytest.fixture(scope="module")
def browser():
    reason = _browser_missing()
    if reason:
        pytest.skip(reason)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="coop-view-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--window-size=1400,1000", "--force-device-scale-factor=1",
                "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9",
                "--disable-background-networking", "--disable-component-update",
                "--no-first-run", f"--user-data-dir={profile}"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(60)
    driver.execute_cdp_cmd("Network.enable", {})
    driver.execute_cdp_cmd("Network.emulateNetworkConditions",
                           {"offline": True, "latency": 0, "downloadThroughput": 0,
                            "uploadThroughput": 0})
    yield driver
    driver.quit()
    shutil.rmtree(profile, ignore_errors=True)


def _open(driver, page):
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get_log("browser")  # drop what earlier pages logged
    driver.get_log("performance")
    driver.get(page.resolve().as_uri())
    WebDriverWait(driver, 30).until(lambda d: d.execute_script(
        "var v = document.getElementById('coop-view');"
        "return v !== null && v.dataset.ready === '1';"))
    return driver.find_element("css selector", "#coop-view canvas")


def _shot(canvas):
    return Image.open(io.BytesIO(canvas.screenshot_as_png)).convert("RGB")


def _set_frame(driver, frame):
    driver.execute_script(
        "var s = document.querySelector('#coop-view [data-role=time]');"
        "s.value = String(arguments[0]); s.dispatchEvent(new Event('input'));", frame)


def _select_run(driver, value):
    from selenium.webdriver.support.ui import Select

    Select(driver.find_element("css selector", "#coop-view [data-role=run]")).select_by_value(
        value)


def _values(driver):
    return driver.find_element("css selector", "#coop-view [data-role=values]").text


def _changed(a, b, threshold=40):
    diff = np.asarray(ImageChops.difference(a, b).convert("L"), dtype=int)
    return diff > threshold


@pytest.mark.parametrize("page", ["report.html", "alone.html"])
def test_page_loads_offline_with_no_console_error(browser, paper, page):
    _open(browser, paper / page)
    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == [], severe
    fetched = browser.execute_script(
        "return performance.getEntriesByType('resource').map(function (e) { return e.name; })"
        ".filter(function (n) { return n.indexOf('data:') !== 0; });")
    assert fetched == [], f"the page fetched {fetched}"
    # Offline is what the page asks of the network, not a browser flag (navigator.onLine reads
    # true under the emulation in some Chromium builds): every request the DevTools protocol saw
    # is the page itself or inline data.
    requests = []
    for entry in browser.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message.get("method") == "Network.requestWillBeSent":
            requests.append(message["params"]["request"]["url"])
    page_uri = (paper / page).resolve().as_uri()
    assert page_uri in requests, requests          # the log saw the page load: it can fail
    others = [u for u in requests if u != page_uri and not u.startswith(("data:", "blob:"))]
    assert others == [], f"the page requested {others}"
    assert browser.execute_script(
        "return document.querySelector('#coop-view canvas').getContext('webgl') !== null "
        "|| document.querySelector('#coop-view canvas').getContext('webgl2') !== null;")


def test_canvas_draws_the_scene(browser, paper):
    canvas = _open(browser, paper / "report.html")
    grey = np.asarray(_shot(canvas).convert("L"), dtype=float)
    assert grey.shape[0] > 300 and grey.shape[1] > 600
    dark = grey < 160
    assert dark.mean() > 0.005, "the WebGL canvas is blank"
    x0, y0, x1, y1 = browser.execute_script("return coopView.armsScreenBox();")
    box = dark[int(y0):int(y1) + 1, int(x0):int(x1) + 1]
    assert box.size > 1000 and box.mean() > 0.02, "no arm drawn where the arms are"


def test_slider_moves_the_arms(browser, paper):
    canvas = _open(browser, paper / "report.html")
    _set_frame(browser, 0)
    before = _shot(canvas)
    box0 = browser.execute_script("return coopView.armsScreenBox();")
    assert "t = 0.000 s" in _values(browser)
    _set_frame(browser, 100)  # t = 1 s, mid-motion
    after = _shot(canvas)
    box1 = browser.execute_script("return coopView.armsScreenBox();")
    assert browser.execute_script("return coopView.state.frame;") == 100
    assert "t = 1.000 s" in _values(browser)
    browser.execute_script("coopView.draw();")
    assert not _changed(after, _shot(canvas)).any(), "drawing one frame twice differs"
    changed = _changed(before, after)
    x0 = int(min(box0[0], box1[0])) - 5
    y0 = int(min(box0[1], box1[1])) - 5
    x1 = int(max(box0[2], box1[2])) + 5
    y1 = int(max(box0[3], box1[3])) + 5
    inside = changed[max(0, y0):y1, max(0, x0):x1].sum()
    assert inside > 300, f"only {inside} pixels changed where the arms are"
    assert inside > 0.7 * changed.sum()


def test_run_selector_switches_runs(browser, paper):
    canvas = _open(browser, paper / "report.html")
    last = len(browser.execute_script("return coopView.times;")) - 1
    _set_frame(browser, last)
    _select_run(browser, "0")
    assert browser.execute_script("return coopView.shownRuns();") == ["object_space"]
    first = _shot(canvas)
    _select_run(browser, "1")
    assert browser.execute_script("return coopView.shownRuns();") == ["joint_space"]
    text = _values(browser)
    assert "joint_space" in text and "object_space" not in text
    fx = read_csv(paper / "joint_space.csv")["h_r_fx"][-1]
    assert f"f_x \u2212{abs(fx):.3f} N" in text, text
    assert _changed(first, _shot(canvas)).sum() > 200
    _select_run(browser, "all")
    assert browser.execute_script("return coopView.shownRuns();") == RUNS
    assert all(r in _values(browser) for r in RUNS)
    assert _changed(first, _shot(canvas)).sum() > 2000


# ---- spatial, N arms: scenarios/three_arms.yaml ---------------------------------------------

THREE_ARMS = ROOT / "scenarios" / "three_arms.yaml"


@pytest.fixture(scope="module")
def three_arms(tmp_path_factory):
    """three_arms.yaml (three UR5e, a rigid plate, 3 s) after `coop plot` and `coop view`."""
    out = tmp_path_factory.mktemp("view") / "three_arms"
    for args in (("run", THREE_ARMS, "--out", out), ("plot", out),
                 ("view", out, "--out", out / "alone.html")):
        proc = _cli(*args)
        assert proc.returncode == 0, proc.stderr
    return out


def _rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y),
                              math.sin(y))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _quat_matrix(w, x, y, z):
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def test_spatial_view_data_puts_each_hand_on_its_grasp_of_the_recorded_object(three_arms):
    import yaml
    spec = yaml.safe_load(THREE_ARMS.read_text())
    grasps = [np.array(g["xyz"]) for g in spec["object"]["grasps"]]
    sc = coop.load_scenario(str(three_arms / "scenario.yaml"))
    runs = figures.load_runs(three_arms, required=("t", "e_p_o"))
    data = view.view_data(runs, None, sc)
    assert not data["planar"] and data["up"] == [0.0, 0.0, 1.0]
    assert [a["points"] for a in data["arms"]] == [8, 8, 8]  # base, 6 joints, tool0
    assert data["wrenches"] == [["h_r1", ["fx", "fy", "fz", "mx", "my", "mz"]],
                                ["h_r2", ["fx", "fy", "fz", "mx", "my", "mz"]]]
    # The plate's equivalent box: side a with I_z = m a²/12 · 2 …, 1 cm thick.
    size = sorted(data["object"]["size"])
    assert size[0] == pytest.approx(0.01, rel=0.05) and size[1] == pytest.approx(size[2])
    worst = 0.0
    for entry in data["runs"]:
        csv = read_csv(three_arms / f"{entry['name']}.csv")
        rows = view.decimation(len(csv["t"]))
        p = np.reshape(entry["p"], (-1, 3))
        np.testing.assert_allclose(p, np.column_stack([csv[f"p_o_{a}"] for a in "xyz"])[rows],
                                   rtol=1e-5, atol=1e-9)
        quat = np.reshape(entry["quat"], (-1, 4))
        for k, name in enumerate(runs[entry["name"]].arm_names):
            f = np.reshape(entry["forces"][k], (-1, 3))
            np.testing.assert_allclose(
                f, np.column_stack([csv[f"h_{name}_f{a}"] for a in "xyz"])[rows], rtol=1e-5,
                atol=1e-9)
            tips = np.reshape(entry["points"][k], (len(rows), -1, 3))[:, -1]
            for i in range(0, len(rows), 50):
                grasp = p[i] + _quat_matrix(*quat[i]) @ grasps[k]
                worst = max(worst, float(np.linalg.norm(tips[i] - grasp)))
        # The first point of each arm is its base, where the file puts it.
        for k, arm in enumerate(spec["arms"]):
            base = np.reshape(entry["points"][k], (len(rows), -1, 3))[:, 0]
            np.testing.assert_allclose(base, np.tile(arm["base"]["xyz"], (len(rows), 1)),
                                       atol=1e-6)  # the page's 6 significant digits
    # Each hand is held to its grasp by a 5000 N/m spring: the tips lie on the grasps to within
    # the springs' stretch. Measured 2.000 mm, at t = 0: the hands start where the controllers'
    # grasps (2 mm farther out) put them, and the few newtons each spring carries later stretch
    # it by about 1 mm. A wrong base, arm order or kinematics puts them decimetres away.
    print(f"largest distance tip - grasp: {worst * 1e3:.3f} mm")
    assert worst < 3e-3


def test_spatial_arm_frames_match_the_urdf_loaded_alone(three_arms):
    sc = coop.load_scenario(str(three_arms / "scenario.yaml"))
    import yaml
    spec = yaml.safe_load(THREE_ARMS.read_text())
    csv = read_csv(three_arms / "joint_space.csv")
    for k, arm in enumerate(spec["arms"]):
        base = np.eye(4)
        base[:3, :3] = _rpy_matrix(*arm["base"]["rpy"])
        base[:3, 3] = arm["base"]["xyz"]
        alone = coop.load_arm(str(ROOT / "robots" / "ur5e.urdf"), "tool0", base=base)
        q = np.column_stack([csv[f"q_{arm['name']}_{j + 1}"] for j in range(6)])[::700]
        points, quats = sc.arm_frames(k, q)
        for row in range(len(q)):
            T = alone.tip_pose(q[row])
            np.testing.assert_allclose(points[row, -3:], T[:3, 3], atol=1e-12)
            np.testing.assert_allclose(_quat_matrix(*quats[row]), T[:3, :3], atol=1e-12)
    with pytest.raises(ValueError, match="columns"):
        sc.arm_frames(0, np.zeros((1, 5)))
    with pytest.raises(IndexError):
        sc.arm_frames(3, np.zeros((1, 6)))


def test_spatial_page_loads_draws_and_follows_the_slider(browser, three_arms):
    canvas = _open(browser, three_arms / "report.html")
    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == [], severe
    _set_frame(browser, 0)
    before = _shot(canvas)
    grey = np.asarray(before.convert("L"), dtype=float)
    x0, y0, x1, y1 = browser.execute_script("return coopView.armsScreenBox();")
    dark = grey < 160
    assert dark[int(y0):int(y1) + 1, int(x0):int(x1) + 1].mean() > 0.02, "no arm drawn"
    box0 = (x0, y0, x1, y1)
    _set_frame(browser, 300)  # t = 2.25 s: the plate lifted 0.2 m
    after = _shot(canvas)
    box1 = browser.execute_script("return coopView.armsScreenBox();")
    changed = _changed(before, after)
    lo_x, lo_y = int(min(box0[0], box1[0])) - 5, int(min(box0[1], box1[1])) - 5
    hi_x, hi_y = int(max(box0[2], box1[2])) + 5, int(max(box0[3], box1[3])) + 5
    inside = changed[max(0, lo_y):hi_y, max(0, lo_x):hi_x].sum()
    assert inside > 300, f"only {inside} pixels changed where the arms are"
    csv = read_csv(three_arms / "object_space.csv")
    i = view.decimation(len(csv["t"]))[300]
    text = _values(browser)
    assert "h_r2" in text and f"{csv['h_r2_fz'][i]:+.3f}".replace("-", "\u2212") in text, text
    _select_run(browser, "all")
    assert browser.execute_script("return coopView.shownRuns();") == RUNS
    assert _changed(after, _shot(canvas)).sum() > 2000
