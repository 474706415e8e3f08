"""Assemble the tabletop scene of a grid layout: two arms push scaled objects across a grid on a table.

The same grid-to-world contract as `socialmdp.physical.scene` (cell centres, `discretise`, `Scene`), on a
table: the grid is centred over the origin on the table's surface at ``z = TABLE_HEIGHT``, with cells of
``DEFAULT_CELL_SIZE`` (0.07 m, smaller where the arms would not reach every cell: `fitting_cell_size`)
instead of 0.5 m; row 0 lies toward +y and column 0 toward -x. Each arm stands on the side its paddle
starts on (`facing_sides`: the yellow arm on the table's -x side and the red arm on its +x side, or the other
way round where yellow starts east of red), each on the grid's middle line ``y = 0`` at
``ARM_STANDOFF`` from the nearest column of cell centres, facing the grid; their workspaces overlap over the
whole grid.

In the grid abstraction the agent is the end-effector: ``Scene.bodies["yellow"]`` is ``"yellow/pusher"``,
the paddle's body, so `discretise` reads the agent's cell from the paddle's position. At the start each
paddle stands at its agent's cell centre at the working height (`controllers.ArmGains.work_height` above
the table), found by inverse kinematics and baked into the compiled model as ``qpos0`` (see
`_bake_home_pose`), so ``mujoco.MjData(scene.model)`` starts there.

Models: ``models/robots/arm/arm.xml`` (attached as ``yellow/``, ``red/``), ``models/tabletop/table.xml``
(the root: floor, table, lights, cameras `top` and `stage`), the scaled props ``models/tabletop/<name>.xml``
(objects ``<name>/base`` on a free joint ``<name>/root``; the tree and construction site as flat markers).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

import mujoco
import numpy as np

from controllers import load_gains
from controllers.arm import ARM_JOINTS, PUSHER
from controllers.ik import ArmChain, DifferentialIK, tool_down_frame
from socialmdp.physical import assets
from socialmdp.physical.defaults import TABLETOP_CELL_SIZE
from socialmdp.physical.scene import (
    PAINT_MATERIAL,
    ROBOT_COLOURS,
    Scene,
    _cell_centers,
    _check_fit,
    _footprint_half_extents,
)
from socialmdp.world.layout import AGENTS, Layout

DEFAULT_CELL_SIZE = TABLETOP_CELL_SIZE
"""Edge of one tabletop cell, metres (`socialmdp.physical.defaults.TABLETOP_CELL_SIZE`)."""
TABLE_HEIGHT = 0.75
"""Height of the table's surface above the floor, metres."""
ARM_STANDOFF = 0.2
"""Horizontal distance from an arm's shoulder axis to the nearest column of cell centres, metres."""
ARM_REACH = 0.89
"""Farthest horizontal distance from the shoulder axis to a cell centre the arm's IK reaches at the working
height with the tool down (measured: 0.888 m reached on the 10x10 grid, 0.935 m not), metres."""
TABLE_MARGIN = 0.12
"""Table surface beyond the grid on the sides without arms, and behind the arms' bases, metres."""
WALL_HEIGHT = 0.03
"""Height of wall blocks and of the rim round the grid, metres (the objects are up to 0.031 m tall)."""
RIM_THICKNESS = 0.01
"""Thickness of the rim round the grid, metres."""
GRID_LINE_WIDTH = 0.002
"""Width of the painted cell lines, metres."""
ARM_SIDES = ("west_east", "east_west", "north_south")
"""Where the two arms stand: yellow on the west (-x) and red on the east (+x) side, the other way round, or
yellow on the north (+y, grid row 0) and red on the south side; each faces the grid across the table."""
DEFAULT_ARM_SIDES = "west_east"
"""The sides `facing_sides` gives unless yellow starts east of red."""
TOP_CAMERA_ASPECT = 4 / 3
"""Narrowest image aspect (width / height) for which the `top` camera shows the table and both arms."""
STAGE_ELEVATION_DEG = 40.0
"""Angle of the `stage` camera's line of sight below the horizon."""
ARM_HEIGHT = 0.7
"""Height above the table the `stage` camera keeps in view (an arm's elbow at the nearest cells), metres."""
STAGE_TARGET_HEIGHT = 0.2
"""Height above the table's centre at which the `stage` camera aims (the arms rise above the grid), metres."""


