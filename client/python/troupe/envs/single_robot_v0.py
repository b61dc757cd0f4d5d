"""One robot of the foraging task as a Gymnasium environment (troupe in process).

The learner drives one robot (`robot`, default the world's first); the rest of the team is
driven by troupe's C++ controllers of the algorithm `others` ("standard" by default, "" to
leave them standing). Spaces, rewards and episode ends are those of troupe.envs.foraging_v0
for that one agent (its docstring writes them down); every other keyword goes to it.
"""
from typing import Optional

import gymnasium

from . import foraging_v0
from .. import engine


def env(**kwargs) -> "SingleRobotEnv":
    return SingleRobotEnv(**kwargs)


class SingleRobotEnv(gymnasium.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, world=None, robot: Optional[str] = None, others: str = "standard", render_mode: Optional[str] = None,
                 **kwargs):
        if not isinstance(world, engine.World):
            world = engine.load_world(world or foraging_v0.DEFAULT_WORLD, robots=kwargs.pop("robots", 0))
        self.robot = robot or world.robot_names[0]
        self._env = foraging_v0.ForagingEnv(world=world, learners=[self.robot], others=others, render_mode=render_mode, **kwargs)
        self.render_mode = render_mode
        self.observation_space = self._env.observation_space(self.robot)
        self.action_space = self._env.action_space(self.robot)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        obs, infos = self._env.reset(seed=seed, options=options)
        return obs[self.robot], infos[self.robot]

    def step(self, action):
        obs, rewards, terminations, truncations, infos = self._env.step({self.robot: action})
        r = self.robot
        return obs[r], rewards[r], terminations[r], truncations[r], infos[r]

    def render(self):
        return self._env.render()

    def close(self):
        self._env.close()
