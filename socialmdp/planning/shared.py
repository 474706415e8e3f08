"""Planning shared across episodes: the fast planners of the states several runs reach, and their solves.

A `NestedPlanner` of the fast solver is a pure function of its inputs: the layout, the root state and the
`PlannerConfig` give its graph, and every nested model's Q on it (`nested.model_key`: level, robot, its
type, the modelled other's type, the rewards) and every mixture solve (`nested.NestedPlanner.mixture_q`:
level, robot, type, hypotheses, belief, inert posterior, state) follow from those. Runs that pass through
the same state with the same settings, as the level-1 and level-2 runs of a scenario and the neutral
counterparts of the signatures do at their start, can therefore use one planner and everything it solved:
no trajectory changes, to the last digit (tests/planning/test_shared_planning.py). The exact solver
warm-starts each mixture from its last one, so its results depend on the order of the solves: it is never
shared.

`SharedPlanners` holds such planners, by ``(layout, root cells, config)``, the least recently used dropped
beyond a memory budget; `sharing` makes one the store of every episode run in its ``with`` block (in this
process), and `planner_at` is where the episode loop gets its planners.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.world.layout import Layout

DEFAULT_BUDGET_MIB = 1024
"""Memory the shared planners may hold (graphs, rewards, every solve), in MiB."""


def planner_bytes(planner: NestedPlanner) -> int:
    """What ``planner`` holds in arrays: its graph, rewards and every cached solve, in bytes."""
    graph = planner.graph
    total = graph.cells.nbytes + graph.succ.nbytes + graph.depth.nbytes + graph.leaf.nbytes
    for cache in (planner._goal_rewards, planner._features, planner._q_cache, planner._pi_cache):
        total += sum(a.nbytes for a in cache.values())
    total += sum(q.nbytes + pi.nbytes for q, pi in planner._mixture_cache.values())
    return total


class SharedPlanners:
    """Fast planners by ``(layout, root cells, config)``, shared by every run that reaches the same state.

    Args:
        budget_mib: Memory the planners may hold (`planner_bytes`); beyond it the least recently used are
            dropped (never the one just asked for).

    Attributes:
        hits: Planners found here.
        built: Planners built here.
    """

    def __init__(self, budget_mib: float = DEFAULT_BUDGET_MIB) -> None:
        if not budget_mib > 0:
            raise ValueError(f"budget_mib must be positive, got {budget_mib}")
        self.budget = int(budget_mib * 2 ** 20)
        self._planners: OrderedDict[tuple, NestedPlanner] = OrderedDict()
        self.hits = 0
        self.built = 0

    def __len__(self) -> int:
        return len(self._planners)

    def planner(self, layout: Layout, cells: tuple[int, ...], config: PlannerConfig) -> NestedPlanner:
        """The planner of ``cells`` with ``config``: the one kept here, or a new one (kept too). The exact
        solver's planners are built afresh every time (its solves depend on their order)."""
        if config.solver != "fast":
            return NestedPlanner(layout, cells, config)
        key = (layout, tuple(int(c) for c in cells), config)
        planner = self._planners.get(key)
        if planner is None:
            planner = NestedPlanner(layout, key[1], config, share_mixtures=True)
            self._planners[key] = planner
            self.built += 1
            self._evict()
        else:
            self.hits += 1
        self._planners.move_to_end(key)
        return planner

    def nbytes(self) -> int:
        """What the kept planners hold, in bytes (`planner_bytes`; they grow as they are used)."""
        return sum(planner_bytes(p) for p in self._planners.values())

    def _evict(self) -> None:
        sizes = {k: planner_bytes(p) for k, p in self._planners.items()}
        total = sum(sizes.values())
        while total > self.budget and len(self._planners) > 1:
            key, _ = self._planners.popitem(last=False)
            total -= sizes[key]


_STORE: ContextVar[SharedPlanners | None] = ContextVar("shared_planners", default=None)


@contextmanager
def sharing(store: SharedPlanners | None = None) -> Iterator[SharedPlanners]:
    """Every episode run in the block (this process) takes its fast planners from ``store`` (a new one by
    default), which it yields."""
    store = SharedPlanners() if store is None else store
    token = _STORE.set(store)
    try:
        yield store
    finally:
        _STORE.reset(token)


def planner_at(layout: Layout, cells: tuple[int, ...], config: PlannerConfig) -> NestedPlanner:
    """The planner an episode uses at ``cells``: from the store of the enclosing `sharing` block, or a new
    one outside any."""
    store = _STORE.get()
    return NestedPlanner(layout, cells, config) if store is None else store.planner(layout, cells, config)

