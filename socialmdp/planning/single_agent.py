"""Exact values of one robot pursuing one physical goal alone: the planner's values beyond its horizon.

For "object o to landmark L" the state is (robot cell, object cell), ``n_cells**2`` states
(`socialmdp.world.pushing`); for "reach landmark L" it is the robot cell; for a goal of two objects
measured by one d (`RewardParams.goal_distance` ``"joint"``) it is (robot, object 1, object 2),
``n_cells**3`` states (1.8 million on the paper's 11 x 11 lattice). The robot follows
the optimal policy of ``r(g) - c(a)``; we keep the discounted sums of the physical reward
(``Vr``) and of the action cost (``Vc``) under that policy separately, so that any linear
reward that weights them differently can be estimated beyond the horizon.

``blocked`` cells (the other objects where they stand) are walls for this lone robot: it
walks round them and cannot push its object into them, while r(g) keeps the layout's own
distances. With the other objects as obstacles the values are exact for a lone robot that
leaves them in place; the planner's search covers pushing them out of the way.

The lone MDP is deterministic, so a policy's value is a discounted sum along one path:
`discounted_path_sum` computes it by pointer doubling (2^12 steps, gamma^4096 < 1e-17) in a
dozen vectorised gathers, and policy iteration needs no linear solve. The two-object solve, too large
for policy iteration's many rounds, settles its values in bands from the top (`settle_by_value`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from socialmdp.planning.bellman import row_max
from socialmdp.rewards import PhysicalGoal, RewardParams, action_costs, physical_reward
from socialmdp.world.grid import NOOP, neighbour_table
from socialmdp.world.layout import Layout
from socialmdp.world.pushing import push_pair_transitions, push_transitions

DOUBLINGS = 12


@dataclass(frozen=True)
class GoalValues:
    """Discounted reward and cost sums of the optimal lone pursuit of one goal.

    Attributes:
        Vr: ``[n_states]`` discounted sum of r(g) under the optimal policy.
        Vc: ``[n_states]`` discounted sum of c(a) under the same policy.
        objects: The objects in the lone state, after the robot: ``()`` for a reach goal (the state is
            the robot's cell), one for (robot, object), two for (robot, object 1, object 2).
        Q: ``[n_states, A]`` the lone robot's action values, ``r(g) - c(a) + gamma (Vr - Vc)`` of the
            successor: a joint rollout beyond the search acts on them (`NestedPlanner.leaf_values`).
    """

    Vr: np.ndarray
    Vc: np.ndarray
    objects: tuple[str, ...]
    Q: np.ndarray

    def index(self, layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray) -> np.ndarray:
        """State indices ``[N]`` of robot ``agent`` in joint states ``cells [N, E]``."""
        s = cells[:, agent]
        for o in self.objects:
            s = s * layout.n_cells + cells[:, 2 + layout.object_index(o)]
        return s


def discounted_path_sum(nxt: np.ndarray, x: np.ndarray, gamma: float) -> np.ndarray:
    """``V[s] = sum_t gamma^t x[s_t]`` along the deterministic chain ``s_{t+1} = nxt[s_t]``, ``s_0 = s``."""
    return discounted_path_sums(nxt, (x,), gamma)[0]


def discounted_path_sums(nxt: np.ndarray, xs: tuple[np.ndarray, ...], gamma: float) -> list[np.ndarray]:
    """`discounted_path_sum` of each ``x [n]`` in ``xs`` along one chain, its jumps computed once.

    Pointer doubling: after k rounds each ``acc`` sums 2^k steps and ``jump`` is the 2^k-th successor.
    """
    accs = [x.astype(float).copy() for x in xs]
    jump = nxt.copy()
    g = gamma
    for _ in range(DOUBLINGS):
        accs = [acc + g * acc[jump] for acc in accs]
        jump = jump[jump]
        g *= g
    return accs


def deterministic_policy_iteration(succ: np.ndarray, reward: np.ndarray, gamma: float,
                                   init_values: np.ndarray | None = None, max_iter: int = 500) -> np.ndarray:
    """Optimal policy ``[n]`` of a deterministic MDP, ``succ [n, A]``, ``reward [n, A]``.

    Starts from the greedy policy of ``init_values`` (default: of the immediate reward). A state
    keeps its action unless another is better by more than 1e-10, so the loop ends.
    """
    rows = np.arange(succ.shape[0])
    start = reward if init_values is None else reward + gamma * init_values[succ]
    policy = start.argmax(axis=1)
    for _ in range(max_iter):
        V = discounted_path_sum(succ[rows, policy], reward[rows, policy], gamma)
        Q = reward + gamma * V[succ]
        better = row_max(Q) > Q[rows, policy] + 1e-10
        if not better.any():
            return policy
        policy = np.where(better, Q.argmax(axis=1), policy)
    raise RuntimeError(f"policy iteration did not converge in {max_iter} iterations")


def _lone_transitions(layout: Layout, n_objects: int, blocked: frozenset[int]) -> np.ndarray:
    """``[n_states, A]`` successors of the lone robot with ``n_objects`` objects and ``blocked`` cells as
    walls."""
    if blocked:
        layout = layout.with_walls(blocked)
    if n_objects == 2:
        return push_pair_transitions(layout)
    if n_objects == 1:
        return push_transitions(layout)
    nb = neighbour_table(layout)
    return np.where(nb >= 0, nb, np.arange(layout.n_cells)[:, None])


def lone_objects(goal: PhysicalGoal, params: RewardParams) -> tuple[str, ...]:
    """The objects in the lone state of ``goal``: its one object, or both under one d (``"joint"``).

    Raises:
        ValueError: for a goal of several objects summed part by part (solve each part).
    """
    if len(goal.objects) > 1 and not params.whole_goals:
        raise ValueError(f"goal {goal.label!r}: its parts are pursued one by one (`PhysicalGoal.parts`)")
    if len(goal.objects) > 2:
        raise ValueError(f"goal {goal.label!r}: a lone solve holds at most two objects")
    return goal.objects


def _lone_cells(layout: Layout, objects: tuple[str, ...]) -> np.ndarray:
    """The lone robot's states as joint states ``[n_states, E]`` (the robot in yellow's slot, each object
    in its own), so that r(g) comes from the one definition in `socialmdp.rewards`."""
    n = layout.n_cells
    index = np.arange(n ** (1 + len(objects)))
    cells = np.zeros((index.size, layout.n_entities), dtype=np.int64)
    for o in reversed(objects):
        index, cells[:, 2 + layout.object_index(o)] = np.divmod(index, n)
    cells[:, 0] = index
    return cells


def goal_values(layout: Layout, goal: PhysicalGoal, params: RewardParams = RewardParams(),
                blocked: frozenset[int] = frozenset()) -> GoalValues:
    """Solve the lone robot's MDP for ``goal`` exactly and split its value into reward and cost.

    Cached by the static world (`_static_world`: the paper's 29 arrangements share their solves), one key
    however the arguments are passed; a two-object solve, 1.8 million states, in a cache of its own that keeps
    a few.

    Args:
        layout: The world.
        goal: The robot's goal.
        params: Reward constants.
        blocked: Cells the lone robot treats as walls (the other objects).
    """
    static = _static_world(layout)
    if len(lone_objects(goal, params)) == 2:
        return _pair_goal_values(static, goal, params, frozenset(blocked))
    return _goal_values(static, goal, params, frozenset(blocked))


@lru_cache(maxsize=64)
def _static_world(layout: Layout) -> Layout:
    """``layout`` with its robots and objects at fixed cells: a lone solve covers every state and depends on
    the walls, landmarks and objects named, not on where anything starts, so the paper's 29 arrangements
    (one lattice, two cones) share their solves."""
    free = [int(c) for c in np.flatnonzero(~layout.blocked_mask)]
    k = len(layout.objects)
    return replace(layout, agent_cells=(free[0], free[1]), object_cells=tuple(free[2:2 + k]), name="")


@lru_cache(maxsize=1024)
def _goal_values(layout: Layout, goal: PhysicalGoal, params: RewardParams,
                 blocked: frozenset[int]) -> GoalValues:
    goal.validate(layout)
    objects = lone_objects(goal, params)
    succ = _lone_transitions(layout, len(objects), blocked)
    r_after = physical_reward(layout, goal, 0, _lone_cells(layout, objects), params)[succ]   # [n, A]
    c = action_costs(params)                                             # [A]
    # Obstacles change the values locally: start from the policy of the world without them.
    init = None
    if blocked:
        free = goal_values(layout, goal, params)
        init = free.Vr - free.Vc
    policy = deterministic_policy_iteration(succ, r_after - c[None, :], params.gamma, init)
    return _split_values(succ, r_after, c, policy, params.gamma, objects)


@lru_cache(maxsize=8)
def _pair_goal_values(layout: Layout, goal: PhysicalGoal, params: RewardParams,
                      blocked: frozenset[int]) -> GoalValues:
    """The two-object solve, 1.8 million states on the paper's lattice: `deterministic_value_iteration`
    (the values of its sweeps from staying for ever, reached in bands of value instead of some 70 sweeps)."""
    goal.validate(layout)
    succ = _lone_transitions(layout, 2, blocked)
    r_after = physical_reward(layout, goal, 0, _lone_cells(layout, goal.objects), params)[succ]   # [n, A]
    c = action_costs(params)
    policy = deterministic_value_iteration(succ, r_after, c, params.gamma)
    return _split_values(succ, r_after, c, policy, params.gamma, goal.objects)


def deterministic_value_iteration(succ: np.ndarray, r_after: np.ndarray, c: np.ndarray, gamma: float,
                                  max_sweeps: int = 5000) -> np.ndarray:
    """Optimal policy ``[n]`` of the lone MDP ``succ [n, A]`` (``succ[:, NOOP]`` the state itself) with
    reward ``r_after - c``, ``r_after = r[succ] [n, A]`` the reward of the state reached.

    Its values are the least fixed point, in floating point, of ``T(V) = max_a r[succ] - c(a) + gamma
    V[succ]`` above ``V_0 = (r - c(no-op)) / (1 - gamma)``, the value of staying for ever: what sweeps of
    ``V_{k+1} = T(V_k)`` from ``V_0`` end on, bit for bit where ``V_0 <= T(V_0)`` (as on the paper's world;
    T is monotone, so any order of updates that only raises values to T's terms stays below that fixed
    point, and ends on it once a sweep moves nothing; elsewhere the two differ in the last bits).
    `settle_by_value` reaches it without sweeping every state; full sweeps then check it (and finish it
    where the cost margin gives no value bands). The policy is the first best action, as ``argmax``.
    """
    R = r_after - c                                                      # [n, A]
    V = (r_after[:, NOOP] - c[NOOP]) / (1.0 - gamma)
    margin = float(np.delete(c, NOOP).min() - c[NOOP])
    if margin > 0:
        settle_by_value(succ, R, V, gamma, width=0.9 * margin)           # below the margin: rounding
    for _ in range(max_sweeps):
        Q = R + gamma * V[succ]
        best, policy = _first_max(Q)
        if not (best > V).any():
            return policy
        np.maximum(V, best, out=V)
    raise RuntimeError(f"value iteration did not converge in {max_sweeps} sweeps")


def settle_by_value(succ: np.ndarray, R: np.ndarray, V: np.ndarray, gamma: float, width: float,
                    max_bands: int = 10_000) -> None:
    """Raise ``V [n]`` (from the value of staying for ever) to the lone MDP's values, highest first, in place.

    Along an optimal move ``p -> x``, ``V(x) - V(p) = (1 - gamma) V(x) - r(x) + c(a) >= c(a) - c(no-op)``
    (``V(x)`` is at least the value of staying at ``x``): values fall by at least that margin along every
    approach. So in bands of value ``width`` below it, from the top, a state whose value has reached the
    current band has its final value, and its predecessors' terms ``R[p, a] + gamma V(x)`` are taken once
    (a label-setting solve, as Dijkstra's, with a bucket per band as Dial's). Leaves ``V`` as it is when
    more than ``max_bands`` bands would be needed.
    """
    n, A = succ.shape
    top = V.max()

    def band(v: np.ndarray) -> np.ndarray:
        return ((top - v) // width).astype(np.int64)

    first = band(V)
    n_bands = int(first.max()) + 1
    if n_bands > max_bands:
        return
    by_band = np.argsort(first.astype(np.int16), kind="stable")              # a radix sort
    bounds = np.concatenate([[0], np.cumsum(np.bincount(first, minlength=n_bands))])
    raised: list[list[np.ndarray]] = [[] for _ in range(n_bands)]   # states raised into each band
    preds = predecessor_table(succ)
    settled = np.zeros(n, dtype=bool)
    for j in range(n_bands):
        x = np.concatenate([by_band[bounds[j]:bounds[j + 1]], *raised[j]])
        x = _distinct(x[~settled[x]])
        settled[x] = True
        e, into = preds[x].ravel(), np.repeat(x, preds.shape[1])            # the edges into x
        p = e // A
        keep = (e >= 0) & ~settled[p]
        np.maximum.at(V, p[keep], R.ravel()[e[keep]] + gamma * V[into[keep]])
        p = _distinct(p[keep])
        later = np.maximum(band(V[p]), j + 1)
        for k in np.unique(later[later < n_bands]):
            raised[k].append(p[later == k])


def predecessor_table(succ: np.ndarray) -> np.ndarray:
    """Int array ``[n, K]``: the edges ``e = s * A + a`` of ``succ [n, A]`` that leave their state, by the
    state they lead into, -1 padding; ``K`` the most edges into one state (4 on the paper's lattice).

    Filled one column per pass: each edge still unplaced writes itself into its successor's row, one of
    those that collide wins, the rest go on to the next column.
    """
    flat = succ.ravel()
    edges = np.flatnonzero(flat != np.repeat(np.arange(succ.shape[0], dtype=flat.dtype), succ.shape[1]))
    edges, into = edges.astype(flat.dtype), flat[edges]
    columns = []
    while edges.size:
        column = np.full(succ.shape[0], -1, dtype=flat.dtype)
        column[into] = edges
        placed = column[into] == edges
        columns.append(column)
        edges, into = edges[~placed], into[~placed]
    return np.stack(columns, axis=1)


def _distinct(a: np.ndarray) -> np.ndarray:
    """The sorted distinct values of ``a`` (`np.unique` by a sort: its hash table is slower here)."""
    a = np.sort(a)
    first = np.ones(a.size, dtype=bool)
    first[1:] = a[1:] != a[:-1]
    return a[first]


def _first_max(Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``Q.max(axis=1)`` and ``Q.argmax(axis=1)`` (the first best) of ``Q [n, A]``, one column at a time."""
    best, arg = Q[:, 0].copy(), np.zeros(Q.shape[0], dtype=np.int64)
    for a in range(1, Q.shape[1]):
        better = Q[:, a] > best
        arg[better] = a
        np.maximum(best, Q[:, a], out=best)
    return best, arg


def _split_values(succ: np.ndarray, r_after: np.ndarray, c: np.ndarray, policy: np.ndarray, gamma: float,
                  objects: tuple[str, ...]) -> GoalValues:
    """`GoalValues` of ``policy``: its discounted reward and cost sums along its path, and its Q."""
    rows = np.arange(succ.shape[0])
    Vr, Vc = discounted_path_sums(succ[rows, policy], (r_after[rows, policy], c[policy]), gamma)
    Q = r_after - c[None, :] + gamma * (Vr - Vc)[succ]
    return GoalValues(Vr=Vr, Vc=Vc, objects=objects, Q=Q)
