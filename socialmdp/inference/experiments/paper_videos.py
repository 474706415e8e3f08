"""The project's runs held against the paper's published trajectories (its videos, read frame by frame).

The paper's trajectories of the odd-numbered scenarios ship as ``scenarios/data/paper/trajectories_odd.json``
(``{"S35level2": {"steps": [{"yellow": [r, c], "red": ..., "axe": ..., "log": ..., "bucket": ...}, ...]}}``,
step 0 the arrangement); the even half is held back by the project's owners. Per run, measured the same way
on both sides:

- **outcome**: for each object, the landmark it ends beside, or none;
- **labour**: for each robot, the set of objects it pushed at least once (a push: the object moves by one cell
  and the robot steps into the cell it left);
- **pushes by kind**: every push counted as the pusher's **own** (an object of its goal), its **partner**'s
  (of the other's goal only) or **idle** (of neither goal): where labour differs, whose objects the robots
  handle differently (over the published half the paper's robots push an idle object 7 times in 72 runs);
- **robot-steps by kind**: each robot's every step as a **push**, a **walk** (a move that pushes nothing) or
  a **wait** (it stays where it was): where the steps go when the episodes' lengths differ;
- **steps**: how many steps the episode took;
- **standstill**: the most consecutive steps in which nothing moves (`world.freezes.longest_standstill`):
  the paper's published runs never stand still for more than one step.

Over a set of scenarios, **identical groups**: pairs of scenarios whose trajectories are identical, here and
in the paper; recall and precision of our pairs against the paper's (over the scenarios both sides have).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from itertools import combinations
from pathlib import Path

import numpy as np

from socialmdp.atomic import write_csv_atomic, write_text_atomic
from socialmdp.goals import SOCIAL_GOALS
from socialmdp.inference.observers.observer import Episode
from socialmdp.run_store import RunStore
from socialmdp.scenarios import PAPER_DATA, Scenario, paper_scenario
from socialmdp.settings import Settings
from socialmdp.world.freezes import DEFAULT_K, HINDERING, Freeze, find_freezes, longest_standstill
from socialmdp.world.grid import ACTION_DELTAS
from socialmdp.world.layout import AGENTS, OBJECT_ORDER, Layout

Cell = tuple[int, int]
State = dict[str, Cell]
"""One discrete state: every entity's ``(row, column)``."""


Trajectories = Mapping[str, Sequence[State]]
"""The paper's runs: ``{"S35level2": [state, ...]}``, step 0 the arrangement."""


@lru_cache(maxsize=4)
def paper_trajectories(path: Path | None = None) -> dict[str, list[State]]:
    """The paper's trajectories in the site's format (`read_trajectories`): those of ``path``, or by
    default the published ones the project ships (the odd-numbered scenarios, both levels)."""
    if path is None:
        shipped = PAPER_DATA / "trajectories_odd.json"
        return read_trajectories(json.loads(shipped.read_text()), "the odd half")
    try:
        raw = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: not a readable JSON file of the paper's trajectories ({e})") from None
    return read_trajectories(raw, str(path))


def read_trajectories(raw: object, where: str) -> dict[str, list[State]]:
    """``{"S{N}level{L}": {"steps": [{"yellow": [r, c], "red": ..., "axe": ..., ...}, ...]}}`` (the format
    of ``trajectories_odd.json``; any subset of the 144 runs, such as the held-back even half) as
    `Trajectories`, each run checked: a known scenario and level, at least one step, every step the same
    entities (both robots among them), each at a cell ``[row, column]`` of whole numbers.

    Raises:
        ValueError: naming the run, the step and the field at fault.
    """
    if not isinstance(raw, dict) or not raw:
        raise ValueError(f"{where}: expected an object of runs {{\"S35level2\": {{\"steps\": [...]}}}}, "
                         f"got {type(raw).__name__}{' (empty)' if isinstance(raw, dict) else ''}")
    return {key: _read_run(key, run, f"{where}: {key}") for key, run in raw.items()}


