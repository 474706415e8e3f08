"""Observer benchmarks: seconds per observed step by observer horizon, and the cue model's training time."""

from __future__ import annotations

import time
from typing import Any

from socialmdp.env.grid_world import run_discrete
from socialmdp.inference import Episode, InverseObserver, PlannerCache, SocialMDPObserver, observe_all
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import paper_scenario


def step_rows(horizons: tuple[int, ...] = (3, 4, 5), steps: int = 6,
              scenario: int = 35) -> list[dict[str, Any]]:
    """Seconds per step of the Social MDP and inverse-planning observers sharing one planner cache."""
    sc = paper_scenario(scenario)
    traj = run_discrete(sc, PlannerConfig(horizon=4), seed=0, steps=steps)
    ep = Episode.from_trajectory(traj, sc.layout)
    rows = []
    for h in horizons:
        cache = PlannerCache(PlannerConfig(horizon=h))
        t0 = time.perf_counter()
        observe_all([SocialMDPObserver(cache=cache), InverseObserver(cache=cache)], ep)
        per_step = (time.perf_counter() - t0) / steps
        rows.append({"observer_horizon": h, "steps": steps, "s_per_step": per_step,
                     "est_72x30_min": per_step * 72 * 30 / 60})
    return rows


def training_row() -> dict[str, Any]:
    """Seconds to generate the default cue-model training set and fit it."""
    from socialmdp.inference.observers.cue_training import TrainingSpec, training_episodes
    from socialmdp.inference.observers.cues import CueModel
    from socialmdp.world.layout import default_layout

    spec = TrainingSpec()
    t0 = time.perf_counter()
    eps = training_episodes(spec, exclude=(default_layout(),))
    t1 = time.perf_counter()
    CueModel(seed=spec.seed).fit(eps)
    return {"episodes": spec.n_episodes, "steps": spec.steps, "generate_s": t1 - t0,
            "fit_s": time.perf_counter() - t1}


def run() -> list[dict[str, Any]]:
    """The per-step rows (one table); `training_row` is a separate measurement."""
    return step_rows()


if __name__ == "__main__":
    for row in run() + [training_row()]:
        print(row)
