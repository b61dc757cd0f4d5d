#!/usr/bin/env python3
# VMAS (the Vectorized Multi-Agent Simulator, PyTorch) on the CPU, for the side-by-side
# with troupe's core: env.step with random actions, timed, at 4, 64 and 1,024 robots,
# one environment and a batch of environments. Prints `key: value` lines
# (docs/PERFORMANCE.md, "VMAS on the CPU"). Run it in the venv of tools/bench/vmas_setup.sh:
#   .venv-vmas/bin/python tools/bench/vmas_bench.py [--robots 4,64,1024] [--batch 32] [--min-seconds 2]
#
# The scenario is VMAS's "discovery": its closest kin to foraging by a team of robots
# with range sensing. Holonomic disc robots (radius 0.05) roam a square arena and find
# targets (discs of the same radius; a target that enough robots gather at is covered and
# put back elsewhere, as a puck is taken home) through a 360-degree LIDAR that sees only
# targets (15 rays, range 0.35) and, with use_agent_lidar, a second one that sees only
# other robots (12 rays, range 0.35), as troupe's laser sees robots and its blobfinder
# pucks. Robots collide with each other and with targets (VMAS's penalty forces, two
# substeps a step). VMAS's other scenarios are further off: in "dispersion" robots reach
# food but sense nothing (each observes every food's position), "navigation" has a LIDAR
# but one known goal a robot, "flocking" a LIDAR but no targets, "transport" one package.
#
# Scaled as troupe's core_N benchmark scales env1: the arena's side grows with sqrt(N/4)
# so every team has the same area per robot. VMAS's default arena (side 2, semidim 1) is
# 40 robot radii across, env1's 8.75 m is 39.8 radii of troupe's 0.22 m robot, so the
# side is 2*sqrt(N/4) (x_semidim = y_semidim = sqrt(N/4)). Targets: --targets-per-robot
# (default 1.75: discovery's own 7 targets at 4 robots, scaled with the team).
#
# Each size runs in a child process of its own (a fresh torch, its own peak memory); one
# that has not finished make_env within --setup-timeout-s is killed and printed as
# skipped. torch runs on --threads threads (default 2, the machine's two cores; VMAS's
# tensors are small, and with the second core busy `--threads 1` is much faster), set in
# the child before anything else. Only env.step is timed: the random actions are drawn
# between steps, outside the clock, after --warmup-steps untimed steps. No resets: with
# targets put back, discovery's episodes never end (and no max_steps is set).
import argparse
import math
import os
import resource
import subprocess
import sys
import time

SCENARIO = "discovery"
# discovery's own defaults, passed explicitly so the printed sensing is the one used.
TARGET_LIDAR_RAYS = 15
AGENT_LIDAR_RAYS = 12
LIDAR_RANGE = 0.35
ROBOT_RADIUS = 0.05  # fixed in the scenario