def _read_run(key: str, run: object, where: str) -> list[State]:
    """One run of `read_trajectories`."""
    try:
        n, level = parse_run_key(key)
    except ValueError:
        raise ValueError(f"{where}: a run's name must be S{{N}}level{{L}}, e.g. S35level2") from None
    if not (1 <= n <= 72 and level in (1, 2)):
        raise ValueError(f"{where}: scenario {n} at yellow level {level} is not one of the paper's "
                         "(scenarios 1-72, levels 1 and 2)")
    steps = run.get("steps") if isinstance(run, dict) else None
    if not isinstance(steps, list) or not steps:
        raise ValueError(f"{where}: field 'steps' must be a non-empty list of states, got {steps!r:.60}")
    states = []
    for t, step in enumerate(steps):
        if not isinstance(step, dict) or not set(AGENTS) <= set(step) or set(step) != set(steps[0]):
            raise ValueError(f"{where}: steps[{t}] must name both robots and the entities of steps[0] "
                             f"({sorted(steps[0]) if isinstance(steps[0], dict) else steps[0]!r:.60}), "
                             f"got {step!r:.80}")
        bad = [name for name, rc in step.items() if not (isinstance(rc, list) and len(rc) == 2
                                                         and all(isinstance(x, int) for x in rc))]
        if bad:
            raise ValueError(f"{where}: steps[{t}].{bad[0]} must be a cell [row, column] of whole numbers, "
                             f"got {step[bad[0]]!r:.60}")
        states.append({name: (rc[0], rc[1]) for name, rc in step.items()})
    return states


def _or_published(paper: Trajectories | None) -> Trajectories:
    """``paper``, or the published trajectories (`paper_trajectories`) when it is None."""
    return paper_trajectories() if paper is None else paper


def run_key(scenario: int, yellow_level: int) -> str:
    """The site's name of a video: ``S{N}level{L}``, L yellow's level."""
    return f"S{scenario}level{yellow_level}"


def parse_run_key(key: str) -> tuple[int, int]:
    """``(scenario, yellow level)`` of a `run_key`."""
    n, level = key[1:].split("level")
    return int(n), int(level)


def run_scenario(key: str) -> Scenario:
    """The paper scenario a `run_key` names, with yellow at its level (and that level's arrangement)."""
    n, level = parse_run_key(key)
    return paper_scenario(n).with_levels(yellow=level)


def states_of(layout: Layout, cells: Sequence[Sequence[int]]) -> list[State]:
    """Our states (each ``(yellow, red, *objects)`` as cells, in the layout's entity order) as `State`s."""
    return [{name: layout.rowcol(c) for name, c in zip(layout.entity_names, state, strict=True)}
            for state in cells]


def outcome(layout: Layout, states: Sequence[State]) -> dict[str, str | None]:
    """For each object, the landmark its last cell stands beside (None: beside none)."""
    last = states[-1]
    return {o: layout.landmark_beside(layout.cell(*last[o])) for o in OBJECT_ORDER if o in last}


def pushes(states: Sequence[State]) -> list[tuple[str, str]]:
    """Every push ``(robot, object)``, in order: the robot moved into the cell the object left, the object
    one cell on."""
    objects = [o for o in OBJECT_ORDER if o in states[0]]
    return [(a, o) for before, after in zip(states, states[1:]) for o in objects if before[o] != after[o]
            for a in AGENTS if after[a] == before[o] and before[a] != after[a]]


def labour(states: Sequence[State]) -> dict[str, frozenset[str]]:
    """For each robot, the objects it pushed at least once (`pushes`)."""
    pushed: dict[str, set[str]] = {a: set() for a in AGENTS}
    for a, o in pushes(states):
        pushed[a].add(o)
    return {a: frozenset(v) for a, v in pushed.items()}


STEP_KINDS = ("push", "walk", "wait", "wait_done", "wait_hindering")


