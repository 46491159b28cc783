import os

os.environ.setdefault("MPLBACKEND", "Agg")

import pytest  # noqa: E402

# Import pacro before any test module imports mujoco: MuJoCo reads MUJOCO_GL once, and pacro
# picks a headless backend (EGL, else OSMesa) when none is set and there is no display.
import pacro  # noqa: E402, F401


@pytest.fixture(scope="session")
def cluster():
    """A 2-worker Dask LocalCluster whose scheduler, nannies and workers listen on loopback."""
    dask = pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      host="127.0.0.1", dashboard_address=None) as c:  # fmt: skip
            yield c
