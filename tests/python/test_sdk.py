"""The Python SDK (client/python), checked as a user would: its example forager
and troupe-robot processes in real trials with a real troupe-server over LCM.
Run with the Python of the venv tools/troupe makes (.venv), each case in a
network namespace of its own under ctest (tools/in_netns.sh).

    test_sdk.py BUILD_DIR SOURCE_DIR [unittest names...]
"""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

BUILD, SOURCE = sys.argv[1], sys.argv[2]
BIN = os.path.join(BUILD, "bin")
EXAMPLE = os.path.join(SOURCE, "client", "python", "examples", "standard_forager.py")

import lcm  # noqa: E402  (PyPI's, in the venv)
from troupe_lcm import trial_status_t  # noqa: E402  (packaged with the SDK)

import troupe  # noqa: E402


class Scratch:
    """A folder, processes that are always ended, a port of the case's own, and the status heard on the trial."""

    def __init__(self, port):
        self.dir = tempfile.mkdtemp(prefix="troupe-sdk-")
        self.url = f"udpm://239.255.76.67:{port}?ttl=0"
        self.log = open(os.path.join(self.dir, "log.txt"), "w")
        self.processes = []
        self.status = None

    def path(self, name):
        return os.path.join(self.dir, name)

    def start(self, *argv):
        p = subprocess.Popen(list(argv), stdout=self.log, stderr=subprocess.STDOUT)
        self.processes.append(p)
        return p

    def server(self, world, *extra):
        return self.start(os.path.join(BIN, "troupe-server"), world, "--lcm-url", self.url, "--results",
                          self.path("results.json"), "--seed", "2", *extra)

    def python_robot(self, name, *extra):
        return self.start(sys.executable, EXAMPLE, "--robot", name, "--lcm-url", self.url, "--seed", "2", *extra)

    def troupe_robot(self, name, *extra):
        return self.start(os.path.join(BIN, "troupe-robot"), "--robot", name, "--algorithm", "standard", "--seed", "2",
                          "--lcm-url", self.url, *extra)

    def results(self):
        with open(self.path("results.json")) as f:
            return json.load(f)

    def log_text(self):
        self.log.flush()
        with open(self.path("log.txt")) as f:
            return f.read()

    def world(self, text):
        with open(self.path("world.yaml"), "w") as f:
            f.write(text)
        return self.path("world.yaml")

    def wait_for_step(self, step, timeout_s):
        """Listens to STATUS until the trial reaches step; returns the last status heard."""
        lc = lcm.LCM(self.url)

        def on_status(channel, data):
            self.status = trial_status_t.decode(data)

        lc.subscribe("TROUPE/STATUS", on_status)
        until = time.monotonic() + timeout_s
        while time.monotonic() < until and (self.status is None or self.status.header.step < step):
            lc.handle_timeout(50)
        return self.status

    def close(self, keep):
        for p in self.processes:
            if p.poll() is None:
                p.kill()
                p.wait()
        self.log.close()
        if not keep:
            shutil.rmtree(self.dir, ignore_errors=True)


def open_world(time_limit_s, rest):
    """A 6 m square arena with home along its west wall, and what rest adds (pucks, robots)."""
    return (f"name: sdk\ntime_limit_s: {time_limit_s}\narena: {{width_m: 6, height_m: 6}}\n"
            "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n" + rest)


def write_secret(path, text):
    """Writes a secret file as troupe keeps one: created anew, readable by its owner only."""
    if os.path.exists(path):
        os.unlink(path)
    with os.fdopen(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600), "w") as f:
        f.write(text)


def robot_of(results, name):
    return next(r for r in results["robots"] if r["name"] == name)


class SdkCase(unittest.TestCase):
    PORT = 0

    def setUp(self):
        self.s = Scratch(self.PORT)

    def tearDown(self):
        failed = any(e for _, e in (self._outcome.result.errors + self._outcome.result.failures) if e)
        if failed:
            print(f"kept {self.s.dir}; log:\n{self.s.log_text()[-3000:]}", file=sys.stderr)
        self.s.close(keep=failed)


