"""Named readings: documented bundles of planner and reward settings, one registry entry each.

A reading is what a choice the paper leaves open, or a variant measured against the default, sets: a
name, the `PlannerConfig` fields it changes (``planner``) and the `RewardParams` fields (``params``), a
line on what it changes, its measured verdict, and a link to the record (docs/READINGS.md lists them;
docs/research/ holds each round). ``socialmdp run --reading NAME`` starts from the reading's settings; a
planner flag given beside it changes that one setting on top. Adding a reading is one `register` call
here; nothing else names it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

from socialmdp.planning.nested import PlannerConfig


@dataclass(frozen=True, eq=False)
class Reading:
    """One documented bundle of settings.

    Attributes:
        name: What ``--reading`` takes.
        summary: What it changes, in one line.
        verdict: ``"default"``, ``"adopted"``, ``"not adopted: <the clause that stopped it>"``, or
            ``"diagnostic"`` / ``"reference"`` for readings that are not candidates.
        doc: The record that measured it (a path under docs/, with an anchor).
        planner: ``{PlannerConfig field: value}`` it sets.
        params: ``{RewardParams field: value}`` it sets.
    """

    name: str
    summary: str
    verdict: str
    doc: str
    planner: Mapping[str, Any] = field(default_factory=dict)
    params: Mapping[str, Any] = field(default_factory=dict)

    def config(self, base: PlannerConfig = PlannerConfig()) -> PlannerConfig:
        """``base`` with this reading's settings (each checked by the dataclasses)."""
        return replace(base, params=replace(base.params, **self.params), **self.planner)

    def changes(self) -> dict[str, Any]:
        """``{field: value}`` it sets, reward fields as ``params.FIELD``."""
        return {**self.planner, **{f"params.{k}": v for k, v in self.params.items()}}


READINGS: dict[str, Reading] = {}
"""Every reading by name, in the order registered (docs/READINGS.md has one row each)."""


def register(name: str, summary: str, verdict: str, doc: str, *, params: Mapping[str, Any] | None = None,
             **planner: Any) -> Reading:
    """Adds a reading; ValueError for a name taken twice or a field `PlannerConfig` or `RewardParams` lacks
    (or a value either refuses)."""
    if name in READINGS:
        raise ValueError(f"reading {name!r} is registered twice")
    entry = Reading(name, summary, verdict, doc, MappingProxyType(dict(planner)),
                    MappingProxyType(dict(params or {})))
    try:
        entry.config()
    except TypeError as err:                        # an unknown field
        raise ValueError(f"reading {name!r}: {err}") from None
    READINGS[name] = entry
    return entry


def reading(name: str) -> Reading:
    """The reading called ``name``; ValueError naming the known ones."""
    if name not in READINGS:
        raise ValueError(f"unknown reading {name!r}; known: {', '.join(READINGS)}")
    return READINGS[name]


def readings_of(config: PlannerConfig) -> list[str]:
    """The names of the readings whose settings ``config`` holds exactly (``["default"]`` for the default
    config; [] for a config no reading names)."""
    return [r.name for r in READINGS.values() if r.config() == config]


_RESEARCH = "docs/research/"
_ISSUE9 = _RESEARCH + "2026-12-16-issue9-interactions.md"
_SEARCH = _RESEARCH + "2026-12-16-issue10-search.md"
_WAITING = _RESEARCH + "2026-12-16-issue10-waiting.md"
_PARTNER = _RESEARCH + "2026-12-16-partner-models.md"
_ROLLOUT = _SEARCH + "#both-robots-beyond-the-search-at-once"
_ISSUE9_CHANGES = _ISSUE9 + "#what-kept-the-interactions-from-showing"
_LOOKAHEAD = _PARTNER + "#a-planner-that-values-finding-out"


