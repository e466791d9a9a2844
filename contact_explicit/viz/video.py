"""Headless video recording of one environment of a batched simulation.

The simulation itself may run on MuJoCo-Warp (GPU or CPU); recording only needs the CPU
``mujoco.MjModel`` and, per frame, one environment's ``qpos`` of shape ``(nq,)``. Each frame is
rebuilt on a private CPU ``mujoco.MjData`` (``mj_forward``), rendered offscreen by
``mujoco.Renderer`` and appended to an mp4 (libx264 through imageio-ffmpeg) or a gif.

Headless OpenGL
---------------
MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` *once*, when ``mujoco`` is first imported.
On a machine without a display (CI, a GPU node) that must be ``egl``, so a script that records
video calls :func:`ensure_headless_gl` before anything imports ``mujoco``::

    from contact_explicit.viz.video import ensure_headless_gl
    ensure_headless_gl()          # before `import mujoco` (and before importing the envs)
    import mujoco

This module itself imports ``mujoco`` and ``imageio`` lazily and changes nothing global at import
time, so importing it early is safe. EGL needs the system libraries ``libegl1`` and
``libgl1-mesa-dri`` (Mesa llvmpipe on CPU machines; the NVIDIA driver provides EGL on GPU nodes).
"""

from __future__ import annotations

import os
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

if TYPE_CHECKING:  # pragma: no cover - typing only; mujoco is imported lazily at run time
    import mujoco

__all__ = ["Marker", "VideoRecorder", "ensure_headless_gl"]

_EGL_FIX = "apt-get install -y libegl1 libgl1-mesa-dri and set MUJOCO_GL=egl"

# MUJOCO_GL values that name one specific backend, and the module mujoco loads for each.
_BACKEND_MODULES = {"egl": "mujoco.egl", "osmesa": "mujoco.osmesa", "glfw": "mujoco.glfw", "cgl": "mujoco.cgl"}


def _loaded_gl_backend() -> str | None:
    """The OpenGL backend of an already imported ``mujoco`` (``"egl"``, ``"glfw"``, ...).

    None if ``mujoco`` is not imported yet, or it was imported with rendering disabled.
    """
    mj = sys.modules.get("mujoco")
    if mj is None:
        return None
    ctx = getattr(mj, "GLContext", None)
    module = getattr(ctx, "__module__", "") or ""
    for backend, name in _BACKEND_MODULES.items():
        if module == name or module.startswith(name + "."):
            return backend
    return None


def ensure_headless_gl() -> str | None:
    """Select EGL offscreen rendering when there is no display; call before importing mujoco.

    Sets ``MUJOCO_GL=egl`` (``os.environ.setdefault``, so an explicit choice wins) only when
    ``DISPLAY`` is unset or empty. Returns the resulting ``MUJOCO_GL`` value (None if unset).

    Raises:
        RuntimeError: ``mujoco`` was already imported with a different OpenGL backend than
            ``MUJOCO_GL`` now asks for; the backend cannot be changed inside a running process.
    """
    if not os.environ.get("DISPLAY"):
        os.environ.setdefault("MUJOCO_GL", "egl")
    wanted = os.environ.get("MUJOCO_GL")
    loaded = _loaded_gl_backend()
    if wanted is not None and wanted.lower().strip() in _BACKEND_MODULES and loaded is not None:
        if loaded != wanted.lower().strip():
            raise RuntimeError(
                f"mujoco was already imported with the {loaded!r} OpenGL backend, but MUJOCO_GL="
                f"{wanted!r} is wanted; call ensure_headless_gl() (or set MUJOCO_GL) before "
                "anything imports mujoco, e.g. `MUJOCO_GL=egl python play.py ...`."
            )
    return wanted


