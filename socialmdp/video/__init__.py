"""From MuJoCo states to video files: off-screen GL, frame renderer, MP4 files and sidecars, timing, variants.

This package file imports nothing on purpose: `socialmdp.video.gl` must choose ``MUJOCO_GL`` before the
first ``import mujoco``, and importing the package must not import mujoco behind its back. It knows scenes
and frames, not episodes: `socialmdp.stimuli` makes the stimulus videos of episodes with it.
"""
