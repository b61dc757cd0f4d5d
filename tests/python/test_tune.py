"""troupe-tune end to end: real in-process trials through troupe-run score workers.

    test_tune.py BUILD_DIR SOURCE_DIR [Case.test_name]
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

BUILD, SOURCE = sys.argv[1], sys.argv[2]
TUNE = [sys.executable, os.path.join(SOURCE, "tools", "tune", "troupe_tune.py"), "--bin", os.path.join(BUILD, "bin")]
SMALL = ["--algorithm", "timer", "--budget", "60", "--seeds", "3", "--eval-seeds", "3", "--jobs", "2", "--no-plot"]


def tune(out, *extra, check=True):
    p = subprocess.run(TUNE + SMALL + ["--out", out, *extra], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"troupe-tune exited {p.returncode}:\n{p.stderr[-3000:]}")
    return p


class Study(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="troupe-tune-test-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_a_study_killed_and_run_again_ends_exactly_as_an_unbroken_one(self):
        whole, broken = os.path.join(self.dir, "whole"), os.path.join(self.dir, "broken")
        tune(whole)
        p = subprocess.Popen(TUNE + SMALL + ["--out", broken], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        log = os.path.join(broken, "evaluations.jsonl")
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and (not os.path.exists(log) or sum(1 for _ in open(log)) < 30):
            time.sleep(0.05)
        p.send_signal(signal.SIGKILL)  # no chance to tidy up
        p.wait()
        done_before = sum(1 for _ in open(log))
        whole_count = sum(1 for _ in open(os.path.join(whole, "evaluations.jsonl")))
        self.assertLess(done_before, whole_count, "killed part way")
        second = tune(broken)
        self.assertEqual(sum(1 for _ in open(log)), whole_count,
                         "the second run ran only what the first had not finished (a half-written line is cut off)")
        a = json.load(open(os.path.join(whole, "tune.json")))
        b = json.load(open(os.path.join(broken, "tune.json")))
        self.assertEqual(a["values"], b["values"], "every candidate and its value")
        self.assertEqual(a["tuned"], b["tuned"])
        self.assertEqual(a["fresh"], b["fresh"])
        self.assertIn("trials per 10 minutes", second.stderr)

    def test_the_best_parameters_are_a_file_that_reruns_the_tuned_trials_in_troupe_run(self):
        out = os.path.join(self.dir, "t")
        tune(out)
        summary = json.load(open(os.path.join(out, "tune.json")))
        self.assertEqual(summary["values"][0][0], 0)
        self.assertEqual(summary["study_value"], summary["values"][0][1], "candidate 0 is the study's parameters")
        self.assertEqual(summary["best_value"], max(v for _, v in summary["values"]))
        self.assertEqual(len(summary["values"]), summary["candidates"])
        best = os.path.join(out, "best.yaml")
        # troupe-robot reads it as the tuner ran it.
        robot = subprocess.run([os.path.join(BUILD, "bin", "troupe-robot"), "--params", best, "--print-params"],
                               capture_output=True, text=True, timeout=30)
        self.assertEqual(robot.returncode, 0, robot.stderr)
        for key, value in summary["tuned"].items():
            self.assertIn(f"{key}: {value}\n", robot.stdout)
        # A tuning trial of the best candidate, run again by troupe-run with best.yaml, ends in the same state.
        log = [json.loads(l) for l in open(os.path.join(out, "evaluations.jsonl"))]
        mine = [e for e in log if e["request"]["id"][0] == summary["best_candidate"] and e["request"]["id"][3] == "tune"]
        self.assertEqual(len(mine), 3)
        e = mine[0]
        trial = subprocess.run([os.path.join(BUILD, "bin", "troupe-run"), "trial", e["request"]["world"], "--engine", "inprocess",
                                "--algorithm", "timer", "--seed", str(e["request"]["seed"]), "--params", best,
                                "--out", os.path.join(self.dir, "again")], capture_output=True, text=True, timeout=120)
        self.assertEqual(trial.returncode, 0, trial.stderr)
        again = json.load(open(os.path.join(self.dir, "again", "results.json")))
        self.assertEqual(again["state_hash"], e["answer"]["state_hash"])
        self.assertEqual(again["util_final"], e["answer"]["util_final"])
        # An experiment file takes it as one of its params.
        exp = os.path.join(self.dir, "exp.yaml")
        with open(exp, "w") as f:
            f.write(f"name: tuned\nworlds: [{SOURCE}/worlds/env1.yaml]\nalgorithms: [timer]\nparams: [default, {best}]\n"
                    "trials: 1\nbase_seed: 3\n")
        run = subprocess.run([os.path.join(BUILD, "bin", "troupe-run"), "--no-plots", "experiment", exp, "--engine", "inprocess",
                              "--out", os.path.join(self.dir, "exp")], capture_output=True, text=True, timeout=300)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("best.yaml", run.stdout)
        table = open(os.path.join(out, "table.md")).read()
        self.assertIn("| `timer.alarm_steps.green` | 750 |", table)
        self.assertIn("fresh seeds", table)

    def test_bad_input_is_refused_with_a_message_naming_it(self):
        for extra, words in ((["--tune", "timer.alarm_steps.pink"], "neither a world key nor a parameter key"),
                             (["--tune", "timer.alarm_steps.green=1000:2000", "--tune", "timer.alarm_steps.blue"],
                              "must hold the study's value (750"),
                             (["--tune", "timer.alarm_steps.green=0:x"], "give the range as KEY=LO:HI"),
                             (["--objective", "speed"], "--objective must be util_final or util_at:H"),
                             (["--statistic", "q200"], "--statistic must be mean or qNN"),
                             (["--world", "/no/such.yaml"], "no such world file"),
                             (["--objective", "util_at:900", "--time-limit-s", "600"], "before the horizon"),
                             (["--launcher", "ssh somewhere"], "--launcher must contain {command}")):
            p = tune(os.path.join(self.dir, "bad"), *extra, check=False)
            self.assertEqual(p.returncode, 2, (extra, p.stderr))
            self.assertIn(words, p.stderr, extra)
        outside = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_")}
        slurm = subprocess.run(TUNE + SMALL + ["--slurm", "--out", os.path.join(self.dir, "bad")], env=outside,
                               capture_output=True, text=True, timeout=60)
        self.assertEqual(slurm.returncode, 2)
        self.assertIn("--slurm: not inside a Slurm allocation", slurm.stderr)
        standard = subprocess.run(TUNE + ["--algorithm", "standard", "--out", os.path.join(self.dir, "s")],
                                  capture_output=True, text=True, timeout=60)
        self.assertEqual(standard.returncode, 2)
        self.assertIn("no parameters of its own", standard.stderr)
        # Another study's folder is not taken over.
        out = os.path.join(self.dir, "other")
        tune(out, "--budget", "10")
        p = tune(out, "--seeds", "4", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("holds a study with other settings (seeds)", p.stderr)

    def test_a_candidate_the_worker_refuses_scores_zero_and_the_search_goes_on(self):
        # Both avoidance turn rates tuned: a candidate with the minimum above the maximum cannot run.
        out = os.path.join(self.dir, "r")
        p = tune(out, "--tune", "collision_avoidance.turn_rate_min_dps=0:100", "--tune", "collision_avoidance.turn_rate_max_dps=30:60",
                 "--budget", "90")
        summary = json.load(open(os.path.join(out, "tune.json")))
        log = [json.loads(l) for l in open(os.path.join(out, "evaluations.jsonl"))]
        refused = {e["request"]["id"][0] for e in log if "error" in e["answer"]}
        self.assertTrue(refused, "the study's seed proposes some (the search is deterministic)")
        self.assertIn("could not run (scored 0)", p.stderr)
        self.assertIn("turn_rate_max_dps must be >= turn_rate_min_dps", p.stderr)
        self.assertTrue(all(v == 0.0 for n, v in summary["values"] if n in refused))
        self.assertEqual(len(summary["values"]), summary["candidates"])

    def test_a_horizon_objective_and_a_low_quantile(self):
        out = os.path.join(self.dir, "h")
        tune(out, "--objective", "util_at:600", "--statistic", "q10", "--time-limit-s", "600", "--budget", "30")
        summary = json.load(open(os.path.join(out, "tune.json")))
        self.assertEqual(summary["objective"], "util_at:600")
        log = [json.loads(l) for l in open(os.path.join(out, "evaluations.jsonl"))]
        self.assertTrue(all(e["answer"]["sim_time_s"] <= 600.0 + 1e-9 for e in log), "trials stop at the time limit")
        self.assertTrue(all(list(e["answer"]["util_at"]) == ["600"] for e in log))


if __name__ == "__main__":
    case = sys.argv[3:] and sys.argv[3]
    sys.argv = sys.argv[:1] + ([f"Study.{case}" if "." not in case else case] if case else [])
    unittest.main(verbosity=2)
