"""The paper's 72 scenarios and scenario files (TOML) for new worlds and goals.

The 72 come from the paper's project site, in its order (``data/scenarios_72.csv``): 1-36
give the robots different physical goals, 37-72 the same one; yellow's social goal changes
in blocks of six and red's cycles inside each block. The site leaves some landmarks blank
and names no objects; our choices (docs/MODEL.md):

- different goals: yellow brings the **axe**, red brings the **log**; in the default layout
  red starts nearer the axe and yellow nearer the log, so an exchange pays off. A blank
  landmark pair becomes yellow -> tree, red -> construction site.
- same goal: both bring the **bucket** to the **tree**.
"""

from __future__ import annotations

import csv
import difflib
import tomllib
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal, check_level
from socialmdp.world.layout import Layout, builtin_layout, load_layout

DEFAULT_LEVELS = (2, 2)
DEFAULT_STEPS = 30
DIFFERENT_OBJECTS = ("axe", "log")
BLANK_LANDMARKS = ("tree", "construction_site")
SAME_GOAL = PhysicalGoal(landmark="tree", obj="bucket")
DEMO_SCENARIOS: dict[str, int] = {
    "neutral": 6,
    "cooperation": 7,
    "conflict": 14,
    "competition": 57,
    "coercion": 66,
    "exchange": 35,
}
"""One paper scenario per interaction for ``make demo``, chosen so that each video shows its label: the
selection of `socialmdp.stimuli.selection` (``socialmdp select``) on the default layout with the demo's
planner, seed and steps. Per interaction it takes the first scenario, both robots holding the interaction
ranked before one robot with a neutral partner, whose every social robot shows its signature over the
demo's steps. Competition is the same-goal 57 (in 21 yellow neither hinders nor helps within 10 steps);
coercion is 66, yellow coercing a neutral red (in 28, 64, 4, 30 and 40 it does not show). No scenario
shows an exchange, which needs both robots (in 35 and 71 red helps and yellow does not answer), nor does
any of 50 seeded random layouts, so the exchange video is the one label rendered with the robots told each
other's type (`DEMO_KNOWN_TYPES`).
tests/test_demo_signatures.py checks both the selection and each robot's verdict."""
DEMO_KNOWN_TYPES: frozenset[str] = frozenset({"exchange"})
"""The demo's labels whose video is rendered with ``PlannerConfig(known_types=True)``: each robot told the
other's true type, nothing inferred (not the paper's model). With inference no scenario of the paper's
layout, and none of 50 seeded random layouts, shows a visible exchange over the demo's steps; told each
other's type, both robots of 35 push the other's object toward its landmark (steps 1-3) and then take their
own (docs/SIGNATURES.md, "Selecting stimuli"). The video's stem says ``known_types``."""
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
        steps: Episode length in discrete steps.
        same_goal: Whether both robots have the same physical goal.
    """

    number: int
    name: str
    layout: Layout
    yellow: AgentType
    red: AgentType
    levels: tuple[int, int] = DEFAULT_LEVELS
    steps: int = DEFAULT_STEPS

    @property
    def same_goal(self) -> bool:
        return self.yellow.goal == self.red.goal

    def with_levels(self, yellow: int | None = None, red: int | None = None) -> Scenario:
        levels = (self.levels[0] if yellow is None else yellow, self.levels[1] if red is None else red)
        for who, lv in zip(("yellow", "red"), levels):
            check_level(lv, f"{who} level")
        return replace(self, levels=levels)

    def describe(self) -> str:
        return (f"#{self.number:02d} yellow: {self.yellow.social.value:<11} {self.yellow.goal.label:<24}"
                f" red: {self.red.social.value:<11} {self.red.goal.label:<24} levels {self.levels}")


def paper_scenarios(layout: Layout | None = None) -> list[Scenario]:
    """The 72 scenarios, in the paper's order, on ``layout`` (default: the default layout)."""
    layout = builtin_layout("default") if layout is None else layout
    text = (resources.files("socialmdp.scenarios") / "data" / "scenarios_72.csv").read_text()
    out = []
    for row in csv.DictReader(text.splitlines()):
        n = int(row["scenario"])
        if row["physical_goals"] == "same":
            gy = gr = SAME_GOAL
        else:
            ly = row["yellow_landmark"] or BLANK_LANDMARKS[0]
            lr = row["red_landmark"] or BLANK_LANDMARKS[1]
            gy = PhysicalGoal(ly, DIFFERENT_OBJECTS[0])
            gr = PhysicalGoal(lr, DIFFERENT_OBJECTS[1])
        yellow = AgentType(gy, SocialGoal.parse(row["yellow_social"]))
        red = AgentType(gr, SocialGoal.parse(row["red_social"]))
        for t in (yellow, red):
            t.goal.validate(layout)
        levels = (check_level(int(row["yellow_level"]), f"scenario {n} yellow_level"),
                  check_level(int(row["red_level"]), f"scenario {n} red_level"))
        out.append(Scenario(n, f"scenario {n:02d}", layout, yellow, red, levels))
    return out


