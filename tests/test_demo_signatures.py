"""``make demo``: its six trajectories differ pairwise and show their interactions over the demo's steps.

The demo renders `socialmdp.scenarios.DEMO_SCENARIOS` for `DEMO_STEPS` steps with the default planner;
here the same discrete episodes (and each social robot's neutral counterpart) are run and judged by the
signature rules of docs/SIGNATURES.md. Robots whose signature the model does not show yet are listed in
`NOT_SHOWN`, measured, as strict expected failures: the day one starts to hold, this test says so. The
scenarios are the stimulus selection's (`socialmdp.stimuli.selection`) on the default layout; a test here
re-runs the selection and asks for the same scenarios, so a model change that moves it shows up.

Marked slow (about 35 level-2 episodes of 10 steps, a minute or more on 2 cores; `make test-all`): the
verdict rules are covered fast by tests/inference/test_signatures.py, the selection rule by
tests/stimuli/test_selection.py and each interaction's behaviour in tiny worlds by
tests/planning/test_behaviour.py.
"""

import pytest

from socialmdp.inference.signatures import distinct_trajectories, runs_needed, verdicts
from socialmdp.inference.signatures_cli import paper_cases, run_all
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import SocialGoal
from socialmdp.scenarios import DEMO_SCENARIOS, DEMO_STEPS, paper_scenario, paper_scenarios
from socialmdp.stimuli.selection import select_showing

pytestmark = pytest.mark.slow

NOT_SHOWN = {
    (35, "yellow"): "exchange vs exchange: red helps, yellow does not answer (no scenario shows an exchange)",
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """One run cache for the module: the selection re-uses the demo's runs."""
    return tmp_path_factory.mktemp("demo")


@pytest.fixture(scope="module")
def demo(runs):
    scenarios = [paper_scenario(n) for n in DEMO_SCENARIOS.values()]
    cases = paper_cases(scenarios)
    episodes = run_all(runs_needed(k for _, k in cases), PlannerConfig(), seed=0, steps=DEMO_STEPS,
                       out=runs, workers=2)
    return cases, episodes


def test_the_six_demo_videos_differ_pairwise(demo):
    cases, episodes = demo
    assert distinct_trajectories(episodes[k] for _, k in cases) == len(DEMO_SCENARIOS)


ROBOTS = [(n, robot) for n in DEMO_SCENARIOS.values()
          for robot, t in zip(("yellow", "red"), (paper_scenario(n).yellow, paper_scenario(n).red))
          if t.social is not SocialGoal.NONE]


@pytest.mark.parametrize("number, robot", [
    pytest.param(n, r, marks=pytest.mark.xfail(strict=True, reason=NOT_SHOWN[(n, r)]))
    if (n, r) in NOT_SHOWN else (n, r) for n, r in ROBOTS])
def test_each_demo_robot_shows_its_interaction(demo, number, robot):
    cases, episodes = demo
    (found,) = [v for v in verdicts(cases, episodes) if v.label == f"{number:02d}" and v.robot == robot]
    assert found.holds, (f"{found.social.value} vs {found.partner.value}: dD_partner {found.d_partner:+d}, "
                         f"dD_own {found.d_own:+d}, helps {found.helps}, hinders {found.hinders}")


def test_the_demo_scenarios_are_the_stimulus_selection(runs):
    choices = select_showing(paper_scenarios(), PlannerConfig(), steps=DEMO_STEPS, seed=0, out=runs,
                             workers=2)
    assert {c.label: c.scenario.number for c in choices} == DEMO_SCENARIOS
    assert [c.label for c in choices if not c.shows] == ["exchange"]
