"""The CMA-ES example (client/python/examples/evolve_forager.py, docs/LEARNING.md) in a short
mode: it runs end to end on the in-process engine, writes its JSON with the curve and the test
figures, and the same seed gives the same run to the last weight while another seed gives
another. Whether it learns is the documented full run's question, not this test's.

    test_learning.py BUILD_DIR SOURCE_DIR [unittest names...]
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

BUILD, SOURCE = sys.argv[1], sys.argv[2]
EXAMPLE = os.path.join(SOURCE, "client", "python", "examples", "evolve_forager.py")
WORLD = os.path.join(SOURCE, "worlds", "env1.yaml")
SHORT = ["--world", WORLD, "--generations", "3", "--population", "6", "--train-seeds", "1", "--test-seeds", "7", "8",
         "--horizon-steps", "1200"]


def run(*args):
    return subprocess.run([sys.executable, EXAMPLE, *args], capture_output=True, text=True, timeout=300)


def without_wall_times(doc):
    doc = dict(doc, curve=[{k: v for k, v in c.items() if k != "wall_s"} for c in doc["curve"]])
    doc.pop("train_wall_s")
    doc.pop("wall_s")
    return doc


class Example(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.docs = {}
        for name, seed in (("a", "1"), ("b", "1"), ("other", "2")):
            path = os.path.join(cls.dir.name, f"{name}.json")
            p = run(*SHORT, "--seed", seed, "--json", path)
            if p.returncode != 0:
                raise AssertionError(f"evolve_forager --seed {seed} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
            with open(path) as f:
                cls.docs[name] = json.load(f)
            cls.docs[name + "_stdout"] = p.stdout

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_a_short_run_writes_its_curve_and_the_test_figures(self):
        doc = self.docs["a"]
        self.assertEqual([c["generation"] for c in doc["curve"]], [0, 1, 2])
        for c in doc["curve"]:
            self.assertGreaterEqual(c["best"], c["mean"])
            self.assertGreater(c["wall_s"], 0.0)
        self.assertEqual(len(doc["evolved_best_weights"]), 2 * len(doc["features"]))
        for name in ("start_zero_weights", "random_weights", "evolved_best", "evolved_final_mean", "standard_cpp"):
            for metric in ("util_final", "pucks_home"):
                self.assertEqual(len(doc["test"][name][metric]["values"]), 2, f"{name} {metric}: one value per test seed")
        # zero weights never move, so never bring a puck home; troupe's Standard does in 120 s
        self.assertEqual(doc["test"]["start_zero_weights"]["pucks_home"]["mean"], 0.0)
        self.assertGreater(doc["test"]["standard_cpp"]["pucks_home"]["mean"], 0.0)
        self.assertIn("generation   2", self.docs["a_stdout"])
        self.assertIn("standard_cpp", self.docs["a_stdout"])

    def test_the_same_seed_gives_the_same_run_and_another_seed_another(self):
        self.assertEqual(without_wall_times(self.docs["a"]), without_wall_times(self.docs["b"]))
        self.assertNotEqual(self.docs["a"]["evolved_best_weights"], self.docs["other"]["evolved_best_weights"])


class Batch(unittest.TestCase):
    def test_a_candidates_trial_ends_the_same_whatever_shares_its_batch(self):
        sys.path.insert(0, os.path.dirname(EXAMPLE))
        import evolve_forager as example
        from troupe import engine
        team = example.Team(engine.load_world(WORLD))
        rng = np.random.default_rng(5)
        xs = rng.normal(0.0, 1.0, (3, 2 * len(example.FEATURES)))
        xs[:, -2] = 1.0  # forward: every candidate drives (the bias is the last feature)
        _, _, together = example.run_trials(team, xs, [7, 8], 600, steps_per_action=2, threads=0, record=True)
        _, _, alone = example.run_trials(team, xs[2:], [8], 600, steps_per_action=2, threads=0, record=True)
        self.assertEqual(together[5]["state_hash"], alone[0]["state_hash"])
        self.assertEqual(len({t["state_hash"] for t in together}), 6, "each candidate and seed its own trial")


class BadInput(unittest.TestCase):
    def test_bad_settings_are_refused_with_a_message_naming_them(self):
        for args, message in ((["--population", "1"], "--population must be at least 2"),
                              (["--generations", "0"], "--generations must be at least 1"),
                              (["--train-seeds", "3", "--test-seeds", "3", "4"], "a test seed is also a training seed: [3]"),
                              (["--world", os.path.join(BUILD, "no-such-world.yaml")], "no-such-world.yaml")):
            p = run(*args)
            self.assertNotEqual(p.returncode, 0, args)
            self.assertIn(message, p.stderr, args)
            self.assertNotIn("Traceback", p.stderr, args)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
