"""VideoRecorder: headless (EGL) rendering of a tiny scene to mp4, read back and checked.

Rendering runs in a subprocess with ``MUJOCO_GL=egl``: this test process may already have
imported mujoco with another OpenGL backend, which cannot be changed afterwards.
"""

from __future__ import annotations

import ctypes.util
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(
    ctypes.util.find_library("EGL") is None,
    reason="EGL library not found (apt-get install -y libegl1 libgl1-mesa-dri)",
)

_SCRIPT = textwrap.dedent(
    """
    import json, sys
    import mujoco
    import numpy as np
    from contact_explicit.viz import Marker, VideoRecorder

    XML = '''
    <mujoco>
      <worldbody>
        <light pos="0 0 3" dir="0 0 -1" directional="true"/>
        <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
        <body name="box" pos="0 0 0.6">
          <freejoint/>
          <geom type="box" size="0.1 0.1 0.1" rgba="0.2 0.3 0.9 1"/>
        </body>
      </worldbody>
    </mujoco>
    '''
    mp4_path, gif_path = sys.argv[1], sys.argv[2]
    assert mujoco.GLContext.__module__ == "mujoco.egl", mujoco.GLContext.__module__
    mjm = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(mjm)
    markers = [
        Marker(pos=np.array([0.0, 0.35, 0.3]), radius=0.12, rgba=np.array([1.0, 0.0, 0.0, 1.0])),
        # An oriented box (an object's target pose), turned 45 degrees about z.
        Marker(pos=np.array([0.0, -0.35, 0.3]), radius=0.0, rgba=np.array([0.0, 1.0, 0.0, 1.0]),
               half_extents=np.array([0.1, 0.1, 0.1]), quat=np.array([np.cos(np.pi / 8), 0.0, 0.0, np.sin(np.pi / 8)])),
    ]
    with VideoRecorder(mjm, mp4_path, width=160, height=120, fps=20, track_body="box",
                       distance=2.0, elevation=-20, azimuth=135) as rec:
        for _ in range(10):
            for _ in range(5):
                mujoco.mj_step(mjm, data)
            last = rec.add_frame(data.qpos.copy(), markers)
        frames = rec.frames_written
        # The same box unturned covers other pixels: the orientation is drawn.
        square = Marker(pos=markers[1].pos, radius=0.0, rgba=markers[1].rgba, half_extents=markers[1].half_extents)
        other = rec.add_frame(data.qpos.copy(), [markers[0], square])
        green = lambda f: (f[..., 1] > 150) & (f[..., 0] < 80) & (f[..., 2] < 80)
        turned_differs = bool((green(last) != green(other)).sum() > 20)
    # Reference without markers (gif path): the red pixels must come from the marker.
    rec = VideoRecorder(mjm, gif_path, width=160, height=120, fps=20, track_body="box")
    for _ in range(2):  # distinct frames: pillow merges identical consecutive gif frames
        mujoco.mj_step(mjm, data)
        rec.add_frame(data.qpos.copy())
    assert rec.close() == gif_path
    print(json.dumps({"frames": frames, "turned_differs": turned_differs}))
    """
)


def _red_mask(frame: np.ndarray) -> np.ndarray:
    """Strongly red pixels of an ``(H, W, 3)`` uint8 frame, as an ``(H, W)`` bool mask."""
    r, g, b = (frame[..., i].astype(np.int32) for i in range(3))
    return (r > 150) & (g < 80) & (b < 80)


def test_video_recorder_writes_mp4_with_markers(tmp_path: Path) -> None:
    import imageio.v2 as imageio  # the "video" extra: imageio + imageio-ffmpeg

    mp4_path = tmp_path / "out.mp4"
    gif_path = tmp_path / "ref.gif"
    env = dict(os.environ, MUJOCO_GL="egl")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO_ROOT), env.get("PYTHONPATH")]))
    proc = subprocess.run(
        [sys.executable, "-c", _SCRIPT, str(mp4_path), str(gif_path)],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, f"render subprocess failed:\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    assert json.loads(proc.stdout.strip().splitlines()[-1]) == {"frames": 10, "turned_differs": True}

    assert mp4_path.exists() and mp4_path.stat().st_size > 1024
    with imageio.get_reader(str(mp4_path)) as reader:
        frames = [np.asarray(f) for f in reader]
    assert len(frames) == 11
    assert all(f.shape == (120, 160, 3) for f in frames)

    last = frames[-2]  # the last frame with the turned box
    assert last.std() > 1.0, "frame is uniform: nothing was rendered"
    red = _red_mask(last)
    assert red.sum() > 0, "no red pixels: the red marker was not drawn"
    green = (last[..., 1] > 150) & (last[..., 0] < 80) & (last[..., 2] < 80)
    assert green.sum() > 0, "no green pixels: the green marker was not drawn"
    # The red and green markers sit on opposite sides of the box: their pixels must not mix.
    assert abs(np.argwhere(red)[:, 1].mean() - np.argwhere(green)[:, 1].mean()) > 10

    # Without markers the same scene has no red pixels, so the red above is the marker.
    ref = np.asarray(imageio.mimread(str(gif_path)))
    assert ref.shape[0] == 2 and ref.shape[1:3] == (120, 160)
    assert _red_mask(ref[-1][..., :3]).sum() == 0
