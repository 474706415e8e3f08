"""The arm controller on the tabletop: IK reaches every cell, pushes in each direction, outcomes, limits."""

import mujoco
import numpy as np
import pytest

from controllers import ArmController, GoTo, Hold, Push, Status, make_controller, run_tasks
from controllers.arm import ARM_JOINTS, PUSHER, segment_distance
from controllers.ik import ArmChain, DifferentialIK, dls_step, rotation_error, tool_down_frame
from socialmdp.physical.scene import discretise
from socialmdp.physical.tabletop import TABLE_HEIGHT, build_tabletop
from socialmdp.world.layout import AGENTS, builtin_layout, parse_layout

DIRECTIONS = {"up": (-1, 0), "down": (1, 0), "left": (0, -1), "right": (0, 1)}
OBJECT_SYMBOLS = {"axe": "A", "log": "L", "bucket": "B"}


def _arm_geoms(model: mujoco.MjModel, agent: str) -> set[int]:
    root = model.body(f"{agent}/base").id
    return {g for g in range(model.ngeom) if model.body_rootid[model.geom_bodyid[g]] == root}


class Monitor:
    """Records, at every control update, joint-limit violations, contacts between the two arms, and contacts
    of an arm geom other than a paddle with a free object (only the paddle is meant to push)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.ids = np.array([model.joint(f"{a}/{j}").qposadr[0] for a in AGENTS for j in ARM_JOINTS])
        self.lo = model.jnt_range[[model.joint(f"{a}/{j}").id for a in AGENTS for j in ARM_JOINTS], 0]
        self.hi = model.jnt_range[[model.joint(f"{a}/{j}").id for a in AGENTS for j in ARM_JOINTS], 1]
        self.yellow, self.red = _arm_geoms(model, "yellow"), _arm_geoms(model, "red")
        paddles = {model.geom(f"{a}/paddle").id for a in AGENTS}
        self.links = (self.yellow | self.red) - paddles
        self.objects = {g for g in range(model.ngeom) if model.body_rootid[model.geom_bodyid[g]] != 0
                        and model.body_weldid[model.body_rootid[model.geom_bodyid[g]]] != 0}
        self.limit_violations = 0
        self.arm_arm_contacts = 0
        self.link_object_contacts = 0

    def __call__(self, data: mujoco.MjData) -> None:
        q = data.qpos[self.ids]
        self.limit_violations += int(np.sum((q < self.lo - 1e-6) | (q > self.hi + 1e-6)))
        pairs = {(int(c.geom1), int(c.geom2)) for c in data.contact[:data.ncon]}
        self.arm_arm_contacts += sum((a in self.yellow and b in self.red)
                                     or (a in self.red and b in self.yellow) for a, b in pairs)
        self.link_object_contacts += sum((a in self.links and b in self.objects)
                                         or (b in self.links and a in self.objects) for a, b in pairs)


def _run(model, data, tasks, monitor=None):
    """Runs one task per arm, ``{agent: task}``, the others holding; returns the controllers' statuses."""
    ctrls = _run.ctrls
    for agent, ctrl in zip(AGENTS, ctrls, strict=True):
        ctrl.set_goal(tasks.get(agent, Hold(0.2)))
    return run_tasks(model, data, ctrls, on_update=monitor)


def _layout(symbol: str, d_row: int, d_col: int):
    """A 5x5 world: the object in the middle, yellow in the cell behind it for a move (d_row, d_col)."""
    grid = [["."] * 5 for _ in range(5)]
    grid[2][2] = symbol
    grid[2 - d_row][2 - d_col] = "Y"
    free = [(r, c) for r, c in ((0, 4), (4, 0), (0, 0), (4, 4)) if grid[r][c] == "."]
    (rr, rc), (tr, tc), (cr, cc) = free[:3]
    grid[rr][rc], grid[tr][tc], grid[cr][cc] = "R", "T", "C"
    return parse_layout("\n".join("".join(row) for row in grid), name=f"push_{symbol}_{d_row}_{d_col}")


