"""Physical test of a plan: where a closed-loop MuJoCo episode left the discrete transition's predictions.

`physical_report` reads a `socialmdp.physical.episode.PhysicalTrajectory` (each step's
`socialmdp.trajectory.PhysicalStep`) and, optionally, the discrete episode run from the same start with
the same seed;
`summary` prints it for a person. The report (a JSON-ready dict, stored in the trajectory under
``"physical_report"``) holds:

- ``steps``: per step ``t``, the ``intended`` (what ``step()`` predicts from the observed start) and
  ``observed`` cells, ``matches``, and per robot the task outcome (done / failed / timeout);
- ``divergences``: the steps where they differ, with the cells of each entity that differs;
- ``pushes``: every push the transition carries out, with the object's start, intended and observed cell
  and a ``result``: ``delivered`` (observed in the intended cell), ``partial`` (moved, but elsewhere) or
  ``failed`` (did not move); ``blocked_pushes``: pushes the transition says fail, when the episode let the
  robots attempt them (``infeasible="attempt"``), with ``stayed`` or ``moved``;
- ``time_limit_steps``: steps in which a task was still running when the step's time limit passed;
- ``goals``: per robot its physical goal and whether it was reached (``reached``, ``first_step``: the first
  step after which it held, ``at_end``) in the physical run and in the discrete run. A goal is reached
  when every object it names stands on a free cell beside its landmark (a reach goal: the robot does);
- ``faults``: physics faults (`socialmdp.physical.faults`) at the step where each first appeared, with
  ``t``, ``kind``, ``entity`` and ``detail``;
- ``recoveries``: every robot command that failed or timed out, with what came next (``next``: the next
  step's ``action``, ``retry`` count and whether the command was ``unchanged``: the same action from the same
  cells at the same retry count, which the recovery rules never allow), or ``next: None`` at the episode's
  end;
- ``totals``: counts and rates (``match_rate``, ``push_success_rate``, ``held_moves``: moves the discrete
  rules say fail that the robots held instead of attempting, with ``infeasible="hold"``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from socialmdp.rewards import PhysicalGoal
from socialmdp.scenarios import Scenario
from socialmdp.trajectory import StepRecord, Trajectory
from socialmdp.world.layout import AGENTS, Layout


def goal_reached(layout: Layout, goal: PhysicalGoal, agent: int, cells: tuple[int, ...]) -> bool:
    """Whether ``goal`` holds in ``cells``: every object it names (for a reach goal, the robot) on a free
    cell beside its landmark (`PhysicalGoal.met`)."""
    return bool(goal.met(layout, np.asarray(cells, dtype=np.int64)[None], agent)[0])


def _goal_progress(layout: Layout, goal: PhysicalGoal, agent: int, traj: Trajectory) -> dict[str, Any]:
    """``reached``, ``first_step`` (the step after which it first held, -1 at the start) and ``at_end``."""
    states = [s.cells for s in traj.steps[1:]] + [traj.final_cells]
    if traj.steps and goal_reached(layout, goal, agent, traj.steps[0].cells):
        first = -1
    else:
        first = next((t for t, c in enumerate(states) if goal_reached(layout, goal, agent, c)), None)
    return {"reached": first is not None, "first_step": first,
            "at_end": goal_reached(layout, goal, agent, traj.final_cells)}


def _rowcol(layout: Layout, cell: int) -> list[int]:
    return list(layout.rowcol(int(cell)))


def physical_report(traj: Trajectory, scenario: Scenario,
                    discrete: Trajectory | None = None) -> dict[str, Any]:
    """Compare a physical episode with the discrete transition, step by step, and both runs' goals.

    Args:
        traj: A physical trajectory (each step carries its ``physical`` record).
        scenario: Its scenario (layout and goals).
        discrete: The discrete episode from the same start and seed, or None to leave that column out.

    Returns:
        The report described in the module docstring.
    """
    layout = scenario.layout
    names = layout.entity_names
    steps, divergences, pushes, blocked, time_limit = [], [], [], [], []
    diverged_at = None

    def rowcols(cells: tuple[int, ...]) -> dict[str, list[int]]:
        return {n: _rowcol(layout, c) for n, c in zip(names, cells, strict=True)}

    for rec in traj.steps:
        p = rec.physical
        intended = rowcols(p.intended)
        observed = None if p.observed is None else rowcols(p.observed)
        steps.append({"t": rec.t, "intended": intended, "observed": observed,
                      "matches": p.matches, "outcomes": {r: p.task(r).outcome for r in AGENTS}})
        if p.diverged:
            diverged_at = rec.t
        if p.hit_time_limit:
            time_limit.append(rec.t)
        if observed is not None and not p.matches:
            entities = {n: {"intended": intended[n], "observed": observed[n]}
                        for n in p.diverged_entities(names)}
            divergences.append({"t": rec.t, "entities": entities})
        if observed is not None:
            for entry, feasible in _push_entries(layout, rec, observed):
                (pushes if feasible else blocked).append(entry)
    faults = _new_faults(traj)
    recoveries = _recoveries(traj)
    goals = {}
    for k, (robot, agent_type) in enumerate(zip(AGENTS, (scenario.yellow, scenario.red), strict=True)):
        goal = agent_type.goal
        goals[robot] = {"goal": goal.label, "physical": _goal_progress(layout, goal, k, traj),
                        "discrete": None if discrete is None else _goal_progress(layout, goal, k, discrete)}
    totals = _totals(traj, steps, pushes, blocked, time_limit, faults, recoveries, diverged_at)
    return {"steps": steps, "divergences": divergences, "pushes": pushes, "blocked_pushes": blocked,
            "time_limit_steps": time_limit, "faults": faults, "recoveries": recoveries, "goals": goals,
            "totals": totals}


def _push_entries(layout: Layout, rec: StepRecord,
                  observed: dict[str, list[int]]) -> list[tuple[dict[str, Any], bool]]:
    """Each push of step ``rec``, with whether the discrete transition carries it out: a feasible push
    ``delivered``, ``partial`` or ``failed``, a blocked one ``stayed`` or ``moved``."""
    out = []
    for robot in AGENTS:
        task = rec.physical.task(robot)
        if task.kind != "push":
            continue
        obj = task.pushed
        start = _rowcol(layout, rec.cells[layout.entity_names.index(obj)])
        seen = observed[obj]
        entry = {"t": rec.t, "robot": robot, "object": obj, "from": start, "observed": seen,
                 "outcome": task.outcome, "reason": task.reason}
        if task.feasible:
            aim = _rowcol(layout, task.object_target)
            entry["intended"] = aim
            entry["result"] = "delivered" if seen == aim else ("failed" if seen == start else "partial")
        else:
            entry["note"] = task.note
            entry["result"] = "stayed" if seen == start else "moved"
        out.append((entry, task.feasible))
    return out


def _totals(traj: Trajectory, steps: list[dict[str, Any]], pushes: list[dict[str, Any]],
            blocked: list[dict[str, Any]], time_limit: list[int], faults: list[dict[str, Any]],
            recoveries: list[dict[str, Any]], diverged_at: int | None) -> dict[str, Any]:
    """The report's ``totals``: counts of its parts."""
    n_obs = sum(1 for s in steps if s["observed"] is not None)
    n_match = sum(1 for s in steps if s["matches"])
    n_ok = sum(1 for p in pushes if p["result"] == "delivered")
    return {"steps": len(steps), "observed_steps": n_obs, "matching_steps": n_match,
            "match_rate": None if n_obs == 0 else round(n_match / n_obs, 4),
            "pushes": len(pushes), "pushes_delivered": n_ok,
            "pushes_partial": sum(1 for p in pushes if p["result"] == "partial"),
            "pushes_failed": sum(1 for p in pushes if p["result"] == "failed"),
            "push_success_rate": None if not pushes else round(n_ok / len(pushes), 4),
            "blocked_pushes": len(blocked),
            "held_moves": sum(1 for rec in traj.steps for task in rec.physical.tasks
                              if task.kind == "hold" and not task.feasible),
            "time_limit_steps": len(time_limit),
            "failed_commands": len(recoveries),
            "reissued_unchanged": sum(1 for r in recoveries if r["next"] and r["next"]["unchanged"]),
            "faults": len(faults),
            "diverged_step": diverged_at}


