"""The paper's 72 scenarios and scenario files (TOML) for new worlds and goals.

The 72 come from the paper's project site, in its order (``data/paper/scenarios_72.csv``, read from its
videos and its table; ``data/paper/README.md``): 1-36 give the robots different physical goals, 37-72 the
same one; yellow's social goal changes in blocks of six and red's cycles inside each block. Each scenario
starts from its own arrangement on the paper's 11 x 11 lattice (``data/paper/arrangements/S{N}.txt``, 29
distinct ones; S52 with yellow at level 1 starts from ``S52_level1.txt``), and each goal is a landmark
with its objects (the tree: the water bucket; the construction site: the axe and the log). Episodes run
until every goal is met, at most `PAPER_STEP_CAP` steps.
"""

from __future__ import annotations

import csv
import difflib
import tomllib
from dataclasses import dataclass, replace
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal, check_level
from socialmdp.world.layout import Layout, builtin_layout, load_layout, parse_layout

DEFAULT_LEVELS = (2, 2)
DEFAULT_STEPS = 30
PAPER_STEP_CAP = 75
"""The most steps a paper scenario runs before it is cut: its episodes run until every goal is met, which
took the paper's videos 13 to 74 steps (median 34); an episode a hinderer keeps from its end stops here."""
DEMO_SCENARIOS: dict[str, int] = {
    "neutral": 6,
    "cooperation": 1,
    "conflict": 14,
    "competition": 3,
    "coercion": 4,
    "exchange": 35,
}
"""One paper scenario per interaction for ``make demo``: the selection of `socialmdp.stimuli.selection`
(``socialmdp select``) on the paper's world (each scenario on its own arrangement) with the demo's planner,
seed and steps. Per interaction it takes the first scenario, both robots holding the interaction ranked
before one robot with a neutral partner, whose every social robot shows its signature over the demo's steps.
Under the second round's defaults (docs/research/2026-12-23-paper-world-competition.md) every label shows:
cooperation is 1, red helping a neutral yellow (in 7 and 43 one of the two cooperators acts as when
neutral); conflict is 14, both in conflict (50 with the objects kept off the outer ring, where 14 does not
show: docs/research/2026-12-24-paper-world-object-ring.md); competition is 3, red
against a neutral yellow (in 21 and 57 one competitor does not show); coercion is 4, red coercing a neutral
yellow (28 and 64 do not show); exchange is 35, both exchanging. tests/test_demo_signatures.py checks the
selection and each robot's verdict."""
DEMO_NOT_SHOWN: frozenset[str] = frozenset()
"""The demo's labels whose video does not show its label over the demo's steps: none under the second
round's defaults (coercion and exchange did not under the first: docs/SIGNATURES.md); a label listed here is
rendered from the first candidate and the check after rendering says so."""
DEMO_KNOWN_TYPES: frozenset[str] = frozenset()
"""The demo's labels whose video is rendered with ``PlannerConfig(known_types=True)``: each robot told the
other's true type, nothing inferred (not the paper's model). None now: on the project's old layout the
exchange showed only so; on the paper's world it shows neither way (told each other's type, yellow of 35
pushes red's objects toward the construction site, 6 times in 10 steps against 1 when neutral, but red
never pushes the bucket, over 10 steps or 30), so the demo's exchange is the paper's model, with inference,
and the check after rendering says it does not show (`DEMO_NOT_SHOWN`)."""
DEMO_STEPS = 10
"""Discrete steps of each demo video."""
MAX_STEPS = 500
"""Longest episode in discrete steps, in a file or on the command line (the paper's have 30; a step of the
10x10 world takes up to a second of planning, docs/RELIABILITY.md)."""


