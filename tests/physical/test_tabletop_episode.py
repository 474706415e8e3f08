"""Arm episodes end to end (MujocoWorld with robot kind "arm", the CLI); nothing above the bridge changes."""

import ast
from pathlib import Path

import mujoco
import numpy as np
import pytest

from socialmdp.cli import main
from socialmdp.env.mujoco_world import run_physical
from socialmdp.env.robots import ROBOT_KINDS
from socialmdp.physical.bridge import tasks_for_step
from socialmdp.physical.scene import build_scene
from socialmdp.physical.tabletop import ARM_REACH, arm_base_pose, build_tabletop, fitting_cell_size
from socialmdp.scenarios import paper_scenario
from socialmdp.settings import PhysicsSettings, RobotSpec, Settings
from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import builtin_layout

REPO = Path(__file__).resolve().parents[2]
ABOVE_THE_BRIDGE = ("socialmdp/planning", "socialmdp/rewards.py", "socialmdp/scenarios",
                    "socialmdp/inference", "socialmdp/world", "socialmdp/simulate.py",
                    "socialmdp/trajectory.py")
"""The planner, rewards, scenarios, observers and the grid world: what the arm must leave untouched."""
ARM_MODULES = ("controllers", "mujoco", "socialmdp.physical", "socialmdp.env.robots",
               "socialmdp.env.mujoco_world")


def _arm_settings(steps: int) -> Settings:
    return Settings(physics=PhysicsSettings(robot=RobotSpec("arm"), frames=False, compare_discrete=False),
                    steps=steps)


def test_an_arm_episode_of_a_few_steps_runs_through_mujoco_world_like_the_wheeled_one():
    # On the 10x10 default layout, whose cells are the tabletop's 0.07 m (the paper's 11 x 11 lattice gets
    # 0.0632 m cells, test_the_paper_world_gets_cells_the_arms_reach_and_0_07_m_is_refused_beyond_it).
    traj = run_physical(paper_scenario(1, builtin_layout("default")), _arm_settings(3))
    assert traj.physical["controller"] == "arm" and traj.physical["cell_size"] == pytest.approx(0.07)
    totals = traj.physical_report["totals"]
    assert totals["steps"] == 3 and totals["observed_steps"] == 3
    assert totals["matching_steps"] == 3 and totals["time_limit_steps"] == 0
    # The first steps of scenario 1: every task done, cells as planned.
    for rec in traj.steps:
        outcomes = {task.outcome for task in rec.physical.tasks}
        assert outcomes == {"done"}
    assert traj.final_cells == tuple(traj.steps[-1].physical.observed)


def test_the_paper_world_gets_cells_the_arms_reach_and_0_07_m_is_refused_beyond_it():
    layout = paper_scenario(1).layout
    scene = build_tabletop(layout)                     # 0.07 m would put the far corners 0.966 m away
    assert scene.cell_size == fitting_cell_size(layout) == 0.0632
    bases = [np.array(arm_base_pose(layout, 0.0632, a)[:2]) for a in ("yellow", "red")]
    far = max(np.linalg.norm(scene.cell_centers - base, axis=1).max() for base in bases)
    assert ARM_REACH - 0.001 < far <= ARM_REACH          # the largest cell that still fits, to 0.1 mm
    assert build_tabletop(builtin_layout("default")).cell_size == 0.07   # the 10 x 10 layouts keep 0.07
    with pytest.raises(ValueError, match=r"11x11 grid of layout 'S1' puts cells 0\.966 m from the yellow"):
        build_tabletop(layout, 0.07)


def test_run_and_a_scenario_file_take_robot_arm_on_the_command_line(tmp_path, capsys):
    scenario = tmp_path / "small.toml"
    scenario.write_text('layout = "small5"\nsteps = 2\n[yellow]\ngoal = "axe->tree"\n'
                        '[red]\ngoal = "axe->tree"\n')
    argv = ["run", "--file", str(scenario), "--physical", "--robot", "arm", "--no-compare-discrete"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "physical run: 2 steps" in out
    assert main(["run", "--scenario", "1", "--physical", "--robot", "crane", "--steps", "1"]) == 2
    assert "robot kind 'crane' is not one of arm, diffdrive" in capsys.readouterr().err


def test_both_robot_kinds_share_the_bridge_and_get_the_same_tasks_scaled_by_the_cell():
    arm, wheels = ROBOT_KINDS["arm"], ROBOT_KINDS["diffdrive"]
    assert arm.tasks_for_step is wheels.tasks_for_step and arm.controller == "arm"
    layout = builtin_layout("default")
    table, arena = build_tabletop(layout), build_scene(layout)
    ratio = table.cell_size / arena.cell_size
    cells = layout.initial_cells()
    rng = np.random.default_rng(0)
    for _ in range(20):
        actions = tuple(int(a) for a in rng.integers(0, len(ACTIONS), size=2))
        pairs = zip(tasks_for_step(table, cells, actions), tasks_for_step(arena, cells, actions), strict=True)
        for a, b in pairs:
            assert (a.kind, a.feasible, a.target_cell, a.object_target_cell) == \
                   (b.kind, b.feasible, b.target_cell, b.object_target_cell)
            for ta, tb in zip(a.tasks, b.tasks, strict=True):
                assert type(ta) is type(tb)
                if hasattr(ta, "x"):
                    assert (ta.x, ta.y) == pytest.approx((tb.x * ratio, tb.y * ratio))


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_nothing_above_the_bridge_imports_the_arm_or_any_robot_code():
    offenders = []
    for part in ABOVE_THE_BRIDGE:
        root = REPO / part
        for path in ([root] if root.is_file() else sorted(root.rglob("*.py"))):
            for name in _imports(path):
                if any(name == m or name.startswith(m + ".") for m in ARM_MODULES):
                    offenders.append(f"{path.relative_to(REPO)} imports {name}")
    assert offenders == []


def test_the_arm_scene_is_what_the_robot_kind_builds_with_its_own_cell_size():
    scene = ROBOT_KINDS["arm"].build_scene(builtin_layout("small5"), PhysicsSettings(robot=RobotSpec("arm")))
    assert scene.cell_size == pytest.approx(0.07) and scene.bodies["red"] == "red/pusher"
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    start = scene.cell_centers[scene.layout.agent_cells[1]]
    assert np.linalg.norm(data.body("red/pusher").xpos[:2] - start) < 1e-3