class Env1(SdkCase):
    PORT = 23107

    def test_one_python_robot_and_three_troupe_robots_complete_an_env1_trial_with_a_secret(self):
        s = self.s
        with open(os.path.join(SOURCE, "worlds", "env1.yaml")) as f:
            env1 = s.world(f.read())
        write_secret(s.path("secret"), os.urandom(32).hex() + "\n")
        server = s.server(env1, "--secret-file", s.path("secret"))
        python = s.python_robot("robot0", "--secret-file", s.path("secret"))
        others = [s.troupe_robot(f"robot{i}", "--secret-file", s.path("secret")) for i in (1, 2, 3)]
        self.assertEqual(server.wait(timeout=600), 0, s.log_text()[-3000:])
        self.assertEqual(python.wait(timeout=10), 0)
        for p in others:
            self.assertEqual(p.wait(timeout=10), 0)
        r = s.results()
        self.assertEqual(r["status"], "done", "every puck home")
        self.assertEqual(r["counters"]["bad_mac"], 0, "the SDK's MACs are the server's")
        py = robot_of(r, "robot0")
        self.assertEqual(py["detaches"], 0)
        self.assertEqual(py["steps_reported"], r["steps"], "the Python robot answered every step")
        self.assertGreater(py["behaviours"]["visual_servo"]["steps"], 0)
        self.assertGreater(py["behaviours"]["homing"]["steps"], 0)


class Example(SdkCase):
    PORT = 23421

    def test_the_example_forager_alone_brings_both_pucks_home(self):
        s = self.s
        world = s.world(open_world(1200, "pucks: {list: [{x_m: 2.2, y_m: 3, colour: red}, {x_m: 4.5, y_m: 4.5, colour: green}]}\n"
                                       "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 180}\n"))
        server = s.server(world)
        robot = s.python_robot("robot0")
        self.assertEqual(server.wait(timeout=120), 0, s.log_text()[-3000:])
        self.assertEqual(robot.wait(timeout=10), 0)
        r = s.results()
        self.assertEqual(r["status"], "done")
        self.assertEqual([d["colour"] for d in r["deposits"]], ["red", "green"])
        self.assertEqual(robot_of(r, "robot0")["deposits"], 2)

    def test_in_real_time_the_python_robot_drives_at_the_servers_pace(self):
        s = self.s
        world = s.world(open_world(20, "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 0}\n"))
        server = s.server(world, "--realtime", "10")
        robot = s.python_robot("robot0")
        self.assertEqual(server.wait(timeout=60), 0, s.log_text()[-3000:])
        self.assertEqual(robot.wait(timeout=10), 0)
        r = s.results()
        self.assertEqual(r["mode"], "realtime")
        self.assertEqual(r["counters"]["watchdog_stops"], 0, "it answered within the watchdog all along")
        self.assertGreater(robot_of(r, "robot0")["steps_reported"], 150)
        self.assertGreater(robot_of(r, "robot0")["behaviours"]["random_walk"]["steps"], 0)


class Leave(SdkCase):
    PORT = 24049

    def test_a_robot_on_a_data_lane_that_detaches_from_its_step_function_leaves_cleanly(self):
        s = self.s
        world = s.world(open_world(60, "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 0}\n"
                                       "  - {name: robot1, x_m: 4, y_m: 4, heading_deg: 0}\n"))
        server = s.server(world)
        s.troupe_robot("robot1")
        robot = troupe.Robot("robot0", lcm_url=s.url, data_lane=0)
        steps = []

        def step(r):
            steps.append(r.step)
            if len(steps) == 50:
                robot.detach("done after 50 steps")
            return troupe.Command(vx=0.1, behaviour="random_walk")

        self.assertEqual(robot.run(step), troupe.EXIT_OK, robot.error)
        self.assertEqual(len(steps), 50)
        self.assertEqual(steps, list(range(steps[0], steps[0] + 50)), "one call per step, in order")
        self.assertEqual(server.wait(timeout=60), 0, s.log_text()[-3000:])
        r = s.results()
        self.assertEqual(r["counters"]["detaches_requested"], 1)
        self.assertEqual(r["counters"]["refused_lanes"], 0, "data lane 0 of the trial's URL")
        self.assertEqual(robot_of(r, "robot0")["steps_reported"], 49, "the 50th step was left unanswered: it detached")


