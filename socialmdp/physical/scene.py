"""Assemble the MuJoCo scene of a grid layout and map between grid cells and world positions.

World frame (metres): z up, the grid centred at the origin; grid row 0 (the top line of the ASCII map) lies
toward +y and column 0 toward -x, so the `top` camera shows the map as it is written. The centre of cell
``(row, col)`` of an ``H x W`` layout with cell size ``c`` is::

    x = (col + 0.5 - W / 2) * c
    y = (H / 2 - row - 0.5) * c

The grid action "up" (row - 1) is +y, "right" (col + 1) is +x. Robots start at their cell centre facing +x
(yaw 0, configurable); objects and landmarks stand at their cell centres in the orientation of their files.

Every entity of the layout is attached from its file under ``models/`` with the prefix ``"<entity>/"``, and
its root body is ``"<entity>/base"``: ``yellow/base``, ``red/base``, ``axe/base``, ``log/base``,
``bucket/base``, ``tree/base``, ``construction_site/base``. Every ``#`` cell holds a traffic cone
(``models/obstacles/cone.xml``, the paper's obstacle) attached as ``cone_r<row>_c<col>/``. Cones and
landmarks are static bodies whose collision box fills their cell: nothing enters a blocked cell
(`Layout.blocked_mask`), in the physics as in the discrete world. Robots and objects move on a free joint
``"<entity>/root"``; a robot's wheels are driven by the actuators ``"<agent>/left_wheel"`` and
``"<agent>/right_wheel"``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import mujoco
import numpy as np

from socialmdp.physical import assets
from socialmdp.physical.defaults import DEFAULT_CELL_SIZE
from socialmdp.world.layout import AGENTS, Layout

ROBOT_COLOURS: Mapping[str, tuple[float, float, float, float]] = MappingProxyType({
    "yellow": (0.941, 0.894, 0.259, 1.0),
    "red": (0.835, 0.369, 0.0, 1.0),
})
"""RGBA given to each robot's ``paint`` material: Okabe-Ito yellow #F0E442 and vermillion #D55E00, apart in
lightness as well as hue, so that they stay apart for colour-blind viewers (palette: models/README.md)."""
UNCERTAIN_OFFSET = 0.25
"""Default distance from a cell centre, in cells, beyond which `discretise` does not trust a cell."""
WALL_HEIGHT = 0.2
"""Height of the boundary wall, metres."""
OBSTACLE = "cone"
"""The model under ``models/obstacles/`` that every ``#`` cell of a layout holds."""
BOUNDARY_THICKNESS = 0.1
"""Thickness of the boundary wall that surrounds the grid, metres."""
GRID_LINE_WIDTH = 0.02
"""Width of the painted cell lines, metres."""
TOP_CAMERA_ASPECT = 4 / 3
"""Narrowest image aspect (width / height) for which the `top` camera still shows the whole grid."""
STAGE_ELEVATION_DEG = 52.0
"""Angle of the `stage` camera's line of sight below the horizon."""
STAGE_FOVY_DEG = 30.0
"""Vertical field of view of the `stage` camera, degrees: a long lens from further back, so the far rows
shrink less (a far cell is 0.75 of a near one across instead of 0.66 at fovy 45)."""
STAGE_MARGIN = 0.03
"""Fraction of the `stage` image kept free around the grid."""
PROP_HEIGHT = 1.0
"""Height the `stage` camera keeps in view above the grid (the tree is the tallest prop), metres."""

ROOT_BODY = "base"
"""Name of every attached entity's root body in its own file (``<entity>/base`` in the scene)."""
FREE_JOINT = "root"
"""Name of the free joint of every robot and object (``<entity>/root`` in the scene)."""
PAINT_MATERIAL = "paint"
"""Material of a robot file that the scene recolours per agent."""


