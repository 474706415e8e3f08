"""``make demo``: its six trajectories differ pairwise and show their interactions over the demo's steps.

The demo renders `socialmdp.scenarios.DEMO_SCENARIOS` for `DEMO_STEPS` steps with the default planner (the
labels of `DEMO_KNOWN_TYPES` with the robots told each other's type); here the same discrete episodes (and
each social robot's neutral counterpart) are run and judged as the demo's check judges them: the signature
rules of docs/SIGNATURES.md and, for an exchange, each robot pushing an object of the other's goal
(`Verdict.shown`). The scenarios are the stimulus selection's (`socialmdp.stimuli.selection`) on the
paper's world; a test here re-runs the selection and asks for the same scenarios, so a model change that
moves it shows up, and checks that the labels of `DEMO_NOT_SHOWN` (none now) still show in no candidate.

Marked slow (about 70 level-2 episodes of 10 steps on 11 x 11 arrangements, 15 minutes or more on 2 shared
cores; `make test-all`): the
verdict rules are covered fast by tests/inference/experiments/test_signatures.py, the selection rule by
tests/stimuli/test_selection.py and each interaction's behaviour in tiny worlds by
tests/planning/test_behaviour.py.
"""

from dataclasses import replace

import pytest

from socialmdp.inference.experiments.signature_runs import paper_cases, run_all
from socialmdp.inference.experiments.signatures import distinct_trajectories, runs_needed, verdicts
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import SocialGoal
from socialmdp.scenarios import (
    DEMO_KNOWN_TYPES,
    DEMO_NOT_SHOWN,
    DEMO_SCENARIOS,
    DEMO_STEPS,
    paper_scenario,
    paper_scenarios,
)
from socialmdp.stimuli.selection import select_showing

pytestmark = pytest.mark.slow

CONFIG = PlannerConfig()
KNOWN = replace(CONFIG, known_types=True)


def _config(label: str) -> PlannerConfig:
    return KNOWN if label in DEMO_KNOWN_TYPES else CONFIG


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """One run cache for the module: the selection re-uses the demo's runs."""
    return tmp_path_factory.mktemp("demo")


@pytest.fixture(scope="module")
def demo(runs):
    """Per label: its case and verdicts, and its episode, each under the label's settings."""
    out = {}
    for label, number in DEMO_SCENARIOS.items():
        cases = paper_cases([paper_scenario(number)])
        episodes = run_all(runs_needed(k for _, k in cases), _config(label), seed=0, steps=DEMO_STEPS,
                           out=runs, workers=2)
        out[label] = (verdicts(cases, episodes), episodes[cases[0][1]])
    return out


def test_the_six_demo_videos_differ_pairwise(demo):
    assert distinct_trajectories(episode for _, episode in demo.values()) == len(DEMO_SCENARIOS)


ROBOTS = [(label, robot) for label, n in DEMO_SCENARIOS.items() if label not in DEMO_NOT_SHOWN
          for robot, t in zip(("yellow", "red"), (paper_scenario(n).yellow, paper_scenario(n).red))
          if t.social is not SocialGoal.NONE]


@pytest.mark.parametrize("label, robot", ROBOTS)
def test_each_demo_robot_shows_its_interaction(demo, label, robot):
    (found,) = [v for v in demo[label][0] if v.robot == robot]
    assert found.shown, (f"{found.social.value} vs {found.partner.value}: dD_partner {found.d_partner:+d}, "
                         f"dD_own {found.d_own:+d}, helps {found.helps}, hinders {found.hinders}")


@pytest.mark.parametrize("label", sorted(DEMO_NOT_SHOWN))
def test_the_videos_marked_as_not_showing_do_not_show(demo, label):
    assert not all(v.shown for v in demo[label][0])


def test_the_demo_scenarios_are_the_stimulus_selection(runs):
    choices = select_showing(paper_scenarios(), CONFIG, steps=DEMO_STEPS, seed=0, out=runs, workers=2)
    assert {c.label: c.scenario.number for c in choices} == DEMO_SCENARIOS
    # every label shows with inference (coercion and exchange did not under the first paper-world defaults)
    not_shown = sorted(c.label for c in choices if not c.shows)
    assert not_shown == sorted(DEMO_NOT_SHOWN) == []
