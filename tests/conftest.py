import os

os.environ.setdefault("MPLBACKEND", "Agg")

# Import pacro before any test module imports mujoco: MuJoCo reads MUJOCO_GL once, and pacro
# picks a headless backend (EGL, else OSMesa) when none is set and there is no display.
import pacro  # noqa: E402, F401