def step_kinds(states: Sequence[State], scenario: Scenario | None = None) -> dict[str, int]:
    """Every robot-step counted by `STEP_KINDS`: a push (`pushes`), a walk (a move that pushes nothing) or a
    wait (the robot stays in its cell, a bump included). Given the ``scenario``, two parts of the waits:
    ``wait_done``, the robot's own goal met (every object of it beside its landmark), and
    ``wait_hindering``, its goal open and its social goal conflict, competition or coercion."""
    moved = sum(before[a] != after[a] for before, after in zip(states, states[1:]) for a in AGENTS)
    pushed = len(pushes(states))
    out = {"push": pushed, "walk": moved - pushed, "wait": len(AGENTS) * (len(states) - 1) - moved}
    if scenario is None:
        return out
    cells = cells_of(scenario.layout, states)
    out["wait_done"] = out["wait_hindering"] = 0
    for k, agent in enumerate((scenario.yellow, scenario.red)):
        waits = cells[1:, k] == cells[:-1, k]                                     # [T]
        done = agent.goal.met(scenario.layout, cells[:-1], k)                     # [T], before each step
        out["wait_done"] += int((waits & done).sum())
        out["wait_hindering"] += int((waits & ~done).sum()) if agent.social in HINDERING else 0
    return out


PUSH_KINDS = ("own", "partner", "idle")


def push_kinds(states: Sequence[State], goals: Mapping[str, Sequence[str]]) -> dict[str, int]:
    """`pushes` counted by `PUSH_KINDS`, ``goals`` each robot's goal objects: an object of the pusher's own
    goal, of its partner's only, or of neither."""
    counts = dict.fromkeys(PUSH_KINDS, 0)
    for a, o in pushes(states):
        partner = AGENTS[1 - AGENTS.index(a)]
        counts["own" if o in goals[a] else "partner" if o in goals[partner] else "idle"] += 1
    return counts


def cells_of(layout: Layout, states: Sequence[State]) -> np.ndarray:
    """``[T + 1, E]`` cell indices of `State`s, in the layout's entity order (the inverse of `states_of`)."""
    return np.array([[layout.cell(*s[name]) for name in layout.entity_names] for s in states], dtype=np.int64)


def actions_of(states: Sequence[State]) -> np.ndarray:
    """``[T, 2]`` each robot's action at each step, read off its move (`world.grid.ACTION_DELTAS`): a
    robot that stays put no-ops (a bump into something looks the same)."""
    moves = np.array([[np.subtract(after[a], before[a]) for a in AGENTS]
                      for before, after in zip(states, states[1:])], dtype=np.int64).reshape(-1, 2, 2)
    match = (moves[:, :, None, :] == ACTION_DELTAS[None, None, :, :]).all(axis=-1)        # [T, 2, A]
    if not match.any(axis=-1).all():
        t, robot = np.argwhere(~match.any(axis=-1))[0]
        raise ValueError(f"step {t}: {AGENTS[robot]} moves by {moves[t, robot].tolist()}, not one cell")
    return match.argmax(axis=-1)


def paper_freezes(key: str, k: int = DEFAULT_K, paper: Trajectories | None = None) -> list[Freeze]:
    """The freezes, paces, cycles and blocking (`world.freezes.find_freezes`, the robots' social goals
    given) of the paper's run ``key`` (of ``paper``; default: the published ones), measured as the
    benchmarks measure ours."""
    scenario = run_scenario(key)
    states = _or_published(paper)[key]
    return find_freezes(scenario.layout, cells_of(scenario.layout, states), actions_of(states),
                        (scenario.yellow.goal, scenario.red.goal), k,
                        (scenario.yellow.social, scenario.red.social))