@dataclass(frozen=True, eq=False)
class Scene:
    """A compiled MuJoCo scene of one layout, with the grid-to-world mapping.

    Attributes:
        model: The compiled model.
        spec: The spec it was compiled from (editable; recompile to apply changes).
        layout: The grid layout.
        cell_size: Edge of one cell, metres.
        cell_centers: Float array ``[n_cells, 2]``: world ``(x, y)`` of each cell centre (read-only).
        bodies: Grid entity name (``"yellow"``, ``"red"``, objects, landmarks) -> its root body's name.
        robot_yaw: Heading of both robots at the start, radians (0 faces +x, "right" on the map).
        robot_radius: Largest horizontal distance from a robot's base origin to its collision geoms, metres:
            the circle a robot sweeps when it turns in place.
        robot_half_extents: Half extent ``(forward, sideways)`` of a robot's collision geoms about its base
            origin, in the robot's own frame, metres.
        object_half_extents: Object name -> half extent ``(x, y)`` of its collision geoms about its base
            origin, in the world axes at the start, metres.
        cones: Cell of each ``#`` -> the root body of the cone standing there (``cone_r<row>_c<col>/base``).
        surface_z: Height of the surface the grid lies on, where the robots' and objects' base origins rest:
            0 on the floor, the table's top on the tabletop (`socialmdp.physical.tabletop`), metres.
    """

    model: mujoco.MjModel
    spec: mujoco.MjSpec
    layout: Layout
    cell_size: float
    cell_centers: np.ndarray
    bodies: Mapping[str, str]
    robot_yaw: float
    robot_radius: float
    robot_half_extents: tuple[float, float]
    object_half_extents: Mapping[str, tuple[float, float]]
    cones: Mapping[int, str] = field(default_factory=lambda: MappingProxyType({}))
    surface_z: float = 0.0


@dataclass(frozen=True)
class Discretised:
    """Grid cells read back from a physical state.

    Attributes:
        cells: Cell of each entity ``(yellow, red, *objects)``, in the layout's entity order: the cell whose
            centre is nearest (clamped to the grid).
        offsets: Distance of each entity from its cell's centre, in cells, aligned with ``cells``.
        uncertain: Names of entities whose cell cannot be trusted: farther than the tolerance from the
            centre, outside the grid, or on a blocked cell (a wall or a landmark, `Layout.blocked_mask`).
    """

    cells: tuple[int, ...]
    offsets: tuple[float, ...]
    uncertain: tuple[str, ...]

    @property
    def trusted(self) -> bool:
        """True when every entity lies near a cell centre."""
        return not self.uncertain


def cell_center(scene: Scene, cell: int) -> tuple[float, float]:
    """World ``(x, y)`` of a cell's centre, metres.

    Raises:
        ValueError: naming the cell, when it is not on the grid.
    """
    if not 0 <= int(cell) < scene.layout.n_cells:
        raise ValueError(f"cell {cell} is not on the {scene.layout.height}x{scene.layout.width} grid "
                         f"of layout {scene.layout.name!r}")
    x, y = scene.cell_centers[int(cell)]
    return float(x), float(y)


def cell_of(scene: Scene, x: float, y: float) -> int:
    """The cell that contains the world point ``(x, y)``.

    Raises:
        ValueError: naming the point, when it lies outside the grid.
    """
    row, col = _row_col_float(scene, x, y)
    r, c = math.floor(row + 0.5), math.floor(col + 0.5)
    if not (0 <= r < scene.layout.height and 0 <= c < scene.layout.width):
        raise ValueError(f"point ({x:.3f}, {y:.3f}) lies outside the grid of layout {scene.layout.name!r}")
    return scene.layout.cell(r, c)