def _on_paper_world(outcome: int, wins: int, losses: int, labour: int) -> str:
    """The verdict's words for a reading of the first world put to the paper's published runs
    (docs/research/2026-12-24-paper-world-old-readings.md): its outcome and labour of the 72 against the
    default's 52 and 16, and its outcome wins-losses."""
    return (f"; on the paper's world, against its published runs: outcome {outcome} of 72 against 52 "
            f"({wins}-{losses}), labour {labour} against 16 "
            "(research/2026-12-24-paper-world-old-readings.md)")

register("default", "the project's settings: Table I with its gaps settled (docs/MODEL.md), the inert "
         "hypothesis, the near-tie rule, lone values that see the other objects", "default",
         "docs/MODEL.md#defaults")
register("paper", "the paper as written where the project departs from it: Table I's N/A for a level-1 "
         "exchanger, no inert hypothesis, the plain argmax", "reference (measured at levels 2/1 before the "
         "inert belief: 73/120 signatures but 40 distinct trajectories of 72, no exchange can happen; on the "
         "paper's world, against its published trajectories, outcome 50 of 72 against 52, 1-3, and both "
         "runs of S35 lose their labour: research/2026-12-24-paper-world-departures.md)",
         _ISSUE9 + "#measured-both-readings-side-by-side", inert_hazard=0.0, noop_margin=0.0,
         params={"level1_exchange": "abort"})
register("before-issue-10", "the planner before issue 10: lone values walk through the other objects, "
         "plain argmax, no inert hypothesis", "replaced (24 of the 72 freeze at 2/2, against 5)",
         _WAITING + "#fourth-round-where-the-freezes-are", leaf_obstacles=False, noop_margin=0.0,
         inert_hazard=0.0)
register("no-inert", "no inert hypothesis: the other robot is always as modelled", "replaced by the inert "
         "hypothesis (cases frozen on the 72: 25 to 6; on the paper's world, against its published "
         "trajectories, outcome 47 of 72 against 52, 0-5: research/2026-12-24-paper-world-departures.md)",
         _WAITING + "#the-table", inert_hazard=0.0)
register("closed-loops", "the fast solver values waiting in closed form in every backup", "not adopted: "
         "random-layout signatures 34 against 39 of 74 (with the inert belief: distinct 50 against 51)"
         + _on_paper_world(50, 3, 5, 13),
         _WAITING + "#the-table", closed_loops=True)
register("sweeps-30", "30 backups on the search graph instead of its depth", "not adopted: random-layout "
         "signatures 31 against 39 of 74" + _on_paper_world(47, 1, 6, 15),
         _SEARCH + "#solving-the-search-graph-to-convergence", sweeps=30)
register("budget-100k", "a state budget of 100,000, so the 6-step search is cut short far less often",
         "not adopted: random-layout signatures 35 against 39, frozen cases 19 against 14 of 40"
         + _on_paper_world(51, 3, 4, 14),
         _SEARCH + "#a-search-that-reaches-its-full-depth", state_budget=100_000)
register("robot-obstacle", "the other robot, where the search left it, is an obstacle beyond the search",
         "not adopted: distinct trajectories 48 against 51 (measured without the inert belief)"
         + _on_paper_world(50, 0, 2, 15),
         _SEARCH + "#the-other-robot-as-an-obstacle-beyond-the-search", leaf_robot_obstacle=True)
register("rollout", "30 joint steps of both robots beyond the search, then the lone values", "not adopted: "
         "agreement on corridor6's same-goal row falls by 0.10; distinct 53 against 57, frozen 9 against 5; "
         "by regret on the paper's-world defaults 14 wins against 6 episodes (p 0.12, the rule: p < 0.05); "
         "against the published trajectories outcome 51 of 72 against 52 (5-6), labour 11 against 16",
         _ROLLOUT, leaf_rollout=30)
register("rollout-contested", "the rollout only where the two goals cannot both hold", "not adopted: "
         "agreement on corridor6's same-goal row falls by 0.055; by regret 13 wins against 6 episodes "
         "(p 0.17)" + _on_paper_world(52, 0, 0, 16),
         _ROLLOUT, leaf_rollout=30, rollout_contested=True)
