"""The study's sequential foraging task as a PettingZoo Parallel environment (troupe in process).

Every robot of the world is an agent; each cycle every live agent acts once and the trial
steps `steps_per_action` simulation steps (the study's step is 0.1 s).

Observations (a Dict per agent, the robot's own devices, the wire's values):
  laser    (beams,) float32, metres, from the laser's min_angle to max_angle (max_range: nothing seen)
  blobs    (blobs, 6) float32, nearest first: present (1/0), red, green, blue (0..1), range m, bearing rad
  gripper  (4,) float32: paddles (1 open, 2 closed, 3 moving), lift (1 down, 2 up, 3 moving), break-beam (1/0), stored
  gps      (3,) float32: x m, y m, heading rad (world frame)
  home     (1,) float32: 1 when the robot stands in a home region

Actions (a Dict per agent): wheels (2,) float32 = forward speed m/s and turn rate rad/s, within the robot
model's limits; gripper Discrete(6) = troupe.GripperAction (0 none, 1 open, 2 close, 3 lift, 4 lower, 5 stop),
acting once at the cycle it is given. An action outside its space raises ValueError naming the agent.

Rewards, written down because the study's metric leaves the choice open:
  reward="util" (default): each deposit's gain in the study's sequential utility (SPEC section 6), as
      percentage points of Util_Final, to the robot that made it. A red deposit gains nothing by itself
      (it raises what later greens and blues are worth), as in the metric; the team's summed return over a
      finished trial is its Util_Final.
  reward="deposits": 1 per puck brought home, any colour (a shaped alternative).
  team=True gives every agent the team's reward of the cycle instead of its own.
  grasp_bonus: added to a robot's reward for each puck its paddles close on (0: unshaped); always the
      robot's own, also with team=True.

learners: the robots that are agents (default: every robot); the others are driven by troupe's C++ controllers
of the algorithm `others` ("standard", "timer", "probabilistic", or "" to stand still).

Episodes end (terminations) when every puck is home, and are truncated after max_cycles cycles or at the
world's time limit. reset(seed=S) starts the trial with troupe seed S, so the same seed and actions give the
same trial bit for bit (infos carry its state hash). render_mode="rgb_array" draws the frame with
troupe-view's renderer.
"""
import functools
import os
from typing import Dict, Optional

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from pettingzoo.utils import parallel_to_aec, wrappers

from .. import engine
from ..devices import GripperAction

DEFAULT_WORLD = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "worlds", "env1.yaml")
REWARDS = ("util", "deposits")


def parallel_env(**kwargs) -> "ForagingEnv":
    return ForagingEnv(**kwargs)


def raw_env(**kwargs):
    return parallel_to_aec(parallel_env(**kwargs))


def env(**kwargs):
    """The AEC form (agents act in turn within a cycle), for PettingZoo's AEC tools."""
    return wrappers.OrderEnforcingWrapper(raw_env(**kwargs))


