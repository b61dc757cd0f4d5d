"""troupe.envs against the environment APIs' own test suites (PettingZoo's parallel API,
seed and max-cycles tests; Gymnasium's env checker), and what a learner relies on:
rewards that add up to the study's metric, the same trial for the same seed and actions,
clear errors for actions outside the space, and batches equal to trials stepped alone.

    test_envs.py BUILD_DIR SOURCE_DIR [unittest names...]
"""
import os
import sys
import unittest
import warnings

BUILD, SOURCE = sys.argv[1], sys.argv[2]
WORLDS = os.path.join(SOURCE, "worlds")

import numpy as np  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402
from pettingzoo.test import max_cycles_test, parallel_api_test, parallel_seed_test  # noqa: E402

from troupe import engine  # noqa: E402
from troupe.envs import batch, foraging_v0, single_robot_v0  # noqa: E402
from troupe.examples.standard_forager import StandardForager  # noqa: E402


class Foragers:
    """The SDK's example Standard forager (troupe.examples) driving the env's agents through its actions."""

    def __init__(self, env, seed):
        self.env, self.robots = env, {}
        for a in env.possible_agents:
            f = StandardForager(f"{seed}:{a}")
            f.home = env.trial.attachment(a).home
            self.robots[a] = f

    def __call__(self, obs):
        out = {}
        for a in self.env.agents:
            c = self.robots[a].step(self.env.trial.readings(a))
            out[a] = {"wheels": np.array([c.vx, c.va], np.float32), "gripper": int(c.gripper)}
        return out


def standing(env):
    return {a: {"wheels": np.zeros(2, np.float32), "gripper": 0} for a in env.agents}


