"""Visualisation: headless video recording (see :mod:`contact_explicit.viz.video`).

Importing this package imports neither mujoco nor imageio; call :func:`ensure_headless_gl`
before ``import mujoco`` on machines without a display.
"""

from contact_explicit.viz.video import Marker, VideoRecorder, ensure_headless_gl

__all__ = ["Marker", "VideoRecorder", "ensure_headless_gl"]
