"""A detour for an arm that another arm blocks: a collision-free joint-space path by RRT-connect.

When the separation guard (`controllers.separation`) has held an arm's move for its patience, the arm asks
`DetourPlanner.plan` for a path in joint space from its present joint reference ``q0`` to the reference at
the end of its move ``q1`` (`controllers.arm.ArmController._plan_detour`). Every configuration along it is
checked with `SeparationGuard.clearance` against the other arms where they stand and at their references
(read from ``data.ctrl``), against the obstacles on the table, and against the table itself. A configuration
is free when, for each of the three, it keeps at least the *floor*: the planning clearance, or less where the
path's own ends already stand nearer (they must be reachable):

    floor_arms = min(clearance, d_arms(q0), d_arms(q1)),   floor_k = min(clearance, d_k(q0), d_k(q1))
    floor_low_i = min(surface + table_gap, low_i(q0), low_i(q1))

for each obstacle ``k`` and own geom ``i`` (``low_i``: its lowest point). The goal itself must keep
``min_goal`` from the other arms, or there is no detour (the other arm rests where this one must go).

Distances along a straight joint segment change at most by the displacement of the arm's points, bounded
by the weighted L1 metric ``|dq|_w = sum_i w_i |dq_i|`` (``w_i``, m/rad: the chain's length beyond joint
``i``, `chain_reach`), so each segment is checked every `resolution` of that metric: between checks a
distance can fall by at most half of it. RRT-connect (Kuffner and LaValle, 2000) grows one tree from each
end by steps of at most `step`, sampling uniformly in the joint box spanned by ``q0`` and ``q1`` widened by
`spread` (clipped into the limits), and joins them; the path is then shortened by trying straight
shortcuts between random pairs of points along it. The random numbers come from the generator the caller
passes, so a plan is the same for the same state and seed. The work is bounded by `budget` checks (about
0.3 ms each).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from controllers.separation import Clearance, SeparationGuard


def chain_reach(model: mujoco.MjModel, joint_ids: np.ndarray, site_id: int, tip_radius: float) -> np.ndarray:
    """Weights ``w`` (n,) of the detour metric, m/rad: for each joint of a serial chain, the length of the
    chain from its anchor through the following anchors to the site, plus ``tip_radius``. A rotation by
    ``dq_i`` moves no point of the links beyond joint ``i`` by more than ``w_i |dq_i|``."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    points = np.vstack([data.xanchor[joint_ids], data.site_xpos[site_id][None]])        # (n + 1, 3)
    links = np.linalg.norm(np.diff(points, axis=0), axis=1)                              # (n,)
    return np.cumsum(links[::-1])[::-1] + tip_radius


@dataclass(frozen=True)
class DetourSettings:
    """Settings of `DetourPlanner`.

    Attributes:
        clearance: Distance kept from the other arms and the obstacles where the path's ends allow, m.
        min_goal: Least distance of the goal configuration from the other arms, m (else no detour).
        table_gap: Height above the surface that the arm's geoms keep where the ends allow, m.
        resolution: Metric spacing of the checks along a joint segment, m.
        step: Longest tree edge, in the metric, m.
        spread: Widening of the sampling box beyond the ends' joint angles, rad.
        budget: Most configuration checks per plan.
        shortcuts: Shortcut attempts on a found path.
    """

    clearance: float = 0.012
    min_goal: float = 0.005
    table_gap: float = 0.001
    resolution: float = 0.005
    step: float = 0.08
    spread: float = 1.2
    budget: int = 15000
    shortcuts: int = 100


