"""Stimulus videos: GL backend choice, off-screen rendering, MP4 + sidecar, batches.

This package file imports nothing on purpose: `socialmdp.stimuli.gl` must choose ``MUJOCO_GL`` before the
first ``import mujoco``, and importing the package must not import mujoco behind its back.
"""
