"""troupe in process: a whole trial in this Python process, at the C++ core's speed.

The same trial as troupe-run --engine inprocess and as one served over LCM (for the
same world, seed and commands it ends in the same state hash): the world loads as an
experiment's trial gives it (team size, time limit, events, reading settings, layout),
robots are driven either by troupe's C++ controllers (``algorithm=``) or from Python,
and every reading is the wire's (docs/PROTOCOL.md), with the SDK's names.

Two ways to drive a robot from Python:

* a step function, exactly as ``Robot.run`` takes it over LCM::

      trial = Trial("worlds/env1.yaml", seed=2, algorithm="standard")
      trial.attach("robot0", forager.step, on_attach=started)   # the other robots: C++ Standard
      trial.run()

* arrays, for learners and batches: ``fill_laser``/``fill_blobs``/... copy every robot's
  readings into numpy arrays you own; ``set_commands`` takes every driven robot's speeds
  and gripper actions from arrays (troupe.envs builds its PettingZoo environment on these).

The compiled part is the module ``troupe_engine`` (client/python/engine), built with the
rest of troupe into build/python; docs/PYTHON.md, "In process", says how to reach it.
"""
from typing import Callable, Dict, List, Optional, Sequence, Tuple, Union

try:
    import troupe_engine as _engine
except ImportError as e:  # pragma: no cover - depends on the installation
    raise ImportError("troupe.engine needs troupe_engine, troupe's compiled in-process library: build troupe "
                      "(tools/troupe build puts build/python on .venv's path) or add its build/python folder to "
                      f"PYTHONPATH ({e})") from e

from troupe_lcm import robot_data_t

from .devices import Attachment, Command, GripperAction, Home, Readings

TrialSpec = _engine.TrialSpec
World = _engine.World
step_batch = _engine.step_batch


def load_world(path: str, robots: int = 0, time_limit_s: float = 0.0, settings: Optional[Dict[str, float]] = None,
               events: Optional[str] = None, layout: Optional[int] = None) -> World:
    """A world file (YAML or a Stage .world) as a trial of an experiment runs it.

    robots: N robots on the start line (0: the world's own); time_limit_s: 0 keeps the world's;
    settings: world or controller keys of a reading ({"laser.noise_sd_m": 0.01}); events: the YAML
    list of ``events:`` (docs/WORLDS.md); layout: a pucks.shuffle_seed for a grid world.
    Raises ValueError naming what is wrong with any of them.
    """
    return _engine.load_world(str(path), int(robots), float(time_limit_s), sorted((settings or {}).items()), events or "",
                              -1 if layout is None else int(layout))


def experiment_trials(path: str) -> List[TrialSpec]:
    """Every trial of an experiment file (tools/experiments/*.yaml), in troupe-run's order, with its seed."""
    return _engine.experiment_trials(str(path))


def load_world_of(spec: TrialSpec) -> World:
    """The world of one trial of an experiment, as troupe-run runs it."""
    return _engine.load_world_of(spec)


RobotRef = Union[int, str]


