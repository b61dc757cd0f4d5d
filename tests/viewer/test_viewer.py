#!/usr/bin/python3
"""The viewer, checked as a person would: a real lock-step trial (troupe-server
and four troupe-robot processes over LCM), troupe-view, and a headless
Chromium looking at the page. Each case runs in a network namespace of its
own under ctest (tools/in_netns.sh).

    test_viewer.py BUILD_DIR SOURCE_DIR [unittest names...]
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.request

BUILD, SOURCE = sys.argv[1], sys.argv[2]
BIN = os.path.join(BUILD, "bin")
sys.path.insert(0, os.path.join(BUILD, "proto_lcm", "gen", "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import cdp  # noqa: E402
import lcmlog  # noqa: E402

ENV1 = os.path.join(SOURCE, "worlds", "env1.yaml")
ROBOT_FILL = (0xD8, 0xD8, 0xD8)  # tools/viewer/palette.hpp kRobotRgb
PUCK_RGB = {0xFF0000: (255, 0, 0), 0x00FF00: (0, 255, 0), 0x0000FF: (0, 0, 255)}
HEADER_PX, MARGIN_PX = 24, 16    # the render's fixed layout (tools/viewer/render.hpp)


def close_to(rgb, want, tolerance=40):
    return all(abs(a - b) <= tolerance for a, b in zip(rgb, want))


def http_json(url):
    with urllib.request.urlopen(url, timeout=5) as r:
        return json.load(r)


class Scratch:
    """A folder, processes that are always ended, and a port base of the case's own."""

    def __init__(self, port):
        self.dir = tempfile.mkdtemp(prefix="troupe-viewer-")
        self.port = port
        self.url = f"udpm://239.255.76.67:{port}?ttl=0"
        self.log = open(os.path.join(self.dir, "log.txt"), "w")
        self.processes = []

    def start(self, *argv, env=None):
        p = subprocess.Popen(list(argv), stdout=self.log, stderr=subprocess.STDOUT, env=env)
        self.processes.append(p)
        return p

    def path(self, name):
        return os.path.join(self.dir, name)

    def trial(self, world=ENV1, algorithm="timer", seed=3, pace=20, results="results.json", extra=()):
        server = self.start(f"{BIN}/troupe-server", world, "--seed", str(seed), "--lcm-url", self.url,
                            "--pace", str(pace), "--snapshot-every", "1", "--results", self.path(results), *extra)
        self.start(f"{BIN}/troupe-robot", "--robots", "robot0,robot1,robot2,robot3", "--algorithm", algorithm,
                   "--seed", str(seed), "--lcm-url", self.url)
        return server

    def viewer(self, http_port, *args, env=None):
        """Starts troupe-view; returns the address it printed (with the run's token)."""
        p = self.start(f"{BIN}/troupe-view", "--port", str(http_port), *args, env=env)
        deadline = time.time() + 10
        while time.time() < deadline:
            said = re.search(rf"open (http://[^ \n]*:{http_port}/[^ \n]*)", self.log_text())
            try:
                http_json(f"http://127.0.0.1:{http_port}/frame.json")
                if said:
                    return said.group(1)
            except OSError:
                pass
            if p.poll() is not None:
                break
            time.sleep(0.1)
        raise AssertionError("troupe-view did not serve its page\n" + self.log_text())

    def log_text(self):
        self.log.flush()
        with open(self.path("log.txt")) as f:
            return f.read()

    def close(self, keep):
        for p in reversed(self.processes):
            if p.poll() is None:
                p.terminate()
        for p in self.processes:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        self.log.close()
        if not keep:
            shutil.rmtree(self.dir, ignore_errors=True)
        else:
            print(f"kept {self.dir}", file=sys.stderr)