register("rollout-level1", "the rollout for every model whose partner is goal-directed, level 1 and up",
         "not adopted: the exact solver's regret 20 wins against 12 episodes (p 0.22; the rule: p < 0.05), "
         "small5 opposed 1.25 moves a decision against 0.57; against the published trajectories outcome 51 "
         "of 72 against 52 (8-9, p 1.00; the rule: p < 0.025)",
         _RESEARCH + "2026-12-24-paper-world-both-robots-beyond.md#what-happened-added-after-the-runs",
         leaf_rollout=30, rollout_from_level=1)
register("tau-10", "modelled policies at temperature 10", "not adopted: distinct 40 against 51 of 72"
         + _on_paper_world(51, 6, 7, 13),
         _ISSUE9 + "#the-temperature-of-the-modelled-policies", tau=10.0)
register("tau-5", "modelled policies and the belief at temperature 5 (the authors' released code)",
         "not adopted on the paper's world: against the published trajectories outcome 53 of 72 against 52 "
         "(5-4, p 1.00), labour 15 against 16, both runs of S35 lose their labour",
         _RESEARCH + "2026-12-24-paper-world-temperature.md#what-happened-added-after-the-runs", tau=5.0)
register("tau-1", "modelled policies at temperature 1", "not adopted: frozen cases of the 72 12 against 5"
         + _on_paper_world(50, 1, 3, 9),
         _ISSUE9 + "#softer-models-of-the-partner", tau=1.0)
register("tau-0.5", "modelled policies at temperature 0.5", "not adopted: frozen 11 against 5; random "
         "signatures 36 against 39" + _on_paper_world(48, 2, 6, 8),
         _ISSUE9 + "#softer-models-of-the-partner", tau=0.5)
register("belief-tau-0.5", "the belief scores the other's moves at temperature 0.5 (planning keeps tau)",
         "not adopted: distinct 55 against 57; frozen 12 against 5" + _on_paper_world(51, 2, 3, 11),
         _ISSUE9 + "#a-softer-belief-only",
         belief_tau=0.5)
register("belief-tau-1", "the belief scores the other's moves at temperature 1", "not adopted: frozen 7 "
         "against 5; random signatures 31 against 39" + _on_paper_world(52, 1, 1, 15),
         _ISSUE9 + "#a-softer-belief-only", belief_tau=1.0)
register("delta-layout", "r(g) reaches 0 at the layout's height + width (20) instead of 5", "not adopted: "
         "random-layout signatures 36 against 39, more freezes" + _on_paper_world(50, 1, 3, 16),
         _ISSUE9 + "#the-rewards-range",
         params={"delta": None})
register("delivered-anywhere", "a delivered object pays its owner wherever the owner stands",
         "not adopted: distinct 55 against 57; random signatures 35 against 39"
         + _on_paper_world(52, 0, 0, 16),
         _ISSUE9 + "#where-a-delivered-object-pays", params={"delivered": "anywhere"})
register("agent-distance", "d of an object counts the robot's walk to stand beside it too (agent-centric; "
         "the project's reading before the paper's world)", "not adopted on the paper's world: outcome as in "
         "the paper's videos in 8 of 36 published runs against 26 for the object's own way (sign test "
         "1-19); on today's defaults (one d per goal) 53 of 72 against 52 (5-4, p 1.00): the question is "
         "open again", _RESEARCH + "2026-12-23-paper-world-distance.md#what-happened-added-after-the-runs",
         params={"distance": "agent"})
register("agent-next", "d of a goal is the objects' ways plus the robot's walk to the nearest object still "
         "to deliver (the agent-centric d without its delivered objects holding the robot)", "not adopted: "
         "outcome as in the paper's videos in 51 of 72 published runs against 52 (3-4, p 1.00); labour 20 "
         "against 16", _RESEARCH + "2026-12-24-paper-world-agent-next.md#what-happened-added-after-the-runs",
         params={"distance": "agent-next"})