def facing_sides(layout: Layout) -> str:
    """The sides on which each arm stands nearer its own paddle's first cell: yellow west and red east
    (`DEFAULT_ARM_SIDES`) unless yellow starts east of red, as in most of the paper's arrangements (S1:
    yellow in column 9, red in column 1), where arms mounted the other way would cross from the start."""
    (_, yellow_col), (_, red_col) = (layout.rowcol(c) for c in layout.agent_cells)
    return "east_west" if yellow_col > red_col else DEFAULT_ARM_SIDES


def _across_x(sides: str) -> bool:
    """The arms face each other along x (west and east sides)."""
    return sides in ("west_east", "east_west")


def arm_base_pose(layout: Layout, cell_size: float, agent: str,
                  sides: str = DEFAULT_ARM_SIDES) -> tuple[float, float, float]:
    """World ``(x, y, yaw)`` of an agent's arm base (its shoulder axis; yaw 0 faces +x), metres and radians.

    Raises:
        ValueError: naming ``sides`` when it is not one of `ARM_SIDES`.
    """
    if sides not in ARM_SIDES:
        raise ValueError(f"arm sides={sides!r} is not one of {', '.join(ARM_SIDES)}")
    west = (agent == "yellow") == (sides != "east_west")          # the arm on the -x (or +y) side
    sign = -1.0 if west else 1.0
    if _across_x(sides):
        x = layout.width * cell_size / 2 - cell_size / 2 + ARM_STANDOFF
        return sign * x, 0.0, 0.0 if west else math.pi
    y = layout.height * cell_size / 2 - cell_size / 2 + ARM_STANDOFF
    return 0.0, -sign * y, -math.pi / 2 if agent == "yellow" else math.pi / 2


def fitting_cell_size(layout: Layout, sides: str = DEFAULT_ARM_SIDES, largest: float = DEFAULT_CELL_SIZE
                      ) -> float:
    """The largest cell edge up to ``largest`` that keeps every cell centre within `ARM_REACH` of both arms'
    shoulder axes, rounded down to 0.1 mm: ``largest`` itself for the 10 x 10 layouts, 0.0632 m for the
    paper's 11 x 11 lattice (whose far corners lie 0.966 m away at 0.07 m cells).

    The farthest centre's distance (`_farthest`, the geometry `_check_reach` holds the scene to) grows with
    the cell edge, so the edge where it meets the reach is found by bisection on it.
    """
    if _farthest(layout, largest, sides) <= ARM_REACH:
        return float(largest)
    lo, hi = 0.0, float(largest)
    for _ in range(50):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _farthest(layout, mid, sides) <= ARM_REACH else (lo, mid)
    return math.floor(lo * 1e4) / 1e4


def _workspace_half_extents(layout: Layout, cell_size: float, sides: str) -> tuple[float, float]:
    """Half extents ``(x, y)`` of the grid and the arms' shoulder axes together, metres."""
    hx, hy = layout.width * cell_size / 2, layout.height * cell_size / 2
    if _across_x(sides):
        return hx - cell_size / 2 + ARM_STANDOFF, hy
    return hx, hy - cell_size / 2 + ARM_STANDOFF


