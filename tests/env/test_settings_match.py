"""The MuJoCo-free settings module names what the MuJoCo side knows."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from socialmdp import settings  # noqa: E402
from socialmdp.physical import bridge  # noqa: E402
from socialmdp.stimuli import render  # noqa: E402


def test_render_presets_and_bridge_constants_match():
    assert set(settings.RENDER_PRESETS) == set(render.PRESETS)
    assert settings.INFEASIBLE_POLICIES == bridge.INFEASIBLE_POLICIES
    assert settings.DEFAULT_HOLD_TIME == bridge.DEFAULT_HOLD_TIME