class DetourPlanner:
    """Plans joint-space detours for one arm (module docstring).

    Attributes:
        guard: The arm's `SeparationGuard` (its clearance is the check).
        lower: Lower joint limits the path keeps, rad, (n,).
        upper: Upper joint limits, rad, (n,).
        weights: Metric weights, m/rad, (n,) (`chain_reach`).
        settings: The `DetourSettings`.
        checks: Configuration checks made by the last plan.
        floor: The floor the last plan kept (module docstring), or None before the first.
    """

    def __init__(self, guard: SeparationGuard, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
                 settings: DetourSettings = DetourSettings()) -> None:
        self.guard, self.lower, self.upper, self.weights = guard, lower, upper, weights
        self.settings = settings
        self.checks = 0
        self.floor: Clearance | None = None

    def length(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Metric distance ``sum_i w_i |b_i - a_i|`` from ``a`` to ``b`` ((n,) or (k, n) each)."""
        return np.abs(b - a) @ self.weights

    # ------------------------------------------------------------------------------------------ checks
    def _free(self, data: mujoco.MjData, q: np.ndarray, floor: Clearance) -> bool:
        self.checks += 1
        c = self.guard.clearance(data, q)
        return bool(c.arms >= floor.arms and np.all(c.obstacles >= floor.obstacles)
                    and np.all(c.lowest >= floor.lowest))

    def _segment_free(self, data: mujoco.MjData, a: np.ndarray, b: np.ndarray, floor: Clearance) -> bool:
        """Whether every check point from ``a`` (excluded) to ``b`` (included) is free: ``b`` first, then the
        others in bisection order (a blocked segment is mostly found blocked after few checks)."""
        n = max(1, int(np.ceil(self.length(a, b) / self.settings.resolution)))
        return all(self._free(data, a + (b - a) * (k / n), floor) for k in _bisection_order(n))

    # ------------------------------------------------------------------------------------------ planning
    def plan(self, data: mujoco.MjData, q0: np.ndarray, q1: np.ndarray, surface: float,
             rng: np.random.Generator) -> list[np.ndarray] | None:
        """A free joint path ``[q0, ..., q1]`` ((n,) each) in ``data``'s world, or None when the goal is
        blocked or the budget runs out.

        Args:
            data: The simulation state (read only: the checks use the guard's scratch data).
            q0: Start joint reference, (n,).
            q1: Goal joint reference, (n,).
            surface: World z of the surface the arm stands on, m.
            rng: The random generator (seeded by the caller).
        """
        s = self.settings
        self.checks = 0
        c0, c1 = self.guard.clearance(data, q0), self.guard.clearance(data, q1)
        if c1.arms < s.min_goal:
            return None
        floor = Clearance(min(s.clearance, c0.arms, c1.arms),
                          np.minimum(np.minimum(s.clearance, c0.obstacles), c1.obstacles),
                          np.minimum(np.minimum(surface + s.table_gap, c0.lowest), c1.lowest))
        self.floor = floor
        if self._segment_free(data, q0, q1, floor):
            return [q0, q1]
        lo = np.maximum(np.minimum(q0, q1) - s.spread, self.lower)
        hi = np.minimum(np.maximum(q0, q1) + s.spread, self.upper)
        trees = [_Tree(q0), _Tree(q1)]
        while self.checks < s.budget:
            grow, other = trees
            new = self._extend(data, grow, rng.uniform(lo, hi), floor)
            if new is not None and self._connect(data, other, grow.nodes[new], floor):
                # root of `grow` .. the joining node, then back down `other` to its root
                path = grow.path(new)[::-1] + other.path(len(other.nodes) - 1)[1:]
                if grow.nodes[0] is not q0:
                    path.reverse()
                return self._shorten(data, path, floor, rng)
            trees.reverse()
        return None

    def _extend(self, data: mujoco.MjData, tree: _Tree, target: np.ndarray, floor: Clearance) -> int | None:
        """Adds to ``tree`` the point at most `step` from its nearest node toward ``target`` if the way there
        is free; returns its index."""
        near = int(np.argmin(self.length(np.asarray(tree.nodes), target)))
        start = tree.nodes[near]
        gap = float(self.length(start, target))
        end = target if gap <= self.settings.step else start + (target - start) * (self.settings.step / gap)
        if not self._segment_free(data, start, end, floor):
            return None
        return tree.add(end, near)

    def _connect(self, data: mujoco.MjData, tree: _Tree, target: np.ndarray, floor: Clearance) -> bool:
        """Extends ``tree`` toward ``target`` until it gets there (True) or is stopped (False)."""
        while self.checks < self.settings.budget:
            new = self._extend(data, tree, target, floor)
            if new is None:
                return False
            if np.array_equal(tree.nodes[new], target):
                return True
        return False

    def _shorten(self, data: mujoco.MjData, path: list[np.ndarray], floor: Clearance,
                 rng: np.random.Generator) -> list[np.ndarray]:
        """Shortcuts: between two random points of ``path`` (anywhere along it, by metric length), the
        straight segment replaces the part of the path between them where it is free."""
        for _ in range(self.settings.shortcuts):
            if len(path) < 3 or self.checks >= self.settings.budget:
                break
            points = np.asarray(path)
            at = np.concatenate([[0.0], np.cumsum(self.length(points[:-1], points[1:]))])
            a, b = np.sort(rng.uniform(0.0, at[-1], 2))
            i, j = (int(np.clip(np.searchsorted(at, x, side="right") - 1, 0, len(path) - 2)) for x in (a, b))
            if i == j:
                continue
            qa, qb = (points[k] + (points[k + 1] - points[k]) * ((x - at[k]) / max(at[k + 1] - at[k], 1e-12))
                      for k, x in ((i, a), (j, b)))
            if self._segment_free(data, qa, qb, floor):
                path = path[:i + 1] + [qa, qb] + path[j + 1:]
        return path


def _bisection_order(n: int) -> list[int]:
    """1..n with n first, then the midpoints of ever finer halvings of [0, n] (van der Corput order)."""
    order, seen, step = [n], {0, n}, n
    while len(order) < n:
        step /= 2.0
        for k in np.arange(step, n, 2.0 * step):
            i = int(round(k))
            if i not in seen:
                seen.add(i)
                order.append(i)
        if step < 0.5:
            order += [i for i in range(1, n) if i not in seen]
            break
    return order


class _Tree:
    """Nodes (each (n,)) and parent indices of one RRT tree."""

    def __init__(self, root: np.ndarray) -> None:
        self.nodes = [root]
        self.parents = [-1]

    def add(self, q: np.ndarray, parent: int) -> int:
        self.nodes.append(q)
        self.parents.append(parent)
        return len(self.nodes) - 1

    def path(self, k: int) -> list[np.ndarray]:
        """Nodes from ``k`` back to the root."""
        out = []
        while k >= 0:
            out.append(self.nodes[k])
            k = self.parents[k]
        return out
