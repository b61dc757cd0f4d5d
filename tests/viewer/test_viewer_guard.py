#!/usr/bin/python3
"""troupe-view's HTTP port under attack and misuse, checked with real
processes over real LCM and real sockets on the loopback: a page of another
origin cannot pause or end a trial (its own page, with the token the viewer
printed, can); a Host that is not the viewer is refused; pages past the limit
are refused while the page itself is still served; an oversized or malformed
message is answered or closes only its page; slow requests time out; a log
that is a device, a FIFO or not a log is refused at once. Each case runs in a
network namespace of its own under ctest (tools/in_netns.sh).

    test_viewer_guard.py BUILD_DIR SOURCE_DIR [unittest names...]
"""
import asyncio
import http.server
import json
import os
import socket
import subprocess
import sys
import threading
import time
import unittest
import urllib.error
import urllib.parse
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import cdp  # noqa: E402
import websockets  # noqa: E402
from test_viewer import BIN, ENV1, Scratch, ViewerTest, http_json  # noqa: E402

MAX_PAGES = 16             # tools/viewer/web_server.hpp kMaxPages
MAX_CONTROL_PAGES = 4      # tools/viewer/web_server.hpp kMaxControlPages
REQUEST_TIMEOUT_S = 3.0    # kRequestTimeoutMs
MAX_MESSAGE_BYTES = 4096   # tools/viewer/page_messages.hpp kMaxPageMessageBytes
SECRET = "troupe-viewer-guard-secret-0123456789"


def ws_url(page):
    """The WebSocket address the page itself opens (its token carried over)."""
    u = urllib.parse.urlsplit(page)
    return f"ws://{u.netloc}/ws" + (f"?{u.query}" if u.query else "")


def run(coroutine):
    return asyncio.new_event_loop().run_until_complete(coroutine)


async def replies(socket_, n, kind="error", timeout_s=5):
    """The next n messages of a type from the viewer (frames come in between)."""
    out = []
    deadline = time.time() + timeout_s
    while len(out) < n and time.time() < deadline:
        m = json.loads(await asyncio.wait_for(socket_.recv(), timeout=timeout_s))
        if m.get("type") == kind:
            out.append(m)
    return out


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


class GuardTest(ViewerTest):
    def secret_trial(self, pace=20):
        secret = self.s.path("secret")
        with open(secret, "w") as f:
            f.write(SECRET)
        os.chmod(secret, 0o600)
        server = self.s.start(f"{BIN}/troupe-server", ENV1, "--seed", "3", "--lcm-url", self.s.url, "--pace", str(pace),
                              "--snapshot-every", "1", "--results", self.s.path("results.json"), "--secret-file", secret)
        self.s.start(f"{BIN}/troupe-robot", "--robots", "robot0,robot1,robot2,robot3", "--algorithm", "timer", "--seed", "3",
                     "--lcm-url", self.s.url, "--secret-file", secret)
        return server, secret

    def frame(self, port):
        return http_json(f"http://127.0.0.1:{port}/frame.json")["frame"]

    def stats(self, port):
        return http_json(f"http://127.0.0.1:{port}/stats.json")

    def assert_running(self, port):
        a = self.frame(port).get("step", -1)
        time.sleep(1.0)
        f = self.frame(port)
        self.assertEqual(f.get("state"), "running")
        self.assertGreater(f.get("step", -1), a + 5, "the trial still advances")


