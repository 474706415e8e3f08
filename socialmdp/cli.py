"""The ``socialmdp`` command line: list scenarios, run them discretely or physically, render, evaluate."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import AGENTS


def _scenario_from_args(args: argparse.Namespace):
    from socialmdp.scenarios import load_scenario_file, paper_scenario
    from socialmdp.world.layout import load_layout

    if args.file:
        scenario = load_scenario_file(args.file)
    else:
        if args.scenario is None:
            raise ValueError("give --scenario N (1-72) or --file SCENARIO.toml")
        layout = load_layout(args.layout) if args.layout else None
        scenario = paper_scenario(args.scenario, layout)
    scenario = scenario.with_levels(args.yellow_level, args.red_level)
    if args.steps is not None:
        if args.steps < 1:
            raise ValueError(f"--steps must be >= 1, got {args.steps}")
        from dataclasses import replace
        scenario = replace(scenario, steps=args.steps)
    return scenario


def _config_from_args(args: argparse.Namespace):
    from socialmdp.planning.nested import PlannerConfig
    from socialmdp.rewards import RewardParams

    params = RewardParams(exchange_reading=args.exchange_reading)
    return PlannerConfig(solver=args.solver, horizon=args.horizon, tau=args.tau, params=params)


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


def cmd_scenarios(args: argparse.Namespace) -> int:
    from socialmdp.scenarios import paper_scenarios

    for s in paper_scenarios():
        print(s.describe())
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    scenario = _scenario_from_args(args)
    config = _config_from_args(args)
    print(scenario.describe())
    if args.physical:
        from socialmdp.physical.episode import run_physical
        from socialmdp.physical.report import summary

        traj = run_physical(scenario, config, seed=args.seed, on_step=_print_step(scenario.layout))
        print(summary(traj.physical_report))
    else:
        from socialmdp.simulate import run_discrete

        traj = run_discrete(scenario, config, seed=args.seed, on_step=_print_step(scenario.layout))
    print("final")
    print(scenario.layout.render(traj.final_cells))
    if args.out:
        path = traj.write(args.out, timings=not args.no_timings)
        print(f"trajectory written to {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="socialmdp", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("scenarios", help="list the paper's 72 scenarios")
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser("run", help="run one scenario, printing the grid step by step")
    p.add_argument("--scenario", type=int, help="paper scenario number, 1-72")
    p.add_argument("--file", type=Path, help="a scenario TOML file instead of --scenario")
    p.add_argument("--layout", type=Path, help="an ASCII map file to run the paper scenario on")
    p.add_argument("--yellow-level", type=int, default=None, help="yellow's level (default 2)")
    p.add_argument("--red-level", type=int, default=None, help="red's level (default 1)")
    p.add_argument("--steps", type=int, default=None, help="episode length (default 30)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--solver", choices=("fast", "exact"), default="fast")
    p.add_argument("--horizon", type=int, default=6, help="fast solver's search depth")
    p.add_argument("--tau", type=float, default=2.0, help="softmax temperature of modelled policies")
    p.add_argument("--exchange-reading", choices=("table", "text"), default="table")
    p.add_argument("--physical", action="store_true", help="run the episode in MuJoCo")
    p.add_argument("--out", type=Path, help="write the trajectory JSON here")
    p.add_argument("--no-timings", action="store_true",
                   help="leave decision seconds out of the JSON (byte-identical reruns)")
    p.set_defaults(func=cmd_run)

    from socialmdp.inference.cli import add_evaluate_parser
    from socialmdp.stimuli.render_cli import add_render_parsers

    add_render_parsers(sub)
    from socialmdp.inference.signatures_cli import add_signatures_parser

    add_signatures_parser(sub)
    add_evaluate_parser(sub)
    from socialmdp.world.layouts_cli import add_layouts_parser
    add_layouts_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as e:
        print(f"socialmdp: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("socialmdp: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