class Trial:
    """One trial in this process.

    world: a path or a World; seed: the trial's seed (troupe-run's --seed); algorithm: the C++
    controllers ("standard", "timer", "probabilistic", ...) for every robot not driven from Python,
    or "" for none; params: a controller parameter file; threads: sensing threads (0: the machine's).
    """

    def __init__(self, world: Union[str, World], seed: int = 1, algorithm: str = "", params: Optional[str] = None,
                 threads: int = 1, _spec: Optional[TrialSpec] = None):
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, not {seed!r}")
        self.world = world if isinstance(world, World) else load_world(world)
        self.seed = seed
        self.native = (_engine.Trial(self.world, seed, algorithm, params or "", int(threads)) if _spec is None
                       else _engine.Trial.of_spec(_spec, self.world, int(threads)))
        self.robot_names: List[str] = list(self.native.robot_names)
        self._steppers: List[Tuple[int, Callable[[Readings], Command]]] = []
        self._on_attach: List[Tuple[int, Callable[[Attachment], None]]] = []
        self._started = False

    @classmethod
    def of(cls, spec: TrialSpec, threads: int = 1) -> "Trial":
        """A trial of an experiment file (experiment_trials()): its world, seed, algorithm, parameters and reading."""
        return cls(load_world_of(spec), seed=spec.seed, algorithm=spec.algorithm, threads=threads, _spec=spec)

    # -- robots -------------------------------------------------------------------------------
    def index(self, robot: RobotRef) -> int:
        """A robot's index from its name or index; KeyError/IndexError when there is none."""
        if isinstance(robot, str):
            return self.native.robot_index(robot)
        if isinstance(robot, bool) or not isinstance(robot, int):
            raise TypeError(f"a robot is a name or an index, not {robot!r}")
        if not 0 <= robot < self.native.robot_count:
            raise IndexError(f"no robot {robot} (the trial has {self.native.robot_count})")
        return robot

    def drive(self, robot: RobotRef):
        """Drive this robot from Python (before the first step): its C++ controller, if any, is not used."""
        self.native.drive(self.index(robot))

    def attach(self, robot: RobotRef, step: Callable[[Readings], Command],
               on_attach: Optional[Callable[[Attachment], None]] = None):
        """Drive a robot by a step function, as Robot.run does over LCM: step(readings) -> Command, once a step."""
        i = self.index(robot)
        if self._started:
            raise RuntimeError("robots are attached before the first step")
        self.native.drive(i)
        self._steppers.append((i, step))
        if on_attach is not None:
            self._on_attach.append((i, on_attach))

    def attachment(self, robot: RobotRef) -> Attachment:
        """What a robot process is told when it attaches: the home region, lock-step, the step length."""
        x0, x1, y0, y1 = self.world.home
        return Attachment(0, self.native.step_index, True, self.world.time_step_s, Home(x0, x1, y0, y1))

    def readings(self, robot: RobotRef) -> Readings:
        """The robot's readings at the current step, as troupe.Robot hands them to a step function."""
        return Readings.from_wire(robot_data_t.decode(self.native.readings_bytes(self.index(robot))))

    def set_command(self, robot: RobotRef, command: Command) -> bool:
        """A driven robot's command (held until the next; its gripper action acts once). True when clamped."""
        if not isinstance(command, Command):
            raise TypeError(f"a command is a troupe.Command, not {type(command).__name__}")
        return self.native.set_command(self.index(robot), float(command.vx), float(command.va), int(GripperAction(command.gripper)),
                                       str(command.behaviour))

    def add_hook(self, pre_step: Optional[Callable[[int], None]] = None,
                 post_step: Optional[Callable[[int, dict], None]] = None):
        """Python functions around every step (before the first): pre_step(step) before the step's readings are
        handed out; post_step(step, events) after it, with its deposits, grasps, detaches and world events."""
        self.native.add_hook(pre_step, post_step)

    # -- time ---------------------------------------------------------------------------------
    def _start(self):
        if not self._started:
            self._started = True
            self._restarts = {i: self.native.restarts(i) for i, _ in self._steppers}
            for i, on_attach in self._on_attach:
                on_attach(self.attachment(i))

    def step(self, steps: int = 1) -> int:
        """Steps the trial (fewer steps when it ends): the attached robots' step functions decide each step.
        Returns the number of steps taken. As over LCM, a robot whose process a world event kills is not asked
        until it recovers, and then starts afresh: its on_attach is called again (a new process attaching)."""
        self._start()
        if not self._steppers:
            return self.native.step(int(steps))
        taken = 0
        native = self.native
        for _ in range(int(steps)):
            if native.finished:
                break
            for i, step in self._steppers:
                if not native.running(i):
                    continue
                if native.restarts(i) != self._restarts[i]:
                    self._restarts[i] = native.restarts(i)
                    for j, on_attach in self._on_attach:
                        if j == i:
                            on_attach(self.attachment(i))
                command = step(Readings.from_wire(robot_data_t.decode(native.readings_bytes(i))))
                self.set_command(i, command if command is not None else Command())
            taken += native.step(1)
        return taken

    def run(self, max_steps: Optional[int] = None) -> str:
        """Steps until the trial ends (or max_steps in all); its status: "done", "truncated", "running", ..."""
        self._start()
        while not self.native.finished and (max_steps is None or self.native.step_index < max_steps):
            left = 2000 if max_steps is None else min(2000, max_steps - self.native.step_index)
            self.step(left)
        return self.native.status

    def end(self):
        """Ends the trial now (as a supervisor's END_TRIAL would)."""
        self.native.end()

    # -- what happened ------------------------------------------------------------------------
    step_index = property(lambda self: self.native.step_index)
    sim_time_s = property(lambda self: self.native.sim_time_s)
    finished = property(lambda self: self.native.finished)
    end_reason = property(lambda self: self.native.end_reason)
    status = property(lambda self: self.native.status)
    util = property(lambda self: self.native.util)
    util_final = property(lambda self: self.native.util_final)
    pucks_home = property(lambda self: self.native.pucks_home)
    deposits = property(lambda self: self.native.deposits)
    state_hash = property(lambda self: self.native.state_hash)

    @property
    def state_hash_hex(self) -> str:
        """The state hash as results.json writes it (16 hex digits)."""
        return f"{self.native.state_hash:016x}"

    def results(self) -> dict:
        """The trial's results.json document (docs/PROTOCOL.md) as a dict."""
        import json
        return json.loads(self.native.results_json())

    def picture(self, trail_frames: int = 50) -> "Picture":
        """The trial drawn as troupe-view render draws it: picture.rgb(width_px) is the frame now, (H, W, 3) uint8."""
        return Picture(self.native.picture(int(trail_frames)))

    def behaviour(self, robot: RobotRef) -> str:
        return self.native.behaviour(self.index(robot))

    def robot_pose(self, robot: RobotRef) -> Tuple[float, float, float]:
        """(x m, y m, heading rad), world frame."""
        return self.native.robot_pose(self.index(robot))


class Picture:
    """Frames of one trial (docs/VIEWER.md gives the world-to-pixel transform); robots' trails reach back over
    the frames asked for. Make a new one for a new trial."""

    def __init__(self, native):
        self._native = native

    def rgb(self, width_px: int = 400):
        import numpy as np
        data, height, width = self._native.rgb(int(width_px))
        return np.frombuffer(data, np.uint8).reshape(height, width, 3)


def run_batch(trials: Sequence[Trial], steps: int = 1, threads: int = 0) -> None:
    """Steps every trial of the list `steps` steps on a pool of threads (0: the machine's cores). Trials driven by
    step functions or with hooks are stepped alone; driven robots keep the commands last set."""
    for t in trials:
        if t._steppers:
            raise ValueError("a trial whose robots are attached step functions is stepped with its own step()")
        t._start()
    step_batch([t.native for t in trials], int(steps), int(threads))