@dataclass(frozen=True)
class RunComparison:
    """One run of ours beside the paper's run of the same scenario and yellow level.

    Attributes:
        key: ``S{N}level{L}``.
        outcome: Ours, `outcome`.
        paper_outcome: The paper's.
        labour: Ours, `labour`.
        paper_labour: The paper's.
        steps: Our steps.
        paper_steps: The paper's.
        standstill: Our longest standstill (`world.freezes.longest_standstill`).
        paper_standstill: The paper's.
        pushes: Our pushes by kind (`push_kinds`).
        paper_pushes: The paper's.
        robot_steps: Our robot-steps by kind (`step_kinds`).
        paper_robot_steps: The paper's.
    """

    key: str
    outcome: Mapping[str, str | None]
    paper_outcome: Mapping[str, str | None]
    labour: Mapping[str, frozenset[str]]
    paper_labour: Mapping[str, frozenset[str]]
    steps: int
    paper_steps: int
    standstill: int = 0
    paper_standstill: int = 0
    pushes: Mapping[str, int] = field(default_factory=dict)
    paper_pushes: Mapping[str, int] = field(default_factory=dict)
    robot_steps: Mapping[str, int] = field(default_factory=dict)
    paper_robot_steps: Mapping[str, int] = field(default_factory=dict)

    @property
    def same_outcome(self) -> bool:
        return dict(self.outcome) == dict(self.paper_outcome)

    @property
    def same_labour(self) -> bool:
        return dict(self.labour) == dict(self.paper_labour)

    def row(self) -> dict[str, object]:
        """A CSV row."""
        def text(d: Mapping) -> str:
            return "; ".join(f"{k}:{'+'.join(sorted(v)) if isinstance(v, frozenset) else v}"
                             for k, v in d.items())
        return {"run": self.key, "same_outcome": int(self.same_outcome), "same_labour": int(self.same_labour),
                "steps": self.steps, "paper_steps": self.paper_steps, "standstill": self.standstill,
                "paper_standstill": self.paper_standstill, "outcome": text(self.outcome),
                "paper_outcome": text(self.paper_outcome), "labour": text(self.labour),
                "paper_labour": text(self.paper_labour), "pushes": text(self.pushes),
                "paper_pushes": text(self.paper_pushes), "robot_steps": text(self.robot_steps),
                "paper_robot_steps": text(self.paper_robot_steps)}


def compare_run(key: str, layout: Layout, ours: Sequence[State],
                paper: Sequence[State] | None = None) -> RunComparison:
    """Our states of run ``key`` beside the paper's (default: its published trajectory of ``key``), measured
    on ``layout``, the arrangement both start from (the robots' goals: scenario ``key``'s)."""
    paper = paper_trajectories()[key] if paper is None else paper
    if ours[0] != paper[0]:
        raise ValueError(f"{key}: our run starts from {ours[0]}, the paper's from {paper[0]}")
    outside = [(t, name, rc) for t, state in enumerate(paper) for name, rc in state.items()
               if not (0 <= rc[0] < layout.height and 0 <= rc[1] < layout.width)]
    if outside:
        t, name, rc = outside[0]
        raise ValueError(f"{key}: the paper's steps[{t}].{name} is {list(rc)}, off the {layout.height} x "
                         f"{layout.width} lattice")
    scenario = run_scenario(key)
    goals = {"yellow": scenario.yellow.goal.objects, "red": scenario.red.goal.objects}
    return RunComparison(key, outcome(layout, ours), outcome(layout, paper), labour(ours), labour(paper),
                         len(ours) - 1, len(paper) - 1, longest_standstill(cells_of(layout, ours)),
                         longest_standstill(cells_of(layout, paper)), push_kinds(ours, goals),
                         push_kinds(paper, goals), step_kinds(ours, scenario), step_kinds(paper, scenario))


def _frozen(states: Sequence[State]) -> tuple:
    """A trajectory as a hashable value: equal exactly when the trajectories are identical."""
    return tuple(tuple(sorted(s.items())) for s in states)


def identical_pairs(runs: Mapping[int, Sequence[State]]) -> set[tuple[int, int]]:
    """Pairs ``(a, b)``, a < b, of scenarios whose trajectories are identical state for state."""
    frozen = {n: _frozen(states) for n, states in runs.items()}
    return {(a, b) for a, b in combinations(sorted(frozen), 2) if frozen[a] == frozen[b]}