def discretise(scene: Scene, data: mujoco.MjData, tolerance: float = UNCERTAIN_OFFSET) -> Discretised:
    """Read the discrete state ``(yellow, red, *objects)`` from body positions.

    Uses ``data.xpos``, so call it after ``mj_forward`` or ``mj_step``.

    Args:
        scene: The scene ``data`` belongs to.
        data: Simulation state.
        tolerance: Largest trusted distance from a cell centre, in cells.

    Returns:
        The nearest cell of each entity, its distance from that cell's centre, and the entities that lie
        farther than ``tolerance`` (or off the grid, or on a wall or a landmark).
    """
    layout = scene.layout
    cells, offsets, uncertain = [], [], []
    for name in layout.entity_names:
        x, y = data.body(scene.bodies[name]).xpos[:2]
        row, col = _row_col_float(scene, x, y)
        r = min(max(math.floor(row + 0.5), 0), layout.height - 1)
        c = min(max(math.floor(col + 0.5), 0), layout.width - 1)
        cell = layout.cell(r, c)
        offset = math.hypot(row - r, col - c)
        cells.append(cell)
        offsets.append(offset)
        if offset > tolerance or layout.blocked_mask[cell]:
            uncertain.append(name)
    return Discretised(cells=tuple(cells), offsets=tuple(offsets), uncertain=tuple(uncertain))


def build_scene(
    layout: Layout,
    cell_size: float = DEFAULT_CELL_SIZE,
    *,
    robot: str = "diffdrive",
    robot_yaw: float = 0.0,
    robot_colours: Mapping[str, tuple[float, float, float, float]] = ROBOT_COLOURS,
) -> Scene:
    """Assemble and compile the MuJoCo scene of a layout.

    Loads ``models/arena/arena.xml``, adds cell lines and the boundary wall, attaches a cone on each ``#``
    cell and each landmark and object present in the layout at its cell centre, attaches
    ``models/robots/<robot>`` once per agent with prefixes ``yellow/`` and ``red/``, paints them, and aims
    the cameras `top` (orthographic, straight down, the grid filling the frame) and `stage` (perspective
    from the front, -y).

    Args:
        layout: The grid layout.
        cell_size: Edge of one cell, metres.
        robot: Folder name of the robot model under ``models/robots/``.
        robot_yaw: Start heading of both robots, radians (0 faces +x).
        robot_colours: RGBA of each agent's ``paint`` material.

    Returns:
        The compiled scene.

    Raises:
        ValueError: naming the value, for a non-positive or non-finite cell size, a cell too small for the
            robot's footprint or for an object, or a robot file that breaks the contract (body ``base``
            with free joint ``root``, material ``paint``).
        FileNotFoundError: naming the path of a missing model file.
    """
    cell_size = float(cell_size)
    if not math.isfinite(cell_size) or cell_size <= 0:
        raise ValueError(f"cell_size={cell_size!r} must be a positive number of metres")
    for agent in AGENTS:
        if agent not in robot_colours:
            raise ValueError(f"robot_colours has no colour for {agent!r} (has {sorted(robot_colours)})")

    centers = _cell_centers(layout, cell_size)
    spec = assets.arena_spec()
    spec.modelname = f"socialmdp_{layout.name}"
    _add_grid(spec, layout, cell_size)

    cones: dict[int, str] = {}
    for cell in np.flatnonzero(layout.wall_mask):
        r, c = layout.rowcol(int(cell))
        name = f"{OBSTACLE}_r{r}_c{c}"
        cones[int(cell)] = _attach(spec, assets.obstacle_spec(OBSTACLE), name, centers[cell], yaw=0.0)
    bodies: dict[str, str] = {}
    for name, cell in zip(layout.landmarks, layout.landmark_cells, strict=True):
        bodies[name] = _attach(spec, assets.landmark_spec(name), name, centers[cell], yaw=0.0)
    for name, cell in zip(layout.objects, layout.object_cells, strict=True):
        bodies[name] = _attach(spec, assets.object_spec(name), name, centers[cell], yaw=0.0)
    robot_file = str(assets.model_path("robots", robot, f"{robot}.xml"))
    for agent, cell in zip(AGENTS, layout.agent_cells, strict=True):
        bodies[agent] = _attach(spec, assets.robot_spec(robot), agent, centers[cell], yaw=robot_yaw)
        paint = spec.material(f"{agent}/{PAINT_MATERIAL}")
        if paint is None:
            raise ValueError(f"robot file {robot_file!r} has no material {PAINT_MATERIAL!r} to paint {agent}")
        paint.rgba = list(robot_colours[agent])

    _aim_cameras(spec, layout, cell_size)
    model = spec.compile()
    _check_contract(model, bodies, layout.entity_names, robot_file)

    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    robot_radius = max(_footprint_radius(model, data, bodies[a]) for a in AGENTS)
    robot_half = _footprint_half_extents(model, data, bodies[AGENTS[0]], yaw=robot_yaw)
    half_extents = {name: _footprint_half_extents(model, data, bodies[name]) for name in layout.objects}
    _check_fit(cell_size, robot_half, half_extents)

    centers.setflags(write=False)
    return Scene(model=model, spec=spec, layout=layout, cell_size=cell_size, cell_centers=centers,
                 bodies=MappingProxyType(bodies), robot_yaw=float(robot_yaw), robot_radius=robot_radius,
                 robot_half_extents=robot_half,
                 object_half_extents=MappingProxyType(half_extents), cones=MappingProxyType(cones))


