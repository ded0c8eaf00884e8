"""The HTML report of a flight, checked as a person sees it: rendered in headless Chromium.

Kinds of check: regression of the rendered page (every figure decoded and drawn, no console
error, the key numbers of the flight in the page's text, user strings escaped) and an
invariant (``hylaunch report DIR`` rebuilds the page that ``fly`` wrote, byte for byte).

The browser is Debian's ``chromium`` driven through the Chrome DevTools protocol
(``websocket-client``). Under CI (``CI=true``) a missing browser fails the test; locally it
skips. A screenshot of the Table-1 report is written to ``out/test-artifacts/report.png``.
"""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from hylaunch.cli import main
from launcher_files import write_ideal_table1

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
ARTIFACTS = ROOT / "out" / "test-artifacts"
CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--remote-debugging-port=0",
    "--remote-allow-origins=*",
)
TIMEOUT_S = 60.0  # browser start, and each page (load, evaluate, screenshot); a load is < 5 s


CHROMIUM = Path("/usr/bin/chromium")


def _chromium() -> str:
    """Path of the Chromium binary: fail under CI when missing, skip locally."""
    path = shutil.which("chromium") or (str(CHROMIUM) if CHROMIUM.exists() else None)
    if path is None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("chromium is not installed (.ci/run installs Debian's chromium package)")
        pytest.skip("chromium is not installed (apt-get install chromium)")
    return path


class Browser:
    """A headless Chromium and one page, driven through the DevTools protocol (flat sessions)."""

    def __init__(self, binary: str, width: int = 1280, height: int = 900):
        import websocket

        self.profile = tempfile.mkdtemp(prefix="hylaunch-chromium-")
        self.proc = subprocess.Popen(
            [binary, *CHROMIUM_FLAGS, f"--user-data-dir={self.profile}", "about:blank"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self.deadline = time.monotonic() + TIMEOUT_S
        port_file = Path(self.profile) / "DevToolsActivePort"
        while not (port_file.is_file() and len(port_file.read_text().splitlines()) >= 2):
            if self.proc.poll() is not None:
                raise RuntimeError(f"chromium exited with code {self.proc.returncode}")
            self._check_time("chromium start")
            time.sleep(0.05)
        port, path = port_file.read_text().splitlines()[:2]
        self.ws = websocket.create_connection(f"ws://127.0.0.1:{port}{path}", timeout=10)
        self._id = 0
        self.events: list[dict] = []
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})[
            "sessionId"
        ]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable", session=True)
        self.call(
            "Emulation.setDeviceMetricsOverride",
            {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
            session=True,
        )

    def _check_time(self, what: str) -> None:
        if time.monotonic() > self.deadline:
            raise TimeoutError(f"browser session over {TIMEOUT_S} s ({what})")

    def call(self, method: str, params: dict | None = None, session: bool = False) -> dict:
        """Send one command and wait for its answer; events received meanwhile are kept."""
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = self.session
        self.ws.send(json.dumps(msg))
        while True:
            self._check_time(method)
            reply = json.loads(self.ws.recv())
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_event(self, method: str) -> dict:
        for ev in self.events:
            if ev.get("method") == method:
                return ev
        while True:
            self._check_time(method)
            ev = json.loads(self.ws.recv())
            self.events.append(ev)
            if ev.get("method") == method:
                return ev

    def load(self, url: str) -> None:
        """Open ``url`` and wait for its load event; the time bound restarts here (a page
        and what follows on it)."""
        self.deadline = time.monotonic() + TIMEOUT_S
        self.events.clear()
        self.call("Page.navigate", {"url": url}, session=True)
        self.wait_event("Page.loadEventFired")

    def evaluate(self, expression: str):
        res = self.call(
            "Runtime.evaluate",
            {"expression": expression, "returnByValue": True, "awaitPromise": True},
            session=True,
        )
        if "exceptionDetails" in res:
            raise RuntimeError(f"page script failed: {res['exceptionDetails']}")
        return res["result"].get("value")

    def errors(self) -> list[str]:
        """Console errors, uncaught exceptions and browser log errors seen since the load."""
        out = []
        for ev in self.events:
            m, p = ev.get("method"), ev.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append(f"console: {p.get('args')}")
            elif m == "Runtime.exceptionThrown":
                out.append(f"exception: {p.get('exceptionDetails')}")
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append(f"log: {p['entry'].get('text')} {p['entry'].get('url', '')}")
        return out

    def screenshot(self, path: Path) -> Path:
        """Full-page PNG of the current page."""
        size = self.call("Page.getLayoutMetrics", session=True)["cssContentSize"]
        shot = self.call(
            "Page.captureScreenshot",
            {
                "format": "png",
                "captureBeyondViewport": True,
                "clip": {"x": 0, "y": 0, "width": size["width"], "height": size["height"],
                         "scale": 1},
            },
            session=True,
        )  # fmt: skip
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(base64.b64decode(shot["data"]))
        return path

    def close(self) -> None:
        try:
            self.call("Browser.close")
        except Exception:
            pass
        try:
            self.ws.close()
        finally:
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)
            shutil.rmtree(self.profile, ignore_errors=True)