class ViewerTest(unittest.TestCase):
    port = 7810

    def setUp(self):
        self.s = Scratch(self.port)
        self.browser = None

    def tearDown(self):
        if self.browser:
            self.browser.close()
        self.s.close(keep=not getattr(self._outcome, "success", True))

    def step_shown(self):
        return self.browser.evaluate("troupe.frame && troupe.frame.step")

    def stable_step(self):
        """The step shown, once it has stopped changing."""
        last = self.step_shown()
        for _ in range(50):
            time.sleep(0.3)
            now = self.step_shown()
            if now == last:
                return now
            last = now
        self.fail("the step shown never settled")

    def assert_bodies_drawn(self, image, to_pixel, robots, pucks, robot_radius_m):
        """Robots' fill and pucks' colours at the pixels their positions map to."""
        seen_robots = 0
        for x, y, yaw in robots:
            # Points half a radius from the centre, away from the heading line and inside the ring:
            # the body's fill. A neighbour's name label may cover some of them, never all.
            seen = []
            for turn in (180, 135, 225, 90, 270):
                a = yaw + math.radians(turn)
                px, py = to_pixel(x + 0.5 * robot_radius_m * math.cos(a), y + 0.5 * robot_radius_m * math.sin(a))
                seen.append(image.getpixel((int(round(px)), int(round(py)))))
            self.assertTrue(any(close_to(rgb, ROBOT_FILL) for rgb in seen), f"robot at ({x:.2f}, {y:.2f}): pixels {seen}")
            seen_robots += 1
        seen_pucks = 0
        for x, y, colour in pucks:
            # Not where a robot, its ring or its name label may cover it.
            if any(math.hypot(x - rx, y - ry) < 0.5 for rx, ry, _ in robots):
                continue
            px, py = to_pixel(x, y)
            rgb = image.getpixel((int(round(px)), int(round(py))))
            self.assertTrue(close_to(rgb, PUCK_RGB[colour]), f"puck {colour:06x} at ({x:.2f}, {y:.2f}): pixel is {rgb}")
            seen_pucks += 1
        self.assertEqual(seen_robots, len(robots))
        self.assertGreater(seen_pucks, 5)