def _row_col_float(scene: Scene, x: float, y: float) -> tuple[float, float]:
    """Fractional ``(row, col)`` of a world point: integers at cell centres."""
    layout, c = scene.layout, scene.cell_size
    col = x / c + layout.width / 2 - 0.5
    row = layout.height / 2 - 0.5 - y / c
    return float(row), float(col)


def _cell_centers(layout: Layout, cell_size: float) -> np.ndarray:
    """Float array ``[n_cells, 2]`` of cell-centre ``(x, y)``; see the module docstring."""
    rows, cols = np.divmod(np.arange(layout.n_cells), layout.width)
    x = (cols + 0.5 - layout.width / 2) * cell_size
    y = (layout.height / 2 - rows - 0.5) * cell_size
    return np.stack([x, y], axis=1).astype(float)


def _half_sizes(layout: Layout, cell_size: float) -> tuple[float, float]:
    """Half extents ``(x, y)`` of the grid, metres."""
    return layout.width * cell_size / 2, layout.height * cell_size / 2


def _add_grid(spec: mujoco.MjSpec, layout: Layout, cell_size: float) -> None:
    """Size the floor; add cell lines and the boundary wall."""
    hx, hy = _half_sizes(layout, cell_size)
    t, h, w = BOUNDARY_THICKNESS, WALL_HEIGHT, GRID_LINE_WIDTH
    floor = spec.geom("floor")
    floor.size = [hx + t + 3.0, hy + t + 3.0, floor.size[2]]

    world = spec.worldbody
    line = spec.find_default("grid_line")
    for i in range(layout.height + 1):
        world.add_geom(line, name=f"grid_line_row_{i}", size=[hx + w / 2, w / 2, 0.001],
                       pos=[0.0, hy - i * cell_size, 0.001])
    for j in range(layout.width + 1):
        world.add_geom(line, name=f"grid_line_col_{j}", size=[w / 2, hy + w / 2, 0.001],
                       pos=[-hx + j * cell_size, 0.0, 0.001])

    boundary = spec.find_default("boundary")
    for name, size, pos in (
        ("boundary_north", [hx + t, t / 2, h / 2], [0.0, hy + t / 2, h / 2]),
        ("boundary_south", [hx + t, t / 2, h / 2], [0.0, -hy - t / 2, h / 2]),
        ("boundary_east", [t / 2, hy, h / 2], [hx + t / 2, 0.0, h / 2]),
        ("boundary_west", [t / 2, hy, h / 2], [-hx - t / 2, 0.0, h / 2]),
    ):
        world.add_geom(boundary, name=name, size=size, pos=pos)