register("paper-world-first", "the paper's world as first adopted: one r per object of a goal, and the "
         "level-1 entry for a competitor or coercer facing a partner with no social goal", "replaced by the "
         "default: "
         "outcome as in the paper's videos in 49 of 72 published runs against 52 (sign test 3-6)",
         _RESEARCH + "2026-12-23-paper-world-competition.md#what-happened-added-after-the-runs",
         params={"no_social_goal": "level1", "goal_distance": "parts"})
register("gap-level1", "Table I's gap at level > 1: a competitor or coercer facing a partner with no social "
         "goal takes the level-1 entry (the design's first reading), not xi = 0",
         "not adopted on the paper's world: alone against the first default, xi = 0 won on outcome 2-0; "
         "adopted with one d per goal",
         _RESEARCH + "2026-12-23-paper-world-competition.md#what-happened-added-after-the-runs",
         params={"no_social_goal": "level1"})
register("goal-distance-parts", "a goal of two objects is one r per object, each with its own d, not one r "
         "whose d is the sum of its objects' ways", "not adopted on the paper's world: alone against the "
         "first default, one d per goal won on outcome 5-4 and labour 7-3; adopted with xi = 0 at the gap",
         _RESEARCH + "2026-12-23-paper-world-competition.md#what-happened-added-after-the-runs",
         params={"goal_distance": "parts"})
register("competition-shared-goal", "competition only over a shared goal: xi = 0 whenever g_i != g~_j "
         "(departs from Table I as written)", "not eligible (departs from the table): against the first "
         "default it won on outcome 7-0 (p 0.016), against today's 5-0 (p 0.06; labour 7-0, pairs recall "
         "0.31 against 0); the issue's owner decides",
         _RESEARCH + "2026-12-23-paper-world-exchange-costs.md"
         "#competition-over-a-shared-goal-on-todays-defaults",
         params={"competition": "shared-goal"})
register("estimate-without-costs", "Table I's R~_j is the caption's r(g~_j) + xi~_j, without j's action "
         "costs (the robot's own cost stays)", "not adopted: against the published trajectories outcome "
         "52 of 72 against 52 (2-2), labour 17 against 16; the coercers push as before",
         _RESEARCH + "2026-12-24-paper-world-estimate-costs.md#what-happened-added-after-the-runs",
         params={"estimate_costs": "excluded"})
_ROUND3 = _RESEARCH + "2026-12-23-paper-world-exchange-costs.md#what-happened-added-after-the-runs"
register("exchange-n-0.25", "exchange's small positive n at 0.25, the default before the third round on the "
         "paper's world (the text leaves n open; the default is 0.5)", "replaced by n = 0.5: outcome tied "
         "(52 of 72 each, 0-0), labour 14 against 16 (0-2)", _ROUND3, params={"exchange_n": 0.25})
register("exchange-n-0.1", "exchange's small positive n at 0.1 (the text leaves n open; the default is 0.5)",
         "not adopted: against n = 0.25, outcome 51 of 72 against 52 (0-1)", _ROUND3,
         params={"exchange_n": 0.1})
register("authors-costs", "the authors' released code's costs: 0.05 per move, 0 for staying (the text: 1 and "
         "0.1)", "not eligible (the text states its costs): against the n = 0.25 default, outcome 48 of 72 "
         "against 52 (2-6, p 0.29)", _ROUND3, params={"move_cost": 0.05, "noop_cost": 0.0})
register("no-pair-obstacles", "the lone solve of a goal of two objects sees no other entity, the default "
         "before pair_obstacles (the other objects at rest beside a landmark as obstacles)", "replaced: "
         "frozen episodes 7-0 for pair_obstacles over the template set and the 144 (p 0.016); outcome and "
         "labour against the paper unchanged",
         _RESEARCH + "2026-12-24-pair-obstacles.md#what-happened-added-after-the-runs", pair_obstacles=False)
register("leaf-net-terms", "values beyond the search net the two robots' opposite terms of one goal whose r "
         "is the same for both (the object's own way) into one term, pursued by one robot", "not adopted: "
         "the exact solver's regret on the same-goal rows 2 wins against 3 episodes (p 1.00); outcome "
         "against the paper 53 of 72 against 52",
         _RESEARCH + "2026-12-24-leaf-net-terms.md#what-happened-added-after-the-runs", leaf_net_terms=True)
