"""Stimulus videos of episodes: an episode rendered to MP4 + sidecar, variants, previews, batches, selection.

The frames, files and timing come from `socialmdp.video`. This package file imports nothing on purpose:
`socialmdp.video.gl` must choose ``MUJOCO_GL`` before the first ``import mujoco``, and importing the package
must not import mujoco behind its back.
"""