def _attach(spec: mujoco.MjSpec, child: mujoco.MjSpec, entity: str, xy: np.ndarray, yaw: float) -> str:
    """Attach ``child`` with prefix ``"<entity>/"`` on the ground at ``xy``; return its root body name."""
    frame = spec.worldbody.add_frame(pos=[float(xy[0]), float(xy[1]), 0.0],
                                     quat=[math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    spec.attach(child, prefix=f"{entity}/", frame=frame)
    return f"{entity}/{ROOT_BODY}"


def _check_contract(model: mujoco.MjModel, bodies: Mapping[str, str], movable: tuple[str, ...],
                    robot_file: str) -> None:
    """Every attached entity has its root body; the ``movable`` ones also a free joint ``root``."""
    for entity, body in bodies.items():
        try:
            body_id = model.body(body).id
        except KeyError:
            raise ValueError(f"entity {entity!r}: its model has no body {ROOT_BODY!r} "
                             f"(expected {body!r} in the scene)") from None
        if entity in movable:
            joint = f"{entity}/{FREE_JOINT}"
            try:
                joint_id = model.joint(joint).id
            except KeyError:
                where = robot_file if entity in AGENTS else f"models/objects/{entity}.xml"
                raise ValueError(f"entity {entity!r}: no free joint {FREE_JOINT!r} on body {ROOT_BODY!r} "
                                 f"(file {where!r})") from None
            free = model.jnt_type[joint_id] == mujoco.mjtJoint.mjJNT_FREE
            if not free or model.jnt_bodyid[joint_id] != body_id:
                raise ValueError(f"entity {entity!r}: joint {joint!r} must be a free joint on {body!r}")


def _aim_cameras(spec: mujoco.MjSpec, layout: Layout, cell_size: float) -> None:
    """Point `top` straight down over the whole grid and `stage` at it from the front (-y)."""
    hx, hy = _half_sizes(layout, cell_size)
    ex, ey = hx + BOUNDARY_THICKNESS, hy + BOUNDARY_THICKNESS

    top = spec.camera("top")
    # Orthographic: fovy is the height of the view in metres.
    top.fovy = 2 * max(ey, ex / TOP_CAMERA_ASPECT)
    top.pos = [0.0, 0.0, 5.0 + WALL_HEIGHT]
    top.quat = [1.0, 0.0, 0.0, 0.0]
    top.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT  # else the file's xyaxes/euler win over quat

    stage = spec.camera("stage")
    stage.fovy = STAGE_FOVY_DEG
    el = math.radians(STAGE_ELEVATION_DEG)
    back = np.array([0.0, -math.cos(el), math.sin(el)])  # camera +z: from the target toward the camera
    right = np.array([1.0, 0.0, 0.0])
    up = np.cross(back, right)
    tan_y = math.tan(math.radians(stage.fovy) / 2) * (1 - STAGE_MARGIN)
    tan_x = tan_y * TOP_CAMERA_ASPECT
    # The grid's outline at the floor and at the walls' top; at the back, also tall props (a tree's crown).
    corners = np.array([[sx * ex, sy * ey, z] for sx in (-1, 1) for sy in (-1, 1)
                        for z in (0.0, WALL_HEIGHT if sy < 0 else PROP_HEIGHT)])
    # A corner p is in view at distance d along `back` when |p.right| <= tan_x (d - p.back), same for up.
    distance = max(np.max(np.abs(corners @ right) / tan_x + corners @ back),
                   np.max(np.abs(corners @ up) / tan_y + corners @ back))
    stage.pos = (distance * back).tolist()
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.stack([right, up, back], axis=1).ravel())
    stage.quat = quat.tolist()
    stage.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT

    spec.stat.center = [0.0, 0.0, 0.0]
    spec.stat.extent = math.hypot(ex, ey)  # also the span of the sun's shadow map: keep it tight


def _collision_geoms(model: mujoco.MjModel, root_body: str) -> np.ndarray:
    """Ids of the colliding geoms in the subtree of a top-level body."""
    root = model.body(root_body).id
    in_tree = model.body_rootid[model.geom_bodyid] == root
    collides = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
    return np.flatnonzero(in_tree & collides)


def _geom_outline(model: mujoco.MjModel, data: mujoco.MjData, geom: int) -> np.ndarray:
    """World points ``[k, 3]`` whose horizontal hull bounds a geom's shadow on the floor."""
    pos, rot = data.geom_xpos[geom], data.geom_xmat[geom].reshape(3, 3)
    size, kind = model.geom_size[geom], model.geom_type[geom]
    angles = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=1)  # [64, 2]
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        return pos + (signs * size) @ rot.T
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return pos + size[0] * np.column_stack([ring, np.zeros(len(ring))])
    if kind in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
        ends = [pos + rot[:, 2] * size[1], pos - rot[:, 2] * size[1]]
        if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:  # spheres at both ends
            return np.concatenate([e + size[0] * np.column_stack([ring, np.zeros(len(ring))]) for e in ends])
        circle = size[0] * (ring[:, :1] * rot[:, 0] + ring[:, 1:] * rot[:, 1])  # [64, 3]
        return np.concatenate([e + circle for e in ends])
    centre, half = model.geom_aabb[geom, :3], model.geom_aabb[geom, 3:]
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return pos + (centre + signs * half) @ rot.T


