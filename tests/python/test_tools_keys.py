"""The Python tools take the algorithms and their keys from `troupe-run keys`,
not from lists of their own: run on tiny cases with an algorithm none of
them names in its code (response_threshold), and with one that does not exist.

    test_tools_keys.py BUILD_DIR SOURCE_DIR [Case.test_name]
"""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

BUILD, SOURCE = sys.argv[1], sys.argv[2]
BIN = os.path.join(BUILD, "bin")
PY = sys.executable


def run(*args, timeout=300):
    return subprocess.run([PY, *args], capture_output=True, text=True, timeout=timeout)


class ToolsKeys(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="troupe-tools-keys-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_troupe_run_keys_lists_the_algorithms_with_their_keys(self):
        p = subprocess.run([os.path.join(BIN, "troupe-run"), "keys"], capture_output=True, text=True, timeout=30)
        self.assertEqual(p.returncode, 0, p.stderr)
        doc = json.loads(p.stdout)
        names = [a["name"] for a in doc["algorithms"]]
        self.assertEqual(names, ["standard", "timer", "probabilistic", "response_threshold"])
        by_name = {a["name"]: a for a in doc["algorithms"]}
        self.assertEqual(by_name["standard"]["keys"], [])
        self.assertEqual(by_name["timer"]["keys"], [f"timer.alarm_steps.{c}" for c in ("red", "green", "blue")])
        self.assertEqual(by_name["probabilistic"]["values"], ["ignore_draw", "drop_draw"])
        keys = {k["key"]: k for k in doc["keys"]}
        for a in doc["algorithms"]:
            for k in a["keys"]:
                self.assertEqual(keys[k]["algorithm"], a["name"], k)
        self.assertEqual(keys["response_threshold.threshold.blue"]["default"], 1500)
        self.assertIsNone(keys["random_walk.forward_mps"]["algorithm"])

    def write_trials(self, algorithms):
        """A results folder of a readings experiment: two layouts, two trials each, per algorithm."""
        folder = os.path.join(self.dir, "results")
        os.makedirs(folder, exist_ok=True)
        fields = ["status", "world", "params", "condition", "robots", "reading", "algorithm", "layout", "util_final"]
        with open(os.path.join(folder, "trials.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields)
            w.writeheader()
            for i, a in enumerate(algorithms):
                for layout in ("own", "3"):
                    for t in range(2):
                        w.writerow({"status": "ok", "world": "env1", "params": "default", "condition": "", "robots": "4",
                                    "reading": "", "algorithm": a, "layout": layout, "util_final": 30 + 20 * i + t + (layout == "3")})
        return folder

    def test_readings_report_takes_the_names_and_titles_from_keys(self):
        folder = self.write_trials(["response_threshold", "standard"])
        p = run(os.path.join(SOURCE, "tools", "readings_report.py"), folder, "--bin", BIN)
        self.assertEqual(p.returncode, 0, p.stderr)
        tables = open(os.path.join(folder, "readings_tables.md")).read()
        # In the table's order (standard first), with the titles troupe-run keys gives.
        self.assertIn("| reading | Standard | Response-threshold | ranking | RT − S |", tables)
        self.assertIn("| default | 51.0 [50.5, 51.5] | 31.0 [30.5, 31.5] | S > RT | -20.0 [-20.0, -20.0] |", tables)

    def test_readings_report_refuses_an_algorithm_keys_does_not_know(self):
        folder = self.write_trials(["standard", "greedy"])
        p = run(os.path.join(SOURCE, "tools", "readings_report.py"), folder, "--bin", BIN)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("greedy", p.stderr)
        self.assertIn("standard, timer, probabilistic, response_threshold", p.stderr)

    def test_the_tuner_takes_the_algorithm_and_its_keys_from_keys(self):
        tune = os.path.join(SOURCE, "tools", "tune", "troupe_tune.py")
        p = run(tune, "--bin", BIN, "--algorithm", "greedy", "--out", os.path.join(self.dir, "g"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("troupe-run keys lists standard, timer, probabilistic, response_threshold", p.stderr)
        # An algorithm the tuner names nowhere: its own seven keys, over their whole ranges, one tiny generation.
        out = os.path.join(self.dir, "env1-final-response_threshold")
        p = run(tune, "--bin", BIN, "--algorithm", "response_threshold", "--budget", "1", "--seeds", "1", "--eval-seeds", "1",
                "--time-limit-s", "60", "--jobs", "2", "--no-plot", "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        with open(os.path.join(out, "tune.json")) as f:
            summary = json.load(f)
        self.assertEqual(sorted(summary["space"]), sorted([f"response_threshold.threshold.{c}" for c in ("red", "green", "blue")] +
                                                         [f"response_threshold.{k}" for k in ("steepness", "stimulus_rate_per_step",
                                                                                              "work_relief_per_step", "threshold_spread")]))
        self.assertEqual(summary["space"]["response_threshold.threshold_spread"], [0, 0.99])
        self.assertEqual(summary["study"]["response_threshold.threshold.green"], 750)
        # protocol_report finds it too, as an algorithm with keys of its own.
        r = run(os.path.join(SOURCE, "tools", "tune", "protocol_report.py"), self.dir, "--bin", BIN)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("| key | the study's | env1, Util_Final |", r.stdout)
        self.assertIn("| `threshold.green` | 750.000 |", r.stdout)
        self.assertIn("| env1, Util_Final | response_threshold | ", r.stdout)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:])
