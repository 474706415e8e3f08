"""Readings of the planner measured and not adopted (docs/READINGS.md): strategies kept for the next round.

Each module holds strategies of `socialmdp.planning.nested.NestedPlanner` that a `PlannerConfig` field
selects: `rollout` (``leaf_rollout``: values beyond the search from a joint rollout) and `qmdp`
(``mixture``: one value function per type of the other, and the searches in belief space built on it).
The main path (`nested`, `mixtures`, `leaves`) calls them only through the strategy interface.
"""
