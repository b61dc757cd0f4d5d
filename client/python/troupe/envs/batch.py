"""Many trials of one world stepped together, as arrays: throughput for learners and sweeps.

B trials (one per seed) whose robots are all driven by the caller (or some by troupe's C++
controllers: `learners`/`others` as in foraging_v0). step() takes every robot's wheels and
gripper action as arrays, steps every trial not yet done on a pool of threads
(troupe.engine.run_batch: each trial on one thread at a time, so each ends as it would
alone), and returns the observations as arrays with a leading trial axis. A trial that is
done stays done until reset(); its rows keep their last values.
"""
from typing import Optional, Sequence

import numpy as np

from .. import engine
from . import foraging_v0


class ForagingBatch:
    def __init__(self, world=None, seeds: Sequence[int] = range(8), steps_per_action: int = 1, blobs: int = 4,
                 threads: int = 0, robots: int = 0, learners: Optional[list] = None, others: str = "standard"):
        self.world = world if isinstance(world, engine.World) else engine.load_world(world or foraging_v0.DEFAULT_WORLD, robots=robots)
        self.seeds = [int(s) for s in seeds]
        if not self.seeds:
            raise ValueError("a batch needs at least one seed")
        self.steps_per_action, self.blobs, self.threads = int(steps_per_action), int(blobs), int(threads)
        names = list(self.world.robot_names)
        self.learners = list(names if learners is None else learners)
        for a in self.learners:
            if a not in names:
                raise ValueError(f"no robot {a!r} in {self.world.path}")
        self.others = others if learners is not None else ""
        self.reset()

    def reset(self, seeds: Optional[Sequence[int]] = None):
        if seeds is not None:
            self.seeds = [int(s) for s in seeds]
        self.trials = []
        for s in self.seeds:
            t = engine.Trial(self.world, seed=s, algorithm=self.others)
            for a in self.learners:
                t.drive(a)
            self.trials.append(t)
        b, n = len(self.trials), self.trials[0].native.robot_count
        beams = self.trials[0].native.laser_beams
        self.laser = np.zeros((b, n, beams), np.float32)
        self.blob = np.zeros((b, n, max(self.blobs, 1), 6), np.float32)
        self.gps = np.zeros((b, n, 3))
        self.gripper = np.zeros((b, n, 4), np.int32)
        self._vx, self._va, self._g = np.zeros(n), np.zeros(n), np.zeros(n, np.int8)
        self._deposits = [0] * b
        self._observe(range(b))
        return self.observations()

    def _observe(self, which):
        for k in which:
            t = self.trials[k].native
            if t.robot_count != self.laser.shape[1]:
                raise ValueError(f"a robot joined the trial of seed {self.seeds[k]}: a batch keeps the team it began with "
                                 "(troupe.envs.foraging_v0 takes worlds whose robots join)")
            t.fill_laser(self.laser[k])
            t.fill_gps(self.gps[k])
            t.fill_gripper(self.gripper[k])
            if self.blobs:
                t.fill_blobs(self.blob[k], self.blobs)

    def observations(self):
        return {"laser": self.laser, "blobs": self.blob[:, :, :self.blobs], "gripper": self.gripper, "gps": self.gps}

    @property
    def done(self) -> np.ndarray:
        return np.array([t.finished for t in self.trials])

    def step(self, wheels: np.ndarray, gripper: Optional[np.ndarray] = None):
        """wheels (B, robots, 2): forward m/s and turn rad/s; gripper (B, robots) actions 0..5. Rows of robots
        that are not learners are ignored. Returns (observations, deposits this step per trial, done)."""
        b, n = len(self.trials), self.trials[0].native.robot_count
        wheels = np.asarray(wheels, dtype=np.float64)
        if wheels.shape != (b, n, 2):
            raise ValueError(f"wheels: expected shape ({b}, {n}, 2), got {wheels.shape}")
        grip = np.zeros((b, n), np.int8) if gripper is None else np.asarray(gripper)
        if grip.shape != (b, n):
            raise ValueError(f"gripper: expected shape ({b}, {n}), got {grip.shape}")
        if grip.size and (grip.min() < 0 or grip.max() > 5):
            raise ValueError(f"gripper: actions are 0..5 (troupe.GripperAction), got {int(grip.min())}..{int(grip.max())}")
        live = [k for k, t in enumerate(self.trials) if not t.finished]
        for k in live:
            self._vx[:], self._va[:], self._g[:] = wheels[k, :, 0], wheels[k, :, 1], grip[k]
            self.trials[k].native.set_commands(self._vx, self._va, self._g)
        engine.run_batch([self.trials[k] for k in live], steps=self.steps_per_action, threads=self.threads)
        self._observe(live)
        gained = np.zeros(b, np.int64)
        for k in live:
            count = self.trials[k].native.deposit_count
            gained[k], self._deposits[k] = count - self._deposits[k], count
        return self.observations(), gained, self.done