@pytest.mark.parametrize("direction", sorted(DIRECTIONS))
@pytest.mark.parametrize("obj", sorted(OBJECT_SYMBOLS))
def test_a_push_delivers_the_object_one_cell_and_the_paddle_takes_its_cell(direction, obj):
    d_row, d_col = DIRECTIONS[direction]
    layout = _layout(OBJECT_SYMBOLS[obj], d_row, d_col)
    scene = build_tabletop(layout)
    model, data = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(model, data)
    _run.ctrls = [make_controller("arm", f"{a}/") for a in AGENTS]
    monitor = Monitor(model)
    middle = layout.cell(2, 2)
    target = layout.cell(2 + d_row, 2 + d_col)
    axis = (float(d_col), float(-d_row))
    push = Push(f"{obj}/base", *scene.cell_centers[target], axis, release=tuple(scene.cell_centers[middle]))
    res = _run(model, data, {"yellow": push}, monitor)
    assert res.statuses[0] is Status.DONE, _run.ctrls[0].failure_reason
    disc = discretise(scene, data)
    assert disc.cells[0] == middle and disc.cells[2] == target and disc.trusted
    obj_xy = data.body(f"{obj}/base").xpos[:2]
    assert np.linalg.norm(obj_xy - scene.cell_centers[target]) < 0.01
    yaw_turn = 2 * np.arccos(min(1.0, abs(data.body(f"{obj}/base").xquat[0])))
    assert yaw_turn < 0.2  # the paddle keeps the object square
    assert monitor.limit_violations == 0 and monitor.arm_arm_contacts == 0
    assert monitor.link_object_contacts == 0  # the paddle's face is taller than the tallest object
    assert all(w.number == 0 for w in data.warning)


@pytest.fixture(scope="module")
def default_table():
    return build_tabletop(builtin_layout("default"))


@pytest.mark.parametrize("agent", AGENTS)
def test_ik_reaches_every_cell_centre_of_the_table_within_the_joint_limits(default_table, agent):
    scene = default_table
    model, data = scene.model, mujoco.MjData(scene.model)
    chain = ArmChain.bind(model, [f"{agent}/{j}" for j in ARM_JOINTS], f"{agent}/{PUSHER}")
    gains = make_controller("arm", f"{agent}/").gains
    ik = DifferentialIK(model, chain, damping=gains.damping, rotation_weight=gains.rotation_weight,
                        limit_margin=gains.limit_margin)
    home = data.qpos[chain.qpos_ids].copy()
    misses = []
    for cell, (x, y) in enumerate(scene.cell_centers):
        for face in ((1.0, 0.0), (0.0, 1.0)):
            target = np.array([x, y, TABLE_HEIGHT + gains.work_height])
            q, ok = ik.solve(home, target, tool_down_frame(face))
            pos, rot = ik.forward(q)
            inside = np.all(q >= chain.lower) and np.all(q <= chain.upper)
            if not (ok and inside and np.linalg.norm(pos - target) < 1e-3):
                misses.append((cell, face))
    assert misses == []


def test_dls_step_solves_a_well_posed_system_and_rotation_error_is_the_axis_times_sine():
    jac = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    np.testing.assert_allclose(dls_step(jac, np.array([0.1, 0.2]), 1e-6), [0.1, 0.1, 0.0], atol=1e-9)
    angle = 0.3
    c, s = np.cos(angle), np.sin(angle)
    turned = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(rotation_error(np.eye(3), turned), [0.0, 0.0, np.sin(angle)], atol=1e-12)


@pytest.fixture
def small_table():
    scene = build_tabletop(builtin_layout("small5"))
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    _run.ctrls = [make_controller("arm", f"{a}/") for a in AGENTS]
    return scene, data


def test_goto_ends_done_at_the_cell_at_working_height_and_hold_keeps_the_pose(small_table):
    scene, data = small_table
    target = scene.cell_centers[scene.layout.agent_cells[0] + 1]
    res = _run(scene.model, data, {"yellow": GoTo(*target)})
    assert res.statuses == (Status.DONE, Status.DONE)
    paddle = data.site("yellow/pusher").xpos.copy()
    assert np.linalg.norm(paddle[:2] - target) < 0.004
    assert paddle[2] == pytest.approx(TABLE_HEIGHT + 0.021, abs=2e-3)
    assert _run.ctrls[0].waypoint_errors and max(_run.ctrls[0].waypoint_errors) < 0.02
    assert _run.ctrls[0].waypoint_task_done == [True] * len(_run.ctrls[0].waypoint_errors)
    _run(scene.model, data, {"yellow": Hold(1.0), "red": Hold(1.0)})
    assert np.linalg.norm(data.site("yellow/pusher").xpos - paddle) < 1e-3