@pytest.fixture(scope="module")
def browser():
    b = Browser(_chromium())
    try:
        yield b
    finally:
        b.close()


@pytest.fixture(scope="module")
def launcher_out(tmp_path_factory):
    """The Table-1 launcher (its ideal-loop form, a quick flight) flown once by the CLI
    (`hylaunch fly ... --out DIR`)."""
    work = tmp_path_factory.mktemp("seed")
    out = work / "out"
    assert main(["fly", str(write_ideal_table1(work)), "--out", str(out), "--json"]) == 0
    return out


# what the page shows of every <img>: decoded, drawn size, and its data URI scheme
_IMAGES_JS = """JSON.stringify(Array.from(document.images).map(i => ({
  file: i.dataset.file, w: i.naturalWidth, h: i.naturalHeight, complete: i.complete,
  shown: i.getBoundingClientRect().width, scheme: i.src.split(',')[0]})))"""
# every resource the page asked for (a self-contained page asks for none but data URIs)
_RESOURCES_JS = """JSON.stringify(performance.getEntriesByType('resource').map(e => e.name))"""


def test_table1_report_in_browser(browser, launcher_out, tmp_path):
    """Regression of the rendered Table-1 report: every figure written by fly is embedded,
    decoded (naturalWidth > 0) and laid out; no console error; no resource loaded from
    anywhere; the page's text holds the perigee, apogee and lift-off mass of the summary
    (formatted as the page formats them) and every section."""
    out = launcher_out
    summary = json.loads((out / "summary.json").read_text())
    vehicle = json.loads((out / "vehicle.json").read_text())
    browser.load((out / "report.html").resolve().as_uri())
    assert browser.errors() == []
    images = json.loads(browser.evaluate(_IMAGES_JS))
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert sorted(i["file"] for i in images) == pngs
    assert len(pngs) >= 14  # six flight plots + ten ascent plots, two of them sharing a name
    for img in images:
        assert img["complete"] and img["w"] > 0 and img["h"] > 0, img
        assert img["shown"] > 200, img  # laid out at a readable width [CSS px]
        assert img["scheme"] == "data:image/png;base64", img
    assert json.loads(browser.evaluate(_RESOURCES_JS)) == []
    text = browser.evaluate("document.body.innerText")
    assert f"{summary['perigee_km']:.1f} km" in text
    assert f"{summary['apogee_km']:.1f} km" in text
    assert f"{vehicle['liftoff_mass_kg']:.1f} kg" in text
    assert abs(vehicle["liftoff_mass_kg"] - summary["liftoff_mass_kg"]) < 1e-6
    for heading in (
        "Summary", "Orbit and insertion", "Delta-v budget", "Events",
        "Acceptance criteria and outcome", "Masses and motors", "GNC performance", "Figures",
        "Inputs (input.toml)",
    ):  # fmt: skip
        assert heading in text, heading
    assert "motors/stage3_hybrid.toml" in text
    assert "mission achieved: on target: perigee" in text
    assert 'name = "seed launcher (Table 1)"' in text  # the input file, shown verbatim
    shot = browser.screenshot(tmp_path / "report.png")
    assert shot.stat().st_size > 50_000
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(shot, ARTIFACTS / "report.png")


def test_report_rebuild_is_identical(launcher_out, tmp_path):
    """Invariant: `hylaunch report DIR` rebuilds from DIR's files the page fly wrote."""
    written = (launcher_out / "report.html").read_bytes()
    target = tmp_path / "again.html"
    assert main(["report", str(launcher_out), "--out", str(target)]) == 0
    assert target.read_bytes() == written


def test_user_strings_escaped_sounding_rocket(browser, tmp_path):
    """A rocket name and a file text with markup characters show as text, never as markup:
    the page has no element the name would create and the name reads back verbatim; with
    --no-plots the page has its tables and no figure."""
    name = 'HL <b>bold</b> & "$HOME" <script>console.error("x")</script>'
    text = (EXAMPLES / "sounding_rocket.toml").read_text()
    text = re.sub(r'^name = ".*"$', "name = " + json.dumps(name), text, count=1, flags=re.M)
    text = text.replace('"thrust_curves/', f'"{EXAMPLES.as_posix()}/thrust_curves/')
    src = tmp_path / "rocket.toml"
    src.write_text(text)
    out = tmp_path / "out"
    assert main(["fly", str(src), "--out", str(out), "--json", "--no-plots"]) == 0
    assert (out / "input.toml").read_text() == text
    page = (out / "report.html").read_text()
    assert "<b>bold</b>" not in page and "<script>" not in page
    browser.load((out / "report.html").resolve().as_uri())
    assert browser.errors() == []
    assert browser.evaluate("document.querySelectorAll('b, script, img').length") == 0
    assert browser.evaluate("document.querySelector('h1').textContent") == name
    assert browser.evaluate("document.title").startswith(name)
    body = browser.evaluate("document.body.innerText")
    summary = json.loads((out / "summary.json").read_text())
    assert f"{summary['apogee_agl_m']:.0f} m" in body
    assert "No figures" in body