@dataclass(frozen=True)
class Scenario:
    """One scenario: a layout, both robots' types and levels, and an episode length.

    Attributes:
        number: The paper's scenario number (1-72), or 0 for a scenario file.
        name: A label.
        layout: The world.
        yellow: Yellow's type.
        red: Red's type.
        levels: ``(yellow_level, red_level)``.
        steps: Episode length in discrete steps (with ``until_done``, the most it may run).
        until_done: The episode ends as soon as the work is over (`work_over`): both robots' goals met, or
            what is left of them beyond either robot's reach.
        arrangements: ``((yellow level, layout), ...)``: where a scenario starts from another arrangement
            at some level of yellow (the paper's S52 at level 1); `with_levels` picks it.
    """

    number: int
    name: str
    layout: Layout
    yellow: AgentType
    red: AgentType
    levels: tuple[int, int] = DEFAULT_LEVELS
    steps: int = DEFAULT_STEPS
    until_done: bool = False
    arrangements: tuple[tuple[int, Layout], ...] = ()

    @property
    def same_goal(self) -> bool:
        return self.yellow.goal == self.red.goal

    def with_levels(self, yellow: int | None = None, red: int | None = None) -> Scenario:
        levels = (self.levels[0] if yellow is None else yellow, self.levels[1] if red is None else red)
        for who, lv in zip(("yellow", "red"), levels):
            check_level(lv, f"{who} level")
        layout = dict(self.arrangements).get(levels[0], self.layout)
        return replace(self, levels=levels, layout=layout)

    def goals_met(self, cells: tuple[int, ...]) -> bool:
        """Whether both robots' physical goals are met in the state ``cells``."""
        state = np.asarray(cells, dtype=np.int64)[None]
        return all(bool(t.goal.met(self.layout, state, k)[0]) for k, t in enumerate((self.yellow, self.red)))

    def work_over(self, cells: tuple[int, ...], whole_goals: bool = False) -> bool:
        """Whether no more of the work can be done from ``cells``: every goal met, or every unmet part of
        either goal beyond the reach of either robot (an object pushed against the lattice's edge, say,
        which no push brings back; `world.freezes.goal_completable`).

        With ``whole_goals`` a goal counts as a whole: once one of its parts is beyond reach, the rest of it
        is no work either. That is how r(g) sees a goal under one d for all its objects
        (`RewardParams.goal_distance` ``"joint"``, the default): an object no push can bring back leaves d
        without end and r(g) at 0, whatever becomes of the other object."""
        from socialmdp.world.freezes import goal_completable

        state = np.asarray(cells, dtype=np.int64)[None]
        here = tuple(int(c) for c in cells)
        units = [goal for k, t in enumerate((self.yellow, self.red))
                 for goal in ((t.goal,) if whole_goals else t.goal.parts)
                 if not goal.met(self.layout, state, k)[0]]
        return not any(goal_completable(self.layout, goal, here[k], here)
                       for goal in dict.fromkeys(units) for k in (0, 1))

    def describe(self) -> str:
        return (f"#{self.number:02d} yellow: {self.yellow.social.value:<11} {self.yellow.goal.label:<24}"
                f" red: {self.red.social.value:<11} {self.red.goal.label:<24} levels {self.levels}")


PAPER_DATA = resources.files("socialmdp.scenarios") / "data" / "paper"


@lru_cache(maxsize=128)
def arrangement(name: str, object_margin: int = 0) -> Layout:
    """One of the paper's arrangements (``"S1"``, ..., ``"S52_level1"``) as a layout, its objects kept
    ``object_margin`` cells off the edge (`Layout.object_margin`; the videos show
    `socialmdp.world.arrangements.PAPER_OBJECT_MARGIN`, not the default:
    docs/research/2026-12-24-paper-world-object-ring.md)."""
    path = PAPER_DATA / "arrangements" / f"{name}.txt"
    if not path.is_file():
        raise ValueError(f"no arrangement {name!r} of the paper's scenarios")
    return parse_layout(path.read_text(), name=name, object_margin=object_margin)


def paper_scenarios(layout: Layout | None = None, object_margin: int = 0) -> list[Scenario]:
    """The 72 scenarios, in the paper's order, each on its own arrangement (or all on ``layout``), both
    robots at level 2, each run until its goals are met (at most `PAPER_STEP_CAP` steps); the arrangements'
    objects kept ``object_margin`` cells off the edge (`arrangement`)."""
    return list(_paper_scenarios(layout, object_margin))


