"""Runs sharing their planners (`planning.shared`) make the trajectories they make alone, to the last bit."""

import json

import numpy as np
import pytest

from socialmdp.planning.nested import PlannerConfig
from socialmdp.planning.shared import SharedPlanners, planner_at, sharing
from socialmdp.scenarios import paper_scenario
from socialmdp.world.grid import DOWN, NOOP
from socialmdp.world.transition import step
from tests.planning.reference_trajectories import DATA, SAMPLE, run
from tests.planning.worlds import HELP

REFERENCE = {(r["label"], tuple(r["levels"]), r["scenario"]): r["trajectory"]
             for r in json.loads(DATA.read_text())}
DEFAULT_SAMPLE = [(levels, number) for label, _, levels, number in SAMPLE if label == "default"][:2]
"""Two of the default's reference runs (yellow at level 2 in one, at level 1 in the other)."""


def test_a_run_after_its_other_level_and_again_reproduces_its_reference_to_the_last_digit():
    with sharing() as store:
        for levels, number in DEFAULT_SAMPLE:
            other = (3 - levels[0], levels[1])                     # yellow's other level first
            run({}, other, number)
            hits = store.hits
            assert run({}, levels, number) == REFERENCE[("default", levels, number)], (levels, number)
            assert store.hits > hits                               # the first state's planner at least
        built = store.built
        for levels, number in DEFAULT_SAMPLE:                       # every planner found again
            assert run({}, levels, number) == REFERENCE[("default", levels, number)], (levels, number)
        assert store.built == built


def test_outside_a_sharing_block_every_planner_is_new_and_the_exact_solver_is_never_shared():
    cells = HELP.initial_cells()
    fast = PlannerConfig(horizon=2)
    assert planner_at(HELP, cells, fast) is not planner_at(HELP, cells, fast)
    with sharing() as store:
        assert planner_at(HELP, cells, fast) is planner_at(HELP, cells, fast)
        exact = PlannerConfig(solver="exact")       # warm-started solves depend on their order
        assert planner_at(HELP, cells, exact) is not planner_at(HELP, cells, exact)
    assert (store.built, store.hits, len(store)) == (1, 1, 1)


def test_the_store_drops_the_least_recently_used_beyond_its_budget():
    a = HELP.initial_cells()
    b = step(HELP, a, (DOWN, NOOP))
    assert b != a
    fast = PlannerConfig(horizon=2)
    store = SharedPlanners(budget_mib=1e-3)                 # less than one planner: keeps only the last
    pa = store.planner(HELP, a, fast)
    store.planner(HELP, b, fast)
    assert len(store) == 1 and store.planner(HELP, a, fast) is not pa
    with pytest.raises(ValueError, match="budget_mib"):
        SharedPlanners(budget_mib=0)


def test_shared_mixture_results_are_read_only():
    from socialmdp.planning.agent import make_agents

    s = paper_scenario(35)
    store = SharedPlanners()
    planner = store.planner(s.layout, s.layout.initial_cells(), PlannerConfig())
    yellow, _ = make_agents(s.layout, s.yellow, s.red, s.levels)
    args = (2, 0, yellow.agent_type, yellow.belief.hypotheses, yellow.belief.probs)
    q, pi = planner.mixture_q(*args)
    assert planner.mixture_q(*args)[0] is q                 # found again by its inputs
    with pytest.raises(ValueError):
        q[0, 0] = 0.0


def test_decode_inverts_encode_on_a_graph():
    """`graph.decode` gives back the states `graph.encode` keyed (`build_graph` takes its layers' cells from
    the keys)."""
    from socialmdp.planning.graph import build_graph, decode, encode
    from socialmdp.scenarios import paper_scenario

    layout = paper_scenario(35).layout
    graph = build_graph(layout, tuple(layout.initial_cells()), 3)
    np.testing.assert_array_equal(decode(layout, encode(layout, graph.cells)), graph.cells)
    assert len(set(map(tuple, graph.cells))) == graph.n_states
