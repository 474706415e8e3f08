"""The World interface: `GridWorld` and `MujocoWorld` as PettingZoo ParallelEnvs, one episode loop, recorders.

Names are loaded on first use, so that ``from socialmdp.env import GridWorld`` does not import MuJoCo
(only `MujocoWorld` does):

- `GridWorld` and `run_discrete` (``socialmdp.env.grid_world``), `MujocoWorld`
  (``socialmdp.env.mujoco_world``), both `SocialWorld`s (``socialmdp.env.world``);
- `run_episode`, `Policy`, `SocialPolicy`, `Situation`, `Recorder` (``socialmdp.env.episode``);
- `TrajectoryRecorder`, `PhysicalReportRecorder` (``socialmdp.env.recorders``);
- `RobotKind`, `register_robot_kind` (``socialmdp.env.robots``).
"""

from importlib import import_module

_WHERE = {
    "GridWorld": "grid_world", "run_discrete": "grid_world", "MujocoWorld": "mujoco_world",
    "SocialWorld": "world",
    "run_episode": "episode", "Policy": "episode", "SocialPolicy": "episode", "Situation": "episode",
    "Recorder": "episode", "Decision": "episode",
    "TrajectoryRecorder": "recorders", "PhysicalReportRecorder": "recorders",
    "RobotKind": "robots", "register_robot_kind": "robots",
}
__all__ = sorted(_WHERE)


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module 'socialmdp.env' has no attribute {name!r}")
    return getattr(import_module(f"socialmdp.env.{_WHERE[name]}"), name)
