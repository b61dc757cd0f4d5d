#!/usr/bin/env python3
"""troupe from Python, measured: the SDK's example Standard forager over LCM and in process
(robot-steps/s of the same controller both ways), and the PettingZoo environment and the batch
with a random policy at 4, 64 and 1,024 robots (env steps/s and robot-steps/s). Prints
`key: value` lines (docs/PERFORMANCE.md, "Python in process", names them).

    .venv/bin/python tools/bench/python_engine_bench.py BUILD_DIR [--sizes 4,64,1024] [--batch 8] [--min-s 3]

Only env.step is timed for the environments (the random actions are drawn before the clock
starts, in bulk), as VMAS's side of the comparison times its env.step (tools/bench/vmas_bench.py).
The scale worlds are tools/bench/scale_world.py's (env1's area per robot, 6 pucks per robot).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))


def say(key, value):
    print(f"{key}: {value:.1f}" if isinstance(value, float) else f"{key}: {value}", flush=True)


def forager_over_lcm(build):
    """env1, seed 2, four Python foragers as robot processes in lock-step with troupe-server."""
    example = os.path.join(SOURCE, "client", "python", "examples", "standard_forager.py")
    with tempfile.TemporaryDirectory() as d:
        url = "udpm://239.255.76.67:23977?ttl=0"
        results = os.path.join(d, "results.json")
        server = subprocess.Popen([os.path.join(build, "bin", "troupe-server"), os.path.join(SOURCE, "worlds", "env1.yaml"),
                                   "--lcm-url", url, "--results", results, "--seed", "2"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        robots = [subprocess.Popen([sys.executable, example, "--robot", f"robot{i}", "--lcm-url", url, "--seed", "2"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for i in range(4)]
        server.wait(timeout=1800)
        for r in robots:
            r.wait(timeout=30)
        with open(results) as f:
            r = json.load(f)
        return r["steps"], r["stepping_wall_time_s"], r["state_hash"]


def forager_in_process():
    from troupe.engine import Trial
    from troupe.examples.standard_forager import StandardForager
    t = Trial(os.path.join(SOURCE, "worlds", "env1.yaml"), seed=2)
    for i in range(4):
        f = StandardForager(f"2:robot{i}")

        def attached(a, f=f, name=f"robot{i}"):
            f.__init__(f"2:{name}")
            f.home = a.home
        t.attach(f"robot{i}", f.step, on_attach=attached)
    start = time.perf_counter()
    t.run()
    return t.step_index, time.perf_counter() - start, t.state_hash_hex


def world_of(n, d):
    if n == 4:
        return os.path.join(SOURCE, "worlds", "env1.yaml")
    path = os.path.join(d, f"scale{n}.yaml")
    subprocess.run([sys.executable, os.path.join(HERE, "scale_world.py"), str(n), path], check=True)
    return path


def random_env(world, min_s):
    import numpy as np
    from troupe.envs import foraging_v0
    env = foraging_v0.parallel_env(world=world, max_cycles=10 ** 9)
    env.reset(seed=1)
    rng = np.random.default_rng(1)
    agents = list(env.possible_agents)
    v, r = env.trial.native.robot_limits(0)

    def actions():
        w = rng.uniform([-v, -r], [v, r], (len(agents), 2)).astype(np.float32)
        g = rng.integers(0, 6, len(agents))
        return {a: {"wheels": w[k], "gripper": int(g[k])} for k, a in enumerate(agents)}
    for _ in range(5):
        env.step(actions())
    steps, spent = 0, 0.0
    while spent < min_s:
        acts = actions()
        t0 = time.perf_counter()
        env.step(acts)
        spent += time.perf_counter() - t0
        steps += 1
    return steps / spent, len(agents)


def random_batch(world, b, min_s, threads):
    import numpy as np
    from troupe.envs.batch import ForagingBatch
    fb = ForagingBatch(world, seeds=range(1, b + 1), threads=threads)
    n = fb.trials[0].native.robot_count
    v, r = fb.trials[0].native.robot_limits(0)
    rng = np.random.default_rng(1)
    for _ in range(3):
        fb.step(rng.uniform([-v, -r], [v, r], (b, n, 2)), rng.integers(0, 6, (b, n)))
    steps, spent = 0, 0.0
    while spent < min_s:
        wheels, grip = rng.uniform([-v, -r], [v, r], (b, n, 2)), rng.integers(0, 6, (b, n))
        t0 = time.perf_counter()
        fb.step(wheels, grip)
        spent += time.perf_counter() - t0
        steps += 1
    return steps * b / spent, n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("--sizes", default="4,64,1024")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--threads", type=int, default=0, help="the batch's threads (0: the machine's cores)")
    ap.add_argument("--min-s", type=float, default=3.0, help="seconds of env.step timed per figure")
    ap.add_argument("--skip-lcm", action="store_true", help="no forager over LCM")
    ap.add_argument("--skip-forager", action="store_true", help="no forager either way: the environments only")
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import numpy
    import troupe_engine  # noqa: F401
    say("py_numpy_version", numpy.__version__)
    say("py_cpu_count", os.cpu_count())

    if not a.skip_forager:
        steps, wall, hash_in = forager_in_process()
        say("py_forager_inprocess_steps", steps)
        say("py_forager_inprocess_robot_steps_per_s", 4 * steps / wall)
    if not a.skip_lcm and not a.skip_forager:
        steps_lcm, wall_lcm, hash_lcm = forager_over_lcm(a.build)
        say("py_forager_lcm_steps", steps_lcm)
        say("py_forager_lcm_robot_steps_per_s", 4 * steps_lcm / wall_lcm)
        say("py_forager_inprocess_vs_lcm_ratio", (4 * steps / wall) / (4 * steps_lcm / wall_lcm))
        say("py_forager_same_trial_both_ways", int(hash_in == hash_lcm))

    with tempfile.TemporaryDirectory() as d:
        for n in [int(x) for x in a.sizes.split(",")]:
            world = world_of(n, d)
            per_s, robots = random_env(world, a.min_s)
            say(f"py_env_{robots}r_1env_env_steps_per_s", per_s)
            say(f"py_env_{robots}r_1env_robot_steps_per_s", per_s * robots)
            b = a.batch
            per_s, robots = random_batch(world, b, a.min_s, a.threads)
            say(f"py_batch_{robots}r_{b}env_env_steps_per_s", per_s)
            say(f"py_batch_{robots}r_{b}env_robot_steps_per_s", per_s * robots)


if __name__ == "__main__":
    main()
