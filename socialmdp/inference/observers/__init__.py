"""Observers of social interaction: an observed episode in, per-step posteriors over both robots' goals out.

The interface (`observer`), the Bayesian observers over each robot's hypotheses (`hypotheses`: the Social MDP
by point estimates in `social_mdp`, by replay in `replay`, inverse planning in `inverse_planning`), the
cue-based observer (`cues`, trained on the episodes of `cue_training`) and the goal distances they and the
signature rules read (`goal_distances`).
"""
