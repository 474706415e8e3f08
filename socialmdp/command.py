"""Running a parsed command line: a bad input is one line and exit status 2, Ctrl-C is status 130.

Both entry points (``socialmdp`` and ``python -m socialmdp.inference.cli``) run through `run_command`, so the
sub-command modules never import the main CLI.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable


def int_at_least(minimum: int, meaning: str = "", maximum: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer >= ``minimum`` (and <= ``maximum``); ``meaning`` explains the smallest
    value, e.g. " (0: render in this process)"."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} must be >= {minimum}{meaning}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"{value} must be <= {maximum}")
        return value
    return parse


def add_object_margin_flag(parser: argparse.ArgumentParser) -> None:
    """``--object-margin N``: the paper's scenarios with their objects kept N cells off the lattice's edge
    (`socialmdp.world.Layout.object_margin`; 1 is what the paper's videos show, 0 the default)."""
    parser.add_argument("--object-margin", type=int_at_least(0), default=0, metavar="N",
                        help="keep the paper's objects N cells off the lattice's edge, as its videos do (1; "
                             "default 0: docs/research/2026-12-24-paper-world-object-ring.md)")


def warn(message: str, prog: str = "socialmdp") -> None:
    """Prints ``<prog>: warning: <message>`` on stderr (the run goes on)."""
    print(f"{prog}: warning: {message}", file=sys.stderr, flush=True)


def warn_unreachable(scenario) -> None:
    """Warns, one line each, about goals the robots cannot achieve from the start
    (`socialmdp.scenarios.unreachable_goals`)."""
    from socialmdp.scenarios import unreachable_goals

    for line in unreachable_goals(scenario):
        warn(f"{line}; that robot will only wait")


#: Measured seconds of planning per step on a 20x20 map (400 cells, `socialmdp.world.layout.MAX_CELLS`); a
#: step costs about ``(cells / 400) ** 3.5`` of it (docs/RELIABILITY.md, "Map size").
SECONDS_PER_STEP_AT_400_CELLS = 12.0
#: An episode estimated to plan longer than this is warned about before it starts.
WARN_PLANNING_SECONDS = 60.0


def planning_estimate(cells: int, steps: int) -> float:
    """Rough seconds of planning for ``steps`` steps on a map of ``cells`` cells (default planner)."""
    return steps * SECONDS_PER_STEP_AT_400_CELLS * (cells / 400) ** 3.5


def warn_slow(scenario, steps: int) -> None:
    """Warns, before it starts, about an episode whose planning is estimated to take over a minute."""
    layout = scenario.layout
    seconds = planning_estimate(layout.height * layout.width, steps)
    if seconds > WARN_PLANNING_SECONDS:
        warn(f"a {layout.height}x{layout.width} map for {steps} steps: about {seconds / 60:.0f} minute(s) of "
             "planning per episode (an estimate; docs/RELIABILITY.md)")


def run_command(parser: argparse.ArgumentParser, argv: list[str] | None = None) -> int:
    """Parses ``argv`` and runs the chosen command's ``func(args)``; returns the exit status.

    A ``ValueError`` (bad input: the message names the field and the value) prints
    ``<prog>: error: <message>`` on stderr and returns 2, as argparse does for bad flags. An ``OSError`` the
    work runs into (a full disk, a file removed under it) is one line naming the file, and status 1: the input
    was right, the machine failed it.
    """
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as e:
        print(f"{parser.prog}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        where = f" {e.filename!r}" if e.filename else ""
        print(f"{parser.prog}: error: cannot write or read{where}: {e.strerror or e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{parser.prog}: interrupted", file=sys.stderr)
        return 130
    except SystemExit as e:
        if e.code == 143:  # socialmdp.stimuli.batch.Terminated: SIGTERM, after the clean-up
            print(f"{parser.prog}: terminated", file=sys.stderr)
        raise