register("object-distance-pushed", "d of an object goal is the lone robot's pushing steps", "not adopted: "
         "random signatures 38 against 39 (passed the fresh 40; the demo and tiny-world exchange fall)"
         + _on_paper_world(55, 8, 5, 13),
         _ISSUE9 + "#how-far-an-object-is", params={"object_distance": "pushed"})
register("exchange-text", "exchange as the text's weak copy n r(g~_j) at every level, not Table I's",
         "not adopted: in the swap world no exchange takes place" + _on_paper_world(52, 0, 0, 17),
         "docs/MODEL.md#what-exchange-does",
         params={"exchange_reading": "text"})
register("level1-abort", "a level-1 exchanger takes Table I's N/A (xi = 0)", "not adopted: a level-2 robot "
         "can never tell an exchanger from a neutral partner" + _on_paper_world(50, 0, 2, 15),
         _ISSUE9_CHANGES,
         params={"level1_exchange": "abort"})
register("social-weight-2", "the social term of every reward doubled (k = 2)", "not adopted: random "
         "signatures 35 against 39 (distinct on the 72: 65 against 57)" + _on_paper_world(51, 4, 5, 11),
         _PARTNER + "#the-strength-of-the-social-term", params={"social_weight": 2.0})
register("tracked-partner", "a level >= 3 robot models the other holding the belief it tracks for it",
         "not adopted (levels 3/3): distinct 52 against 57", _PARTNER + "#a-partner-model-that-tracks",
         partner_belief="tracked")
register("qmdp", "one value function per type of the other, mixed at the state (QMDP)", "not adopted: "
         "frozen 16 against 5; random signatures 36 against 39; distinct 55 against 57"
         + _on_paper_world(54, 4, 2, 14),
         _PARTNER + "#one-value-function-or-one-per-type", mixture="qmdp")
register("lookahead", "two joint steps in belief space, then QMDP", "not adopted: frozen 14 against 5; "
         "random signatures 38 against 39" + _on_paper_world(52, 4, 4, 13),
         _LOOKAHEAD, mixture="lookahead")
register("lookahead-shared", "two joint steps in belief space, then the shared mixture", "not adopted: "
         "distinct 52 against 57; random frozen 9 against 6" + _on_paper_world(52, 3, 3, 12),
         _LOOKAHEAD,
         mixture="lookahead_shared")
register("factorised-belief", "the belief as Eq. 4-6 write it: the product of the other's goal distribution "
         "(Eq. 6) and its social goal's (Eq. 5, the likelihood summed over goals), not one joint posterior",
         "not adopted (the owner's call): outcome 53 of 72 published runs against 52 (3-2, p 1.00), labour "
         "16 each, but the exchange of 35 and the demo's lost and the replay observer 0.692 against 0.717",
         _RESEARCH + "2026-12-24-paper-world-factorised-belief.md#what-happened-added-after-the-runs",
         belief_form="factorised")
register("known-types", "each robot is told the other's true type (no inference)", "diagnostic (not the "
         "paper's model; the demo's exchange uses it)", _ISSUE9 + "#robots-told-each-others-type",
         known_types=True)


def markdown_table() -> str:
    """docs/READINGS.md's table: one row per reading (its flag, what it changes, its verdict, a link);
    ``python -m socialmdp.readings`` prints it, and a test keeps the page equal to it."""
    rows = ["| reading | sets | what it changes | verdict | record |", "|---|---|---|---|---|"]
    for r in READINGS.values():
        sets = ", ".join(f"`{k}={v!r}`" for k, v in r.changes().items()) or "nothing"
        page = r.doc.split("#")[0].removeprefix("docs/")
        rows.append(f"| `--reading {r.name}` | {sets} | {r.summary} | {r.verdict} | "
                    f"[{page}]({r.doc.removeprefix('docs/')}) |")
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    print(markdown_table(), end="")