class Origin(GuardTest):
    port = 7831

    def test_a_page_of_another_origin_cannot_pause_or_end_a_trial_and_the_viewers_own_page_can(self):
        server, secret = self.secret_trial()
        page = self.s.viewer(8831, "--lcm-url", self.s.url, "--secret-file", secret)
        self.assertRegex(page, r"^http://127\.0\.0\.1:8831/\?token=[0-9a-f]{32}$")
        token = urllib.parse.parse_qs(urllib.parse.urlsplit(page).query)["token"][0]
        deadline = time.time() + 20
        while self.frame(8831).get("step", -1) < 20 and time.time() < deadline:
            time.sleep(0.2)

        # Another site's page, served from another port (another origin), knowing even the token.
        site = self.s.path("site")
        os.mkdir(site)
        with open(os.path.join(site, "evil.html"), "w") as f:
            f.write("<script>window.seen = [];"
                    f"for (const q of ['', '?token={token}']) {{"
                    "  const ws = new WebSocket('ws://127.0.0.1:8831/ws' + q);"
                    "  ws.onopen = () => { seen.push('open'); ws.send(JSON.stringify({cmd: 'pause'}));"
                    "                      ws.send(JSON.stringify({cmd: 'end'})); };"
                    "  ws.onclose = (e) => seen.push('closed');"
                    "}</script>")
        class Quiet(http.server.SimpleHTTPRequestHandler):
            def __init__(self, *a, **k):
                super().__init__(*a, directory=site, **k)

            def log_message(self, *args):
                pass
        handler = Quiet
        other = http.server.ThreadingHTTPServer(("127.0.0.1", 8931), handler)
        threading.Thread(target=other.serve_forever, daemon=True).start()
        try:
            self.browser = cdp.Browser("http://127.0.0.1:8931/evil.html", debug_port=9331)
            self.browser.wait_for("seen.length === 2")
            self.assertEqual(self.browser.evaluate("seen"), ["closed", "closed"], "both WebSockets refused")
        finally:
            other.shutdown()
        self.assert_running(8831)

        # A script with no Origin and no token watches, and its controls are refused and counted.
        async def tokenless():
            async with websockets.connect("ws://127.0.0.1:8831/ws") as ws:
                await ws.send(json.dumps({"cmd": "pause"}))
                await ws.send(json.dumps({"cmd": "end"}))
                return await replies(ws, 2)
        refused = run(tokenless())
        self.assertEqual([m["cmd"] for m in refused], ["pause", "end"])
        self.assertIn("token", refused[0]["error"])
        # One that claims another origin is refused at the handshake, token or not.
        async def foreign():
            return await websockets.connect(ws_url(page), origin="http://evil.example.com")
        with self.assertRaises(websockets.exceptions.InvalidStatusCode) as raised:
            run(foreign())
        self.assertEqual(raised.exception.status_code, 403)
        # DNS rebinding: another name that leads here gets nothing.
        request = urllib.request.Request("http://127.0.0.1:8831/frame.json", headers={"Host": "evil.example.com:8831"})
        with self.assertRaises(urllib.error.HTTPError) as raised:
            urllib.request.urlopen(request, timeout=5)
        self.assertEqual(raised.exception.code, 421)
        self.assert_running(8831)
        s = self.stats(8831)
        self.assertEqual(s["refused_controls"], 2)
        self.assertGreaterEqual(s["refused_requests"], 4)  # the two of the other site's page, the script's, the Host

        # The viewer's own page, opened from the address it printed, pauses and ends it.
        self.browser.call("Page.navigate", url=page)
        self.browser.wait_for("troupe.frame && troupe.frame.step > 0 && document.getElementById('link').textContent === 'connected'")
        self.browser.click_element("pause")
        self.browser.wait_for("troupe.frame.state === 'paused'", timeout_s=10)
        paused_at = self.stable_step()
        self.browser.evaluate("troupe.cmd({cmd: 'end'})")
        self.assertEqual(server.wait(timeout=20), 0, self.s.log_text())
        with open(self.s.path("results.json")) as f:
            r = json.load(f)
        self.assertEqual((r["status"], r["steps"]), ("ended", paused_at))