def _footprint_points(model: mujoco.MjModel, data: mujoco.MjData, root_body: str) -> np.ndarray:
    """Horizontal offsets ``[k, 2]`` of a body's collision outline from its origin."""
    geoms = _collision_geoms(model, root_body)
    if len(geoms) == 0:
        raise ValueError(f"body {root_body!r} has no collision geom: it cannot push or be pushed")
    origin = data.body(root_body).xpos
    points = np.concatenate([_geom_outline(model, data, g) for g in geoms])
    return points[:, :2] - origin[:2]


def _footprint_radius(model: mujoco.MjModel, data: mujoco.MjData, root_body: str) -> float:
    return float(np.max(np.linalg.norm(_footprint_points(model, data, root_body), axis=1)))


def _footprint_half_extents(model: mujoco.MjModel, data: mujoco.MjData, root_body: str,
                            yaw: float = 0.0) -> tuple[float, float]:
    """Half extents ``(x, y)`` of a body's collision outline in a frame turned by ``yaw`` from the world's."""
    points = _footprint_points(model, data, root_body)
    c, s = math.cos(yaw), math.sin(yaw)
    half = np.max(np.abs(points @ np.array([[c, -s], [s, c]])), axis=0)
    return float(half[0]), float(half[1])


def _check_fit(cell_size: float, robot_half: tuple[float, float],
               object_half: Mapping[str, tuple[float, float]]) -> None:
    """Neighbouring cells must hold a robot facing along a grid axis and an object without contact.

    Checked: two robots in neighbouring cells, a robot and an object at neighbouring cell centres, and
    each object within its own cell. Turning in place sweeps `Scene.robot_radius`, which may be a little
    larger than half a cell (a V bumper's tips); that is left to the controllers.
    """
    robot = max(robot_half)
    if 2 * robot > cell_size:
        raise ValueError(f"cell_size={cell_size} m is too small for the robot: it reaches {robot:.3f} m "
                         f"from its centre, so a cell must be at least {2 * robot:.3f} m")
    for name, half in object_half.items():
        widest = max(half)
        if 2 * widest > cell_size:
            raise ValueError(f"cell_size={cell_size} m is too small for the {name}: it is "
                             f"{2 * widest:.3f} m across, so a cell must be at least {2 * widest:.3f} m")
        if widest + robot > cell_size:
            raise ValueError(f"cell_size={cell_size} m is too small: a robot (reaching {robot:.3f} m) in the "
                             f"next cell would touch the {name} (half extent {widest:.3f} m); a cell must "
                             f"be at least {widest + robot:.3f} m")