def parse_args(argv):
    p = argparse.ArgumentParser(description="VMAS env.step throughput on the CPU")
    p.add_argument("--robots", default="4,64,1024",
                   help="team sizes, comma separated (default 4,64,1024)")
    p.add_argument("--batch", default="32",
                   help="the batched num_envs, one value or one per team size (default 32); "
                        "every size also runs with num_envs 1")
    p.add_argument("--min-seconds", type=float, default=2.0,
                   help="time env.step for at least this long per size (default 2)")
    p.add_argument("--min-steps", type=int, default=3,
                   help="and for at least this many steps (default 3)")
    p.add_argument("--warmup-steps", type=int, default=2,
                   help="untimed steps before the clock starts (default 2)")
    p.add_argument("--setup-timeout-s", type=float, default=60.0,
                   help="skip a size whose make_env takes longer (default 60)")
    p.add_argument("--run-timeout-s", type=float, default=600.0,
                   help="skip a size whose stepping takes longer than this in all (default 600)")
    p.add_argument("--threads", type=int, default=2,
                   help="torch.set_num_threads (default 2, the machine's cores)")
    p.add_argument("--targets-per-robot", type=float, default=1.75,
                   help="targets per robot, rounded, at least 1 (default 1.75)")
    p.add_argument("--no-agent-lidar", action="store_true",
                   help="robots carry only the target LIDAR (discovery's default)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--one", nargs=2, type=int, metavar=("N", "B"), help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    try:
        a.robot_counts = [int(x) for x in a.robots.split(",") if x.strip()]
        batches = [int(x) for x in a.batch.split(",") if x.strip()]
    except ValueError:
        p.error("--robots and --batch take whole numbers separated by commas")
    if not a.robot_counts or min(a.robot_counts) < 1:
        p.error("--robots needs team sizes of at least 1")
    if len(batches) == 1:
        batches = batches * len(a.robot_counts)
    if len(batches) != len(a.robot_counts) or min(batches) < 1:
        p.error("--batch takes one value, or one per team size, each at least 1")
    a.batch_counts = batches
    if a.min_seconds <= 0 or a.min_steps < 1 or a.warmup_steps < 0 or a.threads < 1:
        p.error("--min-seconds must be > 0, --min-steps >= 1, --warmup-steps >= 0, --threads >= 1")
    if a.targets_per_robot <= 0:
        p.error("--targets-per-robot must be > 0")
    return a


def key(n, b):
    return "vmas_%s_%dr_%denv" % (SCENARIO, n, b)


def figure(x):
    """Whole numbers from 100 up, three significant digits below (1,024 robots: 0.00284)."""
    return "%.0f" % x if x >= 100 else "%.3g" % x


def world_kwargs(a, n):
    semidim = math.sqrt(n / 4.0)
    return dict(
        n_agents=n,
        n_targets=max(1, round(a.targets_per_robot * n)),
        x_semidim=semidim,
        y_semidim=semidim,
        use_agent_lidar=not a.no_agent_lidar,
        n_lidar_rays_entities=TARGET_LIDAR_RAYS,
        n_lidar_rays_agents=AGENT_LIDAR_RAYS,
        lidar_range=LIDAR_RANGE,
    )


def run_one(a, n, b):
    """In the child: build one VMAS environment, step it, print its figures."""
    import torch
    torch.set_num_threads(a.threads)
    import vmas

    k = key(n, b)
    kw = world_kwargs(a, n)
    t0 = time.perf_counter()
    env = vmas.make_env(scenario=SCENARIO, num_envs=b, device="cpu", continuous_actions=True,
                        seed=a.seed, **kw)
    env.reset()
    print("%s_setup_s: %.2f" % (k, time.perf_counter() - t0), flush=True)

    with torch.no_grad():
        for i in range(a.warmup_steps):
            t = time.perf_counter()
            env.step(env.get_random_actions())
            if i == 0:  # printed at once: the size of a step even if the run times out
                print("%s_first_step_s: %.2f" % (k, time.perf_counter() - t), flush=True)
        steps, stepping_s = 0, 0.0
        while stepping_s < a.min_seconds or steps < a.min_steps:
            actions = env.get_random_actions()
            t = time.perf_counter()
            env.step(actions)
            stepping_s += time.perf_counter() - t
            steps += 1

    env_steps_per_s = steps / stepping_s
    print("%s_timed_steps: %d" % (k, steps))
    print("%s_timed_s: %.2f" % (k, stepping_s))
    print("%s_ms_per_step: %.3f" % (k, 1000.0 * stepping_s / steps))
    print("%s_env_steps_per_s: %s" % (k, figure(env_steps_per_s)))
    print("%s_robot_steps_per_s: %s" % (k, figure(env_steps_per_s * n * b)))
    print("%s_peak_rss_mib: %.0f" % (k, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0),
          flush=True)


def child_command(a, n, b):
    cmd = [sys.executable, os.path.abspath(__file__), "--one", str(n), str(b),
           "--min-seconds", str(a.min_seconds), "--min-steps", str(a.min_steps),
           "--warmup-steps", str(a.warmup_steps), "--threads", str(a.threads),
           "--targets-per-robot", str(a.targets_per_robot), "--seed", str(a.seed)]
    if a.no_agent_lidar:
        cmd.append("--no-agent-lidar")
    return cmd


def supervise(a, n, b):
    """In the parent: run one size in a child, forward its lines, skip it on a time-out."""
    import selectors
    k = key(n, b)
    kw = world_kwargs(a, n)
    print("%s_arena_side: %.3f" % (k, 2 * kw["x_semidim"]))
    print("%s_targets: %d" % (k, kw["n_targets"]), flush=True)
    child = subprocess.Popen(child_command(a, n, b), stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, bufsize=1)
    sel = selectors.DefaultSelector()
    sel.register(child.stdout, selectors.EVENT_READ)
    start = time.monotonic()
    set_up, first_step_s = False, None
    while True:
        limit = a.run_timeout_s if set_up else a.setup_timeout_s
        left = limit - (time.monotonic() - start)
        if left <= 0:
            child.kill()
            child.wait()
            why = ("make_env did not finish within %.0f s" % a.setup_timeout_s if not set_up
                   else "stepping did not finish within %.0f s%s" % (
                       a.run_timeout_s, " (first step %s s)" % first_step_s if first_step_s else ""))
            print("%s_skipped: %s" % (k, why), flush=True)
            return
        if not sel.select(timeout=min(left, 1.0)):
            continue
        line = child.stdout.readline()
        if not line:
            break
        print(line.rstrip("\n"), flush=True)
        if line.startswith(k + "_setup_s:"):
            set_up, start = True, time.monotonic()
        if line.startswith(k + "_first_step_s:"):
            first_step_s = line.split(":", 1)[1].strip()
    rc = child.wait()
    if rc != 0:
        err = child.stderr.read().strip().splitlines()
        print("%s_skipped: the child exited %d: %s" % (k, rc, err[-1] if err else "no message"),
              flush=True)


def main(argv):
    a = parse_args(argv)
    if a.one:
        run_one(a, *a.one)
        return 0
    try:
        import torch
        import vmas
    except ImportError as e:
        sys.exit("vmas_bench.py: %s (run tools/bench/vmas_setup.sh, then this script with "
                 ".venv-vmas/bin/python)" % e)
    torch.set_num_threads(a.threads)
    print("vmas_version: %s" % getattr(vmas, "__version__", "unknown"))
    print("vmas_torch_version: %s" % torch.__version__)
    print("vmas_torch_threads: %d" % torch.get_num_threads())
    print("vmas_device: cpu")
    print("vmas_scenario: %s" % SCENARIO)
    print("vmas_lidar_targets: %d rays over 360 deg, range %g" % (TARGET_LIDAR_RAYS, LIDAR_RANGE))
    print("vmas_lidar_agents: %s" % ("none" if a.no_agent_lidar else
                                     "%d rays over 360 deg, range %g" % (AGENT_LIDAR_RAYS, LIDAR_RANGE)))
    print("vmas_robot_radius: %g" % ROBOT_RADIUS)
    print("vmas_targets_per_robot: %g" % a.targets_per_robot, flush=True)
    # The machine's other work takes cores from the benchmark: its load, before and after.
    print("vmas_load_average_1min_before: %.2f" % os.getloadavg()[0], flush=True)
    for n, batch in zip(a.robot_counts, a.batch_counts):
        for b in sorted({1, batch}):
            supervise(a, n, b)
    print("vmas_load_average_1min_after: %.2f" % os.getloadavg()[0])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