def test_an_unreachable_goto_fails_as_blocked_then_the_arm_backs_to_where_it_started(small_table):
    scene, data = small_table
    start = data.site("yellow/pusher").xpos.copy()
    res = _run(scene.model, data, {"yellow": GoTo(0.75, 0.0, timeout=15.0)})  # 1.09 m from the base
    assert res.statuses[0] is Status.FAILED and "blocked" in _run.ctrls[0].failure_reason
    assert not any(_run.ctrls[0].waypoint_task_done)
    yellow = _run.ctrls[0]
    for _ in range(100):  # a failed controller keeps outputting its safe command: the retreat, then a hold
        data.ctrl[yellow.actuator_ids(scene.model)] = yellow.compute(scene.model, data)
        mujoco.mj_step(scene.model, data, nstep=10)
    assert np.linalg.norm(data.site("yellow/pusher").xpos - start) < 0.003


def test_a_short_budget_fails_as_spent(small_table):
    scene, data = small_table
    res = _run(scene.model, data, {"yellow": GoTo(*scene.cell_centers[0], timeout=0.3)})
    assert res.statuses[0] is Status.FAILED and "time budget" in _run.ctrls[0].failure_reason


def _move_both(scene, moves, **gains):
    """Both arms from the scene's start, one task each per ``((yellow row, col), (red row, col))`` move: a
    GoTo to the cell, or a one-second Hold for None; every move must end done with both paddles in their
    cells. Returns the contact/limit monitor."""
    model, data = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(model, data)
    _run.ctrls = [make_controller("arm", f"{a}/", **gains) for a in AGENTS]
    monitor = Monitor(model)
    layout = scene.layout
    cells = list(layout.agent_cells)
    for move in moves:
        tasks = {}
        for k, (agent, cell) in enumerate(zip(AGENTS, move, strict=True)):
            if cell is not None:
                cells[k] = layout.cell(*cell)
            tasks[agent] = Hold(1.0) if cell is None else GoTo(*scene.cell_centers[cells[k]])
        res = _run(model, data, tasks, monitor)
        assert res.statuses == (Status.DONE, Status.DONE), [c.failure_reason for c in _run.ctrls]
        assert list(discretise(scene, data).cells[:2]) == cells
    return monitor


def test_arms_side_by_side_in_the_middle_never_touch_and_keep_within_their_limits(default_table):
    monitor = _move_both(default_table, [((row, 4), (row, 5)) for row in (2, 5, 7)])
    assert monitor.arm_arm_contacts == 0 and monitor.limit_violations == 0


PASSING = (((4, 2), (4, 7)), ((4, 3), (4, 6)), ((4, 4), (3, 6)), ((4, 5), (3, 5)), ((4, 6), (3, 4)),
           ((4, 6), (4, 4)), ((4, 6), (4, 3)))
"""(yellow, red) cells, one step each, of two arms facing each other passing on the default table's free
rows 3 and 4: they meet in the same row, pass diagonally and end in the same row in swapped order (the pose
in which two arms in one vertical plane would have to cross)."""


def test_two_arms_facing_each_other_swap_sides_without_touching(default_table):
    # first from the start cells (3, 1), (5, 8) into row 4, then the passing moves
    monitor = _move_both(default_table, (((4, 1), (4, 8)), *PASSING))
    assert monitor.arm_arm_contacts == 0 and monitor.limit_violations == 0


LEAVING = ((((4, 6), (4, 4)), ((3, 6), (4, 4))), (((4, 6), (4, 4)), ((4, 6), (5, 4))),
           (((4, 6), (5, 3)),))
"""After `PASSING` (the arms swapped in row 4), yellow or red leaves the row toward the side where the other
arm's plane stands, the other holding: the planes must change sides while the arms overlap."""


@pytest.mark.parametrize("leave", LEAVING)
def test_leaving_a_swapped_row_lifts_over_the_other_arm_without_touching(default_table, leave):
    moves = (((4, 1), (4, 8)), *PASSING, *leave)
    monitor = _move_both(default_table, moves)
    assert monitor.arm_arm_contacts == 0 and monitor.limit_violations == 0
    with pytest.raises(AssertionError):   # at table height (no lift-over, no detour) the arms touch or block
        flat = _move_both(default_table, moves, lift_height=0.0, detour_clearance=0.0)
        assert flat.arm_arm_contacts == 0


RESTING_CROSSED = (((2, 2), (4, 1)), ((1, 2), (3, 1)), (None, (2, 1)), (None, (2, 0)), (None, (1, 0)),
                   (None, None), (None, None))