class Live(ViewerTest):
    port = 7811

    def test_the_page_follows_a_lock_step_trial_and_pause_stops_the_server(self):
        server = self.s.trial(pace=20)
        page = self.s.viewer(8811, "--lcm-url", self.s.url)
        self.browser = cdp.Browser(page, debug_port=9311)
        self.browser.wait_for("troupe.geometry && troupe.frame && troupe.frame.robots && troupe.frame.step > 20")
        a = self.step_shown()
        time.sleep(1.0)
        b = self.step_shown()
        self.assertGreater(b, a + 5, "the step shown advances while the trial runs")
        self.assertGreaterEqual(int(self.browser.evaluate("document.getElementById('step').textContent")), b)

        self.browser.click_element("pause")
        paused_at = self.stable_step()
        time.sleep(1.5)
        self.assertEqual(self.step_shown(), paused_at, "paused: the server's step does not advance")
        self.assertEqual(self.browser.evaluate("troupe.frame.state"), "paused")

        self.browser.click_element("resume")
        self.browser.wait_for(f"troupe.frame.step > {paused_at + 10}", timeout_s=10)

        self.browser.click_element("pause")
        final_step = self.stable_step()
        self.assertEqual(self.browser.evaluate("troupe.frame.state"), "paused")
        image = self.browser.screenshot()
        to_pixel_js = self.browser.evaluate("[troupe.transform.scale, document.getElementById('arena').getBoundingClientRect().left,"
                                            " document.getElementById('arena').getBoundingClientRect().top, troupe.transform.ox, troupe.transform.oy]")
        scale, left, top, ox, oy = to_pixel_js

        # End the trial as the End button does (after its confirmation), and read the server's own record.
        self.browser.evaluate("troupe.cmd({cmd: 'end'})")
        self.assertEqual(server.wait(timeout=20), 0, self.s.log_text())
        with open(self.s.path("results.json")) as f:
            r = json.load(f)
        self.assertEqual(r["status"], "ended")
        self.assertEqual(r["steps"], final_step, "the server stopped where the page said it was paused")

        def to_pixel(x, y):
            return left + ox + scale * x, top + oy - scale * y
        robots = [(b["x_m"], b["y_m"], b["yaw_rad"]) for b in r["robots"]]
        colours = http_json("http://127.0.0.1:8811/frame.json")["geometry"]["puck_colors"]
        pucks = [(p["x_m"], p["y_m"], colours[p["index"]]) for p in r["pucks"] if p["status"] == "arena"]
        self.assert_bodies_drawn(image, to_pixel, robots, pucks, r["robot_radius_m"])
        self.assertTrue(close_to(image.getpixel((int(left + ox + scale * 8.5), int(top + oy - scale * 0.3))), (255, 255, 255)),
                        "empty floor is white")

    def test_clicking_a_robot_shows_its_readings_conditions_and_network_row(self):
        self.s.trial(pace=10)
        page = self.s.viewer(8812, "--lcm-url", self.s.url)
        self.browser = cdp.Browser(page, debug_port=9312)
        self.browser.wait_for("troupe.frame && troupe.frame.robots && troupe.frame.step > 5")
        x, y = self.browser.evaluate("troupe.pagePixel(troupe.frame.robots.x[2], troupe.frame.robots.y[2])")
        for kind in ("mousePressed", "mouseReleased"):
            self.browser.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)
        text = self.browser.wait_for("troupe.frame.selected && troupe.frame.selected.state && troupe.frame.selected.readings"
                                     " && document.getElementById('selected').textContent")
        self.assertEqual(self.browser.evaluate("troupe.frame.selected.name"), "robot2")
        for word in ("behaviour", "network row", "obstacle", "inside home", "gps", "laser", "gripper", "timer"):
            self.assertIn(word, text)


    def test_on_the_monitor_url_the_page_watches_pauses_and_inspects_without_joining_the_trial(self):
        monitor = "udpm://239.255.76.68:7819?ttl=0"
        server = self.s.trial(pace=20, extra=("--monitor-url", monitor))
        page = self.s.viewer(8819, "--lcm-url", monitor, "--inspect-url", self.s.url)
        self.browser = cdp.Browser(page, debug_port=9319)
        self.browser.wait_for("troupe.geometry && troupe.frame && troupe.frame.robots && troupe.frame.step > 20")
        self.assertIsNone(self.browser.evaluate("troupe.frame.selected || null"))
        self.browser.evaluate("troupe.selected = 1; troupe.cmd({cmd: 'select', robot: 1})")
        self.browser.wait_for("troupe.frame.selected && troupe.frame.selected.readings && troupe.frame.selected.state",
                              timeout_s=10)  # the viewer joined the trial's own traffic for it
        self.browser.click_element("pause")
        paused_at = self.stable_step()
        self.browser.evaluate("troupe.cmd({cmd: 'end'})")
        self.assertEqual(server.wait(timeout=20), 0, self.s.log_text())
        with open(self.s.path("results.json")) as f:
            r = json.load(f)
        self.assertEqual((r["status"], r["steps"]), ("ended", paused_at), "the supervisor was heard on the monitor URL")


