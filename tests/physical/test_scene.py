"""Scene assembly: compile-and-step smoke tests, names, cameras, the grid mapping, discretisation."""

import math

import mujoco
import numpy as np
import pytest

from socialmdp.physical.scene import ROBOT_COLOURS, build_scene, cell_center, cell_of, discretise
from socialmdp.world.layout import builtin_layout, parse_layout

WIDTH, HEIGHT = 640, 480


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number}


def test_steps_one_second_of_random_wheel_commands_without_warnings(scene):
    model = scene.model
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    low, high = model.actuator_ctrlrange.T
    assert model.nu == 4, [model.actuator(i).name for i in range(model.nu)]
    control_steps = round(0.02 / model.opt.timestep)
    n_steps = round(1.0 / model.opt.timestep)
    wheel_speed = 0.0
    for _ in range(n_steps // control_steps):
        data.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(model, data, nstep=control_steps)
        wheel_speed = max(wheel_speed, abs(data.joint("yellow/left_wheel").qvel[0]))
    assert _warnings(data) == {}
    assert data.time == pytest.approx(1.0, abs=1e-9), "the simulation was reset (diverged)"
    assert wheel_speed > 1.0, "the wheel actuators do not drive the wheels"


def test_every_element_is_named(scene):
    model = scene.model
    kinds = {
        "body": (model.nbody, model.body), "geom": (model.ngeom, model.geom),
        "joint": (model.njnt, model.joint), "actuator": (model.nu, model.actuator),
        "camera": (model.ncam, model.camera), "site": (model.nsite, model.site),
        "light": (model.nlight, model.light), "sensor": (model.nsensor, model.sensor),
        "material": (model.nmat, model.material), "texture": (model.ntex, model.texture),
    }
    unnamed = [f"{kind} {i}" for kind, (n, get) in kinds.items() for i in range(n) if not get(i).name]
    assert unnamed == []


def test_each_scene_has_the_top_and_stage_cameras(scene):
    names = {scene.model.camera(i).name for i in range(scene.model.ncam)}
    assert {"top", "stage"} <= names


def test_entities_are_reached_by_name(scene, fresh_data):
    layout = scene.layout
    assert set(scene.bodies) == set(layout.entity_names) | set(layout.landmarks)
    data = fresh_data(scene)
    for name, cell in zip(layout.landmarks, layout.landmark_cells, strict=True):
        np.testing.assert_allclose(data.body(scene.bodies[name]).xpos[:2], cell_center(scene, cell))
    for agent in ("yellow", "red"):
        assert scene.model.joint(f"{agent}/root").type == mujoco.mjtJoint.mjJNT_FREE
        np.testing.assert_allclose(scene.model.material(f"{agent}/paint").rgba, ROBOT_COLOURS[agent],
                                   atol=1e-6)


def test_discretise_reads_back_the_initial_state(scene, fresh_data):
    observed = discretise(scene, fresh_data(scene))
    assert observed.cells == scene.layout.initial_cells()
    assert observed.uncertain == ()
    assert max(observed.offsets) < 1e-9


def test_resting_scene_stays_put(scene, fresh_data):
    data = fresh_data(scene)
    start = {name: data.body(body).xpos.copy() for name, body in scene.bodies.items()}
    mujoco.mj_step(scene.model, data, nstep=round(0.5 / scene.model.opt.timestep))
    moved = {name: float(np.linalg.norm(data.body(body).xpos - start[name]))
             for name, body in scene.bodies.items()}
    assert max(moved.values()) < 0.005, moved
    assert _warnings(data) == {}


def test_a_robot_half_a_cell_off_is_reported_between_cells(scene_of, fresh_data):
    scene = scene_of("default")
    data = fresh_data(scene)
    data.joint("yellow/root").qpos[0] += 0.5 * scene.cell_size
    mujoco.mj_forward(scene.model, data)
    observed = discretise(scene, data)
    assert observed.uncertain == ("yellow",)
    assert observed.offsets[0] == pytest.approx(0.5)
    assert not observed.trusted


def test_moving_a_robot_one_cell_right_and_up_moves_its_cell(scene_of, fresh_data):
    scene = scene_of("default")
    layout = scene.layout
    start = layout.agent_cells[0]
    row, col = layout.rowcol(start)
    assert col + 1 < layout.width and row >= 1, "the test needs room right of and above yellow"
    data = fresh_data(scene)
    data.joint("yellow/root").qpos[0] += scene.cell_size  # +x is "right": column + 1
    data.joint("yellow/root").qpos[1] += scene.cell_size  # +y is "up": row - 1
    mujoco.mj_forward(scene.model, data)
    observed = discretise(scene, data)
    assert observed.cells[0] == layout.cell(row - 1, col + 1)
    assert observed.trusted


def test_an_object_within_the_tolerance_is_trusted_and_beyond_it_is_not(scene_of, fresh_data):
    scene = scene_of("default")
    name = scene.layout.objects[0]
    index = scene.layout.entity_names.index(name)
    data = fresh_data(scene)
    joint = data.joint(f"{name}/root")
    joint.qpos[1] += 0.2 * scene.cell_size
    mujoco.mj_forward(scene.model, data)
    assert discretise(scene, data).uncertain == ()
    joint.qpos[1] += 0.1 * scene.cell_size
    mujoco.mj_forward(scene.model, data)
    observed = discretise(scene, data)
    assert observed.uncertain == (name,)
    assert observed.cells[index] == scene.layout.initial_cells()[index]


def test_cell_center_and_cell_of_invert_each_other(scene):
    layout, c = scene.layout, scene.cell_size
    for cell in range(layout.n_cells):
        x, y = cell_center(scene, cell)
        assert cell_of(scene, x, y) == cell
        assert cell_of(scene, x + 0.45 * c, y - 0.45 * c) == cell
    # Row 0 is at the top (+y), column 0 at the left (-x); the grid is centred on the origin.
    x0, y0 = cell_center(scene, 0)
    x1, y1 = cell_center(scene, layout.n_cells - 1)
    assert x0 < 0 < x1 and y1 < 0 < y0
    assert x0 + x1 == pytest.approx(0) and y0 + y1 == pytest.approx(0)


def test_points_off_the_grid_and_bad_cells_raise(scene_of):
    scene = scene_of("small5")
    x, y = cell_center(scene, 0)
    with pytest.raises(ValueError, match=r"\(-1\.5"):
        cell_of(scene, x - scene.cell_size, y)
    with pytest.raises(ValueError, match="cell 25"):
        cell_center(scene, 25)


def test_top_camera_fits_the_grid_with_row_zero_at_the_top(scene_of, fresh_data, projector):
    scene = scene_of("default")
    data = fresh_data(scene)
    layout, c = scene.layout, scene.cell_size
    first, last = cell_center(scene, 0), cell_center(scene, layout.n_cells - 1)
    (u0, v0), (u1, v1) = projector(scene.model, data, "top", np.array([[*first, 0], [*last, 0]]),
                                   WIDTH, HEIGHT)
    assert u0 < WIDTH / 2 < u1 and v0 < HEIGHT / 2 < v1  # row 0 on top, column 0 on the left
    # The outer edge of the boundary wall touches the image's top and bottom (a square grid, 4:3 image).
    outer = layout.height * c / 2 + 0.1
    _, v_top = projector(scene.model, data, "top", np.array([0.0, outer, 0.2]), WIDTH, HEIGHT)[0]
    _, v_bottom = projector(scene.model, data, "top", np.array([0.0, -outer, 0.2]), WIDTH, HEIGHT)[0]
    assert v_top == pytest.approx(0, abs=1) and v_bottom == pytest.approx(HEIGHT, abs=1)


def test_stage_camera_sees_every_cell(scene, fresh_data, projector):
    data = fresh_data(scene)
    corners = np.array([[*cell_center(scene, cell), 0.0] for cell in
                        (0, scene.layout.width - 1, scene.layout.n_cells - scene.layout.width,
                         scene.layout.n_cells - 1)])
    pixels = projector(scene.model, data, "stage", corners, WIDTH, HEIGHT)
    assert np.all((pixels >= 0) & (pixels <= [WIDTH, HEIGHT])), pixels


def _is_yellow(rgb: np.ndarray) -> bool:
    r, g, b = rgb
    return r > 120 and g > 0.8 * r and b < 0.5 * g


def _is_red(rgb: np.ndarray) -> bool:  # the "red" robot is vermillion (#D55E00): red with some green
    r, g, b = rgb
    return r > 120 and g < 0.6 * r and b < 60


@pytest.mark.render
@pytest.mark.parametrize("camera", ["top", "stage"])
def test_rendered_robots_appear_where_the_layout_puts_them(scene_of, fresh_data, projector, camera):
    scene = scene_of("default")
    data = fresh_data(scene)
    with mujoco.Renderer(scene.model, HEIGHT, WIDTH) as renderer:
        renderer.update_scene(data, camera=camera)
        image = renderer.render()

    def patch(world_xyz: np.ndarray) -> np.ndarray:
        u, v = np.round(projector(scene.model, data, camera, world_xyz, WIDTH, HEIGHT)[0]).astype(int)
        assert 2 <= u < WIDTH - 2 and 2 <= v < HEIGHT - 2, (u, v)
        return image[v - 1:v + 2, u - 1:u + 2].reshape(-1, 3).mean(axis=0)

    # The painted top of the head, beside the heading arrow: 0.06 m behind the centre, 0.075 m to the left,
    # 0.28 m up (robots face +x).
    layout = scene.layout
    for agent, is_colour, is_other in (("yellow", _is_yellow, _is_red), ("red", _is_red, _is_yellow)):
        x, y = cell_center(scene, layout.agent_cells[layout.entity_names.index(agent)])
        seen = patch(np.array([x - 0.06, y + 0.075, 0.28]))
        assert is_colour(seen) and not is_other(seen), (agent, seen)
    # Empty floor cells show neither robot colour.
    occupied = set(layout.initial_cells()) | set(layout.landmark_cells)
    empty = [cell for cell in range(layout.n_cells) if cell not in occupied and not layout.walls[cell]]
    for cell in empty:
        seen = patch(np.array([*cell_center(scene, cell), 0.0]))
        assert not _is_yellow(seen) and not _is_red(seen), (cell, seen)


@pytest.mark.parametrize("cell_size", [0.0, -0.5, math.nan, math.inf])
def test_a_non_positive_cell_size_raises_naming_it(cell_size):
    with pytest.raises(ValueError, match=f"cell_size={cell_size!r}"):
        build_scene(builtin_layout("small5"), cell_size=cell_size)


def test_a_cell_too_small_for_the_robot_or_objects_raises_naming_it(scene_of):
    default = scene_of("default")
    needed = max(2 * max(default.robot_half_extents),
                 *(max(h) + max(default.robot_half_extents) for h in default.object_half_extents.values()),
                 *(2 * max(h) for h in default.object_half_extents.values()))
    assert 0.35 < needed < default.cell_size
    with pytest.raises(ValueError, match="cell_size=0.3 m"):
        build_scene(default.layout, cell_size=0.3)
    with pytest.raises(ValueError, match=f"cell_size={needed - 0.005} m"):
        build_scene(default.layout, cell_size=needed - 0.005)
    assert build_scene(default.layout, cell_size=needed + 0.005).cell_size == needed + 0.005


def test_a_larger_cell_scales_the_grid_but_not_the_objects():
    layout = parse_layout("Y...\n.A.T\nR...", name="tiny")
    scene = build_scene(layout, cell_size=0.8)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    assert cell_center(scene, 0) == pytest.approx((-1.2, 0.8))
    assert discretise(scene, data).cells == layout.initial_cells()
    assert scene.object_half_extents["axe"] == pytest.approx(
        build_scene(layout).object_half_extents["axe"])


@pytest.mark.parametrize("symbol, name", [("A", "axe"), ("L", "log"), ("B", "bucket")])
def test_a_robot_driving_straight_pushes_each_object_into_the_next_cell(symbol, name):
    layout = parse_layout(f"Y.{symbol}..T.\n.......\nR......", name=f"push_{name}")
    scene = build_scene(layout)
    model = scene.model
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    obj = data.body(f"{name}/base")
    start = obj.xpos.copy()
    data.actuator("yellow/left_wheel").ctrl = 6.0  # rad/s: about 0.3 m/s on 0.05 m wheels
    data.actuator("yellow/right_wheel").ctrl = 6.0
    highest = 0.0
    for _ in range(2000):  # at most 8 s
        mujoco.mj_step(model, data, nstep=2)
        highest = max(highest, data.body("yellow/base").xpos[2])
        if obj.xpos[0] - start[0] > scene.cell_size:
            break
    data.ctrl[:] = 0.0
    mujoco.mj_step(model, data, nstep=500)
    moved = obj.xpos - start
    assert scene.cell_size < moved[0] < 1.25 * scene.cell_size, moved
    assert abs(moved[1]) < 0.02, moved
    assert highest < 0.005, "the robot climbed the object"
    index = layout.entity_names.index(name)
    observed = discretise(scene, data)
    assert observed.cells[index] == layout.object_cells[0] + 1 and name not in observed.uncertain
    assert _warnings(data) == {}


@pytest.mark.parametrize("name, blocked", [("corridor6", "wall"), ("S35", "wall"), ("S35", "tree")])
def test_an_entity_on_a_blocked_cell_is_not_trusted(scene_of, fresh_data, name, blocked):
    scene = scene_of(name)
    layout = scene.layout
    cell = (int(np.flatnonzero(layout.wall_mask)[0]) if blocked == "wall"
            else layout.landmark_cell(blocked))
    data = fresh_data(scene)
    data.joint("red/root").qpos[:2] = cell_center(scene, cell)
    mujoco.mj_forward(scene.model, data)
    observed = discretise(scene, data)
    assert observed.cells[1] == cell and observed.uncertain == ("red",)


def test_the_paper_world_has_a_cone_on_each_hash_cell_and_static_colliding_landmarks(scene_of, fresh_data):
    scene = scene_of("S35")
    model, layout = scene.model, scene.layout
    assert (layout.height, layout.width) == (11, 11)
    walls = [int(c) for c in np.flatnonzero(layout.wall_mask)]
    assert [layout.rowcol(c) for c in walls] == [(3, 2), (3, 8)]
    assert dict(scene.cones) == {c: f"cone_r{r}_c{k}/base" for c in walls for r, k in [layout.rowcol(c)]}
    assert not [model.geom(g).name for g in range(model.ngeom) if model.geom(g).name.startswith("wall_")]
    data = fresh_data(scene)
    static = [*scene.cones.values(), scene.bodies["tree"], scene.bodies["construction_site"]]
    cells = [*scene.cones, layout.landmark_cell("tree"), layout.landmark_cell("construction_site")]
    for body, cell in zip(static, cells, strict=True):
        b = model.body(body)
        assert b.jntnum == 0 and b.parentid == 0, body  # fixed to the world
        assert data.body(body).xpos[:2] == pytest.approx(cell_center(scene, cell)), body
        colliding = [g for g in range(model.ngeom) if model.geom_bodyid[g] == b.id
                     and (model.geom_contype[g] or model.geom_conaffinity[g])]
        assert len(colliding) == 1, body


@pytest.mark.parametrize("obstacle", ["#", "T", "C"])
@pytest.mark.parametrize("pushing", [False, True], ids=["robot", "object"])
def test_driving_at_a_cone_or_a_landmark_stops_outside_its_cell(obstacle, pushing):
    """Landmark and cone cells are impassable in the physics too: a robot driving flat out at one, alone or
    pushing an object ahead of it, stops with everything in the cells before it."""
    rows = [f"Y{'A' if pushing else '.'}.{obstacle}...", ".......", "...B...",
            f"R.....{'T' if obstacle == '#' else '.'}"]
    layout = parse_layout("\n".join(rows), name=f"into_{obstacle}")
    scene = build_scene(layout)
    model = scene.model
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    data.actuator("yellow/left_wheel").ctrl = 6.0
    data.actuator("yellow/right_wheel").ctrl = 6.0
    front = "axe" if pushing else "yellow"
    edge = cell_center(scene, layout.cell(0, 3))[0] - scene.cell_size / 2  # the blocked cell's near side
    reach = scene.object_half_extents["axe"][0] if pushing else scene.robot_half_extents[0]
    furthest, highest = -math.inf, 0.0
    for _ in range(1500):  # 6 s: long enough to cross both free cells twice over
        mujoco.mj_step(model, data, nstep=2)
        furthest = max(furthest, data.body(scene.bodies[front]).xpos[0])
        highest = max(highest, data.body("yellow/base").xpos[2], data.body(scene.bodies[front]).xpos[2])
    assert furthest > edge - reach - 0.05, "it got to the blocked cell"
    assert furthest + reach < edge + 0.01, (furthest, edge)
    assert highest < 0.01, "climbed over"
    observed = discretise(scene, data)
    assert observed.cells[layout.entity_names.index(front)] == layout.cell(0, 2)
    assert _warnings(data) == {}


@pytest.mark.render
def test_cones_and_landmarks_show_in_the_top_view(scene_of, fresh_data, projector):
    scene = scene_of("S35")
    data = fresh_data(scene)
    width, height = 320, 240
    with mujoco.Renderer(scene.model, height, width) as renderer:
        renderer.update_scene(data, camera="top")
        image = renderer.render().astype(int)

    def seen(cell: int, dx: float = 0.0, dy: float = 0.0) -> np.ndarray:
        x, y = cell_center(scene, cell)
        u, v = np.round(projector(scene.model, data, "top", np.array([x + dx, y + dy, 0.5]), width,
                                  height)[0]).astype(int)
        return image[v - 1:v + 2, u - 1:u + 2].reshape(-1, 3).mean(axis=0)

    for cell in scene.cones:
        r, g, b = seen(cell, 0.13, 0.0)  # the cone's flank below its bands
        assert b > 70 and b > 1.6 * r and b > 1.3 * g, (cell, (r, g, b))  # blue, shaded
        r, g, b = seen(cell, 0.17, 0.17)  # the black foot, beside the cone
        assert max(r, g, b) < 70, (cell, (r, g, b))
    r, g, b = seen(scene.layout.landmark_cell("tree"))  # the crown
    assert g > r + 30 and g > b + 30, (r, g, b)