@lru_cache(maxsize=16)
def _paper_scenarios(layout: Layout | None, object_margin: int = 0) -> tuple[Scenario, ...]:
    """`paper_scenarios`, built once per layout and margin (the scenarios are immutable)."""
    out = []
    for row in csv.DictReader((PAPER_DATA / "scenarios_72.csv").read_text().splitlines()):
        n = int(row["scenario"])
        yellow, red = (AgentType(PhysicalGoal.of_landmark(row[f"{who}_landmark"]),
                                 SocialGoal.parse(row[f"{who}_social"])) for who in ("yellow", "red"))
        if layout is None:
            stem = Path(row["arrangement"]).stem
            here = arrangement(stem, object_margin)
            levels = tuple((lv, arrangement(f"{stem}_level{lv}", object_margin)) for lv in (1,)
                           if (PAPER_DATA / "arrangements" / f"{stem}_level{lv}.txt").is_file())
            arrangements = levels + ((DEFAULT_LEVELS[0], here),) if levels else ()
        else:
            here, arrangements = layout, ()
        for t in (yellow, red):
            t.goal.validate(here)
        out.append(Scenario(n, f"scenario {n:02d}", here, yellow, red, DEFAULT_LEVELS, PAPER_STEP_CAP,
                            until_done=True, arrangements=arrangements))
    return tuple(out)


def paper_scenario(number: int, layout: Layout | None = None, object_margin: int = 0) -> Scenario:
    """Scenario ``number`` (1-72) of the paper (``object_margin``: `paper_scenarios`)."""
    if not 1 <= number <= 72:
        raise ValueError(f"scenario must be between 1 and 72, got {number}")
    return paper_scenarios(layout, object_margin)[number - 1]


