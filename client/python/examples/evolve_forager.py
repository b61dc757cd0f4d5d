"""Evolving a forager's steering with CMA-ES on the in-process engine (docs/LEARNING.md).

What it must do: learn, from the robot's own devices only, a controller that forages in a
study arena better than it did at the start, and say how it does on seeds it never saw
beside troupe's hand-written Standard forager. Every robot of the team runs the same
controller.

How: a linear map from a few features of each robot's readings (laser sectors, the nearest
blob, the gripper, the way home by GPS) to its forward speed and turn rate, squashed into the
robot's limits. The gripper is a fixed reflex, not learned: close when the break-beam is cut,
lift when closed on a puck, lower and open in the home region, open again when closed on
nothing. CMA-ES (the `cmaes` package, as troupe-tune) searches the map's weights; a
generation's candidates times the training seeds are one ForagingBatch (troupe.envs.batch),
stepped together on the worker pool, with the policy computed for every robot of every trial
at once in numpy.

Randomness: the engine's trials are deterministic, and a deterministic controller would
run the same trial whatever the seed. As the Standard forager's random walk does, the
controller adds a wander to its turn rate, uniform in +-20 deg/s and drawn anew every 2 s for
each robot, from a stream of the trial's seed: the seed decides the trial, and fresh seeds test
what was learned.

    python client/python/examples/evolve_forager.py --json out.json --figure curve.png
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np

from troupe import engine
from troupe.envs import batch, foraging_v0

FEATURES = (
    # laser: how near the nearest return of each fifth of the field of view is (1 touching, 0 beyond 1.5 m)
    "laser_right", "laser_front_right", "laser_front", "laser_front_left", "laser_left",
    # the nearest blob, while not carrying (0 when carrying or when none is seen)
    "blob_present", "blob_red", "blob_green", "blob_blue", "blob_bearing_rad", "blob_nearness",
    # the way home by GPS, while carrying (0 otherwise): the bearing error's sine and cosine, distance / arena diagonal
    "home_sin", "home_cos", "home_distance",
    "paddles_closed", "carrying", "in_home", "bias",
)
OUTPUTS = ("forward", "turn")
# env1: the packaged copy when installed, else the source tree's
SOURCE_WORLD = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "worlds", "env1.yaml")
DEFAULT_WORLD = foraging_v0.DEFAULT_WORLD if os.path.isfile(foraging_v0.DEFAULT_WORLD) else os.path.normpath(SOURCE_WORLD)
LASER_NEAR_M = 1.5
WANDER_RATE_DPS, WANDER_PERIOD_S = 20.0, 2.0
GRIP_NONE, GRIP_OPEN, GRIP_CLOSE, GRIP_LIFT, GRIP_LOWER = 0, 1, 2, 3, 4
OPEN = DOWN = 1
CLOSED = UP = 2
MOVING = 3


class Team:
    """What the controller needs of a world: its home regions, arena, the robots' limits."""

    def __init__(self, world):
        self.world = world
        self.homes = np.array([world.home] + list(world.extra_homes), dtype=float)  # (H, 4): x0, x1, y0, y1
        w, h = world.arena_m
        self.diagonal_m = math.hypot(w, h)
        probe = engine.Trial(world, seed=0)
        n = probe.native.robot_count
        self.robots = n
        self.limits = np.array([probe.native.robot_limits(i) for i in range(n)])  # (n, 2): m/s, rad/s
        self.beams = probe.native.laser_beams


def in_home(team, gps):
    x, y = gps[..., 0:1], gps[..., 1:2]
    h = team.homes
    return ((x >= h[:, 0]) & (x <= h[:, 1]) & (y >= h[:, 2]) & (y <= h[:, 3])).any(axis=-1)


def features(team, obs):
    """(B, robots, len(FEATURES)) from a batch's observations."""
    laser, blobs, grip, gps = obs["laser"], obs["blobs"], obs["gripper"], obs["gps"]
    b, n = gps.shape[:2]
    f = np.zeros((b, n, len(FEATURES)))
    if team.beams:
        sectors = np.array_split(laser, 5, axis=-1)
        for i, s in enumerate(sectors):
            f[..., i] = np.clip(1.0 - s.min(axis=-1) / LASER_NEAR_M, 0.0, 1.0)
    paddles, lift, beam = grip[..., 0], grip[..., 1], (grip[..., 2] & 1) == 1
    carrying = (paddles == CLOSED) & (lift == UP) & beam
    seek = ~carrying
    nearest = blobs[:, :, 0, :]  # present, red, green, blue, range m, bearing rad
    present = nearest[..., 0] * seek
    f[..., 5] = present
    f[..., 6:9] = nearest[..., 1:4] * present[..., None]
    f[..., 9] = nearest[..., 5] * present
    f[..., 10] = present / (1.0 + nearest[..., 4])
    # home: the nearest point of the first home region's middle line, kept off its ends (as the Standard's homing)
    x0, x1, y0, y1 = team.homes[0]
    margin = min(0.5, (y1 - y0) / 2)
    tx, ty = (x0 + x1) / 2, np.clip(gps[..., 1], y0 + margin, y1 - margin)
    dx, dy = tx - gps[..., 0], ty - gps[..., 1]
    err = np.arctan2(dy, dx) - gps[..., 2]
    f[..., 11] = np.sin(err) * carrying
    f[..., 12] = np.cos(err) * carrying
    f[..., 13] = np.hypot(dx, dy) / team.diagonal_m * carrying
    f[..., 14] = paddles == CLOSED
    f[..., 15] = carrying
    f[..., 16] = in_home(team, gps)
    f[..., 17] = 1.0
    return f


