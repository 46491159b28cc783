"""Gymnasium environment ``pacro/WamPendulum-v0`` and pacro's MPC as its baseline policy.

Needs the ``rl`` extra: ``pip install "pacro[rl]"``.
"""

try:
    import gymnasium
except ImportError as e:  # pragma: no cover - depends on the install
    raise ImportError("pacro.envs needs gymnasium: pip install 'pacro[rl]'") from e

from .policy import Episode, MpcPolicy, run_episode
from .wam import RewardWeights, WamPendulumEnv

ENV_ID = "pacro/WamPendulum-v0"
if ENV_ID not in gymnasium.registry:
    gymnasium.register(ENV_ID, entry_point="pacro.envs.wam:WamPendulumEnv")

__all__ = ["ENV_ID", "Episode", "MpcPolicy", "RewardWeights", "WamPendulumEnv", "run_episode"]