def _field(table: dict, key: str, kind: type, where: str, default=None):
    if key not in table:
        if default is None:
            raise ValueError(f"{where}: missing field {key!r}")
        return default
    value = table[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise ValueError(f"{where}: field {key!r} must be {kind.__name__}, got {value!r}")
    return value


FILE_FIELDS = ("name", "layout", "object_margin", "steps", "until_done", "yellow", "red")
"""Top-level fields of a scenario file."""
AGENT_FIELDS = ("goal", "social", "level")
"""Fields of a scenario file's ``[yellow]`` and ``[red]`` tables."""


def _refuse_unknown(table: dict, known: tuple[str, ...], where: str) -> None:
    """A misspelled key would be ignored silently (``socail`` left the robot neutral): refuse it, by name."""
    extra = sorted(set(table) - set(known))
    if extra:
        close = difflib.get_close_matches(extra[0], known, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(f"{where}: unknown field {extra[0]!r} (known: {list(known)}){hint}")


def unreachable_goals(scenario: Scenario) -> list[str]:
    """What the robots cannot achieve from the start, one line each (empty when every goal is reachable).

    An object goal is unreachable when no robot can push one of its objects beside the landmark
    (`socialmdp.world.pushing.pushable_cells`); a reach goal when no floor path joins the robot and the
    landmark. The planner would then no-op the whole episode without a word, so the CLI warns at start.
    """
    from socialmdp.world.grid import UNREACHABLE, distance_to_adjacent
    from socialmdp.world.pushing import pushable_cells

    layout = scenario.layout
    out = []
    for k, (who, kind) in enumerate(zip(("yellow", "red"), (scenario.yellow, scenario.red))):
        goal = kind.goal
        target = layout.landmark_cell(goal.landmark)
        beside = list(layout.object_beside(target))
        if not goal.objects:
            if distance_to_adjacent(layout)[layout.agent_cells[k], target] >= UNREACHABLE:
                out.append(f"{who}'s goal {goal.label!r} cannot be reached: no path to the {goal.landmark}")
        for o in goal.objects:
            if not pushable_cells(layout, layout.object_index(o))[beside].any():
                out.append(f"{who}'s goal {goal.label!r} cannot be reached: no robot can push the {o} "
                           f"beside the {goal.landmark} in layout {layout.name!r}")
    return out


def load_scenario_file(path: str | Path) -> Scenario:
    """Read a scenario TOML file.

    Format::

        name = "help at the tree"
        layout = "S35"                # a paper arrangement (S1..S72), a built-in layout, or a map file
        object_margin = 1             # rows and columns along the edge objects never enter (default 0;
                                      # 1 is what the paper's videos show)
        steps = 75
        until_done = true             # end as soon as both goals are met (default false: run every step)
        [yellow]
        goal = "tree"                 # a landmark's goal, "object->landmark" or "reach->landmark"
        social = "cooperation"        # neutral, cooperation, conflict, competition, coercion, exchange
        level = 2
        [red]
        goal = "log->construction_site"
        social = "neutral"
        level = 1

    Raises:
        ValueError: naming the field and the value that is wrong.
    """
    path = Path(path)
    if not path.is_file():
        problem = "is not a file" if path.exists() else "does not exist"
        raise ValueError(f"scenario file {str(path)!r} {problem}")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not UTF-8 text (byte {e.start})") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{path}: not valid TOML: {e}") from None
    where = str(path)
    _refuse_unknown(data, FILE_FIELDS, where)
    layout = _file_layout(data, path, where)
    steps = _field(data, "steps", int, where, DEFAULT_STEPS)
    until_done = _field(data, "until_done", bool, where, False)
    if not 1 <= steps <= MAX_STEPS:
        raise ValueError(f"{where}: field 'steps' must be in 1..{MAX_STEPS}, got {steps}")
    (yellow, y_level), (red, r_level) = (_file_agent(data, who, layout, where, default)
                                         for who, default in zip(("yellow", "red"), DEFAULT_LEVELS,
                                                                 strict=True))
    name = _field(data, "name", str, where, path.stem)
    return Scenario(0, name, layout, yellow, red, (y_level, r_level), steps, until_done)


def _file_layout(data: dict[str, Any], path: Path, where: str) -> Layout:
    """A scenario file's ``layout`` (a map file beside it, or a name) with its ``object_margin``."""
    layout_ref = _field(data, "layout", str, where, "default")
    map_path = path.parent / layout_ref
    try:
        layout = load_layout(map_path) if map_path.suffix == ".txt" else _named_layout(layout_ref)
    except ValueError as e:
        raise ValueError(f"{where}: field 'layout' = {layout_ref!r}: {e}") from None
    if "object_margin" in data:
        margin = _field(data, "object_margin", int, where)
        try:
            layout = layout.with_object_margin(margin)
        except ValueError as e:
            raise ValueError(f"{where}: field 'object_margin' = {margin!r}: {e}") from None
    return layout


def _file_agent(data: dict[str, Any], who: str, layout: Layout, where: str,
                default_level: int) -> tuple[AgentType, int]:
    """A scenario file's ``[yellow]`` or ``[red]`` table: the robot's type and level."""
    table = _field(data, who, dict, where)
    w = f"{where}: [{who}]"
    _refuse_unknown(table, AGENT_FIELDS, w)
    goal_text = _field(table, "goal", str, w)
    try:
        goal = PhysicalGoal.parse(goal_text)
        goal.validate(layout)
    except ValueError as e:
        raise ValueError(f"{w} field 'goal' = {goal_text!r}: {e}") from None
    social_text = _field(table, "social", str, w, "neutral")
    try:
        social = SocialGoal.parse(social_text)
    except ValueError as e:
        raise ValueError(f"{w} field 'social' = {social_text!r}: {e}") from None
    level = _field(table, "level", int, w, default_level)
    check_level(level, f"{w} field 'level'")
    return AgentType(goal, social), level


def _named_layout(name: str) -> Layout:
    """A built-in layout or one of the paper's arrangements, by name."""
    if (PAPER_DATA / "arrangements" / f"{name}.txt").is_file():
        return arrangement(name)
    try:
        return builtin_layout(name)
    except ValueError as e:
        raise ValueError(f"{e}, nor a paper arrangement (S1 .. S72)") from None