def build_tabletop(
    layout: Layout,
    cell_size: float | None = None,
    *,
    robot_colours: Mapping[str, tuple[float, float, float, float]] = ROBOT_COLOURS,
    sides: str | None = None,
) -> Scene:
    """Assemble and compile the tabletop scene of a layout, with both paddles at their agents' cells.

    Args:
        layout: The grid layout.
        cell_size: Edge of one cell, metres; None takes `fitting_cell_size` (`DEFAULT_CELL_SIZE` where the
            arms reach every cell at that size).
        robot_colours: RGBA of each arm's ``paint`` material.
        sides: Where the arms stand, one of `ARM_SIDES`; None takes `facing_sides`.

    Returns:
        The compiled scene; ``scene.robot_yaw`` is 0 (an arm has no heading on the grid) and
        ``robot_radius`` / ``robot_half_extents`` describe the paddle.

    Raises:
        ValueError: naming the value, for a non-positive cell size, a cell too small for the props or the
            paddle, or a grid whose far cells lie beyond the arms' reach.
        FileNotFoundError: naming the path of a missing model file.
    """
    sides = facing_sides(layout) if sides is None else sides
    arm_base_pose(layout, DEFAULT_CELL_SIZE, AGENTS[0], sides)  # checks `sides`
    fitted = cell_size is None
    cell_size = fitting_cell_size(layout, sides) if fitted else float(cell_size)
    if not math.isfinite(cell_size) or cell_size <= 0:
        raise ValueError(f"cell_size={cell_size!r} must be a positive number of metres")
    _check_reach(layout, cell_size, sides)
    for agent in AGENTS:
        if agent not in robot_colours:
            raise ValueError(f"robot_colours has no colour for {agent!r} (has {sorted(robot_colours)})")
    centers = _cell_centers(layout, cell_size)
    spec = assets.load_spec("tabletop", "table.xml")
    spec.modelname = f"socialmdp_tabletop_{layout.name}"
    _add_table(spec, layout, cell_size, centers, sides)

    bodies: dict[str, str] = {}
    props = (*layout.landmarks, *layout.objects)
    for name, cell in zip(props, (*layout.landmark_cells, *layout.object_cells), strict=True):
        frame = spec.worldbody.add_frame(pos=[*centers[cell], TABLE_HEIGHT])
        spec.attach(assets.load_spec("tabletop", f"{name}.xml"), prefix=f"{name}/", frame=frame)
        bodies[name] = f"{name}/base"
    for agent in AGENTS:
        x, y, yaw = arm_base_pose(layout, cell_size, agent, sides)
        frame = spec.worldbody.add_frame(pos=[x, y, TABLE_HEIGHT],
                                         quat=[math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
        spec.attach(assets.robot_spec("arm"), prefix=f"{agent}/", frame=frame)
        spec.material(f"{agent}/{PAINT_MATERIAL}").rgba = list(robot_colours[agent])
        bodies[agent] = f"{agent}/{PUSHER}"
    _aim_cameras(spec, layout, cell_size, sides)

    model = spec.compile()
    for agent, cell in zip(AGENTS, layout.agent_cells, strict=True):
        _bake_home_pose(spec, model, agent, _home_pose(model, agent, centers[cell]))
    model = spec.compile()

    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    paddle = _paddle_half_extents(model)
    objects = {name: _footprint_half_extents(model, data, bodies[name]) for name in layout.objects}
    try:
        _check_fit(cell_size, paddle, objects)
    except ValueError as err:
        if not fitted:
            raise
        raise ValueError(f"the arms reach every cell of the {layout.height}x{layout.width} grid of layout "
                         f"{layout.name!r} only with cells of {cell_size} m or less, and {err}") from None
    centers.setflags(write=False)
    return Scene(model=model, spec=spec, layout=layout, cell_size=cell_size, cell_centers=centers,
                 bodies=MappingProxyType(bodies), robot_yaw=0.0, robot_radius=float(math.hypot(*paddle)),
                 robot_half_extents=paddle, object_half_extents=MappingProxyType(objects),
                 surface_z=TABLE_HEIGHT)


def _distances(layout: Layout, cell_size: float, sides: str) -> dict[str, float]:
    """Each arm's horizontal distance from its shoulder axis to the farthest cell centre, metres."""
    centers = _cell_centers(layout, cell_size)
    return {agent: float(np.max(np.linalg.norm(
        centers - np.array(arm_base_pose(layout, cell_size, agent, sides)[:2]), axis=1))) for agent in AGENTS}


def _farthest(layout: Layout, cell_size: float, sides: str) -> float:
    """The farther of the two arms' `_distances`."""
    return max(_distances(layout, cell_size, sides).values())


def _check_reach(layout: Layout, cell_size: float, sides: str) -> None:
    """Every cell centre must lie within `ARM_REACH` of both arms' shoulder axes."""
    for agent, far in _distances(layout, cell_size, sides).items():
        if far > ARM_REACH:
            raise ValueError(f"cell_size={cell_size} m: the {layout.height}x{layout.width} grid of layout "
                             f"{layout.name!r} puts cells {far:.3f} m from the {agent} arm, beyond its reach "
                             f"of {ARM_REACH} m")


def _home_pose(model: mujoco.MjModel, agent: str, xy: np.ndarray) -> np.ndarray:
    """Joint angles (6,) putting ``agent``'s paddle at ``xy`` at the working height, tool down, facing +-x."""
    gains = load_gains()["arm"]
    chain = ArmChain.bind(model, [f"{agent}/{j}" for j in ARM_JOINTS], f"{agent}/{PUSHER}")
    ik = DifferentialIK(model, chain, damping=gains["damping"], rotation_weight=gains["rotation_weight"],
                        limit_margin=gains["limit_margin"])
    q0 = np.zeros(len(ARM_JOINTS))
    target = np.array([xy[0], xy[1], TABLE_HEIGHT + gains["work_height"]])
    q, converged = ik.solve(q0, target, tool_down_frame((1.0, 0.0)))
    if not converged:
        where = np.round(xy, 3).tolist()
        raise ValueError(f"the {agent} arm cannot put its paddle at the cell centre {where} "
                         "(inverse kinematics did not converge)")
    return q


def _bake_home_pose(spec: mujoco.MjSpec, model: mujoco.MjModel, agent: str, q: np.ndarray) -> None:
    """Make joint angles ``q`` (6,) the arm's initial configuration without changing what an angle means.

    MuJoCo turns a hinge by ``qpos - qpos0`` from its body's frame, and ``qpos0`` is the joint's ``ref``. So
    each body is turned by its home angle about its joint's axis (through the body origin, where every arm
    joint sits) and the joint's ``ref`` set to that angle: ``frame' R(axis, qpos - q) = frame R(axis, qpos)``
    for ``frame' = frame R(axis, q)``, so joint limits and servo targets keep their meaning.
    """
    for name, angle in zip(ARM_JOINTS, q, strict=True):
        joint = spec.joint(f"{agent}/{name}")
        body = model.body(model.joint(f"{agent}/{name}").bodyid[0]).name
        turn = np.zeros(4)
        mujoco.mju_axisAngle2Quat(turn, np.asarray(joint.axis, dtype=float), float(angle))
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, np.asarray(spec.body(body).quat, dtype=float), turn)
        spec.body(body).quat = quat.tolist()
        joint.ref = float(angle)


def _paddle_half_extents(model: mujoco.MjModel) -> tuple[float, float]:
    """Half extents (across its face, along its face) of the yellow paddle's collision box, metres."""
    body = model.body(f"{AGENTS[0]}/{PUSHER}").id
    geom = next(g for g in range(model.ngeom) if model.geom_bodyid[g] == body and model.geom_contype[g])
    return float(model.geom_size[geom, 0]), float(model.geom_size[geom, 1])


def _add_table(spec: mujoco.MjSpec, layout: Layout, cell_size: float, centers: np.ndarray,
               sides: str) -> None:
    """Size the table top and its legs; add cell lines, a block per wall cell and the rim round the grid."""
    hx, hy = layout.width * cell_size / 2, layout.height * cell_size / 2
    tx, ty = (e + TABLE_MARGIN for e in _workspace_half_extents(layout, cell_size, sides))
    for name in ("table_top", "table_top_visual"):
        geom = spec.geom(name)
        geom.size = [tx, ty, geom.size[2]]
    for k, (sx, sy) in enumerate(((1, 1), (-1, 1), (1, -1), (-1, -1)), start=1):
        leg = spec.geom(f"table_leg_{k}")
        leg.pos = [sx * (tx - 0.05), sy * (ty - 0.05), leg.pos[2]]

    z, w, h, t = TABLE_HEIGHT, GRID_LINE_WIDTH, WALL_HEIGHT, RIM_THICKNESS
    world = spec.worldbody
    line = spec.find_default("grid_line")
    for i in range(layout.height + 1):
        world.add_geom(line, name=f"grid_line_row_{i}", size=[hx + w / 2, w / 2, 0.0002],
                       pos=[0.0, hy - i * cell_size, z + 0.0002])
    for j in range(layout.width + 1):
        world.add_geom(line, name=f"grid_line_col_{j}", size=[w / 2, hy + w / 2, 0.0002],
                       pos=[-hx + j * cell_size, 0.0, z + 0.0002])
    wall = spec.find_default("wall")
    for cell in np.flatnonzero(layout.wall_mask):
        r, c = layout.rowcol(int(cell))
        world.add_geom(wall, name=f"wall_r{r}_c{c}", size=[cell_size / 2, cell_size / 2, h / 2],
                       pos=[*centers[cell], z + h / 2])
    rim = spec.find_default("boundary")
    for name, size, pos in (
        ("boundary_north", [hx + t, t / 2, h / 2], [0.0, hy + t / 2, z + h / 2]),
        ("boundary_south", [hx + t, t / 2, h / 2], [0.0, -hy - t / 2, z + h / 2]),
        ("boundary_east", [t / 2, hy, h / 2], [hx + t / 2, 0.0, z + h / 2]),
        ("boundary_west", [t / 2, hy, h / 2], [-hx - t / 2, 0.0, z + h / 2]),
    ):
        world.add_geom(rim, name=name, size=size, pos=pos)


def _aim_cameras(spec: mujoco.MjSpec, layout: Layout, cell_size: float, sides: str) -> None:
    """Point `top` straight down over the table and both arms, and `stage` at the table from the front."""
    ex, ey = (e + 0.08 for e in _workspace_half_extents(layout, cell_size, sides))  # the bases' radius
    top = spec.camera("top")
    top.fovy = 2 * max(ey, ex / TOP_CAMERA_ASPECT)   # orthographic: the view's height in metres
    top.pos = [0.0, 0.0, TABLE_HEIGHT + 2.0]
    top.quat = [1.0, 0.0, 0.0, 0.0]
    top.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT

    stage = spec.camera("stage")
    el = math.radians(STAGE_ELEVATION_DEG)
    back = np.array([0.0, -math.cos(el), math.sin(el)])
    right = np.array([1.0, 0.0, 0.0])
    up = np.cross(back, right)
    tan_y = math.tan(math.radians(stage.fovy) / 2) * 0.94
    tan_x = tan_y * TOP_CAMERA_ASPECT
    corners = np.array([[sx * ex, sy * ey, zz - STAGE_TARGET_HEIGHT] for sx in (-1, 1) for sy in (-1, 1)
                        for zz in (0.0, ARM_HEIGHT)])
    distance = max(np.max(np.abs(corners @ right) / tan_x + corners @ back),
                   np.max(np.abs(corners @ up) / tan_y + corners @ back))
    stage.pos = (distance * back + [0.0, 0.0, TABLE_HEIGHT + STAGE_TARGET_HEIGHT]).tolist()
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.stack([right, up, back], axis=1).ravel())
    stage.quat = quat.tolist()
    stage.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    spec.stat.center = [0.0, 0.0, TABLE_HEIGHT]
    spec.stat.extent = math.hypot(ex, ey)
