"""A headless Chromium driven over its DevTools protocol, for the viewer's
tests: open a page, evaluate JavaScript in it, click at a point, take a
screenshot. Only Debian's chromium and python3-websockets are needed."""
import asyncio
import base64
import io
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request

import websockets
from PIL import Image

CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--hide-scrollbars", "--force-device-scale-factor=1",
]


class Browser:
    def __init__(self, url, width=1200, height=800, debug_port=9333):
        self.profile = tempfile.mkdtemp(prefix="troupe-chromium-")
        self.process = subprocess.Popen(
            ["/usr/bin/chromium", *CHROMIUM_FLAGS, f"--user-data-dir={self.profile}",
             f"--remote-debugging-port={debug_port}", f"--window-size={width},{height}", url],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.debug_port = debug_port
        self.loop = asyncio.new_event_loop()
        asyncio.set_event_loop(self.loop)
        self.ws = None
        self.next_id = 0
        target = self._page_target()
        self.ws = self.loop.run_until_complete(websockets.connect(target, max_size=64 * 2**20))

    def _page_target(self, timeout_s=20):
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{self.debug_port}/json/list", timeout=2) as r:
                    for t in json.load(r):
                        if t.get("type") == "page":
                            return t["webSocketDebuggerUrl"]
            except OSError:
                pass
            time.sleep(0.2)
        raise RuntimeError("chromium did not open its page")

    def call(self, method, **params):
        async def go():
            self.next_id += 1
            mine = self.next_id
            await self.ws.send(json.dumps({"id": mine, "method": method, "params": params}))
            while True:
                reply = json.loads(await self.ws.recv())
                if reply.get("id") == mine:
                    if "error" in reply:
                        raise RuntimeError(f"{method}: {reply['error']}")
                    return reply.get("result", {})
        return self.loop.run_until_complete(go())

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def wait_for(self, expression, timeout_s=20):
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            try:
                value = self.evaluate(expression)
                if value:
                    return value
            except RuntimeError:
                pass
            time.sleep(0.1)
        raise AssertionError(f"timed out waiting for {expression}")

    def click_element(self, element_id):
        """A real mouse click at the middle of the element."""
        x, y = self.evaluate(f"(() => {{ const r = document.getElementById('{element_id}').getBoundingClientRect();"
                             f" return [r.left + r.width / 2, r.top + r.height / 2]; }})()")
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)

    def screenshot(self):
        data = self.call("Page.captureScreenshot", format="png")["data"]
        return Image.open(io.BytesIO(base64.b64decode(data))).convert("RGB")

    def close(self):
        try:
            if self.ws is not None:
                self.loop.run_until_complete(self.ws.close())
        finally:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
            shutil.rmtree(self.profile, ignore_errors=True)
            self.loop.close()
