"""Diagnostic: what each robot's model predicted the other would do, against what it did, step by step.

For a paper scenario run with the default planner, prints at every belief update (Eq. 5-6) the
probability the observing robot's model gave the other's actual action under each social hypothesis, at
the other's true physical goal, and the observer's social marginal after the update. It shows where an
inference goes wrong: e.g. in scenario 35 red's level-1 model of a yellow exchanger pushes red's log at
once (p 0.85), the real level-2 yellow, unsure whether red exchanges, walks to its own axe, and red's
odds of exchange against neutral fall about twelvefold at step 0
(docs/research/2026-12-16-issue9-interactions.md, "Why the exchange stays
one-sided").

``python -m benchmarks.partner_predictions --scenario 35 --steps 8 [--levels 2,2] [--socials S,...]``
(and any planner flag)
"""

from __future__ import annotations

import argparse

from socialmdp.env.grid_world import run_discrete
from socialmdp.planning.agent import SocialAgent, make_agents
from socialmdp.rewards import SOCIAL_GOALS, SocialGoal
from socialmdp.scenarios import paper_scenario
from socialmdp.settings import add_planner_flags, level_pair, planner_from_args
from socialmdp.world.grid import ACTIONS


def watch(observer: SocialAgent, truth, log: list[str]) -> None:
    """Wraps ``observer.observe`` to log, before each update, the predicted probability of the other's
    action under each social hypothesis at the other's true goal, and the social marginal after it."""
    update = observer.observe

    def observe(action: int, own_action: int | None = None) -> None:
        rows = {h.social.value: observer._predicted[i] for i, h in enumerate(observer.belief.hypotheses)
                if h.goal == truth.goal}
        update(action, own_action)
        marginal = observer.belief.social_marginal()
        log.append(f"  {observer.name} saw {ACTIONS[action]}: p under "
                   + ", ".join(f"{k} {v[action]:.2f}" for k, v in rows.items())
                   + " | belief " + ", ".join(f"{k} {v:.2f}" for k, v in marginal.items()))
    observer.observe = observe


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--scenario", type=int, default=35)
    parser.add_argument("--steps", type=int, default=8)
    parser.add_argument("--levels", type=level_pair, default=None, metavar="Y,R",
                        help="yellow,red levels (default: the scenario's)")
    parser.add_argument("--socials", default=None, metavar="S[,S...]",
                        help="the social goals each robot entertains about the other (default: all six)")
    add_planner_flags(parser)
    args = parser.parse_args(argv)
    config = planner_from_args(args)
    scenario = paper_scenario(args.scenario)
    if args.levels:
        scenario = scenario.with_levels(*args.levels)
    socials = SOCIAL_GOALS if args.socials is None else tuple(SocialGoal(x) for x in args.socials.split(","))
    agents = make_agents(scenario.layout, scenario.yellow, scenario.red, scenario.levels, config, 0,
                         socials=socials)
    log: list[str] = []
    for agent, other in zip(agents, (scenario.red, scenario.yellow)):
        if agent.belief is not None:
            watch(agent, other, log)

    def show(record) -> None:
        print(f"step {record.t}: yellow {ACTIONS[record.actions[0]]}, red {ACTIONS[record.actions[1]]}")
        print("\n".join(log))
        log.clear()

    print(scenario.describe())
    run_discrete(scenario, config, seed=0, steps=args.steps, agents=agents, on_step=show)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