class Recorded(ViewerTest):
    port = 7813

    def record(self, engine, seed=5, limit_s=40, record_format="lcmlog"):
        out = self.s.path(f"trial-{engine}-{record_format}")
        p = self.s.start(f"{BIN}/troupe-run", "trial", ENV1, "--engine", engine, "--algorithm", "standard", "--seed",
                         str(seed), "--time-limit-s", str(limit_s), "--record", "--record-format", record_format, "--out", out,
                         "--lcm-url", self.s.url)
        self.assertEqual(p.wait(timeout=120), 0, self.s.log_text())
        with open(os.path.join(out, "results.json")) as f:
            name = {"lcmlog": "trial.lcmlog", "compact": "trial.tlog", "resim": "trial.trec"}[record_format]
            return os.path.join(out, name), json.load(f)

    def test_a_recorded_log_ends_in_the_state_results_json_records_and_drives_a_live_viewer(self):
        log, r = self.record("lcm")
        snaps = lcmlog.snapshots(log)
        self.assertEqual(snaps[0].header.step, 0)
        self.assertEqual(snaps[-1].header.step, r["steps"])
        self.assertEqual(sorted({s.header.step for s in snaps}), list(range(r["steps"] + 1)), "a snapshot of every step")
        # Every command the server took (a robot may repeat one when UDP lost its first).
        self.assertGreaterEqual(len([e for e in lcmlog.events(log) if e[0].endswith("/CMD")]), 4 * r["steps"])
        self.assertEqual(f"{snaps[-1].state_hash & (2**64 - 1):016x}", r["state_hash"])
        for i, robot in enumerate(r["robots"]):
            self.assertAlmostEqual(snaps[-1].robot_x_m[i], robot["x_m"], places=4)
            self.assertAlmostEqual(snaps[-1].robot_y_m[i], robot["y_m"], places=4)
        # lcm-logplayer drives a live viewer as if the trial ran again.
        self.s.viewer(8813, "--lcm-url", self.s.url)
        player = self.s.start("/usr/bin/lcm-logplayer", "-l", self.s.url, log)
        # What the page would show, as the log plays (the viewer keeps the latest of each message).
        last = {}
        while player.poll() is None or not last:
            shown = http_json("http://127.0.0.1:8813/frame.json")
            if shown["frame"].get("step", -1) >= last.get("step", -1) and "step" in shown["frame"]:
                last = dict(shown["frame"], known=shown["geometry"]["known"])
            time.sleep(0.02)
        self.assertEqual(player.returncode, 0)
        time.sleep(0.5)
        shown = http_json("http://127.0.0.1:8813/frame.json")
        if shown["frame"].get("step", -1) >= last.get("step", -1):
            last = dict(shown["frame"], known=shown["geometry"]["known"])
        self.assertTrue(last["known"])
        self.assertEqual(last["step"], r["steps"])
        self.assertEqual(int(last["state_hash"]), snaps[-1].state_hash & (2**64 - 1))

    def test_an_in_process_recording_is_the_same_trial(self):
        log_lcm, r_lcm = self.record("lcm", seed=9, limit_s=20)
        log_ip, r_ip = self.record("inprocess", seed=9, limit_s=20)
        self.assertEqual(r_lcm["state_hash"], r_ip["state_hash"])
        a = {s.header.step: s.state_hash for s in lcmlog.snapshots(log_lcm)}
        b = {s.header.step: s.state_hash for s in lcmlog.snapshots(log_ip)}
        self.assertEqual(len(a), r_lcm["steps"] + 1)
        self.assertEqual(a, b, "every step's state is the same")

    def test_replay_seek_shows_the_recorded_frame_of_that_step(self):
        log, r = self.record("inprocess", seed=11, limit_s=60)
        page = self.s.viewer(8814, "--replay", log)
        self.browser = cdp.Browser(page, debug_port=9314)
        self.browser.wait_for("troupe.frame && troupe.frame.replay && troupe.frame.clock")
        self.browser.click_element("rpause")
        target = 432
        self.browser.evaluate(f"(() => {{ const s = document.getElementById('slider'); s.value = {target};"
                              " s.dispatchEvent(new Event('input')); })()")
        self.browser.wait_for(f"troupe.frame.step === {target}", timeout_s=10)
        time.sleep(0.3)  # drawn
        image = self.browser.screenshot()
        snap = [s for s in lcmlog.snapshots(log) if s.header.step == target][0]
        g = lcmlog.geometry(log)
        scale, left, top, ox, oy = self.browser.evaluate(
            "[troupe.transform.scale, document.getElementById('arena').getBoundingClientRect().left,"
            " document.getElementById('arena').getBoundingClientRect().top, troupe.transform.ox, troupe.transform.oy]")

        def to_pixel(x, y):
            return left + ox + scale * x, top + oy - scale * y
        robots = list(zip(snap.robot_x_m, snap.robot_y_m, snap.robot_yaw_rad))
        pucks = [(snap.puck_x_m[i], snap.puck_y_m[i], g.puck_colors[i]) for i in range(snap.pucks_count) if snap.puck_status[i] == 0]
        self.assert_bodies_drawn(image, to_pixel, robots, pucks, g.robot_radius_m)
        self.assertEqual(self.browser.evaluate("document.getElementById('step').textContent"), str(target))

    def test_a_resimulation_recording_replays_in_the_page_and_exports_as_its_lcm_log(self):
        log, r = self.record("inprocess", seed=11, limit_s=60)
        trec, r_trec = self.record("inprocess", seed=11, limit_s=60, record_format="resim")
        self.assertEqual(r["state_hash"], r_trec["state_hash"])
        self.assertLess(os.path.getsize(trec) * 100, os.path.getsize(log), "a hundredth of the LCM log")
        page = self.s.viewer(8815, "--replay", trec)
        self.browser = cdp.Browser(page, debug_port=9315)
        self.browser.wait_for("troupe.frame && troupe.frame.replay && troupe.frame.clock")
        self.browser.click_element("rpause")
        hashes = {s.header.step: s.state_hash & (2**64 - 1) for s in lcmlog.snapshots(log)}
        for target in (432, 100, 599):  # forward, back (a re-simulation from the start), forward
            self.browser.evaluate(f"(() => {{ const s = document.getElementById('slider'); s.value = {target};"
                                  " s.dispatchEvent(new Event('input')); })()")
            self.browser.wait_for(f"troupe.frame.step === {target}", timeout_s=10)
            self.assertEqual(int(self.browser.evaluate("troupe.frame.state_hash")), hashes[target])
        exported = self.s.path("exported.lcmlog")
        p = subprocess.run([f"{BIN}/troupe-view", "export", trec, "--out", exported], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(exported, "rb") as a, open(log, "rb") as b:
            self.assertEqual(a.read(), b.read(), "the LCM log, byte for byte")

    def test_render_writes_a_clip_ffprobe_confirms_and_a_still_of_a_known_world_state(self):
        log, r = self.record("inprocess", seed=13, limit_s=30)
        clip = self.s.path("clip.mp4")
        p = subprocess.run([f"{BIN}/troupe-view", "render", log, "--out", clip, "--from", "0", "--to", "20", "--fps", "10",
                            "--speed", "2", "--width", "640"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                "stream=nb_read_frames,width,height,codec_name", "-of", "json", clip],
                               capture_output=True, text=True, check=True)
        stream = json.loads(probe.stdout)["streams"][0]
        self.assertEqual(int(stream["nb_read_frames"]), 101, "20 s at 2 s per second of clip, 10 frames a second")
        self.assertEqual(stream["width"], 640)
        self.assertEqual(stream["codec_name"], "h264")
        gif = self.s.path("clip.gif")
        self.assertEqual(subprocess.run([f"{BIN}/troupe-view", "render", log, "--out", gif, "--to", "4", "--fps", "5",
                                         "--speed", "1"], capture_output=True).returncode, 0)
        probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries", "stream=nb_read_frames",
                                "-of", "csv=p=0", gif], capture_output=True, text=True, check=True)
        self.assertEqual(int(probe.stdout.strip()), 21)

        # The still of step 0 is the world file's own state: the robots on their start line, the pucks on the grid.
        png = self.s.path("start.png")
        self.assertEqual(subprocess.run([f"{BIN}/troupe-view", "render", log, "--out", png, "--from", "0", "--width", "800"],
                                        capture_output=True).returncode, 0)
        from PIL import Image
        image = Image.open(png).convert("RGB")
        self.assertEqual(image.size[0], 800)
        scale = (800 - 2 * MARGIN_PX) / 8.75

        def to_pixel(x, y):
            return MARGIN_PX + scale * x, HEADER_PX + MARGIN_PX + scale * (8.75 - y)
        robots = [(8.0, y, 3.14159265) for y in (2.75, 3.8333, 4.9167, 6.0)]   # worlds/env1.yaml
        g = lcmlog.geometry(log)
        cells = [(2.5 + (c + 0.5) * 3.75 / 6, 2.75 + (row + 0.5) * 3.25 / 4) for row in range(4) for c in range(6)]
        pucks = [(x, y, g.puck_colors[i]) for i, (x, y) in enumerate(cells)]
        self.assert_bodies_drawn(image, to_pixel, robots, pucks, 0.15)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], *sys.argv[3:]])
