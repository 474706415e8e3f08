"""What a robot can want: the paper's objects and landmarks, physical goals, social goals, agent types.

These types are shared by the world (its freeze detector), the rewards, the planner and the observers, so
they sit below all of them; `socialmdp.rewards` and `socialmdp.world.layout` re-export them.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from socialmdp.world.layout import Layout

# Canonical orders, so that state vectors and goal lists do not depend on map reading order.
OBJECT_ORDER = ("axe", "log", "bucket")
LANDMARK_ORDER = ("construction_site", "tree")
LANDMARK_OBJECTS: dict[str, tuple[str, ...]] = {"construction_site": ("axe", "log"), "tree": ("bucket",)}
"""What each landmark wants, as the paper's videos show it: the construction site the axe and the log,
the tree the water bucket. A physical goal named by a landmark is its objects delivered beside it."""


class SocialGoal(enum.Enum):
    """The five interactions of microsociology, plus none ("neutral" in the scenario table)."""

    NONE = "neutral"
    COOPERATION = "cooperation"
    CONFLICT = "conflict"
    COMPETITION = "competition"
    COERCION = "coercion"
    EXCHANGE = "exchange"

    @classmethod
    def parse(cls, text: str) -> SocialGoal:
        key = text.strip().lower()
        if key in ("none", ""):
            return cls.NONE
        for g in cls:
            if g.value == key:
                return g
        raise ValueError(f"unknown social goal {text!r} (known: {[g.value for g in cls]} or 'none')")


SOCIAL_GOALS = tuple(SocialGoal)


@dataclass(frozen=True, order=True)
class PhysicalGoal:
    """A physical goal: every object of ``objects`` delivered beside ``landmark`` (on a free cell next to
    it); with no objects, reach ``landmark`` (stand beside it).

    The paper's goals are named by a landmark, which names its objects (`LANDMARK_OBJECTS`: the tree
    the water bucket, the construction site the axe and the log): `PhysicalGoal.of_landmark`. A goal of
    one object, ``"axe->tree"``, and a reach goal, ``"reach->tree"``, stay possible in scenario files.
    ``objects`` is kept in `OBJECT_ORDER`; a single name is accepted for one object, None for none.
    """

    landmark: str
    objects: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        objects = () if self.objects is None else (self.objects,) if isinstance(self.objects, str) \
            else tuple(self.objects)
        unknown = [o for o in objects if o not in OBJECT_ORDER]
        if unknown:
            raise ValueError(f"physical goal: unknown object {unknown[0]!r} (known: {list(OBJECT_ORDER)})")
        if len(set(objects)) != len(objects):
            raise ValueError(f"physical goal: an object is named twice in {list(objects)}")
        object.__setattr__(self, "objects", tuple(o for o in OBJECT_ORDER if o in objects))

    @classmethod
    def of_landmark(cls, landmark: str) -> PhysicalGoal:
        """The goal a landmark names: its objects (`LANDMARK_OBJECTS`) beside it."""
        if landmark not in LANDMARK_OBJECTS:
            raise ValueError(f"unknown landmark {landmark!r} (known: {list(LANDMARK_OBJECTS)})")
        return cls(landmark, LANDMARK_OBJECTS[landmark])

    @property
    def obj(self) -> str | None:
        """The one object of a one-object goal, None for a reach goal.

        Raises:
            ValueError: for a goal of several objects (use `objects` or `parts`).
        """
        if len(self.objects) > 1:
            raise ValueError(f"goal {self.label!r} has several objects {list(self.objects)}: use .parts")
        return self.objects[0] if self.objects else None

    @property
    def parts(self) -> tuple[PhysicalGoal, ...]:
        """One goal per object (a reach goal is its own one part): r(g) is the sum of its parts' r."""
        if len(self.objects) <= 1:
            return (self,)
        return tuple(PhysicalGoal(self.landmark, (o,)) for o in self.objects)

    @property
    def names_landmark(self) -> bool:
        """Whether this is the goal its landmark names (the paper's kind of goal)."""
        return self.objects == LANDMARK_OBJECTS.get(self.landmark)

    @property
    def label(self) -> str:
        if self.names_landmark:
            return self.landmark
        if not self.objects:
            return f"reach->{self.landmark}"
        return f"{'+'.join(self.objects)}->{self.landmark}"

    @classmethod
    def parse(cls, text: str) -> PhysicalGoal:
        """Parse ``"tree"`` (a landmark's goal), ``"axe->tree"``, ``"axe+log->construction_site"`` or
        ``"reach->tree"``."""
        if "->" not in text:
            name = text.strip()
            if name in LANDMARK_OBJECTS:
                return cls.of_landmark(name)
            raise ValueError(f"physical goal {text!r} must be a landmark ({', '.join(LANDMARK_OBJECTS)}), "
                             "'object->landmark' or 'reach->landmark'")
        what, landmark = (p.strip() for p in text.split("->", 1))
        objects = () if what == "reach" else tuple(o.strip() for o in what.split("+"))
        return cls(landmark=landmark, objects=objects)

    def validate(self, layout: Layout) -> None:
        layout.landmark_cell(self.landmark)
        for o in self.objects:
            layout.object_index(o)

    def arrival(self, layout: Layout) -> tuple[int, ...]:
        """The cells on which the goal's objects stand delivered (`Layout.object_beside` its landmark), or,
        for a reach goal, on which the robot stands beside it (`Layout.beside`)."""
        cell = layout.landmark_cell(self.landmark)
        return layout.object_beside(cell) if self.objects else layout.beside(cell)

    def met(self, layout: Layout, cells: np.ndarray, agent: int) -> np.ndarray:
        """Bool ``[N]``: is the goal met in the states ``cells [N, E]``: every object on its `arrival`
        cells (a reach goal: robot ``agent``)."""
        beside = np.array(self.arrival(layout))
        cells = np.asarray(cells)
        columns = [2 + layout.object_index(o) for o in self.objects] or [agent]
        return np.isin(cells[:, columns], beside).all(axis=1)

    def contends(self, other: PhysicalGoal) -> bool:
        """Can this goal and ``other`` not both hold? An object wanted beside two landmarks."""
        return bool(set(self.objects) & set(other.objects)) and self.landmark != other.landmark


@dataclass(frozen=True)
class AgentType:
    """What a robot wants: its physical goal and its social goal toward the other robot."""

    goal: PhysicalGoal
    social: SocialGoal = SocialGoal.NONE