def pair_agreement(ours: set[tuple[int, int]], paper: set[tuple[int, int]]) -> tuple[float, float]:
    """``(recall, precision)`` of our identical pairs against the paper's (1.0 where a side has none)."""
    hit = len(ours & paper)
    return (hit / len(paper) if paper else 1.0, hit / len(ours) if ours else 1.0)


PAPER_GROUPS_LEVEL2: tuple[frozenset[int], ...] = tuple(map(frozenset, (
    {1, 19}, {2, 20}, {3, 6, 21, 24}, {9, 12}, {15, 18}, {27, 30}, {33, 36}, {40, 58})))
"""The scenarios whose level-2 videos are identical cell for cell, over all 72 (the site's videos read frame
by frame, ``scenarios/data/paper/README.md``); the even half's trajectories are held back, these groups are
not. 62 of the 72 level-2 videos are distinct."""
PAPER_DISTINCT_LEVEL2 = 62


def pairs_of(groups: Sequence[frozenset[int]]) -> set[tuple[int, int]]:
    """Every pair ``(a, b)``, a < b, within each group."""
    return {pair for g in groups for pair in combinations(sorted(g), 2)}


def groups_over_all(ours: Mapping[str, Sequence[Sequence[int]]]) -> dict[str, object] | None:
    """Over all 72 at level 2 (None unless ``ours`` holds each ``S{N}level2``): our distinct trajectories
    and our identical pairs against the paper's (`PAPER_GROUPS_LEVEL2`), recall and precision."""
    keys = [run_key(n, 2) for n in range(1, 73)]
    if not all(k in ours for k in keys):
        return None
    mine = {n: states_of(paper_scenario(n).with_levels(yellow=2).layout, ours[k])
            for n, k in enumerate(keys, start=1)}
    pairs, paper = identical_pairs(mine), pairs_of(PAPER_GROUPS_LEVEL2)
    recall, precision = pair_agreement(pairs, paper)
    return {"distinct": len(set(map(_frozen, mine.values()))), "paper_distinct": PAPER_DISTINCT_LEVEL2,
            "pairs": sorted(pairs), "shared_pairs": sorted(pairs & paper), "paper_pairs": len(paper),
            "recall": round(recall, 3), "precision": round(precision, 3)}


# ----- running the 72 beside the paper ------------------------------------------------------------------
def run_paper_scenarios(numbers: Sequence[int], levels: Sequence[int], settings: Settings, out: Path,
                        workers: int = 1, progress: Callable[[str], None] | None = None,
                        object_margin: int = 0) -> dict[str, list[list[int]]]:
    """Our discrete runs of the paper's scenarios ``numbers`` at each yellow level in ``levels`` (their
    objects kept ``object_margin`` cells off the edge: `socialmdp.scenarios.paper_scenarios`), kept in the
    run store under ``out`` (`socialmdp.run_store`), so that an interrupted set resumes.

    Returns:
        ``{"S{N}level{L}": cells}``, every state as ``(yellow, red, *objects)`` cells.
    """
    scenarios = [paper_scenario(n, object_margin=object_margin).with_levels(yellow=level)
                 for n in numbers for level in levels]
    docs = RunStore(out, progress).runs([(s, settings) for s in scenarios], workers)
    return {run_key(s.number, s.levels[0]): Episode.from_json(doc).cells.tolist()
            for s, doc in zip(scenarios, docs, strict=True)}