class Limits(GuardTest):
    port = 7832

    def test_pages_past_the_limit_are_refused_and_the_page_is_still_served(self):
        self.s.trial(pace=10)
        page = self.s.viewer(8832, "--lcm-url", self.s.url)
        watch_url = ws_url(page).split("?")[0]  # a watcher: no token

        async def hold(url, n):
            held = [await websockets.connect(url, open_timeout=5, max_queue=None) for _ in range(n)]
            try:
                await websockets.connect(url, open_timeout=5)
                refused = None
            except websockets.exceptions.InvalidStatusCode as e:
                refused = e.status_code
            return held, refused
        loop = asyncio.new_event_loop()
        watchers, refused = loop.run_until_complete(hold(watch_url, MAX_PAGES))
        controllers = []
        try:
            self.assertEqual(refused, 503, "one watching page past the limit")
            start = time.time()
            with urllib.request.urlopen("http://127.0.0.1:8832/", timeout=5) as r:
                self.assertEqual(r.status, 200)
            self.assertEqual(self.stats(8832)["pages"], MAX_PAGES)
            self.assertLess(time.time() - start, 2.0, "GET / and GET /stats.json served at once")
            # Watchers (who need no token) holding every place of theirs do not lock out the page with the token.
            controllers, refused = loop.run_until_complete(hold(ws_url(page), MAX_CONTROL_PAGES))
            self.assertEqual(refused, 503, "one page with the token past its own limit")
            self.assertEqual(self.stats(8832)["pages"], MAX_PAGES + MAX_CONTROL_PAGES)
            # A browser's page past the limit says why.
            self.browser = cdp.Browser(page, debug_port=9332)
            text = self.browser.wait_for("document.getElementById('link').textContent.includes('at most') &&"
                                         " document.getElementById('link').textContent")
            self.assertIn(f"at most {MAX_CONTROL_PAGES} pages", text)
            # One closed: the page gets in on its next try.
            loop.run_until_complete(controllers.pop().close())
            self.browser.wait_for("document.getElementById('link').textContent === 'connected' && troupe.frame && troupe.frame.step > 0",
                                  timeout_s=10)
            self.assertGreaterEqual(self.stats(8832)["refused_pages"], 3)
        finally:
            for ws in watchers + controllers:
                loop.run_until_complete(ws.close())
            loop.close()

    def test_an_oversized_message_closes_only_its_page_and_memory_stays_bounded(self):
        self.s.trial(pace=10)
        # Under AddressSanitizer (tools/troupe asan) freed blocks are held back for a while (256 MB by
        # default) before they are returned, which this test would count as kept: a small hold.
        env = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") + ":quarantine_size_mb=8")
        page = self.s.viewer(8833, "--lcm-url", self.s.url, env=env)
        viewer = self.s.processes[-1]
        before = rss_kb(viewer.pid)

        async def go():
            async with websockets.connect(ws_url(page), max_size=2**24) as watcher:
                codes = []
                for _ in range(4):
                    big = await websockets.connect(ws_url(page), max_size=2**24)
                    await big.send("{" + " " * (25 << 20) + "}")
                    try:
                        while True:
                            await asyncio.wait_for(big.recv(), timeout=10)
                    except websockets.exceptions.ConnectionClosed as e:
                        codes.append(e.code)
                # The other page was not closed, and still gets frames.
                await replies(watcher, 1, "frame")
                for _ in range(3):
                    await watcher.send(json.dumps({"cmd": "hello"}))
                return codes, len(await replies(watcher, 2, "frame"))
        codes, frames = run(go())
        self.assertEqual(codes, [1009] * 4, "message too big")
        self.assertEqual(frames, 2)
        self.assertEqual(self.stats(8833)["oversized_messages"], 4)
        grown_mb = (rss_kb(viewer.pid) - before) / 1024
        print(f"after four 25 MB messages the viewer holds {grown_mb:.1f} MB more", file=sys.stderr)
        self.assertLess(grown_mb, 40, f"after four 25 MB messages the viewer holds {grown_mb:.0f} MB more")
        self.assertIsNone(viewer.poll())

    def test_slow_requests_do_not_stop_the_page_being_served(self):
        self.s.viewer(8834, "--lcm-url", self.s.url)
        slow = []
        for _ in range(50):
            c = socket.create_connection(("127.0.0.1", 8834))
            c.sendall(b"GET / HTTP/1.1\r\nHost: 127.0.0.1:8834\r\n")
            slow.append(c)
        try:
            time.sleep(0.5)
            start = time.time()
            with urllib.request.urlopen("http://127.0.0.1:8834/", timeout=10) as r:
                self.assertEqual(r.status, 200)
            self.assertLess(time.time() - start, 2.0, "GET / served beside 50 slow requests")
            # A header a second is not enough: each slow request is closed after the request timeout.
            closed_by = time.time() + REQUEST_TIMEOUT_S + 5
            open_ = list(slow)
            while open_ and time.time() < closed_by:
                for c in list(open_):
                    try:
                        c.sendall(b"X-Slow: 1\r\n")
                        c.settimeout(0.01)
                        if c.recv(4096) == b"":
                            open_.remove(c)
                    except socket.timeout:
                        pass
                    except OSError:
                        open_.remove(c)
                time.sleep(0.5)
            self.assertEqual(len(open_), 0, f"{len(open_)} of 50 slow requests still held after {REQUEST_TIMEOUT_S + 5:.0f} s")
        finally:
            for c in slow:
                c.close()


