"""Readings of the planner measured and not adopted (docs/READINGS.md): strategies kept for the next round.

Each module holds strategies that a `PlannerConfig` field selects: `rollout` (``leaf_rollout``: values
beyond the search from a joint rollout), `qmdp` (``mixture``: one value function per type of the other,
and the searches in belief space built on it) and `tracked` (``partner_belief``: partners modelled with
the belief they would hold, `SocialAgent.partners`). The main path (`nested`, `mixtures`, `leaves`,
`agent`) reaches them only through the strategy interface.
"""