def reflex(team, obs):
    """The fixed gripper reflex: (gripper actions (B, robots) int8, robots held still while the gripper moves)."""
    grip, gps = obs["gripper"], obs["gps"]
    paddles, lift, beam = grip[..., 0], grip[..., 1], (grip[..., 2] & 1) == 1
    home = in_home(team, gps)
    act = np.zeros(paddles.shape, np.int8)
    act[~home & beam & (paddles == OPEN) & (lift == DOWN)] = GRIP_CLOSE
    act[~home & beam & (paddles == CLOSED) & (lift == DOWN)] = GRIP_LIFT
    act[home & (paddles == CLOSED) & (lift == UP)] = GRIP_LOWER
    act[home & (paddles == CLOSED) & (lift == DOWN)] = GRIP_OPEN
    empty = ~home & ~beam & (paddles == CLOSED)  # closed on nothing, or the puck slipped out: open again
    act[empty & (lift == UP)] = GRIP_LOWER
    act[empty & (lift == DOWN)] = GRIP_OPEN
    hold = (paddles == MOVING) | (lift == MOVING) | (act != GRIP_NONE)
    return act, hold


def commands(team, obs, w, wander, wheels):
    """Every robot's wheels (into wheels, (B, robots, 2)) and gripper actions (returned) from the
    weights w (B, features, 2) and this cycle's wander (B, robots) in rad/s."""
    f = features(team, obs)
    # the features one by one, in a fixed order: each robot's command is the same bit for bit whatever
    # else shares the batch (a matrix product's summation order can change with its shapes)
    drive = np.zeros(wheels.shape)
    for i in range(f.shape[-1]):
        drive += f[..., i, None] * w[:, None, i, :]
    v_max, r_max = team.limits[:, 0], team.limits[:, 1]
    grip, hold = reflex(team, obs)
    wheels[..., 0] = v_max * np.tanh(drive[..., 0])
    wheels[..., 1] = np.clip(r_max * np.tanh(drive[..., 1]) + wander, -r_max, r_max)
    wheels[hold] = 0.0
    return grip