"""Yellow goes up column 2 to row 1 and rests; red comes up column 1 and left into row 1, column 0, its
forearm across yellow's; then both rest (scenarios 43 and 45 at steps 18 and 19)."""


def test_two_resting_arms_crossed_over_each_other_do_not_roll_into_each_other():
    # While both rest, each keeps rolling its wrist by the side rule (`_plane_offset`) as the other's paddle
    # settles: without the separation guard those rolls press the forearms together (40-60 control updates
    # in each of the two rests); with it no reference step goes within `separation` of the other arm.
    rows = [["."] * 10 for _ in range(10)]
    for (r, c), symbol in {(3, 2): "Y", (5, 1): "R", (8, 4): "A", (1, 8): "L", (8, 7): "B", (1, 1): "T",
                           (7, 8): "C"}.items():
        rows[r][c] = symbol
    # the arms mounted west and east as when this was measured (`facing_sides` would mount them the other
    # way round for a yellow starting east of red, and they would not cross)
    scene = build_tabletop(parse_layout("\n".join("".join(row) for row in rows), name="resting_crossed"),
                           sides="west_east")
    guarded = _move_both(scene, RESTING_CROSSED)
    assert guarded.arm_arm_contacts == 0 and guarded.limit_violations == 0
    assert _move_both(scene, RESTING_CROSSED, separation=0.0).arm_arm_contacts > 0


def _through_the_resting_arm(**gains):
    """Red's paddle rests in cell (4, 4); yellow's goes from (2, 4) to (6, 4), two cells past it, its straight
    path through red's paddle and tool. Returns yellow's controller and the contact monitor."""
    rows = [["."] * 10 for _ in range(10)]
    for (r, c), symbol in {(2, 4): "Y", (4, 4): "R", (8, 1): "A", (1, 8): "L", (8, 7): "B", (1, 1): "T",
                           (7, 8): "C"}.items():
        rows[r][c] = symbol
    scene = build_tabletop(parse_layout("\n".join("".join(row) for row in rows), name="through_resting"))
    model, data = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(model, data)
    _run.ctrls = [make_controller("arm", f"{a}/", **gains) for a in AGENTS]
    monitor = Monitor(model)
    _run(model, data, {"yellow": Hold(0.5), "red": Hold(0.5)}, monitor)
    across = GoTo(*scene.cell_centers[scene.layout.cell(6, 4)])
    _run(model, data, {"yellow": across, "red": Hold(12.0)}, monitor)
    return _run.ctrls[0], monitor


def test_a_move_through_the_resting_arm_takes_a_detour_and_arrives_without_touching():
    # The separation guard holds yellow in front of red's paddle; past its patience yellow plans a detour
    # (`controllers.detour`) and follows it. Without detours the task fails (blocked by the other arm), and
    # without the guard the arms touch.
    yellow, monitor = _through_the_resting_arm()
    assert yellow.status is Status.DONE, yellow.failure_reason
    assert yellow.detours >= 1 and monitor.arm_arm_contacts == 0 and monitor.limit_violations == 0
    assert monitor.link_object_contacts == 0
    stuck, monitor = _through_the_resting_arm(detour_clearance=0.0)
    assert stuck.status is Status.FAILED and "no detour" in stuck.failure_reason
    assert monitor.arm_arm_contacts == 0
    assert _through_the_resting_arm(separation=0.0)[1].arm_arm_contacts > 0


def test_segment_distance_is_zero_for_crossing_segments_else_the_nearest_end_point():
    a0, a1 = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    b0 = np.array([[0.5, -1.0], [2.0, 1.0], [0.5, 0.2], [-0.3, 0.4]])
    b1 = np.array([[0.5, 1.0], [3.0, 1.0], [0.5, 1.0], [-0.3, -0.4]])
    np.testing.assert_allclose(segment_distance(a0, a1, b0, b1), [0.0, np.sqrt(2.0), 0.2, 0.3])


def test_arm_kind_is_built_by_the_factory_and_rejects_unknown_gains():
    assert isinstance(make_controller("arm", "yellow/"), ArmController)
    with pytest.raises(ValueError, match="no_such_gain"):
        make_controller("arm", "yellow/", no_such_gain=1.0)
    with pytest.raises(ValueError, match="max_speed"):
        make_controller("arm", "yellow/", max_speed=0.0)
    with pytest.raises(TypeError):
        make_controller("arm", "yellow/").set_goal("push")