class Messages(GuardTest):
    port = 7835

    def test_malformed_live_messages_are_answered_counted_and_the_viewer_lives(self):
        self.s.trial(pace=10)
        page = self.s.viewer(8835, "--lcm-url", self.s.url)
        viewer = self.s.processes[-1]
        bad = [{"cmd": "lasers", "on": 1}, {"cmd": "select", "robot": "x"}, {"cmd": "step", "steps": "x"},
               {"cmd": "step", "steps": -3}, {"cmd": "fly"}, [1, 2], "not json"]

        async def go():
            async with websockets.connect(ws_url(page)) as ws:
                for m in bad:
                    await ws.send(m if isinstance(m, str) else json.dumps(m))
                return await replies(ws, len(bad))
        answers = run(go())
        self.assertEqual(len(answers), len(bad), "each answered with an error")
        self.assertIn("'on'", answers[0]["error"])
        self.assertIsNone(viewer.poll(), "troupe-view still runs")
        self.assertEqual(self.stats(8835)["bad_messages"], len(bad))
        viewer.terminate()
        self.assertEqual(viewer.wait(timeout=10), 0)
        self.assertIn(f"bad_messages {len(bad)}", self.s.log_text())

    def test_malformed_replay_messages_are_answered_and_a_good_seek_still_works(self):
        log = self.s.path("trial")
        p = self.s.start(f"{BIN}/troupe-run", "trial", ENV1, "--engine", "inprocess", "--algorithm", "timer", "--seed", "5",
                         "--time-limit-s", "20", "--record", "--out", log)
        self.assertEqual(p.wait(timeout=120), 0, self.s.log_text())
        page = self.s.viewer(8836, "--replay", os.path.join(log, "trial.lcmlog"))
        bad = [{"cmd": "seek", "step": "x"}, {"cmd": "speed", "x": "fast"}, {"cmd": "seek", "step": 1.5},
               {"cmd": "speed", "x": -1}, {"cmd": "end"}]

        async def go():
            async with websockets.connect(ws_url(page)) as ws:
                for m in bad:
                    await ws.send(json.dumps(m))
                answers = await replies(ws, len(bad))
                await ws.send(json.dumps({"cmd": "pause"}))
                await ws.send(json.dumps({"cmd": "seek", "step": 100}))
                for _ in range(100):
                    f = (await replies(ws, 1, "frame"))[0]
                    if f.get("step") == 100 and not f["clock"]["playing"]:
                        return answers, f
                return answers, None
        answers, frame = run(go())
        self.assertEqual(len(answers), len(bad))
        self.assertIsNotNone(frame, "the seek after the bad messages was taken")
        self.assertEqual(self.stats(8836)["bad_messages"], len(bad))


class Files(GuardTest):
    port = 7837

    def test_replay_and_render_refuse_a_device_a_fifo_and_a_file_of_zeros_at_once(self):
        fifo = self.s.path("fifo")
        os.mkfifo(fifo)
        zeros = self.s.path("zeros.lcmlog")
        with open(zeros, "wb") as f:
            f.write(bytes(4 << 20))
        for path, why in (("/dev/zero", "character device"), (fifo, "FIFO"), (zeros, "not an LCM log")):
            for argv in (["--replay", path, "--port", "8837"], ["render", path, "--out", self.s.path("x.png")]):
                start = time.time()
                p = subprocess.run([f"{BIN}/troupe-view", *argv], capture_output=True, text=True, timeout=10)
                self.assertEqual(p.returncode, 1, (argv, p.stderr))
                self.assertIn(path, p.stderr)
                self.assertIn(why, p.stderr)
                self.assertLess(time.time() - start, 3.0, argv)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], *sys.argv[3:]])
