"""``socialmdp evaluate``: the observers on the 72 scenarios (Table II, confusion, Fig. 3, human ratings).

Wire it into the main parser with ``add_evaluate_parser(subparsers)``; it also runs alone:
``python -m socialmdp.inference.cli evaluate ...``.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from socialmdp.planning.nested import PlannerConfig

DEFAULT_OUT = Path("renders/evaluation")


def add_evaluate_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``evaluate`` sub-command (its handler is in ``func``)."""
    from socialmdp.inference.evaluation import FIG3_SCENARIOS, OBSERVERS
    from socialmdp.inference.hypotheses import OBSERVER_HORIZON

    p = subparsers.add_parser("evaluate", help="score the observers on the paper's scenarios (Table II)",
                              description=__doc__)
    p.add_argument("--observers", nargs="+", choices=OBSERVERS, default=list(OBSERVERS))
    p.add_argument("--scenarios", default="1-72", help="scenario numbers, e.g. 1-72 or 3,5,10-12")
    p.add_argument("--physical", action="store_true",
                   help="score physical trajectories (needs --trajectories DIR of trajectory JSON files)")
    p.add_argument("--trajectories", type=Path, help="a folder of trajectory JSON files to score "
                   "(default: run the discrete scenarios, cached under --out)")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"results and cache (default {DEFAULT_OUT})")
    p.add_argument("--human-ratings", type=Path, help="CSV: scenario, step, robot and one column per "
                   "social goal (neutral, cooperation, conflict, competition, coercion, exchange)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (each takes whole scenarios)")
    p.add_argument("--curves", default=",".join(map(str, FIG3_SCENARIOS)),
                   help="scenarios plotted step by step (Fig. 3)")
    p.add_argument("--trajectory-horizon", type=int, default=PlannerConfig().horizon,
                   help="planner horizon of the robots in generated discrete trajectories "
                        "(default: the planner's, 6)")
    p.add_argument("--observer-horizon", type=int, default=OBSERVER_HORIZON,
                   help="planner horizon of the model-based observers")
    p.add_argument("--observer-levels", type=int, nargs=2, default=[2, 2], metavar=("YELLOW", "RED"),
                   help="levels at which the Social MDP observer models each robot")
    p.add_argument("--action-tau", type=float, default=10.0,
                   help="temperature of a watched robot's own action choice (robots act greedily)")
    p.add_argument("--also-levels", type=int, nargs=2, metavar=("YELLOW", "RED"),
                   help="also score the Social MDP observer with these levels (e.g. 2 1, the robots' "
                        "true levels) and add its row to the tables")
    p.add_argument("--seed", type=int, default=0, help="seed of the generated discrete trajectories")
    p.add_argument("--docs", type=Path, help="also write this Markdown report (e.g. docs/EVALUATION.md), "
                   "figures in a figures/ folder beside it")
    p.set_defaults(func=cmd_evaluate)
    return p


def cmd_evaluate(args: argparse.Namespace) -> int:
    """Run the evaluation the arguments describe; print where results went."""
    from socialmdp.inference.evaluation import (
        EvaluationSettings,
        evaluate,
        load_trajectories,
        parse_scenarios,
        progress,
        read_human_ratings,
        table_ii,
        table_markdown,
        write_results,
    )
    from socialmdp.inference.report import write_report

    if args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    if args.physical and args.trajectories is None:
        raise ValueError("--physical scores trajectory files: give --trajectories DIR "
                         "(the JSON files the physical episode runner writes)")
    settings = EvaluationSettings(scenarios=parse_scenarios(args.scenarios), observers=tuple(args.observers),
                                  trajectory_horizon=args.trajectory_horizon, seed=args.seed,
                                  observer_horizon=args.observer_horizon,
                                  observer_levels=tuple(args.observer_levels), action_tau=args.action_tau)
    episodes, source = None, "discrete"
    if args.trajectories is not None:
        episodes = load_trajectories(args.trajectories)
        wanted = set(settings.scenarios)
        episodes = {n: ep for n, ep in episodes.items() if n in wanted}
        if not episodes:
            raise ValueError(f"no trajectory in {args.trajectories} is one of the chosen scenarios")
        source = "physical" if args.physical else "files"
    ratings = None
    if args.human_ratings is not None:
        known = settings.scenarios if episodes is None else tuple(episodes)
        ratings = read_human_ratings(args.human_ratings, known)
    curves = parse_scenarios(args.curves) if args.curves else ()
    run = evaluate(settings, args.out, episodes, source, args.workers)
    extra = {}
    if args.also_levels and "social_mdp" in settings.observers:
        levels = tuple(args.also_levels)
        variant = replace(settings, observers=("social_mdp",), observer_levels=levels)
        progress(f"Social MDP observer with levels {levels}")
        other = evaluate(variant, args.out / f"levels_{levels[0]}_{levels[1]}", run.episodes, source,
                         args.workers)
        extra[f"Social MDP, levels {levels}"] = table_ii(other)["social_mdp"]
    figures = args.docs.parent / "figures" if args.docs else None
    paths = write_results(run, args.out, figures, ratings, curves)
    print(table_markdown(table_ii(run)))
    if args.docs:
        command = "python -m socialmdp.inference.cli " + " ".join(sys.argv[1:])
        paths["docs"] = write_report(run, args.docs, paths, ratings, command=command, extra_rows=extra)
    for kind, path in paths.items():
        progress(f"{kind}: {path}")
    progress(f"done in {run.seconds:.0f} s")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m socialmdp.inference.cli evaluate ...``: the ``evaluate`` command alone."""
    from socialmdp.command import run_command

    parser = argparse.ArgumentParser(prog="socialmdp")
    add_evaluate_parser(parser.add_subparsers(dest="command", required=True))
    return run_command(parser, argv)


if __name__ == "__main__":
    sys.exit(main())