@dataclass
class Marker:
    """A scene decoration: a sphere (e.g. a contact target coloured by phase) or, with
    ``half_extents``, an oriented box (e.g. an object's target pose).

    Attributes:
        pos: world position, shape ``(3,)``.
        radius: sphere radius in metres (ignored for a box).
        rgba: colour, shape ``(4,)``, components in ``[0, 1]``.
        half_extents: box half-sizes in metres, shape ``(3,)``; None draws a sphere.
        quat: box orientation (w, x, y, z), shape ``(4,)``; None is the world frame.
    """

    pos: np.ndarray
    radius: float
    rgba: np.ndarray
    half_extents: np.ndarray | None = None
    quat: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.pos = np.asarray(self.pos, dtype=np.float64).reshape(-1)
        self.rgba = np.asarray(self.rgba, dtype=np.float32).reshape(-1)
        self.radius = float(self.radius)
        if self.pos.shape != (3,):
            raise ValueError(f"Marker.pos must have shape (3,), got {self.pos.shape}")
        if self.rgba.shape != (4,):
            raise ValueError(f"Marker.rgba must have shape (4,), got {self.rgba.shape}")
        if self.half_extents is None and not self.radius > 0.0:
            raise ValueError(f"Marker.radius must be > 0, got {self.radius}")
        if self.half_extents is not None:
            self.half_extents = np.asarray(self.half_extents, dtype=np.float64).reshape(-1)
            if self.half_extents.shape != (3,) or not (self.half_extents > 0).all():
                raise ValueError(f"Marker.half_extents must be 3 positive sizes, got {self.half_extents}")
        if self.quat is not None:
            self.quat = np.asarray(self.quat, dtype=np.float64).reshape(-1)
            if self.quat.shape != (4,) or not np.linalg.norm(self.quat) > 0:
                raise ValueError(f"Marker.quat must be a nonzero (w, x, y, z), got {self.quat}")
            self.quat = self.quat / np.linalg.norm(self.quat)