class ForagingEnv(ParallelEnv):
    metadata = {"name": "troupe_foraging_v0", "render_modes": ["rgb_array"], "render_fps": 10, "is_parallelizable": True}

    def __init__(self, world=None, max_cycles: int = 2000, steps_per_action: int = 1, blobs: int = 4, reward: str = "util",
                 team: bool = False, grasp_bonus: float = 0.0, robots: int = 0, render_mode: Optional[str] = None,
                 render_width_px: int = 400, threads: int = 1, learners: Optional[list] = None, others: str = "standard"):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        if reward not in REWARDS:
            raise ValueError(f"reward must be one of {REWARDS}, not {reward!r}")
        for name, value, least in (("max_cycles", max_cycles, 1), ("steps_per_action", steps_per_action, 1), ("blobs", blobs, 0)):
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                raise ValueError(f"{name} must be an integer >= {least}, not {value!r}")
        self.world = world if isinstance(world, engine.World) else engine.load_world(world or DEFAULT_WORLD, robots=robots)
        self.max_cycles, self.steps_per_action, self.blobs = max_cycles, steps_per_action, blobs
        self.reward_mode, self.team, self.grasp_bonus = reward, bool(team), float(grasp_bonus)
        self.render_mode, self.render_width_px, self.threads = render_mode, int(render_width_px), int(threads)
        names = list(self.world.robot_names)
        self.possible_agents = list(names if learners is None else learners)
        for a in self.possible_agents:
            if a not in names:
                raise ValueError(f"no robot {a!r} in {self.world.path} (its robots: {names})")
        if len(set(self.possible_agents)) != len(self.possible_agents):
            raise ValueError(f"learners name a robot twice: {self.possible_agents}")
        self.others = others if learners is not None else ""
        self._index = {a: names.index(a) for a in self.possible_agents}
        self.agents = []
        self._live = set()
        self.trial = None
        self._new_trial(0)
        self._spaces()

    # -- spaces ---------------------------------------------------------------------------------
    def _spaces(self):
        t, n = self.trial.native, self.trial.native.robot_count
        self._beams = t.laser_beams
        self._arrays(n)
        t.fill_laser(self._laser)
        w, h = self.world.arena_m
        self._low, self._high = np.zeros((n, 2), np.float32), np.zeros((n, 2), np.float32)
        self._homes = np.array([self.world.home] + list(self.world.extra_homes))
        self._agent_of = {i: k for k, i in enumerate(self._index.values())}
        self._obs_spaces, self._act_spaces, self._limits = {}, {}, {}
        for a, i in self._index.items():
            reach = float(self._laser[i].max()) if self._beams else 0.0
            reading = self.trial.readings(i)
            camera = max([b.range for b in reading.blobfinder.blobs] + [w + h])  # no camera range on the wire: the arena bounds it
            obs = {
                "laser": spaces.Box(0.0, max(reach, reading.laser.max_range), (self._beams,), np.float32),
                "blobs": spaces.Box(np.tile(np.array([0, 0, 0, 0, 0, -np.pi], np.float32), (self.blobs, 1)),
                                    np.tile(np.array([1, 1, 1, 1, camera, np.pi], np.float32), (self.blobs, 1)), (self.blobs, 6),
                                    np.float32),
                "gripper": spaces.Box(0.0, np.array([3, 3, 1, 1e6], np.float32), (4,), np.float32),
                "gps": spaces.Box(np.array([-w, -h, -np.pi], np.float32), np.array([2 * w, 2 * h, np.pi], np.float32), (3,), np.float32),
                "home": spaces.Box(0.0, 1.0, (1,), np.float32),
            }
            self._obs_spaces[a] = spaces.Dict(obs)
            v, r = t.robot_limits(i)
            self._limits[a] = (v, r)
            self._low[i], self._high[i] = np.float32(-v), np.float32(v)
            self._low[i, 1], self._high[i, 1] = np.float32(-r), np.float32(r)
            self._act_spaces[a] = spaces.Dict({
                "wheels": spaces.Box(np.array([-v, -r], np.float32), np.array([v, r], np.float32), (2,), np.float32),
                "gripper": spaces.Discrete(len(GripperAction)),
            })

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent):
        return self._obs_spaces[agent]

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent):
        return self._act_spaces[agent]

    # -- episodes -------------------------------------------------------------------------------
    def _new_trial(self, seed: int):
        self.trial = engine.Trial(self.world, seed=seed, algorithm=self.others, threads=self.threads)
        for a in self.possible_agents:
            self.trial.drive(a)
        self._picture = None

    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None):
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise ValueError(f"seed must be a non-negative integer, not {seed!r}")
            self._seed = int(seed)
        elif not hasattr(self, "_seed"):
            self._seed = 0
        else:
            self._seed += 1  # a fresh trial each reset without a seed, in a fixed sequence
        self._new_trial(self._seed)
        self.agents = list(self.possible_agents)
        self._live = set(self.agents)
        self._cycles = 0
        self._deposits_seen = 0
        return self._observe(), self._infos()

    def _arrays(self, n):
        """The readings' and commands' arrays for a team of n robots."""
        self._laser = np.zeros((n, self._beams), np.float32)
        self._blob_buf = np.zeros((n, max(self.blobs, 1), 6), np.float32)
        self._gps, self._grip = np.zeros((n, 3)), np.zeros((n, 4), np.int32)
        self._vx, self._va, self._g = np.zeros(n), np.zeros(n), np.zeros(n, np.int8)

    def _fit(self):
        """Arrays for every robot of the trial: a robot that joins (a world event) is no agent, but is in the arrays."""
        n = self.trial.native.robot_count
        if n != self._laser.shape[0]:
            self._arrays(n)

    def _observe(self) -> Dict[str, dict]:
        self._fit()
        t = self.trial.native
        t.fill_laser(self._laser)
        t.fill_gps(self._gps)
        t.fill_gripper(self._grip)
        if self.blobs:
            t.fill_blobs(self._blob_buf, self.blobs)
        x, y = self._gps[:, 0:1], self._gps[:, 1:2]
        home = ((self._homes[:, 0] <= x) & (x <= self._homes[:, 1]) & (self._homes[:, 2] <= y) & (y <= self._homes[:, 3])).any(1)
        gripper = self._grip.astype(np.float32)
        gripper[:, 2] = self._grip[:, 2] & 1
        gps, home = self._gps.astype(np.float32), home.astype(np.float32)
        out = {}
        for a in self.agents:
            i = self._index[a]
            out[a] = {"laser": self._laser[i].copy(), "blobs": self._blob_buf[i, :self.blobs].copy(), "gripper": gripper[i],
                      "gps": gps[i], "home": home[i:i + 1]}
        return out

    def _infos(self):
        info = {"step": self.trial.step_index, "state_hash": self.trial.state_hash_hex, "util_final": self.trial.util_final}
        return {a: dict(info) for a in self.agents}

    def step(self, actions):
        if not self.agents:
            raise RuntimeError("the episode is over: call reset()")
        t = self.trial.native
        self._fit()
        self._vx[:], self._va[:], self._g[:] = 0.0, 0.0, 0  # a live agent given no action stands still
        rows, wheels, grips = [], [], []
        for a, act in actions.items():
            i = self._index.get(a)
            if i is None:
                raise ValueError(f"no agent {a!r} (agents: {self.agents})")
            if a not in self._live:
                continue  # an agent that is done: its action is ignored
            try:
                w, g = act["wheels"], act["gripper"]
            except (KeyError, TypeError, IndexError) as e:
                raise ValueError(f"action of {a}: expected {{'wheels': (vx m/s, va rad/s), 'gripper': 0..5}}, got {act!r}") from e
            rows.append(i)
            wheels.append(w)
            grips.append(g)
        if rows:
            self._check(rows, wheels, grips, actions)
        t.set_commands(self._vx, self._va, self._g)
        holding_before = self._holding()
        t.step(self.steps_per_action)
        self._fit()
        self._cycles += 1
        rewards = self._rewards()
        obs = self._observe()
        if self.grasp_bonus:  # a puck between closed paddles that was not there before the cycle
            grasped = self._holding()[:holding_before.size] & ~holding_before
            for a in self.agents:
                rewards[a] += self.grasp_bonus * float(grasped[self._index[a]])
        done = t.finished and t.status == "done"
        truncated = self._cycles >= self.max_cycles or (t.finished and not done)
        terminations = {a: done for a in self.agents}
        truncations = {a: truncated and not done for a in self.agents}
        infos = self._infos()
        if done or truncated:
            self.agents = []
            self._live = set()
        return obs, rewards, terminations, truncations, infos

    def _check(self, rows, wheels, grips, actions):
        """Every action within its space (all at once), into the command arrays; else a ValueError naming the agent."""
        names = [self.possible_agents[self._agent_of[i]] for i in rows]
        try:
            w = np.asarray(wheels, dtype=np.float32).reshape(len(rows), 2)
            g = np.asarray(grips)
            if g.shape != (len(rows),) or not (np.issubdtype(g.dtype, np.integer) or (g == np.round(g)).all()):
                raise ValueError("gripper")
            g = g.astype(np.int64)
        except (TypeError, ValueError) as e:
            for a in names:  # find the one that is malformed
                act = actions[a]
                try:
                    np.asarray(act["wheels"], dtype=np.float32).reshape(2)
                    int(act["gripper"])
                except (TypeError, ValueError) as why:
                    raise ValueError(f"action of {a}: expected {{'wheels': (vx m/s, va rad/s), 'gripper': 0..5}}, got {act!r}") from why
            raise ValueError(f"actions: {e}") from e
        rows = np.asarray(rows)
        lo, hi = self._low[rows], self._high[rows]
        bad = ~((w >= lo) & (w <= hi)).all(1) | (g < 0) | (g >= len(GripperAction))
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            v, r = self._limits[names[k]]
            raise ValueError(f"action of {names[k]} outside its space: wheels {w[k].tolist()} (limits ±{v:g} m/s, ±{r:.4g} rad/s), "
                             f"gripper {int(g[k])} (0..5)")
        self._vx[rows], self._va[rows], self._g[rows] = w[:, 0], w[:, 1], g

    def _holding(self):
        return (self._grip[:, 0] == 2) & ((self._grip[:, 2] & 1) == 1)

    def _rewards(self):
        t = self.trial
        deposits = t.native.deposits_since(self._deposits_seen)
        self._deposits_seen += len(deposits)
        per_robot = np.zeros(t.native.robot_count)
        if self.reward_mode == "util":
            totals = t.native.pucks_total
            ordered = totals["green"] + totals["blue"]  # Util_Final = 100 Util / (greens + blues)
            for d in deposits:
                per_robot[d["robot"]] += 100.0 * d["util_gain"] / ordered if ordered else 0.0
        else:
            for d in deposits:
                per_robot[d["robot"]] += 1.0
        if self.team:  # the whole team's, the other robots' deposits included
            per_robot[:] = per_robot.sum()
        return {a: float(per_robot[self._index[a]]) for a in self.agents}

    # -- the picture ----------------------------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            return None
        if self._picture is None:
            self._picture = self.trial.picture()
        return self._picture.rgb(self.render_width_px)

    def close(self):
        self._picture = None

    def state(self):
        """The whole world: every robot's GPS pose, flattened (for centralised critics)."""
        return self._gps.astype(np.float32).ravel()
