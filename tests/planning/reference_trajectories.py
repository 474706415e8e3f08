"""A sample of trajectories under every reading of the planner, as a reference commit's code wrote them.

`tests/planning/test_reference_trajectories.py` checks that the code here reproduces them to the last digit
of the beliefs (the whole trajectory JSON without timings). Issue 29 wrote them with the code before its
refactoring (cc3ae70) and checked the refactored planner against them; the paper's world changed the model
on purpose, and they were written again from the first commit of that world, and again when its second round
of readings changed the defaults (one d per goal, xi = 0 at Table I's gap; the command below, run in this
tree), and when the archive encoder became "ultrafast" (2026-12-24: each trajectory's settings record
holds it; nothing else differed), and when the settings record gained `belief_form` (2026-12-24: nothing
else differed; the factorised belief, a reading, is a sample of its own) and `estimate_costs` (2026-12-24:
equal with the field stripped), and when the trajectory JSON's layout gained `object_margin` (2026-12-24:
0 in all of them, equal with the field stripped; docs/research/2026-12-24-paper-world-object-ring.md), so
that they go on guarding
every reading against changes nobody meant. The sample runs a few steps of a few paper scenarios under the
default and under each planner reading kept as an option, so that moving a reading out of the main path is
checked as well as the default's 72
(`python -m benchmarks.planning_bench --part trajectories --baseline REF --levels 2/2`). Written from a
source tree (any commit; it needs only `benchmarks.planning_bench.trajectory_runs` and `PlannerConfig`
keyword options)::

    git archive REF socialmdp benchmarks tests/planning | tar -x -C /tmp/ref
    (cd /tmp/ref && PYTHONPATH=/tmp/ref python -m tests.planning.reference_trajectories OUT.json)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

STEPS = 4
DATA = Path(__file__).with_name("data") / "reference_trajectories.json"
SAMPLE: tuple[tuple[str, dict, tuple[int, int], int], ...] = (
    ("default", {}, (2, 2), 35), ("default", {}, (1, 2), 3), ("default", {}, (2, 2), 47),
    ("default", {}, (1, 2), 60), ("no_inert", {"inert_hazard": 0.0}, (2, 2), 26),
    ("qmdp", {"mixture": "qmdp"}, (2, 2), 35), ("lookahead", {"mixture": "lookahead"}, (2, 2), 35),
    ("lookahead_shared", {"mixture": "lookahead_shared"}, (2, 2), 21),
    ("rollout", {"leaf_rollout": 30}, (2, 2), 21),
    ("rollout_contested", {"leaf_rollout": 30, "rollout_contested": True}, (2, 2), 3),
    ("robot_obstacle", {"leaf_robot_obstacle": True}, (2, 2), 3),
    ("closed_loops", {"closed_loops": True}, (2, 1), 47), ("belief_tau", {"belief_tau": 0.5}, (2, 2), 35),
    ("tracked", {"partner_belief": "tracked"}, (3, 3), 35),
    ("qmdp_tracked", {"partner_belief": "tracked", "mixture": "qmdp"}, (3, 2), 35),
    ("factorised_belief", {"belief_form": "factorised"}, (2, 2), 35),
)
"""``(label, PlannerConfig options, levels, paper scenario)``."""
SLOW = ("tracked", "qmdp_tracked")
"""Labels whose runs take 10 s or more (levels 3)."""


def run(options: dict, levels: tuple[int, int], number: int, steps: int = STEPS) -> dict:
    """The trajectory JSON (no timings) of paper scenario ``number`` at ``levels``, seed 0."""
    from dataclasses import replace

    from benchmarks.planning_bench import _trajectory  # as `trajectory_runs`, in this process
    from socialmdp.planning.nested import PlannerConfig
    from socialmdp.scenarios import paper_scenario

    scenario = replace(paper_scenario(number).with_levels(*levels), steps=steps)
    return json.loads(json.dumps(_trajectory((scenario, PlannerConfig(**options)))["trajectory"]))


def main(argv: list[str] | None = None) -> int:
    out = Path((argv or sys.argv[1:] or [str(DATA)])[0])
    rows = [{"label": label, "options": options, "levels": list(levels), "scenario": number, "steps": STEPS,
             "trajectory": run(options, levels, number)} for label, options, levels, number in SAMPLE]
    out.write_text(json.dumps(rows, separators=(",", ":")) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