def _new_faults(traj: Trajectory) -> list[dict[str, Any]]:
    """Each fault at the step where it appeared (present now, not at the step before)."""
    out, before = [], set()
    for rec in traj.steps:
        now = set(rec.physical.faults)
        out += [{"t": rec.t, "kind": k, "entity": e, "detail": d} for k, e, d in rec.physical.faults
                if (k, e, d) not in before and not any(k == k0 and e == e0 for k0, e0, _ in before)]
        before = now
    return out


def _recoveries(traj: Trajectory) -> list[dict[str, Any]]:
    """Every failed or timed-out command of a robot, and the command that robot got next."""
    out = []
    for i, rec in enumerate(traj.steps):
        for robot in AGENTS:
            task = rec.physical.task(robot)
            if task.outcome == "done":
                continue
            entry: dict[str, Any] = {"t": rec.t, "robot": robot, "action": task.action,
                                     "outcome": task.outcome, "reason": task.reason, "next": None}
            if i + 1 < len(traj.steps):
                nxt = traj.steps[i + 1]
                later = nxt.physical.task(robot)
                same = tuple(nxt.cells) == tuple(rec.cells) and later.action == task.action
                entry["next"] = {"action": later.action, "retry": later.retry, "note": later.note,
                                 "unchanged": same and later.retry == task.retry}
            out.append(entry)
    return out


