"""A small headless-Chromium driver over the DevTools protocol on a pipe (no websocket, no extra package).

Chromium started with ``--remote-debugging-pipe`` reads protocol messages
(JSON, each ended by a NUL byte) from file descriptor 3 and writes replies
and events to descriptor 4. That is enough to open a page, record every
network request and console message, read the DOM and take a screenshot.

Used by the report tests (no console errors, no network requests, sections
and numbers in the DOM) and by :mod:`thermograph.report.examples` for the
screenshots of the example reports. Needs a Chromium (Debian's ``chromium``
package); nothing else in thermograph does.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-extensions",
         "--disable-default-apps", "--mute-audio", "--hide-scrollbars")


def chromium_path() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class PageReport:
    """What happened when a page was opened."""

    def __init__(self):
        self.requests: list[str] = []
        self.console: list[dict] = []     # {"level", "text"}
        self.exceptions: list[str] = []
        self.title = ""
        self.probes: dict[str, object] = {}

    @property
    def errors(self) -> list[str]:
        return [c["text"] for c in self.console if c["level"] in ("error", "assert")] + self.exceptions


class Chromium:
    """One headless Chromium process; use as a context manager."""

    def __init__(self, timeout: float = 30.0):
        exe = chromium_path()
        if exe is None:
            raise FileNotFoundError("chromium is not installed")
        self.timeout = timeout
        self._profile = tempfile.mkdtemp(prefix="thermograph-chromium-")
        to_child_r, self._w = os.pipe()
        self._r, from_child_w = os.pipe()
        # the child's ends go to descriptors >= 10 first, so that moving them to 3 and 4 never overwrites one of
        # them; a small Python launcher does the move and execs chromium (a shell only handles descriptors < 10)
        cr = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
        cw = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
        os.close(to_child_r)
        os.close(from_child_w)
        # chromium's own log goes to a file: a pipe nobody reads could fill up and stall it
        self._log = open(Path(self._profile) / "chromium.log", "wb")  # noqa: SIM115 - closed in close()
        launcher = ("import os, sys; r, w = int(sys.argv[1]), int(sys.argv[2]); os.dup2(r, 3); os.dup2(w, 4); "
                    "os.close(r); os.close(w); os.execv(sys.argv[3], sys.argv[3:])")
        self._proc = subprocess.Popen([sys.executable, "-c", launcher, str(cr), str(cw), exe, *FLAGS,
                                       f"--user-data-dir={self._profile}", "--remote-debugging-pipe", "about:blank"],
                                      pass_fds=(cr, cw), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                      stderr=self._log)
        os.close(cr)
        os.close(cw)
        self._buf = b""
        self._id = 0
        self.events: list[dict] = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        try:
            self._send("Browser.close")
        except OSError:
            pass
        try:
            self._proc.wait(10)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        for fd in (self._r, self._w):
            try:
                os.close(fd)
            except OSError:
                pass
        self._log.close()
        shutil.rmtree(self._profile, ignore_errors=True)

    def _send(self, method, params=None, session=None) -> int:
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        return self._id

    def _next(self, deadline) -> dict:
        while b"\0" not in self._buf:
            if time.monotonic() > deadline:
                raise TimeoutError("chromium did not answer in time")
            chunk = os.read(self._r, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the protocol pipe")
            self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method, params=None, session=None) -> dict:
        i = self._send(method, params, session)
        deadline = time.monotonic() + self.timeout
        while True:
            msg = self._next(deadline)
            if msg.get("id") == i:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def open(self, path, width=1280, height=900, screenshot=None, settle: float = 0.3,
             full_page: bool = True, probes: dict[str, str] | None = None,
             media: str | None = None) -> tuple[PageReport, str]:
        """Open a local file; return what happened and the page's DOM (outerHTML) after load.

        With ``screenshot`` (a path) a PNG of the full page (or of the first
        ``width`` x ``height`` pixels, ``full_page=False``) is written there.
        ``probes`` maps names to JavaScript expressions evaluated in the page
        after load; their values are in ``PageReport.probes``. ``media="print"`` lays the page out as it prints.
        """
        url = Path(path).resolve().as_uri()
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        sid = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for m in ("Page.enable", "Runtime.enable", "Log.enable", "Network.enable"):
            self.call(m, session=sid)
        self.call("Emulation.setDeviceMetricsOverride", {"width": width, "height": height,
                                                         "deviceScaleFactor": 1, "mobile": False}, sid)
        if media:
            self.call("Emulation.setEmulatedMedia", {"media": media}, sid)
        start = len(self.events)
        self.call("Page.navigate", {"url": url}, sid)
        deadline = time.monotonic() + self.timeout
        while not any(e.get("method") == "Page.loadEventFired" and e.get("sessionId") == sid
                      for e in self.events[start:]):
            if time.monotonic() > deadline:
                raise TimeoutError(f"{url} did not finish loading")
            self.call("Runtime.evaluate", {"expression": "0"}, sid)
            time.sleep(0.05)
        time.sleep(settle)  # late console messages and requests
        self.call("Runtime.evaluate", {"expression": "0"}, sid)
        rep = PageReport()
        dom = self.call("Runtime.evaluate", {"expression": "document.documentElement.outerHTML",
                                             "returnByValue": True}, sid)["result"]["value"]
        rep.title = self.call("Runtime.evaluate", {"expression": "document.title", "returnByValue": True},
                              sid)["result"]["value"]
        for name, expr in (probes or {}).items():
            res = self.call("Runtime.evaluate", {"expression": expr, "returnByValue": True}, sid)
            rep.probes[name] = res.get("result", {}).get("value")
        if screenshot:
            shot = self.call("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": full_page}, sid)
            Path(screenshot).write_bytes(base64.b64decode(shot["data"]))
        for e in self.events[start:]:
            if e.get("sessionId") != sid:
                continue
            m, p = e.get("method"), e.get("params", {})
            if m == "Network.requestWillBeSent":
                rep.requests.append(p["request"]["url"])
            elif m == "Runtime.consoleAPICalled":
                rep.console.append({"level": p.get("type"), "text": " ".join(
                    str(a.get("value", a.get("description", ""))) for a in p.get("args", []))})
            elif m == "Log.entryAdded":
                rep.console.append({"level": p["entry"].get("level"), "text": p["entry"].get("text", "")})
            elif m == "Runtime.exceptionThrown":
                rep.exceptions.append(p["exceptionDetails"].get("text", "exception"))
        self.call("Target.closeTarget", {"targetId": target})
        return rep, dom

    def other_requests(self, rep: PageReport, path) -> list[str]:
        """Requests other than the page itself (``data:`` URLs count: they are not network, but are listed)."""
        url = Path(path).resolve().as_uri()
        return [u for u in rep.requests if u != url]
