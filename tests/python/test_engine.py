"""troupe.engine, the in-process bindings, checked as a user would: trials stepped from
Python against the same trials run by troupe-run (in process) and by troupe-server with
robot processes over real LCM, the arrays against the SDK's readings, batches against
trials stepped alone, and bad input against clear Python exceptions.

    test_engine.py BUILD_DIR SOURCE_DIR [unittest names...]

Run with the venv's Python and build/python on PYTHONPATH (ctest does both), the LCM
case in a network namespace of its own (tools/in_netns.sh).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

BUILD, SOURCE = sys.argv[1], sys.argv[2]
BIN = os.path.join(BUILD, "bin")
WORLDS = os.path.join(SOURCE, "worlds")
EXAMPLE = os.path.join(SOURCE, "client", "python", "examples", "standard_forager.py")

import numpy as np  # noqa: E402

from troupe import Command, GripperAction  # noqa: E402
from troupe.engine import Trial, experiment_trials, load_world, run_batch  # noqa: E402


def world(name):
    return os.path.join(WORLDS, name)


def troupe_run(tmp, world_path, algorithm, seed, *extra):
    """results.json of `troupe-run trial --engine inprocess`."""
    out = os.path.join(tmp, f"run-{len(os.listdir(tmp))}")
    subprocess.run([os.path.join(BIN, "troupe-run"), "trial", world_path, "--algorithm", algorithm, "--seed", str(seed),
                    "--engine", "inprocess", "--out", out, *extra], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "results.json")) as f:
        return json.load(f)


def deposits_by_robot(results):
    return {r["name"]: r["deposits"] for r in results["robots"]}


class Scratch(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="troupe-engine-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)


class SameTrial(Scratch):
    def test_each_study_arena_and_algorithm_ends_as_troupe_run_in_process_ends_it(self):
        for env, algorithm, seed in (("env1.yaml", "standard", 2), ("env2.yaml", "timer", 3), ("env3.yaml", "probabilistic", 4),
                                     ("env4.yaml", "standard", 5)):
            with self.subTest(env=env, algorithm=algorithm):
                t = Trial(world(env), seed=seed, algorithm=algorithm)
                self.assertEqual(t.run(), "done")
                r = troupe_run(self.tmp, world(env), algorithm, seed)
                self.assertEqual(t.state_hash_hex, r["state_hash"])
                self.assertEqual(t.step_index, r["steps"])
                self.assertEqual(t.util_final, r["util_final"])
                self.assertEqual(deposits_by_robot(t.results()), deposits_by_robot(r))

    def test_an_experiments_reading_and_layout_are_the_trial_troupe_run_gives(self):
        spec = next(s for s in experiment_trials(os.path.join(SOURCE, "tools", "experiments", "readings.yaml")) if s.settings)
        t = Trial.of(spec)
        t.run()
        sets = [a for k, v in spec.settings for a in ("--set", f"{k}={v!r}")]
        r = troupe_run(self.tmp, spec.world, spec.algorithm, spec.seed, *sets, *(["--params", spec.params] if spec.params else []))
        self.assertEqual(t.state_hash_hex, r["state_hash"], f"{spec.cell}: {spec.settings}")
        shuffled = Trial(load_world(world("env1.yaml"), layout=7), seed=2, algorithm="standard")
        shuffled.run()
        r = troupe_run(self.tmp, world("env1.yaml"), "standard", 2, "--layout", "7")
        self.assertEqual(shuffled.state_hash_hex, r["state_hash"])
        self.assertNotEqual(shuffled.state_hash_hex, Trial(world("env1.yaml"), seed=2, algorithm="standard").state_hash_hex)

    def test_world_events_of_an_events_file_act_in_process_as_troupe_run_acts_on_them(self):
        events = ("- {at_step: 300, event: robot_fail, robot: robot1, mode: kill}\n"
                  "- {at_step: 900, event: robot_recover, robot: robot1}\n")
        path = os.path.join(self.tmp, "events.yaml")
        with open(path, "w") as f:
            f.write("events:\n" + "".join("  " + line + "\n" for line in events.splitlines()))
        t = Trial(load_world(world("env1.yaml"), events=events), seed=2, algorithm="standard")
        seen = []
        t.add_hook(post_step=lambda step, e: seen.extend((step, w["kind"]) for w in e["world_events"]))
        t.run()
        r = troupe_run(self.tmp, world("env1.yaml"), "standard", 2, "--events", path)
        self.assertEqual(t.state_hash_hex, r["state_hash"])
        self.assertEqual([k for _, k in seen], ["robot_fail", "robot_recover"])

    def test_a_python_robot_in_process_ends_the_trial_as_the_same_robot_over_lcm(self):
        url = "udpm://239.255.76.67:23611?ttl=0"
        results = os.path.join(self.tmp, "results.json")
        log = open(os.path.join(self.tmp, "log.txt"), "w")
        procs = [subprocess.Popen([os.path.join(BIN, "troupe-server"), world("env1.yaml"), "--lcm-url", url, "--results", results,
                                   "--seed", "2"], stdout=log, stderr=subprocess.STDOUT)]
        procs.append(subprocess.Popen([sys.executable, EXAMPLE, "--robot", "robot0", "--lcm-url", url, "--seed", "2"], stdout=log,
                                      stderr=subprocess.STDOUT))
        procs += [subprocess.Popen([os.path.join(BIN, "troupe-robot"), "--robot", f"robot{i}", "--algorithm", "standard", "--seed",
                                    "2", "--lcm-url", url], stdout=log, stderr=subprocess.STDOUT) for i in (1, 2, 3)]
        try:
            self.assertEqual(procs[0].wait(timeout=600), 0)
        finally:
            for p in procs:
                if p.poll() is None:
                    p.kill()
                p.wait()
            log.close()
        with open(results) as f:
            over_lcm = json.load(f)
        in_process = subprocess.run([sys.executable, EXAMPLE, "--robot", "robot0", "--world", world("env1.yaml"), "--seed", "2"],
                                    check=True, capture_output=True, text=True).stdout
        self.assertEqual(over_lcm["status"], "done")
        self.assertIn(f"state hash {over_lcm['state_hash']}", in_process)
        self.assertIn(f"at step {over_lcm['steps']},", in_process)
        self.assertIn(f"deposits {deposits_by_robot(over_lcm)}", in_process)

    def test_a_team_driven_by_arrays_ends_as_the_same_commands_given_one_by_one(self):
        def commands(step, n):
            vx = np.array([0.3 if (step // 40 + i) % 3 else -0.1 for i in range(n)])
            va = np.array([0.5 * np.sin(step / 30 + i) for i in range(n)])
            g = np.array([GripperAction.CLOSE if step % 200 == 100 + i else GripperAction.NONE for i in range(n)], dtype=np.int8)
            return vx, va, g

        by_arrays, one_by_one = (Trial(world("env1.yaml"), seed=9) for _ in range(2))
        for step in range(1500):
            vx, va, g = commands(step, 4)
            by_arrays.native.set_commands(vx, va, g)
            for i in range(4):
                one_by_one.set_command(i, Command(float(vx[i]), float(va[i]), GripperAction(int(g[i]))))
            by_arrays.step()
            one_by_one.step()
        self.assertEqual(by_arrays.state_hash, one_by_one.state_hash)
        self.assertNotEqual(by_arrays.robot_pose(0), Trial(world("env1.yaml"), seed=9).robot_pose(0), "the robots moved")


class Arrays(Scratch):
    def test_the_arrays_hold_the_readings_the_sdk_hands_a_step_function(self):
        t = Trial(world("env1.yaml"), seed=2, algorithm="standard")
        t.step(400)
        n, beams = t.native.robot_count, t.native.laser_beams
        laser, blobs = np.zeros((n, beams), np.float32), np.zeros((n, 4, 6), np.float32)
        gps, pos, grip = np.zeros((n, 3)), np.zeros((n, 7)), np.zeros((n, 4), np.int32)
        t.native.fill_laser(laser)
        t.native.fill_blobs(blobs, 4)
        t.native.fill_gps(gps)
        t.native.fill_position2d(pos)
        t.native.fill_gripper(grip)
        seen_blob = False
        for i, name in enumerate(t.robot_names):
            r = t.readings(name)
            self.assertEqual(laser[i].tolist(), list(np.float32(r.laser.ranges)))
            self.assertEqual(gps[i].tolist(), [r.gps.x, r.gps.y, r.gps.heading])
            self.assertEqual(pos[i, :6].tolist(), [r.position2d.px, r.position2d.py, r.position2d.pa, r.position2d.vx,
                                                   r.position2d.vy, r.position2d.va])
            self.assertEqual(grip[i].tolist(), [int(r.gripper.state), int(r.gripper.lift), r.gripper.beams, r.gripper.stored])
            for k, b in enumerate(r.blobfinder.blobs[:4]):
                seen_blob = True
                self.assertEqual(blobs[i, k].tolist(), [1.0, np.float32(((b.color >> 16) & 255) / 255), np.float32(((b.color >> 8) & 255) / 255),
                                                        np.float32((b.color & 255) / 255), np.float32(b.range), np.float32(b.bearing)])
            self.assertTrue((blobs[i, len(r.blobfinder.blobs):] == 0).all())
            self.assertEqual(r.step, t.step_index)
        self.assertTrue(seen_blob, "some robot saw a puck by step 400")

    def test_a_batch_stepped_on_two_threads_ends_as_each_trial_alone(self):
        alone = []
        for seed in range(1, 5):
            t = Trial(world("env1.yaml"), seed=seed, algorithm="timer")
            t.run()
            alone.append(t.state_hash)
        batch = [Trial(world("env1.yaml"), seed=seed, algorithm="timer") for seed in range(1, 5)]
        while not all(t.finished for t in batch):
            run_batch(batch, steps=500, threads=2)
        self.assertEqual([t.state_hash for t in batch], alone)


class Hooks(Scratch):
    def test_pre_and_post_step_hooks_see_every_step_and_every_deposit(self):
        t = Trial(world("env1.yaml"), seed=2, algorithm="standard")
        pre, deposits = [], []
        t.add_hook(pre_step=pre.append, post_step=lambda step, e: deposits.extend(d["colour"] for d in e["deposits"]))
        t.run()
        self.assertEqual(pre, list(range(t.step_index)), "pre_step before every step the trial took")
        self.assertEqual(deposits, [d["colour"] for d in t.deposits])
        self.assertEqual(len(deposits), 24)
        with self.assertRaisesRegex(Exception, "before the first step"):
            t.add_hook(pre_step=print)

    def test_an_exception_in_a_hook_reaches_the_caller_and_the_trial_goes_on_as_if_it_had_returned(self):
        events = "- {at_step: 6, event: robot_fail, robot: robot1, mode: stop}\n"
        plain = Trial(load_world(world("env1.yaml"), events=events), seed=2, algorithm="standard")
        plain.run()
        t = Trial(load_world(world("env1.yaml"), events=events), seed=2, algorithm="standard")

        def fail(step, events):
            if step in (5, 40):
                raise RuntimeError(f"hook says no at {step}")
        t.add_hook(post_step=fail)
        with self.assertRaisesRegex(RuntimeError, "hook says no at 5"):
            t.step(10)
        self.assertEqual(t.step_index, 6, "the step the hook raised in was finished, the next not taken")
        with self.assertRaisesRegex(RuntimeError, "hook says no at 40"):
            t.run()
        t.run()
        self.assertEqual(t.state_hash_hex, plain.state_hash_hex, "the world event of step 6 and all after it acted as without the hook")

    def test_a_hook_may_read_the_trial_but_not_step_or_change_it(self):
        t = Trial(world("env1.yaml"), seed=2, algorithm="standard")
        seen = []

        def meddle(step, events):
            seen.append((t.util_final, t.native.state_hash))  # reading is fine
            if step == 3:
                t.step(1)
        t.add_hook(post_step=meddle)
        with self.assertRaisesRegex(RuntimeError, "middle of a step"):
            t.step(5)
        self.assertEqual(t.step_index, 4)
        self.assertEqual(len(seen), 4)


class Transports(Scratch):
    def test_controller_keys_given_to_load_world_drive_the_cpp_robots_as_troupe_run_set_does(self):
        fast = Trial(load_world(world("env1.yaml"), settings={"random_walk.forward_mps": 0.45}), seed=2, algorithm="standard")
        fast.run()
        r = troupe_run(self.tmp, world("env1.yaml"), "standard", 2, "--set", "random_walk.forward_mps=0.45")
        self.assertEqual(fast.state_hash_hex, r["state_hash"])
        self.assertNotEqual(fast.state_hash_hex, troupe_run(self.tmp, world("env1.yaml"), "standard", 2)["state_hash"])

    def test_behaviour_names_are_recorded_as_the_server_records_them(self):
        t = Trial(world("env1.yaml"), seed=1)
        t.set_command("robot0", Command(0.1, 0.0, behaviour="Go home! " + "x" * 40))
        t.set_command("robot1", Command(0.1, 0.0, behaviour="wall_follow"))
        t.step()
        self.assertEqual((t.behaviour("robot0"), t.behaviour("robot1")), ("(unnamed)", "wall_follow"))

    def test_a_python_robot_killed_by_a_world_event_is_not_asked_until_it_recovers_and_then_attaches_afresh(self):
        events = ("- {at_step: 300, event: robot_fail, robot: robot1, mode: kill}\n"
                  "- {at_step: 900, event: robot_recover, robot: robot1}\n")
        t = Trial(load_world(world("env1.yaml"), events=events), seed=2, algorithm="standard")
        asked, attached = [], []
        t.attach("robot1", lambda r: asked.append(r.step) or Command(0.2, 0.3), on_attach=lambda a: attached.append(a.first_step))
        t.step(1200)
        self.assertEqual(attached, [0, 900])
        self.assertEqual(asked, list(range(0, 300)) + list(range(900, 1200)))


class Threads(Scratch):
    def test_a_trial_stepped_without_the_lock_refuses_other_threads_and_ends_whole(self):
        import threading
        t = Trial(world("env1.yaml"), seed=1)  # driven robots that stand still: the trial does not end by itself
        worker = threading.Thread(target=t.native.step, args=(150000,))
        worker.start()
        import time
        time.sleep(0.2)
        refused = []
        for call in (lambda: t.native.state_hash, lambda: t.end(), lambda: t.native.deposits, lambda: t.results()):
            try:
                call()
            except RuntimeError as e:
                refused.append(str(e))
        worker.join()
        if t.step_index < 150000:
            self.fail("the step ended early")
        self.assertEqual(len(refused), 4, refused)
        self.assertTrue(all("being stepped by another thread" in e for e in refused))

    def test_after_fork_a_batch_makes_its_pool_anew_and_a_multithreaded_trial_says_why_it_cannot_step(self):
        run_batch([Trial(world("env1.yaml"), seed=s, algorithm="timer") for s in (1, 2)], steps=10, threads=2)  # the pool exists
        many = Trial(world("env1.yaml"), seed=3, algorithm="timer", threads=2)
        pid = os.fork()
        if pid == 0:  # the child: exit 0 only if both behave
            import signal
            signal.alarm(60)
            try:
                batch = [Trial(world("env1.yaml"), seed=s, algorithm="timer") for s in (1, 2)]
                run_batch(batch, steps=300, threads=2)
                ok = all(b.step_index == 300 for b in batch)
                try:
                    many.step(1)
                    ok = False
                except RuntimeError as e:
                    ok = ok and "forked" in str(e)
            except BaseException:
                ok = False
            os._exit(0 if ok else 1)
        _, status = os.waitpid(pid, 0)
        self.assertEqual(os.waitstatus_to_exitcode(status), 0)


class BadInput(Scratch):
    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_each_mistake_is_a_python_exception_that_names_it(self):
        with self.assertRaisesRegex(ValueError, "no-such.yaml"):
            Trial(os.path.join(self.tmp, "no-such.yaml"))
        with self.assertRaisesRegex(ValueError, "bad.yaml"):
            Trial(self.write("bad.yaml", "arena: {width_m: [1, 2\n"))
        with self.assertRaisesRegex(ValueError, "width_m"):
            Trial(self.write("neg.yaml", "name: x\narena: {width_m: -3, height_m: 3}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 3}\n"))
        with self.assertRaisesRegex(ValueError, "unknown algorithm 'stnadard'"):
            Trial(world("env1.yaml"), algorithm="stnadard")
        with self.assertRaisesRegex(ValueError, "seed"):
            Trial(world("env1.yaml"), seed=-1)
        with self.assertRaisesRegex(ValueError, "setting"):
            load_world(world("env1.yaml"), settings={"no.such_key": 1.0})
        t = Trial(world("env1.yaml"), seed=1)
        with self.assertRaisesRegex(KeyError, "robot9"):
            t.readings("robot9")
        with self.assertRaises(IndexError):
            t.set_command(4, Command())
        with self.assertRaisesRegex(ValueError, "gripper action 9"):
            t.native.set_command(0, 0.1, 0.0, 9, "")
        with self.assertRaisesRegex(ValueError, r"laser: expected a C-ordered array of shape \(4, 181\), got \(3, 181\)"):
            t.native.fill_laser(np.zeros((3, t.native.laser_beams), np.float32))
        with self.assertRaisesRegex(ValueError, "laser: expected .* of f"):
            t.native.fill_laser(np.zeros((4, t.native.laser_beams)))
        with self.assertRaisesRegex(ValueError, "shape"):
            t.native.fill_gps(np.zeros((4, 3))[:, ::-1].T)
        with self.assertRaisesRegex(ValueError, "not driven"):
            Trial(world("env1.yaml"), seed=1, algorithm="standard").set_command(0, Command())
        with self.assertRaisesRegex(TypeError, "troupe.Command"):
            t.set_command(0, (0.1, 0.0))
        fresh = Trial(world("env1.yaml"), seed=1).results()  # before the first step: nothing counted, nothing broken
        self.assertEqual((fresh["steps"], len(fresh["robots"]), fresh["robots"][0]["deposits"]), (0, 4, 0))
        with self.assertRaisesRegex(ValueError, "the same trial twice"):
            run_batch([t, t])
        t.set_command("robot0", Command(float("nan"), 1e9))  # clamped, as the server clamps it
        t.step()
        self.assertEqual(t.step_index, 1)

    def test_mangled_world_files_load_or_raise_value_error_and_never_crash_the_interpreter(self):
        import random
        with open(world("env3.yaml"), "rb") as f:
            original = f.read()
        rng = random.Random(11)
        loaded = refused = 0
        for k in range(300):
            text = bytearray(original)
            for _ in range(rng.randint(1, 8)):
                at = rng.randrange(len(text))
                choice = rng.random()
                if choice < 0.4:
                    text[at] = rng.choice(b"-0123456789.:{}[],\n #e")
                elif choice < 0.7:
                    del text[at:at + rng.randint(1, 40)]
                else:
                    text[at:at] = rng.choice([b"nan", b"1e308", b"-1", b"{", b"]", b"\x00", b"robots: 7\n", b"  - {x_m: 1e9}\n"])
            path = self.write(f"w{k}.yaml", text.decode("utf-8", "replace"))
            try:
                t = Trial(path, seed=k, algorithm="standard")
                t.step(20)
                loaded += 1
            except ValueError:
                refused += 1
        self.assertEqual(loaded + refused, 300)
        self.assertGreater(refused, 50)
        self.assertGreater(loaded, 20, "some mangled worlds are still worlds")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
