"""Builds controllers by kind from the gains file, rejecting unknown kinds and unknown gain names."""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from controllers.arm import ArmController, ArmGains
from controllers.base import Controller
from controllers.diffdrive import WaypointGains, WaypointTracker
from controllers.push import PushGains, PushPrimitive

GAINS_FILE = Path(__file__).with_name("gains.toml")


def load_gains(path: Path | str = GAINS_FILE) -> dict[str, dict[str, Any]]:
    """Reads a gains file: one TOML table per controller kind.

    Args:
        path: The TOML file; defaults to `controllers/gains.toml`.

    Returns:
        {table name: {gain name: value}}.
    """
    with open(path, "rb") as f:
        return tomllib.load(f)


def _gains(cls: type, table: str, values: Mapping[str, Any], source: Path | str) -> Any:
    """Builds a gains dataclass from one table, naming any missing or unknown key."""
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - names)
    missing = sorted(names - set(values))
    if unknown:
        raise ValueError(f"{source}: unknown gain(s) {unknown} in table [{table}]")
    if missing:
        raise ValueError(f"{source}: missing gain(s) {missing} in table [{table}]")
    return cls(**values)


def _tables(
    gains: Mapping[str, Mapping[str, Any]],
    names: tuple[str, ...],
    overrides: Mapping[str, Any],
    source: Path | str,
) -> list[dict[str, Any]]:
    """Copies the named tables and applies overrides to the first table holding each key."""
    for name in names:
        if name not in gains:
            raise ValueError(f"{source}: no table [{name}]")
    tables = [dict(gains[name]) for name in names]
    unknown = []
    for key, value in overrides.items():
        holder = next((t for t in tables if key in t), None)
        if holder is None:
            unknown.append(key)
        else:
            holder[key] = value
    if unknown:
        known = sorted({k for t in tables for k in t})
        raise ValueError(f"unknown gain override(s) {sorted(unknown)}; known: {known}")
    return tables


def _waypoint(prefix: str, gains: Mapping, overrides: Mapping, source: Path | str) -> Controller:
    (table,) = _tables(gains, ("waypoint",), overrides, source)
    return WaypointTracker(prefix, _gains(WaypointGains, "waypoint", table, source))


def _push(prefix: str, gains: Mapping, overrides: Mapping, source: Path | str) -> Controller:
    push, waypoint = _tables(gains, ("push", "waypoint"), overrides, source)
    return PushPrimitive(
        prefix, _gains(WaypointGains, "waypoint", waypoint, source), _gains(PushGains, "push", push, source)
    )


def _arm(prefix: str, gains: Mapping, overrides: Mapping, source: Path | str) -> Controller:
    (table,) = _tables(gains, ("arm",), overrides, source)
    return ArmController(prefix, _gains(ArmGains, "arm", table, source))


CONTROLLER_KINDS: dict[str, Callable[[str, Mapping, Mapping, Path | str], Controller]] = {
    "waypoint": _waypoint,
    "push": _push,
    "arm": _arm,
}
"""Kind name -> builder. "waypoint": `WaypointTracker` (Hold, GoTo). "push": `PushPrimitive` (Hold, GoTo,
Push), using tables [push] and [waypoint]. "arm": `ArmController` (Hold, GoTo, Push), table [arm]."""


def make_controller(
    kind: str, robot_prefix: str, *, gains_file: Path | str = GAINS_FILE, **overrides: Any
) -> Controller:
    """Builds a controller of a known kind, bound by name to one robot.

    Args:
        kind: One of `CONTROLLER_KINDS` ("waypoint", "push", "arm").
        robot_prefix: Prefix of the robot's elements in the compiled model, e.g. "yellow/".
        gains_file: TOML file with one table per kind; defaults to `controllers/gains.toml`.
        **overrides: Gain values replacing the file's, by name (for "push", a name in [push] wins over the
            same name in [waypoint]).

    Returns:
        The controller, idle.

    Raises:
        ValueError: If the kind or an override names nothing known (the message names it).
    """
    if kind not in CONTROLLER_KINDS:
        raise ValueError(f"unknown controller kind {kind!r}; known kinds: {sorted(CONTROLLER_KINDS)}")
    return CONTROLLER_KINDS[kind](robot_prefix, load_gains(gains_file), overrides, gains_file)
