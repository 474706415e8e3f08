"""Grid layouts read from ASCII maps: walls, landmarks, and where each robot and object starts.

A map is a rectangle of one-character cells, one text row per grid row (row 0 at the top):

    .  floor              #  wall
    Y  yellow robot       R  red robot
    A  axe                L  log               B  water bucket
    C  construction site  T  tree

Walls (``#``: walls, or the paper's cones) and landmarks are impassable: no robot or object ever
enters them, as in the paper's videos. An object is delivered to a landmark when it stands on a
cell next to it (`Layout.object_beside`). A layout may also keep objects off its outer rows and columns
(`Layout.object_margin`; the paper's videos never show an object on the outer ring, a margin of 1 that is
measured but not the default); robots go everywhere but walls and landmarks. Robots and objects start
on floor cells. Each entity appears at most once; both robots, at least one object and at least one
landmark are required. Maps may have any size. Lines starting with ``;`` are comments.

Cells are indexed row-major, ``cell = row * width + col``, everywhere in the package.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np

from socialmdp.goals import LANDMARK_OBJECTS as LANDMARK_OBJECTS  # its owner; imported from here too
from socialmdp.goals import LANDMARK_ORDER, OBJECT_ORDER
from socialmdp.world.grid import free_neighbours
from socialmdp.world.pushing import pushable_cells

AGENTS = ("yellow", "red")
AGENT_SYMBOLS = {"Y": "yellow", "R": "red"}
OBJECT_SYMBOLS = {"A": "axe", "L": "log", "B": "bucket"}
LANDMARK_SYMBOLS = {"C": "construction_site", "T": "tree"}
FLOOR, WALL = ".", "#"
MAX_CELLS = 400
"""Most cells of a map (e.g. 20x20; the paper's is 10x10). The planner's first decision grows with the cells
squared and more: 5 s at 10x10, 19 s and 0.36 GB at 20x20, 40 s and 0.58 GB at 24x24 (docs/RELIABILITY.md)."""


@dataclass(frozen=True)
class Layout:
    """An immutable grid world: static walls and landmarks, initial cells of robots and objects.

    Attributes:
        height: Number of rows.
        width: Number of columns.
        walls: Row-major flags, ``len == height * width``; True where a wall stands.
        agent_cells: Start cell of ``(yellow, red)``.
        objects: Object names present, in ``OBJECT_ORDER``.
        object_cells: Start cell of each object, aligned with ``objects``.
        landmarks: Landmark names present, in ``LANDMARK_ORDER``.
        landmark_cells: Cell of each landmark, aligned with ``landmarks``.
        name: A label for messages and file names.
        object_margin: How many rows and columns along the lattice's edge objects never enter (robots
            do; `object_layout`): 0 by default; the paper's videos show 1
            (`socialmdp.world.arrangements.PAPER_OBJECT_MARGIN`, not the default).
    """

    height: int
    width: int
    walls: tuple[bool, ...] = field(repr=False)
    agent_cells: tuple[int, int]
    objects: tuple[str, ...]
    object_cells: tuple[int, ...]
    landmarks: tuple[str, ...]
    landmark_cells: tuple[int, ...]
    name: str = "layout"
    object_margin: int = 0

    @property
    def n_cells(self) -> int:
        return self.height * self.width

    @property
    def n_entities(self) -> int:
        """Entities in a state vector: the two robots, then the objects."""
        return 2 + len(self.objects)

    @property
    def entity_names(self) -> tuple[str, ...]:
        return AGENTS + self.objects

    @cached_property
    def wall_mask(self) -> np.ndarray:
        """Bool array ``[n_cells]``, True on walls (``#``: what a scene draws as a wall or a cone)."""
        return np.array(self.walls, dtype=bool)

    @cached_property
    def blocked_mask(self) -> np.ndarray:
        """Bool array ``[n_cells]``, True where nothing may stand: walls and landmark cells."""
        mask = self.wall_mask.copy()
        mask[list(self.landmark_cells)] = True
        mask.setflags(write=False)
        return mask

    @cached_property
    def object_layout(self) -> Layout:
        """The layout the objects move on: this one with walls on the cells within `object_margin` of the
        lattice's edge, which objects never enter (itself when the margin is 0). Every rule of an object
        (where a push may send it, its way to a landmark, where it stands delivered) reads this layout;
        the robots' rules read the layout itself."""
        if self.object_margin == 0:
            return self
        rows, cols = np.divmod(np.arange(self.n_cells), self.width)
        m = self.object_margin
        ring = (rows < m) | (rows >= self.height - m) | (cols < m) | (cols >= self.width - m)
        return replace(self.with_walls(np.flatnonzero(ring)), object_margin=0)

    def beside(self, cell: int) -> tuple[int, ...]:
        """The free cells (not blocked) next to ``cell``: where a robot stands beside it."""
        return tuple(int(n) for n in free_neighbours(self)[int(cell)] if n >= 0)

    def object_beside(self, cell: int) -> tuple[int, ...]:
        """The cells next to ``cell`` an object may stand on (`object_layout`): where an object stands
        delivered when ``cell`` is a landmark's."""
        return self.object_layout.beside(cell)

    def landmark_beside(self, cell: int) -> str | None:
        """The landmark beside which an object on ``cell`` stands delivered (`object_beside`; the first in
        `LANDMARK_ORDER`), or None."""
        for name, lm in zip(self.landmarks, self.landmark_cells):
            if int(cell) in self.object_beside(lm):
                return name
        return None

    def with_walls(self, cells: Iterable[int]) -> Layout:
        """The same layout with walls also on ``cells`` (e.g. where something stands that a lone robot's
        plan must go round)."""
        walls = list(self.walls)
        for c in cells:
            walls[int(c)] = True
        return replace(self, walls=tuple(walls))

    def with_object_margin(self, margin: int) -> Layout:
        """The same layout with objects kept ``margin`` cells off its edge (`object_margin`), checked as
        `parse_layout` checks it."""
        if isinstance(margin, bool) or not isinstance(margin, int) or margin < 0:
            raise ValueError(f"layout {self.name!r}: object_margin={margin!r} must be a whole number >= 0")
        out = replace(self, object_margin=margin)
        _check_object_margin(out)
        _check_landmarks_reachable(out)
        return out

    def initial_cells(self) -> tuple[int, ...]:
        """The start state as cells ``(yellow, red, *objects)``."""
        return self.agent_cells + self.object_cells

    def rowcol(self, cell: int) -> tuple[int, int]:
        return divmod(int(cell), self.width)

    def cell(self, row: int, col: int) -> int:
        return row * self.width + col

    def object_index(self, name: str) -> int:
        if name not in self.objects:
            raise ValueError(f"object {name!r} is not in layout {self.name!r} (has {list(self.objects)})")
        return self.objects.index(name)

    def landmark_cell(self, name: str) -> int:
        if name not in self.landmarks:
            raise ValueError(f"landmark {name!r} is not in layout {self.name!r} (has {list(self.landmarks)})")
        return self.landmark_cells[self.landmarks.index(name)]

    def render(self, cells: tuple[int, ...] | None = None) -> str:
        """ASCII picture of a state (default: the start), in the map's own symbols."""
        cells = self.initial_cells() if cells is None else tuple(int(c) for c in cells)
        grid = [WALL if w else FLOOR for w in self.walls]
        for name, c in zip(self.landmarks, self.landmark_cells):
            grid[c] = _symbol_of(LANDMARK_SYMBOLS, name).lower()
        for name, c in zip(self.entity_names, cells):
            grid[c] = _symbol_of({**AGENT_SYMBOLS, **OBJECT_SYMBOLS}, name)
        rows = ["".join(grid[r * self.width:(r + 1) * self.width]) for r in range(self.height)]
        return "\n".join(rows)


def _symbol_of(table: dict[str, str], name: str) -> str:
    return next(s for s, n in table.items() if n == name)


def parse_layout(text: str, name: str = "layout", object_margin: int = 0) -> Layout:
    """Parse an ASCII map (see the module docstring) into a `Layout`, whose objects never enter the
    ``object_margin`` rows and columns along its edge (`Layout.object_margin`).

    Raises:
        ValueError: naming the row, the column and the symbol, for an unknown symbol, a
            doubled entity, a ragged map; naming the entity for a missing one or one that starts within
            the object margin; naming the landmark when no object can be pushed onto it.
    """
    rows = [line.rstrip("\n") for line in text.splitlines()]
    rows = [r.strip() for r in rows if r.strip() and not r.strip().startswith(";")]
    if not rows:
        raise ValueError(f"layout {name!r}: the map is empty")
    for r, line in enumerate(rows):
        if any(ch.isspace() for ch in line):
            raise ValueError(f"layout {name!r}: row {r} ({line!r}) has spaces between its symbols; write one "
                             f"character per cell, no spaces, e.g. {''.join(line.split())!r}")
    if len(rows) * max(map(len, rows)) > MAX_CELLS:
        raise ValueError(f"layout {name!r}: {len(rows)}x{max(map(len, rows))} cells is more than the "
                         f"{MAX_CELLS} a map may have (e.g. 20x20): planning would take minutes per step")
    width = len(rows[0])
    walls: list[bool] = []
    found: dict[str, int] = {}
    symbols = {**AGENT_SYMBOLS, **OBJECT_SYMBOLS, **LANDMARK_SYMBOLS}
    for r, line in enumerate(rows):
        if len(line) != width:
            raise ValueError(
                f"layout {name!r}: row {r} has {len(line)} columns, row 0 has {width}")
        for c, ch in enumerate(line):
            walls.append(ch == WALL)
            if ch in (FLOOR, WALL):
                continue
            if ch not in symbols:
                raise ValueError(
                    f"layout {name!r}: unknown symbol {ch!r} at row {r}, column {c} "
                    f"(known: {''.join(sorted(symbols))}{FLOOR}{WALL})")
            entity = symbols[ch]
            if entity in found:
                r0, c0 = divmod(found[entity], width)
                raise ValueError(
                    f"layout {name!r}: symbol {ch!r} ({entity}) at row {r}, column {c} "
                    f"appears again (first at row {r0}, column {c0})")
            found[entity] = r * width + c
    for agent in AGENTS:
        if agent not in found:
            raise ValueError(f"layout {name!r}: missing the {agent} robot "
                             f"(symbol {_symbol_of(AGENT_SYMBOLS, agent)!r})")
    objects = tuple(o for o in OBJECT_ORDER if o in found)
    landmarks = tuple(lm for lm in LANDMARK_ORDER if lm in found)
    if not objects:
        raise ValueError(f"layout {name!r}: no object (symbols {''.join(OBJECT_SYMBOLS)})")
    if not landmarks:
        raise ValueError(f"layout {name!r}: no landmark (symbols {''.join(LANDMARK_SYMBOLS)})")
    layout = Layout(
        height=len(rows), width=width, walls=tuple(walls),
        agent_cells=(found["yellow"], found["red"]),
        objects=objects, object_cells=tuple(found[o] for o in objects),
        landmarks=landmarks, landmark_cells=tuple(found[lm] for lm in landmarks),
        name=name)
    return layout.with_object_margin(object_margin)


def _check_object_margin(layout: Layout) -> None:
    """No object may start where objects never go: within `Layout.object_margin` of the edge."""
    inside = layout.object_layout
    for obj, cell in zip(layout.objects, layout.object_cells):
        if inside.blocked_mask[cell] and not layout.blocked_mask[cell]:
            r, c = layout.rowcol(cell)
            raise ValueError(f"layout {layout.name!r}: the {obj} starts at row {r}, column {c}, within "
                             f"object_margin={layout.object_margin} of the edge, where objects never go")


def _check_landmarks_reachable(layout: Layout) -> None:
    """Every landmark must have a cell beside it onto which some object can be pushed by some robot."""
    for lm, cell in zip(layout.landmarks, layout.landmark_cells):
        beside = list(layout.object_beside(cell))
        if not any(pushable_cells(layout, i)[beside].any() for i in range(len(layout.objects))):
            r, c = layout.rowcol(cell)
            sym = _symbol_of(LANDMARK_SYMBOLS, lm)
            raise ValueError(
                f"layout {layout.name!r}: landmark {sym!r} ({lm}) at row {r}, column {c} "
                "cannot be reached by any object")


def load_layout(path: str | Path) -> Layout:
    """Read a map file; the layout's name is the file's stem."""
    path = Path(path)
    if not path.is_file():
        problem = "is not a file" if path.exists() else "does not exist"
        raise ValueError(f"layout file {str(path)!r} {problem}")
    if path.stat().st_size > 1 << 20:  # a map of MAX_CELLS cells, with comments, is a few KB
        raise ValueError(f"layout file {str(path)!r} is {path.stat().st_size} bytes: not a map")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise ValueError(f"layout file {str(path)!r} is not UTF-8 text (byte {err.start})") from None
    return parse_layout(text, name=path.stem)


def builtin_layout(name: str = "default") -> Layout:
    """A layout shipped with the package (``socialmdp/world/layouts/<name>.txt``)."""
    files = resources.files("socialmdp.world") / "layouts"
    available = sorted(p.name[:-4] for p in files.iterdir() if p.name.endswith(".txt"))
    if name not in available:
        raise ValueError(f"no built-in layout {name!r} (available: {available})")
    return parse_layout((files / f"{name}.txt").read_text(), name=name)


def default_layout() -> Layout:
    """The project's first 10x10 layout (layouts/default.txt), for work off the paper's arrangements; the
    paper's 72 each start from their own 11x11 arrangement (`socialmdp.scenarios.arrangement`)."""
    return builtin_layout("default")