def test_report_command_bad_directory(tmp_path, capsys):
    """`hylaunch report` on a directory without summary.json: exit 2, one line, nothing
    written."""
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "summary.json" in err and "\n" not in err
    assert list(tmp_path.iterdir()) == []


def test_rigid_body_report_in_browser(browser, tmp_path):
    """The third kind (a NESC rigid-body check case, no stack, no motor): the page renders
    without console error and holds its summary, events table and the lift-off mass of the
    trajectory's first sample; no orbit or budget section for a flight that has none."""
    out = tmp_path / "nesc"
    src = EXAMPLES / "verification" / "nesc_case01.toml"
    assert main(["fly", str(src), "--out", str(out), "--no-plots", "--json"]) == 0
    browser.load((out / "report.html").resolve().as_uri())
    assert browser.errors() == []
    vehicle = json.loads((out / "vehicle.json").read_text())
    assert vehicle["kind"] == "rigid_body"
    text = browser.evaluate("document.body.innerText")
    assert f"{vehicle['liftoff_mass_kg']:.1f} kg" in text
    sections = browser.evaluate("Array.from(document.querySelectorAll('section')).map(s => s.id)")
    assert {"summary", "masses", "figures", "inputs"} <= set(sections)
    assert "orbit" not in sections and "budget" not in sections


def test_missing_chromium_fails_under_ci(monkeypatch):
    """Under CI=true a missing browser is a failure, never a skip; locally it skips."""
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setattr(sys.modules[__name__], "CHROMIUM", Path("/nonexistent/chromium"))
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="chromium is not installed"):
        _chromium()
    monkeypatch.setenv("CI", "")
    with pytest.raises(pytest.skip.Exception):
        _chromium()


def test_render_report_outcome_and_escaping():
    """Regression of the page source without a browser: a mission not achieved is flagged
    as such, the constraint violations and the GNC keys are listed, a stage name and a motor
    file with markup characters are escaped, and the page asks for no external resource."""
    from hylaunch.report.html import render_report

    summary = {
        "name": "L <1> & co",
        "outcome": "suborbital",
        "mission_achieved": False,
        "constraint_violations": ["q alpha 180 > 150 kPa deg"],
        "criteria_applied": ["q alpha"],
        "perigee_km": -50.0,
        "apogee_km": 210.0,
        "max_attitude_error_all_deg": 2.5,
        "max_control_moment_N_m": 1234.0,
        "max_vane_deflection_deg": 7.25,
        "events": [{"name": "cutoff <a>", "time_s": 12.5}],
    }
    vehicle = {
        "kind": "launcher",
        "liftoff_mass_kg": 4426.49,
        "stages": [{"name": "s1 <x>", "motor_file": "m&m.toml", "motor_loaded_kg": 10.0}],
    }
    page = render_report(summary, vehicle=vehicle, input_text='name = "</pre><b>x</b>"')
    assert "mission NOT achieved: suborbital" in page and 'class="badge bad"' in page
    assert "q alpha 180 &gt; 150 kPa deg" in page
    assert "L &lt;1&gt; &amp; co" in page and "<1>" not in page
    assert "s1 &lt;x&gt;" in page and "m&amp;m.toml" in page and "cutoff &lt;a&gt;" in page
    assert "&lt;/pre&gt;&lt;b&gt;x&lt;/b&gt;" in page and "<b>x</b>" not in page
    gnc = page.split('id="gnc"')[1].split("</section>")[0]
    for text in ("max control moment", "1234", "max jet-vane deflection", "7.25"):
        assert text in gnc, text
    assert "4426.5 kg" in page
    assert not re.search(r'(src|href)="(https?:)?//', page)


def test_render_report_off_target_orbit():
    """Regression of the page source: a viable orbit off its target (the classification of
    hylaunch.analysis.outcome on a constructed 402 x 2322 km orbit for a 400 km target) is
    flagged as a mission not achieved with the error and its tolerance; the criteria
    section lists the class and the tolerances it was judged against."""
    from hylaunch.analysis.outcome import OrbitTarget, launcher_outcome_keys
    from hylaunch.report.html import render_report

    summary = {
        "name": "off target",
        "viable_orbit": True,
        "osculating_orbit_viable": True,
        "orbit_class": "orbit",
        "perigee_km": 402.3,
        "apogee_km": 2322.5,
        "inclination_deg": 45.001,
        "constraint_violations": [],
        "aborted": "",
    }
    summary.update(launcher_outcome_keys(summary, OrbitTarget(400e3, 45.0)))
    page = render_report(summary)
    assert 'class="badge bad"' in page
    assert "mission NOT achieved: orbit reached, off target: apogee +1922.5 km outside 5 km" in page
    crit = page.split("Acceptance criteria and outcome")[1].split("</section>")[0]
    for text in ("outcome class", "off_target_orbit", "apogee tolerance on target", "400.0"):
        assert text in crit, text