def wander_schedule(seed, robots, cycles, cycle_s):
    """(draws, robots) turn-rate wanders in rad/s of one trial, from its seed: the trial's only randomness."""
    every = max(1, int(round(WANDER_PERIOD_S / cycle_s)))
    rng = np.random.Generator(np.random.PCG64([int(seed), 0x5EED]))
    draws = rng.uniform(-1.0, 1.0, (cycles // every + 1, robots)) * math.radians(WANDER_RATE_DPS)
    return draws, every


def run_trials(team, weights, seeds, horizon_steps, steps_per_action, threads, record=False):
    """One trial per (weights row, seed) pair, all in one batch, up to the horizon.

    weights: (K, len(FEATURES) * 2); seeds: S seeds. Returns util_final and pucks home, both (K, S),
    and, with record, each trial's deposits and state hash (in the same order, candidate-major)."""
    weights = np.asarray(weights, dtype=float)
    k, s = len(weights), len(seeds)
    trial_seeds = [sd for _ in range(k) for sd in seeds]
    b = batch.ForagingBatch(team.world, seeds=trial_seeds, steps_per_action=steps_per_action, blobs=1, threads=threads)
    w = np.repeat(weights.reshape(k, len(FEATURES), len(OUTPUTS)), s, axis=0)  # (B, F, 2)
    cycle_s = steps_per_action * team.world.time_step_s
    cycles = -(-horizon_steps // steps_per_action)
    schedules = [wander_schedule(sd, team.robots, cycles, cycle_s) for sd in seeds]
    wander = np.stack([d for d, _ in schedules] * k)  # (B, draws, robots)
    every = schedules[0][1]
    obs = b.observations()
    wheels = np.zeros((len(trial_seeds), team.robots, 2))
    for c in range(cycles):
        grip = commands(team, obs, w, wander[:, c // every], wheels)
        obs, _, done = b.step(wheels, grip)
        if done.all():
            break
    util = np.array([t.util_final for t in b.trials]).reshape(k, s)
    home = np.array([sum(t.pucks_home.values()) for t in b.trials]).reshape(k, s)
    if record:
        return util, home, [{"deposits": t.deposits, "state_hash": t.state_hash_hex} for t in b.trials]
    return util, home


def fitness(util, home):
    """What CMA-ES maximises: Util_Final at the horizon (percentage points) plus the pucks home, averaged over seeds."""
    return (util + home).mean(axis=-1)


def summary(values):
    v = np.asarray(values, dtype=float)
    return {"values": [round(float(x), 4) for x in v], "mean": round(float(v.mean()), 4),
            "sd": round(float(v.std(ddof=1)) if len(v) > 1 else 0.0, 4)}


def parse_args(argv):
    ap = argparse.ArgumentParser(description="CMA-ES over a linear steering controller for a study arena, in process.")
    ap.add_argument("--world", default=DEFAULT_WORLD, help="world file (default: env1)")
    ap.add_argument("--generations", type=int, default=30)
    ap.add_argument("--population", type=int, default=14)
    ap.add_argument("--sigma", type=float, default=0.5, help="CMA-ES's initial step, in weight units")
    ap.add_argument("--train-seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--test-seeds", type=int, nargs="+", default=list(range(101, 111)))
    ap.add_argument("--horizon-steps", type=int, default=3000, help="steps of every trial (0.1 s each in the study's worlds)")
    ap.add_argument("--steps-per-action", type=int, default=2, help="simulation steps per controller cycle")
    ap.add_argument("--seed", type=int, default=1, help="CMA-ES's seed, and the random-weights baseline's")
    ap.add_argument("--threads", type=int, default=0, help="batch worker threads (0: the machine's cores)")
    ap.add_argument("--json", help="write the curve, the test figures and the evolved weights here")
    ap.add_argument("--figure", help="draw the learning curve to this PNG (needs matplotlib)")
    a = ap.parse_args(argv)
    for name in ("generations", "population", "horizon_steps", "steps_per_action"):
        if getattr(a, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be at least 1, not {getattr(a, name)}")
    if a.population < 2:
        ap.error("--population must be at least 2 (CMA-ES needs two candidates a generation)")
    if a.sigma <= 0:
        ap.error(f"--sigma must be positive, not {a.sigma}")
    if min(a.train_seeds + a.test_seeds) < 0:
        ap.error("seeds are non-negative integers")
    if set(a.train_seeds) & set(a.test_seeds):
        ap.error(f"a test seed is also a training seed: {sorted(set(a.train_seeds) & set(a.test_seeds))}")
    return a


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        import cmaes
    except ImportError:
        sys.exit("evolve_forager needs the cmaes package: pip install cmaes (or pip install 'client/python[learn]')")
    if a.figure:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            sys.exit("--figure needs matplotlib: pip install matplotlib (or leave --figure out)")
    try:
        world = engine.load_world(a.world)
    except ValueError as e:
        sys.exit(f"evolve_forager: {e}")
    team = Team(world)
    dims = len(FEATURES) * len(OUTPUTS)
    run = dict(steps_per_action=a.steps_per_action, threads=a.threads)
    print(f"{world.path}: {team.robots} robots, {dims} weights, population {a.population}, {a.generations} generations, "
          f"training seeds {a.train_seeds}, horizon {a.horizon_steps} steps ({a.horizon_steps * world.time_step_s:g} s)")
    optimizer = cmaes.CMA(mean=np.zeros(dims), sigma=a.sigma, population_size=a.population, seed=a.seed)
    curve, best_x, best_f = [], None, -math.inf
    start = time.monotonic()
    for g in range(a.generations):
        xs = np.array([optimizer.ask() for _ in range(a.population)])
        util, home = run_trials(team, xs, a.train_seeds, a.horizon_steps, **run)
        fit = fitness(util, home)
        optimizer.tell([(x, -f) for x, f in zip(xs, fit)])
        i = int(np.argmax(fit))
        if fit[i] > best_f:
            best_f, best_x = float(fit[i]), xs[i].copy()
        wall = time.monotonic() - start
        curve.append({"generation": g, "best": round(float(fit[i]), 4), "mean": round(float(fit.mean()), 4),
                      "best_util_final": round(float(util[i].mean()), 4), "best_pucks_home": round(float(home[i].mean()), 4),
                      "best_so_far": round(best_f, 4), "wall_s": round(wall, 2)})
        print(f"generation {g:3d}  best {fit[i]:7.2f}  mean {fit.mean():7.2f}  (best: Util_Final {util[i].mean():5.2f}, "
              f"pucks home {home[i].mean():5.2f})  wall {wall:6.1f} s", flush=True)
    train_s = time.monotonic() - start

    # Fresh seeds: the starting policy (zero weights: CMA-ES's initial mean), random weights from the initial
    # search distribution (one draw per seed), the best candidate of the run, CMA-ES's final mean; then the
    # C++ Standard forager on the same seeds and horizon.
    tests = len(a.test_seeds)
    rng = np.random.Generator(np.random.PCG64([a.seed, 0xBA5E]))
    candidates = {"start_zero_weights": np.zeros(dims), "evolved_best": best_x, "evolved_final_mean": optimizer.mean}
    results = {}
    names = list(candidates)
    util, home, deposits = run_trials(team, np.array([candidates[n] for n in names]), a.test_seeds, a.horizon_steps,
                                      record=True, **run)
    for j, n in enumerate(names):
        results[n] = {"util_final": summary(util[j]), "pucks_home": summary(home[j])}
    random_util, random_home = [], []
    draws = rng.normal(0.0, a.sigma, (tests, dims))
    for j, sd in enumerate(a.test_seeds):  # each random controller on one seed
        u, h = run_trials(team, draws[j:j + 1], [sd], a.horizon_steps, **run)
        random_util.append(u[0, 0])
        random_home.append(h[0, 0])
    results["random_weights"] = {"util_final": summary(random_util), "pucks_home": summary(random_home)}
    std_util, std_home = [], []
    for sd in a.test_seeds:
        t = engine.Trial(world, seed=sd, algorithm="standard")
        t.run(max_steps=a.horizon_steps)
        std_util.append(t.util_final)
        std_home.append(sum(t.pucks_home.values()))
    results["standard_cpp"] = {"util_final": summary(std_util), "pucks_home": summary(std_home)}
    wall_s = time.monotonic() - start

    first = a.test_seeds[0]
    best_deposits = deposits[names.index("evolved_best") * tests]["deposits"]
    per_robot = {r: {} for r in world.robot_names}
    for d in best_deposits:
        colours = per_robot[world.robot_names[d["robot"]]]
        colours[d["colour"]] = colours.get(d["colour"], 0) + 1
    print(f"\ntest seeds {a.test_seeds}, {a.horizon_steps} steps:")
    for n, r in results.items():
        print(f"  {n:20s} Util_Final {r['util_final']['mean']:6.2f} +- {r['util_final']['sd']:5.2f}   "
              f"pucks home {r['pucks_home']['mean']:5.2f} +- {r['pucks_home']['sd']:4.2f}")
    print(f"evolved_best on seed {first}: deposits per robot {per_robot}, "
          f"first deposit at step {best_deposits[0]['step'] if best_deposits else None}")
    print(f"training {train_s:.1f} s, all {wall_s:.1f} s wall")

    here = os.path.relpath(world.path)
    doc = {"world": world.path if here.startswith("..") else here, "robots": team.robots,
           "features": list(FEATURES), "outputs": list(OUTPUTS),
           "population": a.population, "generations": a.generations, "sigma": a.sigma, "seed": a.seed,
           "train_seeds": a.train_seeds, "test_seeds": a.test_seeds, "horizon_steps": a.horizon_steps,
           "steps_per_action": a.steps_per_action, "fitness": "mean over training seeds of Util_Final + pucks home",
           "curve": curve, "test": results, "evolved_best_weights": [float(x) for x in best_x],
           "evolved_final_mean_weights": [float(x) for x in optimizer.mean],
           "evolved_best_test_deposits_per_robot": {"seed": first, "deposits": per_robot,
                                                    "log": best_deposits},
           "train_wall_s": round(train_s, 1), "wall_s": round(wall_s, 1)}
    if a.json:
        with open(a.json, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
    if a.figure:
        gens = [c["generation"] for c in curve]
        fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=100)
        ax.plot(gens, [c["best"] for c in curve], "o-", ms=3, label="best of the generation")
        ax.plot(gens, [c["mean"] for c in curve], "s-", ms=3, label="mean of the generation")
        for n, colour, line in (("standard_cpp", "k", "--"), ("evolved_best", "C0", ":"), ("evolved_final_mean", "C1", ":")):
            m = results[n]["util_final"]["mean"] + results[n]["pucks_home"]["mean"]
            ax.axhline(m, color=colour, ls=line, lw=1.2, label=f"{n}, on the test seeds")
        ax.set_xlabel("generation")
        ax.set_ylabel("Util_Final + pucks home at %g s" % (a.horizon_steps * world.time_step_s))
        ax.set_title(f"CMA-ES on {os.path.basename(world.path)}: "
                     f"{a.population} candidates x {len(a.train_seeds)} training seeds")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