class MixedTeam(SdkCase):
    PORT = 24577

    def test_a_python_controller_drives_a_small_robot_of_the_mixed_team_by_its_infrared_ring_and_bumper(self):
        """worlds/mixed_team.yaml with small0 driven from Python: it has no laser, and wanders by its IR ring and bumper."""
        s = self.s
        with open(os.path.join(SOURCE, "worlds", "mixed_team.yaml")) as f:
            text = f.read().replace("time_limit_s: 43200", "time_limit_s: 60")
        world = s.world(text)
        server = s.server(world)
        others = [s.troupe_robot(name) for name in ("pioneer0", "pioneer1", "small1")]
        robot = troupe.Robot("small0", lcm_url=s.url)
        seen = {"steps": 0, "near": 0, "pressed": 0, "beams": set(), "segments": set(), "laser": set()}
        start = []

        def step(r):
            seen["steps"] += 1
            ring, bumper = r.rangers[0], r.bumpers[0]
            seen["beams"].add(ring.ranges_count)
            seen["segments"].add(len(bumper.segments))
            seen["laser"].add(r.laser.scan_count)
            if not start:
                start.append((r.gps.x, r.gps.y))
            ahead = [x for x, b in zip(ring.ranges, ring.beams) if abs(b.yaw) < math.pi / 2 and x < ring.max_range]
            if ahead:
                seen["near"] += 1
            if bumper.pressed:
                seen["pressed"] += 1
            if ahead or bumper.pressed:
                return troupe.Command(vx=0.0, va=1.5, behaviour="collision_avoidance")
            return troupe.Command(vx=0.2, behaviour="random_walk")

        self.assertEqual(robot.run(step), troupe.EXIT_OK, robot.error)
        self.assertEqual(server.wait(timeout=120), 0, s.log_text()[-3000:])
        for p in others:
            self.assertEqual(p.wait(timeout=10), 0)
        r = s.results()
        self.assertEqual(r["status"], "truncated", "a minute is too short for 24 pucks")
        me = robot_of(r, "small0")
        self.assertEqual(me["steps_reported"], r["steps"], "the Python robot answered every step")
        self.assertEqual(seen["beams"], {8}, "its IR ring: 8 beams every step")
        self.assertEqual(seen["segments"], {4}, "its bumper: 4 arcs")
        self.assertEqual(seen["laser"], {0}, "its model has no laser")
        self.assertGreater(seen["near"], 0, "in a minute of wandering the ring saw something ahead")
        self.assertGreater(me["behaviours"]["random_walk"]["steps"], me["behaviours"]["collision_avoidance"]["steps"])
        self.assertGreater(me["behaviours"]["collision_avoidance"]["episodes"], 0)


class Supervise(SdkCase):
    PORT = 24361

    def test_a_supervisor_with_the_secret_pauses_steps_and_ends_the_trial_and_one_without_is_ignored(self):
        s = self.s
        write_secret(s.path("secret"), os.urandom(32).hex() + "\n")
        world = s.world(open_world(600, "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 0}\n"))
        server = s.server(world, "--secret-file", s.path("secret"), "--pace", "20")
        s.troupe_robot("robot0", "--secret-file", s.path("secret"))
        sup = troupe.Supervisor(lcm_url=s.url, secret_file=s.path("secret"))
        stranger = troupe.Supervisor(lcm_url=s.url)
        self.assertNotEqual(sup.wait_for_trial(), 0, s.log_text())
        stranger.wait_for_trial()

        def settle(seconds):
            until = time.monotonic() + seconds
            while time.monotonic() < until:
                sup.lcm.handle_timeout(20)

        sup.pause()
        settle(0.8)
        paused_at = sup.status.header.step
        self.assertEqual(sup.status.state, trial_status_t.PAUSED)
        stranger.resume()  # no MAC: ignored, the trial stays paused
        stranger.end()
        settle(0.8)
        self.assertEqual(sup.status.header.step, paused_at)
        sup.step(10)
        settle(0.8)
        self.assertEqual(sup.status.header.step, paused_at + 10)
        sup.end()
        self.assertEqual(server.wait(timeout=20), 0, s.log_text()[-3000:])
        r = s.results()
        self.assertEqual(r["end_reason"], "supervisor")
        self.assertEqual(r["steps"], paused_at + 10)
        self.assertEqual(r["counters"]["bad_mac"], 2, "the stranger's resume and end")
        self.assertEqual(r["counters"]["replayed"], 0)