def paper_scenario(number: int, layout: Layout | None = None) -> Scenario:
    """Scenario ``number`` (1-72) of the paper."""
    if not 1 <= number <= 72:
        raise ValueError(f"scenario must be between 1 and 72, got {number}")
    return paper_scenarios(layout)[number - 1]


def _field(table: dict, key: str, kind: type, where: str, default=None):
    if key not in table:
        if default is None:
            raise ValueError(f"{where}: missing field {key!r}")
        return default
    value = table[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise ValueError(f"{where}: field {key!r} must be {kind.__name__}, got {value!r}")
    return value


FILE_FIELDS = ("name", "layout", "steps", "yellow", "red")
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

    An object goal is unreachable when no robot can push the object onto the landmark
    (`socialmdp.world.pushing.pushable_cells`); a reach goal when no floor path joins the robot and the
    landmark. The planner would then no-op the whole episode without a word, so the CLI warns at start.
    """
    from socialmdp.world.grid import UNREACHABLE, distance_matrix
    from socialmdp.world.pushing import pushable_cells

    layout = scenario.layout
    out = []
    for k, (who, kind) in enumerate(zip(("yellow", "red"), (scenario.yellow, scenario.red))):
        goal = kind.goal
        target = layout.landmark_cell(goal.landmark)
        if goal.obj is None:
            if distance_matrix(layout)[layout.agent_cells[k], target] >= UNREACHABLE:
                out.append(f"{who}'s goal {goal.label!r} cannot be reached: no path to the {goal.landmark}")
        elif not pushable_cells(layout, layout.object_index(goal.obj))[target]:
            out.append(f"{who}'s goal {goal.label!r} cannot be reached: no robot can push the {goal.obj} "
                       f"onto the {goal.landmark} in layout {layout.name!r}")
    return out


def load_scenario_file(path: str | Path) -> Scenario:
    """Read a scenario TOML file.

    Format::

        name = "help at the tree"
        layout = "default"            # a built-in layout name, or a map file relative to this file
        steps = 30
        [yellow]
        goal = "axe->tree"            # "object->landmark" or "reach->landmark"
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
    layout_ref = _field(data, "layout", str, where, "default")
    map_path = path.parent / layout_ref
    try:
        layout = load_layout(map_path) if map_path.suffix == ".txt" else builtin_layout(layout_ref)
    except ValueError as e:
        raise ValueError(f"{where}: field 'layout' = {layout_ref!r}: {e}") from None
    steps = _field(data, "steps", int, where, DEFAULT_STEPS)
    if not 1 <= steps <= MAX_STEPS:
        raise ValueError(f"{where}: field 'steps' must be in 1..{MAX_STEPS}, got {steps}")
    types, levels = [], []
    for who in ("yellow", "red"):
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
        level = _field(table, "level", int, w, DEFAULT_LEVELS[len(levels)])
        check_level(level, f"{w} field 'level'")
        types.append(AgentType(goal, social))
        levels.append(level)
    name = _field(data, "name", str, where, path.stem)
    return Scenario(0, name, layout, types[0], types[1], (levels[0], levels[1]), steps)