class VideoRecorder:
    """Render one environment's states offscreen and write them to an mp4 (or gif) file.

    Args:
        mjm: the CPU model of the simulation (the one MuJoCo-Warp was built from). If the
            requested size exceeds its offscreen buffer (``vis.global_.offwidth/offheight``),
            the buffer size is raised on ``mjm`` (a visual-only setting).
        path: output file; ``.gif`` writes a gif, anything else an H.264 mp4. Parent folders
            are created.
        width, height: frame size in pixels (even numbers for mp4: H.264 uses yuv420p).
        fps: frames per second of the output file.
        track_body: name of a body the free camera follows (``mjCAMERA_TRACKING``); None keeps
            a fixed free camera looking at the model's centre.
        distance, elevation, azimuth: camera distance (m) and angles (degrees).

    Raises:
        ValueError: bad size or fps, or ``track_body`` is not a body of ``mjm``.
        RuntimeError: no OpenGL context could be created (headless machine without EGL).

    Use as a context manager or call :meth:`close`::

        with VideoRecorder(mjm, "out.mp4", track_body="torso") as rec:
            for qpos in trajectory:           # each (nq,)
                rec.add_frame(qpos, markers)
    """

    def __init__(
        self,
        mjm: mujoco.MjModel,
        path: str,
        width: int = 640,
        height: int = 480,
        fps: int = 50,
        track_body: str | None = None,
        distance: float = 2.0,
        elevation: float = -20,
        azimuth: float = 135,
    ) -> None:
        import mujoco

        self.path = str(path)
        self.width = int(width)
        self.height = int(height)
        self.fps = fps
        self._is_gif = self.path.lower().endswith(".gif")
        if self.width <= 0 or self.height <= 0:
            raise ValueError(f"width and height must be positive, got {width}x{height}")
        if not self._is_gif and (self.width % 2 or self.height % 2):
            raise ValueError(f"mp4 (H.264, yuv420p) needs even width and height, got {width}x{height}")
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")

        self._mjm = mjm
        self._data = mujoco.MjData(mjm)
        self._writer: Any = None
        self._renderer: mujoco.Renderer | None = None
        self._closed = False
        self._frames = 0
        self._warned_maxgeom = False

        # Camera: a free camera around the model centre, optionally tracking a body.
        self._camera = mujoco.MjvCamera()
        mujoco.mjv_defaultFreeCamera(mjm, self._camera)
        if track_body is not None:
            body_id = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_BODY, track_body)
            if body_id < 0:
                names = [mujoco.mj_id2name(mjm, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(mjm.nbody)]
                raise ValueError(f"track_body {track_body!r} is not a body of the model; bodies: {names}")
            self._camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
            self._camera.trackbodyid = body_id
        self._camera.distance = float(distance)
        self._camera.elevation = float(elevation)
        self._camera.azimuth = float(azimuth)

        # The Renderer refuses sizes beyond the model's offscreen framebuffer.
        vis_global = mjm.vis.global_
        vis_global.offwidth = max(int(vis_global.offwidth), self.width)
        vis_global.offheight = max(int(vis_global.offheight), self.height)

        try:
            self._renderer = mujoco.Renderer(mjm, self.height, self.width)
        except Exception as err:  # glfw/EGL/OSMesa errors come in many exception types
            backend = os.environ.get("MUJOCO_GL", "<unset>")
            raise RuntimeError(
                f"could not create an offscreen OpenGL context for video (MUJOCO_GL={backend}, "
                f"loaded backend={_loaded_gl_backend()}): {type(err).__name__}: {err}. On a headless "
                f"machine: {_EGL_FIX} before mujoco is imported (play.py calls ensure_headless_gl())."
            ) from err

        self._writer = self._open_writer()

    def _open_writer(self) -> Any:
        """Open the imageio writer for ``self.path`` (mp4 via ffmpeg, or gif via pillow)."""
        try:
            import imageio.v2 as imageio
        except ImportError as err:
            raise RuntimeError("video recording needs `pip install imageio imageio-ffmpeg`") from err
        Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        if self._is_gif:
            return imageio.get_writer(self.path, mode="I", fps=self.fps, loop=0)
        try:
            import imageio_ffmpeg  # noqa: F401  (imageio's ffmpeg backend)
        except ImportError as err:
            raise RuntimeError("mp4 recording needs `pip install imageio-ffmpeg` (or use a .gif path)") from err
        return imageio.get_writer(self.path, fps=self.fps, codec="libx264", quality=7, macro_block_size=None)

    @property
    def frames_written(self) -> int:
        """Number of frames appended so far."""
        return self._frames

    def add_frame(self, qpos: np.ndarray, markers: Sequence[Marker] = ()) -> np.ndarray:
        """Render the state ``qpos`` with ``markers`` drawn and append the frame.

        Args:
            qpos: generalized positions of one environment, shape ``(nq,)`` (a CPU array; pass
                ``env_qpos[i].cpu().numpy()`` for a batched torch tensor).
            markers: spheres and boxes to draw; those beyond the scene's ``maxgeom`` are dropped (warned once).

        Returns:
            The rendered frame, shape ``(height, width, 3)``, dtype uint8.
        """
        import mujoco

        if self._closed or self._renderer is None:
            raise RuntimeError("add_frame() called after close()")
        qpos = np.asarray(qpos, dtype=np.float64).reshape(-1)
        if qpos.shape != (self._mjm.nq,):
            raise ValueError(f"qpos must have shape ({self._mjm.nq},), got {qpos.shape}")
        self._data.qpos[:] = qpos
        mujoco.mj_forward(self._mjm, self._data)
        self._renderer.update_scene(self._data, camera=self._camera)

        scene = self._renderer.scene
        identity = np.eye(3, dtype=np.float64).reshape(9)
        mat = np.zeros(9, dtype=np.float64)
        for marker in markers:
            if scene.ngeom >= scene.maxgeom:
                if not self._warned_maxgeom:
                    warnings.warn(
                        f"scene is full (maxgeom={scene.maxgeom}); further markers are not drawn",
                        RuntimeWarning,
                        stacklevel=2,
                    )
                    self._warned_maxgeom = True
                break
            if marker.half_extents is None:
                kind, size, rot = mujoco.mjtGeom.mjGEOM_SPHERE, np.full(3, marker.radius), identity
            else:
                kind, size, rot = mujoco.mjtGeom.mjGEOM_BOX, marker.half_extents, identity
                if marker.quat is not None:
                    mujoco.mju_quat2Mat(mat, marker.quat)
                    rot = mat
            mujoco.mjv_initGeom(scene.geoms[scene.ngeom], kind, size, marker.pos, rot, marker.rgba)
            scene.ngeom += 1

        frame = self._renderer.render()
        self._writer.append_data(frame)
        self._frames += 1
        return frame

    def close(self) -> str:
        """Finish the file and free the OpenGL context; returns the output path. Idempotent.

        A recorder closed before any frame was added may leave no file behind.
        """
        if not self._closed:
            self._closed = True
            try:
                if self._writer is not None:
                    self._writer.close()
            finally:
                self._writer = None
                if self._renderer is not None:
                    self._renderer.close()
                    self._renderer = None
        return self.path

    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