class Restart(SdkCase):
    PORT = 23733

    def test_the_python_robot_killed_and_restarted_attaches_again(self):
        s = self.s
        with open(os.path.join(SOURCE, "worlds", "env1.yaml")) as f:
            text = f.read().replace("time_limit_s:", "time_limit_s: 300 #", 1)
        world = s.world(text)
        server = s.server(world, "--pace", "50", "--deadline-ms", "300")
        first = s.python_robot("robot0")
        for i in (1, 2, 3):
            s.troupe_robot(f"robot{i}")
        status = s.wait_for_step(300, 30)
        self.assertIsNotNone(status, s.log_text())
        first.send_signal(signal.SIGKILL)
        first.wait()
        killed_at = status.header.step
        status = s.wait_for_step(killed_at + 200, 30)  # the trial goes on without it
        restarted = s.python_robot("robot0")
        self.assertEqual(server.wait(timeout=120), 0, s.log_text()[-3000:])
        self.assertEqual(restarted.wait(timeout=10), 0)
        r = s.results()
        self.assertEqual(r["steps"], 3000)
        py = robot_of(r, "robot0")
        self.assertEqual(py["detaches"], 1, "dropped once, at its deadline")
        self.assertEqual(r["counters"]["detaches_deadline"], 1)
        self.assertEqual(r["counters"]["attaches"], 5, "four at the start, robot0 once more")
        # It answered up to the kill, missed the steps until it came back, and answered from then on.
        self.assertLess(py["steps_reported"], r["steps"] - 200)
        self.assertGreater(py["steps_reported"] - killed_at, 1000, "it answered for most of the trial after coming back")


class Attach(SdkCase):
    PORT = 24677

    def secret(self):
        write_secret(self.s.path("secret"), os.urandom(32).hex() + "\n")
        return self.s.path("secret")

    def test_an_unsigned_request_with_the_robots_nonce_sent_first_does_not_turn_it_away(self):
        from troupe_lcm import attach_request_t
        s = self.s
        secret = self.secret()
        world = s.world(open_world(20, "pucks: {list: [{x_m: 4.5, y_m: 4.5, colour: red}]}\n"
                                       "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 0}\n"))
        # The robot first: it asks while no server is there, and an attacker hears its nonce.
        robot = s.python_robot("robot0", "--secret-file", secret)
        lc = lcm.LCM(s.url)
        heard = []
        lc.subscribe("TROUPE/ATTACH", lambda channel, data: heard.append(attach_request_t.decode(data)))
        until = time.monotonic() + 10
        while not heard and time.monotonic() < until:
            lc.handle_timeout(50)
        self.assertTrue(heard, s.log_text())
        forged = attach_request_t()
        forged.robot, forged.client_nonce = "robot0", heard[0].client_nonce  # no MAC
        for _ in range(20):
            lc.publish("TROUPE/ATTACH", forged.encode())
            time.sleep(0.005)
        server = s.server(world, "--secret-file", secret)
        for _ in range(300):  # the first requests the server hears are the attacker's
            lc.publish("TROUPE/ATTACH", forged.encode())
            time.sleep(0.005)
        self.assertEqual(server.wait(timeout=60), 0, s.log_text()[-3000:])
        self.assertEqual(robot.wait(timeout=10), 0, "the robot took the refusal of the forged request for its own")
        r = s.results()
        self.assertGreaterEqual(r["counters"]["bad_mac"], 1)
        self.assertEqual(r["counters"]["attaches"], 1)
        self.assertEqual(robot_of(r, "robot0")["steps_reported"], r["steps"])

    def test_a_robot_with_a_secret_takes_no_unsigned_reply_and_says_the_server_has_no_secret(self):
        s = self.s
        world = s.world(open_world(20, "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 0}\n"))
        s.server(world, "--start-wait-ms", "20000")  # no secret: it signs nothing
        robot = troupe.Robot("robot0", lcm_url=s.url, secret_file=self.secret(), attach_timeout_s=1.5)
        self.assertEqual(robot.attach(), troupe.EXIT_REFUSED, robot.error)
        self.assertIn("attach replies carried no MAC, so none was taken: it runs without a trial secret", robot.error)
        self.assertGreaterEqual(robot.dropped["unsigned"], 2)
        self.assertIsNone(robot.attachment)

    def test_a_robot_detached_at_its_deadline_attaches_again_with_a_fresh_nonce(self):
        s = self.s
        secret = self.secret()
        world = s.world(open_world(30, "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 0}\n"))
        server = s.server(world, "--secret-file", secret, "--deadline-ms", "300", "--pace", "20")
        robot = troupe.Robot("robot0", lcm_url=s.url, secret_file=secret, reattach=True)
        nonces, steps = [], []

        def step(readings):
            steps.append(readings.step)
            if len(steps) == 20:
                time.sleep(1.0)  # past its deadline: detached, then attached again
            return troupe.Command(vx=0.0, behaviour="random_walk")

        self.assertEqual(robot.run(step, on_attach=lambda a: nonces.append(robot.nonce)), troupe.EXIT_OK, robot.error)
        self.assertEqual(server.wait(timeout=60), 0, s.log_text()[-3000:])
        self.assertEqual(len(nonces), 2, "attached twice")
        self.assertNotEqual(nonces[0], nonces[1], "each attachment its own nonce")
        r = s.results()
        self.assertEqual(r["counters"]["attaches"], 2)
        self.assertEqual(r["counters"]["detaches_deadline"], 1)
        self.assertEqual(r["counters"]["replayed"], 0)