@dataclass(frozen=True)
class PaperComparison:
    """Every compared run of one yellow level, and the identical groups.

    Attributes:
        level: Yellow's level.
        runs: One `RunComparison` per scenario the paper published.
        recall: Of the paper's identical pairs (among these scenarios), the share identical here too.
        precision: Of our identical pairs, the share identical in the paper too.
        distinct: Our distinct trajectories among these scenarios.
        paper_distinct: The paper's.
    """

    level: int
    runs: tuple[RunComparison, ...]
    recall: float
    precision: float
    distinct: int
    paper_distinct: int

    def summary(self) -> dict[str, object]:
        n = len(self.runs)
        steps = sorted(r.steps for r in self.runs)
        return {"level": self.level, "runs": n,
                "outcome": sum(r.same_outcome for r in self.runs),
                "labour": sum(r.same_labour for r in self.runs),
                "pairs_recall": round(self.recall, 3), "pairs_precision": round(self.precision, 3),
                "distinct": self.distinct, "paper_distinct": self.paper_distinct,
                "standstills": sum(r.standstill >= DEFAULT_K for r in self.runs),
                "paper_standstills": sum(r.paper_standstill >= DEFAULT_K for r in self.runs),
                "median_steps": steps[n // 2] if n else 0,
                "median_paper_steps": sorted(r.paper_steps for r in self.runs)[n // 2] if n else 0,
                **{f"{side}{kind}_pushes": sum(getattr(r, f"{side}pushes").get(kind, 0) for r in self.runs)
                   for kind in ("partner", "idle") for side in ("", "paper_")},
                **{f"{side}{kind}s": sum(getattr(r, f"{side}robot_steps").get(kind, 0) for r in self.runs)
                   for kind in ("walk", "wait", "wait_hindering") for side in ("", "paper_")}}


def compare_level(level: int, ours: Mapping[str, Sequence[Sequence[int]]],
                  paper: Trajectories | None = None) -> PaperComparison:
    """Our runs ``{"S{N}level{L}": cells}`` of yellow level ``level`` against every run of it in ``paper``
    (default: the published ones)."""
    paper = _or_published(paper)
    runs, mine, theirs = [], {}, {}
    for key in sorted(paper, key=parse_run_key):
        n, lv = parse_run_key(key)
        if lv != level or key not in ours:
            continue
        layout = run_scenario(key).layout
        states = states_of(layout, ours[key])
        runs.append(compare_run(key, layout, states, paper[key]))
        mine[n], theirs[n] = states, paper[key]
    recall, precision = pair_agreement(identical_pairs(mine), identical_pairs(theirs))
    return PaperComparison(level, tuple(runs), recall, precision, len(set(map(_frozen, mine.values()))),
                           len(set(map(_frozen, theirs.values()))))


COLOURS = {"yellow": "#e6b800", "red": "#d62728", "axe": "#7f7f7f", "log": "#8c564b", "bucket": "#1f77b4"}


def plot_side_by_side(layout: Layout, ours: Sequence[State], paper: Sequence[State], path,
                      title: str) -> None:
    """Our trajectory beside the paper's on the arrangement both start from: each entity's path (robots
    solid, objects dashed), its start (circle) and end (square), landmarks and cones drawn as the map has
    them. Written as a PNG to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 4.8))
    for ax, states, side in zip(axes, (ours, paper), ("here", "paper")):
        ax.set_xlim(-0.5, layout.width - 0.5)
        ax.set_ylim(layout.height - 0.5, -0.5)
        ax.set_aspect("equal")
        ax.set_xticks(range(layout.width))
        ax.set_yticks(range(layout.height))
        ax.grid(True, color="#dddddd", linewidth=0.5)
        for c in (i for i, w in enumerate(layout.walls) if w):
            r, cc = layout.rowcol(c)
            ax.plot(cc, r, marker="^", color="#ff7f0e", markersize=11)
        for name, c in zip(layout.landmarks, layout.landmark_cells):
            r, cc = layout.rowcol(c)
            ax.add_patch(plt.Rectangle((cc - 0.5, r - 0.5), 1, 1, color="#2ca02c" if name == "tree"
                                       else "#bcbd22", alpha=0.6))
            ax.text(cc, r, "T" if name == "tree" else "C", ha="center", va="center", fontsize=9)
        for name, colour in COLOURS.items():
            if name not in states[0]:
                continue
            rows = [s[name][0] for s in states]
            cols = [s[name][1] for s in states]
            style = "-" if name in AGENTS else "--"
            ax.plot(cols, rows, style, color=colour, linewidth=1.6, alpha=0.85, label=name)
            ax.plot(cols[0], rows[0], "o", color=colour, markersize=7)
            ax.plot(cols[-1], rows[-1], "s", color=colour, markersize=7, markeredgecolor="black")
        ax.set_title(f"{side}: {len(states) - 1} steps")
    axes[1].legend(loc="lower center", bbox_to_anchor=(-0.1, -0.22), ncol=5, fontsize=8, frameon=False)
    fig.suptitle(title)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def summary_header() -> str:
    """The Markdown table head of `summary_row`."""
    return ("| yellow level | runs | outcome same | labour same | identical pairs: recall | precision "
            f"| distinct (paper) | median steps (paper) | standing still >= {DEFAULT_K} steps (paper) "
            "| pushes of the partner's objects (paper) | of objects no goal names (paper) "
            "| robot-steps walking (paper) | waiting (paper) "
            "| of them a hinderer with its goal open (paper) |"
            "\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")


def summary_row(result: PaperComparison) -> str:
    """One Markdown row of a level's comparison."""
    s = result.summary()
    return (f"| {s['level']} | {s['runs']} | {s['outcome']} | {s['labour']} | {s['pairs_recall']:.2f} "
            f"| {s['pairs_precision']:.2f} | {s['distinct']} ({s['paper_distinct']}) "
            f"| {s['median_steps']} ({s['median_paper_steps']}) "
            f"| {s['standstills']} ({s['paper_standstills']}) "
            f"| {s['partner_pushes']} ({s['paper_partner_pushes']}) "
            f"| {s['idle_pushes']} ({s['paper_idle_pushes']}) "
            f"| {s['walks']} ({s['paper_walks']}) | {s['waits']} ({s['paper_waits']}) "
            f"| {s['wait_hinderings']} ({s['paper_wait_hinderings']}) |")


def labour_by_social(results: Sequence[PaperComparison]) -> list[dict[str, object]]:
    """Labour robot by robot, per social goal, over every run of ``results``: how many robots hold it, how
    many push the same objects as the paper's robot, how many push nothing (ours, the paper's), and how many
    have their partner push an object of their goal (ours, the paper's). Where the labour differs, whose it
    is: over the published half the paper's coercers push nothing in 8 of their 12 runs, their partners
    doing the work (ours: 0)."""
    fields = ("robots", "labour_same", "idle", "paper_idle", "served", "paper_served")
    rows = {x.value: dict.fromkeys(fields, 0) for x in SOCIAL_GOALS}
    for run in (r for result in results for r in result.runs):
        scenario = run_scenario(run.key)
        for k, agent in enumerate((scenario.yellow, scenario.red)):
            me, other = AGENTS[k], AGENTS[1 - k]
            row, mine = rows[agent.social.value], set(agent.goal.objects)
            row["robots"] += 1
            row["labour_same"] += run.labour[me] == run.paper_labour[me]
            row["idle"] += not run.labour[me]
            row["paper_idle"] += not run.paper_labour[me]
            row["served"] += bool(run.labour[other] & mine)
            row["paper_served"] += bool(run.paper_labour[other] & mine)
    return [{"social": x, **row} for x, row in rows.items() if row["robots"]]


def labour_table(results: Sequence[PaperComparison]) -> str:
    """`labour_by_social` as a Markdown table."""
    lines = ["| social goal | robots | labour same | pushes nothing (paper) "
             "| its partner pushes an object of its goal (paper) |", "|---|---|---|---|---|"]
    lines += [f"| {r['social']} | {r['robots']} | {r['labour_same']} | {r['idle']} ({r['paper_idle']}) "
              f"| {r['served']} ({r['paper_served']}) |" for r in labour_by_social(results)]
    return "\n".join(lines)


def draw_figures(result: PaperComparison, ours: Mapping[str, Sequence[Sequence[int]]], folder,
                 paper: Trajectories | None = None) -> None:
    """`plot_side_by_side` for every run of ``result`` into ``folder``, against ``paper`` (default: the
    published runs)."""
    paper = _or_published(paper)
    folder.mkdir(parents=True, exist_ok=True)
    for run in result.runs:
        layout = run_scenario(run.key).layout
        verdict = (f"outcome {'same' if run.same_outcome else 'differs'}, "
                   f"labour {'same' if run.same_labour else 'differs'}")
        plot_side_by_side(layout, states_of(layout, ours[run.key]), paper[run.key],
                          folder / f"{run.key}.png", f"{run.key}: {verdict}")


def write_comparison(levels: Sequence[int], ours: Mapping[str, Sequence[Sequence[int]]], out: Path,
                     figures: bool = False, paper: Trajectories | None = None
                     ) -> tuple[list[PaperComparison], str | None]:
    """Each level's comparison (`compare_level`, against ``paper``; default: the published runs) written to
    ``out/level{L}.csv``, the Markdown summary to ``out/summary.md`` (`summary_row`, `labour_table`, then
    the sentence on all 72 at level 2 when ``ours`` holds them, `groups_over_all`), and with ``figures``
    each run beside the paper's (``out/figures/S{N}level{L}.png``).

    Returns:
        The comparisons, and that sentence (None without all 72 at level 2).
    """
    results = [compare_level(level, ours, paper) for level in levels]
    for result in results:
        write_csv_atomic(out / f"level{result.level}.csv", [r.row() for r in result.runs])
        if figures:
            draw_figures(result, ours, out / "figures", paper)
    lines = [summary_header(), *map(summary_row, results),
             "", "Labour robot by robot, per social goal:", "", labour_table(results)]
    over_all, sentence = groups_over_all(ours), None
    if over_all is not None:
        g = over_all
        sentence = (f"Over the 72 at level 2: {g['distinct']} distinct trajectories (the paper's "
                    f"{g['paper_distinct']}); identical pairs {g['pairs']}, of which the paper's "
                    f"{g['shared_pairs']}: recall {g['recall']} of its {g['paper_pairs']} pairs, precision "
                    f"{g['precision']}.")
        lines += ["", sentence]
    write_text_atomic(out / "summary.md", "\n".join(lines) + "\n")
    return results, sentence


def read_run_rows(folder: Path) -> dict[str, dict[str, str]]:
    """The runs of an earlier `write_comparison` in ``folder`` (its ``level*.csv``), by run key; ValueError
    naming the folder when it holds none."""
    import csv

    rows = {row["run"]: row for path in sorted(folder.glob("level*.csv"))
            for row in csv.DictReader(path.open(newline=""))}
    if not rows:
        raise ValueError(f"against: {folder} holds no level*.csv of an earlier compare-paper")
    return rows


def paired_table(results: Sequence[PaperComparison], before: Mapping[str, Mapping[str, str]]) -> str:
    """Run by run against ``before`` (`read_run_rows`), for outcome and labour: the runs that reproduce the
    paper here and not there (wins), the reverse (losses), and the two-sided sign test's p over the
    discordant runs. Runs ``before`` lacks are left out and counted."""
    from scipy.stats import binomtest

    runs = [r for result in results for r in result.runs]
    shared = [r for r in runs if r.key in before]
    lines = ["| measure | runs | same here | same there | wins | losses | sign test p |",
             "|---|---|---|---|---|---|---|"]
    for measure, column in (("outcome", "same_outcome"), ("labour", "same_labour")):
        here = [bool(getattr(r, column)) for r in shared]
        there = [before[r.key][column] == "1" for r in shared]
        wins = sum(h and not t for h, t in zip(here, there))
        losses = sum(t and not h for h, t in zip(here, there))
        p = binomtest(wins, wins + losses).pvalue if wins + losses else 1.0
        lines.append(f"| {measure} | {len(shared)} | {sum(here)} | {sum(there)} | {wins} | {losses} "
                     f"| {p:.3f} |")
    if len(shared) < len(runs):
        lines.append(f"\n{len(runs) - len(shared)} runs here have no counterpart there.")
    return "\n".join(lines) + "\n"
