"""render_mode="rgb_array": both worlds draw their current state through the stimulus renderer."""

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from socialmdp.env import GridWorld, MujocoWorld  # noqa: E402
from socialmdp.settings import PhysicsSettings, RenderSettings, Settings  # noqa: E402
from socialmdp.world.grid import NOOP, RIGHT  # noqa: E402
from tests.env.test_worlds import scenario  # noqa: E402

pytestmark = pytest.mark.render
LOOK = Settings(render=RenderSettings(camera="top", width=160, height=128, preset="fast"),
                physics=PhysicsSettings(frames=False, step_time_limit=6.0))


@pytest.mark.parametrize("world", [GridWorld, MujocoWorld])
def test_render_shows_the_state_and_changes_when_it_does(world):
    env = world(scenario(steps=2), LOOK, render_mode="rgb_array")
    env.reset()
    before = env.render()
    assert before.shape == (128, 160, 3) and before.dtype == np.uint8 and before.std() > 10
    env.step({"yellow": RIGHT, "red": NOOP})  # yellow pushes the axe one cell
    after = env.render()
    assert np.abs(before.astype(int) - after.astype(int)).max(axis=2).mean() > 0.5
    env.close()
    assert world(scenario(), LOOK).render() is None  # no render mode, no image