def _cells_text(cells: dict[str, list[int]]) -> str:
    return " ".join(f"{n}({r},{c})" for n, (r, c) in cells.items())


def summary(report: dict[str, Any]) -> str:
    """A human-readable account of a `physical_report`: per step, then divergences, pushes and goals."""
    tot = report["totals"]
    lines = [f"physical run: {tot['steps']} steps, {tot['matching_steps']}/{tot['observed_steps']} as the "
             f"discrete transition predicts; pushes delivered {tot['pushes_delivered']}/{tot['pushes']}"
             f" (partial {tot['pushes_partial']}, failed {tot['pushes_failed']})"]
    for s in report["steps"]:
        mark = "ok  " if s["matches"] else "DIFF"
        outs = ", ".join(f"{r} {o}" for r, o in s["outcomes"].items())
        lines.append(f"  step {s['t']:3d} {mark} intended {_cells_text(s['intended'])}")
        if s["observed"] is None:
            lines.append("               observed: none (simulation diverged)")
        elif not s["matches"]:
            lines.append(f"               observed {_cells_text(s['observed'])}")
        lines.append(f"               tasks: {outs}")
    for d in report["divergences"]:
        parts = ", ".join(f"{n} at {tuple(v['observed'])} not {tuple(v['intended'])}"
                          for n, v in d["entities"].items())
        lines.append(f"diverged at step {d['t']}: {parts}")
    for p in report["pushes"]:
        if p["result"] != "delivered":
            why = f"{p['outcome']}: {p['reason']}" if p["reason"] else p["outcome"]
            lines.append(f"{p['result']} push at step {p['t']}: {p['robot']} pushed the {p['object']} "
                         f"from {tuple(p['from'])} toward {tuple(p['intended'])}, it ended at "
                         f"{tuple(p['observed'])} ({why})")
    for p in report["blocked_pushes"]:
        lines.append(f"blocked push at step {p['t']}: {p['robot']}, {p['note']}; the {p['object']} "
                     f"{p['result']} ({p['outcome']}{': ' + p['reason'] if p['reason'] else ''})")
    for f in report.get("faults", []):
        lines.append(f"fault at step {f['t']}: {f['entity']} {f['kind']} ({f['detail']})")
    for r in report.get("recoveries", []):
        then = "episode ended" if r["next"] is None else f"next: {r['next']['action']} ({r['next']['note']})"
        lines.append(f"{r['outcome']} command at step {r['t']}: {r['robot']} {r['action']}; {then}")
    if report["time_limit_steps"]:
        lines.append(f"steps that hit the time limit: {report['time_limit_steps']}")
    if tot["diverged_step"] is not None:
        lines.append(f"simulation diverged at step {tot['diverged_step']}: the episode ended there")
    for robot, g in report["goals"].items():
        lines.append(f"{robot} goal {g['goal']}: physical {_goal_text(g['physical'])}; "
                     f"discrete {_goal_text(g['discrete'])}")
    return "\n".join(lines)


def _goal_text(progress: dict[str, Any] | None) -> str:
    if progress is None:
        return "not run"
    if not progress["reached"]:
        return "not reached"
    start = "reached at the start" if progress["first_step"] == -1 else \
        f"reached after step {progress['first_step']}"
    return start + ("" if progress["at_end"] else " (undone by the end)")
