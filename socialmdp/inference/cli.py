"""``socialmdp evaluate``: the observers on the 72 scenarios (Table II, confusion, Fig. 3, human ratings).

Wire it into the main parser with ``add_evaluate_parser(subparsers)``; it also runs alone:
``python -m socialmdp.inference.cli evaluate ...``.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from socialmdp.command import add_object_margin_flag, warn
from socialmdp.scenarios import DEFAULT_STEPS, Scenario
from socialmdp.settings import ScenarioChoice, Settings, add_settings_flags, settings_from_args

DEFAULT_OUT = Path("renders/evaluation")


def add_evaluate_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``evaluate`` sub-command (its handler is in ``func``)."""
    from socialmdp.inference.experiments.evaluation import FIG3_SCENARIOS, OBSERVERS
    from socialmdp.inference.observers.hypotheses import OBSERVER_HORIZON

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
    p.add_argument("--observer-horizon", type=int, default=OBSERVER_HORIZON,
                   help="planner horizon of the model-based observers")
    p.add_argument("--observer-levels", type=int, nargs=2, default=[2, 2], metavar=("YELLOW", "RED"),
                   help="levels at which the Social MDP observer models each robot")
    p.add_argument("--action-tau", type=float, default=10.0,
                   help="temperature of a watched robot's own action choice (robots act greedily)")
    p.add_argument("--also-levels", type=int, nargs=2, metavar=("YELLOW", "RED"),
                   help="also score the Social MDP observer with these levels (e.g. 2 1, the robots' "
                        "true levels) and add its row to the tables")
    p.add_argument("--docs", type=Path, help="also write this Markdown report (e.g. docs/EVALUATION.md), "
                   "figures in a figures/ folder beside it")
    p.add_argument("--layout", type=Path, help="an ASCII map file to run the paper scenarios on")
    p.add_argument("--yellow-level", type=int, default=None, help="yellow's level (default: the scenario's)")
    p.add_argument("--red-level", type=int, default=None, help="red's level (default: the scenario's)")
    add_object_margin_flag(p)
    p.add_argument("--signature-layouts", type=int, default=20, metavar="N",
                   help="the targets' signature verdicts also on N seeded random layouts, 2 cases each "
                        "(default 20; 0: the 72 only)")
    p.add_argument("--targets", action=argparse.BooleanOptionalAction, default=True,
                   help="measure the interactions issue's targets (distinct trajectories, signature "
                        "verdicts, observer figures) when the 72 are run discretely on the paper's layout "
                        "and levels")
    add_settings_flags(p)  # the robots' settings in generated trajectories: every flag of `run`
    p.set_defaults(func=cmd_evaluate)
    return p


def _evaluation_generates(robots: Settings, args: argparse.Namespace) -> bool:
    """Whether the evaluation's own generator (its cache, its workers) makes the trajectories these settings
    ask for: the paper's arrangements at the scenarios' levels and length (any planner: the evaluation
    carries the robots' whole `PlannerConfig`)."""
    return (robots.steps is None and args.layout is None
            and args.yellow_level is None and args.red_level is None)


def chosen_scenarios(numbers, args: argparse.Namespace) -> list[Scenario]:
    """The paper scenarios ``numbers`` on the layout, at the levels and with the object margin the arguments
    choose."""
    return [ScenarioChoice(number=n, layout=None if args.layout is None else str(args.layout),
                           yellow_level=args.yellow_level, red_level=args.red_level,
                           object_margin=args.object_margin).load() for n in numbers]


def _paper_set(run, source: str, args: argparse.Namespace) -> bool:
    """Whether this run is the set the targets are defined on: the 72, run discretely here, on the paper's
    arrangements as they are (no object margin) at the scenarios' levels."""
    return (source == "discrete" and len(run.episodes) == 72 and args.layout is None
            and args.yellow_level is None and args.red_level is None and args.object_margin == 0)


def _check_arguments(args: argparse.Namespace) -> None:
    """Refuses arguments that cannot work, before anything runs."""
    from socialmdp.settings import check_output_dir, check_output_file
    from socialmdp.study.data import is_study_data

    if args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    if args.signature_layouts < 0:
        raise ValueError(f"--signature-layouts must be >= 0, got {args.signature_layouts}")
    check_output_dir(args.out)
    if args.docs is not None:
        check_output_file(args.docs, "--docs")
    if (args.human_ratings is not None and not args.human_ratings.is_file()
            and not is_study_data(args.human_ratings)):
        what = "is a folder of no study's data" if args.human_ratings.is_dir() else "does not exist"
        raise ValueError(f"--human-ratings {str(args.human_ratings)!r} {what}")
    if args.object_margin and args.trajectories is not None:
        raise ValueError(f"--object-margin {args.object_margin} applies to the trajectories evaluate "
                         f"generates; the files of --trajectories {str(args.trajectories)!r} carry their own "
                         "layouts")
    if args.physical and args.trajectories is None:
        raise ValueError("--physical scores trajectory files: give --trajectories DIR "
                         "(the JSON files the physical episode runner writes)")