@pytest.mark.parametrize("obj", sorted(OBJECT_SYMBOLS))
def test_a_push_far_from_the_other_arm_keeps_the_paddle_level_and_the_object_square(obj):
    # Red's paddle is nearer yellow's base along yellow's reach line than yellow's own, but in the far row:
    # the two arms are far apart seen from above, so yellow's wrist must not roll (a rolled paddle's bottom
    # edge slants and meets a low object at one corner, turning it off the paddle: scenario 18's failures).
    rows = [["."] * 10 for _ in range(10)]
    for (r, c), symbol in {(6, 3): "Y", (6, 4): OBJECT_SYMBOLS[obj], (0, 2): "R", (9, 9): "T",
                           (9, 0): "C"}.items():
        rows[r][c] = symbol
    layout = parse_layout("\n".join("".join(row) for row in rows), name="far_apart")
    scene = build_tabletop(layout)
    model, data = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(model, data)
    _run.ctrls = [make_controller("arm", f"{a}/") for a in AGENTS]
    edge_slope = []   # z of the paddle's width axis: the slant of its bottom edge
    target = scene.cell_centers[layout.cell(6, 5)]
    push = Push(f"{obj}/base", *target, (1.0, 0.0), release=tuple(scene.cell_centers[layout.cell(6, 4)]))
    res = _run(model, data, {"yellow": push},
               lambda d: edge_slope.append(abs(d.site("yellow/pusher").xmat.reshape(3, 3)[2, 1])))
    assert res.statuses[0] is Status.DONE, _run.ctrls[0].failure_reason
    assert max(edge_slope) < 0.02
    assert np.linalg.norm(data.body(f"{obj}/base").xpos[:2] - target) < 0.002


def test_a_paddle_that_cannot_turn_its_face_to_the_push_pushes_with_its_other_face():
    # Scenario 61 of the paper's world, step 13: the east arm's paddle stands east of the axe facing north,
    # its wrist's tool_rotate near 172 degrees. Turning +90 degrees to face the push (west) would pass the
    # joint's 180-degree limit: it stopped at 178, came down side-on onto the axe and pinned it. The paddle
    # is symmetric, so it turns -90 degrees and pushes with its other face.
    from socialmdp.scenarios import paper_scenario

    layout = paper_scenario(61).layout
    scene = build_tabletop(layout)
    model, data = scene.model, mujoco.MjData(scene.model)
    joints = [model.joint(f"yellow/{j}") for j in ARM_JOINTS]
    g = make_controller("arm", "yellow/").gains
    ik = DifferentialIK(model, ArmChain.bind(model, [j.name for j in joints], f"yellow/{PUSHER}"),
                        damping=g.damping, rotation_weight=g.rotation_weight, limit_margin=g.limit_margin)
    start = np.array([*scene.cell_centers[layout.cell(1, 6)], TABLE_HEIGHT + g.work_height])
    traced = np.radians([-72.2, 9.4, -22.3, 12.8, 0.0, 172.4])       # as traced at the step's start
    q, reached = ik.solve(traced, start, tool_down_frame([0.0, 1.0]))  # facing north exactly: a tie
    assert reached and np.degrees(q[5]) > 165
    for joint, angle in zip(joints, q, strict=True):
        data.qpos[joint.qposadr[0]] = angle
        data.ctrl[model.actuator(joint.name).id] = angle
    axe = model.joint("axe/root").qposadr[0]
    data.qpos[axe:axe + 2] = scene.cell_centers[layout.cell(1, 5)]            # the axe where it stood
    mujoco.mj_forward(model, data)
    _run.ctrls = [make_controller("arm", f"{a}/") for a in AGENTS]
    monitor = Monitor(model)
    target = scene.cell_centers[layout.cell(1, 4)]
    push = Push("axe/base", *target, (-1.0, 0.0), release=tuple(scene.cell_centers[layout.cell(1, 5)]))
    res = _run(model, data, {"yellow": push}, monitor)
    assert res.statuses[0] is Status.DONE, _run.ctrls[0].failure_reason
    assert np.linalg.norm(data.body("axe/base").xpos[:2] - target) < 0.01
    assert monitor.limit_violations == 0 and monitor.link_object_contacts == 0
    assert np.degrees(data.qpos[joints[5].qposadr[0]]) < 120                   # it turned the other way
