"""``make demo``: its six trajectories differ pairwise and show their interactions over the demo's steps.

The demo renders `socialmdp.scenarios.DEMO_SCENARIOS` for `DEMO_STEPS` steps with the default planner;
here the same discrete episodes (and each social robot's neutral counterpart) are run and judged by the
signature rules of docs/SIGNATURES.md. Robots whose signature the model does not show yet are listed in
`NOT_SHOWN`, measured, as strict expected failures: the day one starts to hold, this test says so.

Marked slow (16 level-2 episodes of 10 steps, minutes on 2 cores; `make test-all`): the verdict rules are
covered fast by tests/inference/test_signatures.py and each interaction's behaviour in tiny worlds by
tests/planning/test_behaviour.py.
"""

import pytest

from socialmdp.inference.signatures import distinct_trajectories, runs_needed, verdicts
from socialmdp.inference.signatures_cli import paper_cases, run_all
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import DEMO_SCENARIOS, DEMO_STEPS, paper_scenario

pytestmark = pytest.mark.slow

NOT_SHOWN = {
    (21, "yellow"): "competition vs competition, different goals: yellow neither hinders nor helps yet",
    (28, "yellow"): "coercion vs coercion: hinders, but its own goal suffers (docs/MODEL.md)",
    (28, "red"): "coercion vs coercion: hinders, but its own goal suffers (docs/MODEL.md)",
    (35, "yellow"): "exchange vs exchange: red helps, yellow acts as when neutral",
}


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    scenarios = [paper_scenario(n) for n in DEMO_SCENARIOS.values()]
    cases = paper_cases(scenarios)
    episodes = run_all(runs_needed(k for _, k in cases), PlannerConfig(), seed=0, steps=DEMO_STEPS,
                       out=tmp_path_factory.mktemp("demo"), workers=2)
    return cases, episodes


def test_the_six_demo_videos_differ_pairwise(demo):
    cases, episodes = demo
    assert distinct_trajectories(episodes[k] for _, k in cases) == len(DEMO_SCENARIOS)


ROBOTS = [(n, robot) for name, n in DEMO_SCENARIOS.items() if name != "neutral"
          for robot in ("yellow", "red")]


@pytest.mark.parametrize("number, robot", [
    pytest.param(n, r, marks=pytest.mark.xfail(strict=True, reason=NOT_SHOWN[(n, r)]))
    if (n, r) in NOT_SHOWN else (n, r) for n, r in ROBOTS])
def test_each_demo_robot_shows_its_interaction(demo, number, robot):
    cases, episodes = demo
    (found,) = [v for v in verdicts(cases, episodes) if v.label == f"{number:02d}" and v.robot == robot]
    assert found.holds, (f"{found.social.value} vs {found.partner.value}: dD_partner {found.d_partner:+d}, "
                         f"dD_own {found.d_own:+d}, helps {found.helps}, hinders {found.hinders}")