def _given_episodes(args: argparse.Namespace, numbers, robots: Settings) -> tuple[dict | None, str]:
    """The episodes of ``--trajectories`` among scenarios ``numbers`` (None: none given) and their source;
    warns when files were made with other planner settings than ``robots``' (the observers' model)."""
    from socialmdp.inference.experiments.evaluation import load_trajectories, planner_mismatches

    if args.trajectories is None:
        return None, "discrete"
    wanted = set(numbers)
    episodes = {n: ep for n, ep in load_trajectories(args.trajectories).items() if n in wanted}
    if not episodes:
        raise ValueError(f"no trajectory in {args.trajectories} is one of the chosen scenarios")
    other = planner_mismatches(episodes, robots.planner)
    if other:
        warn(f"{len(other)} trajectory file(s) in {str(args.trajectories)!r} were made with other planner "
             f"settings than the observers model (first: scenario {other[0]}); give the flags or --reading "
             "they were made with, or the replay observer does not invert their generator")
    return episodes, "physical" if args.physical else "files"


def _ratings(args: argparse.Namespace, numbers, robots: Settings, episodes: dict | None):
    """``(ratings, study)``: the ``--human-ratings`` (a CSV, or a study's data folder, then also its
    `StudyRatings`), each step checked against its episode; ``(None, None)`` without the flag."""
    from socialmdp.inference.experiments.evaluation import check_rating_steps, read_human_ratings
    from socialmdp.study.data import check_study_steps, is_study_data, read_study_ratings

    if args.human_ratings is None:
        return None, None
    known = tuple(numbers) if episodes is None else tuple(episodes)
    steps = DEFAULT_STEPS if robots.steps is None else robots.steps
    lengths = {n: steps for n in known} if episodes is None else \
        {n: int(ep.actions.shape[0]) for n, ep in episodes.items()}
    if is_study_data(args.human_ratings):
        study = read_study_ratings(args.human_ratings, known, args.yellow_level, args.red_level)
        check_study_steps(study.ratings, lengths, args.human_ratings)
        return study.ratings, study
    ratings = read_human_ratings(args.human_ratings, known)
    check_rating_steps(ratings, lengths, args.human_ratings)
    return ratings, None


def _evaluation_settings(args: argparse.Namespace, robots: Settings):
    """The `EvaluationSettings` of the arguments, the robots' whole planner among them (the replay observer
    replays it)."""
    from socialmdp.inference.experiments.evaluation import EvaluationSettings, parse_scenarios

    if robots.planner.known_types and "social_mdp_replay" in args.observers:
        raise ValueError("--known-types: the replay observer replays robots that infer each other's type, "
                         "and robots told it hold no belief to replay; leave social_mdp_replay out of "
                         "--observers")
    return EvaluationSettings(scenarios=parse_scenarios(args.scenarios), observers=tuple(args.observers),
                              trajectory=robots.planner, seed=robots.seed, object_margin=args.object_margin,
                              observer_horizon=args.observer_horizon,
                              observer_levels=tuple(args.observer_levels), action_tau=args.action_tau)


def _other_levels_rows(args: argparse.Namespace, run, source: str) -> dict:
    """``--also-levels``: the Social MDP observer's Table II row at those levels, by its label (or none)."""
    from socialmdp.inference.experiments.evaluation import evaluate, progress, table_ii

    if not args.also_levels or "social_mdp" not in run.settings.observers:
        return {}
    levels = tuple(args.also_levels)
    variant = replace(run.settings, observers=("social_mdp",), observer_levels=levels)
    progress(f"Social MDP observer with levels {levels}")
    other = evaluate(variant, args.out / f"levels_{levels[0]}_{levels[1]}", run.episodes, source,
                     args.workers)
    return {f"Social MDP, levels {levels}": table_ii(other)["social_mdp"]}


def cmd_evaluate(args: argparse.Namespace) -> int:
    """Run the evaluation the arguments describe; print where results went."""
    from socialmdp.inference.experiments.evaluation import (
        evaluate,
        parse_scenarios,
        progress,
        scenario_episodes,
        table_ii,
        table_markdown,
        write_results,
    )
    from socialmdp.inference.experiments.evaluation_report import write_report
    from socialmdp.inference.experiments.targets import measure_targets
    from socialmdp.study.evaluation import study_summary, write_study_results

    _check_arguments(args)
    robots = settings_from_args(args)
    settings = _evaluation_settings(args, robots)
    episodes, source = _given_episodes(args, settings.scenarios, robots)
    ratings, study = _ratings(args, settings.scenarios, robots, episodes)
    if episodes is None and not _evaluation_generates(robots, args):
        scenarios = chosen_scenarios(settings.scenarios, args)
        episodes = scenario_episodes(scenarios, robots, args.out, args.workers)
    curves = parse_scenarios(args.curves) if args.curves else ()
    run = evaluate(settings, args.out, episodes, source, args.workers)
    extra = _other_levels_rows(args, run, source)
    figures = args.docs.parent / "figures" if args.docs else None
    paths = write_results(run, args.out, figures, ratings, curves)
    print(table_markdown(table_ii(run)))
    if study is not None:
        paths.update(write_study_results(run, study, args.out, figures))
        print(study_summary(run, study))
    section = None
    if args.targets and _paper_set(run, source, args):
        section = measure_targets(run, robots, args.out / "signatures", args.workers, args.signature_layouts)
        print(section)
    if args.docs:
        command = "python -m socialmdp.inference.cli " + " ".join(sys.argv[1:])
        paths["docs"] = write_report(run, args.docs, paths, ratings, command=command, extra_rows=extra,
                                     targets=section)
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