class PettingZoo(unittest.TestCase):
    def test_the_parallel_env_passes_pettingzoos_parallel_api_test(self):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a warning of the API test is a failure here
            parallel_api_test(foraging_v0.parallel_env(max_cycles=300), num_cycles=1000)

    def test_the_parallel_env_passes_pettingzoos_seed_test(self):
        parallel_seed_test(lambda: foraging_v0.parallel_env(max_cycles=200), num_cycles=200)

    def test_the_envs_pass_pettingzoos_max_cycles_test(self):
        max_cycles_test(foraging_v0)

    def test_every_study_arena_loads_as_an_env_with_its_own_team(self):
        for i in range(1, 5):
            env = foraging_v0.parallel_env(world=os.path.join(WORLDS, f"env{i}.yaml"), max_cycles=5)
            obs, _ = env.reset(seed=1)
            self.assertEqual(sorted(obs), sorted(env.possible_agents))
            for a, o in obs.items():
                self.assertTrue(env.observation_space(a).contains(o), a)


    def test_a_robot_that_joins_during_the_trial_is_no_agent_and_the_agents_go_on(self):
        world = engine.load_world(os.path.join(WORLDS, "env1.yaml"),
                                  events="- {at_step: 20, event: robot_join, robot: robot4, to: start_line}\n")
        env = foraging_v0.parallel_env(world=world, max_cycles=60)
        obs, _ = env.reset(seed=1)
        while env.agents:
            obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})
        self.assertEqual(env.trial.native.robot_count, 5, "robot4 joined")
        self.assertEqual(sorted(obs), ["robot0", "robot1", "robot2", "robot3"])
        for a, o in obs.items():
            self.assertTrue(env.observation_space(a).contains(o), a)


    def test_rgb_array_frames_are_the_viewers_picture_of_the_trial(self):
        from pettingzoo.test.render_test import collect_render_results
        frames = collect_render_results(foraging_v0.env(render_mode="rgb_array", render_width_px=400, max_cycles=50))
        self.assertEqual(len(frames), 5)
        for f in frames:
            self.assertEqual((f.dtype, f.ndim, f.shape[2], f.shape[1]), (np.uint8, 3, 3, 400))
        env = foraging_v0.parallel_env(render_mode="rgb_array", render_width_px=400)
        env.reset(seed=2)
        frame = env.render()
        # docs/VIEWER.md: s = (W - 32) / arena width px per metre; world (x, y) is pixel (16 + s x, 40 + s (H - y)).
        w, h = env.world.arena_m
        s = (400 - 32) / w
        puck_colours = {(255, 0, 0), (0, 255, 0), (0, 0, 255)}
        pucks = [p for p in env.trial.results()["pucks"]]
        hits = 0
        for p in pucks:
            x, y = p["x_m"], p["y_m"]
            px, py = int(round(16 + s * x)), int(round(40 + s * (h - y)))
            if tuple(int(c) for c in frame[py, px]) in puck_colours:
                hits += 1
        self.assertGreater(hits, len(pucks) // 2, "most pucks are drawn in their colour at their pixel")
        self.assertIsNone(foraging_v0.parallel_env().render(), "no render_mode: no frame")


class Rewards(unittest.TestCase):
    def test_the_team_return_of_a_finished_trial_is_its_util_final(self):
        # robot0 stands by; troupe's C++ Standard robots do the work; robot0's reward is the team's.
        env = foraging_v0.parallel_env(max_cycles=100000, learners=["robot0"], others="standard", team=True)
        env.reset(seed=2)
        total = 0.0
        while env.agents:
            _, rewards, term, trunc, infos = env.step(standing(env))
            total += rewards["robot0"]
            last = infos["robot0"]
        self.assertTrue(term["robot0"], "every puck home")
        self.assertAlmostEqual(total, last["util_final"], places=9)
        self.assertGreater(total, 0.0)

    def test_deposit_rewards_count_each_robots_own_pucks(self):
        env = foraging_v0.parallel_env(max_cycles=100000, reward="deposits", learners=["robot0", "robot1"], others="standard")
        env.reset(seed=3)
        policy = Foragers(env, 3)
        returns = {"robot0": 0.0, "robot1": 0.0}
        while env.agents:
            _, rewards, term, *_ = env.step(policy(None))
            for a, r in rewards.items():
                returns[a] += r
        self.assertTrue(term["robot0"], "every puck home")
        results = {r["name"]: r["deposits"] for r in env.trial.results()["robots"]}
        self.assertEqual(returns, {"robot0": results["robot0"], "robot1": results["robot1"]})
        self.assertGreater(returns["robot0"] + returns["robot1"], 0)


class Determinism(unittest.TestCase):
    def test_the_same_seed_and_actions_give_the_same_trial_and_another_seed_another(self):
        # The seed reaches troupe's C++ controllers (and sensor noise, random placements): robot0 learns, the rest
        # are Standard robots. A team driven wholly by a fixed policy in a noise-free world is the same for any seed.
        def run(seed):
            env = foraging_v0.parallel_env(max_cycles=400, learners=["robot0"], others="standard")
            env.reset(seed=seed)
            policy = Foragers(env, 7)
            while env.agents:
                _, _, _, _, infos = env.step(policy(None))
            return infos["robot0"]["state_hash"]
        self.assertEqual(run(5), run(5))
        self.assertNotEqual(run(5), run(6))

    def test_a_batch_ends_as_each_of_its_trials_stepped_alone(self):
        b = batch.ForagingBatch(seeds=[1, 2, 3], threads=2)
        rng = np.random.default_rng(0)
        plan = [(rng.uniform(-0.3, 0.5, (3, 4, 2)), rng.integers(0, 6, (3, 4))) for _ in range(300)]
        for wheels, grip in plan:
            b.step(wheels, grip)
        for k, seed in enumerate([1, 2, 3]):
            alone = engine.Trial(b.world, seed=seed)
            for wheels, grip in plan:
                alone.native.set_commands(wheels[k, :, 0].copy(), wheels[k, :, 1].copy(), grip[k].astype(np.int8))
                alone.step()
            self.assertEqual(alone.state_hash, b.trials[k].state_hash, f"seed {seed}")


class Gymnasium(unittest.TestCase):
    def test_the_single_robot_env_passes_gymnasiums_env_checker(self):
        check_env(single_robot_v0.env(max_cycles=200, render_mode="rgb_array"))

    def test_the_single_robot_env_steps_one_robot_among_troupes_controllers(self):
        e = single_robot_v0.env(robot="robot2", max_cycles=50)
        obs, info = e.reset(seed=4)
        self.assertTrue(e.observation_space.contains(obs))
        for _ in range(50):
            obs, r, term, trunc, info = e.step({"wheels": np.array([0.3, 0.0], np.float32), "gripper": 0})
        self.assertTrue(trunc)
        moved = [e._env.trial.robot_pose(i) != engine.Trial(e._env.world, seed=4).robot_pose(i) for i in range(4)]
        self.assertEqual(moved, [True] * 4, "the learner and the Standard robots all moved")


class BadActions(unittest.TestCase):
    def test_an_action_outside_its_space_is_a_value_error_naming_the_agent(self):
        env = foraging_v0.parallel_env(max_cycles=10)
        env.reset(seed=1)
        with self.assertRaisesRegex(ValueError, r"action of robot1 outside its space: wheels \[5.0, 0.0\]"):
            env.step({"robot1": {"wheels": np.array([5.0, 0.0], np.float32), "gripper": 0}})
        with self.assertRaisesRegex(ValueError, "gripper 7"):
            env.step({"robot1": {"wheels": np.array([0.1, 0.0], np.float32), "gripper": 7}})
        with self.assertRaisesRegex(ValueError, "action of robot0: expected"):
            env.step({"robot0": [0.1, 0.0]})
        with self.assertRaisesRegex(ValueError, "no agent 'robot9'"):
            env.step({"robot9": {"wheels": np.zeros(2, np.float32), "gripper": 0}})
        with self.assertRaisesRegex(ValueError, "no robot 'robotX'"):
            foraging_v0.parallel_env(learners=["robotX"])
        with self.assertRaisesRegex(ValueError, "reward must be one of"):
            foraging_v0.parallel_env(reward="speed")
        with self.assertRaisesRegex(ValueError, "render_mode"):
            foraging_v0.parallel_env(render_mode="human")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
