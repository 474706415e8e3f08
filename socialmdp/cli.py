"""The ``socialmdp`` command line: list scenarios, run them discretely or physically, render, evaluate."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

from socialmdp.atomic import check_output_file
from socialmdp.command import add_object_margin_flag, run_command, warn_slow, warn_unreachable
from socialmdp.env.robots import check_robot
from socialmdp.settings import ScenarioChoice, add_settings_flags, settings_from_args
from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import AGENTS


def add_scenario_flags(parser: argparse.ArgumentParser) -> None:
    """The flags of a `socialmdp.settings.ScenarioChoice`: which scenario, on which map, at which levels."""
    parser.add_argument("--scenario", type=int, help="paper scenario number, 1-72")
    parser.add_argument("--file", type=Path, help="a scenario TOML file instead of --scenario")
    parser.add_argument("--layout", type=Path, help="an ASCII map file to run the paper scenario on")
    parser.add_argument("--yellow-level", type=int, default=None,
                        help="yellow's level (default: the scenario's)")
    parser.add_argument("--red-level", type=int, default=None, help="red's level (default: the scenario's)")
    add_object_margin_flag(parser)


def choice_from_args(args: argparse.Namespace) -> ScenarioChoice:
    """The scenario the flags of `add_scenario_flags` choose."""
    return ScenarioChoice(number=args.scenario, file=None if args.file is None else str(args.file),
                          layout=None if args.layout is None else str(args.layout),
                          yellow_level=args.yellow_level, red_level=args.red_level,
                          object_margin=args.object_margin)


def _print_step(layout) -> Callable:
    def show(record) -> None:
        acts = "  ".join(f"{name}: {ACTIONS[a]:<5}" for name, a in zip(AGENTS, record.actions))
        print(f"step {record.t:2d}  {acts}  ({sum(record.seconds) + record.graph_seconds:.2f} s)")
        print(layout.render(record.cells))
        for name, b in record.beliefs.items():
            if b is None:
                continue
            goal = max(b["goal"], key=b["goal"].get)
            social = max(b["social"], key=b["social"].get)
            print(f"  {name} thinks the other wants {goal} ({b['goal'][goal]:.2f}), "
                  f"socially {social} ({b['social'][social]:.2f})")
        sys.stdout.flush()
    return show


def describe_freezes(freezes, k: int) -> str:
    """One line: the episode's freezes and blocking runs (`socialmdp.world.freezes`, runs of ``k`` steps or
    more), or none."""
    from socialmdp.world.layout import AGENTS

    if not freezes:
        return f"freezes: none (no robot with an open goal waited, paced or went round a loop {k}+ steps)"
    verbs = {"wait": "waits", "pace": "paces back and forth", "cycle": "goes round a loop"}

    def run(f) -> str:
        loop = f" of {f.period} states" if f.period is not None else ""
        why = f" (blocked: every way passes {AGENTS[1 - f.robot]})" if f.blocked else ""
        return f"{AGENTS[f.robot]} {verbs[f.kind]}{loop} steps {f.start}-{f.start + f.length - 1}{why}"

    parts = []
    frozen = [f for f in freezes if not f.blocking]
    if frozen:
        parts.append(f"freezes ({k}+ steps with an open goal, getting nowhere): "
                     + ", ".join(run(f) for f in frozen))
    blocking = [f for f in freezes if f.blocking]
    if blocking:
        parts.append("blocking (the same against a conflicter, competitor or coercer, counted apart): "
                     + ", ".join(run(f) for f in blocking))
    return "; ".join(parts)


def cmd_scenarios(args: argparse.Namespace) -> int:
    from socialmdp.scenarios import paper_scenario, paper_scenarios

    chosen = paper_scenarios() if args.scenario is None else [paper_scenario(args.scenario)]  # or refused
    for s in chosen:
        print(f"{s.describe()}  arrangement {s.layout.name}")
        if args.scenario is not None or args.maps:
            print(s.layout.render())
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    scenario = choice_from_args(args).load()
    settings = settings_from_args(args)
    check_robot(settings.physics.robot)  # a discrete run too: the flag would be silently ignored
    if args.out:
        check_output_file(args.out)
    print(scenario.describe())
    warn_unreachable(scenario)
    warn_slow(scenario, settings.episode_steps(scenario.steps))
    if args.physical:
        from socialmdp.env.mujoco_world import run_physical
        from socialmdp.physical.report import summary

        traj = run_physical(scenario, settings, on_step=_print_step(scenario.layout))
        print(summary(traj.physical_report))
    else:
        from socialmdp.env.grid_world import run_discrete

        traj = run_discrete(scenario, settings, on_step=_print_step(scenario.layout))
    print("final")
    print(scenario.layout.render(traj.final_cells))
    print(describe_freezes(traj.freezes, traj.freeze_k))
    if args.out:
        path = traj.write(args.out, timings=not args.no_timings)
        print(f"trajectory written to {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="socialmdp", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("scenarios", help="list the paper's 72 scenarios (goals, levels, arrangement)")
    p.add_argument("--scenario", type=int, help="only this one, with its arrangement drawn")
    p.add_argument("--maps", action="store_true", help="draw every scenario's arrangement")
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser("run", help="run one scenario, printing the grid step by step")
    add_scenario_flags(p)
    p.add_argument("--physical", action="store_true", help="run the episode in MuJoCo")
    p.add_argument("--out", type=Path, help="write the trajectory JSON here")
    p.add_argument("--no-timings", action="store_true",
                   help="leave decision seconds out of the JSON (byte-identical reruns)")
    add_settings_flags(p)
    p.set_defaults(func=cmd_run)

    from socialmdp.inference.cli import add_evaluate_parser
    from socialmdp.stimuli.render_cli import add_render_parsers

    add_render_parsers(sub)
    from socialmdp.inference.signatures_cli import add_signatures_parser

    add_signatures_parser(sub)
    from socialmdp.stimuli.selection_cli import add_select_parser

    add_select_parser(sub)
    add_evaluate_parser(sub)
    from socialmdp.study.cli import add_study_parser

    add_study_parser(sub)
    from socialmdp.world.layouts_cli import add_layouts_parser
    add_layouts_parser(sub)
    from socialmdp.inference.paper_videos_cli import add_compare_parser
    add_compare_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    return run_command(build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