class Api(unittest.TestCase):
    def test_data_lane_urls_follow_the_protocol(self):
        self.assertEqual(troupe.data_lane_url("udpm://239.255.76.67:7667?ttl=1", 2), "udpm://239.255.76.67:7672?ttl=1")
        with self.assertRaises(ValueError):
            troupe.data_lane_url("tcpq://localhost:7700", 0)

    def test_readings_with_a_gripper_state_no_server_sends_do_not_raise(self):
        from troupe_lcm import robot_data_t
        d = robot_data_t()
        d.gripper.paddles, d.gripper.lift = 9, 77  # what a forged DATA might carry
        r = troupe.Readings.from_wire(d)
        self.assertEqual(r.gripper.state, troupe.PaddleState.MOVING)
        self.assertEqual(r.gripper.lift, troupe.LiftState.MOVING)

    def test_ranger_and_bumper_readings_decode_with_each_beams_pose_and_each_arc(self):
        from troupe_lcm import bumper_data_t, ranger_data_t, robot_data_t
        d = robot_data_t()
        g = ranger_data_t()
        g.fov_rad, g.min_range_m, g.max_range_m, g.count = 0.25, 0.02, 5.0, 2
        g.ranges_m, g.beam_x_m, g.beam_y_m, g.beam_yaw_rad = [1.5, 5.0], [0.1, -0.1], [0.0, 0.05], [0.0, 3.0]
        b = bumper_data_t()
        b.count, b.pressed, b.start_rad, b.end_rad = 2, [0, 1], [-0.5, 1.0], [0.5, 2.0]
        d.rangers_count, d.rangers, d.bumpers_count, d.bumpers = 1, [g], 1, [b]
        r = troupe.Readings.from_wire(robot_data_t.decode(d.encode()))  # through the wire's bytes
        self.assertEqual(len(r.rangers), 1)
        self.assertEqual(r.rangers[0].ranges_count, 2)
        self.assertAlmostEqual(r.rangers[0].ranges[0], 1.5, places=6)
        self.assertAlmostEqual(r.rangers[0].max_range, 5.0, places=6)
        self.assertAlmostEqual(r.rangers[0].fov, 0.25, places=6)
        self.assertAlmostEqual(r.rangers[0].beams[1].x, -0.1, places=6)
        self.assertAlmostEqual(r.rangers[0].beams[1].yaw, 3.0, places=6)
        self.assertEqual([s.pressed for s in r.bumpers[0].segments], [False, True])
        self.assertTrue(r.bumpers[0].pressed)
        self.assertAlmostEqual(r.bumpers[0].segments[1].bearing, 1.5, places=6)
        plain = troupe.Readings.from_wire(robot_data_t())  # a study robot's DATA: no ranger, no bumper
        self.assertEqual((plain.rangers, plain.bumpers), ([], []))

    def test_a_robot_whose_model_has_no_gripper_reads_none(self):
        from troupe_lcm import robot_data_t
        d = robot_data_t()
        d.gripper.paddles, d.gripper.lift = 0, 0
        r = troupe.Readings.from_wire(d)
        self.assertEqual(r.gripper.state, troupe.PaddleState.NONE)
        self.assertEqual(r.gripper.lift, troupe.LiftState.NONE)

    def test_fiducial_readings_decode_with_the_cpp_proxies_names_and_units(self):
        from troupe_lcm import fiducial_data_t, fiducial_item_t, robot_data_t
        d = robot_data_t()
        self.assertEqual(troupe.Readings.from_wire(d).fiducials, [])  # a model without a finder
        f = fiducial_data_t()
        f.min_range_m, f.max_range_m, f.fov_rad = 0.5, 4.0, 3.0
        beacon, robot = fiducial_item_t(), fiducial_item_t()
        beacon.id, beacon.kind, beacon.range_m, beacon.bearing_rad = 7, fiducial_item_t.KIND_BEACON, 1.5, -0.25
        robot.id, robot.kind, robot.range_m, robot.bearing_rad, robot.orientation_rad = 40, fiducial_item_t.KIND_ROBOT, 2.0, 0.5, 1.0
        f.items, f.items_count = [beacon, robot], 2
        d.fiducials, d.fiducials_count = [f], 1
        back = robot_data_t.decode(d.encode())  # through the wire bytes
        r = troupe.Readings.from_wire(back)
        self.assertEqual(len(r.fiducials), 1)
        self.assertEqual((r.fiducials[0].min_range, r.fiducials[0].max_range, r.fiducials[0].fov), (0.5, 4.0, 3.0))
        self.assertEqual(r.fiducials[0].items, [troupe.FiducialItem(7, False, 1.5, -0.25, 0.0),
                                                troupe.FiducialItem(40, True, 2.0, 0.5, 1.0)])

    def test_a_short_secret_is_a_clear_error(self):
        d = tempfile.mkdtemp()
        write_secret(os.path.join(d, "s"), "short\n")
        with self.assertRaisesRegex(ValueError, "5 bytes; at least 16"):
            troupe.read_secret(os.path.join(d, "s"))
        shutil.rmtree(d)

    def test_a_secret_file_is_refused_when_others_may_read_it_or_it_is_not_a_regular_file(self):
        d = tempfile.mkdtemp()
        path = os.path.join(d, "s")
        write_secret(path, os.urandom(32).hex() + "\n")
        self.assertEqual(len(troupe.read_secret(path)), 64)
        os.chmod(path, 0o644)
        with self.assertRaisesRegex(ValueError, "has mode 0644.*chmod 600 " + path):
            troupe.read_secret(path)
        fifo = os.path.join(d, "fifo")
        os.mkfifo(fifo, 0o600)
        with self.assertRaisesRegex(ValueError, "is not a regular file"):  # at once: the open does not wait for a writer
            troupe.read_secret(fifo)
        with self.assertRaisesRegex(ValueError, "is not a regular file"):
            troupe.read_secret("/dev/zero")
        write_secret(path, "k" * 5000)
        with self.assertRaisesRegex(ValueError, "5000 bytes; at most 4096"):
            troupe.read_secret(path)
        shutil.rmtree(d)

    # The worked example of docs/PROTOCOL.md ("Signed server messages, byte for byte"), as the SDK computes it.
    EXAMPLE_SECRET = b"troupe worked example secret\n"
    EXAMPLE_COMMAND_HEX = ("3616be6b66e9b0f1" "0000000000000001" "0000000000000002" "00000003" "723100"
                           "3fd0000000000000" "0000000000000000" "00" "00000003" "676f00" "0000")
    EXAMPLE_COMMAND_MAC = "3d8fdca98f77886fae3cf28a129890c80836d8192d6e623bb452af892a24a6bf"
    EXAMPLE_DATA_HEX = ("50692a26943e2181" "0000000000000001" "0000000000000002" "00000003" "723100"
                        "3fc999999999999a" + "00" * 127)  # 166 bytes
    EXAMPLE_DATA_MAC = "6fe2b3ddb90221865c6f20a6bb11480008ae445bd4c20a2f2dbdae76148f8ecd"

    def example_key(self):
        d = tempfile.mkdtemp()
        write_secret(os.path.join(d, "s"), self.EXAMPLE_SECRET.decode())
        key = troupe.read_secret(os.path.join(d, "s"))
        shutil.rmtree(d)
        return key

    def test_the_worked_examples_bytes_and_macs_are_the_documents(self):
        from troupe_lcm import robot_cmd_t, robot_data_t
        from troupe.auth import with_mac
        key = self.example_key()
        self.assertEqual(key, b"troupe worked example secret")
        cmd = robot_cmd_t()
        cmd.header.trial_id, cmd.header.step, cmd.header.robot = 1, 2, "r1"
        cmd.position2d.vx_mps, cmd.behaviour = 0.25, "go"
        cmd.mac = b""
        self.assertEqual(cmd.encode().hex(), self.EXAMPLE_COMMAND_HEX)
        self.assertEqual(troupe.sign(cmd, key).mac.hex(), self.EXAMPLE_COMMAND_MAC)
        data = robot_data_t()
        data.header.trial_id, data.header.step, data.header.robot = 1, 2, "r1"
        data.sim_time_s = 0.2
        self.assertEqual(with_mac(data, key).hex(), self.EXAMPLE_DATA_HEX + self.EXAMPLE_DATA_MAC)
        # lcm-gen's Python decoder passes over the MAC after the message, as the C++ and Java ones do.
        self.assertEqual(robot_data_t.decode(with_mac(data, key)).header.robot, "r1")

    def test_a_robot_with_a_secret_drops_and_counts_unsigned_forged_and_replayed_server_messages(self):
        from troupe_lcm import detach_t, robot_data_t
        from troupe.auth import with_mac
        key = self.example_key()
        robot = troupe.Robot("r1", lcm_url="udpm://239.255.76.67:7667?ttl=0")
        robot.key = key
        robot.attachment = troupe.Attachment(7, 10, True, 0.1, troupe.Home(0, 1, 0, 1))
        robot._status_step = 9

        def data(step, name="r1", trial=7):
            d = robot_data_t()
            d.header.trial_id, d.header.step, d.header.robot = trial, step, name
            return d

        def status(step, state=trial_status_t.RUNNING, trial=7):
            s = trial_status_t()
            s.header.trial_id, s.header.step, s.state, s.end_reason = trial, step, state, ""
            return s

        robot._on_data("", data(10).encode())                      # unsigned
        robot._on_data("", with_mac(data(10), b"x" * 16))          # another secret's
        robot._on_data("", with_mac(data(10), key)[:-1])           # a MAC cut short
        robot._on_data("", with_mac(data(10, "r2"), key))          # another robot's, sent again
        robot._on_data("", with_mac(data(10, trial=8), key))       # another trial's
        self.assertIsNone(robot._newest)
        robot._on_data("", with_mac(data(11), key))
        self.assertEqual(robot._newest.header.step, 11)
        robot._on_data("", with_mac(data(10), key))                # older than one taken
        robot._on_status("", status(20, trial_status_t.FINISHED).encode())
        robot._on_status("", with_mac(status(12), key))
        robot._on_status("", with_mac(status(11, trial_status_t.FINISHED), key))  # older than one taken
        robot._on_status("", with_mac(status(30, trial=8), key))   # another trial's: not a restart
        self.assertIsNone(robot._over)
        m = detach_t()
        m.header.trial_id, m.header.step, m.header.robot = 7, 12, "r1"
        m.from_server, m.reason, m.client_nonce = True, "forged", robot.nonce
        robot._on_detach("", troupe.sign(m, b"").encode())
        robot._on_detach("", troupe.sign(m, b"y" * 16).encode())
        m.client_nonce = robot.nonce + 1
        robot._on_detach("", troupe.sign(m, key).encode())         # another attachment's
        self.assertIsNone(robot._over)
        self.assertEqual(robot.dropped, {"unsigned": 3, "bad_mac": 3, "replayed": 6})
        m.client_nonce = robot.nonce
        robot._on_detach("", troupe.sign(m, key).encode())
        self.assertEqual(robot._over, troupe.EXIT_SERVER_GONE)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
