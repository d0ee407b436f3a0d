"""report.html in a real browser: headless Chromium (Debian's package, installed by
scripts/setup.sh) loads the page of a small `master paper` run from disk, driven through the
DevTools protocol. A JavaScript error or exception is a failure; the screenshot must not be
blank; a mouse hover on a front point must show that point's gains (checked against the
run's Pareto CSV, not the page's own data); a click on a point with a recorded response must
draw its error and torque responses.
"""
import base64
import csv
import io
import json
import os
import pathlib
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request

import pytest
import websocket
from PIL import Image

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
SHOTS = pathlib.Path(__file__).resolve().parent.parent / "target" / "report-html"


class Browser:
    """One headless Chromium page over the DevTools protocol."""

    def __init__(self, profile: pathlib.Path):
        if CHROMIUM is None:
            pytest.fail("chromium is missing: run scripts/setup.sh (it installs Debian's chromium)")
        self.proc = subprocess.Popen(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--remote-debugging-port=0", f"--user-data-dir={profile}",
             "--window-size=1280,1000", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        port_file = profile / "DevToolsActivePort"
        deadline = time.time() + 30
        while not port_file.is_file() or not port_file.read_text().strip():
            if time.time() > deadline or self.proc.poll() is not None:
                raise RuntimeError("chromium did not start its DevTools endpoint")
            time.sleep(0.1)
        port = port_file.read_text().split()[0]
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
        page = next(t for t in targets if t["type"] == "page")
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=30)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        mine = self.next_id
        self.ws.send(json.dumps({"id": mine, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == mine:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def wait_for(self, method, timeout=30):
        deadline = time.time() + timeout
        while time.time() < deadline:
            for e in self.events:
                if e.get("method") == method:
                    return e
            self.ws.settimeout(max(0.1, deadline - time.time()))
            self.events.append(json.loads(self.ws.recv()))
        raise TimeoutError(method)

    def js(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def errors(self):
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                out.append(p["exceptionDetails"].get("exception", {}).get("description")
                           or p["exceptionDetails"].get("text"))
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append(" ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
                out.append(p["entry"].get("text"))
        return out

    def screenshot(self, path: pathlib.Path) -> Image.Image:
        data = base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
        return Image.open(io.BytesIO(data)).convert("RGB")

    def close(self):
        # Ask Chromium to quit, then end its whole process group: its helper processes write
        # into the profile folder until they exit, and the folder is removed after this.
        try:
            try:
                self.ws.send(json.dumps({"id": self.next_id + 1, "method": "Browser.close"}))
            finally:
                self.ws.close()
        except (OSError, websocket.WebSocketException):
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pass
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.proc.wait(timeout=10)


def colours(img: Image.Image) -> int:
    return len(img.getcolors(maxcolors=1 << 24) or [])


@pytest.fixture(scope="module")
def report(master_bin, tmp_path_factory):
    from conftest import FMU_DIR
    out = tmp_path_factory.mktemp("paper")
    subprocess.run(
        [str(master_bin), "paper", "--pop", "8", "--gen", "2", "--alpha-step", "0.5",
         "--pid-swarm", "4", "--pid-iterations", "2", "--fmu-dir", str(FMU_DIR),
         "--out", str(out), "--quiet"], check=True)
    return out


def pareto_rows(path: pathlib.Path):
    with open(path) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def test_report_html_loads_without_errors_and_its_fronts_respond(report):
    page = report / "report.html"
    assert page.is_file()
    html = page.read_text()
    assert "http://" not in html.replace("http://www.w3.org/2000/svg", "")
    assert "https://" not in html and "<script src" not in html and "<link" not in html
    # Every figure of report.md is inline.
    md = (report / "report.md").read_text()
    shown = [l.rsplit("(", 1)[1].rstrip(")") for l in md.splitlines() if l.startswith("![")]
    assert shown
    for name in shown:
        assert f'data-file="{name}"' in html, name

    with tempfile.TemporaryDirectory() as profile:
        b = Browser(pathlib.Path(profile))
        try:
            for domain in ("Page", "Runtime", "Log"):
                b.call(f"{domain}.enable")
            b.call("Page.navigate", url=page.as_uri())
            b.wait_for("Page.loadEventFired")
            assert b.js("document.querySelectorAll('.explorer').length") >= 4
            first = b.screenshot(SHOTS / "report_top.png")
            assert colours(first) > 50, "the page looks blank"

            # Hover a front point of it2 with the mouse.
            sel = "document.querySelector('.explorer[data-front=\"0\"] .pt')"
            b.js(sel + ".scrollIntoView({block: 'center'})")
            rect = b.js(f"(() => {{ const r = {sel}.getBoundingClientRect(); "
                        "return [r.left + r.width / 2, r.top + r.height / 2]; })()")
            b.call("Input.dispatchMouseEvent", type="mouseMoved", x=rect[0], y=rect[1])
            tip = b.js("document.querySelector('.explorer[data-front=\"0\"] .tip').hidden ? '' : "
                       "document.querySelector('.explorer[data-front=\"0\"] .tip').textContent")
            assert tip, "no tooltip on hover"
            values = {}
            for line in tip.splitlines():
                if " = " in line:
                    k, v = line.rsplit(" = ", 1)
                    values[k] = v
            label = b.js("document.querySelector('.explorer[data-front=\"0\"] h3').textContent")
            assert "it2" in label, label
            rows = pareto_rows(report / "it2_pareto.csv") + [
                dict(zip(["Kp", "Kd", "Ki", "Ka", "f1", "f2"], r)) for r in PAPER_TABLE1]
            shown_row = [float(values[k]) for k in ["Kp", "Kd", "Ki", "Ka"]]
            match = [r for r in rows
                     if all(abs(r[k] - v) <= 6e-5 * max(1, abs(v))
                            for k, v in zip(["Kp", "Kd", "Ki", "Ka"], shown_row))]
            assert match, f"the tooltip's gains {shown_row} are no point of the front:\n{tip}"
            f1 = float(values["f1 = ITAE (rad s^2)"])
            assert abs(match[0]["f1"] - f1) <= 6e-5 * max(1, abs(f1)), tip

            # Click a point with a recorded response: its errors and torques are drawn.
            rec = "document.querySelector('.explorer[data-front=\"0\"] .pt.rec')"
            b.js(rec + ".scrollIntoView({block: 'center'})")
            rect = b.js(f"(() => {{ const r = {rec}.getBoundingClientRect(); "
                        "return [r.left + r.width / 2, r.top + r.height / 2]; })()")
            for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
                b.call("Input.dispatchMouseEvent", type=kind, x=rect[0], y=rect[1],
                       button="left", clickCount=1)
            lines = b.js("document.querySelectorAll('.explorer[data-front=\"0\"] .response polyline').length")
            assert lines == 6, f"{lines} response lines after the click"
            head = b.js("document.querySelector('.explorer[data-front=\"0\"] .response p').textContent")
            assert "Kp = " in head, head
            b.js("document.querySelector('.explorer[data-front=\"0\"] .response').scrollIntoView({block: 'end'})")
            second = b.screenshot(SHOTS / "report_response.png")
            assert colours(second) > 50, "the response view looks blank"

            # A point without a recorded response says so.
            plain = "document.querySelector('.explorer[data-front=\"0\"] .pt:not(.rec)')"
            if b.js(plain + " !== null"):
                b.js(plain + ".dispatchEvent(new MouseEvent('click'))")
                said = b.js("document.querySelector('.explorer[data-front=\"0\"] .response p').textContent")
                assert "not recorded" in said, said
            errors = b.errors()
            assert not errors, f"JavaScript errors: {errors}"
        finally:
            b.close()


# The paper's Table 1 rows (Kp, Kd, Ki, Ka, f1, f2), as master/src/paper.rs has them: the
# page's fronts show them beside ours.
PAPER_TABLE1 = []


def _paper_table1():
    src = (pathlib.Path(__file__).resolve().parent.parent / "master" / "src" / "paper.rs").read_text()
    start = src.index("pub const PAPER_TABLE1")
    body = src[src.index("= [", start) + 3: src.index("];", start)]
    for row in body.split("["):
        nums = [x.strip() for x in row.split("]")[0].split(",") if x.strip()]
        try:
            vals = [float(x) for x in nums]
        except ValueError:
            continue
        if len(vals) == 6:
            PAPER_TABLE1.append(vals)


_paper_table1()
